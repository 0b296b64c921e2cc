#pragma once
// A seeded generator whose output is the same on every platform and standard library:
// std::mt19937_64 is fully specified, but std::normal_distribution and friends are not, so the
// conversions to uniform and normal variates are written here.

#include <cmath>
#include <cstdint>
#include <random>

namespace lcl::sim::detail {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in (0, 1]: safe to take the logarithm of.
  double uniformPositive() { return 1.0 - uniform(); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Log-uniform in [lo, hi], 0 < lo <= hi.
  double logUniform(double lo, double hi) { return lo * std::exp(uniform() * std::log(hi / lo)); }
  /// Standard normal (Box-Muller; the second variate of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(uniformPositive()));
    const double angle = 2.0 * M_PI * uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  double normal(double mean, double sd) { return mean + sd * normal(); }
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace lcl::sim::detail
