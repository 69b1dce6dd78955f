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
    model/geometry_test.cpp
    model/collision_test.cpp
    model/scene_collision_test.cpp
    model/fuzz_regression_test.cpp
    model/degenerate_scene_test.cpp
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
    plan/manipulation_test.cpp
    plan/fuzz_regression_test.cpp
    plan/degenerate_test.cpp
    plan/plan_io_test.cpp
    plan/plan_check_test.cpp
    plan/slide_path_test.cpp
    plan/press_slide_test.cpp
  LIBS holdfast::plan)

# The whole planner (Alg. 1, plan_task) on real scenes with real motion planning: its own
# executable, so the plan suite stays quick (these take tens of seconds).
holdfast_test(holdfast_planner_tests
  SOURCES
    plan/planner_test.cpp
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
    apps/plan_test.cpp
    apps/verify_test.cpp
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
    execute/plan_verify_test.cpp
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

# Pictures and the 3-D viewer (issue 8): SVG writer unit tests, `holdfast render` on a plan file,
# and viewer.html in headless Chromium (skipped, not passed, when Chromium is missing).
holdfast_test(holdfast_view_tests
  SOURCES
    view/svg_test.cpp
    view/render_test.cpp
    view/synthetic_plan.cpp
  LIBS holdfast::view nlohmann_json::nlohmann_json)
add_dependencies(holdfast_view_tests holdfast)
add_executable(holdfast_view_fixture view/write_fixture_plan.cpp view/synthetic_plan.cpp)
target_link_libraries(holdfast_view_fixture PRIVATE holdfast::plan)
target_include_directories(holdfast_view_fixture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(holdfast_view_fixture PRIVATE ${HOLDFAST_TEST_DEFINES})
set(HOLDFAST_VIEW_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/view_browser)
add_test(NAME view.fixture_plan COMMAND holdfast_view_fixture ${HOLDFAST_VIEW_TEST_DIR})
set_tests_properties(view.fixture_plan PROPERTIES FIXTURES_SETUP view_plan)
add_test(NAME view.render_command
  COMMAND holdfast render ${HOLDFAST_VIEW_TEST_DIR}/plan.json -o ${HOLDFAST_VIEW_TEST_DIR}/out)
set_tests_properties(view.render_command PROPERTIES FIXTURES_REQUIRED view_plan FIXTURES_SETUP view_html
  PASS_REGULAR_EXPRESSION "configuration_2.svg")
if(HOLDFAST_BUILD_VIEWER)
  add_test(NAME view.browser
    COMMAND ${HOLDFAST_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer_browser_test.mjs
      --html ${HOLDFAST_VIEW_TEST_DIR}/out/viewer.html --node-modules ${HOLDFAST_VIEWER_NODE_MODULES}
      --configurations 3 --operations 28 --screenshot ${HOLDFAST_VIEW_TEST_DIR}/out/viewer.png)
  set_tests_properties(view.browser PROPERTIES FIXTURES_REQUIRED view_html SKIP_RETURN_CODE 77 TIMEOUT 180)
else()
  add_test(NAME view.browser COMMAND sh -c
    "echo 'SKIPPED: built with HOLDFAST_BUILD_VIEWER=OFF (node/npm missing): no viewer.html to test'; exit 77")
  set_tests_properties(view.browser PROPERTIES SKIP_RETURN_CODE 77)
endif()
