# holdfast::plan — candidates, stability (Eq. 2), containment (Def. 1, Alg. 3), the operation
# graph and its search (Alg. 1), the baseline, motion planning. Owns OMPL (private).
holdfast_module(NAME plan
  SOURCES
    src/stable_sequence.cpp
    src/dense_lp.cpp
    src/stability.cpp
    src/stability_io.cpp
    src/json_input.cpp
    src/candidate.cpp
    src/containment.cpp
    src/find_stable.cpp
    src/operation_graph.cpp
    src/baseline.cpp
    src/access.cpp
    src/contact_regions.cpp
    src/sampler.cpp
    src/sampler_reach.cpp
    src/arm_motion.cpp
    src/slide_path.cpp
    src/press_slide.cpp
    src/manipulation.cpp
    src/plan.cpp
    src/plan_io.cpp
    src/plan_check.cpp
    src/planner.cpp
  PUBLIC
    holdfast::model
  PRIVATE
    holdfast_ompl nlohmann_json::nlohmann_json
)
