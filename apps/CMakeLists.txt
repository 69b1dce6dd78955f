# The `holdfast` command-line program. Each subcommand lives in its own file under holdfast/
# and registers itself from main.cpp.
add_executable(holdfast
  holdfast/main.cpp
)
target_include_directories(holdfast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(holdfast PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(holdfast PRIVATE holdfast::plan CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS holdfast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
