#pragma once
// The operation graph (paper Sec. III-A, Alg. 1 BuildOperationGraph and GraphSearch) and its
// minimum-weight search.
//
// Column i holds the candidates stable AND accessible for operation i. A link a -> b between
// neighbouring columns weighs the contact changes (Sec. III-A-2, design.md "Edge weights"):
//   w(a, b) = [environment of a != environment of b]          (the object is moved)
//           + [left-arm contact differs] + [right-arm contact differs]
// where "environment" is the object pose T_world_object together with the environmental contacts
// (support face, object face, region), and an arm's contact is (kind, site) or none: a contact
// added, removed or moved to another site/kind costs 1. The same candidate costs 0. The initial
// configuration q0 is the start node, linked to the first column with the same weights.
//
// Forbidden links and forbidden placement pairs (SearchOptions) are handled in the same DP: the
// best predecessor is taken from the group minima, and only when that one is forbidden is the
// previous column scanned for the best allowed one (the result is the same exact minimum).
//
// The links are never built: w takes the form 3 - (number of matching keys among env, left,
// right), so the best predecessor of a node is the minimum over 8 groups of the previous column
// (one per subset of keys on which they match) plus the weight of the keys that differ. A layered
// dynamic program then costs O(8 m n) for m columns of up to n nodes.
//
// Objective and ties (deterministic): minimise the total weight; among equal weights, the fewest
// switches between different candidates (the move away from q0 counts); among those, at every
// node, staying on the same candidate is preferred, then the predecessor with the lowest candidate
// index; the last node is the lowest candidate index among the best.
//
// An OperationGraph is immutable once built and safe to share between threads.

#include <limits>
#include <utility>
#include <vector>

#include "holdfast/plan/candidate.hpp"

namespace holdfast {

/// The start node q0 in forbidden transitions.
inline constexpr int kStartNode = -1;

/// One planned configuration and the operations it holds the object for.
struct Segment {
  int candidate = -1;  ///< index into Q_s
  int first_operation = 0;
  int last_operation = 0;  ///< inclusive
};

enum class SearchStatus {
  found,                 ///< a minimum-weight sequence
  operation_impossible,  ///< some column is empty: no candidate is stable and accessible
  no_path,               ///< columns are non-empty but forbidden transitions disconnect them
};
[[nodiscard]] const char* to_string(SearchStatus status);

struct SearchOptions {
  /// Transitions (from, to) that must not be used (Alg. 1 lines 7-9: a configuration change that
  /// could not be planned). `from` may be kStartNode for the link from q0. A pair (a, a) is
  /// ignored (staying needs no motion).
  std::vector<std::pair<int, int>> forbidden;
  /// Placement pairs (placement(from), placement(to)) whose links must not be used: every link
  /// from a node at the first placement to a node at the second (Alg. 1 lines 7-9 for a change
  /// that failed for a reason of the two placements alone, e.g. no grasp can carry the object
  /// between them). Ids from OperationGraph::placement(); a pair (p, p) is ignored.
  std::vector<std::pair<int, int>> forbidden_placements;
  /// Optional, per operation: the best stability margin found over Q_s (reported for an
  /// impossible operation). Empty = not provided.
  std::vector<double> best_margin_per_operation;
};

struct SearchResult {
  SearchStatus status = SearchStatus::no_path;
  std::vector<Segment> segments;
  int total_weight = 0;           ///< sum of link weights, q0's link included
  int start_weight = 0;           ///< weight of the link q0 -> first configuration
  int configuration_changes = 0;  ///< segments.size() - 1: switches between planned configurations
  int switches = 0;               ///< switches between different candidates, q0's move included
  int impossible_operation = -1;  ///< the first empty column (operation_impossible)
  double best_margin = std::numeric_limits<double>::quiet_NaN();  ///< of that operation, if given

  [[nodiscard]] bool found() const { return status == SearchStatus::found; }
};

class OperationGraph {
 public:
  /// `columns[i]`: the candidates (indices into `candidates`) stable and accessible for operation
  /// i, any order (stored sorted, duplicates removed). `q0_index`: q0's index in `candidates` if
  /// q0 is one of them (staying on it from the start then costs nothing), else -1.
  /// Throws std::invalid_argument for an index outside `candidates`.
  OperationGraph(const std::vector<Candidate>& candidates, const Candidate& q0,
                 std::vector<std::vector<int>> columns, int q0_index = -1);

  int candidates() const { return n_; }
  int operations() const { return static_cast<int>(columns_.size()); }
  const std::vector<int>& column(int operation) const;

  /// The placement of a node (candidate index or kStartNode): a dense id of the object pose
  /// together with the environment contacts (the "environment" key of the weights), in
  /// [0, placements()). q0 is its own placement unless it is one of the candidates (q0_index).
  [[nodiscard]] int placement(int candidate_or_start) const;
  [[nodiscard]] int placements() const { return placement_count_; }

  /// Link weight from `from` (a candidate index or kStartNode) to candidate `to`.
  [[nodiscard]] int weight(int from, int to) const;

  /// GraphSearch (Alg. 1 line 3) by the layered dynamic program described above.
  [[nodiscard]] SearchResult search(const SearchOptions& options = {}) const;

  /// Total weight and switches of a given per-operation sequence of candidates (tests, baseline).
  [[nodiscard]] std::pair<int, int> sequence_cost(const std::vector<int>& per_operation) const;

 private:
  int node_of(int candidate_or_start) const;

  int n_ = 0;
  int start_node_ = 0;  ///< q0's node id: q0_index, or n_ when q0 is not in Q_s
  std::vector<std::vector<int>> columns_;
  std::vector<int> env_key_, left_key_, right_key_;  ///< per node (n_ + 1 entries)
  std::vector<int> placement_;                        ///< per node (n_ + 1 entries)
  int placement_count_ = 0;
  /// group_[s][node]: dense id of the node's keys restricted to subset s (bit 0 env, 1 left,
  /// 2 right); group_count_[s] ids.
  std::vector<int> group_[8];
  int group_count_[8] = {};
};

/// Converts the search result's segments to a per-operation candidate list.
[[nodiscard]] std::vector<int> per_operation_candidates(const std::vector<Segment>& segments);

/// Compresses a per-operation candidate list into segments.
[[nodiscard]] std::vector<Segment> segments_of(const std::vector<int>& per_operation);

}  // namespace holdfast
