// Dense NNLS (Lawson-Hanson) and dense two-phase tableau simplex; see dense_lp.hpp.

#include "holdfast/plan/dense_lp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace holdfast {
namespace {

inline double at(const double* a, int lda, int i, int j) { return a[i + static_cast<long>(j) * lda]; }

// Plain two-norm (the data here is O(1)-scaled; no overflow guard needed).
double norm2(const double* v, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += v[i] * v[i];
  return std::sqrt(sum);
}

}  // namespace

// ============================================================================================
// NNLS
// ============================================================================================

NnlsSolver::NnlsSolver(int max_rows, int max_cols) { reserve(max_rows, max_cols); }

void NnlsSolver::reserve(int max_rows, int max_cols) {
  if (max_rows <= max_rows_ && max_cols <= max_cols_) return;
  max_rows_ = std::max(max_rows_, max_rows);
  max_cols_ = std::max(max_cols_, max_cols);
  const auto r = static_cast<size_t>(max_rows_);
  const auto c = static_cast<size_t>(max_cols_);
  qr_.assign(r * std::max<size_t>(1, std::min(r, c) + 1), 0.0);
  qtb_.assign(r, 0.0);
  tau_.assign(r + 1, 0.0);
  resid_.assign(r, 0.0);
  w_.assign(c, 0.0);
  z_.assign(c, 0.0);
  colnorm_.assign(c, 0.0);
  inv_colnorm_.assign(c, 0.0);
  passive_.assign(c, 0);
  in_passive_.assign(c, 0);
  excluded_.assign(c, 0);
}

NnlsResult NnlsSolver::solve(const double* a, int lda, int rows, int cols, const double* b,
                             double* x, const NnlsOptions& options) {
  reserve(rows, cols);
  NnlsResult result;
  const double tol = options.tolerance;
  const int max_iterations = options.max_iterations > 0 ? options.max_iterations : 3 * cols + 10;

  for (int j = 0; j < cols; ++j) {
    x[j] = 0.0;
    in_passive_[j] = 0;
    excluded_[j] = 0;
    colnorm_[j] = norm2(a + static_cast<long>(j) * lda, rows);
    inv_colnorm_[j] = colnorm_[j] > 0.0 ? 1.0 / colnorm_[j] : 0.0;
  }
  for (int i = 0; i < rows; ++i) resid_[i] = b[i];
  double rnorm = norm2(resid_.data(), rows);
  int np = 0;  // passive columns: passive_[0..np)

  // Least squares on the passive set by a QR factorization of A_P kept up to date: columns
  // are factored left to right (Householder vectors below the diagonal of qr_, R on and above,
  // tau_ the scalars) and qtb_ = Q^T b. Appending a column costs O(rows * np); removing
  // columns refactors only from the first removed position.
  const int ld = rows;
  double* q = qr_.data();
  int factored = 0;  // passive_[0..factored) are factored and applied to qtb_
  for (int i = 0; i < rows; ++i) qtb_[i] = b[i];
  auto apply_h = [&](int k, double* y) {
    const double t = tau_[k];
    if (t == 0.0) return;
    const double* v = q + k * ld;
    double dot = y[k];
    for (int i = k + 1; i < rows; ++i) dot += v[i] * y[i];
    dot *= t;
    y[k] -= dot;
    for (int i = k + 1; i < rows; ++i) y[i] -= dot * v[i];
  };
  // Factors passive_[factored..np); false if a column is (numerically) dependent on those
  // before it (factored then stops before it).
  auto factor_rest = [&]() -> bool {
    for (int k = factored; k < np; ++k) {
      if (k >= rows) return false;
      double* v = q + k * ld;
      const double* col = a + static_cast<long>(passive_[k]) * lda;
      for (int i = 0; i < rows; ++i) v[i] = col[i];
      for (int kk = 0; kk < k; ++kk) apply_h(kk, v);
      // Householder reflection zeroing v[k+1..rows) (LAPACK dlarfg-like).
      const double alpha = v[k];
      double xnorm2 = 0.0;
      for (int i = k + 1; i < rows; ++i) xnorm2 += v[i] * v[i];
      const double limit = tol * 1e3 * colnorm_[passive_[k]];
      if (xnorm2 == 0.0) {
        if (std::abs(alpha) <= limit) return false;
        tau_[k] = 0.0;  // already triangular: identity reflection
      } else {
        const double beta = -std::copysign(std::sqrt(alpha * alpha + xnorm2), alpha);
        if (std::abs(beta) <= limit) return false;
        tau_[k] = (beta - alpha) / beta;
        const double scal = 1.0 / (alpha - beta);
        for (int i = k + 1; i < rows; ++i) v[i] *= scal;
        v[k] = beta;
      }
      apply_h(k, qtb_.data());
      factored = k + 1;
    }
    return true;
  };
  // Forgets the factorization from position `from` on (undoes its reflections on qtb_).
  auto unfactor_from = [&](int from) {
    for (int k = factored - 1; k >= from; --k) apply_h(k, qtb_.data());
    factored = std::min(factored, from);
  };
  // z_P from R z = (Q^T b)[0..np).
  auto back_solve = [&]() {
    for (int k = np - 1; k >= 0; --k) {
      double s = qtb_[k];
      for (int c = k + 1; c < np; ++c) s -= q[k + c * ld] * z_[passive_[c]];
      z_[passive_[k]] = s / q[k + k * ld];
    }
  };
  auto solve_ls = [&]() -> bool {
    if (!factor_rest()) return false;
    back_solve();
    return true;
  };

  auto update_residual = [&]() {
    for (int i = 0; i < rows; ++i) resid_[i] = b[i];
    for (int k = 0; k < np; ++k) {
      const int j = passive_[k];
      const double xj = x[j];
      if (xj == 0.0) continue;
      const double* col = a + static_cast<long>(j) * lda;
      for (int i = 0; i < rows; ++i) resid_[i] -= xj * col[i];
    }
    rnorm = norm2(resid_.data(), rows);
  };

  int iteration = 0;
  for (;;) {
    if (rnorm <= options.stop_residual) {
      result.status = NnlsStatus::reached_target;
      break;
    }
    if (iteration >= max_iterations) {
      result.status = NnlsStatus::max_iterations;
      break;
    }
    // Dual w = A^T r (L-H step 2), four columns at a time: independent accumulators keep the
    // floating-point add latency off the critical path.
    {
      int j = 0;
      for (; j + 4 <= cols; j += 4) {
        const double* c0 = a + static_cast<long>(j) * lda;
        const double* c1 = c0 + lda;
        const double* c2 = c1 + lda;
        const double* c3 = c2 + lda;
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        for (int i = 0; i < rows; ++i) {
          const double r = resid_[i];
          s0 += c0[i] * r;
          s1 += c1[i] * r;
          s2 += c2[i] * r;
          s3 += c3[i] * r;
        }
        w_[j] = s0;
        w_[j + 1] = s1;
        w_[j + 2] = s2;
        w_[j + 3] = s3;
      }
      for (; j < cols; ++j) {
        const double* col = a + static_cast<long>(j) * lda;
        double s0 = 0.0;
        for (int i = 0; i < rows; ++i) s0 += col[i] * resid_[i];
        w_[j] = s0;
      }
    }
    // The most positive normalized entry among the free columns.
    int best = -1;
    double best_value = tol * rnorm;
    for (int j = 0; j < cols; ++j) {
      if (in_passive_[j] || excluded_[j] || colnorm_[j] == 0.0) continue;
      const double normalized = w_[j] * inv_colnorm_[j];
      if (normalized > best_value) {
        best_value = normalized;
        best = j;
      }
    }
    if (best < 0) {
      result.status = NnlsStatus::optimal;
      break;
    }
    ++iteration;
    passive_[np++] = best;
    in_passive_[best] = 1;
    // Inner loop (L-H steps 6-11).
    bool first = true;
    bool rejected = false;
    for (;;) {
      const bool ok = solve_ls();
      if (first && (!ok || z_[best] <= 0.0)) {
        // The new column does not help (dependent or wrong sign): undo, exclude it for now.
        unfactor_from(np - 1);
        --np;
        in_passive_[best] = 0;
        excluded_[best] = 1;
        rejected = true;
        break;
      }
      if (!ok) {
        // A previously independent set became dependent after removals: cannot happen in exact
        // arithmetic; drop the newest column and continue from the current x.
        unfactor_from(np - 1);
        --np;
        in_passive_[passive_[np]] = 0;
        x[passive_[np]] = 0.0;
        break;
      }
      first = false;
      bool all_positive = true;
      for (int k = 0; k < np; ++k) {
        if (z_[passive_[k]] <= 0.0) {
          all_positive = false;
          break;
        }
      }
      if (all_positive) {
        for (int k = 0; k < np; ++k) x[passive_[k]] = z_[passive_[k]];
        break;
      }
      // Step back toward z until a passive variable hits zero.
      double alpha = std::numeric_limits<double>::infinity();
      int hit = -1;
      for (int k = 0; k < np; ++k) {
        const int j = passive_[k];
        if (z_[j] <= 0.0) {
          const double t = x[j] / (x[j] - z_[j]);
          if (t < alpha) {
            alpha = t;
            hit = j;
          }
        }
      }
      int kept = 0;
      int first_removed = np;
      for (int k = 0; k < np; ++k) {
        const int j = passive_[k];
        x[j] += alpha * (z_[j] - x[j]);
        if (j == hit || x[j] <= 0.0) {
          x[j] = 0.0;
          in_passive_[j] = 0;
          first_removed = std::min(first_removed, k);
        } else {
          passive_[kept++] = j;
        }
      }
      unfactor_from(first_removed);
      np = kept;
      if (np == 0) break;
    }
    if (!rejected) {
      update_residual();
      for (int j = 0; j < cols; ++j) excluded_[j] = 0;
    }
  }
  result.residual_norm = rnorm;
  result.iterations = iteration;
  return result;
}

// ============================================================================================
// Simplex
// ============================================================================================

DenseLp::DenseLp(int max_rows, int max_cols) { reserve(max_rows, max_cols); }

void DenseLp::reserve(int max_rows, int max_cols) {
  if (max_rows <= max_rows_ && max_cols <= max_cols_) return;
  max_rows_ = std::max(max_rows_, max_rows);
  max_cols_ = std::max(max_cols_, max_cols);
  const auto width = static_cast<size_t>(max_cols_ + max_rows_ + 1);
  tab_.assign(static_cast<size_t>(max_rows_ + 1) * width, 0.0);
  basis_.assign(static_cast<size_t>(max_rows_), 0);
  allowed_.assign(width, 0);
}

LpResult DenseLp::minimize(const double* a, int lda, int rows, int cols, const double* b,
                           const double* c, double* x, const LpOptions& options) {
  return run(a, lda, rows, cols, b, c, x, options);
}

LpResult DenseLp::feasibility(const double* a, int lda, int rows, int cols, const double* b,
                              double* x, const LpOptions& options) {
  return run(a, lda, rows, cols, b, nullptr, x, options);
}

LpResult DenseLp::run(const double* a, int lda, int rows, int cols, const double* b,
                      const double* c, double* x, const LpOptions& options) {
  reserve(rows, cols);
  LpResult result;
  const int m = rows;
  const int n = cols;
  const int width = n + m + 1;
  const int rhs = width - 1;
  double* t = tab_.data();
  auto T = [&](int i, int j) -> double& { return t[static_cast<long>(i) * width + j]; };
  const int max_iterations =
      options.max_iterations > 0 ? options.max_iterations : 10 * (m + n) + 50;

  double amax = 0.0;
  double bmax = 0.0;
  for (int i = 0; i < m; ++i) {
    const double sign = b[i] < 0.0 ? -1.0 : 1.0;
    for (int j = 0; j < n; ++j) {
      const double v = sign * at(a, lda, i, j);
      T(i, j) = v;
      amax = std::max(amax, std::abs(v));
    }
    for (int j = 0; j < m; ++j) T(i, n + j) = (i == j) ? 1.0 : 0.0;
    T(i, rhs) = sign * b[i];
    bmax = std::max(bmax, std::abs(b[i]));
    basis_[i] = n + i;
  }
  amax = std::max(amax, 1.0);
  const double ptol = options.tolerance * 100.0 * amax;  // pivot magnitude
  const int obj = m;

  // Phase 1 objective row: reduced costs of sum(artificials).
  for (int j = 0; j < width; ++j) T(obj, j) = 0.0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) T(obj, j) -= T(i, j);
    T(obj, rhs) -= T(i, rhs);
  }
  for (int j = 0; j < n + m; ++j) allowed_[j] = 1;

  auto pivot = [&](int r, int e) {
    const double p = T(r, e);
    const double inv = 1.0 / p;
    for (int j = 0; j < width; ++j) T(r, j) *= inv;
    T(r, e) = 1.0;
    for (int i = 0; i <= m; ++i) {
      if (i == r) continue;
      const double f = T(i, e);
      if (f == 0.0) continue;
      double* row = &T(i, 0);
      const double* prow = &T(r, 0);
      for (int j = 0; j < width; ++j) row[j] -= f * prow[j];
      row[e] = 0.0;
      if (i < m && row[rhs] < 0.0) row[rhs] = 0.0;  // stay primal feasible against rounding
    }
    basis_[r] = e;
  };

  // Runs simplex iterations on the current objective row. Returns optimal/unbounded/max.
  auto iterate = [&](double dtol) -> LpStatus {
    int degenerate = 0;
    bool bland = false;
    for (;;) {
      if (result.iterations >= max_iterations) return LpStatus::max_iterations;
      int e = -1;
      double best = -dtol;
      for (int j = 0; j < n + m; ++j) {
        if (!allowed_[j]) continue;
        const double d = T(obj, j);
        if (d < best) {
          e = j;
          if (bland) break;
          best = d;
        }
      }
      if (e < 0) return LpStatus::optimal;
      // Ratio test.
      int r = -1;
      double min_ratio = std::numeric_limits<double>::infinity();
      for (int i = 0; i < m; ++i) {
        const double v = T(i, e);
        if (v > ptol) min_ratio = std::min(min_ratio, T(i, rhs) / v);
      }
      if (r < 0 && !std::isfinite(min_ratio)) return LpStatus::unbounded;
      const double slack = 1e-12 * std::max(1.0, min_ratio) + 1e-15 * bmax;
      double best_pivot = 0.0;
      for (int i = 0; i < m; ++i) {
        const double v = T(i, e);
        if (v <= ptol) continue;
        if (T(i, rhs) / v <= min_ratio + slack) {
          if (bland) {
            if (r < 0 || basis_[i] < basis_[r]) r = i;
          } else if (v > best_pivot) {
            best_pivot = v;
            r = i;
          }
        }
      }
      if (min_ratio <= slack) {
        if (++degenerate > 2 * (m + 5)) bland = true;
      } else {
        degenerate = 0;
      }
      pivot(r, e);
      ++result.iterations;
    }
  };

  // ---- phase 1
  const LpStatus s1 = iterate(options.tolerance * amax);
  if (s1 == LpStatus::max_iterations) {
    result.status = s1;
    return result;
  }
  const double infeasibility = -T(obj, rhs);
  if (infeasibility > options.feasibility_tolerance * std::max(bmax, 1e-300) && bmax > 0.0) {
    result.status = LpStatus::infeasible;
    result.objective = infeasibility;
    return result;
  }
  // Drive artificials out of the basis (or leave them in redundant rows at zero level).
  for (int i = 0; i < m; ++i) {
    if (basis_[i] < n) continue;
    int e = -1;
    double best = ptol;
    for (int j = 0; j < n; ++j) {
      if (std::abs(T(i, j)) > best) {
        best = std::abs(T(i, j));
        e = j;
      }
    }
    if (e >= 0) {
      T(i, rhs) = 0.0;  // artificial is at (numerical) zero level
      pivot(i, e);
    }
  }
  for (int j = n; j < n + m; ++j) allowed_[j] = 0;

  auto extract = [&]() {
    if (x == nullptr) return;
    for (int j = 0; j < n; ++j) x[j] = 0.0;
    for (int i = 0; i < m; ++i)
      if (basis_[i] < n) x[basis_[i]] = T(i, rhs);
  };

  if (c == nullptr) {
    extract();
    result.status = LpStatus::optimal;
    result.objective = infeasibility;
    return result;
  }

  // ---- phase 2: reduced costs d_j = c_j - c_B^T B^-1 A_j.
  double cmax = 0.0;
  for (int j = 0; j < n; ++j) cmax = std::max(cmax, std::abs(c[j]));
  for (int j = 0; j < width; ++j) T(obj, j) = 0.0;
  for (int j = 0; j < n; ++j) T(obj, j) = c[j];
  for (int i = 0; i < m; ++i) {
    const int bj = basis_[i];
    const double cb = bj < n ? c[bj] : 0.0;
    if (cb == 0.0) continue;
    for (int j = 0; j < width; ++j) T(obj, j) -= cb * T(i, j);
  }
  for (int i = 0; i < m; ++i) T(obj, basis_[i]) = 0.0;
  const LpStatus s2 = iterate(options.tolerance * amax * std::max(cmax, 1e-300));
  result.status = s2;
  if (s2 == LpStatus::optimal) {
    extract();
    result.objective = -T(obj, rhs);
  }
  return result;
}

}  // namespace holdfast
