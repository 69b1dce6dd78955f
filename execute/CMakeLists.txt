# holdfast::execute — the dynamic execution check (issue 10): Simbody multibody dynamics with the
# project's own box contact, integrated by SUNDIALS CVODE. Owns Simbody + SUNDIALS (private,
# through holdfast_simbody: -UNDEBUG and the static CVODE link; no Simbody header is public).
holdfast_module(NAME execute
  SOURCES
    src/box_contact.cpp
    src/candidate_check.cpp
    src/cvode_simbody.cpp
    src/operation_check.cpp
    src/physics_scene.cpp
    src/plan_verify.cpp
    src/robot_dynamics.cpp
    src/robot_tree.cpp
    src/scene_builders.cpp
    src/simulation.cpp
  PUBLIC
    holdfast::plan
  PRIVATE
    holdfast_simbody
)
