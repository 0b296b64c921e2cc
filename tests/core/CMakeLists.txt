# tests of the core module
lcl_add_test(lcl_core_tests
  SOURCES
    alignment_test.cpp
    key_values_test.cpp
    lie_group_test.cpp
    noise_model_test.cpp
    robust_kernel_test.cpp
  LIBS lcl::core lcl::testing)
