#pragma once
// PlanStableSequence without the motions (Alg. 1, lines 2-3): build the operation graph over a
// sampled Q_s — FindStableConfigs per operation (Alg. 2 or Alg. 3) — and search it for the
// minimal sequence of configurations; the paper's baseline on the same columns; and the figures
// Tables I-III report. The motion layer (PlanConfigChange, lines 5-9) calls search() again with
// forbidden transitions.

#include <vector>

#include "holdfast/model/object.hpp"
#include "holdfast/model/settings.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/access.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/containment.hpp"
#include "holdfast/plan/find_stable.hpp"
#include "holdfast/plan/operation_graph.hpp"

namespace holdfast {

struct StableSequenceSettings {
  FindStableSettings find_stable;  ///< naive (Alg. 2) or containment (Alg. 3), pick order
  StabilitySettings stability;
  ContainmentSettings containment;
  /// Also count the fewest solves any pick order could have needed (deciding_candidates per
  /// column; builds the containment graph for the naive method too). For benchmarks.
  bool measure_fewest_solves = false;
  /// Threads sharing out the columns (FindStableConfigs per operation); the same columns and
  /// solve counts for every value. holdfast bench measures one (Table II: single-threaded).
  int threads = 1;
};

/// What building and searching the operation graph cost.
struct StableSequenceStats {
  int candidates = 0;
  int operations = 0;
  double containment_graph_s = 0.0;  ///< Table III (0 for the naive method)
  double columns_s = 0.0;            ///< FindStableConfigs over all operations
  double graph_s = 0.0;              ///< Table II: building the operation graph (columns included)
  double search_s = 0.0;             ///< GraphSearch
  long long solves = 0;              ///< stability checks (Eq. 2) actually solved
  long long activated = 0;           ///< decided stable by Property 1
  long long blocked = 0;             ///< decided unstable by Property 2
  long long failures = 0;            ///< numerical failures
  long long fewest_solves = -1;      ///< deciding_candidates over the columns (-1: not measured)
};

struct StableSequence {
  OperationGraph graph;
  SearchResult proposed;  ///< the minimal sequence (Alg. 1 line 3)
  SearchResult baseline;  ///< the paper's baseline on the same columns
  StableSequenceStats stats;
};

/// Builds the operation graph of `task` over `candidates` (with their per-operation access
/// masks; empty = all accessible) and searches it from q0. A column holds the candidates whose
/// margin for its operation is at least settings.stability.required_margin (Eq. 2 under the
/// wrench scaled by it; std::invalid_argument when it is not finite and >= 1). When an operation has no stable,
/// accessible candidate, the results say which (impossible_operation) and carry the best margin
/// any accessible candidate has for it (-inf when none is accessible). The object's faces and mass come from
/// `object`; gravity's magnitude from `gravity_mps2`. Deterministic for the settings' seed.
/// Throws std::invalid_argument when `access` is neither empty nor one mask per candidate.
[[nodiscard]] StableSequence plan_stable_sequence(const std::vector<Candidate>& candidates,
                                                  const std::vector<AccessMask>& access,
                                                  const Candidate& q0, const ObjectModel& object,
                                                  const TaskModel& task, double gravity_mps2,
                                                  const StableSequenceSettings& settings);

/// Counts the configuration changes of a sequence the way the paper's Table I does: every move
/// to a different configuration, the one from q0 included.
[[nodiscard]] int configuration_changes(const SearchResult& result);

}  // namespace holdfast
