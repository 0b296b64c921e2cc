#pragma once
/// @file random_poses.hpp
/// Seeded random rotations, poses and tangent vectors, and the standard list of "hard" poses
/// every Lie-group and factor test runs through: identity, 1e-8 rad, angles on both sides of
/// the small-angle series switch (1e-2 rad), rotations 1e-6..1e-3 rad short of pi about
/// several axes, and a large pose (100 m, > 1 rad).
///
/// Every generator takes the caller's `std::mt19937`, so a test is reproducible from its seed.
/// Near pi, `Log` wraps (an angle pi + d comes back as pi - d about the opposite axis): a central
/// difference of step h around a rotation of angle pi - m is only meaningful if h < m. Use
/// `piMargin` to pick the step (lie_group_testing.hpp does so for the Log Jacobian).

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl {
namespace testing {

/// Uniform on the unit sphere.
inline Vector3 randomUnitVector(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector3 v;
  do {
    v = Vector3(normal(rng), normal(rng), normal(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

/// A rotation about a uniform random axis by an angle uniform in [0, max_angle] (rad).
inline SO3 randomRotation(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> angle(0.0, max_angle);
  return SO3::Exp(angle(rng) * randomUnitVector(rng));
}

/// A pose with translation uniform in the cube [-max_translation, max_translation]^3 (m) and a
/// rotation as randomRotation(rng, max_angle) (rad).
inline SE3 randomPose(std::mt19937& rng, double max_translation, double max_angle) {
  std::uniform_real_distribution<double> coordinate(-max_translation, max_translation);
  const SO3 R = randomRotation(rng, max_angle);
  return SE3(R, Vector3(coordinate(rng), coordinate(rng), coordinate(rng)));
}

/// A rotation of angle `pi - distance_from_pi` (rad) about a uniform random axis.
inline SO3 nearPiRotation(std::mt19937& rng, double distance_from_pi) {
  return SO3::Exp((kPi - distance_from_pi) * randomUnitVector(rng));
}

/// A uniform random vector in the cube [-max_abs, max_abs]^N.
template <int N>
Eigen::Matrix<double, N, 1> randomVector(std::mt19937& rng, double max_abs) {
  std::uniform_real_distribution<double> coordinate(-max_abs, max_abs);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = coordinate(rng);
  return v;
}

/// Rotation angle (rad, in [0, pi]) of a rotation or of the rotation part of a pose.
inline double rotationAngle(const SO3& R) { return R.angle(); }
inline double rotationAngle(const SE3& T) { return T.rotation().angle(); }

/// How far the rotation angle is from pi (rad): the largest step a central difference of Log
/// may take without wrapping.
template <class G>
double piMargin(const G& x) {
  return kPi - rotationAngle(x);
}

/// A named test pose; the name goes into failure messages.
struct HardPose {
  std::string name;
  SE3 T;
};

/// The deliberately awkward poses (see the file comment). Near-pi rotations keep a margin of
/// at least 1e-6 rad to pi; a numerical derivative of a Log at one of them must use a step
/// below `piMargin` (e.g. `std::min(1e-6, piMargin(T) / 4)`).
inline std::vector<HardPose> hardPoses() {
  std::vector<HardPose> poses;
  poses.push_back({"identity", SE3()});
  const Vector3 oblique = Vector3(1.0, 2.0, 3.0).normalized();
  poses.push_back({"rot_1e-8", SE3(SO3::Exp(1e-8 * oblique), Vector3::Zero())});
  poses.push_back({"rot_1e-8_t_1m", SE3(SO3::Exp(1e-8 * oblique), Vector3(0.6, -0.8, 0.0))});
  const std::vector<std::pair<std::string, Vector3>> axes = {
      {"x", Vector3::UnitX()},
      {"y", Vector3::UnitY()},
      {"z", Vector3::UnitZ()},
      {"xyz", Vector3(1.0, 1.0, 1.0).normalized()},
      {"oblique", Vector3(0.3, -0.8, 0.5).normalized()}};
  // Both sides of the small-angle switch of the Lie-group series (1e-2 rad in so3.cpp and
  // se3.cpp), and inside the series, with 100 m translations so that coupling terms count.
  for (const double angle : {1e-2 - 1e-9, 1e-2 + 1e-9, 5e-3, 1e-4}) {
    char name[48];
    std::snprintf(name, sizeof name, "rot_%.10g_t_100m", angle);  // both sides apart
    poses.push_back({name, SE3(SO3::Exp(angle * oblique), Vector3(100.0, -60.0, 30.0))});
  }
  for (const double margin : {1e-3, 1e-4, 1e-5, 1e-6}) {
    for (const auto& [axis_name, axis] : axes) {
      const SO3 R = SO3::Exp((kPi - margin) * axis);
      poses.push_back({"pi_minus_" + std::to_string(margin) + "_" + axis_name,
                       SE3(R, Vector3(1.0, -2.0, 0.5))});
    }
  }
  poses.push_back({"large_100m_2.5rad", SE3(SO3::Exp(2.5 * Vector3(-0.2, 0.9, 0.4).normalized()),
                                            Vector3(100.0, -40.0, 15.0))});
  poses.push_back({"large_100m_1.2rad", SE3(SO3::Exp(1.2 * Vector3(0.7, 0.1, -0.7).normalized()),
                                            Vector3(-3.0, 100.0, -60.0))});
  return poses;
}

}  // namespace testing
}  // namespace lcl
