# holdfast::plan — candidates, stability (Eq. 2), containment (Def. 1, Alg. 3), the operation
# graph and its search (Alg. 1), the baseline, motion planning. Owns OMPL (private).
holdfast_module(NAME plan
  SOURCES
    src/placeholder.cpp
  PUBLIC
    holdfast::model
  PRIVATE
    holdfast_ompl nlohmann_json::nlohmann_json
)
