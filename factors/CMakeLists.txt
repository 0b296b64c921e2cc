lcl_add_module(factors
  SOURCES
    src/between_factor.cpp
    src/loop_closure_factor.cpp
    src/position_prior_factor.cpp
    src/prior_factor.cpp
    src/scr_covariance.cpp
    src/scr_prior_factor.cpp
  DEPENDS lcl::core)
