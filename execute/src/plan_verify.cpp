#include "holdfast/execute/plan_verify.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "holdfast/execute/scene_builders.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/plan/sampler.hpp"

namespace holdfast {
namespace {

std::string str(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

[[noreturn]] void fail_setting(const std::string& field, double value, const std::string& need) {
  throw std::invalid_argument("PlanVerifySettings." + field + " = " + str(value) + ": " + need);
}

[[noreturn]] void fail_plan(const std::string& what) {
  throw std::invalid_argument("verify_plan: plan does not fit the scene: " + what);
}

void add_counts(SimulationCounts& sum, const SimulationCounts& c) {
  sum.rhs_evaluations += c.rhs_evaluations;
  sum.steps += c.steps;
  sum.jacobian_evaluations += c.jacobian_evaluations;
  sum.projections += c.projections;
  sum.wall_time_s += c.wall_time_s;
}

// The plan's points interpolated at time t of a step: joints, grippers and translation
// linearly, the object's orientation by slerp. Clamped to the step's ends.
TrajectoryPoint interpolate(const TrajectoryStep& step, double t) {
  const std::vector<TrajectoryPoint>& p = step.points;
  if (t <= p.front().t_s) return p.front();
  if (t >= p.back().t_s) return p.back();
  std::size_t i = 1;
  while (i + 1 < p.size() && p[i].t_s < t) ++i;
  const TrajectoryPoint& a = p[i - 1];
  const TrajectoryPoint& b = p[i];
  const double span = b.t_s - a.t_s;
  const double s = span > 0.0 ? (t - a.t_s) / span : 1.0;
  TrajectoryPoint out;
  out.t_s = t;
  out.q_left = a.q_left + s * (b.q_left - a.q_left);
  out.q_right = a.q_right + s * (b.q_right - a.q_right);
  out.gripper_left_m = a.gripper_left_m + s * (b.gripper_left_m - a.gripper_left_m);
  out.gripper_right_m = a.gripper_right_m + s * (b.gripper_right_m - a.gripper_right_m);
  const Eigen::Quaterniond qa(a.T_world_object.linear());
  const Eigen::Quaterniond qb(b.T_world_object.linear());
  out.T_world_object = Pose::Identity();
  out.T_world_object.linear() = qa.slerp(s, qb).toRotationMatrix();
  out.T_world_object.translation() =
      a.T_world_object.translation() + s * (b.T_world_object.translation() - a.T_world_object.translation());
  return out;
}

// Calls on_sample for the samples of `sim` at the callback rate; `fill` completes each.
template <class Fill>
void emit_samples(const SimulationResult& sim, double time_offset_s, double rate_hz,
                  double& next_emit_s, const ExecutionCallback& on_sample, Fill&& fill) {
  if (!on_sample) return;
  for (const ObjectSample& s : sim.trajectory) {
    const double t = time_offset_s + s.time_s;
    if (t + 1e-9 < next_emit_s) continue;
    ExecutionSample e;
    e.sim_time_s = t;
    e.T_world_object = s.T_world_object;
    e.linear_velocity_world_mps = s.linear_velocity_world_mps;
    e.angular_velocity_world_radps = s.angular_velocity_world_rad_s;
    fill(s, e);
    on_sample(e);
    next_emit_s = t + 1.0 / rate_hz;
  }
}

// Largest drift / rotation from T_ref over the samples with time in [t0, t1].
void drift_over(const SimulationResult& sim, const Pose& T_ref, double t0, double t1,
                double& drift_m, double& rotation_rad) {
  drift_m = 0.0;
  rotation_rad = 0.0;
  for (const ObjectSample& s : sim.trajectory) {
    if (s.time_s < t0 - 1e-9 || s.time_s > t1 + 1e-9) continue;
    drift_m = std::max(drift_m, (s.T_world_object.translation() - T_ref.translation()).norm());
    rotation_rad = std::max(rotation_rad, rotation_angle_between(T_ref, s.T_world_object));
  }
}

// The planned object path of a slide as a C1 curve, for the carriers of the dragging pads.
// The plan's path is piecewise linear (lerp + slerp between waypoints): its velocity jumps at
// every waypoint, and at the start (from rest) and the end (to rest). Each jump is an impulse
// the pads cannot give through friction (a slip of about dv^2 / (2 a) behind the plan) and a
// restart of CVODE (measured on a 0.10 m press slide: 52,900 right-hand sides with 20 corners,
// 104,000 with 200). So every corner k is rounded over w_k = min(blend_s, the durations of its
// two segments) centred on it: pose = L_in + beta(u) (L_out - L_in), beta the smoothstep,
// L_in / L_out the incoming and outgoing segments' motions extended through the corner
// (rest before the first waypoint and after the last). The velocity is then continuous (for
// rotations exactly when they share an axis, e.g. a slide's turns about the vertical) and the
// curve stays within |dv| w / 8 of the plan's corner; it starts w_0 / 2 before t = 0 and
// reaches the last waypoint w_n / 2 after the end. blend_s = 0: the plan's path as it is.
class SmoothPath {
 public:
  SmoothPath(const TrajectoryStep& step, double blend_s) {
    for (const TrajectoryPoint& p : step.points) {
      if (!t_.empty() && p.t_s - t_.back() <= 1e-9) {  // a repeated time: keep the later pose
        pose_.back() = p.T_world_object;
        continue;
      }
      t_.push_back(p.t_s);
      pose_.push_back(p.T_world_object);
    }
    const std::size_t n = t_.size();
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const Eigen::AngleAxisd turn(pose_[j].linear().transpose() * pose_[j + 1].linear());
      rotation_body_.push_back(turn.angle() * turn.axis());
    }
    auto dt = [&](std::size_t j) { return t_[j + 1] - t_[j]; };  // segment j
    for (std::size_t k = 0; k < n; ++k) {
      double w = blend_s;
      if (k > 0) w = std::min(w, dt(k - 1));
      if (k + 1 < n) w = std::min(w, dt(k));
      width_.push_back(w);
    }
  }

  /// Half the blend of the last corner: how long after the last waypoint the curve gets there.
  [[nodiscard]] double tail_s() const { return 0.5 * width_.back(); }

  [[nodiscard]] Pose operator()(double t) const {
    const auto n = static_cast<long>(t_.size());
    // Segment j: [t_j, t_j+1); -1 before the first waypoint, n - 1 after the last.
    const long j = static_cast<long>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    if (j >= 0 && t - t_[static_cast<std::size_t>(j)] < 0.5 * width_[static_cast<std::size_t>(j)]) {
      return blend(j, t);
    }
    if (j + 1 < n && t_[static_cast<std::size_t>(j + 1)] - t < 0.5 * width_[static_cast<std::size_t>(j + 1)]) {
      return blend(j + 1, t);
    }
    return segment(j, t);
  }

 private:
  // Segment j's motion at time t (extended beyond its ends); j = -1 / n - 1: rest at the ends.
  Pose segment(long j, double t) const {
    const auto n = static_cast<long>(t_.size());
    if (j < 0) return pose_.front();
    if (j >= n - 1) return pose_.back();
    const auto i = static_cast<std::size_t>(j);
    const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
    Pose out = Pose::Identity();
    out.translation() = pose_[i].translation() + s * (pose_[i + 1].translation() - pose_[i].translation());
    const Eigen::Vector3d phi = s * rotation_body_[i];
    const double angle = phi.norm();
    out.linear() = angle > 1e-15 ? Eigen::Matrix3d(pose_[i].linear() * Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix())
                                 : pose_[i].linear();
    return out;
  }

  // The blend around corner k, between segments k - 1 and k.
  Pose blend(long k, double t) const {
    const double w = width_[static_cast<std::size_t>(k)];
    const double u = std::clamp((t - t_[static_cast<std::size_t>(k)] + 0.5 * w) / w, 0.0, 1.0);
    const double beta = u * u * (3.0 - 2.0 * u);
    const Pose a = segment(k - 1, t);
    const Pose b = segment(k, t);
    Pose out = Pose::Identity();
    out.translation() = a.translation() + beta * (b.translation() - a.translation());
    const Eigen::AngleAxisd turn(a.linear().transpose() * b.linear());
    out.linear() = a.linear() * Eigen::AngleAxisd(beta * turn.angle(), turn.axis()).toRotationMatrix();
    return out;
  }

  std::vector<double> t_;
  std::vector<Pose> pose_;
  std::vector<Eigen::Vector3d> rotation_body_;  // segment j: log(R_j^T R_j+1)
  std::vector<double> width_;                   // corner k's blend
};

const ObjectSample& sample_at(const SimulationResult& sim, double t) {
  std::size_t i = 0;
  while (i + 1 < sim.trajectory.size() && sim.trajectory[i].time_s < t - 1e-9) ++i;
  return sim.trajectory[i];
}

// Validates the plan against the scene (sizes and indices), throwing std::invalid_argument.
void check_plan_fits(const Plan& plan, const Scene& scene) {
  const std::size_t n_faces = scene.object.faces().size();
  const std::size_t n_ops = plan.operations.size();
  if (plan.configurations.empty()) fail_plan("expected >= 1 configuration, got 0");
  if (const std::optional<std::string> mismatch = task_mismatch(plan, scene)) fail_plan(*mismatch);
  for (std::size_t c = 0; c < plan.configurations.size(); ++c) {
    const ContactProfile& profile = plan.configurations[c].q.profile;
    for (std::size_t e = 0; e < profile.environment.size(); ++e) {
      const int f = profile.environment[e].object_face;
      if (f < 0 || static_cast<std::size_t>(f) >= n_faces) {
        fail_plan("configurations[" + std::to_string(c) + "].environment[" + std::to_string(e) +
                  "].object_face = " + std::to_string(f) + ", the object has " +
                  std::to_string(n_faces) + " faces");
      }
    }
    for (std::size_t r = 0; r < profile.robot.size(); ++r) {
      if (profile.robot[r].points_object.empty()) {
        fail_plan("configurations[" + std::to_string(c) + "].robot[" + std::to_string(r) +
                  "]: expected >= 1 point contact, got 0");
      }
    }
  }
  for (std::size_t j = 0; j < plan.segments.size(); ++j) {
    const PlanSegment& s = plan.segments[j];
    const std::string at = "segments[" + std::to_string(j) + "]";
    if (s.configuration < 0 || static_cast<std::size_t>(s.configuration) >= plan.configurations.size()) {
      fail_plan(at + ".configuration = " + std::to_string(s.configuration) + ", expected < " +
                std::to_string(plan.configurations.size()));
    }
    if (s.first_operation < 0 || s.last_operation < s.first_operation ||
        static_cast<std::size_t>(s.last_operation) >= n_ops) {
      fail_plan(at + ": operations " + std::to_string(s.first_operation) + ".." +
                std::to_string(s.last_operation) + " outside the plan's " + std::to_string(n_ops));
    }
    const std::size_t n = static_cast<std::size_t>(s.last_operation - s.first_operation + 1);
    if (!s.margins.empty() && s.margins.size() != n) {
      fail_plan(at + ".margins: expected " + std::to_string(n) + " entries, got " +
                std::to_string(s.margins.size()));
    }
  }
  for (std::size_t j = 0; j < plan.trajectories.size(); ++j) {
    const Trajectory& tr = plan.trajectories[j];
    const std::string at = "trajectories[" + std::to_string(j) + "]";
    const auto n_conf = static_cast<int>(plan.configurations.size());
    if (tr.from < 0 || tr.from >= n_conf || tr.to < 0 || tr.to >= n_conf) {
      fail_plan(at + ": from " + std::to_string(tr.from) + " to " + std::to_string(tr.to) +
                " outside the " + std::to_string(n_conf) + " configurations");
    }
    for (std::size_t k = 0; k < tr.steps.size(); ++k) {
      const TrajectoryStep& st = tr.steps[k];
      if (st.points.size() < 2) {
        fail_plan(at + ".steps[" + std::to_string(k) + "].points: expected >= 2, got " +
                  std::to_string(st.points.size()));
      }
    }
  }
}

// The message of an unstable verdict: the integrator's failure, or how far the object moved
// (drift in mm, rotation in deg) followed by `detail` (and where a lost object was given up).
void describe_instability(const SimulationResult& sim, double drift_m, double rotation_rad,
                          const std::string& detail, std::string& message) {
  if (sim.status == SimulationStatus::IntegratorFailed) {
    message = "integrator failed: " + sim.message;
    return;
  }
  std::ostringstream m;
  m << "drift " << 1e3 * drift_m << " mm, rotation " << rotation_rad * 180.0 / M_PI << " deg"
    << detail;
  if (sim.status == SimulationStatus::Stopped) {
    m << "; object lost at t = " << sim.final_sample().time_s
      << " s (beyond lost_drift_m / lost_rotation_rad), not simulated further";
  }
  message = m.str();
}

// The stop condition of PlanVerifySettings::lost_drift_m: the object farther than the limits
// from T_expected(sample), where it should be at that sample (called on the samples in time
// order). Empty when off.
StopCondition lost_object(const PlanVerifySettings& s,
                          std::function<Pose(const ObjectSample&)> T_expected) {
  if (!(s.lost_drift_m > 0.0)) return {};
  return [lost_m = s.lost_drift_m, lost_rad = s.lost_rotation_rad,
          T_expected = std::move(T_expected)](const ObjectSample& sample) {
    const Pose T = T_expected(sample);
    return (sample.T_world_object.translation() - T.translation()).norm() > lost_m ||
           rotation_angle_between(T, sample.T_world_object) > lost_rad;
  };
}

}  // namespace

const RobotContact* robot_contact_of(const std::vector<RobotContact>& contacts, Arm arm) {
  for (const RobotContact& c : contacts) {
    if (c.arm == arm) return &c;
  }
  return nullptr;
}

// The contact grasp / press step k of `trajectory` makes: the one the next step holds with that
// arm (a change may make contacts on its way, e.g. the press of a slide, that the target
// configuration does not have), else the target configuration's.
const RobotContact* contact_made(const Trajectory& trajectory, std::size_t k,
                                 const ContactProfile& target) {
  const Arm arm = trajectory.steps[k].arm;
  if (k + 1 < trajectory.steps.size()) {
    if (const RobotContact* next = robot_contact_of(trajectory.steps[k + 1].holding, arm)) return next;
  }
  return robot_contact_of(target.robot, arm);
}

void validate(const PlanVerifySettings& s) {
  validate_operation_check_settings(s.operation);
  validate_integrator_settings(s.integrator, ContactSettings{});
  validate_candidate_pad_settings(s.pads);
  if (!(s.force_scale >= 0.0) || !std::isfinite(s.force_scale)) {
    fail_setting("force_scale", s.force_scale, "must be finite and >= 0");
  }
  if (!(s.motion_drift_tolerance_m > 0.0)) {
    fail_setting("motion_drift_tolerance_m", s.motion_drift_tolerance_m, "must be > 0");
  }
  if (!(s.motion_rotation_tolerance_rad > 0.0)) {
    fail_setting("motion_rotation_tolerance_rad", s.motion_rotation_tolerance_rad, "must be > 0");
  }
  if (!(s.state_rate_hz > 0.0) || !std::isfinite(s.state_rate_hz)) {
    fail_setting("state_rate_hz", s.state_rate_hz, "must be finite and > 0");
  }
  if (!(s.motion_settle_s > 0.0)) fail_setting("motion_settle_s", s.motion_settle_s, "must be > 0");
  if (!(s.contact_change_s > 0.0)) fail_setting("contact_change_s", s.contact_change_s, "must be > 0");
  if (!(s.release_backoff_m >= 0.0)) fail_setting("release_backoff_m", s.release_backoff_m, "must be >= 0");
  if (!(s.max_motion_s >= 0.0)) fail_setting("max_motion_s", s.max_motion_s, "must be >= 0");
  if (s.lost_drift_m != 0.0 && !(s.lost_drift_m >= s.motion_drift_tolerance_m)) {
    fail_setting("lost_drift_m", s.lost_drift_m, "must be 0 (off) or >= motion_drift_tolerance_m");
  }
  if (s.lost_drift_m != 0.0 && !(s.lost_rotation_rad >= s.motion_rotation_tolerance_rad)) {
    fail_setting("lost_rotation_rad", s.lost_rotation_rad, "must be >= motion_rotation_tolerance_rad");
  }
  if (!(s.slide_blend_s >= 0.0) || s.slide_blend_s > 2.0 * s.motion_settle_s) {
    fail_setting("slide_blend_s", s.slide_blend_s,
                 "must be in [0, 2 x motion_settle_s = " + str(2.0 * s.motion_settle_s) + "]");
  }
}

const char* to_string(ExecutionVerdict verdict) {
  switch (verdict) {
    case ExecutionVerdict::pending: return "pending";
    case ExecutionVerdict::stable: return "stable";
    case ExecutionVerdict::unstable: return "unstable";
  }
  return "unknown";
}

bool PlanVerifyReport::all_stable() const {
  for (const OperationVerdict& o : operations) {
    if (!o.stable) return false;
  }
  for (const MotionVerdict& m : motions) {
    if (!m.stable) return false;
  }
  return true;
}

namespace {

// Everything verify_plan shares between its phases.
struct Run {
  const Plan& plan;
  const Scene& scene;
  const PlanVerifySettings& settings;
  const ExecutionCallback& on_sample;
  PlanVerifyReport report;
  double time_offset_s = 0.0;  // simulated time of the whole check so far
  double next_emit_s = 0.0;

  IntegratorSettings integrator() const {
    IntegratorSettings i = settings.integrator;
    i.output_interval_s = std::min(i.output_interval_s, 1.0 / settings.state_rate_hz);
    return i;
  }

  void finish(const SimulationResult& sim, double duration_s) {
    add_counts(report.counts, sim.counts);
    report.simulated_s += duration_s;
    time_offset_s += duration_s;
  }

  // Settle + every operation of one segment in one simulation.
  void verify_segment(const PlanSegment& segment) {
    const PlannedConfiguration& config = plan.configurations[static_cast<std::size_t>(segment.configuration)];
    const Candidate& cand = config.q;
    const OperationCheckSettings& op = settings.operation;
    const double window = op.ramp_up_s + op.hold_s + op.ramp_down_s + op.after_s;
    struct Window {
      double t_up, t_hold, t_down, t_off, t_end;
    };
    std::vector<Window> windows;
    double t = op.settle_s;
    for (int k = segment.first_operation; k <= segment.last_operation; ++k) {
      windows.push_back({t, t + op.ramp_up_s, t + op.ramp_up_s + op.hold_s,
                         t + op.ramp_up_s + op.hold_s + op.ramp_down_s, t + window});
      t += window;
    }
    // Presses and grasps: the QP-derived commanded forces of PressForce::robust and
    // GraspForce::robust (candidate_check.hpp), per operation window along its ramp, h0's
    // between windows (h0 does not depend on the operation, so the force is continuous); a
    // press's limit / a position-held grasp when the QP gives no such force.
    const CommandedForces commanded = robust_schedule(cand, segment, [&](std::size_t j) {
      const Window& w = windows[j];
      return std::array<double, 4>{w.t_up, w.t_hold, w.t_down, w.t_off};
    });
    PhysicsScene physics = physics_scene_from_candidate(scene.object, scene.environment, cand,
                                                        settings.pads, commanded.press_N,
                                                        commanded.grasp_world_N);
    t = op.settle_s;
    for (int k = segment.first_operation; k <= segment.last_operation; ++k) {
      const Operation& operation = plan.operations[static_cast<std::size_t>(k)];
      const Window w = windows[static_cast<std::size_t>(k - segment.first_operation)];
      Wrench scaled;
      scaled.force_N = settings.force_scale * operation.wrench_tool.force_N;
      scaled.torque_Nm = settings.force_scale * operation.wrench_tool.torque_Nm;
      ExternalLoad load;
      load.name = operation.label;
      load.T_object_tool = operation.T_object_tool;
      const double ramp_up = op.ramp_up_s, ramp_down = op.ramp_down_s;
      load.wrench_tool = [w, scaled, ramp_up, ramp_down](double time) {
        double s = 0.0;  // the ramp / hold / ramp-down profile of operation_check.cpp
        if (time >= w.t_up && time < w.t_hold) s = (time - w.t_up) / ramp_up;
        else if (time >= w.t_hold && time < w.t_down) s = 1.0;
        else if (time >= w.t_down && time < w.t_off) s = 1.0 - (time - w.t_down) / ramp_down;
        Wrench out;
        out.force_N = s * scaled.force_N;
        out.torque_Nm = s * scaled.torque_Nm;
        return out;
      };
      physics.loads.push_back(std::move(load));
      t += window;
    }
    const double duration = t;
    IntegratorSettings integ = integrator();
    if (op.settle_s > 0.0) {  // a sample exactly at the end of settling (a window's start pose
      // is the first sample at or after it: within one output interval, the ramp barely begun)
      const double n = std::max(1.0, std::round(op.settle_s / integ.output_interval_s));
      integ.output_interval_s = op.settle_s / n;
    }
    // Lost under an operation: measured from the pose at the start of its window (the planned
    // pose while settling), so drifts within tolerance do not add up to a loss.
    struct WindowStart {
      std::size_t window = 0;
      Pose T = Pose::Identity();
    };
    const auto start = std::make_shared<WindowStart>(WindowStart{0, cand.T_world_object});
    const SimulationResult sim = simulate(
        physics, integ, duration,
        lost_object(settings, [start, &windows](const ObjectSample& s) {
          while (start->window < windows.size() && s.time_s >= windows[start->window].t_up - 1e-9) {
            start->T = s.T_world_object;
            ++start->window;
          }
          return start->T;
        }));
    const double simulated_to_s = sim.final_sample().time_s;  // duration unless lost or failed
    const Pose T_settled = sample_at(sim, op.settle_s).T_world_object;
    std::vector<OperationVerdict> verdicts;
    for (std::size_t j = 0; j < windows.size(); ++j) {
      OperationVerdict v;
      v.configuration = segment.configuration;
      v.operation = segment.first_operation + static_cast<int>(j);
      v.planned_margin = j < segment.margins.size() ? segment.margins[j] : std::nan("");
      // Each operation's own drift: from the pose at the start of its ramp (the first one's is
      // the settled pose); the segment's accumulated drift is in the samples.
      const Pose T_start = j == 0 ? T_settled : sample_at(sim, windows[j].t_up).T_world_object;
      drift_over(sim, T_start, windows[j].t_up, windows[j].t_end, v.drift_m, v.rotation_rad);
      const ObjectSample& last = sample_at(sim, windows[j].t_end);
      const bool reached = last.time_s >= windows[j].t_end - 1e-9;
      v.final_speed_mps = last.linear_velocity_world_mps.norm();
      // An operation whose window the simulation got through is judged on it, even when the
      // simulation failed later in the segment (measured: a board flipped by operation 7 made
      // CVODE give up there, which had marked operation 6's 0.02 mm "unstable").
      v.stable = reached && v.drift_m <= op.drift_tolerance_m &&
                 v.rotation_rad <= op.rotation_tolerance_rad &&
                 v.final_speed_mps <= op.speed_tolerance_mps;
      if (!v.stable && !reached && sim.status == SimulationStatus::Stopped &&
          sim.final_sample().time_s < windows[j].t_up) {
        std::ostringstream m;
        m << "not reached: the object was lost at t = " << sim.final_sample().time_s << " s, "
          << (sim.final_sample().time_s < windows[0].t_up ? "while settling"
                                                          : "under an earlier operation of this configuration");
        v.message = m.str();
      } else if (!v.stable) {
        std::ostringstream speed;
        speed << ", final speed " << v.final_speed_mps << " m/s";
        describe_instability(sim, v.drift_m, v.rotation_rad, speed.str(), v.message);
      }
      verdicts.push_back(v);
    }
    emit_samples(sim, time_offset_s, settings.state_rate_hz, next_emit_s, on_sample,
                 [&](const ObjectSample& s, ExecutionSample& e) {
                   e.q_left = cand.q_left;
                   e.q_right = cand.q_right;
                   e.gripper_left_m = cand.gripper_left_m;
                   e.gripper_right_m = cand.gripper_right_m;
                   e.configuration = segment.configuration;
                   e.drift_m = (s.T_world_object.translation() - T_settled.translation()).norm();
                   e.drift_rad = rotation_angle_between(T_settled, s.T_world_object);
                   for (std::size_t j = 0; j < windows.size(); ++j) {
                     if (s.time_s >= windows[j].t_up - 1e-9 && s.time_s <= windows[j].t_end + 1e-9) {
                       e.operation = verdicts[j].operation;
                       // (decided at its window's end, or where the simulation ended)
                       e.verdict = s.time_s >= std::min(windows[j].t_end, simulated_to_s) - 1e-9
                                       ? (verdicts[j].stable ? ExecutionVerdict::stable
                                                             : ExecutionVerdict::unstable)
                                       : ExecutionVerdict::pending;
                     }
                   }
                 });
    finish(sim, simulated_to_s);
    for (OperationVerdict& v : verdicts) report.operations.push_back(std::move(v));
  }

  // The commanded forces of physics_scene_from_candidate over a segment (empty: the defaults,
  // a press's limit, a position-held grasp). window_times(j) = {t_up, t_hold, t_down, t_off} of
  // the segment's j-th operation.
  CommandedForces robust_schedule(
      const Candidate& cand, const PlanSegment& segment,
      const std::function<std::array<double, 4>(std::size_t)>& window_times) const {
    CommandedForces out;
    bool has_press = false, has_grasp = false;
    for (const RobotContact& rc : cand.profile.robot) {
      has_press |= rc.kind == RobotContactKind::press;
      has_grasp |= rc.kind == RobotContactKind::grasp;
    }
    const bool presses = settings.pads.press_force == PressForce::robust && has_press;
    const bool grasps = settings.pads.grasp_force == GraspForce::robust && has_grasp;
    if (!(presses || grasps) || !settings.pads.include_robot_contacts ||
        segment.last_operation < segment.first_operation)
      return out;
    struct Entry {
      std::array<double, 4> times;
      RobustContactForces forces;
    };
    std::vector<Entry> entries;
    for (int k = segment.first_operation; k <= segment.last_operation; ++k) {
      const std::size_t j = static_cast<std::size_t>(k - segment.first_operation);
      entries.push_back({window_times(j),
                         robust_contact_forces(scene.object, scene.environment, cand,
                                               plan.operations[static_cast<std::size_t>(k)],
                                               settings.force_scale, scene.settings.stability)});
    }
    // h0 (gravity only) is the same for every operation; take it from any that has it.
    const RobustContactForces* base = nullptr;
    for (const Entry& e : entries) {
      if (e.forces.gravity_held) {
        base = &e.forces;
        break;
      }
    }
    if (base == nullptr) return out;  // gravity alone is not held: keep the defaults
    const RobustContactForces h0 = *base;  // its gravity-only shares
    const double scale = settings.force_scale;
    // The forces of the window that holds `time` and the scale along its ramp; nullptr (h0's)
    // between windows and in a window without forces.
    return commanded_forces(
        cand, presses, grasps, h0,
        [entries = std::move(entries), scale](double time,
                                              double& sigma) -> const RobustContactForces* {
          for (const Entry& e : entries) {
            const auto& w = e.times;
            if (time < w[0] || time >= w[3]) continue;
            double lambda = 1.0;  // the ramp / hold / ramp-down profile
            if (time < w[1]) lambda = (time - w[0]) / (w[1] - w[0]);
            else if (time >= w[2]) lambda = 1.0 - (time - w[2]) / (w[3] - w[2]);
            sigma = lambda * scale;
            return e.forces.ok ? &e.forces : nullptr;
          }
          return nullptr;
        });
  }

  // A transfer whose object touches a support at every waypoint: a slide, not a lift.
  bool slides_on_support(const TrajectoryStep& step) const {
    constexpr double kTouch_m = 1e-4, kAngle_rad = 1e-3;
    for (const TrajectoryPoint& point : step.points) {
      if (environment_contacts_at(scene.object, scene.environment, point.T_world_object, kTouch_m,
                                  kAngle_rad)
              .empty()) {
        return false;
      }
    }
    return !step.points.empty();
  }

  // A slide (see the header): the object on the environment supports, the dragging contact's
  // pads on carriers that follow the planned tip path T_world_pad(t) = T_world_object_plan(t)
  // T_object_pad. Judged on the object's pose relative to the planned one at the end.
  void verify_slide(const TrajectoryStep& step, MotionVerdict& v) {
    const double full_s = step_duration_s(step);
    double step_s = full_s;
    if (settings.max_motion_s > 0.0) step_s = std::min(step_s, settings.max_motion_s);
    const double settle = settings.motion_settle_s;
    const auto path = std::make_shared<const SmoothPath>(step, settings.slide_blend_s);
    // The whole step: until the carriers have reached the last waypoint (the blend's tail).
    const double end_s = step_s < full_s ? step_s : full_s + path->tail_s();
    const double duration = settle + std::max(end_s, settings.contact_change_s);
    const Pose T_world_object0 = step.points.front().T_world_object;
    Candidate cand;
    cand.T_world_object = T_world_object0;
    cand.profile.robot = step.holding;  // the dragging contact (a grasp or a press), at its limit
    PhysicsScene physics =
        physics_scene_from_candidate(scene.object, scene.environment, cand, settings.pads);
    // D(t) = T_world_object_plan(t) T_world_object_plan(0)^-1 (the plan's path, its corners
    // rounded: SmoothPath): every pad's carrier (its pose at t = 0 is where
    // physics_scene_from_candidate put it on the planned object pose).
    const Pose T0_inv = T_world_object0.inverse();
    auto path_time = [settle, step_s](double time) { return std::clamp(time - settle, 0.0, step_s); };
    const std::function<Pose(double)> D = [path, T0_inv, settle](double time) {
      return Pose((*path)(time - settle) * T0_inv);
    };
    for (PhysicsFingerPad& pad : physics.pads) {
      pad.carrier_motion_world = D;
      pad.touches_supports = true;  // a press that loses the object lands on the table
    }
    IntegratorSettings integ = integrator();
    const double n = std::max(1.0, std::round(settle / integ.output_interval_s));
    integ.output_interval_s = settle / n;
    const SimulationResult sim =
        simulate(physics, integ, duration, lost_object(settings, [&step, path_time](const ObjectSample& s) {
                   return interpolate(step, path_time(s.time_s)).T_world_object;
                 }));
    const double simulated_to_s = sim.final_sample().time_s;  // duration unless lost or failed
    const Pose T_settled = sample_at(sim, settle).T_world_object;
    // Deviation from the planned pose: where the planned motion (the plan's own path, not the
    // rounded one) takes the settled object.
    auto deviation = [&](const ObjectSample& s, double& m, double& rad) {
      const Pose T_expected =
          interpolate(step, path_time(s.time_s)).T_world_object * T0_inv * T_settled;
      m = (s.T_world_object.translation() - T_expected.translation()).norm();
      rad = rotation_angle_between(T_expected, s.T_world_object);
    };
    for (const ObjectSample& s : sim.trajectory) {
      if (s.time_s < settle - 1e-9) continue;
      double m = 0.0, rad = 0.0;
      deviation(s, m, rad);
      v.max_drift_m = std::max(v.max_drift_m, m);
      v.max_rotation_rad = std::max(v.max_rotation_rad, rad);
    }
    deviation(sim.final_sample(), v.drift_m, v.rotation_rad);
    const bool completed = sim.status == SimulationStatus::Completed;
    v.slide = true;
    v.stable = completed && simulated_to_s >= duration - 1e-9 &&
               v.drift_m <= settings.motion_drift_tolerance_m &&
               v.rotation_rad <= settings.motion_rotation_tolerance_rad;
    if (!v.stable) {
      std::ostringstream detail;
      detail << " from the planned pose "
             << (sim.status == SimulationStatus::Stopped ? "there" : "at the end of the slide")
             << " (largest along it "
             << 1e3 * v.max_drift_m << " mm, " << v.max_rotation_rad * 180.0 / M_PI << " deg)";
      describe_instability(sim, v.drift_m, v.rotation_rad, detail.str(), v.message);
    }
    emit_samples(sim, time_offset_s, settings.state_rate_hz, next_emit_s, on_sample,
                 [&](const ObjectSample& s, ExecutionSample& e) {
                   const TrajectoryPoint p = interpolate(step, path_time(s.time_s));
                   e.q_left = p.q_left;
                   e.q_right = p.q_right;
                   e.gripper_left_m = p.gripper_left_m;
                   e.gripper_right_m = p.gripper_right_m;
                   deviation(s, e.drift_m, e.drift_rad);
                   e.verdict = s.time_s >= simulated_to_s - 1e-9
                                   ? (v.stable ? ExecutionVerdict::stable : ExecutionVerdict::unstable)
                                   : ExecutionVerdict::pending;
                 });
    v.simulated_s = simulated_to_s;
    v.counts = sim.counts;
    finish(sim, simulated_to_s);
    report.motions.push_back(std::move(v));
  }

  // The force each robot contact of `cand` (the object at rest on its supports) pushes with in
  // a motion step other than a transfer: a press (PressForce::robust) its share of h0, the
  // most-interior distribution of Eq. 2 under gravity for these contacts (robust_contact_forces,
  // as between operations: at its limit a press on an overhang tips an object a lighter push
  // holds); a grasp, a press under the other press_force settings, or contacts that do not hold
  // the object under gravity: force_fraction x the limit.
  std::vector<double> step_contact_forces(Candidate cand) const {
    std::vector<double> force_N;
    bool press = false;
    for (const RobotContact& c : cand.profile.robot) {
      force_N.push_back(settings.pads.force_fraction * c.max_normal_force_N);
      press |= c.kind == RobotContactKind::press;
    }
    if (!press || settings.pads.press_force != PressForce::robust) return force_N;
    cand.profile.environment =
        environment_contacts_at(scene.object, scene.environment, cand.T_world_object);
    cand.profile.gravity_dir_object = cand.T_world_object.linear().transpose() *
                                      scene.environment.gravity_world_m_s2().normalized();
    const RobustContactForces h = robust_contact_forces(scene.object, scene.environment, cand,
                                                        Operation{}, 1.0, scene.settings.stability);
    if (!h.gravity_held) return force_N;
    for (std::size_t c = 0; c < force_N.size(); ++c) {
      if (cand.profile.robot[c].kind == RobotContactKind::press) force_N[c] = h.gravity_only_N[c];
    }
    return force_N;
  }

  // One motion step with the robot contacts `before` (and `after` at its end).
  void verify_step(int trajectory, int step_index, const TrajectoryStep& step,
                   const std::vector<RobotContact>& before, const std::vector<RobotContact>& after) {
    MotionVerdict v;
    v.trajectory = trajectory;
    v.step = step_index;
    v.kind = step.kind;
    v.arm = step.arm;
    if (step.kind == StepKind::transfer && slides_on_support(step)) {
      verify_slide(step, v);
      return;
    }
    double step_s = step_duration_s(step);
    if (settings.max_motion_s > 0.0) step_s = std::min(step_s, settings.max_motion_s);
    step_s = std::max(step_s, settings.contact_change_s);
    const double settle = settings.motion_settle_s;
    const double duration = settle + step_s;
    const Pose T_world_object0 = step.points.front().T_world_object;
    const double change = settings.contact_change_s;

    Candidate cand;
    cand.T_world_object = T_world_object0;
    PhysicsScene physics;
    std::function<Pose(double)> T_world_frame;  // the simulation frame in the world, of sim time
    if (step.kind == StepKind::transfer) {
      // In the carrying gripper's frame: the grasp (its pads fixed), no environment, the
      // effective gravity m R_world_C^T (g - a_com) (see the header).
      cand.profile.robot = step.holding;
      EnvironmentModel nothing{std::vector<Structure>{}};
      physics = physics_scene_from_candidate(scene.object, nothing, cand, settings.pads);
      const ResolvedContact rc = resolve_contact(physics);  // sized for the true weight
      physics.contact.stiffness_N_per_m3 = rc.stiffness_N_per_m3;
      physics.contact.dissipation_s_per_m = rc.dissipation_s_per_m;
      const Eigen::Vector3d g_world = scene.environment.gravity_world_m_s2();
      physics.gravity_world_mps2 = Eigen::Vector3d::Zero();
      const double mass = scene.object.mass_kg();
      const Eigen::Vector3d com = scene.object.com_object_m();
      const Pose T0_inv = T_world_object0.inverse();
      auto path_time = [settle, step_s](double time) { return std::clamp(time - settle, 0.0, step_s); };
      T_world_frame = [&step, T0_inv, path_time](double time) {
        return Pose(interpolate(step, path_time(time)).T_world_object * T0_inv);
      };
      ExternalLoad weight;
      weight.name = "effective gravity";
      weight.T_object_tool = Pose::Identity();
      weight.T_object_tool.translation() = com;
      weight.world_axes = true;
      weight.wrench_tool = [&step, T0_inv, path_time, g_world, mass, com, step_s](double time) {
        const double tp = path_time(time);
        const double h = 0.02;
        auto com_at = [&](double x) {
          return Eigen::Vector3d(interpolate(step, std::clamp(x, 0.0, step_s)).T_world_object * com);
        };
        Eigen::Vector3d a = Eigen::Vector3d::Zero();
        if (tp > 0.0 && tp < step_s) a = (com_at(tp + h) - 2.0 * com_at(tp) + com_at(tp - h)) / (h * h);
        const Pose T_wc = interpolate(step, tp).T_world_object * T0_inv;
        Wrench w;
        w.force_N = mass * (T_wc.linear().transpose() * (g_world - a));
        return w;
      };
      physics.loads.push_back(std::move(weight));
    } else {
      // On the environment with the contacts it has; a closing contact ramps in at the end, an
      // opening one ramps out at the start.
      std::vector<RobotContact> all = before;
      const RobotContact* closing = nullptr;
      const RobotContact* opening = nullptr;
      if (step.kind == StepKind::grasp || step.kind == StepKind::press) {
        closing = robot_contact_of(after, step.arm);
        if (robot_contact_of(before, step.arm) != nullptr) closing = nullptr;
      } else if (step.kind == StepKind::release) {
        opening = robot_contact_of(before, step.arm);
      }
      if (closing != nullptr) all.push_back(*closing);
      cand.profile.robot = all;
      const std::vector<double> force_N = step_contact_forces(cand);
      std::vector<std::function<double(double)>> forces(all.size());
      const double t_close = duration - change;
      for (std::size_t c = 0; c < all.size(); ++c) {
        const double F = force_N[c];
        const bool is_closing = closing != nullptr && c + 1 == all.size();
        const bool is_opening = opening != nullptr && all[c].arm == step.arm;
        if (is_closing) {
          forces[c] = [F, t_close, change](double time) {
            return F * std::clamp((time - t_close) / change, 0.0, 1.0);
          };
        } else if (is_opening) {
          forces[c] = [F, settle, change](double time) {
            return F * (1.0 - std::clamp((time - settle) / change, 0.0, 1.0));
          };
        } else if (all[c].kind == RobotContactKind::press) {
          forces[c] = [F](double) { return F; };
        }
      }
      physics = physics_scene_from_candidate(scene.object, scene.environment, cand, settings.pads, forces);
      // Pads of a closing grasp follow the squeeze in to its equilibrium penetration; pads of an
      // opening contact back off.
      const ResolvedContact rc = resolve_contact(physics);
      std::size_t pad = 0;
      for (std::size_t c = 0; c < all.size(); ++c) {
        const double F = force_N[c];
        const bool is_closing = closing != nullptr && c + 1 == all.size();
        const bool is_opening = opening != nullptr && all[c].arm == step.arm;
        for (const PadFootprint& foot : pad_footprints(all[c], settings.pads.pad_face_m)) {
          PhysicsFingerPad& p = physics.pads.at(pad++);
          // (the pad's own contact stiffness when sized for its force limit, candidate_check.hpp)
          const double k = p.contact_stiffness_N_per_m3 > 0.0 ? p.contact_stiffness_N_per_m3
                                                              : rc.stiffness_N_per_m3;
          const double depth = F / (k * foot.size_x_m * foot.size_y_m);
          if (is_closing) {
            p.position_m = [depth, t_close, change](double time) {
              return depth * std::clamp((time - t_close) / change, 0.0, 1.0);
            };
          } else if (is_opening) {
            const double back = settings.release_backoff_m;
            p.kp_N_per_m = settings.pads.grasp_kp_N_per_m;
            p.kd_N_s_per_m = settings.pads.grasp_kd_N_s_per_m;
            p.position_m = [back, depth, settle, change](double time) {
              const double s = std::clamp((time - settle) / change, 0.0, 1.0);
              return -s * (back + depth);
            };
          }
        }
      }
      T_world_frame = [](double) { return Pose(Pose::Identity()); };
    }
    IntegratorSettings integ = integrator();
    const double n = std::max(1.0, std::round(settle / integ.output_interval_s));
    integ.output_interval_s = settle / n;
    // (the object should stay where it started: on its supports, or in the carrying gripper's
    // frame for a transfer)
    const SimulationResult sim = simulate(
        physics, integ, duration,
        lost_object(settings, [T_world_object0](const ObjectSample&) { return T_world_object0; }));
    const double simulated_to_s = sim.final_sample().time_s;  // duration unless lost or failed
    const Pose T_settled = sample_at(sim, settle).T_world_object;
    drift_over(sim, T_settled, settle, duration, v.drift_m, v.rotation_rad);
    v.max_drift_m = v.drift_m;  // already the largest over the step
    v.max_rotation_rad = v.rotation_rad;
    const bool completed = sim.status == SimulationStatus::Completed;
    v.stable = completed && simulated_to_s >= duration - 1e-9 &&
               v.drift_m <= settings.motion_drift_tolerance_m &&
               v.rotation_rad <= settings.motion_rotation_tolerance_rad;
    if (!v.stable) {
      describe_instability(sim, v.drift_m, v.rotation_rad,
                           step.kind == StepKind::transfer ? " relative to the gripper" : "",
                           v.message);
    }
    emit_samples(sim, time_offset_s, settings.state_rate_hz, next_emit_s, on_sample,
                 [&](const ObjectSample& s, ExecutionSample& e) {
                   const TrajectoryPoint p = interpolate(step, std::max(0.0, s.time_s - settle));
                   e.q_left = p.q_left;
                   e.q_right = p.q_right;
                   e.gripper_left_m = p.gripper_left_m;
                   e.gripper_right_m = p.gripper_right_m;
                   const Pose T_wf = T_world_frame(s.time_s);
                   e.T_world_object = T_wf * s.T_world_object;
                   e.linear_velocity_world_mps = T_wf.linear() * s.linear_velocity_world_mps;
                   e.angular_velocity_world_radps = T_wf.linear() * s.angular_velocity_world_rad_s;
                   e.drift_m = (s.T_world_object.translation() - T_settled.translation()).norm();
                   e.drift_rad = rotation_angle_between(T_settled, s.T_world_object);
                   e.verdict = s.time_s >= simulated_to_s - 1e-9
                                   ? (v.stable ? ExecutionVerdict::stable : ExecutionVerdict::unstable)
                                   : ExecutionVerdict::pending;
                 });
    v.simulated_s = simulated_to_s;
    v.counts = sim.counts;
    finish(sim, simulated_to_s);
    report.motions.push_back(std::move(v));
  }

  void verify_trajectory(int index, const Trajectory& trajectory) {
    std::vector<RobotContact> current =
        plan.configurations[static_cast<std::size_t>(trajectory.from)].q.profile.robot;
    const ContactProfile& target = plan.configurations[static_cast<std::size_t>(trajectory.to)].q.profile;
    for (std::size_t k = 0; k < trajectory.steps.size(); ++k) {
      const TrajectoryStep& step = trajectory.steps[k];
      // The contacts the object has during the step: the plan's `holding` (what keeps touching).
      std::vector<RobotContact> before = step.holding;
      if (step.kind == StepKind::release) {
        const RobotContact* released = robot_contact_of(current, step.arm);
        if (released != nullptr && robot_contact_of(before, step.arm) == nullptr) before.push_back(*released);
      }
      std::vector<RobotContact> after = step.holding;
      const RobotContact* made = step.kind == StepKind::grasp || step.kind == StepKind::press
                                     ? contact_made(trajectory, k, target)
                                     : nullptr;
      if (made != nullptr) after.push_back(*made);
      verify_step(index, static_cast<int>(k), step, before, after);
      // Follow the contacts through the steps.
      if (step.kind == StepKind::release) {
        current.erase(std::remove_if(current.begin(), current.end(),
                                     [&](const RobotContact& c) { return c.arm == step.arm; }),
                      current.end());
      } else if (made != nullptr) {
        current.push_back(*made);
      }
    }
  }
};

}  // namespace

PlanVerifyReport verify_plan(const Plan& plan, const Scene& scene, const RobotModel& /*robot*/,
                             const PlanVerifySettings& settings, const ExecutionCallback& on_sample) {
  validate(settings);
  check_plan_fits(plan, scene);
  const auto wall_start = std::chrono::steady_clock::now();
  Run run{plan, scene, settings, on_sample, {}};
  // The plan in the order the robot executes it: configuration j's operations, then the move to
  // j + 1 (trajectories[j] goes from j to j + 1).
  std::vector<std::vector<const PlanSegment*>> by_configuration(plan.configurations.size());
  for (const PlanSegment& s : plan.segments) by_configuration[static_cast<std::size_t>(s.configuration)].push_back(&s);
  std::vector<std::vector<int>> trajectories_from(plan.configurations.size());
  for (std::size_t j = 0; j < plan.trajectories.size(); ++j) {
    trajectories_from[static_cast<std::size_t>(plan.trajectories[j].from)].push_back(static_cast<int>(j));
  }
  for (std::size_t c = 0; c < plan.configurations.size(); ++c) {
    for (const PlanSegment* s : by_configuration[c]) run.verify_segment(*s);
    if (!settings.replay_trajectories) continue;
    for (int j : trajectories_from[c]) run.verify_trajectory(j, plan.trajectories[static_cast<std::size_t>(j)]);
  }
  run.report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return std::move(run.report);
}

}  // namespace holdfast
