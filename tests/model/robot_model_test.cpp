// Tests of model/src/robot_model.cpp: URDF loading into the kinematic tree, lookups, arms, errors.

#include "holdfast/model/robot_model.hpp"

#include <cmath>
#include <fstream>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "holdfast/model/input_error.hpp"

namespace holdfast {
namespace {

const std::string kBaxterPath = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";

// A tiny two-joint robot written for these tests.
std::string small_urdf(const std::string& extra_link_body = "",
                       const std::string& inertial_rpy = "0 0 0") {
  return R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="root"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 0 0" rpy=")" + inertial_rpy + R"("/>
      <mass value="2.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
    <collision><origin xyz="0 0 0.5" rpy="0 0 0"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
    )" + extra_link_body + R"(
  </link>
  <link name="slider"/>
  <link name="tool"/>
  <joint name="a_hinge" type="revolute">
    <origin xyz="0 0 1" rpy="0 0 0"/><parent link="root"/><child link="arm"/>
    <axis xyz="0 0 2"/><limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="b_slide" type="prismatic">
    <origin xyz="1 0 0" rpy="0 0 0"/><parent link="arm"/><child link="slider"/>
    <axis xyz="1 0 0"/><limit lower="0.1" upper="0.5" effort="20" velocity="1"/>
  </joint>
  <joint name="c_tool" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/><parent link="slider"/><child link="tool"/>
  </joint>
</robot>)";
}

TEST(RobotModel, LoadsTheSmallRobotIntoDepthFirstOrder) {
  const RobotModel model = load_urdf_string(small_urdf(), "tiny.urdf");
  EXPECT_EQ(model.name(), "tiny");
  EXPECT_EQ(model.source(), "tiny.urdf");
  ASSERT_EQ(model.num_links(), 4);
  ASSERT_EQ(model.num_joints(), 3);
  EXPECT_EQ(model.num_q(), 2);
  EXPECT_EQ(model.link(0).name, "root");
  EXPECT_EQ(model.link(1).name, "arm");
  EXPECT_EQ(model.link(2).name, "slider");
  EXPECT_EQ(model.link(3).name, "tool");
  for (int j = 0; j < model.num_joints(); ++j) {
    EXPECT_EQ(model.joint(j).child_link, j + 1);
    EXPECT_LT(model.joint(j).parent_link, model.joint(j).child_link);
    EXPECT_EQ(model.link(j + 1).parent_joint, j);
  }
  const Joint& hinge = model.joint(*model.find_joint("a_hinge"));
  EXPECT_EQ(hinge.type, JointType::kRevolute);
  EXPECT_EQ(hinge.q_index, 0);
  EXPECT_TRUE(hinge.axis_joint.isApprox(Eigen::Vector3d::UnitZ()));  // normalized from (0 0 2)
  EXPECT_DOUBLE_EQ(hinge.limits.lower, -1.0);
  EXPECT_DOUBLE_EQ(hinge.limits.effort, 10.0);
  EXPECT_DOUBLE_EQ(hinge.limits.velocity, 2.0);
  EXPECT_DOUBLE_EQ(hinge.T_parent_joint.translation().z(), 1.0);
  const Joint& tool = model.joint(*model.find_joint("c_tool"));
  EXPECT_EQ(tool.q_index, -1);
  EXPECT_FALSE(tool.movable());
  // rigid bodies: tool is welded to slider.
  EXPECT_EQ(model.link(3).rigid_body, 2);
  EXPECT_EQ(model.link(2).rigid_body, 2);
  EXPECT_EQ(model.link(1).rigid_body, 1);
  EXPECT_TRUE(model.warnings().empty());
  EXPECT_TRUE(model.arms().empty());
}

TEST(RobotModel, ZeroConfigurationIsClampedIntoLimits) {
  const RobotModel model = load_urdf_string(small_urdf(), "tiny.urdf");
  const Eigen::VectorXd q0 = model.zero_configuration();
  ASSERT_EQ(q0.size(), 2);
  EXPECT_DOUBLE_EQ(q0(0), 0.0);
  EXPECT_DOUBLE_EQ(q0(1), 0.1);  // prismatic range [0.1, 0.5] excludes 0
  EXPECT_DOUBLE_EQ(model.lower_limits()(1), 0.1);
  EXPECT_DOUBLE_EQ(model.upper_limits()(1), 0.5);
}

TEST(RobotModel, InertialRotationIsFoldedIntoTheLinkFrame) {
  const RobotModel model = load_urdf_string(small_urdf("", "0 0 1.5707963267948966"), "tiny.urdf");
  const Inertial& in = model.link(1).inertial;
  EXPECT_DOUBLE_EQ(in.mass_kg, 2.0);
  EXPECT_NEAR(in.com_link_m.x(), 0.1, 1e-15);
  // A 90 degree yaw swaps ixx and iyy.
  EXPECT_NEAR(in.inertia_com_kgm2(0, 0), 0.2, 1e-12);
  EXPECT_NEAR(in.inertia_com_kgm2(1, 1), 0.1, 1e-12);
  EXPECT_NEAR(in.inertia_com_kgm2(2, 2), 0.3, 1e-12);
  EXPECT_NEAR(in.inertia_com_kgm2(0, 1), 0.0, 1e-12);
}

TEST(RobotModel, CollisionPrimitivesAreReadAndMeshesSkippedWithOneWarning) {
  const std::string extra =
      R"(<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://nowhere/missing.stl"/></geometry></collision>
    <collision><origin xyz="0 1 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>)";
  const RobotModel model = load_urdf_string(small_urdf(extra), "tiny.urdf");
  const Link& arm = model.link(1);
  ASSERT_EQ(arm.collision_shapes.size(), 3u);
  const auto* box = std::get_if<BoxShape>(&arm.collision_shapes[0].shape);
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->size_m.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_DOUBLE_EQ(arm.collision_shapes[0].T_parent_shape.translation().z(), 0.5);
  const auto* cyl = std::get_if<CylinderShape>(&arm.collision_shapes[1].shape);
  ASSERT_NE(cyl, nullptr);
  EXPECT_DOUBLE_EQ(cyl->radius_m, 0.05);
  EXPECT_DOUBLE_EQ(cyl->length_m, 0.4);
  EXPECT_DOUBLE_EQ(arm.collision_shapes[1].T_parent_shape.translation().y(), 1.0);
  const auto* sphere = std::get_if<SphereShape>(&arm.collision_shapes[2].shape);
  ASSERT_NE(sphere, nullptr);
  EXPECT_DOUBLE_EQ(sphere->radius_m, 0.07);
  ASSERT_EQ(model.warnings().size(), 1u);
  EXPECT_NE(model.warnings()[0].find("missing.stl"), std::string::npos);
  EXPECT_NE(model.warnings()[0].find("'arm'"), std::string::npos);
}

TEST(RobotModel, LookupsByNameAndTheirErrors) {
  const RobotModel model = load_urdf_string(small_urdf(), "tiny.urdf");
  EXPECT_EQ(model.find_link("slider"), 2);
  EXPECT_EQ(model.find_link("nope"), std::nullopt);
  EXPECT_EQ(model.find_joint("b_slide"), 1);
  EXPECT_EQ(model.link_index("tool"), 3);
  try {
    (void)model.link_index("elbow", "scene.robot.tip");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "tiny.urdf");
    EXPECT_EQ(e.key(), "scene.robot.tip");
    EXPECT_NE(std::string(e.what()).find("unknown link 'elbow'"), std::string::npos) << e.what();
  }
  try {
    (void)model.joint_index("knee", "--joints");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown joint 'knee'"), std::string::npos) << e.what();
  }
  try {
    (void)model.arm("left");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no arm 'left'"), std::string::npos) << what;
    EXPECT_NE(what.find("left_s0"), std::string::npos) << what;
  }
}

TEST(RobotModel, MalformedUrdfThrowsInputErrorNamingTheFile) {
  try {
    (void)load_urdf_string("<robot name='x'><link name='a'/><joint name='j' type='revolute'>",
                           "broken.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "broken.urdf");
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos);
  }
  EXPECT_THROW((void)load_urdf_string("not xml at all", "junk.urdf"), InputError);
  try {
    (void)load_urdf_file("/nonexistent/dir/robot.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/robot.urdf"), std::string::npos);
  }
}

TEST(RobotModel, UnsupportedJointTypeAndInvertedLimitsAreInputErrors) {
  std::string floating = small_urdf();
  floating.replace(floating.find("type=\"prismatic\""), 16, "type=\"floating\"");
  try {
    (void)load_urdf_string(floating, "float.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b_slide"), std::string::npos) << e.what();
  }
  std::string inverted = small_urdf();
  inverted.replace(inverted.find("lower=\"0.1\" upper=\"0.5\""), 23, "lower=\"0.5\" upper=\"0.1\"");
  try {
    (void)load_urdf_string(inverted, "inverted.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b_slide"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0.5"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, ContinuousJointsHaveInfiniteLimits) {
  std::string text = small_urdf();
  text.replace(text.find("type=\"revolute\""), 15, "type=\"continuous\"");
  const RobotModel model = load_urdf_string(text, "cont.urdf");
  const Joint& hinge = model.joint(0);
  EXPECT_EQ(hinge.type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(hinge.limits.lower) && hinge.limits.lower < 0);
  EXPECT_TRUE(std::isinf(hinge.limits.upper) && hinge.limits.upper > 0);
  EXPECT_STREQ(to_string(hinge.type), "continuous");
}

TEST(RobotModel, BaxterArmsGrippersAndMimicJoints) {
  const RobotModel model = load_urdf_file(kBaxterPath);
  EXPECT_TRUE(model.warnings().empty()) << model.warnings().front();
  // 7 per arm, head_pan, two fingers per hand.
  EXPECT_EQ(model.num_q(), 19);
  ASSERT_EQ(model.arms().size(), 2u);
  for (const std::string side : {"left", "right"}) {
    const ArmChain& arm = model.arm(side);
    EXPECT_EQ(arm.name, side);
    EXPECT_EQ(model.link(arm.tip_link).name, side + "_gripper");
    EXPECT_EQ(model.link(arm.hand_link).name, side + "_hand");
    const char* suffixes[] = {"_s0", "_s1", "_e0", "_e1", "_w0", "_w1", "_w2"};
    for (int i = 0; i < ArmChain::kDof; ++i) {
      EXPECT_EQ(model.joint(arm.joints[static_cast<std::size_t>(i)]).name, side + suffixes[i]);
      EXPECT_EQ(model.joint(arm.joints[static_cast<std::size_t>(i)]).q_index,
                arm.q_indices[static_cast<std::size_t>(i)]);
    }
    EXPECT_DOUBLE_EQ(arm.lower(1), -2.147);
    EXPECT_DOUBLE_EQ(arm.upper(3), 2.618);
    EXPECT_DOUBLE_EQ(arm.neutral(1), -0.55);
    EXPECT_DOUBLE_EQ(arm.neutral(3), 0.75);
    EXPECT_DOUBLE_EQ(arm.neutral(5), 1.26);
    ASSERT_EQ(arm.finger_joints.size(), 2u);
    const std::string g(1, side[0]);
    const Joint& l = model.joint(model.joint_index(g + "_gripper_l_finger_joint"));
    const Joint& r = model.joint(model.joint_index(g + "_gripper_r_finger_joint"));
    EXPECT_EQ(l.type, JointType::kPrismatic);
    EXPECT_DOUBLE_EQ(l.limits.upper, 0.020833);
    EXPECT_DOUBLE_EQ(r.limits.lower, -0.020833);
    ASSERT_TRUE(r.mimic.has_value());
    EXPECT_EQ(model.joint(r.mimic->mimicked_joint).name, l.name);
    EXPECT_DOUBLE_EQ(r.mimic->multiplier, -1.0);
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_q());
  const Joint& l = model.joint(model.joint_index("l_gripper_l_finger_joint"));
  const Joint& r = model.joint(model.joint_index("l_gripper_r_finger_joint"));
  q(l.q_index) = 0.01;
  apply_mimic_joints(model, q);
  EXPECT_DOUBLE_EQ(q(r.q_index), -0.01);
  // Masses from the facts file (section 5): one arm upper_shoulder..hand = 19.71082 kg.
  double arm_mass = 0.0;
  for (const char* name : {"left_upper_shoulder", "left_lower_shoulder", "left_upper_elbow",
                           "left_lower_elbow", "left_upper_forearm", "left_lower_forearm",
                           "left_wrist", "left_hand"}) {
    arm_mass += model.link(model.link_index(name)).inertial.mass_kg;
  }
  EXPECT_NEAR(arm_mass, 19.71082, 1e-9);
  EXPECT_DOUBLE_EQ(model.joint(model.joint_index("left_s1")).limits.effort, 50.0);
  EXPECT_DOUBLE_EQ(model.joint(model.joint_index("left_w0")).limits.effort, 15.0);
}

TEST(RobotModel, OfficialBaxterUrdfLoadsWithMeshWarnings) {
  const std::string path = std::string(HOLDFAST_SHARED_DIR) + "/reference/baxter_official.urdf";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " is absent";
  const RobotModel model = load_urdf_file(path);
  EXPECT_EQ(model.name(), "baxter");
  EXPECT_FALSE(model.warnings().empty());  // torso and pedestal collision meshes
  bool torso_warned = false;
  for (const std::string& w : model.warnings()) {
    if (w.find("'torso'") != std::string::npos) torso_warned = true;
  }
  EXPECT_TRUE(torso_warned);
  ASSERT_EQ(model.arms().size(), 2u);
  EXPECT_EQ(model.link(model.arm("right").tip_link).name, "right_gripper");
  EXPECT_TRUE(model.arm("left").finger_joints.empty());
}

}  // namespace
}  // namespace holdfast
