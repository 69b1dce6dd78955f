#include "holdfast/plan/baseline.hpp"

#include <gtest/gtest.h>

namespace holdfast {
namespace {

Candidate at(int env, int left_site) {
  Candidate c;
  c.T_world_object.translation() = Eigen::Vector3d(0.5 + 0.01 * env, 0, 0);
  if (left_site >= 0) {
    RobotContact r;
    r.arm = Arm::left;
    r.site = left_site;
    c.profile.robot.push_back(r);
  }
  return c;
}

TEST(BaselineTest, KeepsTheFirstStableCandidateWhileItLasts) {
  const std::vector<Candidate> cs = {at(0, -1), at(1, 0), at(2, 0), at(3, 1)};
  // Columns (Q_s order): op0 {1,2}, op1 {1,3}, op2 {0,3}, op3 {0,2,3}, op4 {2,3}.
  const OperationGraph g(cs, at(0, -1), {{2, 1}, {1, 3}, {0, 3}, {0, 2, 3}, {2, 3}});
  const SearchResult b = plan_baseline(g);
  ASSERT_TRUE(b.found());
  EXPECT_EQ(per_operation_candidates(b.segments), (std::vector<int>{1, 1, 0, 0, 2}));
  EXPECT_EQ(b.configuration_changes, 2);
  EXPECT_EQ(b.switches, 3);
  // q0 -> 1: env + left added = 2; 1 -> 0: env + left removed = 2; 0 -> 2: 2.
  EXPECT_EQ(b.total_weight, 6);
  EXPECT_EQ(b.start_weight, 2);
  // The proposed planner: candidate 3 holds ops 1-4: q0 -> 1 -> 3 or q0 -> 3 ...
  const SearchResult best = g.search();
  ASSERT_TRUE(best.found());
  EXPECT_LE(best.total_weight, b.total_weight);
  EXPECT_EQ(best.configuration_changes, 1);
}

TEST(BaselineTest, ImpossibleOperation) {
  const std::vector<Candidate> cs = {at(0, -1)};
  const OperationGraph g(cs, at(0, -1), {{0}, {}});
  const SearchResult b = plan_baseline(g, {1.2, 0.7});
  EXPECT_EQ(b.status, SearchStatus::operation_impossible);
  EXPECT_EQ(b.impossible_operation, 1);
  EXPECT_DOUBLE_EQ(b.best_margin, 0.7);
}

}  // namespace
}  // namespace holdfast
