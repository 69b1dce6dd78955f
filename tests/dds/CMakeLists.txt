# DDS tests (issue 7). Everything that sends runs inside netns.sh: a private network namespace
# in which only lo exists, with holdfast's loopback-only configuration, so no DDS traffic can
# leave the machine.
set(HOLDFAST_NETNS ${CMAKE_CURRENT_SOURCE_DIR}/netns.sh)

# Unit tests of the module, one process (writer and reader in one participant still serialize).
# gtest_discover_tests lists and runs the cases through the target's CROSSCOMPILING_EMULATOR,
# read when the target is declared: the variable below initializes it to netns.sh.
set(CMAKE_CROSSCOMPILING_EMULATOR ${HOLDFAST_NETNS})
holdfast_test(holdfast_dds_tests
  SOURCES
    conversion_test.cpp
    participant_test.cpp
    request_regression_test.cpp
    service_test.cpp
    topics_test.cpp
  LIBS holdfast::dds)
# execute's headers only (ExecutionSample is a plain struct; nothing of execute is linked).
target_include_directories(holdfast_dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/execute/include
  ${PROJECT_SOURCE_DIR}/fuzz)  # fuzz/dds_request_bytes.hpp: the fuzzer's decoding
# `holdfast plan --publish` (apps/holdfast/publish.cpp, compiled in: the program has no library).
holdfast_test(holdfast_dds_publish_tests
  SOURCES
    publish_test.cpp
    ${PROJECT_SOURCE_DIR}/apps/holdfast/publish.cpp
  LIBS holdfast::dds CLI11::CLI11)
target_include_directories(holdfast_dds_publish_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps)
unset(CMAKE_CROSSCOMPILING_EMULATOR)

# The multi-process pair: publisher and subscriber processes in one namespace.
add_executable(holdfast_dds_peer dds_peer.cpp)
target_link_libraries(holdfast_dds_peer PRIVATE holdfast::dds)
target_include_directories(holdfast_dds_peer PRIVATE ${PROJECT_SOURCE_DIR}/execute/include)
target_compile_options(holdfast_dds_peer PRIVATE -Wall -Wextra -Wpedantic)
set(HOLDFAST_DDS_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME dds.late_joiner_gets_latched_plans
  COMMAND ${HOLDFAST_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/late_joiner.sh
          $<TARGET_FILE:holdfast_dds_peer> ${HOLDFAST_DDS_WORK})
add_test(NAME dds.state_stream_10000_complete_in_order
  COMMAND ${HOLDFAST_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/state_stream.sh
          $<TARGET_FILE:holdfast_dds_peer> ${HOLDFAST_DDS_WORK} 10000)
set_tests_properties(dds.late_joiner_gets_latched_plans dds.state_stream_10000_complete_in_order
  PROPERTIES TIMEOUT 120 RESOURCE_LOCK holdfast_dds_work)

# The service in separate processes with the example client: `holdfast serve` with the real
# planner on a small task (tests/data/dds/stool_on_stand.yaml, coarse, 100 candidates; skipped, not
# failed, while the planner finds no plan for it), and the same PlanServer with hand-built plans
# (holdfast_dds_peer serve-fake) so the plan path is always exercised.
set(HOLDFAST_DDS_SCENES ${PROJECT_SOURCE_DIR}/tests/data/dds)
if(TARGET 03_dds_client)
  foreach(mode real fake)
    add_test(NAME dds.serve_${mode}_bad_requests_late_joiner_restart
      COMMAND ${HOLDFAST_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/serve_client.sh ${mode}
              $<TARGET_FILE:holdfast> $<TARGET_FILE:03_dds_client> $<TARGET_FILE:holdfast_dds_peer>
              ${HOLDFAST_DDS_WORK} ${HOLDFAST_DDS_SCENES} stool_on_stand 100)
    set_tests_properties(dds.serve_${mode}_bad_requests_late_joiner_restart
      PROPERTIES TIMEOUT 600 RESOURCE_LOCK holdfast_dds_work SKIP_RETURN_CODE 77)
  endforeach()
endif()

# Interop with an independent vendor: a Fast DDS subscriber generated from holdfast's IDL with
# `fastddsgen -cs` (never -typeobject: shared/notes/dds.md trap 2), only when Fast DDS is found.
find_package(fastrtps CONFIG QUIET)
find_package(fastcdr CONFIG QUIET)
find_program(HOLDFAST_FASTDDSGEN fastddsgen)
if(fastrtps_FOUND AND fastcdr_FOUND AND HOLDFAST_FASTDDSGEN)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/fastdds_gen)
  set(idl ${PROJECT_SOURCE_DIR}/dds/idl/holdfast.idl)
  add_custom_command(
    OUTPUT ${gen}/holdfast.cxx ${gen}/holdfast.h ${gen}/holdfastPubSubTypes.cxx
           ${gen}/holdfastPubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND ${HOLDFAST_FASTDDSGEN} -cs -replace -d ${gen} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen -cs holdfast.idl (Fast DDS interop subscriber)"
    VERBATIM)
  add_executable(holdfast_fastdds_subscriber
    fastdds_subscriber.cpp ${gen}/holdfast.cxx ${gen}/holdfastPubSubTypes.cxx)
  target_include_directories(holdfast_fastdds_subscriber PRIVATE ${gen})
  target_link_libraries(holdfast_fastdds_subscriber PRIVATE fastrtps fastcdr)
  add_test(NAME dds.fastdds_interop_plan_and_state
    COMMAND ${HOLDFAST_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_interop.sh
            $<TARGET_FILE:holdfast_dds_peer> $<TARGET_FILE:holdfast_fastdds_subscriber>
            ${PROJECT_SOURCE_DIR}/dds/config/fastdds-loopback.xml ${HOLDFAST_DDS_WORK} 3 2000)
  set_tests_properties(dds.fastdds_interop_plan_and_state
    PROPERTIES TIMEOUT 120 RESOURCE_LOCK holdfast_dds_work)
  if(TARGET 03_dds_client)
    foreach(mode real fake)
      add_test(NAME dds.fastdds_interop_${mode}_serve
        COMMAND ${HOLDFAST_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_serve_interop.sh ${mode}
                $<TARGET_FILE:holdfast> $<TARGET_FILE:03_dds_client> $<TARGET_FILE:holdfast_dds_peer>
                $<TARGET_FILE:holdfast_fastdds_subscriber>
                ${PROJECT_SOURCE_DIR}/dds/config/fastdds-loopback.xml ${HOLDFAST_DDS_WORK}
                ${HOLDFAST_DDS_SCENES} stool_on_stand 100 50)
      set_tests_properties(dds.fastdds_interop_${mode}_serve
        PROPERTIES TIMEOUT 900 RESOURCE_LOCK holdfast_dds_work SKIP_RETURN_CODE 77)
    endforeach()
  endif()
else()
  message(STATUS "holdfast: Fast DDS or fastddsgen not found, the DDS interop test is skipped")
endif()
