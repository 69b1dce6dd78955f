// Arm motion planning: OMPL RRTConnect + the scene collision model, path simplification and a
// synchronized trapezoidal time parameterization (issue 6; PlanConfigChange of Alg. 1).
#include "holdfast/plan/arm_motion.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_seeded.hpp"

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/scene_collision.hpp"

namespace holdfast {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using detail::quiet_ompl_once;
using detail::SeededRRTConnect;
using detail::SeededSampler;
using detail::SeededSimplifier;

const char* to_string(ArmMotionStatus status) {
  switch (status) {
    case ArmMotionStatus::solved: return "solved";
    case ArmMotionStatus::start_invalid: return "start_invalid";
    case ArmMotionStatus::goal_invalid: return "goal_invalid";
    case ArmMotionStatus::timeout: return "timeout";
    case ArmMotionStatus::failed: return "failed";
  }
  return "unknown";
}

void validate(const ArmMotionSettings& s) {
  const auto require = [](bool ok, const char* field, double value, const char* expected) {
    if (!ok) {
      std::ostringstream os;
      os << "ArmMotionSettings." << field << " = " << value << ": expected " << expected;
      throw std::invalid_argument(os.str());
    }
  };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(s.planning_time_s), "planning_time_s", s.planning_time_s, "> 0");
  require(positive(s.range_rad), "range_rad", s.range_rad, "> 0");
  require(positive(s.max_link_step_m), "max_link_step_m", s.max_link_step_m, "> 0");
  require(positive(s.max_joint_step_rad), "max_joint_step_rad", s.max_joint_step_rad, "> 0");
  require(std::isfinite(s.simplify_time_s) && s.simplify_time_s >= 0.0, "simplify_time_s",
          s.simplify_time_s, ">= 0");
  require(s.simplify_rounds >= 0, "simplify_rounds", s.simplify_rounds, ">= 0");
  require(positive(s.velocity_scale) && s.velocity_scale <= 1.0, "velocity_scale",
          s.velocity_scale, "in (0, 1]");
  require(positive(s.acceleration_limit_rad_s2), "acceleration_limit_rad_s2",
          s.acceleration_limit_rad_s2, "> 0");
  require(positive(s.sample_period_s), "sample_period_s", s.sample_period_s, "> 0");
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Radius of a sphere about the shape's frame origin that contains the shape.
double bounding_radius_m(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) return 0.5 * box->size_m.norm();
  if (const auto* cyl = std::get_if<CylinderShape>(&shape)) {
    return std::hypot(cyl->radius_m, 0.5 * cyl->length_m);
  }
  return std::get<SphereShape>(shape).radius_m;
}

// The normalized synchronized trapezoid s(t) in [0, 1] of one segment (file comment of the
// header): ṡ <= sd_max = min_i v_i / |dq_i|, |s̈| <= sdd_max = a / max_i |dq_i|.
struct SegmentProfile {
  double duration_s = 0.0;
  double t_accel_s = 0.0;
  double sd_peak = 0.0;   // 1/s
  double sdd_max = 0.0;   // 1/s^2

  static SegmentProfile make(const ArmVector& dq, const ArmVector& velocity_limit,
                             double acceleration_limit) {
    SegmentProfile p;
    double d_max = 0.0;
    double sd_max = std::numeric_limits<double>::infinity();
    for (int i = 0; i < ArmChain::kDof; ++i) {
      const double d = std::abs(dq[i]);
      if (d <= 0.0) continue;
      d_max = std::max(d_max, d);
      sd_max = std::min(sd_max, velocity_limit[i] / d);
    }
    if (d_max <= 0.0) return p;
    p.sdd_max = acceleration_limit / d_max;
    if (sd_max * sd_max / p.sdd_max >= 1.0) {
      // Triangular: accelerate over half the segment, decelerate over the other half.
      p.t_accel_s = std::sqrt(1.0 / p.sdd_max);
      p.sd_peak = p.sdd_max * p.t_accel_s;
      p.duration_s = 2.0 * p.t_accel_s;
    } else {
      p.t_accel_s = sd_max / p.sdd_max;
      p.sd_peak = sd_max;
      p.duration_s = 1.0 / sd_max + sd_max / p.sdd_max;
    }
    return p;
  }

  // s and ṡ at time t in [0, duration].
  void eval(double t, double& s, double& sd) const {
    if (duration_s <= 0.0 || t >= duration_s) {
      s = 1.0;
      sd = 0.0;
    } else if (t <= 0.0) {
      s = 0.0;
      sd = 0.0;
    } else if (t < t_accel_s) {
      s = 0.5 * sdd_max * t * t;
      sd = sdd_max * t;
    } else if (t <= duration_s - t_accel_s) {
      s = 0.5 * sdd_max * t_accel_s * t_accel_s + sd_peak * (t - t_accel_s);
      sd = sd_peak;
    } else {
      const double tr = duration_s - t;
      s = 1.0 - 0.5 * sdd_max * tr * tr;
      sd = sdd_max * tr;
    }
  }
};

// Per-call mutable state shared by the OMPL adapters (one planning call, one thread).
struct MotionContext {
  MotionContext(const RobotModel& robot_in, const CollisionModel& model_in,
                const ArmChain& chain_in)
      : robot(robot_in), model(model_in), chain(chain_in), collision_ws(model_in),
        kinematics(robot_in) {}

  const RobotModel& robot;
  const CollisionModel& model;
  const ArmChain& chain;
  CollisionWorkspace collision_ws;
  KinematicsWorkspace kinematics;
  Eigen::VectorXd q;
  std::vector<Pose> poses;
  std::vector<AllowedPair> allowed;
  Pose T_world_object = Pose::Identity();
  std::optional<Pose> T_gripper_object;
  ArmVector reach_m = ArmVector::Zero();  // R_i of the header's edge-check bound
  double max_link_step_m = 0.01;
  double max_joint_step_rad = 0.0174533;
  std::int64_t checks = 0;
  CollisionResult last;

  bool in_limits(const ArmVector& q_arm) const {
    return (q_arm.array() >= chain.lower.array()).all() &&
           (q_arm.array() <= chain.upper.array()).all();
  }

  void update_poses(const ArmVector& q_arm) {
    set_arm_joint_values(chain, q_arm, q);
    forward_kinematics(robot, kinematics, q);
    Pose T = T_world_object;
    if (T_gripper_object) T = link_pose(robot, kinematics, chain.tip_link) * *T_gripper_object;
    scene_body_poses(model, kinematics, T, poses);
  }

  bool collision_free(const ArmVector& q_arm) {
    ++checks;
    update_poses(q_arm);
    last = in_collision(model, collision_ws, poses, allowed);
    return !last.colliding;
  }

  // Sub-steps of the straight edge a -> b so that no point moves more than max_link_step_m and
  // no joint more than max_joint_step_rad per step.
  int edge_steps(const ArmVector& a, const ArmVector& b) const {
    const ArmVector d = (b - a).cwiseAbs();
    const double n = std::max(d.maxCoeff() / max_joint_step_rad,
                              reach_m.dot(d) / max_link_step_m);
    return std::max(1, static_cast<int>(std::ceil(n)));
  }

  // R_i: bound on the distance from arm joint i's axis to any point it moves (robot shapes
  // below it and the carried object), computed from the current kinematics (update_poses).
  void compute_reach() {
    const auto& T_joint = kinematics.T_world_joint;
    std::array<Eigen::Vector3d, ArmChain::kDof> origin;
    for (int k = 0; k < ArmChain::kDof; ++k) {
      origin[static_cast<std::size_t>(k)] =
          T_joint[static_cast<std::size_t>(chain.joints[static_cast<std::size_t>(k)])].translation();
    }
    // chain_m[k] = sum_{l<k} |o_{l+1} - o_l| (invariant: both origins fixed in joint l's child).
    std::array<double, ArmChain::kDof> chain_m{};
    for (int k = 1; k < ArmChain::kDof; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      chain_m[ku] = chain_m[ku - 1] + (origin[ku] - origin[ku - 1]).norm();
    }
    reach_m.setZero();
    const auto add_sphere = [&](int k, const Eigen::Vector3d& centre_world, double radius) {
      const double local = (centre_world - origin[static_cast<std::size_t>(k)]).norm() + radius;
      for (int m = 0; m <= k; ++m) {
        const double r = chain_m[static_cast<std::size_t>(k)] -
                         chain_m[static_cast<std::size_t>(m)] + local;
        reach_m[m] = std::max(reach_m[m], r);
      }
    };
    for (int l = 0; l < robot.num_links(); ++l) {
      const Link& link = robot.link(l);
      if (link.collision_shapes.empty()) continue;
      // The nearest arm joint between the link and the root.
      int k = -1;
      for (int j = link.parent_joint; j >= 0 && k < 0;
           j = robot.link(robot.joint(j).parent_link).parent_joint) {
        for (int c = 0; c < ArmChain::kDof; ++c) {
          if (chain.joints[static_cast<std::size_t>(c)] == j) k = c;
        }
      }
      if (k < 0) continue;
      const Pose& T_world_link = kinematics.T_world_link[static_cast<std::size_t>(l)];
      for (const PlacedShape& shape : link.collision_shapes) {
        add_sphere(k, T_world_link * shape.T_parent_shape.translation(),
                   bounding_radius_m(shape.shape));
      }
    }
    if (T_gripper_object) {
      const int object = object_body(model);
      if (object >= 0) {
        const Pose T_world_obj = link_pose(robot, kinematics, chain.tip_link) * *T_gripper_object;
        for (const PlacedShape& shape : model.body(object).shapes) {
          add_sphere(ArmChain::kDof - 1, T_world_obj * shape.T_parent_shape.translation(),
                     bounding_radius_m(shape.shape));
        }
      }
    }
  }

  std::string describe_collision() const {
    std::ostringstream os;
    os << "collision between '" << last.name_a << "' and '" << last.name_b << "'";
    return os.str();
  }
};

ArmVector to_arm(const ob::State* state) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  ArmVector q;
  for (int i = 0; i < ArmChain::kDof; ++i) q[i] = v[i];
  return q;
}

void from_arm(const ArmVector& q, ob::State* state) {
  double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < ArmChain::kDof; ++i) v[i] = q[i];
}

// Adapter: OMPL state validity -> joint limits + the collision model.
class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, MotionContext* ctx)
      : ob::StateValidityChecker(si), ctx_(ctx) {}
  bool isValid(const ob::State* state) const override {
    const ArmVector q = to_arm(state);
    return ctx_->in_limits(q) && ctx_->collision_free(q);
  }

 private:
  MotionContext* ctx_;  // not owned; single-threaded use (one planning call)
};

// Adapter: edge checks at the 1 cm / 1 degree resolution of the settings (s1 assumed valid).
class EdgeValidator final : public ob::MotionValidator {
 public:
  EdgeValidator(const ob::SpaceInformationPtr& si, MotionContext* ctx)
      : ob::MotionValidator(si), ctx_(ctx) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return checkMotion(s1, s2, unused);
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const ArmVector a = to_arm(s1);
    const ArmVector b = to_arm(s2);
    if (!ctx_->in_limits(b)) return reject(a, b, 0, 1, last_valid);
    const int n = ctx_->edge_steps(a, b);
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      if (!ctx_->collision_free(a + f * (b - a))) return reject(a, b, k - 1, n, last_valid);
    }
    ++valid_;
    return true;
  }

 private:
  bool reject(const ArmVector& a, const ArmVector& b, int k_valid, int n,
              std::pair<ob::State*, double>& last_valid) const {
    const double f = static_cast<double>(k_valid) / n;
    last_valid.second = f;
    if (last_valid.first != nullptr) from_arm(a + f * (b - a), last_valid.first);
    ++invalid_;
    return false;
  }
  MotionContext* ctx_;
};

// OMPL's components with their RNGs seeded locally (see the header on determinism).
ArmVector velocity_limits(const RobotModel& robot, const ArmChain& chain, double scale) {
  ArmVector v;
  for (int i = 0; i < ArmChain::kDof; ++i) {
    const Joint& joint = robot.joint(chain.joints[static_cast<std::size_t>(i)]);
    if (!(joint.limits.velocity > 0.0) || !std::isfinite(joint.limits.velocity)) {
      throw InputError(robot.source(), joint.name,
                       "joint has no positive velocity limit (" +
                           std::to_string(joint.limits.velocity) +
                           "): motion timing needs <limit velocity=...>");
    }
    v[i] = scale * joint.limits.velocity;
  }
  return v;
}

// Samples of the timed trajectory along the polyline (every waypoint at rest).
std::vector<ArmTrajectoryPoint> time_path(const std::vector<ArmVector>& path,
                                          const ArmVector& velocity_limit, double acceleration,
                                          double sample_period_s, double& duration_s) {
  std::vector<ArmTrajectoryPoint> points;
  double t0 = 0.0;
  if (!path.empty()) points.push_back({0.0, path.front(), ArmVector::Zero()});
  for (std::size_t w = 1; w < path.size(); ++w) {
    const ArmVector dq = path[w] - path[w - 1];
    const SegmentProfile profile = SegmentProfile::make(dq, velocity_limit, acceleration);
    const int samples =
        std::max(1, static_cast<int>(std::ceil(profile.duration_s / sample_period_s - 1e-9)));
    for (int k = 1; k < samples; ++k) {
      const double t = profile.duration_s * k / samples;
      double s = 0.0;
      double sd = 0.0;
      profile.eval(t, s, sd);
      points.push_back({t0 + t, path[w - 1] + s * dq, sd * dq});
    }
    t0 += profile.duration_s;
    points.push_back({t0, path[w], ArmVector::Zero()});
  }
  duration_s = t0;
  return points;
}

// Copies the query's scene and step settings into a fresh context; a held object may touch
// the hand that holds it.
void load_scene(MotionContext& ctx, const ArmMotionScene& scene,
                const std::vector<AllowedPair>& extra_allowed, const ArmMotionSettings& settings) {
  ctx.q = scene.q_robot;
  ctx.T_world_object = scene.T_world_object;
  ctx.T_gripper_object = scene.T_gripper_object;
  ctx.allowed = extra_allowed;
  ctx.max_link_step_m = settings.max_link_step_m;
  ctx.max_joint_step_rad = settings.max_joint_step_rad;
  if (scene.T_gripper_object) {
    const int object = object_body(ctx.model);
    if (object >= 0) {
      for (int b : hand_bodies(ctx.model, ctx.robot, ctx.chain)) {
        ctx.allowed.push_back({b, object, PairRule::kTouch});
      }
    }
  }
}

}  // namespace

double segment_duration_s(const ArmVector& q_a, const ArmVector& q_b,
                          const ArmVector& velocity_limit_rad_s,
                          double acceleration_limit_rad_s2) {
  return SegmentProfile::make(q_b - q_a, velocity_limit_rad_s, acceleration_limit_rad_s2)
      .duration_s;
}

namespace {

// plan_arm_motion, or (search = false) its start and goal checks alone.
ArmMotionResult plan_or_check_ends(const RobotModel& robot, const CollisionModel& collision_model,
                                   const ArmMotionScene& scene, Arm arm, const ArmVector& q_start,
                                   const ArmVector& q_goal,
                                   const std::vector<AllowedPair>& extra_allowed,
                                   const ArmMotionSettings& settings, bool search) {
  const Clock::time_point start_time = Clock::now();
  validate(settings);
  if (scene.q_robot.size() != robot.num_q()) {
    throw std::invalid_argument("plan_arm_motion: scene.q_robot has " +
                                std::to_string(scene.q_robot.size()) + " entries, expected " +
                                std::to_string(robot.num_q()) + " (RobotModel::num_q)");
  }
  const auto arm_index = static_cast<std::size_t>(arm);
  if (arm_index >= robot.arms().size() || robot.arms()[arm_index].name != to_string(arm)) {
    throw std::invalid_argument(std::string("plan_arm_motion: the robot has no ") +
                                to_string(arm) + " arm");
  }
  const ArmChain& chain = robot.arms()[arm_index];
  const ArmVector velocity_limit = velocity_limits(robot, chain, settings.velocity_scale);
  quiet_ompl_once();

  ArmMotionResult result;
  MotionContext ctx(robot, collision_model, chain);
  load_scene(ctx, scene, extra_allowed, settings);
  const auto finish = [&](ArmMotionStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.checks = ctx.checks;
    result.planning_s = seconds_since(start_time);
    return result;
  };

  // Start and goal: in the limits and collision-free.
  const auto check_end = [&](const ArmVector& q, const char* which) -> std::string {
    for (int i = 0; i < ArmChain::kDof; ++i) {
      if (!(q[i] >= chain.lower[i] && q[i] <= chain.upper[i])) {
        std::ostringstream os;
        os << which << " joint " << robot.joint(chain.joints[static_cast<std::size_t>(i)]).name
           << " = " << q[i] << " rad outside [" << chain.lower[i] << ", " << chain.upper[i]
           << "]";
        return os.str();
      }
    }
    if (!ctx.collision_free(q)) return std::string(which) + ": " + ctx.describe_collision();
    return {};
  };
  if (std::string m = check_end(q_start, "q_start"); !m.empty()) {
    return finish(ArmMotionStatus::start_invalid, m);
  }
  if (std::string m = check_end(q_goal, "q_goal"); !m.empty()) {
    return finish(ArmMotionStatus::goal_invalid, m);
  }
  if (!search) return finish(ArmMotionStatus::solved, {});
  ctx.update_poses(q_start);
  ctx.compute_reach();

  // OMPL setup: the arm's 7-D joint space with its limits.
  auto space = std::make_shared<ob::RealVectorStateSpace>(ArmChain::kDof);
  ob::RealVectorBounds bounds(ArmChain::kDof);
  for (int i = 0; i < ArmChain::kDof; ++i) {
    bounds.setLow(static_cast<unsigned>(i), chain.lower[i]);
    bounds.setHigh(static_cast<unsigned>(i), chain.upper[i]);
  }
  space->setBounds(bounds);
  std::mt19937_64 seeder(settings.seed);
  const auto next_seed = [&seeder] {
    return static_cast<std::uint_fast32_t>(seeder() & 0xffffffffu);
  };
  const std::uint_fast32_t sampler_seed = next_seed();
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, &ctx));
  si->setMotionValidator(std::make_shared<EdgeValidator>(si, &ctx));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space);
  ob::ScopedState<ob::RealVectorStateSpace> goal(space);
  from_arm(q_start, start.get());
  from_arm(q_goal, goal.get());

  std::vector<ArmVector> path;
  if (si->checkMotion(start.get(), goal.get())) {
    path = {q_start, q_goal};  // the straight edge is free: no search needed
  } else {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    auto planner = std::make_shared<SeededRRTConnect>(si, next_seed());
    planner->setRange(settings.range_rad);
    planner->setNearestNeighbors<ompl::NearestNeighborsSqrtApprox>();
    planner->setProblemDefinition(pdef);
    const double remaining_s = settings.planning_time_s - seconds_since(start_time);
    const ob::PlannerStatus status =
        planner->solve(ob::timedPlannerTerminationCondition(std::max(remaining_s, 1e-3)));
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      // RRTConnect (OMPL 1.5) reports an approximate solution (its trees' closest pair) when
      // the budget runs out: that is a timeout here, its path is not used.
      if (status == ob::PlannerStatus::TIMEOUT ||
          status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
        return finish(ArmMotionStatus::timeout,
                      "no path within planning_time_s = " +
                          std::to_string(settings.planning_time_s) + " s");
      }
      return finish(ArmMotionStatus::failed,
                    std::string("RRTConnect: ") + status.asString());
    }
    auto* geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
    if (settings.simplify) {
      // Fixed rounds (deterministic) bounded by the simplification budget.
      SeededSimplifier simplifier(si, next_seed());
      const Clock::time_point simplify_start = Clock::now();
      for (int round = 0; round < settings.simplify_rounds; ++round) {
        if (seconds_since(simplify_start) >= settings.simplify_time_s) break;
        bool changed = simplifier.reduceVertices(*geometric);
        changed = simplifier.shortcutPath(*geometric) || changed;
        changed = simplifier.collapseCloseVertices(*geometric) || changed;
        if (!changed) break;
      }
    }
    path.reserve(geometric->getStateCount());
    for (std::size_t i = 0; i < geometric->getStateCount(); ++i) {
      path.push_back(to_arm(geometric->getState(i)));
    }
    path.front() = q_start;  // OMPL copies them exactly; make it explicit
    path.back() = q_goal;
  }

  result.path = std::move(path);
  result.trajectory = time_path(result.path, velocity_limit, settings.acceleration_limit_rad_s2,
                                settings.sample_period_s, result.duration_s);
  return finish(ArmMotionStatus::solved, {});
}

}  // namespace

ArmMotionResult plan_arm_motion(const RobotModel& robot, const CollisionModel& collision_model,
                                const ArmMotionScene& scene, Arm arm, const ArmVector& q_start,
                                const ArmVector& q_goal,
                                const std::vector<AllowedPair>& extra_allowed,
                                const ArmMotionSettings& settings) {
  return plan_or_check_ends(robot, collision_model, scene, arm, q_start, q_goal, extra_allowed,
                            settings, true);
}

ArmMotionResult check_arm_motion_ends(const RobotModel& robot,
                                      const CollisionModel& collision_model,
                                      const ArmMotionScene& scene, Arm arm,
                                      const ArmVector& q_start, const ArmVector& q_goal,
                                      const std::vector<AllowedPair>& extra_allowed,
                                      const ArmMotionSettings& settings) {
  return plan_or_check_ends(robot, collision_model, scene, arm, q_start, q_goal, extra_allowed,
                            settings, false);
}

namespace {

const ArmChain& chain_of(const RobotModel& robot, Arm arm, const char* caller) {
  const auto arm_index = static_cast<std::size_t>(arm);
  if (arm_index >= robot.arms().size() || robot.arms()[arm_index].name != to_string(arm)) {
    throw std::invalid_argument(std::string(caller) + ": the robot has no " + to_string(arm) +
                                " arm");
  }
  return robot.arms()[arm_index];
}

}  // namespace

ArmPathCheck check_arm_path(const RobotModel& robot, const CollisionModel& collision_model,
                            const ArmMotionScene& scene, Arm arm,
                            const std::vector<ArmVector>& path,
                            const std::vector<AllowedPair>& extra_allowed,
                            const ArmMotionSettings& settings) {
  validate(settings);
  if (scene.q_robot.size() != robot.num_q()) {
    throw std::invalid_argument("check_arm_path: scene.q_robot has " +
                                std::to_string(scene.q_robot.size()) + " entries, expected " +
                                std::to_string(robot.num_q()) + " (RobotModel::num_q)");
  }
  const ArmChain& chain = chain_of(robot, arm, "check_arm_path");
  ArmPathCheck result;
  if (path.empty()) return result;
  MotionContext ctx(robot, collision_model, chain);
  load_scene(ctx, scene, extra_allowed, settings);
  const auto fail = [&](std::string message) {
    result.free = false;
    result.message = std::move(message);
    result.checks = ctx.checks;
    return result;
  };
  for (std::size_t w = 0; w < path.size(); ++w) {
    if (!ctx.in_limits(path[w])) {
      return fail("waypoint " + std::to_string(w) + " outside the joint limits");
    }
  }
  if (!ctx.collision_free(path.front())) return fail("waypoint 0: " + ctx.describe_collision());
  ctx.compute_reach();
  for (std::size_t w = 1; w < path.size(); ++w) {
    const ArmVector& a = path[w - 1];
    const ArmVector& b = path[w];
    const int n = ctx.edge_steps(a, b);
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      if (!ctx.collision_free(k == n ? b : ArmVector(a + f * (b - a)))) {
        std::ostringstream os;
        os << "segment " << w - 1 << "-" << w << " at " << f << ": " << ctx.describe_collision();
        return fail(os.str());
      }
    }
  }
  result.checks = ctx.checks;
  return result;
}

std::vector<ArmTrajectoryPoint> time_arm_path(const RobotModel& robot, Arm arm,
                                              const std::vector<ArmVector>& path,
                                              const ArmMotionSettings& settings,
                                              double& duration_s) {
  validate(settings);
  const ArmChain& chain = chain_of(robot, arm, "time_arm_path");
  const ArmVector velocity_limit = velocity_limits(robot, chain, settings.velocity_scale);
  return time_path(path, velocity_limit, settings.acceleration_limit_rad_s2,
                   settings.sample_period_s, duration_s);
}

}  // namespace holdfast
