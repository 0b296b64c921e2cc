# libFuzzer harnesses (fuzz/README.md): clang only, with LCL_SANITIZE and LCL_SANITIZER_SUBSET.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LCL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
add_executable(parsers_fuzz parsers_fuzz.cpp)
target_link_libraries(parsers_fuzz PRIVATE lcl::io lcl::frontends)
target_link_options(parsers_fuzz PRIVATE -fsanitize=fuzzer)
