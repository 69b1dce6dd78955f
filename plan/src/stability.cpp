// Stability check (paper Sec. IV-A, Eq. 2): verdict, margin and min-norm forces.
//
// Formulation. Contact i with unit inward normal n_i and friction mu_i gets the inscribed
// pyramid with k edges g_ij = n_i + mu_i (cos t_j u_i + sin t_j v_i), t_j = 2 pi j / k (edges on
// the cone's surface, so the pyramid lies inside the cone). f_i = sum_j lambda_ij g_ij with
// lambda >= 0; since n_i . g_ij = 1 the normal force is sum_j lambda_ij. mu_i = 0 leaves the
// single generator n_i. Torques are taken about the COM and divided by a length scale L (the
// largest distance from the COM to a contact or the operation point) so that all six equality
// rows are in newtons. With W the 6 x (sum of edges) wrench matrix of the generators:
//   (2b)  W lambda = -(w_gravity + w_op)
//   bound rows, one per robot contact b:  sum_j lambda_bj + sigma_b = F_max_b,  sigma_b >= 0
// Verdict: NNLS min ||A x - b|| over x = [lambda; sigma] >= 0, stable iff the residual reaches
// feasibility_tolerance * ||b||_inf. Margin: LP max s over A x + s [w_op; 0] = [-w_gravity; F].
// Forces (2a): least-distance program over the point forces (see min_norm_forces below).
//
// Patch friction (issue 10, opt-in: StabilitySettings::friction_model == patch, or explicit
// PointContact::friction_point_m). A contact whose friction acts at p_f instead of its position
// r has generator wrench [g; r x n + p_f x (g - n)] (torques about the COM): the normal part n of
// each pyramid edge g keeps its moment arm r, the tangential part g - n moves to p_f. Eq. 2b is
// unchanged otherwise, so it stays one LP/NNLS with the same columns and the same pyramids.
// Under the patch model the corners of one patch (PointContact::patch) get
// p_f = c + s (r - c), c the patch's area centroid, s = r_mean(area) / r_mean(corners): with the
// corners' normal forces N_i, twisting about c is resisted up to sum mu N_i s |r_i - c|, which
// for a rectangle (equal corner distances) is mu N r_mean, the torsional friction of a
// uniformly pressed patch (the compliant simulation's), instead of the rigid corner model's
// mu N R_corner (other polygons under a centred load: at most mu N r_mean). Translation friction (the forces) and tipping (the normal
// forces' arms) are those of the corner model. Why scaled friction points rather than an explicit
// torsional generator per patch: a generator +-mu N r_mean about the normal would need its own
// coupling to the corners' normal forces and lose the per-corner pyramid structure; the scaled
// points keep Eq. 2's point-contact form (same columns, same sizes, no new rows), and coincide
// with the soft patch's limit for pure twisting. Not a bound either way in general (the true
// compliant pressure is not uniform under tipping loads). Known side effect (tested): when the
// normal forces' centre P is away from c (an off-centre load), friction shared in proportion to
// N_i has its resultant at c + s (P - c) instead of at P, so a push through P also needs a
// twist and the sliding margin drops too (8 % in the test's case); no fixed friction points can
// avoid this (sum N_i (p_i - r_i) = 0 for every N >= 0 forces p_i = r_i). The wrench set is not
// nested in the corner model's either: a load that needs the friction resultant nearer c than P
// gets a LARGER margin (bench/agreement_bench.cpp `patch` measured both directions). Containment
// (Def. 1) is no longer sound for region subsets (containment.cpp).
//
// Twist friction (issue 10, opt-in: FrictionModel::twist). The corner model's columns, plus two
// rows per patch with friction bounding its twisting moment about the area centroid c by
// sum_i mu_i s |r_i - c| N_i (twist_rows): mu N r_mean for a uniform load, like the patch
// model, while a push through the normal forces' centre keeps the corner model's margin until
// its moment about c reaches the bound. Rows only cut the corner model's feasible set, so its
// verdict implies the corner model's; the rows' slacks join the bounds' (rows 6 + bounds ..).
//
// Pressure friction (issue 10, the default: FrictionModel::pressure). Friction points scaled
// about each patch's pressure centre P (the centre of its normal forces): p_f = P + s_P (r - P),
// s_P the mean distance from P of the patch's part symmetric about P (the patch clipped by its
// reflection through P) over the corners' mean distance from P. A push through P then keeps the
// corner model's sliding margin (friction shared in proportion to N_i has its resultant at P),
// and twisting about P is resisted about as by the uniformly pressed region around P: the patch
// model's mu N r_mean for a centred load on a symmetric patch, less as P nears an edge (a pad
// tipped onto one edge twists like a line; holdfast verify lost the stool's board from grasps
// whose pads the scale of the whole pad about P said held it, margins up to 1.32). P depends on
// the distribution, so the check iterates: the corner model's margin LP, its optimum's centres,
// the friction points, the margin LP again, until no centre moves by more than 1e-12 L (at most
// kPressureIterations); verdict, margin and forces then come from the last friction points, or,
// when the centres still move by more than 1e-6 L at the cap (they cycle between distributions,
// or, s_P depending on P, approach their fixed point slowly), from those of the iteration with
// the smallest margin (measured: taking up to 32 iterations while the centres converged made
// the stool's lifts at carry_margin 1.1 infeasible, and its plan at 1 lost three carries in
// holdfast verify; with 8, its plan at 1.1 holds in every step). Without an operation the load
// scaled is the weight: the centres are those of the distribution holding the most weight
// (before, gravity alone kept the corner model's points, and a grasp alone "held" a tilted
// board by the far corners' twist: 3 of the stool's carries lost in holdfast verify). Without
// an operation and without a force limit anywhere no weight is the most (any or none is held):
// the corner model's points. A fixed point, not a bound. Not continuous in its input either:
// the margin LP's optimum jumps between vertices as the points move. Measured at fine size (the
// scale of the whole patch about P, before): one ulp of gravity's direction moved the margin by
// more than 1e-6 (relative) in 93 of rectangle_cut's 23,440 (candidate, operation) problems and
// 33 of stool_on_stand's 17,836, by at most 0.48 % (158 and 62, up to 6.4 %, with the last
// iteration's points in every case).

#include "holdfast/plan/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "holdfast/plan/dense_lp.hpp"

namespace holdfast {

namespace detail {

struct StabilityBuffers {
  // Verdict / margin system, column-major, leading dimension `lda`.
  int lda = 0;
  std::vector<double> a;
  std::vector<double> b;
  std::vector<double> x;
  std::vector<double> cost;
  // Per contact: first column, number of generators, bound row (-1 if none), tangents.
  std::vector<int> first_col;
  std::vector<int> n_gen;
  std::vector<int> bound_row;   // shared by the members of a limit group
  std::vector<double> bound_N;  // per row 6 + r: the bound's value (0 for a twist row)
  std::vector<int> first_var;   // min-norm: first variable of each contact
  std::vector<Eigen::Vector3d> normal;
  std::vector<Eigen::Vector3d> tangent_u;
  std::vector<Eigen::Vector3d> tangent_v;
  std::vector<Eigen::Vector3d> r_com;  // contact position relative to the COM
  // Friction points (patch model / explicit friction_point_m): relative to the COM, and whether
  // contact i has one differing from its position. Only read when Built::friction_points.
  std::vector<Eigen::Vector3d> r_fric;
  std::vector<unsigned char> has_fric;
  // Patch model scratch: members of the current patch, their plane coordinates and angles.
  std::vector<int> patch_members;
  std::vector<unsigned char> patch_done;
  std::vector<Eigen::Vector2d> patch_uv;
  std::vector<double> patch_angle;
  std::vector<int> patch_order;
  // Level rest (StabilityQuery::want_residual): contact points in the plane, their convex hull.
  std::vector<Eigen::Vector2d> level_uv;
  std::vector<Eigen::Vector2d> level_hull;
  // Twist model: per contact, the first of its patch's two twist rows (-1: none), its arm
  // r - c from the patch centroid and its reach s |r - c| (the bound's weight on its N).
  std::vector<int> twist_row;
  std::vector<Eigen::Vector3d> twist_arm;
  std::vector<double> twist_reach;
  // Pressure model: per contact, the pressure centre its friction point was last scaled about,
  // and the friction points of the iteration with the smallest margin (kept if none converges).
  std::vector<Eigen::Vector3d> centre;
  std::vector<Eigen::Vector3d> r_fric_lowest;
  // cos / sin of the pyramid edge angles 2 pi j / k for the current k (j = 0..k).
  int trig_k = 0;
  std::vector<double> cos_t;
  std::vector<double> sin_t;
  NnlsSolver nnls;
  DenseLp lp;
  // Min-norm forces (least-distance program).
  std::vector<double> et;      // D x 6, column-major (E^T)
  std::vector<double> tau;     // 6 Householder scalars
  std::vector<int> perm;       // 6 column permutation
  std::vector<double> gin;     // mi x D, row-major (inequality rows G y >= h)
  std::vector<double> hin;     // mi
  std::vector<double> ldp;     // (D + 1) x mi, column-major
  std::vector<double> ldp_rhs; // D + 1
  std::vector<double> u;       // mi: NNLS solution
  std::vector<double> y;       // D: point-force variables
  std::vector<double> tmp;     // D
  NnlsSolver ldp_nnls;

  void reserve(int contacts, int edges) {
    // 6 equilibrium rows, at most one bound row and one twist row per contact.
    const int rows = 6 + 2 * contacts;
    const int cols = contacts * edges + 2 * contacts + 1;
    lda = rows;
    a.assign(static_cast<size_t>(rows) * cols, 0.0);
    b.assign(rows, 0.0);
    x.assign(cols, 0.0);
    cost.assign(cols, 0.0);
    first_col.assign(contacts, 0);
    n_gen.assign(contacts, 0);
    bound_row.assign(contacts, -1);
    bound_N.assign(2 * contacts, 0.0);
    first_var.assign(contacts, 0);
    normal.assign(contacts, Eigen::Vector3d::Zero());
    tangent_u.assign(contacts, Eigen::Vector3d::Zero());
    tangent_v.assign(contacts, Eigen::Vector3d::Zero());
    r_com.assign(contacts, Eigen::Vector3d::Zero());
    r_fric.assign(contacts, Eigen::Vector3d::Zero());
    has_fric.assign(contacts, 0);
    patch_members.assign(contacts, 0);
    patch_done.assign(contacts, 0);
    patch_uv.assign(contacts, Eigen::Vector2d::Zero());
    patch_angle.assign(contacts, 0.0);
    patch_order.assign(contacts, 0);
    level_uv.assign(contacts, Eigen::Vector2d::Zero());
    level_hull.assign(2 * contacts + 1, Eigen::Vector2d::Zero());
    twist_row.assign(contacts, -1);
    twist_arm.assign(contacts, Eigen::Vector3d::Zero());
    twist_reach.assign(contacts, 0.0);
    centre.assign(contacts, Eigen::Vector3d::Zero());
    r_fric_lowest.assign(contacts, Eigen::Vector3d::Zero());
    trig_k = 0;
    cos_t.assign(edges + 1, 0.0);
    sin_t.assign(edges + 1, 0.0);
    nnls.reserve(rows, cols);
    lp.reserve(rows, cols);
    const int dmax = 3 * contacts;
    const int mimax = contacts * (edges + 2);
    et.assign(static_cast<size_t>(std::max(dmax, 1)) * 6, 0.0);
    tau.assign(6, 0.0);
    perm.assign(6, 0);
    gin.assign(static_cast<size_t>(mimax) * std::max(dmax, 1), 0.0);
    hin.assign(mimax, 0.0);
    ldp.assign(static_cast<size_t>(dmax + 1) * std::max(mimax, 1), 0.0);
    ldp_rhs.assign(dmax + 1, 0.0);
    u.assign(std::max(mimax, 1), 0.0);
    y.assign(std::max(dmax, 1), 0.0);
    tmp.assign(std::max(dmax, 1), 0.0);
    ldp_nnls.reserve(dmax + 1, mimax);
  }
};

}  // namespace detail

const char* to_string(StabilityStatus status) {
  switch (status) {
    case StabilityStatus::stable: return "stable";
    case StabilityStatus::unstable: return "unstable";
    case StabilityStatus::numerical_failure: return "numerical_failure";
  }
  return "unknown";
}

StabilityWorkspace::StabilityWorkspace(int max_contacts, int max_friction_edges)
    : buffers_(std::make_unique<detail::StabilityBuffers>()) {
  if (max_contacts < 0 || max_friction_edges < 1)
    throw std::invalid_argument("StabilityWorkspace: expected max_contacts >= 0 and "
                                "max_friction_edges >= 1, got " + std::to_string(max_contacts) +
                                " and " + std::to_string(max_friction_edges));
  max_contacts_ = max_contacts;
  max_edges_ = max_friction_edges;
  buffers_->reserve(max_contacts_, max_edges_);
}

StabilityWorkspace::~StabilityWorkspace() = default;
StabilityWorkspace::StabilityWorkspace(StabilityWorkspace&&) noexcept = default;
StabilityWorkspace& StabilityWorkspace::operator=(StabilityWorkspace&&) noexcept = default;

void StabilityWorkspace::reserve(int max_contacts, int max_friction_edges) {
  if (max_contacts <= max_contacts_ && max_friction_edges <= max_edges_) return;
  max_contacts_ = std::max(max_contacts_, max_contacts);
  max_edges_ = std::max(max_edges_, max_friction_edges);
  buffers_->reserve(max_contacts_, max_edges_);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Friction coefficients the pyramid is built with (docs/degenerate-inputs.md). Above
// kMaxPyramidMu the edges are almost tangent and a vertical force needs two opposite edges whose
// huge tangential parts cancel (mu = 1e10 loses ~10 digits: even a box at rest came out
// unstable), so mu is capped there; below kMinPyramidMu the pyramid faces degenerate (their
// normals underflow), so the contact is taken as frictionless. Both shrink the pyramid: a
// "stable" verdict stays valid for the true mu, the margin is a lower bound.
constexpr double kMaxPyramidMu = 1e4;
constexpr double kMinPyramidMu = 1e-9;
// Pressure model: margin LPs after the corner model's, at most.
constexpr int kPressureIterations = 8;

double pyramid_mu(double mu) {
  if (mu < kMinPyramidMu) return 0.0;
  return std::min(mu, kMaxPyramidMu);
}

// Tangent basis of a unit normal: cross with the coordinate axis least aligned with it.
void tangent_basis(const Eigen::Vector3d& nrm, Eigen::Vector3d& tu, Eigen::Vector3d& tv) {
  int smallest = 0;
  for (int q = 1; q < 3; ++q)
    if (std::abs(nrm[q]) < std::abs(nrm[smallest])) smallest = q;
  tu = nrm.cross(Eigen::Vector3d::Unit(smallest)).stableNormalized();
  tv = nrm.cross(tu);
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool problem_is_finite(const StabilityProblem& p) {
  if (!std::isfinite(p.mass_kg) || !finite(p.com_m) || !finite(p.gravity_mps2) ||
      !finite(p.wrench_at_point.force_N) || !finite(p.wrench_at_point.torque_Nm) ||
      !finite(p.point_m))
    return false;
  for (const PointContact& c : p.contacts) {
    if (!finite(c.position_m) || !finite(c.normal) || !std::isfinite(c.mu)) return false;
    if (c.max_normal_force_N && !std::isfinite(*c.max_normal_force_N)) return false;
    if (c.friction_point_m && !finite(*c.friction_point_m)) return false;
  }
  return true;
}

// A level rest decided from the COM's projection and the contacts' convex hull
// (StabilityQuery::want_residual): +1 stable, -1 unstable, 0 not a level rest or too close to
// the hull's boundary to tell (the solver decides). No allocation (workspace buffers).
int level_rest_verdict(const StabilityProblem& p, detail::StabilityBuffers& buf) {
  const int n = static_cast<int>(p.contacts.size());
  const double g = p.gravity_mps2.stableNorm();
  if (n < 3 || !(p.mass_kg > 0.0) || !(g > 0.0) || !p.wrench_at_point.force_N.isZero(0.0) ||
      !p.wrench_at_point.torque_Nm.isZero(0.0))
    return 0;
  const Eigen::Vector3d up = -p.gravity_mps2 / g;
  double length = 0.0;
  for (const PointContact& c : p.contacts) length = std::max(length, (c.position_m - p.com_m).stableNorm());
  if (!(length > 1e-12)) return 0;
  const Eigen::Vector3d e1 = up.unitOrthogonal();
  const Eigen::Vector3d e2 = up.cross(e1);
  const double height = p.contacts[0].position_m.dot(up);
  for (int i = 0; i < n; ++i) {
    const PointContact& c = p.contacts[i];
    if (c.max_normal_force_N || c.normal.stableNormalized().dot(up) < 1.0 - 1e-12 ||
        std::abs(c.position_m.dot(up) - height) > 1e-9 * length)
      return 0;
    const Eigen::Vector3d r = c.position_m - p.com_m;
    buf.level_uv[i] = Eigen::Vector2d(r.dot(e1), r.dot(e2));  // the COM at the origin
  }
  // Convex hull, counter-clockwise (monotone chain; collinear points dropped).
  const auto first = buf.level_uv.begin();
  std::sort(first, first + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto turn = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d>& hull = buf.level_hull;
  int m = 0;
  for (int i = 0; i < n; ++i) {  // lower chain
    while (m >= 2 && turn(hull[m - 2], hull[m - 1], buf.level_uv[i]) <= 0.0) --m;
    hull[m++] = buf.level_uv[i];
  }
  for (int i = n - 2, lower = m + 1; i >= 0; --i) {  // upper chain
    while (m >= lower && turn(hull[m - 2], hull[m - 1], buf.level_uv[i]) <= 0.0) --m;
    hull[m++] = buf.level_uv[i];
  }
  --m;  // the last point repeats the first
  if (m < 3) return 0;  // collinear: resting on an edge, the solver's case
  // Signed distance of the COM (origin) from each edge, positive inside. Beyond one edge's line
  // by more than eps is beyond the hull by more than eps.
  const double eps = 1e-6 * length;
  double inside = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[i + 1];
    const double edge = (b - a).norm();
    if (!(edge > 0.0)) continue;
    const double d = turn(a, b, Eigen::Vector2d::Zero()) / edge;
    if (d < -eps) return -1;
    inside = std::min(inside, d);
  }
  return inside > eps ? 1 : 0;
}

void validate(const StabilityProblem& p, const StabilitySettings& s) {
  if (s.friction_edges < 3)
    throw std::invalid_argument("StabilitySettings.friction_edges: expected >= 3, got " +
                                std::to_string(s.friction_edges));
  if (!(s.feasibility_tolerance > 0.0) || !(s.solver_tolerance > 0.0) ||
      s.max_iterations_factor < 1)
    throw std::invalid_argument("StabilitySettings: tolerances must be > 0 and "
                                "max_iterations_factor >= 1");
  if (p.mass_kg < 0.0)
    throw std::invalid_argument("StabilityProblem.mass_kg: expected >= 0, got " +
                                std::to_string(p.mass_kg));
  for (size_t i = 0; i < p.contacts.size(); ++i) {
    const PointContact& c = p.contacts[i];
    // (Strings are built only on failure: the check must not allocate.)
    auto where = [i]() { return "StabilityProblem.contacts[" + std::to_string(i) + "]"; };
    if (c.mu < 0.0)
      throw std::invalid_argument(where() + ".mu: expected >= 0, got " + std::to_string(c.mu));
    if (c.max_normal_force_N && *c.max_normal_force_N < 0.0)
      throw std::invalid_argument(where() + ".max_normal_force_N: expected >= 0, got " +
                                  std::to_string(*c.max_normal_force_N));
    if (!(c.normal.stableNorm() > 0.0))
      throw std::invalid_argument(where() + ".normal: expected a non-zero vector");
    if (c.patch < -1)
      throw std::invalid_argument(where() + ".patch: expected >= -1, got " +
                                  std::to_string(c.patch));
    if (c.limit_group < -1)
      throw std::invalid_argument(where() + ".limit_group: expected >= -1, got " +
                                  std::to_string(c.limit_group));
    if (c.limit_group >= 0) {
      if (!c.max_normal_force_N)
        throw std::invalid_argument(where() + ".limit_group: a member of limit group " +
                                    std::to_string(c.limit_group) +
                                    " needs a max_normal_force_N");
      for (size_t j = 0; j < i; ++j) {
        const PointContact& o = p.contacts[j];
        if (o.limit_group == c.limit_group && o.max_normal_force_N != c.max_normal_force_N)
          throw std::invalid_argument(
              where() + ".max_normal_force_N: limit group " + std::to_string(c.limit_group) +
              " members differ (" + std::to_string(*c.max_normal_force_N) + " vs contacts[" +
              std::to_string(j) + "])");
      }
    }
  }
}

double patch_scale(const Eigen::Vector2d* pts, int m, int* order, double* angle,
                   Eigen::Vector2d& centroid);

// Calls visit(m, centroid, scale) for every patch (PointContact::patch) of m >= 2 members, with
// its members' indices in buf.patch_members[0..m), its area centroid (problem frame) and its
// friction scale s (patch_scale). Members must share one normal. No allocation.
template <class Visit>
void for_each_patch(const StabilityProblem& p, detail::StabilityBuffers& buf, Visit&& visit) {
  const int n = static_cast<int>(p.contacts.size());
  for (int i = 0; i < n; ++i) buf.patch_done[i] = 0;
  for (int i = 0; i < n; ++i) {
    const PointContact& first = p.contacts[i];
    if (first.patch < 0 || buf.patch_done[i]) continue;
    const Eigen::Vector3d nrm = first.normal.stableNormalized();
    Eigen::Vector3d tu, tv;
    tangent_basis(nrm, tu, tv);
    int m = 0;
    for (int j = i; j < n; ++j) {
      const PointContact& c = p.contacts[j];
      if (c.patch != first.patch) continue;
      if ((c.normal.stableNormalized() - nrm).norm() > 1e-6)
        throw std::invalid_argument("StabilityProblem.contacts[" + std::to_string(j) +
                                    "].patch: members of patch " + std::to_string(c.patch) +
                                    " must share one normal (differs from contacts[" +
                                    std::to_string(i) + "])");
      buf.patch_done[j] = 1;
      const Eigen::Vector3d d = c.position_m - first.position_m;
      buf.patch_uv[m] = Eigen::Vector2d(d.dot(tu), d.dot(tv));
      buf.patch_members[m++] = j;
    }
    if (m < 2) continue;  // a lone point: nothing to twist about
    Eigen::Vector2d centroid;
    const double scale = patch_scale(buf.patch_uv.data(), m, buf.patch_order.data(),
                                     buf.patch_angle.data(), centroid);
    visit(m, Eigen::Vector3d(first.position_m + centroid.x() * tu + centroid.y() * tv), scale);
  }
}

// Twist model (settings.hpp, FrictionModel::twist): two rows per patch with friction,
//   +-(twisting moment about c) - sum_i mu_i s |r_i - c| N_i + sigma = 0,  sigma >= 0,
// the moment of a generator g at r_i being ((r_i - c) x g) . n (its normal part has none) and
// its N being n . g = 1; divided by the length scale like the torque rows. Fills buf.twist_*
// for the members and returns the number of rows, numbered from `first_row`.
int twist_rows(const StabilityProblem& p, int first_row, detail::StabilityBuffers& buf) {
  const int n = static_cast<int>(p.contacts.size());
  for (int i = 0; i < n; ++i) buf.twist_row[i] = -1;
  int rows = 0;
  for_each_patch(p, buf, [&](int m, const Eigen::Vector3d& c, double scale) {
    if (scale == 1.0) return;  // a point: no twisting moment about it
    bool friction = false;
    for (int q = 0; q < m; ++q)
      friction = friction || pyramid_mu(p.contacts[buf.patch_members[q]].mu) > 0.0;
    if (!friction) return;
    for (int q = 0; q < m; ++q) {
      const int j = buf.patch_members[q];
      buf.twist_row[j] = first_row + rows;
      buf.twist_arm[j] = p.contacts[j].position_m - c;
      buf.twist_reach[j] = scale * buf.twist_arm[j].stableNorm();
    }
    buf.bound_N[first_row + rows - 6] = 0.0;
    buf.bound_N[first_row + rows + 1 - 6] = 0.0;
    rows += 2;
  });
  return rows;
}

// The verdict system: A (6 + n_bounded + n_twist rows; generator columns, then one slack column
// per bound or twist row) and b in the workspace, plus the scaled gravity and operation wrenches (torque rows
// about the COM divided by length_m). The margin LP appends the operation column at `cols`.
struct Built {
  int rows = 0;
  int cols = 0;
  int bound_rows = 0;  ///< rows 6 .. 5 + bound_rows bound normal forces; the rest are twist rows
  double length_m = 1.0;
  Eigen::Matrix<double, 6, 1> w_op = Eigen::Matrix<double, 6, 1>::Zero();       // scaled
  Eigen::Matrix<double, 6, 1> w_gravity = Eigen::Matrix<double, 6, 1>::Zero();  // scaled
  bool finite = true;  ///< false when building overflowed (the check is a numerical failure)
  /// Some contact's friction acts away from its position (buf.has_fric); false: the paper's
  /// corner model, the original fast path.
  bool friction_points = false;
};

Built build_system(const StabilityProblem& p, int k, bool friction_points, bool twist,
                   detail::StabilityBuffers& buf) {
  Built out;
  out.friction_points = friction_points;
  const int n = static_cast<int>(p.contacts.size());
  // stableNorm: coordinates above ~1e154 would overflow norm()'s sum of squares (the torque rows
  // were then divided by infinity, i.e. dropped: a 1 N push at x = 1e200 came out "stable").
  double length = (p.point_m - p.com_m).stableNorm();
  for (const PointContact& c : p.contacts)
    length = std::max(length, (c.position_m - p.com_m).stableNorm());
  if (friction_points) {
    for (int i = 0; i < n; ++i)
      if (buf.has_fric[i]) length = std::max(length, buf.r_fric[i].stableNorm());
  }
  if (!(length > 1e-12)) length = 1.0;
  out.length_m = length;
  const double inv_l = 1.0 / length;

  // One bound row per ungrouped bounded contact and per limit group (the first member's row).
  int n_bounded = 0;
  for (int i = 0; i < n; ++i) {
    const PointContact& c = p.contacts[i];
    buf.bound_row[i] = -1;
    if (!c.max_normal_force_N) continue;
    if (c.limit_group >= 0) {
      for (int j = 0; j < i; ++j) {
        if (p.contacts[j].limit_group == c.limit_group) {
          buf.bound_row[i] = buf.bound_row[j];
          break;
        }
      }
    }
    if (buf.bound_row[i] < 0) {
      buf.bound_N[n_bounded] = *c.max_normal_force_N;
      buf.bound_row[i] = 6 + n_bounded++;
    }
  }
  out.bound_rows = n_bounded;
  int n_twist = 0;
  if (twist) {
    n_twist = twist_rows(p, 6 + n_bounded, buf);
  } else {
    for (int i = 0; i < n; ++i) buf.twist_row[i] = -1;
  }
  out.rows = 6 + n_bounded + n_twist;
  const int lda = buf.lda;
  double* a = buf.a.data();

  int col = 0;
  for (int i = 0; i < n; ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d nrm = c.normal.stableNormalized();
    Eigen::Vector3d tu, tv;
    tangent_basis(nrm, tu, tv);
    const Eigen::Vector3d r = c.position_m - p.com_m;
    if (!r.allFinite()) out.finite = false;
    const double mu = pyramid_mu(c.mu);
    buf.normal[i] = nrm;
    buf.tangent_u[i] = tu;
    buf.tangent_v[i] = tv;
    buf.r_com[i] = r;
    buf.first_col[i] = col;
    const int gens = mu > 0.0 ? k : 1;
    buf.n_gen[i] = gens;
    const bool moved = friction_points && buf.has_fric[i] && mu > 0.0;
    if (moved && !buf.r_fric[i].allFinite()) out.finite = false;
    for (int j = 0; j < gens; ++j) {
      const Eigen::Vector3d g =
          mu > 0.0 ? Eigen::Vector3d(nrm + mu * (buf.cos_t[j] * tu + buf.sin_t[j] * tv)) : nrm;
      // Patch friction (header): the tangential part g - n acts at the friction point.
      const Eigen::Vector3d m =
          moved ? Eigen::Vector3d((r.cross(nrm) + buf.r_fric[i].cross(g - nrm)) * inv_l)
                : Eigen::Vector3d(r.cross(g) * inv_l);
      double* column = a + static_cast<long>(col) * lda;
      for (int q = 0; q < out.rows; ++q) column[q] = 0.0;
      column[0] = g.x();
      column[1] = g.y();
      column[2] = g.z();
      column[3] = m.x();
      column[4] = m.y();
      column[5] = m.z();
      if (buf.bound_row[i] >= 0) column[buf.bound_row[i]] = 1.0;
      if (buf.twist_row[i] >= 0) {
        const double moment = buf.twist_arm[i].cross(g).dot(nrm) * inv_l;
        const double bound = mu * buf.twist_reach[i] * inv_l;
        column[buf.twist_row[i]] = moment - bound;
        column[buf.twist_row[i] + 1] = -moment - bound;
      }
      ++col;
    }
  }
  // Slack columns of the bound and twist rows.
  for (int r = 0; r < n_bounded + n_twist; ++r) {
    double* column = a + static_cast<long>(col) * lda;
    for (int q = 0; q < out.rows; ++q) column[q] = 0.0;
    column[6 + r] = 1.0;
    buf.b[6 + r] = buf.bound_N[r];
    ++col;
  }
  out.cols = col;

  // Gravity at the COM (no torque about it); the operation's wrench moved to the COM.
  const Eigen::Vector3d fg = p.mass_kg * p.gravity_mps2;
  const Eigen::Vector3d& f = p.wrench_at_point.force_N;
  const Eigen::Vector3d tq = (p.wrench_at_point.torque_Nm + (p.point_m - p.com_m).cross(f)) * inv_l;
  out.w_gravity << fg, 0.0, 0.0, 0.0;
  out.w_op << f, tq;
  for (int q = 0; q < 6; ++q) buf.b[q] = -(out.w_gravity[q] + out.w_op[q]);
  // Finite inputs whose products overflow (mass 1e300 times gravity 1e10, a contact at 1e308
  // from a COM at -1e308): no verdict can be trusted.
  if (!std::isfinite(length) || !out.w_gravity.allFinite() || !out.w_op.allFinite())
    out.finite = false;
  for (int q = 0; q < 6; ++q)
    if (!std::isfinite(buf.b[q])) out.finite = false;
  return out;
}

double inf_norm(const double* v, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

// Largest s >= 0 with A x + s [w_op; 0] = [-w_gravity; F], x >= 0 (LP, own simplex).
double stability_margin(const Built& sys,
                        const StabilitySettings& settings, detail::StabilityBuffers& buf,
                        bool& failed) {
  failed = false;
  const int rows = sys.rows;
  const int cols = sys.cols;
  double* a = buf.a.data();
  for (int q = 0; q < 6; ++q) buf.b[q] = -sys.w_gravity[q];
  for (int q = 6; q < rows; ++q) buf.b[q] = buf.bound_N[q - 6];
  // Right-hand side scaled to unit size (x scales with it; s' below too), so that huge loads
  // (1e160 N and up) do not overflow the simplex's products.
  double rhs_scale = inf_norm(buf.b.data(), rows);
  if (!(rhs_scale > 0.0)) rhs_scale = 1.0;
  for (int q = 0; q < rows; ++q) buf.b[q] /= rhs_scale;
  LpOptions lp_options;
  lp_options.feasibility_tolerance = settings.feasibility_tolerance;
  lp_options.max_iterations = settings.max_iterations_factor * (rows + cols + 1) + 50;
  const double wn = sys.w_op.stableNorm();  // norm() overflows from about 1e154 N
  if (wn == 0.0) {
    // Zero operation wrench: any scale works iff gravity alone is held.
    const LpResult r = buf.lp.feasibility(a, buf.lda, rows, cols, buf.b.data(), nullptr, lp_options);
    if (r.status == LpStatus::max_iterations) failed = true;
    return r.status == LpStatus::optimal ? std::numeric_limits<double>::infinity()
                                         : -std::numeric_limits<double>::infinity();
  }
  // Column for s' = s * |w_op| (unit column keeps the tableau well scaled).
  double* column = a + static_cast<long>(cols) * buf.lda;
  for (int q = 0; q < rows; ++q) column[q] = 0.0;
  for (int q = 0; q < 6; ++q) column[q] = sys.w_op[q] / wn;
  for (int j = 0; j < cols; ++j) buf.cost[j] = 0.0;
  buf.cost[cols] = -1.0;
  const LpResult r = buf.lp.minimize(a, buf.lda, rows, cols + 1, buf.b.data(), buf.cost.data(),
                                     buf.x.data(), lp_options);
  switch (r.status) {
    case LpStatus::optimal: {
      const double s_scaled = std::max(0.0, buf.x[cols]);  // the simplex may leave -0
      return s_scaled == 0.0 ? 0.0 : s_scaled * rhs_scale / wn;
    }
    case LpStatus::unbounded: return std::numeric_limits<double>::infinity();
    case LpStatus::infeasible: return -std::numeric_limits<double>::infinity();
    case LpStatus::max_iterations: break;
  }
  failed = true;
  return std::numeric_limits<double>::quiet_NaN();
}

// Eq. 2a: min sum_i |f_i|^2 subject to (2b) and f_i in its pyramid (and normal bound).
// Variables y: 3 per contact with mu > 0 (the force itself), 1 with mu = 0 (the normal force).
// The equalities E y = beta are eliminated exactly: with E^T Pi = Q R (Householder QR with
// column pivoting, rank r), y = Q [u; z] where R1^T u = Pi^T beta fixes the row-space part and z
// is free; |y|^2 = |u|^2 + |z|^2. The inequalities G y >= h become G Q2 z >= h - G Q1 u, a
// least-distance program min |z| solved exactly by one NNLS (Lawson-Hanson ch. 23, LDP).
bool min_norm_forces(const StabilityProblem& p, const Built& sys, int k,
                     detail::StabilityBuffers& buf, std::vector<Eigen::Vector3d>& forces) {
  const int n = static_cast<int>(p.contacts.size());
  forces.assign(n, Eigen::Vector3d::Zero());
  if (n == 0) return true;
  const double inv_l = 1.0 / sys.length_m;
  // Variable layout.
  int dim = 0;
  for (int i = 0; i < n; ++i) dim += pyramid_mu(p.contacts[i].mu) > 0.0 ? 3 : 1;
  // Right-hand side beta = -(w_gravity + w_op), and a force scale.
  double beta[6];
  for (int q = 0; q < 6; ++q) beta[q] = -(sys.w_gravity[q] + sys.w_op[q]);
  double fscale = inf_norm(beta, 6);
  for (const PointContact& c : p.contacts)
    if (c.max_normal_force_N) fscale = std::max(fscale, *c.max_normal_force_N);
  if (fscale == 0.0) return true;  // nothing to resist, no bound active: all forces zero
  for (double& v : beta) v /= fscale;

  // E^T (dim x 6), column-major with ld = dim; inequality rows G (row-major) and h.
  double* et = buf.et.data();
  double* gin = buf.gin.data();
  double* hin = buf.hin.data();
  int var = 0;
  int mi = 0;
  for (int i = 0; i < n; ++i) {
    const PointContact& c = p.contacts[i];
    const Eigen::Vector3d& nrm = buf.normal[i];
    const Eigen::Vector3d& r = buf.r_com[i];
    const double mu = pyramid_mu(c.mu);
    const int d = mu > 0.0 ? 3 : 1;
    const bool moved = sys.friction_points && buf.has_fric[i] && d == 3;
    for (int e = 0; e < d; ++e) {
      const Eigen::Vector3d dir = d == 3 ? Eigen::Vector3d::Unit(e) : nrm;
      // Patch friction: the normal part (n . e) n of the unit force e acts at r, the rest at the
      // friction point.
      const Eigen::Vector3d m =
          moved ? Eigen::Vector3d((r.cross(nrm[e] * nrm) +
                                   buf.r_fric[i].cross(dir - nrm[e] * nrm)) * inv_l)
                : Eigen::Vector3d(r.cross(dir) * inv_l);
      for (int q = 0; q < 3; ++q) et[(var + e) + q * dim] = dir[q];
      for (int q = 0; q < 3; ++q) et[(var + e) + (q + 3) * dim] = m[q];
    }
    auto new_row = [&]() {
      double* row = gin + static_cast<long>(mi) * dim;
      for (int j = 0; j < dim; ++j) row[j] = 0.0;
      return row;
    };
    if (d == 3) {
      const Eigen::Vector3d& tu = buf.tangent_u[i];
      const Eigen::Vector3d& tv = buf.tangent_v[i];
      for (int j = 0; j < k; ++j) {
        const Eigen::Vector3d g0 = nrm + mu * (buf.cos_t[j] * tu + buf.sin_t[j] * tv);
        const Eigen::Vector3d g1 = nrm + mu * (buf.cos_t[j + 1] * tu + buf.sin_t[j + 1] * tv);
        Eigen::Vector3d face = g0.cross(g1);
        if (face.dot(nrm) < 0.0) face = -face;
        face.normalize();
        double* row = new_row();
        for (int q = 0; q < 3; ++q) row[var + q] = face[q];
        hin[mi++] = 0.0;
      }
    } else {
      double* row = new_row();
      row[var] = 1.0;
      hin[mi++] = 0.0;
    }
    buf.first_var[i] = var;
    var += d;
  }
  // Normal-force bounds, one row per bound row of the verdict system: -sum n_i . f_i >= -F over
  // the contacts sharing it (a limit group) or the contact alone.
  for (int r = 6; r < 6 + sys.bound_rows; ++r) {
    double* row = gin + static_cast<long>(mi) * dim;
    for (int j = 0; j < dim; ++j) row[j] = 0.0;
    for (int i = 0; i < n; ++i) {
      if (buf.bound_row[i] != r) continue;
      const int v0 = buf.first_var[i];
      if (pyramid_mu(p.contacts[i].mu) > 0.0) {
        for (int q = 0; q < 3; ++q) row[v0 + q] = -buf.normal[i][q];
      } else {
        row[v0] = -1.0;
      }
    }
    hin[mi++] = -buf.bound_N[r - 6] / fscale;
  }
  // Twist rows (twist_rows): f . (mu s |r - c| n -+ n x (r - c)) >= 0 summed over the patch.
  for (int r = 6 + sys.bound_rows; r < sys.rows; r += 2) {
    double* plus = gin + static_cast<long>(mi) * dim;
    double* minus = plus + dim;
    for (int j = 0; j < 2 * dim; ++j) plus[j] = 0.0;
    for (int i = 0; i < n; ++i) {
      if (buf.twist_row[i] != r || pyramid_mu(p.contacts[i].mu) == 0.0) continue;
      const Eigen::Vector3d& nrm = buf.normal[i];
      const Eigen::Vector3d bound = pyramid_mu(p.contacts[i].mu) * buf.twist_reach[i] * nrm;
      const Eigen::Vector3d lever = nrm.cross(buf.twist_arm[i]);
      for (int q = 0; q < 3; ++q) {
        plus[buf.first_var[i] + q] = bound[q] - lever[q];
        minus[buf.first_var[i] + q] = bound[q] + lever[q];
      }
    }
    hin[mi++] = 0.0;
    hin[mi++] = 0.0;
  }

  // Householder QR with column pivoting of E^T (dim x 6).
  double max_norm = 0.0;
  for (int q = 0; q < 6; ++q) {
    double s = 0.0;
    for (int j = 0; j < dim; ++j) s += et[j + q * dim] * et[j + q * dim];
    max_norm = std::max(max_norm, std::sqrt(s));
    buf.perm[q] = q;
  }
  int rank = 0;
  const int kmax = std::min(6, dim);
  for (int kk = 0; kk < kmax; ++kk) {
    // Pivot: the remaining column of largest remaining norm (recomputed, cheap here).
    int best = -1;
    double best_norm = 0.0;
    for (int q = kk; q < 6; ++q) {
      double s = 0.0;
      for (int j = kk; j < dim; ++j) s += et[j + q * dim] * et[j + q * dim];
      if (s > best_norm) {
        best_norm = s;
        best = q;
      }
    }
    if (best < 0 || std::sqrt(best_norm) <= 1e-10 * max_norm) break;
    if (best != kk) {
      for (int j = 0; j < dim; ++j) std::swap(et[j + kk * dim], et[j + best * dim]);
      std::swap(buf.perm[kk], buf.perm[best]);
    }
    double* v = et + kk * dim;
    const double alpha = v[kk];
    double xn2 = 0.0;
    for (int j = kk + 1; j < dim; ++j) xn2 += v[j] * v[j];
    if (xn2 == 0.0) {
      buf.tau[kk] = 0.0;
    } else {
      const double beta_h = -std::copysign(std::sqrt(alpha * alpha + xn2), alpha);
      buf.tau[kk] = (beta_h - alpha) / beta_h;
      const double scal = 1.0 / (alpha - beta_h);
      for (int j = kk + 1; j < dim; ++j) v[j] *= scal;
      v[kk] = beta_h;
      for (int q = kk + 1; q < 6; ++q) {
        double* y = et + q * dim;
        double dot = y[kk];
        for (int j = kk + 1; j < dim; ++j) dot += v[j] * y[j];
        dot *= buf.tau[kk];
        y[kk] -= dot;
        for (int j = kk + 1; j < dim; ++j) y[j] -= dot * v[j];
      }
    }
    ++rank;
  }
  // Apply H_kk (stored in column kk of et) to a vector y of length dim.
  auto apply_h = [&](int kk, double* y) {
    if (buf.tau[kk] == 0.0) return;
    const double* v = et + kk * dim;
    double dot = y[kk];
    for (int j = kk + 1; j < dim; ++j) dot += v[j] * y[j];
    dot *= buf.tau[kk];
    y[kk] -= dot;
    for (int j = kk + 1; j < dim; ++j) y[j] -= dot * v[j];
  };

  // R1^T u = Pi^T beta (forward substitution; R1 = rank x 6 upper part of et).
  double u[6] = {0, 0, 0, 0, 0, 0};
  for (int q = 0; q < rank; ++q) {
    double s = beta[buf.perm[q]];
    for (int l = 0; l < q; ++l) s -= et[l + q * dim] * u[l];
    u[q] = s / et[q + q * dim];
  }
  // f0 = Q [u; 0].
  double* y = buf.y.data();
  for (int j = 0; j < dim; ++j) y[j] = j < rank ? u[j] : 0.0;
  for (int kk = rank - 1; kk >= 0; --kk) apply_h(kk, y);

  // LDP data: column i of (free + 1) x mi matrix = [(Q^T g_i)[rank..dim); h_i - g_i . f0].
  const int free_dim = dim - rank;
  const int ld = free_dim + 1;
  double* ldp = buf.ldp.data();
  double* tmp = buf.tmp.data();
  for (int row = 0; row < mi; ++row) {
    const double* g = gin + static_cast<long>(row) * dim;
    double gf0 = 0.0;
    for (int j = 0; j < dim; ++j) {
      tmp[j] = g[j];
      gf0 += g[j] * y[j];
    }
    for (int kk = 0; kk < rank; ++kk) apply_h(kk, tmp);
    double* column = ldp + static_cast<long>(row) * ld;
    for (int j = 0; j < free_dim; ++j) column[j] = tmp[rank + j];
    column[free_dim] = hin[row] - gf0;
  }
  for (int j = 0; j < free_dim; ++j) buf.ldp_rhs[j] = 0.0;
  buf.ldp_rhs[free_dim] = 1.0;
  NnlsOptions options;
  options.tolerance = 1e-13;
  options.max_iterations = 10 * (mi + ld) + 20;
  const NnlsResult res =
      buf.ldp_nnls.solve(ldp, ld, ld, mi, buf.ldp_rhs.data(), buf.u.data(), options);
  if (res.status == NnlsStatus::max_iterations) return false;
  // Residual r = E' u - e_last; z = -r[0..free) / r_last.
  double* resid = tmp;  // free_dim <= dim entries; tmp is no longer needed
  double r_last = -1.0;
  for (int j = 0; j < free_dim; ++j) resid[j] = 0.0;
  for (int row = 0; row < mi; ++row) {
    const double w = buf.u[row];
    if (w == 0.0) continue;
    const double* column = ldp + static_cast<long>(row) * ld;
    for (int j = 0; j < free_dim; ++j) resid[j] += w * column[j];
    r_last += w * column[free_dim];
  }
  if (!(std::abs(r_last) > 1e-14)) return false;  // LDP infeasible: inconsistent with verdict
  // y = Q [u; z] = f0 + Q [0; z].
  double* qz = buf.x.data();  // length >= dim (x holds >= contacts * edges values)
  for (int j = 0; j < dim; ++j) qz[j] = j < rank ? 0.0 : -resid[j - rank] / r_last;
  for (int kk = rank - 1; kk >= 0; --kk) apply_h(kk, qz);
  var = 0;
  for (int i = 0; i < n; ++i) {
    if (pyramid_mu(p.contacts[i].mu) > 0.0) {
      forces[i] = fscale * Eigen::Vector3d(y[var] + qz[var], y[var + 1] + qz[var + 1],
                                           y[var + 2] + qz[var + 2]);
      var += 3;
    } else {
      forces[i] = fscale * (y[var] + qz[var]) * buf.normal[i];
      var += 1;
    }
  }
  return true;
}

// Distributions for commanded press forces (execute/candidate_check.hpp, PressForce::robust).

// Per contact force sum_j x_j g_j * scale of the generator weights x (the columns of A).
void forces_from_weights(int n, const detail::StabilityBuffers& buf, const double* x, double add,
                         double scale, std::vector<Eigen::Vector3d>& forces) {
  forces.assign(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < buf.n_gen[i]; ++j) {
      const int col = buf.first_col[i] + j;
      const double* g = buf.a.data() + static_cast<long>(col) * buf.lda;
      forces[i] += (x[col] + add) * scale * Eigen::Vector3d(g[0], g[1], g[2]);
    }
  }
}

// The margin LP's right-hand-side scale (as stability_margin computes it).
double margin_rhs_scale(const Built& sys, const detail::StabilityBuffers& buf) {
  double m = 0.0;
  for (int q = 0; q < 6; ++q) m = std::max(m, std::abs(sys.w_gravity[q]));
  for (int q = 6; q < sys.rows; ++q) m = std::max(m, std::abs(buf.bound_N[q - 6]));
  return m > 0.0 ? m : 1.0;
}

// max t s.t. A (x' + t e) = b, x' >= 0, t <= max|b|, e = 1 on every generator and slack column
// (the problem at s = 1; allocates: opt-in, off the fast path). Returns false when infeasible.
bool interior_distribution(const StabilityProblem& p, const Built& sys,
                           const StabilitySettings& settings, const detail::StabilityBuffers& buf,
                           std::vector<Eigen::Vector3d>& forces, double& slack_N) {
  const int rows = sys.rows + 1;  // + the cap row
  const int cols = sys.cols + 2;  // + t, + the cap's slack
  std::vector<double> b(rows, 0.0);
  for (int q = 0; q < 6; ++q) b[q] = -(sys.w_gravity[q] + sys.w_op[q]);
  for (int q = 6; q < sys.rows; ++q) b[q] = buf.bound_N[q - 6];
  double scale = inf_norm(b.data(), sys.rows);
  if (!(scale > 0.0)) scale = 1.0;
  for (double& v : b) v /= scale;
  b[rows - 1] = 1.0;  // t <= max|b| (scaled: 1)
  std::vector<double> m(static_cast<size_t>(rows) * cols, 0.0);
  for (int j = 0; j < sys.cols; ++j) {
    const double* src = buf.a.data() + static_cast<long>(j) * buf.lda;
    for (int q = 0; q < sys.rows; ++q) {
      m[q + static_cast<size_t>(j) * rows] = src[q];
      m[q + static_cast<size_t>(sys.cols) * rows] += src[q];  // column of t: A e
    }
  }
  m[(rows - 1) + static_cast<size_t>(sys.cols) * rows] = 1.0;
  m[(rows - 1) + static_cast<size_t>(sys.cols + 1) * rows] = 1.0;
  std::vector<double> cost(cols, 0.0), x(cols, 0.0);
  cost[sys.cols] = -1.0;
  LpOptions lp_options;
  lp_options.feasibility_tolerance = settings.feasibility_tolerance;
  lp_options.max_iterations = settings.max_iterations_factor * (rows + cols + 1) + 50;
  DenseLp lp(rows, cols);
  const LpResult r = lp.minimize(m.data(), rows, rows, cols, b.data(), cost.data(), x.data(),
                                 lp_options);
  if (r.status != LpStatus::optimal) return false;
  const double t = std::max(0.0, x[sys.cols]);
  forces_from_weights(static_cast<int>(p.contacts.size()), buf, x.data(), t, scale, forces);
  slack_N = t * scale;
  return true;
}

// Integral of |x| over the triangle (0, a, b), the origin inside the polygon whose edge a-b is:
// in polar form int rho^3 / 3 dtheta with rho = d / cos, (d t rho + d^3 asinh(t / d)) / 6
// between the edge's ends (t along the edge from the foot of the perpendicular, d its distance).
double edge_distance_integral(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double len = e.norm();
  if (!(len > 0.0)) return 0.0;
  const Eigen::Vector2d u = e / len;
  const double d = std::abs(a.x() * u.y() - a.y() * u.x());
  if (!(d > 1e-15 * len)) return 0.0;
  const double t1 = a.dot(u);
  const double t2 = b.dot(u);
  const double r1 = std::hypot(d, t1);
  const double r2 = std::hypot(d, t2);
  return (d * (t2 * r2 - t1 * r1) + d * d * d * (std::asinh(t2 / d) - std::asinh(t1 / d))) / 6.0;
}

// Patch friction scale s = r_mean(area) / r_mean(corners) of the convex polygon pts[0..m)
// (any order; `order` and `angle` are scratch of m entries). Sets `centroid` to the area
// centroid. No allocation.
double patch_scale(const Eigen::Vector2d* pts, int m, int* order, double* angle,
                   Eigen::Vector2d& centroid) {
  centroid = Eigen::Vector2d::Zero();
  if (m <= 0) return 1.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int j = 0; j < m; ++j) mean += pts[j];
  mean /= m;
  double extent = 0.0;
  for (int j = 0; j < m; ++j) extent = std::max(extent, (pts[j] - mean).norm());
  centroid = mean;
  if (!(extent > 0.0)) return 1.0;  // a point: nothing to twist about
  // Counter-clockwise order around the vertex mean (insertion sort: m is a handful).
  for (int j = 0; j < m; ++j) {
    order[j] = j;
    angle[j] = std::atan2(pts[j].y() - mean.y(), pts[j].x() - mean.x());
  }
  for (int j = 1; j < m; ++j) {
    const int o = order[j];
    int q = j - 1;
    while (q >= 0 && angle[order[q]] > angle[o]) {
      order[q + 1] = order[q];
      --q;
    }
    order[q + 1] = o;
  }
  // Shoelace area and centroid, relative to the mean.
  double area2 = 0.0;
  Eigen::Vector2d c6 = Eigen::Vector2d::Zero();
  for (int j = 0; j < m; ++j) {
    const Eigen::Vector2d a = pts[order[j]] - mean;
    const Eigen::Vector2d b = pts[order[(j + 1) % m]] - mean;
    const double cr = a.x() * b.y() - a.y() * b.x();
    area2 += cr;
    c6 += (a + b) * cr;
  }
  double corner_mean = 0.0;
  if (area2 > 1e-12 * extent * extent) {
    const Eigen::Vector2d c = c6 / (3.0 * area2);  // relative to the mean
    centroid = mean + c;
    // Integral of |x - c| over the polygon: per edge (a, b), the triangle (c, a, b).
    double integral = 0.0;
    for (int j = 0; j < m; ++j) {
      integral +=
          edge_distance_integral(pts[order[j]] - mean - c, pts[order[(j + 1) % m]] - mean - c);
    }
    const double area = 0.5 * area2;
    for (int j = 0; j < m; ++j) corner_mean += (pts[j] - centroid).norm();
    corner_mean /= m;
    return corner_mean > 0.0 ? (integral / area) / corner_mean : 1.0;
  }
  // Degenerate (collinear): a uniformly loaded segment between the two farthest points; its
  // mean distance from the midpoint is a quarter of its length.
  int i0 = 0, i1 = 0;
  double best = -1.0;
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b) {
      const double dd = (pts[a] - pts[b]).squaredNorm();
      if (dd > best) {
        best = dd;
        i0 = a;
        i1 = b;
      }
    }
  centroid = 0.5 * (pts[i0] + pts[i1]);
  for (int j = 0; j < m; ++j) corner_mean += (pts[j] - centroid).norm();
  corner_mean /= m;
  return corner_mean > 0.0 ? 0.25 * std::sqrt(best) / corner_mean : 1.0;
}

// Friction points of the contacts (header "Patch friction"): explicit friction_point_m first,
// then, under the patch model, every patch member without one. Fills buf.r_fric / has_fric and
// returns whether any contact's friction acts away from its position. No allocation.
bool friction_points(const StabilityProblem& p, const StabilitySettings& settings,
                     detail::StabilityBuffers& buf) {
  const int n = static_cast<int>(p.contacts.size());
  // The patch and pressure models write their points on top of these: fresh for every contact.
  const bool model_points = settings.friction_model == FrictionModel::patch ||
                            settings.friction_model == FrictionModel::pressure;
  if (!model_points) {  // the default: read-only scan
    bool explicit_point = false;
    for (const PointContact& c : p.contacts) explicit_point = explicit_point || c.friction_point_m;
    if (!explicit_point) return false;
  }
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const PointContact& c = p.contacts[i];
    buf.has_fric[i] = 0;
    if (c.friction_point_m && *c.friction_point_m != c.position_m) {
      buf.has_fric[i] = 1;
      buf.r_fric[i] = *c.friction_point_m - p.com_m;
      any = true;
    }
  }
  if (settings.friction_model != FrictionModel::patch) return any;
  for_each_patch(p, buf, [&](int m, const Eigen::Vector3d& c3, double scale) {
    if (scale == 1.0) return;
    for (int q = 0; q < m; ++q) {
      const int j = buf.patch_members[q];
      const PointContact& c = p.contacts[j];
      if (c.friction_point_m) continue;  // explicit point wins
      const Eigen::Vector3d fp = c3 + scale * (c.position_m - c3);
      if (fp == c.position_m) continue;
      buf.r_fric[j] = fp - p.com_m;
      buf.has_fric[j] = 1;
      any = true;
    }
  });
  return any;
}

// Mean distance from the origin of the part of the convex polygon poly[0..m) (counter-clockwise)
// that is point-symmetric about the origin: the polygon clipped by its own reflection through
// it (Sutherland-Hodgman). The origin must lie in the polygon. A sub-patch of no area (the
// origin on the boundary) is a segment or a point: a uniform segment of half-length h has mean
// distance h / 2. NaN for more than kMaxSymmetric vertices (the caller keeps the patch scale).
// No allocation.
constexpr int kMaxSymmetric = 16;
double symmetric_mean_distance(const Eigen::Vector2d* poly, int m) {
  if (m > kMaxSymmetric) return std::numeric_limits<double>::quiet_NaN();
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  std::array<Eigen::Vector2d, 2 * kMaxSymmetric + 2> buf_a, buf_b;
  Eigen::Vector2d* in = buf_a.data();
  Eigen::Vector2d* out = buf_b.data();
  int k = m;
  for (int j = 0; j < m; ++j) in[j] = poly[j];
  double extent = 0.0;
  for (int j = 0; j < m; ++j) extent = std::max(extent, poly[j].norm());
  if (!(extent > 0.0)) return 0.0;
  // Clip by each edge of the reflected polygon -poly (counter-clockwise as well): keep the left.
  for (int e = 0; e < m && k > 0; ++e) {
    const Eigen::Vector2d c1 = -poly[e];
    const Eigen::Vector2d c2 = -poly[(e + 1) % m];
    const Eigen::Vector2d dir = c2 - c1;
    const double tol = 1e-12 * extent * extent;
    int kk = 0;
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector2d& a = in[j];
      const Eigen::Vector2d& b = in[(j + 1) % k];
      const double da = cross(dir, a - c1);
      const double db = cross(dir, b - c1);
      if (da >= -tol) out[kk++] = a;
      if ((da >= -tol) != (db >= -tol) && kk < 2 * kMaxSymmetric + 2)
        out[kk++] = a + (b - a) * (da / (da - db));
      if (kk >= 2 * kMaxSymmetric + 1) break;
    }
    std::swap(in, out);
    k = kk;
  }
  if (k == 0) return 0.0;
  double area2 = 0.0;
  for (int j = 0; j < k; ++j) area2 += cross(in[j], in[(j + 1) % k]);
  if (!(area2 > 1e-12 * extent * extent)) {
    double half = 0.0;
    for (int j = 0; j < k; ++j) half = std::max(half, in[j].norm());
    return 0.5 * half;
  }
  // Integral of |x| over the polygon: the triangle (0, a, b) per edge (a, b).
  double integral = 0.0;
  for (int j = 0; j < k; ++j) integral += edge_distance_integral(in[j], in[(j + 1) % k]);
  return integral / (0.5 * area2);
}

// Pressure model (FrictionModel::pressure): each patch member without its own friction_point_m
// gets the friction point P + s_P (r - P), P the centre of the patch's normal forces in the
// margin LP's optimum held in buf.x (its centroid when the patch carries none), s_P the mean
// distance from P of the patch's part symmetric about P (symmetric_mean_distance) over the
// members' mean distance from P: a patch pressed off its centre twists about as the uniformly
// pressed region around P, down to a line or a point as P reaches an edge or a corner (the
// patch scale itself when P is the centre of a symmetric patch). A function of P alone, so the
// centres' fixed point is the model's. The other contacts keep what friction_points set.
// Returns the largest move of a centre since the previous call (infinity on the `first`). No
// allocation.
double pressure_friction_points(const StabilityProblem& p, detail::StabilityBuffers& buf,
                                bool first) {
  double shift = first ? std::numeric_limits<double>::infinity() : 0.0;
  for_each_patch(p, buf, [&](int m, const Eigen::Vector3d& c, double scale) {
    if (scale == 1.0) return;
    double total_N = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int q = 0; q < m; ++q) {
      const int j = buf.patch_members[q];
      double normal = 0.0;  // n . g = 1 for every generator: the weights sum to the normal force
      for (int e = 0; e < buf.n_gen[j]; ++e) normal += buf.x[buf.first_col[j] + e];
      normal = std::max(normal, 0.0);
      total_N += normal;
      moment += normal * p.contacts[j].position_m;
    }
    const Eigen::Vector3d centre = total_N > 0.0 ? Eigen::Vector3d(moment / total_N) : c;
    // The members about P in the patch plane, counter-clockwise (patch_scale left their order
    // in buf.patch_order; buf.patch_uv is relative to the first member).
    const PointContact& lead = p.contacts[buf.patch_members[0]];
    Eigen::Vector3d tu, tv;
    tangent_basis(lead.normal.stableNormalized(), tu, tv);
    const Eigen::Vector3d d = centre - lead.position_m;
    const Eigen::Vector2d centre_uv(d.dot(tu), d.dot(tv));
    std::array<Eigen::Vector2d, kMaxSymmetric> around;
    double member_mean = 0.0;
    for (int q = 0; q < m; ++q) member_mean += (buf.patch_uv[q] - centre_uv).norm();
    member_mean /= m;
    double scale_p = scale;
    if (m <= kMaxSymmetric && member_mean > 0.0) {
      for (int q = 0; q < m; ++q) around[q] = buf.patch_uv[buf.patch_order[q]] - centre_uv;
      const double mean = symmetric_mean_distance(around.data(), m);
      if (std::isfinite(mean)) scale_p = mean / member_mean;
    }
    for (int q = 0; q < m; ++q) {
      const int j = buf.patch_members[q];
      const PointContact& member = p.contacts[j];
      if (member.friction_point_m) continue;  // explicit point wins
      if (!first) shift = std::max(shift, (centre - buf.centre[j]).stableNorm());
      buf.centre[j] = centre;
      buf.r_fric[j] = centre + scale_p * (member.position_m - centre) - p.com_m;
      buf.has_fric[j] = 1;
    }
  });
  return shift;
}

}  // namespace

double patch_friction_scale(const std::vector<Eigen::Vector2d>& polygon_m,
                            Eigen::Vector2d* centroid_m) {
  const int m = static_cast<int>(polygon_m.size());
  std::vector<int> order(static_cast<std::size_t>(std::max(m, 1)));
  std::vector<double> angle(static_cast<std::size_t>(std::max(m, 1)));
  Eigen::Vector2d centroid;
  const double s = patch_scale(polygon_m.data(), m, order.data(), angle.data(), centroid);
  if (centroid_m) *centroid_m = centroid;
  return s;
}

StabilityResult check_stability(const StabilityProblem& problem, const StabilitySettings& settings,
                                StabilityWorkspace& workspace, const StabilityQuery& query) {
  StabilityResult result;
  if (!problem_is_finite(problem)) {
    result.status = StabilityStatus::numerical_failure;
    return result;
  }
  validate(problem, settings);
  const int k = settings.friction_edges;
  const int n = static_cast<int>(problem.contacts.size());
  workspace.reserve(n, k);
  detail::StabilityBuffers& buf = workspace.buffers();
  if (!query.want_residual && !query.want_forces && !query.want_margin && !query.want_margin_forces &&
      !query.want_interior_forces) {
    if (const int level = level_rest_verdict(problem, buf); level != 0) {
      result.status = level > 0 ? StabilityStatus::stable : StabilityStatus::unstable;
      result.residual_N = level > 0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
      return result;
    }
  }
  if (buf.trig_k != k) {
    for (int j = 0; j <= k; ++j) {
      buf.cos_t[j] = std::cos(2.0 * kPi * (j % k) / k);
      buf.sin_t[j] = std::sin(2.0 * kPi * (j % k) / k);
    }
    buf.trig_k = k;
  }
  // Default (corner model, no friction_point_m): a flag, and the original columns.
  bool moved = friction_points(problem, settings, buf);
  Built sys =
      build_system(problem, k, moved, settings.friction_model == FrictionModel::twist, buf);
  if (!sys.finite) {
    result.status = StabilityStatus::numerical_failure;
    return result;
  }
  // Pressure model: the patch model about each patch's pressure centre in the margin LP's
  // optimum, from the corner model's, re-solved until the centres stay put (header).
  // Fewer than two patch members: no patch to take a centre of, the corner model's columns
  // (problems given point by point, `holdfast check-stability`: no LP spent on them).
  const auto patch_members = std::count_if(problem.contacts.begin(), problem.contacts.end(),
                                           [](const PointContact& c) { return c.patch >= 0; });
  // Without an operation, gravity is the load scaled: the centres of the distribution that
  // holds the most weight (a carry held by one grasp: twisting about where its pads press).
  // Without a force limit either, the feasible loads are a cone: any weight or none is held, no
  // optimum to take centres from (the corner model's columns, as for an infinite margin).
  const bool pressure = settings.friction_model == FrictionModel::pressure && patch_members >= 2;
  const bool gravity_load = pressure && sys.w_op.stableNorm() == 0.0;
  if (pressure && (!gravity_load || std::any_of(problem.contacts.begin(), problem.contacts.end(),
                                                [](const PointContact& c) {
                                                  return c.max_normal_force_N.has_value();
                                                }))) {
    const auto load_margin = [&](bool& failed) {
      if (!gravity_load) return stability_margin(sys, settings, buf, failed);
      Built weight = sys;
      weight.w_op = sys.w_gravity;
      weight.w_gravity.setZero();
      return stability_margin(weight, settings, buf, failed);
    };
    double lowest = std::numeric_limits<double>::infinity();
    bool settled = false;
    double last_shift = 0.0;
    for (int it = 0; it < kPressureIterations && !settled; ++it) {
      bool failed = false;
      const double margin = load_margin(failed);
      if (failed) {
        result.status = StabilityStatus::numerical_failure;
        return result;
      }
      // +-infinity (or no load at all): no optimum distribution to take the centres from.
      if (!std::isfinite(margin)) {
        settled = true;
        break;
      }
      if (it > 0 && margin < lowest) {  // the pressure points this margin was solved with
        lowest = margin;
        std::copy_n(buf.r_fric.begin(), n, buf.r_fric_lowest.begin());
      }
      const double shift = pressure_friction_points(problem, buf, it == 0);
      moved = true;
      sys = build_system(problem, k, true, false, buf);
      if (!sys.finite) {
        result.status = StabilityStatus::numerical_failure;
        return result;
      }
      settled = shift <= 1e-12 * sys.length_m;
      last_shift = shift;
    }
    // Not settling by the cap: the centres cycle between distributions (measured: two states
    // 0.11 L apart on a rectangle_cut configuration, margins 1.21045 and 1.21077, the one the
    // cap stops at changing with the input's last ulp). Take the iteration with the smallest
    // margin: the conservative one, and less dependent on where the cap cuts the cycle.
    if (!settled && last_shift > 1e-6 * sys.length_m && std::isfinite(lowest)) {
      std::copy_n(buf.r_fric_lowest.begin(), n, buf.r_fric.begin());
    }
    sys = build_system(problem, k, moved, false, buf);  // the margin LP overwrote b
  }

  // Verdict (fast path): NNLS on A x = b, x >= 0, with b scaled to unit size (feasibility does
  // not change; loads of 1e160 N and up would otherwise overflow the solver's squares).
  const double scale = inf_norm(buf.b.data(), sys.rows);
  if (scale == 0.0) {
    result.status = StabilityStatus::stable;  // nothing to resist: h = 0
    result.residual_N = 0.0;
  } else {
    for (int q = 0; q < sys.rows; ++q) buf.b[q] /= scale;
    NnlsOptions options;
    options.stop_residual = settings.feasibility_tolerance;
    options.tolerance = settings.solver_tolerance;
    options.max_iterations = settings.max_iterations_factor * (sys.cols + 1) + 10;
    const NnlsResult r = buf.nnls.solve(buf.a.data(), buf.lda, sys.rows, sys.cols, buf.b.data(),
                                        buf.x.data(), options);
    result.residual_N = r.residual_norm * scale;
    switch (r.status) {
      case NnlsStatus::reached_target: result.status = StabilityStatus::stable; break;
      case NnlsStatus::optimal:
        result.status = r.residual_norm <= options.stop_residual ? StabilityStatus::stable
                                                                 : StabilityStatus::unstable;
        break;
      case NnlsStatus::max_iterations: {
        // Fall back to the simplex's phase 1 on the same system.
        LpOptions lp_options;
        lp_options.feasibility_tolerance = settings.feasibility_tolerance;
        const LpResult lr = buf.lp.feasibility(buf.a.data(), buf.lda, sys.rows, sys.cols,
                                               buf.b.data(), nullptr, lp_options);
        result.status = lr.status == LpStatus::optimal      ? StabilityStatus::stable
                        : lr.status == LpStatus::infeasible ? StabilityStatus::unstable
                                                            : StabilityStatus::numerical_failure;
        break;
      }
    }
  }
  if (result.status == StabilityStatus::numerical_failure) return result;

  if (query.want_margin || query.want_margin_forces) {
    bool failed = false;
    result.margin = stability_margin(sys, settings, buf, failed);
    if (failed) {
      result.status = StabilityStatus::numerical_failure;
      return result;
    }
    // The LP's optimum as forces (buf.x holds it until min_norm_forces).
    if (query.want_margin_forces && std::isfinite(result.margin) &&
        sys.w_op.stableNorm() > 0.0) {
      forces_from_weights(n, buf, buf.x.data(), 0.0, margin_rhs_scale(sys, buf),
                          result.margin_forces);
    }
  }
  // The most-interior distribution at s = 1.
  if (query.want_interior_forces && result.status == StabilityStatus::stable) {
    if (!interior_distribution(problem, sys, settings, buf, result.interior_forces,
                               result.interior_slack_N)) {
      result.interior_forces.clear();
    }
  }
  if (query.want_forces && result.status == StabilityStatus::stable) {
    if (!min_norm_forces(problem, sys, k, buf, result.forces)) {
      result.forces.clear();
      result.status = StabilityStatus::numerical_failure;
    }
  }
  return result;
}

std::vector<Eigen::Vector3d> friction_pyramid_edges(const Eigen::Vector3d& normal, double mu,
                                                    int k) {
  if (k < 3 || !(mu >= 0.0) || !(normal.stableNorm() > 0.0))
    throw std::invalid_argument("friction_pyramid_edges: expected k >= 3, mu >= 0 and a non-zero "
                                "normal, got k = " + std::to_string(k) +
                                ", mu = " + std::to_string(mu));
  const Eigen::Vector3d nrm = normal.stableNormalized();
  mu = pyramid_mu(mu);
  if (mu == 0.0) return {nrm};
  Eigen::Vector3d tu, tv;
  tangent_basis(nrm, tu, tv);
  std::vector<Eigen::Vector3d> edges;
  edges.reserve(k);
  for (int j = 0; j < k; ++j) {
    const double t = 2.0 * kPi * j / k;  // same expression as the solver's table
    edges.emplace_back(nrm + mu * (std::cos(t) * tu + std::sin(t) * tv));
  }
  return edges;
}

StabilityResult check_stability(const StabilityProblem& problem, const StabilitySettings& settings,
                                const StabilityQuery& query) {
  StabilityWorkspace workspace(static_cast<int>(problem.contacts.size()),
                               std::max(settings.friction_edges, 1));
  return check_stability(problem, settings, workspace, query);
}

}  // namespace holdfast
