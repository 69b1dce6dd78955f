// PlanConfigChange (Alg. 1 line 5): the manipulation steps between two configurations
// (issue 6). See manipulation.hpp for the contract.
//
// Structure: a Planner keeps the current state of robot and object (joints, grippers, object
// pose, the robot contacts held, the environment contacts of the current placement) and appends
// steps to the result; every step starts at the current state, so the points are continuous.
//  - change_contacts(): same placement (case 1). Per arm the events "release the current
//    contact" (R) and "make the target contact / reach the target joints" (M, a transit plus a
//    straight approach); every interleaving of the two arms' event lists is ranked (more
//    contacts held in between first: "add new contacts first" before "release first") and the
//    first whose every intermediate contact set is stable under gravity (Eq. 2, zero operation
//    wrench) is executed.
//  - transfer(): object pose differs (case 2): a carrying (arm, grasp site) is chosen, the
//    contacts are changed at the start placement to "that grasp only" (case 1), the object is
//    lifted, carried and lowered (stable in the grasp alone at every point), then the contacts
//    are changed to the target's at the new placement (case 1).
#include "holdfast/plan/manipulation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <exception>
#include <functional>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <string>
#include <utility>
#include <vector>

#include "holdfast/model/inverse_kinematics.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/plan/stability.hpp"
#include "seeds.hpp"

namespace holdfast {

const char* to_string(ConfigChangeStatus status) {
  switch (status) {
    case ConfigChangeStatus::planned: return "planned";
    case ConfigChangeStatus::unchanged: return "unchanged";
    case ConfigChangeStatus::no_stable_order: return "no_stable_order";
    case ConfigChangeStatus::no_transfer_grasp: return "no_transfer_grasp";
    case ConfigChangeStatus::ik_failed: return "ik_failed";
    case ConfigChangeStatus::motion_failed: return "motion_failed";
  }
  return "unknown";
}

void validate(const ManipulationSettings& s) {
  validate(s.motion);
  const auto require = [](bool ok, const char* field, double value, const char* expected) {
    if (!ok) {
      std::ostringstream os;
      os << "ManipulationSettings." << field << " = " << value << ": expected " << expected;
      throw std::invalid_argument(os.str());
    }
  };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(s.approach_distance_m), "approach_distance_m", s.approach_distance_m, "> 0");
  require(positive(s.lift_height_m), "lift_height_m", s.lift_height_m, "> 0");
  require(positive(s.gripper_speed_mps), "gripper_speed_mps", s.gripper_speed_mps, "> 0");
  require(s.ik_attempts >= 1, "ik_attempts", s.ik_attempts, ">= 1");
  require(s.stability.friction_edges >= 3, "stability.friction_edges",
          s.stability.friction_edges, ">= 3");
  require(positive(s.straight_velocity_scale) && s.straight_velocity_scale <= 1.0,
          "straight_velocity_scale", s.straight_velocity_scale, "in (0, 1]");
  require(positive(s.straight_tolerance_m), "straight_tolerance_m", s.straight_tolerance_m, "> 0");
  require(std::isfinite(s.grasp_clearance_m) && s.grasp_clearance_m >= 0.0, "grasp_clearance_m",
          s.grasp_clearance_m, ">= 0");
  require(std::isfinite(s.carry_margin) && s.carry_margin >= 1.0, "carry_margin", s.carry_margin,
          ">= 1");
  require(!s.carry_stretches.empty(), "carry_stretches.size()", 0.0, ">= 1");
  for (std::size_t k = 0; k < s.carry_stretches.size(); ++k) {
    const double v = s.carry_stretches[k];
    require(std::isfinite(v) && v >= 1.0 && (k == 0 || v >= s.carry_stretches[k - 1]),
            ("carry_stretches[" + std::to_string(k) + "]").c_str(), v,
            "finite, >= 1 and >= the one before");
  }
  require(s.transfer_options >= 1, "transfer_options", s.transfer_options, ">= 1");
  require(s.transfer_site_tries >= 0, "transfer_site_tries", s.transfer_site_tries, ">= 0");
  require(s.dual_site_tries >= 0, "dual_site_tries", s.dual_site_tries,
          ">= 0 (0: no two-arm press slide or carry)");
  require(s.overhang_tries >= 0, "overhang_tries", s.overhang_tries, ">= 0 (0: no rest placements for a lift)");
  require(s.slide_waypoints >= 0, "slide_waypoints", s.slide_waypoints, ">= 0 (0: slides in one leg)");
  require(positive(s.slide_leg_max_m), "slide_leg_max_m", s.slide_leg_max_m, "> 0");
  require(positive(s.max_press_drag_load), "max_press_drag_load", s.max_press_drag_load, "> 0");
  validate(s.one_press_slide);
  require(positive(s.slide_leg_max_rad), "slide_leg_max_rad", s.slide_leg_max_rad, "> 0");
  require(std::isfinite(s.slide_end_zone_m) && s.slide_end_zone_m >= 0.0, "slide_end_zone_m",
          s.slide_end_zone_m, ">= 0");
  require(s.overhang_step_m > 0.0, "overhang_step_m", s.overhang_step_m, "> 0");
  require(s.overhang_max_m >= 0.0, "overhang_max_m", s.overhang_max_m, ">= 0");
  require(s.dual_options >= 1, "dual_options", s.dual_options, ">= 1");
  require(positive(s.dual_max_joint_step_rad), "dual_max_joint_step_rad", s.dual_max_joint_step_rad,
          "> 0");
}

namespace {

using Clock = std::chrono::steady_clock;

// Key entries of a pose (its 3x4 matrix).
void append_pose(const Pose& T, std::vector<double>& key) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) key.push_back(T.matrix()(r, c));
  }
}

// A seed from the bits of a key (FNV-1a over the doubles' bytes; callers mix it further with
// mix_seed).
std::uint64_t key_seed(const std::vector<double>& key) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (double v : key) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(bits));
    for (int b = 0; b < 8; ++b) {
      h ^= (bits >> (8 * b)) & 0xffULL;
      h *= 0x100000001b3ULL;
    }
  }
  return h;
}
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kSameJointsRad = 1e-9;
constexpr double kSamePoseM = 1e-9;

using detail::mix_seed;

// Everything check_stability reads, for HoldCache.
std::vector<double> hold_key(const StabilityProblem& p, const StabilitySettings& s) {
  std::vector<double> key{static_cast<double>(s.friction_edges), s.feasibility_tolerance,
                          s.solver_tolerance, static_cast<double>(s.max_iterations_factor),
                          static_cast<double>(s.friction_model), p.mass_kg};
  key.reserve(key.size() + 15 + 16 * p.contacts.size());
  const auto add = [&key](const Eigen::Vector3d& v) {
    key.insert(key.end(), v.data(), v.data() + 3);
  };
  add(p.com_m);
  add(p.gravity_mps2);
  add(p.wrench_at_point.force_N);
  add(p.wrench_at_point.torque_Nm);
  add(p.point_m);
  for (const PointContact& c : p.contacts) {
    add(c.position_m);
    add(c.normal);
    key.push_back(c.mu);
    key.push_back(c.max_normal_force_N ? 1.0 : 0.0);
    key.push_back(c.max_normal_force_N.value_or(0.0));
    key.push_back(c.limit_group);
    key.push_back(c.patch);
    key.push_back(c.friction_point_m ? 1.0 : 0.0);
    add(c.friction_point_m.value_or(Eigen::Vector3d::Zero()));
  }
  return key;
}

bool same_pose(const Pose& a, const Pose& b, double tol_m = kSamePoseM) {
  return (a.translation() - b.translation()).norm() <= tol_m &&
         (a.linear() - b.linear()).cwiseAbs().maxCoeff() <= tol_m;
}

bool same_contact(const std::optional<RobotContact>& a, const std::optional<RobotContact>& b) {
  if (!a || !b) return !a && !b;
  return a->kind == b->kind && a->site == b->site;
}

std::string describe_contact(const RobotContact& c) {
  return std::string(c.kind == RobotContactKind::grasp ? "grasp site " : "press site ") +
         std::to_string(c.site);
}

Pose shifted(const Pose& T, const Eigen::Vector3d& delta_world) {
  Pose out = T;
  out.translation() += delta_world;
  return out;
}

// T(s) on the Cartesian line between two poses (position lerp, rotation slerp).
Pose interpolate(const Pose& a, const Pose& b, double s) {
  Pose out = Pose::Identity();
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  out.linear() = qa.slerp(s, qb).toRotationMatrix();
  out.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return out;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

struct Failure {
  ConfigChangeStatus status = ConfigChangeStatus::motion_failed;
  std::string message;
};

// The robot and the object at one instant.
struct State {
  std::array<ArmVector, 2> q{ArmVector::Zero(), ArmVector::Zero()};
  std::array<double, 2> gripper{0.0, 0.0};
  Pose T_world_object = Pose::Identity();
  std::array<std::optional<RobotContact>, 2> contact;
  std::vector<EnvironmentContact> environment;  ///< of the current placement
};

// What an arm should end a contact change with.
struct ArmTarget {
  std::optional<RobotContact> contact;
  ArmVector q = ArmVector::Zero();
  double gripper = 0.0;
};

// A carrying choice for a transfer (case 2).
struct TransferOption {
  Arm arm = Arm::left;
  RobotContact contact;
  ArmVector q_start = ArmVector::Zero();  ///< grasping at the start placement
  ArmVector q_goal = ArmVector::Zero();   ///< grasping at the target placement
  Pose T_tip_object = Pose::Identity();
  double opening_m = 0.0;
  std::string origin;  ///< "held in both", "held in from", ... (messages)
  /// The grasp alone does not hold the object: it slides the object along its support (same
  /// support plane and orientation w.r.t. gravity at both placements) instead of lifting it.
  bool slide = false;
};

class Planner {
 public:
  // `dry_change`: the whole change is a dry run (motions_last), as some routes' legs are first
  // (plan_via_rest_placements).
  Planner(const ManipulationContext& context, const ManipulationSettings& settings,
          ConfigChangeResult& result, bool dry_change = false)
      : ctx_(context), s_(settings), result_(result),
        stability_ws_(16, settings.stability.friction_edges), dry_(dry_change),
        dry_change_(dry_change) {
    if (ctx_.robot.arms().size() < 2) {
      throw std::invalid_argument("plan_configuration_change: the robot has " +
                                  std::to_string(ctx_.robot.arms().size()) +
                                  " arms, expected 2 (left, right)");
    }
    object_body_ = object_body(ctx_.collision);
    resting_ = touch_pairs(object_body_, environment_bodies(ctx_.collision));
    for (int a = 0; a < 2; ++a) {
      hands_[static_cast<std::size_t>(a)] =
          hand_bodies(ctx_.collision, ctx_.robot, chain(static_cast<Arm>(a)));
    }
    gravity_world_ = ctx_.environment.gravity_world_m_s2();
    straight_ = s_.motion;
    straight_.velocity_scale = s_.straight_velocity_scale;
  }

  const std::optional<Failure>& failure() const { return failure_; }
  State& state() { return state_; }

  // ---- helpers ------------------------------------------------------------------------------

  const ArmChain& chain(Arm arm) const {
    return ctx_.robot.arms()[static_cast<std::size_t>(arm)];
  }

  std::vector<EnvironmentContact> environment_of(const Candidate& c) const {
    if (!c.profile.environment.empty()) return c.profile.environment;
    return environment_contacts_at(ctx_.object, ctx_.environment, c.T_world_object);
  }

  // Eq. 2: does the object stay under gravity (and `wrench` applied at T_object_tool) with these
  // contacts?
  // `with_gravity` false: the object's weight is left out of Eq. 2 (a caller's wrench carries
  // the whole load, see lifted()).
  bool stable(const std::vector<EnvironmentContact>& environment,
              const std::vector<const RobotContact*>& robot, const Pose& T_world_object,
              const Wrench& wrench = {}, const Pose& T_object_tool = Pose::Identity(),
              bool with_gravity = true) {
    ContactProfile profile;
    profile.environment = environment;
    for (const RobotContact* c : robot) profile.robot.push_back(*c);
    profile.gravity_dir_object = T_world_object.linear().transpose() * gravity_world_.normalized();
    const ObjectMass mass{ctx_.object.mass_kg(), ctx_.object.com_object_m(),
                          with_gravity ? gravity_world_.norm() : 0.0};
    build_stability_problem(profile, ctx_.object.faces(), mass, wrench, T_object_tool, problem_);
    ++result_.stability_solves;  // counted whether or not the HoldCache answers
    std::vector<double> key;
    if (environment.empty() && ctx_.hold_cache) {
      key = hold_key(problem_, s_.stability);
      if (const std::optional<bool> held = ctx_.hold_cache->find(key)) return *held;
    }
    StabilityQuery verdict;
    verdict.want_residual = false;  // a level rest (no wrench) is decided without a solve
    const bool ok = check_stability(problem_, s_.stability, stability_ws_, verdict).stable();
    if (!key.empty()) ctx_.hold_cache->insert(key, ok);
    return ok;
  }

  // The largest friction coefficient of the supports at either placement (a slide's drag rule).
  static double largest_mu(const std::vector<EnvironmentContact>& env_a,
                           const std::vector<EnvironmentContact>& env_b) {
    double mu = 0.0;
    for (const auto* env : {&env_a, &env_b}) {
      for (const EnvironmentContact& e : *env) mu = std::max(mu, e.mu);
    }
    return mu;
  }

  // Does the press `c` pushing with its full force (what a slide needs to drag the object, see
  // transfer_options' `drags`) tip the object off these supports at T? Eq. 2 with the supports
  // alone and the press's push as the wrench; stable() lets the QP choose any press force in
  // [0, limit], so a push on an overhang that tips the object at its limit passes there.
  bool press_tips(const std::vector<EnvironmentContact>& environment, const RobotContact& c,
                  const Pose& T_world_object) {
    if (c.kind != RobotContactKind::press || c.points_object.empty()) return false;
    const PointContact& tip = c.points_object.front();
    Pose T_object_tool = Pose::Identity();
    T_object_tool.translation() = tip.position_m;
    Wrench push;
    push.force_N = c.max_normal_force_N * tip.normal;  // the normal points into the object
    return !stable(environment, {}, T_world_object, push, T_object_tool);
  }

  // The same for the presses among `robot` pushing together (their pushes as one wrench about
  // the object frame's origin); one contact: press_tips.
  bool presses_tip(const std::vector<EnvironmentContact>& environment,
                   const std::vector<const RobotContact*>& robot, const Pose& T_world_object) {
    if (robot.size() == 1) return press_tips(environment, *robot.front(), T_world_object);
    Wrench push;
    bool pushes = false;
    for (const RobotContact* c : robot) {
      if (c->kind != RobotContactKind::press || c->points_object.empty()) continue;
      const PointContact& tip = c->points_object.front();
      const Eigen::Vector3d force_N = c->max_normal_force_N * tip.normal;
      push.force_N += force_N;
      push.torque_Nm += tip.position_m.cross(force_N);
      pushes = true;
    }
    return pushes && !stable(environment, {}, T_world_object, push);
  }

  // Do the robot contacts alone (no supports) hold the object at T (Eq. 2), for the poses of
  // one path in turn (one memo per path, the same contacts)? The load is carry_margin times the
  // object's effective weight m (g - a) at its centre of mass, a its acceleration (world; zero
  // at rest). The problem depends on T only through that load in the object frame, so a pose
  // loaded like the last one held (within 1e-12) is held too without a solve: on wave_cut 99 %
  // of the two-arm carries' samples are translations.
  struct HeldMemo {
    bool held = false;
    Eigen::Vector3d load_object = Eigen::Vector3d::Zero();
  };
  bool lifted(const std::vector<const RobotContact*>& robot, const Pose& T,
              const Eigen::Vector3d& a_world = Eigen::Vector3d::Zero()) {
    const double cm = s_.carry_margin;
    if (cm == 1.0 && a_world.isZero(0.0)) return stable({}, robot, T);
    // The whole load as the operation, no gravity of its own: the pressure model then takes its
    // centres from the load scaled, as it does for the weight alone (stability.cpp), whatever
    // share of it is inertia.
    Pose T_object_com = Pose::Identity();
    T_object_com.translation() = ctx_.object.com_object_m();
    Wrench load;
    load.force_N =
        cm * ctx_.object.mass_kg() * (T.linear().transpose() * (gravity_world_ - a_world));
    return stable({}, robot, T, load, T_object_com, false);
  }

  bool held_alone(const std::vector<const RobotContact*>& robot, const Pose& T, HeldMemo& memo,
                  const Eigen::Vector3d& a_world = Eigen::Vector3d::Zero()) {
    const Eigen::Vector3d load_object = T.linear().transpose() * (gravity_world_ - a_world);
    if (memo.held && (load_object - memo.load_object).norm() <= 1e-12 * gravity_world_.norm())
      return true;
    memo.held = lifted(robot, T, a_world);
    memo.load_object = load_object;
    return memo.held;
  }

  // Does the grasp `c` alone hold the object at points[from..] of a timed step (its lift, carry
  // and lowering) under its weight and the inertia of the motion with the times stretched by
  // `stretch` (accelerations / stretch^2)? The centre of mass's acceleration at each point by
  // central differences of its neighbours (zero at the ends, where the object is at rest), as
  // holdfast verify loads a carry. Sets `failed_at` to the first point that is not held.
  bool held_in_motion(const RobotContact& c, const std::vector<TrajectoryPoint>& points,
                      std::size_t from, double stretch, std::size_t& failed_at) {
    const Eigen::Vector3d com = ctx_.object.com_object_m();
    HeldMemo memo;
    for (std::size_t k = from; k < points.size(); ++k) {
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      if (k > from && k + 1 < points.size()) {
        const double t0 = points[k - 1].t_s, t1 = points[k].t_s, t2 = points[k + 1].t_s;
        if (t1 - t0 > 1e-9 && t2 - t1 > 1e-9) {
          const Eigen::Vector3d x0 = points[k - 1].T_world_object * com;
          const Eigen::Vector3d x1 = points[k].T_world_object * com;
          const Eigen::Vector3d x2 = points[k + 1].T_world_object * com;
          a = 2.0 * ((x2 - x1) / (t2 - t1) - (x1 - x0) / (t1 - t0)) / (t2 - t0) /
              (stretch * stretch);
        }
      }
      if (!held_alone({&c}, points[k].T_world_object, memo, a)) {
        failed_at = k;
        return false;
      }
    }
    return true;
  }

  // Does a gripper at the site frame T_object_gripper, jaws at opening_m, enter a support with
  // the object at T_world_object?
  bool fingers_in_support(const Pose& T_world_object, const Pose& T_object_gripper, double opening_m) const {
    return shapes_penetrate_environment(gripper_shapes(ctx_.gripper, opening_m),
                                        T_world_object * T_object_gripper, ctx_.environment, 1e-6);
  }

  // Does the object at T touch a support (its contacts into `env`) without entering a structure?
  bool on_support(const Pose& T, std::vector<EnvironmentContact>& env) const {
    env = environment_contacts_at(ctx_.object, ctx_.environment, T);
    return !env.empty() && !shapes_penetrate_environment(ctx_.object.boxes(), T, ctx_.environment, 1e-6);
  }

  // ...and, clear of the robot with both arms parked, does it rest there alone (Eq. 2,
  // gravity): a rest placement to slide through?
  bool rests_alone(const Pose& T) {
    std::vector<EnvironmentContact> env;
    return on_support(T, env) && clear_of_robot(T) && stable(env, {}, T);
  }

  bool clear_of_robot(const Pose& T) {
    if (!rest_check_) rest_check_.emplace(ctx_);
    Eigen::VectorXd q = robot_q();
    set_arm_joint_values(chain(Arm::left), s_.park_left, q);
    set_arm_joint_values(chain(Arm::right), s_.park_right, q);
    // The parked robot is the same from call to call (a slide path's pose checks: millions on
    // wave_cut) unless a gripper opening changed: its kinematics are kept until then.
    if (rest_check_->q_robot.size() != q.size() || rest_check_->q_robot != q) {
      forward_kinematics(ctx_.robot, rest_check_->kinematics, q);
      rest_check_->q_robot = q;
    }
    scene_body_poses(ctx_.collision, rest_check_->kinematics, T, rest_check_->poses);
    return !in_collision(ctx_.collision, rest_check_->collision, rest_check_->poses, resting_).colliding;
  }

  // The rest placements that split a slide from T_a to T_b into legs: the vertices of its object
  // path (slide_path) and points between them, so that no leg is longer than slide_leg_max_m or
  // turns more than slide_leg_max_rad (`extra` more per segment); each one a rest placement
  // (rests_alone). Empty when one leg will do; nullopt when the placements cannot slide, no
  // path is found or a waypoint does not rest. A long slide can change arms on the way.
  std::optional<std::vector<Pose>> slide_waypoints(const Pose& T_a, const Pose& T_b, int extra) {
    if (!slidable(T_a, T_b)) return std::nullopt;
    return cached(slide_key(1.0, extra, T_a, T_b),
                  [&]() { return compute_slide_waypoints(T_a, T_b, extra); });
  }

  // The object path of a slide from T_a to T_b on the support plane (plan_slide_path: clear of
  // the structures and of the robot with its arms parked, on the supports, resting alone except
  // within slide_end_zone_m of either end): start, vertices, goal; nullopt when none is found.
  // Each `variant` (the waypoints' `extra`) searches with a seed of its own, taken from the end
  // poses (and slide_path.seed), not from the change: the same for every change that needs it.
  std::optional<std::vector<Pose>> slide_path(const Pose& T_a, const Pose& T_b, int variant) {
    return cached(slide_key(3.0, variant, T_a, T_b), [&]() {
      return compute_slide_path(T_a, T_b, variant, key_seed(slide_key(1.0, variant, T_a, T_b)));
    });
  }

  // PlacementCache key of a slide's result of one kind (1: waypoints, 3: object path).
  std::vector<double> slide_key(double kind, int variant, const Pose& T_a, const Pose& T_b) const {
    std::vector<double> key{kind, static_cast<double>(variant)};
    append_pose(T_a, key);
    append_pose(T_b, key);
    append_settings(key);
    return key;
  }

  // The settings the placement-only results depend on (PlacementCache keys).
  void append_settings(std::vector<double>& key) const {
    const SlidePathSettings& p = s_.slide_path;
    for (double v : {static_cast<double>(p.max_checks), p.planning_time_s, p.bounds_margin_m,
                     p.yaw_weight_m_per_rad, p.range_m, p.check_step_m,
                     static_cast<double>(p.simplify_rounds), static_cast<double>(p.seed),
                     s_.slide_end_zone_m, s_.slide_leg_max_m, s_.slide_leg_max_rad, s_.overhang_step_m,
                     s_.overhang_max_m, static_cast<double>(s_.stability.friction_edges)}) {
      key.push_back(v);
    }
    for (int j = 0; j < ArmChain::kDof; ++j) key.push_back(s_.park_left[j]);
    for (int j = 0; j < ArmChain::kDof; ++j) key.push_back(s_.park_right[j]);
  }

  // A placement-only result from the context's cache, or computed (and cached); its gravity
  // checks are counted either way, so the counts do not depend on which change came first.
  std::optional<std::vector<Pose>> cached(const std::vector<double>& key,
                                          const std::function<std::optional<std::vector<Pose>>()>& compute) {
    if (ctx_.placement_cache) {
      if (const auto hit = ctx_.placement_cache->find(key)) {
        result_.stability_solves += hit->stability_solves;
        if (!hit->found) return std::nullopt;
        return hit->poses;
      }
    }
    const long long solves_before = result_.stability_solves;
    std::optional<std::vector<Pose>> out = compute();
    if (ctx_.placement_cache) {
      PlacementCache::Entry entry;
      entry.found = out.has_value();
      if (out) entry.poses = *out;
      entry.stability_solves = result_.stability_solves - solves_before;
      ctx_.placement_cache->insert(key, std::move(entry));
    }
    return out;
  }

  // slide_path without the cache.
  std::optional<std::vector<Pose>> compute_slide_path(const Pose& T_a, const Pose& T_b, int variant,
                                                      std::uint64_t seed) {
    const double w = s_.slide_path.yaw_weight_m_per_rad;
    const auto scaled_distance = [w](const Pose& x, const Pose& y) {
      const double dp = (x.translation() - y.translation()).norm();
      const double dr = w * rotation_angle(x.linear(), y.linear());
      return std::sqrt(dp * dp + dr * dr);
    };
    std::vector<EnvironmentContact> env;
    // rests_alone (near the ends: on the supports only), the robot test last: most poses the
    // path search tries fail at the rest (wave_cut, fine: 461 k of 800 k against 22 k that hit
    // the parked robot).
    const auto valid = [&](const Pose& T) {
      if (!on_support(T, env)) return false;
      const bool near_end = scaled_distance(T, T_a) < s_.slide_end_zone_m ||
                            scaled_distance(T, T_b) < s_.slide_end_zone_m;
      return (near_end || stable(env, {}, T)) && clear_of_robot(T);
    };
    SlidePathSettings ps = s_.slide_path;
    ps.seed = mix_seed(seed, 0x511DEULL + static_cast<std::uint64_t>(variant));
    SlidePathResult path = plan_slide_path(T_a, T_b, -gravity_world_, valid, ps);
    if (!path.found) return std::nullopt;
    return std::move(path.poses);
  }

  // slide_waypoints without the cache. A variant whose predecessor found no path is not
  // searched: the same problem with the same budget, only another seed (wave_cut, fine: none of
  // 146 such searches found a path). The predecessor's solves are not counted here: they are
  // its own waypoints' (asked for first).
  std::optional<std::vector<Pose>> compute_slide_waypoints(const Pose& T_a, const Pose& T_b, int extra) {
    for (int variant = 0; variant < extra; ++variant) {
      const long long counted = result_.stability_solves;
      const bool none = !slide_path(T_a, T_b, variant);
      result_.stability_solves = counted;
      if (none) return std::nullopt;
    }
    const std::optional<std::vector<Pose>> path = slide_path(T_a, T_b, extra);
    if (!path) return std::nullopt;
    std::vector<Pose> out;
    for (std::size_t i = 1; i < path->size(); ++i) {
      const Pose& p0 = (*path)[i - 1];
      const Pose& p1 = (*path)[i];
      const double legs = std::max((p1.translation() - p0.translation()).norm() / s_.slide_leg_max_m,
                                   rotation_angle(p0.linear(), p1.linear()) / s_.slide_leg_max_rad);
      const int pieces = std::max(1, static_cast<int>(std::ceil(legs))) + extra;
      for (int k = 1; k < pieces; ++k) out.push_back(interpolate(p0, p1, static_cast<double>(k) / pieces));
      if (i + 1 < path->size()) out.push_back(p1);
    }
    for (const Pose& T : out) {
      if (!rests_alone(T)) return std::nullopt;
    }
    return out;
  }

  // Rest placements for a lift that `T_rest` does not allow: the object slid horizontally (same
  // orientation, same support plane) along a grasp site's outward direction until that site's
  // fingers are clear of the supports, the object rests there alone (Eq. 2, gravity) without
  // entering a structure, and the grasp alone holds it there (and at *T_other, when given, with
  // its fingers clear there too). The nearest slide per site, nearest first, at most `count`
  // (distinct by 1 cm).
  std::vector<Pose> overhang_placements(const Pose& T_rest, const Pose* T_other, int count) {
    std::vector<double> key{2.0, static_cast<double>(count), T_other ? 1.0 : 0.0};
    append_pose(T_rest, key);
    if (T_other) append_pose(*T_other, key);
    append_settings(key);
    return *cached(key, [&]() {
      return std::optional<std::vector<Pose>>(compute_overhang_placements(T_rest, T_other, count));
    });
  }

  std::vector<Pose> compute_overhang_placements(const Pose& T_rest, const Pose* T_other, int count) {
    struct Found {
      double distance_m;
      Pose T;
    };
    std::vector<Found> found;
    const Eigen::Vector3d down = gravity_world_.normalized();
    const auto fingers_clear = [&](const GraspSite& g, const Pose& T) {
      return !fingers_in_support(T, g.T_object_gripper, g.opening_m);
    };
    // The sites of one face slide the object along the same direction: the rest at each step
    // is tested once per direction (wave_cut: 81 % of the tests were repeats).
    struct Ray {
      Eigen::Vector3d out;
      std::vector<char> rests;  // per step tested so far
    };
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < ctx_.sites.grasp.size(); ++i) {
      const GraspSite& g = ctx_.sites.grasp[i];
      if (T_other && !fingers_clear(g, *T_other)) continue;
      // Outward: against the approach (gripper z), projected on the support plane.
      Eigen::Vector3d out = -(T_rest.linear() * g.T_object_gripper.linear().col(2));
      out -= out.dot(down) * down;
      if (out.norm() < 0.5) continue;  // a site approached from above or below: no overhang
      out.normalize();
      auto ray = std::find_if(rays.begin(), rays.end(),
                              [&](const Ray& r) { return (r.out - out).norm() <= 1e-12; });
      if (ray == rays.end()) ray = rays.insert(rays.end(), Ray{out, {}});
      const RobotContact contact = grasp_contact(g, static_cast<int>(i), Arm::left, ctx_.object, ctx_.gripper);
      std::size_t step = 0;
      for (double d = s_.overhang_step_m; d <= s_.overhang_max_m + 1e-9; d += s_.overhang_step_m, ++step) {
        Pose T = T_rest;
        T.translation() += d * ray->out;
        if (step == ray->rests.size()) ray->rests.push_back(rests_alone(T));
        if (!ray->rests[step]) break;  // slid off or into a structure: farther is worse
        if (!fingers_clear(g, T)) continue;
        if (lifted({&contact}, T) && (!T_other || lifted({&contact}, *T_other)))
          found.push_back({d, T});
        break;
      }
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const Found& a, const Found& b) { return a.distance_m < b.distance_m; });
    std::vector<Pose> out;
    for (const Found& f : found) {
      if (static_cast<int>(out.size()) >= count) break;
      bool distinct = true;
      for (const Pose& T : out) distinct = distinct && (T.translation() - f.T.translation()).norm() > 0.01;
      if (distinct) out.push_back(f.T);
    }
    return out;
  }

  std::vector<const RobotContact*> held(const State& st, std::optional<Arm> except = {}) const {
    std::vector<const RobotContact*> out;
    for (int a = 0; a < 2; ++a) {
      if (except && static_cast<int>(*except) == a) continue;
      if (st.contact[static_cast<std::size_t>(a)]) out.push_back(&*st.contact[static_cast<std::size_t>(a)]);
    }
    return out;
  }

  std::vector<RobotContact> held_values(std::optional<Arm> except = {}) const {
    std::vector<RobotContact> out;
    for (const RobotContact* c : held(state_, except)) out.push_back(*c);
    return out;
  }

  // The full robot q of the current state (both arms, fingers from the gripper openings).
  Eigen::VectorXd robot_q() const {
    Eigen::VectorXd q = ctx_.robot.zero_configuration();
    for (int a = 0; a < 2; ++a) {
      const ArmChain& ch = chain(static_cast<Arm>(a));
      set_arm_joint_values(ch, state_.q[static_cast<std::size_t>(a)], q);
      for (int j : ch.finger_joints) {
        const Joint& joint = ctx_.robot.joint(j);
        if (joint.mimic || joint.q_index < 0) continue;
        const double v = 0.5 * (state_.gripper[static_cast<std::size_t>(a)] - ctx_.gripper.closed_gap_m);
        q[joint.q_index] = std::clamp(v, joint.limits.lower, joint.limits.upper);
      }
    }
    apply_mimic_joints(ctx_.robot, q);
    return q;
  }

  // Intended touches: the object on its supports (when `resting`), the hands of the arms in
  // contact (except `except`) and the hand of `touching` (approach / retreat).
  std::vector<AllowedPair> allowed(bool resting, std::optional<Arm> except,
                                   std::optional<Arm> touching) const {
    std::vector<AllowedPair> out;
    if (resting) out = resting_;
    for (int a = 0; a < 2; ++a) {
      const bool in_contact = state_.contact[static_cast<std::size_t>(a)].has_value() &&
                              !(except && static_cast<int>(*except) == a);
      const bool touch = touching && static_cast<int>(*touching) == a;
      if (!in_contact && !touch) continue;
      for (int b : hands_[static_cast<std::size_t>(a)]) {
        out.push_back({b, object_body_, PairRule::kTouch});
      }
    }
    return out;
  }

  void fail(ConfigChangeStatus status, std::string message) {
    if (!failure_) failure_ = Failure{status, std::move(message)};
  }

  // A tip position no joint values reach: farther from the first joint's origin (fixed in the
  // world) than the chain's length, the sum of the distances between consecutive joint origins
  // and from the last one to the tip (each fixed in one link: the same at every q; triangle
  // inequality), plus a margin far above the IK tolerance. IK cannot solve it: skipped.
  bool out_of_reach(Arm arm, const Pose& T_world_tip) const {
    const ArmChain& ch = chain(arm);
    double length_m = ch.T_post.translation().norm();
    for (int k = 1; k < ArmChain::kDof; ++k) length_m += ch.T_pre[static_cast<std::size_t>(k)].translation().norm();
    return (T_world_tip.translation() - ch.T_pre[0].translation()).norm() > length_m + 1e-3;
  }

  // An IK call's key: stream, arm, target, start joints and the settings it depends on.
  std::vector<double> ik_key(std::uint64_t stream, Arm arm, const Pose& T_world_tip,
                             const ArmVector& seed_q) const {
    std::vector<double> key{static_cast<double>(stream), static_cast<double>(arm),
                            static_cast<double>(s_.motion.seed), static_cast<double>(s_.ik_attempts)};
    append_pose(T_world_tip, key);
    for (int j = 0; j < ArmChain::kDof; ++j) key.push_back(seed_q[j]);
    return key;
  }

  // `solve(settings)` for an IK call of stream `stream` from seed_q, the per-change call counter
  // advanced; nullopt, unsolved, for a target out of the arm's reach. A call with restarts takes
  // its restart seed from its key (ik_key) and its result from the context's IkCache: these
  // are the expensive calls, most of them failures that other changes ask for again. Without
  // restarts the seed is not used.
  // (`solve` is a template parameter: this is on every IK call's path, hundreds of thousands per
  // plan.)
  template <typename Solve>
  std::optional<ArmVector> cached_ik(Arm arm, const Pose& T_world_tip, const ArmVector& seed_q,
                                     std::uint64_t stream, bool allow_restarts, const Solve& solve) {
    ++ik_calls_;
    if (out_of_reach(arm, T_world_tip)) return std::nullopt;
    IkSettings ik;
    ik.max_restarts = allow_restarts ? s_.ik_attempts - 1 : 0;
    if (!allow_restarts) return solve(ik);
    const std::vector<double> key = ik_key(stream, arm, T_world_tip, seed_q);
    ik.seed = mix_seed(s_.motion.seed ^ stream, key_seed(key));
    if (ctx_.ik_cache) {
      if (const auto hit = ctx_.ik_cache->find(key)) return *hit;
    }
    std::optional<ArmVector> q = solve(ik);
    if (ctx_.ik_cache) ctx_.ik_cache->insert(key, q);
    return q;
  }

  std::optional<ArmVector> ik(Arm arm, const Pose& T_world_tip, const ArmVector& seed_q,
                              bool allow_restarts) {
    return cached_ik(arm, T_world_tip, seed_q, 0x1CEULL, allow_restarts,
                     [&](const IkSettings& settings) -> std::optional<ArmVector> {
                       const IkResult r = solve_ik(chain(arm), T_world_tip, settings, seed_q);
                       if (!r.solved()) return std::nullopt;
                       return r.q;
                     });
  }

  // A straight Cartesian segment of the arm's tip from its pose at q_start to T_goal, as a
  // joint-space polyline of IK solutions seeded from their neighbours (midpoints wherever the
  // joint interpolation strays from the line). nullopt when IK fails or jumps.
  std::optional<std::vector<ArmVector>> straight_path(Arm arm, const ArmVector& q_start,
                                                      const Pose& T_goal) {
    const Pose T_start = arm_tip_pose(chain(arm), q_start);
    return tip_path(arm, q_start, [&](double s) { return interpolate(T_start, T_goal, s); }, 1,
                    s_.straight_tolerance_m);
  }

  // The same for any tip path T_tip(s), s in [0, 1], T_tip(0) = the tip at q_start: IK at
  // `pieces` even steps of s, then bisection where the joint interpolation strays by more than
  // tolerance_m (or 1 degree) from the path. `tight`: every waypoint solved to 1e-9 (ik_tight)
  // and the rotation held as closely as the position (see refine), so that the path's error is
  // the interpolation's alone (a slide: the object follows the tip within plan_check's 1e-4 m
  // hold, which the IK tolerance alone would use up).
  std::optional<std::vector<ArmVector>> tip_path(Arm arm, const ArmVector& q_start,
                                                 const std::function<Pose(double)>& T_tip,
                                                 int pieces, double tolerance_m, bool tight = false) {
    std::vector<ArmVector> path{q_start};
    ArmVector q_prev = q_start;
    for (int k = 1; k <= pieces; ++k) {
      const double s_a = static_cast<double>(k - 1) / pieces;
      const double s_b = static_cast<double>(k) / pieces;
      std::optional<ArmVector> q_b = path_ik(arm, T_tip(s_b), q_prev, false, tight);
      if (!q_b) q_b = path_ik(arm, T_tip(s_b), q_prev, true, tight);
      if (!q_b) return std::nullopt;
      if (!refine(arm, T_tip, s_a, s_b, q_prev, *q_b, 0, tolerance_m, tight, path)) return std::nullopt;
      q_prev = *q_b;
    }
    return path;
  }

  std::optional<ArmVector> path_ik(Arm arm, const Pose& T_world_tip, const ArmVector& seed_q,
                                   bool allow_restarts, bool tight) {
    return tight ? ik_tight(arm, T_world_tip, seed_q, allow_restarts)
                 : ik(arm, T_world_tip, seed_q, allow_restarts);
  }

  // Appends the polyline from q_a (excluded) to q_b (included) for the path piece [s_a, s_b].
  bool refine(Arm arm, const std::function<Pose(double)>& T_tip, double s_a, double s_b,
              const ArmVector& q_a, const ArmVector& q_b, int depth, double tolerance_m, bool tight,
              std::vector<ArmVector>& out) {
    // A jump (another IK branch) cannot be a short path piece.
    const double piece_m = (T_tip(s_b).translation() - T_tip(s_a).translation()).norm();
    if ((q_b - q_a).cwiseAbs().maxCoeff() > 0.3 + 20.0 * piece_m) return false;
    const double s_mid = 0.5 * (s_a + s_b);
    const ArmVector q_mid = 0.5 * (q_a + q_b);
    const Pose T_line = T_tip(s_mid);
    const Pose T_mid = arm_tip_pose(chain(arm), q_mid);
    // Tight (a dragged object): the rotation bound moves a point 1 m from the tip by at most
    // tolerance_m too, and a piece that does not converge fails instead of being accepted.
    const double rotation_tolerance_rad = tight ? tolerance_m / 1.0 : kDeg;
    const bool close = (T_mid.translation() - T_line.translation()).norm() <= tolerance_m &&
                       rotation_angle(T_mid.linear(), T_line.linear()) <= rotation_tolerance_rad;
    if (close || (!tight && depth >= 6)) {
      out.push_back(q_b);
      return true;
    }
    if (depth >= 8) return false;
    const std::optional<ArmVector> q_on = path_ik(arm, T_line, q_mid, false, tight);
    if (!q_on) return false;
    return refine(arm, T_tip, s_a, s_mid, q_a, *q_on, depth + 1, tolerance_m, tight, out) &&
           refine(arm, T_tip, s_mid, s_b, *q_on, q_b, depth + 1, tolerance_m, tight, out);
  }

  // ---- steps --------------------------------------------------------------------------------

  TrajectoryPoint point_now(double t_s) const {
    TrajectoryPoint p;
    p.t_s = t_s;
    p.q_left = state_.q[0];
    p.q_right = state_.q[1];
    p.gripper_left_m = state_.gripper[0];
    p.gripper_right_m = state_.gripper[1];
    p.T_world_object = state_.T_world_object;
    return p;
  }

  TrajectoryStep& begin_step(StepKind kind, Arm arm, std::vector<RobotContact> holding) {
    TrajectoryStep step;
    step.kind = kind;
    step.arm = arm;
    step.holding = std::move(holding);
    step.points.push_back(point_now(0.0));
    result_.steps.push_back(std::move(step));
    return result_.steps.back();
  }

  void end_step() {
    TrajectoryStep& step = result_.steps.back();
    if (step.points.size() < 2) step.points.push_back(step.points.back());
  }

  double step_time() const { return result_.steps.back().points.back().t_s; }

  void gripper_to(Arm arm, double opening_m) {
    double& g = state_.gripper[static_cast<std::size_t>(arm)];
    if (g == opening_m) return;
    const double dt = std::abs(opening_m - g) / s_.gripper_speed_mps;
    const double t0 = step_time();
    g = opening_m;
    result_.steps.back().points.push_back(point_now(t0 + dt));
  }

  // Appends timed arm samples (the first, at t = 0, is the current state); with a carried
  // object its pose follows the tip (T_world_tip * T_tip_object).
  // With `on_support` (a slide) the object stays on its support plane: the pose the gripper
  // gives (within the slide's path tolerance of the plane) is projected onto it, keeping its
  // horizontal position and yaw, so that the supports it rests on are exactly in contact.
  void follow(Arm arm, const std::vector<ArmTrajectoryPoint>& samples,
              const std::optional<Pose>& T_tip_object, const std::optional<Pose>& on_support = {}) {
    const double t0 = step_time();
    const Eigen::Vector3d up = -gravity_world_.normalized();
    for (std::size_t k = 1; k < samples.size(); ++k) {
      state_.q[static_cast<std::size_t>(arm)] = samples[k].q;
      if (T_tip_object) {
        Pose T = arm_tip_pose(chain(arm), samples[k].q) * *T_tip_object;
        if (on_support) {
          // Yaw about `up` relative to the support pose, then the support pose turned by it.
          const Eigen::Matrix3d R_rel = T.linear() * on_support->linear().transpose();
          const Eigen::Vector3d x = on_support->linear().col(0).cross(up).norm() > 1e-6
                                        ? (Eigen::Vector3d::UnitX() - up.x() * up).normalized()
                                        : (Eigen::Vector3d::UnitY() - up.y() * up).normalized();
          const Eigen::Vector3d xr = R_rel * x;
          const double yaw = std::atan2(up.dot(x.cross(xr)), x.dot(xr - up.dot(xr) * up));
          Pose P = Pose::Identity();
          P.linear() = Eigen::AngleAxisd(yaw, up).toRotationMatrix() * on_support->linear();
          P.translation() = T.translation() - up.dot(T.translation() - on_support->translation()) * up;
          T = P;
        }
        state_.T_world_object = T;
      }
      result_.steps.back().points.push_back(point_now(t0 + samples[k].t_s));
    }
  }

  bool straight_move(Arm arm, const std::vector<ArmVector>& path, bool resting,
                     std::optional<Arm> touching, const std::optional<Pose>& T_tip_object,
                     const std::string& what, const std::optional<Pose>& on_support = {}) {
    ArmMotionScene scene;
    scene.q_robot = robot_q();
    scene.T_world_object = state_.T_world_object;
    scene.T_gripper_object = T_tip_object;
    const ArmPathCheck check = check_arm_path(ctx_.robot, ctx_.collision, scene, arm, path,
                                              allowed(resting, arm, touching), s_.motion);
    if (!check.free) {
      fail(ConfigChangeStatus::motion_failed, what + ": straight segment in collision: " + check.message);
      return false;
    }
    double duration_s = 0.0;
    follow(arm, time_arm_path(ctx_.robot, arm, path, straight_, duration_s), T_tip_object,
           on_support);
    return true;
  }

  // A free arm's motion (RRTConnect). In a dry run (motions_last) only its ends are checked
  // and the arm is put at the goal: a transit whose ends are valid is taken to plan (it did
  // every time on wave_cut at the fine size: 786 searches, none timed out).
  bool transit(Arm arm, const ArmVector& q_goal, const std::string& what) {
    ArmMotionScene scene;
    scene.q_robot = robot_q();
    scene.T_world_object = state_.T_world_object;
    ArmMotionSettings motion = s_.motion;
    motion.seed = mix_seed(s_.motion.seed, motion_calls_++);
    const auto ai = static_cast<std::size_t>(arm);
    const std::vector<AllowedPair> pairs = allowed(!state_.environment.empty(), arm, std::nullopt);
    const ArmMotionResult r =
        dry_ ? check_arm_motion_ends(ctx_.robot, ctx_.collision, scene, arm, state_.q[ai], q_goal,
                                     pairs, motion)
             : plan_arm_motion(ctx_.robot, ctx_.collision, scene, arm, state_.q[ai], q_goal,
                               pairs, motion);
    if (!r.solved()) {
      fail(ConfigChangeStatus::motion_failed,
           "transit of " + std::string(to_string(arm)) + " arm to " + what + ": " +
               to_string(r.status) + (r.message.empty() ? "" : ": " + r.message));
      return false;
    }
    ++result_.motions;
    if (dry_) {
      state_.q[ai] = q_goal;
      result_.steps.back().points.push_back(point_now(step_time()));
      return true;
    }
    follow(arm, r.trajectory, std::nullopt);
    return true;
  }

  // Runs `attempt` (a contact change, or one with a transfer between two) first as a dry run,
  // its transits' searches left out (transit), and for real only when the dry run succeeds:
  // the searches are most of a change's cost and rarely fail, the failures come from its
  // approaches, contact orders, IK and carries, found by the dry run before any transit is
  // searched. The counters that seed the change's IK and motions advance in the dry run as in
  // a real one: a failed dry run leaves them (and the counts of motions and stability solves)
  // as the real failure would have, a successful one is undone (state, steps, counters) and
  // replayed for real. So the plans are those of planning every attempt for real, unless a
  // transit search fails where its dry run went on. Nested calls run as part of the outer run.
  // In a change planned dry as a whole (dry_change_) an outermost attempt is that dry run alone.
  bool motions_last(const std::function<bool()>& attempt) {
    if (dry_change_ && attempts_running_ == 0 && s_.motions_last) {
      const State saved_state = state_;
      const std::size_t saved_steps = result_.steps.size();
      struct Running {
        int& n;
        explicit Running(int& count) : n(count) { ++n; }
        ~Running() { --n; }
      };
      const Running running(attempts_running_);
      if (attempt()) return true;
      state_ = saved_state;
      result_.steps.resize(saved_steps);
      return false;
    }
    if (dry_ || !s_.motions_last) return attempt();
    const State saved_state = state_;
    const std::size_t saved_steps = result_.steps.size();
    const int saved_motions = result_.motions;
    const long long saved_solves = result_.stability_solves;
    const std::uint64_t saved_motion_calls = motion_calls_;
    const std::uint64_t saved_ik_calls = ik_calls_;
    struct DryScope {
      bool& dry;
      explicit DryScope(bool& d) : dry(d) { dry = true; }
      ~DryScope() { dry = false; }
    };
    bool ok = false;
    {
      const DryScope scope(dry_);
      ok = attempt();
    }
    state_ = saved_state;
    result_.steps.resize(saved_steps);
    if (!ok) return false;
    result_.motions = saved_motions;
    result_.stability_solves = saved_solves;
    motion_calls_ = saved_motion_calls;
    ik_calls_ = saved_ik_calls;
    failure_.reset();
    return attempt();
  }

  // The jaw opening for approaching / leaving a grasp of `opening_m`: grasp_clearance_m per
  // side, within the gripper's range (a wider opening can push a finger into another box of
  // the object, e.g. the board next to a stool leg).
  double open_for(double opening_m) const {
    return std::min(ctx_.gripper.max_opening_m, opening_m + 2.0 * s_.grasp_clearance_m);
  }

  // IK for a contact's tip pose whose joints and pre-contact pose (backed off along the
  // approach, full or half distance) are collision-free with the object at T_world_object and
  // the other arm where it is: the solution from seed_q first, then from up to ik_attempts - 1
  // seeds scattered around it (a 7-joint arm has many solutions; the nearest one may put the
  // forearm into the torso).
  // `accept` (optional) must also hold for the joints (e.g. a slide's tip path tracks from them).
  std::optional<ArmVector> contact_ik(Arm arm, const Pose& T_world_tip, const ArmVector& seed_q,
                                      const Pose& T_world_object, double opening_m,
                                      const std::function<bool(const ArmVector&)>& accept = {}) {
    const Pose saved = state_.T_world_object;
    state_.T_world_object = T_world_object;
    std::mt19937_64 rng(mix_seed(s_.motion.seed ^ 0xC0117AC7ULL, ik_calls_));
    std::normal_distribution<double> noise(0.0, 0.6);
    const ArmChain& ch = chain(arm);
    std::optional<ArmVector> found;
    for (int attempt = 0; attempt < s_.ik_attempts && !found; ++attempt) {
      ArmVector seed = seed_q;
      if (attempt > 0) {
        for (int j = 0; j < ArmChain::kDof; ++j) seed[j] = std::clamp(seed[j] + noise(rng), ch.lower[j], ch.upper[j]);
      }
      const std::optional<ArmVector> q = ik(arm, T_world_tip, seed, attempt == 0);
      // The first IK restarts from seeds over the whole joint space: when it finds nothing,
      // the scattered seeds near seed_q (kept for joints that collide) almost never do (the
      // stool at fine size: 44 of 26,066 such calls, for 7 more IK solves each).
      if (!q && attempt == 0) break;
      if (!q || !path_free(arm, {*q}, opening_m, arm) || (accept && !accept(*q))) continue;
      for (const double d : {s_.approach_distance_m, 0.5 * s_.approach_distance_m}) {
        const auto back = backed_off_path(arm, *q, d);
        if (back && path_free(arm, *back, opening_m, arm)) {
          found = q;
          break;
        }
      }
    }
    state_.T_world_object = saved;
    return found;
  }

  // The straight path from q (a contact) to the tip backed off by distance_m along -z.
  std::optional<std::vector<ArmVector>> backed_off_path(Arm arm, const ArmVector& q, double distance_m) {
    const Pose T_tip = arm_tip_pose(chain(arm), q);
    return straight_path(arm, q, shifted(T_tip, -distance_m * T_tip.linear().col(2)));
  }

  // Is the straight path free with the arm's jaws at opening_m (the object resting, the hands in
  // contact and `touching` allowed to touch it)? A probe: straight_move makes the real check.
  bool path_free(Arm arm, const std::vector<ArmVector>& path, double opening_m, Arm touching) {
    const double saved = state_.gripper[static_cast<std::size_t>(arm)];
    state_.gripper[static_cast<std::size_t>(arm)] = opening_m;
    ArmMotionScene scene;
    scene.q_robot = robot_q();
    scene.T_world_object = state_.T_world_object;
    state_.gripper[static_cast<std::size_t>(arm)] = saved;
    return check_arm_path(ctx_.robot, ctx_.collision, scene, arm, path,
                          allowed(!state_.environment.empty(), arm, touching), s_.motion)
        .free;
  }

  // R: open / lift off, straight retreat against the approach (the tip's z axis).
  bool release(Arm arm) {
    const auto ai = static_cast<std::size_t>(arm);
    const RobotContact contact = *state_.contact[ai];
    const std::string what = std::string("release of ") + to_string(arm) + " arm from " +
                             describe_contact(contact);
    const double opening_m =
        contact.kind == RobotContactKind::grasp ? open_for(state_.gripper[ai]) : state_.gripper[ai];
    // The full retreat, or half of it when the full one collides.
    std::optional<std::vector<ArmVector>> path;
    for (const double d : {s_.approach_distance_m, 0.5 * s_.approach_distance_m}) {
      path = backed_off_path(arm, state_.q[ai], d);
      if (path && path_free(arm, *path, opening_m, arm)) break;
    }
    if (!path) {
      fail(ConfigChangeStatus::ik_failed, what + ": no IK for the retreat pose");
      return false;
    }
    begin_step(StepKind::release, arm, held_values(arm));
    gripper_to(arm, opening_m);
    if (!straight_move(arm, *path, !state_.environment.empty(), arm, std::nullopt, what)) return false;
    state_.contact[ai].reset();
    end_step();
    return true;
  }

  // M: transit to the pre-contact pose and approach (or transit to the target's free joints).
  bool make(Arm arm, const ArmTarget& target) {
    const auto ai = static_cast<std::size_t>(arm);
    if (!target.contact) {
      begin_step(StepKind::transit, arm, held_values(arm));
      if ((state_.q[ai] - target.q).cwiseAbs().maxCoeff() > kSameJointsRad &&
          !transit(arm, target.q, "its free pose")) {
        return false;
      }
      state_.q[ai] = target.q;
      gripper_to(arm, target.gripper);
      end_step();
      return true;
    }
    const RobotContact& contact = *target.contact;
    const std::string site = describe_contact(contact);
    const bool grasp = contact.kind == RobotContactKind::grasp;
    // The full approach, or half of it when the pre-contact pose or the approach collides.
    const double opening_m = grasp ? open_for(target.gripper) : 0.0;
    std::optional<std::vector<ArmVector>> path;
    for (const double d : {s_.approach_distance_m, 0.5 * s_.approach_distance_m}) {
      path = backed_off_path(arm, target.q, d);
      if (path && path_free(arm, *path, opening_m, arm)) break;
    }
    if (!path) {
      fail(ConfigChangeStatus::ik_failed, std::string(to_string(arm)) + " arm: no IK for the pre-" +
                                              (grasp ? "grasp" : "press") + " pose of " + site);
      return false;
    }
    std::reverse(path->begin(), path->end());  // pre-contact -> contact
    const std::string pre = std::string("pre-") + (grasp ? "grasp" : "press") + " of " + site;
    begin_step(StepKind::transit, arm, held_values(arm));
    if (!transit(arm, path->front(), pre)) return false;
    end_step();
    begin_step(grasp ? StepKind::grasp : StepKind::press, arm, held_values(arm));
    gripper_to(arm, opening_m);
    if (!straight_move(arm, *path, !state_.environment.empty(), arm, std::nullopt,
                       std::string(grasp ? "grasp" : "press") + " of " + site + " by " +
                           to_string(arm) + " arm")) {
      return false;
    }
    state_.q[ai] = target.q;
    gripper_to(arm, target.gripper);
    state_.contact[ai] = contact;
    end_step();
    return true;
  }

  // Case 1: same placement, contacts (and free arms' joints) change to `target`.
  // An arm that keeps its contact but must end at other joints moves along its self-motion
  // (a 7-joint arm has a one-dimensional family of joints for one tip pose): joints
  // interpolated towards q_goal, each projected back onto the fixed tip pose by a tight IK
  // seeded there. false (nothing changed) when a projection fails, jumps, or does not end at
  // q_goal, or the motion collides; a release and a new contact are then needed.
  bool hold_reconfigure(Arm arm, const ArmVector& q_goal, const std::string& phase) {
    const auto ai = static_cast<std::size_t>(arm);
    const ArmVector q_start = state_.q[ai];
    const Pose T_tip = arm_tip_pose(chain(arm), q_start);
    const int steps = std::max(1, static_cast<int>(std::ceil((q_goal - q_start).cwiseAbs().maxCoeff() / 0.05)));
    std::vector<ArmVector> path{q_start};
    for (int k = 1; k <= steps; ++k) {
      const ArmVector seed = q_start + (static_cast<double>(k) / steps) * (q_goal - q_start);
      const std::optional<ArmVector> q = ik_tight(arm, T_tip, seed, false);
      if (!q || (*q - path.back()).cwiseAbs().maxCoeff() > 0.15) return false;
      // Midpoints where the joint interpolation moves the tip (the self-motion manifold is
      // curved): the object held stays within plan_check's hold of the tip.
      const ArmVector q_prev = path.back();
      if (!refine(arm, [&](double) { return T_tip; }, 0.0, 1.0, q_prev, *q, 0,
                  0.025 * s_.straight_tolerance_m, true, path))
        return false;
    }
    if ((path.back() - q_goal).cwiseAbs().maxCoeff() > 1e-6) return false;
    path.back() = q_goal;
    const std::size_t steps_before = result_.steps.size();
    begin_step(StepKind::transfer, arm, held_values());
    if (!straight_move(arm, path, !state_.environment.empty(), arm, std::nullopt,
                       phase + ": " + to_string(arm) + " arm's self-motion holding its contact")) {
      failure_.reset();
      result_.steps.resize(steps_before);
      state_.q[ai] = q_start;
      return false;
    }
    end_step();
    return true;
  }

  bool change_contacts(const std::array<ArmTarget, 2>& target, const std::string& phase) {
    for (int a = 0; a < 2; ++a) {
      const auto ai = static_cast<std::size_t>(a);
      if (state_.contact[ai] && same_contact(state_.contact[ai], target[ai].contact) &&
          (state_.q[ai] - target[ai].q).cwiseAbs().maxCoeff() > kSameJointsRad) {
        hold_reconfigure(static_cast<Arm>(a), target[ai].q, phase);
      }
    }
    // Per arm: its events, R (release) and/or M (make / reach the target).
    std::array<std::vector<char>, 2> events;
    for (int a = 0; a < 2; ++a) {
      const auto ai = static_cast<std::size_t>(a);
      const ArmTarget& t = target[ai];
      const bool joints_differ = (state_.q[ai] - t.q).cwiseAbs().maxCoeff() > kSameJointsRad;
      const bool contact_differs = !same_contact(state_.contact[ai], t.contact);
      if (!joints_differ && !contact_differs) {
        if (state_.gripper[ai] != t.gripper && !t.contact) {
          begin_step(StepKind::transit, static_cast<Arm>(a), held_values(static_cast<Arm>(a)));
          gripper_to(static_cast<Arm>(a), t.gripper);
          end_step();
        }
        continue;
      }
      if (state_.contact[ai]) events[ai].push_back('R');
      events[ai].push_back('M');
    }
    if (events[0].empty() && events[1].empty()) return true;

    // Candidate orders: every interleaving of the two lists (arm 0's events first when tied).
    struct Order {
      std::vector<std::pair<int, char>> events;
      int held_sum = 0;  // contacts held over the intermediate sets (more: add-first)
      std::size_t index = 0;
    };
    std::vector<Order> orders;
    std::vector<std::pair<int, char>> current;
    const auto enumerate = [&](auto&& self, std::size_t i0, std::size_t i1) -> void {
      if (i0 == events[0].size() && i1 == events[1].size()) {
        orders.push_back({current, 0, orders.size()});
        return;
      }
      if (i0 < events[0].size()) {
        current.emplace_back(0, events[0][i0]);
        self(self, i0 + 1, i1);
        current.pop_back();
      }
      if (i1 < events[1].size()) {
        current.emplace_back(1, events[1][i1]);
        self(self, i0, i1 + 1);
        current.pop_back();
      }
    };
    enumerate(enumerate, 0, 0);

    // The contact sets after each event, as (contact of arm 0, contact of arm 1): 0 none,
    // 1 the current one, 2 the target one. Stability memoized per set.
    std::map<std::pair<int, int>, bool> memo;
    const auto set_stable = [&](int c0, int c1) {
      const auto key = std::make_pair(c0, c1);
      if (const auto it = memo.find(key); it != memo.end()) return it->second;
      std::vector<const RobotContact*> contacts;
      const int cs[2] = {c0, c1};
      for (int a = 0; a < 2; ++a) {
        const auto ai = static_cast<std::size_t>(a);
        if (cs[a] == 1) contacts.push_back(&*state_.contact[ai]);
        if (cs[a] == 2) contacts.push_back(&*target[ai].contact);
      }
      const bool ok = stable(state_.environment, contacts, state_.T_world_object);
      memo.emplace(key, ok);
      return ok;
    };
    const auto initial_of = [&](int a) { return state_.contact[static_cast<std::size_t>(a)] ? 1 : 0; };
    const auto target_of = [&](int a) { return target[static_cast<std::size_t>(a)].contact ? 2 : 0; };
    for (Order& order : orders) {
      int c[2] = {initial_of(0), initial_of(1)};
      for (std::size_t k = 0; k + 1 < order.events.size(); ++k) {
        const auto [a, e] = order.events[k];
        c[a] = e == 'R' ? 0 : target_of(a);
        order.held_sum += (c[0] != 0) + (c[1] != 0);
      }
    }
    std::stable_sort(orders.begin(), orders.end(),
                     [](const Order& x, const Order& y) { return x.held_sum > y.held_sum; });
    // The stable orders, best first; each is executed until one succeeds (a motion that
    // fails in one order, e.g. a pre-contact pose blocked by the other arm, may work in the next).
    std::vector<const Order*> stable_orders;
    for (const Order& order : orders) {
      int c[2] = {initial_of(0), initial_of(1)};
      bool ok = true;
      for (const auto& [a, e] : order.events) {
        c[a] = e == 'R' ? 0 : target_of(a);
        if (!set_stable(c[0], c[1])) {
          ok = false;
          break;
        }
      }
      if (ok) stable_orders.push_back(&order);
    }
    if (stable_orders.empty()) {
      fail(ConfigChangeStatus::no_stable_order,
           phase + ": no order of releases and new contacts keeps the object stable under "
                   "gravity (" + std::to_string(orders.size()) + " orders tried)");
      return false;
    }
    const State saved_state = state_;
    const std::size_t saved_steps = result_.steps.size();
    const int saved_motions = result_.motions;
    std::optional<Failure> first_failure;
    for (const Order* order : stable_orders) {
      state_ = saved_state;
      result_.steps.resize(saved_steps);
      result_.motions = saved_motions;
      failure_.reset();
      bool ok = true;
      for (const auto& [a, e] : order->events) {
        const Arm arm = static_cast<Arm>(a);
        if (e == 'R' ? !release(arm) : !make(arm, target[static_cast<std::size_t>(a)])) {
          ok = false;
          break;
        }
      }
      if (ok) return true;
      if (!first_failure) first_failure = failure_;
    }
    failure_ = first_failure;
    return false;
  }

  // ---- case 2: transfer ---------------------------------------------------------------------

  // Does the (arm, q) grasp put the object where it should be? (the IK of a candidate may use
  // the other finger order than the site table's first variant).
  bool grasp_matches(Arm arm, const ArmVector& q, const Pose& T_tip_object, const Pose& T_world_object) const {
    return same_pose(arm_tip_pose(chain(arm), q) * T_tip_object, T_world_object, 1e-4);
  }

  std::vector<TransferOption> transfer_options(const Candidate& from, const Candidate& to) {
    std::vector<TransferOption> options;
    site_scan_ = SiteScan{};
    const Pose& T_a = from.T_world_object;
    const Pose& T_b = to.T_world_object;
    // Lift and carry when the grasp alone holds the object at both placements; else slide
    // when the placements allow it and the grasp with the supports holds at both ends (the
    // whole slide is checked when it is planned). No slide when every slide path of the object
    // alone enters a structure: each slide option would take an option's place and fail at that
    // path, after its tip-path IK (the stool at fine size: 52 failed changes instead of 61, the
    // same plan).
    const bool same_plane = slidable(T_a, T_b);
    site_scan_.slide_paths_blocked = same_plane && !slide_path_clear(T_a, T_b);
    const bool can_slide = same_plane && !site_scan_.slide_paths_blocked;
    site_scan_.can_slide = can_slide;
    const std::vector<EnvironmentContact> env_a = environment_of(from);
    const std::vector<EnvironmentContact> env_b = environment_of(to);
    // A press can only slide the object, and only if its fingertip friction at the largest
    // pressing force beats the supports' friction under that force plus the weight
    // (quasi-static drag of a translation; the yaw part of a slide is not analysed); pushing
    // with that force, it must not tip the object off its supports either (press_tips).
    const double mu_support = largest_mu(env_a, env_b);
    const double weight_N = ctx_.object.mass_kg() * gravity_world_.norm();
    const auto drags = [&](const RobotContact& c) {
      return c.mu * c.max_normal_force_N > mu_support * (c.max_normal_force_N + weight_N);
    };
    // One press cannot turn the object or drag it off the line through its centre of mass
    // (press_slide.hpp): such slides are left to both arms' presses (dual_press_transfer).
    const auto one_press_can = [&](const RobotContact& c) {
      if (c.points_object.empty()) return false;
      const bool can = press_can_slide(
          rotation_angle(T_a.linear(), T_b.linear()),
          press_off_line_rad(T_a, T_b, contact_centre_object(c), ctx_.object.com_object_m(),
                             s_.one_press_slide),
          s_.one_press_slide);
      if (!can) ++site_scan_.press_cannot;
      return can;
    };
    const auto usable = [&](const RobotContact& c, bool& slide) {
      slide = false;
      if (c.kind == RobotContactKind::grasp && lifted({&c}, T_a) && lifted({&c}, T_b)) return true;
      slide = can_slide && (c.kind == RobotContactKind::grasp || (drags(c) && one_press_can(c))) &&
              stable(env_a, {&c}, T_a) && stable(env_b, {&c}, T_b) &&
              !press_tips(env_a, c, T_a) && !press_tips(env_b, c, T_b);
      return slide;
    };
    // A slide also needs the object's own path to hold with the contact (slide_path_holds),
    // checked last before any IK (the wave_cut task at fine size: most press slides failed
    // there after their IK, 0.5-1 s each). It depends on the contact's site alone: both arms
    // share it.
    std::map<std::pair<int, int>, bool> path_holds;  // (kind, site) -> slide_path_holds
    const auto path_holds_for = [&](const RobotContact& c) {
      const std::pair<int, int> key{static_cast<int>(c.kind), c.site};
      auto holds = path_holds.find(key);
      if (holds == path_holds.end()) holds = path_holds.emplace(key, slide_path_holds(T_a, T_b, {&c})).first;
      if (!holds->second) site_scan_.slide_path_lost = true;
      return holds->second;
    };
    const auto q_of = [](const Candidate& c, int a) { return a == 0 ? c.q_left : c.q_right; };
    const auto grip_of = [](const Candidate& c, int a) { return a == 0 ? c.gripper_left_m : c.gripper_right_m; };
    // The backed-off pose of a grasp at q (its pre-grasp / after-release pose) has an IK.
    const auto backs_off = [&](Arm arm, const ArmVector& q) {
      const Pose T_tip = arm_tip_pose(chain(arm), q);
      return ik(arm, shifted(T_tip, -s_.approach_distance_m * T_tip.linear().col(2)), q, false)
          .has_value();
    };
    const auto add = [&](TransferOption o) {
      for (const TransferOption& x : options) {
        if (x.arm == o.arm && x.contact.kind == o.contact.kind && x.contact.site == o.contact.site) return;
      }
      if (static_cast<int>(options.size()) >= s_.transfer_options) return;
      // Cheap IK pre-checks of the approach at the start and the release at the goal when the
      // grasp has to be made there (not for a grasp `from` already holds / `to` keeps).
      const RobotContact* fc = robot_contact(from.profile, o.arm);
      const RobotContact* tc = robot_contact(to.profile, o.arm);
      const bool held_before = fc && fc->kind == o.contact.kind && fc->site == o.contact.site;
      const bool kept_after = tc && tc->kind == o.contact.kind && tc->site == o.contact.site;
      if (!held_before && !backs_off(o.arm, o.q_start)) return;
      if (!kept_after && !backs_off(o.arm, o.q_goal)) return;
      options.push_back(std::move(o));
    };
    // 1. held in `from` and the grasp of `to`; 2. held in `from`; 3. the grasp of `to`.
    for (int pass = 0; pass < 3; ++pass) {
      for (int a = 0; a < 2; ++a) {
        const Arm arm = static_cast<Arm>(a);
        const RobotContact* fc = robot_contact(from.profile, arm);
        const RobotContact* tc = robot_contact(to.profile, arm);
        const bool f_grasp = fc != nullptr;  // a grasp or a press (a press can only slide)
        const bool t_grasp = tc != nullptr;
        TransferOption o;
        o.arm = arm;
        if (pass == 0 && f_grasp && t_grasp && fc->kind == tc->kind && fc->site == tc->site) {
          o.contact = *fc;
          o.q_start = q_of(from, a);
          o.T_tip_object = arm_tip_pose(chain(arm), o.q_start).inverse() * T_a;
          o.opening_m = grip_of(from, a);
          o.origin = "held in both";
          if (grasp_matches(arm, q_of(to, a), o.T_tip_object, T_b)) {
            o.q_goal = q_of(to, a);
          } else if (const auto q = contact_ik(arm, T_b * o.T_tip_object.inverse(), q_of(to, a), T_b,
                                               open_for(o.opening_m))) {
            o.q_goal = *q;
          } else {
            continue;
          }
        } else if (pass == 1 && f_grasp) {
          o.contact = *fc;
          o.q_start = q_of(from, a);
          o.T_tip_object = arm_tip_pose(chain(arm), o.q_start).inverse() * T_a;
          o.opening_m = grip_of(from, a);
          o.origin = "held in from";
          const auto q = contact_ik(arm, T_b * o.T_tip_object.inverse(), o.q_start, T_b, open_for(o.opening_m));
          if (!q) continue;
          o.q_goal = *q;
        } else if (pass == 2 && t_grasp) {
          o.contact = *tc;
          o.q_goal = q_of(to, a);
          o.T_tip_object = arm_tip_pose(chain(arm), o.q_goal).inverse() * T_b;
          o.opening_m = grip_of(to, a);
          o.origin = "grasp of to";
          const auto q = contact_ik(arm, T_a * o.T_tip_object.inverse(), o.q_goal, T_a, open_for(o.opening_m));
          if (!q) continue;
          o.q_start = *q;
        } else {
          continue;
        }
        if (usable(o.contact, o.slide) && (!o.slide || path_holds_for(o.contact))) add(std::move(o));
      }
    }
    // 4. The site table: grasp sites (and, for a slide, press sites on an upward face) with IK
    // at both placements, in a seeded order.
    struct SiteChoice {
      int arm = 0;
      RobotContactKind kind = RobotContactKind::grasp;
      int site = 0;
    };
    std::vector<SiteChoice> choices;
    for (int a = 0; a < 2; ++a) {
      for (std::size_t i = 0; i < ctx_.sites.grasp.size(); ++i) {
        choices.push_back({a, RobotContactKind::grasp, static_cast<int>(i)});
      }
      if (!can_slide) continue;
      for (std::size_t i = 0; i < ctx_.sites.press.size(); ++i) {
        choices.push_back({a, RobotContactKind::press, static_cast<int>(i)});
      }
    }
    std::mt19937_64 rng(mix_seed(s_.motion.seed, 0x517E5ULL));
    std::shuffle(choices.begin(), choices.end(), rng);
    int tries = 0;
    for (const SiteChoice& choice : choices) {
      if (static_cast<int>(options.size()) >= s_.transfer_options || tries >= s_.transfer_site_tries) break;
      const Arm arm = static_cast<Arm>(choice.arm);
      const bool grasp = choice.kind == RobotContactKind::grasp;
      const auto si = static_cast<std::size_t>(choice.site);
      const Pose& T_object_gripper = grasp ? ctx_.sites.grasp[si].T_object_gripper
                                           : ctx_.sites.press[si].T_object_gripper;
      const double opening_m = grasp ? ctx_.sites.grasp[si].opening_m : 0.0;
      if (!grasp) {
        const Eigen::Vector3d n_world =
            T_a.linear() * ctx_.object.faces()[static_cast<std::size_t>(ctx_.sites.press[si].face)].normal;
        if (n_world.dot(-gravity_world_.normalized()) < 0.5) continue;  // push down-ish only
      }
      const RobotContact contact =
          grasp ? grasp_contact(ctx_.sites.grasp[si], choice.site, arm, ctx_.object, ctx_.gripper)
                : press_contact(ctx_.sites.press[si], choice.site, arm, ctx_.object, ctx_.gripper);
      // The fingers stay out of the supports at both placements (and along a slide).
      const auto blocked_at = [&](const Pose& T) { return fingers_in_support(T, T_object_gripper, opening_m); };
      ++site_scan_.scanned;
      if (blocked_at(T_a) || blocked_at(T_b)) {
        ++site_scan_.blocked;
        continue;
      }
      bool slide = false;
      if (!usable(contact, slide)) {
        ++site_scan_.unstable;
        continue;
      }
      if (slide) {
        bool blocked = false;
        for (int k = 1; k < 10 && !blocked; ++k) blocked = blocked_at(interpolate(T_a, T_b, 0.1 * k));
        if (blocked) {
          ++site_scan_.blocked;
          continue;
        }
        if (!path_holds_for(contact)) {
          ++site_scan_.unstable;
          ++site_scan_.slide_path_unstable;
          continue;
        }
      }
      ++tries;
      ++site_scan_.ik_tries;
      const std::size_t options_before = options.size();
      Pose T_site_tip = Pose::Identity();
      T_site_tip.translation().z() =
          grasp ? ctx_.gripper.endpoint_beyond_pad_m : -ctx_.gripper.endpoint_behind_tip_m;
      const int turns = grasp ? 2 : 4;  // grasp: swap fingers; press: any quarter turn
      for (int turn = 0; turn < turns; ++turn) {
        Pose R = Pose::Identity();
        R.linear() = Eigen::AngleAxisd(2.0 * kPi * turn / turns, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Pose T_object_tip = T_object_gripper * R * T_site_tip;
        const double open_m = grasp ? open_for(opening_m) : 0.0;
        // A slide: start joints from which the tip path (turning while translating) tracks;
        // its end is the goal joints.
        std::optional<std::vector<ArmVector>> slide_path;
        const auto tracks = [&](const ArmVector& q) {
          if (!slide) return true;
          slide_path = tip_path(
              arm, q, [&](double s) { return interpolate(T_a, T_b, s) * T_object_tip; },
              slide_pieces((T_b.translation() - T_a.translation()).norm(), rotation_angle(T_a.linear(), T_b.linear())),
              0.025 * s_.straight_tolerance_m, true);
          return slide_path.has_value();
        };
        const auto q_a = contact_ik(arm, T_a * T_object_tip, chain(arm).neutral, T_a, open_m, tracks);
        if (!q_a) continue;
        const auto q_b = slide ? std::optional<ArmVector>(slide_path->back())
                               : contact_ik(arm, T_b * T_object_tip, *q_a, T_b, open_m);
        if (!q_b) continue;
        TransferOption o;
        o.arm = arm;
        o.contact = contact;
        o.q_start = *q_a;
        o.q_goal = *q_b;
        o.T_tip_object = T_object_tip.inverse();
        o.opening_m = opening_m;
        o.origin = "site table";
        o.slide = slide;
        add(std::move(o));
        break;
      }
      if (options.size() == options_before) ++site_scan_.ik_failed;
    }
    return options;
  }

  // Counts of the last transfer_options() site-table scan, for the failure message.
  struct SiteScan {
    int scanned = 0, blocked = 0, unstable = 0, ik_tries = 0, ik_failed = 0;
    int slide_path_unstable = 0;  ///< of `unstable`: the slide loses the object on the way
    int press_cannot = 0;  ///< one-press slides a press cannot make (press_can_slide)
    bool slide_path_lost = false;  ///< some contact's slide (site table or not) loses it
    bool slide_paths_blocked = false;  ///< slidable placements, every slide path in a structure
    bool can_slide = false;  ///< slidable placements and some slide path clear of the structures
  };
  SiteScan site_scan_;

  std::string site_scan_text() const {
    return "site table: of " + std::to_string(site_scan_.scanned) + " (arm, site) choices, " +
           std::to_string(site_scan_.blocked) + " had fingers in a support, " +
           std::to_string(site_scan_.unstable) + " did not hold it (" +
           std::to_string(site_scan_.slide_path_unstable) + " of them lost it along the slide, " +
           std::to_string(site_scan_.press_cannot) + " were slides one press cannot make), " +
           std::to_string(site_scan_.ik_failed) + " of " + std::to_string(site_scan_.ik_tries) +
           " had no collision-free IK (or pre-contact pose) at both placements";
  }

  // IK pieces of a slide's tip path: one per 5 cm and per 10 degrees.
  static int slide_pieces(double distance_m, double angle_rad) {
    return std::max(1, static_cast<int>(std::ceil(distance_m / 0.05 + angle_rad / (10.0 * kDeg))));
  }

  // Same support plane and the same orientation w.r.t. gravity: the object can slide from one
  // placement to the other (a rotation about the vertical and a horizontal translation).
  bool slidable(const Pose& T_a, const Pose& T_b) const {
    const Eigen::Vector3d g = gravity_world_.normalized();
    return (T_a.linear().transpose() * g - T_b.linear().transpose() * g).norm() < 1e-6 &&
           std::abs((T_b.translation() - T_a.translation()).dot(g)) < 1e-6;
  }

  // The object's paths for a slide from T_a to T_b: turn and translate together; or translate,
  // then turn; or turn, then translate (a long board turning next to an upright may need one of
  // the latter).
  struct SlideVariant {
    const char* name;
    Pose via;
    bool direct;
    Pose at(const Pose& T_a, const Pose& T_b, double s) const {
      if (direct) return interpolate(T_a, T_b, s);
      return s <= 0.5 ? interpolate(T_a, via, 2.0 * s) : interpolate(via, T_b, 2.0 * s - 1.0);
    }
    // Samples every 1 cm / 1 degree.
    int samples(const Pose& T_a, const Pose& T_b) const {
      const double distance_m = (T_b.translation() - T_a.translation()).norm();
      const double angle_rad = rotation_angle(T_a.linear(), T_b.linear());
      return std::max(1, static_cast<int>(std::ceil(std::max(distance_m / 0.01, angle_rad / kDeg)))) *
             (direct ? 1 : 2);
    }
  };
  static std::vector<SlideVariant> slide_variants(const Pose& T_a, const Pose& T_b) {
    Pose translate_first = T_b;
    translate_first.linear() = T_a.linear();
    Pose turn_first = T_a;
    turn_first.linear() = T_b.linear();
    std::vector<SlideVariant> variants{{"turning while translating", T_a, true}};
    if (rotation_angle(T_a.linear(), T_b.linear()) > kDeg &&
        (T_b.translation() - T_a.translation()).norm() > 0.01) {
      variants.push_back({"translating, then turning", translate_first, false});
      variants.push_back({"turning, then translating", turn_first, false});
    }
    return variants;
  }
  // Does some slide path of the object alone (slide_variants) stay out of the structures? When
  // none does, no contact can slide it (slide() checks the same samples first).
  bool slide_path_clear(const Pose& T_a, const Pose& T_b) const {
    for (const SlideVariant& v : slide_variants(T_a, T_b)) {
      const int samples = v.samples(T_a, T_b);
      bool clear = true;
      for (int k = 0; k <= samples && clear; ++k) {
        clear = !shapes_penetrate_environment(ctx_.object.boxes(), v.at(T_a, T_b, static_cast<double>(k) / samples),
                                              ctx_.environment, 1e-6);
      }
      if (clear) return true;
    }
    return false;
  }

  // The object's own path of slide variant v from T_a to T_b with the `robot` contacts dragging
  // it: out of the structures and stable under gravity (Eq. 2) at every 1 cm / 1 degree sample,
  // the supports recomputed from geometry at each one, no tipping by the presses' full push.
  // nullopt when it holds, else why not.
  std::optional<Failure> slide_path_fails(const SlideVariant& v, const Pose& T_a, const Pose& T_b,
                                          const std::vector<const RobotContact*>& robot) {
    // Coarse to fine (the ends, the middle, the quarters, ...): a failing stretch shows early.
    const int samples = v.samples(T_a, T_b);
    int stride = 1;
    while (2 * stride <= samples) stride *= 2;
    std::vector<int> order{0};
    for (; stride >= 1; stride /= 2) {
      for (int k = stride; k <= samples; k += stride) {
        if (k % (2 * stride) != 0 || 2 * stride > samples) order.push_back(k);
      }
    }
    for (const int k : order) {
      const double s = static_cast<double>(k) / samples;
      const Pose T = v.at(T_a, T_b, s);
      if (shapes_penetrate_environment(ctx_.object.boxes(), T, ctx_.environment, 1e-6)) {
        return Failure{ConfigChangeStatus::motion_failed,
                       std::string("the object enters a structure at ") + std::to_string(s) +
                           " of the slide"};
      }
      const std::vector<EnvironmentContact> supports =
          environment_contacts_at(ctx_.object, ctx_.environment, T);
      if (!stable(supports, robot, T)) {
        return Failure{ConfigChangeStatus::no_transfer_grasp,
                       std::string("the object is not stable under gravity at ") +
                           std::to_string(s) + " of the slide"};
      }
      if (presses_tip(supports, robot, T)) {
        return Failure{ConfigChangeStatus::no_transfer_grasp,
                       std::string(robot.size() == 1 ? "the press at its full force tips"
                                                     : "the presses at their full force tip") +
                           " the object at " + std::to_string(s) + " of the slide"};
      }
      if (robot.size() == 2) {
        // Towards the next sample (the last one: from the one before).
        const double s_next = k < samples ? static_cast<double>(k + 1) / samples : s;
        const double s_prev = k < samples ? s : static_cast<double>(k - 1) / samples;
        const double load =
            press_drag_load_between(ctx_.object, gravity_world_, supports, robot,
                                    v.at(T_a, T_b, s_prev), v.at(T_a, T_b, s_next));
        if (load > s_.max_press_drag_load) {
          return Failure{ConfigChangeStatus::no_transfer_grasp,
                         "the presses cannot drag the object at " + std::to_string(s) +
                             " of the slide (it needs " + std::to_string(load) +
                             " of their friction, at most " + std::to_string(s_.max_press_drag_load) + ")"};
        }
      }
    }
    return std::nullopt;
  }

  // Can `contact` slide the object from T_a to T_b along some slide variant (slide_path_fails)?
  // The site table asks before its tip-path IK: the stability along the object's own path
  // depends on the contact and the two placements alone.
  bool slide_path_holds(const Pose& T_a, const Pose& T_b,
                        const std::vector<const RobotContact*>& robot) {
    for (const SlideVariant& v : slide_variants(T_a, T_b)) {
      if (!slide_path_fails(v, T_a, T_b, robot)) return true;
    }
    return false;
  }

  // The sliding transfer: the grasping arm drags the object along its support from the current
  // placement to `to`'s; the grasp and the supports the object has at each instant hold it.
  bool slide(TransferOption& o, const Candidate& to) {
    const Arm arm = o.arm;
    const auto ai = static_cast<std::size_t>(arm);
    const std::string what = std::string("slide by ") + to_string(arm) + " arm with " +
                             describe_contact(o.contact);
    const Pose T_a = state_.T_world_object;
    const Pose T_b = to.T_world_object;
    // The tip as it holds the object now (the contact IK's error included), so the object
    // follows the tip rigidly from the first waypoint on.
    const Pose T_object_tip = T_a.inverse() * arm_tip_pose(chain(arm), state_.q[ai]);
    const double distance_m = (T_b.translation() - T_a.translation()).norm();
    const double angle_rad = rotation_angle(T_a.linear(), T_b.linear());
    const std::vector<SlideVariant> variants = slide_variants(T_a, T_b);
    std::optional<Failure> first_failure;
    const auto note = [&](ConfigChangeStatus status, std::string message) {
      if (!first_failure) first_failure = Failure{status, std::move(message)};
    };
    for (const SlideVariant& v : variants) {
      const auto T_object = [&](double s) { return v.at(T_a, T_b, s); };
      const std::string label = what + " (" + v.name + ")";
      // The object's own path first, before any IK for the arm that drags it.
      if (const std::optional<Failure> path_failure = slide_path_fails(v, T_a, T_b, {&o.contact})) {
        note(path_failure->status, label + ": " + path_failure->message);
        continue;
      }
      const int pieces = slide_pieces(distance_m, angle_rad) * (v.direct ? 1 : 2);
      auto path = tip_path(arm, state_.q[ai], [&](double s) { return T_object(s) * T_object_tip; },
                           pieces, 0.025 * s_.straight_tolerance_m, true);  // within plan_check's 1e-4 m hold
      if (!path) {
        note(ConfigChangeStatus::ik_failed, label + ": no continuous IK along the slide");
        continue;
      }
      if ((path->back() - o.q_goal).cwiseAbs().maxCoeff() <= 1e-3) {
        path->back() = o.q_goal;  // the target's own joints (same tip pose within IK tolerance)
      }
      const std::size_t steps_before = result_.steps.size();
      const State state_before = state_;
      begin_step(StepKind::transfer, arm, {o.contact});
      if (!straight_move(arm, *path, true, arm, T_object_tip.inverse(), label, T_a)) {
        note(failure_->status, failure_->message);
        failure_.reset();
        result_.steps.resize(steps_before);
        state_ = state_before;
        continue;
      }
      o.q_goal = path->back();
      state_.T_world_object = T_b;
      state_.q[ai] = o.q_goal;
      result_.steps.back().points.back().T_world_object = T_b;
      state_.environment = environment_of(to);
      end_step();
      return true;
    }
    fail(first_failure->status, first_failure->message +
                                    (variants.size() > 1 ? " (and the other slide paths failed)" : ""));
    return false;
  }

  // plan_arm_motion of a carry, remembered by its seed, ends and scene for the real run after a
  // dry run (motions_last): the same inputs give the same motion.
  ArmMotionResult carry_motion(const ArmMotionScene& scene, Arm arm, const ArmVector& q_start,
                               const ArmVector& q_goal, const ArmMotionSettings& motion) {
    const auto same_scene = [&](const ArmMotionScene& a) {
      return a.q_robot == scene.q_robot &&
             a.T_world_object.matrix() == scene.T_world_object.matrix() &&
             a.T_gripper_object.has_value() == scene.T_gripper_object.has_value() &&
             (!a.T_gripper_object ||
              a.T_gripper_object->matrix() == scene.T_gripper_object->matrix());
    };
    for (const CarryMemo& m : carry_memo_) {
      if (m.seed == motion.seed && m.arm == arm && m.q_start == q_start && m.q_goal == q_goal &&
          same_scene(m.scene)) {
        return m.result;
      }
    }
    ArmMotionResult r = plan_arm_motion(ctx_.robot, ctx_.collision, scene, arm, q_start, q_goal,
                                        allowed(false, arm, std::nullopt), motion);
    if (dry_) carry_memo_.push_back({motion.seed, arm, q_start, q_goal, scene, r});
    return r;
  }

  // The transfer itself: lift, carry, lower (one step), the object in the grasp alone.
  bool carry(const TransferOption& o, const std::vector<ArmVector>& lift,
             const std::vector<ArmVector>& lower, const Candidate& to) {
    const Arm arm = o.arm;
    const auto ai = static_cast<std::size_t>(arm);
    const std::string what = std::string("transfer by ") + to_string(arm) + " arm with " +
                             describe_contact(o.contact);
    begin_step(StepKind::transfer, arm, {o.contact});
    const std::size_t first = result_.steps.back().points.size();
    if (!straight_move(arm, lift, true, arm, o.T_tip_object, what + " (lift)")) return false;
    state_.environment.clear();
    {
      ArmMotionScene scene;
      scene.q_robot = robot_q();
      scene.T_world_object = state_.T_world_object;
      scene.T_gripper_object = o.T_tip_object;
      ArmMotionSettings motion = s_.motion;
      motion.seed = mix_seed(s_.motion.seed, motion_calls_++);
      // Planned in the dry run too (whether the grasp holds depends on the path), and found
      // again by the real run (the same seed, start and goal).
      const ArmMotionResult r = carry_motion(scene, arm, state_.q[ai], lower.front(), motion);
      if (!r.solved()) {
        fail(ConfigChangeStatus::motion_failed,
             what + ": carry to above the target placement: " + to_string(r.status) +
                 (r.message.empty() ? "" : ": " + r.message));
        return false;
      }
      ++result_.motions;
      follow(arm, r.trajectory, o.T_tip_object);
    }
    if (!straight_move(arm, lower, true, arm, o.T_tip_object, what + " (lower)")) return false;
    // Land exactly on the target placement (the IK pose is within its tolerance of it).
    state_.T_world_object = to.T_world_object;
    state_.q[ai] = o.q_goal;
    TrajectoryStep& step = result_.steps.back();
    step.points.back().T_world_object = to.T_world_object;
    state_.environment = environment_of(to);
    // The grasp alone holds the object at every point of the transfer (its orientation changes)
    // under the carry's inertia; if not, under the same path taken slower (carry_stretches).
    std::size_t failed_at = 0;
    for (const double stretch : s_.carry_stretches) {
      if (!held_in_motion(o.contact, step.points, first - 1, stretch, failed_at)) continue;
      const double t0 = step.points[first - 1].t_s;
      for (std::size_t k = first; k < step.points.size(); ++k)
        step.points[k].t_s = t0 + stretch * (step.points[k].t_s - t0);
      end_step();
      return true;
    }
    std::ostringstream os;
    os << what << ": the grasp alone does not hold the object at point " << failed_at
       << " of the carry (its weight and the carry's inertia, the carry up to "
       << s_.carry_stretches.back() << " times slower)";
    fail(ConfigChangeStatus::no_transfer_grasp, os.str());
    return false;
  }

  // Unit direction off the supports: the sum of the distinct support faces' outward normals
  // (world), or against gravity when there is none or they cancel.
  Eigen::Vector3d lift_direction(const std::vector<EnvironmentContact>& environment) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::vector<int> seen;
    for (const EnvironmentContact& e : environment) {
      if (std::find(seen.begin(), seen.end(), e.support_face) != seen.end()) continue;
      seen.push_back(e.support_face);
      sum += ctx_.environment.support_faces()
                 .at(static_cast<std::size_t>(e.support_face))
                 .T_world_face.linear()
                 .col(2);
    }
    if (sum.norm() < 1e-6) return -gravity_world_.normalized();
    return sum.normalized();
  }

  // ---- case 2b: two-arm carry ----------------------------------------------------------------

  // One two-arm carrying choice: a grasp per arm (index 0 left, 1 right).
  struct DualOption {
    std::array<RobotContact, 2> contact;
    std::array<ArmVector, 2> q_start{ArmVector::Zero(), ArmVector::Zero()};
    std::array<Pose, 2> T_object_tip{Pose::Identity(), Pose::Identity()};
    std::array<double, 2> opening_m{0.0, 0.0};
  };

  // IK with a tight tolerance: in a two-arm carry the object must stay fixed in BOTH tips'
  // frames (plan_check's match tolerance, 1e-6), so each arm's tip error must be far below it.
  std::optional<ArmVector> ik_tight(Arm arm, const Pose& T_world_tip, const ArmVector& seed_q,
                                    bool allow_restarts) {
    return cached_ik(arm, T_world_tip, seed_q, 0xD0A1ULL, allow_restarts,
                     [&](const IkSettings& settings) -> std::optional<ArmVector> {
                       const IkResult coarse = solve_ik(chain(arm), T_world_tip, settings, seed_q);
                       if (!coarse.solved()) return std::nullopt;
                       // Refined from the solution (no restarts: the same branch).
                       IkSettings fine = settings;
                       fine.max_restarts = 0;
                       fine.position_tolerance_m = 1e-9;
                       fine.orientation_tolerance_rad = 1e-9;
                       const IkResult r = solve_ik(chain(arm), T_world_tip, fine, coarse.q);
                       if (!r.solved()) return std::nullopt;
                       return r.q;
                     });
  }

  // Grasp-site pairs (left, right) that hold the object alone with both grasps at both
  // placements, with IK for both arms at the start placement. Sites the configurations hold
  // first, then the site table in a seeded order; at most dual_site_tries pairs get IK.
  // Counts of the last dual_options() call, for the failure message.
  struct DualScan {
    int scanned = 0, blocked = 0, unstable = 0, ik_tries = 0, ik_failed = 0;
  };
  DualScan dual_scan_;

  std::vector<DualOption> dual_options(const Candidate& from, const Candidate& to) {
    std::vector<DualOption> options;
    dual_scan_ = DualScan{};
    const Pose& T_a = from.T_world_object;
    const Pose& T_b = to.T_world_object;
    const int n = static_cast<int>(ctx_.sites.grasp.size());
    if (n == 0) return options;
    std::array<std::vector<int>, 2> order;
    std::mt19937_64 rng(mix_seed(s_.motion.seed, 0xD0A15ULL));
    for (int a = 0; a < 2; ++a) {
      std::vector<int>& o = order[static_cast<std::size_t>(a)];
      for (const Candidate* c : {&from, &to}) {
        const RobotContact* rc = robot_contact(c->profile, static_cast<Arm>(a));
        if (rc && rc->kind == RobotContactKind::grasp && rc->site >= 0 && rc->site < n &&
            std::find(o.begin(), o.end(), rc->site) == o.end()) {
          o.push_back(rc->site);
        }
      }
      const std::size_t preferred = o.size();
      for (int i = 0; i < n; ++i) {
        if (std::find(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(preferred), i) ==
            o.begin() + static_cast<std::ptrdiff_t>(preferred)) {
          o.push_back(i);
        }
      }
      std::shuffle(o.begin() + static_cast<std::ptrdiff_t>(preferred), o.end(), rng);
      // Then the sites on the arm's own side of the COM (world y: left arm +y, right arm -y)
      // first: an arm reaching across the object to the far edge rarely has an IK.
      const Eigen::Vector3d com_world = T_a * ctx_.object.com_object_m();
      std::stable_partition(o.begin() + static_cast<std::ptrdiff_t>(preferred), o.end(), [&](int i) {
        const double dy = (T_a * ctx_.sites.grasp[static_cast<std::size_t>(i)].T_object_gripper.translation()).y() -
                          com_world.y();
        return a == 0 ? dy > 0.0 : dy < 0.0;
      });
    }
    // The fingers out of the supports at both placements, per arm and site (memoized).
    std::map<int, bool> clear;
    const auto fingers_clear = [&](int site) {
      if (const auto it = clear.find(site); it != clear.end()) return it->second;
      const GraspSite& g = ctx_.sites.grasp[static_cast<std::size_t>(site)];
      bool ok = true;
      for (const Pose* T : {&T_a, &T_b}) ok = ok && !fingers_in_support(*T, g.T_object_gripper, g.opening_m);
      clear.emplace(site, ok);
      return ok;
    };
    // Pairs in the order (rank of the left site + rank of the right site), bounded scans.
    const int total = n * n;
    const int max_scanned = std::min(total, 4000);
    int scanned = 0;
    int tries = 0;
    for (int sum = 0; sum <= 2 * (n - 1) && scanned < max_scanned; ++sum) {
      for (int i = std::max(0, sum - (n - 1)); i <= std::min(sum, n - 1) && scanned < max_scanned; ++i) {
        if (tries >= s_.dual_site_tries || static_cast<int>(options.size()) >= s_.dual_options) {
          return options;
        }
        ++scanned;
        ++dual_scan_.scanned;
        const int site_l = order[0][static_cast<std::size_t>(i)];
        const int site_r = order[1][static_cast<std::size_t>(sum - i)];
        if (site_l == site_r) continue;
        if (!fingers_clear(site_l) || !fingers_clear(site_r)) {
          ++dual_scan_.blocked;
          continue;
        }
        DualOption o;
        const std::array<int, 2> site{site_l, site_r};
        for (int a = 0; a < 2; ++a) {
          const auto ai = static_cast<std::size_t>(a);
          o.contact[ai] = grasp_contact(ctx_.sites.grasp[static_cast<std::size_t>(site[ai])], site[ai],
                                        static_cast<Arm>(a), ctx_.object, ctx_.gripper);
          o.opening_m[ai] = ctx_.sites.grasp[static_cast<std::size_t>(site[ai])].opening_m;
        }
        // Eq. 2 with both grasps and nothing else, at both placements (the path is checked
        // at every sample when it is planned).
        if (!lifted({&o.contact[0], &o.contact[1]}, T_a) ||
            !lifted({&o.contact[0], &o.contact[1]}, T_b)) {
          ++dual_scan_.unstable;
          continue;
        }
        ++tries;
        ++dual_scan_.ik_tries;
        bool ok = true;
        for (int a = 0; a < 2 && ok; ++a) {
          const auto ai = static_cast<std::size_t>(a);
          const Arm arm = static_cast<Arm>(a);
          const GraspSite& g = ctx_.sites.grasp[static_cast<std::size_t>(site[ai])];
          // The configuration's own joints when it already holds this grasp there.
          const RobotContact* fc = robot_contact(from.profile, arm);
          Pose T_site_tip = Pose::Identity();
          T_site_tip.translation().z() = ctx_.gripper.endpoint_beyond_pad_m;
          bool found = false;
          for (int turn = 0; turn < 2 && !found; ++turn) {
            Pose R = Pose::Identity();
            R.linear() = Eigen::AngleAxisd(kPi * turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            const Pose T_object_tip = g.T_object_gripper * R * T_site_tip;
            if (fc && fc->kind == RobotContactKind::grasp && fc->site == site[ai]) {
              const ArmVector q_from = a == 0 ? from.q_left : from.q_right;
              if (grasp_matches(arm, q_from, T_object_tip.inverse(), T_a)) {
                // Refine to the tight tolerance from the configuration's joints.
                if (const auto q = ik_tight(arm, T_a * T_object_tip, q_from, false)) {
                  o.q_start[ai] = *q;
                  o.T_object_tip[ai] = T_object_tip;
                  found = true;
                  continue;
                }
              }
            }
            const auto q = ik_tight(arm, T_a * T_object_tip, state_.q[ai], true);
            if (!q) continue;
            o.q_start[ai] = *q;
            o.T_object_tip[ai] = T_object_tip;
            found = true;
          }
          ok = found;
        }
        if (ok) {
          options.push_back(o);
        } else {
          ++dual_scan_.ik_failed;
        }
      }
    }
    return options;
  }

  // Press-site pairs (left, right) for a slide by both arms between placements a slide
  // connects (the caller checks): the presses on faces pushing down at the start, the left one
  // on the world +y side of the right one at both placements; the fingertips out of the
  // supports along the slide; their friction at full force beating the supports' (as
  // transfer_options' `drags`, for the two together); stable with the supports at both ends and
  // along some slide path (slide_path_fails: the presses' drag load included); no tipping by
  // their full push together, nor by either alone at either end (the contacts are made and let
  // go one at a time). The pairs at least half as far apart as the farthest (a couple to turn
  // the object), the nearest to the arms' shoulders first (the far corners rarely have an IK);
  // at most kMaxPressPairs scanned, dual_site_tries of them get IK (contact_ik, the left arm
  // first: collision-free with its pre-press pose, its tip tracking the direct slide path alone
  // clear of the robot; refined tight), at most dual_options returned.
  static constexpr int kMaxPressPairs = 400;
  std::vector<DualOption> dual_press_options(const Candidate& from, const Candidate& to) {
    std::vector<DualOption> options;
    dual_scan_ = DualScan{};
    const Pose& T_a = from.T_world_object;
    const Pose& T_b = to.T_world_object;
    const Eigen::Vector3d up = -gravity_world_.normalized();
    std::vector<int> down;
    for (std::size_t i = 0; i < ctx_.sites.press.size(); ++i) {
      const PressSite& p = ctx_.sites.press[i];
      if ((T_a.linear() * ctx_.object.faces()[static_cast<std::size_t>(p.face)].normal).dot(up) >= 0.5) {
        down.push_back(static_cast<int>(i));
      }
    }
    struct Pair {
      int left = 0, right = 0;
      double apart_m = 0.0, reach_m = 0.0;
    };
    std::vector<Pair> pairs;
    double farthest_m = 0.0;
    for (const int i : down) {
      for (const int j : down) {
        const Eigen::Vector3d p_i = ctx_.sites.press[static_cast<std::size_t>(i)].point_object_m;
        const Eigen::Vector3d p_j = ctx_.sites.press[static_cast<std::size_t>(j)].point_object_m;
        const Eigen::Vector3d d_a = T_a.linear() * (p_i - p_j);
        if (!(d_a.y() > 0.0 && (T_b.linear() * (p_i - p_j)).y() > 0.0)) continue;
        const double apart_m = (d_a - d_a.dot(up) * up).norm();
        farthest_m = std::max(farthest_m, apart_m);
        pairs.push_back({i, j, apart_m,
                         (T_a * p_i - chain(Arm::left).T_pre[0].translation()).norm() +
                             (T_a * p_j - chain(Arm::right).T_pre[0].translation()).norm()});
      }
    }
    pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                               [&](const Pair& x) { return x.apart_m < 0.5 * farthest_m; }),
                pairs.end());
    std::stable_sort(pairs.begin(), pairs.end(),
                     [](const Pair& x, const Pair& y) { return x.reach_m < y.reach_m; });
    std::map<int, bool> clear;  // fingertip out of the supports along the slide, per site
    const auto fingers_clear = [&](int site) {
      if (const auto it = clear.find(site); it != clear.end()) return it->second;
      const Pose& T_object_gripper = ctx_.sites.press[static_cast<std::size_t>(site)].T_object_gripper;
      bool ok = true;
      for (int k = 0; k <= 10 && ok; ++k) {
        ok = !fingers_in_support(interpolate(T_a, T_b, 0.1 * k), T_object_gripper, 0.0);
      }
      clear.emplace(site, ok);
      return ok;
    };
    const std::vector<EnvironmentContact> env_a = environment_of(from);
    const std::vector<EnvironmentContact> env_b = environment_of(to);
    const double mu_support = largest_mu(env_a, env_b);
    const double weight_N = ctx_.object.mass_kg() * gravity_world_.norm();
    int tries = 0;
    for (const Pair& pair : pairs) {
      if (tries >= s_.dual_site_tries || static_cast<int>(options.size()) >= s_.dual_options ||
          dual_scan_.scanned >= kMaxPressPairs) {
        break;
      }
      ++dual_scan_.scanned;
      if (!fingers_clear(pair.left) || !fingers_clear(pair.right)) {
        ++dual_scan_.blocked;
        continue;
      }
      DualOption o;
      const std::array<int, 2> site{pair.left, pair.right};
      for (std::size_t a = 0; a < 2; ++a) {
        o.contact[a] = press_contact(ctx_.sites.press[static_cast<std::size_t>(site[a])], site[a],
                                     static_cast<Arm>(a), ctx_.object, ctx_.gripper);
      }
      const std::vector<const RobotContact*> both{&o.contact[0], &o.contact[1]};
      const double push_N = o.contact[0].max_normal_force_N + o.contact[1].max_normal_force_N;
      const double drag_N = o.contact[0].mu * o.contact[0].max_normal_force_N +
                            o.contact[1].mu * o.contact[1].max_normal_force_N;
      // Each press alone at its full force must not tip the object either: the contacts are
      // made and let go one at a time.
      if (!(drag_N > mu_support * (push_N + weight_N)) || !stable(env_a, both, T_a) ||
          !stable(env_b, both, T_b) || presses_tip(env_a, both, T_a) || presses_tip(env_b, both, T_b) ||
          press_tips(env_a, o.contact[0], T_a) || press_tips(env_a, o.contact[1], T_a) ||
          press_tips(env_b, o.contact[0], T_b) || press_tips(env_b, o.contact[1], T_b) ||
          !slide_path_holds(T_a, T_b, both)) {
        ++dual_scan_.unstable;
        continue;
      }
      ++tries;
      ++dual_scan_.ik_tries;
      // Collision-free IK with its pre-press pose for the left arm, then for the right with the
      // left one pressing; each arm's tip must track the object's direct slide path alone.
      const State saved = state_;
      bool ok = true;
      for (std::size_t a = 0; a < 2 && ok; ++a) {
        const Arm arm = static_cast<Arm>(a);
        Pose T_site_tip = Pose::Identity();
        T_site_tip.translation().z() = -ctx_.gripper.endpoint_behind_tip_m;
        bool found = false;
        for (int turn = 0; turn < 4 && !found; ++turn) {  // any quarter turn of the fingertip
          Pose R = Pose::Identity();
          R.linear() = Eigen::AngleAxisd(0.5 * kPi * turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          const Pose T_object_tip =
              ctx_.sites.press[static_cast<std::size_t>(site[a])].T_object_gripper * R * T_site_tip;
          // (and clear of the robot and the structures on the way, the object left at T_a: the
          // fingertip stays on its top face's plane)
          const auto tracks = [&](const ArmVector& q) {
            const auto path = tip_path(
                arm, q, [&](double s) { return interpolate(T_a, T_b, s) * T_object_tip; },
                slide_pieces((T_b.translation() - T_a.translation()).norm(),
                             rotation_angle(T_a.linear(), T_b.linear())),
                0.025 * s_.straight_tolerance_m, true);
            return path && path_free(arm, *path, 0.0, arm);
          };
          const auto q_contact =
              contact_ik(arm, T_a * T_object_tip, chain(arm).neutral, T_a, 0.0, tracks);
          // Refined to the tight tolerance: the object stays fixed in both tips along the slide.
          const auto q = q_contact ? ik_tight(arm, T_a * T_object_tip, *q_contact, false) : std::nullopt;
          if (q && (*q - *q_contact).cwiseAbs().maxCoeff() <= 1e-3) {
            o.q_start[a] = *q;
            o.T_object_tip[a] = T_object_tip;
            state_.q[a] = *q;
            state_.contact[a] = o.contact[a];
            found = true;
          }
        }
        ok = found;
      }
      state_ = saved;
      if (ok) {
        options.push_back(o);
      } else {
        ++dual_scan_.ik_failed;
      }
    }
    return options;
  }

  // The two-arm press slide by `o` from the current placement to `to`'s, along the first slide
  // path (slide_variants) that holds with both presses (slide_path_fails) and that both arms
  // can follow (dual_move); on success appends one transfer step.
  bool dual_slide(const DualOption& o, const Candidate& to, const std::string& what) {
    const Pose T_a = state_.T_world_object;
    const Pose T_b = to.T_world_object;
    static const std::vector<std::string> names{"slide"};
    std::optional<Failure> first_failure;
    for (const SlideVariant& v : slide_variants(T_a, T_b)) {
      const std::string label = what + " (" + v.name + ")";
      if (const std::optional<Failure> f =
              slide_path_fails(v, T_a, T_b, {&o.contact[0], &o.contact[1]})) {
        if (!first_failure) first_failure = Failure{f->status, label + ": " + f->message};
        continue;
      }
      const int n = v.samples(T_a, T_b);
      std::vector<Pose> samples;
      for (int k = 0; k <= n; ++k) samples.push_back(v.at(T_a, T_b, static_cast<double>(k) / n));
      samples.front() = T_a;
      samples.back() = T_b;
      const State state_before = state_;
      const std::size_t steps_before = result_.steps.size();
      failure_.reset();
      if (dual_move(o, samples, std::vector<int>(samples.size(), 0), names, -1, to, label)) return true;
      if (!first_failure) first_failure = failure_;
      failure_.reset();
      state_ = state_before;
      result_.steps.resize(steps_before);
    }
    failure_ = first_failure;
    return false;
  }

  // Velocity limits (rad/s) of an arm's joints times `scale`; nullopt when the URDF gives none.
  std::optional<ArmVector> velocity_limits(Arm arm, double scale) const {
    ArmVector v;
    for (int i = 0; i < ArmChain::kDof; ++i) {
      const double limit = ctx_.robot.joint(chain(arm).joints[static_cast<std::size_t>(i)]).limits.velocity;
      if (!(limit > 0.0) || !std::isfinite(limit)) return std::nullopt;
      v[i] = scale * limit;
    }
    return v;
  }

  // The two-arm carry along lift / line / lower with a lift of height_m; on success appends
  // one transfer step. The robot holds both grasps at the start placement.
  bool dual_carry(const DualOption& o, const Candidate& to, double height_m, const std::string& what) {
    const Pose T_a = state_.T_world_object;
    const Pose T_b = to.T_world_object;
    const Pose T_a_up = shifted(T_a, lift_direction(state_.environment) * height_m);
    const Pose T_b_up = shifted(T_b, lift_direction(environment_of(to)) * height_m);
    // The object path as samples of <= 1 cm / 1 degree, with the segment (0 lift, 1 carry,
    // 2 lower) each sample ends.
    std::vector<Pose> samples{T_a};
    std::vector<int> segment_of{0};
    const std::array<std::pair<Pose, Pose>, 3> segments{
        std::make_pair(T_a, T_a_up), std::make_pair(T_a_up, T_b_up), std::make_pair(T_b_up, T_b)};
    for (int sg = 0; sg < 3; ++sg) {
      const Pose& A = segments[static_cast<std::size_t>(sg)].first;
      const Pose& B = segments[static_cast<std::size_t>(sg)].second;
      const double d = (B.translation() - A.translation()).norm();
      const double r = rotation_angle(A.linear(), B.linear());
      const int pieces = std::max(1, static_cast<int>(std::ceil(std::max(d / 0.01, r / kDeg) - 1e-9)));
      for (int k = 1; k <= pieces; ++k) {
        samples.push_back(interpolate(A, B, static_cast<double>(k) / pieces));
        segment_of.push_back(sg);
      }
    }
    samples.back() = T_b;
    // Both grasps alone hold the object at every sample (Eq. 2, carry_margin times its weight;
    // the samples are not timed yet: no inertia).
    HeldMemo memo;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (!held_alone({&o.contact[0], &o.contact[1]}, samples[k], memo)) {
        fail(ConfigChangeStatus::no_transfer_grasp,
             what + ": the two grasps do not hold the object at sample " + std::to_string(k) +
                 " of the carry");
        return false;
      }
    }
    static const std::vector<std::string> names{"lift", "carry", "lower"};
    return dual_move(o, samples, segment_of, names, 1, to, what);
  }

  // Both arms move the object along `samples` (<= 1 cm / 1 degree apart, samples[0] the current
  // placement, stability already checked) holding o's contacts; segment_of[k] (an index into
  // `names`) is the segment sample k ends. `free_segment`: the segment where the object is off
  // its supports (a carry's, at the carry's speed; elsewhere straight-line speed and the
  // supports may touch it); -1 for a slide, where the object stays on its supports and takes
  // each sample's pose. On success appends one transfer step ending on `to`'s placement.
  bool dual_move(const DualOption& o, const std::vector<Pose>& samples,
                 const std::vector<int>& segment_of, const std::vector<std::string>& names,
                 int free_segment, const Candidate& to, const std::string& what) {
    const Pose T_a = state_.T_world_object;
    const Pose T_b = to.T_world_object;
    // Both arms' IK at every sample, seeded by the previous one; jumps rejected.
    std::vector<std::array<ArmVector, 2>> q(samples.size());
    q[0] = {state_.q[0], state_.q[1]};
    for (std::size_t k = 1; k < samples.size(); ++k) {
      for (int a = 0; a < 2; ++a) {
        const auto ai = static_cast<std::size_t>(a);
        const Arm arm = static_cast<Arm>(a);
        const Pose T_tip = samples[k] * o.T_object_tip[ai];
        std::optional<ArmVector> qk = ik_tight(arm, T_tip, q[k - 1][ai], false);
        if (!qk || (*qk - q[k - 1][ai]).cwiseAbs().maxCoeff() > s_.dual_max_joint_step_rad) {
          fail(ConfigChangeStatus::ik_failed,
               what + ": no continuous IK of the " + to_string(arm) + " arm at sample " +
                   std::to_string(k) + " of " + std::to_string(samples.size() - 1) +
                   (qk ? " (joint jump " + std::to_string((*qk - q[k - 1][ai]).cwiseAbs().maxCoeff()) +
                             " rad)"
                       : " (no solution)"));
          return false;
        }
        q[k][ai] = *qk;
      }
    }
    // Dense collision check with both arms moving: sub-steps of <= max_joint_step_rad of any
    // joint between samples (the samples are <= 1 cm / 1 degree of the object apart); the
    // object in the left tip's frame; hands touch the object; supports only in lift / lower.
    const Pose T_tip_object_left = arm_tip_pose(chain(Arm::left), q[0][0]).inverse() * T_a;
    std::vector<AllowedPair> allowed_touch;
    for (int a = 0; a < 2; ++a) {
      for (int b : hands_[static_cast<std::size_t>(a)]) allowed_touch.push_back({b, object_body_, PairRule::kTouch});
    }
    std::vector<AllowedPair> allowed_resting = allowed_touch;
    allowed_resting.insert(allowed_resting.end(), resting_.begin(), resting_.end());
    KinematicsWorkspace kinematics(ctx_.robot);
    CollisionWorkspace collision_ws(ctx_.collision);
    std::vector<Pose> poses;
    Eigen::VectorXd q_full = robot_q();
    const auto collides = [&](const ArmVector& ql, const ArmVector& qr, bool resting) -> std::string {
      for (int a = 0; a < 2; ++a) {
        const ArmChain& ch = chain(static_cast<Arm>(a));
        const ArmVector& qa = a == 0 ? ql : qr;
        if ((qa - ch.lower).minCoeff() < -1e-9 || (ch.upper - qa).minCoeff() < -1e-9) {
          return std::string(to_string(static_cast<Arm>(a))) + " arm outside its joint limits";
        }
        set_arm_joint_values(ch, qa, q_full);
      }
      forward_kinematics(ctx_.robot, kinematics, q_full);
      const Pose T_object = link_pose(ctx_.robot, kinematics, chain(Arm::left).tip_link) * T_tip_object_left;
      scene_body_poses(ctx_.collision, kinematics, T_object, poses);
      const CollisionResult c =
          in_collision(ctx_.collision, collision_ws, poses, resting ? allowed_resting : allowed_touch);
      if (!c.colliding) return {};
      return std::string(c.name_a) + " / " + std::string(c.name_b);
    };
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const bool resting = segment_of[k] != free_segment;
      if (k == 0) {
        const std::string hit = collides(q[0][0], q[0][1], true);
        if (!hit.empty()) {
          fail(ConfigChangeStatus::motion_failed, what + ": collision at the start: " + hit);
          return false;
        }
        continue;
      }
      const double max_dq = std::max((q[k][0] - q[k - 1][0]).cwiseAbs().maxCoeff(),
                                     (q[k][1] - q[k - 1][1]).cwiseAbs().maxCoeff());
      const int subs = std::max(1, static_cast<int>(std::ceil(max_dq / s_.motion.max_joint_step_rad)));
      for (int j = 1; j <= subs; ++j) {
        const double u = static_cast<double>(j) / subs;
        const std::string hit = collides(q[k - 1][0] + u * (q[k][0] - q[k - 1][0]),
                                         q[k - 1][1] + u * (q[k][1] - q[k - 1][1]), resting);
        if (!hit.empty()) {
          fail(ConfigChangeStatus::motion_failed,
               what + ": " + names[static_cast<std::size_t>(segment_of[k])] +
                   " in collision at sample " + std::to_string(k) + " of " +
                   std::to_string(samples.size() - 1) + ": " + hit);
          return false;
        }
      }
    }
    // Timing: both arms synchronized, each segment as long as the slower arm needs.
    const std::optional<ArmVector> v_carry_l = velocity_limits(Arm::left, s_.motion.velocity_scale);
    const std::optional<ArmVector> v_carry_r = velocity_limits(Arm::right, s_.motion.velocity_scale);
    const std::optional<ArmVector> v_straight_l = velocity_limits(Arm::left, s_.straight_velocity_scale);
    const std::optional<ArmVector> v_straight_r = velocity_limits(Arm::right, s_.straight_velocity_scale);
    if (!v_carry_l || !v_carry_r || !v_straight_l || !v_straight_r) {
      fail(ConfigChangeStatus::motion_failed, what + ": an arm joint has no velocity limit for the timing");
      return false;
    }
    begin_step(StepKind::transfer, Arm::left, {o.contact[0], o.contact[1]});
    if (free_segment >= 0) state_.environment.clear();
    double t_s = 0.0;
    for (std::size_t k = 1; k < samples.size(); ++k) {
      const bool carry_segment = segment_of[k] == free_segment;
      const double acc = s_.motion.acceleration_limit_rad_s2;
      const double dt = std::max(
          segment_duration_s(q[k - 1][0], q[k][0], carry_segment ? *v_carry_l : *v_straight_l, acc),
          segment_duration_s(q[k - 1][1], q[k][1], carry_segment ? *v_carry_r : *v_straight_r, acc));
      t_s += dt;
      state_.q = {q[k][0], q[k][1]};
      state_.T_world_object = free_segment < 0
                                  ? samples[k]
                                  : arm_tip_pose(chain(Arm::left), q[k][0]) * T_tip_object_left;
      result_.steps.back().points.push_back(point_now(t_s));
    }
    // Land exactly on the target placement (within the tight IK tolerance of it).
    state_.T_world_object = T_b;
    result_.steps.back().points.back().T_world_object = T_b;
    state_.environment = environment_of(to);
    end_step();
    return true;
  }

  // Case 2b: both arms grasp the object at the start placement, carry it, and the contacts
  // change to `to`'s at the new placement.
  bool dual_transfer(const Candidate& from, const Candidate& to, const std::array<ArmTarget, 2>& target) {
    const std::vector<DualOption> options = dual_options(from, to);
    if (options.empty()) {
      fail(ConfigChangeStatus::no_transfer_grasp,
           "two-arm carry: no (left, right) grasp pair holds the object under gravity at both "
           "placements with IK for both arms at the start (" +
               std::to_string(ctx_.sites.grasp.size()) + " grasp sites; " + dual_scan_text() + ")");
      return false;
    }
    const auto carry_it = [&](const DualOption& o, const std::string& label) {
      const State grasped = state_;
      const std::size_t before_carry = result_.steps.size();
      std::optional<Failure> first;
      for (const double factor : {1.0, 2.0, 4.0}) {  // a higher lift when the carry collides
        failure_.reset();
        state_ = grasped;
        result_.steps.resize(before_carry);
        if (dual_carry(o, to, factor * s_.lift_height_m,
                       label + " (lift " + std::to_string(factor * s_.lift_height_m) + " m)")) {
          return true;
        }
        if (!first) first = failure_;
        if (failure_->status != ConfigChangeStatus::motion_failed) break;  // not a collision
      }
      failure_ = first;
      return false;
    };
    return dual_transfer_with(options, "two-arm carry", target, carry_it);
  }

  // Both arms press the object at the start placement, slide it to `to`'s placement along its
  // support (a couple turns it: one press cannot, press_slide.hpp), and the contacts change to
  // `to`'s there. transfer() calls it after transfer_options(from, to), whose site scan says
  // whether the placements can slide.
  bool dual_press_transfer(const Candidate& from, const Candidate& to,
                           const std::array<ArmTarget, 2>& target) {
    if (!site_scan_.can_slide) {
      fail(ConfigChangeStatus::no_transfer_grasp, "");  // said by the transfer's own message
      return false;
    }
    const std::vector<DualOption> options = dual_press_options(from, to);
    if (options.empty()) {
      fail(ConfigChangeStatus::no_transfer_grasp,
           "two-arm press slide: no (left, right) press pair slides the object with IK for both "
           "arms at the start (" + std::to_string(ctx_.sites.press.size()) + " press sites; " +
               dual_scan_text() + ")");
      return false;
    }
    return dual_transfer_with(options, "two-arm press slide", target,
                              [&](const DualOption& o, const std::string& label) {
                                return dual_slide(o, to, label);
                              });
  }

  std::string dual_scan_text() const {
    return "of " + std::to_string(dual_scan_.scanned) + " pairs scanned, " +
           std::to_string(dual_scan_.blocked) + " had fingers in a support, " +
           std::to_string(dual_scan_.unstable) + " did not hold it, " +
           std::to_string(dual_scan_.ik_failed) + " of " + std::to_string(dual_scan_.ik_tries) +
           " had no IK";
  }

  // The two-arm transfer by the first of `options` that works: `move(o, label)` (the object's
  // motion, from the state with both contacts made; on failure failure_ says why) is tried
  // first from the state the contact change would leave (no transits for a pair whose motion
  // fails), then for real between the contact change to o's and the one to `target`.
  bool dual_transfer_with(const std::vector<DualOption>& options, const std::string& kind,
                          const std::array<ArmTarget, 2>& target,
                          const std::function<bool(const DualOption&, const std::string&)>& move) {
    const State saved_state = state_;
    const std::size_t saved_steps = result_.steps.size();
    const int saved_motions = result_.motions;
    const auto restore = [&] {
      state_ = saved_state;
      result_.steps.resize(saved_steps);
      result_.motions = saved_motions;
    };
    std::optional<Failure> first;
    for (const DualOption& o : options) {
      const std::string label = kind + " with left " + describe_contact(o.contact[0]) +
                                " and right " + describe_contact(o.contact[1]);
      std::array<ArmTarget, 2> mid;
      for (std::size_t a = 0; a < 2; ++a) mid[a] = ArmTarget{o.contact[a], o.q_start[a], o.opening_m[a]};
      failure_.reset();
      restore();
      set_contacts_done(mid);
      const bool moves = move(o, label);
      if (!moves && !first) first = failure_;
      restore();
      failure_.reset();
      if (moves && motions_last([&] {
            return change_contacts(mid, "before the " + label) && move(o, label) &&
                   change_contacts(target, "after the " + label);
          })) {
        return true;
      }
      if (!first && failure_) first = failure_;
    }
    restore();
    failure_ = first;
    if (!failure_) failure_ = Failure{ConfigChangeStatus::motion_failed, kind + " failed"};
    return false;
  }

  // The state change_contacts(mid) leaves when it succeeds: each arm at its target joints,
  // jaws and contact (make() and a transit to free joints end exactly there).
  void set_contacts_done(const std::array<ArmTarget, 2>& mid) {
    for (std::size_t a = 0; a < 2; ++a) {
      state_.q[a] = mid[a].q;
      state_.gripper[a] = mid[a].gripper;
      state_.contact[a] = mid[a].contact;
    }
  }

  // A necessary condition of the transfer by `o`, checked before the contact change (whose
  // transits are the expensive part): from the state that change would leave, the slide plans
  // (slide(): stable at every sample, continuous IK, collision-free), or the lift and lower
  // segments of a carry are collision-free (carry() checks the same segments with the same
  // robot state). The carry between them and the final checks are left to carry(). Nothing is
  // kept: the state, steps and motions are restored; on failure failure_ says why.
  bool transfer_precheck(const TransferOption& o, const std::array<ArmTarget, 2>& mid,
                         const std::optional<std::vector<ArmVector>>& lift,
                         const std::optional<std::vector<ArmVector>>& lower, const Candidate& to) {
    const State saved_state = state_;
    const std::size_t saved_steps = result_.steps.size();
    const int saved_motions = result_.motions;
    set_contacts_done(mid);
    bool ok = true;
    const std::string what = std::string("transfer by ") + to_string(o.arm) + " arm with " +
                             describe_contact(o.contact);
    if (o.slide) {
      TransferOption probe = o;
      ok = slide(probe, to);
    } else if (lift && lower) {
      begin_step(StepKind::transfer, o.arm, {o.contact});
      ok = straight_move(o.arm, *lift, true, o.arm, o.T_tip_object, what + " (lift)");
      if (ok) {
        state_.q[static_cast<std::size_t>(o.arm)] = lower->front();
        ok = straight_move(o.arm, *lower, true, o.arm, o.T_tip_object, what + " (lower)");
      }
    }
    state_ = saved_state;
    result_.steps.resize(saved_steps);
    result_.motions = saved_motions;
    return ok;
  }

  // The two-arm carry's failure with the two-arm press slide's (when it has one) after it.
  static Failure with_press(const Failure& carry, const Failure& press) {
    return Failure{carry.status, carry.message + (press.message.empty() ? "" : "; " + press.message)};
  }

  bool transfer(const Candidate& from, const Candidate& to, const std::array<ArmTarget, 2>& target) {
    const std::vector<TransferOption> options = transfer_options(from, to);
    if (options.empty()) {
      // No single grasp holds it alone and none slides it: both arms press and slide it, or
      // carry it (case 2b).
      failure_.reset();
      if (dual_press_transfer(from, to, target)) return true;
      const Failure press = *failure_;
      failure_.reset();
      if (dual_transfer(from, to, target)) return true;
      const Failure dual = with_press(*failure_, press);
      failure_.reset();
      fail(ConfigChangeStatus::no_transfer_grasp,
           std::string("transfer: no grasp with IK at both placements holds the object alone "
                       "under gravity (lift)") +
               (!slidable(from.T_world_object, to.T_world_object)
                    ? "; the placements differ in support plane or orientation, so it cannot "
                      "slide"
                : site_scan_.slide_paths_blocked
                    ? "; every slide path of the object between them enters a structure"
                    : ", and no grasp or press with IK at both placements slides it (stable with "
                      "the supports at both ends, fingers clear of them)") +
               " (" + site_scan_text() + "); " + dual.message);
      // A slide that loses the object on the way fails for the two placements alone, as it did
      // when slide() found it (after the contact's IK).
      failure_->status = site_scan_.slide_path_lost ? ConfigChangeStatus::no_transfer_grasp : dual.status;
      return false;
    }
    const State saved_state = state_;
    const std::size_t saved_steps = result_.steps.size();
    const int saved_motions = result_.motions;
    std::optional<Failure> last;
    for (TransferOption o : options) {
      failure_.reset();
      state_ = saved_state;
      result_.steps.resize(saved_steps);
      result_.motions = saved_motions;
      const Arm arm = o.arm;
      const int c = static_cast<int>(arm);
      const int other = 1 - c;
      const std::string label = std::string(to_string(arm)) + " arm with " +
                                describe_contact(o.contact) + " (" + o.origin + ")";
      // Lift and lower paths first (cheap failures before any motion): along the supports'
      // normals (up off a table; up and away from a wall the object leans on).
      std::optional<std::vector<ArmVector>> lift;
      std::optional<std::vector<ArmVector>> lower;
      if (!o.slide) {
        const Eigen::Vector3d up_a = lift_direction(environment_of(from)) * s_.lift_height_m;
        const Eigen::Vector3d up_b = lift_direction(environment_of(to)) * s_.lift_height_m;
        lift = straight_path(arm, o.q_start, shifted(arm_tip_pose(chain(arm), o.q_start), up_a));
        lower = straight_path(arm, o.q_goal, shifted(arm_tip_pose(chain(arm), o.q_goal), up_b));
      }
      if (!o.slide && (!lift || !lower)) {
        last = Failure{ConfigChangeStatus::ik_failed,
                       "transfer by " + label + ": no IK for the " + (lift ? "lowering" : "lift") +
                           " pose"};
        continue;
      }
      if (lower) std::reverse(lower->begin(), lower->end());
      // Case 1 at the start placement: the carrying grasp only; the other arm lets go and parks.
      std::array<ArmTarget, 2> mid;
      mid[static_cast<std::size_t>(c)] = ArmTarget{o.contact, o.q_start, o.opening_m};
      if (state_.contact[static_cast<std::size_t>(other)]) {
        mid[static_cast<std::size_t>(other)] =
            ArmTarget{std::nullopt, other == 0 ? s_.park_left : s_.park_right, 0.0};
      } else {
        mid[static_cast<std::size_t>(other)] =
            ArmTarget{std::nullopt, state_.q[static_cast<std::size_t>(other)],
                      state_.gripper[static_cast<std::size_t>(other)]};
      }
      // The object's own motion first, from the state the contact change would leave (cheap
      // failures before any transit): the slide, or the lift and lower segments of a carry.
      if (!transfer_precheck(o, mid, lift, lower, to)) {
        last = failure_;
        continue;
      }
      // A grasp of `from` kept as it is keeps its contact struct (and joints).
      if (!motions_last([&] {
            return change_contacts(mid, "before the transfer by " + label) &&
                   (o.slide ? slide(o, to) : carry(o, *lift, *lower, to)) &&
                   change_contacts(target, "after the transfer by " + label);
          })) {
        last = failure_;
        continue;
      }
      return true;
    }
    // Every single-arm choice failed (e.g. the lift or the slide collides): both arms press and
    // slide it, or carry it.
    failure_.reset();
    state_ = saved_state;
    result_.steps.resize(saved_steps);
    result_.motions = saved_motions;
    if (dual_press_transfer(from, to, target)) return true;
    const Failure press = *failure_;
    failure_.reset();
    if (dual_transfer(from, to, target)) return true;
    const Failure dual = with_press(*failure_, press);
    failure_ = last;
    if (failure_) {
      failure_->message += "; " + dual.message;
    } else {
      failure_ = dual;
    }
    return false;
  }

 private:
  const ManipulationContext& ctx_;
  const ManipulationSettings& s_;
  ConfigChangeResult& result_;
  StabilityWorkspace stability_ws_;
  StabilityProblem problem_;
  State state_;
  std::optional<Failure> failure_;
  int object_body_ = -1;
  std::vector<AllowedPair> resting_;
  // Workspaces of rests_alone (made on first use).
  struct RestCheck {
    explicit RestCheck(const ManipulationContext& c) : kinematics(c.robot), collision(c.collision) {}
    KinematicsWorkspace kinematics;
    CollisionWorkspace collision;
    std::vector<Pose> poses;
    Eigen::VectorXd q_robot;  ///< the robot q `kinematics` holds (empty: none yet)
  };
  std::optional<RestCheck> rest_check_;
  std::array<std::vector<int>, 2> hands_;
  Eigen::Vector3d gravity_world_ = Eigen::Vector3d(0.0, 0.0, -9.81);
  ArmMotionSettings straight_;
  std::uint64_t motion_calls_ = 0;
  std::uint64_t ik_calls_ = 0;
  bool dry_;  // in a dry run (motions_last): transits are not searched
  const bool dry_change_;  // the whole change is a dry run
  int attempts_running_ = 0;  // motions_last calls of a dry change running
  struct CarryMemo {
    std::uint64_t seed;
    Arm arm;
    ArmVector q_start, q_goal;
    ArmMotionScene scene;
    ArmMotionResult result;
  };
  std::vector<CarryMemo> carry_memo_;  // the carries of dry runs
};

State state_of(const Candidate& c, std::vector<EnvironmentContact> environment) {
  State s;
  s.q = {c.q_left, c.q_right};
  s.gripper = {c.gripper_left_m, c.gripper_right_m};
  s.T_world_object = c.T_world_object;
  for (const RobotContact& rc : c.profile.robot) s.contact[static_cast<std::size_t>(rc.arm)] = rc;
  s.environment = std::move(environment);
  return s;
}

std::array<ArmTarget, 2> targets_of(const Candidate& c) {
  std::array<ArmTarget, 2> t;
  t[0].q = c.q_left;
  t[1].q = c.q_right;
  t[0].gripper = c.gripper_left_m;
  t[1].gripper = c.gripper_right_m;
  for (const RobotContact& rc : c.profile.robot) t[static_cast<std::size_t>(rc.arm)].contact = rc;
  return t;
}

}  // namespace

CollisionModel make_manipulation_collision_model(const RobotModel& robot,
                                                const ObjectModel& object,
                                                const EnvironmentModel& environment) {
  CollisionModel model = make_scene_collision_model(robot, object, environment);
  // The sampler's rule (sampler.cpp), so that candidates pass here exactly as they passed there.
  CollisionWorkspace ws(model);
  KinematicsWorkspace kinematics(robot);
  Eigen::VectorXd q = robot.zero_configuration();
  std::vector<Pose> poses;
  Pose away = Pose::Identity();
  away.translation() = Eigen::Vector3d(100.0, 100.0, 100.0);  // the object out of the way
  std::map<std::pair<int, int>, int> hits;
  std::mt19937_64 rng(0xACDCULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int samples = 300;
  const int root_body = robot.num_links() > 0 ? robot.link(0).rigid_body : -1;
  const auto is_static_link = [&](const CollisionBody& body) {
    return body.group == CollisionGroup::kRobotLink && body.source_index >= 0 &&
           robot.link(body.source_index).rigid_body == root_body;
  };
  std::vector<AllowedPair> extra;
  for (int k = 0; k < samples; ++k) {
    for (const ArmChain& arm : robot.arms()) {
      ArmVector qa;
      for (int j = 0; j < ArmChain::kDof; ++j) qa[j] = arm.lower[j] + unit(rng) * (arm.upper[j] - arm.lower[j]);
      set_arm_joint_values(arm, qa, q);
    }
    apply_mimic_joints(robot, q);
    forward_kinematics(robot, kinematics, q);
    scene_body_poses(model, kinematics, away, poses);
    for (const CollidingPair& cp : all_collisions(model, ws, poses)) {
      const CollisionBody& a = model.body(cp.body_a);
      const CollisionBody& b = model.body(cp.body_b);
      if (a.group == CollisionGroup::kRobotLink && b.group == CollisionGroup::kRobotLink) {
        ++hits[{cp.body_a, cp.body_b}];
      }
      if ((is_static_link(a) && b.group == CollisionGroup::kEnvironment) ||
          (is_static_link(b) && a.group == CollisionGroup::kEnvironment)) {
        extra.push_back({cp.body_a, cp.body_b, PairRule::kIgnore});
      }
    }
  }
  for (const auto& [pair, n] : hits) {
    if (n * 10 > samples * 3) extra.push_back({pair.first, pair.second, PairRule::kIgnore});
  }
  if (extra.empty()) return model;
  std::vector<AllowedPair> allowed = model.allowed_pairs();
  allowed.insert(allowed.end(), extra.begin(), extra.end());
  std::vector<CollisionBody> bodies = model.bodies();
  return CollisionModel(std::move(bodies), allowed, model.settings());
}

namespace {

// The configuration resting at T_world_object on the supports alone, the arms at the joints
// they have free in `to` or else in `from` (else parked), jaws closed.
Candidate resting_at(const Pose& T_world_object, const Candidate& from, const Candidate& to,
                     const ManipulationSettings& settings) {
  Candidate c;
  c.T_world_object = T_world_object;
  c.profile.gravity_dir_object = from.profile.gravity_dir_object;
  for (int a = 0; a < 2; ++a) {
    const Arm arm = static_cast<Arm>(a);
    const ArmVector park = a == 0 ? settings.park_left : settings.park_right;
    const ArmVector q_to = a == 0 ? to.q_left : to.q_right;
    const ArmVector q_from = a == 0 ? from.q_left : from.q_right;
    const ArmVector q = robot_contact(to.profile, arm) == nullptr     ? q_to
                        : robot_contact(from.profile, arm) == nullptr ? q_from
                                                                      : park;
    (a == 0 ? c.q_left : c.q_right) = q;
  }
  return c;
}

// plan_configuration_change; `dry`: as a dry run (its transits not searched, Planner::transit).
ConfigChangeResult plan_change(const ManipulationContext& context, const Candidate& from,
                               const Candidate& to, const ManipulationSettings& settings,
                               bool dry);

// A change the direct transfer cannot make, through rest placements of the object alone on its
// supports: a long slide in 2 or 3 legs (Planner::slide_waypoints: the arms can change on the
// way), or via placements where a grasp lifts the object (Planner::overhang_placements): slide
// to an overhang near `from` and lift from there, lift to an overhang near `to` and slide into
// place, or both. Each leg is a change of its own (without this fallback); the first route whose
// legs all plan is returned, its steps in order.
std::optional<ConfigChangeResult> plan_via_rest_placements(const ManipulationContext& context,
                                                           const Candidate& from, const Candidate& to,
                                                           const ManipulationSettings& settings,
                                                           Planner& planner, bool dry,
                                                           std::string& why) {
  // Legs of a slide route are single changes; the slide to (or from) an overhang may itself
  // go in legs.
  ManipulationSettings slide_leg = settings;
  slide_leg.overhang_tries = 0;
  slide_leg.slide_waypoints = 0;
  ManipulationSettings overhang_leg = settings;
  overhang_leg.overhang_tries = 0;
  const Pose& T_a = from.T_world_object;
  const Pose& T_b = to.T_world_object;
  struct Route {
    std::vector<Candidate> mids;  // the intermediate configurations, in order
    const ManipulationSettings* legs;
  };
  std::vector<Route> routes;
  const auto add_route = [&](const std::vector<Pose>& poses) {
    if (poses.empty() || static_cast<int>(poses.size()) > settings.slide_waypoints) return;
    std::vector<Candidate> mids;
    for (const Pose& T : poses) mids.push_back(resting_at(T, from, to, settings));
    routes.push_back({std::move(mids), &slide_leg});
  };
  // A long slide in legs along a planned object path (and with one more waypoint per segment);
  // then through the scene's initial placement, where both arms work.
  for (int extra = 0; extra <= 1; ++extra) {
    if (const auto w = planner.slide_waypoints(T_a, T_b, extra)) add_route(*w);
  }
  if (context.T_world_object_home && planner.rests_alone(*context.T_world_object_home)) {
    const Pose& T_h = *context.T_world_object_home;
    const auto w1 = planner.slide_waypoints(T_a, T_h, 0);
    const auto w2 = planner.slide_waypoints(T_h, T_b, 0);
    if (w1 && w2 && !same_pose(T_a, T_h) && !same_pose(T_h, T_b)) {
      std::vector<Pose> poses = *w1;
      poses.push_back(T_h);
      poses.insert(poses.end(), w2->begin(), w2->end());
      add_route(poses);
    }
  }
  for (const Pose& T : planner.overhang_placements(T_a, &T_b, settings.overhang_tries))
    routes.push_back({{resting_at(T, from, to, settings)}, &overhang_leg});
  for (const Pose& T : planner.overhang_placements(T_b, &T_a, settings.overhang_tries))
    routes.push_back({{resting_at(T, from, to, settings)}, &overhang_leg});
  const std::vector<Pose> near_a = planner.overhang_placements(T_a, nullptr, settings.overhang_tries);
  const std::vector<Pose> near_b = planner.overhang_placements(T_b, nullptr, settings.overhang_tries);
  for (const Pose& Ta : near_a)
    for (const Pose& Tb : near_b)
      routes.push_back({{resting_at(Ta, from, to, settings), resting_at(Tb, from, to, settings)}, &overhang_leg});
  for (Route& route : routes) {
    for (Candidate& m : route.mids) {
      m.profile.gravity_dir_object = m.T_world_object.linear().transpose() *
                                     context.environment.gravity_world_m_s2().normalized();
    }
  }
  // Legs already planned by this thread (routes share legs, e.g. from -> the same overhang
  // placement): a leg is a deterministic function of its end configurations and settings, so
  // its result is reused, not planned again.
  struct PlannedLeg {
    const Candidate* from;  // `from`, `to` or a route's mid (the routes outlive the loop)
    const Candidate* to;
    const ManipulationSettings* settings;
    bool dry;
    ConfigChangeResult result;
  };
  const auto same_configuration = [](const Candidate& a, const Candidate& b) {
    if (&a == &b) return true;
    if (a.T_world_object.matrix() != b.T_world_object.matrix() || a.q_left != b.q_left ||
        a.q_right != b.q_right || a.gripper_left_m != b.gripper_left_m ||
        a.gripper_right_m != b.gripper_right_m || a.profile.robot.size() != b.profile.robot.size() ||
        a.profile.environment.size() != b.profile.environment.size()) {
      return false;
    }
    for (std::size_t i = 0; i < a.profile.robot.size(); ++i) {
      const RobotContact& x = a.profile.robot[i];
      const RobotContact& y = b.profile.robot[i];
      if (x.arm != y.arm || x.kind != y.kind || x.site != y.site) return false;
    }
    return a.profile.environment.empty();  // resting_at's configurations have none
  };
  // One route: its legs in order until one fails. `why` gets the failure.
  struct RouteOutcome {
    bool done = false;
    bool ok = false;
    ConfigChangeResult result;
    std::string why;
  };
  // Each leg is a change of its own, planned from its end configurations alone, so the legs can
  // be planned in any order: the lifts first (ends that cannot slide into each other), which
  // fail far more often than the slides to and from an overhang (wave_cut, fine: 129 of 135
  // failed routes failed at their lift, after a slide leg that had planned); then the leg into
  // `to`, which must end in the target's contacts (fine size, pressure model: it failed 20 of 23
  // times planned on rectangle_cut, 54 of 63 on the stool, while the legs between rest
  // placements mostly plan: rectangle_cut 2.9 -> 1.0 s, stool 4.5 -> 3.5 s, the same plans;
  // wave_cut 4.5 -> 5.0 s, where it fails later in the motions of nested routes).
  const auto plan_route = [&](std::size_t index, std::vector<PlannedLeg>& planned_legs, RouteOutcome& outcome) {
    const Route& route = routes[index];
    const std::vector<Candidate>& mids = route.mids;
    const std::size_t legs = mids.size() + 1;
    const auto leg_from = [&](std::size_t k) -> const Candidate& { return k == 0 ? from : mids[k - 1]; };
    const auto leg_to = [&](std::size_t k) -> const Candidate& { return k < mids.size() ? mids[k] : to; };
    std::vector<std::size_t> order(legs);
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto slides = std::stable_partition(order.begin(), order.end(), [&](std::size_t k) {
      return !planner.slidable(leg_from(k).T_world_object, leg_to(k).T_world_object);  // a lift
    });
    if (slides != order.end() && order.back() == legs - 1) {
      std::rotate(slides, order.end() - 1, order.end());  // the slide into `to` first
    }
    // A route through overhang placements plans every leg as a dry run first (its transits not
    // searched, motions_last), then, when all of them hold, for real: such a route mostly fails
    // at one leg after others that plan (the stool at fine size: 29.9 -> 23.5 s, the same plan).
    // A leg's dry run fails where it fails for real unless one of its transit searches would.
    // The legs of a long slide mostly plan: for real at once (dry first as well: rectangle_cut
    // 1.83 -> 1.99 s, chair_assembly 0.62 -> 0.79 s). Within a dry run every leg is dry.
    const bool dry_first = !dry && route.legs != &slide_leg;
    std::vector<std::size_t> planned(legs, 0);  // indices into planned_legs (which grows)
    ConfigChangeResult& out = outcome.result;
    out.status = ConfigChangeStatus::planned;
    bool ok = true;
    for (int pass = dry_first ? 0 : 1; pass < 2 && ok; ++pass) {
      const bool dry_pass = dry || pass == 0;
      for (std::size_t i = 0; i < legs && ok; ++i) {
        const std::size_t k = order[i];
        std::size_t known = 0;
        while (known < planned_legs.size() &&
               !(planned_legs[known].settings == route.legs &&
                 planned_legs[known].dry == dry_pass &&
                 same_configuration(*planned_legs[known].from, leg_from(k)) &&
                 same_configuration(*planned_legs[known].to, leg_to(k)))) {
          ++known;
        }
        if (known == planned_legs.size()) {
          planned_legs.push_back({&leg_from(k), &leg_to(k), route.legs, dry_pass,
                                  plan_change(context, leg_from(k), leg_to(k), *route.legs,
                                              dry_pass)});
        }
        const ConfigChangeResult* leg = &planned_legs[known].result;
        out.stability_solves += leg->stability_solves;  // as if planned again (thread-independent)
        ok = leg->ok();
        if (!ok) {
          outcome.why = "route " + std::to_string(index + 1) + " of " + std::to_string(routes.size()) + " (" + std::to_string(mids.size()) +
                        " rest placement" + (mids.size() == 1 ? "" : "s") + "): leg " + std::to_string(k + 1) +
                        " of " + std::to_string(legs) + ": " + to_string(leg->status) + ": " +
                        leg->message;
        }
        planned[k] = known;
      }
    }
    if (ok) {
      for (const std::size_t known : planned) {
        const ConfigChangeResult& leg = planned_legs[known].result;
        out.steps.insert(out.steps.end(), leg.steps.begin(), leg.steps.end());
        out.motions += leg.motions;
      }
    }
    outcome.ok = ok;
    outcome.done = true;
  };
  // The routes in order, by this thread and (when plan_task has an idle worker) one borrowed
  // thread; a route after the first one found to plan is not started. The result is the one of
  // the sequential loop: the first route in order whose legs all plan, else route 1's failure.
  std::vector<RouteOutcome> outcomes(routes.size());
  std::atomic<std::size_t> next_route{0};
  std::atomic<std::size_t> first_ok{routes.size()};
  const auto work = [&]() {
    std::vector<PlannedLeg> planned_legs;
    for (;;) {
      const std::size_t i = next_route.fetch_add(1);
      if (i >= routes.size() || i > first_ok.load()) break;
      plan_route(i, planned_legs, outcomes[i]);
      if (outcomes[i].ok) {
        std::size_t best = first_ok.load();
        while (i < best && !first_ok.compare_exchange_weak(best, i)) {
        }
      }
    }
  };
  bool borrowed = false;
  if (routes.size() > 1 && context.spare_threads) {
    int spare = context.spare_threads->load();
    while (spare > 0 && !context.spare_threads->compare_exchange_weak(spare, spare - 1)) {
    }
    borrowed = spare > 0;
  }
  if (borrowed) {
    std::exception_ptr helper_error;
    std::thread helper([&]() {
      try {
        work();
      } catch (...) {
        helper_error = std::current_exception();
        next_route.store(routes.size());
      }
    });
    try {
      work();
    } catch (...) {
      next_route.store(routes.size());
      helper.join();
      context.spare_threads->fetch_add(1);
      throw;
    }
    helper.join();
    context.spare_threads->fetch_add(1);
    if (helper_error) std::rethrow_exception(helper_error);
  } else {
    work();
  }
  for (RouteOutcome& outcome : outcomes) {
    if (!outcome.done) break;
    if (outcome.ok) return std::move(outcome.result);
    if (why.empty()) why = outcome.why;
  }
  if (why.empty()) why = "no rest placement found";
  return std::nullopt;
}

ConfigChangeResult plan_change(const ManipulationContext& context, const Candidate& from,
                               const Candidate& to, const ManipulationSettings& settings,
                               bool dry) {
  const Clock::time_point start = Clock::now();
  validate(settings);
  ConfigChangeResult result;
  const auto finish = [&](ConfigChangeStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    if (status != ConfigChangeStatus::planned) result.steps.clear();
    result.planning_s = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  };
  Planner planner(context, settings, result, dry);
  planner.state() = state_of(from, planner.environment_of(from));
  const bool same_placement = same_pose(from.T_world_object, to.T_world_object);
  const std::array<ArmTarget, 2> target = targets_of(to);
  if (same_placement) {
    bool same = true;
    for (std::size_t a = 0; a < 2; ++a) {
      same = same && same_contact(planner.state().contact[a], target[a].contact) &&
             (planner.state().q[a] - target[a].q).cwiseAbs().maxCoeff() <= kSameJointsRad &&
             planner.state().gripper[a] == target[a].gripper;
    }
    if (same) return finish(ConfigChangeStatus::unchanged, {});
    if (!planner.motions_last([&] { return planner.change_contacts(target, "contact change"); })) {
      return finish(planner.failure()->status, planner.failure()->message);
    }
    return finish(ConfigChangeStatus::planned, {});
  }
  if (!planner.transfer(from, to, target)) {
    const Failure direct = *planner.failure();
    if ((settings.overhang_tries > 0 || settings.slide_waypoints > 0) &&
        direct.status != ConfigChangeStatus::no_stable_order) {
      std::string why;
      std::optional<ConfigChangeResult> via =
          plan_via_rest_placements(context, from, to, settings, planner, dry, why);
      if (via) {
        via->planning_s = std::chrono::duration<double>(Clock::now() - start).count();
        via->stability_solves += result.stability_solves;
        return *via;
      }
      return finish(direct.status, direct.message + "; via rest placements: " + why);
    }
    return finish(direct.status, direct.message);
  }
  return finish(ConfigChangeStatus::planned, {});
}

}  // namespace

ConfigChangeResult plan_configuration_change(const ManipulationContext& context,
                                             const Candidate& from, const Candidate& to,
                                             const ManipulationSettings& settings) {
  return plan_change(context, from, to, settings, false);
}

}  // namespace holdfast
