// Hand-solved statics for the stability check (Eq. 2): verdicts, margins, min-norm forces and
// the degenerate inputs.

#include "holdfast/plan/stability.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "plan/stability_fixtures.hpp"

namespace holdfast {
namespace {

constexpr double kG = 9.81;

using test::box_on_table;
using test::contact;

// Checks Eq. 2b and the pyramid/limit constraints of a returned distribution.
void expect_valid_distribution(const StabilityProblem& p, const StabilityResult& r, int k) {
  ASSERT_EQ(r.forces.size(), p.contacts.size());
  Eigen::Vector3d force = p.mass_kg * p.gravity_mps2 + p.wrench_at_point.force_N;
  Eigen::Vector3d torque = p.wrench_at_point.torque_Nm +
                           (p.point_m - p.com_m).cross(p.wrench_at_point.force_N);
  double scale = (p.mass_kg * p.gravity_mps2).norm() + p.wrench_at_point.force_N.norm() + 1.0;
  for (size_t i = 0; i < p.contacts.size(); ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d& f = r.forces[i];
    force += f;
    torque += (c.position_m - p.com_m).cross(f);
    const double fn = f.dot(c.normal);
    const double ft = (f - fn * c.normal).norm();
    EXPECT_GE(fn, -1e-9 * scale) << "contact " << i;
    // Inside the inscribed pyramid implies inside the cone (the pyramid test proper is in
    // stability_crosscheck_test.cpp, against the face inequalities).
    EXPECT_LE(ft, c.mu * fn + 1e-9 * scale) << "contact " << i;
    if (c.max_normal_force_N) EXPECT_LE(fn, *c.max_normal_force_N + 1e-9 * scale);
  }
  (void)k;
  EXPECT_LT(force.norm(), 1e-9 * scale);
  EXPECT_LT(torque.norm(), 1e-9 * scale);
}

TEST(Stability, BoxOnFourCornersIsStableUnderGravity) {
  const StabilityProblem p = box_on_table(2.0, 0.5);
  StabilityWorkspace ws(16, 8);
  const StabilityResult r = check_stability(p, {}, ws, {true, true});
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0);  // zero operation wrench: any scale
  expect_valid_distribution(p, r, 8);
  // Min-norm distribution of a symmetric box: a quarter of the weight on each corner.
  for (const Eigen::Vector3d& f : r.forces) {
    EXPECT_NEAR(f.z(), 2.0 * kG / 4.0, 1e-9);
    EXPECT_NEAR(f.head<2>().norm(), 0.0, 1e-9);
  }
}

TEST(Stability, HorizontalPushSlidesBeyondMuMg) {
  const double mass = 1.5;
  const double mu = 0.4;
  // The pyramid's edges lie along +-x for a +z normal, so the friction limit along x is exact.
  for (double fraction : {0.5, 0.8, 0.999, 1.001, 1.2, 3.0}) {
    StabilityProblem p = box_on_table(mass, mu);
    p.point_m = {0.0, 0.0, 0.0};  // push at the table plane: no tipping
    p.wrench_at_point.force_N = {fraction * mu * mass * kG, 0.0, 0.0};
    StabilityWorkspace ws;
    const StabilityResult r = check_stability(p, {}, ws, {true, true});
    EXPECT_EQ(r.stable(), fraction < 1.0) << fraction;
    EXPECT_NEAR(r.margin, 1.0 / fraction, 1e-6) << fraction;
    if (r.stable()) expect_valid_distribution(p, r, 8);
  }
}

TEST(Stability, HorizontalPushAlongPyramidFaceUsesInscribedLimit) {
  // Along a direction between two edges the inscribed octagon reaches mu * N * cos(pi/8).
  const double mass = 1.0;
  const double mu = 0.5;
  StabilityProblem p = box_on_table(mass, mu);
  p.point_m = {0.0, 0.0, 0.0};
  // For normal +z the k = 8 edges point every 45 deg starting at +y (so also along +x); the
  // direction at 22.5 deg from +x bisects the face between the +x edge and the next one.
  const double half_face = 3.14159265358979323846 / 8.0;
  const Eigen::Vector3d dir(std::cos(half_face), std::sin(half_face), 0.0);
  p.wrench_at_point.force_N = dir;
  StabilityWorkspace ws;
  const StabilityResult r = check_stability(p, {}, ws, {false, true});
  EXPECT_NEAR(r.margin, mu * mass * kG * std::cos(half_face), 1e-6);
}

TEST(Stability, DownwardForceOnOverhangTipsAtLeverArmRatio) {
  // A board on a support patch x in [-0.1, 0.1]; its COM at x = 0; a downward push at x = 0.3.
  // Tipping about the edge x = 0.1: F (0.3 - 0.1) <= m g (0.1 - 0), margin = m g 0.1 / (0.2 F).
  StabilityProblem p;
  p.mass_kg = 1.0;
  p.com_m = {0.0, 0.0, 0.01};
  for (double x : {-0.1, 0.1})
    for (double y : {-0.05, 0.05}) p.contacts.push_back(contact({x, y, 0.0}, {0, 0, 1}, 0.8));
  p.point_m = {0.3, 0.0, 0.02};
  for (double force : {2.0, 4.0, 4.9, 5.0, 8.0}) {
    p.wrench_at_point.force_N = {0.0, 0.0, -force};
    StabilityWorkspace ws;
    const StabilityResult r = check_stability(p, {}, ws, {true, true});
    const double expected = kG * 0.1 / (0.2 * force);
    EXPECT_NEAR(r.margin, expected, 1e-6 * expected) << force;
    EXPECT_EQ(r.stable(), expected > 1.0) << force;
    if (r.stable()) expect_valid_distribution(p, r, 8);
  }
}

TEST(Stability, PinchWithTwoBoundedPads) {
  // Two pads squeeze the object along y; each limited to 10 N normal force, mu 0.5: at most
  // 2 * 0.5 * 10 = 10 N of friction along z (an edge direction of both pyramids).
  auto pinch = [](double mass) {
    StabilityProblem p;
    p.mass_kg = mass;
    p.com_m = {0.0, 0.0, 0.0};
    p.contacts.push_back(contact({0.0, 0.02, 0.0}, {0, -1, 0}, 0.5, 10.0));
    p.contacts.push_back(contact({0.0, -0.02, 0.0}, {0, 1, 0}, 0.5, 10.0));
    return p;
  };
  StabilityWorkspace ws;
  StabilityResult r = check_stability(pinch(1.0), {}, ws, {true, true});
  ASSERT_EQ(r.status, StabilityStatus::stable);
  expect_valid_distribution(pinch(1.0), r, 8);
  EXPECT_TRUE(std::isinf(r.margin));
  // Min-norm: each pad carries half the weight by friction with the least squeeze, mu N = m g/2.
  EXPECT_NEAR(r.forces[0].z(), kG / 2.0, 1e-9);
  EXPECT_NEAR(r.forces[0].dot(Eigen::Vector3d(0, -1, 0)), kG / 2.0 / 0.5, 1e-9);

  r = check_stability(pinch(1.1), {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin < 0);  // gravity alone is too much
  EXPECT_TRUE(r.forces.empty());

  // A downward operation force on the 1 kg pinch: margin = (10 - 9.81) / 1.
  StabilityProblem p = pinch(1.0);
  p.wrench_at_point.force_N = {0.0, 0.0, -1.0};
  r = check_stability(p, {}, ws, {false, true});
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_NEAR(r.margin, 10.0 - kG, 1e-6);
  p.wrench_at_point.force_N = {0.0, 0.0, -0.1};
  r = check_stability(p, {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::stable);
  EXPECT_NEAR(r.margin, (10.0 - kG) / 0.1, 1e-5);
  expect_valid_distribution(p, r, 8);
}

TEST(Stability, ZeroFrictionKeepsOnlyNormalForces) {
  StabilityProblem p = box_on_table(1.0, 0.0);
  StabilityWorkspace ws;
  StabilityResult r = check_stability(p, {}, ws, {true, true});
  ASSERT_EQ(r.status, StabilityStatus::stable);
  expect_valid_distribution(p, r, 8);
  p.wrench_at_point.force_N = {1e-3, 0.0, 0.0};  // any sideways push slides it
  r = check_stability(p, {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_NEAR(r.margin, 0.0, 1e-9);
}

TEST(Stability, ZeroWrenchAndZeroContacts) {
  StabilityProblem p;
  p.mass_kg = 1.0;
  StabilityWorkspace ws;
  // No contacts: falls under gravity ...
  StabilityResult r = check_stability(p, {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin < 0);
  // ... unless the operation cancels gravity exactly (a lift at the COM).
  p.wrench_at_point.force_N = {0.0, 0.0, kG};
  p.point_m = p.com_m;
  r = check_stability(p, {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::stable);
  EXPECT_NEAR(r.margin, 1.0, 1e-9);
  EXPECT_TRUE(r.forces.empty());
  // Zero mass and zero wrench: trivially stable.
  p.mass_kg = 0.0;
  p.wrench_at_point.force_N.setZero();
  r = check_stability(p, {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::stable);
}

TEST(Stability, CoincidentAndOpposingContacts) {
  // Four contacts at one point cannot resist a torque about it, but hold a force through it.
  StabilityProblem p;
  p.mass_kg = 1.0;
  p.com_m = {0.0, 0.0, 0.1};
  for (int i = 0; i < 4; ++i) p.contacts.push_back(contact({0.0, 0.0, 0.0}, {0, 0, 1}, 0.5));
  StabilityWorkspace ws;
  StabilityResult r = check_stability(p, {}, ws, {true, true});
  ASSERT_EQ(r.status, StabilityStatus::stable);
  expect_valid_distribution(p, r, 8);
  for (const Eigen::Vector3d& f : r.forces) EXPECT_NEAR(f.z(), kG / 4.0, 1e-9);
  p.com_m = {0.01, 0.0, 0.1};  // COM off the point: topples
  r = check_stability(p, {}, ws, {true, true});
  EXPECT_EQ(r.status, StabilityStatus::unstable);

  // Opposite frictionless normals along x with no gravity: any squeeze along x, nothing else.
  StabilityProblem q;
  q.mass_kg = 0.0;
  q.contacts.push_back(contact({0.05, 0.0, 0.0}, {-1, 0, 0}, 0.0));
  q.contacts.push_back(contact({-0.05, 0.0, 0.0}, {1, 0, 0}, 0.0));
  q.wrench_at_point.force_N = {3.0, 0.0, 0.0};
  r = check_stability(q, {}, ws, {true, true});
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin));
  expect_valid_distribution(q, r, 8);
  EXPECT_NEAR(r.forces[0].x(), -3.0, 1e-9);
  EXPECT_NEAR(r.forces[1].norm(), 0.0, 1e-9);
  q.wrench_at_point.force_N = {0.0, 0.1, 0.0};
  r = check_stability(q, {}, ws, {false, true});
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_NEAR(r.margin, 0.0, 1e-12);
}

TEST(Stability, NonFiniteDataIsNumericalFailure) {
  StabilityProblem p = box_on_table(1.0, 0.5);
  StabilityWorkspace ws;
  p.contacts[2].position_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_stability(p, {}, ws).status, StabilityStatus::numerical_failure);
  p = box_on_table(1.0, 0.5);
  p.wrench_at_point.torque_Nm.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_stability(p, {}, ws).status, StabilityStatus::numerical_failure);
  p = box_on_table(std::numeric_limits<double>::quiet_NaN(), 0.5);
  EXPECT_EQ(check_stability(p, {}, ws).status, StabilityStatus::numerical_failure);
  p = box_on_table(1.0, 0.5);
  p.contacts[0].normal.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_stability(p, {}, ws, {true, true}).status, StabilityStatus::numerical_failure);
  p = box_on_table(1.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(check_stability(p, {}, ws).status, StabilityStatus::numerical_failure);
  p = box_on_table(1.0, 0.5);
  p.contacts[3].max_normal_force_N = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_stability(p, {}, ws).status, StabilityStatus::numerical_failure);
  p = box_on_table(1.0, 0.5);
  p.gravity_mps2.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(check_stability(p, {}, ws, {true, true}).margin));
}

TEST(Stability, ProgrammingErrorsThrowNamingTheField) {
  StabilityProblem p = box_on_table(1.0, 0.5);
  StabilitySettings s;
  s.friction_edges = 2;
  try {
    (void)check_stability(p, s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("friction_edges"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 2"), std::string::npos) << e.what();
  }
  p.contacts[1].mu = -0.1;
  try {
    (void)check_stability(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contacts[1].mu"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StabilityWorkspace(-1, 8), std::invalid_argument);
}

TEST(Stability, MoreEdgesNeverLoseStability) {
  // The inscribed pyramid grows with k only between nested edge sets (k and 2k): a problem
  // stable with k = 4 is stable with k = 8 and 16, and the margin does not decrease.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    StabilityProblem p = box_on_table(1.0, 0.3 + 0.5 * (u(rng) + 1.0) / 2.0);
    p.point_m = {0.1 * u(rng), 0.1 * u(rng), 0.05};
    p.wrench_at_point.force_N = {6.0 * u(rng), 6.0 * u(rng), 6.0 * u(rng)};
    double last = -std::numeric_limits<double>::infinity();
    for (int k : {4, 8, 16}) {
      StabilitySettings s;
      s.friction_edges = k;
      const StabilityResult r = check_stability(p, s, {false, true});
      ASSERT_NE(r.status, StabilityStatus::numerical_failure);
      EXPECT_GE(r.margin, last - 1e-9) << "trial " << trial << " k " << k;
      last = r.margin;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

TEST(Stability, VerdictAndMarginDoNotDependOnUnits) {
  // Lengths x 1000 (m -> mm) and forces x 1e-3 (N -> kN): same verdict, same margin, forces
  // scaled. The tolerances are relative, so nothing may change.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    StabilityProblem p = box_on_table(1.0 + u(rng) * 0.5, 0.5 + 0.3 * u(rng));
    p.contacts.push_back(contact({0.1, 0.0, 0.05}, {-1, 0, 0}, 0.3, 15.0));
    p.point_m = {0.2 * u(rng), 0.1 * u(rng), 0.05};
    p.wrench_at_point.force_N = {8.0 * u(rng), 8.0 * u(rng), 8.0 * u(rng)};
    p.wrench_at_point.torque_Nm = {0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)};
    const double kl = 1000.0, kf = 1e-3;
    StabilityProblem q = p;
    q.mass_kg *= kf;
    q.com_m *= kl;
    q.point_m *= kl;
    q.wrench_at_point.force_N *= kf;
    q.wrench_at_point.torque_Nm *= kf * kl;
    for (PointContact& c : q.contacts) {
      c.position_m *= kl;
      if (c.max_normal_force_N) *c.max_normal_force_N *= kf;
    }
    const StabilityResult a = check_stability(p, {}, {true, true});
    const StabilityResult b = check_stability(q, {}, {true, true});
    ASSERT_EQ(a.status, b.status) << trial;
    if (std::isfinite(a.margin)) EXPECT_NEAR(a.margin, b.margin, 1e-9 * std::abs(a.margin));
    else EXPECT_EQ(a.margin, b.margin);
    ASSERT_EQ(a.forces.size(), b.forces.size());
    for (size_t i = 0; i < a.forces.size(); ++i)
      EXPECT_LT((a.forces[i] * kf - b.forces[i]).norm(), 1e-9 * kf * 20.0) << trial;
  }
}

TEST(Stability, WorkspaceGrowsForLargerProblems) {
  StabilityWorkspace ws(2, 4);
  const StabilityProblem p = box_on_table(1.0, 0.5);
  const StabilityResult r = check_stability(p, {}, ws, {true, false});
  EXPECT_EQ(r.status, StabilityStatus::stable);
  EXPECT_GE(ws.max_contacts(), 4);
  EXPECT_GE(ws.max_friction_edges(), 8);
  expect_valid_distribution(p, r, 8);
}

}  // namespace
}  // namespace holdfast
