#include "holdfast/execute/candidate_check.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_shapes.hpp"

#include "holdfast/model/environment.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

using test::box;

// A 0.50 x 0.40 x 0.01 m board of 0.25 kg overhanging a table's +x edge (x = 1.20 m) by 0.10 m,
// a fingertip pressing its top face 0.35 m inside the edge, and a 40 N push down on the overhang
// 0.08 m beyond the edge. Tipping about the edge: the press (20 N) and gravity resist
// 20 * 0.35 + 2.4525 * 0.15 = 7.37 N m against 40 * 0.08 = 3.2 N m (margin about 2.3); without
// the press only 0.37 N m (margin about 0.11).
struct OverhangCase {
  ObjectModel board = ObjectModel::from_mass(
      "board", {box("board", {0.50, 0.40, 0.01}, Eigen::Vector3d::Zero())}, 0.25,
      Material{"foam_board", 0.5});
  EnvironmentModel environment{[] {
    Structure table;
    table.name = "table";
    table.material = Material{"wood", 0.4};
    table.boxes.push_back(box("top", {0.75, 1.40, 0.05}, {0.825, 0.0, -0.125}));
    return std::vector<Structure>{table};
  }()};
  Candidate candidate;
  Operation push;

  OverhangCase() {
    candidate.T_world_object.translation() = Eigen::Vector3d(1.05, 0.0, -0.095);
    candidate.profile.environment =
        environment_contacts_at(board, environment, candidate.T_world_object);
    int top = -1;
    for (std::size_t f = 0; f < board.faces().size(); ++f) {
      if (board.faces()[f].side == BoxSide::pos_z) top = static_cast<int>(f);
    }
    PressSite site;
    site.face = top;
    site.point_object_m = Eigen::Vector3d(-0.20, 0.0, 0.005);  // world x = 0.85
    candidate.profile.robot.push_back(press_contact(site, 0, Arm::left, board, GripperGeometry{}));
    push.kind = OperationKind::custom;
    push.label = "push down";
    push.T_object_tool.translation() = Eigen::Vector3d(0.23, 0.0, 0.005);  // world x = 1.28
    push.T_object_tool.linear() = rotation_from_rpy({M_PI, 0.0, 0.0});     // tool z = -z
    push.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 40.0);
  }

  double margin(const Candidate& c) const {
    StabilityQuery q;
    q.want_margin = true;
    return check_stability(build_stability_problem(c.profile, board, 9.81, push), {}, q).margin;
  }
};

TEST(CandidateCheck, BuildsPadsAtTheRobotContacts) {
  const OverhangCase c;
  ASSERT_EQ(c.candidate.profile.environment.size(), 1u);
  const PhysicsScene scene = physics_scene_from_candidate(c.board, c.environment, c.candidate);
  ASSERT_EQ(scene.pads.size(), 1u);
  EXPECT_EQ(scene.pads[0].name, "left_press_0");
  EXPECT_TRUE(scene.pads[0].press_direction_world.isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_DOUBLE_EQ(scene.pads[0].force_N(0.0), 20.0);
  EXPECT_DOUBLE_EQ(scene.pads[0].kp_N_per_m, 0.0);
  // The pad's contact face sits just inside the board's top face (z = -0.09) above x = 0.85.
  const Eigen::Vector3d face_centre =
      scene.pads[0].T_world_pad * Eigen::Vector3d(0.0, 0.0, 0.003);
  EXPECT_NEAR(face_centre.x(), 0.85, 1e-12);
  EXPECT_LT(face_centre.z(), -0.09);
  EXPECT_GT(face_centre.z(), -0.0905);
  EXPECT_EQ(scene.supports.size(), 1u);
}

TEST(CandidateCheck, MarginAbove1_3IsStableAndTwiceTheMarginIsNot) {
  const OverhangCase c;
  const double margin = c.margin(c.candidate);
  ASSERT_GE(margin, 1.3);
  // Hand statics about the edge; the last term is the couple of the pad's friction (0.5 x 20 N,
  // top face) against the table's (bottom face) across the 0.01 m thickness.
  EXPECT_NEAR(margin, (20.0 * 0.35 + 0.25 * 9.81 * 0.15 + 0.5 * 20.0 * 0.01) / (40.0 * 0.08), 0.005);

  const OperationCheckResult held =
      check_candidate_operation(c.board, c.environment, c.candidate, c.push, 1.0);
  EXPECT_EQ(held.status, SimulationStatus::Completed) << held.message;
  EXPECT_TRUE(held.stable) << "drift " << held.drift_m << " m, rotation " << held.rotation_rad;
  EXPECT_LT(held.drift_m, 1e-4);

  const OperationCheckResult tipped =
      check_candidate_operation(c.board, c.environment, c.candidate, c.push, 2.0 * margin);
  EXPECT_FALSE(tipped.stable);
  EXPECT_GT(tipped.rotation_rad, 5.0 * M_PI / 180.0);
}

TEST(CandidateCheck, RemovingTheNeededPressMakesItUnstable) {
  OverhangCase c;
  Candidate without = c.candidate;
  without.profile.robot.clear();
  EXPECT_LT(c.margin(without), 1.0);
  const OperationCheckResult r =
      check_candidate_operation(c.board, c.environment, without, c.push, 1.0);
  EXPECT_FALSE(r.stable);
  EXPECT_GT(r.rotation_rad, 5.0 * M_PI / 180.0);
  // Same via the settings switch.
  CandidatePadSettings no_robot;
  no_robot.include_robot_contacts = false;
  EXPECT_TRUE(physics_scene_from_candidate(c.board, c.environment, c.candidate, no_robot).pads.empty());
}

// A grasp pinching the overhang (top and bottom face at object x = 0.23, beyond the table
// edge) and a 15 N push along +y on the board's -y side face in line with the grasp: the pinch's
// friction 2 x 0.5 x 20 N holds it, the table's 0.4 x 2.45 N alone does not.
TEST(CandidateCheck, AGraspHoldsAPushTheTableAloneCannot) {
  OverhangCase c;
  int top = -1;
  for (std::size_t f = 0; f < c.board.faces().size(); ++f) {
    if (c.board.faces()[f].side == BoxSide::pos_z) top = static_cast<int>(f);
  }
  GraspSite site;
  site.face_a = top;
  site.pad_a_object_m = Eigen::Vector3d(0.23, 0.0, 0.005);
  site.pad_b_object_m = Eigen::Vector3d(0.23, 0.0, -0.005);
  c.candidate.profile.robot = {grasp_contact(site, 0, Arm::right, c.board, GripperGeometry{})};
  Operation side_push;
  side_push.T_object_tool.translation() = Eigen::Vector3d(0.23, -0.20, 0.0);
  side_push.T_object_tool.linear() = rotation_from_rpy({-M_PI / 2.0, 0.0, 0.0});  // tool z = +y
  side_push.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 15.0);
  ASSERT_TRUE((side_push.T_object_tool.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));

  const PhysicsScene scene = physics_scene_from_candidate(c.board, c.environment, c.candidate);
  ASSERT_EQ(scene.pads.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.pads[0].kp_N_per_m, CandidatePadSettings{}.grasp_kp_N_per_m);
  EXPECT_TRUE(scene.pads[0].press_direction_world.isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(scene.pads[1].press_direction_world.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));

  EXPECT_TRUE(check_stability(build_stability_problem(c.candidate.profile, c.board, 9.81, side_push))
                  .stable());
  const OperationCheckResult held =
      check_candidate_operation(c.board, c.environment, c.candidate, side_push, 1.0);
  EXPECT_TRUE(held.stable) << "drift " << held.drift_m << " m, rotation " << held.rotation_rad;

  Candidate without = c.candidate;
  without.profile.robot.clear();
  EXPECT_FALSE(check_stability(build_stability_problem(without.profile, c.board, 9.81, side_push))
                   .stable());
  const OperationCheckResult slid =
      check_candidate_operation(c.board, c.environment, without, side_push, 1.0);
  EXPECT_FALSE(slid.stable);
  EXPECT_GT(slid.drift_m, 2e-3);
}

TEST(CandidateCheck, PlannedPressForceFollowsTheQp) {
  const OverhangCase c;
  const PlannedPressForces p =
      planned_press_forces(c.board, c.environment, c.candidate, c.push, 1.0);
  ASSERT_TRUE(p.ok);
  ASSERT_EQ(p.loaded_N.size(), 1u);
  EXPECT_NEAR(p.qp_margin, c.margin(c.candidate), 1e-9);
  // At least what tipping needs: (40 * 0.08 - 0.25 * 9.81 * 0.15) / 0.35 = 8.09 N, within the limit.
  EXPECT_GE(p.loaded_N[0], 8.0);
  EXPECT_LE(p.loaded_N[0], 20.0 + 1e-9);
  EXPECT_LT(p.gravity_only_N[0], p.loaded_N[0]);
}

TEST(CandidateCheck, RejectsBadSettingsNamingTheField) {
  const OverhangCase c;
  CandidatePadSettings bad;
  bad.force_fraction = 1.5;
  try {
    (void)physics_scene_from_candidate(c.board, c.environment, c.candidate, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("force_fraction"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
  try {
    (void)physics_scene_from_candidate(c.board, c.environment, c.candidate, {},
                                       {nullptr, nullptr});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)check_candidate_operation(c.board, c.environment, c.candidate, c.push, -1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
