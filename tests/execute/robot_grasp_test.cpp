// The Baxter in a PhysicsScene: the left gripper's finger tip pads pinch a small box with a
// commanded finger force while the arm holds its pose (joint PD + gravity compensation).
#include <cstdio>

#include <gtest/gtest.h>

#include "holdfast/execute/simulation.hpp"
#include "holdfast/model/kinematics.hpp"

namespace holdfast {
namespace {

const std::string kBaxter = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";

struct GraspSetup {
  PhysicsScene scene;
  double pad_gap_m = 0.0;  // between the pads' inner faces, from FK
};

// The box (0.04 x 0.02 x 0.06 m, 0.1 kg) sits between the left pads with its 0.02 m side along
// the pinch; each finger pushes with finger_force_N.
GraspSetup grasp_scene(const RobotModel& robot, double finger_force_N) {
  Eigen::VectorXd q = robot.zero_configuration();
  const ArmChain& left = robot.arm("left");
  set_arm_joint_values(left, (ArmVector() << 0.0, 0.7, 0.0, 1.5, 0.0, 0.5, 0.0).finished(), q);
  const int jl = robot.joint_index("l_gripper_l_finger_joint");
  const int jr = robot.joint_index("l_gripper_r_finger_joint");
  // Opening q_l - q_r = 0.023 puts the inner faces 0.02 m apart (URDF offsets); leave room for
  // the equilibrium penetration of the pads (about 0.2 um each at 10 N).
  const double a = 0.5 * 0.023 - 2e-7;
  q[robot.joint(jl).q_index] = a;
  q[robot.joint(jr).q_index] = -a;

  KinematicsWorkspace ws(robot);
  forward_kinematics(robot, ws, q);
  const int tip_l = *robot.find_link("l_gripper_l_finger_tip");
  const int tip_r = *robot.find_link("l_gripper_r_finger_tip");
  const Pose T_wl = link_pose(robot, ws, tip_l) * robot.link(tip_l).collision_shapes.at(0).T_parent_shape;
  const Pose T_wr = link_pose(robot, ws, tip_r) * robot.link(tip_r).collision_shapes.at(0).T_parent_shape;

  GraspSetup g;
  g.pad_gap_m = (T_wl.translation() - T_wr.translation()).norm() - 0.0065;
  PhysicsObject& o = g.scene.object;
  o.name = "block";
  PlacedBox box;
  box.name = "block";
  box.size_m = Eigen::Vector3d(0.04, 0.02, 0.06);
  o.boxes.push_back(box);
  o.mass_kg = 0.1;
  o.inertia_com_kg_m2 = solid_box_inertia(0.1, box.size_m);
  o.friction = {0.5, 0.5};
  o.T_world_object.linear() = link_pose(robot, ws, tip_l).linear();
  o.T_world_object.translation() = 0.5 * (T_wl.translation() + T_wr.translation());

  PhysicsRobot r;
  r.model = &robot;
  r.q_initial = q;
  r.q_reference = q;
  r.friction = {0.5, 0.5};
  r.contact_links = {"l_gripper_l_finger_tip", "l_gripper_r_finger_tip"};
  // Closing: the left finger towards -y (q down), the right one towards +y (q up).
  r.force_commands.push_back({robot.joint(jl).q_index, [finger_force_N](double) { return -finger_force_N; }});
  r.force_commands.push_back({robot.joint(jr).q_index, [finger_force_N](double) { return finger_force_N; }});
  g.scene.robot = r;
  return g;
}

IntegratorSettings grasp_settings() {
  IntegratorSettings s;
  s.absolute_tolerance_q = 1e-9;
  s.absolute_tolerance_u = 1e-7;
  s.output_interval_s = 0.01;
  return s;
}

TEST(RobotGrasp, FingerPadsHoldABoxWithEnoughForceAndDropItWithout) {
  const RobotModel robot = load_urdf_file(kBaxter);
  for (double force_N : {10.0, 0.5}) {
    const GraspSetup g = grasp_scene(robot, force_N);
    ASSERT_NEAR(g.pad_gap_m, 0.02 - 4e-7, 1e-9);  // the URDF offsets used above
    const SimulationResult r = simulate(g.scene, grasp_settings(), 0.5);
    std::printf("    finger force %.1f N: drift %.3g m, rotation %.3g rad, rhs %ld, steps %ld, wall %.1f ms\n",
                force_N, r.max_translation_drift_m, r.max_rotation_drift_rad,
                r.counts.rhs_evaluations, r.counts.steps, 1e3 * r.counts.wall_time_s);
    for (const ContactSummary& c : r.final_contacts) {
      std::printf("      %s: touching %d, N %.3g, friction %.3g, area %.3g\n", c.other.c_str(),
                  c.touching, c.normal_force_N, c.friction_force_N, c.area_m2);
    }
    ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
    // Capacity 2 mu F: 10 N against the 0.98 N weight holds; 0.5 N does not.
    if (force_N > 1.0) {
      EXPECT_LT(r.max_translation_drift_m, 5e-3);
      ASSERT_EQ(r.final_contacts.size(), 2u);
      for (const ContactSummary& c : r.final_contacts) {
        EXPECT_TRUE(c.touching) << c.other;
        EXPECT_NEAR(c.area_m2, 0.016 * 0.037, 1e-6) << c.other;
      }
    } else {
      EXPECT_GT(r.max_translation_drift_m, 0.05);
    }
  }
}

TEST(RobotGrasp, UnknownContactLinkIsNamed) {
  const RobotModel robot = load_urdf_file(kBaxter);
  GraspSetup g = grasp_scene(robot, 10.0);
  g.scene.robot->contact_links.push_back("l_gripper_thumb");
  try {
    (void)simulate(g.scene, grasp_settings(), 0.1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown link 'l_gripper_thumb'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
