# Benchmark programs (LCL_BUILD_BENCH). Each prints its measurements; docs/benchmarks.md
# records the command lines and the tables they printed.
add_executable(optimize_bench optimize_bench.cpp peer_figures.hpp)
target_link_libraries(optimize_bench PRIVATE lcl::backend lcl::io)
lcl_warnings(optimize_bench)
add_executable(incremental_bench incremental_bench.cpp)
target_link_libraries(incremental_bench PRIVATE lcl::backend lcl::io)
lcl_warnings(incremental_bench)
