// Example 1: load a scene file and walk through its task.
//
//   01_load_scene [SCENE.yaml]     (default: the paper's stool task)
//
// A scene (docs/scene-format.md) holds the robot, the object, the environment, the forceful
// task and the planner settings. load_scene() validates everything once and returns a const
// model; bad input throws holdfast::InputError naming the file, the key and the value.

#include <cstdio>
#include <exception>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/scene_loader.hpp"

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : HOLDFAST_EXAMPLE_SCENE;
  try {
    const holdfast::Scene scene = holdfast::load_scene(path);
    std::printf("object %s: %.3f kg\n", scene.object.name().c_str(), scene.object.mass_kg());
    std::printf("%zu operations:\n", scene.task.operations.size());
    for (const holdfast::Operation& op : scene.task.operations) {
      // Eq. 1: the wrench f in the tool frame, applied at the tool frame's pose p on the object.
      const Eigen::Vector3d at_object_m = op.T_object_tool.translation();
      std::printf("  %-14s %-6s |f| = %5.1f N at (%+.3f, %+.3f, %+.3f) m in the object frame\n",
                  op.label.c_str(), std::string(holdfast::to_string(op.kind)).c_str(),
                  op.wrench_tool.force_N.norm(), at_object_m.x(), at_object_m.y(), at_object_m.z());
    }
    return 0;
  } catch (const holdfast::InputError& e) {
    std::fprintf(stderr, "01_load_scene: %s\n", e.what());
    return 2;
  }
}
