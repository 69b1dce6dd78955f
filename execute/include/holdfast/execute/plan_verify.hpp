#pragma once
// The dynamic execution check of a whole plan (issue 10, "The check"): for each configuration,
// settle, then for each of its operations ramp the wrench up at its application pose, hold,
// ramp down, and judge the object's drift and final speed; then replay every trajectory of the
// plan (transit, grasp, press, release, transfer) and judge that the object is neither dropped
// nor slipped beyond tolerance. Baxter's arms in Simbody (joint PD + gravity compensation,
// saturated at the URDF efforts) track the plan; contact is computed from the geometry as the
// simulation runs; SUNDIALS CVODE integrates.

#include <functional>
#include <string>
#include <vector>

#include <holdfast/execute/operation_check.hpp>
#include <holdfast/execute/simulation.hpp>
#include <holdfast/model/robot_model.hpp>
#include <holdfast/model/scene.hpp>
#include <holdfast/plan/plan.hpp>

namespace holdfast {

struct PlanVerifySettings {
  OperationCheckSettings operation;  ///< settle / ramp / hold (>= 0.5 s) / tolerances
  IntegratorSettings integrator;
  double force_scale = 1.0;          ///< multiplies every operation wrench (--scale-forces)
  bool replay_trajectories = true;
  /// Motions: the object's drift relative to the gripper carrying it (transfer) or to where it
  /// rested (other steps) must stay within these.
  double motion_drift_tolerance_m = 5e-3;
  double motion_rotation_tolerance_rad = 0.03490658503988659;  // 2 degrees
  double state_rate_hz = 100.0;      ///< ExecutionState samples per simulated second (callback)
};

/// Throws std::invalid_argument naming the field and value.
void validate(const PlanVerifySettings& settings);

enum class ExecutionVerdict { pending, stable, unstable };
[[nodiscard]] const char* to_string(ExecutionVerdict verdict);

/// One sample of the simulated execution (streamed as DDS ExecutionState by the serve command).
struct ExecutionSample {
  double sim_time_s = 0.0;  ///< since the start of the whole check
  ArmVector q_left = ArmVector::Zero(), qd_left = ArmVector::Zero();
  ArmVector q_right = ArmVector::Zero(), qd_right = ArmVector::Zero();
  double gripper_left_m = 0.0, gripper_right_m = 0.0;
  Pose T_world_object = Pose::Identity();
  Eigen::Vector3d linear_velocity_world_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_world_radps = Eigen::Vector3d::Zero();
  int configuration = -1;  ///< active configuration, -1 during a trajectory
  int operation = -1;      ///< active operation, -1 when none
  double drift_m = 0.0, drift_rad = 0.0;
  ExecutionVerdict verdict = ExecutionVerdict::pending;
};
using ExecutionCallback = std::function<void(const ExecutionSample&)>;

struct OperationVerdict {
  int configuration = 0;
  int operation = 0;
  double planned_margin = 0.0;
  double drift_m = 0.0, rotation_rad = 0.0, final_speed_mps = 0.0;
  bool stable = false;
  std::string message;
};

struct MotionVerdict {
  int trajectory = 0;
  int step = 0;
  StepKind kind = StepKind::transit;
  Arm arm = Arm::left;
  double drift_m = 0.0, rotation_rad = 0.0;
  bool stable = false;
  std::string message;
};

struct PlanVerifyReport {
  std::vector<OperationVerdict> operations;
  std::vector<MotionVerdict> motions;
  SimulationCounts counts;  ///< summed over every simulation
  double simulated_s = 0.0;
  double wall_s = 0.0;
  [[nodiscard]] bool all_stable() const;
};

/// Verifies `plan` on `scene` with `robot`. `on_sample` (if set) is called from the calling
/// thread at settings.state_rate_hz of simulated time. Throws std::invalid_argument for invalid
/// settings or a plan that does not fit the scene (sizes named).
[[nodiscard]] PlanVerifyReport verify_plan(const Plan& plan, const Scene& scene,
                                           const RobotModel& robot,
                                           const PlanVerifySettings& settings = {},
                                           const ExecutionCallback& on_sample = {});

}  // namespace holdfast
