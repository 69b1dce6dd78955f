#pragma once
// The paper's baseline planner (Sec. V-A): for each operation in turn, keep the configuration
// held so far while it remains stable (and accessible); otherwise take the first candidate of
// Q_s's order that is (the lowest index in the operation's column). Its configuration changes
// are what Table I compares the proposed planner with.

#include <vector>

#include "holdfast/plan/operation_graph.hpp"

namespace holdfast {

/// Same result type as the search: segments, total weight (with the operation graph's weights,
/// q0's link included), configuration changes (segments - 1), switches. An empty column gives
/// operation_impossible with its index (and margin when provided).
[[nodiscard]] SearchResult plan_baseline(const OperationGraph& graph,
                                         const std::vector<double>& best_margin_per_operation = {});

}  // namespace holdfast
