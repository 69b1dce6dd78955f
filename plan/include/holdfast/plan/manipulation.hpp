#pragma once
// PlanConfigChange (Alg. 1 line 5): the manipulation steps that take the robot and the object
// from one configuration to the next (issue 6).
//
// A change q_a -> q_b becomes a sequence of steps (plan.hpp StepKind): release a robot contact,
// move an arm without the object (transit), make a contact (grasp / press: transit to a
// pre-contact pose backed off along the approach, then a straight approach), and move the object
// with a grasping arm to the new placement (transfer: lift straight up off the support, carry,
// lower onto the new placement). Every arm motion is plan_arm_motion (arm_motion.hpp: OMPL
// RRTConnect in that arm's joint space, the other arm fixed, FCL checks, simplification, timing).
//
// The object is statically stable under gravity at every instant: before each step the contact
// set the object keeps during it (its environment contacts, if it rests, plus the robot contacts
// in TrajectoryStep::holding) is checked with the stability solver (Eq. 2, zero operation
// wrench); orders of releases and new contacts are chosen so that every intermediate set holds.
//
// Thread-safety: the context is only read; calls may run in parallel threads.

#include <cstdint>
#include <string>
#include <vector>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/environment.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/settings.hpp"
#include "holdfast/plan/arm_motion.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/plan.hpp"
#include "holdfast/plan/sampler.hpp"

namespace holdfast {

struct ManipulationSettings {
  ArmMotionSettings motion;  ///< each arm motion (planning budget per motion, limits, seed)
  /// Pre-contact pose: the gripper backed off this far (m) against its approach direction
  /// before a grasp / press, and after a release.
  double approach_distance_m = 0.06;
  /// Transfer: the object is lifted this far (m) along the support normal before it is carried,
  /// and lowered from as high above the new placement.
  double lift_height_m = 0.04;
  /// Gripper opening / closing speed (m/s), for the timing of grasp and release steps.
  double gripper_speed_mps = 0.05;
  /// IK attempts for pre-contact, lift and transfer poses (seeded from motion.seed).
  int ik_attempts = 8;
  /// Friction pyramid edges etc. of the gravity checks.
  StabilitySettings stability;
};

/// Throws std::invalid_argument naming the field and value for settings out of range.
void validate(const ManipulationSettings& settings);

/// What a configuration change reads; everything outlives the calls.
struct ManipulationContext {
  const RobotModel& robot;
  const CollisionModel& collision;  ///< make_scene_collision_model(robot, object, environment)
  const ObjectModel& object;
  const EnvironmentModel& environment;
  const SiteTable& sites;  ///< the sampler's site table (RobotContact::site indexes it)
  const GripperGeometry& gripper;
};

enum class ConfigChangeStatus {
  planned,
  unchanged,          ///< q_a and q_b are the same configuration: no steps
  no_stable_order,    ///< no order of releases / contacts keeps the object stable under gravity
  no_transfer_grasp,  ///< the object must move but no grasp can carry it between the placements
  ik_failed,          ///< a pre-contact / lift pose has no IK solution
  motion_failed,      ///< an arm motion found no path within its budget (see message)
};
/// "planned", "unchanged", "no_stable_order", "no_transfer_grasp", "ik_failed", "motion_failed".
[[nodiscard]] const char* to_string(ConfigChangeStatus status);

struct ConfigChangeResult {
  ConfigChangeStatus status = ConfigChangeStatus::motion_failed;
  std::string message;  ///< which step failed and why (empty when planned)
  std::vector<TrajectoryStep> steps;
  int motions = 0;                ///< arm motions planned
  long long stability_solves = 0; ///< gravity checks made
  double planning_s = 0.0;        ///< wall time of the call

  [[nodiscard]] bool ok() const {
    return status == ConfigChangeStatus::planned || status == ConfigChangeStatus::unchanged;
  }
};

/// Plans the change from `from` to `to` (Alg. 1 line 5). Expected failures are statuses;
/// throws std::invalid_argument for invalid settings. Deterministic for settings.motion.seed
/// unless a wall-clock budget cuts a motion.
[[nodiscard]] ConfigChangeResult plan_configuration_change(const ManipulationContext& context,
                                                           const Candidate& from,
                                                           const Candidate& to,
                                                           const ManipulationSettings& settings);

}  // namespace holdfast
