#pragma once
// Small graphs shared by the backend tests: a tiny g2o reader (the io module owns the real
// one) and synthetic pose graphs with known structure.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lcl/backend/factor_graph.hpp"
#include "lcl/core/exceptions.hpp"
#include "lcl/core/robust_kernel.hpp"
#include "lcl/factors/between_factor.hpp"
#include "lcl/factors/prior_factor.hpp"

namespace lcl::backend::test {

struct TestProblem {
  FactorGraph graph;
  Values initial;
};

/// g2o's 6x6 information (upper triangle, [t; r] order) in lcl's [omega; v] order.
inline Matrix6 informationFromG2o(const double* upper) {
  Matrix6 I_g2o;
  int k = 0;
  for (int r = 0; r < 6; ++r) {
    for (int c = r; c < 6; ++c) I_g2o(r, c) = I_g2o(c, r) = upper[k++];
  }
  Eigen::PermutationMatrix<6> P;
  P.indices() << 3, 4, 5, 0, 1, 2;  // g2o index i goes to lcl index P(i)
  return P * I_g2o * P.transpose();
}

/// Reads VERTEX_SE3:QUAT / EDGE_SE3:QUAT into plain keys, and anchors the first vertex with a
/// PriorFactor at its initial value (sigmas 1e-3). Returns false if the file cannot be opened.
inline bool readG2o(const std::string& path, TestProblem& problem) {
  std::ifstream file(path);
  if (!file) return false;
  std::string line;
  bool anchored = false;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "VERTEX_SE3:QUAT") {
      std::uint64_t id;
      double x, y, z, qx, qy, qz, qw;
      in >> id >> x >> y >> z >> qx >> qy >> qz >> qw;
      const SE3 T(Eigen::Quaterniond(qw, qx, qy, qz), Vector3(x, y, z));
      problem.initial.insert(Key(id), T);
      if (!anchored) {
        problem.graph.emplace<PriorFactor>(Key(id), T, NoiseModel::Isotropic(6, 1e-3));
        anchored = true;
      }
    } else if (tag == "EDGE_SE3:QUAT") {
      std::uint64_t i, j;
      double x, y, z, qx, qy, qz, qw, upper[21];
      in >> i >> j >> x >> y >> z >> qx >> qy >> qz >> qw;
      for (double& u : upper) in >> u;
      const SE3 T_i_j(Eigen::Quaterniond(qw, qx, qy, qz), Vector3(x, y, z));
      problem.graph.emplace<BetweenFactor>(Key(i), Key(j), T_i_j,
                                           NoiseModel::FromInformation(informationFromG2o(upper)));
    }
  }
  return true;
}

inline Vector6 randomTangent(std::mt19937& rng, double sigma_rot, double sigma_trans) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector6 xi;
  for (int k = 0; k < 3; ++k) xi[k] = sigma_rot * n(rng);
  for (int k = 3; k < 6; ++k) xi[k] = sigma_trans * n(rng);
  return xi;
}

/// Ground-truth poses on a circle of `n` poses, odometry plus one loop closure, measurements
/// perturbed by `noise` (rad / m), initial values from chained noisy odometry. A prior on x0
/// unless `with_prior` is false. The loop closure carries `loop_kernel` if given.
inline TestProblem noisyLoop(int n, double noise, bool with_prior = true,
                             RobustKernelPtr loop_kernel = nullptr, unsigned seed = 1) {
  using symbols::X;
  std::mt19937 rng(seed);
  TestProblem p;
  std::vector<SE3> truth;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    truth.emplace_back(SO3::Exp(Vector3(0.1 * std::sin(a), 0.0, a)),
                       Vector3(5.0 * std::cos(a), 5.0 * std::sin(a), 0.3 * std::sin(2 * a)));
  }
  const NoiseModel odometry_noise =
      NoiseModel::Diagonal((VectorX(6) << 0.01, 0.01, 0.01, 0.05, 0.05, 0.05).finished());
  if (with_prior) p.graph.emplace<PriorFactor>(X(0), truth[0], NoiseModel::Isotropic(6, 1e-3));
  SE3 chained = truth[0];
  p.initial.insert(X(0), chained);
  for (int k = 0; k + 1 < n; ++k) {
    const SE3 T_k_k1 = truth[k].between(truth[k + 1]).retract(randomTangent(rng, noise, noise));
    p.graph.emplace<BetweenFactor>(X(k), X(k + 1), T_k_k1, odometry_noise);
    chained = chained * T_k_k1;
    p.initial.insert(X(k + 1), chained);
  }
  const SE3 T_loop = truth[n - 1].between(truth[0]).retract(randomTangent(rng, noise, noise));
  NoiseModel loop_noise = odometry_noise;
  if (loop_kernel) loop_noise = loop_noise.withKernel(loop_kernel);
  p.graph.emplace<BetweenFactor>(X(n - 1), X(0), T_loop, loop_noise);
  return p;
}

/// The noisy loop plus a wrong loop closure (2 m, 0.5 rad off) under a Cauchy kernel.
inline TestProblem loopWithOutlier() {
  using symbols::X;
  TestProblem p = noisyLoop(12, 0.01, true, nullptr, 3);
  const SE3 wrong = SE3(SO3::Exp(Vector3(0.0, 0.0, 0.5)), Vector3(2.0, 0.0, 0.0));
  const NoiseModel loop_noise =
      NoiseModel::Isotropic(6, 0.05).withKernel(std::make_shared<CauchyKernel>(1.0));
  p.graph.emplace<BetweenFactor>(X(3), X(9), wrong, loop_noise);
  return p;
}

/// An `nx x ny x nz` grid of poses with edges along each axis, noisy measurements.
inline TestProblem grid(int nx, int ny, int nz, double noise, unsigned seed = 2) {
  std::mt19937 rng(seed);
  TestProblem p;
  auto key = [&](int x, int y, int z) {
    return Key(static_cast<std::uint64_t>((z * ny + y) * nx + x));
  };
  auto truth = [&](int x, int y, int z) {
    return SE3(SO3::Exp(Vector3(0.05 * x, -0.03 * y, 0.2 * z)), Vector3(x, y, z));
  };
  const NoiseModel noise_model = NoiseModel::Isotropic(6, 0.05);
  p.graph.emplace<PriorFactor>(key(0, 0, 0), truth(0, 0, 0), NoiseModel::Isotropic(6, 1e-3));
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        p.initial.insert(key(x, y, z), truth(x, y, z).retract(randomTangent(rng, 0.1, 0.3)));
        const int next[3][3] = {{x + 1, y, z}, {x, y + 1, z}, {x, y, z + 1}};
        for (const auto& q : next) {
          if (q[0] >= nx || q[1] >= ny || q[2] >= nz) continue;
          const SE3 T = truth(x, y, z).between(truth(q[0], q[1], q[2]));
          p.graph.emplace<BetweenFactor>(key(x, y, z), key(q[0], q[1], q[2]),
                                         T.retract(randomTangent(rng, noise, noise)), noise_model);
        }
      }
    }
  }
  return p;
}

/// A landmark `p_world` seen from a pose: `r = T_world_body^-1 p_world - p_body` (m). A factor
/// on an SE3 and a Vector3, so that the solvers meet a 3-dimensional variable beside the poses.
class LandmarkFactor final : public BinaryFactor<3, SE3, Vector3> {
 public:
  LandmarkFactor(Key pose, Key landmark, const Vector3& p_body, NoiseModel noise)
      : BinaryFactor(pose, landmark, std::move(noise)), p_body_(p_body) {}
  Residual evaluateError(const SE3& T_world_body, const Vector3& p_world, Jacobian1* J_r_T,
                         Jacobian2* J_r_p) const override {
    const Matrix3 R_body_world = T_world_body.rotation().matrix().transpose();
    const Vector3 q_body = R_body_world * (p_world - T_world_body.translation());
    // (T Exp(xi))^-1 p = Exp(-xi) q = q - omega x q - v to first order.
    if (J_r_T) *J_r_T << SO3::hat(q_body), -Matrix3::Identity();
    if (J_r_p) *J_r_p = R_body_world;
    return q_body - p_body_;
  }

 private:
  Vector3 p_body_;
};

/// Six poses on an arc (odometry, a prior on the first) and eight landmarks (Vector3), each
/// seen from three poses; poses and landmarks start off their truth.
inline TestProblem posesAndLandmarks(unsigned seed = 4) {
  using symbols::L;
  using symbols::X;
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto noisy = [&](const Vector3& v, double sigma) {
    return Vector3(v.x() + sigma * unit(rng), v.y() + sigma * unit(rng), v.z() + sigma * unit(rng));
  };
  TestProblem p;
  std::vector<SE3> truth;
  for (int k = 0; k < 6; ++k) {
    truth.push_back(SE3(SO3::Exp(Vector3(0.0, 0.0, 0.3 * k)), Vector3(3.0 * k, 0.5 * k * k, 0.0)));
    p.initial.insert(X(k), truth[k].retract(randomTangent(rng, 0.05, 0.3)));
  }
  p.graph.emplace<PriorFactor>(X(0), truth[0], NoiseModel::Isotropic(6, 1e-3));
  const NoiseModel odometry = NoiseModel::Isotropic(6, 0.02);
  for (int k = 0; k + 1 < 6; ++k) {
    const SE3 T = truth[k].between(truth[k + 1]).retract(randomTangent(rng, 0.01, 0.01));
    p.graph.emplace<BetweenFactor>(X(k), X(k + 1), T, odometry);
  }
  const NoiseModel pixel = NoiseModel::Diagonal(Vector3(0.05, 0.05, 0.1));
  for (int j = 0; j < 8; ++j) {
    const Vector3 p_world(2.0 * j - 1.0, 6.0 - j, 1.0 + 0.2 * j);
    p.initial.insert(L(j), noisy(p_world, 0.5));
    for (int k = std::min(j, 3); k < std::min(j, 3) + 3; ++k) {
      p.graph.emplace<LandmarkFactor>(X(k), L(j), noisy(truth[k].inverse() * p_world, 0.03), pixel);
    }
  }
  return p;
}

}  // namespace lcl::backend::test
