// The candidate sampler (Alg. 1 line 1, Sec. V): placements in seeded windows along grid rows,
// per placement a family of robot choices (none, singles, pairs) evaluated by the workers and
// consumed in window order until the target (structured so that Def. 1 relates many candidates).

#include "holdfast/plan/sampler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <unordered_map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <variant>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/inverse_kinematics.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/plan/stability.hpp"
#include "seeds.hpp"

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using detail::mix_seed;

// A robot choice for one arm: none, or a site of a kind.
struct SiteRef {
  int kind = -1;  // -1 none, 0 grasp, 1 press
  int index = -1;
  bool none() const { return kind < 0; }
  bool operator<(const SiteRef& o) const { return std::tie(kind, index) < std::tie(o.kind, o.index); }
  bool operator==(const SiteRef& o) const { return kind == o.kind && index == o.index; }
};

struct PoolItem {
  int placement = -1;
  SiteRef left, right;
  /// Stable under gravity is already known (a family member with a subset of these contacts
  /// is: Def. 1, adding robot contacts only adds forces), so the check is skipped.
  bool known_stable = false;
};

enum class Verdict {
  kept, unsupported, out_of_reach, ik_failure, collision, torque,
};

struct ItemResult {
  Verdict verdict = Verdict::unsupported;
  bool gravity_stable = false;  ///< passed (or skipped as known) the gravity check
  Candidate candidate;
  AccessMask access;
};

struct StageTimes {
  double geometry = 0, ik = 0, collision = 0, torque = 0, access = 0;
};

const Pose& site_gripper_pose(const SiteTable& sites, const SiteRef& ref) {
  return ref.kind == 0 ? sites.grasp.at(static_cast<std::size_t>(ref.index)).T_object_gripper
                       : sites.press.at(static_cast<std::size_t>(ref.index)).T_object_gripper;
}

double site_opening(const SiteTable& sites, const SiteRef& ref) {
  return ref.kind == 0 ? sites.grasp.at(static_cast<std::size_t>(ref.index)).opening_m : 0.0;
}

// ---- support penetration with a prefilter --------------------------------------------------

// A support box with its inverse pose and half sizes, for the sphere prefilter.
struct SupportBox {
  Pose T_world_box = Pose::Identity();
  Pose T_box_world = Pose::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();
};

// A set of solid shapes in one frame (a gripper at a site), as boxes with enclosing spheres.
struct ShapeSet {
  std::vector<Pose> T_frame_shape;
  std::vector<Eigen::Vector3d> size_m;
  std::vector<double> radius_m;  // half the box diagonal
  std::vector<double> min_half_m;  // smallest half size
  Eigen::Vector3d centre_frame_m = Eigen::Vector3d::Zero();  // a sphere around all of them
  double enclosing_radius_m = 0.0;
};

// The bounding box of a shape (boxes themselves; a cylinder along its z; a sphere's cube), as
// shapes_penetrate_environment takes it.
Eigen::Vector3d bounding_box_size(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) return box->size_m;
  if (const auto* cyl = std::get_if<CylinderShape>(&shape)) {
    return {2.0 * cyl->radius_m, 2.0 * cyl->radius_m, cyl->length_m};
  }
  const double d = 2.0 * std::get<SphereShape>(shape).radius_m;
  return {d, d, d};
}

std::vector<SupportBox> support_boxes(const EnvironmentModel& environment) {
  std::vector<SupportBox> out;
  for (const Structure& structure : environment.structures()) {
    for (const PlacedShape& box : structure.boxes) {
      SupportBox b;
      b.T_world_box = box.T_parent_shape;
      b.T_box_world = box.T_parent_shape.inverse();
      b.size_m = bounding_box_size(box.shape);
      b.half_m = 0.5 * b.size_m;
      out.push_back(b);
    }
  }
  return out;
}

ShapeSet shape_set(const std::vector<PlacedShape>& shapes) {
  ShapeSet set;
  for (const PlacedShape& shape : shapes) {
    set.T_frame_shape.push_back(shape.T_parent_shape);
    set.size_m.push_back(bounding_box_size(shape.shape));
    set.radius_m.push_back(0.5 * set.size_m.back().norm());
    set.min_half_m.push_back(0.5 * set.size_m.back().minCoeff());
  }
  // The sphere around the box corners' bounding box.
  Eigen::AlignedBox3d bounds;
  for (std::size_t i = 0; i < set.T_frame_shape.size(); ++i) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1 ? 0.5 : -0.5) * set.size_m[i].x(), (k & 2 ? 0.5 : -0.5) * set.size_m[i].y(),
                                   (k & 4 ? 0.5 : -0.5) * set.size_m[i].z());
      bounds.extend(set.T_frame_shape[i] * corner);
    }
  }
  if (!bounds.isEmpty()) {
    set.centre_frame_m = bounds.center();
    set.enclosing_radius_m = 0.5 * bounds.diagonal().norm();
  }
  return set;
}

// True when the sphere (centre in the object frame) stays clear of every support box, given
// the boxes' poses in the object frame: then no shape inside it penetrates a support.
bool sphere_clear_of_supports(const Eigen::Vector3d& centre_object_m, double radius_m,
                              const std::vector<Pose>& T_box_object,
                              const std::vector<SupportBox>& supports, double tolerance_m) {
  const double reach = radius_m + std::abs(tolerance_m) + 1e-7;
  for (std::size_t b = 0; b < supports.size(); ++b) {
    const Eigen::Vector3d p = T_box_object[b] * centre_object_m;
    const Eigen::Vector3d outside = (p.cwiseAbs() - supports[b].half_m).cwiseMax(0.0);
    if (outside.squaredNorm() <= reach * reach) return false;
  }
  return true;
}

// Consecutive sites of one kind whose grippers share an orientation (a grasp row along one edge
// of one face, a press row of one face), with one box around all their gripper shapes. When
// the box penetrates no support, neither does any shape inside it (the penetration depth of a
// box is at least that of a box it contains), so the whole row is clear at once.
struct SiteGroup {
  int kind = 0;  // 0 grasp, 1 press
  std::size_t first = 0, last = 0;  // [first, last) in the kind's table
  int face = -1;                    // press: the face (for the normal test)
  Pose T_object_box = Pose::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

template <class SiteT, class KeyF, class ShapesF>
void append_site_groups(int kind, const std::vector<SiteT>& sites, KeyF key, ShapesF shapes_of,
                        std::vector<SiteGroup>& out) {
  std::size_t i = 0;
  while (i < sites.size()) {
    std::size_t j = i + 1;
    while (j < sites.size() && key(sites[j]) == key(sites[i])) ++j;
    SiteGroup g;
    g.kind = kind;
    g.first = i;
    g.last = j;
    const Pose T_object_ref = sites[i].T_object_gripper;
    const Pose T_ref_object = T_object_ref.inverse();
    Eigen::AlignedBox3d bounds;
    for (std::size_t k = i; k < j; ++k) {
      const ShapeSet& set = shapes_of(k);
      for (std::size_t n = 0; n < set.T_frame_shape.size(); ++n) {
        const Pose T_ref_shape = T_ref_object * sites[k].T_object_gripper * set.T_frame_shape[n];
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * set.size_m[n].x(), (c & 2 ? 0.5 : -0.5) * set.size_m[n].y(),
                                       (c & 4 ? 0.5 : -0.5) * set.size_m[n].z());
          bounds.extend(T_ref_shape * corner);
        }
      }
    }
    // A little slack so that rounding in the corner transforms cannot shrink the box.
    const Eigen::Vector3d slack = Eigen::Vector3d::Constant(1e-9);
    g.T_object_box = T_object_ref;
    g.T_object_box.translation() = T_object_ref * bounds.center();
    g.size_m = bounds.sizes() + 2.0 * slack;
    g.radius_m = 0.5 * g.size_m.norm();
    out.push_back(g);
    i = j;
  }
}

// Same answer as shapes_penetrate_environment (the same boxes_penetrate calls on the same
// poses), but a pair whose shape sphere misses the support box is skipped without the
// separating-axis test: no allocation, and most pairs are far apart.
bool penetrates_supports(const ShapeSet& set, const Pose& T_world_frame,
                         const std::vector<SupportBox>& supports, double tolerance_m) {
  for (std::size_t i = 0; i < set.T_frame_shape.size(); ++i) {
    const Pose T_world_shape = T_world_frame * set.T_frame_shape[i];
    const double reach = set.radius_m[i] + std::abs(tolerance_m) + 1e-9;
    for (const SupportBox& box : supports) {
      const Eigen::Vector3d p = box.T_box_world * T_world_shape.translation();
      const Eigen::Vector3d outside = (p.cwiseAbs() - box.half_m).cwiseMax(0.0);
      if (outside.squaredNorm() > reach * reach) continue;  // sphere clear of the box
      // The shape's centre inside the box: then every axis of the separating-axis test sees
      // an overlap of at least the shape's smallest half size, so boxes_penetrate says yes.
      if ((p.cwiseAbs() - box.half_m).maxCoeff() < 0.0 && set.min_half_m[i] > std::abs(tolerance_m) + 1e-9) return true;
      if (boxes_penetrate(T_world_shape, set.size_m[i], box.T_world_box, box.size_m, tolerance_m)) {
        return true;
      }
    }
  }
  return false;
}

// An access obstacle (access.hpp) with its enclosing sphere, for the prefilter.
struct AccessObstacle {
  Shape shape;
  Pose T_world_shape = Pose::Identity();
  double radius_m = 0.0;
};

// Radius of a sphere around the shape's origin that encloses it (a cylinder as its capsule).
double enclosing_radius(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) return 0.5 * box->size_m.norm();
  if (const auto* cyl = std::get_if<CylinderShape>(&shape)) return 0.5 * cyl->length_m + cyl->radius_m;
  return std::get<SphereShape>(shape).radius_m;
}

// A robot link's collision shape in the link frame.
struct LinkShape {
  int link = -1;
  Shape shape;
  Pose T_link_shape = Pose::Identity();
  double radius_m = 0.0;
};

// operation_access(task, T_world_object, obstacles, approach) for these obstacles, with the
// same sweep_hits_shape calls, except that an obstacle whose enclosing sphere stays farther
// than the tool radius from the sweep is skipped (it cannot be hit): the same mask.
AccessMask access_with_prefilter(const TaskModel& task, const Pose& T_world_object,
                                 const std::vector<AccessObstacle>& obstacles, double approach_length_m) {
  AccessMask mask(task.operations.size());
  for (std::size_t k = 0; k < task.operations.size(); ++k) {
    const ToolSweep sweep = tool_sweep(task.operations[k], T_world_object, approach_length_m);
    const Eigen::Vector3d d = sweep.end_world_m - sweep.start_world_m;
    const double dd = d.squaredNorm();
    bool blocked = false;
    for (const AccessObstacle& o : obstacles) {
      const Eigen::Vector3d c = o.T_world_shape.translation();
      const double t = dd > 0.0 ? std::clamp((c - sweep.start_world_m).dot(d) / dd, 0.0, 1.0) : 0.0;
      const double clearance = o.radius_m + sweep.radius_m + 1e-7;
      if ((sweep.start_world_m + t * d - c).squaredNorm() > clearance * clearance) continue;
      if (sweep_hits_shape(sweep, o.shape, o.T_world_shape)) {
        blocked = true;
        break;
      }
    }
    mask.set(k, !blocked);
  }
  return mask;
}

// Everything built once per run, shared read-only by the workers.
struct Context {
  Context(const SamplerInputs& inputs, const CandidateSamplerSettings& s, const SiteTable& st,
          const std::vector<Placement>& p)
      : in(inputs), settings(s), sites(st), placements(p) {}
  const SamplerInputs& in;
  const CandidateSamplerSettings& settings;
  const SiteTable& sites;
  const std::vector<Placement>& placements;
  // Robot parts (valid when robot != nullptr and the filter is on).
  const RobotModel* robot = nullptr;
  const CollisionModel* collision = nullptr;
  std::vector<AllowedPair> base_touch;                 // object-environment
  std::array<std::vector<int>, 2> finger_bodies;       // per arm
  std::array<int, 2> tip_link{{-1, -1}};
  std::array<Eigen::Vector3d, 2> shoulder_world;  // s0 joint origins
  std::array<double, 2> reach_m{{0.0, 0.0}};       // bound on |w2 - s0|
  std::array<double, 2> wrist_to_tip_m{{0.0, 0.0}};
  std::array<ArmReachBound, 2> reach_bound;
  std::array<ArmVector, 2> effort;
  struct ArmMemo* memo = nullptr;
  std::array<std::vector<int>, 2> finger_joints;
  // Geometry prepared once: support boxes (pad prefilter), gripper shapes per grasp site and
  // for a press, the structure boxes and robot link shapes as access obstacles.
  std::vector<SupportBox> supports;
  std::vector<ShapeSet> grasp_shapes;
  ShapeSet press_shapes;
  std::vector<AccessObstacle> structure_obstacles;
  std::vector<LinkShape> link_shapes;
  // Robot contacts per arm (left, right) and site.
  std::array<std::vector<RobotContact>, 2> grasp_contacts, press_contacts;
};

// Per-thread mutable state.
struct Worker {
  explicit Worker(const Context& ctx)
      : stability(16, ctx.settings.friction_edges) {
    if (ctx.robot) {
      kin = std::make_unique<KinematicsWorkspace>(*ctx.robot);
      q = ctx.robot->zero_configuration();
    }
    if (ctx.collision) cws = std::make_unique<CollisionWorkspace>(*ctx.collision);
  }
  StabilityWorkspace stability;
  StabilityProblem problem;
  std::unique_ptr<KinematicsWorkspace> kin;
  std::unique_ptr<CollisionWorkspace> cws;
  std::vector<Pose> body_poses;
  std::vector<AllowedPair> extra;
  std::vector<AccessObstacle> obstacles;
  ContactProfile profile;      // scratch profile of the item being evaluated
  int profile_placement = -1;  // whose environmental contacts `profile` holds
  Eigen::VectorXd q;
  StageTimes times;
};

// ---- the per-item evaluation -------------------------------------------------------------

// Builds the full robot configuration for the two arms and their gripper openings.
void set_robot_configuration(const Context& ctx, const ArmVector& q_left, const ArmVector& q_right,
                             double open_left, double open_right, Eigen::VectorXd& q) {
  const RobotModel& robot = *ctx.robot;
  const auto& arms = robot.arms();
  set_arm_joint_values(arms[0], q_left, q);
  if (arms.size() > 1) set_arm_joint_values(arms[1], q_right, q);
  const double openings[2] = {open_left, open_right};
  for (int a = 0; a < 2 && a < static_cast<int>(arms.size()); ++a) {
    for (int j : ctx.finger_joints[static_cast<std::size_t>(a)]) {
      const Joint& joint = robot.joint(j);
      if (joint.mimic || joint.q_index < 0) continue;
      const double v = 0.5 * (openings[a] - ctx.settings.gripper.closed_gap_m);
      q[joint.q_index] = std::clamp(v, joint.limits.lower, joint.limits.upper);
    }
  }
  apply_mimic_joints(robot, q);
}

// The range of joint torques J^T w over the wrenches w (at the tip origin, world frame) the
// gripper may have to apply to the object. The contact's force set is the Minkowski sum, over
// its limit groups (an ungrouped point is a group of its own), of conv({0} U {F g_j at each
// member point}) with g_j the pyramid edges; the torque is linear in w, so each joint's extreme
// over the sum is the sum of the groups' extremes over their vertices.
void contact_torque_range(const RobotContact& contact, const Pose& T_world_object,
                          const Eigen::Vector3d& tip_world, int edges, const ArmJacobian& J,
                          ArmVector& tau_min, ArmVector& tau_max) {
  tau_min.setZero();
  tau_max.setZero();
  for (const std::vector<std::size_t>& pad : contact_pads(contact)) {
    ArmVector g_min = ArmVector::Zero(), g_max = ArmVector::Zero();  // the vertex 0
    for (const std::size_t i : pad) {
      const PointContact& p = contact.points_object[i];
      const Eigen::Vector3d n = T_world_object.linear() * p.normal;
      const Eigen::Vector3d pos = T_world_object * p.position_m;
      const Eigen::Vector3d t1 = n.unitOrthogonal();
      const Eigen::Vector3d t2 = n.cross(t1);
      for (int k = 0; k < edges; ++k) {
        const double th = 2.0 * kPi * k / edges;
        const Eigen::Vector3d f =
            contact.max_normal_force_N * (n + contact.mu * (std::cos(th) * t1 + std::sin(th) * t2));
        Eigen::Matrix<double, 6, 1> w;
        w.head<3>() = f;
        w.tail<3>() = (pos - tip_world).cross(f);
        const ArmVector tau = J.transpose() * w;
        g_min = g_min.cwiseMin(tau);
        g_max = g_max.cwiseMax(tau);
      }
    }
    tau_min += g_min;
    tau_max += g_max;
  }
}

// Gripper (endpoint link) target for a site, with the alternatives that give the same contact.
std::vector<Pose> endpoint_targets(const Context& ctx, const Pose& T_world_object, const SiteRef& ref) {
  const GripperGeometry& g = ctx.settings.gripper;
  const Pose T_world_site = T_world_object * site_gripper_pose(ctx.sites, ref);
  Pose T_site_endpoint = Pose::Identity();
  T_site_endpoint.translation().z() = ref.kind == 0 ? g.endpoint_beyond_pad_m : -g.endpoint_behind_tip_m;
  std::vector<Pose> out;
  const int turns = ref.kind == 0 ? 2 : 4;  // grasp: swap fingers; press: any quarter turn
  for (int k = 0; k < turns; ++k) {
    Pose R = Pose::Identity();
    R.linear() = Eigen::AngleAxisd(2.0 * kPi * k / turns, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(T_world_site * R * T_site_endpoint);
  }
  return out;
}

// One arm at one site of one placement: reach pre-filter, IK, and the torque check of its
// contact's force polytope. Memoized per (placement, arm, site): the result depends only on that
// key (the IK seed is derived from it), so the memo does not change any answer.
struct ArmOutcome {
  Verdict verdict = Verdict::kept;
  ArmVector q = ArmVector::Zero();
};

struct ArmMemo {
  std::mutex mutex;
  std::unordered_map<std::uint64_t, ArmOutcome> map;
};

// endpoint_targets(ctx, T_world_object, ref).front(), by the same operations, without the vector.
Pose front_endpoint_target(const Context& ctx, const Pose& T_world_object, const SiteRef& ref) {
  const GripperGeometry& g = ctx.settings.gripper;
  const Pose T_world_site = T_world_object * site_gripper_pose(ctx.sites, ref);
  Pose T_site_endpoint = Pose::Identity();
  T_site_endpoint.translation().z() = ref.kind == 0 ? g.endpoint_beyond_pad_m : -g.endpoint_behind_tip_m;
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T_world_site * R * T_site_endpoint;
}

// The reach pre-filters of arm `a` for its first endpoint target (the alternatives turn about
// the tip's z axis, so they share the answer).
bool within_reach(const Context& ctx, const Pose& T_front, int a) {
  const std::size_t aa = static_cast<std::size_t>(a);
  // The w2 joint sits wrist_to_tip_m behind the tip along its z axis, and no configuration
  // puts it farther than reach_m from the s0 joint (polyline bound).
  const Eigen::Vector3d w2 = T_front.translation() - ctx.wrist_to_tip_m[aa] * T_front.linear().col(2);
  if ((w2 - ctx.shoulder_world[aa]).norm() > ctx.reach_m[aa]) return false;
  // The tighter bound through the s1 and w1 joints (sampler.hpp, ArmReachBound). The slack
  // covers the IK's tolerances (1e-4 m, 1e-3 rad at ~0.4 m from w1), so no target IK could
  // solve is dropped.
  constexpr double kReachSlack_m = 2e-3;
  return arm_reach_excess_m(ctx.reach_bound[aa], T_front) <= kReachSlack_m;
}

ArmOutcome arm_check_uncached(const Context& ctx, Worker& w, const Pose& T_wo, int a,
                              const SiteRef& ref, const RobotContact& contact, std::uint64_t key) {
  ArmOutcome out;
  const RobotModel& robot = *ctx.robot;
  const ArmChain& arm = robot.arms().at(static_cast<std::size_t>(a));
  const std::vector<Pose> targets = endpoint_targets(ctx, T_wo, ref);
  if (!within_reach(ctx, targets.front(), a)) {
    out.verdict = Verdict::out_of_reach;
    return out;
  }
  auto t_ik = Clock::now();
  bool solved = false;
  // Baxter's neutral arm as the first start, then the solver's seeded random restarts.
  ArmVector neutral;
  neutral << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
  IkSettings ik;
  ik.position_tolerance_m = ctx.settings.ik_position_tolerance_m;
  ik.orientation_tolerance_rad = ctx.settings.ik_orientation_tolerance_rad;
  ik.max_iterations = ctx.settings.ik_iterations;
  ik.max_restarts = ctx.settings.ik_attempts - 1;
  for (std::size_t k = 0; k < targets.size() && !solved; ++k) {
    ik.seed = mix_seed(key, k);
    const IkResult r = solve_ik(arm, targets[k], ik, neutral);
    if (r.solved()) {
      out.q = r.q;
      solved = true;
    }
  }
  w.times.ik += seconds_since(t_ik);
  if (!solved) {
    out.verdict = Verdict::ik_failure;
    return out;
  }
  // Torque: tau = g(q) + J^T w within the effort limits for every vertex w of the contact's
  // force polytope (torque is linear in the force; design.md "Robot contacts"). The arm's
  // gravity torques do not depend on the other arm.
  auto t_tq = Clock::now();
  const ArmVector q_other = a == 0 ? ctx.settings.park_right : ctx.settings.park_left;
  set_robot_configuration(ctx, a == 0 ? out.q : q_other, a == 0 ? q_other : out.q,
                          a == 0 ? site_opening(ctx.sites, ref) : 0.0,
                          a == 0 ? 0.0 : site_opening(ctx.sites, ref), w.q);
  const Eigen::VectorXd& tau_g = gravity_torques(robot, *w.kin, w.q, ctx.in.environment.gravity_world_m_s2());
  Pose T_tip;
  ArmJacobian J;
  arm_tip_pose_and_jacobian(arm, out.q, T_tip, J);
  ArmVector tau_min, tau_max;
  contact_torque_range(contact, T_wo, T_tip.translation(), ctx.settings.friction_edges, J, tau_min,
                       tau_max);
  for (int j = 0; j < ArmChain::kDof; ++j) {
    const int qi = arm.q_indices[static_cast<std::size_t>(j)];
    const double effort = ctx.effort[static_cast<std::size_t>(a)][j];
    if (tau_g[qi] + tau_max[j] > effort || tau_g[qi] + tau_min[j] < -effort) {
      out.verdict = Verdict::torque;
      w.times.torque += seconds_since(t_tq);
      return out;
    }
  }
  w.times.torque += seconds_since(t_tq);
  return out;
}

ArmOutcome arm_check(const Context& ctx, Worker& w, int placement, int a, const SiteRef& ref,
                     const std::vector<RobotContact>& contacts) {
  const std::uint64_t sites_total = ctx.sites.grasp.size() + ctx.sites.press.size();
  const std::uint64_t site_global = ref.kind == 0 ? static_cast<std::uint64_t>(ref.index)
                                                  : ctx.sites.grasp.size() + static_cast<std::uint64_t>(ref.index);
  const std::uint64_t key = (static_cast<std::uint64_t>(placement) * 2 + static_cast<std::uint64_t>(a)) * sites_total + site_global;
  {
    std::lock_guard<std::mutex> lock(ctx.memo->mutex);
    const auto it = ctx.memo->map.find(key);
    if (it != ctx.memo->map.end()) return it->second;
  }
  const Arm arm = a == 0 ? Arm::left : Arm::right;
  const RobotContact* contact = nullptr;
  for (const RobotContact& rc : contacts) {
    if (rc.arm == arm) contact = &rc;
  }
  const ArmOutcome out = arm_check_uncached(ctx, w, ctx.placements[static_cast<std::size_t>(placement)].T_world_object,
                                            a, ref, *contact, mix_seed(ctx.settings.seed, key));
  std::lock_guard<std::mutex> lock(ctx.memo->mutex);
  ctx.memo->map.emplace(key, out);
  return out;
}

ItemResult evaluate(const Context& ctx, Worker& w, const PoolItem& item) {
  ItemResult result;
  const Placement& placement = ctx.placements[static_cast<std::size_t>(item.placement)];
  const ObjectModel& object = ctx.in.object;
  const Pose& T_wo = placement.T_world_object;
  auto t0 = Clock::now();

  Candidate& c = result.candidate;
  c.T_world_object = T_wo;
  // The profile is assembled in the worker's scratch profile (the placement's environmental
  // contacts are copied once per placement) and copied into the candidate only if it is kept.
  ContactProfile& profile = w.profile;
  if (w.profile_placement != item.placement) {
    profile.environment = placement.environment;
    w.profile_placement = item.placement;
  }
  const Eigen::Vector3d gravity = ctx.in.environment.gravity_world_m_s2();
  profile.gravity_dir_object = (T_wo.linear().transpose() * gravity).normalized();
  const SiteRef refs[2] = {item.left, item.right};
  std::size_t n_robot = 0;
  for (int a = 0; a < 2; ++a) {
    const SiteRef& r = refs[a];
    if (r.none()) continue;
    const std::size_t aa = static_cast<std::size_t>(a);
    const RobotContact& rc = r.kind == 0 ? ctx.grasp_contacts[aa][static_cast<std::size_t>(r.index)]
                                         : ctx.press_contacts[aa][static_cast<std::size_t>(r.index)];
    if (profile.robot.size() <= n_robot) profile.robot.push_back(rc); else profile.robot[n_robot] = rc;
    ++n_robot;
  }
  profile.robot.resize(n_robot);
  c.gripper_left_m = item.left.none() ? 0.0 : site_opening(ctx.sites, item.left);
  c.gripper_right_m = item.right.none() ? 0.0 : site_opening(ctx.sites, item.right);
  c.q_left = ctx.settings.park_left;
  c.q_right = ctx.settings.park_right;

  // Cheapest first: an arm that cannot reach its site (no IK needed to tell), before the
  // gravity check (a small LP); the set kept does not depend on the order of the tests.
  if (ctx.robot) {
    for (int a = 0; a < 2; ++a) {
      if (refs[a].none()) continue;
      if (!within_reach(ctx, front_endpoint_target(ctx, T_wo, refs[a]), a)) {
        result.verdict = Verdict::out_of_reach;
        return result;
      }
    }
  }
  // The object stays where the profile says: stable under gravity alone with these contacts.
  if (!item.known_stable) {
    const ObjectMass mass{object.mass_kg(), object.com_object_m(), gravity.norm()};
    build_stability_problem(profile, object.faces(), mass, Wrench{}, Pose::Identity(), w.problem);
    StabilitySettings ss;
    ss.friction_edges = ctx.settings.friction_edges;
    const StabilityResult sr = check_stability(w.problem, ss, w.stability);
    w.times.geometry += seconds_since(t0);
    if (!sr.stable()) {
      result.verdict = Verdict::unsupported;
      return result;
    }
  }
  result.gravity_stable = true;

  if (ctx.robot) {
    ArmVector q_arm[2] = {ctx.settings.park_left, ctx.settings.park_right};
    for (int a = 0; a < 2; ++a) {
      if (refs[a].none()) continue;
      const ArmOutcome outcome = arm_check(ctx, w, item.placement, a, refs[a], profile.robot);
      if (outcome.verdict != Verdict::kept) {
        result.verdict = outcome.verdict;
        return result;
      }
      q_arm[a] = outcome.q;
    }
    c.q_left = q_arm[0];
    c.q_right = q_arm[1];

    // Collision: everything but the intended contacts (object on its supports, fingers of the
    // arms in contact on the object).
    auto t_col = Clock::now();
    set_robot_configuration(ctx, c.q_left, c.q_right, c.gripper_left_m, c.gripper_right_m, w.q);
    forward_kinematics(*ctx.robot, *w.kin, w.q);
    scene_body_poses(*ctx.collision, *w.kin, T_wo, w.body_poses);
    w.extra = ctx.base_touch;
    const int obj = object_body(*ctx.collision);
    for (int a = 0; a < 2; ++a) {
      if (refs[a].none()) continue;
      for (int b : ctx.finger_bodies[static_cast<std::size_t>(a)]) w.extra.push_back({obj, b, PairRule::kTouch});
    }
    const CollisionResult cr = in_collision(*ctx.collision, *w.cws, w.body_poses, w.extra);
    w.times.collision += seconds_since(t_col);
    if (cr.colliding) {
      result.verdict = Verdict::collision;
      return result;
    }

  }

  // Access: the obstacles of candidate_obstacles (structures, grippers in contact, robot links
  // at the candidate's joints: w.kin holds their FK from the collision check, same q).
  auto t_acc = Clock::now();
  w.obstacles.assign(ctx.structure_obstacles.begin(), ctx.structure_obstacles.end());
  for (int a = 0; a < 2; ++a) {
    const SiteRef& r = refs[a];
    if (r.none()) continue;
    const ShapeSet& set = r.kind == 0 ? ctx.grasp_shapes[static_cast<std::size_t>(r.index)] : ctx.press_shapes;
    const Pose T_world_gripper = T_wo * site_gripper_pose(ctx.sites, r);
    for (std::size_t i = 0; i < set.T_frame_shape.size(); ++i) {
      w.obstacles.push_back({BoxShape{set.size_m[i]}, T_world_gripper * set.T_frame_shape[i], set.radius_m[i]});
    }
  }
  if (ctx.robot) {
    for (const LinkShape& ls : ctx.link_shapes) {
      w.obstacles.push_back({ls.shape, w.kin->T_world_link[static_cast<std::size_t>(ls.link)] * ls.T_link_shape, ls.radius_m});
    }
  }
  result.access = access_with_prefilter(ctx.in.task, T_wo, w.obstacles, ctx.settings.approach_length_m);
  w.times.access += seconds_since(t_acc);
  c.profile = profile;
  result.verdict = Verdict::kept;
  return result;
}

// Distinct environmental profiles (object face, support face, polygon rounded to 1 um).
std::size_t count_regions(const std::vector<Placement>& placements) {
  std::set<std::vector<long long>> keys;
  for (const Placement& p : placements) {
    std::vector<long long> key;
    for (const EnvironmentContact& c : p.environment) {
      key.push_back(c.support_face);
      key.push_back(c.object_face);
      for (const Eigen::Vector2d& v : c.region_face_m) {
        key.push_back(std::llround(v.x() * 1e6));
        key.push_back(std::llround(v.y() * 1e6));
      }
      key.push_back(-1);
    }
    keys.insert(std::move(key));
  }
  return keys.size();
}

void validate(const CandidateSamplerSettings& s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("CandidateSamplerSettings: " + what); };
  if (s.threads < 1) bad("threads must be >= 1, got " + std::to_string(s.threads));
  if (s.max_choices_per_placement < 1) bad("max_choices_per_placement must be >= 1");
  if (s.placements_per_window < 1) bad("placements_per_window must be >= 1, got " + std::to_string(s.placements_per_window));
  if (s.sites_per_arm < 0) bad("sites_per_arm must be >= 0, got " + std::to_string(s.sites_per_arm));
  if (s.site_tries_per_arm < s.sites_per_arm) bad("site_tries_per_arm must be >= sites_per_arm");
  if (s.friction_edges < 3) bad("friction_edges must be >= 3, got " + std::to_string(s.friction_edges));
  if (!(s.approach_length_m >= 0.0)) bad("approach_length_m must be >= 0");
  if (s.ik_attempts < 1) bad("ik_attempts must be >= 1");
  if (!(s.press_step_factor > 0.0)) bad("press_step_factor must be > 0");
  if (!(s.max_robot_free_share >= 0.0 && s.max_robot_free_share <= 1.0)) bad("max_robot_free_share must be in [0, 1]");
  if (!(s.min_support_fraction >= 0.0 && s.min_support_fraction <= 1.0)) bad("min_support_fraction must be in [0, 1]");
}

}  // namespace

// ---- steps ---------------------------------------------------------------------------------

SamplerSteps sampler_steps(SamplerResolution resolution) {
  switch (resolution) {
    case SamplerResolution::coarse: return {0.08, 4, 0.08, 144};
    case SamplerResolution::medium: return {0.06, 4, 0.06, 560};
    case SamplerResolution::fine: break;
  }
  return {0.04, 8, 0.05, 1172};
}

SamplerSteps effective_steps(const CandidateSamplerSettings& settings) {
  if (settings.target_count == 0) return sampler_steps(settings.resolution);
  // The coarsest preset meant for at least this many candidates; beyond the finest, its steps
  // refined by sqrt(N / 1172) (placements and sites both grow ~ 1 / step^2).
  for (SamplerResolution r : {SamplerResolution::coarse, SamplerResolution::medium, SamplerResolution::fine}) {
    SamplerSteps steps = sampler_steps(r);
    if (settings.target_count <= steps.target_count) {
      steps.target_count = settings.target_count;
      return steps;
    }
  }
  SamplerSteps steps = sampler_steps(SamplerResolution::fine);
  const double factor = std::sqrt(static_cast<double>(settings.target_count) / steps.target_count);
  steps.position_step_m /= factor;
  steps.site_step_m = std::max(0.01, steps.site_step_m / factor);
  steps.target_count = settings.target_count;
  return steps;
}

// ---- obstacles for access ------------------------------------------------------------------

AccessObstacles candidate_obstacles(const Candidate& candidate, const SiteTable& sites,
                                    const EnvironmentModel& environment,
                                    const GripperGeometry& gripper, const RobotModel* robot) {
  AccessObstacles obstacles;
  for (const Structure& s : environment.structures()) {
    for (const PlacedShape& box : s.boxes) obstacles.shapes_world.push_back(box);
  }
  for (const RobotContact& rc : candidate.profile.robot) {
    const Pose T_object_gripper =
        rc.kind == RobotContactKind::grasp ? sites.grasp.at(static_cast<std::size_t>(rc.site)).T_object_gripper
                                           : sites.press.at(static_cast<std::size_t>(rc.site)).T_object_gripper;
    const double opening = rc.kind == RobotContactKind::grasp
                               ? sites.grasp.at(static_cast<std::size_t>(rc.site)).opening_m : 0.0;
    const Pose T_world_gripper = candidate.T_world_object * T_object_gripper;
    for (PlacedShape shape : gripper_shapes(gripper, opening)) {
      shape.T_parent_shape = T_world_gripper * shape.T_parent_shape;
      obstacles.shapes_world.push_back(std::move(shape));
    }
  }
  if (robot && !robot->arms().empty()) {
    KinematicsWorkspace ws(*robot);
    Eigen::VectorXd q = robot->zero_configuration();
    set_arm_joint_values(robot->arms()[0], candidate.q_left, q);
    if (robot->arms().size() > 1) set_arm_joint_values(robot->arms()[1], candidate.q_right, q);
    const double openings[2] = {candidate.gripper_left_m, candidate.gripper_right_m};
    for (std::size_t a = 0; a < robot->arms().size() && a < 2; ++a) {
      for (int j : robot->arms()[a].finger_joints) {
        const Joint& joint = robot->joint(j);
        if (joint.mimic || joint.q_index < 0) continue;
        q[joint.q_index] = std::clamp(0.5 * (openings[a] - gripper.closed_gap_m), joint.limits.lower, joint.limits.upper);
      }
    }
    apply_mimic_joints(*robot, q);
    forward_kinematics(*robot, ws, q);
    for (int l = 0; l < robot->num_links(); ++l) {
      for (PlacedShape shape : robot->link(l).collision_shapes) {
        shape.T_parent_shape = ws.T_world_link[static_cast<std::size_t>(l)] * shape.T_parent_shape;
        obstacles.shapes_world.push_back(std::move(shape));
      }
    }
  }
  return obstacles;
}

// ---- the sampler ---------------------------------------------------------------------------

SampledCandidates sample_candidates(const SamplerInputs& in, const CandidateSamplerSettings& settings,
                                    const SamplerProgressCallback& progress) {
  validate(settings);
  const auto t_start = Clock::now();
  SampledCandidates out;
  out.settings = settings;
  out.steps = effective_steps(settings);
  const SamplerSteps& steps = out.steps;
  SamplerCounts& counts = out.counts;

  // 1. Sites and placements.
  auto t_geo = Clock::now();
  out.sites = make_sites(in.object, settings.gripper, steps.site_step_m, settings.site_margin_m,
                         settings.press_step_factor * steps.site_step_m);
  counts.grasp_sites = out.sites.grasp.size();
  counts.press_sites = out.sites.press.size();
  // The placements are enumerated on a second thread while this one prepares the robot's
  // collision model and bounds below (independent work; nothing reads the placements until
  // the join before step 2).
  std::size_t rejected = 0;
  std::size_t regions = 0;
  std::vector<Placement> placements;
  std::exception_ptr placements_error;
  auto enumerate = [&] {
    try {
      placements = enumerate_placements(in.object, in.environment, settings, steps, &rejected);
      regions = count_regions(placements);
    } catch (...) {
      placements_error = std::current_exception();
    }
  };
  std::thread enumerator;
  if (settings.threads > 1) enumerator = std::thread(enumerate); else enumerate();
  struct JoinOnExit {
    std::thread& thread;
    ~JoinOnExit() { if (thread.joinable()) thread.join(); }
  } join_enumerator{enumerator};

  // Shared context, robot parts.
  Context ctx(in, settings, out.sites, placements);
  std::unique_ptr<CollisionModel> collision;
  ArmMemo memo;
  ctx.memo = &memo;
  ctx.supports = support_boxes(in.environment);
  for (const GraspSite& site : out.sites.grasp) {
    ctx.grasp_shapes.push_back(shape_set(gripper_shapes(settings.gripper, site.opening_m)));
  }
  ctx.press_shapes = shape_set(gripper_shapes(settings.gripper, 0.0));
  for (std::size_t a = 0; a < 2; ++a) {
    const Arm arm = a == 0 ? Arm::left : Arm::right;
    for (std::size_t i = 0; i < out.sites.grasp.size(); ++i) {
      ctx.grasp_contacts[a].push_back(grasp_contact(out.sites.grasp[i], static_cast<int>(i), arm, in.object, settings.gripper));
    }
    for (std::size_t i = 0; i < out.sites.press.size(); ++i) {
      ctx.press_contacts[a].push_back(press_contact(out.sites.press[i], static_cast<int>(i), arm, in.object, settings.gripper));
    }
  }
  for (const Structure& st : in.environment.structures()) {
    for (const PlacedShape& box : st.boxes) {
      ctx.structure_obstacles.push_back({box.shape, box.T_parent_shape, enclosing_radius(box.shape)});
    }
  }
  if (in.robot && settings.kinematic_filter && in.robot->arms().size() >= 2) {
    const RobotModel& robot = *in.robot;
    ctx.robot = &robot;
    collision = std::make_unique<CollisionModel>(
        make_scene_collision_model(robot, in.object, in.environment));
    // Pairs the model's adjacency rule misses but that are structural, as a motion-planning
    // setup would find them: robot link pairs colliding in more than 30 % of 300 seeded random
    // arm configurations (e.g. upper shoulder and upper elbow cylinders whenever s1 bends), and
    // static robot links (those not moved by any joint: torso, pedestal, head) overlapping an
    // environment structure (neither ever moves).
    {
      // The seeded configurations are drawn in order, checked by the threads (every
      // threads-th one each), and their pairs merged in sample order: the same rules as one
      // thread would find.
      Pose away = Pose::Identity();
      away.translation() = Eigen::Vector3d(100.0, 100.0, 100.0);  // object out of the way
      std::map<std::pair<int, int>, int> hits;
      std::mt19937_64 acm_rng(0xACDCULL);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const int samples = 300;
      std::vector<Eigen::VectorXd> sample_q(static_cast<std::size_t>(samples), robot.zero_configuration());
      for (int k = 0; k < samples; ++k) {
        Eigen::VectorXd& q = sample_q[static_cast<std::size_t>(k)];
        for (int a = 0; a < 2; ++a) {
          const ArmChain& arm = robot.arms()[static_cast<std::size_t>(a)];
          ArmVector qa;
          for (int j = 0; j < ArmChain::kDof; ++j) qa[j] = arm.lower[j] + unit(acm_rng) * (arm.upper[j] - arm.lower[j]);
          set_arm_joint_values(arm, qa, q);
        }
        apply_mimic_joints(robot, q);
      }
      std::vector<std::vector<CollidingPair>> sample_pairs(static_cast<std::size_t>(samples));
      {
        const CollisionModel& model = *collision;
        auto check = [&](int t) {
          CollisionWorkspace cws(model);
          KinematicsWorkspace kin(robot);
          std::vector<Pose> poses;
          for (int k = t; k < samples; k += settings.threads) {
            forward_kinematics(robot, kin, sample_q[static_cast<std::size_t>(k)]);
            scene_body_poses(model, kin, away, poses);
            sample_pairs[static_cast<std::size_t>(k)] = all_collisions(model, cws, poses);
          }
        };
        std::vector<std::thread> checkers;
        for (int t = 1; t < settings.threads; ++t) checkers.emplace_back(check, t);
        check(0);
        for (std::thread& th : checkers) th.join();
      }
      std::vector<AllowedPair> extra_ignore;
      for (int k = 0; k < samples; ++k) {
        for (const CollidingPair& cp : sample_pairs[static_cast<std::size_t>(k)]) {
          const CollisionBody& A = collision->body(cp.body_a);
          const CollisionBody& B = collision->body(cp.body_b);
          if (A.group == CollisionGroup::kRobotLink && B.group == CollisionGroup::kRobotLink) {
            ++hits[{cp.body_a, cp.body_b}];
          }
          const int root_body = robot.link(0).rigid_body;
          auto is_static_link = [&](const CollisionBody& body) {
            return body.group == CollisionGroup::kRobotLink && body.source_index >= 0 &&
                   robot.link(body.source_index).rigid_body == root_body;
          };
          if ((is_static_link(A) && B.group == CollisionGroup::kEnvironment) ||
              (is_static_link(B) && A.group == CollisionGroup::kEnvironment)) {
            extra_ignore.push_back({cp.body_a, cp.body_b, PairRule::kIgnore});
          }
        }
      }
      for (const auto& [pair, n] : hits) {
        if (n * 10 > samples * 3) extra_ignore.push_back({pair.first, pair.second, PairRule::kIgnore});
      }
      if (!extra_ignore.empty()) {
        std::vector<AllowedPair> allowed = collision->allowed_pairs();
        allowed.insert(allowed.end(), extra_ignore.begin(), extra_ignore.end());
        std::vector<CollisionBody> bodies = collision->bodies();
        collision = std::make_unique<CollisionModel>(std::move(bodies), allowed, collision->settings());
      }
    }
    ctx.collision = collision.get();
    ctx.base_touch = touch_pairs(object_body(*collision), environment_bodies(*collision));
    for (int a = 0; a < 2; ++a) {
      const ArmChain& arm = robot.arms()[static_cast<std::size_t>(a)];
      ctx.tip_link[static_cast<std::size_t>(a)] = arm.tip_link;
      ctx.finger_joints[static_cast<std::size_t>(a)] = arm.finger_joints;
      // Finger bodies: links below each finger joint (the joint's child and fixed descendants).
      for (int l = 0; l < robot.num_links(); ++l) {
        int link = l;
        bool below = false;
        while (link >= 0 && !below) {
          const int pj = robot.link(link).parent_joint;
          if (pj < 0) break;
          below = std::find(arm.finger_joints.begin(), arm.finger_joints.end(), pj) != arm.finger_joints.end();
          link = robot.link(link).parent_link;
        }
        if (!below) continue;
        if (const auto b = link_body(*collision, l)) ctx.finger_bodies[static_cast<std::size_t>(a)].push_back(*b);
      }
      // Reach bound: s0 -> s1 -> e0 -> e1 -> w0 -> w1 -> w2 joint origins at the zero
      // configuration (link offsets are rigid, so the polyline bounds |w2 - s0| at any q), and
      // the distance w2 -> tip, which lies on the w2 axis.
      KinematicsWorkspace kin(robot);
      forward_kinematics(robot, kin, robot.zero_configuration());
      auto joint_origin = [&](int j) { return kin.T_world_joint[static_cast<std::size_t>(arm.joints[static_cast<std::size_t>(j)])].translation(); };
      double reach = 0.0;
      for (int j = 0; j + 1 < ArmChain::kDof; ++j) reach += (joint_origin(j + 1) - joint_origin(j)).norm();
      ctx.shoulder_world[static_cast<std::size_t>(a)] = joint_origin(0);
      ctx.reach_bound[static_cast<std::size_t>(a)] = make_arm_reach_bound(arm);
      ctx.reach_m[static_cast<std::size_t>(a)] = reach + 1e-3;
      ctx.wrist_to_tip_m[static_cast<std::size_t>(a)] =
          (kin.T_world_link[static_cast<std::size_t>(arm.tip_link)].translation() - joint_origin(6)).norm();
      for (int j = 0; j < ArmChain::kDof; ++j) {
        ctx.effort[static_cast<std::size_t>(a)][j] = robot.joint(arm.joints[static_cast<std::size_t>(j)]).limits.effort;
      }
    }
    for (int l = 0; l < robot.num_links(); ++l) {
      for (const PlacedShape& shape : robot.link(l).collision_shapes) {
        ctx.link_shapes.push_back({l, shape.shape, shape.T_parent_shape, enclosing_radius(shape.shape)});
      }
    }
    counts.robot_checked = true;
  }

  if (enumerator.joinable()) enumerator.join();
  if (placements_error) std::rethrow_exception(placements_error);
  counts.placements = placements.size();
  counts.rejected_placements = rejected;
  counts.regions = regions;

  // 2. Per placement, the sites whose gripper stays out of the supports (in a seeded order).
  const double tol = settings.penetration_tolerance_m;

  // Placements are independent: the threads take every threads-th one, each with its own
  // probe workspace and a per-placement seeded RNG; the lists are joined in placement order.
  std::vector<std::vector<SiteRef>> sites_of(placements.size());

  std::vector<std::size_t> pads_per_placement(placements.size(), 0);
  std::vector<char> blocked(placements.size(), 0);
  std::vector<Eigen::Vector3d> grasp_centres, press_centres;  // enclosing spheres, object frame
  for (std::size_t i = 0; i < out.sites.grasp.size(); ++i) {
    grasp_centres.push_back(out.sites.grasp[i].T_object_gripper * ctx.grasp_shapes[i].centre_frame_m);
  }
  for (const PressSite& site : out.sites.press) press_centres.push_back(site.T_object_gripper * ctx.press_shapes.centre_frame_m);
  std::vector<std::vector<Pose>> probe_boxes(static_cast<std::size_t>(settings.threads));
  std::vector<std::vector<char>> site_state(static_cast<std::size_t>(settings.threads));
  std::vector<SiteGroup> site_groups;
  append_site_groups(0, out.sites.grasp,
                     [](const GraspSite& g) { return std::make_tuple(g.box_index, g.face_a, g.edge); },
                     [&](std::size_t i) -> const ShapeSet& { return ctx.grasp_shapes[i]; }, site_groups);
  append_site_groups(1, out.sites.press,
                     [](const PressSite& ps) { return std::make_tuple(ps.face, std::llround(ps.uv_m.y() * 1e9), 0); },
                     [&](std::size_t) -> const ShapeSet& { return ctx.press_shapes; }, site_groups);
  for (SiteGroup& g : site_groups) {
    if (g.kind == 1) g.face = out.sites.press[g.first].face;
  }
  // One seeded site order for every placement (grasp sites 0..G-1, then press sites G..), so
  // placements of a window (nested regions) and placements with equal regions tend to get the
  // same robot contacts: nested or equal profiles (Def. 1). (A per-window order gave fewer
  // relations: measured.) Each placement's valid sites are listed in this order.
  std::vector<std::size_t> site_order(out.sites.grasp.size() + out.sites.press.size());
  std::iota(site_order.begin(), site_order.end(), std::size_t{0});
  {
    std::mt19937_64 site_rng(mix_seed(settings.seed ^ 0x5A5A5A5AULL, 0));
    std::shuffle(site_order.begin(), site_order.end(), site_rng);
  }
  auto build = [&](std::size_t p, Worker* probe) {
    const Pose& T = placements[p].T_world_object;
    if (probe) {
      // The object must not collide with the robot's static links (torso, pedestal) or the
      // parked arms: checked once per placement, before any IK.
      // (probe->kin holds the parked robot's FK, computed once per probe.)
      scene_body_poses(*ctx.collision, *probe->kin, T, probe->body_poses);
      if (in_collision(*ctx.collision, *probe->cws, probe->body_poses, ctx.base_touch).colliding) {
        blocked[p] = 1;
        return;
      }
    }
    std::vector<SiteRef>& valid = sites_of[p];
    const std::size_t slot = p % static_cast<std::size_t>(settings.threads);  // this thread's buffers
    // The support boxes in the object frame, for the sphere prefilters.
    std::vector<Pose>& T_box_object = probe_boxes[slot];
    T_box_object.clear();
    for (const SupportBox& box : ctx.supports) T_box_object.push_back(box.T_box_world * T);
    // Per site: 0 clear, 1 gripper in a support, 2 not a press direction (press only).
    std::vector<char>& state = site_state[slot];
    const std::size_t n_grasp = out.sites.grasp.size();
    state.assign(site_order.size(), 0);
    for (const SiteGroup& group : site_groups) {
      const std::size_t offset = group.kind == 0 ? 0 : n_grasp;
      if (group.kind == 1) {
        const Eigen::Vector3d n_world = T.linear() * in.object.faces()[static_cast<std::size_t>(group.face)].normal;
        if (n_world.z() < settings.press_min_normal_z) {
          for (std::size_t i = group.first; i < group.last; ++i) state[offset + i] = 2;
          continue;
        }
      }
      bool row_clear = sphere_clear_of_supports(group.T_object_box.translation(), group.radius_m, T_box_object, ctx.supports, tol);
      if (!row_clear) {
        const Pose T_world_box = T * group.T_object_box;
        row_clear = true;
        for (const SupportBox& box : ctx.supports) {
          if (boxes_penetrate(T_world_box, group.size_m, box.T_world_box, box.size_m, tol)) {
            row_clear = false;
            break;
          }
        }
      }
      if (row_clear) continue;
      for (std::size_t i = group.first; i < group.last; ++i) {
        const bool grasp = group.kind == 0;
        const Eigen::Vector3d& centre = grasp ? grasp_centres[i] : press_centres[i];
        const ShapeSet& set = grasp ? ctx.grasp_shapes[i] : ctx.press_shapes;
        const Pose& T_og = grasp ? out.sites.grasp[i].T_object_gripper : out.sites.press[i].T_object_gripper;
        if (!sphere_clear_of_supports(centre, set.enclosing_radius_m, T_box_object, ctx.supports, tol) &&
            penetrates_supports(set, T * T_og, ctx.supports, tol)) {
          state[offset + i] = 1;
        }
      }
    }
    for (const std::size_t g : site_order) {
      if (state[g] == 2) continue;
      if (state[g] == 1) {
        ++pads_per_placement[p];
        continue;
      }
      valid.push_back(g < n_grasp ? SiteRef{0, static_cast<int>(g)} : SiteRef{1, static_cast<int>(g - n_grasp)});
    }
  };
  {
    const int nt = settings.threads;
    auto run = [&](int t) {
      std::unique_ptr<Worker> probe = ctx.robot ? std::make_unique<Worker>(ctx) : nullptr;
      if (probe) {
        set_robot_configuration(ctx, settings.park_left, settings.park_right, 0.0, 0.0, probe->q);
        forward_kinematics(*ctx.robot, *probe->kin, probe->q);
      }
      for (std::size_t p = static_cast<std::size_t>(t); p < placements.size(); p += static_cast<std::size_t>(nt)) {
        build(p, probe.get());
      }
    };
    std::vector<std::thread> builders;
    for (int t = 1; t < nt; ++t) builders.emplace_back(run, t);
    run(0);
    for (std::thread& th : builders) th.join();
  }
  std::vector<std::size_t> placement_order;  // usable placements, then shuffled
  for (std::size_t p = 0; p < placements.size(); ++p) {
    if (blocked[p]) {
      ++counts.rejected_placements;
      --counts.placements;
      continue;
    }
    counts.pad_in_support += pads_per_placement[p];
    // The full choice space of the placement: none, one arm at a site, both at two sites.
    const std::size_t S = sites_of[p].size();
    counts.robot_contact_choices += 1 + 2 * S + S * (S > 0 ? S - 1 : 0);
    placement_order.push_back(p);
  }
  counts.geometry_s += seconds_since(t_geo);

  // 3. Structured selection (the paper's contact profiles (C_e, C_r) mapped to placements):
  // placements in seeded windows (below); for each, its whole family of robot choices is
  // evaluated and kept before the next placement: no robot contact; each arm alone at the first
  // `sites_per_arm` sites (in the shared seeded site order) that pass for that arm, out
  // of at most `site_tries_per_arm` tried; both arms at every pair of those sites (different
  // sites). A family is a small containment lattice (none ⊆ single ⊆ pair; left@s and right@s
  // have the same profile), which Alg. 3 prunes. Families are evaluated by the workers
  // (one placement per worker at a time) and consumed in placement order until the target.
  // Regions nest along a row of the placement grid (the same face and yaw, one coordinate
  // stepping: the overhang grows or shrinks by the step), so placements are taken in windows of
  // up to placements_per_window consecutive ones of a row; the windows in a seeded order.
  {
    std::vector<std::vector<std::size_t>> windows;
    auto same_row = [&](std::size_t a, std::size_t b) {
      const Placement& pa = placements[a];
      const Placement& pb = placements[b];
      if (pa.leaning != pb.leaning || pa.resting_face != pb.resting_face) return false;
      if (!pa.T_world_object.linear().isApprox(pb.T_world_object.linear(), 1e-9)) return false;
      const Eigen::Vector3d d = pb.T_world_object.translation() - pa.T_world_object.translation();
      return std::abs(d.z()) < 1e-9 && (std::abs(d.x()) < 1e-9 || std::abs(d.y()) < 1e-9);
    };
    const std::size_t window = static_cast<std::size_t>(settings.placements_per_window);
    for (std::size_t i = 0; i < placement_order.size(); ++i) {
      const std::size_t p = placement_order[i];
      if (windows.empty() || windows.back().size() >= window || !same_row(windows.back().front(), p)) {
        windows.emplace_back();
      }
      windows.back().push_back(p);
    }
    // (Each placement's site list is already in the shared seeded site order: see site_order.)
    std::mt19937_64 rng(settings.seed);
    std::shuffle(windows.begin(), windows.end(), rng);
    placement_order.clear();
    for (const auto& w : windows) placement_order.insert(placement_order.end(), w.begin(), w.end());
  }
  const std::size_t target = steps.target_count;
  const int threads = settings.threads;
  const std::size_t k_sites = static_cast<std::size_t>(settings.sites_per_arm);
  const std::size_t k_tries = static_cast<std::size_t>(settings.site_tries_per_arm);
  const std::size_t family_cap = static_cast<std::size_t>(settings.max_choices_per_placement);
  std::vector<std::unique_ptr<Worker>> workers;
  for (int t = 0; t < threads; ++t) workers.push_back(std::make_unique<Worker>(ctx));

  auto evaluate_family = [&](Worker& w, std::size_t p, std::vector<ItemResult>& results) {
    results.clear();
    const int pi = static_cast<int>(p);
    results.push_back(evaluate(ctx, w, PoolItem{pi, SiteRef{}, SiteRef{}}));
    const bool none_stable = results.back().gravity_stable;
    const std::vector<SiteRef>& sites = sites_of[p];
    std::vector<SiteRef> ok[2];
    std::size_t tried[2] = {0, 0};
    for (const SiteRef& site : sites) {
      bool more = false;
      for (int a = 0; a < 2; ++a) {
        const std::size_t aa = static_cast<std::size_t>(a);
        if (ok[aa].size() >= k_sites || tried[aa] >= k_tries) continue;
        ++tried[aa];
        PoolItem item{pi, SiteRef{}, SiteRef{}, none_stable};
        (a == 0 ? item.left : item.right) = site;
        results.push_back(evaluate(ctx, w, item));
        if (results.back().verdict == Verdict::kept) ok[aa].push_back(site);
        more = true;
      }
      if (!more) break;
    }
    for (const SiteRef& l : ok[0]) {
      for (const SiteRef& r : ok[1]) {
        if (l == r) continue;
        // Both singles were kept, so stable under gravity: the pair is too (Def. 1).
        results.push_back(evaluate(ctx, w, PoolItem{pi, l, r, true}));
      }
    }
  };

  // (placement rank, item rank within its family) -> kept result
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, ItemResult>> kept;
  // Environment-only candidates pass far more often than ones with robot contacts; the cap
  // on their share (Sec. V variety) rarely binds here: a family has at most one.
  const std::size_t max_robot_free = static_cast<std::size_t>(
      std::ceil(settings.max_robot_free_share * static_cast<double>(target)));
  std::size_t robot_free = 0;
  // Families are evaluated by `threads` workers taking the next placement as they become free
  // (at most `lookahead` ahead of the consumer), and consumed here in placement order until the
  // target: the set depends only on that order, never on which thread evaluated what or when.
  const std::size_t n_families = placement_order.size();
  const std::size_t lookahead = 8 * static_cast<std::size_t>(threads);
  const std::size_t progress_every = 2 * static_cast<std::size_t>(threads);
  std::vector<std::vector<ItemResult>> families(n_families);
  std::vector<char> family_done(n_families, 0);
  std::mutex family_mutex;
  std::condition_variable family_ready;   // a family was finished
  std::condition_variable consumer_moved; // the consumer advanced, or stop
  std::size_t next_family = 0;            // next one to hand out (guarded by family_mutex)
  std::size_t consumed = 0;               // families consumed so far (guarded)
  bool stop = false;                      // target reached (guarded)
  auto work = [&](int t) {
    Worker& w = *workers[static_cast<std::size_t>(t)];
    std::vector<ItemResult> local;
    for (;;) {
      std::size_t i = 0;
      {
        std::unique_lock<std::mutex> lock(family_mutex);
        consumer_moved.wait(lock, [&] { return stop || next_family >= n_families || next_family < consumed + lookahead; });
        if (stop || next_family >= n_families) return;
        i = next_family++;
      }
      evaluate_family(w, placement_order[i], local);
      {
        std::lock_guard<std::mutex> lock(family_mutex);
        families[i] = std::move(local);
        family_done[i] = 1;
      }
      local = {};
      family_ready.notify_all();
    }
  };
  counts.setup_s = seconds_since(t_start);
  std::vector<std::thread> pool_threads;
  if (threads > 1) {
    for (int t = 0; t < threads; ++t) pool_threads.emplace_back(work, t);
  }
  for (std::size_t i = 0; i < n_families && kept.size() < target; ++i) {
    std::vector<ItemResult> family;
    if (threads > 1) {
      std::unique_lock<std::mutex> lock(family_mutex);
      family_ready.wait(lock, [&] { return family_done[i] != 0; });
      family = std::move(families[i]);
      consumed = i + 1;
    } else {
      evaluate_family(*workers[0], placement_order[i], family);
    }
    consumer_moved.notify_all();
    std::size_t kept_here = 0;
    for (std::size_t j = 0; j < family.size() && kept.size() < target; ++j) {
      ItemResult& r = family[j];
      ++counts.evaluated;
      switch (r.verdict) {
        case Verdict::kept:
          if (kept_here >= family_cap) break;
          if (r.candidate.profile.robot.empty()) {
            if (robot_free >= max_robot_free) {
              ++counts.skipped_robot_free;
              break;
            }
            ++robot_free;
          }
          ++kept_here;
          kept.emplace_back(std::make_pair(placement_order[i], j), std::move(r));
          break;
        case Verdict::unsupported: ++counts.unsupported; break;
        case Verdict::out_of_reach: ++counts.out_of_reach; break;
        case Verdict::ik_failure: ++counts.ik_failures; break;
        case Verdict::collision: ++counts.collisions; break;
        case Verdict::torque: ++counts.torque_rejections; break;
      }
    }
    if (progress && ((i + 1) % progress_every == 0 || kept.size() >= target || i + 1 == n_families)) {
      progress({counts.evaluated, counts.robot_contact_choices, kept.size(), target});
    }
  }
  {
    std::lock_guard<std::mutex> lock(family_mutex);
    stop = true;
  }
  consumer_moved.notify_all();
  for (std::thread& th : pool_threads) th.join();
  for (const auto& wk : workers) {
    counts.geometry_s += wk->times.geometry;
    counts.ik_s += wk->times.ik;
    counts.collision_s += wk->times.collision;
    counts.torque_s += wk->times.torque;
    counts.access_s += wk->times.access;
  }

  // Listed by placement (enumeration order), each family in its evaluation order.
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [index, r] : kept) {
    out.candidates.push_back(std::move(r.candidate));
    out.access.push_back(std::move(r.access));
  }
  counts.kept = out.candidates.size();
  counts.wall_s = seconds_since(t_start);
  return out;
}

}  // namespace holdfast
