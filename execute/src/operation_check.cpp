#include "holdfast/execute/operation_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace holdfast {

void validate_operation_check_settings(const OperationCheckSettings& s) {
  auto fail = [](const char* field, double value, const char* expected) {
    std::ostringstream out;
    out << "operation check settings: " << field << " = " << value << ": " << expected;
    throw std::invalid_argument(out.str());
  };
  if (!(s.settle_s >= 0.0)) fail("settle_s", s.settle_s, "must be >= 0");
  if (!(s.ramp_up_s >= 0.0)) fail("ramp_up_s", s.ramp_up_s, "must be >= 0");
  if (!(s.hold_s > 0.0)) fail("hold_s", s.hold_s, "must be > 0");
  if (!(s.ramp_down_s >= 0.0)) fail("ramp_down_s", s.ramp_down_s, "must be >= 0");
  if (!(s.after_s >= 0.0)) fail("after_s", s.after_s, "must be >= 0");
  if (!(s.drift_tolerance_m > 0.0)) fail("drift_tolerance_m", s.drift_tolerance_m, "must be > 0");
  if (!(s.rotation_tolerance_rad > 0.0)) {
    fail("rotation_tolerance_rad", s.rotation_tolerance_rad, "must be > 0");
  }
  if (!(s.speed_tolerance_mps > 0.0)) fail("speed_tolerance_mps", s.speed_tolerance_mps, "must be > 0");
  if (s.lost_drift_m != 0.0 && !(s.lost_drift_m >= s.drift_tolerance_m)) {
    fail("lost_drift_m", s.lost_drift_m, "must be 0 (off) or >= drift_tolerance_m");
  }
  if (s.lost_drift_m != 0.0 && !(s.lost_rotation_rad >= s.rotation_tolerance_rad)) {
    fail("lost_rotation_rad", s.lost_rotation_rad, "must be >= rotation_tolerance_rad");
  }
}

OperationCheckResult check_operation(const PhysicsScene& scene, const Pose& T_object_tool,
                                     const Wrench& wrench_tool, const OperationCheckSettings& check,
                                     const IntegratorSettings& integrator) {
  validate_operation_check_settings(check);
  const double t_up = check.settle_s;
  const double t_hold = t_up + check.ramp_up_s;
  const double t_down = t_hold + check.hold_s;
  const double t_off = t_down + check.ramp_down_s;
  const double t_end = t_off + check.after_s;

  PhysicsScene loaded = scene;
  ExternalLoad op;
  op.name = "operation";
  op.T_object_tool = T_object_tool;
  op.wrench_tool = [=](double t) {
    double s = 0.0;
    if (t >= t_up && t < t_hold) s = (t - t_up) / check.ramp_up_s;
    else if (t >= t_hold && t < t_down) s = 1.0;
    else if (t >= t_down && t < t_off) s = 1.0 - (t - t_down) / check.ramp_down_s;
    Wrench w;
    w.force_N = s * wrench_tool.force_N;
    w.torque_Nm = s * wrench_tool.torque_Nm;
    return w;
  };
  loaded.loads.push_back(op);

  // Make sure a sample falls exactly at the end of settling.
  IntegratorSettings settings = integrator;
  if (check.settle_s > 0.0) {
    const double n = std::max(1.0, std::round(check.settle_s / settings.output_interval_s));
    settings.output_interval_s = check.settle_s / n;
  }
  // Lost beyond the limits: as unstable as at the end, and falling objects cost the most steps.
  StopCondition lost;
  if (check.lost_drift_m > 0.0) {
    lost = [T0 = scene.object.T_world_object, check](const ObjectSample& sample) {
      return (sample.T_world_object.translation() - T0.translation()).norm() > check.lost_drift_m ||
             rotation_angle_between(T0, sample.T_world_object) > check.lost_rotation_rad;
    };
  }
  const SimulationResult sim = simulate(loaded, settings, t_end, lost);

  OperationCheckResult result;
  result.status = sim.status;
  result.message = sim.message;
  if (sim.status == SimulationStatus::Stopped) {
    std::ostringstream m;
    m << "object lost at t = " << sim.final_sample().time_s
      << " s (beyond lost_drift_m / lost_rotation_rad), not simulated further";
    result.message = m.str();
  }
  result.counts = sim.counts;
  std::size_t settled = 0;
  while (settled + 1 < sim.trajectory.size() &&
         sim.trajectory[settled].time_s < t_up - 1e-9) {
    ++settled;
  }
  // Lost while settling (never reached t_up): the drift counts from where it started.
  if (sim.trajectory[settled].time_s < t_up - 1e-9) settled = 0;
  const Pose T_settled = sim.trajectory[settled].T_world_object;
  result.T_world_object_settled = T_settled;
  for (std::size_t i = settled; i < sim.trajectory.size(); ++i) {
    const Pose& T = sim.trajectory[i].T_world_object;
    result.drift_m = std::max(result.drift_m, (T.translation() - T_settled.translation()).norm());
    result.rotation_rad = std::max(result.rotation_rad, rotation_angle_between(T_settled, T));
  }
  result.final_speed_mps = sim.final_sample().linear_velocity_world_mps.norm();
  result.stable = sim.status == SimulationStatus::Completed &&
                  result.drift_m <= check.drift_tolerance_m &&
                  result.rotation_rad <= check.rotation_tolerance_rad &&
                  result.final_speed_mps <= check.speed_tolerance_mps;
  return result;
}

}  // namespace holdfast
