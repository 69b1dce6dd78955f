// Tests of robots/baxter/baxter.urdf, the project's own Baxter: FK reference values of
// shared/reference/baxter_facts.md section 11, agreement with the official (deprecated) URDF
// when it is present, gripper geometry (section 8), and that a wrong joint origin is detected.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast {
namespace {

const std::string kBaxterPath = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";
const std::string kOfficialPath =
    std::string(HOLDFAST_SHARED_DIR) + "/reference/baxter_official.urdf";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Reference {
  const char* link;
  double q[7];  // s0..w2 of the link's arm
  Eigen::Vector3d position_m;
  Eigen::Quaterniond quat;  // (w, x, y, z) constructor order; NaN w = not given
};

const double kNeutral[7] = {0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0};
const double kZero[7] = {0, 0, 0, 0, 0, 0, 0};
const double kNoQuat = std::nan("");

// Facts section 11. The gripper values are those of the electric gripper with extended fingers
// (endpoint 0.1577 m beyond the hand), the configuration robots/baxter/baxter.urdf uses.
std::vector<Reference> references() {
  std::vector<Reference> refs;
  auto add = [&refs](const char* link, const double* q, Eigen::Vector3d p, Eigen::Quaterniond r) {
    Reference ref{link, {}, p, r};
    for (int i = 0; i < 7; ++i) ref.q[i] = q[i];
    refs.push_back(ref);
  };
  add("left_hand", kZero, {0.797462, 0.992465, 0.320976},
      Eigen::Quaterniond(0.653281, -0.270599, 0.653281, 0.270599));
  add("right_hand", kZero, {0.797462, -0.992465, 0.320976},
      Eigen::Quaterniond(0.653281, 0.270599, 0.653281, -0.270599));
  add("left_gripper", kZero, {0.908972, 1.103976, 0.320976},
      Eigen::Quaterniond(0.653281, -0.270599, 0.653281, 0.270599));
  add("right_gripper", kZero, {0.908972, -1.103976, 0.320976},
      Eigen::Quaterniond(0.653281, 0.270599, 0.653281, -0.270599));
  add("left_hand", kNeutral, {0.633928, 0.828931, 0.219351},
      Eigen::Quaterniond(0.051155, -0.382097, 0.922462, 0.021189));
  add("right_hand", kNeutral, {0.633928, -0.828931, 0.219351},
      Eigen::Quaterniond(0.051155, 0.382097, 0.922462, -0.021189));
  add("left_gripper", kNeutral, {0.646258, 0.841260, 0.062618},
      Eigen::Quaterniond(kNoQuat, 0, 0, 0));
  add("right_gripper", kNeutral, {0.646258, -0.841260, 0.062618},
      Eigen::Quaterniond(kNoQuat, 0, 0, 0));
  return refs;
}

struct ReferenceErrors {
  double position_m = 0.0;
  double quaternion = 0.0;
};

// The largest deviation of `model` from the section 11 references.
ReferenceErrors reference_errors(const RobotModel& model) {
  KinematicsWorkspace ws(model);
  ReferenceErrors worst;
  for (const Reference& ref : references()) {
    const std::string link_name = ref.link;
    const std::string side = link_name.rfind("left", 0) == 0 ? "left" : "right";
    const ArmChain& arm = model.arm(side);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_q());
    ArmVector q_arm;
    for (int i = 0; i < 7; ++i) q_arm(i) = ref.q[i];
    set_arm_joint_values(arm, q_arm, q);
    forward_kinematics(model, ws, q);
    const Pose& T = link_pose(model, ws, model.link_index(link_name));
    worst.position_m = std::max(worst.position_m, (T.translation() - ref.position_m).norm());
    if (!std::isnan(ref.quat.w())) {
      const Eigen::Quaterniond got(T.linear());
      const double d = std::min((got.coeffs() - ref.quat.coeffs()).norm(),
                                (got.coeffs() + ref.quat.coeffs()).norm());
      worst.quaternion = std::max(worst.quaternion, d);
    }
  }
  return worst;
}

TEST(BaxterUrdf, ForwardKinematicsMatchesTheFactsReferenceValues) {
  const RobotModel model = load_urdf_file(kBaxterPath);
  const ReferenceErrors e = reference_errors(model);
  // The facts print 6 decimals: a rounding error of up to 0.5e-6 per coordinate.
  EXPECT_LT(e.position_m, 1e-6);
  EXPECT_LT(e.quaternion, 1e-6);
}

TEST(BaxterUrdf, APerturbedJointOriginIsDetected) {
  std::string text = read_text(kBaxterPath);
  // Move left_e1's origin by 1 mm (z 0.26242 -> 0.26342): the reference check must fail.
  const std::string joint = "<joint name=\"left_e1\"";
  const std::size_t at = text.find(joint);
  ASSERT_NE(at, std::string::npos);
  const std::string origin = "xyz=\"0.069 0 0.26242\"";
  const std::size_t o = text.find(origin, at);
  ASSERT_NE(o, std::string::npos);
  text.replace(o, origin.size(), "xyz=\"0.069 0 0.26342\"");
  const RobotModel perturbed = load_urdf_string(text, "perturbed.urdf");
  const ReferenceErrors e = reference_errors(perturbed);
  EXPECT_GT(e.position_m, 5e-4);  // the 1e-6 check above would catch it by far
  EXPECT_LT(e.position_m, 2e-3);
}

TEST(BaxterUrdf, HeaderCommentCitesItsSources) {
  const std::string text = read_text(kBaxterPath);
  EXPECT_NE(text.find("baxter_facts.md"), std::string::npos);
  EXPECT_NE(text.find("S1"), std::string::npos);
  EXPECT_NE(text.find("S2"), std::string::npos);
  EXPECT_NE(text.find("extended_narrow"), std::string::npos);
  EXPECT_LT(text.find("<!--"), text.find("<robot"));
}

TEST(BaxterUrdf, FileIsTheGeneratorsOutput) {
  if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  const std::string script =
      std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/generate_baxter_urdf.py";
  const std::string out = ::testing::TempDir() + "holdfast_baxter_generated.urdf";
  ASSERT_EQ(std::system(("python3 '" + script + "' '" + out + "' > /dev/null").c_str()), 0);
  EXPECT_TRUE(read_text(out) == read_text(kBaxterPath))
      << "robots/baxter/baxter.urdf differs from generate_baxter_urdf.py's output: edit the "
         "script and regenerate";
  std::remove(out.c_str());
}

TEST(BaxterUrdf, BodyGeometryFromTheFacts) {
  const RobotModel model = load_urdf_file(kBaxterPath);
  const auto box_of = [&model](const char* link) {
    const Link& l = model.link(model.link_index(link));
    EXPECT_EQ(l.collision_shapes.size(), 1u) << link;
    return std::get<BoxShape>(l.collision_shapes.at(0).shape).size_m;
  };
  EXPECT_LT((box_of("torso") - Eigen::Vector3d(0.4173, 0.6707, 0.9367)).norm(), 1e-9);
  // Pedestal (the collision mesh's dimensions, S3): a base box from the floor (z = -0.9242,
  // section 7) to z = -0.6466, and a column of radius 0.1622 from there to the torso's bottom.
  const Link& pedestal = model.link(model.link_index("pedestal"));
  ASSERT_EQ(pedestal.collision_shapes.size(), 2u);
  const PlacedShape& base = pedestal.collision_shapes[0];
  const Eigen::Vector3d base_size = std::get<BoxShape>(base.shape).size_m;
  EXPECT_LT((base_size - Eigen::Vector3d(0.9191, 0.8314, 0.2776)).norm(), 1e-9);
  EXPECT_NEAR(base.T_parent_shape.translation().z() - base_size.z() / 2, -0.9242, 1e-9);
  EXPECT_NEAR(base.T_parent_shape.translation().x() + base_size.x() / 2, 0.4171, 1e-9);  // front
  const PlacedShape& column = pedestal.collision_shapes[1];
  const CylinderShape& cylinder = std::get<CylinderShape>(column.shape);
  EXPECT_NEAR(cylinder.radius_m, 0.1622, 1e-9);
  EXPECT_NEAR(column.T_parent_shape.translation().z() + cylinder.length_m / 2, -0.0615, 1e-9);
  EXPECT_NEAR(column.T_parent_shape.translation().z() - cylinder.length_m / 2, -0.6466, 1e-9);
  EXPECT_LT(column.T_parent_shape.translation().head<2>().norm(), 1e-12);
  // Head: two r 0.22 spheres centred at (0.04, -+0.04, 0.75) in the base frame.
  KinematicsWorkspace ws(model);
  forward_kinematics(model, ws, Eigen::VectorXd::Zero(model.num_q()));
  for (int i = 1; i <= 2; ++i) {
    const int link = model.link_index("collision_head_link_" + std::to_string(i));
    const PlacedShape& s = model.link(link).collision_shapes.at(0);
    EXPECT_DOUBLE_EQ(std::get<SphereShape>(s.shape).radius_m, 0.22);
    const Eigen::Vector3d c = link_pose(model, ws, link) * s.T_parent_shape.translation();
    EXPECT_LT((c - Eigen::Vector3d(0.04, i == 1 ? -0.04 : 0.04, 0.75)).norm(), 1e-12);
  }
  // Arm cylinders: upper shoulder r 0.06, L 0.2722.
  const Link& us = model.link(model.link_index("right_upper_shoulder"));
  const auto& cyl = std::get<CylinderShape>(us.collision_shapes.at(0).shape);
  EXPECT_DOUBLE_EQ(cyl.radius_m, 0.06);
  EXPECT_DOUBLE_EQ(cyl.length_m, 0.2722);
}

// Inner gap between the two tip pads along the finger travel (gripper_base y), facts section 8.
double tip_gap_m(const RobotModel& model, const std::string& g, double l_finger_m) {
  KinematicsWorkspace ws(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_q());
  q(model.joint(model.joint_index(g + "_gripper_l_finger_joint")).q_index) = l_finger_m;
  apply_mimic_joints(model, q);
  forward_kinematics(model, ws, q);
  const std::string side = g == "l" ? "left" : "right";
  const Pose& T_world_base = link_pose(model, ws, model.link_index(side + "_gripper_base"));
  double face[2];
  for (int k = 0; k < 2; ++k) {
    const int tip = model.link_index(g + "_gripper_" + (k == 0 ? "l" : "r") + "_finger_tip");
    const PlacedShape& pad = model.link(tip).collision_shapes.at(0);
    const Pose T_base_pad = T_world_base.inverse() * link_pose(model, ws, tip) * pad.T_parent_shape;
    const double half_y = std::abs((T_base_pad.linear() *
                                    std::get<BoxShape>(pad.shape).size_m.cwiseProduct(
                                        Eigen::Vector3d(0, 0.5, 0)))
                                       .y());
    face[k] = T_base_pad.translation().y() + (k == 0 ? -half_y : half_y);
  }
  return face[0] - face[1];
}

TEST(BaxterUrdf, GripperOpeningRangeMatchesSection8) {
  const RobotModel model = load_urdf_file(kBaxterPath);
  for (const std::string g : {"l", "r"}) {
    EXPECT_NEAR(tip_gap_m(model, g, 0.0), -0.0030, 1e-9) << g;       // slot 1: tips meet
    EXPECT_NEAR(tip_gap_m(model, g, 0.020833), 0.038666, 1e-6) << g;  // 38.7 mm open
  }
  // The endpoint is 0.1577 m beyond the hand, along the hand's z.
  KinematicsWorkspace ws(model);
  forward_kinematics(model, ws, Eigen::VectorXd::Zero(model.num_q()));
  const Pose T_hand_gripper = link_pose(model, ws, model.link_index("left_hand")).inverse() *
                              link_pose(model, ws, model.link_index("left_gripper"));
  EXPECT_LT((T_hand_gripper.translation() - Eigen::Vector3d(0, 0, 0.1577)).norm(), 1e-12);
  EXPECT_TRUE(T_hand_gripper.linear().isIdentity(1e-12));
}

// Facts section 1: FK_right(-s0, s1, -e0, e1, -w0, w1, -w2) mirrors FK_left(q) in y.
TEST(BaxterUrdf, RightArmMirrorsTheLeftArm) {
  const RobotModel model = load_urdf_file(kBaxterPath);
  const ArmChain& left = model.arm("left");
  const ArmChain& right = model.arm("right");
  std::mt19937_64 rng(31);
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  double worst_m = 0.0, worst_rot = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    ArmVector q_left;
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> dist(left.lower(i), left.upper(i));
      q_left(i) = dist(rng);
    }
    ArmVector q_right = q_left;
    for (int i : {0, 2, 4, 6}) q_right(i) = -q_left(i);
    const Pose T_left = arm_tip_pose(left, q_left);
    const Pose T_right = arm_tip_pose(right, q_right);
    worst_m = std::max(worst_m, (M * T_left.translation() - T_right.translation()).norm());
    // Mirrored frame: M R M (a reflection of both the space and the frame's y axis).
    worst_rot = std::max(worst_rot, (M * T_left.linear() * M - T_right.linear()).cwiseAbs().maxCoeff());
  }
  // Not exact: the files' "1.57079632679" is pi/2 - 5e-12, which breaks the symmetry at ~1e-11.
  EXPECT_LT(worst_m, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
}

TEST(BaxterUrdf, HandsAgreeWithTheOfficialUrdfOnRandomJointVectors) {
  if (!std::ifstream(kOfficialPath)) GTEST_SKIP() << kOfficialPath << " is absent";
  const RobotModel ours = load_urdf_file(kBaxterPath);
  const RobotModel official = load_urdf_file(kOfficialPath);
  EXPECT_FALSE(official.warnings().empty());  // its meshes are skipped, reported
  KinematicsWorkspace ws_ours(ours);
  KinematicsWorkspace ws_official(official);
  std::mt19937_64 rng(1000);
  const int left_ours = ours.link_index("left_hand"), right_ours = ours.link_index("right_hand");
  const int left_off = official.link_index("left_hand"),
            right_off = official.link_index("right_hand");
  double worst_m = 0.0, worst_rot = 0.0;
  int shared_joints = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd q_ours = Eigen::VectorXd::Zero(ours.num_q());
    Eigen::VectorXd q_off = Eigen::VectorXd::Zero(official.num_q());
    shared_joints = 0;
    for (int i = 0; i < ours.num_q(); ++i) {
      const Joint& joint = ours.joint(ours.joint_of_q(i));
      std::uniform_real_distribution<double> dist(joint.limits.lower, joint.limits.upper);
      q_ours(i) = dist(rng);
      if (const std::optional<int> j = official.find_joint(joint.name)) {
        q_off(official.joint(*j).q_index) = q_ours(i);
        ++shared_joints;
      }
    }
    forward_kinematics(ours, ws_ours, q_ours);
    forward_kinematics(official, ws_official, q_off);
    for (const auto& [a, b] : {std::pair{left_ours, left_off}, std::pair{right_ours, right_off}}) {
      const Pose& Ta = link_pose(ours, ws_ours, a);
      const Pose& Tb = link_pose(official, ws_official, b);
      worst_m = std::max(worst_m, (Ta.translation() - Tb.translation()).norm());
      worst_rot = std::max(worst_rot, (Ta.linear() - Tb.linear()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_EQ(shared_joints, 15);  // 14 arm joints + head_pan
  EXPECT_LT(worst_m, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
}

}  // namespace
}  // namespace holdfast
