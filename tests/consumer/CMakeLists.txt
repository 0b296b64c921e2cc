# A project outside lcl's tree that uses the installed package, as a user would.
cmake_minimum_required(VERSION 3.22)
project(lcl_consumer LANGUAGES CXX)
find_package(lcl 0.1 REQUIRED COMPONENTS core io eval frontends)
add_executable(lcl_consumer main.cpp)
target_link_libraries(lcl_consumer PRIVATE lcl::lcl)
