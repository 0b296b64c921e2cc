#pragma once
/// @file values.hpp
/// A heterogeneous map from Key to variable value: poses (SE3), rotations (SO3) and
/// fixed-size vectors of 1, 2, 3 or 6 entries. Typed access throws KeyNotFound or
/// TypeMismatch naming the key.

#include <Eigen/Core>
#include <unordered_map>
#include <variant>

#include "lcl/core/key.hpp"
#include "lcl/core/manifold.hpp"

namespace lcl {

using Vector1 = Eigen::Matrix<double, 1, 1>;

/// Every type a variable may have.
using Value = std::variant<SE3, SO3, Vector1, Vector2, Vector3, Vector6>;

/// Tangent dimension of a value (6 for SE3, 3 for SO3, N for a vector).
int tangentDim(const Value& value);
/// `value ⊕ delta`; `delta` must have tangentDim(value) entries.
Value retract(const Value& value, const Eigen::Ref<const VectorX>& delta);
/// `y ⊖ x` for two values of the same type; throws TypeMismatch otherwise.
VectorX localCoordinates(const Value& x, const Value& y);
/// Whether every number of `value` is finite.
bool isFinite(const Value& value);
/// Name of the type held, for messages ("SE3", "Vector3", ...).
const char* typeName(const Value& value);
/// Name of the variable type T (one of Value's), for messages.
template <class T>
const char* typeNameOf();
/// The Value of a column vector of 1, 2, 3 or 6 entries (Vector1 ... Vector6); throws
/// InvalidArgument for another size.
Value vectorValue(const Eigen::Ref<const VectorX>& vector);

class Values {
 public:
  Values() = default;

  /// Throws DuplicateKey if `key` exists, NumericalError if the value is not finite.
  void insert(Key key, const Value& value);
  /// Replaces an existing value of the same type; throws KeyNotFound / TypeMismatch.
  void update(Key key, const Value& value);
  /// Inserts or replaces, whatever was there.
  void insertOrAssign(Key key, const Value& value);
  /// The same for an Eigen column-vector expression (`2 * v`, `v.head<3>()`, a VectorXd of 1, 2,
  /// 3 or 6 entries): stored as the vector type of its size (vectorValue).
  template <class Derived>
  void insert(Key key, const Eigen::MatrixBase<Derived>& vector) {
    insert(key, vectorValue(vector));
  }
  template <class Derived>
  void update(Key key, const Eigen::MatrixBase<Derived>& vector) {
    update(key, vectorValue(vector));
  }
  template <class Derived>
  void insertOrAssign(Key key, const Eigen::MatrixBase<Derived>& vector) {
    insertOrAssign(key, vectorValue(vector));
  }
  /// Removes `key`; throws KeyNotFound.
  void erase(Key key);

  bool exists(Key key) const { return values_.count(key) > 0; }
  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }

  /// The value of `key` as a T; throws KeyNotFound or TypeMismatch.
  template <class T>
  const T& at(Key key) const {
    const T* value = std::get_if<T>(&valueAt(key));
    if (!value) throwTypeMismatch(key, typeNameOf<T>());
    return *value;
  }
  /// The value of `key` whatever its type; throws KeyNotFound.
  const Value& valueAt(Key key) const;

  /// All keys in increasing order.
  KeyVector keys() const;
  /// Sum of the tangent dimensions of all values.
  std::size_t dim() const;

  /// (key, value) pairs in no particular order (a hash map); iterate keys() for key order.
  auto begin() const { return values_.begin(); }
  auto end() const { return values_.end(); }

 private:
  [[noreturn]] void throwTypeMismatch(Key key, const char* wanted) const;

  std::unordered_map<Key, Value> values_;
};

}  // namespace lcl
