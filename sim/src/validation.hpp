#pragma once
// Field checks shared by the Params::validate() functions: each throws lcl::InvalidArgument
// with a message naming the struct, the field and the offending value.

#include <cmath>
#include <sstream>
#include <string>

#include "lcl/core/conventions.hpp"
#include "lcl/core/exceptions.hpp"

namespace lcl::sim::detail {

inline std::string describe(const char* where, const char* field, double value) {
  std::ostringstream os;
  os << where << "." << field << " = " << value;
  return os.str();
}

inline void requireNonNegative(const char* where, const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InvalidArgument(describe(where, field, value) + ": must be finite and >= 0");
  }
}

inline void requirePositive(const char* where, const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InvalidArgument(describe(where, field, value) + ": must be finite and > 0");
  }
}

inline void requireInRange(const char* where, const char* field, double value, double lo,
                           double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream os;
    os << ": must be in [" << lo << ", " << hi << "]";
    throw InvalidArgument(describe(where, field, value) + os.str());
  }
}

inline void requireOrdered(const char* where, const char* lo_field, double lo, const char* hi_field,
                           double hi) {
  if (lo > hi) {
    throw InvalidArgument(describe(where, lo_field, lo) + " exceeds " +
                          describe(where, hi_field, hi));
  }
}

inline void requireUnitVector(const char* where, const char* field, const Vector3& v) {
  const double norm = v.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6) {
    std::ostringstream os;
    os << where << "." << field << " = (" << v.transpose() << "): must be a unit vector";
    throw InvalidArgument(os.str());
  }
}

}  // namespace lcl::sim::detail
