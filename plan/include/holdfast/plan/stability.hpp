#pragma once
// Stability check of one contact configuration against one forceful operation (paper Sec. IV-A,
// Eq. 2): is there a contact force distribution h with
//     G h + w_gravity + w_op = 0,  every point force in its friction pyramid,
//     every bounded (robot) contact's normal force within its limit?
// On request also the min-norm distribution (Eq. 2a) and the stability margin.
//
// The problem is frame-agnostic: positions, normals, gravity, the COM and the operation's point
// and wrench must all be expressed in one frame (the object frame or the world frame).
//
// Thread safety: the functions are pure given their arguments; a StabilityWorkspace must not be
// shared between threads (one per thread).

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/settings.hpp"

namespace holdfast {

/// One point contact on the object.
struct PointContact {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  /// Unit normal pointing INTO the object (the direction the contact pushes the object).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// Coulomb friction coefficient, >= 0. mu = 0 leaves only the normal force.
  double mu = 0.5;
  /// Upper bound on the normal force (robot contacts: gripper / pressing force); none for
  /// environmental contacts.
  std::optional<double> max_normal_force_N;
  /// Contacts with the same limit_group >= 0 share ONE bound: the SUM of their normal forces is
  /// at most max_normal_force_N (every member carries the same value). This is how a finger pad
  /// is modelled: its patch's corner points pushing together with the finger's force limit (the
  /// wrench set of a convex patch under a total force bound is that of its corners under the
  /// same bound). -1: the bound, if any, is this point's own.
  int limit_group = -1;
  /// Where this point's friction (tangential) force acts, same frame as position_m; the normal
  /// force always acts at position_m. Unset (the default, the paper's model): at position_m.
  /// Moving it changes only the moment of the friction force (a point in the contact's tangent
  /// plane changes only the moment about the normal: the twisting capacity). A value equal to
  /// position_m gives the identical result to no value.
  std::optional<Eigen::Vector3d> friction_point_m;
  /// Contacts with the same patch >= 0 are the corners of ONE planar contact patch (an
  /// environmental region, a grasp pad), with one normal. Used only under
  /// StabilitySettings::friction_model == patch, which gives every member without its own
  /// friction_point_m the friction point centroid + s (position - centroid), == pressure, the
  /// same about the patch's pressure centre, and == twist, which bounds the patch's twisting
  /// moment about its centroid (settings.hpp).
  /// -1: not part of a patch. build_stability_problem (candidate.hpp) numbers the patches.
  int patch = -1;
};

/// Everything the check needs, in one frame.
struct StabilityProblem {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.81};
  std::vector<PointContact> contacts;
  /// What the tool applies to the object: force, and torque about point_m.
  Wrench wrench_at_point;
  /// Where the operation's wrench is applied.
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
};

// StabilitySettings (friction_edges, tolerances) is in holdfast/model/settings.hpp, so that a
// scene file can set it.


enum class StabilityStatus {
  stable,             ///< a distribution exists (equilibrium residual <= tolerance)
  unstable,           ///< no distribution exists (a Farkas certificate was found)
  numerical_failure,  ///< non-finite input, or a solver did not converge
};

[[nodiscard]] const char* to_string(StabilityStatus status);

/// What to compute beyond the verdict. The verdict alone is the fast path.
struct StabilityQuery {
  bool want_forces = false;  ///< min-norm distribution (Eq. 2a); only filled when stable
  bool want_margin = false;  ///< largest scale of the operation wrench still resisted
  // Distributions for commanded press forces (execute/candidate_check.hpp, PressForce::robust):
  /// The margin LP's optimal distribution (StabilityResult::margin_forces); implies want_margin.
  bool want_margin_forces = false;
  /// A most-interior distribution at s = 1 (StabilityResult::interior_forces): the solution of
  /// max t s.t. (2b), every pyramid generator weight >= t and every bound's slack >= t.
  bool want_interior_forces = false;
  /// false: the verdict may come without the solve behind it (residual_N 0 when stable, NaN
  /// when unstable). That lets a level rest be decided geometrically: gravity alone, no
  /// operation wrench, every contact unbounded and pushing straight up from one plane (a box
  /// on level supports). Eq. 2b then holds iff the COM's projection on that plane lies in the
  /// convex hull of the contact points: friction forces at one height sum to zero and make no
  /// tipping moment, so only the normal forces balance the weight. Within 1e-6 L of the hull's
  /// boundary (L the largest COM-to-contact distance) the solver still decides, so the
  /// verdicts are the solver's (tested). Only with nothing else asked for.
  bool want_residual = true;
};

struct StabilityResult {
  StabilityStatus status = StabilityStatus::numerical_failure;
  /// Largest s >= 0 such that G h + w_gravity + s * w_op = 0 is feasible (s = 1 is the problem
  /// as given). Only computed when requested, else NaN. The feasible scales form an interval
  /// [s_min, margin]; when gravity alone is held s_min = 0 and stable <=> margin >= 1 (up to
  /// tolerance). When it is not, the problem may be unstable with margin > 1 (too little of an
  /// operation that is needed to hold the object); `status` is always decided at s = 1.
  ///   +infinity: any scale is resisted (the operation pushes into the supports);
  ///   -infinity: no s >= 0 works;
  ///   NaN: not requested (or status numerical_failure).
  double margin = std::numeric_limits<double>::quiet_NaN();
  /// Per contact, the force it applies to the object (problem frame, N): the distribution with
  /// least sum of squared point forces (Eq. 2a) under the pyramids and limits. Filled only when
  /// requested and stable; empty otherwise.
  std::vector<Eigen::Vector3d> forces;
  /// Per contact, its force (problem frame, N) in the margin LP's optimum: the distribution
  /// that holds margin x the operation (G h + w_gravity + margin w_op = 0), unscaled. Filled only
  /// when want_margin_forces and the margin is finite (empty for +/-infinity, NaN).
  std::vector<Eigen::Vector3d> margin_forces;
  /// Per contact, its force (problem frame, N) in a distribution at s = 1 that maximizes the
  /// smallest of its pyramid generator weights and bound slacks (t* below; its sum of edge
  /// weights is the normal force, so t* is a normal-force slack in N). The LP also caps t at the
  /// load's size (max |b|), so that contacts able to squeeze without bound (opposed walls) stay
  /// finite. Filled only when want_interior_forces and the problem at s = 1 is feasible.
  std::vector<Eigen::Vector3d> interior_forces;
  /// The smallest slack t* of interior_forces (N); NaN when not filled.
  double interior_slack_N = std::numeric_limits<double>::quiet_NaN();
  /// Equilibrium residual of the verdict solve (N, torque rows divided by the length scale);
  /// see StabilityQuery::want_residual for a verdict without a solve.
  double residual_N = 0.0;

  [[nodiscard]] bool stable() const { return status == StabilityStatus::stable; }
};

namespace detail {
struct StabilityBuffers;
}

/// Preallocated memory for checks with up to `max_contacts` contacts and `max_friction_edges`
/// pyramid edges. After construction, check_stability() performs no heap allocation for
/// problems within these sizes (except the result's `forces` vector when forces are requested).
/// A larger problem grows the workspace (allocates once).
class StabilityWorkspace {
 public:
  explicit StabilityWorkspace(int max_contacts = 16, int max_friction_edges = 8);
  ~StabilityWorkspace();
  StabilityWorkspace(StabilityWorkspace&&) noexcept;
  StabilityWorkspace& operator=(StabilityWorkspace&&) noexcept;
  StabilityWorkspace(const StabilityWorkspace&) = delete;
  StabilityWorkspace& operator=(const StabilityWorkspace&) = delete;

  int max_contacts() const { return max_contacts_; }
  int max_friction_edges() const { return max_edges_; }
  /// Grows (never shrinks) to hold the given sizes.
  void reserve(int max_contacts, int max_friction_edges);

  detail::StabilityBuffers& buffers() { return *buffers_; }

 private:
  int max_contacts_ = 0;
  int max_edges_ = 0;
  std::unique_ptr<detail::StabilityBuffers> buffers_;
};

/// Eq. 2: the stability verdict, plus the margin and min-norm forces on request.
/// Non-finite data anywhere -> numerical_failure (never throws for data).
/// Throws std::invalid_argument for settings out of range (friction_edges < 3, tolerances <= 0).
[[nodiscard]] StabilityResult check_stability(const StabilityProblem& problem,
                                              const StabilitySettings& settings,
                                              StabilityWorkspace& workspace,
                                              const StabilityQuery& query = {});

/// Convenience overload with a temporary workspace (allocates; not for hot loops).
[[nodiscard]] StabilityResult check_stability(const StabilityProblem& problem,
                                              const StabilitySettings& settings = {},
                                              const StabilityQuery& query = {});

/// The inscribed friction pyramid the check uses for a contact: its k edges (k >= 3, or the
/// single edge `normal` when mu == 0), g_j = n + mu (cos t_j u + sin t_j v), t_j = 2 pi j / k,
/// with u, v the solver's tangent basis of the (normalized) normal. Each edge has n . g_j = 1.
[[nodiscard]] std::vector<Eigen::Vector3d> friction_pyramid_edges(const Eigen::Vector3d& normal,
                                                                  double mu, int k);

/// The patch friction model's scale for a convex planar polygon (settings.hpp, FrictionModel):
/// (mean distance of the polygon's AREA from its area centroid) / (mean distance of its
/// vertices from it). Vertices in any order (convex position; repeats allowed). A degenerate
/// polygon (collinear vertices) is taken as a uniformly loaded segment; a single point gives 1.
/// Sets centroid_m to the area centroid (the segment's midpoint / the point when degenerate).
/// A uniform square: 0.5411; a thin strip: -> 0.5.
[[nodiscard]] double patch_friction_scale(const std::vector<Eigen::Vector2d>& polygon_m,
                                          Eigen::Vector2d* centroid_m = nullptr);

/// A PROBLEM.json file (schema in docs/stability-problem.md) with its settings (the file's
/// friction_edges; the other settings keep their defaults).
struct StabilityProblemFile {
  StabilityProblem problem;
  StabilitySettings settings;
};

/// Reads PROBLEM.json. Throws holdfast::InputError naming the file, key (e.g.
/// "contacts[2].normal") and value for malformed JSON (with line), missing/unknown keys, wrong
/// types, non-finite numbers, non-unit normals (|n| - 1 > 1e-6), negative mu, mass or limits,
/// friction_edges < 3.
[[nodiscard]] StabilityProblemFile read_stability_problem(const std::string& path);
/// As read_stability_problem, from JSON text already in memory; `name_for_messages` stands for
/// the file in InputError messages.
[[nodiscard]] StabilityProblemFile parse_stability_problem(const std::string& text,
                                                           const std::string& name_for_messages);

}  // namespace holdfast
