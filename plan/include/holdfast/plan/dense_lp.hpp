#pragma once
// holdfast's own small dense solvers for the stability check (Eq. 2). Sized for problems of a
// few to a few dozen rows and up to a few hundred columns. Both keep all their memory in the
// solver object: once reserve()d for the largest problem, solve() performs no heap allocation
// (tests/plan/dense_lp_test.cpp checks this by counting malloc calls). A larger problem than
// reserved grows the buffers once.
//
// Matrices are passed column-major: element (i, j) is a[i + j * lda], lda >= rows.
//
// Not thread-safe: one solver object per thread.

#include <vector>

namespace holdfast {

// ---------------------------------------------------------------------------------------------
// Non-negative least squares: min ||A x - b||_2 subject to x >= 0 (Lawson & Hanson 1974, ch. 23,
// active-set algorithm NNLS). The least-squares problems on the passive columns use a Householder
// QR updated as columns enter (O(rows * passive) per step) and refactored from the first removed
// position when columns leave.
//
// Used as a feasibility test of {A x = b, x >= 0}: feasible iff the minimum residual is zero.
//  * "feasible" is claimed only with a point x >= 0 whose residual ||A x - b|| <= stop_residual
//    (the solve stops as soon as such an x is reached - the fast path);
//  * "infeasible" is claimed only at a KKT point: the residual r = b - A x satisfies
//    A_j^T r <= tolerance * ||A_j|| * ||r|| for all j, i.e. r (normalized) is a Farkas
//    certificate: y = r has y^T A <= ~0 and y^T b = ||r||^2 > 0.
// ---------------------------------------------------------------------------------------------

struct NnlsOptions {
  /// Stop as soon as ||A x - b|| <= stop_residual (0: solve to optimality).
  double stop_residual = 0.0;
  /// Relative tolerance of the optimality test (dual feasibility) and of rank decisions.
  double tolerance = 1e-12;
  /// Cap on outer iterations (0: 3 * cols + 10).
  int max_iterations = 0;
};

enum class NnlsStatus {
  optimal,         ///< KKT conditions hold: x is a minimizer
  reached_target,  ///< residual <= stop_residual (x feasible to that accuracy)
  max_iterations,  ///< iteration cap hit; x >= 0 is the last iterate
};

struct NnlsResult {
  NnlsStatus status = NnlsStatus::max_iterations;
  double residual_norm = 0.0;  ///< ||A x - b||_2 at the returned x
  int iterations = 0;          ///< outer iterations (columns made passive)
};

class NnlsSolver {
 public:
  explicit NnlsSolver(int max_rows = 0, int max_cols = 0);
  /// Grows the buffers to hold rows x cols problems (never shrinks).
  void reserve(int max_rows, int max_cols);
  int max_rows() const { return max_rows_; }
  int max_cols() const { return max_cols_; }

  /// Solves min ||A x - b|| s.t. x >= 0. `x` receives `cols` values (>= 0).
  /// rows >= 0, cols >= 0 (cols == 0: x is empty, residual = ||b||).
  [[nodiscard]] NnlsResult solve(const double* a, int lda, int rows, int cols, const double* b,
                                 double* x, const NnlsOptions& options = {});

 private:
  int max_rows_ = 0;
  int max_cols_ = 0;
  std::vector<double> qr_;       // rows x max_rows: passive columns, factored in place
  std::vector<double> qtb_;      // rows: Q^T b
  std::vector<double> tau_;      // rows: Householder scalars
  std::vector<double> resid_;    // rows
  std::vector<double> w_;        // cols: dual A^T r
  std::vector<double> z_;        // cols: LS solution on the passive set
  std::vector<double> colnorm_;  // cols
  std::vector<double> inv_colnorm_;  // cols
  std::vector<int> passive_;     // indices of passive columns (in insertion order)
  std::vector<char> in_passive_; // cols
  std::vector<char> excluded_;   // cols: rejected in the current outer iteration

};

// ---------------------------------------------------------------------------------------------
// Linear programs in standard form: min c^T x subject to A x = b, x >= 0, by a dense two-phase
// tableau simplex. Phase 1 adds one artificial per row (rows with b_i < 0 are negated first) and
// minimizes their sum; phase 2 optimizes c from the feasible basis. Pricing: most negative
// reduced cost (Dantzig); after a run of degenerate pivots it switches to Bland's rule, which
// cannot cycle. Ratio test: among rows within tolerance of the minimum ratio, the largest pivot.
// ---------------------------------------------------------------------------------------------

struct LpOptions {
  /// Relative tolerance for reduced costs, pivots and feasibility (scaled by the data's size).
  double tolerance = 1e-11;
  /// Phase-1 objective (sum of artificials, relative to ||b||_inf) accepted as zero.
  double feasibility_tolerance = 1e-9;
  /// Cap on pivots per phase (0: 10 * (rows + cols) + 50).
  int max_iterations = 0;
};

enum class LpStatus {
  optimal,         ///< x optimal (or, for feasibility(), a feasible x)
  infeasible,      ///< phase 1 ended with a positive sum of artificials
  unbounded,       ///< the objective decreases without bound along a feasible ray
  max_iterations,  ///< pivot cap hit (numerical trouble)
};

struct LpResult {
  LpStatus status = LpStatus::max_iterations;
  double objective = 0.0;  ///< c^T x (phase-1 sum of artificials for feasibility())
  int iterations = 0;      ///< pivots in both phases
};

class DenseLp {
 public:
  explicit DenseLp(int max_rows = 0, int max_cols = 0);
  void reserve(int max_rows, int max_cols);
  int max_rows() const { return max_rows_; }
  int max_cols() const { return max_cols_; }

  /// min c^T x s.t. A x = b, x >= 0. `x` receives `cols` values when optimal.
  [[nodiscard]] LpResult minimize(const double* a, int lda, int rows, int cols, const double* b,
                                  const double* c, double* x, const LpOptions& options = {});

  /// Phase 1 only: is {A x = b, x >= 0} non-empty? `x` (may be null) receives a feasible point.
  [[nodiscard]] LpResult feasibility(const double* a, int lda, int rows, int cols,
                                     const double* b, double* x, const LpOptions& options = {});

 private:
  int max_rows_ = 0;
  int max_cols_ = 0;
  std::vector<double> tab_;    // (rows + 1) x (cols + rows + 1), row-major
  std::vector<int> basis_;     // rows
  std::vector<char> allowed_;  // cols + rows: may enter the basis

  LpResult run(const double* a, int lda, int rows, int cols, const double* b, const double* c,
               double* x, const LpOptions& options);
};

}  // namespace holdfast
