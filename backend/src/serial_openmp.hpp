#pragma once
/// @file serial_openmp.hpp
/// Debian 12's CHOLMOD 3 runs parts of its supernodal factorization in OpenMP teams of a
/// compile-time CHOLMOD_OMP_NUM_THREADS = 4 threads, which OMP_NUM_THREADS does not change. On
/// a 2-core machine the oversubscribed teams spend most of their time waking each other: 10 LM
/// iterations on the repaired cubicle graph take 7.1 s with them and 2.6 s without
/// (docs/benchmarks.md). While a SerialOpenMpScope lives, parallel regions that the calling
/// thread starts run with one thread (max-active-levels 0); when the last open scope (of any
/// thread) closes, the previous setting is restored. The setting is process-wide in libgomp, so
/// a user's OpenMP region started by another thread meanwhile also runs serially.

namespace lcl::backend::internal {

class SerialOpenMpScope {
 public:
  SerialOpenMpScope();
  ~SerialOpenMpScope();
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;
};

}  // namespace lcl::backend::internal
