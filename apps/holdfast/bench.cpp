// `holdfast bench`: reproduces the paper's Tables I-III on the example tasks.
//
// For each task and Q_s size: sample the candidates (Alg. 1 line 1), build the operation graph
// with naive (Alg. 2) and containment-based (Alg. 3) FindStableConfigs, search it (line 3), and
// run the paper's baseline on the same columns. Times are medians over --repeat runs; solve
// counts are deterministic. Motion planning (lines 5-9) is not part of these figures. The
// stability checks use the paper's corner friction model unless --friction-model names another
// (the scenes' own friction_model setting is not used), and the paper's verdict, margin >= 1 (not
// the scenes' stability.required_margin).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "holdfast/command.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/output_file.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/planner.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stable_sequence.hpp"

namespace holdfast::app {
namespace {

const std::vector<std::string> kTasks = {"rectangle_cut", "stool", "chair_assembly", "wave_cut"};

struct Size {
  std::string label;  // "coarse" ... or the target count
  SamplerResolution resolution = SamplerResolution::medium;
  std::size_t target = 0;
};

struct MethodFigures {
  double graph_s = 0.0;
  double containment_graph_s = 0.0;
  long long solves = 0;
  long long activated = 0;
  long long blocked = 0;
  long long fewest_solves = -1;  // the fewest any pick order could need (containment only)
};

struct Row {
  std::string task;
  std::string size;
  int candidates = 0;
  int operations = 0;
  double sampling_s = 0.0;
  int baseline_changes = -1;  // -1: the task is impossible on this Q_s
  int proposed_changes = -1;
  int impossible_operation = -1;
  double impossible_best_margin = 0.0;  // of that operation, over the accessible candidates
  MethodFigures naive, containment;
  double search_s = 0.0;
  bool naive_matches = true;  // both methods gave the same plan
  double total_planning_s = 0.0;
  std::string sequence;  // the proposed sequence, described (for --show-plan)
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

Size parse_size(const std::string& text) {
  Size size;
  size.label = text;
  if (const auto r = sampler_resolution_from_string(text)) {
    size.resolution = *r;
    return size;
  }
  std::size_t used = 0;
  unsigned long long n = 0;
  try {
    n = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n == 0) {
    throw InputError("", "--sizes",
                     "'" + text + "' is not a size (expected coarse, medium, fine or a count > 0)");
  }
  size.target = static_cast<std::size_t>(n);
  size.resolution = SamplerResolution::fine;
  return size;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string machine_description() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  std::ifstream meminfo("/proc/meminfo");
  double mem_gib = 0.0;
  while (std::getline(meminfo, line)) {
    if (line.rfind("MemTotal:", 0) == 0) {
      mem_gib = std::stod(line.substr(9)) / (1024.0 * 1024.0);
      break;
    }
  }
  char text[256];
  std::snprintf(text, sizeof(text), "%s, %u cores, %.0f GiB", model.c_str(),
                std::thread::hardware_concurrency(), mem_gib);
  return text;
}

// One line per configuration of a sequence: where the object rests, what the grippers do, and
// which operations it holds the object for.
std::string describe_sequence(const Scene& scene, const SampledCandidates& sampled,
                              const SearchResult& result) {
  std::ostringstream text;
  const auto& faces = scene.environment.support_faces();
  const auto& operations = scene.task.operations;
  char line[256];
  for (std::size_t j = 0; j < result.segments.size(); ++j) {
    const Segment& segment = result.segments[j];
    const Candidate& q = sampled.candidates[static_cast<std::size_t>(segment.candidate)];
    const Eigen::Vector3d p = q.T_world_object.translation();
    const double yaw = std::atan2(q.T_world_object.linear()(1, 0), q.T_world_object.linear()(0, 0));
    std::snprintf(line, sizeof(line), "q%zu (candidate %d): object at (%.3f, %.3f, %.3f) m, yaw %.2f rad, on",
                  j + 1, segment.candidate, p.x(), p.y(), p.z(), yaw);
    text << line;
    for (const EnvironmentContact& contact : q.profile.environment) {
      const SupportFace& face = faces[static_cast<std::size_t>(contact.support_face)];
      text << " " << scene.environment.structures()[face.structure_index].name << " ("
           << to_string(face.side) << " face)";
    }
    if (q.profile.robot.empty()) text << "; no gripper";
    for (const RobotContact& contact : q.profile.robot) {
      text << "; " << to_string(contact.arm) << " " << to_string(contact.kind) << " at site "
           << contact.site;
    }
    text << "\n    holds operations " << segment.first_operation + 1 << "-"
         << segment.last_operation + 1 << ": "
         << operations[static_cast<std::size_t>(segment.first_operation)].label << " ... "
         << operations[static_cast<std::size_t>(segment.last_operation)].label << "\n";
  }
  return text.str();
}

Row run_row(const Scene& scene, const RobotModel& robot, const std::string& task, const Size& size,
            int repeat, std::uint64_t seed, int threads, FrictionModel friction_model) {
  Row row;
  row.task = task;
  row.size = size.label;
  row.operations = static_cast<int>(scene.task.operations.size());

  CandidateSamplerSettings sampler;
  sampler.resolution = size.resolution;
  sampler.target_count = size.target;
  sampler.seed = seed;
  sampler.threads = threads;
  sampler.friction_edges = scene.settings.stability.friction_edges;
  std::fprintf(stderr, "bench: %s %s: sampling...", task.c_str(), size.label.c_str());
  std::fflush(stderr);
  const SampledCandidates sampled = sample_candidates(
      SamplerInputs{scene.object, scene.environment, scene.task, &robot}, sampler);
  row.candidates = static_cast<int>(sampled.candidates.size());
  row.sampling_s = sampled.counts.wall_s;
  std::fprintf(stderr, " %d candidates in %.2f s;", row.candidates, row.sampling_s);

  const Candidate q0 = initial_configuration(scene, robot);
  const double gravity_mps2 = scene.environment.gravity_world_m_s2().norm();
  auto run_method = [&](FindStableMethod method, MethodFigures& figures) {
    StableSequenceSettings settings;
    settings.stability = scene.settings.stability;
    settings.stability.friction_model = friction_model;
    settings.stability.required_margin = 1.0;  // the paper's verdict, as the tables count it
    settings.find_stable.method = method;
    settings.find_stable.seed = seed;
    settings.measure_fewest_solves = method == FindStableMethod::containment;
    std::vector<double> graph_s, containment_s, search_s;
    SearchResult proposed, baseline;
    for (int r = 0; r < repeat; ++r) {
      const StableSequence result = plan_stable_sequence(
          sampled.candidates, sampled.access, q0, scene.object, scene.task, gravity_mps2, settings);
      graph_s.push_back(result.stats.graph_s);
      containment_s.push_back(result.stats.containment_graph_s);
      search_s.push_back(result.stats.search_s);
      figures.solves = result.stats.solves;
      figures.activated = result.stats.activated;
      figures.blocked = result.stats.blocked;
      figures.fewest_solves = result.stats.fewest_solves;
      proposed = result.proposed;
      baseline = result.baseline;
    }
    figures.graph_s = median(graph_s);
    figures.containment_graph_s = median(containment_s);
    return std::make_tuple(proposed, baseline, median(search_s));
  };

  const auto [proposed, baseline, search_s] =
      run_method(FindStableMethod::containment, row.containment);
  const auto [naive_proposed, naive_baseline, naive_search_s] =
      run_method(FindStableMethod::naive, row.naive);
  (void)naive_baseline;
  (void)naive_search_s;
  row.search_s = search_s;
  row.naive_matches = naive_proposed.found() == proposed.found() &&
                      naive_proposed.total_weight == proposed.total_weight &&
                      naive_proposed.switches == proposed.switches;
  if (proposed.found()) {
    row.proposed_changes = configuration_changes(proposed);
    row.baseline_changes = configuration_changes(baseline);
    row.sequence = describe_sequence(scene, sampled, proposed);
  } else {
    row.impossible_operation = proposed.impossible_operation;
    row.impossible_best_margin = proposed.best_margin;
  }
  row.total_planning_s = row.sampling_s + row.containment.graph_s + row.search_s;
  std::fprintf(stderr, " naive %.4f s (%lld solves), containment %.4f s (%lld solves)\n",
               row.naive.graph_s, row.naive.solves, row.containment.graph_s,
               row.containment.solves);
  return row;
}

nlohmann::json row_json(const Row& row) {
  auto changes = [](int n) { return n < 0 ? nlohmann::json(nullptr) : nlohmann::json(n); };
  return {
      {"task", row.task},
      {"size", row.size},
      {"candidates", row.candidates},
      {"operations", row.operations},
      {"baseline_changes", changes(row.baseline_changes)},
      {"proposed_changes", changes(row.proposed_changes)},
      {"impossible_operation", row.impossible_operation < 0 ? nlohmann::json(nullptr)
                                                            : nlohmann::json(row.impossible_operation)},
      {"impossible_best_margin", row.impossible_operation < 0 || !std::isfinite(row.impossible_best_margin)
                                     ? nlohmann::json(nullptr)
                                     : nlohmann::json(row.impossible_best_margin)},
      {"naive", {{"graph_s", row.naive.graph_s}, {"solves", row.naive.solves}}},
      {"containment",
       {{"graph_s", row.containment.graph_s},
        {"solves", row.containment.solves},
        {"activated", row.containment.activated},
        {"blocked", row.containment.blocked},
        {"fewest_solves", row.containment.fewest_solves},
        {"containment_graph_s", row.containment.containment_graph_s}}},
      {"solve_ratio", row.containment.solves > 0
                          ? static_cast<double>(row.naive.solves) / row.containment.solves
                          : 0.0},
      {"sampling_s", row.sampling_s},
      {"search_s", row.search_s},
      {"total_planning_s", row.total_planning_s},
      {"methods_agree", row.naive_matches},
  };
}

std::string markdown(const std::vector<Row>& rows, const std::string& machine, int repeat,
                     FrictionModel friction_model) {
  std::ostringstream md;
  char cell[160];
  md << "Machine: " << machine << "; times are medians of " << repeat
     << " runs, single-threaded graph building; friction model " << to_string(friction_model)
     << ".\n\n";
  md << "**Table I: configuration changes, baseline vs proposed**\n\n"
     << "| task | Q_s size | candidates | baseline | proposed |\n|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    auto changes = [&](int n) {
      if (n >= 0) return std::to_string(n);
      char text[96];
      std::snprintf(text, sizeof(text), "impossible (op %d, best margin %.2f)",
                    r.impossible_operation, r.impossible_best_margin);
      return std::string(text);
    };
    md << "| " << r.task << " | " << r.size << " | " << r.candidates << " | "
       << changes(r.baseline_changes) << " | " << changes(r.proposed_changes) << " |\n";
  }
  md << "\n**Table II: building the operation graph (s), stability solves, total planning (s)**\n\n"
     << "| task | candidates | Plan-N graph | Plan-N solves | Plan-Cont graph | Plan-Cont solves |"
        " solve ratio | fewest possible (ratio) | total planning |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  auto ratio = [](long long naive, long long solves) {
    return solves > 0 ? double(naive) / double(solves) : 0.0;
  };
  for (const Row& r : rows) {
    std::snprintf(cell, sizeof(cell),
                  "| %s | %d | %.4f | %lld | %.4f | %lld | %.1f | %lld (%.1f) | %.3f |\n",
                  r.task.c_str(), r.candidates, r.naive.graph_s, r.naive.solves,
                  r.containment.graph_s, r.containment.solves,
                  ratio(r.naive.solves, r.containment.solves), r.containment.fewest_solves,
                  ratio(r.naive.solves, r.containment.fewest_solves), r.total_planning_s);
    md << cell;
  }
  md << "\n\"Fewest possible\": the solves an oracle pick order would need (one per minimal "
        "stable and per maximal unstable class of each column; no pick order can do with fewer), "
        "and the solve ratio it would reach.\n";
  md << "\n**Table III: building the containment graph (s)**\n\n"
     << "| task | candidates | containment graph | share of Plan-Cont graph building |\n"
        "|---|---|---|---|\n";
  for (const Row& r : rows) {
    std::snprintf(cell, sizeof(cell), "| %s | %d | %.5f | %.1f %% |\n", r.task.c_str(),
                  r.candidates, r.containment.containment_graph_s,
                  r.containment.graph_s > 0 ? 100.0 * r.containment.containment_graph_s /
                                                  r.containment.graph_s
                                            : 0.0);
    md << cell;
  }
  return md.str();
}

}  // namespace

Command register_bench(CLI::App& app) {
  struct Options {
    std::string tasks = "rectangle_cut,stool,chair_assembly,wave_cut";
    std::string sizes = "coarse,medium,fine";
    std::string scenes_dir = HOLDFAST_EXAMPLE_SCENES_DIR;
    int repeat = 3;
    std::uint64_t seed = 1;
    int threads = 2;
    std::string json_path;
    std::string markdown_path;
    bool show_plan = false;
    std::string friction_model = "corners";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "bench", "Reproduce the paper's Tables I-III on the example tasks: configuration changes "
               "(baseline vs proposed), graph building naive vs containment, containment graph");
  sub->add_option("--tasks", opt->tasks, "Comma-separated tasks (scenes in --scenes)")
      ->capture_default_str();
  sub->add_option("--sizes", opt->sizes,
                  "Comma-separated Q_s sizes: coarse, medium, fine (about 144, 560, 1172) or "
                  "candidate counts for a scaling series")
      ->capture_default_str();
  sub->add_option("--scenes", opt->scenes_dir, "Folder holding TASK.yaml")->capture_default_str();
  sub->add_option("--repeat", opt->repeat, "Runs per row; times are medians")->capture_default_str();
  sub->add_option("--seed", opt->seed, "Seed of the sampler and the random pick order")
      ->capture_default_str();
  sub->add_option("--threads", opt->threads, "Sampler threads (results do not depend on it)")
      ->capture_default_str();
  sub->add_option("--json", opt->json_path, "Also write the rows as JSON to this file");
  sub->add_option("--markdown", opt->markdown_path, "Also write the tables to this file");
  sub->add_option("--friction-model", opt->friction_model,
                  "Friction model of the stability checks, in place of the scenes' own "
                  "settings.stability.friction_model: corners (the paper's Eq. 2, which the "
                  "tables reproduce), pressure (the planner's default), patch or twist")
      ->capture_default_str();
  sub->add_flag("--show-plan", opt->show_plan,
                "Also print each row's proposed sequence of configurations and the operations "
                "each one holds");

  return {sub, [opt]() -> int {
            if (opt->repeat < 1) {
              throw InputError("", "--repeat", std::to_string(opt->repeat) + " is not >= 1");
            }
            if (opt->threads < 1) {
              throw InputError("", "--threads", std::to_string(opt->threads) + " is not >= 1");
            }
            std::vector<Size> sizes;
            for (const std::string& s : split_list(opt->sizes)) sizes.push_back(parse_size(s));
            const std::vector<std::string> tasks = split_list(opt->tasks);
            if (tasks.empty()) throw InputError("", "--tasks", "no task given");
            if (sizes.empty()) throw InputError("", "--sizes", "no size given");
            const std::optional<FrictionModel> friction_model =
                friction_model_from_string(opt->friction_model);
            if (!friction_model) {
              throw InputError("", "--friction-model",
                               "'" + opt->friction_model +
                                   "' is not one of corners, patch, twist, pressure");
            }

            const std::string machine = machine_description();
            std::vector<Row> rows;
            for (const std::string& task : tasks) {
              const std::string path = opt->scenes_dir + "/" + task + ".yaml";
              const Scene scene = load_scene(path);
              const RobotModel robot = load_urdf_file(scene.urdf_path.string());
              for (const Size& size : sizes) {
                rows.push_back(run_row(scene, robot, task, size, opt->repeat, opt->seed,
                                       opt->threads, *friction_model));
              }
            }
            const std::string tables = markdown(rows, machine, opt->repeat, *friction_model);
            std::cout << tables;
            if (opt->show_plan) {
              for (const Row& row : rows) {
                std::cout << "\nProposed sequence, " << row.task << " " << row.size << ":\n"
                          << (row.sequence.empty() ? "  none (the task is impossible on this Q_s)\n"
                                                   : row.sequence);
              }
            }
            if (!opt->markdown_path.empty()) write_file_atomically(opt->markdown_path, tables);
            if (!opt->json_path.empty()) {
              nlohmann::json out = {{"machine", machine}, {"repeat", opt->repeat},
                                    {"seed", opt->seed},
                                    {"friction_model", std::string(to_string(*friction_model))},
                                    {"rows", nlohmann::json::array()}};
              for (const Row& row : rows) out["rows"].push_back(row_json(row));
              write_file_atomically(opt->json_path, out.dump(2) + "\n");
            }
            bool agree = true;
            for (const Row& row : rows) agree = agree && row.naive_matches;
            if (!agree) {
              std::cerr << "bench: naive and containment-based planning disagree on some row\n";
              return kFailed;
            }
            return kOk;
          }};
}

}  // namespace holdfast::app
