# libFuzzer targets for the input parsers (issue 9). Built only with -DHOLDFAST_BUILD_FUZZERS=ON
# and clang; configure with -DHOLDFAST_SANITIZE=address,undefined and
# -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link so the parsers themselves are instrumented
# (scripts/fuzz.sh does this).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HOLDFAST_BUILD_FUZZERS needs clang (libFuzzer); fuzz targets skipped")
  return()
endif()

function(holdfast_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${name} PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

holdfast_fuzzer(fuzz_scene_yaml LIBS holdfast::model)
holdfast_fuzzer(fuzz_urdf LIBS holdfast::model)
holdfast_fuzzer(fuzz_stability_json LIBS holdfast::plan)
holdfast_fuzzer(plan_fuzzer LIBS holdfast::plan)
holdfast_fuzzer(fuzz_dds_request LIBS holdfast::dds)
