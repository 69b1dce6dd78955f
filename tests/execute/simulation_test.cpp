// Hand statics of shared/notes/simbody-contact.md: a 0.40 x 0.30 x 0.02 m board of 0.5 kg on a
// finite 0.6 x 0.6 m table, mu_s 0.5, mu_d 0.45. Each case checks the simulated verdict on both
// sides of the analytic limit (0.97 and 1.03 of it).
#include "holdfast/execute/simulation.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "execute/hand_statics_scenes.hpp"

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT: the scenes' constants

bool stays(const SimulationResult& r) {
  return r.max_translation_drift_m < kDriftTol_m && r.max_rotation_drift_rad < kRotationTol_rad;
}

SimulationResult run(const PhysicsScene& scene, double duration_s,
                     const IntegratorSettings& settings = IntegratorSettings{}) {
  SimulationResult r = simulate(scene, settings, duration_s);
  EXPECT_EQ(r.status, SimulationStatus::Completed) << r.message;
  std::printf("    [%s] drift %.3g m, rotation %.3g rad, rhs %ld, steps %ld, wall %.1f ms\n",
              ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              r.max_translation_drift_m, r.max_rotation_drift_rad, r.counts.rhs_evaluations,
              r.counts.steps, 1e3 * r.counts.wall_time_s);
  return r;
}

TEST(Simulation, RestingBoardStaysPut) {
  const SimulationResult r = run(table_scene(0.0), 1.0);
  EXPECT_LT(r.max_translation_drift_m, 1e-5);
  EXPECT_LT(r.max_rotation_drift_rad, 1e-5);
  ASSERT_EQ(r.final_contacts.size(), 1u);
  EXPECT_NEAR(r.final_contacts[0].normal_force_N, kMass * kG, 1e-3 * kMass * kG);
  EXPECT_NEAR(r.final_contacts[0].area_m2, 0.12, 1e-9);
  EXPECT_NEAR(r.final_contacts[0].max_penetration_m, 1e-8, 2e-9);
}

TEST(Simulation, OverhangWithComOverTheTableStays) {
  // COM 5 cm inside the edge: overhang 0.15 m.
  const SimulationResult r = run(table_scene(kTableHalf - 0.05), 1.0);
  EXPECT_TRUE(stays(r));
  // Rigid statics with a linear pressure: the resultant must sit under the COM, 0.05 m from
  // the edge, so the pressure is a triangle 0.15 m long from the edge (the rest lifts by nm).
  EXPECT_NEAR(r.final_contacts[0].area_m2, 0.15 * 0.30, 1e-4 * 0.045);
  EXPECT_NEAR(r.final_contacts[0].normal_force_N, kMass * kG, 1e-3 * kMass * kG);
}

TEST(Simulation, ComBeyondTheEdgeTips) {
  const SimulationResult r = run(table_scene(kTableHalf + 0.05), 0.5);
  EXPECT_GT(r.max_rotation_drift_rad, 0.2);
  EXPECT_LT(r.final_sample().T_world_object.translation().z(), 0.0);
}

TEST(Simulation, FreeFallMatchesTheAnalyticSolution) {
  PhysicsScene scene;
  scene.object = board(0.0);
  scene.object.T_world_object.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  scene.object.angular_velocity_world_rad_s = Eigen::Vector3d(0.0, 0.0, 2.0);
  IntegratorSettings s;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance_q = 1e-12;
  s.absolute_tolerance_u = 1e-12;
  const SimulationResult r = run(scene, 0.5, s);
  const Pose& T = r.final_sample().T_world_object;
  EXPECT_NEAR(T.translation().z(), 1.0 - 0.5 * kG * 0.25, 1e-6);
  EXPECT_NEAR(rotation_angle_between(scene.object.T_world_object, T), 1.0, 1e-6);
  EXPECT_NEAR(r.final_sample().linear_velocity_world_mps.z(), -kG * 0.5, 1e-6);
}

TEST(Simulation, AStopConditionEndsItAtTheFirstSampleWhereItHolds) {
  // Free fall from z = 1 m, stopped once 0.1 m down (t = sqrt(0.2 / g) = 0.143 s), with CVODE
  // and with a Simbody integrator (the other branch of simulate(); Runge-Kutta-Merson: CPodes
  // trips an assertion inside Simbody on this case in the sanitizer build): the trajectory
  // ends at the first 5 ms sample past that.
  PhysicsScene scene;
  scene.object = board(0.0);
  scene.object.T_world_object.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  const StopCondition fallen = [](const ObjectSample& s) {
    return s.T_world_object.translation().z() < 0.9;
  };
  for (const IntegratorKind kind : {IntegratorKind::Cvode, IntegratorKind::SimbodyRungeKuttaMerson}) {
    IntegratorSettings settings;
    settings.kind = kind;
    const SimulationResult r = simulate(scene, settings, 1.0, fallen);
    EXPECT_EQ(r.status, SimulationStatus::Stopped) << r.message;
    EXPECT_NE(r.message.find("stopped at t = 0.145"), std::string::npos) << r.message;
    EXPECT_NEAR(r.final_sample().time_s, 0.145, 1e-9);
    EXPECT_LT(r.final_sample().T_world_object.translation().z(), 0.9);
    EXPECT_GT(r.trajectory[r.trajectory.size() - 2].T_world_object.translation().z(), 0.9);
  }
  // Holding at t = 0: nothing integrated.
  const SimulationResult at_once =
      simulate(scene, IntegratorSettings{}, 1.0, [](const ObjectSample&) { return true; });
  EXPECT_EQ(at_once.status, SimulationStatus::Stopped);
  EXPECT_EQ(at_once.trajectory.size(), 1u);
}

// Horizontal push through the COM line at the board's -x end: slides at mu_s m g.
class HorizontalPush : public ::testing::TestWithParam<double> {};

TEST_P(HorizontalPush, HoldsBelowAndSlidesAboveTheFrictionLimit) {
  const double ratio = GetParam();
  PhysicsScene scene = table_scene(0.0);
  ExternalLoad push;
  push.name = "push";
  push.T_object_tool.translation() = Eigen::Vector3d(-kBoardHalfX, 0.0, 0.0);
  push.wrench_tool = ramped_force(Eigen::Vector3d(ratio * kMuS * kMass * kG, 0.0, 0.0));
  scene.loads.push_back(push);
  const SimulationResult r = run(scene, 1.0);
  EXPECT_EQ(stays(r), ratio < 1.0) << "ratio " << ratio;
}

INSTANTIATE_TEST_SUITE_P(Ratios, HorizontalPush, ::testing::Values(0.97, 1.03));

// Pressing down on the tip of a 0.15 m overhang whose COM is 0.05 m inside the edge:
// tips at F = m g 0.05 / 0.15.
class PressOnOverhang : public ::testing::TestWithParam<double> {};

TEST_P(PressOnOverhang, HoldsBelowAndTipsAboveTheTippingForce) {
  const double ratio = GetParam();
  const double com_inside_m = 0.05;
  const double lever_m = kBoardHalfX - com_inside_m;  // tip beyond the edge
  PhysicsScene scene = table_scene(kTableHalf - com_inside_m);
  ExternalLoad press;
  press.name = "press";
  press.T_object_tool.translation() = Eigen::Vector3d(kBoardHalfX, 0.0, kBoardHalfZ);
  const double tipping_N = kMass * kG * com_inside_m / lever_m;
  press.wrench_tool = ramped_force(Eigen::Vector3d(0.0, 0.0, -ratio * tipping_N));
  scene.loads.push_back(press);
  const SimulationResult r = run(scene, 1.0);
  EXPECT_EQ(stays(r), ratio < 1.0) << "ratio " << ratio;
}

INSTANTIATE_TEST_SUITE_P(Ratios, PressOnOverhang, ::testing::Values(0.97, 1.03));

class Pinch : public ::testing::TestWithParam<double> {};

TEST_P(Pinch, HoldsBelowAndSlipsAboveTheFrictionCapacity) {
  const double ratio = GetParam();
  const SimulationResult r = run(pinch_scene(ratio), 1.0);
  EXPECT_EQ(stays(r), ratio < 1.0) << "ratio " << ratio;
  ASSERT_EQ(r.final_contacts.size(), 2u);
  for (const ContactSummary& c : r.final_contacts) {
    if (ratio < 1.0) {
      // Held: each pad carries half the weight by friction over its clipped 0.03 x 0.02 m.
      EXPECT_TRUE(c.touching) << c.other;
      EXPECT_NEAR(c.area_m2, 0.03 * 0.02, 1e-9) << c.other;
      EXPECT_NEAR(c.friction_force_N, 0.5 * kMass * kG, 1e-3) << c.other;
    } else {
      // Slipped out of the pads' reach (pad half height 0.015 m + board half thickness 0.01 m).
      EXPECT_FALSE(c.touching) << c.other;
    }
  }
  if (ratio > 1.0) EXPECT_LT(r.final_sample().T_world_object.translation().z(), -0.025);
}

INSTANTIATE_TEST_SUITE_P(Ratios, Pinch, ::testing::Values(0.97, 1.03));

// The pinch of pinch_scene on a gripper body (PhysicsGripper): held by its impedance alone the
// board sags by m g / kp (the gripper's and pads' own weight is compensated); commanded to push
// the board's weight up it stays where it started.
TEST(Simulation, AGripperSagsByItsHoldUnlessCommandedToCarryTheWeight) {
  constexpr double kp_N_per_m = 2e3;
  const double sag_m = kMass * kG / kp_N_per_m;  // 2.45 mm
  for (const bool commanded : {false, true}) {
    PhysicsScene scene = pinch_scene(0.25);
    scene.contact.transition_speed_mps = 1e-5;  // the pads' friction creep well below 1 %
    PhysicsGripper gripper;
    gripper.kp_N_per_m = kp_N_per_m;
    if (commanded) {
      gripper.force_world_N = [](double) { return Eigen::Vector3d(0.0, 0.0, kMass * kG); };
    }
    scene.grippers.push_back(gripper);
    for (PhysicsFingerPad& pad : scene.pads) pad.gripper = 0;
    const SimulationResult r = run(scene, 1.0);
    const double z_m = r.final_sample().T_world_object.translation().z();
    if (commanded) {
      EXPECT_NEAR(z_m, 0.0, 0.01 * sag_m);
    } else {
      EXPECT_NEAR(z_m, -sag_m, 0.03 * sag_m);
    }
    EXPECT_LT(r.final_sample().linear_velocity_world_mps.norm(), 1e-4);
  }
}

TEST(Simulation, CvodeAgreesWithSimbodyCPodes) {
  PhysicsScene scene = table_scene(0.0);
  ExternalLoad push;
  push.T_object_tool.translation() = Eigen::Vector3d(-kBoardHalfX, 0.0, 0.0);
  push.wrench_tool = ramped_force(Eigen::Vector3d(1.03 * kMuS * kMass * kG, 0.0, 0.0));
  scene.loads.push_back(push);
  IntegratorSettings cvode;
  IntegratorSettings cpodes;
  cpodes.kind = IntegratorKind::SimbodyCPodes;
  const SimulationResult a = run(scene, 0.5, cvode);
  const SimulationResult b = run(scene, 0.5, cpodes);
  const double moved_m = a.max_translation_drift_m;
  ASSERT_GT(moved_m, 1e-3);
  EXPECT_NEAR((a.final_sample().T_world_object.translation() -
               b.final_sample().T_world_object.translation())
                  .norm(),
              0.0, 1e-3 * moved_m);
}

TEST(Simulation, InvalidInputNamesTheField) {
  PhysicsScene scene = table_scene(0.0);
  scene.object.mass_kg = -1.0;
  try {
    (void)simulate(scene, IntegratorSettings{}, 1.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("object.mass_kg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  scene = table_scene(0.0);
  IntegratorSettings s;
  s.absolute_tolerance_u = 1e-5;  // > vt / 100
  try {
    (void)simulate(scene, s, 1.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("absolute_tolerance_u = 1e-05"), std::string::npos)
        << e.what();
  }
  scene.contact.transition_speed_mps = 1e-2;
  EXPECT_THROW((void)simulate(scene, IntegratorSettings{}, 1.0), std::invalid_argument);
  // A pad on a gripper that is not there, on a gripper and a carrier, a massless gripper.
  PhysicsScene pinch = pinch_scene(0.5);
  pinch.pads[0].gripper = 0;
  try {
    (void)simulate(pinch, IntegratorSettings{}, 1.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pads[pad_left].gripper"), std::string::npos) << e.what();
  }
  pinch.grippers.emplace_back();
  pinch.pads[0].carrier_motion_world = [](double) { return Pose(Pose::Identity()); };
  EXPECT_THROW((void)simulate(pinch, IntegratorSettings{}, 1.0), std::invalid_argument);
  pinch.pads[0].carrier_motion_world = nullptr;
  pinch.grippers[0].mass_kg = 0.0;
  try {
    (void)simulate(pinch, IntegratorSettings{}, 1.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grippers[gripper].mass_kg"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)simulate(table_scene(0.0), IntegratorSettings{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT

// Measured critical values: bisection on the load ratio (analytic limit = 1) between 0.9 and
// 1.1, 6 halvings (resolution 0.3 %). The target is agreement within 3 %.
template <class Make>
double critical_ratio(Make make_scene, double duration_s) {
  double lo = 0.9;  // holds
  double hi = 1.1;  // fails
  for (int i = 0; i < 6; ++i) {
    const double mid = 0.5 * (lo + hi);
    const SimulationResult r = simulate(make_scene(mid), IntegratorSettings{}, duration_s);
    (stays(r) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(CriticalValues, PushPressAndPinchWithinThreePercentOfHandStatics) {
  const double push = critical_ratio(
      [](double ratio) {
        PhysicsScene scene = table_scene(0.0);
        ExternalLoad load;
        load.T_object_tool.translation() = Eigen::Vector3d(-kBoardHalfX, 0.0, 0.0);
        load.wrench_tool = ramped_force(Eigen::Vector3d(ratio * kMuS * kMass * kG, 0.0, 0.0));
        scene.loads.push_back(load);
        return scene;
      },
      1.0);
  const double press = critical_ratio(
      [](double ratio) {
        PhysicsScene scene = table_scene(kTableHalf - 0.05);
        ExternalLoad load;
        load.T_object_tool.translation() = Eigen::Vector3d(kBoardHalfX, 0.0, kBoardHalfZ);
        load.wrench_tool =
            ramped_force(Eigen::Vector3d(0.0, 0.0, -ratio * kMass * kG * 0.05 / 0.15));
        scene.loads.push_back(load);
        return scene;
      },
      1.0);
  const double pinch = critical_ratio(pinch_scene, 1.0);
  std::printf("    critical / analytic: push %.4f, press %.4f, pinch %.4f\n", push, press, pinch);
  EXPECT_NEAR(push, 1.0, 0.03);
  EXPECT_NEAR(press, 1.0, 0.03);
  EXPECT_NEAR(pinch, 1.0, 0.03);
}

}  // namespace
}  // namespace holdfast

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT

// The wave-cut task's kind of support: the board bridges a gap between two 0.05 m wide pillars
// (tops at z = 0, centred at x = -0.15 and x = +0.15).
PhysicsScene bridge_scene() {
  PhysicsScene scene;
  scene.object = board(0.0);
  for (int side : {-1, 1}) {
    PhysicsSupport pillar;
    pillar.box.name = side < 0 ? "pillar_left" : "pillar_right";
    pillar.box.size_m = Eigen::Vector3d(0.05, 0.4, 0.3);
    pillar.box.T_frame_box.translation() = Eigen::Vector3d(side * 0.15, 0.0, -0.15);
    pillar.friction = {kMuS, 0.45};
    scene.supports.push_back(pillar);
  }
  return scene;
}

TEST(Simulation, BoardBridgingTwoPillarsRestsOnBoth) {
  const SimulationResult r = simulate(bridge_scene(), IntegratorSettings{}, 0.5);
  ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
  EXPECT_LT(r.max_translation_drift_m, 1e-6);
  ASSERT_EQ(r.final_contacts.size(), 2u);
  for (const ContactSummary& c : r.final_contacts) {
    EXPECT_NEAR(c.area_m2, 0.05 * 0.30, 1e-9) << c.other;
    EXPECT_NEAR(c.normal_force_N, 0.5 * kMass * kG, 1e-3) << c.other;
  }
}

TEST(Simulation, PressingBeyondAPillarTipsTheBridgeAboutIt) {
  // The board's +x end is 0.025 m beyond the right pillar's outer edge (x = 0.175); the COM is
  // 0.175 m inside it: pressing down at the end tips the board about that edge once
  // F 0.025 > m g 0.175, i.e. F > 34.3 N. 30 N holds (left pillar unloads partly), 40 N tips.
  for (double force_N : {30.0, 40.0}) {
    PhysicsScene scene = bridge_scene();
    ExternalLoad load;
    load.T_object_tool.translation() = Eigen::Vector3d(kBoardHalfX, 0.0, kBoardHalfZ);
    load.wrench_tool = ramped_force(Eigen::Vector3d(0.0, 0.0, -force_N));
    scene.loads.push_back(load);
    const SimulationResult r = simulate(scene, IntegratorSettings{}, 1.0);
    ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
    EXPECT_EQ(stays(r), force_N < 34.3) << force_N << " N: rotation " << r.max_rotation_drift_rad;
  }
}

}  // namespace
}  // namespace holdfast

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT

// A finger pad (0.02 x 0.02 x 0.01 m, on a vertical slider, so it cannot tilt) presses down on
// the overhang whose COM is 0.05 m inside the table edge; the pad spans 0.13-0.15 m beyond the
// edge. Once the board tilts by micro-radians the pad's pressure moves to its inner edge, so a
// frictionless pad tips the board at F = m g 0.05 / 0.13. Pad friction only adds resistance
// (the board must slide under the pad to pivot), so with mu 0.5 the 0.97 case must hold too.
TEST(Simulation, FingerPadPressingOnTheOverhangHoldsOrTips) {
  struct Case {
    double mu_pad;
    double ratio;
  };
  const double tipping_N = kMass * kG * 0.05 / 0.13;
  for (const Case c : {Case{0.0, 0.97}, Case{0.0, 1.03}, Case{0.5, 0.97}}) {
    PhysicsScene scene = table_scene(kTableHalf - 0.05);
    PhysicsFingerPad pad;
    pad.name = "fingertip";
    pad.size_m = Eigen::Vector3d(0.02, 0.02, 0.01);
    pad.T_world_pad.translation() = Eigen::Vector3d(kTableHalf + 0.14, 0.0, 2.0 * kBoardHalfZ + 0.005);
    pad.press_direction_world = Eigen::Vector3d(0.0, 0.0, -1.0);
    pad.friction = {c.mu_pad, 0.9 * c.mu_pad};
    pad.kd_N_s_per_m = 0.0;  // a pure force drive: damping would hold the pad back as it tips
    pad.force_N = [f = c.ratio * tipping_N](double t) { return std::min(1.0, t / 0.1) * f; };
    scene.pads.push_back(pad);
    const SimulationResult r = simulate(scene, IntegratorSettings{}, 1.0);
    ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
    std::printf("    fingertip mu %.1f ratio %.2f: drift %.3g m, rotation %.3g rad, rhs %ld\n",
                c.mu_pad, c.ratio, r.max_translation_drift_m, r.max_rotation_drift_rad,
                r.counts.rhs_evaluations);
    EXPECT_EQ(stays(r), c.ratio < 1.0) << "mu " << c.mu_pad << ", ratio " << c.ratio;
  }
}

}  // namespace
}  // namespace holdfast

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT

TEST(Simulation, IntegratorFailureIsAResultWithTheReason) {
  IntegratorSettings s;
  s.max_steps = 20;  // far too few for a second of stiff contact
  const SimulationResult r = simulate(push_scene(1.03), s, 1.0);
  EXPECT_EQ(r.status, SimulationStatus::IntegratorFailed);
  EXPECT_NE(r.message.find("CVODE"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  ASSERT_GE(r.trajectory.size(), 2u);
  EXPECT_LT(r.final_sample().time_s, 1.0);
  EXPECT_GT(r.final_sample().time_s, 0.0);
}

}  // namespace
}  // namespace holdfast

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT

// A fingertip on a CARRIER (PhysicsFingerPad::carrier_motion_world) pressing down on the
// board's centre with F and moving along +x drags the board when its friction beats the
// table's: mu_pad F > mu_table (m g + F), here 0.3 F > 0.2 (m g + F), F > 2 m g (plain
// Coulomb: mu_dynamic = mu_static on both pairs). The carrier accelerates at 0.04 m/s^2 for
// 0.5 s, then moves at 0.02 m/s (the inertial share m a is 2% of the spare friction at 1.03).
TEST(Simulation, AFingertipOnACarrierDragsTheBoardOrSlipsOverIt) {
  const double limit_N = 2.0 * kMass * kG;
  auto carrier_x = [](double t) { return t < 0.5 ? 0.02 * t * t : 0.005 + 0.02 * (t - 0.5); };
  for (const double ratio : {0.97, 1.03}) {
    PhysicsScene scene = table_scene(0.0);
    scene.supports[0].friction = {0.2, 0.2};
    PhysicsFingerPad pad;
    pad.name = "fingertip";
    pad.size_m = Eigen::Vector3d(0.01, 0.01, 0.01);
    pad.T_world_pad.translation() = Eigen::Vector3d(0.0, 0.0, 2.0 * kBoardHalfZ + 0.005);
    pad.press_direction_world = Eigen::Vector3d(0.0, 0.0, -1.0);
    pad.friction = {0.3, 0.3};
    pad.force_N = [f = ratio * limit_N](double) { return f; };
    pad.kd_N_s_per_m = 0.0;
    // The pad starts at its equilibrium penetration (no impact).
    pad.T_world_pad.translation().z() -=
        ratio * limit_N / (resolve_contact(scene).stiffness_N_per_m3 * 1e-4);
    pad.carrier_motion_world = [carrier_x](double t) {
      Pose D = Pose::Identity();
      D.translation().x() = carrier_x(t);
      return D;
    };
    scene.pads.push_back(pad);
    const SimulationResult r = run(scene, 1.5);
    const double moved_m = r.final_sample().T_world_object.translation().x();
    if (ratio > 1.0) {
      EXPECT_NEAR(moved_m, carrier_x(1.5), 1e-3) << "ratio " << ratio;
    } else {
      EXPECT_LT(moved_m, 0.5 * carrier_x(1.5)) << "ratio " << ratio;
    }
  }
}

}  // namespace
}  // namespace holdfast
