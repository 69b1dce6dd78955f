#include "holdfast/execute/candidate_check.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "execute/board_cases.hpp"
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
  const GraspSite site = test::end_pinch_site(c.board, 0.23);
  c.candidate.profile.robot = {grasp_contact(site, 0, Arm::right, c.board, GripperGeometry{})};
  for (const PointContact& p : c.candidate.profile.robot[0].points_object)  // corners on the board
    ASSERT_LE(std::abs(p.position_m.x()), 0.25 + 1e-12) << p.position_m.transpose();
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

// pad_footprints: one simulated pad per limit group (a grasp pad's 16 x 36 mm patch) or per
// ungrouped point (a press: a pad_face_m square), in the order of each pad's first point.
TEST(CandidateCheck, PadFootprintsAreTheGraspPatchesAndASquarePress) {
  OverhangCase c;
  const GripperGeometry g;
  const SiteTable sites = make_sites(c.board, g, 0.06, 0.02);  // 7 per 0.4 m edge, one at y = 0
  int index = -1;
  for (std::size_t i = 0; i < sites.grasp.size(); ++i) {
    const GraspSite& s = sites.grasp[i];
    if (s.approach_object.x() < -0.999 && std::abs(s.pad_a_object_m.y()) < 1e-9)
      index = static_cast<int>(i);  // the middle of the +x edge (object x = 0.23)
  }
  ASSERT_GE(index, 0);
  const GraspSite& site = sites.grasp[static_cast<std::size_t>(index)];
  const RobotContact grasp = grasp_contact(site, index, Arm::right, c.board, g);
  const Eigen::Vector3d n_a = c.board.faces()[static_cast<std::size_t>(site.face_a)].normal;
  std::vector<PadFootprint> pads = pad_footprints(grasp, 0.006);
  ASSERT_EQ(pads.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const PadFootprint& pad = pads[static_cast<std::size_t>(k)];
    EXPECT_LT((pad.centre_object_m - (k == 0 ? site.pad_a_object_m : site.pad_b_object_m)).norm(),
              1e-12) << k;
    EXPECT_TRUE(pad.normal_object.isApprox(k == 0 ? Eigen::Vector3d(-n_a) : n_a, 1e-12)) << k;
    // x along the edge (object y), the patch 16 mm along it and 36 mm along the approach.
    EXPECT_NEAR(std::abs(pad.axis_x_object.y()), 1.0, 1e-12) << k;
    EXPECT_NEAR(pad.axis_x_object.dot(pad.normal_object), 0.0, 1e-12) << k;
    EXPECT_NEAR(pad.size_x_m, 0.016, 1e-12) << k;
    EXPECT_NEAR(pad.size_y_m, 0.036, 1e-12) << k;
  }
  // A larger minimum face widens the narrow side only.
  pads = pad_footprints(grasp, 0.02);
  ASSERT_EQ(pads.size(), 2u);
  EXPECT_NEAR(pads[0].size_x_m, 0.02, 1e-12);
  EXPECT_NEAR(pads[0].size_y_m, 0.036, 1e-12);

  // The press: one square pad of pad_face_m at its point.
  const RobotContact& press = c.candidate.profile.robot.at(0);
  pads = pad_footprints(press, 0.006);
  ASSERT_EQ(pads.size(), 1u);
  EXPECT_LT((pads[0].centre_object_m - Eigen::Vector3d(-0.20, 0.0, 0.005)).norm(), 1e-12);
  EXPECT_TRUE(pads[0].normal_object.isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_DOUBLE_EQ(pads[0].size_x_m, 0.006);
  EXPECT_DOUBLE_EQ(pads[0].size_y_m, 0.006);

  // Mixed: ungrouped A, group {B, D}, ungrouped C -> pads A, BD, C.
  RobotContact mixed = press;
  mixed.points_object.clear();
  const auto point = [](double x, double y, int group) {
    PointContact p;
    p.position_m = Eigen::Vector3d(x, y, 0.005);
    p.normal = -Eigen::Vector3d::UnitZ();
    p.max_normal_force_N = 20.0;
    p.limit_group = group;
    return p;
  };
  mixed.points_object = {point(-0.1, 0.0, -1), point(0.0, -0.03, 0), point(0.1, 0.0, -1),
                         point(0.0, 0.05, 0)};
  pads = pad_footprints(mixed, 0.006);
  ASSERT_EQ(pads.size(), 3u);
  EXPECT_NEAR(pads[0].centre_object_m.x(), -0.1, 1e-12);
  EXPECT_LT((pads[1].centre_object_m - Eigen::Vector3d(0.0, 0.01, 0.005)).norm(), 1e-12);
  EXPECT_NEAR(std::abs(pads[1].axis_x_object.y()), 1.0, 1e-12);  // along B -> D
  EXPECT_NEAR(pads[1].size_x_m, 0.08, 1e-12);
  EXPECT_NEAR(pads[1].size_y_m, 0.006, 1e-12);
  EXPECT_NEAR(pads[2].centre_object_m.x(), 0.1, 1e-12);

  // The scene's grasp pads are these patches, on the board's faces at the pad centres.
  c.candidate.profile.robot = {grasp};
  const PhysicsScene scene = physics_scene_from_candidate(c.board, c.environment, c.candidate);
  ASSERT_EQ(scene.pads.size(), 2u);
  const double t = CandidatePadSettings{}.pad_thickness_m;
  for (int k = 0; k < 2; ++k) {
    const PhysicsFingerPad& pad = scene.pads[static_cast<std::size_t>(k)];
    EXPECT_EQ(pad.name, "right_grasp_" + std::to_string(k));
    EXPECT_NEAR(pad.size_m.x(), 0.016, 1e-12);
    EXPECT_NEAR(pad.size_m.y(), 0.036, 1e-12);
    EXPECT_NEAR(pad.size_m.z(), t, 1e-12);
    const Eigen::Vector3d centre_world =
        c.candidate.T_world_object * (k == 0 ? site.pad_a_object_m : site.pad_b_object_m);
    const Eigen::Vector3d face_world = pad.T_world_pad * Eigen::Vector3d(0.0, 0.0, 0.5 * t);
    // The contact face is centred on the pad centre, a little (the squeeze's penetration) inside.
    const Eigen::Vector3d offset = face_world - centre_world;
    EXPECT_LT((offset - offset.dot(pad.press_direction_world) * pad.press_direction_world).norm(), 1e-12);
    EXPECT_GE(offset.dot(pad.press_direction_world), 0.0);
    EXPECT_LT(offset.norm(), 1e-3);
    EXPECT_NEAR(std::abs((pad.T_world_pad.linear().col(0)).y()), 1.0, 1e-12);  // long side across
  }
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

// PressForce::robust (the default): h0 -> the margin LP's optimum along the ramp.
TEST(CandidateCheck, RobustPressForceIsWithinTheLimitAndFollowsTheQp) {
  const OverhangCase c;
  EXPECT_EQ(CandidatePadSettings{}.press_force, PressForce::robust);
  const RobustContactForces f = robust_contact_forces(c.board, c.environment, c.candidate, c.push, 1.0);
  ASSERT_TRUE(f.ok);
  ASSERT_TRUE(f.gravity_held);
  ASSERT_EQ(f.gravity_only_N.size(), 1u);
  EXPECT_NEAR(f.qp_margin, c.margin(c.candidate), 1e-9);
  EXPECT_DOUBLE_EQ(f.reference_scale, f.qp_margin);
  EXPECT_GT(f.gravity_slack_N, 0.0);
  // Within [0, limit]; at the margin the press must give what tipping needs at 2.3 x 40 N:
  // the margin LP's optimum presses with the limit.
  for (double v : {f.gravity_only_N[0], f.reference_N[0]}) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 20.0 + 1e-9);
  }
  EXPECT_NEAR(f.reference_N[0], 20.0, 1e-6);
  EXPECT_DOUBLE_EQ(f.press_force_N(0, 0.0), f.gravity_only_N[0]);
  EXPECT_NEAR(f.press_force_N(0, f.qp_margin), f.reference_N[0], 1e-12);
  EXPECT_NEAR(f.press_force_N(0, 10.0 * f.qp_margin), f.reference_N[0], 1e-12);  // clamped
  const double mid = f.press_force_N(0, 0.5 * f.qp_margin);
  EXPECT_NEAR(mid, 0.5 * (f.gravity_only_N[0] + f.reference_N[0]), 1e-12);
  // At scale 1 the commanded force holds the push with the QP's tipping need to spare:
  // (40 * 0.08 - 0.25 * 9.81 * 0.15 - 0.5 * P * 0.01) / 0.35 = 8.0 N at least.
  EXPECT_GT(f.press_force_N(0, 1.0), 8.0 + 1.0);
  EXPECT_THROW((void)f.press_force_N(3, 1.0), std::out_of_range);
}

// The failure the robust press fixes: a press beyond the table edge. Under gravity alone the
// board tips about the edge when P 0.08 > 0.25 * 9.81 * 0.15 (+ the friction couple
// 0.5 P 0.01), i.e. P > 4.9 N: the limit (20 N) tips it; the QP lets the press push less.
TEST(CandidateCheck, RobustPressOnTheOverhangDoesNotTipTheBoardWhereTheLimitDoes) {
  OverhangCase c;
  int top = -1;
  for (std::size_t f = 0; f < c.board.faces().size(); ++f) {
    if (c.board.faces()[f].side == BoxSide::pos_z) top = static_cast<int>(f);
  }
  PressSite site;
  site.face = top;
  site.point_object_m = Eigen::Vector3d(0.23, 0.0, 0.005);  // world x = 1.28, 0.08 beyond the edge
  c.candidate.profile.robot = {press_contact(site, 0, Arm::left, c.board, GripperGeometry{})};
  // Nothing but gravity is applied (scale 0): the operation only names the point.
  const RobustContactForces f = robust_contact_forces(c.board, c.environment, c.candidate, c.push, 0.0);
  ASSERT_TRUE(f.gravity_held);
  const double tip_N = 0.25 * 9.81 * 0.15 / (0.08 - 0.5 * 0.01);
  EXPECT_GT(f.gravity_only_N[0], 0.0);
  EXPECT_LT(f.gravity_only_N[0], 0.8 * tip_N) << "tipping at " << tip_N << " N";

  const OperationCheckResult robust =
      check_candidate_operation(c.board, c.environment, c.candidate, c.push, 0.0);
  EXPECT_EQ(robust.status, SimulationStatus::Completed) << robust.message;
  EXPECT_TRUE(robust.stable) << "drift " << robust.drift_m << " m, rotation " << robust.rotation_rad;
  EXPECT_LT(robust.rotation_rad, 0.2 * M_PI / 180.0);

  CandidatePadSettings limit;
  limit.press_force = PressForce::limit;
  const OperationCheckResult tipped =
      check_candidate_operation(c.board, c.environment, c.candidate, c.push, 0.0, limit);
  EXPECT_FALSE(tipped.stable);
  EXPECT_GT(tipped.rotation_rad, 5.0 * M_PI / 180.0);
}

TEST(CandidateCheck, ACommandedGraspSqueezesTheBoardAgainstAWallAHeldOneDoesNot) {
  const test::WallSqueezeCase c;
  ASSERT_EQ(c.candidate.profile.environment.size(), 1u);
  ContactProfile grasp_only = c.candidate.profile;
  grasp_only.environment.clear();
  const double with_wall = c.margin(c.candidate.profile);
  const double pinch_alone = c.margin(grasp_only);
  // The wall adds a fifth: 14.9 N against 11.9 N of push (the pinch's capacity is shared with
  // the board's weight and its moment about the pads).
  ASSERT_GT(with_wall, 1.2 * pinch_alone) << with_wall << " vs " << pinch_alone;
  CandidatePadSettings held;
  held.grasp_force = GraspForce::held;
  // At QP margin 1.2 (the pinch alone: 0.95): the commanded grasp holds, the held one drops it.
  const double scale = with_wall / 1.2;
  const OperationCheckResult commanded =
      check_candidate_operation(c.board, c.environment, c.candidate, c.push, scale);
  EXPECT_TRUE(commanded.stable) << "drift " << commanded.drift_m << " m, rotation "
                                << commanded.rotation_rad;
  const OperationCheckResult dropped =
      check_candidate_operation(c.board, c.environment, c.candidate, c.push, scale, held);
  EXPECT_FALSE(dropped.stable);
  EXPECT_GT(dropped.drift_m, 10e-3);
  // Beyond the QP's margin the commanded grasp fails too.
  EXPECT_FALSE(check_candidate_operation(c.board, c.environment, c.candidate, c.push,
                                         with_wall / 0.95)
                   .stable);
  // The scene: both pads on one gripper body pushing with the QP's grasp force.
  const RobustContactForces f = robust_contact_forces(c.board, c.environment, c.candidate, c.push, scale);
  ASSERT_TRUE(f.ok);
  const Eigen::Vector3d squeeze = f.grasp_force_object_N(0, scale);
  EXPECT_GT(squeeze.x(), 1.0) << squeeze.transpose();  // into the wall (+x)
  const PhysicsScene scene = physics_scene_from_candidate(
      c.board, c.environment, c.candidate, {}, {}, {[squeeze](double) { return squeeze; }});
  ASSERT_EQ(scene.grippers.size(), 1u);
  EXPECT_EQ(scene.grippers[0].name, "right_gripper");
  EXPECT_TRUE(scene.grippers[0].force_world_N(0.0).isApprox(squeeze));
  ASSERT_EQ(scene.pads.size(), 2u);
  for (const PhysicsFingerPad& pad : scene.pads) EXPECT_EQ(pad.gripper, 0);
  EXPECT_TRUE(physics_scene_from_candidate(c.board, c.environment, c.candidate).grippers.empty());
  EXPECT_THROW((void)physics_scene_from_candidate(c.board, c.environment, c.candidate, {}, {},
                                                  {nullptr, nullptr}),
               std::invalid_argument);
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
  CandidatePadSettings negative_pen;
  negative_pen.pad_penetration_m = -1e-6;
  try {
    (void)physics_scene_from_candidate(c.board, c.environment, c.candidate, negative_pen);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pad_penetration_m"), std::string::npos) << e.what();
  }
}

// Issue 10 (agreement): each pad's contact stiffness is sized for its own force limit, so the
// press (20 N on a 6 mm square) sinks pad_penetration_m (1 um) into the board, not the
// 0.46 mm of the scene's k (sized for the board's weight on its largest face). Simulated: the
// settled penetration is the sized one (fails if the simulation ignored the pad's k).
TEST(CandidateCheck, PadStiffnessIsSizedForItsForceLimit) {
  const OverhangCase c;
  const PhysicsScene scene = physics_scene_from_candidate(c.board, c.environment, c.candidate);
  ASSERT_EQ(scene.pads.size(), 1u);
  const double k_scene = resolve_contact(scene).stiffness_N_per_m3;
  const double area_m2 = 0.006 * 0.006;
  const double pen_m = CandidatePadSettings{}.pad_penetration_m;
  const double k_pad = 20.0 / (area_m2 * pen_m);
  EXPECT_NEAR(scene.pads[0].contact_stiffness_N_per_m3, k_pad, 1e-9 * k_pad);
  EXPECT_GT(scene.pads[0].contact_stiffness_N_per_m3, 50.0 * k_scene);  // about 450x
  // The pad starts at its equilibrium depth: face pen_m below the board's top face (z = -0.09).
  const Eigen::Vector3d face_centre = scene.pads[0].T_world_pad * Eigen::Vector3d(0.0, 0.0, 0.003);
  EXPECT_NEAR(face_centre.z(), -0.09 - pen_m, 1e-9);
  const SimulationResult settled = simulate(scene, IntegratorSettings{}, 0.1);
  ASSERT_EQ(settled.status, SimulationStatus::Completed) << settled.message;
  bool found = false;
  for (const ContactSummary& contact : settled.final_contacts) {
    if (contact.other != "left_press_0" || !contact.touching) continue;
    found = true;
    EXPECT_NEAR(contact.max_penetration_m, pen_m, 0.2 * pen_m);
    EXPECT_NEAR(contact.normal_force_N, 20.0, 0.2);
  }
  EXPECT_TRUE(found);
  // 0: the scene's k, as before (20 N / (k A) deep, here about 0.46 mm).
  CandidatePadSettings scene_k;
  scene_k.pad_penetration_m = 0.0;
  const PhysicsScene soft = physics_scene_from_candidate(c.board, c.environment, c.candidate, scene_k);
  EXPECT_DOUBLE_EQ(soft.pads[0].contact_stiffness_N_per_m3, 0.0);
  const Eigen::Vector3d soft_face = soft.pads[0].T_world_pad * Eigen::Vector3d(0.0, 0.0, 0.003);
  EXPECT_NEAR(soft_face.z(), -0.09 - 20.0 / (k_scene * area_m2), 1e-9);
  EXPECT_GT(-0.09 - soft_face.z(), 1e-4);
}

}  // namespace
}  // namespace holdfast
