#include "holdfast/plan/candidate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "plan/synthetic_board.hpp"

namespace holdfast {
namespace {

using testing::make_synthetic_board;
using testing::synthetic_box_faces;
using testing::synthetic_grasp;

ContactProfile board_on_table(double u_hi) {
  ContactProfile p;
  EnvironmentContact env;
  env.support_face = 0;
  env.object_face = 5;  // -z: u = +x, v = -y
  env.region_face_m = {{-0.3, -0.2}, {u_hi, -0.2}, {u_hi, 0.2}, {-0.3, 0.2}};
  env.mu = 0.5;
  env.material = "foam/wood";
  p.environment = {env};
  p.gravity_dir_object = -Eigen::Vector3d::UnitZ();
  return p;
}

Operation push_down_at(double x, double y, double force_N) {
  Operation op;
  op.T_object_tool = Pose::Identity();
  op.T_object_tool.linear() = rotation_from_rpy(Eigen::Vector3d(M_PI, 0, 0));  // tool z = -z
  op.T_object_tool.translation() = Eigen::Vector3d(x, y, 0.01);
  op.wrench_tool.force_N = Eigen::Vector3d(0, 0, force_N);
  return op;
}

TEST(CandidateTest, ProblemPutsRegionVerticesOnTheFaceWithInwardNormals) {
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.01);
  ContactProfile p = board_on_table(0.1);
  p.robot.push_back(synthetic_grasp(Arm::right, 3, Eigen::Vector2d(0.0, -0.185), 0.01));
  p.robot[0].points_object[0].mu = 99.0;  // overridden by the contact's own mu
  const ObjectMass mass{0.5, Eigen::Vector3d(0.01, 0.02, 0.0), 9.81};
  Operation op = push_down_at(0.2, 0.05, 20.0);
  op.wrench_tool.torque_Nm = Eigen::Vector3d(0, 0, 0.3);
  StabilityProblem problem;
  build_stability_problem(p, faces, mass, op, problem);

  ASSERT_EQ(problem.contacts.size(), 6u);
  // Face -z: u = +x, v = -y, centre (0, 0, -0.01). Vertex (0.1, 0.2) -> (0.1, -0.2, -0.01).
  EXPECT_TRUE(problem.contacts[2].position_m.isApprox(Eigen::Vector3d(0.1, -0.2, -0.01)));
  EXPECT_TRUE(problem.contacts[0].normal.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_DOUBLE_EQ(problem.contacts[0].mu, 0.5);
  EXPECT_FALSE(problem.contacts[0].max_normal_force_N.has_value());
  EXPECT_DOUBLE_EQ(problem.contacts[4].mu, 0.8);
  ASSERT_TRUE(problem.contacts[4].max_normal_force_N.has_value());
  EXPECT_DOUBLE_EQ(*problem.contacts[4].max_normal_force_N, 30.0);
  EXPECT_TRUE(problem.gravity_mps2.isApprox(Eigen::Vector3d(0, 0, -9.81)));
  EXPECT_TRUE(problem.com_m.isApprox(mass.com_object_m));
  EXPECT_TRUE(problem.point_m.isApprox(Eigen::Vector3d(0.2, 0.05, 0.01)));
  EXPECT_TRUE(problem.wrench_at_point.force_N.isApprox(Eigen::Vector3d(0, 0, -20.0)));
  EXPECT_TRUE(problem.wrench_at_point.torque_Nm.isApprox(Eigen::Vector3d(0, 0, -0.3)));

  // Reusing the buffer for a smaller profile shrinks it.
  build_stability_problem(board_on_table(0.1), faces, mass, op, problem);
  EXPECT_EQ(problem.contacts.size(), 4u);
}

TEST(CandidateTest, FlippedGravityFollowsTheProfile) {
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.01);
  ContactProfile p = board_on_table(0.3);
  p.gravity_dir_object = Eigen::Vector3d(0, 1, 0);
  StabilityProblem problem;
  build_stability_problem(p, faces, ObjectMass{2.0, Eigen::Vector3d::Zero(), 9.0},
                          push_down_at(0, 0, 1), problem);
  EXPECT_TRUE(problem.gravity_mps2.isApprox(Eigen::Vector3d(0, 9.0, 0)));
}

TEST(CandidateTest, OverhangNeedsAGripperAgainstADownwardCut) {
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.01);
  const ObjectMass mass{0.5, Eigen::Vector3d::Zero(), 9.81};
  StabilityProblem problem;
  // Fully supported: a downward push is resisted.
  build_stability_problem(board_on_table(0.3), faces, mass, push_down_at(0.2, 0.0, 30.0), problem);
  EXPECT_TRUE(check_stability(problem).stable());
  // Board on the table up to x = 0; a 30 N push at x = 0.2 tips it (weight 4.9 N at x = 0).
  build_stability_problem(board_on_table(0.0), faces, mass, push_down_at(0.2, 0.0, 30.0), problem);
  EXPECT_FALSE(check_stability(problem).stable());
  // A pinch at the far edge holds it.
  ContactProfile held = board_on_table(0.0);
  held.robot.push_back(synthetic_grasp(Arm::left, 0, Eigen::Vector2d(-0.285, 0.0), 0.01));
  build_stability_problem(held, faces, mass, push_down_at(0.2, 0.0, 30.0), problem);
  EXPECT_TRUE(check_stability(problem).stable());
}

TEST(CandidateTest, ObjectModelOverloadMatchesTheFaceList) {
  PlacedShape box;
  box.name = "board";
  box.shape = BoxShape{Eigen::Vector3d(0.6, 0.4, 0.02)};
  const ObjectModel object = ObjectModel::from_mass("board", {box}, 0.5, Material{"foam", 0.5});
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.01);
  ASSERT_EQ(object.faces().size(), faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {  // the synthetic faces follow object.hpp
    EXPECT_TRUE(object.faces()[i].normal.isApprox(faces[i].normal)) << i;
    EXPECT_TRUE(object.faces()[i].axis_u.isApprox(faces[i].axis_u)) << i;
    EXPECT_TRUE(object.faces()[i].axis_v.isApprox(faces[i].axis_v)) << i;
    EXPECT_TRUE(object.faces()[i].centre_m.isApprox(faces[i].centre_m)) << i;
  }
  ContactProfile p = board_on_table(0.1);
  p.robot.push_back(synthetic_grasp(Arm::left, 0, Eigen::Vector2d(-0.285, 0.0), 0.01));
  const Operation op = push_down_at(0.2, 0.0, 25.0);
  const StabilityProblem a = build_stability_problem(p, object, 9.81, op);
  StabilityProblem b;
  build_stability_problem(p, faces, ObjectMass{0.5, Eigen::Vector3d::Zero(), 9.81}, op, b);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_TRUE(a.contacts[k].position_m.isApprox(b.contacts[k].position_m)) << k;
  }
  EXPECT_DOUBLE_EQ(a.mass_kg, 0.5);
  EXPECT_EQ(check_stability(a).status, check_stability(b).status);
}

TEST(CandidateTest, BadObjectFaceIsReported) {
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.01);
  ContactProfile p = board_on_table(0.3);
  p.environment[0].object_face = 6;
  StabilityProblem problem;
  try {
    build_stability_problem(p, faces, ObjectMass{}, push_down_at(0, 0, 1), problem);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("object_face 6"), std::string::npos) << e.what();
  }
}

TEST(CandidateTest, RobotContactLookupAndNames) {
  ContactProfile p = board_on_table(0.3);
  p.robot.push_back(synthetic_grasp(Arm::right, 3, Eigen::Vector2d(0.0, -0.185), 0.01));
  ASSERT_NE(robot_contact(p, Arm::right), nullptr);
  EXPECT_EQ(robot_contact(p, Arm::right)->site, 3);
  EXPECT_EQ(robot_contact(p, Arm::left), nullptr);
  EXPECT_STREQ(to_string(Arm::left), "left");
  EXPECT_STREQ(to_string(RobotContactKind::press), "press");
}

TEST(CandidateTest, SyntheticBoardHasTheAdvertisedSize) {
  const auto board = make_synthetic_board(testing::synthetic_spec_for(1172));
  EXPECT_EQ(board.candidates.size(), 1200u);
  EXPECT_EQ(board.operations.size(), 28u);
  EXPECT_EQ(board.accessible.size(), 28u);
}

// Issue 10: build_stability_problem numbers the patches (regions, then grasp pads) that the
// patch, twist and pressure friction models read; the corner model ignores them.
RobotContact two_pad_grasp(Arm arm, double x) {
  RobotContact r;
  r.arm = arm;
  r.kind = RobotContactKind::grasp;
  r.site = 1;
  r.max_normal_force_N = 25.0;
  r.mu = 0.8;
  for (int pad = 0; pad < 2; ++pad) {
    for (int corner = 0; corner < 4; ++corner) {  // Z order, as contact_regions.cpp
      PointContact c;
      c.position_m = Eigen::Vector3d(x + ((corner & 1) ? 0.008 : -0.008),
                                     0.18 + ((corner & 2) ? 0.018 : -0.018), pad == 0 ? 0.01 : -0.01);
      c.normal = pad == 0 ? Eigen::Vector3d(-Eigen::Vector3d::UnitZ()) : Eigen::Vector3d::UnitZ();
      c.limit_group = pad;
      r.points_object.push_back(c);
    }
  }
  return r;
}

TEST(CandidateTest, ProblemNumbersPatchesForThePatchFrictionModel) {
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.01);
  ContactProfile p = board_on_table(0.1);
  EnvironmentContact wall = p.environment[0];
  wall.object_face = 1;  // -x
  wall.region_face_m = {{-0.1, -0.005}, {0.1, -0.005}, {0.1, 0.005}, {-0.1, 0.005}};
  p.environment.push_back(wall);
  p.robot.push_back(two_pad_grasp(Arm::left, -0.1));
  p.robot.push_back(synthetic_grasp(Arm::right, 3, Eigen::Vector2d(0.0, -0.185), 0.01));
  p.robot.push_back(two_pad_grasp(Arm::right, 0.1));
  const ObjectMass mass{0.5, Eigen::Vector3d::Zero(), 9.81};
  Operation op = push_down_at(0.0, 0.0, 0.0);
  op.wrench_tool.torque_Nm = Eigen::Vector3d(0, 0, 1.0);  // a twist about the board's normal
  StabilityProblem problem;
  build_stability_problem(p, faces, mass, op, problem);
  ASSERT_EQ(problem.contacts.size(), 4u + 4u + 8u + 2u + 8u);
  const std::vector<int> expected = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3,
                                     -1, -1, 4, 4, 4, 4, 5, 5, 5, 5};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(problem.contacts[i].patch, expected[i]) << i;
    EXPECT_FALSE(problem.contacts[i].friction_point_m.has_value()) << i;
  }
  // A stale friction point in a reused buffer is cleared.
  problem.contacts[0].friction_point_m = Eigen::Vector3d::Zero();
  build_stability_problem(p, faces, mass, op, problem);
  EXPECT_FALSE(problem.contacts[0].friction_point_m.has_value());

  // The patch model lowers the twisting margin, the corner model is the one without patches.
  const StabilitySettings corners = testing::paper_stability();
  StabilitySettings patch;
  patch.friction_model = FrictionModel::patch;
  StabilityQuery q;
  q.want_margin = true;
  const double off = check_stability(problem, corners, q).margin;
  const double on = check_stability(problem, patch, q).margin;
  StabilityProblem untagged = problem;
  for (PointContact& c : untagged.contacts) c.patch = -1;
  EXPECT_EQ(check_stability(untagged, corners, q).margin, off);
  EXPECT_EQ(check_stability(untagged, patch, q).margin, off);
  ASSERT_TRUE(std::isfinite(off) && std::isfinite(on));
  EXPECT_LT(on, 0.99 * off);
  EXPECT_GT(on, 0.3 * off);
}

}  // namespace
}  // namespace holdfast
