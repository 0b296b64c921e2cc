# Header-only test helpers (lcl/testing/factor_testing.hpp): numerical Jacobians, the
# EXPECT_FACTOR_JACOBIANS_NEAR assertion, seeded random poses and generic Lie-group checks.
# GoogleTest is a build-tree dependency only; an installed consumer links its own GTest.
add_library(lcl_testing INTERFACE)
add_library(lcl::testing ALIAS lcl_testing)
set_target_properties(lcl_testing PROPERTIES EXPORT_NAME testing)
target_compile_features(lcl_testing INTERFACE cxx_std_17)
target_include_directories(lcl_testing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(GTest QUIET)
if(GTest_FOUND)
  target_link_libraries(lcl_testing INTERFACE lcl::core $<BUILD_INTERFACE:GTest::gtest>)
else()
  target_link_libraries(lcl_testing INTERFACE lcl::core)
endif()
install(TARGETS lcl_testing EXPORT lclTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
