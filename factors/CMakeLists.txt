lcl_add_module(factors
  SOURCES
    src/between_factor.cpp
    src/prior_factor.cpp
  DEPENDS lcl::core)
