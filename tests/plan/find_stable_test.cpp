#include "holdfast/plan/find_stable.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "plan/synthetic_board.hpp"

namespace holdfast {
namespace {

using testing::paper_containment;
using testing::paper_stability;

using testing::make_synthetic_board;
using testing::SyntheticBoard;
using testing::SyntheticBoardSpec;

SyntheticBoard small_board() {
  SyntheticBoardSpec spec;
  spec.overhang_steps_u = 5;
  spec.overhang_steps_v = 3;
  spec.overhang_steps_nu = 3;
  spec.overhang_step_m = 0.04;
  spec.robot_choices = 7;
  return make_synthetic_board(spec);
}

// Random operations on the board (more variety than the fixed task).
std::vector<Operation> random_operations(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Operation> ops;
  for (int i = 0; i < count; ++i) {
    Operation op;
    op.T_object_tool = Pose::Identity();
    op.T_object_tool.linear() = rotation_from_rpy(Eigen::Vector3d(M_PI + 0.3 * u(rng), 0.3 * u(rng), 3 * u(rng)));
    op.T_object_tool.translation() = Eigen::Vector3d(0.28 * u(rng), 0.18 * u(rng), 0.01);
    op.wrench_tool.force_N = Eigen::Vector3d(15 * u(rng), 15 * u(rng), 25 + 20 * u(rng));
    op.wrench_tool.torque_Nm = Eigen::Vector3d(0, 0, 0.3 * u(rng));
    ops.push_back(op);
  }
  return ops;
}

struct Strategy {
  FindStableMethod method;
  PickOrder pick;
  std::uint64_t seed;
};

const Strategy kStrategies[] = {
    {FindStableMethod::naive, PickOrder::random, 1},
    {FindStableMethod::containment, PickOrder::random, 1},
    {FindStableMethod::containment, PickOrder::random, 99},
    {FindStableMethod::containment, PickOrder::middle, 1},
    {FindStableMethod::containment, PickOrder::walk, 1},
    {FindStableMethod::containment, PickOrder::walk, 7},
};

void expect_identical_sets(const SyntheticBoard& board, const std::vector<Operation>& ops,
                           bool with_access, int& naive_solves, int& random_solves,
                           int& middle_solves, int& walk_solves) {
  const int n = static_cast<int>(board.candidates.size());
  const int m = static_cast<int>(ops.size());
  const ContainmentGraph graph = ContainmentGraph::build(board.candidates, paper_containment());
  const OperationVerdictFn verdict =
      make_stability_verdict(board.candidates, board.faces, board.mass, ops, paper_stability());
  std::vector<NodeSet> access;
  if (with_access) access.assign(board.accessible.begin(), board.accessible.begin() + m);
  std::vector<std::vector<StableSet>> results;
  for (const Strategy& s : kStrategies) {
    FindStableSettings settings;
    settings.method = s.method;
    settings.pick = s.pick;
    settings.seed = s.seed;
    results.push_back(find_stable_columns(n, m, verdict, &graph, access, settings));
  }
  naive_solves = random_solves = middle_solves = walk_solves = 0;
  int stable_total = 0;
  for (int op = 0; op < m; ++op) {
    const StableSet& reference = results[0][static_cast<std::size_t>(op)];
    stable_total += static_cast<int>(reference.indices.size());
    for (std::size_t k = 1; k < results.size(); ++k) {
      ASSERT_EQ(results[k][static_cast<std::size_t>(op)].indices, reference.indices)
          << "strategy " << k << " operation " << op;
      ASSERT_EQ(results[k][static_cast<std::size_t>(op)].stable, reference.stable);
    }
    if (with_access) {
      for (int q : reference.indices) {
        ASSERT_TRUE(board.accessible[static_cast<std::size_t>(op)].test(q));
      }
    }
    naive_solves += reference.solves;
    random_solves += results[1][static_cast<std::size_t>(op)].solves;
    middle_solves += results[3][static_cast<std::size_t>(op)].solves;
    walk_solves += results[4][static_cast<std::size_t>(op)].solves;
  }
  EXPECT_GT(stable_total, 0);
  EXPECT_LT(stable_total, n * m);  // both verdicts occur
}

TEST(FindStableTest, AllStrategiesReturnTheSameSetsOnTheTask) {
  const SyntheticBoard board = small_board();
  int naive = 0, random = 0, middle = 0, walk = 0;
  expect_identical_sets(board, board.operations, true, naive, random, middle, walk);
  EXPECT_LT(random, naive);
  EXPECT_LT(middle, naive);
  EXPECT_LT(walk, random);
  std::printf("task with access: solves naive %d, containment random %d, middle %d, walk %d\n",
              naive, random, middle, walk);
}

TEST(FindStableTest, AllStrategiesReturnTheSameSetsOnRandomOperations) {
  const SyntheticBoard board = small_board();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    int naive = 0, random = 0, middle = 0, walk = 0;
    expect_identical_sets(board, random_operations(seed, 10), false, naive, random, middle,
                          walk);
    EXPECT_LT(random, naive / 2) << "seed " << seed;
    EXPECT_LT(middle, naive) << "seed " << seed;
    EXPECT_LT(walk, random) << "seed " << seed;
    std::printf("seed %d: solves naive %d, containment random %d, middle %d, walk %d\n",
                static_cast<int>(seed), naive, random, middle, walk);
  }
}

// `count` candidates on one face whose regions nest: region i is [0, 0.01 (i + 1)] x [0, 0.1] m,
// so candidate i is contained in every j >= i.
std::vector<ContactProfile> nested_chain(int count) {
  std::vector<ContactProfile> chain;
  for (int i = 0; i < count; ++i) {
    ContactProfile p;
    EnvironmentContact e;
    e.object_face = 5;
    const double hi = 0.01 * (i + 1);
    e.region_face_m = {{0, 0}, {hi, 0}, {hi, 0.1}, {0, 0.1}};
    e.mu = 0.5;
    p.environment = {e};
    chain.push_back(p);
  }
  return chain;
}

// A chain of nested candidates with a threshold: middle bisects (log2 n solves).
TEST(FindStableTest, MiddleBisectsAChain) {
  const std::vector<ContactProfile> chain = nested_chain(64);
  const ContainmentGraph graph = ContainmentGraph::build(chain, paper_containment());
  for (int threshold : {0, 1, 17, 40, 63, 64}) {
    const VerdictFn verdict = [threshold](int q) {
      return q >= threshold ? Verdict::stable : Verdict::unstable;
    };
    FindStableWorkspace ws;
    FindStableSettings s;
    s.pick = PickOrder::middle;
    const StableSet r = find_stable_configs(64, verdict, &graph, nullptr, s, ws);
    EXPECT_EQ(static_cast<int>(r.indices.size()), 64 - threshold);
    EXPECT_LE(r.solves, 7) << "threshold " << threshold;
    EXPECT_EQ(r.activated + r.blocked + r.solves, 64);
    s.method = FindStableMethod::naive;
    EXPECT_EQ(find_stable_configs(64, verdict, &graph, nullptr, s, ws).solves, 64);
  }
}

// deciding_candidates on a chain with a threshold: the lowest stable link and the highest
// unstable one.
TEST(FindStableTest, TwoCandidatesDecideAChain) {
  std::vector<ContactProfile> chain = nested_chain(16);
  chain.push_back(chain[3]);  // 16: equivalent to 3
  const ContainmentGraph graph = ContainmentGraph::build(chain, paper_containment());
  for (int threshold : {0, 3, 4, 9, 16}) {
    NodeSet stable(17);
    for (int q = 0; q < 16; ++q) {
      if (q >= threshold) stable.set(q);
    }
    if (stable.test(3)) stable.set(16);
    std::vector<int> expected;
    if (threshold > 0) expected.push_back(threshold - 1);  // the highest unstable
    if (threshold < 16) expected.push_back(threshold);      // the lowest stable
    EXPECT_EQ(deciding_candidates(stable, graph, nullptr).indices(), expected)
        << "threshold " << threshold;
  }
  // Without 0-5 accessible, the lowest unstable is the lowest accessible one.
  NodeSet access(17);
  access.set_range(6, 17);
  NodeSet stable(17);
  stable.set_range(10, 16);
  EXPECT_EQ(deciding_candidates(stable, graph, &access).indices(), (std::vector<int>{9, 10}));
}

// On the board, for random operations: no strategy solves fewer than deciding_candidates, and
// the verdicts of those alone decide the column through Properties 1 and 2.
TEST(FindStableTest, DecidingCandidatesBoundEveryPickOrderAndDecideTheColumn) {
  const SyntheticBoard board = small_board();
  const int n = static_cast<int>(board.candidates.size());
  const ContainmentGraph graph = ContainmentGraph::build(board.candidates, paper_containment());
  const std::vector<Operation> ops = random_operations(5, 8);
  const OperationVerdictFn verdict = make_stability_verdict(
      board.candidates, board.faces, board.mass, ops, paper_stability());
  FindStableSettings naive;
  naive.method = FindStableMethod::naive;
  const std::vector<StableSet> truth = find_stable_columns(n, 8, verdict, &graph, {}, naive);
  long long fewest = 0, walk_solves = 0;
  for (const Strategy& s : kStrategies) {
    FindStableSettings settings;
    settings.method = s.method;
    settings.pick = s.pick;
    settings.seed = s.seed;
    const std::vector<StableSet> columns = find_stable_columns(n, 8, verdict, &graph, {}, settings);
    for (int op = 0; op < 8; ++op) {
      const NodeSet& stable = truth[static_cast<std::size_t>(op)].stable;
      const NodeSet deciding = deciding_candidates(stable, graph, nullptr);
      EXPECT_GE(columns[static_cast<std::size_t>(op)].solves, deciding.count())
          << to_string(s.pick) << " operation " << op;
      if (s.method == FindStableMethod::naive) {
        fewest += deciding.count();
        // Properties 1 and 2 from the deciding verdicts alone.
        NodeSet decided_stable(n), decided_unstable(n), relatives(n);
        deciding.for_each([&](int q) {
          if (stable.test(q)) {
            graph.containers_of(q, relatives);
            decided_stable |= relatives;
          } else {
            graph.contained_in(q, relatives);
            decided_unstable |= relatives;
          }
        });
        NodeSet unstable(n);
        unstable.fill();
        unstable.subtract(stable);
        EXPECT_EQ(decided_stable, stable) << "operation " << op;
        EXPECT_EQ(decided_unstable, unstable) << "operation " << op;
      }
      if (s.method == FindStableMethod::containment && s.pick == PickOrder::walk && s.seed == 1) {
        walk_solves += columns[static_cast<std::size_t>(op)].solves;
      }
    }
  }
  EXPECT_GT(fewest, 8);  // the columns are not trivial
  std::printf("board, 8 random operations: fewest possible %lld solves, walk %lld\n", fewest,
              walk_solves);
}

// The columns shared out among threads, each with its own verdict: the same columns, solve for
// solve, as one thread, under the default (pressure) model and the random pick order (its seed
// per operation), with more threads than operations too; threads < 1 is refused.
TEST(FindStableTest, ThreadsShareTheColumnsAndChangeNothing) {
  const SyntheticBoard board = small_board();
  const int n = static_cast<int>(board.candidates.size());
  const ContainmentGraph graph = ContainmentGraph::build(board.candidates);
  const std::vector<Operation> ops = random_operations(11, 7);
  const auto make_verdict = [&]() {
    return make_stability_verdict(board.candidates, board.faces, board.mass, ops,
                                  StabilitySettings{});
  };
  FindStableSettings settings;
  settings.pick = PickOrder::random;
  settings.seed = 5;
  const std::vector<StableSet> one =
      find_stable_columns(n, 7, make_verdict(), &graph, {}, settings);
  long long solves = 0;
  for (const StableSet& c : one) solves += c.solves;
  ASSERT_GT(solves, 0);
  for (int threads : {1, 2, 3, 16}) {
    const std::vector<StableSet> many =
        find_stable_columns(n, 7, make_verdict, &graph, {}, settings, threads);
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t op = 0; op < one.size(); ++op) {
      EXPECT_EQ(many[op].indices, one[op].indices) << threads << " threads, operation " << op;
      EXPECT_EQ(many[op].solves, one[op].solves) << threads << " threads, operation " << op;
      EXPECT_EQ(many[op].activated, one[op].activated);
      EXPECT_EQ(many[op].blocked, one[op].blocked);
    }
  }
  EXPECT_THROW((void)find_stable_columns(n, 7, make_verdict, &graph, {}, settings, 0),
               std::invalid_argument);
}

TEST(FindStableTest, FailedSolvesPropagateNothing) {
  const std::vector<ContactProfile> chain = nested_chain(8);
  const ContainmentGraph graph = ContainmentGraph::build(chain, paper_containment());
  const VerdictFn verdict = [](int) { return Verdict::failed; };
  FindStableWorkspace ws;
  const StableSet r = find_stable_configs(8, verdict, &graph, nullptr, FindStableSettings{}, ws);
  EXPECT_TRUE(r.indices.empty());
  EXPECT_EQ(r.solves, 8);
  EXPECT_EQ(r.failures, 8);
}

TEST(FindStableTest, InaccessibleCandidatesAreNeitherSolvedNorReturned) {
  std::vector<ContactProfile> profiles(10);
  // All equal.
  const ContainmentGraph graph = ContainmentGraph::build(profiles, paper_containment());
  NodeSet access(10);
  access.set(3);
  access.set(7);
  int calls = 0;
  const VerdictFn verdict = [&calls](int q) {
    ++calls;
    EXPECT_TRUE(q == 3 || q == 7);
    return Verdict::stable;
  };
  FindStableWorkspace ws;
  FindStableSettings s;
  s.method = FindStableMethod::naive;
  EXPECT_EQ(find_stable_configs(10, verdict, &graph, &access, s, ws).indices,
            (std::vector<int>{3, 7}));
  EXPECT_EQ(calls, 2);
  s.method = FindStableMethod::containment;
  const StableSet r = find_stable_configs(10, verdict, &graph, &access, s, ws);
  EXPECT_EQ(r.indices, (std::vector<int>{3, 7}));
  EXPECT_EQ(r.solves, 1);  // the two are equivalent
}

TEST(FindStableTest, SizeMismatchesAreProgrammingErrors) {
  const ContainmentGraph graph =
      ContainmentGraph::build(std::vector<ContactProfile>(4), paper_containment());
  const VerdictFn verdict = [](int) { return Verdict::stable; };
  FindStableWorkspace ws;
  NodeSet access(5);
  try {
    (void)find_stable_configs(4, verdict, &graph, &access, FindStableSettings{}, ws);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("size 5, expected 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)find_stable_configs(5, verdict, &graph, nullptr, FindStableSettings{}, ws),
               std::invalid_argument);
  EXPECT_THROW((void)find_stable_configs(4, verdict, nullptr, nullptr, FindStableSettings{}, ws),
               std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
