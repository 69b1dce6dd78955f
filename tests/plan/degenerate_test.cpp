// Degenerate physics for the stability check (issue 9; the table is docs/degenerate-inputs.md):
// zero-area and collinear contact regions, mu = 0, coincident and opposite normals, zero and
// enormous wrenches, a massless object, huge friction, numbers that overflow, NaN/inf in files.
// Each case has a hand-derived verdict (and margin), checked through the library and through
// `holdfast check-stability` (exit code and output) on the files in tests/data/degenerate/.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/program.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/stability.hpp"
#include "plan/stability_fixtures.hpp"

namespace holdfast {
namespace {

constexpr double kG = 9.81;
const std::filesystem::path kData = std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "degenerate";

using test::box_on_table;
using test::contact;

StabilityResult check(const StabilityProblem& p) {
  return check_stability(p, StabilitySettings{}, StabilityQuery{true, true});
}

// The min-norm distribution of a stable result is in equilibrium (Eq. 2b), relative to `load`.
void expect_equilibrium(const StabilityProblem& p, const StabilityResult& r, double load) {
  ASSERT_EQ(r.forces.size(), p.contacts.size());
  Eigen::Vector3d force = p.mass_kg * p.gravity_mps2 + p.wrench_at_point.force_N;
  Eigen::Vector3d torque =
      p.wrench_at_point.torque_Nm + (p.point_m - p.com_m).cross(p.wrench_at_point.force_N);
  for (std::size_t i = 0; i < p.contacts.size(); ++i) {
    EXPECT_TRUE(r.forces[i].allFinite()) << "contact " << i;
    EXPECT_GE(r.forces[i].dot(p.contacts[i].normal), -1e-9 * load) << "contact " << i;
    force += r.forces[i];
    torque += (p.contacts[i].position_m - p.com_m).cross(r.forces[i]);
  }
  EXPECT_LT(force.norm(), 1e-9 * load);
  EXPECT_LT(torque.norm(), 1e-9 * load);
}

// --- contact geometry -------------------------------------------------------------------------

TEST(DegenerateStability, ZeroAreaRegionHoldsForcesButNoTwist) {
  // Three contacts at one point below the COM: gravity is held, a torque about the normal is
  // not (point contacts have no torsional friction), nor a COM off the point.
  StabilityProblem p;
  p.mass_kg = 1.0;
  p.com_m = {0.0, 0.0, 0.1};
  for (int i = 0; i < 3; ++i) p.contacts.push_back(contact({0, 0, 0}, {0, 0, 1}, 0.5));
  p.point_m = p.com_m;
  StabilityResult r = check(p);
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0);
  expect_equilibrium(p, r, kG);
  p.wrench_at_point.torque_Nm = {0.0, 0.0, 0.01};
  r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_EQ(r.margin, 0.0);
  p.wrench_at_point.torque_Nm.setZero();
  p.com_m.x() = 1e-3;
  EXPECT_EQ(check(p).status, StabilityStatus::unstable);
}

TEST(DegenerateStability, CollinearRegionTipsAboutItsLine) {
  // Three contacts on the x axis: gravity over the line is held; a push along the line is held
  // up to friction (mu m g = 4.905 N, a pyramid edge lies along x); any push across it tips.
  StabilityProblem p;
  p.mass_kg = 1.0;
  p.com_m = {0.0, 0.0, 0.05};
  for (double x : {-0.1, 0.0, 0.1}) p.contacts.push_back(contact({x, 0, 0}, {0, 0, 1}, 0.5));
  p.point_m = p.com_m;
  p.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  StabilityResult r = check(p);
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_NEAR(r.margin, 0.5 * kG, 1e-9);
  expect_equilibrium(p, r, kG);
  p.wrench_at_point.force_N = {0.0, 0.01, 0.0};
  r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_EQ(r.margin, 0.0);
}

TEST(DegenerateStability, CoincidentNormalsShareTheLoad) {
  // Each contact given twice: same verdict and margin as given once.
  StabilityProblem once;
  once.mass_kg = 1.0;
  once.com_m = {0.0, 0.0, 0.05};
  for (double x : {-0.1, 0.1}) once.contacts.push_back(contact({x, 0, 0}, {0, 0, 1}, 0.5));
  once.point_m = once.com_m;
  once.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  StabilityProblem twice = once;
  twice.contacts.clear();
  for (const PointContact& c : once.contacts) {
    twice.contacts.push_back(c);
    twice.contacts.push_back(c);
  }
  const StabilityResult a = check(once);
  const StabilityResult b = check(twice);
  ASSERT_EQ(a.status, StabilityStatus::stable);
  ASSERT_EQ(b.status, StabilityStatus::stable);
  EXPECT_NEAR(a.margin, 0.5 * kG, 1e-9);
  EXPECT_NEAR(b.margin, a.margin, 1e-9);
  expect_equilibrium(twice, b, kG);
  // The least-norm split gives both copies of a contact the same force.
  EXPECT_NEAR((b.forces[0] - b.forces[1]).norm(), 0.0, 1e-9);
}

TEST(DegenerateStability, OppositeNormalsPinchHoldASmallTangentialLoad) {
  // Two pads squeezing along x (mu 0.5, at most 20 N each; a pyramid edge lies along z):
  // friction holds at most 2 * 0.5 * 20 = 20 N along z. Weight 4.905 N plus 5 N: held with
  // margin (20 - 4.905) / 5; 30 N: not held.
  StabilityProblem p;
  p.mass_kg = 0.5;
  p.contacts.push_back(contact({0.05, 0, 0}, {-1, 0, 0}, 0.5, 20.0));
  p.contacts.push_back(contact({-0.05, 0, 0}, {1, 0, 0}, 0.5, 20.0));
  p.wrench_at_point.force_N = {0.0, 0.0, -5.0};
  StabilityResult r = check(p);
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_NEAR(r.margin, (20.0 - 0.5 * kG) / 5.0, 1e-9);
  expect_equilibrium(p, r, 10.0);
  p.wrench_at_point.force_N = {0.0, 0.0, -30.0};
  r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_NEAR(r.margin, (20.0 - 0.5 * kG) / 30.0, 1e-9);
  // Frictionless pads hold nothing along z.
  p = StabilityProblem{};
  p.mass_kg = 0.5;
  p.contacts.push_back(contact({0.05, 0, 0}, {-1, 0, 0}, 0.0, 20.0));
  p.contacts.push_back(contact({-0.05, 0, 0}, {1, 0, 0}, 0.0, 20.0));
  EXPECT_EQ(check(p).status, StabilityStatus::unstable);
}

// --- friction ---------------------------------------------------------------------------------

TEST(DegenerateStability, FrictionlessTableSlidesUnderAnyHorizontalPush) {
  StabilityProblem p = box_on_table(1.0, 0.0);
  p.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  StabilityResult r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_EQ(r.margin, 0.0);
  EXPECT_FALSE(std::signbit(r.margin));  // never -0 (printed as "-0.0")
  p.wrench_at_point.force_N = {0.0, 0.0, -100.0};  // straight down: held, at any scale
  r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0);
}

TEST(DegenerateStability, HugeFrictionIsCappedConservatively) {
  // mu = 1e10 and 1e300 used to make even a box at rest "unstable" (the pyramid edges were
  // nearly tangent). The pyramid is built with mu capped at 1e4: a 5 N push is held up to the
  // tipping limit, margin 19.62 / 5, whatever the (huge) mu.
  for (double mu : {10.0, 1e4, 1e10, 1e300}) {
    StabilityProblem p = box_on_table(1.0, mu);
    StabilityResult r = check(p);
    EXPECT_EQ(r.status, StabilityStatus::stable) << "mu " << mu;
    p.wrench_at_point.force_N = {5.0, 0.0, 0.0};
    r = check(p);
    ASSERT_EQ(r.status, StabilityStatus::stable) << "mu " << mu;
    EXPECT_NEAR(r.margin, kG * 0.1 / 0.05 / 5.0, 1e-6) << "mu " << mu;
    expect_equilibrium(p, r, kG);
  }
  // Sideways capacity with a pure friction limit (COM on the table: no tipping): mu m g up to
  // the cap, 1e4 m g beyond it.
  StabilityProblem flat = box_on_table(1.0, 1e6);
  flat.com_m.z() = 0.0;
  flat.point_m = flat.com_m;
  flat.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  EXPECT_NEAR(check(flat).margin, 1e4 * kG, 1e-6 * 1e4 * kG);
  EXPECT_EQ(friction_pyramid_edges({0, 0, 1}, 1e10, 4)[0].norm(),
            friction_pyramid_edges({0, 0, 1}, 1e4, 4)[0].norm());
}

TEST(DegenerateStability, TinyFrictionIsFrictionless) {
  // mu below 1e-9 is taken as 0 (the pyramid faces' normals underflowed for denormal mu).
  for (double mu : {1e-300, std::numeric_limits<double>::denorm_min()}) {
    StabilityProblem p = box_on_table(1.0, mu);
    StabilityResult r = check(p);
    ASSERT_EQ(r.status, StabilityStatus::stable) << "mu " << mu;
    expect_equilibrium(p, r, kG);
    p.wrench_at_point.force_N = {1e-3, 0.0, 0.0};
    EXPECT_EQ(check(p).status, StabilityStatus::unstable) << "mu " << mu;
  }
  EXPECT_EQ(friction_pyramid_edges({0, 0, 1}, 1e-12, 8).size(), 1u);
}

// --- wrenches and mass ------------------------------------------------------------------------

TEST(DegenerateStability, ZeroWrenchOnARestingBoxHasUnboundedMargin) {
  StabilityProblem p = box_on_table(1.0, 0.5);
  const StabilityResult r = check(p);
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0);
  expect_equilibrium(p, r, kG);
  for (const Eigen::Vector3d& f : r.forces) EXPECT_NEAR(f.z(), kG / 4.0, 1e-9);
}

TEST(DegenerateStability, EnormousWrenches) {
  // 1e12 N sideways: slides, margin mu m g / 1e12 (a pyramid edge lies along x).
  StabilityProblem p = box_on_table(1.0, 0.5);
  p.wrench_at_point.force_N = {1e12, 0.0, 0.0};
  StabilityResult r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_NEAR(r.margin, 0.5 * kG / 1e12, 1e-9 * 0.5 * kG / 1e12);
  // 1e12 N into the table: held at any scale; the forces carry it.
  p.wrench_at_point.force_N = {0.0, 0.0, -1e12};
  r = check(p);
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0);
  expect_equilibrium(p, r, 1e12);
  // The verdict is decided relative to the largest load (1e-9): beside 1e12 N down, a 1e4 N
  // sideways push on a frictionless table is seen, 1e2 N is below the resolution.
  p = box_on_table(1.0, 0.0);
  p.wrench_at_point.force_N = {1e4, 0.0, -1e12};
  EXPECT_EQ(check(p).status, StabilityStatus::unstable);
  p.wrench_at_point.force_N = {1e2, 0.0, -1e12};
  EXPECT_EQ(check(p).status, StabilityStatus::stable);
  // Loads of 1e160 N and more used to overflow the solvers' squares (unstable with margin +inf,
  // or "unstable" for a push straight down); they are now scaled away.
  for (double f : {1e160, 1e200, 1e300}) {
    p = box_on_table(1.0, 0.5);
    p.wrench_at_point.force_N = {f, 0.0, 0.0};
    r = check(p);
    EXPECT_EQ(r.status, StabilityStatus::unstable) << f;
    EXPECT_NEAR(r.margin * f / (0.5 * kG), 1.0, 1e-9) << f;
    p.wrench_at_point.force_N = {0.0, 0.0, -f};
    r = check(p);
    EXPECT_EQ(r.status, StabilityStatus::stable) << f;
    EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0) << f;
  }
}

TEST(DegenerateStability, HugeLeverArmStillTips) {
  // 1 N down at x = 1e200 m: the torque rows used to be divided by an overflowed length
  // (norm() of 1e200), i.e. dropped, and this came out stable. Tipping about the edge at
  // x = 0.1: held while F (x - 0.1) <= m g 0.1, so the margin is m g 0.1 / (x - 0.1).
  for (double x : {2.0, 1e100, 1e200, 1e300}) {
    StabilityProblem p = box_on_table(1.0, 0.5);
    p.point_m = {x, 0.0, 0.0};
    p.wrench_at_point.force_N = {0.0, 0.0, -1.0};
    const StabilityResult r = check(p);
    EXPECT_EQ(r.status, StabilityStatus::unstable) << x;
    const double expected = kG * 0.1 / (x - 0.1);
    if (x < 1e9) {
      EXPECT_NEAR(r.margin / expected, 1.0, 1e-6) << x;
    } else {
      // Below the solver's relative resolution (1e-9 of the largest column): 0 or the value.
      EXPECT_GE(r.margin, 0.0) << x;
      EXPECT_LE(r.margin, 1e-9) << x;
    }
  }
  // The whole problem scaled by 1e200 (lengths): same verdict as at human size.
  StabilityProblem p = box_on_table(1.0, 0.5);
  for (PointContact& c : p.contacts) c.position_m *= 1e200;
  p.com_m *= 1e200;
  p.point_m = p.com_m;
  EXPECT_EQ(check(p).status, StabilityStatus::stable);
}

TEST(DegenerateStability, MasslessObject) {
  // No weight: nothing to resist with a zero wrench (stable, unbounded margin, zero forces);
  // a sideways push with no normal load slides (margin 0); a push into the table is held.
  StabilityProblem p = box_on_table(0.0, 0.5);
  StabilityResult r = check(p);
  ASSERT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin) && r.margin > 0);
  ASSERT_EQ(r.forces.size(), 4u);
  for (const Eigen::Vector3d& f : r.forces) EXPECT_EQ(f.norm(), 0.0);
  p.wrench_at_point.force_N = {1.0, 0.0, 0.0};
  r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::unstable);
  EXPECT_EQ(r.margin, 0.0);
  p.wrench_at_point.force_N = {1.0, 0.0, -10.0};  // inside the friction pyramid
  r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::stable);
  EXPECT_TRUE(std::isinf(r.margin));
  expect_equilibrium(p, r, 10.0);
}

TEST(DegenerateStability, OverflowingProductsAreNumericalFailures) {
  // Every number finite, their products not: mass 1e300 times gravity 1e10 used to come out
  // "stable" (residual inf); contacts 1e308 m apart overflow their differences.
  StabilityProblem p = box_on_table(1e300, 0.5);
  p.gravity_mps2 = {0.0, 0.0, -1e10};
  StabilityResult r = check(p);
  EXPECT_EQ(r.status, StabilityStatus::numerical_failure);
  EXPECT_TRUE(std::isnan(r.margin));
  EXPECT_TRUE(r.forces.empty());
  p = box_on_table(1.0, 0.5);
  p.contacts[0].position_m.x() = -1e308;
  p.com_m.x() = 1e308;
  EXPECT_EQ(check(p).status, StabilityStatus::numerical_failure);
  p = box_on_table(1.0, 0.5);
  p.point_m = {1e300, 0.0, 0.0};
  p.wrench_at_point.force_N = {0.0, 1e300, 0.0};  // lever arm times force overflows
  EXPECT_EQ(check(p).status, StabilityStatus::numerical_failure);
}

TEST(DegenerateStability, UnnormalizedNormalsOfAnySize) {
  // The library normalizes normals (the file reader insists on unit ones): 1e-300 and 1e300
  // long normals used to be rejected as zero or to lose all their generators.
  for (double length : {1e-300, 1e-10, 1e300}) {
    StabilityProblem p = box_on_table(1.0, 0.5);
    for (PointContact& c : p.contacts) c.normal = {0.0, 0.0, length};
    const StabilityResult r = check(p);
    EXPECT_EQ(r.status, StabilityStatus::stable) << length;
    EXPECT_TRUE(std::isinf(r.margin)) << length;
  }
  StabilityProblem p = box_on_table(1.0, 0.5);
  p.contacts[1].normal.setZero();
  EXPECT_THROW((void)check(p), std::invalid_argument);
}

// --- files ------------------------------------------------------------------------------------

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// InputError naming the key and containing `message`.
void expect_input_error(const std::string& text, const std::string& key,
                        const std::string& message) {
  try {
    (void)parse_stability_problem(text, "degenerate.json");
    ADD_FAILURE() << "no InputError for key " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.file(), "degenerate.json");
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(DegenerateStabilityFile, NonFiniteAndHugeNumbersAreRejectedNamingTheKey) {
  const std::string base = read_text(kData / "zero_wrench_resting_box.json");
  ASSERT_NE(base.find("\"mass_kg\": 1.0"), std::string::npos);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  expect_input_error(with("\"mass_kg\": 1.0", "\"mass_kg\": 1e300"), "mass_kg",
                     "magnitude at most 1e100, got 1e+300");
  expect_input_error(with("[-0.1, -0.1, 0.0]", "[-1e101, -0.1, 0.0]"), "contacts[0].position[0]",
                     "magnitude at most 1e100");
  expect_input_error(with("\"mu\": 0.5}", "\"mu\": NaN}"), "", "invalid JSON");
  expect_input_error(with("\"force\": [0.0, 0.0, 0.0]", "\"force\": [1e999, 0.0, 0.0]"), "",
                     "invalid JSON");
  expect_input_error(with("\"gravity\": [0.0, 0.0, -9.81]", "\"gravity\": [0.0, 0.0, \"-inf\"]"),
                     "gravity[2]", "expected a number, got \"-inf\"");
  expect_input_error(with("\"mu\": 0.5}", "\"mu\": -0.5}"), "contacts[0].mu",
                     "expected a number >= 0, got -0.5");
  expect_input_error(with("\"normal\": [0, 0, 1]", "\"normal\": [0, 0, 0]"), "contacts[0].normal",
                     "expected a unit vector");
  expect_input_error(with("\"mass_kg\": 1.0", "\"mass_kg\": -1.0"), "mass_kg", ">= 0");
  // Zero mass, zero mu, a 1e100 force are in range.
  const StabilityProblemFile f = parse_stability_problem(
      with("\"force\": [0.0, 0.0, 0.0]", "\"force\": [0.0, 0.0, -1e100]"), "degenerate.json");
  EXPECT_EQ(f.problem.wrench_at_point.force_N.z(), -1e100);
  EXPECT_EQ(check(f.problem).status, StabilityStatus::stable);
}

// --- the program ------------------------------------------------------------------------------

// The number after "KEY": in the program's one-line JSON output (NaN when absent).
double json_number(const std::string& out, const std::string& key) {
  const std::size_t at = out.find("\"" + key + "\":");
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(out.c_str() + at + key.size() + 3, nullptr);
}

struct ProgramCase {
  const char* file;
  int exit_code;
  const char* output;      // a part the output must contain
  double margin;           // expected margin (NaN: not checked)
  double tolerance;        // absolute
};

TEST(DegenerateStabilityProgram, CheckStabilityGivesTheDocumentedVerdicts) {
  if (!std::filesystem::exists(HOLDFAST_EXE)) GTEST_SKIP() << "no program at " << HOLDFAST_EXE;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<ProgramCase> cases = {
      {"mu0_horizontal_push.json", 1, "\"status\":\"unstable\"", 0.0, 0.0},
      {"zero_wrench_resting_box.json", 0, "\"margin_status\":\"unbounded\"", 1e300, 0.0},
      {"huge_push_sideways.json", 1, "\"status\":\"unstable\"", 0.5 * kG / 1e12, 1e-20},
      {"huge_push_down.json", 0, "\"margin_status\":\"unbounded\"", 1e300, 0.0},
      {"massless_zero_wrench.json", 0, "\"margin_status\":\"unbounded\"", 1e300, 0.0},
      {"massless_push_sideways.json", 1, "\"status\":\"unstable\"", 0.0, 0.0},
      {"huge_mu_push.json", 0, "\"status\":\"stable\"", kG * 0.1 / 0.05 / 5.0, 1e-6},
      {"zero_area_region.json", 1, "\"status\":\"unstable\"", 0.0, 0.0},
      {"collinear_region_push.json", 1, "\"status\":\"unstable\"", 0.0, 0.0},
      {"opposite_normals_pinch.json", 0, "\"status\":\"stable\"", (20.0 - 0.5 * kG) / 5.0, 1e-9},
      {"coincident_normals.json", 0, "\"status\":\"stable\"", 0.5 * kG, 1e-9},
      {"overflow_mass.json", 2,
       "overflow_mass.json: mass_kg: expected a number of magnitude at most 1e100, got 1e+300", nan,
       0.0},
      {"nan_mu.json", 2, "nan_mu.json:6: invalid JSON", nan, 0.0},
      {"inf_force.json", 2, "inf_force.json: invalid JSON", nan, 0.0},
  };
  for (const ProgramCase& c : cases) {
    const test::ProgramRun r =
        test::run_holdfast("check-stability '" + (kData / c.file).string() + "'");
    EXPECT_EQ(r.exit_code, c.exit_code) << c.file << ": " << r.all;
    EXPECT_TRUE(test::contains(r.all, c.output))
        << c.file << ": expected '" << c.output << "' in " << r.all;
    if (!std::isnan(c.margin)) {
      EXPECT_NEAR(json_number(r.out, "margin"), c.margin, c.tolerance) << c.file << ": " << r.out;
      EXPECT_FALSE(test::contains(r.out, "\"margin\":-")) << c.file << ": " << r.out;
    }
  }
}

}  // namespace
}  // namespace holdfast
