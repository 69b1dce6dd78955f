#pragma once
// Collision models built from the other models: the robot (links with collision shapes), the
// object and the environment; and the body poses of a configuration after forward kinematics.
//
// Body layout of the models built here (body indices):
//   robot links that have collision shapes, in link order (body name = link name,
//   CollisionBody::source_index = link index);
//   then, for scene models, the object (body name "object/<object name>") and one body per
//   environment structure ("environment/<structure name>", its boxes in the world frame).
//
// Default allowed pairs (kIgnore) among robot links, each with its reason (AllowReason):
//   * kSameRigidBody: links of one rigid body (connected through fixed joints only,
//     Link::rigid_body equal): they never move relative to each other;
//   * kJointAdjacent: links whose rigid bodies are joined by one movable joint (parent-child
//     through any joint, including fixed chains on either side; e.g. left_gripper_base -
//     left_lower_forearm through left_w2 and the fixed hand joints);
//   * kCoupledFingers: two links moved by joints of one mechanism (one joint mimics the other)
//     with the same parent rigid body, i.e. the two fingers of a parallel gripper: their mutual
//     contact is the gripper closing, not a collision;
//   * kAlwaysColliding: link pairs that collide in every one of
//     RobotCollisionOptions::always_colliding_samples random in-limit configurations (seeded):
//     checking them would reject every configuration (for the project's Baxter: the torso box,
//     which is the torso mesh's bounding box, always contains the lower shoulders and the
//     first part of the upper elbows; the long *_visual sleeve cylinders always reach into the
//     next elbow / forearm link);
//   * kApproximation: the named pairs of RobotCollisionOptions::ignored_link_pairs present in the
//     robot (by default baxter_approximation_pairs()).
// Nothing else is allowed by default: other link pairs, robot-object, robot-environment and
// object-environment pairs are kCheck; environment structures among themselves are kIgnore
// (CollisionModel's rule). The intended contacts of a configuration (object on a support,
// fingers on the object) are passed per query as extra kTouch pairs.
//
// Typical use (candidate check, OMPL validity checker; one set of workspaces per thread):
//   const CollisionModel model = make_scene_collision_model(robot, object, environment);
//   CollisionWorkspace ws(model);
//   KinematicsWorkspace kinematics(robot);
//   std::vector<Pose> poses;
//   std::vector<AllowedPair> intended = touch_pairs(object_body(model), {support_bodies...});
//   for (int b : hand_bodies(model, robot, robot.arm("left"))) {
//     intended.push_back({b, object_body(model), PairRule::kTouch});   // a left-hand grasp
//   }
//   forward_kinematics(robot, kinematics, q);
//   scene_body_poses(model, kinematics, T_world_object, poses);
//   if (in_collision(model, ws, poses, intended).colliding) { /* reject */ }

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/environment.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast {

/// Named link pairs ignored because of known approximations in the project's Baxter URDF
/// (robots/baxter/baxter.urdf), both arms: (torso, <side>_upper_elbow_visual) - the torso box is
/// the bounding box of the torso mesh and grazes the upper-arm sleeve at the neutral pose
/// (1.0 cm); (<side>_wrist, <side>_upper_forearm_visual) - the official 0.272 m forearm sleeve
/// cylinder reaches into the wrist cylinder at the w1 joint (1.0 cm at neutral); the real
/// wrist cannot fold into its forearm within w1's limits.
[[nodiscard]] const std::vector<std::pair<std::string, std::string>>& baxter_approximation_pairs();

struct RobotCollisionOptions {
  /// Random in-limit configurations (seeded) used to find always-colliding pairs; 0: none.
  int always_colliding_samples = 500;
  std::uint64_t seed = 1;
  /// Link pairs to ignore by name; pairs naming a link the robot does not have (or a link
  /// without collision shapes) are skipped.
  std::vector<std::pair<std::string, std::string>> ignored_link_pairs =
      baxter_approximation_pairs();
};

enum class AllowReason : std::uint8_t {
  kSameRigidBody,
  kJointAdjacent,
  kCoupledFingers,
  kAlwaysColliding,
  kApproximation
};
/// "same_rigid_body", "joint_adjacent", "coupled_fingers", "always_colliding", "approximation".
const char* to_string(AllowReason reason);

/// One ignored robot link pair (body indices into the bodies list it was made for).
struct RobotAllowedPair {
  int body_a = -1;
  int body_b = -1;
  AllowReason reason = AllowReason::kSameRigidBody;
};

/// One body per robot link with collision shapes, in link order (see the file comment).
[[nodiscard]] std::vector<CollisionBody> robot_collision_bodies(const RobotModel& robot);

/// The default ignored pairs among `bodies` (as made by robot_collision_bodies; other bodies
/// are left alone), with reasons, ordered by (body_a, body_b). Runs forward kinematics for the
/// always-colliding samples (about 0.1 ms each for the Baxter).
[[nodiscard]] std::vector<RobotAllowedPair> robot_allowed_pairs(
    const RobotModel& robot, const std::vector<CollisionBody>& bodies,
    const RobotCollisionOptions& options = {});

/// The robot alone (self-collision).
[[nodiscard]] CollisionModel make_robot_collision_model(const RobotModel& robot,
                                                        CollisionSettings settings = {},
                                                        const RobotCollisionOptions& options = {});

/// Robot, object and environment.
[[nodiscard]] CollisionModel make_scene_collision_model(const RobotModel& robot,
                                                        const ObjectModel& object,
                                                        const EnvironmentModel& environment,
                                                        CollisionSettings settings = {},
                                                        const RobotCollisionOptions& options = {});

/// Fills T_world_bodies (resized to model.num_bodies() if needed; no allocation when it already
/// has that size) for a model built here: robot links from the last forward_kinematics() in
/// `kinematics`, the object at T_world_object, environment bodies at the identity.
void scene_body_poses(const CollisionModel& model, const KinematicsWorkspace& kinematics,
                      const Pose& T_world_object, std::vector<Pose>& T_world_bodies);

/// The body of robot link `link` (std::nullopt if the link has no collision shapes).
[[nodiscard]] std::optional<int> link_body(const CollisionModel& model, int link);
/// The first kObject body; -1 if there is none.
[[nodiscard]] int object_body(const CollisionModel& model);
/// Every kEnvironment body, in order.
[[nodiscard]] std::vector<int> environment_bodies(const CollisionModel& model);

/// The bodies of the arm's hand link and every link below it (gripper base, fingers, finger
/// tips), in body order: the bodies a grasp or press contact of that arm may put on the object.
[[nodiscard]] std::vector<int> hand_bodies(const CollisionModel& model, const RobotModel& robot,
                                           const ArmChain& arm);

/// kTouch pairs between one body and each of `others` (e.g. the object and the supports it
/// rests on, or a gripper's finger bodies and the object).
[[nodiscard]] std::vector<AllowedPair> touch_pairs(int body, const std::vector<int>& others);

}  // namespace holdfast
