// `holdfast check-scene SCENE.yaml`: loads and validates a scene file and prints what it holds.
// Bad input throws holdfast::InputError, which main() turns into exit code 2.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "holdfast/command.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"

namespace holdfast::app {
namespace {

std::string fixed(double value, int digits = 3) {
  if (std::abs(value) < 0.5 * std::pow(10.0, -digits)) value = 0.0;  // no "-0.000"
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string vec(const Eigen::Vector3d& v, int digits = 3) {
  return "[" + fixed(v.x(), digits) + ", " + fixed(v.y(), digits) + ", " + fixed(v.z(), digits) + "]";
}

std::string range(double lo, double hi, int digits = 1) {
  return hi - lo < 0.5 * std::pow(10.0, -digits) ? fixed(lo, digits)
                                                  : fixed(lo, digits) + "-" + fixed(hi, digits);
}

std::string plural(std::size_t n, const std::string& word) {
  if (n == 1) return "1 " + word;
  return std::to_string(n) + " " + word + (word.back() == 'x' ? "es" : "s");
}

// The robot model loaded from the scene's URDF: size, DOF, arms and their grippers.
void print_robot_model_summary(const RobotModel& model, std::ostream& out) {
  out << "  model: " << model.name() << ", "
      << plural(static_cast<std::size_t>(model.num_links()), "link") << ", "
      << plural(static_cast<std::size_t>(model.num_joints()), "joint") << ", " << model.num_q()
      << " DOF\n";
  if (model.arms().empty()) out << "  arms: none (an arm needs joints <side>_s0 ... <side>_w2)\n";
  for (const ArmChain& arm : model.arms()) {
    const std::string& first = model.joint(arm.joints.front()).name;
    const std::string& last = model.joint(arm.joints.back()).name;
    out << "  " << arm.name << " arm: " << ArmChain::kDof << " DOF (" << first << " ... " << last
        << "), tip " << model.link(arm.tip_link).name << "\n";
    if (arm.finger_joints.empty()) {
      out << "    gripper: no finger joints\n";
      continue;
    }
    double travel_m = 0.0;
    out << "    gripper: " << arm.finger_joints.size() << " fingers";
    for (int j : arm.finger_joints) {
      const Joint& finger = model.joint(j);
      travel_m += finger.limits.upper - finger.limits.lower;
      out << (j == arm.finger_joints.front() ? ": " : ", ") << finger.name << " ["
          << fixed(finger.limits.lower, 4) << ", " << fixed(finger.limits.upper, 4) << "] m"
          << (finger.mimic ? " (mimic)" : "");
    }
    out << "; jaw travel " << fixed(travel_m, 4) << " m\n";
  }
  for (const std::string& warning : model.warnings()) out << "  warning: " << warning << "\n";
}

// The robot section: the URDF the scene uses and the robot model loaded from it.
void print_robot_summary(const Scene& scene, std::ostream& out) {
  out << "robot:\n";
  out << "  urdf: " << scene.urdf_path.string() << "\n";
  print_robot_model_summary(load_urdf_file(scene.urdf_path.string()), out);
}

void print_object_summary(const Scene& scene, std::ostream& out) {
  const ObjectModel& object = scene.object;
  const Eigen::Vector3d size = object.bounds_object_m().sizes();
  out << "object: " << object.name() << "\n";
  out << "  mass: " << fixed(object.mass_kg()) << " kg, " << plural(object.boxes().size(), "box")
      << ", bounds " << fixed(size.x()) << " x " << fixed(size.y()) << " x " << fixed(size.z())
      << " m\n";
  out << "  material: " << object.material().name << ", mu " << fixed(object.material().mu, 2)
      << "\n";
  out << "  COM (object frame): " << vec(object.com_object_m()) << " m\n";
  const Eigen::Matrix3d& I = object.inertia_com_object_kgm2();
  out << "  inertia about COM (object frame): diag " << vec(I.diagonal(), 6) << " kg m^2\n";
}

void print_environment_summary(const Scene& scene, std::ostream& out) {
  const EnvironmentModel& env = scene.environment;
  out << "environment: " << plural(env.structures().size(), "structure") << ", gravity "
      << vec(env.gravity_world_m_s2(), 2) << " m/s^2\n";
  for (const Structure& s : env.structures()) {
    out << "  " << s.name << ": " << plural(s.boxes.size(), "box") << ", material "
        << s.material.name << " (mu " << fixed(s.material.mu, 2) << ")\n";
  }
  const auto& faces = env.support_faces();
  const auto upward = static_cast<std::size_t>(
      std::count_if(faces.begin(), faces.end(), [](const SupportFace& f) { return f.upward; }));
  out << "  support faces: " << faces.size() << " (" << upward << " upward, "
      << faces.size() - upward << " vertical)\n";
}

void print_task_summary(const Scene& scene, std::ostream& out) {
  struct KindStats {
    std::size_t count = 0;
    double force_min = 1e300, force_max = 0.0, torque_min = 1e300, torque_max = 0.0;
  };
  std::map<OperationKind, KindStats> stats;
  for (const Operation& op : scene.task.operations) {
    KindStats& s = stats[op.kind];
    ++s.count;
    const double f = op.wrench_tool.force_N.norm();
    const double t = op.wrench_tool.torque_Nm.norm();
    s.force_min = std::min(s.force_min, f);
    s.force_max = std::max(s.force_max, f);
    s.torque_min = std::min(s.torque_min, t);
    s.torque_max = std::max(s.torque_max, t);
  }
  out << "task: " << plural(scene.task.operations.size(), "operation") << "\n";
  for (const auto& [kind, s] : stats) {
    out << "  " << to_string(kind) << ": " << s.count << ", |force| " << range(s.force_min, s.force_max)
        << " N, |torque| " << range(s.torque_min, s.torque_max, 2) << " N m\n";
  }
}

std::string arm_text(const ArmJoints& arm) {
  if (!arm) return "neutral";
  std::string text = "[";
  for (std::size_t i = 0; i < arm->size(); ++i) text += (i ? ", " : "") + fixed((*arm)[i]);
  return text + "] rad";
}

void print_initial_summary(const Scene& scene, std::ostream& out) {
  const InitialConfiguration& q0 = scene.initial;
  const Eigen::Vector3d ypr = q0.T_world_object.linear().eulerAngles(2, 1, 0);
  out << "initial configuration:\n";
  out << "  object at " << vec(q0.T_world_object.translation()) << " m, rpy "
      << vec(Eigen::Vector3d(ypr.z(), ypr.y(), ypr.x())) << " rad\n";
  out << "  left arm: " << arm_text(q0.left_arm_rad) << "\n";
  out << "  right arm: " << arm_text(q0.right_arm_rad) << "\n";
  out << "  gripper openings: left " << fixed(q0.left_gripper_opening_m) << " m, right "
      << fixed(q0.right_gripper_opening_m) << " m\n";
}

void print_settings_summary(const Scene& scene, std::ostream& out) {
  out << "settings:\n";
  out << "  stability.friction_edges: " << scene.settings.stability.friction_edges << "\n";
  out << "  stability.friction_model: " << to_string(scene.settings.stability.friction_model) << "\n";
  out << "  stability.required_margin: " << scene.settings.stability.required_margin << "\n";
  out << "  stability.carry_margin: " << scene.settings.stability.carry_margin << "\n";
  out << "  sampler.resolution: " << to_string(scene.settings.sampler.resolution) << "\n";
  out << "  sampler.seed: " << scene.settings.sampler.seed << "\n";
}

}  // namespace

Command register_check_scene(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "check-scene", "Validate a scene file and print a summary of what it holds.");
  auto scene_path = std::make_shared<std::string>();
  sub->add_option("SCENE", *scene_path, "the scene file (YAML, see docs/scene-format.md)")
      ->required();
  return {sub, [scene_path]() {
            const Scene scene = load_scene(*scene_path);
            std::ostringstream out;
            out << "scene: " << scene.source_file.string() << "\n";
            print_robot_summary(scene, out);
            print_object_summary(scene, out);
            print_environment_summary(scene, out);
            print_task_summary(scene, out);
            print_initial_summary(scene, out);
            print_settings_summary(scene, out);
            std::cout << out.str() << "scene OK\n";
            return kOk;
          }};
}

}  // namespace holdfast::app
