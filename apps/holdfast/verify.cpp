// `holdfast verify PLAN.json [--scale-forces K] [--json FILE] [--scene SCENE.yaml]`: the dynamic
// execution check of a plan (issue 10, execute/plan_verify.hpp). Loads the plan and the scene it
// names (a relative scene path is tried relative to the plan file's folder, then the current
// folder; --scene overrides), simulates every operation of every configuration and every motion
// step, prints a table per operation and per motion step and a summary line.
// --json FILE writes the report atomically:
//   {"schema_version":1, "plan": s, "force_scale": k, "all_stable": b,
//    "operations": [{"configuration", "operation", "label", "planned_margin", "drift_m",
//                    "rotation_rad", "final_speed_mps", "stable", "message"}],
//    "motions": [{"trajectory", "step", "kind", "arm", "slide", "drift_m", "rotation_rad",
//                 "max_drift_m", "max_rotation_rad", "stable", "replayed", "message"}],
//   ("message": why an entry is not stable, empty when it is; the same text the table's
//   "why" lines print)
//   (a slide: drift_m / rotation_rad are the deviation from the planned object pose at the
//   step's end, max_* the largest along it; other steps: the largest drift, max_* the same)
//    "simulated_s": t, "wall_s": t, "counts": {"rhs_evaluations": n, "steps": n}}
// A non-finite planned margin (e.g. unbounded) is written as null.
// Exit code: 0 everything stable, 1 something unstable, 2 bad input.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "holdfast/command.hpp"
#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/output_file.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/plan/plan_io.hpp"

namespace holdfast::app {
namespace {

namespace fs = std::filesystem;

struct VerifyOptions {
  std::string plan_path;
  double force_scale = 1.0;
  std::string json_path;
  std::string scene_path;
};

// The plan's scene: relative to the plan file's folder first, then the current folder.
fs::path resolve_scene(const VerifyOptions& o, const Plan& plan) {
  if (!o.scene_path.empty()) return o.scene_path;
  if (plan.scene_file.empty()) {
    throw InputError(o.plan_path, "scene", "the plan names no scene file; pass --scene");
  }
  const fs::path named = plan.scene_file;
  if (named.is_absolute()) return named;
  const fs::path beside = fs::path(o.plan_path).parent_path() / named;
  if (fs::exists(beside)) return beside;
  if (fs::exists(named)) return named;
  throw InputError(o.plan_path, "scene",
                   "scene file '" + plan.scene_file + "' found neither beside the plan (" +
                       beside.string() + ") nor in the current folder; pass --scene");
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string report_json(const VerifyOptions& o, const Plan& plan, const PlanVerifyReport& r) {
  nlohmann::ordered_json out;
  out["schema_version"] = 1;
  out["plan"] = o.plan_path;
  out["force_scale"] = o.force_scale;
  out["all_stable"] = r.all_stable();
  out["operations"] = nlohmann::ordered_json::array();
  for (const OperationVerdict& v : r.operations) {
    nlohmann::ordered_json e;
    e["configuration"] = v.configuration;
    e["operation"] = v.operation;
    e["label"] = plan.operations.at(static_cast<std::size_t>(v.operation)).label;
    e["planned_margin"] = number_or_null(v.planned_margin);
    e["drift_m"] = v.drift_m;
    e["rotation_rad"] = v.rotation_rad;
    e["final_speed_mps"] = v.final_speed_mps;
    e["stable"] = v.stable;
    e["message"] = v.message;
    out["operations"].push_back(e);
  }
  out["motions"] = nlohmann::ordered_json::array();
  for (const MotionVerdict& v : r.motions) {
    nlohmann::ordered_json e;
    e["trajectory"] = v.trajectory;
    e["step"] = v.step;
    e["kind"] = to_string(v.kind);
    e["arm"] = to_string(v.arm);
    e["slide"] = v.slide;
    e["drift_m"] = v.drift_m;
    e["rotation_rad"] = v.rotation_rad;
    e["max_drift_m"] = v.max_drift_m;
    e["max_rotation_rad"] = v.max_rotation_rad;
    e["stable"] = v.stable;
    e["replayed"] = v.replayed;
    e["message"] = v.message;
    out["motions"].push_back(e);
  }
  out["simulated_s"] = r.simulated_s;
  out["wall_s"] = r.wall_s;
  out["counts"] = {{"rhs_evaluations", r.counts.rhs_evaluations}, {"steps", r.counts.steps}};
  return out.dump(2) + "\n";
}

// `risky`: the plan's slides one fingertip press cannot make (risky_press_slides), named under
// the simulation's verdict of each that comes out unstable.
void print_tables(const Plan& plan, const PlanVerifyReport& r,
                  const std::vector<RiskyPressSlide>& risky) {
  constexpr double kDeg = 180.0 / M_PI;
  std::printf("%-6s %-4s %-24s %8s %9s %8s %s\n", "config", "op", "label", "margin", "drift_mm",
              "rot_deg", "verdict");
  for (const OperationVerdict& v : r.operations) {
    const std::string label = plan.operations.at(static_cast<std::size_t>(v.operation)).label;
    std::printf("%-6d %-4d %-24s %8.3f %9.3f %8.3f %s\n", v.configuration, v.operation,
                label.c_str(), v.planned_margin, 1e3 * v.drift_m, kDeg * v.rotation_rad,
                v.stable ? "stable" : "UNSTABLE");
  }
  if (!r.motions.empty()) {
    std::printf("\n%-10s %-4s %-9s %-5s %9s %8s %s\n", "trajectory", "step", "kind", "arm",
                "drift_mm", "rot_deg", "verdict");
    for (const MotionVerdict& v : r.motions) {
      std::printf("%-10d %-4d %-9s %-5s %9.3f %8.3f %s\n", v.trajectory, v.step,
                  v.slide ? "slide" : to_string(v.kind), to_string(v.arm), 1e3 * v.drift_m,
                  kDeg * v.rotation_rad,
                  !v.replayed ? "NOT REPLAYED" : v.stable ? "stable" : "UNSTABLE");
    }
  }
  bool why_header = false;
  const auto why = [&why_header](const std::string& what, const std::string& message) {
    if (message.empty()) return;
    if (!why_header) std::printf("\nwhy:\n");
    why_header = true;
    std::printf("  %s: %s\n", what.c_str(), message.c_str());
  };
  for (const OperationVerdict& v : r.operations) {
    if (!v.stable) why("operation " + std::to_string(v.operation), v.message);
  }
  for (const MotionVerdict& v : r.motions) {
    if (!v.stable) {
      why("trajectory " + std::to_string(v.trajectory) + " step " + std::to_string(v.step), v.message);
      for (const RiskyPressSlide& slide : risky) {
        if (slide.trajectory != v.trajectory || slide.step != v.step) continue;
        std::printf("    planned with one fingertip press, which cannot make it: %s\n",
                    describe(slide).c_str());
      }
    }
  }
  int bad_ops = 0, bad_motions = 0;
  for (const OperationVerdict& v : r.operations) bad_ops += !v.stable;
  int not_replayed = 0, slides = 0, bad_slides = 0;
  for (const MotionVerdict& v : r.motions) {
    bad_motions += !v.stable;
    not_replayed += !v.replayed;
    slides += v.slide;
    bad_slides += v.slide && !v.stable;
  }
  std::printf("\n%s: %zu operations (%d unstable), %zu motion steps (%d unstable; %d slides, %d of "
              "them unstable; %d not replayed); %.2f s simulated in %.2f s, %ld rhs evaluations, "
              "%ld steps\n",
              r.all_stable() ? "STABLE" : "NOT VERIFIED", r.operations.size(), bad_ops,
              r.motions.size(), bad_motions, slides, bad_slides, not_replayed, r.simulated_s,
              r.wall_s, r.counts.rhs_evaluations, r.counts.steps);
}

int run_verify(const VerifyOptions& o) {
  if (!(o.force_scale >= 0.0) || !std::isfinite(o.force_scale)) {
    throw InputError("(command line)", "--scale-forces",
                     "must be a finite number >= 0, got " + std::to_string(o.force_scale));
  }
  const Plan plan = read_plan_file(o.plan_path);
  const fs::path scene_path = resolve_scene(o, plan);
  const Scene scene = load_scene(scene_path);
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  PlanVerifySettings settings;
  settings.force_scale = o.force_scale;
  PlanVerifyReport report;
  try {
    report = verify_plan(plan, scene, robot, settings);
  } catch (const std::invalid_argument& e) {
    // A plan that does not fit the scene is bad input.
    throw InputError(o.plan_path, "plan", std::string(e.what()) + " (scene " + scene_path.string() + ")");
  }
  print_tables(plan, report, risky_press_slides(plan, scene.object.com_object_m()));
  if (!o.json_path.empty()) write_file_atomically(o.json_path, report_json(o, plan, report));
  return report.all_stable() ? static_cast<int>(kOk) : static_cast<int>(kFailed);
}

}  // namespace

Command register_verify(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "verify",
      "Simulate a plan (Simbody + CVODE): every operation of every configuration and every motion "
      "step; print drift and verdicts; exit 0 only if everything stays stable.");
  auto o = std::make_shared<VerifyOptions>();
  sub->add_option("PLAN", o->plan_path, "the plan file (plan.json, see docs/plan-format.md)")->required();
  sub->add_option("--scale-forces", o->force_scale, "multiply every operation wrench by K (stress check)");
  sub->add_option("--json", o->json_path, "write the report as JSON to FILE (atomically)");
  sub->add_option("--scene", o->scene_path, "the scene file (overrides the one the plan names)");
  return {sub, [o]() { return run_verify(*o); }};
}

}  // namespace holdfast::app
