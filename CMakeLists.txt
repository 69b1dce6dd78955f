cmake_minimum_required(VERSION 3.22)
project(holdfast VERSION 0.1.0
  DESCRIPTION "Planning contacts that keep an object stable under forceful operations"
  LANGUAGES C CXX)

# Release by default: planning and the dynamic check are numerically heavy.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HOLDFAST_BUILD_TESTS "Build the test suite" ON)
option(HOLDFAST_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(HOLDFAST_BUILD_EXAMPLES "Build the example programs" ON)
set(HOLDFAST_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(HOLDFAST_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

include(GNUInstallDirs)
include(cmake/HoldfastDependencies.cmake)
include(cmake/HoldfastTargets.cmake)

add_subdirectory(model)
add_subdirectory(plan)
add_subdirectory(view)   # pictures and the 3-D viewer of a plan (links holdfast::plan)
add_subdirectory(execute)
add_subdirectory(dds)   # links holdfast::execute
add_subdirectory(apps)

if(HOLDFAST_BUILD_TESTS)
  enable_testing()
endif()
if(HOLDFAST_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HOLDFAST_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HOLDFAST_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(HOLDFAST_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Data files: the project's robot models and the example scenes keep their relative layout
# (scenes name robots as ../../robots/...), so installed scenes load as they do in the tree.
install(DIRECTORY robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/holdfast/robots)
install(DIRECTORY examples/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/holdfast/examples/scenes)

include(CMakePackageConfigHelpers)
set(HOLDFAST_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/holdfast)
install(EXPORT holdfastTargets NAMESPACE holdfast:: DESTINATION ${HOLDFAST_CMAKE_DIR})
configure_package_config_file(cmake/holdfastConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/holdfastConfig.cmake INSTALL_DESTINATION ${HOLDFAST_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/holdfastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/holdfastConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/holdfastConfigVersion.cmake DESTINATION ${HOLDFAST_CMAKE_DIR})
