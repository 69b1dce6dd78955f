#pragma once
// Candidate configurations q = (q_r, q_o) and their contact profiles (C_e, C_r) (paper Sec. III-A,
// Sec. V "Generating a set of candidate configurations"). Plain data: the sampler fills these,
// containment (Def. 1), FindStableConfigs (Alg. 2/3), the operation graph (Alg. 1) read them.
//
// Frames: region polygons are in the 2-D frame of an object face (u along BoxFace::axis_u, v along
// BoxFace::axis_v, metres from the face centre); robot contact points and gravity are in the
// OBJECT frame; T_world_object is the object's pose in the world.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {

enum class Arm { left = 0, right = 1 };
[[nodiscard]] const char* to_string(Arm arm);

/// How a gripper touches the object: a parallel-jaw pinch of an edge, or a fingertip pushing on a
/// face.
enum class RobotContactKind { grasp, press };
[[nodiscard]] const char* to_string(RobotContactKind kind);

/// One object face resting on (or leaning against) one support face of the environment.
struct EnvironmentContact {
  int support_face = -1;  ///< index into the environment's support faces
  int object_face = -1;   ///< index into the object's faces (ObjectModel::faces())
  /// The overlap of the object face with the support face: a convex polygon, counter-clockwise,
  /// in the object face's 2-D frame (m). Its vertices are the point contacts (design.md).
  std::vector<Eigen::Vector2d> region_face_m;
  double mu = 0.0;        ///< friction coefficient of the contact pair
  std::string material;   ///< name of the material pair (containment compares it)
};

/// One gripper's contact with the object.
struct RobotContact {
  Arm arm = Arm::left;
  RobotContactKind kind = RobotContactKind::grasp;
  int site = -1;  ///< index into the object's site table of this kind (grasp or press sites)
  /// The contact's point contacts in the OBJECT frame (normals into the object). Their own
  /// max_normal_force_N / mu fields are overridden by the two members below when the stability
  /// problem is built; their limit_group (0, 1, ... within this contact) is kept. A grasp is
  /// two pads of four patch corners each, one limit group per pad; a press is one point.
  std::vector<PointContact> points_object;
  /// Gripping or pressing force limit: per limit group (a grasp pad's total), or per point for
  /// ungrouped points.
  double max_normal_force_N = 0.0;
  double mu = 0.0;                  ///< finger pad friction
};

/// The contact profile (C_e, C_r) of a configuration.
struct ContactProfile {
  std::vector<EnvironmentContact> environment;
  std::vector<RobotContact> robot;  ///< at most one per arm
  /// Unit direction of gravity in the object frame (the object's orientation w.r.t. gravity).
  Eigen::Vector3d gravity_dir_object = -Eigen::Vector3d::UnitZ();
};

/// A fully assigned candidate configuration.
struct Candidate {
  ContactProfile profile;
  Pose T_world_object = Pose::Identity();
  Eigen::Matrix<double, 7, 1> q_left = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 7, 1> q_right = Eigen::Matrix<double, 7, 1>::Zero();
  double gripper_left_m = 0.0;
  double gripper_right_m = 0.0;
};

/// A robot contact's pads: the indices of its points grouped by limit_group (an ungrouped point
/// is a pad of its own), in the order of each pad's first point. A grasp: two pads of four
/// corners; a press: one pad of one point.
[[nodiscard]] std::vector<std::vector<std::size_t>> contact_pads(const RobotContact& contact);

/// The mean of a robot contact's points, object frame (a press: its fingertip point); zero when
/// it has none.
[[nodiscard]] Eigen::Vector3d contact_centre_object(const RobotContact& contact);

/// The robot contact of `arm` in `profile`, or nullptr when that arm does not touch the object.
[[nodiscard]] const RobotContact* robot_contact(const ContactProfile& profile, Arm arm);

/// Mass data of the object the stability problem needs (object frame).
struct ObjectMass {
  double mass_kg = 0.0;
  Eigen::Vector3d com_object_m = Eigen::Vector3d::Zero();
  double gravity_mps2 = 9.81;  ///< magnitude of gravity
};

/// Fills `problem` (reusing its storage: no allocation once its contact vector has grown) with
/// the stability problem (Eq. 2) of `profile` under one operation, all in the OBJECT frame:
///  - each environmental region vertex (u, v) becomes the point faces[object_face].centre +
///    u axis_u + v axis_v with normal -faces[object_face].normal (into the object), mu of the
///    contact pair, no force limit;
///  - each robot contact's points as given, with the contact's mu and max_normal_force_N, its
///    limit groups renumbered to be distinct between contacts;
///  - PointContact::patch: environmental contact e's vertices form patch e, each robot pad
///    (limit group) a patch numbered after them, ungrouped robot points none (-1). Only read
///    under StabilitySettings::friction_model == patch (issue 10), which then moves each
///    corner's friction to centroid + s (corner - centroid) inside check_stability, == pressure
///    (the same about the pressure centre) and == twist (a bound on each patch's twist about
///    its centroid); the default corner model ignores it, so its problems and results are
///    unchanged;
///  - gravity = gravity_mps2 * gravity_dir_object at the COM;
///  - the operation: `wrench_tool` (what the tool applies to the object, tool frame, about the
///    tool origin) rotated into the object frame, applied at T_object_tool's origin (Eq. 1).
/// Throws std::out_of_range for an object_face outside `faces_object`.
void build_stability_problem(const ContactProfile& profile,
                             const std::vector<BoxFace>& faces_object, const ObjectMass& mass,
                             const Wrench& wrench_tool, const Pose& T_object_tool,
                             StabilityProblem& problem);

/// The same for a task operation (its wrench_tool and T_object_tool).
void build_stability_problem(const ContactProfile& profile,
                             const std::vector<BoxFace>& faces_object, const ObjectMass& mass,
                             const Operation& operation, StabilityProblem& problem);

/// Convenience overload returning a new problem, with the object's faces and mass from `object`.
[[nodiscard]] StabilityProblem build_stability_problem(const ContactProfile& profile,
                                                       const ObjectModel& object,
                                                       double gravity_mps2,
                                                       const Operation& operation);

}  // namespace holdfast
