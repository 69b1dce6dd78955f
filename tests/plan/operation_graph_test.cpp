#include "holdfast/plan/operation_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace holdfast {
namespace {

// A candidate whose keys are chosen directly: env = placement id (object pose and region),
// left/right = grasp site (or -1 for none).
Candidate make_candidate(int env, int left_site, int right_site) {
  Candidate c;
  c.T_world_object = Pose::Identity();
  c.T_world_object.translation() = Eigen::Vector3d(0.5 + 0.01 * env, 0, 0);
  EnvironmentContact e;
  e.support_face = 0;
  e.object_face = 5;
  e.region_face_m = {{-0.1, -0.1}, {0.1 - 0.01 * env, -0.1}, {0.1 - 0.01 * env, 0.1}, {-0.1, 0.1}};
  c.profile.environment = {e};
  if (left_site >= 0) {
    RobotContact r;
    r.arm = Arm::left;
    r.site = left_site;
    c.profile.robot.push_back(r);
  }
  if (right_site >= 0) {
    RobotContact r;
    r.arm = Arm::right;
    r.kind = RobotContactKind::press;
    r.site = right_site;
    c.profile.robot.push_back(r);
  }
  return c;
}

TEST(OperationGraphTest, WeightsCountContactChanges) {
  const std::vector<Candidate> cs = {make_candidate(0, -1, -1), make_candidate(0, 1, -1),
                                     make_candidate(0, 2, -1),  make_candidate(1, 2, -1),
                                     make_candidate(1, -1, 3),  make_candidate(0, -1, -1)};
  const OperationGraph g(cs, make_candidate(0, -1, -1), {{0}});
  EXPECT_EQ(g.weight(0, 0), 0);
  EXPECT_EQ(g.weight(0, 1), 1);  // left grasp added
  EXPECT_EQ(g.weight(1, 0), 1);  // removed
  EXPECT_EQ(g.weight(1, 2), 1);  // moved to another site
  EXPECT_EQ(g.weight(2, 3), 1);  // object moved, grasp kept
  EXPECT_EQ(g.weight(1, 3), 2);
  EXPECT_EQ(g.weight(3, 4), 2);  // left removed, right added, same placement
  EXPECT_EQ(g.weight(1, 4), 3);
  EXPECT_EQ(g.weight(0, 5), 0);  // another candidate with identical contacts and pose
  EXPECT_EQ(g.weight(kStartNode, 1), 1);
  EXPECT_EQ(g.weight(kStartNode, 4), 2);
}

TEST(OperationGraphTest, HandMadeOptimum) {
  // 4 operations. Candidate 0 holds ops 0-1, 1 holds 1-3, 2 holds 0-3 but costs 3 from q0.
  const std::vector<Candidate> cs = {make_candidate(0, 1, -1), make_candidate(0, 1, 2),
                                     make_candidate(5, 4, 6)};
  const Candidate q0 = make_candidate(0, -1, -1);
  const OperationGraph g(cs, q0, {{0, 2}, {0, 1, 2}, {1, 2}, {1, 2}});
  const SearchResult r = g.search();
  ASSERT_TRUE(r.found());
  // q0 -> 0 (1) -> 1 (1) = 2 < q0 -> 2 (3).
  EXPECT_EQ(r.total_weight, 2);
  EXPECT_EQ(r.start_weight, 1);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.segments[0].candidate, 0);
  EXPECT_EQ(r.segments[0].first_operation, 0);
  EXPECT_EQ(r.segments[1].candidate, 1);
  EXPECT_EQ(r.segments[1].last_operation, 3);
  EXPECT_EQ(r.configuration_changes, 1);
  EXPECT_EQ(r.switches, 2);
  EXPECT_EQ(g.sequence_cost(per_operation_candidates(r.segments)), std::make_pair(2, 2));
}

TEST(OperationGraphTest, TiesFollowTheDocumentedRule) {
  // q0 is candidate 1 (index given). Weight-1 paths with one switch: 1,1,0 / 1,0,0 / 1,1,2 /
  // 1,2,2. The last node is the lowest index (0); at node 0 of op 2 staying on 0 (reached from 1
  // at op 1) ties with switching from 1, and staying wins: 1,0,0.
  const std::vector<Candidate> cs = {make_candidate(0, 2, -1), make_candidate(0, 1, -1),
                                     make_candidate(0, 3, -1)};
  const OperationGraph g(cs, cs[1], {{1}, {0, 1, 2}, {0, 2}}, 1);
  const SearchResult r = g.search();
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.total_weight, 1);
  EXPECT_EQ(r.start_weight, 0);
  EXPECT_EQ(per_operation_candidates(r.segments), (std::vector<int>{1, 0, 0}));
  EXPECT_EQ(r.switches, 1);

  // Zero-weight switch vs staying: candidates 0 and 1 have identical contacts; staying wins.
  const std::vector<Candidate> same = {make_candidate(0, 1, -1), make_candidate(0, 1, -1)};
  const OperationGraph h(same, make_candidate(0, -1, -1), {{0, 1}, {0, 1}, {1}});
  const SearchResult s = h.search();
  EXPECT_EQ(s.total_weight, 1);
  EXPECT_EQ(s.switches, 1);  // q0 -> 1 directly: fewer switches than q0 -> 0 -> 1
  EXPECT_EQ(per_operation_candidates(s.segments), (std::vector<int>{1, 1, 1}));
}

struct Instance {
  std::vector<Candidate> candidates;
  Candidate q0;
  int q0_index = -1;
  std::vector<std::vector<int>> columns;
  std::vector<std::pair<int, int>> forbidden;
  std::vector<std::pair<int, int>> forbidden_placements;  ///< placement ids of the graph
};

Instance random_instance(std::mt19937_64& rng, bool with_forbidden) {
  auto pick = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  Instance in;
  const int n = pick(2, 7);
  for (int i = 0; i < n; ++i) {
    in.candidates.push_back(make_candidate(pick(0, 2), pick(-1, 1), pick(-1, 1)));
  }
  if (pick(0, 2) == 0) {
    in.q0_index = pick(0, n - 1);
    in.q0 = in.candidates[static_cast<std::size_t>(in.q0_index)];
  } else {
    in.q0 = make_candidate(pick(0, 2), pick(-1, 1), pick(-1, 1));
  }
  const int m = pick(1, 5);
  for (int op = 0; op < m; ++op) {
    std::vector<int> col;
    for (int i = 0; i < n; ++i) {
      if (pick(0, 1) == 1) col.push_back(i);
    }
    if (col.empty()) col.push_back(pick(0, n - 1));
    in.columns.push_back(col);
  }
  if (with_forbidden) {
    const int count = pick(1, 6);
    for (int k = 0; k < count; ++k) {
      in.forbidden.emplace_back(pick(-1, n - 1), pick(0, n - 1));
    }
  }
  return in;
}

// Exhaustive: every sequence of one candidate per column. Returns (weight, switches) or
// (-1, -1) when no sequence avoids the forbidden transitions.
std::pair<int, int> brute_force(const Instance& in, const OperationGraph& g) {
  std::set<std::pair<int, int>> forbidden;
  for (const auto& f : in.forbidden) {
    const int from = f.first == kStartNode && in.q0_index >= 0 ? in.q0_index : f.first;
    forbidden.insert({from, f.second});
  }
  std::pair<int, int> best{-1, -1};
  std::vector<int> seq(in.columns.size());
  std::function<void(std::size_t)> rec = [&](std::size_t layer) {
    if (layer == in.columns.size()) {
      int prev = in.q0_index >= 0 ? in.q0_index : kStartNode;
      for (int q : seq) {
        if (q != prev && forbidden.count({prev, q}) != 0) return;
        const std::pair<int, int> places{g.placement(prev), g.placement(q)};
        if (places.first != places.second &&
            std::find(in.forbidden_placements.begin(), in.forbidden_placements.end(), places) !=
                in.forbidden_placements.end()) {
          return;
        }
        prev = q;
      }
      const auto cost = g.sequence_cost(seq);
      if (best.first < 0 || cost < best) best = cost;
      return;
    }
    for (int q : in.columns[layer]) {
      seq[layer] = q;
      rec(layer + 1);
    }
  };
  rec(0);
  return best;
}

TEST(OperationGraphTest, EqualsBruteForceOnRandomInstances) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 2000; ++trial) {
    const bool with_forbidden = trial % 2 == 1;
    Instance in = random_instance(rng, with_forbidden);
    const OperationGraph g(in.candidates, in.q0, in.columns, in.q0_index);
    if (trial % 4 == 3) {
      // Forbidden placement pairs too (from placements of random nodes, q0's included).
      const int n = static_cast<int>(in.candidates.size());
      for (int k = 0; k < 3; ++k) {
        const int from = std::uniform_int_distribution<int>(-1, n - 1)(rng);
        const int to = std::uniform_int_distribution<int>(0, n - 1)(rng);
        in.forbidden_placements.emplace_back(g.placement(from), g.placement(to));
      }
    }
    SearchOptions options;
    options.forbidden = in.forbidden;
    options.forbidden_placements = in.forbidden_placements;
    const SearchResult r = g.search(options);
    const auto expected = brute_force(in, g);
    if (expected.first < 0) {
      ASSERT_EQ(r.status, SearchStatus::no_path) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(r.found()) << "trial " << trial;
    ASSERT_EQ(std::make_pair(r.total_weight, r.switches), expected) << "trial " << trial;
    const std::vector<int> seq = per_operation_candidates(r.segments);
    ASSERT_EQ(seq.size(), in.columns.size());
    ASSERT_EQ(g.sequence_cost(seq), expected);
    for (std::size_t op = 0; op < seq.size(); ++op) {
      ASSERT_TRUE(std::binary_search(g.column(static_cast<int>(op)).begin(),
                                     g.column(static_cast<int>(op)).end(), seq[op]));
    }
  }
}

TEST(OperationGraphTest, ForbiddenTransitionsAreAvoided) {
  const std::vector<Candidate> cs = {make_candidate(0, 1, -1), make_candidate(0, 1, 2),
                                     make_candidate(5, 4, 6)};
  const OperationGraph g(cs, make_candidate(0, -1, -1), {{0, 2}, {0, 1, 2}, {1, 2}, {1, 2}});
  SearchOptions options;
  options.forbidden = {{0, 1}};  // Alg. 1 line 8: the motion 0 -> 1 failed
  SearchResult r = g.search(options);
  ASSERT_TRUE(r.found());
  // Next best: q0 -> 0 -> 2 (1 + 3) or q0 -> 2 (3) or q0 -> 1? (1 not in column 0): q0 -> 2.
  EXPECT_EQ(r.total_weight, 3);
  EXPECT_EQ(per_operation_candidates(r.segments), (std::vector<int>{2, 2, 2, 2}));
  options.forbidden.emplace_back(kStartNode, 2);
  r = g.search(options);
  ASSERT_TRUE(r.found());
  // 0,0,2,2 and 0,2,2,2 tie (weight 4, 2 switches); at 2 of op 2 staying wins: 0,2,2,2.
  EXPECT_EQ(per_operation_candidates(r.segments), (std::vector<int>{0, 2, 2, 2}));
  EXPECT_EQ(r.total_weight, 4);
  options.forbidden.emplace_back(0, 2);
  r = g.search(options);
  EXPECT_EQ(r.status, SearchStatus::no_path);
  EXPECT_STREQ(to_string(r.status), "no_path");
}

TEST(OperationGraphTest, ForbiddenPlacementPairsRemoveAllTheirLinks) {
  // Placements A (env 0) and B (env 7); candidates 0, 1 at A, 2, 3 at B, 4 at C (env 9). Two
  // operations: column 0 holds only A's candidates, column 1 only B's and C's.
  const std::vector<Candidate> cs = {make_candidate(0, 1, -1), make_candidate(0, 2, -1),
                                     make_candidate(7, 1, -1), make_candidate(7, 2, -1),
                                     make_candidate(9, 3, 4)};
  const Candidate q0 = make_candidate(0, -1, -1);
  const OperationGraph g(cs, q0, {{0, 1}, {2, 3, 4}});
  // q0 is its own placement even though its pose and contacts equal placement A's.
  EXPECT_EQ(g.placements(), 4);
  EXPECT_EQ(g.placement(0), g.placement(1));
  EXPECT_EQ(g.placement(2), g.placement(3));
  EXPECT_NE(g.placement(0), g.placement(2));
  EXPECT_NE(g.placement(kStartNode), g.placement(0));
  EXPECT_NE(g.placement(4), g.placement(2));

  const SearchResult free_search = g.search();
  ASSERT_TRUE(free_search.found());
  // q0 -> 0 (weight 1: left grasp added) -> 2 (weight 1: the object moves, same grasp site).
  EXPECT_EQ(per_operation_candidates(free_search.segments), (std::vector<int>{0, 2}));
  EXPECT_EQ(free_search.total_weight, 2);

  // Alg. 1 lines 7-9 for a placement-level failure of 0 -> 2: every A -> B link goes (0->2,
  // 0->3, 1->2, 1->3); forbidding only the link 0 -> 2 would give 0 -> 3 or 1 -> 3 instead.
  SearchOptions options;
  options.forbidden_placements = {{g.placement(0), g.placement(2)}};
  SearchResult r = g.search(options);
  ASSERT_TRUE(r.found());
  const std::vector<int> seq = per_operation_candidates(r.segments);
  EXPECT_EQ(seq[1], 4);  // the only link left: to C (weight 3), from 0 (lowest index)
  EXPECT_EQ(seq, (std::vector<int>{0, 4}));
  EXPECT_EQ(r.total_weight, 1 + 3);
  // The reverse direction B -> A is not forbidden by (A, B): a pair is directed.
  options.forbidden_placements.emplace_back(g.placement(2), g.placement(0));
  EXPECT_EQ(per_operation_candidates(g.search(options).segments), (std::vector<int>{0, 4}));
  // With A -> C forbidden too, nothing is left.
  options.forbidden_placements.emplace_back(g.placement(1), g.placement(4));
  EXPECT_EQ(g.search(options).status, SearchStatus::no_path);
  // q0's own placement: forbidding (q0, A) disconnects the start.
  SearchOptions start_only;
  start_only.forbidden_placements = {{g.placement(kStartNode), g.placement(0)}};
  EXPECT_EQ(g.search(start_only).status, SearchStatus::no_path);
  // A pair (p, p) is ignored; ids outside [0, placements()) are programming errors.
  SearchOptions same;
  same.forbidden_placements = {{g.placement(0), g.placement(0)}};
  EXPECT_EQ(per_operation_candidates(g.search(same).segments), (std::vector<int>{0, 2}));
  SearchOptions bad;
  bad.forbidden_placements = {{0, 4}};
  try {
    (void)g.search(bad);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 4) outside [0, 4)"), std::string::npos) << e.what();
  }
}

TEST(OperationGraphTest, ManyForbiddenPlacementPairsAtTheFineSize) {
  // 1172 candidates at 400 placements x 28 operations; the replanning loop's pattern: forbid
  // the placement pairs of every change of the found sequence, search again, until 1000+ pairs.
  // Timing is printed, not asserted; the result must avoid every pair and match its cost.
  std::mt19937_64 rng(7);
  std::vector<Candidate> cs;
  for (int i = 0; i < 1172; ++i) {
    cs.push_back(make_candidate(static_cast<int>(rng() % 400), static_cast<int>(rng() % 9) - 1,
                                static_cast<int>(rng() % 5) - 1));
  }
  std::vector<std::vector<int>> columns(28);
  for (int op = 0; op < 28; ++op) {
    for (int i = 0; i < 1172; ++i) {
      if ((rng() % 3) == 0) columns[static_cast<std::size_t>(op)].push_back(i);
    }
  }
  const OperationGraph g(cs, make_candidate(0, -1, -1), columns);
  SearchOptions options;
  std::set<std::pair<int, int>> pairs;
  int searches = 0;
  double total_s = 0.0;
  double last_s = 0.0;
  const auto t_free = std::chrono::steady_clock::now();
  SearchResult r = g.search(options);
  const double free_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_free).count();
  while (r.found() && pairs.size() < 1200) {
    int prev = kStartNode;
    for (const Segment& seg : r.segments) {
      const std::pair<int, int> p{g.placement(prev), g.placement(seg.candidate)};
      if (p.first != p.second && pairs.insert(p).second) options.forbidden_placements.push_back(p);
      prev = seg.candidate;
    }
    const auto t0 = std::chrono::steady_clock::now();
    r = g.search(options);
    last_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total_s += last_s;
    ++searches;
    if (r.found()) {
      int from = kStartNode;
      for (const Segment& seg : r.segments) {
        const std::pair<int, int> p{g.placement(from), g.placement(seg.candidate)};
        ASSERT_TRUE(p.first == p.second || pairs.count(p) == 0) << "search " << searches;
        from = seg.candidate;
      }
      ASSERT_EQ(g.sequence_cost(per_operation_candidates(r.segments)),
                std::make_pair(r.total_weight, r.switches));
    }
  }
  EXPECT_GE(pairs.size(), 1000u);
  std::printf("[ timing   ] no pair: %.2f ms; %d searches up to %zu forbidden placement pairs: "
              "%.2f ms mean, last %.2f ms\n",
              1e3 * free_s, searches, pairs.size(), 1e3 * total_s / searches, 1e3 * last_s);
}

TEST(OperationGraphTest, ImpossibleOperationIsReported) {
  const std::vector<Candidate> cs = {make_candidate(0, 1, -1)};
  const OperationGraph g(cs, make_candidate(0, -1, -1), {{0}, {0}, {}, {0}});
  SearchOptions options;
  options.best_margin_per_operation = {2.0, 1.5, 0.42, 3.0};
  const SearchResult r = g.search(options);
  EXPECT_EQ(r.status, SearchStatus::operation_impossible);
  EXPECT_EQ(r.impossible_operation, 2);
  EXPECT_DOUBLE_EQ(r.best_margin, 0.42);
  EXPECT_TRUE(r.segments.empty());
  const SearchResult without = g.search();
  EXPECT_EQ(without.impossible_operation, 2);
  EXPECT_TRUE(std::isnan(without.best_margin));
}

TEST(OperationGraphTest, BadIndicesAreProgrammingErrors) {
  const std::vector<Candidate> cs = {make_candidate(0, 1, -1)};
  EXPECT_THROW(OperationGraph(cs, cs[0], {{1}}), std::invalid_argument);
  EXPECT_THROW(OperationGraph(cs, cs[0], {{0}}, 3), std::invalid_argument);
  const OperationGraph g(cs, cs[0], {{0}});
  EXPECT_THROW((void)g.weight(0, 5), std::out_of_range);
}

TEST(OperationGraphTest, LargeGraphWithoutQuadraticLinks) {
  // 20,000 candidates x 28 operations; every candidate in ~half of the columns. Not timed; it
  // only has to finish and agree with its own sequence cost.
  std::mt19937_64 rng(5);
  std::vector<Candidate> cs;
  for (int i = 0; i < 20000; ++i) {
    cs.push_back(make_candidate(static_cast<int>(rng() % 500), static_cast<int>(rng() % 9) - 1,
                                static_cast<int>(rng() % 5) - 1));
  }
  std::vector<std::vector<int>> columns(28);
  for (int op = 0; op < 28; ++op) {
    for (int i = 0; i < 20000; ++i) {
      if ((rng() % 4) == 0) columns[static_cast<std::size_t>(op)].push_back(i);
    }
  }
  const OperationGraph g(cs, make_candidate(0, -1, -1), columns);
  const SearchResult r = g.search();
  ASSERT_TRUE(r.found());
  EXPECT_EQ(g.sequence_cost(per_operation_candidates(r.segments)),
            std::make_pair(r.total_weight, r.switches));
}

}  // namespace
}  // namespace holdfast
