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
    model/output_file_test.cpp
    model/robot_model_test.cpp
    model/kinematics_test.cpp
    model/inverse_kinematics_test.cpp
    model/baxter_urdf_test.cpp
    model/object_test.cpp
    model/environment_test.cpp
    model/task_test.cpp
    model/scene_loader_test.cpp
    model/collision_test.cpp
    model/scene_collision_test.cpp
    model/fuzz_regression_test.cpp
  LIBS holdfast::model)

holdfast_test(holdfast_plan_tests
  SOURCES
    plan/dense_lp_test.cpp
    plan/stability_test.cpp
    plan/stability_io_test.cpp
    plan/candidate_test.cpp
    plan/containment_test.cpp
    plan/find_stable_test.cpp
    plan/operation_graph_test.cpp
    plan/baseline_test.cpp
    plan/stable_sequence_test.cpp
    plan/access_test.cpp
    plan/sampler_test.cpp
    plan/arm_motion_test.cpp
    plan/fuzz_regression_test.cpp
  LIBS holdfast::plan)

# Stability check against Debian's Clp (linked only here) and the no-allocation check.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
holdfast_test(holdfast_plan_crosscheck_tests
  SOURCES
    plan/stability_crosscheck_test.cpp
  LIBS holdfast::plan PkgConfig::CLP)

# The program's subcommands, run as a user would (HOLDFAST_EXE, see apps/program.hpp).
holdfast_test(holdfast_apps_tests
  SOURCES
    apps/check_scene_test.cpp
    apps/fk_test.cpp
    apps/check_stability_test.cpp
    apps/sample_test.cpp
    apps/bench_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(holdfast_apps_tests holdfast)

# The exported package: install into a temporary prefix and build a consumer against it.
add_test(NAME package.consumer_builds_against_installed_holdfast
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.consumer_builds_against_installed_holdfast PROPERTIES TIMEOUT 600)

# The dynamic execution check's physics core (issue 10). Links holdfast_simbody (-UNDEBUG) and
# sees execute/src for the private CVODE driver's trap tests.
holdfast_test(holdfast_execute_tests
  SOURCES
    execute/box_contact_test.cpp
    execute/candidate_check_test.cpp
    execute/cvode_simbody_test.cpp
    execute/operation_check_test.cpp
    execute/robot_dynamics_test.cpp
    execute/robot_grasp_test.cpp
    execute/scene_builders_test.cpp
    execute/simulation_test.cpp
  LIBS holdfast::execute holdfast_simbody)
target_include_directories(holdfast_execute_tests PRIVATE ${PROJECT_SOURCE_DIR}/execute/src)

# DDS (issue 7): unit tests, the multi-process pair and the Fast DDS interop test, all run in a
# private network namespace (tests/dds/netns.sh).
if(TARGET holdfast_dds)
  add_subdirectory(dds)
endif()
