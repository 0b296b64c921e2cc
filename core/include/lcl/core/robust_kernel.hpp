#pragma once
/// @file robust_kernel.hpp
/// M-estimators applied to the whitened residual norm `d = ||R r||`. A kernel gives the loss
/// `rho(d)` (it replaces `d^2 / 2` in the objective) and the weight `w(d) = rho'(d) / d`.
/// Whitening with a kernel follows iteratively reweighted least squares: the whitened residual
/// and Jacobian are both scaled by `sqrt(w(d))` (docs/math/robust_kernels.md), as GTSAM does.
/// `k` is in units of whitened residual (standard deviations).

#include <memory>
#include <string>

namespace lcl {

class RobustKernel {
 public:
  virtual ~RobustKernel() = default;
  /// rho(d), with rho(0) = 0 and rho(d) ≈ d^2 / 2 near 0.
  virtual double loss(double d) const = 0;
  /// w(d) = rho'(d) / d, in [0, 1].
  virtual double weight(double d) const = 0;
  virtual std::string name() const = 0;
};

using RobustKernelPtr = std::shared_ptr<const RobustKernel>;

/// Quadratic within k, linear beyond.
class HuberKernel final : public RobustKernel {
 public:
  explicit HuberKernel(double k = 1.345);
  double loss(double d) const override;
  double weight(double d) const override;
  std::string name() const override { return "huber"; }

 private:
  double k_;
};

/// rho = k^2/2 log(1 + d^2/k^2).
class CauchyKernel final : public RobustKernel {
 public:
  explicit CauchyKernel(double k = 2.3849);
  double loss(double d) const override;
  double weight(double d) const override;
  std::string name() const override { return "cauchy"; }

 private:
  double k_;
};

/// rho = (k^2/2) d^2 / (k^2 + d^2); bounded by k^2/2.
class GemanMcClureKernel final : public RobustKernel {
 public:
  explicit GemanMcClureKernel(double k = 1.0);
  double loss(double d) const override;
  double weight(double d) const override;
  std::string name() const override { return "geman_mcclure"; }

 private:
  double k_;
};

/// Tukey's biweight: zero weight beyond k.
class TukeyKernel final : public RobustKernel {
 public:
  explicit TukeyKernel(double k = 4.6851);
  double loss(double d) const override;
  double weight(double d) const override;
  std::string name() const override { return "tukey"; }

 private:
  double k_;
};

/// Dynamic covariance scaling (Agarwal et al., ICRA 2013) with parameter phi: the residual is
/// scaled by s = min(1, 2 phi / (phi + d^2)), so w = s^2 and rho is bounded by 3 phi / 2.
class DcsKernel final : public RobustKernel {
 public:
  explicit DcsKernel(double phi = 1.0);
  double loss(double d) const override;
  double weight(double d) const override;
  std::string name() const override { return "dcs"; }

 private:
  double phi_;
};

/// Whether makeRobustKernel knows `name`.
bool isRobustKernelName(const std::string& name);

/// The names makeRobustKernel knows, for messages: "huber, cauchy, geman_mcclure, tukey or
/// dcs", with `also` (e.g. "none") as the last choice when given.
std::string robustKernelChoices(const std::string& also = "");

/// Builds a kernel by name ("huber", "cauchy", "geman_mcclure", "tukey", "dcs") and
/// parameter; throws InvalidArgument for an unknown name or a parameter that is not > 0.
RobustKernelPtr makeRobustKernel(const std::string& name, double parameter);

}  // namespace lcl
