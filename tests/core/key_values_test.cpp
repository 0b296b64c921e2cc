// Key naming, ordering and hashing; Values insert/update/at errors and retract/local round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <unordered_set>

#include "lcl/core/exceptions.hpp"
#include "lcl/core/values.hpp"
#include "lcl/testing/random_poses.hpp"

namespace {

using lcl::Key;
using lcl::SE3;
using lcl::SO3;
using lcl::Value;
using lcl::Values;
using lcl::Vector3;
using lcl::symbols::L;
using lcl::symbols::X;

TEST(KeyTest, SymbolKeysPrintAsLetterAndIndex) {
  EXPECT_EQ(X(12).toString(), "x12");
  EXPECT_EQ(L(0).toString(), "l0");
  EXPECT_EQ(X(12).symbol(), 'x');
  EXPECT_EQ(X(12).index(), 12u);
  std::ostringstream os;
  os << X(7);
  EXPECT_EQ(os.str(), "x7");
  const std::uint64_t big = (std::uint64_t{1} << 56) - 1;
  EXPECT_EQ(X(big).index(), big);
  EXPECT_EQ(X(big).symbol(), 'x');
  // One more would alias x0.
  try {
    (void)X(big + 1);
    ADD_FAILURE() << "no exception";
  } catch (const lcl::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "Key('x', 72057594037927936): the index does not fit in 56 bits"),
              std::string::npos)
        << e.what();
  }
  static_assert(X(5).index() == 5, "symbol keys stay constexpr");
}

TEST(KeyTest, PlainKeysPrintAsTheirNumber) {
  EXPECT_EQ(Key(42).toString(), "42");
  EXPECT_EQ(Key(42).symbol(), 0);
  EXPECT_EQ(Key().toString(), "0");
  EXPECT_NE(Key(12), X(12));
}

TEST(KeyTest, OrderingGroupsBySymbolThenIndex) {
  EXPECT_LT(X(1), X(2));
  EXPECT_LT(Key(1000000), L(0));  // plain keys sort before symbols
  EXPECT_LT(L(999), X(0));        // 'l' < 'x'
  EXPECT_EQ(X(3), Key('x', 3));
}

TEST(KeyTest, HashSpreadsConsecutiveKeys) {
  std::unordered_set<std::size_t> hashes;
  std::unordered_set<std::size_t> low_bits;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    hashes.insert(std::hash<Key>()(X(i)));
    low_bits.insert(std::hash<Key>()(X(i)) & 0xff);
  }
  EXPECT_EQ(hashes.size(), 1000u);
  EXPECT_GT(low_bits.size(), 200u);  // 1000 keys into 256 buckets: nearly all used
  EXPECT_EQ(std::hash<Key>()(X(5)), std::hash<Key>()(Key('x', 5)));
}

TEST(ValuesTest, InsertAtAndErrors) {
  Values values;
  const SE3 T(SO3::Exp(Vector3(0.1, 0.2, 0.3)), Vector3(1, 2, 3));
  values.insert(X(1), T);
  values.insert(L(1), Vector3(4, 5, 6));
  EXPECT_EQ(values.size(), 2u);
  EXPECT_EQ(values.dim(), 9u);
  EXPECT_TRUE(values.at<SE3>(X(1)).isApprox(T, 0.0));
  EXPECT_EQ(values.at<Vector3>(L(1)), Vector3(4, 5, 6));
  EXPECT_THROW(values.at<SE3>(X(2)), lcl::KeyNotFound);
  EXPECT_THROW(values.at<SO3>(X(1)), lcl::TypeMismatch);
  EXPECT_THROW(values.insert(X(1), SE3()), lcl::DuplicateKey);
  EXPECT_THROW(values.insert(X(3), Vector3(NAN, 0, 0)), lcl::NumericalError);
  EXPECT_THROW(values.insert(X(3), SE3(SO3(), Vector3(0, INFINITY, 0))), lcl::NumericalError);
  EXPECT_FALSE(values.exists(X(3)));
  EXPECT_EQ(values.keys(), (lcl::KeyVector{L(1), X(1)}));
}

TEST(ValuesTest, MessagesNameTheKey) {
  Values values;
  values.insert(X(12), SE3());
  try {
    values.at<Vector3>(X(12));
    FAIL() << "expected TypeMismatch";
  } catch (const lcl::TypeMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("x12"), std::string::npos) << e.what();
    // Both types by their names here, not the compiler's mangled ones.
    EXPECT_NE(std::string(e.what()).find("holds a SE3, read as a Vector3"), std::string::npos)
        << e.what();
  }
  try {
    values.at<SE3>(X(13));
    FAIL() << "expected KeyNotFound";
  } catch (const lcl::KeyNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("x13"), std::string::npos) << e.what();
  }
}

TEST(ValuesTest, UpdateEraseInsertOrAssign) {
  Values values;
  values.insert(X(1), SE3());
  values.update(X(1), SE3(SO3(), Vector3(1, 0, 0)));
  EXPECT_EQ(values.at<SE3>(X(1)).translation(), Vector3(1, 0, 0));
  EXPECT_THROW(values.update(X(2), SE3()), lcl::KeyNotFound);
  EXPECT_THROW(values.update(X(1), Vector3(Vector3::Zero())), lcl::TypeMismatch);
  EXPECT_THROW(values.update(X(1), SE3(SO3(), Vector3(NAN, 0, 0))), lcl::NumericalError);
  values.insertOrAssign(X(1), Vector3(1, 1, 1));  // replaces whatever type was there
  EXPECT_EQ(values.at<Vector3>(X(1)), Vector3(1, 1, 1));
  EXPECT_THROW(values.insertOrAssign(X(1), Vector3(NAN, 1, 1)), lcl::NumericalError);
  values.erase(X(1));
  EXPECT_TRUE(values.empty());
  EXPECT_THROW(values.erase(X(1)), lcl::KeyNotFound);
}

// As with Eigen everywhere else: an expression or a dynamic-size vector goes in as the vector
// type of its size.
TEST(ValuesTest, EigenExpressionsAreStoredAsTheirVectorType) {
  Values values;
  const Vector3 v(1, 2, 3);
  values.insert(L(1), 2.0 * v);
  EXPECT_EQ(values.at<Vector3>(L(1)), Vector3(2, 4, 6));
  const lcl::Vector6 six = lcl::Vector6::LinSpaced(1, 6);
  values.insert(L(2), six.head<2>());
  EXPECT_EQ(values.at<lcl::Vector2>(L(2)), lcl::Vector2(1, 2));
  values.insert(L(3), Eigen::VectorXd::Constant(6, 0.5));
  EXPECT_EQ(values.at<lcl::Vector6>(L(3)), lcl::Vector6::Constant(0.5));
  values.insert(L(4), Eigen::VectorXd::Constant(1, 7.0));
  EXPECT_EQ(values.at<lcl::Vector1>(L(4))(0), 7.0);
  values.update(L(1), v + v);
  EXPECT_EQ(values.at<Vector3>(L(1)), Vector3(2, 4, 6));
  EXPECT_THROW(values.update(L(1), six.head<2>()), lcl::TypeMismatch);
  values.insertOrAssign(L(1), six.tail<3>());
  EXPECT_EQ(values.at<Vector3>(L(1)), Vector3(4, 5, 6));
  EXPECT_THROW(values.insert(L(5), Eigen::VectorXd::Zero(4)), lcl::InvalidArgument);
  EXPECT_THROW(values.insert(L(1), 3.0 * v), lcl::DuplicateKey);
  EXPECT_THROW(values.insert(L(6), v * NAN), lcl::NumericalError);
  EXPECT_FALSE(values.exists(L(5)));
  EXPECT_FALSE(values.exists(L(6)));
}

// retract(x, local(x, y)) == y and local(x, retract(x, d)) == d for every Value type.
TEST(ValuesTest, RetractLocalRoundTripForEveryType) {
  std::mt19937 rng(1);
  const auto pose = [&] { return lcl::testing::randomPose(rng, 20.0, 2.5); };
  const auto rotation = [&] { return lcl::testing::randomRotation(rng, 2.5); };
  const std::vector<std::pair<Value, Value>> pairs = {
      {Value(pose()), Value(pose())},
      {Value(rotation()), Value(rotation())},
      {lcl::Vector1(2.0), lcl::Vector1(-3.0)},
      {lcl::Vector2(1.0, 2.0), lcl::Vector2(-1.0, 5.0)},
      {Vector3(1, 2, 3), Vector3(-4, 5, 0.5)},
      {lcl::Vector6(lcl::Vector6::Constant(1.0)),
       lcl::Vector6(lcl::Vector6::LinSpaced(-2.0, 3.0))}};
  for (const auto& [x, y] : pairs) {
    SCOPED_TRACE(lcl::typeName(x));
    const lcl::VectorX d = lcl::localCoordinates(x, y);
    ASSERT_EQ(d.size(), lcl::tangentDim(x));
    const lcl::VectorX back = lcl::localCoordinates(y, lcl::retract(x, d));
    EXPECT_LT(back.norm(), 1e-9);
    const lcl::VectorX small = 0.1 * lcl::VectorX::Ones(d.size());
    EXPECT_TRUE(lcl::localCoordinates(x, lcl::retract(x, small)).isApprox(small, 1e-9));
    EXPECT_THROW(lcl::retract(x, lcl::VectorX::Zero(d.size() + 1)), lcl::InvalidArgument);
  }
  EXPECT_THROW(lcl::localCoordinates(Value(SE3()), Value(SO3())), lcl::TypeMismatch);
  EXPECT_EQ(lcl::tangentDim(Value(SE3())), 6);
  EXPECT_EQ(lcl::tangentDim(Value(SO3())), 3);
  EXPECT_STREQ(lcl::typeName(Value(Vector3(1, 2, 3))), "Vector3");
}

// The retract of a pose is the right perturbation T * Exp(d) (conventions.hpp).
TEST(ValuesTest, PoseRetractIsRightPerturbation) {
  const SE3 T(SO3::Exp(Vector3(0.5, -0.1, 1.0)), Vector3(10, 0, -3));
  lcl::Vector6 d;
  d << 0.1, 0.2, -0.3, 1.0, 0.0, 2.0;
  const SE3 expected = T * SE3::Exp(d);
  EXPECT_TRUE(std::get<SE3>(lcl::retract(Value(T), d)).isApprox(expected, 1e-12));
}

}  // namespace
