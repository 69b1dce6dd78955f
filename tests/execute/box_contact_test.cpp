#include "holdfast/execute/box_contact.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace holdfast {
namespace {

ContactLaw law_without_damping() {
  ContactLaw law;
  law.stiffness_N_per_m3 = 4e9;
  law.dissipation_s_per_m = 0.0;
  law.mu_static = 0.5;
  law.mu_dynamic = 0.45;
  law.transition_speed_mps = 1e-4;
  return law;
}

// A 0.6 x 0.6 x 0.05 m table with its top at z = 0.
ContactBox table() {
  ContactBox t;
  t.half_size_m = Eigen::Vector3d(0.3, 0.3, 0.025);
  t.T_world_box.translation() = Eigen::Vector3d(0.0, 0.0, -0.025);
  return t;
}

// The 0.40 x 0.30 x 0.02 m board, centred at x_m, sunk depth_m into the table top.
ContactBox board(double x_m, double depth_m) {
  ContactBox b;
  b.half_size_m = Eigen::Vector3d(0.2, 0.15, 0.01);
  b.T_world_box.translation() = Eigen::Vector3d(x_m, 0.0, 0.01 - depth_m);
  return b;
}

TEST(BoxContact, SeparatedBoxesDoNotTouch) {
  const BoxContactResult r = compute_box_contact(table(), board(0.0, -1e-6), law_without_damping());
  EXPECT_FALSE(r.touching);
  EXPECT_EQ(r.quadrature_points, 0);
  EXPECT_EQ(r.wrench_on_object_world.force_N.norm(), 0.0);
}

TEST(BoxContact, UniformPenetrationGivesPressureTimesArea) {
  const double d = 1e-8;
  const BoxContactResult r = compute_box_contact(table(), board(0.0, d), law_without_damping());
  ASSERT_TRUE(r.touching);
  EXPECT_NEAR(r.area_m2, 0.40 * 0.30, 1e-12);
  EXPECT_NEAR(r.normal_force_N, 4e9 * d * 0.12, 1e-9);
  EXPECT_NEAR(r.wrench_on_object_world.force_N.z(), 4e9 * d * 0.12, 1e-9);
  EXPECT_NEAR(r.wrench_on_object_world.force_N.head<2>().norm(), 0.0, 1e-12);
  // Pressure centred under the board: no torque about its centre's vertical line.
  EXPECT_NEAR(r.wrench_on_object_world.torque_Nm.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.wrench_on_object_world.torque_Nm.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.max_penetration_m, d, 1e-15);
  EXPECT_NEAR(r.normal_world.z(), 1.0, 1e-15);
}

TEST(BoxContact, OverhangIsClippedAtTheTableEdge) {
  // Board centred at x = 0.25 spans x in [0.05, 0.45]; the table ends at 0.3: 0.25 m overlap.
  const double d = 1e-8;
  const BoxContactResult r = compute_box_contact(table(), board(0.25, d), law_without_damping());
  ASSERT_TRUE(r.touching);
  EXPECT_NEAR(r.area_m2, 0.25 * 0.30, 1e-12);
  const double fz = 4e9 * d * 0.25 * 0.30;
  EXPECT_NEAR(r.normal_force_N, fz, 1e-9);
  // Resultant at the overlap's centre x = 0.175, i.e. 0.075 m behind the board's centre:
  // torque_y = (r x F)_y = z F_x - x F_z = +0.075 fz.
  EXPECT_NEAR(r.wrench_on_object_world.torque_Nm.y(), 0.075 * fz, 1e-9 * fz);
}

TEST(BoxContact, TiltedFaceIntegratesTheLinearDepthExactly) {
  // Tilt the board about y by a small angle so the depth grows linearly along x; part of the
  // face lifts off. The exact force is k times the volume of the penetrating wedge.
  ContactBox b = board(0.0, 0.0);
  const double angle = 1e-7;
  b.T_world_box.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  // Face point at x has height z0 - x sin(angle) (approximately); with the centre of the face
  // at depth 1e-8 the penetrating part is x > -1e-8 / angle = -0.1.
  const double d0 = 1e-8;
  b.T_world_box.translation() = Eigen::Vector3d(0.0, 0.0, 0.01 / std::cos(angle) - d0);
  const BoxContactResult r = compute_box_contact(table(), b, law_without_damping());
  ASSERT_TRUE(r.touching);
  // Depth along the face: d(x) = d0 + x angle for x in [-0.1, 0.2]: wedge 0.3 long, 3e-8 deep.
  const double volume = 0.5 * 0.3 * (d0 + 0.2 * angle) * 0.30;
  EXPECT_NEAR(r.area_m2, 0.3 * 0.30, 1e-6);
  EXPECT_NEAR(r.normal_force_N, 4e9 * volume, 1e-4 * 4e9 * volume);
  EXPECT_NEAR(r.max_penetration_m, d0 + 0.2 * angle, 1e-9);
}

TEST(BoxContact, ForcesAreEqualAndOpposite) {
  ContactBox b = board(0.1, 2e-8);
  b.T_world_box.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(1e-7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.linear_velocity_world_mps = Eigen::Vector3d(1e-3, -2e-4, -1e-6);
  b.angular_velocity_world_rad_s = Eigen::Vector3d(0.0, 0.0, 0.01);
  const BoxContactResult r = compute_box_contact(table(), b, ContactLaw{});
  ASSERT_GT(r.quadrature_points, 0);
  const Wrench& wo = r.wrench_on_object_world;
  const Wrench& wa = r.wrench_on_other_world;
  EXPECT_NEAR((wo.force_N + wa.force_N).norm(), 0.0, 1e-12);
  // Torques about the world origin must cancel too.
  const Eigen::Vector3d to_o = wo.torque_Nm + b.T_world_box.translation().cross(wo.force_N);
  const Eigen::Vector3d to_a = wa.torque_Nm + table().T_world_box.translation().cross(wa.force_N);
  EXPECT_NEAR((to_o + to_a).norm(), 0.0, 1e-12);
}

TEST(BoxContact, SlidingFrictionOpposesTheSlip) {
  ContactBox b = board(0.0, 1e-8);
  b.linear_velocity_world_mps = Eigen::Vector3d(0.01, 0.0, 0.0);  // 100 vt
  const ContactLaw law = law_without_damping();
  const BoxContactResult r = compute_box_contact(table(), b, law);
  const double mu = stribeck_friction_coefficient(0.01, law);
  EXPECT_NEAR(mu, 0.45 + 0.05 / (1.0 + 99.0 * 99.0), 1e-12);
  EXPECT_NEAR(r.wrench_on_object_world.force_N.x(), -mu * r.normal_force_N, 1e-12);
  EXPECT_NEAR(r.friction_force_N, mu * r.normal_force_N, 1e-12);
  EXPECT_NEAR(r.max_slip_speed_mps, 0.01, 1e-15);
}

TEST(BoxContact, StribeckCurve) {
  const ContactLaw law = law_without_damping();
  EXPECT_EQ(stribeck_friction_coefficient(0.0, law), 0.0);
  EXPECT_NEAR(stribeck_friction_coefficient(0.5e-4, law), 0.5 * 0.75, 1e-15);
  EXPECT_NEAR(stribeck_friction_coefficient(1e-4, law), 0.5, 1e-15);
  EXPECT_NEAR(stribeck_friction_coefficient(1.0, law), 0.45, 1e-8);
}

TEST(BoxContact, DampingAddsWhilePenetratingAndNeverPulls) {
  ContactLaw law = law_without_damping();
  law.dissipation_s_per_m = 3000.0;
  ContactBox b = board(0.0, 1e-8);
  b.linear_velocity_world_mps = Eigen::Vector3d(0.0, 0.0, -1e-4);  // sinking: d_dot = 1e-4
  const BoxContactResult sinking = compute_box_contact(table(), b, law);
  EXPECT_NEAR(sinking.normal_force_N, 4e9 * 1e-8 * 0.12 * (1.0 + 3000.0 * 1e-4), 1e-9);
  b.linear_velocity_world_mps = Eigen::Vector3d(0.0, 0.0, 1.0);  // leaving fast
  const BoxContactResult leaving = compute_box_contact(table(), b, law);
  EXPECT_EQ(leaving.normal_force_N, 0.0);
  EXPECT_EQ(leaving.quadrature_points, 0);
}

TEST(BoxContact, SmallPadIsClippedToTheBoardEdge) {
  // A 0.01 x 0.03 x 0.03 m pad pressing on the board's +x end face (0.30 x 0.02 m):
  // overlap 0.03 x 0.02 m.
  ContactBox pad;
  pad.half_size_m = Eigen::Vector3d(0.005, 0.015, 0.015);
  const double d = 1e-6;
  pad.T_world_box.translation() = Eigen::Vector3d(0.2 + 0.005 - d, 0.05, 0.0);
  const ContactBox b = board(0.0, 0.0);
  ContactBox b0 = b;
  b0.T_world_box.translation().z() = 0.0;
  const BoxContactResult r = compute_box_contact(pad, b0, law_without_damping());
  ASSERT_TRUE(r.touching);
  EXPECT_NEAR(r.area_m2, 0.03 * 0.02, 1e-12);
  EXPECT_NEAR(r.normal_world.x(), -1.0, 1e-15);
  EXPECT_NEAR(r.wrench_on_object_world.force_N.x(), -4e9 * d * 0.03 * 0.02, 1e-9);
}

}  // namespace
}  // namespace holdfast
