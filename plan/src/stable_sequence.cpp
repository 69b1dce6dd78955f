#include "holdfast/plan/stable_sequence.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "holdfast/plan/baseline.hpp"

namespace holdfast {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The access masks as one candidate set per operation (find_stable_columns' form).
std::vector<NodeSet> access_per_operation(const std::vector<AccessMask>& access, int n, int m) {
  std::vector<NodeSet> sets;
  if (access.empty()) return sets;
  sets.assign(static_cast<std::size_t>(m), NodeSet(n));
  for (int c = 0; c < n; ++c) {
    const AccessMask& mask = access[static_cast<std::size_t>(c)];
    if (mask.size() != static_cast<std::size_t>(m)) {
      throw std::invalid_argument("plan_stable_sequence: access mask of candidate " +
                                  std::to_string(c) + " covers " + std::to_string(mask.size()) +
                                  " operations, the task has " + std::to_string(m));
    }
    for (int k = 0; k < m; ++k) {
      if (mask.test(static_cast<std::size_t>(k))) sets[static_cast<std::size_t>(k)].set(c);
    }
  }
  return sets;
}

// The best stability margin (largest resisted scale of the wrench) any accessible candidate has
// for one operation: what an impossible task reports beside the operation's index.
double best_margin(const std::vector<Candidate>& candidates, const std::vector<NodeSet>& accessible,
                   const ObjectModel& object, double gravity_mps2, const Operation& operation,
                   int operation_index, const StabilitySettings& settings) {
  double best = -std::numeric_limits<double>::infinity();
  const ObjectMass mass{object.mass_kg(), object.com_object_m(), gravity_mps2};
  StabilityProblem problem;
  for (int c = 0; c < static_cast<int>(candidates.size()); ++c) {
    if (!accessible.empty() && !accessible[static_cast<std::size_t>(operation_index)].test(c)) {
      continue;
    }
    build_stability_problem(candidates[static_cast<std::size_t>(c)].profile, object.faces(), mass,
                            operation, problem);
    const StabilityResult result = check_stability(problem, settings, StabilityQuery{false, true});
    if (result.status != StabilityStatus::numerical_failure && result.margin > best) {
      best = result.margin;
    }
  }
  return best;
}

std::vector<Operation> scaled_operations(std::vector<Operation> operations, double scale) {
  if (!(scale >= 1.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("plan_stable_sequence: stability.required_margin is " +
                                std::to_string(scale) + ", must be finite and >= 1");
  }
  for (Operation& o : operations) {
    o.wrench_tool.force_N *= scale;
    o.wrench_tool.torque_Nm *= scale;
  }
  return operations;
}

}  // namespace

StableSequence plan_stable_sequence(const std::vector<Candidate>& candidates,
                                    const std::vector<AccessMask>& access, const Candidate& q0,
                                    const ObjectModel& object, const TaskModel& task,
                                    double gravity_mps2, const StableSequenceSettings& settings) {
  const int n = static_cast<int>(candidates.size());
  const int m = static_cast<int>(task.operations.size());
  if (!access.empty() && access.size() != candidates.size()) {
    throw std::invalid_argument("plan_stable_sequence: " + std::to_string(access.size()) +
                                " access masks for " + std::to_string(n) + " candidates");
  }
  StableSequenceStats stats;
  stats.candidates = n;
  stats.operations = m;
  const std::vector<NodeSet> accessible = access_per_operation(access, n, m);

  // Def. 1 depends on the friction model (the patch model needs equal regions).
  ContainmentSettings containment_settings = settings.containment;
  containment_settings.friction_model = settings.stability.friction_model;
  ContainmentGraph containment;
  const bool use_containment = settings.find_stable.method == FindStableMethod::containment;
  if (!use_containment && settings.measure_fewest_solves) {
    containment = ContainmentGraph::build(candidates, containment_settings);  // not timed
  }
  const auto graph_start = std::chrono::steady_clock::now();
  if (use_containment) {
    containment = ContainmentGraph::build(candidates, containment_settings);  // Alg. 3 line 2
    stats.containment_graph_s = seconds_since(graph_start);
  }

  // BuildOperationGraph lines 2-3: one column of stable, accessible candidates per operation;
  // stable with the required margin = stable under the wrenches scaled by it.
  const ObjectMass mass{object.mass_kg(), object.com_object_m(), gravity_mps2};
  const std::vector<Operation> required =
      scaled_operations(task.operations, settings.stability.required_margin);
  const auto make_verdict = [&]() {
    return make_stability_verdict(candidates, object.faces(), mass, required, settings.stability);
  };
  const auto columns_start = std::chrono::steady_clock::now();
  const std::vector<StableSet> columns =
      find_stable_columns(n, m, make_verdict, use_containment ? &containment : nullptr,
                          accessible, settings.find_stable, settings.threads);
  stats.columns_s = seconds_since(columns_start);

  std::vector<std::vector<int>> column_indices;
  column_indices.reserve(columns.size());
  for (const StableSet& column : columns) {
    stats.solves += column.solves;
    stats.activated += column.activated;
    stats.blocked += column.blocked;
    stats.failures += column.failures;
    column_indices.push_back(column.indices);
  }
  // Lines 4-10: the links are implicit (operation_graph.hpp); building means grouping the keys.
  OperationGraph graph(candidates, q0, std::move(column_indices));
  stats.graph_s = seconds_since(graph_start);
  if (settings.measure_fewest_solves) {  // after the clock: a yardstick, not planning
    stats.fewest_solves = 0;
    for (int op = 0; op < m; ++op) {
      const NodeSet* access =
          accessible.empty() ? nullptr : &accessible[static_cast<std::size_t>(op)];
      stats.fewest_solves +=
          deciding_candidates(columns[static_cast<std::size_t>(op)].stable, containment, access)
              .count();
    }
  }

  const auto search_start = std::chrono::steady_clock::now();
  SearchResult proposed = graph.search();  // Alg. 1 line 3
  stats.search_s = seconds_since(search_start);
  SearchResult baseline = plan_baseline(graph);
  if (proposed.status == SearchStatus::operation_impossible) {
    const int k = proposed.impossible_operation;
    proposed.best_margin = best_margin(candidates, accessible, object, gravity_mps2,
                                       task.operations[static_cast<std::size_t>(k)], k,
                                       settings.stability);
    baseline.best_margin = proposed.best_margin;
  }
  return StableSequence{std::move(graph), std::move(proposed), std::move(baseline), stats};
}

int configuration_changes(const SearchResult& result) { return result.switches; }

}  // namespace holdfast
