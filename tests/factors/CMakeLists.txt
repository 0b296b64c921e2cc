# tests of the factors module
lcl_add_test(lcl_factors_tests
  SOURCES
    factor_jacobians_test.cpp
    loop_closure_factor_test.cpp
    scr_covariance_test.cpp
  LIBS lcl::factors lcl::testing)
