# Example programs, numbered from the simplest. Each is built and run by CTest as a smoke test.
set(HOLDFAST_EXAMPLE_SCENE "${CMAKE_CURRENT_SOURCE_DIR}/scenes/stool.yaml")

function(holdfast_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE HOLDFAST_EXAMPLE_SCENE="${HOLDFAST_EXAMPLE_SCENE}")
  if(HOLDFAST_BUILD_TESTS)
    add_test(NAME examples.${name} COMMAND ${name})
  endif()
endfunction()

holdfast_example(01_load_scene holdfast::model)
holdfast_example(02_plan_task holdfast::plan)
# Needs a running `holdfast serve`: no smoke test here; tests/dds/serve_client.sh runs it.
add_executable(03_dds_client 03_dds_client.cpp)
target_link_libraries(03_dds_client PRIVATE holdfast::dds)
