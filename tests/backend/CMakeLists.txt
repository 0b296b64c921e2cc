# tests of the backend module
set(LCL_BACKEND_TEST_LIBS lcl::backend lcl::factors)
if(TARGET lcl::testing)
  list(APPEND LCL_BACKEND_TEST_LIBS lcl::testing)
endif()
lcl_add_test(lcl_backend_tests
  SOURCES
    batch_solver_test.cpp
    chordal_initialization_test.cpp
    marginals_test.cpp
    solver_details_test.cpp
  LIBS ${LCL_BACKEND_TEST_LIBS})
lcl_add_test(lcl_incremental_tests
  SOURCES
    block_kernels_test.cpp
    fill_orderings_test.cpp
    incremental_errors_test.cpp
    incremental_rank_update_test.cpp
    incremental_smoother_test.cpp
  LIBS lcl::backend lcl::factors)
lcl_add_test(lcl_allocation_failure_tests
  SOURCES
    incremental_allocation_failure_test.cpp
  LIBS lcl::backend lcl::factors)
