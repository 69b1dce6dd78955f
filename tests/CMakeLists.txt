# Tests mirror the sources: tests/<module>/<file>_test.cpp tests <module>/src/<file>.cpp.
# One GoogleTest executable per module; CTest discovers every case.
find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# Paths the tests read: the source tree (scenes, robots, test data) and ../shared if present.
set(HOLDFAST_TEST_DEFINES
  HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOLDFAST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HOLDFAST_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  HOLDFAST_EXE="$<TARGET_FILE:holdfast>")

function(holdfast_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${HOLDFAST_TEST_DEFINES})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

holdfast_test(holdfast_model_tests
  SOURCES
    model/input_error_test.cpp
  LIBS holdfast::model)

# The exported package: install into a temporary prefix and build a consumer against it.
add_test(NAME package.consumer_builds_against_installed_holdfast
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.consumer_builds_against_installed_holdfast PROPERTIES TIMEOUT 600)
