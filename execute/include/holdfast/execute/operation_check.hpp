#pragma once
// One operation of the execution check (issue 10, "The check"): settle the scene, ramp the
// operation's wrench up at its application pose, hold it, ramp it down, and judge the object's
// drift (translation, rotation) relative to where it was after settling and its final speed.

#include <string>

#include <holdfast/execute/physics_scene.hpp>
#include <holdfast/execute/simulation.hpp>
#include <holdfast/model/geometry.hpp>

namespace holdfast {

struct OperationCheckSettings {
  double settle_s = 0.2;
  double ramp_up_s = 0.1;
  double hold_s = 0.5;        ///< the issue asks for >= 0.5 s
  double ramp_down_s = 0.1;
  double after_s = 0.05;      ///< simulated after the ramp down, before the final speed is read
  double drift_tolerance_m = 2e-3;
  double rotation_tolerance_rad = 0.017453292519943295;  ///< 1 degree
  double speed_tolerance_mps = 5e-3;  ///< of the object origin at the end
  /// An object farther than this from its starting pose (or turned by more than
  /// lost_rotation_rad) is lost: unstable whatever follows, so the simulation stops there
  /// (status Stopped). 0: off (simulated to the end).
  double lost_drift_m = 0.05;
  double lost_rotation_rad = 0.3490658503988659;  ///< 20 degrees
};

/// Throws std::invalid_argument naming the field and value (durations < 0, hold_s <= 0,
/// tolerances <= 0, lost limits neither 0 nor beyond the tolerances).
void validate_operation_check_settings(const OperationCheckSettings& settings);

struct OperationCheckResult {
  bool stable = false;               ///< completed, and drift, rotation and speed within tolerance
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  double drift_m = 0.0;              ///< max over the loaded phase and after, from the settled pose
  double rotation_rad = 0.0;
  double final_speed_mps = 0.0;
  Pose T_world_object_settled = Pose::Identity();
  SimulationCounts counts;
};

/// Applies wrench_tool (tool frame, at the tool origin; T_object_tool fixed in the object) to
/// `scene`'s object with the settle / ramp / hold / ramp-down profile, on top of the scene's own
/// loads. `scene` is copied, not changed.
[[nodiscard]] OperationCheckResult check_operation(const PhysicsScene& scene,
                                                   const Pose& T_object_tool,
                                                   const Wrench& wrench_tool,
                                                   const OperationCheckSettings& check,
                                                   const IntegratorSettings& integrator);

}  // namespace holdfast
