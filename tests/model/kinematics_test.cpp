// Tests of model/src/kinematics.cpp: forward kinematics, Jacobians (vs finite differences),
// gravity torques (vs finite differences of the potential energy), the per-arm fast path, and
// that the hot calls (and solve_ik, which uses them) do not allocate.

#include "holdfast/model/kinematics.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "holdfast/model/inverse_kinematics.hpp"
#include "holdfast/model/robot_model.hpp"

// ---- A counting malloc for the no-allocation test ----
// glibc's malloc is replaced for this test executable; the counter only counts while enabled.
// The definitions are weak so that another test file of this executable may define its own
// counting malloc; the test below first checks that this counter sees allocations at all and
// skips otherwise.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);
namespace {
std::atomic<bool> g_kinematics_test_count_allocations{false};
std::atomic<long> g_kinematics_test_allocations{0};
void note_allocation() {
  if (g_kinematics_test_count_allocations.load(std::memory_order_relaxed)) {
    g_kinematics_test_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace
// Not under AddressSanitizer, which owns malloc itself (an interposed malloc runs before ASan's
// shadow memory exists and segfaults); the allocation test then skips.
#if defined(__SANITIZE_ADDRESS__)
#define HOLDFAST_KINEMATICS_TEST_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HOLDFAST_KINEMATICS_TEST_COUNT_MALLOC 0
#endif
#endif
#ifndef HOLDFAST_KINEMATICS_TEST_COUNT_MALLOC
#define HOLDFAST_KINEMATICS_TEST_COUNT_MALLOC 1
#endif
#if HOLDFAST_KINEMATICS_TEST_COUNT_MALLOC
extern "C" __attribute__((weak)) void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
extern "C" __attribute__((weak)) void* calloc(std::size_t n, std::size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
extern "C" __attribute__((weak)) void* realloc(void* p, std::size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
#endif

namespace holdfast {
namespace {

const std::string kBaxterPath = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";

const RobotModel& baxter() {
  static const RobotModel model = load_urdf_file(kBaxterPath);
  return model;
}

Eigen::VectorXd random_q(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.num_q());
  for (int i = 0; i < model.num_q(); ++i) {
    const JointLimits& lim = model.joint(model.joint_of_q(i)).limits;
    std::uniform_real_distribution<double> dist(lim.lower, lim.upper);
    q(i) = dist(rng);
  }
  return q;
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

const std::string kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="root"/>
  <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0 0 0"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="tool"/>
  <joint name="a_hinge" type="revolute">
    <origin xyz="0 0 1" rpy="0 0 0"/><parent link="root"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="b_slide" type="prismatic">
    <origin xyz="1 0 0" rpy="0 0 0"/><parent link="arm"/><child link="slider"/>
    <axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="20" velocity="1"/>
  </joint>
  <joint name="c_tool" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/><parent link="slider"/><child link="tool"/>
  </joint>
</robot>)";

TEST(Kinematics, TinyRobotMatchesTheClosedForm) {
  const RobotModel model = load_urdf_string(kTinyUrdf, "tiny.urdf");
  KinematicsWorkspace ws(model);
  const double theta = 0.3;
  const double s = 0.2;
  Eigen::VectorXd q(2);
  q << theta, s;
  forward_kinematics(model, ws, q);
  // Rotation about +y by theta maps x to (cos, 0, -sin) and z to (sin, 0, cos).
  const Eigen::Vector3d expected(std::cos(theta) * (1 + s) + std::sin(theta) * 0.2, 0.0,
                                 1.0 - std::sin(theta) * (1 + s) + std::cos(theta) * 0.2);
  EXPECT_LT((link_pose(model, ws, 3).translation() - expected).norm(), 1e-14);
  // Gravity: V = 9.81 (2 z_arm + 1 z_slider), z = 1 - r sin(theta), so the holding torque
  // dV/dtheta = -9.81 (2 * 0.5 + 1 * (1 + s)) cos(theta).
  const Eigen::VectorXd& tau = gravity_torques(model, ws, q, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_NEAR(tau(0), -9.81 * (2 * 0.5 + 1 * (1 + s)) * std::cos(theta), 1e-12);
  // Slider: gravity along the slide axis (cos, 0, -sin): holding force = -m g.a = -9.81 sin.
  EXPECT_NEAR(tau(1), -9.81 * std::sin(theta), 1e-12);
}

TEST(Kinematics, WrongSizesThrowWithExpectedAndActual) {
  const RobotModel& model = baxter();
  KinematicsWorkspace ws(model);
  try {
    forward_kinematics(model, ws, Eigen::VectorXd::Zero(7));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("q has 7 entries, expected 19"), std::string::npos) << what;
  }
  const RobotModel tiny = load_urdf_string(kTinyUrdf, "tiny.urdf");
  EXPECT_THROW(forward_kinematics(tiny, ws, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  EXPECT_THROW(geometric_jacobian(model, ws, model.num_links(), J), std::out_of_range);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  const RobotModel& model = baxter();
  KinematicsWorkspace ws(model);
  std::mt19937_64 rng(20261212);
  const char* links[] = {"left_gripper", "right_hand", "l_gripper_l_finger_tip", "head",
                         "right_lower_elbow", "r_gripper_r_finger"};
  const Eigen::Vector3d point(0.03, -0.02, 0.05);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.num_q());
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(model, rng);
    for (const char* name : links) {
      const int link = model.link_index(name);
      forward_kinematics(model, ws, q);
      geometric_jacobian(model, ws, link, point, J);
      for (int i = 0; i < model.num_q(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        forward_kinematics(model, ws, qp);
        const Pose Tp = link_pose(model, ws, link);
        forward_kinematics(model, ws, qm);
        const Pose Tm = link_pose(model, ws, link);
        const Eigen::Vector3d v = (Tp * point - Tm * point) / (2 * h);
        const Eigen::Vector3d w = rotation_log(Tp.linear() * Tm.linear().transpose()) / (2 * h);
        EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-7) << name << " column " << i;
        EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-7) << name << " column " << i;
      }
    }
  }
}

double potential_energy(const RobotModel& model, KinematicsWorkspace& ws, const Eigen::VectorXd& q,
                        const Eigen::Vector3d& g) {
  forward_kinematics(model, ws, q);
  double V = 0.0;
  for (int l = 0; l < model.num_links(); ++l) {
    const Inertial& in = model.link(l).inertial;
    V -= in.mass_kg * g.dot(link_pose(model, ws, l) * in.com_link_m);
  }
  return V;
}

TEST(Kinematics, GravityTorquesMatchFiniteDifferencesOfPotentialEnergy) {
  const RobotModel& model = baxter();
  KinematicsWorkspace ws(model);
  std::mt19937_64 rng(7);
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  const double h = 1e-6;
  double max_abs_tau = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(model, rng);
    const Eigen::VectorXd tau = gravity_torques(model, ws, q, g);
    for (int i = 0; i < model.num_q(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      const double fd = (potential_energy(model, ws, qp, g) - potential_energy(model, ws, qm, g)) /
                        (2 * h);
      EXPECT_NEAR(tau(i), fd, 1e-6 * (1.0 + std::abs(fd))) << "q entry " << i;
      max_abs_tau = std::max(max_abs_tau, std::abs(tau(i)));
    }
  }
  EXPECT_GT(max_abs_tau, 10.0);  // a real load: a ~20 kg arm on a ~1 m lever
}

TEST(Kinematics, ArmFastPathAgreesWithTheTreePass) {
  const RobotModel& model = baxter();
  KinematicsWorkspace ws(model);
  std::mt19937_64 rng(99);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.num_q());
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_q(model, rng);
    forward_kinematics(model, ws, q);
    for (const ArmChain& arm : model.arms()) {
      const ArmVector q_arm = arm_joint_values(arm, q);
      Pose T_fast;
      ArmJacobian J_fast;
      arm_tip_pose_and_jacobian(arm, q_arm, T_fast, J_fast);
      const Pose& T_tree = link_pose(model, ws, arm.tip_link);
      EXPECT_LT((T_fast.matrix() - T_tree.matrix()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((arm_tip_pose(arm, q_arm).matrix() - T_tree.matrix()).cwiseAbs().maxCoeff(), 1e-12);
      geometric_jacobian(model, ws, arm.tip_link, J);
      for (int i = 0; i < ArmChain::kDof; ++i) {
        EXPECT_LT((J_fast.col(i) - J.col(arm.q_indices[static_cast<std::size_t>(i)])).norm(), 1e-12);
      }
      Eigen::VectorXd q_back = Eigen::VectorXd::Zero(model.num_q());
      set_arm_joint_values(arm, q_arm, q_back);
      EXPECT_EQ(arm_joint_values(arm, q_back), q_arm);
    }
  }
}

TEST(Kinematics, HotCallsDoNotAllocate) {
  // Check that the counter works in this executable (another file's malloc may have won).
  g_kinematics_test_allocations = 0;
  g_kinematics_test_count_allocations = true;
  void* volatile probe = std::malloc(64);
  g_kinematics_test_count_allocations = false;
  std::free(probe);
  if (g_kinematics_test_allocations.load() == 0) GTEST_SKIP() << "malloc counter not active";

  const RobotModel& model = baxter();
  KinematicsWorkspace ws(model);
  std::mt19937_64 rng(3);
  const Eigen::VectorXd q = random_q(model, rng);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.num_q());
  const ArmChain& arm = model.arm("left");
  const ArmVector q_arm = arm_joint_values(arm, q);
  const Eigen::Vector3d g(0, 0, -9.81);
  const int tip = arm.tip_link;
  Pose T;
  ArmJacobian J_arm;
  double sink = 0.0;

  g_kinematics_test_allocations = 0;
  g_kinematics_test_count_allocations = true;
  for (int k = 0; k < 10; ++k) {
    forward_kinematics(model, ws, q);
    sink += link_pose(model, ws, tip).translation().x();
    geometric_jacobian(model, ws, tip, J);
    geometric_jacobian(model, ws, tip, Eigen::Vector3d(0.01, 0, 0), J);
    sink += gravity_torques(model, ws, q, g)(0);
    sink += arm_tip_pose(arm, q_arm).translation().y();
    arm_tip_pose_and_jacobian(arm, q_arm, T, J_arm);
    sink += J_arm(0, 0);
  }
  // solve_ik documents that it allocates nothing either (inverse_kinematics.hpp).
  IkSettings ik;
  ik.max_restarts = 3;
  const IkResult solved = solve_ik(arm, arm_tip_pose(arm, q_arm), ik);
  const IkResult failed = solve_ik(arm, pose_from_xyz_rpy({3, 0, 0}, {0, 0, 0}), ik);
  g_kinematics_test_count_allocations = false;
  EXPECT_EQ(g_kinematics_test_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_TRUE(solved.solved());
  EXPECT_FALSE(failed.solved());
}

}  // namespace
}  // namespace holdfast
