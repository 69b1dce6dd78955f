// Tests of plan/src/access.cpp: segment distances against brute force, and the tool access
// verdicts of a board on a table (drilling into the table is blocked, over the overhang it is not).

#include <gtest/gtest.h>

#include <random>

#include "holdfast/model/environment.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/access.hpp"
#include "holdfast/plan/sampler.hpp"

namespace holdfast {
namespace {

double brute_segment_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Pose& T,
                         const Eigen::Vector3d& size) {
  double best = 1e9;
  const Pose Ti = T.inverse();
  for (int i = 0; i <= 20000; ++i) {
    const Eigen::Vector3d p = Ti * (a + (b - a) * (i / 20000.0));
    best = std::min(best, ((p.cwiseAbs() - 0.5 * size).cwiseMax(0.0)).norm());
  }
  return best;
}

TEST(Access, SegmentBoxDistanceMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose T = pose_from_xyz_rpy({u(rng) * 0.2, u(rng) * 0.2, u(rng) * 0.2},
                                     {u(rng) * 3, u(rng) * 3, u(rng) * 3});
    const Eigen::Vector3d size(0.1 + 0.3 * std::abs(u(rng)), 0.1 + 0.3 * std::abs(u(rng)), 0.05);
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const double d = segment_box_distance(a, b, T, size);
    const double ref = brute_segment_box(a, b, T, size);
    // Brute force only over-estimates (discrete samples), by at most ~|ab| / 20000.
    EXPECT_LE(d, ref + 1e-9) << trial;
    EXPECT_GE(d, ref - 2e-4) << trial;
  }
}

struct BoardOnTable {
  // Table: top at z = 0, x in [0.4, 1.0], y in [-0.6, 0.6].
  EnvironmentModel environment{[] {
    Structure table;
    table.name = "table";
    table.material = {"wood", 0.5};
    PlacedShape box;
    box.name = "top";
    box.shape = BoxShape{Eigen::Vector3d(0.6, 1.2, 0.1)};
    box.T_parent_shape.translation() = Eigen::Vector3d(0.7, 0.0, -0.05);
    table.boxes.push_back(box);
    return std::vector<Structure>{table};
  }()};
  ObjectModel board = [] {
    PlacedShape box;
    box.name = "board";
    box.shape = BoxShape{Eigen::Vector3d(0.3, 0.2, 0.01)};
    return ObjectModel::from_mass("board", {box}, 0.2, Material{"foam", 0.5});
  }();
};

TEST(Access, DrillIntoTableIsBlockedOverhangIsNot) {
  BoardOnTable s;
  const BoxFace& top = s.board.face(0, BoxSide::pos_z);
  OperationTemplate drill;
  drill.kind = OperationKind::drill;
  drill.wrench_tool.force_N = Eigen::Vector3d(0, 0, 20);
  drill.tool_length_m = 0.03;
  drill.tool_radius_m = 0.004;
  TaskModel task;
  task.operations.push_back(operation_at_point(top, {0.0, 0.0}, drill));    // board centre
  task.operations.push_back(operation_at_point(top, {0.12, 0.0}, drill));   // near the +x end
  // Board centre at x = 0.95: its +x end (x up to 1.10) overhangs the table edge at x = 1.0.
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(0.95, 0.0, 0.005);
  AccessObstacles obstacles;
  for (const PlacedShape& b : s.environment.structures()[0].boxes) obstacles.shapes_world.push_back(b);
  const AccessMask mask = operation_access(task, T, obstacles, 0.3);
  ASSERT_EQ(mask.size(), 2u);
  EXPECT_FALSE(mask.test(0));  // the drill exits the bottom into the table
  EXPECT_TRUE(mask.test(1));   // x = 1.07: over the overhang
  EXPECT_EQ(mask.count(), 1u);
  EXPECT_EQ(first_blocking_obstacle(tool_sweep(task.operations[0], T, 0.3), obstacles), 0);

  // A short tool that does not exit the board is not blocked even at the centre.
  task.operations[0].tool_length_m = 0.004;
  task.operations[0].tool_radius_m = 0.0;
  EXPECT_TRUE(operation_access(task, T, obstacles, 0.3).test(0));
}

TEST(Access, GripperPadsBlockTheTool) {
  BoardOnTable s;
  const BoxFace& top = s.board.face(0, BoxSide::pos_z);
  OperationTemplate drill;
  drill.tool_length_m = 0.03;
  drill.tool_radius_m = 0.004;
  TaskModel task;
  task.operations.push_back(operation_at_point(top, {0.13, 0.0}, drill));
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(0.95, 0.0, 0.005);
  GripperGeometry gripper;
  const SiteTable sites = make_sites(s.board, gripper, 0.04, 0.02);
  // The grasp site on the +x edge at v = 0: its pads cover the drill point.
  int site = -1;
  for (std::size_t i = 0; i < sites.grasp.size(); ++i) {
    const GraspSite& g = sites.grasp[i];
    if (g.pad_a_object_m.x() > 0.1 && std::abs(g.pad_a_object_m.y()) < 1e-9) site = static_cast<int>(i);
  }
  ASSERT_GE(site, 0);
  Candidate c;
  c.T_world_object = T;
  c.profile.robot.push_back(grasp_contact(sites.grasp[static_cast<std::size_t>(site)], site, Arm::left, s.board, gripper));
  const AccessObstacles with_gripper = candidate_obstacles(c, sites, s.environment, gripper, nullptr);
  EXPECT_FALSE(operation_access(task, T, with_gripper, 0.3).test(0));
  c.profile.robot.clear();
  const AccessObstacles without = candidate_obstacles(c, sites, s.environment, gripper, nullptr);
  EXPECT_TRUE(operation_access(task, T, without, 0.3).test(0));
}

TEST(Access, MaskBits) {
  AccessMask m(130);
  EXPECT_EQ(m.count(), 0u);
  m.set(0);
  m.set(64);
  m.set(129);
  EXPECT_TRUE(m.test(129));
  EXPECT_FALSE(m.test(128));
  EXPECT_EQ(m.count(), 3u);
  m.set(64, false);
  EXPECT_EQ(m.count(), 2u);
  EXPECT_THROW((void)m.test(200), std::out_of_range);
}

}  // namespace
}  // namespace holdfast
