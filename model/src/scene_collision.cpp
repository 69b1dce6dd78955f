#include "holdfast/model/scene_collision.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace holdfast {

std::vector<CollisionBody> robot_collision_bodies(const RobotModel& robot) {
  std::vector<CollisionBody> bodies;
  for (int i = 0; i < robot.num_links(); ++i) {
    const Link& link = robot.link(i);
    if (link.collision_shapes.empty()) continue;
    CollisionBody body;
    body.name = link.name;
    body.group = CollisionGroup::kRobotLink;
    body.shapes = link.collision_shapes;
    body.source_index = i;
    bodies.push_back(std::move(body));
  }
  return bodies;
}

const std::vector<std::pair<std::string, std::string>>& baxter_approximation_pairs() {
  static const std::vector<std::pair<std::string, std::string>> pairs{
      {"torso", "left_upper_elbow_visual"},
      {"torso", "right_upper_elbow_visual"},
      {"left_wrist", "left_upper_forearm_visual"},
      {"right_wrist", "right_upper_forearm_visual"},
  };
  return pairs;
}

const char* to_string(AllowReason reason) {
  switch (reason) {
    case AllowReason::kSameRigidBody: return "same_rigid_body";
    case AllowReason::kJointAdjacent: return "joint_adjacent";
    case AllowReason::kCoupledFingers: return "coupled_fingers";
    case AllowReason::kAlwaysColliding: return "always_colliding";
    case AllowReason::kApproximation: return "approximation";
  }
  return "?";
}

namespace {

std::pair<int, int> ordered(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

/// Random q within the limits (continuous joints in [-pi, pi]), mimic joints applied.
Eigen::VectorXd random_configuration(const RobotModel& robot, std::mt19937_64& rng) {
  const Eigen::VectorXd lower = robot.lower_limits();
  const Eigen::VectorXd upper = robot.upper_limits();
  Eigen::VectorXd q(robot.num_q());
  for (int i = 0; i < robot.num_q(); ++i) {
    const double lo = std::isfinite(lower[i]) ? lower[i] : -M_PI;
    const double hi = std::isfinite(upper[i]) ? upper[i] : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  apply_mimic_joints(robot, q);
  return q;
}

}  // namespace

std::vector<RobotAllowedPair> robot_allowed_pairs(const RobotModel& robot,
                                                  const std::vector<CollisionBody>& bodies,
                                                  const RobotCollisionOptions& options) {
  // Rigid bodies joined by one movable joint: (rigid body of the parent link, child link).
  std::set<std::pair<int, int>> joined;
  // Rigid bodies moved by coupled joints (one mimics the other) from the same parent.
  std::set<std::pair<int, int>> coupled;
  for (const Joint& joint : robot.joints()) {
    if (!joint.movable()) continue;
    const int parent = robot.link(joint.parent_link).rigid_body;
    const int child = robot.link(joint.child_link).rigid_body;
    joined.insert(ordered(parent, child));
    if (joint.mimic && joint.mimic->mimicked_joint >= 0) {
      const Joint& leader = robot.joint(joint.mimic->mimicked_joint);
      if (robot.link(leader.parent_link).rigid_body == parent) {
        coupled.insert(ordered(child, robot.link(leader.child_link).rigid_body));
      }
    }
  }
  std::map<std::pair<int, int>, AllowReason> allowed;
  const int n = static_cast<int>(bodies.size());
  std::vector<int> robot_bodies;
  for (int i = 0; i < n; ++i) {
    if (bodies[i].group == CollisionGroup::kRobotLink) robot_bodies.push_back(i);
  }
  for (std::size_t x = 0; x < robot_bodies.size(); ++x) {
    const int i = robot_bodies[x];
    const int rb_i = robot.link(bodies[i].source_index).rigid_body;
    for (std::size_t y = x + 1; y < robot_bodies.size(); ++y) {
      const int j = robot_bodies[y];
      const int rb_j = robot.link(bodies[j].source_index).rigid_body;
      if (rb_i == rb_j) {
        allowed[{i, j}] = AllowReason::kSameRigidBody;
      } else if (joined.count(ordered(rb_i, rb_j)) > 0) {
        allowed[{i, j}] = AllowReason::kJointAdjacent;
      } else if (coupled.count(ordered(rb_i, rb_j)) > 0) {
        allowed[{i, j}] = AllowReason::kCoupledFingers;
      }
    }
  }
  // Named approximation pairs.
  auto body_of = [&](const std::string& link_name) -> int {
    for (const int b : robot_bodies) {
      if (bodies[b].name == link_name) return b;
    }
    return -1;
  };
  for (const auto& [name_a, name_b] : options.ignored_link_pairs) {
    const int a = body_of(name_a), b = body_of(name_b);
    if (a < 0 || b < 0 || a == b) continue;
    allowed.emplace(ordered(a, b), AllowReason::kApproximation);
  }
  // Always-colliding pairs: collide in every sample with the rules so far.
  if (options.always_colliding_samples > 0 && robot.num_q() > 0 && !robot_bodies.empty()) {
    std::vector<AllowedPair> so_far;
    for (const auto& [pair, reason] : allowed) so_far.push_back({pair.first, pair.second,
                                                                 PairRule::kIgnore});
    // Only the robot bodies matter here; others get no shapes so they never collide.
    std::vector<CollisionBody> probe_bodies = bodies;
    for (CollisionBody& body : probe_bodies) {
      if (body.group != CollisionGroup::kRobotLink) body.shapes.clear();
    }
    const CollisionModel probe(std::move(probe_bodies), so_far);
    CollisionWorkspace ws(probe);
    KinematicsWorkspace kinematics(robot);
    std::mt19937_64 rng(options.seed);
    std::vector<Pose> poses = probe.default_poses();
    std::map<std::pair<int, int>, int> counts;
    for (int k = 0; k < options.always_colliding_samples; ++k) {
      forward_kinematics(robot, kinematics, random_configuration(robot, rng));
      for (const int b : robot_bodies) {
        poses[b] = kinematics.T_world_links()[static_cast<std::size_t>(bodies[b].source_index)];
      }
      const std::vector<CollidingPair> pairs = all_collisions(probe, ws, poses);
      if (k == 0) {
        for (const CollidingPair& p : pairs) counts[{p.body_a, p.body_b}] = 1;
      } else {
        for (const CollidingPair& p : pairs) {
          auto it = counts.find({p.body_a, p.body_b});
          if (it != counts.end()) ++it->second;
        }
      }
    }
    for (const auto& [pair, count] : counts) {
      if (count == options.always_colliding_samples) {
        allowed.emplace(pair, AllowReason::kAlwaysColliding);
      }
    }
  }
  std::vector<RobotAllowedPair> out;
  out.reserve(allowed.size());
  for (const auto& [pair, reason] : allowed) out.push_back({pair.first, pair.second, reason});
  return out;
}

namespace {

std::vector<AllowedPair> as_ignored(const std::vector<RobotAllowedPair>& pairs) {
  std::vector<AllowedPair> out;
  out.reserve(pairs.size());
  for (const RobotAllowedPair& p : pairs) out.push_back({p.body_a, p.body_b, PairRule::kIgnore});
  return out;
}

}  // namespace

CollisionModel make_robot_collision_model(const RobotModel& robot, CollisionSettings settings,
                                          const RobotCollisionOptions& options) {
  std::vector<CollisionBody> bodies = robot_collision_bodies(robot);
  const std::vector<AllowedPair> allowed = as_ignored(robot_allowed_pairs(robot, bodies, options));
  return CollisionModel(std::move(bodies), allowed, settings);
}

CollisionModel make_scene_collision_model(const RobotModel& robot, const ObjectModel& object,
                                          const EnvironmentModel& environment,
                                          CollisionSettings settings,
                                          const RobotCollisionOptions& options) {
  std::vector<CollisionBody> bodies = robot_collision_bodies(robot);
  const std::vector<AllowedPair> allowed = as_ignored(robot_allowed_pairs(robot, bodies, options));
  CollisionBody object_body;
  object_body.name = "object/" + object.name();
  object_body.group = CollisionGroup::kObject;
  object_body.shapes = object.boxes();
  bodies.push_back(std::move(object_body));
  for (const Structure& structure : environment.structures()) {
    CollisionBody body;
    body.name = "environment/" + structure.name;
    body.group = CollisionGroup::kEnvironment;
    body.shapes = structure.boxes;
    bodies.push_back(std::move(body));
  }
  return CollisionModel(std::move(bodies), allowed, settings);
}

void scene_body_poses(const CollisionModel& model, const KinematicsWorkspace& kinematics,
                      const Pose& T_world_object, std::vector<Pose>& T_world_bodies) {
  const int n = model.num_bodies();
  if (static_cast<int>(T_world_bodies.size()) != n) {
    T_world_bodies.assign(static_cast<std::size_t>(n), Pose::Identity());
  }
  const std::vector<Pose>& T_world_links = kinematics.T_world_links();
  for (int b = 0; b < n; ++b) {
    const CollisionBody& body = model.bodies()[static_cast<std::size_t>(b)];
    switch (body.group) {
      case CollisionGroup::kRobotLink:
        if (body.source_index < 0 ||
            body.source_index >= static_cast<int>(T_world_links.size())) {
          throw std::invalid_argument(
              "scene_body_poses: body '" + body.name + "' names link " +
              std::to_string(body.source_index) + ", the kinematics workspace has " +
              std::to_string(T_world_links.size()) + " links");
        }
        T_world_bodies[b] = T_world_links[static_cast<std::size_t>(body.source_index)];
        break;
      case CollisionGroup::kObject:
        T_world_bodies[b] = T_world_object;
        break;
      case CollisionGroup::kEnvironment:
        T_world_bodies[b] = Pose::Identity();
        break;
    }
  }
}

std::optional<int> link_body(const CollisionModel& model, int link) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    const CollisionBody& body = model.bodies()[static_cast<std::size_t>(b)];
    if (body.group == CollisionGroup::kRobotLink && body.source_index == link) return b;
  }
  return std::nullopt;
}

int object_body(const CollisionModel& model) {
  for (int b = 0; b < model.num_bodies(); ++b) {
    if (model.bodies()[static_cast<std::size_t>(b)].group == CollisionGroup::kObject) return b;
  }
  return -1;
}

std::vector<int> environment_bodies(const CollisionModel& model) {
  std::vector<int> out;
  for (int b = 0; b < model.num_bodies(); ++b) {
    if (model.bodies()[static_cast<std::size_t>(b)].group == CollisionGroup::kEnvironment) {
      out.push_back(b);
    }
  }
  return out;
}

std::vector<int> hand_bodies(const CollisionModel& model, const RobotModel& robot,
                             const ArmChain& arm) {
  std::vector<int> out;
  for (int b = 0; b < model.num_bodies(); ++b) {
    const CollisionBody& body = model.bodies()[static_cast<std::size_t>(b)];
    if (body.group != CollisionGroup::kRobotLink) continue;
    for (int link = body.source_index; link >= 0; link = robot.link(link).parent_link) {
      if (link == arm.hand_link) {
        out.push_back(b);
        break;
      }
    }
  }
  return out;
}

std::vector<AllowedPair> touch_pairs(int body, const std::vector<int>& others) {
  std::vector<AllowedPair> out;
  out.reserve(others.size());
  for (const int other : others) out.push_back({body, other, PairRule::kTouch});
  return out;
}

}  // namespace holdfast
