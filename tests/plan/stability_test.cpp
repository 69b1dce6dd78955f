// Hand-solved statics for the stability check (Eq. 2): verdicts, margins, min-norm forces and
// the degenerate inputs.

#include "holdfast/plan/stability.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "plan/stability_fixtures.hpp"
#include "plan/synthetic_board.hpp"

namespace holdfast {
namespace {

constexpr double kG = 9.81;

using test::box_on_table;
using testing::paper_stability;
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

// ---- Limit groups: contacts sharing ONE normal-force bound (the sum of their normal forces).

// A box held up from below by two points at x = -0.1 and x = 0.1 (normal +z), each bounded by
// F (or sharing F when grouped), its COM at x = 0; the operation pushes down by push_N at
// (push_x_m, 0, 0.05). Vertical forces only carry it (friction has no moment to offer), so the
// capacity is 2F ungrouped and F grouped.
StabilityProblem lift(double mass_kg, double F, int group_a, int group_b, double mu, double push_N,
                      double push_x_m = 0.0) {
  StabilityProblem p;
  p.mass_kg = mass_kg;
  p.com_m = {0.0, 0.0, 0.05};
  p.contacts.push_back(contact({-0.1, 0.0, 0.0}, {0, 0, 1}, mu, F));
  p.contacts.push_back(contact({0.1, 0.0, 0.0}, {0, 0, 1}, mu, F));
  p.contacts[0].limit_group = group_a;
  p.contacts[1].limit_group = group_b;
  p.point_m = {push_x_m, 0.0, 0.05};
  p.wrench_at_point.force_N = {0.0, 0.0, -push_N};
  return p;
}

TEST(StabilityLimitGroup, TwoGroupedPointsCarryAtMostTheSharedBound) {
  const double F = 6.0;
  StabilityWorkspace ws(16, 8);
  for (double mu : {0.0, 0.5}) {
    // 0.5 kg (4.905 N) and a 1 N push: ungrouped margin (12 - 4.905) / 1, grouped (6 - 4.905).
    StabilityResult u = check_stability(lift(0.5, F, -1, -1, mu, 1.0), {}, ws, {true, true});
    StabilityResult g = check_stability(lift(0.5, F, 0, 0, mu, 1.0), {}, ws, {true, true});
    EXPECT_TRUE(u.stable()) << mu;
    EXPECT_TRUE(g.stable()) << mu;
    EXPECT_NEAR(u.margin, 2.0 * F - 0.5 * kG, 1e-6) << mu;
    EXPECT_NEAR(g.margin, F - 0.5 * kG, 1e-6) << mu;
    expect_valid_distribution(lift(0.5, F, 0, 0, mu, 1.0), g, 8);
    ASSERT_EQ(g.forces.size(), 2u);
    EXPECT_LE(g.forces[0].z() + g.forces[1].z(), F + 1e-9);
    // A 2 N push: 6.905 N needed, within 2F = 12 but beyond the shared F = 6.
    u = check_stability(lift(0.5, F, -1, -1, mu, 2.0), {}, ws, {false, true});
    g = check_stability(lift(0.5, F, 0, 0, mu, 2.0), {}, ws, {true, true});
    EXPECT_TRUE(u.stable()) << mu;
    EXPECT_EQ(g.status, StabilityStatus::unstable) << mu;
    EXPECT_TRUE(g.forces.empty());
    EXPECT_NEAR(u.margin, (2.0 * F - 0.5 * kG) / 2.0, 1e-6) << mu;
    EXPECT_NEAR(g.margin, (F - 0.5 * kG) / 2.0, 1e-6) << mu;
    // 1 kg under gravity alone: 4.905 N per point is within F, 9.81 N in total is not.
    u = check_stability(lift(1.0, F, -1, -1, mu, 0.0), {}, ws, {false, true});
    g = check_stability(lift(1.0, F, 0, 0, mu, 0.0), {}, ws, {false, true});
    EXPECT_TRUE(u.stable()) << mu;
    EXPECT_TRUE(std::isinf(u.margin) && u.margin > 0.0);
    EXPECT_EQ(g.status, StabilityStatus::unstable) << mu;
    EXPECT_TRUE(std::isinf(g.margin) && g.margin < 0.0);
    // Two different groups (any numbers) are two separate bounds: as ungrouped.
    const StabilityResult two = check_stability(lift(0.5, F, 7, 1000000, mu, 2.0), {}, ws, {false, true});
    EXPECT_TRUE(two.stable());
    EXPECT_NEAR(two.margin, (2.0 * F - 0.5 * kG) / 2.0, 1e-6);
  }
}

TEST(StabilityLimitGroup, TheSharedBoundIsOnTheSumNotOnEachPoint) {
  // No gravity, a push P at x = 0.05: the point at x = 0.1 carries 0.75 P, the other 0.25 P.
  // Grouped under F = 6: P <= 6. Each point bounded by F / 2 = 3: 0.75 P <= 3, P <= 4. Each
  // bounded by F: P <= 8.
  StabilityWorkspace ws;
  for (double mu : {0.0, 0.8}) {
    const double grouped = check_stability(lift(0.0, 6.0, 2, 2, mu, 1.0, 0.05), {}, ws, {false, true}).margin;
    const double halves = check_stability(lift(0.0, 3.0, -1, -1, mu, 1.0, 0.05), {}, ws, {false, true}).margin;
    const double each = check_stability(lift(0.0, 6.0, -1, -1, mu, 1.0, 0.05), {}, ws, {false, true}).margin;
    EXPECT_NEAR(grouped, 6.0, 1e-6) << mu;
    EXPECT_NEAR(halves, 4.0, 1e-6) << mu;
    EXPECT_NEAR(each, 8.0, 1e-6) << mu;
    // The verdict follows: a 5 N push is held grouped, not by the halves.
    EXPECT_TRUE(check_stability(lift(0.0, 6.0, 2, 2, mu, 5.0, 0.05), {}, ws).stable());
    EXPECT_FALSE(check_stability(lift(0.0, 3.0, -1, -1, mu, 5.0, 0.05), {}, ws).stable());
    EXPECT_FALSE(check_stability(lift(0.0, 6.0, 2, 2, mu, 6.1, 0.05), {}, ws).stable());
  }
}

TEST(StabilityLimitGroup, MinNormForcesRespectTheGroupSum) {
  // A beam on an unbounded support E at x = -0.1 and two points G1 (x = 0.05), G2 (x = 0.1)
  // grouped under F = 5.5; 10 N of weight at x = 0. With t = g2 the equilibrium leaves
  // g1 = 20/3 - 4t/3, e = 10/3 + t/3, g1 + g2 = 20/3 - t/3. Unconstrained min-norm: t = 35/13
  // (e, g1, g2) = (55, 40, 35) / 13, g1 + g2 = 75/13 = 5.77 > 5.5; so the bound is active:
  // g1 + g2 = 5.5 -> t = 3.5, (e, g1, g2) = (4.5, 2.0, 3.5).
  for (double mu : {0.0, 0.5}) {
    for (bool grouped : {false, true}) {
      StabilityProblem p;
      p.mass_kg = 1.0;
      p.gravity_mps2 = {0.0, 0.0, -10.0};
      p.com_m = {0.0, 0.0, 0.05};
      p.contacts.push_back(contact({0.05, 0.0, 0.0}, {0, 0, 1}, mu, 5.5));
      p.contacts.push_back(contact({-0.1, 0.0, 0.0}, {0, 0, 1}, mu));  // between the members
      p.contacts.push_back(contact({0.1, 0.0, 0.0}, {0, 0, 1}, mu, 5.5));
      if (grouped) p.contacts[0].limit_group = p.contacts[2].limit_group = 4;
      const StabilityResult r = check_stability(p, {}, {true, true});
      ASSERT_TRUE(r.stable()) << mu << grouped;
      expect_valid_distribution(p, r, 8);
      const Eigen::Vector3d e = grouped ? Eigen::Vector3d(0, 0, 4.5) : Eigen::Vector3d(0, 0, 55.0 / 13.0);
      const Eigen::Vector3d g1 = grouped ? Eigen::Vector3d(0, 0, 2.0) : Eigen::Vector3d(0, 0, 40.0 / 13.0);
      const Eigen::Vector3d g2 = grouped ? Eigen::Vector3d(0, 0, 3.5) : Eigen::Vector3d(0, 0, 35.0 / 13.0);
      EXPECT_LT((r.forces[1] - e).norm(), 1e-7) << mu << grouped << " " << r.forces[1].transpose();
      EXPECT_LT((r.forces[0] - g1).norm(), 1e-7) << mu << grouped << " " << r.forces[0].transpose();
      EXPECT_LT((r.forces[2] - g2).norm(), 1e-7) << mu << grouped << " " << r.forces[2].transpose();
      if (grouped) EXPECT_LE(r.forces[0].z() + r.forces[2].z(), 5.5 + 1e-9);
      // Margin: the weight is all there is (no operation wrench): any scale.
      EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0.0);
    }
  }
}

TEST(StabilityLimitGroup, CollocatedGroupEqualsOnePoint) {
  // A box on the table with a bounded side pad (8 N) vs the same pad as four collocated points
  // sharing the 8 N (members not adjacent in the list): same verdict and margin on random
  // loads. Four ungrouped copies (32 N in all) differ on some of them.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StabilityWorkspace ws;
  int differ_ungrouped = 0, stable = 0, unstable = 0;
  const PointContact pad = contact({0.1, 0.0, 0.05}, {-1, 0, 0}, 0.4, 8.0);
  for (int trial = 0; trial < 300; ++trial) {
    StabilityProblem one = box_on_table(1.0 + 0.5 * u(rng), 0.5 + 0.3 * u(rng));
    one.point_m = {0.2 * u(rng), 0.1 * u(rng), 0.05};
    one.wrench_at_point.force_N = {10.0 * u(rng), 6.0 * u(rng), 8.0 * u(rng)};
    one.wrench_at_point.torque_Nm = {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
    StabilityProblem four = one;
    PointContact member = pad;
    member.limit_group = 3;
    four.contacts.insert(four.contacts.begin(), member);
    four.contacts.insert(four.contacts.begin() + 2, member);
    four.contacts.push_back(member);
    four.contacts.push_back(member);
    StabilityProblem copies = four;
    for (PointContact& c : copies.contacts) c.limit_group = -1;
    one.contacts.push_back(pad);
    const StabilityResult a = check_stability(one, {}, ws, {true, true});
    const StabilityResult b = check_stability(four, {}, ws, {true, true});
    const StabilityResult c = check_stability(copies, {}, ws, {false, true});
    ASSERT_EQ(a.status, b.status) << trial;
    ASSERT_NE(a.status, StabilityStatus::numerical_failure) << trial;
    (a.stable() ? stable : unstable)++;
    if (std::isfinite(a.margin)) EXPECT_NEAR(a.margin, b.margin, 1e-7 * std::max(1.0, std::abs(a.margin))) << trial;
    else EXPECT_EQ(a.margin, b.margin) << trial;
    if (!(std::abs(a.margin - c.margin) <= 1e-6 * std::max(1.0, std::abs(a.margin)))) ++differ_ungrouped;
    if (b.stable()) {
      expect_valid_distribution(four, b, 8);
      double group_N = 0.0;
      for (std::size_t i = 0; i < four.contacts.size(); ++i)
        if (four.contacts[i].limit_group == 3) group_N += b.forces[i].dot(four.contacts[i].normal);
      EXPECT_LE(group_N, 8.0 + 1e-9) << trial;
    }
  }
  EXPECT_GT(stable, 30);
  EXPECT_GT(unstable, 30);
  EXPECT_GT(differ_ungrouped, 30);  // the group is what makes the copies one pad
}

TEST(StabilityLimitGroup, InvalidGroupsThrowNamingTheContact) {
  const auto expect_throw = [](const StabilityProblem& p, const std::string& key,
                               const std::string& also) {
    try {
      (void)check_stability(p);
      ADD_FAILURE() << key << ": expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find(also), std::string::npos) << what;
    }
  };
  StabilityProblem p = box_on_table(1.0, 0.5);
  p.contacts.push_back(contact({0.1, 0.0, 0.05}, {-1, 0, 0}, 0.4, 8.0));
  p.contacts.push_back(contact({0.1, 0.01, 0.05}, {-1, 0, 0}, 0.4, 8.0));
  p.contacts[4].limit_group = p.contacts[5].limit_group = 2;
  EXPECT_TRUE(check_stability(p).stable());  // the valid reference
  // A member without a bound (an environment contact put into the group).
  StabilityProblem q = p;
  q.contacts[1].limit_group = 2;
  expect_throw(q, "contacts[1].limit_group", "group 2");
  // Members carrying different bounds.
  q = p;
  q.contacts[5].max_normal_force_N = 9.0;
  expect_throw(q, "contacts[5].max_normal_force_N", "9");
  q = p;
  q.contacts[5].max_normal_force_N.reset();
  expect_throw(q, "contacts[5].limit_group", "needs a max_normal_force_N");
  // Below -1.
  q = p;
  q.contacts[3].limit_group = -2;
  expect_throw(q, "contacts[3].limit_group", "got -2");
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

// ---------------------------------------------------------------------------------------------
// Issue 10 additions (commanded press forces): want_margin_forces / want_interior_forces.
// ---------------------------------------------------------------------------------------------

// Equilibrium of `forces` with gravity and `scale` x the operation, pyramids (cone) and bounds
// (ungrouped) of every contact.
void expect_distribution_at_scale(const StabilityProblem& p,
                                  const std::vector<Eigen::Vector3d>& forces, double scale) {
  ASSERT_EQ(forces.size(), p.contacts.size());
  Eigen::Vector3d force = p.mass_kg * p.gravity_mps2 + scale * p.wrench_at_point.force_N;
  Eigen::Vector3d torque = scale * (p.wrench_at_point.torque_Nm +
                                    (p.point_m - p.com_m).cross(p.wrench_at_point.force_N));
  const double size = (p.mass_kg * p.gravity_mps2).norm() + scale * p.wrench_at_point.force_N.norm() + 1.0;
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const PointContact& c = p.contacts[i];
    force += forces[i];
    torque += (c.position_m - p.com_m).cross(forces[i]);
    const double fn = forces[i].dot(c.normal);
    EXPECT_GE(fn, -1e-9 * size) << "contact " << i;
    EXPECT_LE((forces[i] - fn * c.normal).norm(), c.mu * fn + 1e-9 * size) << "contact " << i;
    if (c.max_normal_force_N) EXPECT_LE(fn, *c.max_normal_force_N + 1e-9 * size) << "contact " << i;
  }
  EXPECT_LT(force.norm(), 1e-8 * size);
  EXPECT_LT(torque.norm(), 1e-8 * size);
}

// The overhang of DownwardForceOnOverhangTipsAtLeverArmRatio plus a bounded press on top at
// x = -0.05, 0.02 m up (limit 10 N): tipping about x = 0.1 needs F 0.2 <= m g 0.1 + P 0.15
// + the press friction's couple mu P 0.02.
StabilityProblem overhang_with_press() {
  StabilityProblem p;
  p.mass_kg = 1.0;
  p.com_m = {0.0, 0.0, 0.01};
  for (double x : {-0.1, 0.1})
    for (double y : {-0.05, 0.05}) p.contacts.push_back(contact({x, y, 0.0}, {0, 0, 1}, 0.8));
  p.contacts.push_back(contact({-0.05, 0.0, 0.02}, {0, 0, -1}, 0.5, 10.0));
  p.point_m = {0.3, 0.0, 0.02};
  p.wrench_at_point.force_N = {0.0, 0.0, -8.0};
  return p;
}

TEST(StabilityMarginForces, HoldMarginTimesTheOperationAndAreOptIn) {
  const StabilityProblem p = overhang_with_press();
  StabilityWorkspace ws;
  StabilityQuery q;
  q.want_margin_forces = true;  // implies the margin
  const StabilityResult r = check_stability(p, {}, ws, q);
  // (+ the couple of the press's friction, 0.5 x 10 N, against the table's across 0.02 m)
  const double expected = (kG * 0.1 + 10.0 * 0.15 + 0.5 * 10.0 * 0.02) / (0.2 * 8.0);
  EXPECT_NEAR(r.margin, expected, 1e-6 * expected);
  expect_distribution_at_scale(p, r.margin_forces, r.margin);
  // At the margin the press pushes with its limit (the only way to resist that much).
  EXPECT_NEAR(r.margin_forces[4].dot(p.contacts[4].normal), 10.0, 1e-6);
  EXPECT_TRUE(r.forces.empty());
  EXPECT_TRUE(r.interior_forces.empty());
  EXPECT_TRUE(std::isnan(r.interior_slack_N));
  // Not requested: not filled; the verdict and margin unchanged.
  const StabilityResult plain = check_stability(p, {}, ws, {false, true});
  EXPECT_TRUE(plain.margin_forces.empty());
  EXPECT_DOUBLE_EQ(plain.margin, r.margin);
  EXPECT_EQ(plain.status, r.status);
  // Infinite margin (a push into the support at the COM): no finite optimum, nothing filled.
  StabilityProblem into = p;
  into.point_m = {0.0, 0.0, 0.02};
  const StabilityResult inf = check_stability(into, {}, ws, q);
  EXPECT_TRUE(std::isinf(inf.margin) && inf.margin > 0.0);
  EXPECT_TRUE(inf.margin_forces.empty());
}

TEST(StabilityMarginForces, WorkWithALimitGroup) {
  StabilityProblem p = overhang_with_press();
  // The press as a pad of two grouped points sharing the 10 N bound.
  p.contacts.pop_back();
  for (double y : {-0.01, 0.01}) {
    PointContact c = contact({-0.05, y, 0.02}, {0, 0, -1}, 0.5, 10.0);
    c.limit_group = 0;
    p.contacts.push_back(c);
  }
  StabilityQuery q;
  q.want_margin_forces = true;
  q.want_interior_forces = true;
  const StabilityResult r = check_stability(p, {}, q);
  // (+ the couple of the press's friction, 0.5 x 10 N, against the table's across 0.02 m)
  const double expected = (kG * 0.1 + 10.0 * 0.15 + 0.5 * 10.0 * 0.02) / (0.2 * 8.0);
  EXPECT_NEAR(r.margin, expected, 1e-6 * expected);
  expect_distribution_at_scale(p, r.margin_forces, r.margin);
  const double pad_N = r.margin_forces[4].z() + r.margin_forces[5].z();
  EXPECT_NEAR(pad_N, -10.0, 1e-6);  // the SUM reaches the shared bound
  ASSERT_EQ(r.interior_forces.size(), 6u);
  expect_distribution_at_scale(p, r.interior_forces, 1.0);
  EXPECT_LE(-(r.interior_forces[4].z() + r.interior_forces[5].z()), 10.0 - r.interior_slack_N + 1e-9);
}

TEST(StabilityInteriorForces, KeepSlackToEveryFace) {
  // Gravity alone: the press may push with anything in [0, 10] N here (no tipping that way).
  StabilityProblem p = overhang_with_press();
  p.wrench_at_point = Wrench{};
  StabilityQuery q;
  q.want_interior_forces = true;
  const StabilityResult r = check_stability(p, {}, q);
  ASSERT_TRUE(r.stable());
  expect_distribution_at_scale(p, r.interior_forces, 1.0);
  ASSERT_GT(r.interior_slack_N, 0.1);
  // Every normal force at least k t* (8 edges with weight >= t*), the press t* below its limit.
  for (std::size_t i = 0; i < p.contacts.size(); ++i)
    EXPECT_GE(r.interior_forces[i].dot(p.contacts[i].normal), 8.0 * r.interior_slack_N - 1e-9) << i;
  EXPECT_LE(r.interior_forces[4].dot(p.contacts[4].normal), 10.0 - r.interior_slack_N + 1e-9);
  // Unstable at s = 1: nothing filled.
  StabilityProblem heavy = overhang_with_press();
  heavy.wrench_at_point.force_N = {0.0, 0.0, -40.0};
  const StabilityResult u = check_stability(heavy, {}, q);
  EXPECT_EQ(u.status, StabilityStatus::unstable);
  EXPECT_TRUE(u.interior_forces.empty());
  EXPECT_TRUE(std::isnan(u.interior_slack_N));
  // Two opposed unbounded walls squeezing a block could push without bound: the cap keeps the
  // slack at most the load's size (here m g).
  StabilityProblem walls;
  walls.mass_kg = 1.0;
  walls.contacts = {contact({-0.05, 0, 0}, {1, 0, 0}, 0.5), contact({0.05, 0, 0}, {-1, 0, 0}, 0.5)};
  const StabilityResult w = check_stability(walls, {}, q);
  ASSERT_TRUE(w.stable());
  expect_distribution_at_scale(walls, w.interior_forces, 1.0);
  EXPECT_LE(w.interior_slack_N, kG + 1e-9);
  EXPECT_GT(w.interior_slack_N, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Patch friction (issue 10): StabilitySettings::friction_model == patch moves each patch
// corner's friction force to centroid + s (corner - centroid); PointContact::friction_point_m
// sets it explicitly.

// Mean distance of a convex polygon's area from its centroid, by a fine grid (independent of
// the library's closed form): what the tests compare against.
double grid_mean_distance(const std::vector<Eigen::Vector2d>& poly, Eigen::Vector2d* centroid_out) {
  Eigen::Vector2d lo = poly[0], hi = poly[0];
  for (const Eigen::Vector2d& v : poly) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  auto inside = [&](const Eigen::Vector2d& x) {
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
      const Eigen::Vector2d d = x - poly[i];
      if (e.x() * d.y() - e.y() * d.x() < 0.0) return false;  // CCW polygon
    }
    return true;
  };
  const int n = 1200;
  std::vector<Eigen::Vector2d> pts;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d x(lo.x() + (hi.x() - lo.x()) * (i + 0.5) / n,
                              lo.y() + (hi.y() - lo.y()) * (j + 0.5) / n);
      if (!inside(x)) continue;
      pts.push_back(x);
      sum += x;
    }
  const Eigen::Vector2d c = sum / static_cast<double>(pts.size());
  double d = 0.0;
  for (const Eigen::Vector2d& x : pts) d += (x - c).norm();
  if (centroid_out) *centroid_out = c;
  return d / static_cast<double>(pts.size());
}

// Mean distance from its centre of a rectangle of half sizes a, b (> 0), in closed form:
// (1 / ab) int_0^a int_0^b |(x, y)| = (2 a b d + a^3 asinh(b / a) + b^3 asinh(a / b)) / (6 a b).
double rectangle_mean_distance(double a, double b) {
  const double d = std::hypot(a, b);
  return (2.0 * a * b * d + a * a * a * std::asinh(b / a) + b * b * b * std::asinh(a / b)) /
         (6.0 * a * b);
}

// A flat patch in the plane z = 0 (normal +z, mu), all its corners in patch 0, an object of
// mass_kg with its COM at (com_xy, com_z), and no operation yet.
StabilityProblem patch_problem(const std::vector<Eigen::Vector2d>& corners, double mu,
                               double mass_kg, const Eigen::Vector2d& com_xy, double com_z) {
  StabilityProblem p;
  p.mass_kg = mass_kg;
  p.com_m = {com_xy.x(), com_xy.y(), com_z};
  for (const Eigen::Vector2d& v : corners) {
    PointContact c = contact({v.x(), v.y(), 0.0}, {0, 0, 1}, mu);
    c.patch = 0;
    p.contacts.push_back(c);
  }
  p.point_m = p.com_m;
  return p;
}

StabilitySettings patch_settings() {
  StabilitySettings s;
  s.friction_model = FrictionModel::patch;
  return s;
}

double margin_of(const StabilityProblem& p, const StabilitySettings& s) {
  StabilityQuery q;
  q.want_margin = true;
  return check_stability(p, s, q).margin;
}

constexpr double kPi8 = 3.14159265358979323846 / 8.0;

TEST(StabilityPatchFriction, ScaleMatchesTheAreaIntegral) {
  // Uniform square: r_mean / R_corner = (sqrt 2 + asinh 1) / 3 / sqrt 2 = 0.5411.
  const std::vector<Eigen::Vector2d> sq = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  const double square_s = (std::sqrt(2.0) + std::asinh(1.0)) / 3.0 / std::sqrt(2.0);
  EXPECT_NEAR(square_s, 0.5411, 1e-4);
  Eigen::Vector2d c;
  EXPECT_NEAR(patch_friction_scale(sq, &c), square_s, 1e-12);
  EXPECT_NEAR(c.norm(), 0.0, 1e-15);
  // Vertex order does not matter (grasp pads list their corners in Z order).
  EXPECT_NEAR(patch_friction_scale({{-0.1, -0.1}, {0.1, -0.1}, {-0.1, 0.1}, {0.1, 0.1}}), square_s,
              1e-12);
  // Against the grid: the 0.17 x 0.40 m strip, a thin strip, a triangle, a pentagon.
  const std::vector<std::vector<Eigen::Vector2d>> polys = {
      {{0.0, 0.0}, {0.17, 0.0}, {0.17, 0.40}, {0.0, 0.40}},
      {{0.0, 0.0}, {0.5, 0.0}, {0.5, 0.01}, {0.0, 0.01}},
      {{0.0, 0.0}, {0.3, 0.05}, {0.1, 0.2}},
      {{0.0, 0.0}, {0.2, -0.05}, {0.3, 0.1}, {0.15, 0.25}, {-0.05, 0.12}}};
  for (const auto& poly : polys) {
    Eigen::Vector2d grid_c;
    const double r_mean = grid_mean_distance(poly, &grid_c);
    double corner_mean = 0.0;
    for (const Eigen::Vector2d& v : poly) corner_mean += (v - grid_c).norm();
    corner_mean /= static_cast<double>(poly.size());
    const double s = patch_friction_scale(poly, &c);
    EXPECT_NEAR(s, r_mean / corner_mean, 2e-3 * s) << poly.size() << " vertices";
    EXPECT_NEAR((c - grid_c).norm(), 0.0, 1e-3);
  }
  // The thin strip tends to 1/2; the 0.17 x 0.40 strip is in between.
  EXPECT_NEAR(patch_friction_scale(polys[1]), 0.5, 0.01);
  EXPECT_GT(patch_friction_scale(polys[0]), 0.5);
  EXPECT_LT(patch_friction_scale(polys[0]), square_s);
  // Degenerate: a segment (uniform line load: L/4 over L/2) and a point.
  EXPECT_NEAR(patch_friction_scale({{0.0, 0.0}, {0.2, 0.0}}), 0.5, 1e-12);
  EXPECT_NEAR(patch_friction_scale({{0.0, 0.0}, {0.1, 0.0}, {0.2, 0.0}}), 0.05 / (0.2 / 3.0),
              1e-12);
  EXPECT_EQ(patch_friction_scale({{0.3, 0.1}}), 1.0);
  EXPECT_EQ(patch_friction_scale({}), 1.0);
}

// A 0.2 x 0.2 m patch, 2 kg centred on it (COM in the patch plane), mu 0.5, under a pure 1 N m
// twist about the normal: the margin is the twisting capacity in N m.
struct TwistedSquare {
  double a = 0.1, mu = 0.5, m = 2.0;
  std::vector<Eigen::Vector2d> sq = {{-a, -a}, {a, -a}, {a, a}, {-a, a}};
  StabilityProblem p = patch_problem(sq, mu, m, {0.0, 0.0}, 0.0);
  double N = m * kG;
  TwistedSquare() { p.wrench_at_point.torque_Nm = {0.0, 0.0, 1.0}; }
};

TEST(StabilityPatchFriction, SquarePatchUnderPureTorsion) {
  TwistedSquare square;
  const double a = square.a, mu = square.mu, m = square.m, N = square.N;
  const std::vector<Eigen::Vector2d>& sq = square.sq;
  StabilityProblem& p = square.p;
  const double r_corner = std::sqrt(2.0) * a;
  Eigen::Vector2d grid_c;
  const double r_mean = grid_mean_distance(sq, &grid_c);  // 0.0765 m
  const double off = margin_of(p, paper_stability());
  const double on = margin_of(p, patch_settings());
  EXPECT_NEAR(off, mu * N * r_corner, 0.02 * mu * N * r_corner);
  EXPECT_NEAR(on, mu * N * r_mean, 0.02 * mu * N * r_mean);
  EXPECT_NEAR(on / off, 0.5411, 0.01);
  // The verdict follows: a twist of 1.0 N m (between the two capacities) holds only off.
  EXPECT_TRUE(check_stability(p, paper_stability()).stable());
  EXPECT_FALSE(check_stability(p, patch_settings()).stable());
  // The 0.17 x 0.40 m strip, loaded at its centre: mu N r_mean of the strip. Its corner
  // tangents lie between pyramid edges (k = 8 loses up to cos(pi/8) = 0.924 there): k = 64.
  StabilitySettings fine = paper_stability();
  fine.friction_edges = 64;
  StabilitySettings fine_patch = patch_settings();
  fine_patch.friction_edges = 64;
  const std::vector<Eigen::Vector2d> strip = {{0.0, 0.0}, {0.17, 0.0}, {0.17, 0.40}, {0.0, 0.40}};
  const double strip_mean = grid_mean_distance(strip, &grid_c);
  StabilityProblem ps = patch_problem(strip, mu, m, grid_c, 0.0);
  ps.wrench_at_point.torque_Nm = {0.0, 0.0, -1.0};
  EXPECT_NEAR(margin_of(ps, fine_patch), mu * N * strip_mean, 0.02 * mu * N * strip_mean);
  const double strip_corner = 0.5 * std::hypot(0.17, 0.40);
  EXPECT_NEAR(margin_of(ps, fine), mu * N * strip_corner, 0.02 * mu * N * strip_corner);
  // With k = 8 both are lower by the pyramid's factor, never above the cone's values.
  EXPECT_LE(margin_of(ps, patch_settings()), mu * N * strip_mean * (1.0 + 1e-9));
  EXPECT_GE(margin_of(ps, patch_settings()), std::cos(kPi8) * mu * N * strip_mean * (1.0 - 1e-6));
  // A triangle loaded at its centroid (equal corner loads N/3, corners at different
  // distances): twisting needs zero net friction, so it is at most mu N r_mean.
  const std::vector<Eigen::Vector2d> tri = {{0.0, 0.0}, {0.3, 0.05}, {0.1, 0.2}};
  const double tri_mean = grid_mean_distance(tri, &grid_c);
  StabilityProblem pt = patch_problem(tri, mu, m, grid_c, 0.0);
  pt.wrench_at_point.torque_Nm = {0.0, 0.0, 1.0};
  const double tri_on = margin_of(pt, fine_patch);
  EXPECT_LE(tri_on, mu * N * tri_mean * (1.0 + 1e-6));
  EXPECT_GE(tri_on, 0.9 * mu * N * tri_mean);
  EXPECT_LT(tri_on, 0.7 * margin_of(pt, fine));
}

TEST(StabilityPatchFriction, TranslationAndTippingMarginsUnchanged) {
  const std::vector<Eigen::Vector2d> sq = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  // Sliding: a horizontal push at the COM (0.05 m up), mu 0.5: margin mu m g / F either way.
  StabilityProblem slide = patch_problem(sq, 0.5, 2.0, {0.0, 0.0}, 0.05);
  slide.wrench_at_point.force_N = {4.0, 1.0, 0.0};
  const double slide_off = margin_of(slide, paper_stability());
  EXPECT_NEAR(margin_of(slide, patch_settings()), slide_off, 1e-9 * slide_off);
  // Sliding of a centred load on the 0.17 x 0.40 strip, with a downward part.
  StabilityProblem strip = patch_problem({{0, 0}, {0.17, 0}, {0.17, 0.4}, {0, 0.4}}, 0.6, 1.5,
                                         {0.085, 0.2}, 0.004);
  strip.wrench_at_point.force_N = {0.0, -3.0, -2.0};
  const double strip_off = margin_of(strip, paper_stability());
  EXPECT_NEAR(margin_of(strip, patch_settings()), strip_off, 1e-9 * strip_off);
  // An OFF-centre load slides earlier under the patch model (a limitation of the model, stated
  // in stability.cpp): equal-share friction acts at c + s (P - c), not at the pressure centre P,
  // so pushing through P also twists. Lower, and by less than the twist factor.
  StabilityProblem off_centre = strip;
  off_centre.com_m = {0.05, 0.3, 0.004};
  off_centre.point_m = off_centre.com_m;
  const double oc_off = margin_of(off_centre, paper_stability());
  const double oc_on = margin_of(off_centre, patch_settings());
  EXPECT_LT(oc_on, oc_off);
  EXPECT_GT(oc_on, 0.8 * oc_off);
  // Tipping: mu 2 (no sliding), a push at 0.3 m height tips about the far edge at
  // F = m g 0.1 / (0.3) (lever arms about the edge).
  StabilityProblem tip = patch_problem(sq, 2.0, 2.0, {0.0, 0.0}, 0.05);
  tip.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  tip.point_m = {0.0, 0.0, 0.3};
  const double tip_off = margin_of(tip, paper_stability());
  EXPECT_NEAR(tip_off, 2.0 * kG * 0.1 / 0.3, 1e-6);
  EXPECT_NEAR(margin_of(tip, patch_settings()), tip_off, 1e-9 * tip_off);
  // A downward load on an overhang tips the same way.
  StabilityProblem over = patch_problem(sq, 0.5, 1.0, {0.0, 0.0}, 0.0);
  over.wrench_at_point.force_N = {0.0, 0.0, -1.0};
  over.point_m = {0.3, 0.0, 0.0};
  const double over_off = margin_of(over, paper_stability());
  EXPECT_NEAR(over_off, kG * 0.1 / 0.2, 1e-6);
  EXPECT_NEAR(margin_of(over, patch_settings()), over_off, 1e-9 * over_off);
}

// A box on a table (no patches) under a push and a twist it holds.
StabilityProblem pushed_box() {
  StabilityProblem p = test::box_on_table(2.0, 0.5);
  p.wrench_at_point.force_N = {3.0, -2.0, -4.0};
  p.wrench_at_point.torque_Nm = {0.1, 0.2, 0.4};
  p.point_m = {0.15, 0.05, 0.02};
  return p;
}

TEST(StabilityPatchFriction, FrictionPointAtThePositionIsTheDefault) {
  const StabilityProblem p = pushed_box();
  StabilityQuery q;
  q.want_forces = q.want_margin = q.want_margin_forces = true;
  const StabilityResult plain = check_stability(p, paper_stability(), q);
  ASSERT_TRUE(plain.stable());
  StabilityProblem same = p;
  for (PointContact& c : same.contacts) {
    c.friction_point_m = c.position_m;
    c.patch = 3;  // ignored by the corner model
  }
  const StabilityResult r = check_stability(same, paper_stability(), q);
  EXPECT_EQ(r.status, plain.status);
  EXPECT_EQ(r.margin, plain.margin);  // bit for bit
  EXPECT_EQ(r.residual_N, plain.residual_N);
  ASSERT_EQ(r.forces.size(), plain.forces.size());
  for (std::size_t i = 0; i < r.forces.size(); ++i) {
    EXPECT_EQ(r.forces[i], plain.forces[i]) << i;
    EXPECT_EQ(r.margin_forces[i], plain.margin_forces[i]) << i;
  }
  // Patch ids without the patch model change nothing either, explicit points under it neither.
  StabilityProblem tagged = p;
  for (PointContact& c : tagged.contacts) c.patch = 0;
  EXPECT_EQ(check_stability(tagged, paper_stability(), q).margin, plain.margin);
  EXPECT_EQ(check_stability(same, patch_settings(), q).margin, plain.margin);
}

TEST(StabilityPatchFriction, ExplicitFrictionPointsEqualThePatchModel) {
  // The patch model's points given by hand under the corner model: the same margin; all the
  // friction at the centroid: no twisting capacity at all.
  const double a = 0.1;
  const std::vector<Eigen::Vector2d> sq = {{-a, -a}, {a, -a}, {a, a}, {-a, a}};
  StabilityProblem p = patch_problem(sq, 0.5, 2.0, {0.02, -0.01}, 0.0);
  p.wrench_at_point.torque_Nm = {0.0, 0.0, 0.5};
  p.wrench_at_point.force_N = {1.0, 0.5, 0.0};
  const double s = patch_friction_scale(sq);
  StabilityProblem hand = p;
  for (PointContact& c : hand.contacts) {
    c.patch = -1;
    c.friction_point_m = s * c.position_m;  // centroid at the origin
  }
  const double on = margin_of(p, patch_settings());
  EXPECT_NEAR(margin_of(hand, paper_stability()), on, 1e-9 * on);
  EXPECT_LT(on, margin_of(p, paper_stability()));
  StabilityProblem centre = p;
  for (PointContact& c : centre.contacts) c.friction_point_m = Eigen::Vector3d::Zero();
  centre.wrench_at_point.force_N.setZero();
  EXPECT_NEAR(margin_of(centre, paper_stability()), 0.0, 1e-9);
}

// The 0.17 x 0.40 m strip (patch 0, corners 0-3) with a grasp pad above as a second patch
// (corners 4-7 in Z order, one limit group of 20 N).
StabilityProblem strip_and_pad() {
  StabilityProblem p =
      patch_problem({{0, 0}, {0.17, 0}, {0.17, 0.4}, {0, 0.4}}, 0.6, 1.2, {0.08, 0.25}, 0.004);
  for (int k = 0; k < 4; ++k) {
    PointContact c = contact({0.05 + 0.016 * (k & 1), 0.1 + 0.036 * (k >> 1), 0.008}, {0, 0, -1},
                             0.8, 20.0);
    c.limit_group = 0;
    c.patch = 1;
    p.contacts.push_back(c);
  }
  return p;
}

// strip_and_pad() under a push with a twist at a point on the pad's level, held with margin.
StabilityProblem loaded_strip_and_pad() {
  StabilityProblem p = strip_and_pad();
  p.wrench_at_point.force_N = {1.5, -1.0, -3.0};
  p.wrench_at_point.torque_Nm = {0.0, 0.0, 0.25};
  p.point_m = {0.1, 0.3, 0.008};
  return p;
}

// Eq. 2b for a strip_and_pad() distribution at `scale`, each force's normal part at its contact
// and its tangential part at friction_points[i]; pyramids (the cone, to 1e-9) and the pad's 20 N.
void expect_balanced(const StabilityProblem& p, const std::vector<Eigen::Vector3d>& forces,
                     double scale, const std::vector<Eigen::Vector3d>& friction_points,
                     double tolerance) {
  ASSERT_EQ(forces.size(), p.contacts.size());
  Eigen::Vector3d force = p.mass_kg * p.gravity_mps2 + scale * p.wrench_at_point.force_N;
  Eigen::Vector3d torque = scale * (p.wrench_at_point.torque_Nm +
                                    (p.point_m - p.com_m).cross(p.wrench_at_point.force_N));
  double grip = 0.0;
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d fn = forces[i].dot(c.normal) * c.normal;
    force += forces[i];
    torque += (c.position_m - p.com_m).cross(fn) +
              (friction_points[i] - p.com_m).cross(forces[i] - fn);
    EXPECT_GE(forces[i].dot(c.normal), -1e-9);
    EXPECT_LE((forces[i] - fn).norm(), c.mu * forces[i].dot(c.normal) + 1e-9);
    if (i >= 4) grip += forces[i].dot(c.normal);
  }
  EXPECT_LE(grip, 20.0 + 1e-9);
  EXPECT_LT(force.norm(), tolerance);
  EXPECT_LT(torque.norm(), tolerance);
}

TEST(StabilityPatchFriction, MinNormForcesBalanceWithTheFrictionPoints) {
  const StabilityProblem p = loaded_strip_and_pad();
  StabilityQuery q;
  q.want_forces = q.want_margin = q.want_margin_forces = true;
  const StabilitySettings settings = patch_settings();
  const StabilityResult r = check_stability(p, settings, q);
  ASSERT_TRUE(r.stable());
  // Recompute each patch's friction points by hand and check Eq. 2b with them.
  auto points = [&](int first, int count) {
    std::vector<Eigen::Vector2d> uv;
    for (int i = first; i < first + count; ++i) uv.push_back(p.contacts[i].position_m.head<2>());
    Eigen::Vector2d c;
    const double s = patch_friction_scale(uv, &c);
    std::vector<Eigen::Vector3d> out;
    for (int i = first; i < first + count; ++i) {
      const Eigen::Vector3d c3(c.x(), c.y(), p.contacts[i].position_m.z());
      out.push_back(c3 + s * (p.contacts[i].position_m - c3));
    }
    return out;
  };
  std::vector<Eigen::Vector3d> fp = points(0, 4);
  for (const Eigen::Vector3d& v : points(4, 4)) fp.push_back(v);
  expect_balanced(p, r.forces, 1.0, fp, 1e-8);
  ASSERT_TRUE(std::isfinite(r.margin));
  expect_balanced(p, r.margin_forces, r.margin, fp, 1e-8);
  // The corner model's forces do not balance with these arms (the check above can fail): the
  // friction moments differ by sum (p_f - r) x f_t, which carries the twist here.
  const StabilityResult corner = check_stability(p, paper_stability(), q);
  ASSERT_TRUE(corner.stable());
  EXPECT_GE(corner.margin, r.margin - 1e-9);
  Eigen::Vector3d moved = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < corner.forces.size(); ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d ft = corner.forces[i] - corner.forces[i].dot(c.normal) * c.normal;
    moved += (fp[i] - c.position_m).cross(ft);
  }
  EXPECT_GT(moved.norm(), 1e-3);
}

TEST(StabilityPatchFriction, PatchMembersMustShareTheNormal) {
  StabilityProblem p = patch_problem({{0, 0}, {0.1, 0}, {0.1, 0.1}}, 0.5, 1.0, {0.05, 0.03}, 0.0);
  p.contacts[2].normal = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  try {
    (void)check_stability(p, patch_settings());
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contacts[2].patch"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)check_stability(p, paper_stability()));  // the corner model ignores patches
  p.contacts[0].patch = -2;
  EXPECT_THROW((void)check_stability(p, paper_stability()), std::invalid_argument);
  // A non-finite friction point is a numerical failure, not a throw.
  StabilityProblem q = patch_problem({{0, 0}, {0.1, 0}, {0.1, 0.1}}, 0.5, 1.0, {0.05, 0.03}, 0.0);
  q.contacts[1].friction_point_m = Eigen::Vector3d(0.0, std::nan(""), 0.0);
  EXPECT_EQ(check_stability(q, paper_stability()).status, StabilityStatus::numerical_failure);
}

// ---------------------------------------------------------------------------------------------
// Twist model (issue 10): StabilitySettings::friction_model == twist keeps the corner
// model's columns and bounds each patch's twisting moment about its centroid c by
// sum_i mu s |r_i - c| N_i.

StabilitySettings twist_settings() {
  StabilitySettings s;
  s.friction_model = FrictionModel::twist;
  return s;
}

// The twisting moment about c of a patch's forces, and its bound (forces in the problem frame).
struct TwistCheck {
  double moment_Nm = 0.0;
  double bound_Nm = 0.0;
};
TwistCheck twist_of(const StabilityProblem& p, const std::vector<Eigen::Vector3d>& forces,
                    int first, int count) {
  std::vector<Eigen::Vector2d> uv;
  for (int i = first; i < first + count; ++i) uv.push_back(p.contacts[i].position_m.head<2>());
  Eigen::Vector2d c2;
  const double s = patch_friction_scale(uv, &c2);
  TwistCheck t;
  for (int i = first; i < first + count; ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d arm = c.position_m - Eigen::Vector3d(c2.x(), c2.y(), c.position_m.z());
    t.moment_Nm += arm.cross(forces[i]).dot(c.normal);
    t.bound_Nm += c.mu * s * arm.norm() * forces[i].dot(c.normal);
  }
  return t;
}

TEST(StabilityTwistModel, PureTorsionAsAUniformPatch) {
  // The bound mu N s R_corner = mu N r_mean, below the corner model's mu N R_corner (the
  // square's corner tangents are pyramid edges at k = 8: exact).
  TwistedSquare square;
  const double a = square.a, mu = square.mu, N = square.N;
  StabilityProblem& p = square.p;
  const std::vector<Eigen::Vector2d>& sq = square.sq;
  const double bound = mu * N * patch_friction_scale(sq) * std::sqrt(2.0) * a;
  EXPECT_NEAR(margin_of(p, twist_settings()), bound, 1e-9 * bound);
  Eigen::Vector2d grid_c;
  const double r_mean = grid_mean_distance(sq, &grid_c);
  EXPECT_NEAR(margin_of(p, twist_settings()), mu * N * r_mean, 0.02 * mu * N * r_mean);
  EXPECT_NEAR(margin_of(p, paper_stability()), mu * N * std::sqrt(2.0) * a, 1e-9);
  // The verdict follows: 1.0 N m holds under the corner model only, 0.7 N m under both.
  EXPECT_TRUE(check_stability(p, paper_stability()).stable());
  EXPECT_FALSE(check_stability(p, twist_settings()).stable());
  p.wrench_at_point.torque_Nm.z() = 0.7;
  EXPECT_TRUE(check_stability(p, twist_settings()).stable());
  // The other way round too.
  p.wrench_at_point.torque_Nm.z() = -1.0;
  EXPECT_NEAR(margin_of(p, twist_settings()), bound, 1e-9 * bound);
}

TEST(StabilityTwistModel, SlidingAndTippingAsTheCornerModel) {
  const std::vector<Eigen::Vector2d> sq = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  StabilityProblem slide = patch_problem(sq, 0.5, 2.0, {0.0, 0.0}, 0.05);
  slide.wrench_at_point.force_N = {4.0, 1.0, 0.0};
  EXPECT_NEAR(margin_of(slide, twist_settings()), margin_of(slide, paper_stability()), 1e-9);
  StabilityProblem tip = patch_problem(sq, 2.0, 2.0, {0.0, 0.0}, 0.05);
  tip.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  tip.point_m = {0.0, 0.0, 0.3};
  EXPECT_NEAR(margin_of(tip, twist_settings()), 2.0 * kG * 0.1 / 0.3, 1e-6);
  // The patch model's off-centre case (TranslationAndTippingMarginsUnchanged): the pressure
  // centre is 0.106 m from the strip's centroid, the push along y through it twists about the
  // centroid by 0.035 F, within mu N s R (0.113 m x mu N): the corner model's margin, where the
  // patch model's is lower.
  StabilityProblem strip = patch_problem({{0, 0}, {0.17, 0}, {0.17, 0.4}, {0, 0.4}}, 0.6, 1.5,
                                         {0.05, 0.3}, 0.004);
  strip.wrench_at_point.force_N = {0.0, -3.0, -2.0};
  const double corner = margin_of(strip, paper_stability());
  EXPECT_NEAR(margin_of(strip, twist_settings()), corner, 1e-9 * corner);
  EXPECT_LT(margin_of(strip, patch_settings()), corner);
  // Pushed along x instead, through the same point: 0.1 F about the centroid, still within.
  strip.wrench_at_point.force_N = {3.0, 0.0, -2.0};
  EXPECT_NEAR(margin_of(strip, twist_settings()), margin_of(strip, paper_stability()),
              1e-9 * corner);
  // A pressure centre farther out than s R: sliding through it twists past the bound, lower.
  StabilityProblem far = strip;
  far.com_m = {0.01, 0.39, 0.004};
  far.point_m = far.com_m;
  EXPECT_LT(margin_of(far, twist_settings()), margin_of(far, paper_stability()) * (1.0 - 1e-3));
}

TEST(StabilityTwistModel, NestedInTheCornerModelAndItsForcesKeepTheBound) {
  // Random loads on a strip and a grasp pad above it (a second patch, one limit group): the
  // twist model's margin never exceeds the corner model's; its min-norm, margin and interior
  // distributions balance Eq. 2b at the corners and keep every patch's twist within its bound.
  std::mt19937_64 rng(20261224);
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  StabilityProblem p = strip_and_pad();
  StabilityWorkspace ws(8, 8);
  StabilityQuery q;
  q.want_forces = q.want_margin = q.want_margin_forces = q.want_interior_forces = true;
  int stable = 0, lower = 0;
  for (int trial = 0; trial < 300; ++trial) {
    p.wrench_at_point.force_N = {uniform(-4, 4), uniform(-4, 4), uniform(-6, 2)};
    p.wrench_at_point.torque_Nm = {0.0, 0.0, uniform(-1.0, 1.0)};
    p.point_m = {uniform(0, 0.17), uniform(0, 0.4), 0.008};
    const StabilityResult corner = check_stability(p, paper_stability(), ws, q);
    const StabilityResult twist = check_stability(p, twist_settings(), ws, q);
    ASSERT_NE(twist.status, StabilityStatus::numerical_failure) << trial;
    ASSERT_LE(twist.margin, corner.margin * (1.0 + 1e-9) + 1e-12) << trial;
    if (twist.stable()) ASSERT_TRUE(corner.stable()) << trial;
    if (std::abs(twist.margin - 1.0) > 1e-6)
      ASSERT_EQ(twist.stable(), twist.margin > 1.0) << trial << " margin " << twist.margin;
    lower += twist.margin < corner.margin * (1.0 - 1e-6);
    auto check = [&](const std::vector<Eigen::Vector3d>& forces, double scale) {
      ASSERT_EQ(forces.size(), p.contacts.size());
      Eigen::Vector3d force = p.mass_kg * p.gravity_mps2 + scale * p.wrench_at_point.force_N;
      Eigen::Vector3d torque = scale * (p.wrench_at_point.torque_Nm +
                                        (p.point_m - p.com_m).cross(p.wrench_at_point.force_N));
      for (std::size_t i = 0; i < forces.size(); ++i) {
        force += forces[i];
        torque += (p.contacts[i].position_m - p.com_m).cross(forces[i]);
      }
      EXPECT_LT(force.norm(), 1e-7);
      EXPECT_LT(torque.norm(), 1e-7);
      for (int first : {0, 4}) {
        const TwistCheck t = twist_of(p, forces, first, 4);
        EXPECT_LE(std::abs(t.moment_Nm), t.bound_Nm + 1e-7)
            << "trial " << trial << " patch " << first;
      }
    };
    if (!twist.stable()) continue;
    ++stable;
    check(twist.forces, 1.0);
    ASSERT_FALSE(twist.interior_forces.empty());
    check(twist.interior_forces, 1.0);
    if (std::isfinite(twist.margin)) check(twist.margin_forces, twist.margin);
  }
  EXPECT_GE(stable, 50);
  EXPECT_GE(lower, 30);
}

TEST(StabilityTwistModel, AFrictionlessPatchHasNothingToBound) {
  // (Without patches: WithoutPatchesTwistAndPressureAreTheCornerModel below.) Members must
  // share their normal.
  StabilityProblem smooth =
      patch_problem({{0, 0}, {0.1, 0}, {0.1, 0.1}}, 0.0, 1.0, {0.05, 0.03}, 0.0);
  smooth.wrench_at_point.force_N = {0.0, 0.0, -1.0};
  EXPECT_EQ(margin_of(smooth, twist_settings()), margin_of(smooth, paper_stability()));
  smooth.contacts[2].normal = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  EXPECT_THROW((void)check_stability(smooth, twist_settings()), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Pressure model (issue 10, the default): StabilitySettings::friction_model == pressure scales each
// patch's friction points about its pressure centre P (p_f = P + s (r - P)), P taken from the
// margin LP's optimum and iterated.

StabilitySettings pressure_settings() {
  StabilitySettings s;
  s.friction_model = FrictionModel::pressure;
  return s;
}

TEST(StabilityPressureModel, CentredLoadsAsThePatchModel) {
  // Pure torsion of the centred square: P is the centroid, so mu N r_mean as the patch model.
  TwistedSquare square;
  const double patch = margin_of(square.p, patch_settings());
  EXPECT_NEAR(margin_of(square.p, pressure_settings()), patch, 1e-9 * patch);
  EXPECT_LT(patch, 0.6 * margin_of(square.p, paper_stability()));
  // Tipping about the far edge: the normal forces' arms are the corner model's.
  StabilityProblem tip = patch_problem(square.sq, 2.0, 2.0, {0.0, 0.0}, 0.05);
  tip.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  tip.point_m = {0.0, 0.0, 0.3};
  EXPECT_NEAR(margin_of(tip, pressure_settings()), 2.0 * kG * 0.1 / 0.3, 1e-6);
}

TEST(StabilityPressureModel, APushThroughThePressureCentreSlidesAtTheCornerMargin) {
  // The off-centre strip where the patch model slides early (its friction resultant sits at
  // c + s (P - c)), with the pressure centre 0.106 m and 0.205 m from the centroid: friction
  // scaled about P itself has its resultant at P.
  StabilityProblem strip = patch_problem({{0, 0}, {0.17, 0}, {0.17, 0.4}, {0, 0.4}}, 0.6, 1.5,
                                         {0.05, 0.3}, 0.004);
  strip.wrench_at_point.force_N = {0.0, -3.0, -2.0};
  for (const Eigen::Vector3d com : {Eigen::Vector3d(0.05, 0.3, 0.004),
                                    Eigen::Vector3d(0.01, 0.39, 0.004)}) {
    strip.com_m = com;
    strip.point_m = com;
    const double corner = margin_of(strip, paper_stability());
    EXPECT_NEAR(margin_of(strip, pressure_settings()), corner, 1e-6 * corner) << com.transpose();
    EXPECT_LT(margin_of(strip, patch_settings()), corner * (1.0 - 1e-3)) << com.transpose();
  }
}

TEST(StabilityPressureModel, TwistingAboutAnOffCentrePressureCentre) {
  // The strip pressed near one end (COM there) under a pure twist: resisted about P, less than
  // the corner model's far-corner friction allows, and more than nothing.
  StabilityProblem strip = patch_problem({{0, 0}, {0.17, 0}, {0.17, 0.4}, {0, 0.4}}, 0.6, 1.5,
                                         {0.085, 0.33}, 0.0);
  strip.wrench_at_point.torque_Nm = {0.0, 0.0, 1.0};
  const double corner = margin_of(strip, paper_stability());
  const double pressure = margin_of(strip, pressure_settings());
  EXPECT_LT(pressure, 0.8 * corner);
  EXPECT_GT(pressure, 0.2 * corner);
}

TEST(StabilityPressureModel, TwistsAsTheUniformlyPressedPartAroundThePressureCentre) {
  // The square's weight pressed off its centre (COM in the patch plane, so P is the COM's
  // projection whatever the distribution) under a pure twist: the friction points are
  // P + s_P (r - P), s_P the mean distance from P of the part of the square symmetric about P
  // (a 0.08 x 0.2 m rectangle for P at x = 0.06; the 0.2 m edge itself, a line of mean distance
  // 0.05 m, for P on it) over the corners' mean distance from P. The same margin as the corner
  // model with those points given, and below the patch model's scale about P.
  TwistedSquare square;
  const std::pair<double, double> cases[] = {{0.06, rectangle_mean_distance(0.04, 0.1)},
                                             {0.1, 0.05}};
  for (const auto& [x, part_mean] : cases) {
    StabilityProblem p = square.p;
    p.com_m.x() = x;
    p.point_m = p.com_m;
    const Eigen::Vector3d P(x, 0.0, 0.0);
    double corner_mean = 0.0;
    for (const PointContact& c : p.contacts) corner_mean += (c.position_m - P).norm() / 4.0;
    StabilityProblem given = p;
    for (PointContact& c : given.contacts)
      c.friction_point_m = P + part_mean / corner_mean * (c.position_m - P);
    const double pressure = margin_of(p, pressure_settings());
    EXPECT_NEAR(pressure, margin_of(given, paper_stability()), 1e-9 * pressure) << x;
    EXPECT_LT(pressure, margin_of(p, patch_settings())) << x;
  }
}

TEST(StabilityPressureModel, GravityAloneTakesItsCentresFromTheWeight) {
  // A grasp's two 36 x 16 mm pads (20 N each, mu 0.5) holding a 0.25 kg board 0.26 m from its
  // centre of mass, tilted about 40 degrees (gravity in the board's frame as on one of the stool's
  // carries): the corner model holds it by twisting friction at the pads' far corners, the
  // pressure model does not. Without an operation the pressure centres come from the weight
  // scaled, so gravity alone has the verdict of the same weight given as the operation.
  StabilityProblem g;
  g.mass_kg = 0.25;
  g.gravity_mps2 = kG * Eigen::Vector3d(0.0918, 0.6417, -0.7615).normalized();
  int group = 0;
  for (const double z : {0.005, -0.005}) {
    for (const double x : {0.212, 0.248})
      for (const double y : {0.117, 0.133}) {
        PointContact c = contact({x, y, z}, {0.0, 0.0, z > 0.0 ? -1.0 : 1.0}, 0.5, 20.0);
        c.limit_group = group;
        c.patch = group;
        g.contacts.push_back(c);
      }
    ++group;
  }
  EXPECT_TRUE(check_stability(g, paper_stability()).stable());
  StabilityProblem w = g;  // the weight as the operation, no gravity of its own
  w.gravity_mps2.setZero();
  w.wrench_at_point.force_N = g.mass_kg * g.gravity_mps2;
  w.point_m = w.com_m;
  const double weight_margin = margin_of(w, pressure_settings());
  EXPECT_LT(weight_margin, 1.0);
  EXPECT_FALSE(check_stability(w, pressure_settings()).stable());
  EXPECT_FALSE(check_stability(g, pressure_settings()).stable());
  StabilityQuery no_residual;
  no_residual.want_residual = false;
  EXPECT_FALSE(check_stability(g, pressure_settings(), no_residual).stable());
  // Lighter, the same board is held both ways (the verdicts agree there too).
  g.mass_kg = w.mass_kg = 0.25 * 0.5 * weight_margin;
  w.wrench_at_point.force_N = w.mass_kg * g.gravity_mps2;
  EXPECT_TRUE(check_stability(w, pressure_settings()).stable());
  EXPECT_TRUE(check_stability(g, pressure_settings()).stable());
}

TEST(StabilityPressureModel, MarginForcesBalanceAboutTheirOwnPressureCentres) {
  // At the fixed point, the friction points are P + s (r - P) with P the centre of the margin
  // distribution's own normal forces, patch by patch: recompute them from the result and check
  // Eq. 2b at the margin with them (a mis-set point or an unsettled iteration fails this).
  // (The push 0.1 m nearer the strip's pad end than loaded_strip_and_pad()'s: there the
  // centres approach their fixed point too slowly to settle within kPressureIterations, and the
  // check takes the iteration with the smallest margin instead.)
  StabilityProblem p = loaded_strip_and_pad();
  p.point_m.y() = 0.2;
  StabilityQuery q;
  q.want_margin = q.want_margin_forces = q.want_forces = true;
  const StabilityResult r = check_stability(p, pressure_settings(), q);
  ASSERT_TRUE(r.stable());
  ASSERT_TRUE(std::isfinite(r.margin));
  ASSERT_EQ(r.margin_forces.size(), p.contacts.size());
  std::vector<Eigen::Vector3d> fp(p.contacts.size());
  for (int first : {0, 4}) {
    std::vector<Eigen::Vector2d> uv;
    double total = 0.0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i = first; i < first + 4; ++i) {
      const PointContact& c = p.contacts[static_cast<std::size_t>(i)];
      uv.push_back(c.position_m.head<2>());
      const double n = r.margin_forces[static_cast<std::size_t>(i)].dot(c.normal);
      total += n;
      centre += n * c.position_m;
    }
    ASSERT_GT(total, 0.0);
    centre /= total;
    // s_P: the part of the (axis-aligned) rectangle symmetric about P, a rectangle of half
    // sizes hx, hy centred there (a segment when one is 0), against the corners' mean distance
    // from P.
    Eigen::Vector2d lo = uv[0], hi = uv[0];
    double corner_mean = 0.0;
    for (const Eigen::Vector2d& v : uv) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
      corner_mean += (v - centre.head<2>()).norm() / 4.0;
    }
    const double hx = std::min(centre.x() - lo.x(), hi.x() - centre.x());
    const double hy = std::min(centre.y() - lo.y(), hi.y() - centre.y());
    const double part_mean =
        std::min(hx, hy) > 0.0 ? rectangle_mean_distance(hx, hy) : 0.5 * std::max(hx, hy);
    const double s = part_mean / corner_mean;
    for (int i = first; i < first + 4; ++i)
      fp[static_cast<std::size_t>(i)] =
          centre + s * (p.contacts[static_cast<std::size_t>(i)].position_m - centre);
  }
  expect_balanced(p, r.margin_forces, r.margin, fp, 1e-7);
  // Not the patch model's margin (P is not the centroid here), nor the corner model's.
  EXPECT_GT(std::abs(r.margin - margin_of(p, patch_settings())), 1e-6);
  EXPECT_LE(r.margin, margin_of(p, paper_stability()) + 1e-9);
}

TEST(StabilityPressureModel, WithoutPatchesTwistAndPressureAreTheCornerModel) {
  const StabilityProblem p = pushed_box();
  StabilityQuery q;
  q.want_forces = q.want_margin = q.want_margin_forces = true;
  const StabilityResult plain = check_stability(p, paper_stability(), q);
  for (const StabilitySettings& settings : {twist_settings(), pressure_settings()}) {
    const StabilityResult r = check_stability(p, settings, q);
    EXPECT_EQ(r.status, plain.status);
    EXPECT_EQ(r.margin, plain.margin);  // bit for bit: no twist rows, no friction points
    ASSERT_EQ(r.forces.size(), plain.forces.size());
    for (std::size_t i = 0; i < plain.forces.size(); ++i) EXPECT_EQ(r.forces[i], plain.forces[i]);
  }
  // No operation and no force limit: any weight or none is held, no centres to take; gravity
  // alone as the corner model holds it.
  TwistedSquare square;
  square.p.wrench_at_point.torque_Nm.setZero();
  EXPECT_TRUE(check_stability(square.p, pressure_settings()).stable());
  EXPECT_EQ(margin_of(square.p, pressure_settings()), std::numeric_limits<double>::infinity());
}

// A level rest (StabilityQuery::want_residual = false): the COM's projection in the contacts'
// convex hull. Random rests in random frames, the COM anywhere from deep inside to far outside
// and onto the hull's edges: the verdict without a solve is the solver's every time.
TEST(StabilityLevelRest, VerdictWithoutASolveIsTheSolvers) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StabilityWorkspace ws;
  StabilityQuery no_residual;
  no_residual.want_residual = false;
  int decided_stable = 0, decided_unstable = 0, by_solver = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const Eigen::Vector3d up = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
    const Eigen::Vector3d origin(u(rng), u(rng), u(rng));
    StabilityProblem p;
    p.mass_kg = 0.1 + 5.0 * (u(rng) + 1.0);
    p.gravity_mps2 = -kG * up;
    const int n = 3 + static_cast<int>(rng() % 14);
    for (int i = 0; i < n; ++i)
      p.contacts.push_back(contact(origin + 0.3 * (u(rng) * e1 + u(rng) * e2), up, 0.5 * (u(rng) + 1.0)));
    // The COM above a random point, an edge's point or a contact (on or near the boundary).
    const PointContact& a = p.contacts[rng() % n];
    const PointContact& b = p.contacts[rng() % n];
    Eigen::Vector3d foot = origin + 0.4 * (u(rng) * e1 + u(rng) * e2);
    if (trial % 3 == 1) foot = a.position_m + 0.5 * (u(rng) + 1.0) * (b.position_m - a.position_m);
    if (trial % 3 == 2) foot = a.position_m + 1e-7 * (u(rng) * e1 + u(rng) * e2);
    p.com_m = foot + 0.3 * (u(rng) + 1.0) * up;
    const StabilityResult solved = check_stability(p, paper_stability(), ws);
    const StabilityResult r = check_stability(p, paper_stability(), ws, no_residual);
    ASSERT_NE(solved.status, StabilityStatus::numerical_failure) << trial;
    ASSERT_EQ(r.status, solved.status) << "trial " << trial;
    if (std::isnan(r.residual_N)) {
      EXPECT_FALSE(r.stable());
      ++decided_unstable;
    } else if (r.residual_N == 0.0 && solved.residual_N != 0.0) {
      ++decided_stable;
    } else {
      EXPECT_EQ(r.residual_N, solved.residual_N) << trial;  // the solver decided
      ++by_solver;
    }
  }
  // Each way of deciding happens (the counts are fixed by the seed).
  EXPECT_GT(decided_stable, 1000);
  EXPECT_GT(decided_unstable, 1000);
  EXPECT_GT(by_solver, 100);
}

TEST(StabilityLevelRest, AnythingElseIsSolved) {
  StabilityQuery no_residual;
  no_residual.want_residual = false;
  const auto same = [&](const StabilityProblem& p, const StabilitySettings& settings = {}) {
    const StabilityResult solved = check_stability(p, settings);
    const StabilityResult r = check_stability(p, settings, no_residual);
    EXPECT_EQ(r.status, solved.status);
    EXPECT_EQ(r.residual_N, solved.residual_N);  // bit for bit: the same solve
  };
  // The COM beyond the footprint, level: decided without a solve (the baseline).
  StabilityProblem off = box_on_table(2.0, 0.5);
  off.com_m.x() = 0.15;
  EXPECT_FALSE(check_stability(off, paper_stability(), no_residual).stable());
  EXPECT_TRUE(std::isnan(check_stability(off, paper_stability(), no_residual).residual_N));
  // ...but an operation, a bounded contact, a tilted normal, a step in height, or forces asked
  // for: solved.
  StabilityProblem pushed = off;
  pushed.wrench_at_point.force_N = {0.0, 0.0, -1.0};
  same(pushed);
  StabilityProblem bounded = off;
  bounded.contacts[0].max_normal_force_N = 100.0;
  same(bounded);
  StabilityProblem tilted = off;
  tilted.contacts[1].normal = Eigen::Vector3d(0.01, 0.0, 1.0).normalized();
  same(tilted);
  StabilityProblem stepped = off;
  stepped.contacts[2].position_m.z() = 0.01;
  same(stepped);
  // A box leaning on a wall: the wall's friction holds what the floor alone cannot.
  StabilityProblem leaning = off;
  leaning.contacts.push_back(contact({0.2, 0.0, 0.1}, {-1, 0, 0}, 0.5));
  same(leaning);
  StabilityQuery forces = no_residual;
  forces.want_forces = true;
  EXPECT_FALSE(std::isnan(check_stability(off, paper_stability(), forces).residual_N));
}

}  // namespace
}  // namespace holdfast
