#include "lcl/core/values.hpp"

#include <algorithm>
#include <string>
#include <type_traits>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace {

template <class T>
struct TypeName;
template <>
struct TypeName<SE3> {
  static constexpr const char* value = "SE3";
};
template <>
struct TypeName<SO3> {
  static constexpr const char* value = "SO3";
};
template <>
struct TypeName<Vector1> {
  static constexpr const char* value = "Vector1";
};
template <>
struct TypeName<Vector2> {
  static constexpr const char* value = "Vector2";
};
template <>
struct TypeName<Vector3> {
  static constexpr const char* value = "Vector3";
};
template <>
struct TypeName<Vector6> {
  static constexpr const char* value = "Vector6";
};

}  // namespace

bool isFinite(const Value& value) {
  return std::visit(
      [](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, SE3>) {
          return x.translation().allFinite() && x.quaternion().coeffs().allFinite();
        } else if constexpr (std::is_same_v<T, SO3>) {
          return x.quaternion().coeffs().allFinite();
        } else {
          return x.allFinite();
        }
      },
      value);
}

int tangentDim(const Value& value) {
  return std::visit([](const auto& x) { return Manifold<std::decay_t<decltype(x)>>::kDim; }, value);
}

template <class T>
const char* typeNameOf() {
  return TypeName<T>::value;
}
template const char* typeNameOf<SE3>();
template const char* typeNameOf<SO3>();
template const char* typeNameOf<Vector1>();
template const char* typeNameOf<Vector2>();
template const char* typeNameOf<Vector3>();
template const char* typeNameOf<Vector6>();

const char* typeName(const Value& value) {
  return std::visit([](const auto& x) { return TypeName<std::decay_t<decltype(x)>>::value; },
                    value);
}

Value retract(const Value& value, const Eigen::Ref<const VectorX>& delta) {
  if (delta.size() != tangentDim(value)) {
    throw InvalidArgument(std::string("retract: a ") + typeName(value) + " takes a delta of " +
                          std::to_string(tangentDim(value)) + " entries, got " +
                          std::to_string(delta.size()));
  }
  return std::visit(
      [&](const auto& x) -> Value {
        using M = Manifold<std::decay_t<decltype(x)>>;
        return M::retract(x, typename M::Tangent(delta));
      },
      value);
}

VectorX localCoordinates(const Value& x, const Value& y) {
  if (x.index() != y.index()) {
    throw TypeMismatch(std::string("localCoordinates between a ") + typeName(x) + " and a " +
                       typeName(y));
  }
  return std::visit(
      [&](const auto& a) -> VectorX {
        using T = std::decay_t<decltype(a)>;
        return Manifold<T>::local(a, std::get<T>(y));
      },
      x);
}

Value vectorValue(const Eigen::Ref<const VectorX>& vector) {
  switch (vector.size()) {
    case 1:
      return Vector1(vector);
    case 2:
      return Vector2(vector);
    case 3:
      return Vector3(vector);
    case 6:
      return Vector6(vector);
    default:
      throw InvalidArgument("a vector value has 1, 2, 3 or 6 entries, got " +
                            std::to_string(vector.size()));
  }
}

void Values::insert(Key key, const Value& value) {
  if (!isFinite(value)) {
    throw NumericalError("Values::insert: value of " + key.toString() + " is not finite");
  }
  if (!values_.emplace(key, value).second) {
    throw DuplicateKey("Values::insert: " + key.toString() + " already has a value");
  }
}

void Values::update(Key key, const Value& value) {
  auto it = values_.find(key);
  if (it == values_.end()) {
    throw KeyNotFound("Values::update: " + key.toString() + " has no value");
  }
  if (it->second.index() != value.index()) {
    throw TypeMismatch("Values::update: " + key.toString() + " holds a " + typeName(it->second) +
                       ", not a " + typeName(value));
  }
  if (!isFinite(value)) {
    throw NumericalError("Values::update: value of " + key.toString() + " is not finite");
  }
  it->second = value;
}

void Values::insertOrAssign(Key key, const Value& value) {
  if (!isFinite(value)) {
    throw NumericalError("Values::insertOrAssign: value of " + key.toString() + " is not finite");
  }
  values_.insert_or_assign(key, value);
}

void Values::erase(Key key) {
  if (values_.erase(key) == 0) {
    throw KeyNotFound("Values::erase: " + key.toString() + " has no value");
  }
}

const Value& Values::valueAt(Key key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw KeyNotFound("no value for variable " + key.toString());
  return it->second;
}

KeyVector Values::keys() const {
  KeyVector keys;
  keys.reserve(values_.size());
  for (const auto& [key, value] : values_) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::size_t Values::dim() const {
  std::size_t total = 0;
  for (const auto& [key, value] : values_) total += static_cast<std::size_t>(tangentDim(value));
  return total;
}

void Values::throwTypeMismatch(Key key, const char* wanted) const {
  throw TypeMismatch("variable " + key.toString() + " holds a " + typeName(valueAt(key)) +
                     ", read as a " + wanted);
}

}  // namespace lcl
