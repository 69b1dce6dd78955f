// Example 2: plan a whole task and write plan.json.
//
//   02_plan_task [SCENE.yaml [plan.json]]
//
// Without arguments: the paper's stool task at the coarse size (quick); a scene given plans at
// its own settings.sampler resolution.
//
// plan_task() runs Alg. 1: it samples the candidate configurations, builds and searches the
// operation graph for the fewest configuration changes, and plans every change as arm motions
// (removing a link and searching again when one cannot be planned). The result is a Plan:
// the configurations, which operations each one holds the object for, and the timed
// trajectories between them. write_plan_file() writes it atomically.

#include <cstdio>
#include <exception>
#include <string>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/plan/planner.hpp"

int main(int argc, char** argv) {
  const char* scene_path = argc > 1 ? argv[1] : HOLDFAST_EXAMPLE_SCENE;
  const std::string plan_path = argc > 2 ? argv[2] : "plan.json";
  try {
    const holdfast::Scene scene = holdfast::load_scene(scene_path);
    holdfast::PlannerOptions options;
    if (argc <= 1) options.resolution = holdfast::SamplerResolution::coarse;  // ~144: quick
    options.budgets.total_s = 60.0;                            // never wait for ever
    const holdfast::PlanResult result = holdfast::plan_task(scene, options);
    if (!result.ok()) {
      std::fprintf(stderr, "02_plan_task: %s: %s\n", holdfast::to_string(result.status),
                   result.message.c_str());
      return 1;
    }
    const holdfast::Plan& plan = result.plan;
    holdfast::write_plan_file(plan, plan_path);
    std::printf("%s: %d operations held by %zu configurations (%d changes; baseline %d)\n",
                plan.scene_name.c_str(), plan.statistics.operations, plan.segments.size(),
                plan.statistics.configuration_changes, plan.statistics.baseline_changes);
    for (const holdfast::PlanSegment& segment : plan.segments) {
      const holdfast::Candidate& q =
          plan.configurations[static_cast<std::size_t>(segment.configuration)].q;
      const Eigen::Vector3d p = q.T_world_object.translation();
      std::printf(
          "  q%d: object at (%.3f, %.3f, %.3f) m, %zu gripper contact(s), operations %d-%d\n",
          segment.configuration, p.x(), p.y(), p.z(), q.profile.robot.size(),
          segment.first_operation + 1, segment.last_operation + 1);
    }
    std::printf("%d arm motions, %.1f s of trajectory, planned in %.2f s; written to %s\n",
                plan.statistics.motions, plan.statistics.trajectory_duration_s,
                plan.statistics.total_s, plan_path.c_str());
    return 0;
  } catch (const holdfast::InputError& e) {
    std::fprintf(stderr, "02_plan_task: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "02_plan_task: internal error: %s\n", e.what());
    return 3;
  }
}
