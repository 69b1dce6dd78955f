// The execution check of whole plans (issue 10, "Measured agreement" figures): wall time to
// verify each plan, simulated time, right-hand-side evaluations and integrator steps per
// simulated second; and CVODE against Simbody's own CPodes on the same plan (same verdicts and
// drifts within tolerance, cost of each).
// Plain program:
//   verify_bench PLAN.json...                 one row per plan
//   verify_bench integrators PLAN.json [N]    CVODE vs CPodes (vs RungeKuttaMerson when N > 0:
//                                             only the first N segments, no motions)
//   verify_bench sequence SCENE.yaml [coarse|medium|fine]
//                                             the operations of the stable sequence (Alg. 1
//                                             line 3, plan_stable_sequence) of the scene, no
//                                             trajectories: the plan before the motion planner
// A relative scene path in a plan is resolved relative to the plan's folder.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/plan/planner.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"
#include "holdfast/plan/stable_sequence.hpp"

namespace {

using namespace holdfast;

struct Loaded {
  Plan plan;
  Scene scene;
  RobotModel robot;
};

Loaded load(const std::string& path) {
  Plan plan = read_plan_file(path);
  std::filesystem::path scene_path = plan.scene_file;
  if (scene_path.is_relative()) {
    const std::filesystem::path beside = std::filesystem::path(path).parent_path() / scene_path;
    if (std::filesystem::exists(beside)) scene_path = beside;
  }
  Scene scene = load_scene(scene_path);
  RobotModel robot = load_urdf_file(scene.urdf_path.string());
  return {std::move(plan), std::move(scene), std::move(robot)};
}

void row(const std::string& name, const PlanVerifyReport& r) {
  int bad = 0;
  for (const OperationVerdict& v : r.operations) bad += !v.stable;
  int bad_m = 0;
  for (const MotionVerdict& v : r.motions) bad_m += !v.stable;
  std::printf("%-28s %4zu %4d %4zu %4d %9.2f %8.2f %10.0f %9.0f %9.4f\n", name.c_str(),
              r.operations.size(), bad, r.motions.size(), bad_m, r.simulated_s, r.wall_s,
              r.counts.rhs_evaluations / r.simulated_s, r.counts.steps / r.simulated_s,
              r.wall_s / r.simulated_s);
}

}  // namespace

// The stable sequence of a scene as a Plan without trajectories.
Loaded sequence_plan(const std::string& scene_path, SamplerResolution resolution) {
  Scene scene = load_scene(scene_path);
  RobotModel robot = load_urdf_file(scene.urdf_path.string());
  CandidateSamplerSettings ss;
  ss.resolution = resolution;
  ss.seed = scene.settings.sampler.seed;
  ss.threads = 2;
  ss.friction_edges = scene.settings.stability.friction_edges;
  const SampledCandidates sampled =
      sample_candidates({scene.object, scene.environment, scene.task, &robot}, ss);
  const Candidate q0 = initial_configuration(scene, robot);
  const double g = scene.environment.gravity_world_m_s2().norm();
  StableSequenceSettings settings;
  settings.stability = scene.settings.stability;
  const StableSequence seq =
      plan_stable_sequence(sampled.candidates, sampled.access, q0, scene.object, scene.task, g, settings);
  Plan plan;
  plan.scene_file = scene_path;
  plan.operations = scene.task.operations;
  PlannedConfiguration first;
  first.q = q0;
  plan.configurations.push_back(first);
  StabilityQuery query;
  query.want_margin = true;
  for (const Segment& segment : seq.proposed.segments) {
    PlannedConfiguration c;
    c.candidate = segment.candidate;
    c.q = sampled.candidates.at(static_cast<std::size_t>(segment.candidate));
    plan.configurations.push_back(c);
    PlanSegment ps;
    ps.configuration = static_cast<int>(plan.configurations.size()) - 1;
    ps.first_operation = segment.first_operation;
    ps.last_operation = segment.last_operation;
    for (int k = segment.first_operation; k <= segment.last_operation; ++k) {
      ps.margins.push_back(check_stability(build_stability_problem(c.q.profile, scene.object, g,
                                                                   scene.task.operations[static_cast<std::size_t>(k)]),
                                           scene.settings.stability, query)
                               .margin);
    }
    plan.segments.push_back(ps);
  }
  std::printf("# %s: %zu candidates, %zu configurations in the sequence\n", scene_path.c_str(),
              sampled.candidates.size(), seq.proposed.segments.size());
  return {std::move(plan), std::move(scene), std::move(robot)};
}

int main(int argc, char** argv) {
  if (argc > 2 && std::string(argv[1]) == "sequence") {
    const std::string res = argc > 3 ? argv[3] : "medium";
    const SamplerResolution r = res == "coarse" ? SamplerResolution::coarse
                                : res == "fine" ? SamplerResolution::fine
                                                : SamplerResolution::medium;
    const Loaded l = sequence_plan(argv[2], r);
    const PlanVerifyReport report = verify_plan(l.plan, l.scene, l.robot);
    std::printf("%-28s %4s %4s %4s %4s %9s %8s %10s %9s %9s\n", "sequence", "ops", "uns", "mot",
                "uns", "sim_s", "wall_s", "rhs/sim_s", "steps/s", "wall/sim");
    row(std::filesystem::path(argv[2]).stem().string(), report);
    for (const OperationVerdict& v : report.operations) {
      if (!v.stable) {
        std::printf("  unstable: configuration %d operation %d margin %.3f: %s\n", v.configuration,
                    v.operation, v.planned_margin, v.message.c_str());
      }
    }
    return 0;
  }
  if (argc > 2 && std::string(argv[1]) == "integrators") {
    Loaded l = load(argv[2]);
    const int segments = argc > 3 ? std::atoi(argv[3]) : 0;
    if (segments > 0 && static_cast<std::size_t>(segments) < l.plan.segments.size()) {
      l.plan.segments.resize(static_cast<std::size_t>(segments));
    }
    std::printf("%-28s %4s %4s %4s %4s %9s %8s %10s %9s %9s\n", "integrator", "ops", "uns", "mot",
                "uns", "sim_s", "wall_s", "rhs/sim_s", "steps/s", "wall/sim");
    std::vector<PlanVerifyReport> reports;
    std::vector<IntegratorKind> kinds = {IntegratorKind::Cvode, IntegratorKind::SimbodyCPodes};
    if (segments > 0) kinds.push_back(IntegratorKind::SimbodyRungeKuttaMerson);
    for (IntegratorKind kind : kinds) {
      PlanVerifySettings s;
      s.integrator.kind = kind;
      s.replay_trajectories = segments == 0;
      reports.push_back(verify_plan(l.plan, l.scene, l.robot, s));
      row(kind == IntegratorKind::Cvode           ? "CVODE (BDF, Newton, dense)"
          : kind == IntegratorKind::SimbodyCPodes ? "Simbody CPodes"
                                                  : "Simbody RungeKuttaMerson",
          reports.back());
    }
    double d_drift = 0.0, d_rot = 0.0;
    int verdicts_differ = 0;
    for (std::size_t k = 1; k < reports.size(); ++k) {
      for (std::size_t i = 0; i < reports[0].operations.size(); ++i) {
        const OperationVerdict& a = reports[0].operations[i];
        const OperationVerdict& b = reports[k].operations[i];
        d_drift = std::max(d_drift, std::abs(a.drift_m - b.drift_m));
        d_rot = std::max(d_rot, std::abs(a.rotation_rad - b.rotation_rad));
        verdicts_differ += a.stable != b.stable;
      }
      for (std::size_t i = 0; i < reports[0].motions.size(); ++i) {
        const MotionVerdict& a = reports[0].motions[i];
        const MotionVerdict& b = reports[k].motions[i];
        d_drift = std::max(d_drift, std::abs(a.drift_m - b.drift_m));
        d_rot = std::max(d_rot, std::abs(a.rotation_rad - b.rotation_rad));
        verdicts_differ += a.stable != b.stable;
      }
    }
    std::printf("against CVODE: verdicts differ in %d, largest drift difference %.3g mm, rotation "
                "%.3g deg\n",
                verdicts_differ, 1e3 * d_drift, d_rot * 180.0 / M_PI);
    return 0;
  }
  std::printf("%-28s %4s %4s %4s %4s %9s %8s %10s %9s %9s\n", "plan", "ops", "uns", "mot", "uns",
              "sim_s", "wall_s", "rhs/sim_s", "steps/s", "wall/sim");
  for (int i = 1; i < argc; ++i) {
    const Loaded l = load(argv[i]);
    const PlanVerifyReport r = verify_plan(l.plan, l.scene, l.robot);
    row(std::filesystem::path(argv[i]).stem().string(), r);
  }
  return 0;
}
