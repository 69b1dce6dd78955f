// The project's dense solvers on their own: NNLS (Lawson-Hanson) and the two-phase simplex.

#include "holdfast/plan/dense_lp.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace holdfast {
namespace {

// Column-major matrix from row-major initializer (easier to read in tests).
std::vector<double> colmajor(int rows, int cols, std::vector<double> row_major) {
  std::vector<double> a(static_cast<size_t>(rows) * cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) a[i + j * rows] = row_major[i * cols + j];
  return a;
}

TEST(Nnls, IdentityClipsNegativeEntries) {
  const std::vector<double> a = colmajor(3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  const std::vector<double> b = {1.0, -2.0, 3.0};
  std::vector<double> x(3);
  NnlsSolver solver(3, 3);
  const NnlsResult r = solver.solve(a.data(), 3, 3, 3, b.data(), x.data());
  EXPECT_EQ(r.status, NnlsStatus::optimal);
  EXPECT_NEAR(x[0], 1.0, 1e-15);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_NEAR(x[2], 3.0, 1e-15);
  EXPECT_NEAR(r.residual_norm, 2.0, 1e-14);
}

TEST(Nnls, NoColumnsGivesNormOfB) {
  const std::vector<double> b = {3.0, 4.0};
  NnlsSolver solver;
  const NnlsResult r = solver.solve(nullptr, 2, 2, 0, b.data(), nullptr);
  EXPECT_EQ(r.status, NnlsStatus::optimal);
  EXPECT_NEAR(r.residual_norm, 5.0, 1e-15);
}

TEST(Nnls, RandomProblemsSatisfyKkt) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  NnlsSolver solver(8, 40);
  for (int trial = 0; trial < 500; ++trial) {
    const int rows = 2 + trial % 7;
    const int cols = 1 + trial % 37;
    std::vector<double> a(static_cast<size_t>(rows) * cols), b(rows), x(cols);
    for (double& v : a) v = gauss(rng);
    for (double& v : b) v = gauss(rng);
    const NnlsResult r = solver.solve(a.data(), rows, rows, cols, b.data(), x.data());
    ASSERT_EQ(r.status, NnlsStatus::optimal) << trial;
    std::vector<double> res(b);
    for (int j = 0; j < cols; ++j) {
      ASSERT_GE(x[j], 0.0);
      for (int i = 0; i < rows; ++i) res[i] -= a[i + j * rows] * x[j];
    }
    double rn = 0.0;
    for (double v : res) rn += v * v;
    EXPECT_NEAR(std::sqrt(rn), r.residual_norm, 1e-12);
    // Dual feasibility and complementarity: w = A^T r <= 0, w_j = 0 where x_j > 0.
    for (int j = 0; j < cols; ++j) {
      double w = 0.0, cn = 0.0;
      for (int i = 0; i < rows; ++i) {
        w += a[i + j * rows] * res[i];
        cn += a[i + j * rows] * a[i + j * rows];
      }
      const double tol = 1e-9 * std::sqrt(cn) * (std::sqrt(rn) + 1.0);
      EXPECT_LE(w, tol) << "trial " << trial << " col " << j;
      if (x[j] > 0.0) EXPECT_NEAR(w, 0.0, tol) << "trial " << trial << " col " << j;
    }
  }
}

TEST(Nnls, StopsEarlyOnceFeasible) {
  // b inside the cone of the columns: the solve stops as soon as the residual is below target.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int rows = 6, cols = 30;
  std::vector<double> a(rows * cols), b(rows, 0.0), x(cols);
  for (double& v : a) v = u(rng) - 0.3;
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) b[i] += u(rng) * a[i + j * rows];
  NnlsSolver solver(rows, cols);
  NnlsOptions options;
  options.stop_residual = 1e-9;
  const NnlsResult r = solver.solve(a.data(), rows, rows, cols, b.data(), x.data(), options);
  EXPECT_EQ(r.status, NnlsStatus::reached_target);
  EXPECT_LE(r.residual_norm, 1e-9);
}

TEST(DenseLp, SmallMaximizationMatchesHandSolution) {
  // max x + y  s.t. x + 2y <= 4, 3x + y <= 6 (slacks s1, s2): optimum (8/5, 6/5), value 14/5.
  const std::vector<double> a = colmajor(2, 4, {1, 2, 1, 0, 3, 1, 0, 1});
  const std::vector<double> b = {4.0, 6.0};
  const std::vector<double> c = {-1.0, -1.0, 0.0, 0.0};
  std::vector<double> x(4);
  DenseLp lp(2, 4);
  const LpResult r = lp.minimize(a.data(), 2, 2, 4, b.data(), c.data(), x.data());
  ASSERT_EQ(r.status, LpStatus::optimal);
  EXPECT_NEAR(r.objective, -14.0 / 5.0, 1e-12);
  EXPECT_NEAR(x[0], 8.0 / 5.0, 1e-12);
  EXPECT_NEAR(x[1], 6.0 / 5.0, 1e-12);
}

TEST(DenseLp, DetectsInfeasibleAndUnbounded) {
  DenseLp lp;
  {
    const std::vector<double> a = colmajor(1, 2, {1, 1});
    const std::vector<double> b = {-1.0};
    const LpResult r = lp.feasibility(a.data(), 1, 1, 2, b.data(), nullptr);
    EXPECT_EQ(r.status, LpStatus::infeasible);
    EXPECT_NEAR(r.objective, 1.0, 1e-12);
  }
  {
    const std::vector<double> a = colmajor(1, 2, {1, -1});
    const std::vector<double> b = {1.0};
    const std::vector<double> c = {-1.0, 0.0};
    std::vector<double> x(2);
    const LpResult r = lp.minimize(a.data(), 1, 1, 2, b.data(), c.data(), x.data());
    EXPECT_EQ(r.status, LpStatus::unbounded);
  }
}

TEST(DenseLp, BealeCyclingExampleTerminates) {
  // Beale (1955): cycles under textbook Dantzig pricing with lowest-index ties; optimum -1/20.
  const std::vector<double> a = colmajor(3, 7, {1, 0, 0, 0.25, -60, -0.04, 9,  //
                                                0, 1, 0, 0.5, -90, -0.02, 3,   //
                                                0, 0, 1, 0, 0, 1, 0});
  const std::vector<double> b = {0.0, 0.0, 1.0};
  const std::vector<double> c = {0, 0, 0, -0.75, 150, -0.02, 6};
  std::vector<double> x(7);
  DenseLp lp;
  const LpResult r = lp.minimize(a.data(), 3, 3, 7, b.data(), c.data(), x.data());
  ASSERT_EQ(r.status, LpStatus::optimal);
  EXPECT_NEAR(r.objective, -0.05, 1e-12);
}

TEST(DenseLp, RedundantRowsAreHandled) {
  // Row 2 = row 0 + row 1: the phase-1 artificial of one row stays basic at zero.
  const std::vector<double> a = colmajor(3, 3, {1, 1, 0, 0, 1, 1, 1, 2, 1});
  const std::vector<double> b = {1.0, 1.0, 2.0};
  const std::vector<double> c = {1.0, 0.0, 1.0};
  std::vector<double> x(3);
  DenseLp lp;
  const LpResult r = lp.minimize(a.data(), 3, 3, 3, b.data(), c.data(), x.data());
  ASSERT_EQ(r.status, LpStatus::optimal);
  EXPECT_NEAR(r.objective, 0.0, 1e-12);  // x = (0, 1, 0)
  EXPECT_NEAR(x[1], 1.0, 1e-12);
}

TEST(DenseLp, FeasibilityAgreesWithNnlsOnRandomSystems) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> gauss;
  NnlsSolver nnls(6, 40);
  DenseLp lp(6, 40);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int rows = 6;
    const int cols = 4 + trial % 30;
    std::vector<double> a(rows * cols), b(rows), x(cols);
    for (double& v : a) v = gauss(rng);
    for (double& v : b) v = gauss(rng);
    NnlsOptions options;
    options.stop_residual = 1e-9;
    const NnlsResult n = nnls.solve(a.data(), rows, rows, cols, b.data(), x.data(), options);
    const bool nnls_feasible = n.residual_norm <= 1e-9;
    const LpResult l = lp.feasibility(a.data(), rows, rows, cols, b.data(), x.data());
    ASSERT_NE(l.status, LpStatus::max_iterations);
    const bool lp_feasible = l.status == LpStatus::optimal;
    // Skip the rare near-boundary cases where both answers are defensible.
    if (nnls_feasible != lp_feasible && std::min(n.residual_norm, l.objective) < 1e-7) continue;
    EXPECT_EQ(nnls_feasible, lp_feasible) << "trial " << trial << " residual "
                                          << n.residual_norm << " phase1 " << l.objective;
    (lp_feasible ? feasible : infeasible)++;
    if (lp_feasible) {
      // The simplex's point satisfies A x = b, x >= 0.
      for (int i = 0; i < rows; ++i) {
        double s = -b[i];
        for (int j = 0; j < cols; ++j) s += a[i + j * rows] * x[j];
        EXPECT_NEAR(s, 0.0, 1e-9);
      }
      for (int j = 0; j < cols; ++j) EXPECT_GE(x[j], 0.0);
    }
  }
  EXPECT_GT(feasible, 300);
  EXPECT_GT(infeasible, 300);
}

}  // namespace
}  // namespace holdfast
