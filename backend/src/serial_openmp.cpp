#include "serial_openmp.hpp"

#include <omp.h>

#include <mutex>

namespace lcl::backend::internal {
namespace {

// Scopes may overlap across threads: the first one saves the process-wide setting, the last one
// restores it.
std::mutex g_mutex;
int g_open_scopes = 0;
int g_saved_max_active_levels = 0;

}  // namespace

SerialOpenMpScope::SerialOpenMpScope() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (g_open_scopes++ == 0) {
    g_saved_max_active_levels = omp_get_max_active_levels();
    omp_set_max_active_levels(0);
  }
}

SerialOpenMpScope::~SerialOpenMpScope() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_open_scopes == 0) omp_set_max_active_levels(g_saved_max_active_levels);
}

}  // namespace lcl::backend::internal
