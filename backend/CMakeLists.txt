# The backend module: factor graph, batch solvers (CHOLMOD), marginals, Ceres adapter.
# CHOLMOD and Ceres are PRIVATE: no public header includes them.
find_library(LCL_CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(LCL_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_package(Ceres REQUIRED)
# The OpenMP runtime CHOLMOD itself uses (libgomp), to run its teams serially
# (src/serial_openmp.hpp); no source is compiled with -fopenmp.
find_library(LCL_GOMP_LIBRARY NAMES libgomp.so.1 gomp REQUIRED)
# Ceres' package links ATLAS's libf77blas, whose dgemm_ would otherwise shadow the system BLAS
# (OpenBLAS, chosen by Debian's alternatives): the system libblas goes first on the link line,
# kept even though no lcl object calls it directly.
find_library(LCL_BLAS_LIBRARY NAMES libblas.so.3 blas REQUIRED)

set(LCL_BACKEND_BATCH_SOURCES
  src/ceres_solver.cpp
  src/chordal_initialization.cpp
  src/factor_graph.cpp
  src/gauss_newton.cpp
  src/levenberg_marquardt.cpp
  src/marginals.cpp
  src/normal_equations.cpp
  src/params.cpp
  src/serial_openmp.cpp
  src/solver_support.cpp
  src/sparse_cholesky.cpp
  src/summary.cpp)

# The incremental smoother adds its sources here.
set(LCL_BACKEND_INCREMENTAL_SOURCES
  src/block_kernels.cpp
  src/fill_orderings.cpp
  src/incremental_factorization.cpp
  src/incremental_ordering.cpp
  src/incremental_queries.cpp
  src/incremental_rank_update.cpp
  src/incremental_replay.cpp
  src/incremental_smoother.cpp)

lcl_add_module(backend
  SOURCES ${LCL_BACKEND_BATCH_SOURCES} ${LCL_BACKEND_INCREMENTAL_SOURCES}
  DEPENDS lcl::core lcl::factors
  PRIVATE_DEPENDS ${LCL_CHOLMOD_LIBRARY}
    -Wl,--push-state,--no-as-needed ${LCL_BLAS_LIBRARY} -Wl,--pop-state
    Ceres::ceres ${LCL_GOMP_LIBRARY})
target_include_directories(lcl_backend PRIVATE ${LCL_CHOLMOD_INCLUDE_DIR})
# The incremental smoother's constrained ordering (CSYMAMD).
find_library(LCL_CCOLAMD_LIBRARY ccolamd REQUIRED)
target_link_libraries(lcl_backend PRIVATE ${LCL_CCOLAMD_LIBRARY})
