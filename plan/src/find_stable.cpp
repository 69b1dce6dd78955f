#include "holdfast/plan/find_stable.hpp"

#include <algorithm>
#include <exception>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

namespace holdfast {

const char* to_string(FindStableMethod method) {
  return method == FindStableMethod::naive ? "naive" : "containment";
}

const char* to_string(PickOrder order) {
  switch (order) {
    case PickOrder::random:
      return "random";
    case PickOrder::middle:
      return "middle";
    default:
      return "walk";
  }
}

namespace {

void check_size(const char* what, int expected, int actual) {
  if (expected != actual) {
    throw std::invalid_argument(std::string("find_stable_configs: ") + what + " has size " +
                                std::to_string(actual) + ", expected " + std::to_string(expected));
  }
}

// Fenwick tree over positions 0..n-1 holding 0/1 (undecided or not).
void fenwick_build(std::vector<int>& tree, const std::vector<int>& values) {
  const std::size_t n = values.size();
  tree.assign(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    tree[i] += values[i - 1];
    const std::size_t parent = i + (i & (~i + 1));
    if (parent <= n) tree[parent] += tree[i];
  }
}

void fenwick_remove(std::vector<int>& tree, int position) {
  for (std::size_t i = static_cast<std::size_t>(position) + 1; i < tree.size(); i += i & (~i + 1)) {
    --tree[i];
  }
}

// Position of the k-th (0-based) remaining element.
int fenwick_find(const std::vector<int>& tree, int k) {
  std::size_t pos = 0;
  std::size_t step = 1;
  while (step * 2 < tree.size()) step *= 2;
  for (; step > 0; step /= 2) {
    if (pos + step < tree.size() && tree[pos + step] <= k) {
      pos += step;
      k -= tree[pos];
    }
  }
  return static_cast<int>(pos);  // 0-based position = (1-based pos + 1) - 1
}

}  // namespace

StableSet find_stable_configs(int n, const VerdictFn& verdict, const ContainmentGraph* graph,
                              const NodeSet* accessible, const FindStableSettings& settings,
                              FindStableWorkspace& ws) {
  if (n < 0) throw std::invalid_argument("find_stable_configs: negative candidate count");
  if (accessible != nullptr) check_size("the accessibility mask", n, accessible->size());
  StableSet result;
  result.stable.reset_size(n);

  if (settings.method == FindStableMethod::naive) {
    // Alg. 2: one solve per candidate.
    for (int q = 0; q < n; ++q) {
      if (accessible != nullptr && !accessible->test(q)) continue;
      const Verdict v = verdict(q);
      ++result.solves;
      if (v == Verdict::stable) result.stable.set(q);
      if (v == Verdict::failed) ++result.failures;
    }
    result.indices = result.stable.indices();
    return result;
  }

  if (graph == nullptr) {
    throw std::invalid_argument("find_stable_configs: the containment method needs a graph");
  }
  check_size("the containment graph", n, graph->size());

  // Alg. 3 line 2: T = every (accessible) candidate, undecided.
  NodeSet& undecided = ws.undecided;
  NodeSet& newly = ws.scratch;
  if (undecided.size() != n) undecided.reset_size(n);
  if (newly.size() != n) newly.reset_size(n);
  if (accessible != nullptr) {
    undecided = *accessible;
  } else {
    undecided.fill();
  }
  int remaining = undecided.count();

  // Pick-order state.
  std::vector<int>& order = ws.order;
  std::vector<int>& position = ws.position;
  std::size_t cursor = 0;
  std::mt19937_64 rng(settings.seed);
  const bool uses_tree = settings.pick == PickOrder::middle;
  if (settings.pick == PickOrder::walk && settings.walk_samples < 1) {
    throw std::invalid_argument("find_stable_configs: walk_samples is " +
                                std::to_string(settings.walk_samples) + ", expected >= 1");
  }
  if (settings.pick == PickOrder::random) {
    order.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    for (int i = n - 1; i > 0; --i) {  // Fisher-Yates
      std::uniform_int_distribution<int> pick(0, i);
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(pick(rng))]);
    }
  } else if (settings.pick == PickOrder::middle) {
    // Linear extension of ⊆: counting sort by number of contained candidates (a strictly
    // contained candidate contains strictly fewer), ties by index.
    std::vector<int>& bucket = ws.fenwick;  // reused as counting buckets before the tree
    bucket.assign(static_cast<std::size_t>(n) + 1, 0);
    std::vector<int> contained(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      contained[static_cast<std::size_t>(i)] = graph->contained_count(i);
      ++bucket[static_cast<std::size_t>(contained[static_cast<std::size_t>(i)])];
    }
    int sum = 0;
    for (int& b : bucket) {
      const int c = b;
      b = sum;
      sum += c;
    }
    order.resize(static_cast<std::size_t>(n));
    position.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const int p = bucket[static_cast<std::size_t>(contained[static_cast<std::size_t>(i)])]++;
      order[static_cast<std::size_t>(p)] = i;
      position[static_cast<std::size_t>(i)] = p;
    }
  }
  if (settings.pick == PickOrder::middle) {
    std::vector<int> present(static_cast<std::size_t>(n));
    for (int p = 0; p < n; ++p) {
      present[static_cast<std::size_t>(p)] = undecided.test(order[static_cast<std::size_t>(p)]) ? 1 : 0;
    }
    fenwick_build(ws.fenwick, present);
  }
  NodeSet& relatives = ws.relatives;
  NodeSet& pool = ws.pool;
  if (settings.pick == PickOrder::walk) {
    if (relatives.size() != n) relatives.reset_size(n);
    if (pool.size() != n) pool.reset_size(n);
  }
  int last = -1;
  Verdict last_verdict = Verdict::failed;
  double stable_verdicts = 1.0, unstable_verdicts = 1.0;  // Laplace-smoothed counts

  auto remove_decided = [&](int node) {
    if (uses_tree) fenwick_remove(ws.fenwick, position[static_cast<std::size_t>(node)]);
  };

  // Walk: draws from the undecided relatives across the last verdict (else from all undecided),
  // keeps the draw with the largest expected number of decided candidates.
  auto pick_walk = [&]() {
    const NodeSet* from = &undecided;
    int size = remaining;
    if (last >= 0 && last_verdict != Verdict::failed) {
      if (last_verdict == Verdict::stable) {
        graph->contained_in(last, undecided, pool);
      } else {
        graph->containers_of(last, undecided, pool);
      }
      const int c = pool.count();
      if (c > 0) {
        from = &pool;
        size = c;
      }
    }
    const double p = stable_verdicts / (stable_verdicts + unstable_verdicts);
    std::uniform_int_distribution<int> draw(0, size - 1);
    int best = -1;
    double best_score = -1.0;
    for (int k = 0; k < settings.walk_samples; ++k) {
      const int node = from->nth(draw(rng));
      double score = 0.0;
      if (settings.walk_samples > 1) {
        graph->containers_of(node, undecided, relatives);
        const int up = relatives.count();
        graph->contained_in(node, undecided, relatives);
        const int down = relatives.count();
        score = p * up + (1.0 - p) * down;
      }
      if (score > best_score) {
        best_score = score;
        best = node;
      }
    }
    return best;
  };

  while (remaining > 0) {  // Alg. 3 line 3
    // Line 4: pick an undecided candidate.
    int q = -1;
    if (settings.pick == PickOrder::random) {
      while (!undecided.test(order[cursor])) ++cursor;
      q = order[cursor];
    } else if (settings.pick == PickOrder::middle) {
      q = order[static_cast<std::size_t>(fenwick_find(ws.fenwick, remaining / 2))];
    } else {
      q = pick_walk();
    }
    // Line 5: solve Eq. 2.
    const Verdict v = verdict(q);
    ++result.solves;
    last = q;
    last_verdict = v;
    if (v == Verdict::stable) stable_verdicts += 1.0;
    if (v == Verdict::unstable) unstable_verdicts += 1.0;
    if (v == Verdict::stable) {
      // Lines 6-9, activating property (Property 1): q and all its containers are stable.
      graph->containers_of(q, undecided, newly);
      result.stable |= newly;
      result.activated += newly.count() - 1;
    } else if (v == Verdict::unstable) {
      // Lines 10-12, blocking property (Property 2): q and all it contains are unstable.
      graph->contained_in(q, undecided, newly);
      result.blocked += newly.count() - 1;
    } else {
      // A failed solve proves nothing about the relatives: decide q alone (not stable).
      ++result.failures;
      newly.clear();
      newly.set(q);
    }
    newly.for_each([&](int node) {
      remove_decided(node);
      --remaining;
    });
    undecided.subtract(newly);
  }
  result.indices = result.stable.indices();
  return result;
}

NodeSet deciding_candidates(const NodeSet& stable, const ContainmentGraph& graph,
                            const NodeSet* accessible) {
  const int n = graph.size();
  check_size("the stable set", n, stable.size());
  if (accessible != nullptr) check_size("the accessibility mask", n, accessible->size());
  NodeSet deciding(n), unstable(n), relatives(n), reverse(n);
  if (accessible != nullptr) {
    unstable = *accessible;
  } else {
    unstable.fill();
  }
  unstable.subtract(stable);
  // Minimal stable classes (downward: every stable candidate q contains is contained in q as
  // well, its class, and q is the class's lowest index); maximal unstable classes, upward.
  auto add_extremes = [&](const NodeSet& side, bool downward) {
    side.for_each([&](int q) {
      if (downward) {
        graph.contained_in(q, side, relatives);
      } else {
        graph.containers_of(q, side, relatives);
      }
      if (relatives.first() != q) return;
      if (downward) {
        graph.containers_of(q, reverse);
      } else {
        graph.contained_in(q, reverse);
      }
      relatives.subtract(reverse);
      if (!relatives.any()) deciding.set(q);
    });
  };
  add_extremes(stable, true);
  add_extremes(unstable, false);
  return deciding;
}

namespace {

// Column `op` of the operation graph (the random pick order's seed: settings.seed + op).
StableSet column(int n, int op, const OperationVerdictFn& verdict, const ContainmentGraph* graph,
                 const std::vector<NodeSet>& accessible_per_operation,
                 const FindStableSettings& settings, FindStableWorkspace& ws) {
  FindStableSettings op_settings = settings;
  op_settings.seed = settings.seed + static_cast<std::uint64_t>(op);
  const NodeSet* access = accessible_per_operation.empty()
                              ? nullptr
                              : &accessible_per_operation[static_cast<std::size_t>(op)];
  return find_stable_configs(
      n, [&verdict, op](int q) { return verdict(q, op); }, graph, access, op_settings, ws);
}

}  // namespace

std::vector<StableSet> find_stable_columns(int n, int m, const OperationVerdictFn& verdict,
                                           const ContainmentGraph* graph,
                                           const std::vector<NodeSet>& accessible_per_operation,
                                           const FindStableSettings& settings) {
  // One thread: the one copy of `verdict` is used by this thread alone.
  return find_stable_columns(
      n, m, [&verdict]() { return verdict; }, graph, accessible_per_operation, settings, 1);
}

std::vector<StableSet> find_stable_columns(int n, int m,
                                           const std::function<OperationVerdictFn()>& make_verdict,
                                           const ContainmentGraph* graph,
                                           const std::vector<NodeSet>& accessible_per_operation,
                                           const FindStableSettings& settings, int threads) {
  if (threads < 1) {
    throw std::invalid_argument("find_stable_columns: threads is " + std::to_string(threads) +
                                ", expected >= 1");
  }
  if (!accessible_per_operation.empty()) {
    check_size("accessible_per_operation", m, static_cast<int>(accessible_per_operation.size()));
  }
  std::vector<StableSet> columns(static_cast<std::size_t>(std::max(m, 0)));
  const int workers = std::max(1, std::min(threads, m));
  const auto work = [&](int first) {
    const OperationVerdictFn verdict = make_verdict();
    FindStableWorkspace ws;
    for (int op = first; op < m; op += workers)
      columns[static_cast<std::size_t>(op)] =
          column(n, op, verdict, graph, accessible_per_operation, settings, ws);
  };
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  const auto guarded = [&](int worker) {
    try {
      work(worker);
    } catch (...) {
      errors[static_cast<std::size_t>(worker)] = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < workers; ++t) helpers.emplace_back(guarded, t);
  guarded(0);
  for (std::thread& h : helpers) h.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return columns;
}

namespace {

// The mutable state of a stability verdict callable (std::function needs a copyable target, so
// copies share it; do not share one callable between threads).
struct VerdictState {
  StabilityProblem problem;
  StabilityWorkspace workspace{32, 8};
};

}  // namespace

OperationVerdictFn make_stability_verdict(const std::vector<Candidate>& candidates,
                                          const std::vector<BoxFace>& faces_object,
                                          const ObjectMass& mass,
                                          const std::vector<Operation>& operations,
                                          const StabilitySettings& settings) {
  auto state = std::make_shared<VerdictState>();
  return [&candidates, &faces_object, mass, &operations, settings, state](int q, int op) {
    const Operation& o = operations.at(static_cast<std::size_t>(op));
    build_stability_problem(candidates.at(static_cast<std::size_t>(q)).profile, faces_object,
                            mass, o.wrench_tool, o.T_object_tool, state->problem);
    const StabilityResult r = check_stability(state->problem, settings, state->workspace);
    switch (r.status) {
      case StabilityStatus::stable:
        return Verdict::stable;
      case StabilityStatus::unstable:
        return Verdict::unstable;
      default:
        return Verdict::failed;
    }
  };
}

}  // namespace holdfast
