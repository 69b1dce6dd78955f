# Example programs, numbered from the simplest. Each is built and run by CTest as a smoke test.
set(HOLDFAST_EXAMPLE_SCENE "${CMAKE_CURRENT_SOURCE_DIR}/scenes/stool.yaml")

# holdfast_example(NAME LIBS lib... [TEST_ARGS arg...]): the program, and its smoke test run with
# TEST_ARGS.
function(holdfast_example name)
  cmake_parse_arguments(E "" "" "LIBS;TEST_ARGS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${E_LIBS})
  target_compile_definitions(${name} PRIVATE HOLDFAST_EXAMPLE_SCENE="${HOLDFAST_EXAMPLE_SCENE}")
  if(HOLDFAST_BUILD_TESTS)
    add_test(NAME examples.${name} COMMAND ${name} ${E_TEST_ARGS})
  endif()
endfunction()

holdfast_example(01_load_scene LIBS holdfast::model)
# Without arguments it plans the stool at the coarse size; the smoke test plans a small scene
# end to end in well under a second (one operation; a placement walled off by a cage, so Alg. 1
# removes links and searches again).
holdfast_example(02_plan_task LIBS holdfast::plan
  TEST_ARGS ${PROJECT_SOURCE_DIR}/tests/data/plan_scenes/walled_off.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/walled_off.plan.json)
# Needs a running `holdfast serve`: no smoke test here; tests/dds/serve_client.sh runs it.
add_executable(03_dds_client 03_dds_client.cpp)
target_link_libraries(03_dds_client PRIVATE holdfast::dds)
