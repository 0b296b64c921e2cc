include(GoogleTest)

# lcl_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable, its tests discovered
# when ctest runs. LCL_SHARED_DATA_DIR points at ../shared/data beside the checkout
# (LCL_SHARED_DATA_PRESENT: whether it existed at configure time; common/shared_data.hpp).
if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/data")
  set(LCL_SHARED_DATA_PRESENT 1)
else()
  set(LCL_SHARED_DATA_PRESENT 0)
endif()

function(lcl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LCL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    LCL_BUNDLED_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    LCL_SHARED_DATA_PRESENT=${LCL_SHARED_DATA_PRESENT})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  lcl_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(backend)
add_subdirectory(io)
add_subdirectory(frontends)
if(NOT LCL_SANITIZER_SUBSET)
  add_subdirectory(sim)
  add_subdirectory(eval)
  add_subdirectory(apps)
endif()
