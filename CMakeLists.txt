cmake_minimum_required(VERSION 3.22)
project(lcl VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Loosely coupled fusion of LiDAR SLAM and scene-coordinate-regression poses")

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(LCL_WERROR "Treat compiler warnings as errors" OFF)
option(LCL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LCL_SANITIZER_SUBSET
       "Build only core, factors, backend, io and frontends, without OpenCV and the apps (sanitizer builds)"
       OFF)
option(LCL_BUILD_BENCH "Build the benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(LCL_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; fuzz/README.md)" OFF)

include(GNUInstallDirs)
include(cmake/lcl_module.cmake)

if(LCL_SANITIZE)
  # -O1 -g1 after the build type's flags: the optimization AddressSanitizer recommends, and line
  # tables (enough for its stack traces) instead of full debug info. lie_group_test.cpp compiles
  # in 42 s so, 82 s at -O2 -g; the fresh-clone CI run went from 1317 s to 1001 s.
  add_compile_options(-O1 -g1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LCL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every module
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(testing)
add_subdirectory(backend)
add_subdirectory(io)
add_subdirectory(frontends)
if(NOT LCL_SANITIZER_SUBSET)
  add_subdirectory(sim)
  add_subdirectory(eval)
  add_subdirectory(apps)
endif()

if(LCL_FUZZ)
  add_subdirectory(fuzz)
endif()

add_library(lcl_all INTERFACE)
add_library(lcl::lcl ALIAS lcl_all)
set_target_properties(lcl_all PROPERTIES EXPORT_NAME lcl)
target_link_libraries(lcl_all INTERFACE ${LCL_MODULES})
install(TARGETS lcl_all EXPORT lclTargets)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/lclConfig.cmake.in ${PROJECT_BINARY_DIR}/lclConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lcl)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lclConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(EXPORT lclTargets NAMESPACE lcl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lcl)
install(FILES ${PROJECT_BINARY_DIR}/lclConfig.cmake ${PROJECT_BINARY_DIR}/lclConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lcl)

if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  if(LCL_BUILD_BENCH AND NOT LCL_SANITIZER_SUBSET)
    add_subdirectory(bench)
  endif()
endif()
