#include "serial_openmp.hpp"

#include <omp.h>

namespace lcl::backend::internal {

SerialOpenMpScope::SerialOpenMpScope() : saved_max_active_levels_(omp_get_max_active_levels()) {
  omp_set_max_active_levels(0);
}

SerialOpenMpScope::~SerialOpenMpScope() { omp_set_max_active_levels(saved_max_active_levels_); }

}  // namespace lcl::backend::internal
