// The stability check against an independent solver (COIN-OR Clp, Debian's coinor-libclp-dev)
// on random problems, and the no-allocation property of the hot calls.
//
// Clp gets a formulation written independently of plan/src/stability.cpp: the point forces
// themselves are the variables (free, 3 per contact), the pyramids enter as face inequalities
// (H-representation, not the generator weights the project's solver uses), a frictionless
// contact as "f parallel to n", torques about the frame origin without scaling; a limit group
// (contacts sharing one bound) is one row: the sum of its members' normal forces within it.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include <ClpSimplex.hpp>
#include <gtest/gtest.h>

#include "holdfast/plan/dense_lp.hpp"
#include "holdfast/plan/stability.hpp"

// ---- malloc counting: glibc's malloc is interposed in this executable only (not under
// AddressSanitizer, which owns malloc itself; the allocation test is skipped there).
#if defined(__SANITIZE_ADDRESS__)
#define HOLDFAST_COUNT_MALLOC 0
#else
#define HOLDFAST_COUNT_MALLOC 1
#endif
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace
#if HOLDFAST_COUNT_MALLOC
extern "C" void* __libc_malloc(std::size_t size);  // NOLINT
extern "C" void* malloc(std::size_t size) {  // NOLINT
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(size);
}
#endif

namespace holdfast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCap = 1e4;

struct ClpAnswer {
  bool feasible_at_one = false;
  double margin = 0.0;  // +inf unbounded, -inf infeasible at every s >= 0
  std::vector<double> forces;  // from the s = 1 solve when feasible
};

// Builds and solves the force-space LP with Clp. `fix_s`: s in [1, 1] (verdict) or s >= 0
// maximized (margin).
int clp_solve(const StabilityProblem& p, int k, bool fix_s, bool use_dual, double& s_out,
              std::vector<double>* forces) {
  const int n = static_cast<int>(p.contacts.size());
  const int cols = 3 * n + 1;
  const int s_col = 3 * n;
  std::vector<std::vector<double>> rows;  // dense rows of length cols
  std::vector<double> lo, hi;
  auto add_row = [&](std::vector<double> row, double l, double h) {
    rows.push_back(std::move(row));
    lo.push_back(l);
    hi.push_back(h);
  };
  // Equilibrium: sum f_i + s f_op = -m g; sum p_i x f_i + s (point x f_op + tau) = -com x m g.
  const Eigen::Vector3d fg = p.mass_kg * p.gravity_mps2;
  const Eigen::Vector3d tg = p.com_m.cross(fg);
  const Eigen::Vector3d& fo = p.wrench_at_point.force_N;
  const Eigen::Vector3d to = p.wrench_at_point.torque_Nm + p.point_m.cross(fo);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> fr(cols, 0.0), tr(cols, 0.0);
    for (int i = 0; i < n; ++i) {
      fr[3 * i + axis] = 1.0;
      // (p x f)_axis = sum_b (p x e_b)_axis f_b
      for (int b = 0; b < 3; ++b)
        tr[3 * i + b] = p.contacts[i].position_m.cross(Eigen::Vector3d::Unit(b))[axis];
    }
    fr[s_col] = fo[axis];
    tr[s_col] = to[axis];
    add_row(fr, -fg[axis], -fg[axis]);
    add_row(tr, -tg[axis], -tg[axis]);
  }
  for (int i = 0; i < n; ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d nrm = c.normal.normalized();
    if (c.mu == 0.0) {
      // f - (n . f) n = 0 and n . f >= 0.
      for (int axis = 0; axis < 3; ++axis) {
        std::vector<double> row(cols, 0.0);
        for (int b = 0; b < 3; ++b) row[3 * i + b] = (axis == b ? 1.0 : 0.0) - nrm[axis] * nrm[b];
        add_row(row, 0.0, 0.0);
      }
    } else {
      const std::vector<Eigen::Vector3d> edges = friction_pyramid_edges(nrm, c.mu, k);
      for (int j = 0; j < k; ++j) {
        Eigen::Vector3d face = edges[j].cross(edges[(j + 1) % k]);
        if (face.dot(nrm) < 0.0) face = -face;
        std::vector<double> row(cols, 0.0);
        for (int b = 0; b < 3; ++b) row[3 * i + b] = face[b];
        add_row(row, 0.0, COIN_DBL_MAX);
      }
    }
    std::vector<double> row(cols, 0.0);
    for (int b = 0; b < 3; ++b) row[3 * i + b] = nrm[b];
    const bool own_bound = c.max_normal_force_N && c.limit_group < 0;
    add_row(row, 0.0, own_bound ? *c.max_normal_force_N : COIN_DBL_MAX);
  }
  // One row per limit group: sum over its members of n_i . f_i <= the members' common bound.
  std::vector<int> groups_done;
  for (int i = 0; i < n; ++i) {
    const int group = p.contacts[i].limit_group;
    if (group < 0 ||
        std::find(groups_done.begin(), groups_done.end(), group) != groups_done.end())
      continue;
    groups_done.push_back(group);
    std::vector<double> row(cols, 0.0);
    for (int j = i; j < n; ++j) {
      if (p.contacts[j].limit_group != group) continue;
      const Eigen::Vector3d nj = p.contacts[j].normal.normalized();
      for (int b = 0; b < 3; ++b) row[3 * j + b] = nj[b];
    }
    add_row(row, -COIN_DBL_MAX, *p.contacts[i].max_normal_force_N);
  }
  // Column-major sparse copy.
  const int m = static_cast<int>(rows.size());
  std::vector<CoinBigIndex> start(cols + 1, 0);
  std::vector<int> index;
  std::vector<double> value;
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < m; ++i) {
      if (rows[i][j] != 0.0) {
        index.push_back(i);
        value.push_back(rows[i][j]);
      }
    }
    start[j + 1] = static_cast<CoinBigIndex>(index.size());
  }
  std::vector<double> col_lo(cols, -COIN_DBL_MAX), col_hi(cols, COIN_DBL_MAX), obj(cols, 0.0);
  if (fix_s) {
    col_lo[s_col] = col_hi[s_col] = 1.0;
  } else {
    // s in [0, kCap]: a margin at the cap counts as +inf (and ours must be >= the cap). Clp
    // was not reliable on the open problem (it reported "primal infeasible" on some unbounded
    // instances) nor with a cap of 1e7 (margins below a scale at which its own primal simplex
    // found the problem feasible); with the cap at 1e4 it agrees with itself.
    col_lo[s_col] = 0.0;
    col_hi[s_col] = kCap;
    obj[s_col] = -1.0;  // minimize -s
  }
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(cols, m, start.data(), index.data(), value.data(), col_lo.data(),
                    col_hi.data(), obj.data(), lo.data(), hi.data());
  if (use_dual) model.dual();
  else model.primal();
  const int status = model.status();
  if (status == 0) {
    s_out = model.getColSolution()[s_col];
    if (forces) forces->assign(model.getColSolution(), model.getColSolution() + 3 * n);
  }
  return status;
}

ClpAnswer clp_reference(const StabilityProblem& p, int k) {
  ClpAnswer a;
  double s = 0.0;
  const int verdict = clp_solve(p, k, true, false, s, &a.forces);
  a.feasible_at_one = verdict == 0;
  EXPECT_TRUE(verdict == 0 || verdict == 1) << "Clp status " << verdict;
  int margin = clp_solve(p, k, false, false, s, nullptr);
  // Clp's primal simplex occasionally reports "primal infeasible" on this capped LP although
  // s = 1 is feasible (seen on ~0.3% of the instances); its dual simplex then solves it.
  if (margin != 0 && a.feasible_at_one) margin = clp_solve(p, k, false, true, s, nullptr);
  if (margin == 0) a.margin = s >= kCap * (1.0 - 1e-12) ? kInf : s;
  else if (margin == 1) a.margin = -kInf;
  else ADD_FAILURE() << "Clp margin status " << margin;
  return a;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-3) v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  return v.normalized();
}

// Random object resting on / held by 1-16 point contacts: mostly upward normals (supports),
// some arbitrary (side walls, pads), some frictionless, ~30% bounded (robot contacts). About a
// third of the problems also have 1-3 limit groups (numbers 2, 7, 12: not contiguous), each
// with one bound (sometimes 0) that its members (about half the contacts, anywhere in the
// list) carry and share.
StabilityProblem random_problem(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g;
  StabilityProblem p;
  p.mass_kg = 0.2 + 3.0 * u(rng);
  p.com_m = {0.1 * g(rng), 0.1 * g(rng), 0.05 + 0.05 * u(rng)};
  const int n = 1 + static_cast<int>(u(rng) * 16.0);
  for (int i = 0; i < n; ++i) {
    PointContact c;
    c.position_m = {0.2 * (u(rng) - 0.5), 0.2 * (u(rng) - 0.5), 0.1 * u(rng)};
    const double kind = u(rng);
    if (kind < 0.6) c.normal = (Eigen::Vector3d(0, 0, 1) + 0.3 * random_unit(rng)).normalized();
    else c.normal = random_unit(rng);
    c.mu = u(rng) < 0.1 ? 0.0 : 1.2 * u(rng);
    if (u(rng) < 0.3) c.max_normal_force_N = u(rng) < 0.05 ? 0.0 : 40.0 * u(rng);
    p.contacts.push_back(c);
  }
  if (u(rng) < 0.35) {
    const int groups = 1 + static_cast<int>(u(rng) * 3.0);
    double bound_N[3] = {0.0, 0.0, 0.0};
    for (int g = 0; g < groups; ++g) bound_N[g] = u(rng) < 0.05 ? 0.0 : 40.0 * u(rng);
    for (PointContact& c : p.contacts) {
      if (u(rng) < 0.5) continue;
      const int g = std::min(groups - 1, static_cast<int>(u(rng) * groups));
      c.limit_group = 2 + 5 * g;
      c.max_normal_force_N = bound_N[g];
    }
  }
  const double op = u(rng);
  if (op < 0.05) {
    // zero operation wrench
  } else {
    p.wrench_at_point.force_N = 8.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    p.wrench_at_point.torque_Nm = 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    p.point_m = {0.15 * g(rng), 0.15 * g(rng), 0.1 * u(rng)};
  }
  return p;
}

bool margins_agree(double mine, double theirs) {
  if (theirs == kInf && mine >= kCap * (1.0 - 1e-6)) return true;  // at Clp's cap
  if (std::isinf(mine) || std::isinf(theirs)) return mine == theirs;
  return std::abs(mine - theirs) <= 1e-6 * std::max(1.0, std::abs(theirs));
}

TEST(StabilityCrosscheck, AgreesWithClpOnRandomProblems) {
  std::mt19937_64 rng(20261212);
  StabilityWorkspace ws(16, 8);
  StabilitySettings settings;
  int stable = 0, unstable = 0, near_one = 0, unbounded = 0, gravity_fails = 0, bounded = 0;
  int margin_mismatch = 0, verdict_mismatch = 0, finite_margins = 0;
  int boundary_checked = 0, boundary_mismatch = 0;
  int grouped_problems = 0, group_members = 0, group_changes_margin = 0;
  constexpr int kProblems = 10000;
  for (int trial = 0; trial < kProblems; ++trial) {
    const StabilityProblem p = random_problem(rng);
    bool grouped = false;
    for (const PointContact& c : p.contacts) {
      bounded += c.max_normal_force_N ? 1 : 0;
      group_members += c.limit_group >= 0 ? 1 : 0;
      grouped = grouped || c.limit_group >= 0;
    }
    const bool want_forces = trial % 5 == 0;
    const StabilityResult r = check_stability(p, settings, ws, {want_forces, true});
    ASSERT_NE(r.status, StabilityStatus::numerical_failure) << "trial " << trial;
    if (grouped) {
      // The same contacts each under its own bound: the groups must matter on a share.
      ++grouped_problems;
      StabilityProblem own = p;
      for (PointContact& c : own.contacts) c.limit_group = -1;
      const double own_margin = check_stability(own, settings, ws, {false, true}).margin;
      // A shared bound only removes distributions: the margin can only shrink.
      const double tol = std::isfinite(r.margin) ? 1e-6 * std::max(1.0, std::abs(r.margin)) : 0.0;
      EXPECT_GE(own_margin, r.margin - tol) << "trial " << trial;
      if (!(own_margin == r.margin || std::abs(own_margin - r.margin) <= tol)) ++group_changes_margin;
    }
    const ClpAnswer ref = clp_reference(p, settings.friction_edges);
    if (std::isinf(ref.margin)) (ref.margin > 0 ? unbounded : gravity_fails)++;
    else ++finite_margins;
    if (!margins_agree(r.margin, ref.margin)) {
      ++margin_mismatch;
      if (margin_mismatch <= 5)
        ADD_FAILURE() << "trial " << trial << ": margin " << r.margin << " vs Clp " << ref.margin
                      << " (" << p.contacts.size() << " contacts, verdict "
                      << to_string(r.status) << ", Clp " << ref.feasible_at_one << ")";
    }
    StabilityProblem gravity_only = p;
    gravity_only.wrench_at_point = Wrench{};
    if (std::isfinite(r.margin) && r.margin > 1e-3 && r.margin < 1e3 &&
        check_stability(gravity_only, settings, ws).stable()) {
      // Our own verdict just inside and just outside the margin (wrench scaled by the margin
      // times 1 -+ 1e-5): the NNLS verdict must follow the LP margin. (Only where gravity alone
      // is held, so that the feasible scales are the whole interval [0, margin].)
      const double s0 = check_stability(p, settings, ws, {false, true}).margin;
      for (double factor : {1.0 - 1e-5, 1.0 + 1e-5}) {
        StabilityProblem q = p;
        q.wrench_at_point.force_N *= s0 * factor;
        q.wrench_at_point.torque_Nm *= s0 * factor;
        const bool expect_stable = factor < 1.0;
        const StabilityResult rq = check_stability(q, settings, ws);
        if (expect_stable != rq.stable()) {
          ++boundary_mismatch;
          ADD_FAILURE() << "trial " << trial << ": at " << factor << " x margin, verdict "
                        << to_string(rq.status) << " residual " << rq.residual_N
                        << " margin then " << check_stability(q, settings, ws, {false, true}).margin
                        << " contacts " << p.contacts.size();
        }
        ++boundary_checked;
      }
    }
    const bool away_from_one = !(std::abs(ref.margin - 1.0) <= 1e-6);
    if (!away_from_one) {
      ++near_one;
      continue;
    }
    // (Clp's margin > 1 does not imply stable: when s = 0 is infeasible the feasible scales
    // form an interval [s_min, margin] that may start above 1.)
    if (r.stable() != ref.feasible_at_one || (ref.margin < 1.0 && ref.feasible_at_one)) {
      ++verdict_mismatch;
      if (verdict_mismatch <= 5) ADD_FAILURE() << "trial " << trial << ": verdict " << to_string(r.status) << " vs Clp "
                    << ref.feasible_at_one << " (Clp margin " << ref.margin << ")";
    }
    (r.stable() ? stable : unstable)++;
    if (want_forces && r.stable()) {
      // Min-norm distribution: equilibrium to 1e-9, inside the pyramids and limits, and no
      // larger in sum of squares than Clp's (merely feasible) distribution.
      ASSERT_EQ(r.forces.size(), p.contacts.size());
      const double scale = p.mass_kg * 9.81 + p.wrench_at_point.force_N.norm() + 1.0;
      Eigen::Vector3d force = p.mass_kg * p.gravity_mps2 + p.wrench_at_point.force_N;
      Eigen::Vector3d torque = p.com_m.cross(p.mass_kg * p.gravity_mps2) +
                               p.wrench_at_point.torque_Nm +
                               p.point_m.cross(p.wrench_at_point.force_N);
      double mine = 0.0, theirs = 0.0;
      double group_sum_N[3] = {0.0, 0.0, 0.0}, group_bound_N[3] = {kInf, kInf, kInf};
      for (size_t i = 0; i < p.contacts.size(); ++i) {
        const PointContact& c = p.contacts[i];
        const Eigen::Vector3d& f = r.forces[i];
        force += f;
        torque += c.position_m.cross(f);
        mine += f.squaredNorm();
        theirs += Eigen::Vector3d(ref.forces[3 * i], ref.forces[3 * i + 1], ref.forces[3 * i + 2])
                      .squaredNorm();
        const double fn = f.dot(c.normal);
        EXPECT_GE(fn, -1e-9 * scale);
        if (c.max_normal_force_N) EXPECT_LE(fn, *c.max_normal_force_N + 1e-9 * scale);
        if (c.limit_group >= 0) {
          group_sum_N[(c.limit_group - 2) / 5] += fn;
          group_bound_N[(c.limit_group - 2) / 5] = *c.max_normal_force_N;
        }
        if (c.mu == 0.0) {
          EXPECT_LE((f - fn * c.normal).norm(), 1e-9 * scale);
        } else {
          const auto edges = friction_pyramid_edges(c.normal, c.mu, settings.friction_edges);
          for (size_t j = 0; j < edges.size(); ++j) {
            Eigen::Vector3d face = edges[j].cross(edges[(j + 1) % edges.size()]);
            if (face.dot(c.normal) < 0.0) face = -face;
            EXPECT_GE(face.normalized().dot(f), -1e-9 * scale) << "trial " << trial;
          }
        }
      }
      for (int g = 0; g < 3; ++g)
        EXPECT_LE(group_sum_N[g], group_bound_N[g] + 1e-9 * scale) << "trial " << trial;
      EXPECT_LT(force.norm(), 1e-9 * scale) << "trial " << trial;
      EXPECT_LT(torque.norm(), 1e-9 * scale) << "trial " << trial;
      EXPECT_LE(mine, theirs * (1.0 + 1e-9) + 1e-12) << "trial " << trial;
    }
  }
  std::printf("crosscheck: %d problems, stable %d, unstable %d, near margin 1: %d, "
              "margin >= cap %d, finite margins compared %d, no s >= 0 feasible %d, "
              "bounded contacts %d\n",
              kProblems, stable, unstable, near_one, unbounded, finite_margins, gravity_fails,
              bounded);
  std::printf("crosscheck: verdicts at 1 -+ 1e-5 times the margin checked %d, wrong %d\n",
              boundary_checked, boundary_mismatch);
  std::printf("crosscheck: %d problems with limit groups (%d members), margin changed by the "
              "groups in %d\n",
              grouped_problems, group_members, group_changes_margin);
  EXPECT_EQ(margin_mismatch, 0);
  EXPECT_EQ(verdict_mismatch, 0);
  EXPECT_EQ(boundary_mismatch, 0);
  EXPECT_GT(boundary_checked, 1000);
  EXPECT_GT(stable, kProblems / 5);
  EXPECT_GT(unstable, kProblems / 5);
  EXPECT_GT(grouped_problems, kProblems / 4);
  EXPECT_GT(group_changes_margin, grouped_problems / 10);
}

TEST(StabilityAllocation, HotCallsDoNotAllocateAfterSizing) {
  if (!HOLDFAST_COUNT_MALLOC) GTEST_SKIP() << "malloc is not interposed under AddressSanitizer";
  std::mt19937_64 rng(99);
  std::vector<StabilityProblem> problems;
  for (int i = 0; i < 200; ++i) problems.push_back(random_problem(rng));
  StabilityWorkspace ws(16, 8);
  StabilitySettings settings;
  int stable = 0;
  g_mallocs = 0;
  g_counting = true;
  for (const StabilityProblem& p : problems) stable += check_stability(p, settings, ws).stable();
  for (const StabilityProblem& p : problems)
    (void)check_stability(p, settings, ws, {false, true});
  g_counting = false;
  EXPECT_EQ(g_mallocs.load(), 0) << "verdict and margin calls allocated";
  EXPECT_GT(stable, 0);
  // With forces: the result's vector is the only allocation.
  g_mallocs = 0;
  g_counting = true;
  int with_forces = 0;
  for (const StabilityProblem& p : problems) {
    StabilityResult r = check_stability(p, settings, ws, {true, false});
    with_forces += r.stable() ? 1 : 0;
  }
  g_counting = false;
  EXPECT_LE(g_mallocs.load(), with_forces);

  // The dense solvers on their own.
  NnlsSolver nnls(6, 30);
  DenseLp lp(6, 30);
  std::vector<double> a(6 * 30), b(6), x(30);
  std::normal_distribution<double> g;
  for (double& v : a) v = g(rng);
  for (double& v : b) v = g(rng);
  g_mallocs = 0;
  g_counting = true;
  (void)nnls.solve(a.data(), 6, 6, 30, b.data(), x.data());
  (void)lp.feasibility(a.data(), 6, 6, 30, b.data(), x.data());
  g_counting = false;
  EXPECT_EQ(g_mallocs.load(), 0);
}

}  // namespace
}  // namespace holdfast
