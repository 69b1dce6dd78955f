#include "holdfast/plan/operation_graph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace holdfast {

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::found:
      return "found";
    case SearchStatus::operation_impossible:
      return "operation_impossible";
    default:
      return "no_path";
  }
}

namespace {

template <class T>
void append_value(std::string& key, const T& value) {
  key.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Poses and regions compared at 1 nm / 1e-9 (rotation entries): bit noise is not a move.
std::int64_t quantize(double x) { return std::llround(x * 1e9); }

std::string environment_key(const Candidate& c) {
  std::string key;
  const Eigen::Matrix4d& M = c.T_world_object.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 4; ++k) append_value(key, quantize(M(r, k)));
  }
  std::vector<std::string> parts;
  for (const EnvironmentContact& e : c.profile.environment) {
    std::string part;
    append_value(part, e.support_face);
    append_value(part, e.object_face);
    for (const Eigen::Vector2d& v : e.region_face_m) {
      append_value(part, quantize(v.x()));
      append_value(part, quantize(v.y()));
    }
    parts.push_back(std::move(part));
  }
  std::sort(parts.begin(), parts.end());
  for (const std::string& p : parts) {
    append_value(key, p.size());
    key += p;
  }
  return key;
}

std::string arm_key(const Candidate& c, Arm arm) {
  const RobotContact* rc = robot_contact(c.profile, arm);
  std::string key;
  if (rc == nullptr) return key;  // "none"
  append_value(key, static_cast<int>(rc->kind));
  append_value(key, rc->site);
  return key;
}

int dense_id(std::unordered_map<std::string, int>& ids, std::string key) {
  auto [it, inserted] = ids.emplace(std::move(key), static_cast<int>(ids.size()));
  (void)inserted;
  return it->second;
}

constexpr int kInf = std::numeric_limits<int>::max() / 4;

// Cost of reaching a node: (weight, switches), then "stay before switch", then predecessor id.
struct Cost {
  int weight = kInf;
  int switches = kInf;
  int is_switch = 1;
  int pred = std::numeric_limits<int>::max();
  bool operator<(const Cost& o) const {
    if (weight != o.weight) return weight < o.weight;
    if (switches != o.switches) return switches < o.switches;
    if (is_switch != o.is_switch) return is_switch < o.is_switch;
    return pred < o.pred;
  }
};

std::uint64_t pair_key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

}  // namespace

OperationGraph::OperationGraph(const std::vector<Candidate>& candidates, const Candidate& q0,
                               std::vector<std::vector<int>> columns, int q0_index)
    : n_(static_cast<int>(candidates.size())), columns_(std::move(columns)) {
  if (q0_index < -1 || q0_index >= n_) {
    throw std::invalid_argument("OperationGraph: q0_index " + std::to_string(q0_index) +
                                " outside [-1, " + std::to_string(n_) + ")");
  }
  start_node_ = q0_index >= 0 ? q0_index : n_;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    std::vector<int>& col = columns_[i];
    std::sort(col.begin(), col.end());
    col.erase(std::unique(col.begin(), col.end()), col.end());
    if (!col.empty() && (col.front() < 0 || col.back() >= n_)) {
      throw std::invalid_argument("OperationGraph: column " + std::to_string(i) +
                                  " holds a candidate index outside [0, " + std::to_string(n_) +
                                  ")");
    }
  }

  // Keys per node; node n_ is q0 when it is not one of the candidates.
  const std::size_t nodes = static_cast<std::size_t>(n_) + 1;
  env_key_.resize(nodes);
  left_key_.resize(nodes);
  right_key_.resize(nodes);
  std::unordered_map<std::string, int> env_ids, arm_ids;
  arm_ids.emplace(std::string(), 0);  // "no contact" is id 0
  for (std::size_t node = 0; node < nodes; ++node) {
    const Candidate& c = node < candidates.size() ? candidates[node] : q0;
    env_key_[node] = dense_id(env_ids, environment_key(c));
    left_key_[node] = dense_id(arm_ids, arm_key(c, Arm::left));
    right_key_[node] = dense_id(arm_ids, arm_key(c, Arm::right));
  }
  // Placements: the environment key, except that q0 (when not in Q_s) is its own placement.
  placement_ = env_key_;
  placement_count_ = static_cast<int>(env_ids.size());
  if (start_node_ == n_) placement_[static_cast<std::size_t>(n_)] = placement_count_++;
  if (arm_ids.size() >= (std::size_t{1} << 16)) {
    throw std::invalid_argument("OperationGraph: more than 65535 distinct arm contacts");
  }
  // Dense group ids for each subset of keys (bit 0 env, bit 1 left, bit 2 right).
  for (int s = 0; s < 8; ++s) {
    std::unordered_map<std::uint64_t, int> ids;
    group_[s].resize(nodes);
    for (std::size_t node = 0; node < nodes; ++node) {
      std::uint64_t key = 0;
      if (s & 1) key |= static_cast<std::uint64_t>(env_key_[node]) << 32;
      if (s & 2) key |= static_cast<std::uint64_t>(left_key_[node]) << 16;
      if (s & 4) key |= static_cast<std::uint64_t>(right_key_[node]);
      auto [it, inserted] = ids.emplace(key, static_cast<int>(ids.size()));
      (void)inserted;
      group_[s][node] = it->second;
    }
    group_count_[s] = static_cast<int>(ids.size());
  }
}

const std::vector<int>& OperationGraph::column(int operation) const {
  return columns_.at(static_cast<std::size_t>(operation));
}

int OperationGraph::node_of(int candidate_or_start) const {
  if (candidate_or_start == kStartNode) return start_node_;
  if (candidate_or_start < 0 || candidate_or_start >= n_) {
    throw std::out_of_range("OperationGraph: candidate " + std::to_string(candidate_or_start) +
                            " outside [0, " + std::to_string(n_) + ")");
  }
  return candidate_or_start;
}

int OperationGraph::placement(int candidate_or_start) const {
  return placement_[static_cast<std::size_t>(node_of(candidate_or_start))];
}

int OperationGraph::weight(int from, int to) const {
  const std::size_t a = static_cast<std::size_t>(node_of(from));
  const std::size_t b = static_cast<std::size_t>(node_of(to));
  if (a == b) return 0;
  return (env_key_[a] != env_key_[b]) + (left_key_[a] != left_key_[b]) +
         (right_key_[a] != right_key_[b]);
}

std::pair<int, int> OperationGraph::sequence_cost(const std::vector<int>& per_operation) const {
  int total = 0;
  int switches = 0;
  int prev = kStartNode;
  for (int q : per_operation) {
    total += weight(prev, q);
    if (node_of(prev) != node_of(q)) ++switches;
    prev = q;
  }
  return {total, switches};
}

SearchResult OperationGraph::search(const SearchOptions& options) const {
  SearchResult result;
  const int m = operations();
  for (int i = 0; i < m; ++i) {
    if (columns_[static_cast<std::size_t>(i)].empty()) {
      result.status = SearchStatus::operation_impossible;
      result.impossible_operation = i;
      if (static_cast<std::size_t>(i) < options.best_margin_per_operation.size()) {
        result.best_margin = options.best_margin_per_operation[static_cast<std::size_t>(i)];
      }
      return result;
    }
  }
  if (m == 0) {
    result.status = SearchStatus::found;
    return result;
  }

  const std::size_t nodes = static_cast<std::size_t>(n_) + 1;
  std::unordered_set<std::uint64_t> forbidden;
  std::vector<char> has_forbidden_in(nodes, 0);
  for (const auto& [from, to] : options.forbidden) {
    const int a = node_of(from);
    const int b = node_of(to);
    if (a == b) continue;
    forbidden.insert(pair_key(a, b));
    has_forbidden_in[static_cast<std::size_t>(b)] = 1;
  }
  // Forbidden placement pairs (a hash set; a flag per placement that has one coming in).
  std::unordered_set<std::uint64_t> place_forbidden;
  std::vector<char> place_has_forbidden_in(static_cast<std::size_t>(placement_count_), 0);
  for (const auto& [pa, pb] : options.forbidden_placements) {
    if (pa < 0 || pb < 0 || pa >= placement_count_ || pb >= placement_count_) {
      throw std::out_of_range("OperationGraph::search: forbidden placement pair (" +
                              std::to_string(pa) + ", " + std::to_string(pb) +
                              ") outside [0, " + std::to_string(placement_count_) + ")");
    }
    if (pa == pb) continue;
    place_forbidden.insert(pair_key(pa, pb));
    place_has_forbidden_in[static_cast<std::size_t>(pb)] = 1;
  }
  // Whether the link a -> b (a != b) may be used.
  const auto allowed = [&](int a, int b) {
    const int pb = placement_[static_cast<std::size_t>(b)];
    if (place_has_forbidden_in[static_cast<std::size_t>(pb)] &&
        place_forbidden.count(pair_key(placement_[static_cast<std::size_t>(a)], pb)) != 0) {
      return false;
    }
    return !has_forbidden_in[static_cast<std::size_t>(b)] || forbidden.count(pair_key(a, b)) == 0;
  };

  // Layer state: cost of each node of the previous / current column (stamped by layer).
  std::vector<int> prev_w(nodes, kInf), prev_s(nodes, kInf), prev_stamp(nodes, -1);
  std::vector<int> cur_w(nodes, kInf), cur_s(nodes, kInf), cur_stamp(nodes, -1);
  std::array<std::vector<Cost>, 8> best;
  std::array<std::vector<int>, 8> best_stamp;
  for (int s = 0; s < 8; ++s) {
    best[static_cast<std::size_t>(s)].resize(static_cast<std::size_t>(group_count_[s]));
    best_stamp[static_cast<std::size_t>(s)].assign(static_cast<std::size_t>(group_count_[s]), -1);
  }
  std::vector<std::vector<int>> pred(static_cast<std::size_t>(m));
  const std::vector<int> start_column{start_node_};
  prev_w[static_cast<std::size_t>(start_node_)] = 0;
  prev_s[static_cast<std::size_t>(start_node_)] = 0;
  prev_stamp[static_cast<std::size_t>(start_node_)] = 0;

  for (int layer = 0; layer < m; ++layer) {
    const std::vector<int>& P = layer == 0 ? start_column : columns_[static_cast<std::size_t>(layer - 1)];
    const std::vector<int>& C = columns_[static_cast<std::size_t>(layer)];
    // Group minima of the previous column (a node that is unreachable takes no part).
    for (int a : P) {
      const std::size_t ua = static_cast<std::size_t>(a);
      if (prev_stamp[ua] != layer || prev_w[ua] >= kInf) continue;
      const Cost own{prev_w[ua], prev_s[ua], 0, a};
      for (int s = 0; s < 8; ++s) {
        const std::size_t g = static_cast<std::size_t>(group_[s][ua]);
        Cost& slot = best[static_cast<std::size_t>(s)][g];
        int& stamp = best_stamp[static_cast<std::size_t>(s)][g];
        if (stamp != layer || own < slot) {
          slot = own;
          stamp = layer;
        }
      }
    }
    std::vector<int>& layer_pred = pred[static_cast<std::size_t>(layer)];
    layer_pred.assign(C.size(), -1);
    for (std::size_t k = 0; k < C.size(); ++k) {
      const int b = C[k];
      const std::size_t ub = static_cast<std::size_t>(b);
      Cost bestc;
      const bool in_prev = prev_stamp[ub] == layer && prev_w[ub] < kInf;
      if (in_prev) bestc = Cost{prev_w[ub], prev_s[ub], 0, b};  // stay: weight 0
      // The best switch by the group minima (exact: every node of P is in the group of the keys
      // it shares with b, at its true weight).
      Cost switch_c;
      for (int s = 0; s < 8; ++s) {
        const std::size_t g = static_cast<std::size_t>(group_[s][ub]);
        if (best_stamp[static_cast<std::size_t>(s)][g] != layer) continue;
        const Cost& slot = best[static_cast<std::size_t>(s)][g];
        // Matching on the keys of s, differing (at most) on the others.
        const int w = 3 - __builtin_popcount(static_cast<unsigned>(s));
        const Cost c{slot.weight + w, slot.switches + 1, 1, slot.pred};
        if (c < switch_c) switch_c = c;
      }
      // The minimum is unique (ties end on the predecessor id): if it is allowed it is the best
      // allowed one; else (rare) scan the previous column, skipping forbidden links.
      if (switch_c < bestc && switch_c.weight < kInf && !allowed(switch_c.pred, b)) {
        for (int a : P) {
          const std::size_t ua = static_cast<std::size_t>(a);
          if (a == b || prev_stamp[ua] != layer || prev_w[ua] >= kInf) continue;
          if (!allowed(a, b)) continue;
          const int w = (env_key_[ua] != env_key_[ub]) + (left_key_[ua] != left_key_[ub]) +
                        (right_key_[ua] != right_key_[ub]);
          const Cost c{prev_w[ua] + w, prev_s[ua] + 1, 1, a};
          if (c < bestc) bestc = c;
        }
      } else if (switch_c < bestc) {
        bestc = switch_c;
      }
      cur_stamp[ub] = layer + 1;
      cur_w[ub] = bestc.weight;
      cur_s[ub] = bestc.switches;
      layer_pred[k] = bestc.weight < kInf ? bestc.pred : -1;
    }
    std::swap(prev_w, cur_w);
    std::swap(prev_s, cur_s);
    std::swap(prev_stamp, cur_stamp);
  }

  // The best last node: least (weight, switches), then lowest index.
  const std::vector<int>& last = columns_.back();
  int best_k = -1;
  for (std::size_t k = 0; k < last.size(); ++k) {
    const std::size_t u = static_cast<std::size_t>(last[k]);
    if (prev_w[u] >= kInf) continue;
    if (best_k < 0) {
      best_k = static_cast<int>(k);
      continue;
    }
    const std::size_t ub = static_cast<std::size_t>(last[static_cast<std::size_t>(best_k)]);
    if (prev_w[u] < prev_w[ub] || (prev_w[u] == prev_w[ub] && prev_s[u] < prev_s[ub])) {
      best_k = static_cast<int>(k);
    }
  }
  if (best_k < 0) {
    result.status = SearchStatus::no_path;
    return result;
  }
  result.total_weight = prev_w[static_cast<std::size_t>(last[static_cast<std::size_t>(best_k)])];
  result.switches = prev_s[static_cast<std::size_t>(last[static_cast<std::size_t>(best_k)])];

  // Walk the predecessors back.
  std::vector<int> sequence(static_cast<std::size_t>(m));
  int k = best_k;
  for (int layer = m - 1; layer >= 0; --layer) {
    const std::vector<int>& C = columns_[static_cast<std::size_t>(layer)];
    const int node = C[static_cast<std::size_t>(k)];
    sequence[static_cast<std::size_t>(layer)] = node;
    const int p = pred[static_cast<std::size_t>(layer)][static_cast<std::size_t>(k)];
    if (layer > 0) {
      const std::vector<int>& P = columns_[static_cast<std::size_t>(layer - 1)];
      k = static_cast<int>(std::lower_bound(P.begin(), P.end(), p) - P.begin());
    }
  }
  result.status = SearchStatus::found;
  result.segments = segments_of(sequence);
  result.start_weight = weight(kStartNode, sequence.front());
  result.configuration_changes = static_cast<int>(result.segments.size()) - 1;
  return result;
}

std::vector<int> per_operation_candidates(const std::vector<Segment>& segments) {
  std::vector<int> out;
  for (const Segment& s : segments) {
    for (int op = s.first_operation; op <= s.last_operation; ++op) out.push_back(s.candidate);
  }
  return out;
}

std::vector<Segment> segments_of(const std::vector<int>& per_operation) {
  std::vector<Segment> segments;
  for (std::size_t i = 0; i < per_operation.size(); ++i) {
    const int q = per_operation[i];
    if (!segments.empty() && segments.back().candidate == q) {
      segments.back().last_operation = static_cast<int>(i);
    } else {
      segments.push_back(Segment{q, static_cast<int>(i), static_cast<int>(i)});
    }
  }
  return segments;
}

}  // namespace holdfast
