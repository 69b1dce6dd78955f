#pragma once
// The whole planner (Alg. 1, issue 6): sample Q_s (line 1), build the operation graph (line 2),
// search it (line 3), plan every configuration change (lines 4-6); when a change cannot be
// planned within its budget, forbid that link and search again (lines 7-9). The result is a
// Plan (plan.hpp), written as plan.json by plan_io.hpp.
//
// Typical use:
//   const Scene scene = load_scene("examples/scenes/stool.yaml");
//   const PlanResult result = plan_task(scene);
//   if (result.ok()) write_plan_file(result.plan, "plan.json");

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene.hpp"
#include "holdfast/model/settings.hpp"
#include "holdfast/plan/find_stable.hpp"
#include "holdfast/plan/manipulation.hpp"
#include "holdfast/plan/plan.hpp"
#include "holdfast/plan/sampler.hpp"

namespace holdfast {

/// Wall-clock budgets (s); infinity = none. When one runs out the planner stops cleanly with the
/// best result so far, Plan::complete = false and PlanStatus::budget_exhausted. The clocks are
/// checked between stages and between configuration changes; each motion's planning time is
/// capped by what is left of the motion (and total) budget. The sampler cannot be interrupted:
/// its budget is checked before and after it, so a run may overshoot the sample budget by one
/// sampling (seconds at the fine size) before it stops.
struct PlanBudgets {
  double total_s = std::numeric_limits<double>::infinity();
  double sample_s = std::numeric_limits<double>::infinity();
  double graph_s = std::numeric_limits<double>::infinity();   ///< graph building + first search
  double motion_s = std::numeric_limits<double>::infinity();  ///< all configuration changes and
                                                               ///< the re-searches between them
};

struct PlannerOptions {
  FindStableMethod strategy = FindStableMethod::containment;
  std::optional<SamplerResolution> resolution;  ///< nullopt: the scene's settings.sampler
  std::optional<std::uint64_t> seed;            ///< nullopt: the scene's settings.sampler.seed
  /// nullopt: the scene's settings.stability.required_margin (finite, >= 1).
  std::optional<double> required_margin;
  /// nullopt: the scene's settings.stability.carry_margin (finite, >= 1). plan_task gives the
  /// changes this as ManipulationSettings::carry_margin; manipulation.carry_margin below must be
  /// left at its default (validate() says so).
  std::optional<double> carry_margin;
  std::size_t target_count = 0;                 ///< 0: the resolution's own |Q_s|
  /// Sampler workers, and configuration changes planned in parallel (each change has its own
  /// seed, derived from manipulation.motion.seed and the pair): the plan does not depend on it.
  /// A worker with no change left plans ahead (plan_ahead), or else helps a running change with
  /// its rest-placement routes.
  int threads = 2;
  ManipulationSettings manipulation;            ///< motion budgets and limits
  /// Alg. 1 lines 7-9: at most this many links removed before giving up (no_feasible_sequence).
  /// Every change of a sequence is planned before the search runs again, and every one that
  /// failed is removed at once (the same rule whatever the thread count). A failure that depends
  /// only on the two placements (ConfigChangeStatus::no_transfer_grasp) also forbids every link
  /// between those placements (SearchOptions::forbidden_placements; q0 is its own placement);
  /// it counts as one removed link here, and the messages give the placement pairs. Motion and
  /// IK failures (also of a slide or carry) remove their link only: the change's message names
  /// only the last carrying contact tried, so it cannot show that every contact failed.
  int max_removed_links = 200;
  /// Workers that a sequence's new changes leave idle plan the changes of the sequence the search
  /// would return next if those changes failed; a result is kept aside until a sequence asks
  /// for it (each change's result depends on the change alone), so the plan and its statistics
  /// are the same either way. Off while a motion or total budget is finite.
  bool plan_ahead = true;
  PlanBudgets budgets;
  /// Also run the paper's baseline on the same Q_s (fills PlanStatistics::baseline_changes).
  bool run_baseline = true;
};

/// Throws std::invalid_argument naming the field and value for options out of range.
void validate(const PlannerOptions& options);

/// Progress of a stage: `fraction` in [0, 1] of that stage; `detail` a short human text.
struct PlanProgress {
  std::string stage;  ///< "sample", "graph", "search", "motion"
  double fraction = 0.0;
  std::string detail;
};
using PlanProgressCallback = std::function<void(const PlanProgress&)>;

enum class PlanStatus {
  planned,
  operation_impossible,  ///< no candidate is stable and accessible for some operation
  no_feasible_sequence,  ///< every sequence needs a change that cannot be planned
  budget_exhausted,      ///< a time budget ran out (plan incomplete)
};
/// "planned", "operation_impossible", "no_feasible_sequence", "budget_exhausted".
[[nodiscard]] const char* to_string(PlanStatus status);

/// A link Alg. 1 removed (lines 7-9): a configuration change that could not be planned.
struct RemovedLink {
  int from_candidate = -1;  ///< index into Q_s; -1: q0
  int to_candidate = -1;
  ConfigChangeStatus status = ConfigChangeStatus::motion_failed;
  /// A placement-level failure (see PlannerOptions::max_removed_links): every link between the
  /// two placements went with it.
  bool placement_pair = false;
  std::string message;      ///< plan_configuration_change's: which step failed and why
  double planning_s = 0.0;  ///< wall time spent on the change (varies from run to run)
};

struct PlanResult {
  PlanStatus status = PlanStatus::no_feasible_sequence;
  /// Human-readable: for an impossible operation its index, label and best margin; for no
  /// feasible sequence the changes that failed; for a budget the stage that ran out.
  /// The message gives the operation 1-based ("operation 21 of 28") and this field 0-based.
  std::string message;
  int impossible_operation = -1;  ///< 0-based index into the task (operation_impossible)
  double best_margin = std::numeric_limits<double>::quiet_NaN();  ///< of that operation
  /// The plan (complete when status == planned; otherwise complete = false and
  /// incomplete_reason says what is missing). Budget exhausted: q0 alone (sampling), or q0 and
  /// the current sequence's configurations and segments with the trajectories of its leading
  /// changes planned so far. Impossible operation / no feasible sequence: q0 alone.
  Plan plan;
  /// Every removed link, in the order removed (plan.statistics.removed_links of them).
  std::vector<RemovedLink> removed_links;

  [[nodiscard]] bool ok() const { return status == PlanStatus::planned; }
};

/// Alg. 1 on `scene` with `robot` (the scene's URDF, loaded by the caller). Deterministic for
/// the seed: the same scene, options and seed give the same plan whatever `threads` is (unless a
/// wall-clock budget cuts a stage). Throws std::invalid_argument for invalid options.
[[nodiscard]] PlanResult plan_task(const Scene& scene, const RobotModel& robot,
                                   const PlannerOptions& options = {},
                                   const PlanProgressCallback& progress = {});

/// The same, loading the robot from scene.urdf_path (InputError when it cannot be read).
[[nodiscard]] PlanResult plan_task(const Scene& scene, const PlannerOptions& options = {},
                                   const PlanProgressCallback& progress = {});

/// q0 of Alg. 1 from the scene: the initial object pose, the arms at their initial joints
/// (neutral where not given), no contact the graph could share.
[[nodiscard]] Candidate initial_configuration(const Scene& scene, const RobotModel& robot);

}  // namespace holdfast
