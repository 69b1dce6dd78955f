# holdfast::dds — holdfast's DDS topics (Plan, ExecutionState, PlanRequest, PlanStatus) over
# Cyclone DDS's C API (issue 7). Owns Cyclone DDS (private: no Cyclone header is public).
# Links holdfast::execute (the layer below: ExecutionSample of execute/plan_verify.hpp is what the
# state stream carries).

# IDL -> C (holdfast.c/.h in the binary dir). The interface target only carries the generated
# sources and include dir into holdfast_dds, so it is linked for the build tree only and the
# export set does not need it.
idlc_generate(TARGET holdfast_dds_idl FILES idl/holdfast.idl WARNINGS no-implicit-extensibility)

# The shipped loopback-only configuration, built into the library.
file(READ config/cyclone-loopback.xml HOLDFAST_CYCLONE_LOOPBACK_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS config/cyclone-loopback.xml)
configure_file(src/loopback_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cpp @ONLY)

holdfast_module(NAME dds
  SOURCES
    src/conversion.cpp
    src/participant.cpp
    src/service.cpp
    src/topics.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cpp
  PUBLIC
    holdfast::execute
  PRIVATE
    CycloneDDS::ddsc $<BUILD_INTERFACE:holdfast_dds_idl>
)
target_include_directories(holdfast_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# For users on a real network: the configurations to start from, and the IDL for other vendors.
install(FILES config/cyclone-loopback.xml config/fastdds-loopback.xml idl/holdfast.idl
  DESTINATION ${CMAKE_INSTALL_DATADIR}/holdfast/dds)
