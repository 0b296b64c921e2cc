#include "lcl/core/robust_kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "lcl/core/exceptions.hpp"

namespace lcl {
namespace {

double checkedParameter(double value, const char* kernel) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidArgument(std::string(kernel) + " kernel parameter must be finite and > 0, got " +
                          numberForMessage(value));
  }
  return value;
}

}  // namespace

HuberKernel::HuberKernel(double k) : k_(checkedParameter(k, "huber")) {}
double HuberKernel::loss(double d) const {
  const double a = std::abs(d);
  return a <= k_ ? 0.5 * d * d : k_ * a - 0.5 * k_ * k_;
}
double HuberKernel::weight(double d) const {
  const double a = std::abs(d);
  return a <= k_ ? 1.0 : k_ / a;
}

CauchyKernel::CauchyKernel(double k) : k_(checkedParameter(k, "cauchy")) {}
double CauchyKernel::loss(double d) const { return 0.5 * k_ * k_ * std::log1p(d * d / (k_ * k_)); }
double CauchyKernel::weight(double d) const { return 1.0 / (1.0 + d * d / (k_ * k_)); }

GemanMcClureKernel::GemanMcClureKernel(double k) : k_(checkedParameter(k, "geman_mcclure")) {}
double GemanMcClureKernel::loss(double d) const {
  const double k2 = k_ * k_;
  return 0.5 * k2 * d * d / (k2 + d * d);
}
double GemanMcClureKernel::weight(double d) const {
  const double k2 = k_ * k_;
  const double s = k2 + d * d;
  return k2 * k2 / (s * s);
}

TukeyKernel::TukeyKernel(double k) : k_(checkedParameter(k, "tukey")) {}
double TukeyKernel::loss(double d) const {
  const double k2 = k_ * k_;
  if (std::abs(d) > k_) return k2 / 6.0;
  // k^2/6 (1 - (1 - s)^3) with s = d^2/k^2, expanded: no cancellation for small d.
  const double s = d * d / k2;
  return 0.5 * d * d * (1.0 - s + s * s / 3.0);
}
double TukeyKernel::weight(double d) const {
  if (std::abs(d) > k_) return 0.0;
  const double u = 1.0 - d * d / (k_ * k_);
  return u * u;
}

DcsKernel::DcsKernel(double phi) : phi_(checkedParameter(phi, "dcs")) {}
double DcsKernel::loss(double d) const {
  const double d2 = d * d;
  if (d2 <= phi_) return 0.5 * d2;
  // Integral of w(d) d with w = (2 phi / (phi + d^2))^2, continuous at d^2 = phi.
  return 1.5 * phi_ - 2.0 * phi_ * phi_ / (phi_ + d2);
}
double DcsKernel::weight(double d) const {
  const double d2 = d * d;
  if (d2 <= phi_) return 1.0;
  const double s = 2.0 * phi_ / (phi_ + d2);
  return s * s;
}

namespace {
constexpr std::array<const char*, 5> kKernelNames = {"huber", "cauchy", "geman_mcclure", "tukey",
                                                     "dcs"};
}  // namespace

bool isRobustKernelName(const std::string& name) {
  return std::find(kKernelNames.begin(), kKernelNames.end(), name) != kKernelNames.end();
}

std::string robustKernelChoices(const std::string& also) {
  std::vector<std::string> names(kKernelNames.begin(), kKernelNames.end());
  if (!also.empty()) names.push_back(also);
  std::string joined;
  for (std::size_t i = 0; i < names.size(); ++i) {
    joined += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return joined;
}

RobustKernelPtr makeRobustKernel(const std::string& name, double parameter) {
  if (name == "huber") return std::make_shared<HuberKernel>(parameter);
  if (name == "cauchy") return std::make_shared<CauchyKernel>(parameter);
  if (name == "geman_mcclure") return std::make_shared<GemanMcClureKernel>(parameter);
  if (name == "tukey") return std::make_shared<TukeyKernel>(parameter);
  if (name == "dcs") return std::make_shared<DcsKernel>(parameter);
  throw InvalidArgument("unknown robust kernel '" + name + "' (expected " + robustKernelChoices() +
                        ")");
}

}  // namespace lcl
