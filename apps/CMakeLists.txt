# The `holdfast` command-line program. Each subcommand lives in its own file under holdfast/
# and registers itself from main.cpp.
add_executable(holdfast
  holdfast/main.cpp
  holdfast/check_scene.cpp
  holdfast/fk.cpp
  holdfast/check_stability.cpp
  holdfast/sample.cpp
  holdfast/plan.cpp
  holdfast/bench.cpp
  holdfast/render.cpp
  holdfast/verify.cpp
  holdfast/serve.cpp
  holdfast/publish.cpp
)
target_include_directories(holdfast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(holdfast PRIVATE -Wall -Wextra -Wpedantic)
# holdfast::dds brings plan and execute; view draws plans.
target_link_libraries(holdfast PRIVATE holdfast::dds holdfast::view CLI11::CLI11
  nlohmann_json::nlohmann_json)
# Where `holdfast bench` looks for the example scenes unless --scenes says otherwise.
set(HOLDFAST_EXAMPLE_SCENES_DIR "${PROJECT_SOURCE_DIR}/examples/scenes")
target_compile_definitions(holdfast PRIVATE HOLDFAST_EXAMPLE_SCENES_DIR="${HOLDFAST_EXAMPLE_SCENES_DIR}")
install(TARGETS holdfast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
