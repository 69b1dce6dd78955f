#pragma once
// One arm's collision-free motion between two joint configurations (issue 6, PlanConfigChange
// of Alg. 1): OMPL's RRTConnect in the arm's 7-D joint space with the other arm fixed, collision
// checks through the scene's CollisionModel (self-collision, other arm, object, environment; a
// carried object moves with the gripper), OMPL's path simplifier, then a time parameterization
// within the URDF velocity limits (scaled) and an acceleration limit.
//
// OMPL stays private to plan/ (only arm_motion.cpp includes it).
//
// Edge checks: an edge between two states is accepted only if every intermediate state at a
// resolution of `max_link_step_m` of any robot (or carried object) point and `max_joint_step_rad`
// of any joint is collision-free. The point bound is conservative: per arm joint i a radius R_i
// bounds the distance from joint i's axis to any collision-shape point moved by it (the chain of
// joint-origin distances plus the shapes' bounding spheres), and a straight joint-space step dq
// moves no point by more than sum_i R_i |dq_i|.
//
// Time parameterization (our own): the path is a polyline in joint space; on each segment all
// joints follow one synchronized trapezoidal profile s(t) in [0, 1] (q = q_a + s (q_b - q_a)),
// the fastest one such that every joint stays within velocity_scale * its URDF velocity limit
// and `acceleration_limit_rad_s2`. Every waypoint is reached at rest (qd = 0): simple and safe,
// and the trajectory stays exactly on the checked polyline.
//
// Determinism: for a given seed and inputs the path is the same, call after call and process
// after process, because every random source of the run is seeded locally from settings.seed
// (OMPL's state sampler, the planner's and the simplifier's RNG via RNG::setLocalSeed), the
// nearest-neighbour structure is OMPL's NearestNeighborsSqrtApprox (no randomness; the default
// GNAT draws from OMPL's process-wide seed), and the simplifier runs a fixed number of rounds.
// ompl::RNG::setSeed (process-wide, effective only before OMPL's first RNG exists) is therefore
// not needed and not called. Limits: RRTConnect stops at its first solution, so the result does
// not depend on speed unless the planning budget (or the simplification budget) runs out - a run
// that is cut by a wall-clock budget can differ between machines or loads.
//
// Thread-safety: plan_arm_motion builds its own CollisionWorkspace and KinematicsWorkspace per
// call; the robot and collision models are only read, so calls may run in parallel threads.
// The first call sets OMPL's process-wide log level to warnings (OMPL's info lines per solve
// would otherwise flood the output).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/geometry.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/plan/candidate.hpp"

namespace holdfast {

struct ArmMotionSettings {
  /// Wall-clock budget per motion (s) from the call's start to the end of the search (start and
  /// goal checks, setup, RRTConnect); simplification has its own budget below.
  double planning_time_s = 1.0;
  /// RRTConnect's range: the longest tree extension (joint-space Euclidean distance, rad).
  double range_rad = 0.8;
  /// Edge collision-check resolution: no robot/carried-object point moves more than this (m)...
  double max_link_step_m = 0.01;
  /// ...and no joint more than this (rad) between two checked states.
  double max_joint_step_rad = 0.017453292519943295;  // 1 degree
  /// Simplify the path (OMPL PathSimplifier: reduceVertices + shortcutPath rounds).
  bool simplify = true;
  /// Budget for the simplification (s); rounds stop early when nothing improves. A safety net:
  /// the rounds normally end first (at most 0.18 s per whole motion measured on the stool scene,
  /// bench/arm_motion_bench.cpp), and a run cut by this clock is no longer reproducible.
  double simplify_time_s = 1.0;
  /// Maximum simplification rounds (each: reduceVertices, shortcutPath, collapseCloseVertices).
  int simplify_rounds = 5;
  /// Fraction (0, 1] of each joint's URDF velocity limit the trajectory may use.
  double velocity_scale = 0.5;
  /// Joint acceleration limit (rad/s^2), the same for every joint.
  double acceleration_limit_rad_s2 = 1.5;
  /// Spacing of the timed trajectory's samples within a segment (s); every waypoint is a sample.
  double sample_period_s = 0.05;
  std::uint64_t seed = 1;
};

/// Throws std::invalid_argument naming the field and value when a setting is out of range
/// (budgets <= 0, resolutions <= 0, velocity_scale outside (0, 1], ...).
void validate(const ArmMotionSettings& settings);

/// What does not move during the motion, and the object.
struct ArmMotionScene {
  /// The whole robot's q (RobotModel::num_q entries): the other arm, the fingers, the head...
  /// The moving arm's seven entries are ignored (overwritten by the planned values).
  Eigen::VectorXd q_robot;
  /// Object pose when it is not carried (static during the motion).
  Pose T_world_object = Pose::Identity();
  /// Set: the object is carried by the moving arm and moves with it, T_world_object(q) =
  /// T_world_tip(q) * T_gripper_object (tip = ArmChain::tip_link). The pairs between the arm's
  /// hand bodies and the object are then added as kTouch automatically.
  std::optional<Pose> T_gripper_object;
};

enum class ArmMotionStatus {
  solved,
  start_invalid,  ///< q_start outside the joint limits or in collision (see message)
  goal_invalid,   ///< q_goal outside the joint limits or in collision (see message)
  timeout,        ///< no path within planning_time_s
  failed          ///< the planner gave up for another reason (see message)
};
/// "solved", "start_invalid", "goal_invalid", "timeout", "failed".
[[nodiscard]] const char* to_string(ArmMotionStatus status);

/// One sample of the timed trajectory: time from the motion's start (s), the arm's joint values
/// (rad, s0..w2) and velocities (rad/s).
struct ArmTrajectoryPoint {
  double t_s = 0.0;
  ArmVector q = ArmVector::Zero();
  ArmVector qd = ArmVector::Zero();
};

struct ArmMotionResult {
  ArmMotionStatus status = ArmMotionStatus::failed;
  /// Human-readable detail (the colliding pair or the violated limit for *_invalid).
  std::string message;
  /// The (simplified) joint-space polyline, path.front() == q_start, path.back() == q_goal.
  std::vector<ArmVector> path;
  /// Timed samples: the first at t = 0 (q_start), every waypoint, samples every
  /// sample_period_s in between, the last at duration_s (q_goal); qd = 0 at waypoints.
  std::vector<ArmTrajectoryPoint> trajectory;
  double duration_s = 0.0;
  /// Wall time of the whole call (validation, planning, simplification, timing), s.
  double planning_s = 0.0;
  /// Collision queries made (state validity checks, including edge sub-steps).
  std::int64_t checks = 0;

  [[nodiscard]] bool solved() const { return status == ArmMotionStatus::solved; }
};

/// Plans `arm`'s motion from q_start to q_goal (rad, s0..w2) in `collision_model` (built by
/// make_scene_collision_model for `robot`), with the rest of the scene as in `scene`.
/// `extra_allowed` are the query's intended contacts (e.g. the object resting on its supports,
/// the other arm's grasp), as for in_collision. Expected failures are statuses; throws
/// std::invalid_argument on a q_robot of the wrong size (expected vs actual), invalid settings,
/// or a robot without the arm; InputError(robot.source(), joint, ...) when an arm joint has no
/// velocity limit.
[[nodiscard]] ArmMotionResult plan_arm_motion(const RobotModel& robot,
                                              const CollisionModel& collision_model,
                                              const ArmMotionScene& scene, Arm arm,
                                              const ArmVector& q_start, const ArmVector& q_goal,
                                              const std::vector<AllowedPair>& extra_allowed,
                                              const ArmMotionSettings& settings = {});

/// plan_arm_motion's checks of the start and the goal alone (the same limits, collisions and
/// messages), without the search: solved (path and trajectory empty) when both pass, else
/// start_invalid / goal_invalid. For a caller that plans the rest of a change first and its
/// motions once the rest holds (plan/manipulation.hpp).
[[nodiscard]] ArmMotionResult check_arm_motion_ends(const RobotModel& robot,
                                                    const CollisionModel& collision_model,
                                                    const ArmMotionScene& scene, Arm arm,
                                                    const ArmVector& q_start,
                                                    const ArmVector& q_goal,
                                                    const std::vector<AllowedPair>& extra_allowed,
                                                    const ArmMotionSettings& settings = {});

/// The synchronized trapezoidal timing of one straight segment (see the file comment): duration
/// (s) of moving from q_a to q_b with per-joint velocity limits (rad/s) and one acceleration limit.
/// 0 for q_a == q_b.
[[nodiscard]] double segment_duration_s(const ArmVector& q_a, const ArmVector& q_b,
                                        const ArmVector& velocity_limit_rad_s,
                                        double acceleration_limit_rad_s2);

/// The answer of check_arm_path.
struct ArmPathCheck {
  bool free = true;
  /// When not free: which waypoint / edge and the colliding pair or violated limit.
  std::string message;
  std::int64_t checks = 0;  ///< collision queries made
};

/// Checks a joint-space polyline of `arm` (straight segments between the waypoints, e.g. the
/// approach, retreat, lift and lower segments of a manipulation) exactly as plan_arm_motion
/// checks its edges: joint limits at the waypoints, collisions (with `extra_allowed` and, when
/// scene.T_gripper_object is set, the carrying hand's touches) at the first waypoint and at
/// every sub-step of max_link_step_m / max_joint_step_rad along each segment. Throws as
/// plan_arm_motion for a q_robot of the wrong size or a robot without the arm.
[[nodiscard]] ArmPathCheck check_arm_path(const RobotModel& robot,
                                          const CollisionModel& collision_model,
                                          const ArmMotionScene& scene, Arm arm,
                                          const std::vector<ArmVector>& path,
                                          const std::vector<AllowedPair>& extra_allowed,
                                          const ArmMotionSettings& settings = {});

/// The timed samples of a joint-space polyline of `arm` with plan_arm_motion's timing law
/// (synchronized trapezoid per segment within velocity_scale * the URDF velocity limits and
/// acceleration_limit_rad_s2, every waypoint at rest, samples every sample_period_s). The
/// first sample is path.front() at t = 0, the last path.back() at `duration_s`. InputError as
/// plan_arm_motion for a joint without a velocity limit.
[[nodiscard]] std::vector<ArmTrajectoryPoint> time_arm_path(const RobotModel& robot, Arm arm,
                                                            const std::vector<ArmVector>& path,
                                                            const ArmMotionSettings& settings,
                                                            double& duration_s);

}  // namespace holdfast
