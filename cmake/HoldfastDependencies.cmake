# Every third-party package holdfast uses, found once. Each is linked only by the module that
# owns it (see the module CMakeLists). The find_package lines are the ones that work with
# Debian 12's packages; scripts/install-deps.sh installs them all.

find_package(Eigen3 3.4 REQUIRED CONFIG)                 # model and up: public
find_package(yaml-cpp REQUIRED CONFIG)                   # model: scene files
find_package(urdfdom REQUIRED CONFIG)                    # model: robot description
find_package(fcl 0.7 REQUIRED CONFIG)                    # model: collision geometry
find_package(ompl 1.5 REQUIRED CONFIG)                   # plan: motion planning (no target)
find_package(Simbody 3.7 REQUIRED CONFIG)                # execute: multibody dynamics
find_package(SUNDIALS 6 REQUIRED CONFIG
  COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)  # execute: CVODE
find_package(CycloneDDS 0.10 REQUIRED CONFIG)            # dds
find_package(nlohmann_json 3 REQUIRED CONFIG)            # plan files, JSON outputs
find_package(CLI11 REQUIRED CONFIG)                      # apps

# OMPL ships no imported target; wrap it so plan/ links one name and nothing else sees it.
# Its OMPL_LIBRARIES name boost filesystem/system/serialization (installed by install-deps).
if(NOT TARGET holdfast_ompl)
  add_library(holdfast_ompl INTERFACE)
  target_include_directories(holdfast_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(holdfast_ompl INTERFACE ${OMPL_LIBRARIES})
endif()

# Simbody, with the two traps of shared/notes/dependencies.md handled here once:
#  1. Debian's libSimTKcommon was built without NDEBUG and its StateImpl.h changes layout under
#     NDEBUG: every file that includes Simbody headers is compiled with -UNDEBUG (the flag
#     comes after CMake's -DNDEBUG on the command line).
#  2. libSimTKmath exports old SUNDIALS symbols. CVODE is linked statically, before Simbody on
#     the link line, and --exclude-libs keeps the static copies out of the dynamic symbol table
#     so neither library interposes on the other.
if(NOT TARGET holdfast_simbody)
  add_library(holdfast_simbody INTERFACE)
  target_include_directories(holdfast_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
  target_compile_options(holdfast_simbody INTERFACE -UNDEBUG)
  target_link_libraries(holdfast_simbody INTERFACE
    SUNDIALS::cvode_static SUNDIALS::nvecserial_static
    SUNDIALS::sunmatrixdense_static SUNDIALS::sunlinsoldense_static
    ${Simbody_LIBRARIES})
  target_link_options(holdfast_simbody INTERFACE -Wl,--exclude-libs,ALL)
endif()

# The wrappers are part of the export set because the static module libraries link them.
install(TARGETS holdfast_ompl holdfast_simbody EXPORT holdfastTargets)
