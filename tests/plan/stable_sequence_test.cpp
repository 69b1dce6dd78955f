#include "holdfast/plan/stable_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "plan/synthetic_board.hpp"

namespace holdfast {
namespace {

using testing::make_synthetic_board;
using testing::SyntheticBoard;
using testing::SyntheticBoardSpec;

// The synthetic board of synthetic_board.hpp as the models plan_stable_sequence reads.
struct BoardProblem {
  SyntheticBoard board;
  ObjectModel object;
  TaskModel task;
  std::vector<AccessMask> access;
  Candidate q0;
};

BoardProblem make_problem() {
  const SyntheticBoardSpec spec = testing::synthetic_spec_for(600);
  BoardProblem p{make_synthetic_board(spec),
                 ObjectModel::from_mass("board", {PlacedShape{"board", BoxShape{{0.60, 0.40, 0.02}}}},
                                        0.5, Material{"foam", 0.5}),
                 {},
                 {},
                 {}};
  p.task.operations = p.board.operations;
  const int n = static_cast<int>(p.board.candidates.size());
  const std::size_t m = p.task.operations.size();
  p.access.assign(static_cast<std::size_t>(n), AccessMask(m));
  for (std::size_t k = 0; k < m; ++k) {
    p.board.accessible[k].for_each([&](int c) { p.access[static_cast<std::size_t>(c)].set(k); });
  }
  p.q0.T_world_object.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);  // away from every candidate
  return p;
}

StableSequenceSettings settings_for(FindStableMethod method) {
  StableSequenceSettings settings;
  settings.find_stable.method = method;
  return settings;
}

TEST(StableSequence, NaiveAndContainmentGiveTheSamePlanWithFewerSolves) {
  const BoardProblem p = make_problem();
  ASSERT_EQ(p.object.faces().size(), p.board.faces.size());
  const StableSequence naive =
      plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task, 9.81,
                           settings_for(FindStableMethod::naive));
  const StableSequence containment =
      plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task, 9.81,
                           settings_for(FindStableMethod::containment));
  ASSERT_TRUE(naive.proposed.found());
  ASSERT_TRUE(containment.proposed.found());
  for (int k = 0; k < naive.graph.operations(); ++k) {
    EXPECT_EQ(naive.graph.column(k), containment.graph.column(k)) << "operation " << k;
  }
  EXPECT_EQ(naive.proposed.total_weight, containment.proposed.total_weight);
  EXPECT_EQ(configuration_changes(naive.proposed), configuration_changes(containment.proposed));
  EXPECT_LT(containment.stats.solves, naive.stats.solves);
  EXPECT_EQ(naive.stats.activated + naive.stats.blocked, 0);
  EXPECT_GT(containment.stats.activated + containment.stats.blocked, 0);
  EXPECT_EQ(containment.stats.candidates, static_cast<int>(p.board.candidates.size()));
  EXPECT_EQ(containment.stats.operations, 28);
}

// The patch friction model (StabilitySettings::friction_model): plan_stable_sequence hands it to
// the containment graph (equal regions only), so containment still gives naive's columns.
TEST(StableSequence, UnderThePatchModelContainmentStillGivesTheNaiveColumns) {
  const BoardProblem p = make_problem();
  StableSequenceSettings naive_settings = settings_for(FindStableMethod::naive);
  naive_settings.stability.friction_model = FrictionModel::patch;
  StableSequenceSettings containment_settings = settings_for(FindStableMethod::containment);
  containment_settings.stability.friction_model = FrictionModel::patch;
  const StableSequence naive = plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object,
                                                    p.task, 9.81, naive_settings);
  const StableSequence containment = plan_stable_sequence(p.board.candidates, p.access, p.q0,
                                                          p.object, p.task, 9.81, containment_settings);
  for (int k = 0; k < naive.graph.operations(); ++k) {
    EXPECT_EQ(naive.graph.column(k), containment.graph.column(k)) << "operation " << k;
  }
  EXPECT_EQ(naive.proposed.total_weight, containment.proposed.total_weight);
  // The columns differ from the corner model's somewhere on this board (the model is in use).
  const StableSequence corners = plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object,
                                                      p.task, 9.81, settings_for(FindStableMethod::naive));
  bool differs = false;
  for (int k = 0; k < naive.graph.operations(); ++k)
    differs = differs || !(naive.graph.column(k) == corners.graph.column(k));
  EXPECT_TRUE(differs);
}

TEST(StableSequence, ProposedIsNeverWorseThanTheBaseline) {
  const BoardProblem p = make_problem();
  const StableSequence result =
      plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task, 9.81,
                           settings_for(FindStableMethod::containment));
  ASSERT_TRUE(result.baseline.found());
  EXPECT_LE(result.proposed.total_weight, result.baseline.total_weight);
  // Every segment's candidate is in the column of every operation it covers.
  int next = 0;
  for (const Segment& segment : result.proposed.segments) {
    EXPECT_EQ(segment.first_operation, next);
    for (int k = segment.first_operation; k <= segment.last_operation; ++k) {
      const std::vector<int>& column = result.graph.column(k);
      EXPECT_TRUE(std::binary_search(column.begin(), column.end(), segment.candidate));
    }
    next = segment.last_operation + 1;
  }
  EXPECT_EQ(next, 28);
}

// StabilitySettings::required_margin: a column holds exactly the candidates of the margin-1
// column whose Eq. 2 margin for its operation reaches the required one.
TEST(StableSequence, ARequiredMarginKeepsOnlyTheCandidatesWithThatMargin) {
  const BoardProblem p = make_problem();
  const StableSequenceSettings plain = settings_for(FindStableMethod::containment);
  StableSequenceSettings safe = plain;
  safe.stability.required_margin = 1.5;
  const StableSequence one =
      plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task, 9.81, plain);
  const StableSequence strict =
      plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task, 9.81, safe);
  int dropped = 0;
  for (int k = 0; k < one.graph.operations(); ++k) {
    const std::vector<int>& strict_column = strict.graph.column(k);
    for (int c : one.graph.column(k)) {
      const StabilityProblem problem = build_stability_problem(
          p.board.candidates[static_cast<std::size_t>(c)].profile, p.object, 9.81,
          p.task.operations[static_cast<std::size_t>(k)]);
      const double margin =
          check_stability(problem, plain.stability, StabilityQuery{false, true}).margin;
      const bool kept = std::binary_search(strict_column.begin(), strict_column.end(), c);
      if (std::abs(margin - 1.5) > 1e-6) {
        EXPECT_EQ(kept, margin > 1.5) << "operation " << k << " candidate " << c << " margin "
                                      << margin;
      }
      dropped += kept ? 0 : 1;
    }
    for (int c : strict_column) {  // nothing the margin-1 column lacks
      EXPECT_TRUE(std::binary_search(one.graph.column(k).begin(), one.graph.column(k).end(), c));
    }
  }
  EXPECT_GT(dropped, 0);  // the requirement bites on this board
  ASSERT_TRUE(strict.proposed.found());
  EXPECT_GE(strict.proposed.total_weight, one.proposed.total_weight);

  safe.stability.required_margin = 0.9;
  EXPECT_THROW((void)plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task,
                                          9.81, safe),
               std::invalid_argument);
}

TEST(StableSequence, ImpossibleOperationIsReportedWithItsBestMargin) {
  BoardProblem p = make_problem();
  // A push far beyond anything the contacts can resist: operation 5 becomes impossible.
  p.task.operations[5].wrench_tool.force_N = Eigen::Vector3d(1e5, 0.0, 0.0);
  const StableSequence result =
      plan_stable_sequence(p.board.candidates, p.access, p.q0, p.object, p.task, 9.81,
                           settings_for(FindStableMethod::containment));
  EXPECT_EQ(result.proposed.status, SearchStatus::operation_impossible);
  EXPECT_EQ(result.proposed.impossible_operation, 5);
  ASSERT_TRUE(std::isfinite(result.proposed.best_margin));
  EXPECT_GT(result.proposed.best_margin, 0.0);
  EXPECT_LT(result.proposed.best_margin, 1.0);
}

TEST(StableSequence, AccessMasksMustMatchTheCandidatesAndTheTask) {
  const BoardProblem p = make_problem();
  std::vector<AccessMask> too_few(p.access.begin(), p.access.end() - 1);
  EXPECT_THROW((void)plan_stable_sequence(p.board.candidates, too_few, p.q0, p.object, p.task,
                                          9.81, {}),
               std::invalid_argument);
  std::vector<AccessMask> wrong_width(p.access.size(), AccessMask(3));
  EXPECT_THROW((void)plan_stable_sequence(p.board.candidates, wrong_width, p.q0, p.object, p.task,
                                          9.81, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
