// Builds against the installed lcl package and checks a round trip through the public API.
#include <cstdio>

#include "lcl/core/se3.hpp"

int main() {
  lcl::Vector6 xi;
  xi << 0.1, -0.2, 0.3, 1.0, 2.0, 3.0;
  const lcl::SE3 T_a_b = lcl::SE3::Exp(xi);
  const double error = (T_a_b.Log() - xi).norm();
  std::printf("lcl consumer: installed package found, Exp/Log round trip error %.3g\n", error);
  return error < 1e-12 ? 0 : 1;
}
