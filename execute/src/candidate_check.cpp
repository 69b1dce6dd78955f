#include "holdfast/execute/candidate_check.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "holdfast/execute/scene_builders.hpp"

namespace holdfast {
namespace {

[[noreturn]] void fail(const std::string& field, double value, const std::string& need) {
  std::ostringstream s;
  s << "CandidatePadSettings." << field << ": need " << need << ", got " << value;
  throw std::invalid_argument(s.str());
}

// A rotation whose z axis is `z` (unit).
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& z) {
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

}  // namespace

std::vector<PadFootprint> pad_footprints(const RobotContact& contact, double pad_face_m) {
  std::vector<PadFootprint> out;
  const auto& pts = contact.points_object;
  for (const std::vector<std::size_t>& indices : contact_pads(contact)) {
    std::vector<Eigen::Vector3d> members;
    for (const std::size_t i : indices) members.push_back(pts[i].position_m);
    PadFootprint pad;
    pad.normal_object = pts[indices.front()].normal.normalized();
    const Eigen::Vector3d& n = pad.normal_object;
    for (const Eigen::Vector3d& m : members) pad.centre_object_m += m;
    pad.centre_object_m /= static_cast<double>(members.size());
    pad.axis_x_object = frame_with_z(n).col(0);
    if (members.size() >= 2) {
      const Eigen::Vector3d d = members[1] - members[0];
      const Eigen::Vector3d in_plane = d - d.dot(n) * n;
      if (in_plane.norm() > 1e-9) pad.axis_x_object = in_plane.normalized();
    }
    const Eigen::Vector3d axis_y = n.cross(pad.axis_x_object);
    double hx = 0.0, hy = 0.0;
    for (const Eigen::Vector3d& m : members) {
      hx = std::max(hx, std::abs((m - pad.centre_object_m).dot(pad.axis_x_object)));
      hy = std::max(hy, std::abs((m - pad.centre_object_m).dot(axis_y)));
    }
    pad.size_x_m = std::max(2.0 * hx, pad_face_m);
    pad.size_y_m = std::max(2.0 * hy, pad_face_m);
    out.push_back(pad);
  }
  return out;
}

void validate_candidate_pad_settings(const CandidatePadSettings& p) {
  if (!(p.pad_face_m > 0.0)) fail("pad_face_m", p.pad_face_m, "> 0");
  if (!(p.pad_thickness_m > 0.0)) fail("pad_thickness_m", p.pad_thickness_m, "> 0");
  if (!(p.pad_mass_kg > 0.0)) fail("pad_mass_kg", p.pad_mass_kg, "> 0");
  if (!(p.pad_penetration_m >= 0.0) || !std::isfinite(p.pad_penetration_m))
    fail("pad_penetration_m", p.pad_penetration_m, "finite and >= 0");
  if (!(p.force_fraction > 0.0 && p.force_fraction <= 1.0))
    fail("force_fraction", p.force_fraction, "in (0, 1]");
  if (!(p.gripper_mass_kg > 0.0)) fail("gripper_mass_kg", p.gripper_mass_kg, "> 0");
  if (!(p.gripper_kp_N_per_m >= 0.0)) fail("gripper_kp_N_per_m", p.gripper_kp_N_per_m, ">= 0");
  if (!(p.gripper_kd_N_s_per_m >= 0.0)) fail("gripper_kd_N_s_per_m", p.gripper_kd_N_s_per_m, ">= 0");
  if (!(p.grasp_kp_N_per_m >= 0.0)) fail("grasp_kp_N_per_m", p.grasp_kp_N_per_m, ">= 0");
  if (!(p.grasp_kd_N_s_per_m >= 0.0)) fail("grasp_kd_N_s_per_m", p.grasp_kd_N_s_per_m, ">= 0");
  if (!(p.press_kd_N_s_per_m >= 0.0)) fail("press_kd_N_s_per_m", p.press_kd_N_s_per_m, ">= 0");
  if (!(p.dynamic_over_static > 0.0 && p.dynamic_over_static <= 1.0))
    fail("dynamic_over_static", p.dynamic_over_static, "in (0, 1]");
}

PhysicsScene physics_scene_from_candidate(
    const ObjectModel& object, const EnvironmentModel& environment, const Candidate& candidate,
    const CandidatePadSettings& pads,
    const std::vector<std::function<double(double)>>& robot_force_N,
    const std::vector<std::function<Eigen::Vector3d(double)>>& grasp_force_world_N) {
  validate_candidate_pad_settings(pads);
  using Sized = std::pair<const char*, std::size_t>;
  for (const auto& [name, size] : {Sized{"robot_force_N", robot_force_N.size()},
                                   Sized{"grasp_force_world_N", grasp_force_world_N.size()}}) {
    if (size != 0 && size != candidate.profile.robot.size()) {
      throw std::invalid_argument(std::string("physics_scene_from_candidate: ") + name + " needs " +
                                  std::to_string(candidate.profile.robot.size()) +
                                  " entries (one per robot contact), got " + std::to_string(size));
    }
  }
  PhysicsScene scene = physics_scene_from(object, candidate.T_world_object, environment,
                                          pads.dynamic_over_static);
  scene.contact = pads.contact;
  if (!pads.include_robot_contacts) return scene;
  // Pads start at their equilibrium penetration d = F / (k A) under the commanded force.
  const double k = resolve_contact(scene).stiffness_N_per_m3;
  const Pose& T_wo = candidate.T_world_object;
  for (std::size_t c = 0; c < candidate.profile.robot.size(); ++c) {
    const RobotContact& contact = candidate.profile.robot[c];
    if (contact.points_object.empty()) {
      throw std::invalid_argument(std::string("robot contact of arm ") + to_string(contact.arm) +
                                  ": expected >= 1 point contact, got 0");
    }
    const double limit_N = pads.force_fraction * contact.max_normal_force_N;
    std::function<double(double)> force = [limit_N](double) { return limit_N; };
    if (!robot_force_N.empty() && robot_force_N[c]) force = robot_force_N[c];
    const std::vector<PadFootprint> footprints = pad_footprints(contact, pads.pad_face_m);
    // A commanded grasp: its pads ride on a gripper body that pushes with the given force.
    int gripper = -1;
    if (contact.kind == RobotContactKind::grasp && !grasp_force_world_N.empty() &&
        grasp_force_world_N[c]) {
      PhysicsGripper g;
      g.name = std::string(to_string(contact.arm)) + "_gripper";
      for (const PadFootprint& foot : footprints) g.centre_world_m += T_wo * foot.centre_object_m;
      g.centre_world_m /= static_cast<double>(footprints.size());
      g.mass_kg = pads.gripper_mass_kg;
      g.force_world_N = grasp_force_world_N[c];
      g.kp_N_per_m = pads.gripper_kp_N_per_m;
      g.kd_N_s_per_m = pads.gripper_kd_N_s_per_m;
      gripper = static_cast<int>(scene.grippers.size());
      scene.grippers.push_back(std::move(g));
    }
    for (std::size_t i = 0; i < footprints.size(); ++i) {
      const PadFootprint& foot = footprints[i];
      const double k_pad =
          pads.pad_penetration_m > 0.0
              ? std::max(k, contact.max_normal_force_N /
                                (foot.size_x_m * foot.size_y_m * pads.pad_penetration_m))
              : k;
      const double depth_m =
          std::max(0.0, force(0.0)) / (k_pad * foot.size_x_m * foot.size_y_m);
      const Eigen::Vector3d n_world = (T_wo.linear() * foot.normal_object).normalized();  // into object
      const Eigen::Vector3d x_world = T_wo.linear() * foot.axis_x_object;
      const Eigen::Vector3d p_world = T_wo * foot.centre_object_m;
      PhysicsFingerPad pad;
      pad.name = std::string(to_string(contact.arm)) + "_" + to_string(contact.kind) + "_" +
                 std::to_string(i);
      pad.size_m = Eigen::Vector3d(foot.size_x_m, foot.size_y_m, pads.pad_thickness_m);
      pad.T_world_pad.linear().col(0) = x_world;
      pad.T_world_pad.linear().col(1) = n_world.cross(x_world);
      pad.T_world_pad.linear().col(2) = n_world;
      // The pad's +z face lies depth_m inside the object's surface at the contact point.
      pad.T_world_pad.translation() = p_world - (0.5 * pads.pad_thickness_m - depth_m) * n_world;
      pad.press_direction_world = n_world;
      pad.mass_kg = pads.pad_mass_kg;
      pad.friction.mu_static = contact.mu;
      pad.friction.mu_dynamic = pads.dynamic_over_static * contact.mu;
      pad.force_N = force;
      pad.gripper = gripper;
      if (pads.pad_penetration_m > 0.0) pad.contact_stiffness_N_per_m3 = k_pad;
      if (contact.kind == RobotContactKind::grasp) {
        pad.kp_N_per_m = pads.grasp_kp_N_per_m;  // set point 0: where it started
        pad.kd_N_s_per_m = pads.grasp_kd_N_s_per_m;
        // A finger pushes at most with the gripper's force limit (the QP's per-pad bound).
        if (pads.cap_grasp_at_limit) pad.max_drive_force_N = contact.max_normal_force_N;
      } else {
        pad.kp_N_per_m = 0.0;
        pad.kd_N_s_per_m = pads.press_kd_N_s_per_m;
      }
      scene.pads.push_back(std::move(pad));
    }
  }
  return scene;
}

PlannedPressForces planned_press_forces(const ObjectModel& object,
                                        const EnvironmentModel& environment,
                                        const Candidate& candidate, const Operation& operation,
                                        double scale, const StabilitySettings& stability) {
  PlannedPressForces out;
  const std::size_t n_robot = candidate.profile.robot.size();
  out.gravity_only_N.assign(n_robot, 0.0);
  out.loaded_N.assign(n_robot, 0.0);
  const double g = environment.gravity_world_m_s2().norm();
  StabilityWorkspace ws;
  StabilityQuery margin_query;
  margin_query.want_margin = true;
  const StabilityProblem unit = build_stability_problem(candidate.profile, object, g, operation);
  out.qp_margin = check_stability(unit, stability, ws, margin_query).margin;
  // Eq. 2a at scale s: the min-norm distribution; the press's normal force is its first point's.
  auto press_forces_at = [&](double s, std::vector<double>& forces_N) {
    Operation scaled = operation;
    scaled.wrench_tool.force_N *= s;
    scaled.wrench_tool.torque_Nm *= s;
    StabilityQuery q;
    q.want_forces = true;
    const StabilityResult r = check_stability(
        build_stability_problem(candidate.profile, object, g, scaled), stability, ws, q);
    if (!r.stable() || r.forces.empty()) return false;
    std::size_t index = 0;
    for (const EnvironmentContact& e : candidate.profile.environment) index += e.region_face_m.size();
    for (std::size_t c = 0; c < n_robot; ++c) {
      const RobotContact& rc = candidate.profile.robot[c];
      if (rc.kind == RobotContactKind::press && !rc.points_object.empty()) {
        forces_N[c] = std::max(0.0, r.forces.at(index).dot(rc.points_object[0].normal.normalized()));
      }
      index += rc.points_object.size();
    }
    return true;
  };
  double s_loaded = scale;
  if (std::isfinite(out.qp_margin) && out.qp_margin < scale) s_loaded = 0.999 * out.qp_margin;
  out.ok = s_loaded >= 0.0 && press_forces_at(0.0, out.gravity_only_N) &&
           press_forces_at(s_loaded, out.loaded_N);
  return out;
}

double RobustContactForces::press_force_N(std::size_t contact, double sigma) const {
  const double p0 = gravity_only_N.at(contact);
  if (!(reference_scale > 0.0)) return p0;
  // Convex combination of two feasible points: feasible for sigma x the operation (see header).
  const double w = std::clamp(sigma / reference_scale, 0.0, 1.0);
  return p0 + w * (reference_N.at(contact) - p0);
}

Eigen::Vector3d RobustContactForces::grasp_force_object_N(std::size_t contact, double sigma) const {
  const Eigen::Vector3d& f0 = gravity_only_grasp_object_N.at(contact);
  if (!(reference_scale > 0.0)) return f0;
  const double w = std::clamp(sigma / reference_scale, 0.0, 1.0);
  return f0 + w * (reference_grasp_object_N.at(contact) - f0);
}

RobustContactForces robust_contact_forces(const ObjectModel& object,
                                          const EnvironmentModel& environment,
                                          const Candidate& candidate, const Operation& operation,
                                          double max_scale, const StabilitySettings& stability) {
  RobustContactForces out;
  const std::size_t n_robot = candidate.profile.robot.size();
  out.gravity_only_N.assign(n_robot, 0.0);
  out.reference_N.assign(n_robot, 0.0);
  out.gravity_only_grasp_object_N.assign(n_robot, Eigen::Vector3d::Zero());
  out.reference_grasp_object_N.assign(n_robot, Eigen::Vector3d::Zero());
  const double g = environment.gravity_world_m_s2().norm();
  StabilityWorkspace ws;
  std::size_t first_robot_point = 0;
  for (const EnvironmentContact& e : candidate.profile.environment)
    first_robot_point += e.region_face_m.size();
  // A distribution's share of each robot contact: a press's normal force (its first point's)
  // and a grasp's net force on the object (object frame; its points' forces summed).
  auto robot_shares = [&](const std::vector<Eigen::Vector3d>& forces, std::vector<double>& press_N,
                          std::vector<Eigen::Vector3d>& grasp_object_N) {
    std::size_t index = first_robot_point;
    for (std::size_t c = 0; c < n_robot; ++c) {
      const RobotContact& rc = candidate.profile.robot[c];
      if (rc.kind == RobotContactKind::press && !rc.points_object.empty()) {
        const double fn = forces.at(index).dot(rc.points_object[0].normal.normalized());
        press_N[c] = std::clamp(fn, 0.0, rc.max_normal_force_N);
      }
      if (rc.kind == RobotContactKind::grasp) {
        grasp_object_N[c].setZero();
        for (std::size_t i = 0; i < rc.points_object.size(); ++i)
          grasp_object_N[c] += forces.at(index + i);
      }
      index += rc.points_object.size();
    }
  };
  // h0: the most-interior distribution under gravity alone (max of the smallest generator
  // weight / bound slack). Why this one: it is the same for every operation of a configuration
  // (verify_plan runs them in one simulation, so the press force is continuous between them),
  // and it keeps the largest distance to EVERY face of the gravity-only feasible set at once -
  // the tipping faces (an edge's support weights -> 0) and the press's own bound - where the
  // min-norm distribution (Eq. 2a) sits on the tipping face and the limit beyond it.
  Operation none = operation;
  none.wrench_tool.force_N.setZero();
  none.wrench_tool.torque_Nm.setZero();
  StabilityQuery interior;
  interior.want_interior_forces = true;
  const StabilityResult r0 = check_stability(
      build_stability_problem(candidate.profile, object, g, none), stability, ws, interior);
  if (!r0.stable() || r0.interior_forces.empty()) return out;  // gravity alone not held
  out.gravity_held = true;
  out.gravity_slack_N = r0.interior_slack_N;
  robot_shares(r0.interior_forces, out.gravity_only_N, out.gravity_only_grasp_object_N);
  // h*: the margin LP's optimum (holds margin x the operation).
  StabilityQuery margin_query;
  margin_query.want_margin_forces = true;
  const StabilityProblem unit = build_stability_problem(candidate.profile, object, g, operation);
  const StabilityResult r1 = check_stability(unit, stability, ws, margin_query);
  out.qp_margin = r1.margin;
  if (std::isfinite(r1.margin)) {
    if (r1.margin < 0.0 || r1.margin_forces.empty()) return out;
    out.reference_scale = r1.margin;
    robot_shares(r1.margin_forces, out.reference_N, out.reference_grasp_object_N);
  } else if (r1.margin > 0.0) {
    // Every scale is resisted: the most-interior distribution at the largest scale commanded.
    Operation scaled = operation;
    out.reference_scale = std::max(max_scale, 1.0);
    scaled.wrench_tool.force_N *= out.reference_scale;
    scaled.wrench_tool.torque_Nm *= out.reference_scale;
    const StabilityResult r2 = check_stability(
        build_stability_problem(candidate.profile, object, g, scaled), stability, ws, interior);
    if (!r2.stable() || r2.interior_forces.empty()) return out;
    robot_shares(r2.interior_forces, out.reference_N, out.reference_grasp_object_N);
  } else {
    return out;  // NaN / -infinity: no distribution to follow
  }
  out.ok = true;
  return out;
}

CommandedForces commanded_forces(const Candidate& candidate, bool presses, bool grasps,
                                 const RobustContactForces& base, ForcesAt at) {
  CommandedForces out;
  const std::size_t n = candidate.profile.robot.size();
  if (presses) out.press_N.resize(n);
  if (grasps) out.grasp_world_N.resize(n);
  const auto shared_at = std::make_shared<const ForcesAt>(std::move(at));
  const Eigen::Matrix3d R_wo = candidate.T_world_object.linear();
  for (std::size_t c = 0; c < n; ++c) {
    const RobotContactKind kind = candidate.profile.robot[c].kind;
    if (kind == RobotContactKind::press && presses) {
      out.press_N[c] = [shared_at, p0 = base.gravity_only_N.at(c), c](double t) {
        double sigma = 0.0;
        const RobustContactForces* f = (*shared_at)(t, sigma);
        return f ? f->press_force_N(c, sigma) : p0;
      };
    }
    if (kind == RobotContactKind::grasp && grasps) {
      out.grasp_world_N[c] = [shared_at, f0 = base.gravity_only_grasp_object_N.at(c), c,
                              R_wo](double t) {
        double sigma = 0.0;
        const RobustContactForces* f = (*shared_at)(t, sigma);
        return Eigen::Vector3d(R_wo * (f ? f->grasp_force_object_N(c, sigma) : f0));
      };
    }
  }
  return out;
}

OperationCheckResult check_candidate_operation(const ObjectModel& object,
                                               const EnvironmentModel& environment,
                                               const Candidate& candidate,
                                               const Operation& operation, double scale,
                                               const CandidatePadSettings& pads,
                                               const OperationCheckSettings& check,
                                               const IntegratorSettings& integrator,
                                               const StabilitySettings& stability) {
  if (!(scale >= 0.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("check_candidate_operation: scale must be finite and >= 0, got " +
                                std::to_string(scale));
  }
  CommandedForces commanded;
  bool has_press = false, has_grasp = false;
  for (const RobotContact& rc : candidate.profile.robot) {
    has_press |= rc.kind == RobotContactKind::press;
    has_grasp |= rc.kind == RobotContactKind::grasp;
  }
  // The operation's ramp fraction lambda(t), as check_operation applies it.
  auto ramp_fraction = [check](double t) {
    const double t_up = check.settle_s;
    const double t_hold = t_up + check.ramp_up_s;
    const double t_down = t_hold + check.hold_s;
    const double t_off = t_down + check.ramp_down_s;
    if (t >= t_up && t < t_hold) return (t - t_up) / check.ramp_up_s;
    if (t >= t_hold && t < t_down) return 1.0;
    if (t >= t_down && t < t_off) return 1.0 - (t - t_down) / check.ramp_down_s;
    return 0.0;
  };
  const bool command_presses = pads.press_force == PressForce::robust && has_press;
  const bool command_grasps = pads.grasp_force == GraspForce::robust && has_grasp;
  if ((command_presses || command_grasps) && pads.include_robot_contacts) {
    const RobustContactForces robust =
        robust_contact_forces(object, environment, candidate, operation, scale, stability);
    if (robust.ok) {
      validate_operation_check_settings(check);
      commanded = commanded_forces(candidate, command_presses, command_grasps, robust,
                                   [robust, scale, ramp_fraction](double t, double& sigma) {
                                     sigma = ramp_fraction(t) * scale;
                                     return &robust;
                                   });
    }
  }
  if (pads.press_force == PressForce::planned && has_press && pads.include_robot_contacts) {
    const PlannedPressForces planned =
        planned_press_forces(object, environment, candidate, operation, scale, stability);
    if (planned.ok) {
      validate_operation_check_settings(check);
      commanded.press_N.resize(candidate.profile.robot.size());
      for (std::size_t c = 0; c < candidate.profile.robot.size(); ++c) {
        if (candidate.profile.robot[c].kind != RobotContactKind::press) continue;
        const double f0 = planned.gravity_only_N[c];
        const double f1 = planned.loaded_N[c];
        commanded.press_N[c] = [=](double t) { return f0 + ramp_fraction(t) * (f1 - f0); };
      }
    }
  }
  const PhysicsScene scene =
      physics_scene_from_candidate(object, environment, candidate, pads, commanded.press_N,
                                   commanded.grasp_world_N);
  Wrench wrench;
  wrench.force_N = scale * operation.wrench_tool.force_N;
  wrench.torque_Nm = scale * operation.wrench_tool.torque_Nm;
  return check_operation(scene, operation.T_object_tool, wrench, check, integrator);
}

}  // namespace holdfast
