#pragma once
// The dynamic execution check of a whole plan (issue 10, "The check"): for each configuration,
// settle, then for each of its operations ramp the wrench up at its application pose, hold,
// ramp down, and judge the object's drift and final speed; then replay every trajectory of the
// plan (transit, grasp, press, release, transfer) and judge that the object is neither dropped
// nor slipped beyond tolerance. Contact is computed from the geometry as the simulation runs
// (box_contact.hpp); SUNDIALS CVODE integrates.
//
// Robot model chosen: the PAD model of candidate_check.hpp, the arms taken as rigid (not the
// Baxter arms in Simbody). Why: the fingers of the Simbody Baxter (robot_dynamics.hpp) have no
// contact with the object yet, the planned joint configurations are IK solutions whose finger
// pose matches the contact only to the IK tolerance (a stiff penalty contact turns millimetres
// of mismatch into large forces), and the 14 extra joints under stiff PD make every right-hand
// side several times costlier for the 30 s target. Each planned robot contact becomes finger
// pads (grasp: coupled pinch held by the arm; press: force-controlled fingertip) that push with
// the contact's force limit, except presses during operations, which by default
// (pads.press_force = PressForce::robust) push with the QP-derived force of
// candidate_check.hpp: h0's (most-interior, gravity only) between operations and during
// settling, h0 -> the margin LP's optimum along each operation's ramp (force_scale included);
// PressForce::planned is treated as the limit here. Grasps during operations likewise push
// with the same distributions' net grasp force from a gripper body on an impedance
// (pads.grasp_force = GraspForce::robust, candidate_check.hpp; GraspForce::held: the pads fixed
// laterally, as in motions). Motions keep the limit, except presses in the steps that leave the
// object on its supports (transit, grasp, press, release), which push with h0 of the step's
// contacts under PressForce::robust (at its limit a press on an overhang tips an object that a
// lighter push holds); a slide's presses drag at their limit. The arms' joints
// reported in ExecutionSample are the PLANNED ones (configuration joints during operations, the
// trajectory interpolated during motions).
//
// Operations: one simulation per plan segment: settle (operation.settle_s), then for each
// operation ramp up / hold / ramp down / after (operation_check.hpp's profile), the wrench
// scaled by force_scale; drift and rotation are taken over the operation's window from the pose
// at the start of its ramp (the settled pose for the first), the speed at the window's end; the
// drift accumulated over the segment (from the settled pose) is what ExecutionSample reports.
// (Measured on the stool's stable sequence: judged from the settled pose, one operation that
// twists the object 8 degrees made every later operation of its configuration "unstable".)
//
// Motions (every step of every trajectory, in order; the set of robot contacts is followed
// through the steps: grasp/press add the arm's contact of the target configuration, release
// removes it):
//  - transit / grasp / press / release: the object at the step's first planned pose on the
//    environment supports with the contacts it has (a press pushing with h0 of them, above); a
//    closing contact (grasp, press) ramps its force from 0 over the last contact_change_s of
//    the step, an opening one (release) ramps to 0 and its pads back off over the first
//    contact_change_s. The moving arm does not touch the
//    object otherwise (collision-free by the motion planner). Drift from the pose after a settle
//    of motion_settle_s (held before the step starts).
//  - transfer: simulated in the CARRYING GRIPPER's frame C (T_world_C(t) = T_world_object(t)
//    T_world_object(0)^-1, the planned object path): the grasp pads are fixed in C, and the
//    object feels the effective gravity m R_world_C^T (g - a_com(t)) at its COM (a_com from
//    the planned path by central differences; the rotational terms, centrifugal, Coriolis and
//    Euler, are left out: Baxter's carry motions turn at < 1 rad/s, omega^2 r < 0.3 m/s^2 at
//    r = 0.3 m). The environment is left out: the grasp alone must hold the object (true
//    between lift and place; conservative at both ends). Drift is relative to the gripper.
//  - slide (a transfer whose object touches a support at every waypoint: a grasp or a press
//    drags it along the support): simulated in the WORLD frame with the environment supports
//    (friction from the scene). The dragging contact's pads (pad_footprints, a press pushing
//    down with its limit force, a grasp pinching as in operations) sit on carriers that follow
//    the planned tip path T_world_pad(t) = T_world_object_plan(t) T_object_pad
//    (PhysicsFingerPad::carrier_motion_world = T_world_object_plan(t) T_world_object_plan(0)^-1).
//    Design choice: a PRESCRIBED carrier rather than a free carrier body on a stiff 6-D
//    spring-damper. Why: the arms are taken as rigid everywhere else in this check (pads fixed
//    laterally to the ground), the prescribed path adds no state (a spring-damper adds 6 stiff
//    states per pad and a tracking error of its own that would be judged as slip), and it is the
//    model the planner assumes (the tip follows its IK path). Only the pad's slider stays
//    dynamic: a press follows the object with its force, a grasp pinches with its capped PD.
//    After motion_settle_s at rest, the carriers follow the path with its corners (waypoints,
//    start, stop) rounded over slide_blend_s (a C1 path: a velocity jump is an impulse no
//    fingertip friction gives, and a CVODE restart); verdict: the object's pose at the end of
//    the step (once the carriers have reached the last waypoint) relative to the planned one
//    (the settled pose carried along the plan's own path) within motion_drift_tolerance_m /
//    motion_rotation_tolerance_rad; MotionVerdict::max_drift_m / max_rotation_rad give the
//    largest deviation along the step. A press too weak or too slippery to drag the object
//    leaves it behind, and a press cannot turn a board (a fingertip has almost no torsional
//    friction): unstable. The pads also touch the supports (a press dragged off the object's
//    edge lands on the table).
// Each simulated phase is a separate simulate() call starting at rest (no state carried over).

#include <functional>
#include <string>
#include <vector>

#include <holdfast/execute/candidate_check.hpp>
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
  /// An object that strays this far from where it should be (10x the motion tolerances) is
  /// lost: a motion step is unstable and not simulated further; under an operation (measured
  /// from the pose at its start) that operation is unstable and the configuration's later ones
  /// are not reached (unstable). A lost object falling or tumbling against the pads is the
  /// costliest thing to integrate, and nothing after it can change a verdict. 0: off.
  double lost_drift_m = 0.05;
  double lost_rotation_rad = 0.3490658503988659;  // 20 degrees
  double state_rate_hz = 100.0;      ///< ExecutionState samples per simulated second (callback)
  CandidatePadSettings pads;         ///< how robot contacts become pads (candidate_check.hpp)
  double motion_settle_s = 0.05;     ///< settle before each motion step
  double contact_change_s = 0.1;     ///< closing / opening ramp of a grasp, press or release
  double release_backoff_m = 5e-3;   ///< how far a releasing pad backs off
  /// Longest simulated time of one motion step (longer steps are simulated up to this; 0: all).
  double max_motion_s = 0.0;
  /// Slides: the corners of the planned path (waypoints, start, stop) are rounded over this
  /// long for the dragging carriers (a C1 path, see plan_verify.cpp SmoothPath); 0: the plan's
  /// piecewise-linear path. At most 2 x motion_settle_s (the first blend starts before t = 0).
  double slide_blend_s = 0.02;
};

/// Throws std::invalid_argument naming the field and value (also checks the nested operation,
/// integrator and pad settings).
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
  /// What the verdict is judged on: the largest drift / rotation over the step (slides: the
  /// deviation from the planned object pose at the step's end).
  double drift_m = 0.0, rotation_rad = 0.0;
  /// The largest drift / rotation along the step (slides: the largest deviation from the
  /// planned pose; other steps: the same as drift_m / rotation_rad).
  double max_drift_m = 0.0, max_rotation_rad = 0.0;
  bool stable = false;
  /// true: the step is a slide of the object along its support (replayed with the dragging
  /// fingertips on carriers, see the header comment).
  bool slide = false;
  /// false: the step was not simulated (`stable` is then false and `message` says why). Every
  /// step is replayed now (slides too); kept for the report formats.
  bool replayed = true;
  std::string message;
  double simulated_s = 0.0;  ///< of this step (settle included)
  SimulationCounts counts;   ///< of this step's simulation
};

struct PlanVerifyReport {
  std::vector<OperationVerdict> operations;
  std::vector<MotionVerdict> motions;
  SimulationCounts counts;  ///< summed over every simulation
  double simulated_s = 0.0;
  double wall_s = 0.0;
  [[nodiscard]] bool all_stable() const;
};

/// The contact of `arm` among `contacts`, or nullptr.
[[nodiscard]] const RobotContact* robot_contact_of(const std::vector<RobotContact>& contacts, Arm arm);

/// Verifies `plan` on `scene` with `robot`. `on_sample` (if set) is called from the calling
/// thread at settings.state_rate_hz of simulated time. Throws std::invalid_argument for invalid
/// settings or a plan that does not fit the scene (sizes named; operations that differ from the
/// scene's task, plan_check.hpp operation_differences).
[[nodiscard]] PlanVerifyReport verify_plan(const Plan& plan, const Scene& scene,
                                           const RobotModel& robot,
                                           const PlanVerifySettings& settings = {},
                                           const ExecutionCallback& on_sample = {});

}  // namespace holdfast
