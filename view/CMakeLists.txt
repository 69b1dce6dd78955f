# holdfast::view — pictures of a plan: SVGs per configuration, the margin plot and viewer.html,
# a self-contained 3-D page (issue 8). The page's JavaScript (viewer/: three.js) is bundled at
# BUILD time with esbuild from the npm registry; its text is compiled in as a generated source.
find_program(HOLDFAST_NODE_EXECUTABLE node)
find_program(HOLDFAST_NPM_EXECUTABLE npm)
if(HOLDFAST_NODE_EXECUTABLE AND HOLDFAST_NPM_EXECUTABLE)
  set(_holdfast_viewer_default ON)
else()
  set(_holdfast_viewer_default OFF)
endif()
option(HOLDFAST_BUILD_VIEWER "Bundle the 3-D viewer (needs node and npm, and the npm registry at build time)"
  ${_holdfast_viewer_default})

set(view_sources
  src/svg.cpp
  src/render_common.cpp
  src/configuration_svg.cpp
  src/margins_svg.cpp
  src/verification.cpp
  src/viewer.cpp
  src/render.cpp
)

if(HOLDFAST_BUILD_VIEWER)
  if(NOT HOLDFAST_NODE_EXECUTABLE OR NOT HOLDFAST_NPM_EXECUTABLE)
    message(FATAL_ERROR "HOLDFAST_BUILD_VIEWER is ON but node or npm was not found: install nodejs "
                        "and npm (scripts/install-deps.sh) or configure with -DHOLDFAST_BUILD_VIEWER=OFF")
  endif()
  set(viewer_source_dir ${PROJECT_SOURCE_DIR}/viewer)
  set(viewer_binary_dir ${PROJECT_BINARY_DIR}/viewer)
  configure_file(${viewer_source_dir}/package.json ${viewer_binary_dir}/package.json COPYONLY)
  configure_file(${viewer_source_dir}/package-lock.json ${viewer_binary_dir}/package-lock.json COPYONLY)
  # npm ci: exactly the locked versions, into the build folder (the source tree stays clean).
  add_custom_command(
    OUTPUT ${viewer_binary_dir}/node_modules/.package-lock.json
    COMMAND ${HOLDFAST_NPM_EXECUTABLE} ci --no-audit --no-fund --ignore-scripts --loglevel=error
    WORKING_DIRECTORY ${viewer_binary_dir}
    DEPENDS ${viewer_binary_dir}/package-lock.json ${viewer_binary_dir}/package.json
    COMMENT "viewer: npm ci (three.js, esbuild, playwright-core)"
    VERBATIM)
  set(viewer_js_sources
    ${viewer_source_dir}/build.mjs
    ${viewer_source_dir}/src/main.js
    ${viewer_source_dir}/src/timeline.js
    ${viewer_source_dir}/src/template.html)
  add_custom_command(
    OUTPUT ${viewer_binary_dir}/viewer_template.cpp ${viewer_binary_dir}/viewer_template.html
    COMMAND ${HOLDFAST_NODE_EXECUTABLE} ${viewer_source_dir}/build.mjs
            --node-modules ${viewer_binary_dir}/node_modules --out-dir ${viewer_binary_dir}
    DEPENDS ${viewer_js_sources} ${viewer_binary_dir}/node_modules/.package-lock.json
    COMMENT "viewer: esbuild bundle -> viewer_template.cpp"
    VERBATIM)
  add_custom_target(holdfast_viewer_bundle
    DEPENDS ${viewer_binary_dir}/viewer_template.cpp ${viewer_binary_dir}/node_modules/.package-lock.json)
  set_source_files_properties(${viewer_binary_dir}/viewer_template.cpp PROPERTIES
    GENERATED TRUE COMPILE_OPTIONS "-Wno-overlength-strings")
  list(APPEND view_sources ${viewer_binary_dir}/viewer_template.cpp)
  # Where the browser test finds playwright-core.
  set(HOLDFAST_VIEWER_NODE_MODULES ${viewer_binary_dir}/node_modules CACHE INTERNAL "")
  message(STATUS "holdfast: 3-D viewer bundled at build time (node ${HOLDFAST_NODE_EXECUTABLE})")
else()
  list(APPEND view_sources src/viewer_stub.cpp)
  message(STATUS "holdfast: 3-D viewer NOT built (node/npm not found or HOLDFAST_BUILD_VIEWER=OFF): "
                 "`holdfast render` writes the SVGs only")
endif()

holdfast_module(NAME view
  SOURCES ${view_sources}
  PUBLIC holdfast::plan
  PRIVATE nlohmann_json::nlohmann_json
)
target_include_directories(holdfast_view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
if(HOLDFAST_BUILD_VIEWER)
  add_dependencies(holdfast_view holdfast_viewer_bundle)
endif()
