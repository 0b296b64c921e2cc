find_package(CLI11 REQUIRED)

add_executable(lcl
  src/main.cpp
  src/eval_command.cpp
  src/fuse_command.cpp
  src/optimize_command.cpp
  src/synth_command.cpp
  src/trajectory_input.cpp)
target_link_libraries(lcl PRIVATE lcl::lcl CLI11::CLI11)
lcl_warnings(lcl)
install(TARGETS lcl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
