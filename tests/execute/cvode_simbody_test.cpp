// Trap tests (shared/notes/dependencies.md, traps 1, 2, 8): Simbody realized in this Release
// build does not crash, and CVODE drives Simbody with both libraries linked.
#include "cvode_simbody.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace holdfast::detail {
namespace {

TEST(SimbodyTrap, RealizingASystemInThisBuildDoesNotCrash) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  // Gravity across the pin's z axis, the bob 1 m from it.
  SimTK::Force::UniformGravity gravity(forces, matter, SimTK::Vec3(0, -9.81, 0));
  const SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia(1)));
  SimTK::MobilizedBody::Pin pendulum(matter.Ground(), SimTK::Transform(), body,
                                     SimTK::Transform(SimTK::Vec3(0, 1, 0)));
  SimTK::State state = system.realizeTopology();
  pendulum.setOneQ(state, 0, 0.3);
  system.realize(state, SimTK::Stage::Acceleration);
  EXPECT_TRUE(std::isfinite(pendulum.getOneUDot(state, 0)));
  // m g l sin(q) / (I + m l^2) with I = 1 (unit inertia, mass 1), l = 1.
  EXPECT_NEAR(pendulum.getOneUDot(state, 0), -9.81 * std::sin(0.3) / 2.0, 1e-9);
}

IntegratorSettings tight_settings() {
  IntegratorSettings s;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance_q = 1e-12;
  s.absolute_tolerance_u = 1e-12;
  s.max_step_s = 0.01;
  return s;
}

TEST(CvodeSimbody, HarmonicOscillatorMatchesTheAnalyticSolution) {
  // 2 kg on a slider with a 50 N/m spring: x(t) = x0 cos(5 t).
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Body::Rigid body(SimTK::MassProperties(2.0, SimTK::Vec3(0), SimTK::UnitInertia(1)));
  SimTK::MobilizedBody::Slider slider(matter.Ground(), body);
  SimTK::Force::MobilityLinearSpring spring(forces, slider, 0, 50.0, 0.0);
  SimTK::State state = system.realizeTopology();
  slider.setOneQ(state, 0, 0.1);
  CvodeSimbodyIntegrator integrator(system, state, tight_settings());
  for (double t : {0.25, 0.5, 1.0, 2.0}) {
    ASSERT_TRUE(integrator.advance_to(t)) << integrator.message();
    EXPECT_NEAR(slider.getOneQ(integrator.state(), 0), 0.1 * std::cos(5.0 * t), 1e-6);
    EXPECT_NEAR(slider.getOneU(integrator.state(), 0), -0.5 * std::sin(5.0 * t), 1e-6);
  }
  const SimulationCounts c = integrator.counts();
  EXPECT_GT(c.rhs_evaluations, 10);
  EXPECT_GT(c.steps, 10);
}

TEST(CvodeSimbody, FreeBodyFallsAndSpinsWithUnitQuaternion) {
  // Free fall plus torque-free spin about a principal axis: z = z0 - g t^2 / 2, angle = w t.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::UniformGravity gravity(forces, matter, SimTK::Vec3(0, 0, -9.81));
  const SimTK::Body::Rigid body(
      SimTK::MassProperties(0.5, SimTK::Vec3(0), SimTK::Inertia(0.01, 0.02, 0.03)));
  SimTK::MobilizedBody::Free free(matter.Ground(), body);
  SimTK::State state = system.realizeTopology();
  system.realizeModel(state);
  free.setQToFitTranslation(state, SimTK::Vec3(0, 0, 1.0));
  free.setUToFitAngularVelocity(state, SimTK::Vec3(0, 0, 3.0));
  CvodeSimbodyIntegrator integrator(system, state, tight_settings());
  ASSERT_TRUE(integrator.advance_to(1.0)) << integrator.message();
  const SimTK::State& s = integrator.state();
  const SimTK::Transform X = free.getBodyTransform(s);
  EXPECT_NEAR(X.p()[2], 1.0 - 0.5 * 9.81, 1e-6);
  EXPECT_NEAR(X.p()[0], 0.0, 1e-9);
  EXPECT_NEAR(X.R().asMat33()(0, 0), std::cos(3.0), 1e-6);
  EXPECT_NEAR(X.R().asMat33()(1, 0), std::sin(3.0), 1e-6);
  // The quaternion is q[0..3] of a Free mobilizer; projection keeps it unit.
  const SimTK::Vector& q = s.getQ();
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  EXPECT_NEAR(norm, 1.0, 1e-9);
  EXPECT_GT(integrator.counts().projections, 0);
}

}  // namespace
}  // namespace holdfast::detail
