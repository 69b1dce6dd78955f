#pragma once
// A plan (issue 6): what Alg. 1 returns and plan.json holds (docs/plan-format.md). Plain,
// self-contained data: a plan can be checked, replayed, rendered or sent over DDS without the
// sampler's tables — every contact carries its own geometry.
//
// Layout:
//  - configurations[0] is q0 (covers no operation); configurations[1..] are the planned
//    configurations q_1..q_k in the order the robot visits them;
//  - segments[j] says which operations (first..last, inclusive) configuration segments[j]
//    .configuration holds the object for; together they cover every operation exactly once, in
//    order;
//  - trajectories[j] moves everything from configuration j to configuration j + 1
//    (PlanConfigChange, Alg. 1 line 5) as a sequence of steps; each step's points are timed
//    waypoints of both arms, both grippers and the object.
//
// Frames: T_world_object is the object's pose in the world; robot contact points and normals
// are in the OBJECT frame (RobotContact); environment regions in the object face's 2-D frame
// (EnvironmentContact). Joint vectors are s0..w2 in radians, gripper openings in metres.

#include <cstdint>
#include <string>
#include <vector>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/candidate.hpp"

namespace holdfast {

/// The plan.json schema version this build writes and reads.
inline constexpr int kPlanSchemaVersion = 1;

/// What one manipulation step does (issue 6: release, transit, grasp/press, transfer).
enum class StepKind {
  release,   ///< `arm` lets go of the object (gripper opens / fingertip lifts) and backs off
  transit,   ///< `arm` moves without the object
  grasp,     ///< `arm` approaches a grasp site and closes its gripper on it
  press,     ///< `arm` approaches a press site and pushes its fingertip on it
  transfer,  ///< `arm` carries the grasped object from one placement to another (lift, carry, place)
};
/// "release", "transit", "grasp", "press", "transfer".
[[nodiscard]] const char* to_string(StepKind kind);

/// One timed waypoint of a step.
struct TrajectoryPoint {
  double t_s = 0.0;  ///< from the start of the step
  ArmVector q_left = ArmVector::Zero();
  ArmVector q_right = ArmVector::Zero();
  double gripper_left_m = 0.0;   ///< jaw opening
  double gripper_right_m = 0.0;
  Pose T_world_object = Pose::Identity();
};

struct TrajectoryStep {
  StepKind kind = StepKind::transit;
  Arm arm = Arm::left;  ///< the arm that moves (or opens / closes)
  /// The robot contacts that keep touching the object throughout the step (object frame),
  /// besides whatever environment contacts the object's pose makes. For a transfer: the
  /// carrying grasp. For a grasp/press step: the contacts already made, without the new one;
  /// for a release: the contacts that remain, without the released one.
  std::vector<RobotContact> holding;
  /// At least two points (start and end); t_s non-decreasing from 0.
  std::vector<TrajectoryPoint> points;
};

/// PlanConfigChange from configuration `from` to `to` (= from + 1).
struct Trajectory {
  int from = 0;
  int to = 1;
  std::vector<TrajectoryStep> steps;  ///< empty when the two configurations are the same
};

/// One planned configuration: the candidate (contacts, object pose, joints, gripper openings)
/// and where it came from.
struct PlannedConfiguration {
  int candidate = -1;  ///< index into the sampled Q_s; -1 for q0
  Candidate q;
};

/// A configuration's share of the task.
struct PlanSegment {
  int configuration = 1;  ///< index into Plan::configurations (>= 1)
  int first_operation = 0;
  int last_operation = 0;  ///< inclusive
  /// Stability margin (Eq. 2, largest wrench scale resisted; capped as the solver reports) of
  /// the configuration for each of its operations, first..last.
  std::vector<double> margins;
};

struct StageTime {
  std::string stage;  ///< "load", "sample", "graph", "search", "motion", ...
  double seconds = 0.0;
};

struct PlanStatistics {
  int candidates = 0;             ///< |Q_s|
  int operations = 0;
  int configuration_changes = 0;  ///< Table I's count (the move away from q0 included)
  int baseline_changes = -1;      ///< the paper's baseline on the same Q_s (-1: not run)
  long long stability_solves = 0;
  int removed_links = 0;          ///< Alg. 1 lines 7-9: changes that could not be planned
  int searches = 0;               ///< GraphSearch calls
  int motions = 0;                ///< arm motions planned (RRTConnect calls that succeeded)
  double trajectory_duration_s = 0.0;  ///< sum of all step durations
  /// Wall-clock figures: printed by `holdfast plan`, never written to plan.json (which must be
  /// byte-identical for the same scene, settings and seed).
  double total_s = 0.0;           ///< wall time of the whole run
  std::vector<StageTime> stage_times;
};

struct PlanSettingsSummary {
  std::string strategy = "containment";  ///< "containment" (Alg. 3) or "naive" (Alg. 2)
  std::string resolution = "medium";     ///< "coarse", "medium", "fine"
  std::size_t target_count = 0;          ///< 0: the resolution's own
  std::uint64_t seed = 1;
  /// The stability checks' friction model (settings.stability.friction_model: the margins are
  /// this model's); empty in a plan file written before the field.
  std::string friction_model;
  /// The margin every segment's configuration was required to have for its operations
  /// (settings.stability.required_margin); 1 in a plan file written before the field.
  double required_margin = 1.0;
  /// The factor on the object's effective weight a one-arm carry's grasp had to hold
  /// (ManipulationSettings::carry_margin); none in a plan file written before the field.
  std::optional<double> carry_margin;
};

struct Plan {
  int schema_version = kPlanSchemaVersion;
  std::string scene_file;  ///< the scene file as given to the planner (may be relative)
  std::string scene_name;  ///< the scene's file stem
  PlanSettingsSummary settings;
  std::vector<Operation> operations;  ///< the task, in order
  std::vector<PlannedConfiguration> configurations;
  std::vector<PlanSegment> segments;
  std::vector<Trajectory> trajectories;
  PlanStatistics statistics;
  /// false when a time budget ran out (issue 9): the plan is the best found so far and
  /// `incomplete_reason` says what is missing.
  bool complete = true;
  std::string incomplete_reason;
};

/// Duration of one step (its last point's t_s; 0 for a step without points).
[[nodiscard]] double step_duration_s(const TrajectoryStep& step);

}  // namespace holdfast
