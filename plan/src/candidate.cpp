#include "holdfast/plan/candidate.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace holdfast {

const char* to_string(Arm arm) { return arm == Arm::left ? "left" : "right"; }

const char* to_string(RobotContactKind kind) {
  return kind == RobotContactKind::grasp ? "grasp" : "press";
}

std::vector<std::vector<std::size_t>> contact_pads(const RobotContact& contact) {
  std::vector<std::vector<std::size_t>> pads;
  std::vector<int> groups;  // limit group of each pad, -1 for an ungrouped point
  for (std::size_t i = 0; i < contact.points_object.size(); ++i) {
    const int g = contact.points_object[i].limit_group;
    const auto it = g < 0 ? groups.end() : std::find(groups.begin(), groups.end(), g);
    if (it == groups.end()) {
      groups.push_back(g);
      pads.push_back({i});
    } else {
      pads[static_cast<std::size_t>(it - groups.begin())].push_back(i);
    }
  }
  return pads;
}

Eigen::Vector3d contact_centre_object(const RobotContact& contact) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const PointContact& p : contact.points_object) sum += p.position_m;
  return contact.points_object.empty() ? sum
                                       : Eigen::Vector3d(sum / static_cast<double>(contact.points_object.size()));
}

const RobotContact* robot_contact(const ContactProfile& profile, Arm arm) {
  for (const RobotContact& contact : profile.robot) {
    if (contact.arm == arm) return &contact;
  }
  return nullptr;
}

void build_stability_problem(const ContactProfile& profile,
                             const std::vector<BoxFace>& faces_object, const ObjectMass& mass,
                             const Wrench& wrench_tool, const Pose& T_object_tool,
                             StabilityProblem& problem) {
  problem.mass_kg = mass.mass_kg;
  problem.com_m = mass.com_object_m;
  problem.gravity_mps2 = mass.gravity_mps2 * profile.gravity_dir_object;

  std::size_t count = 0;
  for (const EnvironmentContact& env : profile.environment) count += env.region_face_m.size();
  for (const RobotContact& rob : profile.robot) count += rob.points_object.size();
  problem.contacts.resize(count);  // keeps capacity: no allocation once grown

  std::size_t k = 0;
  // Patch ids (PointContact::patch, used only by StabilitySettings::friction_model == patch):
  // environmental region e is patch e; a robot contact's limit groups (its pads) follow.
  int patch = 0;
  for (const EnvironmentContact& env : profile.environment) {
    if (env.object_face < 0 || static_cast<std::size_t>(env.object_face) >= faces_object.size()) {
      throw std::out_of_range("build_stability_problem: object_face " +
                              std::to_string(env.object_face) + " outside the object's " +
                              std::to_string(faces_object.size()) + " faces");
    }
    const BoxFace& face = faces_object[static_cast<std::size_t>(env.object_face)];
    // A planar contact region's wrench cone is that of its vertices (design.md "Contacts").
    for (const Eigen::Vector2d& uv : env.region_face_m) {
      PointContact& c = problem.contacts[k++];
      c.position_m = face.centre_m + uv.x() * face.axis_u + uv.y() * face.axis_v;
      c.normal = -face.normal;  // the support pushes into the object
      c.mu = env.mu;
      c.max_normal_force_N.reset();
      c.limit_group = -1;
      c.friction_point_m.reset();
      c.patch = patch;
    }
    ++patch;
  }
  // A robot contact's limit groups (its pads) are numbered apart from the other contact's.
  int group_base = 0;
  for (const RobotContact& rob : profile.robot) {
    int groups = 0;
    for (const PointContact& p : rob.points_object) {
      PointContact& c = problem.contacts[k++];
      c.position_m = p.position_m;
      c.normal = p.normal;
      c.mu = rob.mu;
      c.max_normal_force_N = rob.max_normal_force_N;
      c.limit_group = p.limit_group < 0 ? -1 : group_base + p.limit_group;
      c.friction_point_m = p.friction_point_m;
      c.patch = p.limit_group < 0 ? -1 : patch + group_base + p.limit_group;  // a pad
      groups = std::max(groups, p.limit_group + 1);
    }
    group_base += groups;
  }

  // Eq. 1 / Eq. 2b: R(p) f — the operation's wrench in the object frame, applied at p's origin;
  // the torque stays about the application point, so only the rotation acts on it.
  const Eigen::Matrix3d R_object_tool = T_object_tool.linear();
  problem.wrench_at_point.force_N = R_object_tool * wrench_tool.force_N;
  problem.wrench_at_point.torque_Nm = R_object_tool * wrench_tool.torque_Nm;
  problem.point_m = T_object_tool.translation();
}

void build_stability_problem(const ContactProfile& profile,
                             const std::vector<BoxFace>& faces_object, const ObjectMass& mass,
                             const Operation& operation, StabilityProblem& problem) {
  build_stability_problem(profile, faces_object, mass, operation.wrench_tool,
                          operation.T_object_tool, problem);
}

StabilityProblem build_stability_problem(const ContactProfile& profile, const ObjectModel& object,
                                         double gravity_mps2, const Operation& operation) {
  StabilityProblem problem;
  const ObjectMass mass{object.mass_kg(), object.com_object_m(), gravity_mps2};
  build_stability_problem(profile, object.faces(), mass, operation, problem);
  return problem;
}

}  // namespace holdfast
