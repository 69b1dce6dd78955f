// Independent re-check of a plan (issue 6 "Done when"). Shares no code path with the planner's
// motion checks (arm_motion.cpp, manipulation.cpp): its own interpolation, its own subdivision
// bound, its own collision setup; it uses only the model layer (kinematics, collision model)
// and the stability solver (Eq. 2).
// A transfer's object is fixed in the carrying arm's tip frame; in a two-arm transfer
// (`holding` has a grasp of the other arm too) it must be fixed in BOTH tips' frames, within
// the same match tolerance, and the other arm's lever arms include the object.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

std::string fmt(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

double bounding_radius(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) return 0.5 * box->size_m.norm();
  if (const auto* cyl = std::get_if<CylinderShape>(&shape))
    return std::hypot(cyl->radius_m, 0.5 * cyl->length_m);
  return std::get<SphereShape>(shape).radius_m;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(0.5 * ((a.transpose() * b).trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

/// Largest deviation between two poses: max(translation distance (m), rotation angle (rad)).
double pose_distance(const Pose& a, const Pose& b) {
  return std::max((a.translation() - b.translation()).norm(), rotation_angle(a.linear(), b.linear()));
}

/// One interpolated state of both arms, grippers and the object.
struct State {
  ArmVector q[2];
  double gripper[2] = {0.0, 0.0};
  Pose T_world_object = Pose::Identity();
};

State state_of(const TrajectoryPoint& p) {
  State s;
  s.q[0] = p.q_left;
  s.q[1] = p.q_right;
  s.gripper[0] = p.gripper_left_m;
  s.gripper[1] = p.gripper_right_m;
  s.T_world_object = p.T_world_object;
  return s;
}

State state_of(const Candidate& c) {
  State s;
  s.q[0] = c.q_left;
  s.q[1] = c.q_right;
  s.gripper[0] = c.gripper_left_m;
  s.gripper[1] = c.gripper_right_m;
  s.T_world_object = c.T_world_object;
  return s;
}

class Checker {
 public:
  Checker(const Plan& plan, const Scene& scene, const RobotModel& robot,
          const PlanCheckSettings& settings)
      : plan_(plan),
        scene_(scene),
        robot_(robot),
        settings_(settings),
        model_(make_scene_collision_model(robot, scene.object, scene.environment)),
        collision_ws_(model_),
        kinematics_(robot),
        q_full_(robot.zero_configuration()) {
    if (robot.arms().size() < 2)
      throw std::invalid_argument("check_plan: the robot needs a left and a right arm, it has " +
                                  std::to_string(robot.arms().size()));
    arms_[0] = &robot.arm("left");
    arms_[1] = &robot.arm("right");
    object_body_ = object_body(model_);
    environment_touch_ = touch_pairs(object_body_, environment_bodies(model_));
    for (int a = 0; a < 2; ++a) {
      for (int b : hand_bodies(model_, robot, *arms_[a]))
        hand_touch_[a].push_back({b, object_body_, PairRule::kTouch});
    }
    find_structural_pairs();
    // Bodies moved by each arm joint (the joint is an ancestor of the body's link).
    for (int b = 0; b < model_.num_bodies(); ++b) {
      const CollisionBody& body = model_.body(b);
      if (body.group != CollisionGroup::kRobotLink) continue;
      for (int link = body.source_index; link >= 0; link = robot.link(link).parent_link) {
        const int joint = robot.link(link).parent_joint;
        if (joint < 0) break;
        for (int a = 0; a < 2; ++a)
          for (int i = 0; i < ArmChain::kDof; ++i)
            if (arms_[a]->joints[static_cast<std::size_t>(i)] == joint)
              moved_[a][static_cast<std::size_t>(i)].push_back(b);
      }
    }
    for (int a = 0; a < 2; ++a)
      for (int i = 0; i < ArmChain::kDof; ++i)
        velocity_limit_[a][i] = robot.joint(arms_[a]->joints[static_cast<std::size_t>(i)]).limits.velocity;
  }

  // Link pairs that are structural rather than collisions (the URDF's collision cylinders
  // overlap by construction): robot link pairs colliding in more than structural_pair_share of
  // structural_samples random in-limit arm configurations (seeded draw, arms in the model's
  // order, s0..w2 uniform in the limits), and static robot links (moved by no joint: pedestal,
  // torso) overlapping an environment structure. They are ignored in every query and listed in
  // the report. With the default parameters this is the planner's rule (the set is a model
  // definition the plan was made against; a different draw flips pairs near the threshold).
  void find_structural_pairs() {
    std::mt19937_64 rng(settings_.structural_seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Pose away = Pose::Identity();
    away.translation() = Eigen::Vector3d(1e3, 1e3, 1e3);  // the object out of the way
    std::map<std::pair<int, int>, int> hits;
    std::map<std::pair<int, int>, bool> static_env;
    const int root_body = robot_.num_links() > 0 ? robot_.link(0).rigid_body : -1;
    const auto is_static = [&](int b) {
      const CollisionBody& body = model_.body(b);
      return body.group == CollisionGroup::kRobotLink && body.source_index >= 0 &&
             robot_.link(body.source_index).rigid_body == root_body;
    };
    Eigen::VectorXd q = robot_.zero_configuration();
    const int samples = std::max(1, settings_.structural_samples);
    for (int k = 0; k < samples; ++k) {
      for (const ArmChain& arm : robot_.arms()) {
        ArmVector qa;
        for (int i = 0; i < ArmChain::kDof; ++i)
          qa[i] = arm.lower[i] + unit(rng) * (arm.upper[i] - arm.lower[i]);
        set_arm_joint_values(arm, qa, q);
      }
      apply_mimic_joints(robot_, q);
      forward_kinematics(robot_, kinematics_, q);
      scene_body_poses(model_, kinematics_, away, poses_);
      for (const CollidingPair& cp : all_collisions(model_, collision_ws_, poses_)) {
        const CollisionGroup ga = model_.body(cp.body_a).group;
        const CollisionGroup gb = model_.body(cp.body_b).group;
        if (ga == CollisionGroup::kRobotLink && gb == CollisionGroup::kRobotLink)
          ++hits[{cp.body_a, cp.body_b}];
        else if ((is_static(cp.body_a) && gb == CollisionGroup::kEnvironment) ||
                 (is_static(cp.body_b) && ga == CollisionGroup::kEnvironment))
          static_env[{cp.body_a, cp.body_b}] = true;
      }
    }
    const auto add = [&](int a, int b) {
      structural_.push_back({a, b, PairRule::kIgnore});
      report_.structural_pairs.push_back(model_.body(a).name + " / " + model_.body(b).name);
    };
    for (const auto& [pair, count] : hits)
      if (count > settings_.structural_pair_share * samples) add(pair.first, pair.second);
    for (const auto& entry : static_env) add(entry.first.first, entry.first.second);
  }

  PlanCheckReport run() {
    check_operations();
    check_segments();
    for (std::size_t c = 0; c < plan_.configurations.size(); ++c) check_configuration(c);
    check_trajectory_layout();
    for (std::size_t j = 0; j < plan_.trajectories.size(); ++j) check_trajectory(j);
    return std::move(report_);
  }

 private:
  void issue(const std::string& where, const std::string& what) {
    if (static_cast<int>(report_.issues.size()) >= settings_.max_issues) {
      report_.truncated = true;
      return;
    }
    report_.issues.push_back({where, what});
  }

  // ---- task, segments, margins ----

  void check_operations() {
    for (PlanIssue& d : operation_differences(plan_, scene_, settings_.match_tolerance))
      issue(d.where, d.what);
  }

  void check_segments() {
    const int n_ops = static_cast<int>(plan_.operations.size());
    const int n_configs = static_cast<int>(plan_.configurations.size());
    int next = 0;
    for (std::size_t j = 0; j < plan_.segments.size(); ++j) {
      const PlanSegment& s = plan_.segments[j];
      const std::string where = "segments[" + std::to_string(j) + "]";
      if (s.configuration < 1 || s.configuration >= n_configs) {
        issue(where, "configuration " + std::to_string(s.configuration) + " is not in [1, " +
                         std::to_string(n_configs - 1) + "]");
        continue;
      }
      if (s.first_operation != next)
        issue(where, "starts at operation " + std::to_string(s.first_operation) + ", expected " +
                         std::to_string(next) + " (every operation once, in order)");
      if (s.last_operation < s.first_operation || s.last_operation >= n_ops) {
        issue(where, "last operation " + std::to_string(s.last_operation) + " is not in [" +
                         std::to_string(s.first_operation) + ", " + std::to_string(n_ops - 1) +
                         "]");
        continue;
      }
      next = s.last_operation + 1;
      const std::size_t count = static_cast<std::size_t>(s.last_operation - s.first_operation + 1);
      if (s.margins.size() != count) {
        issue(where, std::to_string(s.margins.size()) + " margins for " + std::to_string(count) +
                         " operations");
        continue;
      }
      const Candidate& q = plan_.configurations[static_cast<std::size_t>(s.configuration)].q;
      // The scene's operations, as the planner solved them (check_operations compares the
      // plan's with them): the plan's tool rotations come back from their quaternions within a
      // few ulp, and the pressure model's margin can move by 0.5 % with an ulp of its input.
      const std::vector<Operation>& ops =
          plan_.operations.size() == scene_.task.operations.size() ? scene_.task.operations
                                                                   : plan_.operations;
      for (int k = s.first_operation; k <= s.last_operation; ++k)
        check_margin(where + ".margins[" + std::to_string(k - s.first_operation) + "]", q,
                     ops[static_cast<std::size_t>(k)],
                     s.margins[static_cast<std::size_t>(k - s.first_operation)]);
    }
    if (plan_.complete && next != n_ops)
      issue("segments", "cover operations 0.." + std::to_string(next - 1) + " of " +
                            std::to_string(n_ops));
  }

  // Eq. 2 margin of the configuration's own contact profile under the operation.
  void check_margin(const std::string& where, const Candidate& q, const Operation& op,
                    double planned) {
    ++report_.margins_checked;
    StabilityProblem problem = build_stability_problem(
        q.profile, scene_.object, scene_.environment.gravity_world_m_s2().norm(), op);
    const StabilityResult r =
        check_stability(problem, stability_, stability_ws_, StabilityQuery{false, true});
    const double m = r.margin;
    bool same;
    if (std::isnan(m) || std::isnan(planned)) {
      same = std::isnan(m) && std::isnan(planned);
    } else if (std::isinf(m) || std::isinf(planned)) {
      same = m == planned;
    } else {
      same = std::abs(m - planned) <= settings_.margin_tolerance * std::max(1.0, std::abs(m));
    }
    if (!same)
      issue(where, "planned margin " + fmt(planned) + ", re-solved " + fmt(m) + " (" +
                       op.label + ")");
    // The column's verdict: Eq. 2 under the wrench scaled by the required margin.
    const double required = plan_.settings.required_margin;
    if (!(m >= required * (1.0 - settings_.margin_tolerance)))
      issue(where, "margin " + fmt(m) + " is below the required " + fmt(required) + " (" +
                       op.label + ")");
  }

  // ---- configurations ----

  void check_limits(const std::string& where, const State& s) {
    for (int a = 0; a < 2; ++a) {
      const ArmChain& arm = *arms_[a];
      for (int i = 0; i < ArmChain::kDof; ++i) {
        const double v = s.q[a][i];
        if (v < arm.lower[i] - settings_.joint_tolerance_rad ||
            v > arm.upper[i] + settings_.joint_tolerance_rad)
          issue(where, robot_.joint(arm.joints[static_cast<std::size_t>(i)]).name + " = " +
                           fmt(v) + " rad is outside its limits [" + fmt(arm.lower[i]) + ", " +
                           fmt(arm.upper[i]) + "]");
      }
    }
  }

  void set_robot(const State& s) {
    for (int a = 0; a < 2; ++a) {
      set_arm_joint_values(*arms_[a], s.q[a], q_full_);
      for (int j : arms_[a]->finger_joints) {
        const Joint& joint = robot_.joint(j);
        if (joint.mimic || joint.q_index < 0) continue;
        const double v = 0.5 * (s.gripper[a] - settings_.gripper_closed_gap_m);
        q_full_[joint.q_index] = std::clamp(v, joint.limits.lower, joint.limits.upper);
      }
    }
    apply_mimic_joints(robot_, q_full_);
    forward_kinematics(robot_, kinematics_, q_full_);
  }

  /// Collision check of the state last set by set_robot (object at T_world_object). Returns the
  /// offending pair's description, or "" when clear.
  std::string collision(const Pose& T_world_object, const std::vector<AllowedPair>& allowed) {
    ++report_.states_checked;
    scene_body_poses(model_, kinematics_, T_world_object, poses_);
    const CollisionResult r = in_collision(model_, collision_ws_, poses_, allowed);
    if (!r.colliding) return "";
    return std::string(r.name_a) + " collides with " + std::string(r.name_b);
  }

  std::vector<AllowedPair> allowed_for(const std::array<bool, 2>& touching) const {
    std::vector<AllowedPair> allowed = structural_;
    allowed.insert(allowed.end(), environment_touch_.begin(), environment_touch_.end());
    for (int a = 0; a < 2; ++a)
      if (touching[static_cast<std::size_t>(a)])
        allowed.insert(allowed.end(), hand_touch_[a].begin(), hand_touch_[a].end());
    return allowed;
  }

  void check_configuration(std::size_t c) {
    const std::string where = "configurations[" + std::to_string(c) + "]";
    const Candidate& q = plan_.configurations[c].q;
    const State s = state_of(q);
    check_limits(where, s);
    std::array<bool, 2> touching{false, false};
    for (const RobotContact& rc : q.profile.robot) touching[static_cast<std::size_t>(rc.arm)] = true;
    set_robot(s);
    const std::string hit = collision(q.T_world_object, allowed_for(touching));
    if (!hit.empty()) issue(where, hit);
  }

  // ---- trajectories ----

  void check_trajectory_layout() {
    const std::size_t expected = plan_.configurations.empty() ? 0 : plan_.configurations.size() - 1;
    if (plan_.trajectories.size() > expected ||
        (plan_.complete && plan_.trajectories.size() != expected))
      issue("trajectories", std::to_string(plan_.trajectories.size()) +
                                " trajectories for " + std::to_string(expected) +
                                " configuration changes");
  }

  void expect_match(const std::string& where, const State& s, const State& expected,
                    const std::string& what) {
    double dq = 0.0;
    for (int a = 0; a < 2; ++a) dq = std::max(dq, (s.q[a] - expected.q[a]).cwiseAbs().maxCoeff());
    const double dg = std::max(std::abs(s.gripper[0] - expected.gripper[0]),
                               std::abs(s.gripper[1] - expected.gripper[1]));
    const double dp = pose_distance(s.T_world_object, expected.T_world_object);
    const double tol = settings_.match_tolerance;
    if (dq > tol || dg > tol || dp > tol)
      issue(where, "does not match " + what + ": joints differ by " + fmt(dq) +
                       " rad, grippers by " + fmt(dg) + " m, the object pose by " + fmt(dp));
  }

  void check_trajectory(std::size_t j) {
    const Trajectory& t = plan_.trajectories[j];
    const std::string where = "trajectories[" + std::to_string(j) + "]";
    if (t.from != static_cast<int>(j) || t.to != static_cast<int>(j) + 1) {
      issue(where, "goes from " + std::to_string(t.from) + " to " + std::to_string(t.to) +
                       ", expected " + std::to_string(j) + " to " + std::to_string(j + 1));
      return;
    }
    if (static_cast<std::size_t>(t.to) >= plan_.configurations.size()) return;
    const State from = state_of(plan_.configurations[j].q);
    const State to = state_of(plan_.configurations[j + 1].q);
    if (t.steps.empty()) {
      expect_match(where, to, from, "configuration " + std::to_string(j) +
                                        " (no steps, so the two configurations must be equal)");
      return;
    }
    for (std::size_t k = 0; k < t.steps.size(); ++k) {
      const TrajectoryStep& step = t.steps[k];
      const std::string sw = where + ".steps[" + std::to_string(k) + "]";
      if (step.points.empty()) {
        issue(sw, "has no points");
        return;
      }
      const State first = state_of(step.points.front());
      if (k == 0) {
        expect_match(sw + ".points[0]", first, from, "configuration " + std::to_string(j));
      } else if (!t.steps[k - 1].points.empty()) {
        expect_match(sw + ".points[0]", first, state_of(t.steps[k - 1].points.back()),
                     "the previous step's last point");
      }
      check_step(sw, step);
    }
    const TrajectoryStep& last = t.steps.back();
    expect_match(where + ".steps[" + std::to_string(t.steps.size() - 1) + "].points[" +
                     std::to_string(last.points.size() - 1) + "]",
                 state_of(last.points.back()), to, "configuration " + std::to_string(j + 1));
  }

  // Stability under gravity (Eq. 2, zero operation wrench) at a waypoint: the environment
  // contacts the object's pose makes plus the step's holding contacts. Lifted off every
  // support, and the plan recording the carry margin it was planned with (settings), the
  // robot contacts must hold that margin times the object's effective weight m (g - a),
  // a_world its acceleration there (zero at rest), as the planner's carries are planned.
  void check_stable(const std::string& where, const TrajectoryPoint& p,
                    const std::vector<RobotContact>& holding, const Eigen::Vector3d& a_world) {
    ++report_.waypoints_checked;
    ContactProfile profile;
    profile.environment =
        environment_contacts_at(scene_.object, scene_.environment, p.T_world_object);
    profile.robot = holding;
    const bool loaded = profile.environment.empty() && plan_.settings.carry_margin.has_value();
    const Eigen::Vector3d g_world =
        loaded ? Eigen::Vector3d(*plan_.settings.carry_margin *
                                 (scene_.environment.gravity_world_m_s2() - a_world))
               : scene_.environment.gravity_world_m_s2();
    const double g = g_world.norm();
    profile.gravity_dir_object =
        g > 0.0 ? Eigen::Vector3d(p.T_world_object.linear().transpose() * g_world / g)
                : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    const StabilityProblem problem =
        build_stability_problem(profile, scene_.object, g, Operation{});
    const StabilityResult r = check_stability(problem, stability_, stability_ws_);
    // Equilibrium met up to a small share of the weight: the tilt of a carried object by IK
    // and interpolation errors (1e-4 rad) leaves a torque about the axis of a two-pad grasp,
    // which point contacts cannot resist at all; a missing support leaves the whole weight.
    const double weight_N = scene_.object.mass_kg() * g;
    const bool nearly = r.status == StabilityStatus::unstable &&
                        r.residual_N <= settings_.gravity_residual_share * weight_N;
    if (!r.stable() && !nearly)
      issue(where, std::string("the object is not stable under gravity (") + to_string(r.status) +
                       ", residual " + fmt(r.residual_N) + " N of a " + fmt(weight_N) + " N " +
                       (loaded ? "load: carry margin " + fmt(*plan_.settings.carry_margin) +
                                     " times the effective weight, acceleration " +
                                     fmt(a_world.norm()) + " m/s^2"
                               : std::string("weight")) +
                       ") with " + std::to_string(profile.environment.size()) +
                       " environment and " + std::to_string(holding.size()) +
                       " robot contacts");
  }

  // The object's acceleration (world) at point i of a step: central differences of its
  // centre of mass over the neighbouring points, zero at the step's ends (at rest there).
  Eigen::Vector3d acceleration_at(const std::vector<TrajectoryPoint>& pts, std::size_t i) const {
    if (i == 0 || i + 1 >= pts.size()) return Eigen::Vector3d::Zero();
    const double t0 = pts[i - 1].t_s, t1 = pts[i].t_s, t2 = pts[i + 1].t_s;
    if (!(t1 - t0 > 1e-9 && t2 - t1 > 1e-9)) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d com = scene_.object.com_object_m();
    const Eigen::Vector3d x0 = pts[i - 1].T_world_object * com;
    const Eigen::Vector3d x1 = pts[i].T_world_object * com;
    const Eigen::Vector3d x2 = pts[i + 1].T_world_object * com;
    return 2.0 * ((x2 - x1) / (t2 - t1) - (x1 - x0) / (t1 - t0)) / (t2 - t0);
  }

  void check_step(const std::string& sw, const TrajectoryStep& step) {
    const auto& pts = step.points;
    const bool carries = step.kind == StepKind::transfer;
    const int carrier = static_cast<int>(step.arm);
    std::array<bool, 2> touching{false, false};
    for (const RobotContact& c : step.holding) touching[static_cast<std::size_t>(c.arm)] = true;
    if (step.kind != StepKind::transit) touching[static_cast<std::size_t>(carrier)] = true;
    if (step.kind == StepKind::transit && touching[static_cast<std::size_t>(carrier)])
      issue(sw, std::string("a transit of the ") + to_string(step.arm) +
                    " arm, which the step's holding contacts say touches the object");
    const std::vector<AllowedPair> allowed = allowed_for(touching);
    if (std::abs(pts.front().t_s) > 1e-12)
      issue(sw + ".points[0]", "starts at t = " + fmt(pts.front().t_s) + " s, expected 0");

    // The carried object's pose in the carrying arm's tip frame, from the first point. A
    // two-arm transfer (`holding` has a grasp of the other arm too): the object must be fixed
    // in BOTH tips' frames.
    Pose T_tip_object = Pose::Identity();
    int second = -1;
    Pose T_tip2_object = Pose::Identity();
    if (carries) {
      set_robot(state_of(pts.front()));
      T_tip_object = link_pose(robot_, kinematics_, arms_[carrier]->tip_link).inverse() *
                     pts.front().T_world_object;
      for (const RobotContact& c : step.holding)
        if (c.kind == RobotContactKind::grasp && static_cast<int>(c.arm) != carrier)
          second = static_cast<int>(c.arm);
      if (second >= 0)
        T_tip2_object = link_pose(robot_, kinematics_, arms_[second]->tip_link).inverse() *
                        pts.front().T_world_object;
    }

    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string pw = sw + ".points[" + std::to_string(i) + "]";
      const State s = state_of(pts[i]);
      check_limits(pw, s);
      if (carries) {
        set_robot(s);
        const Pose expected =
            link_pose(robot_, kinematics_, arms_[carrier]->tip_link) * T_tip_object;
        const double d = pose_distance(expected, pts[i].T_world_object);
        if (d > settings_.carried_tolerance)
          issue(pw, "the carried object is not rigidly held by the " +
                        std::string(to_string(step.arm)) + " gripper (off by " + fmt(d) + ")");
        if (second >= 0) {
          const Pose expected2 =
              link_pose(robot_, kinematics_, arms_[second]->tip_link) * T_tip2_object;
          const double d2 = pose_distance(expected2, pts[i].T_world_object);
          if (d2 > settings_.carried_tolerance)
            issue(pw, "the carried object is not rigidly held by the " +
                          std::string(to_string(static_cast<Arm>(second))) +
                          " gripper of the two-arm transfer (off by " + fmt(d2) + ")");
        }
      } else if (i > 0) {
        const double d = pose_distance(pts[i].T_world_object, pts.front().T_world_object);
        if (d > settings_.match_tolerance)
          issue(pw, std::string("the object moves (by ") + fmt(d) + ") in a " +
                        to_string(step.kind) + " step; only a transfer moves it");
      }
      // One grasp carrying: under the carry's inertia; two grasps: at rest (the planner checks a
      // two-arm carry's samples statically).
      check_stable(pw, pts[i], step.holding,
                   carries && step.holding.size() == 1 ? acceleration_at(pts, i)
                                                       : Eigen::Vector3d::Zero());
      if (i == 0) {
        set_robot(s);
        const std::string hit = collision(s.T_world_object, allowed);
        if (!hit.empty()) issue(pw, hit);
      } else {
        check_velocity(pw, pts[i - 1], pts[i]);
        check_segment(sw, i - 1, pts[i - 1], pts[i], carries, carrier, T_tip_object, allowed,
                      second);
      }
    }
  }

  void check_velocity(const std::string& pw, const TrajectoryPoint& a, const TrajectoryPoint& b) {
    const double dt = b.t_s - a.t_s;
    const ArmVector* qa[2] = {&a.q_left, &a.q_right};
    const ArmVector* qb[2] = {&b.q_left, &b.q_right};
    for (int arm = 0; arm < 2; ++arm) {
      for (int i = 0; i < ArmChain::kDof; ++i) {
        const double limit = velocity_limit_[arm][i];
        if (!(limit > 0.0)) continue;  // the URDF gives none
        const double dq = std::abs((*qb[arm])[i] - (*qa[arm])[i]);
        if (dq <= 1e-12) continue;
        if (dt <= 0.0 || dq / dt > limit * (1.0 + settings_.velocity_tolerance)) {
          const std::string name =
              robot_.joint(arms_[arm]->joints[static_cast<std::size_t>(i)]).name;
          issue(pw, name + " moves " + fmt(dq) + " rad in " + fmt(dt) + " s (" +
                        (dt > 0.0 ? fmt(dq / dt) : std::string("inf")) +
                        " rad/s), above its velocity limit " + fmt(limit) + " rad/s");
        }
      }
    }
  }

  // Dense re-check of the straight joint-space segment between two waypoints. Step size from a
  // lever-arm bound at the current state: a point moved by joints i moves at most
  // sum_i |dq_i| du (R_i + 2 M) over a parameter step du, with R_i the farthest shape point
  // from joint i's axis point now and M the largest point motion in the step; so
  // M <= rate du / (1 - 2 srate du) with rate = sum_i R_i |dq_i| + |dg| / 2 (fingers),
  // srate = sum_i |dq_i|.
  void check_segment(const std::string& sw, std::size_t index, const TrajectoryPoint& a,
                     const TrajectoryPoint& b, bool carries, int carrier,
                     const Pose& T_tip_object, const std::vector<AllowedPair>& allowed,
                     int second_carrier = -1) {
    const State sa = state_of(a);
    const State sb = state_of(b);
    ArmVector dq[2] = {sb.q[0] - sa.q[0], sb.q[1] - sa.q[1]};
    const double dg = 0.5 * (std::abs(sb.gripper[0] - sa.gripper[0]) +
                             std::abs(sb.gripper[1] - sa.gripper[1]));
    double max_dq = 0.0;
    double srate = 0.0;
    for (int arm = 0; arm < 2; ++arm) {
      max_dq = std::max(max_dq, dq[arm].cwiseAbs().maxCoeff());
      srate += dq[arm].cwiseAbs().sum();
    }
    const double step_m = settings_.max_link_step_m;
    double u = 0.0;
    State s = sa;
    set_robot(s);  // state at u = 0 (already collision-checked as the previous end)
    long long guard = 0;
    while (u < 1.0) {
      double rate = dg;
      for (int arm = 0; arm < 2; ++arm)
        for (int i = 0; i < ArmChain::kDof; ++i)
          if (dq[arm][i] != 0.0)
            rate += std::abs(dq[arm][i]) *
                    lever_arm(arm, i, carries && (arm == carrier || arm == second_carrier),
                              s.T_world_object);
      double du = 1.0 - u;
      if (max_dq > 0.0) du = std::min(du, settings_.max_joint_step_rad / max_dq);
      if (rate > 0.0) du = std::min(du, step_m / (rate + 2.0 * step_m * srate));
      du = std::max(du, 1e-9);
      u = std::min(1.0, u + du);
      for (int arm = 0; arm < 2; ++arm) {
        s.q[arm] = sa.q[arm] + u * dq[arm];
        s.gripper[arm] = sa.gripper[arm] + u * (sb.gripper[arm] - sa.gripper[arm]);
      }
      if (u >= 1.0) {
        s = sb;
      }
      set_robot(s);
      if (carries)
        s.T_world_object = link_pose(robot_, kinematics_, arms_[carrier]->tip_link) * T_tip_object;
      else
        s.T_world_object = sa.T_world_object;
      const std::string hit = collision(s.T_world_object, allowed);
      if (!hit.empty()) {
        issue(sw + ".points[" + std::to_string(index) + ".." + std::to_string(index + 1) + "]",
              hit + " at " + fmt(u) + " of the way");
        return;  // one collision per segment
      }
      if (++guard > 10000000) throw std::logic_error("check_plan: subdivision does not progress");
    }
  }

  // R_i: the farthest point of the shapes moved by arm joint i from joint i's origin (on its
  // axis), at the state of the last set_robot(); the carried object's boxes count for the
  // carrying arm.
  double lever_arm(int arm, int i, bool with_object, const Pose& T_world_object) const {
    const int joint = arms_[arm]->joints[static_cast<std::size_t>(i)];
    const Eigen::Vector3d origin =
        kinematics_.T_world_joint[static_cast<std::size_t>(joint)].translation();
    double r = 0.0;
    for (int b : moved_[arm][static_cast<std::size_t>(i)]) {
      const CollisionBody& body = model_.body(b);
      const Pose& T_world_link = kinematics_.T_world_link[static_cast<std::size_t>(body.source_index)];
      for (const PlacedShape& shape : body.shapes)
        r = std::max(r, (T_world_link * shape.T_parent_shape.translation() - origin).norm() +
                            bounding_radius(shape.shape));
    }
    if (with_object) {
      for (const PlacedShape& box : scene_.object.boxes())
        r = std::max(r, (T_world_object * box.T_parent_shape.translation() - origin).norm() +
                            bounding_radius(box.shape));
    }
    return r;
  }

  const Plan& plan_;
  const Scene& scene_;
  const RobotModel& robot_;
  const PlanCheckSettings& settings_;
  CollisionModel model_;
  CollisionWorkspace collision_ws_;
  KinematicsWorkspace kinematics_;
  Eigen::VectorXd q_full_;
  std::vector<Pose> poses_;
  StabilitySettings stability_ = scene_.settings.stability;  // the planner's (planner.cpp)
  StabilityWorkspace stability_ws_;
  const ArmChain* arms_[2] = {nullptr, nullptr};
  int object_body_ = -1;
  std::vector<AllowedPair> structural_;
  std::vector<AllowedPair> environment_touch_;
  std::vector<AllowedPair> hand_touch_[2];
  std::array<std::vector<int>, ArmChain::kDof> moved_[2];
  double velocity_limit_[2][ArmChain::kDof] = {};
  PlanCheckReport report_;
};

void validate(const PlanCheckSettings& s) {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("PlanCheckSettings::") + name +
                                  " must be > 0, got " + std::to_string(v));
  };
  const auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("PlanCheckSettings::") + name +
                                  " must be >= 0, got " + std::to_string(v));
  };
  positive(s.max_link_step_m, "max_link_step_m");
  positive(s.max_joint_step_rad, "max_joint_step_rad");
  non_negative(s.joint_tolerance_rad, "joint_tolerance_rad");
  non_negative(s.velocity_tolerance, "velocity_tolerance");
  non_negative(s.match_tolerance, "match_tolerance");
  non_negative(s.carried_tolerance, "carried_tolerance");
  non_negative(s.margin_tolerance, "margin_tolerance");
  if (!(s.gravity_residual_share >= 0.0) || !(s.structural_pair_share >= 0.0) ||
      s.structural_pair_share > 1.0)
    throw std::invalid_argument("PlanCheckSettings: gravity_residual_share must be >= 0 and "
                                "structural_pair_share in [0, 1], got " +
                                std::to_string(s.gravity_residual_share) + " and " +
                                std::to_string(s.structural_pair_share));
  if (s.max_issues < 1)
    throw std::invalid_argument("PlanCheckSettings::max_issues must be >= 1, got " +
                                std::to_string(s.max_issues));
}

}  // namespace

std::vector<PlanIssue> operation_differences(const Plan& plan, const Scene& scene,
                                             double tolerance) {
  const std::vector<Operation>& ops = plan.operations;
  const std::vector<Operation>& task = scene.task.operations;
  if (ops.size() != task.size())
    return {{"operations", "the plan has " + std::to_string(ops.size()) +
                               " operations, the scene's task " + std::to_string(task.size())}};
  std::vector<PlanIssue> differences;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const double d = std::max({(ops[i].wrench_tool.force_N - task[i].wrench_tool.force_N).norm(),
                               (ops[i].wrench_tool.torque_Nm - task[i].wrench_tool.torque_Nm).norm(),
                               pose_distance(ops[i].T_object_tool, task[i].T_object_tool)});
    if (ops[i].kind != task[i].kind || !(d <= tolerance))
      differences.push_back({"operations[" + std::to_string(i) + "]",
                             "differs from the scene's operation " + std::to_string(i) + " (" +
                                 task[i].label + "; wrench/pose deviation " + fmt(d) + ")"});
  }
  return differences;
}

std::optional<std::string> task_mismatch(const Plan& plan, const Scene& scene) {
  const std::vector<PlanIssue> differences = operation_differences(plan, scene);
  if (differences.empty()) return std::nullopt;
  const std::size_t more = differences.size() - 1;
  return differences.front().where + ": " + differences.front().what +
         (more > 0 ? " (and " + std::to_string(more) + " more)" : std::string()) +
         "; the plan was made for another task (another scene, or this one edited since)";
}

PlanCheckReport check_plan(const Plan& plan, const Scene& scene, const RobotModel& robot,
                           const PlanCheckSettings& settings) {
  validate(settings);
  Checker checker(plan, scene, robot, settings);
  return checker.run();
}

std::vector<RiskyPressSlide> risky_press_slides(const Plan& plan,
                                                const Eigen::Vector3d& com_object_m,
                                                const PressSlideLimits& limits) {
  validate(limits);
  std::vector<RiskyPressSlide> slides;
  for (std::size_t t = 0; t < plan.trajectories.size(); ++t) {
    const std::vector<TrajectoryStep>& steps = plan.trajectories[t].steps;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const TrajectoryStep& step = steps[k];
      if (step.kind != StepKind::transfer || step.holding.size() != 1 ||
          step.holding.front().kind != RobotContactKind::press || step.points.empty()) {
        continue;
      }
      const Pose& T_first = step.points.front().T_world_object;
      RiskyPressSlide slide{static_cast<int>(t), static_cast<int>(k), 0.0,
                            std::numeric_limits<double>::quiet_NaN()};
      for (const TrajectoryPoint& p : step.points) {
        slide.turn_rad = std::max(
            slide.turn_rad, rotation_angle(T_first.linear(), p.T_world_object.linear()));
      }
      slide.off_line_rad = press_off_line_rad(T_first, step.points.back().T_world_object,
                                              contact_centre_object(step.holding.front()),
                                              com_object_m, limits);
      if (!press_can_slide(slide.turn_rad, slide.off_line_rad, limits)) slides.push_back(slide);
    }
  }
  return slides;
}

std::string describe(const RiskyPressSlide& slide) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  char text[96];
  std::snprintf(text, sizeof(text), "turns %.1f deg", kDeg * slide.turn_rad);
  std::string out = text;
  if (std::isfinite(slide.off_line_rad)) {
    std::snprintf(text, sizeof(text), ", drags %.1f deg off the line through the centre of mass", kDeg * slide.off_line_rad);
    out += text;
  }
  return out;
}

}  // namespace holdfast
