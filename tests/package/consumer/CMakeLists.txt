# A tiny project outside the holdfast tree that uses the installed package, the way a user would.
cmake_minimum_required(VERSION 3.22)
project(holdfast_consumer LANGUAGES C CXX)
find_package(holdfast 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE holdfast::plan)
