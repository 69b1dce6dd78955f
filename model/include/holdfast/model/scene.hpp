#pragma once
// A scene: everything one planning problem needs, as read from a scene file
// (docs/scene-format.md): the robot's URDF, the object, the environment, the task, the initial
// configuration q0 and the planner settings. Built once by the loader, then const.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "holdfast/model/environment.hpp"
#include "holdfast/model/geometry.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/settings.hpp"
#include "holdfast/model/task.hpp"

namespace holdfast {

/// Joint values of one 7-DOF arm in the URDF's joint order (for Baxter: s0, s1, e0, e1, w0, w1,
/// w2), radians; std::nullopt means "the robot model's neutral configuration".
using ArmJoints = std::optional<std::array<double, 7>>;

/// q0 of Alg. 1: where everything is before the first operation.
struct InitialConfiguration {
  Pose T_world_object = Pose::Identity();
  ArmJoints left_arm_rad;   ///< nullopt = neutral
  ArmJoints right_arm_rad;  ///< nullopt = neutral
  double left_gripper_opening_m = 0.0;   ///< distance between the finger pads; 0 = closed
  double right_gripper_opening_m = 0.0;
};

struct Scene {
  std::filesystem::path source_file;  ///< the scene file (empty for in-memory input)
  std::filesystem::path urdf_path;    ///< resolved relative to the scene file's folder
  ObjectModel object;
  EnvironmentModel environment;
  TaskModel task;
  InitialConfiguration initial;
  PlannerSettings settings;
};

}  // namespace holdfast
