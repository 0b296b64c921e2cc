// Lie-group properties of SO3 and SE3 at the hard poses (identity, 1e-8 rad, near pi, 100 m /
// > 1 rad) and at 200 seeded random points each, through the generic checks of
// lcl/testing/lie_group_testing.hpp.
#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "lcl/testing/factor_testing.hpp"

namespace {

using lcl::SE3;
using lcl::SO3;
using lcl::Vector3;
using lcl::Vector6;
using lcl::testing::TangentOf;

constexpr int kRandomTrials = 200;
constexpr double kJacobianTol = 1e-6;
constexpr double kExactTol = 1e-9;

// What the typed suite needs per group: its version of a pose, a random element, a random
// tangent vector whose rotation angle stays below pi.
template <class G>
struct GroupSampler;

template <>
struct GroupSampler<SO3> {
  static SO3 fromPose(const SE3& T) { return T.rotation(); }
  static SO3 random(std::mt19937& rng) { return lcl::testing::randomRotation(rng, 3.1); }
  static Vector3 randomTangent(std::mt19937& rng) {
    return lcl::testing::randomRotation(rng, 3.1).Log();
  }
};

template <>
struct GroupSampler<SE3> {
  static SE3 fromPose(const SE3& T) { return T; }
  static SE3 random(std::mt19937& rng) { return lcl::testing::randomPose(rng, 50.0, 3.1); }
  static Vector6 randomTangent(std::mt19937& rng) {
    Vector6 xi;
    xi << lcl::testing::randomRotation(rng, 3.1).Log(), lcl::testing::randomVector<3>(rng, 50.0);
    return xi;
  }
};

template <class G>
class LieGroupTest : public ::testing::Test {
 protected:
  using Sampler = GroupSampler<G>;

  // Runs every property at x, with a random partner y, tangent xi and point p.
  void checkAll(const G& x, std::mt19937& rng, const std::string& where) {
    SCOPED_TRACE(where);
    const G y = Sampler::random(rng);
    const TangentOf<G> xi = Sampler::randomTangent(rng);
    const Vector3 p = lcl::testing::randomVector<3>(rng, 20.0);
    EXPECT_TRUE(lcl::testing::checkLogExp(x, kExactTol));
    EXPECT_TRUE(lcl::testing::checkExpLog<G>(x.Log(), kExactTol));
    EXPECT_TRUE(lcl::testing::checkExpLog<G>(xi, kExactTol));
    EXPECT_TRUE(lcl::testing::checkAdjoint(x, xi, kExactTol));
    EXPECT_TRUE(lcl::testing::checkRightJacobianInverse<G>(x.Log(), kExactTol));
    EXPECT_TRUE(lcl::testing::checkRightJacobianInverse<G>(xi, kExactTol));
    EXPECT_TRUE(lcl::testing::checkJacobians(x, y, p, kJacobianTol));
    EXPECT_TRUE(lcl::testing::checkJacobians(y, x, p, kJacobianTol));
  }
};

using Groups = ::testing::Types<SO3, SE3>;
TYPED_TEST_SUITE(LieGroupTest, Groups);

TYPED_TEST(LieGroupTest, HardPoses) {
  std::mt19937 rng(7);
  for (const auto& hard : lcl::testing::hardPoses()) {
    this->checkAll(GroupSampler<TypeParam>::fromPose(hard.T), rng, hard.name);
  }
}

TYPED_TEST(LieGroupTest, RandomPoints) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    this->checkAll(GroupSampler<TypeParam>::random(rng), rng, "trial " + std::to_string(trial));
  }
}

TYPED_TEST(LieGroupTest, RandomNearPi) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const double margin = std::pow(10.0, -3.0 - 3.0 * trial / kRandomTrials);  // 1e-3 .. 1e-6
    const SE3 T(lcl::testing::nearPiRotation(rng, margin), lcl::testing::randomVector<3>(rng, 5));
    this->checkAll(GroupSampler<TypeParam>::fromPose(T), rng, "trial " + std::to_string(trial));
  }
}

// Below 1e-2 rad SE3's Jr^-1 is a series of its own (se3.cpp); these exercise it with
// translations up to 100 m.
TYPED_TEST(LieGroupTest, RandomSmallRotations) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const double angle = std::pow(10.0, -2.0 - 6.0 * trial / kRandomTrials);  // 1e-2 .. 1e-8
    const SE3 T(lcl::testing::randomRotation(rng, angle), lcl::testing::randomVector<3>(rng, 100));
    this->checkAll(GroupSampler<TypeParam>::fromPose(T), rng, "trial " + std::to_string(trial));
  }
}

// Jr^-1(xi) = sum_n B_n ad(xi)^n / n! (B_1 = +1/2) summed to n = 16 in long double: a
// reference independent of se3.cpp's closed form and of its series.
lcl::Matrix6 rightJacobianInverseReference(const Vector6& xi) {
  using Matrix6L = Eigen::Matrix<long double, 6, 6>;
  const auto hat = [](const Vector3& w) {
    Eigen::Matrix<long double, 3, 3> W;
    W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    return W;
  };
  Matrix6L ad = Matrix6L::Zero();
  ad.topLeftCorner<3, 3>() = ad.bottomRightCorner<3, 3>() = hat(xi.head<3>());
  ad.bottomLeftCorner<3, 3>() = hat(xi.tail<3>());
  // B_n / n! for n = 0..16 (odd n > 1 vanish).
  const long double coefficients[17] = {1.0L,
                                        0.5L,
                                        1.0L / 12,
                                        0,
                                        -1.0L / 720,
                                        0,
                                        1.0L / 30240,
                                        0,
                                        -1.0L / 1209600,
                                        0,
                                        1.0L / 47900160,
                                        0,
                                        -691.0L / 1307674368000.0L,
                                        0,
                                        1.0L / 74724249600.0L,
                                        0,
                                        -3617.0L / 10670622842880000.0L};
  Matrix6L power = Matrix6L::Identity(), sum = Matrix6L::Zero();
  for (const long double c : coefficients) {
    sum += c * power;
    power = power * ad;
  }
  return sum.cast<double>();
}

TEST(SE3Test, RightJacobianInverseMatchesItsSeriesAtSmallAngles) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const double angle = 0.99e-2 * std::pow(10.0, -8.0 * trial / 100);  // the series' range
    Vector6 xi;
    xi << angle * lcl::testing::randomVector<3>(rng, 1.0).normalized(),
        lcl::testing::randomVector<3>(rng, 100.0);
    EXPECT_TRUE(lcl::testing::matricesNear(SE3::rightJacobianInverse(xi),
                                           rightJacobianInverseReference(xi), 1e-14,
                                           "Jr^-1 against its long-double series"))
        << "angle " << angle;
  }
  // Where the series hands over to the closed form, the two agree to the closed form's own
  // cancellation error (its 1 - cos and theta - sin terms: up to 1.6e-10 with |v| = 100 m,
  // against the reference too).
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 axis = lcl::testing::randomVector<3>(rng, 1.0).normalized();
    const Vector3 v = lcl::testing::randomVector<3>(rng, 100.0);
    Vector6 below, above;
    below << (1e-2 * (1 - 1e-12)) * axis, v;
    above << (1e-2 * (1 + 1e-12)) * axis, v;
    EXPECT_TRUE(lcl::testing::matricesNear(SE3::rightJacobianInverse(below),
                                           SE3::rightJacobianInverse(above), 1e-9,
                                           "Jr^-1 either side of 1e-2 rad"));
  }
}

TYPED_TEST(LieGroupTest, IdentityHasZeroLogAndIdentityJacobians) {
  using G = TypeParam;
  using Jac = lcl::testing::JacobianOf<G>;
  Jac J;
  EXPECT_EQ(G().Log(&J), TangentOf<G>::Zero());
  EXPECT_TRUE(J.isApprox(Jac::Identity()));
  G::Exp(TangentOf<G>::Zero(), &J);
  EXPECT_TRUE(J.isApprox(Jac::Identity()));
}

TEST(SO3Test, ExpMatchesAngleAxis) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const Vector3 omega = GroupSampler<SO3>::randomTangent(rng);
    const Eigen::AngleAxisd aa(omega.norm(), omega.normalized());
    EXPECT_TRUE(SO3::Exp(omega).matrix().isApprox(aa.toRotationMatrix(), 1e-12));
  }
}

TEST(SO3Test, LogAtExactlyPiRoundTrips) {
  const std::vector<Vector3> axes = {Vector3::UnitX(), Vector3::UnitY(),
                                     Vector3(1, -1, 2).normalized()};
  for (const Vector3& axis : axes) {
    const SO3 R = SO3::Exp(lcl::kPi * axis);
    const Vector3 omega = R.Log();
    EXPECT_NEAR(omega.norm(), lcl::kPi, 1e-12);
    EXPECT_NEAR(std::abs(omega.normalized().dot(axis)), 1.0, 1e-12);
    EXPECT_TRUE(lcl::testing::checkLogExp(R, 1e-12));
  }
}

TEST(SO3Test, FromMatrixProjectsOntoTheGroup) {
  const SO3 R = SO3::Exp(Vector3(0.3, -0.2, 0.9));
  Eigen::Matrix3d noisy = R.matrix();
  noisy(0, 1) += 1e-4;
  EXPECT_TRUE(SO3::fromMatrix(noisy).isApprox(R, 1e-3));
  EXPECT_THROW(SO3::fromMatrix(Eigen::Matrix3d::Constant(NAN)), lcl::NumericalError);
  EXPECT_THROW(SO3(Eigen::Quaterniond(0, 0, 0, 0)), lcl::NumericalError);
}

// SE3::Exp must be the true matrix exponential of [[hat(omega), v], [0, 0]] (not SO3 x R3).
TEST(SE3Test, ExpMatchesMatrixExponential) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const Vector6 xi = GroupSampler<SE3>::randomTangent(rng);
    Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
    X.topLeftCorner<3, 3>() = SO3::hat(xi.head<3>());
    X.topRightCorner<3, 1>() = xi.tail<3>();
    const Eigen::Matrix4d expected = X.exp();
    EXPECT_TRUE(SE3::Exp(xi).matrix().isApprox(expected, 1e-10)) << "xi " << xi.transpose();
  }
}

TEST(SE3Test, ActAndMatrixAgree) {
  std::mt19937 rng(9);
  const SE3 T = lcl::testing::randomPose(rng, 100.0, 3.0);
  const Vector3 p(1.0, -2.0, 3.0);
  EXPECT_TRUE((T * p).isApprox((T.matrix() * p.homogeneous()).head<3>(), 1e-12));
  EXPECT_TRUE(SE3::fromMatrix(T.matrix()).isApprox(T, 1e-12));
  EXPECT_TRUE((T * T.inverse()).isApprox(SE3(), 1e-12));
}

}  // namespace

namespace {

// The generic checks must be able to fail.
TEST(LieGroupCheckTest, ChecksRejectWrongAnswers) {
  const lcl::MatrixX A = lcl::MatrixX::Identity(3, 3);
  EXPECT_TRUE(lcl::testing::matricesNear(A, A, 1e-9, "same"));
  EXPECT_FALSE(lcl::testing::matricesNear(A, 1.001 * A, 1e-6, "scaled"));
  EXPECT_FALSE(lcl::testing::matricesNear(A, lcl::MatrixX::Identity(3, 4), 1e-6, "shape"));
  const SE3 T(SO3::Exp(Vector3(0.1, 0.2, 0.3)), Vector3(1, 2, 3));
  EXPECT_FALSE(lcl::testing::groupsNear(T, T * SE3::Exp(1e-6 * Vector6::Ones()), 1e-9, "moved"));
  // Differencing the Log across the pi wrap gives a wrong derivative; checkJacobians avoids it.
  const SO3 R = SO3::Exp((lcl::kPi - 1e-7) * Vector3::UnitZ());
  const lcl::MatrixX wrapped =
      lcl::testing::numericalDerivative<3>([](const SO3& x) { return x.Log(); }, R, 1e-6);
  lcl::Matrix3 J;
  R.Log(&J);
  EXPECT_FALSE(lcl::testing::matricesNear(J, wrapped, 1e-3, "across the wrap"));
  EXPECT_TRUE(lcl::testing::checkJacobians(R, SO3(), Vector3(1, 2, 3), 1e-6));
}

}  // namespace
