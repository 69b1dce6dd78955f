// `holdfast render PLAN.json -o DIR [--verification VERIFY.json] [--scene SCENE.yaml]`: the
// pictures of a plan (issue 8): configuration_<k>.svg, margins.svg and viewer.html (render.hpp),
// and an index of what was written on stdout.

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "holdfast/command.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/view/render.hpp"

namespace holdfast::app {
namespace {

namespace fs = std::filesystem;

struct RenderCommandOptions {
  std::string plan;
  std::string output_dir;
  std::string verification;
  std::string scene;
  int max_points_per_step = 24;
  bool no_viewer = false;
};

// The plan's scene: --scene if given, else plan.scene_file relative to the plan's folder, then
// to the working directory.
fs::path find_scene(const Plan& plan, const fs::path& plan_path, const std::string& scene_option) {
  if (!scene_option.empty()) return scene_option;
  const fs::path named = plan.scene_file;
  if (named.empty()) {
    throw InputError(plan_path.string(), "scene_file", "the plan names no scene: give --scene SCENE.yaml");
  }
  if (named.is_absolute()) return named;
  const fs::path beside = plan_path.parent_path() / named;
  std::error_code ec;
  if (fs::exists(beside, ec)) return beside;
  if (fs::exists(named, ec)) return named;
  throw InputError(plan_path.string(), "scene_file",
                   "scene '" + named.string() + "' found neither beside the plan (" + beside.string() +
                       ") nor in the working directory: give --scene SCENE.yaml");
}

}  // namespace

Command register_render(CLI::App& app) {
  auto options = std::make_shared<RenderCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "render", "Pictures of a plan: configuration_<k>.svg, margins.svg and viewer.html (3-D, one file)");
  sub->add_option("plan", options->plan, "plan.json written by `holdfast plan`")->required();
  sub->add_option("-o,--output", options->output_dir, "folder to write into (created if missing)")->required();
  sub->add_option("--verification", options->verification,
                  "verify's JSON report (`holdfast verify PLAN --json FILE`): adds the drift plot");
  sub->add_option("--scene", options->scene, "the scene file, if not the one the plan names");
  sub->add_option("--max-points-per-step", options->max_points_per_step,
                  "waypoints kept per trajectory step in viewer.html (>= 2)")
      ->check(CLI::Range(2, 100000));
  sub->add_flag("--no-viewer", options->no_viewer, "write the SVGs only");

  return {sub, [options]() -> int {
            const auto start = std::chrono::steady_clock::now();
            const fs::path plan_path = options->plan;
            const Plan plan = read_plan_file(plan_path);
            const fs::path scene_path = find_scene(plan, plan_path, options->scene);
            const Scene scene = load_scene(scene_path);
            const RobotModel robot = load_urdf_file(scene.urdf_path.string());

            RenderOptions render;
            render.output_dir = options->output_dir;
            render.max_points_per_step = options->max_points_per_step;
            render.write_viewer = !options->no_viewer;
            if (!options->verification.empty()) {
              render.verification = read_verification_file(options->verification);
            }
            std::error_code ec;
            fs::create_directories(render.output_dir, ec);
            if (ec) {
              throw InputError(render.output_dir.string(), "-o", "cannot create the folder: " + ec.message());
            }
            RenderResult result;
            try {
              result = render_plan(plan, scene, robot, render);
            } catch (const std::invalid_argument& e) {
              // A plan that does not fit the scene is bad input (as in holdfast verify).
              throw InputError(plan_path.string(), "plan",
                               std::string(e.what()) + " (scene " + scene_path.string() + ")");
            }
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

            std::cout << "holdfast render: " << plan.scene_name << " (" << plan.operations.size()
                      << " operations, " << (plan.configurations.empty() ? 0 : plan.configurations.size() - 1)
                      << " configurations) -> " << render.output_dir.string() << "\n";
            for (const RenderedFile& file : result.files) {
              std::cout << "  " << std::left << std::setw(48) << file.path.string() << " "
                        << std::right << std::setw(9) << file.bytes << " B  " << file.what << "\n";
            }
            if (!plan.complete) {
              // the reason's first line only: it may list every failed change
              const std::string reason = plan.incomplete_reason.substr(0, plan.incomplete_reason.find('\n'));
              std::cout << "  note: the plan is incomplete" << (reason.empty() ? "" : ": " + reason) << "\n";
            }
            for (const std::string& note : result.notes) std::cout << "  note: " << note << "\n";
            std::cout << "  " << result.files.size() << " files in " << std::fixed << std::setprecision(2)
                      << seconds << " s\n";
            return kOk;
          }};
}

}  // namespace holdfast::app
