#include "holdfast/plan/baseline.hpp"

#include <algorithm>

namespace holdfast {

SearchResult plan_baseline(const OperationGraph& graph,
                           const std::vector<double>& best_margin_per_operation) {
  SearchResult result;
  const int m = graph.operations();
  std::vector<int> sequence;
  sequence.reserve(static_cast<std::size_t>(m));
  int held = -1;
  for (int op = 0; op < m; ++op) {
    const std::vector<int>& column = graph.column(op);  // sorted: Q_s's order
    if (column.empty()) {
      result.status = SearchStatus::operation_impossible;
      result.impossible_operation = op;
      if (static_cast<std::size_t>(op) < best_margin_per_operation.size()) {
        result.best_margin = best_margin_per_operation[static_cast<std::size_t>(op)];
      }
      return result;
    }
    if (held < 0 || !std::binary_search(column.begin(), column.end(), held)) {
      held = column.front();  // the first stable candidate in Q_s's order
    }
    sequence.push_back(held);
  }
  result.status = SearchStatus::found;
  if (m == 0) return result;
  result.segments = segments_of(sequence);
  const auto [total, switches] = graph.sequence_cost(sequence);
  result.total_weight = total;
  result.switches = switches;
  result.start_weight = graph.weight(kStartNode, sequence.front());
  result.configuration_changes = static_cast<int>(result.segments.size()) - 1;
  return result;
}

}  // namespace holdfast
