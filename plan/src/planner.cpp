#include "holdfast/plan/planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "holdfast/plan/stability.hpp"
#include "holdfast/plan/stable_sequence.hpp"

namespace holdfast {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string number_text(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

// A wall-clock deadline; infinity = none.
class Deadline {
 public:
  Deadline() = default;
  Deadline(Clock::time_point start, double budget_s) : budget_s_(budget_s) {
    if (std::isfinite(budget_s)) {
      end_ = start +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget_s));
      finite_ = true;
    }
  }
  [[nodiscard]] bool finite() const { return finite_; }
  [[nodiscard]] double budget_s() const { return budget_s_; }
  [[nodiscard]] double remaining_s(Clock::time_point now = Clock::now()) const {
    if (!finite_) return std::numeric_limits<double>::infinity();
    return seconds_between(now, end_);
  }
  [[nodiscard]] bool expired(Clock::time_point now = Clock::now()) const {
    return finite_ && now >= end_;
  }

 private:
  double budget_s_ = std::numeric_limits<double>::infinity();
  Clock::time_point end_{};
  bool finite_ = false;
};

// Of a stage deadline and the total one, the one that ends first: what a budget message names.
struct StageClock {
  const char* budget_name = "";
  Deadline stage_deadline;
  Deadline total;

  [[nodiscard]] double remaining_s() const {
    const auto now = Clock::now();
    return std::min(stage_deadline.remaining_s(now), total.remaining_s(now));
  }
  [[nodiscard]] bool expired() const {
    const auto now = Clock::now();
    return stage_deadline.expired(now) || total.expired(now);
  }
  // "the sample budget (0.5 s)" or "the total budget (2 s)": whichever has run out (or, if
  // neither yet, the one closer to its end).
  [[nodiscard]] std::string which() const {
    const auto now = Clock::now();
    const bool stage_first = stage_deadline.remaining_s(now) <= total.remaining_s(now);
    if (stage_first) {
      return std::string("the ") + budget_name + " budget (" +
             number_text(stage_deadline.budget_s()) + " s)";
    }
    return "the total budget (" + number_text(total.budget_s()) + " s)";
  }
};

// A per-change seed from the motion seed and the (from, to) pair (SplitMix64 steps), so a
// change's result does not depend on which changes were planned before it, or by which thread.
std::uint64_t change_seed(std::uint64_t seed, int from, int to) {
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  std::uint64_t h = mix(seed);
  h = mix(h ^ static_cast<std::uint64_t>(static_cast<std::int64_t>(from) + 1));
  h = mix(h ^ static_cast<std::uint64_t>(static_cast<std::int64_t>(to) + 1));
  return h;
}

std::string node_name(int node) {
  return node == kStartNode ? std::string("q0") : "candidate " + std::to_string(node);
}

// The configuration changes of a sequence: (from, to) per consecutive pair, q0 first.
std::vector<std::pair<int, int>> changes_of(const SearchResult& result) {
  std::vector<std::pair<int, int>> changes;
  int from = kStartNode;
  for (const Segment& segment : result.segments) {
    changes.emplace_back(from, segment.candidate);
    from = segment.candidate;
  }
  return changes;
}

// Alg. 1 lines 7-9, which links a failed change removes. A failure is PLACEMENT-level (every
// link from a candidate at from's placement to one at to's is removed) when its status is
// no_transfer_grasp: the object has to move between the two placements (pose + environment
// contacts) and no grasp or press found from the site table carries or slides it. Everything
// else is LINK-level (only this (from, to) link): no_stable_order, and motion_failed / ik_failed
// -- including a failed slide or carry of the object, because plan_configuration_change reports
// only the LAST carrying contact it tried (earlier ones may have failed in a transit or an
// approach that depends on the robot contacts), so its message cannot tell that the object's
// path failed for every contact.
bool placement_level(const ConfigChangeResult& result) {
  return result.status == ConfigChangeStatus::no_transfer_grasp;
}

// One planned (or attempted) configuration change, memoised by its (from, to) pair.
struct ChangeRecord {
  ConfigChangeResult result;
  bool capped = false;  ///< planned with a per-motion budget cut by the remaining motion budget
};

struct MotionStageInputs {
  const ManipulationContext& context;
  const std::vector<Candidate>& candidates;
  const Candidate& q0;
  const ManipulationSettings& settings;
  int threads = 1;
  StageClock clock;
};

// Plans every change of `pending` not yet in `memo` (in parallel when threads > 1; each change
// has its own seed, so the results do not depend on the split). Changes not started because the
// budget ran out are left out of `memo`. Calls `on_done` from this thread.
void plan_changes(const MotionStageInputs& in, const std::vector<std::pair<int, int>>& pending,
                  std::map<std::pair<int, int>, ChangeRecord>& memo,
                  const std::function<void(std::size_t done)>& on_done) {
  std::vector<ChangeRecord> records(pending.size());
  std::vector<char> done(pending.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(1, in.threads)));
  const int threads = std::max(1, std::min<int>(in.threads, static_cast<int>(pending.size())));
  // Workers with no change left (and threads beyond the pending count) are lent to the changes
  // still running (their rest-placement routes; manipulation.hpp): the results do not change.
  std::atomic<int> spare{std::max(1, in.threads) - threads};
  ManipulationContext context = in.context;
  context.spare_threads = &spare;

  auto work = [&](int worker, bool report) {
    try {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= pending.size()) {
          spare.fetch_add(1);
          break;
        }
        if (in.clock.expired()) continue;  // leave it undone: the budget ran out
        const auto [from, to] = pending[i];
        ManipulationSettings settings = in.settings;
        settings.motion.seed = change_seed(in.settings.motion.seed, from, to);
        // Never hang: no motion may plan longer than the motion budget has left.
        const double remaining = in.clock.remaining_s();
        if (remaining < settings.motion.planning_time_s) {
          settings.motion.planning_time_s = std::max(remaining, 1e-3);
          records[i].capped = true;
        }
        if (remaining < settings.motion.simplify_time_s) {
          settings.motion.simplify_time_s = std::max(remaining, 1e-3);
          records[i].capped = true;
        }
        const Candidate& a =
            from == kStartNode ? in.q0 : in.candidates[static_cast<std::size_t>(from)];
        const Candidate& b = in.candidates[static_cast<std::size_t>(to)];
        records[i].result = plan_configuration_change(context, a, b, settings);  // Alg. 1 l. 5
        done[i] = 1;
        const std::size_t n = finished.fetch_add(1) + 1;
        if (report && on_done) on_done(n);
      }
    } catch (...) {
      errors[static_cast<std::size_t>(worker)] = std::current_exception();
      next.store(pending.size());
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t) helpers.emplace_back(work, t, false);
  work(0, true);
  for (std::thread& thread : helpers) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (done[i]) memo.emplace(pending[i], std::move(records[i]));
  }
}

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::planned:
      return "planned";
    case PlanStatus::operation_impossible:
      return "operation_impossible";
    case PlanStatus::no_feasible_sequence:
      return "no_feasible_sequence";
    case PlanStatus::budget_exhausted:
      return "budget_exhausted";
  }
  return "unknown";
}

void validate(const PlannerOptions& options) {
  if (options.threads < 1) {
    throw std::invalid_argument("PlannerOptions::threads: " + std::to_string(options.threads) +
                                " (expected >= 1)");
  }
  if (options.max_removed_links < 0) {
    throw std::invalid_argument("PlannerOptions::max_removed_links: " +
                                std::to_string(options.max_removed_links) + " (expected >= 0)");
  }
  const std::pair<const char*, double> budgets[] = {{"total_s", options.budgets.total_s},
                                                    {"sample_s", options.budgets.sample_s},
                                                    {"graph_s", options.budgets.graph_s},
                                                    {"motion_s", options.budgets.motion_s}};
  for (const auto& [name, value] : budgets) {
    if (std::isnan(value) || value < 0.0) {
      throw std::invalid_argument(std::string("PlanBudgets::") + name + ": " +
                                  std::to_string(value) + " (expected >= 0 s or infinity)");
    }
  }
  const std::pair<const char*, std::optional<double>> margins[] = {
      {"required_margin", options.required_margin}, {"carry_margin", options.carry_margin}};
  for (const auto& [name, value] : margins) {
    if (value && !(std::isfinite(*value) && *value >= 1.0)) {
      throw std::invalid_argument(std::string("PlannerOptions::") + name + ": " +
                                  std::to_string(*value) + " (expected a finite number >= 1)");
    }
  }
  if (options.manipulation.carry_margin != ManipulationSettings{}.carry_margin) {
    throw std::invalid_argument(
        "PlannerOptions::manipulation.carry_margin: " +
        std::to_string(options.manipulation.carry_margin) +
        " (plan_task takes it from PlannerOptions::carry_margin or the scene's "
        "settings.stability.carry_margin: set one of those)");
  }
  validate(options.manipulation);
}

Candidate initial_configuration(const Scene& scene, const RobotModel& robot) {
  Candidate q0;
  q0.T_world_object = scene.initial.T_world_object;
  auto arm_joints = [&](const ArmJoints& given, const char* side) {
    Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
    if (given) {
      for (int i = 0; i < 7; ++i) q[i] = (*given)[static_cast<std::size_t>(i)];
    } else {
      for (const ArmChain& arm : robot.arms()) {
        if (arm.name == side) q = arm.neutral;
      }
    }
    return q;
  };
  q0.q_left = arm_joints(scene.initial.left_arm_rad, "left");
  q0.q_right = arm_joints(scene.initial.right_arm_rad, "right");
  q0.gripper_left_m = scene.initial.left_gripper_opening_m;
  q0.gripper_right_m = scene.initial.right_gripper_opening_m;
  // No environment or robot contact: the operation graph then charges the move away from q0
  // as a change (the paper's Table I counts it).
  q0.profile.gravity_dir_object = scene.initial.T_world_object.linear().transpose() *
                                  scene.environment.gravity_world_m_s2().normalized();
  return q0;
}

PlanResult plan_task(const Scene& scene, const PlannerOptions& options,
                     const PlanProgressCallback& progress) {
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  return plan_task(scene, robot, options, progress);
}

PlanResult plan_task(const Scene& scene, const RobotModel& robot, const PlannerOptions& options,
                     const PlanProgressCallback& progress) {
  validate(options);
  const auto t_start = Clock::now();
  const Deadline total(t_start, options.budgets.total_s);
  auto report = [&](const char* stage, double fraction, std::string detail) {
    if (progress) progress(PlanProgress{stage, std::clamp(fraction, 0.0, 1.0), std::move(detail)});
  };

  PlanResult out;
  Plan& plan = out.plan;
  plan.scene_file = scene.source_file.string();
  plan.scene_name = scene.source_file.stem().string();
  plan.operations = scene.task.operations;
  PlanStatistics& stats = plan.statistics;
  stats.operations = static_cast<int>(scene.task.operations.size());

  // Settings: the scene's unless the options override them.
  CandidateSamplerSettings sampler;
  sampler.resolution = options.resolution.value_or(scene.settings.sampler.resolution);
  sampler.seed = options.seed.value_or(scene.settings.sampler.seed);
  sampler.target_count = options.target_count;
  sampler.threads = options.threads;
  sampler.friction_edges = scene.settings.stability.friction_edges;
  plan.settings.strategy =
      options.strategy == FindStableMethod::containment ? "containment" : "naive";
  plan.settings.resolution = std::string(to_string(sampler.resolution));
  plan.settings.target_count = sampler.target_count;
  plan.settings.seed = sampler.seed;
  plan.settings.friction_model = std::string(to_string(scene.settings.stability.friction_model));
  StabilitySettings stability = scene.settings.stability;  // what the columns ask (Eq. 2)
  stability.required_margin = options.required_margin.value_or(stability.required_margin);
  plan.settings.required_margin = stability.required_margin;
  ManipulationSettings manipulation = options.manipulation;  // what the changes ask
  manipulation.carry_margin = options.carry_margin.value_or(stability.carry_margin);
  plan.settings.carry_margin = manipulation.carry_margin;

  const Candidate q0 = initial_configuration(scene, robot);
  plan.configurations.push_back(PlannedConfiguration{-1, q0});

  auto finish = [&](PlanStatus status, std::string message) -> PlanResult {
    out.status = status;
    out.message = std::move(message);
    plan.complete = status == PlanStatus::planned;
    if (!plan.complete && plan.incomplete_reason.empty()) plan.incomplete_reason = out.message;
    for (const Trajectory& trajectory : plan.trajectories) {
      for (const TrajectoryStep& step : trajectory.steps) {
        stats.trajectory_duration_s += step_duration_s(step);
      }
    }
    stats.total_s = seconds_between(t_start, Clock::now());
    return std::move(out);
  };
  auto add_stage_time = [&](const char* stage, double seconds) {
    stats.stage_times.push_back(StageTime{stage, seconds});
  };

  // ---- Alg. 1 line 1: sample Q_s.
  const StageClock sample_clock{"sample", Deadline(t_start, options.budgets.sample_s), total};
  report("sample", 0.0, "sampling candidates");
  const auto sample_start = Clock::now();
  SampledCandidates sampled;
  // The sampler has no stop request (its progress callback runs while its workers do), so its
  // budget is checked before and after it: a run overshoots the sample budget by at most one
  // sampling (seconds at the fine size), and then stops.
  const bool sampling_skipped = sample_clock.expired();
  if (!sampling_skipped) {
    const SamplerProgressCallback sampler_progress = [&](const SamplerProgress& p) {
      const double fraction =
          p.target > 0 ? static_cast<double>(p.kept) / static_cast<double>(p.target) : 1.0;
      report("sample", fraction,
             std::to_string(p.kept) + " of " + std::to_string(p.target) + " candidates kept, " +
                 std::to_string(p.evaluated) + " evaluated");
    };
    sampled = sample_candidates(SamplerInputs{scene.object, scene.environment, scene.task, &robot},
                                sampler, sampler_progress);
  }
  add_stage_time("sample", seconds_between(sample_start, Clock::now()));
  if (sampling_skipped || sample_clock.expired()) {
    plan.incomplete_reason =
        std::string(sampling_skipped ? "sampling not started: " : "sampling ran past ") +
        sample_clock.which() + "; no sequence, no motions";
    return finish(PlanStatus::budget_exhausted,
                  "budget exhausted in stage sample: " + plan.incomplete_reason);
  }
  stats.candidates = static_cast<int>(sampled.candidates.size());
  report("sample", 1.0, std::to_string(stats.candidates) + " candidates");

  // ---- Alg. 1 lines 2-3: the operation graph and its minimal sequence.
  const auto graph_start = Clock::now();
  const StageClock graph_clock{"graph", Deadline(graph_start, options.budgets.graph_s), total};
  report("graph", 0.0,
         std::string("building the operation graph (") + plan.settings.strategy + ")");
  StableSequenceSettings sequence_settings;
  sequence_settings.stability = stability;
  sequence_settings.find_stable.method = options.strategy;
  sequence_settings.find_stable.seed = sampler.seed;
  sequence_settings.threads = options.threads;
  const double gravity_mps2 = scene.environment.gravity_world_m_s2().norm();
  StableSequence sequence =
      plan_stable_sequence(sampled.candidates, sampled.access, q0, scene.object, scene.task,
                           gravity_mps2, sequence_settings);
  stats.searches = 1;
  stats.stability_solves = sequence.stats.solves;
  stats.baseline_changes = options.run_baseline && sequence.baseline.found()
                               ? configuration_changes(sequence.baseline)
                               : -1;
  double search_s = sequence.stats.search_s;
  add_stage_time("graph", seconds_between(graph_start, Clock::now()) - search_s);
  report("graph", 1.0,
         std::to_string(sequence.stats.solves) + " stability solves, " +
             std::to_string(sequence.graph.operations()) + " columns, " +
             std::to_string(sequence.graph.placements()) + " placements (q0's included)");

  if (sequence.proposed.status == SearchStatus::operation_impossible) {
    add_stage_time("search", search_s);
    const int k = sequence.proposed.impossible_operation;
    out.impossible_operation = k;
    out.best_margin = sequence.proposed.best_margin;
    const std::string& label = scene.task.operations[static_cast<std::size_t>(k)].label;
    std::string margin_text = std::isfinite(out.best_margin)
                                  ? "the best stability margin of an accessible candidate is " +
                                        number_text(out.best_margin) + " (" +
                                        number_text(stability.required_margin) +
                                        " is needed: the required margin)"
                                  : std::string("no accessible candidate holds it at any scale");
    return finish(PlanStatus::operation_impossible,
                  "operation " + std::to_string(k + 1) + " of " + std::to_string(stats.operations) +
                      " ('" + label + "', 0-based index " + std::to_string(k) +
                      ") has no stable, accessible candidate among the " +
                      std::to_string(stats.candidates) + ": " + margin_text);
  }

  // The plan's configurations and segments for a sequence (margins re-solved, Eq. 2).
  const ObjectMass mass{scene.object.mass_kg(), scene.object.com_object_m(), gravity_mps2};
  StabilityWorkspace stability_workspace;
  StabilityProblem problem;
  auto set_sequence = [&](const SearchResult& result) {
    plan.configurations.resize(1);
    plan.segments.clear();
    plan.trajectories.clear();
    for (const Segment& segment : result.segments) {
      const Candidate& q = sampled.candidates[static_cast<std::size_t>(segment.candidate)];
      plan.configurations.push_back(PlannedConfiguration{segment.candidate, q});
      PlanSegment planned;
      planned.configuration = static_cast<int>(plan.configurations.size()) - 1;
      planned.first_operation = segment.first_operation;
      planned.last_operation = segment.last_operation;
      for (int k = segment.first_operation; k <= segment.last_operation; ++k) {
        build_stability_problem(q.profile, scene.object.faces(), mass,
                                scene.task.operations[static_cast<std::size_t>(k)], problem);
        const StabilityResult margin = check_stability(
            problem, scene.settings.stability, stability_workspace, StabilityQuery{false, true});
        planned.margins.push_back(margin.margin);
      }
      plan.segments.push_back(std::move(planned));
    }
    stats.configuration_changes = configuration_changes(result);
  };

  SearchResult current = sequence.proposed;
  if (current.found()) set_sequence(current);
  if (graph_clock.expired()) {
    add_stage_time("search", search_s);
    plan.incomplete_reason = "the operation graph was built past " + graph_clock.which() +
                             "; the sequence is unchecked by motion planning (no trajectories)";
    return finish(PlanStatus::budget_exhausted,
                  "budget exhausted in stage graph: " + plan.incomplete_reason);
  }

  // ---- Alg. 1 lines 4-9: plan every configuration change; a change that cannot be planned
  // removes its link (lines 7-9) and the graph is searched again.
  const auto motion_start = Clock::now();
  const StageClock motion_clock{"motion", Deadline(motion_start, options.budgets.motion_s), total};
  // The sampler's collision rule, so that the candidates pass here as they passed there.
  const CollisionModel collision =
      make_manipulation_collision_model(robot, scene.object, scene.environment);
  PlacementCache placement_cache;  // placement-only sub-results shared by the changes
  ManipulationContext context{robot,         collision,
                              scene.object,  scene.environment,
                              sampled.sites, sampled.settings.gripper,
                              &q0.T_world_object};
  context.placement_cache = &placement_cache;
  IkCache ik_cache;  // restarting IK results shared by the changes
  context.ik_cache = &ik_cache;
  HoldCache hold_cache;  // robot-only stability verdicts shared by the changes
  context.hold_cache = &hold_cache;
  const MotionStageInputs motion_inputs{
      context, sampled.candidates, q0, manipulation, options.threads, motion_clock};
  std::map<std::pair<int, int>, ChangeRecord> memo;   // the changes the sequences asked for
  std::map<std::pair<int, int>, ChangeRecord> ahead;  // planned ahead, not asked for yet
  // Planning ahead spends idle workers' time, which a finite budget keeps for the changes asked.
  const bool plan_ahead = options.plan_ahead && !std::isfinite(options.budgets.motion_s) &&
                          !std::isfinite(options.budgets.total_s);
  SearchOptions search_options;
  std::vector<std::pair<int, int>> failed;  // in the order they were found
  int placement_pairs = 0;                  // placement pairs forbidden (placement-level failures)
  auto removal_text = [&]() {
    return std::to_string(stats.removed_links) + " removed links, " +
           std::to_string(placement_pairs) + " of them placement pairs (all their links removed; " +
           std::to_string(sequence.graph.placements()) + " placements)";
  };
  // The changes that could not be planned, in the order they were found (the first 30; a
  // count of the rest).
  auto failure_list = [&]() {
    constexpr std::size_t kListed = 30;
    std::string text;
    for (std::size_t i = 0; i < failed.size() && i < kListed; ++i) {
      const auto& change = failed[i];
      const ConfigChangeResult& r = memo.at(change).result;
      text += "\n  " + node_name(change.first) + " -> " + node_name(change.second) + ": " +
              to_string(r.status) + (r.message.empty() ? "" : ": " + r.message);
    }
    if (failed.size() > kListed) {
      text += "\n  ... and " + std::to_string(failed.size() - kListed) + " more";
    }
    return text;
  };
  auto motion_totals = [&]() {
    long long gravity_checks = 0;
    int motions = 0;
    for (const auto& entry : memo) {
      gravity_checks += entry.second.result.stability_solves;
      motions += entry.second.result.motions;
    }
    stats.motions = motions;
    stats.stability_solves = sequence.stats.solves + gravity_checks;
  };
  auto stop_motion_stage = [&]() {
    add_stage_time("search", search_s);
    add_stage_time("motion", seconds_between(motion_start, Clock::now()) -
                                 (search_s - sequence.stats.search_s));
    motion_totals();
  };

  const auto places_of = [&](const std::pair<int, int>& change) {
    return std::pair<int, int>{sequence.graph.placement(change.first),
                               sequence.graph.placement(change.second)};
  };
  const auto timed_search = [&](const SearchOptions& options) {
    const auto search_start = Clock::now();
    SearchResult result = sequence.graph.search(options);
    search_s += seconds_between(search_start, Clock::now());
    return result;
  };

  // Alg. 1 ran out of sequences: the plan keeps q0 only.
  auto no_feasible_sequence = [&](const std::string& message) {
    stop_motion_stage();
    plan.configurations.resize(1);
    plan.segments.clear();
    plan.trajectories.clear();
    stats.configuration_changes = 0;
    return finish(PlanStatus::no_feasible_sequence, message);
  };

  for (;;) {
    if (!current.found()) {
      return no_feasible_sequence(
          "no feasible sequence: every sequence of stable configurations needs a configuration "
          "change that could not be planned (" +
          removal_text() + ", " + std::to_string(stats.searches) + " searches):" + failure_list());
    }
    const std::vector<std::pair<int, int>> changes = changes_of(current);
    std::vector<std::pair<int, int>> pending;
    for (const auto& change : changes) {
      if (std::find(search_options.forbidden.begin(), search_options.forbidden.end(), change) !=
          search_options.forbidden.end()) {
        throw std::logic_error("plan_task: the search returned the forbidden link " +
                               node_name(change.first) + " -> " + node_name(change.second));
      }
      const std::pair<int, int> places = places_of(change);
      if (places.first != places.second &&
          std::find(search_options.forbidden_placements.begin(),
                    search_options.forbidden_placements.end(),
                    places) != search_options.forbidden_placements.end()) {
        throw std::logic_error("plan_task: the search returned a link of a forbidden placement "
                               "pair: " + node_name(change.first) + " -> " +
                               node_name(change.second));
      }
      if (memo.count(change) == 0) {
        const auto early = ahead.find(change);
        if (early != ahead.end()) {
          memo.insert(ahead.extract(early));  // planned ahead: this sequence asks for it now
        } else if (std::find(pending.begin(), pending.end(), change) == pending.end()) {
          pending.push_back(change);
        }
      }
    }
    const std::size_t known = changes.size() - pending.size();
    const std::string attempt = "sequence " + std::to_string(stats.searches) + ": ";
    report("motion", changes.empty() ? 1.0 : static_cast<double>(known) / changes.size(),
           attempt + std::to_string(changes.size()) + " configuration changes, " +
               std::to_string(known) + " known, planning " + std::to_string(pending.size()));
    // Workers the new changes leave idle plan ahead (PlannerOptions::plan_ahead): the new changes
    // of the sequence the search returns if every new change of this one fails, their placement
    // pairs too (the most common failure, no_transfer_grasp, removes them).
    std::vector<std::pair<int, int>> batch = pending;
    if (plan_ahead && !pending.empty() && static_cast<int>(pending.size()) < options.threads) {
      SearchOptions guess = search_options;
      for (const auto& change : pending) {
        guess.forbidden.push_back(change);
        const std::pair<int, int> places = places_of(change);
        if (places.first != places.second) guess.forbidden_placements.push_back(places);
      }
      const SearchResult next = timed_search(guess);
      if (next.found()) {
        for (const auto& change : changes_of(next)) {
          if (static_cast<int>(batch.size()) < options.threads && memo.count(change) == 0 &&
              ahead.count(change) == 0 &&
              std::find(batch.begin(), batch.end(), change) == batch.end()) {
            batch.push_back(change);
          }
        }
      }
    }
    std::map<std::pair<int, int>, ChangeRecord> planned;
    plan_changes(motion_inputs, batch, planned, [&](std::size_t done) {
      done = std::min(done, pending.size());
      report("motion", changes.empty() ? 1.0 : static_cast<double>(known + done) / changes.size(),
             attempt + std::to_string(known + done) + " of " + std::to_string(changes.size()) +
                 " configuration changes tried");
    });
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const auto it = planned.find(batch[i]);
      if (it == planned.end()) continue;  // not started: the budget ran out
      (i < pending.size() ? memo : ahead).insert(planned.extract(it));
    }

    // The changes of this sequence, in order: the planned prefix gives the trajectories.
    bool budget_cut = false;
    std::vector<std::pair<int, int>> new_failures;
    plan.trajectories.clear();
    bool prefix = true;
    for (std::size_t j = 0; j < changes.size(); ++j) {
      const auto it = memo.find(changes[j]);
      if (it == memo.end()) {
        budget_cut = true;
        prefix = false;
        continue;
      }
      const ChangeRecord& record = it->second;
      if (record.result.ok()) {
        if (prefix) {
          plan.trajectories.push_back(
              Trajectory{static_cast<int>(j), static_cast<int>(j) + 1, record.result.steps});
        }
        continue;
      }
      prefix = false;
      if (record.capped && motion_clock.expired()) {
        budget_cut = true;  // cut by the budget, not proven impossible: keep the link
        continue;
      }
      // (A sequence may hold the same change twice.)
      if (std::find(new_failures.begin(), new_failures.end(), changes[j]) == new_failures.end()) {
        new_failures.push_back(changes[j]);
      }
    }
    if (budget_cut) {
      stop_motion_stage();
      plan.incomplete_reason = "motion planning stopped by " + motion_clock.which() + ": " +
                               std::to_string(plan.trajectories.size()) + " of " +
                               std::to_string(changes.size()) +
                               " configuration changes of the current sequence have trajectories";
      return finish(PlanStatus::budget_exhausted,
                    "budget exhausted in stage motion: " + plan.incomplete_reason);
    }
    if (new_failures.empty()) break;  // every change planned: done

    // Lines 7-9: remove the links that could not be planned and search again; a
    // placement-level failure removes every link between its two placements.
    for (const auto& change : new_failures) {
      const ConfigChangeResult& failure = memo.at(change).result;
      out.removed_links.push_back(RemovedLink{change.first, change.second, failure.status,
                                              placement_level(failure), failure.message,
                                              failure.planning_s});
      if (placement_level(failure)) {
        const std::pair<int, int> places = places_of(change);
        if (places.first != places.second &&
            std::find(search_options.forbidden_placements.begin(),
                      search_options.forbidden_placements.end(),
                      places) == search_options.forbidden_placements.end()) {
          search_options.forbidden_placements.push_back(places);
          ++placement_pairs;
        }
      }
      search_options.forbidden.push_back(change);
      failed.push_back(change);
      ++stats.removed_links;
    }
    if (stats.removed_links > options.max_removed_links) {
      return no_feasible_sequence("no feasible sequence: gave up after " + removal_text() +
                                  " (max_removed_links " +
                                  std::to_string(options.max_removed_links) +
                                  "); changes that could not be planned:" + failure_list());
    }
    current = timed_search(search_options);  // Alg. 1 line 3 again
    ++stats.searches;
    report("search", 1.0,
           "search " + std::to_string(stats.searches) + " after " +
               removal_text() + ": " + to_string(current.status));
    if (current.found()) set_sequence(current);
    if (total.expired()) {
      stop_motion_stage();
      plan.trajectories.clear();
      plan.incomplete_reason = "stopped by the total budget (" + number_text(total.budget_s()) +
                               " s) after a re-search; the sequence has no trajectories";
      return finish(PlanStatus::budget_exhausted,
                    "budget exhausted in stage search: " + plan.incomplete_reason);
    }
  }

  stop_motion_stage();
  report("motion", 1.0, "all configuration changes planned");
  return finish(PlanStatus::planned, "planned");
}

}  // namespace holdfast
