#pragma once
// An independent re-check of a plan (issue 6 "Done when"): it shares no code path with the
// planner's own checks. Every trajectory is re-interpolated densely (no robot or carried-object
// point moves more than max_link_step_m and no joint more than max_joint_step_rad between checked
// states) and each state checked for collisions; joint positions and velocities against the
// URDF limits; the object stable under gravity (Eq. 2, zero operation wrench) at every waypoint
// with the contacts it has there (lifted off its supports, when the plan records its carry
// margin: that margin times the effective weight m (g - a), a the acceleration of a one-grasp
// carry by central differences of its points); starts and ends matching the configurations;
// segments covering every operation once, in order; margins re-solved from the scene's
// operations.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene.hpp"
#include "holdfast/plan/plan.hpp"
#include "holdfast/plan/press_slide.hpp"

namespace holdfast {

struct PlanCheckSettings {
  double max_link_step_m = 0.01;
  double max_joint_step_rad = 0.017453292519943295;  // 1 degree
  double joint_tolerance_rad = 1e-6;        ///< slack on position limits
  double velocity_tolerance = 1e-6;         ///< relative slack on velocity limits
  /// Start/end vs configuration (rad, m); the plan's operations vs the scene's (N, N m, m, rad).
  double match_tolerance = 1e-6;
  /// A carried object must stay this close (m, rad) to where it sits in the carrying gripper:
  /// the planner's IK solutions for grasp poses along a transfer are accurate to the IK
  /// tolerance (1e-4 m, inverse_kinematics.hpp defaults), not to machine precision.
  double carried_tolerance = 1e-4;
  /// Re-solved margin vs the plan's, relative: re-solved with the scene's operations and
  /// settings.stability, as the planner solved it (the same inputs bit for bit).
  double margin_tolerance = 1e-6;
  /// Finger joints from a jaw opening: finger = (opening - gripper_closed_gap_m) / 2, clamped to
  /// the finger joint's limits (GripperGeometry::closed_gap_m of the project's Baxter).
  double gripper_closed_gap_m = -0.003;
  /// A waypoint counts as stable when Eq. 2's equilibrium is met up to this share of the
  /// object's weight (residual of the verdict solve): the 1e-4 rad tilt IK leaves on a carried
  /// object makes a torque about a two-pad grasp's axis that point contacts cannot resist at
  /// all (about 1e-4 of the weight measured); a missing support leaves the whole weight.
  double gravity_residual_share = 0.01;
  /// Structural link pairs (ignored, listed in the report): robot link pairs colliding in more
  /// than this share of `structural_samples` random in-limit arm configurations (the URDF's
  /// shoulder and elbow cylinders overlap whenever s1 bends), and static robot links
  /// overlapping an environment structure. Re-implemented here with the planner's parameters
  /// (sampler.cpp, make_manipulation_collision_model: 300 draws, seed 0xACDC, > 30 %) so both
  /// agree on what counts as a collision: another draw flips pairs near the threshold (measured:
  /// torso / forearm pairs on the Baxter with seed 12345).
  double structural_pair_share = 0.3;
  int structural_samples = 300;
  std::uint64_t structural_seed = 0xACDCULL;
  /// At most this many issues are reported (a waypoint sunk into the table would otherwise give
  /// one per dense state); the first collision of each segment between two waypoints only.
  int max_issues = 200;
};

struct PlanIssue {
  std::string where;  ///< e.g. "trajectories[1].steps[2].points[14]"
  std::string what;   ///< e.g. "left_wrist collides with environment/table"
};

struct PlanCheckReport {
  std::vector<PlanIssue> issues;
  long long states_checked = 0;     ///< collision-checked states (dense)
  long long waypoints_checked = 0;  ///< stability-checked waypoints
  long long margins_checked = 0;    ///< margins re-solved
  bool truncated = false;           ///< more than max_issues issues were found
  std::vector<std::string> structural_pairs;  ///< "body_a / body_b" ignored as structural
  [[nodiscard]] bool ok() const { return issues.empty(); }
};

/// Where the plan's operations differ from the scene's task: a count that differs (one issue,
/// "operations"), else one issue per operation whose kind differs or whose wrench (N, N m) or
/// tool pose (m, rad) deviates by more than `tolerance`. Empty when the plan was made for this
/// task. check_plan reports them; verify_plan and render_plan refuse such a plan (task_mismatch).
[[nodiscard]] std::vector<PlanIssue> operation_differences(const Plan& plan, const Scene& scene,
                                                           double tolerance = 1e-6);

/// Why `plan` was not made for `scene`'s task (a scene edited after planning, or another
/// scene's file): the first of operation_differences and how many more, e.g. "operations: the
/// plan has 20 operations, the scene's task 28; the plan was made for another task (...)".
/// nullopt when the operations match. Those that would simulate or draw the plan's operations
/// on the scene's object (verify_plan, render_plan) throw with it.
[[nodiscard]] std::optional<std::string> task_mismatch(const Plan& plan, const Scene& scene);

/// Re-checks `plan` against the scene and robot it was made for. Builds its own collision model
/// (make_scene_collision_model) and interpolates every step linearly in joint space between
/// consecutive waypoints (a carried object follows the carrying arm's tip rigidly); subdivides
/// adaptively so that no joint moves more than max_joint_step_rad and, by a lever-arm bound
/// recomputed with forward kinematics at every checked state (sum over joints of |dq_i| times
/// the farthest shape point moved by joint i, plus half the gripper opening change), no robot
/// or carried-object point more than max_link_step_m. Touching pairs allowed (kTouch, up to the
/// collision model's contact tolerance): object-environment always, hand-object for the arms
/// in the step's `holding` and the step's own arm when it grasps, presses, releases or carries;
/// everything else must be clear. Problems are issues in the report (never exceptions); throws
/// std::invalid_argument only for settings out of range (steps <= 0, tolerances < 0).
[[nodiscard]] PlanCheckReport check_plan(const Plan& plan, const Scene& scene,
                                         const RobotModel& robot,
                                         const PlanCheckSettings& settings = {});

/// A slide that one fingertip press cannot make as planned (press_slide.hpp: a press applies no
/// torque, so it cannot turn the object nor drag it off the line through its centre of mass;
/// `holdfast plan` lists them and `holdfast verify` replays them; on the example plans every
/// press slide listed lost its object and every one left out held). Steps held by two presses
/// (which can apply a couple) or by a grasp are not judged.
struct RiskyPressSlide {
  int trajectory = 0;     ///< index into Plan::trajectories
  int step = 0;           ///< index into that trajectory's steps
  double turn_rad = 0.0;  ///< largest rotation of the object along the step from its first waypoint
  /// press_off_line_rad from the first waypoint to the last (NaN: no translation).
  double off_line_rad = std::numeric_limits<double>::quiet_NaN();
};

/// Every transfer step held by exactly one press whose slide turns the object by more than
/// limits.max_turn_rad or drags it more than limits.max_off_line_rad off the line through its
/// centre of mass (`com_object_m`, object frame), in plan order. A press right above the centre
/// of mass (within 1 mm) drags it without a moment. Throws std::invalid_argument for a limit
/// that is negative or not finite.
[[nodiscard]] std::vector<RiskyPressSlide> risky_press_slides(const Plan& plan,
                                                              const Eigen::Vector3d& com_object_m,
                                                              const PressSlideLimits& limits = {});

/// "turns 90.0 deg, drags 81.4 deg off the line through the centre of mass" (the drag only when
/// the object translates).
[[nodiscard]] std::string describe(const RiskyPressSlide& slide);

}  // namespace holdfast
