// `holdfast plan SCENE.yaml [-o plan.json] [--strategy containment|naive]
//  [--resolution coarse|medium|fine] [--candidates N] [--seed S] [--required-margin M]
//  [--carry-margin M] [--threads N]
//  [--time-budget S] [--stage-budget sample=S,graph=S,motion=S] [--motion-budget S]
//  [--stats FILE] [--explain] [--render-dir DIR | --no-render] [--publish ...]`: the whole planner (Alg. 1,
//  plan_task in planner.hpp) on one scene.
//
// Progress per stage goes to stderr (a line per stage change, at most two a second within a
// stage), the summary to stdout. Exit codes: 0 planned and the plan written (atomically) to
// -o; 1 an impossible operation, no feasible sequence or a budget ran out: the message on
// stderr, the incomplete plan written to <stem of -o>.incomplete.json (the -o file is never
// touched); 2 bad input. plan.json holds no wall-clock figures (it is byte-identical for the
// same scene, settings and seed); --stats writes them (with every removed link: its candidates,
// status, message and time); --explain prints why each removed link failed. After a successful plan its pictures and
// 3-D viewer (holdfast render, view/render.hpp) go to <stem of -o>-render/ beside it, or to
// --render-dir; a rendering problem is reported and does not change the exit code. --publish
// then publishes the plan on DDS (publish.hpp) and waits, bounded, for subscribers to
// acknowledge it; exit 1 when they did not.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "holdfast/command.hpp"
#include "holdfast/publish.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/output_file.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/plan/planner.hpp"
#include "holdfast/view/render.hpp"

namespace holdfast::app {
namespace {

// The whole of `text` as a finite number, else NaN.
double finite_number(const std::string& text) {
  std::size_t used = 0;
  double value = std::numeric_limits<double>::quiet_NaN();
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  return used != 0 && used == text.size() && std::isfinite(value)
             ? value
             : std::numeric_limits<double>::quiet_NaN();
}

// A budget in seconds: a finite number > 0.
double parse_seconds(const std::string& text, const std::string& key) {
  const double value = finite_number(text);
  if (!(value > 0.0)) {
    throw InputError("", key, "'" + text + "' is not a time in seconds (expected a number > 0)");
  }
  return value;
}

// A safety factor (--required-margin, --carry-margin): a finite number >= 1.
double parse_margin(const std::string& text, const std::string& key, const std::string& what) {
  const double value = finite_number(text);
  if (!(value >= 1.0)) {
    throw InputError("", key, "'" + text + "' is not " + what + " (expected a number >= 1)");
  }
  return value;
}

// --stage-budget sample=S,graph=S,motion=S (any subset, any order).
void parse_stage_budgets(const std::string& text, PlanBudgets& budgets) {
  std::stringstream stream(text);
  std::string item;
  bool any = false;
  while (std::getline(stream, item, ',')) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string name = item.substr(0, eq);
    if (eq == std::string::npos || (name != "sample" && name != "graph" && name != "motion")) {
      throw InputError("", "--stage-budget",
                       "'" + item + "' is not a stage budget (expected sample=S, graph=S or "
                       "motion=S, comma-separated)");
    }
    const double seconds = parse_seconds(item.substr(eq + 1), "--stage-budget " + name);
    (name == "sample" ? budgets.sample_s : name == "graph" ? budgets.graph_s : budgets.motion_s) =
        seconds;
    any = true;
  }
  if (!any) throw InputError("", "--stage-budget", "'" + text + "' names no stage budget");
}

double stage_seconds(const PlanStatistics& stats, const std::string& stage) {
  double seconds = 0.0;
  for (const StageTime& t : stats.stage_times) {
    if (t.stage == stage) seconds += t.seconds;
  }
  return seconds;
}

// One line per planned configuration (like `holdfast bench --show-plan`): where the object
// rests, what the grippers do, which operations it holds the object for.
std::string describe_sequence(const Scene& scene, const Plan& plan) {
  std::ostringstream text;
  char line[256];
  const auto& faces = scene.environment.support_faces();
  for (const PlanSegment& segment : plan.segments) {
    const PlannedConfiguration& c =
        plan.configurations[static_cast<std::size_t>(segment.configuration)];
    const Eigen::Vector3d p = c.q.T_world_object.translation();
    const double yaw =
        std::atan2(c.q.T_world_object.linear()(1, 0), c.q.T_world_object.linear()(0, 0));
    std::snprintf(line, sizeof(line),
                  "  q%d (candidate %d): object at (%.3f, %.3f, %.3f) m, yaw %.2f rad, on",
                  segment.configuration, c.candidate, p.x(), p.y(), p.z(), yaw);
    text << line;
    for (const EnvironmentContact& contact : c.q.profile.environment) {
      const SupportFace& face = faces[static_cast<std::size_t>(contact.support_face)];
      text << " " << scene.environment.structures()[face.structure_index].name << " ("
           << to_string(face.side) << " face)";
    }
    if (c.q.profile.robot.empty()) text << "; no gripper";
    for (const RobotContact& contact : c.q.profile.robot) {
      text << "; " << to_string(contact.arm) << " " << to_string(contact.kind) << " at site "
           << contact.site;
    }
    double lowest = std::numeric_limits<double>::infinity();
    for (double m : segment.margins) lowest = std::min(lowest, m);
    std::snprintf(line, sizeof(line), " (lowest margin %.2f)", lowest);
    text << "\n      holds operations " << segment.first_operation + 1 << "-"
         << segment.last_operation + 1 << ": "
         << plan.operations[static_cast<std::size_t>(segment.first_operation)].label << " ... "
         << plan.operations[static_cast<std::size_t>(segment.last_operation)].label << line
         << "\n";
  }
  return text.str();
}

// "; 33 no_transfer_grasp, 22 ik_failed" (statuses in the order first met), or "".
std::string removal_tally(const std::vector<RemovedLink>& removed) {
  std::vector<std::pair<ConfigChangeStatus, int>> counts;
  for (const RemovedLink& link : removed) {
    auto it = std::find_if(counts.begin(), counts.end(),
                           [&](const auto& c) { return c.first == link.status; });
    if (it == counts.end()) it = counts.insert(counts.end(), {link.status, 0});
    ++it->second;
  }
  std::string text;
  for (const auto& [status, n] : counts)
    text += (text.empty() ? "; " : ", ") + std::to_string(n) + " " + to_string(status);
  return text;
}

// `holdfast plan --explain`: why each removed link could not be planned.
void print_removed_links(const std::vector<RemovedLink>& removed, std::ostream& os) {
  const auto name = [](int candidate) {
    return candidate < 0 ? std::string("q0") : "candidate " + std::to_string(candidate);
  };
  os << "removed links (Alg. 1 lines 7-9), in the order removed:\n";
  char time[32];
  for (std::size_t i = 0; i < removed.size(); ++i) {
    const RemovedLink& link = removed[i];
    std::snprintf(time, sizeof(time), "%.2f s", link.planning_s);
    os << "  " << i + 1 << ". " << name(link.from_candidate) << " -> " << name(link.to_candidate)
       << ": " << to_string(link.status)
       << (link.placement_pair ? " (every link between the two placements removed)" : "")
       << ", " << time << ": " << link.message << "\n";
  }
}

void print_summary(const Scene& scene, const PlanResult& result, std::ostream& os) {
  const Plan& plan = result.plan;
  const PlanStatistics& s = plan.statistics;
  char line[320];
  os << "scene: " << plan.scene_name << " (" << plan.scene_file << ")\n";
  os << "settings: " << plan.settings.strategy << ", " << plan.settings.resolution
     << (plan.settings.target_count > 0
             ? " (" + std::to_string(plan.settings.target_count) + " candidates)"
             : std::string())
     << ", seed " << plan.settings.seed << ", " << plan.settings.friction_model
     << " friction model, required margin " << plan.settings.required_margin;
  if (plan.settings.carry_margin) os << ", carry margin " << *plan.settings.carry_margin;
  os << "\n";
  os << "status: " << to_string(result.status) << "\n";
  os << "candidates: " << s.candidates << "\n";
  os << "operations: " << s.operations << "\n";
  os << "configuration changes: " << s.configuration_changes << " proposed, baseline "
     << (s.baseline_changes >= 0 ? std::to_string(s.baseline_changes) : std::string("n/a"))
     << "\n";
  os << "removed links: " << s.removed_links << " (" << s.searches << " searches"
     << removal_tally(result.removed_links) << ")\n";
  os << "motions: " << s.motions << "\n";
  std::snprintf(line, sizeof(line), "trajectory duration: %.2f s\n", s.trajectory_duration_s);
  os << line;
  std::snprintf(line, sizeof(line),
                "time per stage: sample %.3f s, graph %.3f s, search %.4f s, motion %.3f s; "
                "total %.3f s\n",
                stage_seconds(s, "sample"), stage_seconds(s, "graph"), stage_seconds(s, "search"),
                stage_seconds(s, "motion"), s.total_s);
  os << line;
  os << "stability solves: " << s.stability_solves << "\n";
  if (!plan.segments.empty()) os << "sequence:\n" << describe_sequence(scene, plan);
  const std::vector<RiskyPressSlide> risky =
      risky_press_slides(plan, scene.object.com_object_m());
  if (!risky.empty()) {
    os << "warning: one fingertip press cannot make " << risky.size() << " planned slide"
       << (risky.size() == 1 ? "" : "s")
       << ": a press applies no torque, and these turn the object or drag it off the line "
          "through its centre of mass; expect the object not to follow (holdfast verify "
          "replays every slide)\n";
    for (const RiskyPressSlide& slide : risky) {
      os << "  trajectory " << slide.trajectory << " step " << slide.step << ": "
         << describe(slide) << "\n";
    }
  }
}

// The plan's pictures and viewer beside it (issue 8). A plan that was planned and written is the
// result; a picture that cannot be written is a note on stderr, not a failure of the plan.
void render_next_to(const Plan& plan, const Scene& scene, const RobotModel& robot,
                    const std::filesystem::path& plan_file, const std::string& render_dir) {
  RenderOptions options;
  options.output_dir = render_dir.empty()
                           ? plan_file.parent_path() / (plan_file.stem().string() + "-render")
                           : std::filesystem::path(render_dir);
  try {
    std::filesystem::create_directories(options.output_dir);
    const RenderResult rendered = render_plan(plan, scene, robot, options);
    std::cout << "pictures and viewer in " << options.output_dir.string() << "/:";
    for (const RenderedFile& file : rendered.files) {
      std::cout << " " << file.path.filename().string();
    }
    std::cout << "\n";
    for (const std::string& note : rendered.notes) std::cerr << "holdfast plan: " << note << "\n";
  } catch (const std::exception& error) {
    std::cerr << "holdfast plan: pictures not written to " << options.output_dir.string() << ": "
              << error.what() << "\n";
  }
}

nlohmann::json removed_json(const std::vector<RemovedLink>& removed) {
  nlohmann::json out = nlohmann::json::array();
  for (const RemovedLink& link : removed) {
    out.push_back({{"from_candidate", link.from_candidate},
                   {"to_candidate", link.to_candidate},
                   {"status", to_string(link.status)},
                   {"placement_pair", link.placement_pair},
                   {"planning_s", link.planning_s},
                   {"message", link.message}});
  }
  return out;
}

nlohmann::json stats_json(const PlanResult& result, const std::string& plan_path) {
  const PlanStatistics& s = result.plan.statistics;
  nlohmann::json stages = nlohmann::json::object();
  for (const StageTime& t : s.stage_times) {
    stages[t.stage] = stages.value(t.stage, 0.0) + t.seconds;
  }
  return {{"scene", result.plan.scene_file},
          {"status", to_string(result.status)},
          {"plan", plan_path},
          {"total_s", s.total_s},
          {"stage_s", stages},
          {"candidates", s.candidates},
          {"operations", s.operations},
          {"configuration_changes", s.configuration_changes},
          {"baseline_changes", s.baseline_changes},
          {"removed_links", s.removed_links},
          {"removed", removed_json(result.removed_links)},
          {"searches", s.searches},
          {"motions", s.motions},
          {"stability_solves", s.stability_solves},
          {"trajectory_duration_s", s.trajectory_duration_s}};
}

}  // namespace

Command register_plan(CLI::App& app) {
  struct Options {
    std::string scene;
    std::string output = "plan.json";
    std::string strategy = "containment";
    std::string resolution;
    std::size_t candidates = 0;
    std::optional<std::uint64_t> seed;
    int threads = 2;
    int max_removed_links = PlannerOptions{}.max_removed_links;
    std::string time_budget;
    std::string stage_budget;
    std::string motion_budget;
    std::string stats;
    std::string render_dir;
    bool no_render = false;
    bool explain = false;
    std::string required_margin;
    std::string carry_margin;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Plan a task (Alg. 1): sample candidates, build and search the operation graph, "
              "plan every configuration change; write plan.json");
  sub->add_option("scene", opt->scene, "Scene file (YAML)")->required();
  sub->add_option("-o,--output", opt->output, "Plan file to write (on success)")
      ->capture_default_str();
  sub->add_option("--strategy", opt->strategy,
                  "FindStableConfigs: containment (Alg. 3) or naive (Alg. 2)")
      ->capture_default_str();
  sub->add_option("--resolution", opt->resolution,
                  "coarse | medium | fine (about 144, 560, 1172 candidates); default: the "
                  "scene's setting");
  sub->add_option("--candidates", opt->candidates,
                  "Keep N candidates instead of the resolution's count");
  sub->add_option("--seed", opt->seed, "Seed (default: the scene's setting)");
  sub->add_option("--required-margin", opt->required_margin,
                  "Stability margin every configuration must have for its operations, >= 1 "
                  "(a safety factor; default: the scene's settings.stability.required_margin)");
  sub->add_option("--carry-margin", opt->carry_margin,
                  "Factor on the object's weight (and a carry's inertia) a grasp carrying it "
                  "alone must hold, >= 1 (default: the scene's settings.stability.carry_margin)");
  sub->add_option("--threads", opt->threads, "Worker threads (the plan does not depend on it)")
      ->capture_default_str();
  sub->add_option("--max-removed-links", opt->max_removed_links,
                  "Give up (no feasible sequence) after this many changes could not be planned "
                  "(Alg. 1 lines 7-9)")
      ->capture_default_str();
  sub->add_option("--time-budget", opt->time_budget, "Total wall-clock budget (s)");
  sub->add_option("--stage-budget", opt->stage_budget,
                  "Per-stage budgets (s): sample=S,graph=S,motion=S (any of them)");
  sub->add_option("--motion-budget", opt->motion_budget,
                  "Planning time per arm motion (s; default 1)");
  sub->add_option("--stats", opt->stats, "Also write the wall-clock figures as JSON to this file");
  sub->add_option("--render-dir", opt->render_dir,
                  "Folder for the plan's pictures and viewer.html (default: <stem of -o>-render "
                  "beside the plan; created if missing)");
  sub->add_flag("--no-render", opt->no_render, "Do not write pictures and viewer.html");
  sub->add_flag("--explain", opt->explain,
                "Also print why each removed link (a configuration change that could not be "
                "planned) failed");
  auto publish = std::make_shared<PublishOptions>();
  add_publish_options(*sub, *publish);

  return {sub, [opt, publish]() -> int {
            PlannerOptions options;
            if (opt->strategy == "containment") {
              options.strategy = FindStableMethod::containment;
            } else if (opt->strategy == "naive") {
              options.strategy = FindStableMethod::naive;
            } else {
              throw InputError("", "--strategy",
                               "'" + opt->strategy +
                                   "' is not a strategy (expected containment or naive)");
            }
            if (!opt->resolution.empty()) {
              options.resolution = sampler_resolution_from_string(opt->resolution);
              if (!options.resolution) {
                throw InputError("", "--resolution",
                                 "'" + opt->resolution +
                                     "' is not a resolution (expected coarse, medium or fine)");
              }
            }
            options.target_count = opt->candidates;
            options.seed = opt->seed;
            if (!opt->required_margin.empty()) {
              options.required_margin =
                  parse_margin(opt->required_margin, "--required-margin", "a stability margin");
            }
            if (!opt->carry_margin.empty()) {
              options.carry_margin =
                  parse_margin(opt->carry_margin, "--carry-margin", "a carry margin");
            }
            if (opt->threads < 1) {
              throw InputError("", "--threads",
                               std::to_string(opt->threads) +
                                   " is not a thread count (expected >= 1)");
            }
            options.threads = opt->threads;
            if (opt->max_removed_links < 0) {
              throw InputError("", "--max-removed-links",
                               std::to_string(opt->max_removed_links) +
                                   " is not a count (expected >= 0)");
            }
            options.max_removed_links = opt->max_removed_links;
            if (!opt->time_budget.empty()) {
              options.budgets.total_s = parse_seconds(opt->time_budget, "--time-budget");
            }
            if (!opt->stage_budget.empty()) parse_stage_budgets(opt->stage_budget, options.budgets);
            if (!opt->motion_budget.empty()) {
              options.manipulation.motion.planning_time_s =
                  parse_seconds(opt->motion_budget, "--motion-budget");
            }

            const std::filesystem::path output(opt->output);
            const std::filesystem::path incomplete =
                output.parent_path() / (output.stem().string() + ".incomplete.json");
            for (const auto& [path, key] :
                 {std::make_pair(output, std::string("-o")),
                  std::make_pair(std::filesystem::path(opt->stats), std::string("--stats"))}) {
              if (path.empty()) continue;
              const std::filesystem::path folder = path.parent_path();
              if (!folder.empty() && !std::filesystem::is_directory(folder)) {
                throw InputError(path.string(), key,
                                 "the folder '" + folder.string() + "' does not exist");
              }
              if (std::filesystem::is_directory(path)) {
                throw InputError(path.string(), key, "is a folder, not a file name");
              }
            }

            const Scene scene = load_scene(opt->scene);
            const RobotModel robot = load_urdf_file(scene.urdf_path.string());

            // A line per stage update, not a flood: every change of stage is shown; within a
            // stage (sampling reports per chunk, motions per change and per re-search) at most
            // a line every half second.
            struct Shown {
              std::string stage;
              std::chrono::steady_clock::time_point at;
            };
            auto shown = std::make_shared<Shown>();
            const PlanProgressCallback progress = [shown](const PlanProgress& p) {
              const auto now = std::chrono::steady_clock::now();
              if (p.stage == shown->stage && now - shown->at < std::chrono::milliseconds(500)) {
                return;
              }
              shown->stage = p.stage;
              shown->at = now;
              std::fprintf(stderr, "plan: %-6s %3.0f%%  %s\n", p.stage.c_str(), 100.0 * p.fraction,
                           p.detail.c_str());
            };
            const PlanResult result = plan_task(scene, robot, options, progress);

            std::string written;
            if (result.ok()) {
              write_plan_file(result.plan, output);  // atomic: temporary file + rename
              written = output.string();
            } else {
              write_plan_file(result.plan, incomplete);
              written = incomplete.string();
            }
            if (!opt->stats.empty()) {
              write_file_atomically(opt->stats, stats_json(result, written).dump(1) + "\n");
            }
            print_summary(scene, result, std::cout);
            if (opt->explain && !result.removed_links.empty())
              print_removed_links(result.removed_links, std::cout);
            if (result.ok()) {
              std::cout << "plan written to " << written << "\n";
              if (!opt->no_render) render_next_to(result.plan, scene, robot, output, opt->render_dir);
              if (publish->enabled) return publish_plan(result.plan, *publish, std::cout);
              return kOk;
            }
            std::cout << "incomplete plan written to " << written << " (" << opt->output
                      << " not written)\n";
            std::cerr << "holdfast plan: " << to_string(result.status) << ": " << result.message
                      << "\n";
            return kFailed;
          }};
}

}  // namespace holdfast::app
