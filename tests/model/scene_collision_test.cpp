// Tests of model/src/scene_collision.cpp: collision models of the project's Baxter, an object
// and an environment, and the body poses after forward kinematics.

#include "holdfast/model/scene_collision.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "holdfast/model/scene_loader.hpp"

namespace holdfast {
namespace {

const std::string kBaxterUrdf = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";

/// The facts file's neutral arm pose (S5 limb.py), both arms.
ArmVector neutral_arm() {
  ArmVector q;
  q << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
  return q;
}

class BaxterCollision : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(kBaxterUrdf)) return;
    robot_ = new RobotModel(load_urdf_file(kBaxterUrdf));
    model_ = new CollisionModel(make_robot_collision_model(*robot_));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete robot_;
    model_ = nullptr;
    robot_ = nullptr;
  }
  void SetUp() override {
    if (robot_ == nullptr) GTEST_SKIP() << kBaxterUrdf << " not present yet";
  }

  /// Both arms neutral, fingers at `finger_q` (left finger joint value; mimic applied).
  Eigen::VectorXd neutral_q(double finger_q = 0.0) const {
    Eigen::VectorXd q = robot_->zero_configuration();
    for (const ArmChain& arm : robot_->arms()) {
      set_arm_joint_values(arm, neutral_arm(), q);
      for (const int f : arm.finger_joints) {
        const Joint& joint = robot_->joint(f);
        if (!joint.mimic) q[joint.q_index] = finger_q;
      }
    }
    apply_mimic_joints(*robot_, q);
    return q;
  }

  std::vector<Pose> poses_at(const Eigen::VectorXd& q) const {
    KinematicsWorkspace kinematics(*robot_);
    forward_kinematics(*robot_, kinematics, q);
    std::vector<Pose> poses;
    scene_body_poses(*model_, kinematics, Pose::Identity(), poses);
    return poses;
  }

  PairRule rule(const std::string& a, const std::string& b) const {
    return model_->rule(model_->body_index(a), model_->body_index(b));
  }

  static RobotModel* robot_;
  static CollisionModel* model_;
};

RobotModel* BaxterCollision::robot_ = nullptr;
CollisionModel* BaxterCollision::model_ = nullptr;

TEST_F(BaxterCollision, OneBodyPerLinkWithShapes) {
  int links_with_shapes = 0;
  for (int i = 0; i < robot_->num_links(); ++i) {
    const Link& link = robot_->link(i);
    if (link.collision_shapes.empty()) {
      EXPECT_FALSE(link_body(*model_, i).has_value()) << link.name;
      continue;
    }
    ++links_with_shapes;
    const auto body = link_body(*model_, i);
    ASSERT_TRUE(body.has_value()) << link.name;
    EXPECT_EQ(model_->body(*body).name, link.name);
    EXPECT_EQ(model_->body(*body).group, CollisionGroup::kRobotLink);
    EXPECT_EQ(model_->body(*body).shapes.size(), link.collision_shapes.size());
  }
  EXPECT_EQ(model_->num_bodies(), links_with_shapes);
  EXPECT_EQ(object_body(*model_), -1);
  EXPECT_TRUE(environment_bodies(*model_).empty());
}

TEST_F(BaxterCollision, AllowedPairsFollowTheTreeAndNothingMore) {
  // One movable joint apart (through fixed chains on either side): ignored.
  EXPECT_EQ(rule("torso", "left_upper_shoulder"), PairRule::kIgnore);
  EXPECT_EQ(rule("left_upper_elbow", "left_lower_elbow"), PairRule::kIgnore);
  EXPECT_EQ(rule("left_lower_forearm", "left_gripper_base"), PairRule::kIgnore);  // w2 + fixed
  EXPECT_EQ(rule("left_gripper_base", "l_gripper_l_finger"), PairRule::kIgnore);
  // One rigid body: ignored.
  EXPECT_EQ(rule("torso", "pedestal"), PairRule::kIgnore);
  EXPECT_EQ(rule("left_wrist", "left_hand"), PairRule::kIgnore);
  // Two fingers of one gripper (mimic-coupled): ignored; fingers of different grippers: checked.
  EXPECT_EQ(rule("l_gripper_l_finger_tip", "l_gripper_r_finger_tip"), PairRule::kIgnore);
  EXPECT_EQ(rule("l_gripper_l_finger_tip", "r_gripper_l_finger_tip"), PairRule::kCheck);
  // Two or more movable joints apart: checked.
  EXPECT_EQ(rule("left_upper_shoulder", "left_upper_elbow"), PairRule::kCheck);
  EXPECT_EQ(rule("torso", "left_hand"), PairRule::kCheck);
  EXPECT_EQ(rule("torso", "left_wrist"), PairRule::kCheck);
  EXPECT_EQ(rule("pedestal", "l_gripper_l_finger_tip"), PairRule::kCheck);
  EXPECT_EQ(rule("left_hand", "right_hand"), PairRule::kCheck);
  EXPECT_EQ(rule("collision_head_link_1", "left_lower_elbow"), PairRule::kCheck);

  // The always-colliding pairs found by sampling are exactly these (both arms).
  const std::vector<CollisionBody> bodies = robot_collision_bodies(*robot_);
  std::vector<std::pair<std::string, std::string>> always, approximations;
  for (const RobotAllowedPair& p : robot_allowed_pairs(*robot_, bodies)) {
    const auto names = std::make_pair(bodies[p.body_a].name, bodies[p.body_b].name);
    if (p.reason == AllowReason::kAlwaysColliding) always.push_back(names);
    if (p.reason == AllowReason::kApproximation) approximations.push_back(names);
  }
  using P = std::pair<std::string, std::string>;
  EXPECT_THAT(always, ::testing::UnorderedElementsAre(
                          P{"torso", "left_lower_shoulder"}, P{"torso", "left_upper_elbow"},
                          P{"torso", "right_lower_shoulder"}, P{"torso", "right_upper_elbow"},
                          P{"left_lower_elbow", "left_upper_elbow_visual"},
                          P{"left_lower_forearm", "left_upper_forearm_visual"},
                          P{"right_lower_elbow", "right_upper_elbow_visual"},
                          P{"right_lower_forearm", "right_upper_forearm_visual"}));
  EXPECT_THAT(approximations, ::testing::UnorderedElementsAre(
                                  P{"torso", "left_upper_elbow_visual"},
                                  P{"torso", "right_upper_elbow_visual"},
                                  P{"left_wrist", "left_upper_forearm_visual"},
                                  P{"right_wrist", "right_upper_forearm_visual"}));
}

TEST_F(BaxterCollision, NeutralPoseIsCollisionFree) {
  CollisionWorkspace ws(*model_);
  for (const double finger_q : {0.0, 0.01, 0.020833}) {
    const std::vector<Pose> poses = poses_at(neutral_q(finger_q));
    const CollisionResult hit = in_collision(*model_, ws, poses);
    EXPECT_FALSE(hit.colliding) << hit.name_a << " - " << hit.name_b << " (finger " << finger_q
                                << ")";
    EXPECT_TRUE(all_collisions(*model_, ws, poses).empty());
    EXPECT_GT(min_distance(*model_, ws, poses).distance_m, 0.0);
  }
  // The zero configuration too.
  EXPECT_FALSE(in_collision(*model_, ws, poses_at(robot_->zero_configuration())).colliding);
}

TEST_F(BaxterCollision, WithoutTheSampledAndNamedRulesTheNeutralPoseCollides) {
  // The rules matter: with adjacency alone, the coarse torso box and sleeves collide.
  RobotCollisionOptions options;
  options.always_colliding_samples = 0;
  options.ignored_link_pairs.clear();
  const CollisionModel bare = make_robot_collision_model(*robot_, {}, options);
  CollisionWorkspace ws(bare);
  const std::vector<Pose> poses = poses_at(neutral_q());
  const auto pairs = all_collisions(bare, ws, poses);
  std::vector<std::string> names;
  for (const auto& p : pairs) names.push_back(p.name_a + "-" + p.name_b);
  EXPECT_THAT(names, ::testing::Contains("torso-left_lower_shoulder"));
  EXPECT_THAT(names, ::testing::Contains("left_wrist-left_upper_forearm_visual"));
}

TEST_F(BaxterCollision, LeftHandDrivenIntoTheTorsoCollides) {
  Eigen::VectorXd q = neutral_q();
  ArmVector into_torso;
  into_torso << -1.0, 0.0, 0.0, 2.5, 0.0, 0.5, 0.0;  // swing in, elbow folded
  set_arm_joint_values(robot_->arm("left"), into_torso, q);
  KinematicsWorkspace kinematics(*robot_);
  forward_kinematics(*robot_, kinematics, q);
  // The hand origin is inside the torso box (independent check of the geometry).
  const int torso = robot_->link_index("torso");
  const PlacedShape& torso_box = robot_->link(torso).collision_shapes.at(0);
  const Eigen::Vector3d hand_in_box =
      (link_pose(*robot_, kinematics, torso) * torso_box.T_parent_shape).inverse() *
      link_pose(*robot_, kinematics, robot_->link_index("left_hand")).translation();
  const Eigen::Vector3d half = 0.5 * std::get<BoxShape>(torso_box.shape).size_m;
  EXPECT_TRUE((hand_in_box.cwiseAbs().array() < half.array()).all()) << hand_in_box.transpose();

  std::vector<Pose> poses;
  scene_body_poses(*model_, kinematics, Pose::Identity(), poses);
  CollisionWorkspace ws(*model_);
  const CollisionResult hit = in_collision(*model_, ws, poses);
  ASSERT_TRUE(hit.colliding);
  bool torso_hand = false;
  for (const CollidingPair& p : all_collisions(*model_, ws, poses)) {
    if (p.name_a == "torso" && p.name_b == "left_hand") {
      torso_hand = true;
      EXPECT_LT(p.signed_distance_m, -0.02);
    }
    // Only left-arm links are involved; the right arm stays neutral.
    EXPECT_THAT(p.name_a + p.name_b, ::testing::Not(::testing::HasSubstr("right")));
    EXPECT_THAT(p.name_a + p.name_b, ::testing::Not(::testing::HasSubstr("r_gripper")));
  }
  EXPECT_TRUE(torso_hand);
  // Halfway between neutral and this pose the hand is still clear of the torso.
  Eigen::VectorXd q_half = neutral_q();
  set_arm_joint_values(robot_->arm("left"), 0.5 * (neutral_arm() + into_torso), q_half);
  const double d_half =
      signed_distance(*model_, ws, model_->body_index("torso"), model_->body_index("left_hand"),
                      poses_at(q_half));
  EXPECT_GT(d_half, 0.0);
}

TEST_F(BaxterCollision, SceneModelWithBoardAndTable) {
  // A 40 x 30 x 2 cm board on a table top at z = -0.05 in front of the robot.
  const ObjectModel board = ObjectModel::from_mass(
      "board", {PlacedShape{"board", BoxShape{Eigen::Vector3d(0.4, 0.3, 0.02)}, Pose::Identity()}},
      0.5, Material{"foam", 0.5});
  const EnvironmentModel environment(
      {Structure{"table",
                 Material{"wood", 0.4},
                 {PlacedShape{"top", BoxShape{Eigen::Vector3d(0.8, 1.2, 0.05)},
                              pose_from_xyz_rpy(Eigen::Vector3d(0.85, 0.0, -0.075),
                                                Eigen::Vector3d::Zero())}}}});
  const CollisionModel scene = make_scene_collision_model(*robot_, board, environment);
  EXPECT_EQ(scene.num_bodies(), model_->num_bodies() + 2);
  const int object = object_body(scene);
  ASSERT_EQ(object, model_->num_bodies());
  EXPECT_EQ(scene.body(object).name, "object/board");
  ASSERT_EQ(environment_bodies(scene), std::vector<int>{object + 1});
  EXPECT_EQ(scene.body(object + 1).name, "environment/table");
  EXPECT_EQ(scene.rule(object, object + 1), PairRule::kCheck);
  EXPECT_EQ(scene.allowed_pairs().size(), model_->allowed_pairs().size());

  KinematicsWorkspace kinematics(*robot_);
  forward_kinematics(*robot_, kinematics, neutral_q());
  const Pose T_world_board =
      pose_from_xyz_rpy(Eigen::Vector3d(0.75, 0.0, -0.04), Eigen::Vector3d(0, 0, 0.3));
  std::vector<Pose> poses;
  scene_body_poses(scene, kinematics, T_world_board, poses);
  ASSERT_EQ(static_cast<int>(poses.size()), scene.num_bodies());
  const int left_hand_body = *link_body(scene, robot_->link_index("left_hand"));
  EXPECT_TRUE(poses[left_hand_body].isApprox(
      link_pose(*robot_, kinematics, robot_->link_index("left_hand"))));
  EXPECT_TRUE(poses[object].isApprox(T_world_board));
  EXPECT_TRUE(poses[object + 1].isApprox(Pose::Identity()));

  CollisionWorkspace ws(scene);
  const std::vector<AllowedPair> resting = touch_pairs(object, environment_bodies(scene));
  // Resting exactly on the table top (z = -0.05): a collision unless the contact is intended.
  const CollisionResult plain = in_collision(scene, ws, poses);
  ASSERT_TRUE(plain.colliding);
  EXPECT_EQ(plain.name_a, "object/board");
  EXPECT_EQ(plain.name_b, "environment/table");
  EXPECT_FALSE(in_collision(scene, ws, poses, resting).colliding);
  // Sunk 5 mm into the table: not a resting contact.
  std::vector<Pose> sunk = poses;
  sunk[object].translation().z() -= 0.005;
  EXPECT_TRUE(in_collision(scene, ws, sunk, resting).colliding);
  // The robot's left gripper pushed into the board collides with it (not an intended contact).
  Eigen::VectorXd q = neutral_q();
  KinematicsWorkspace kin2(*robot_);
  forward_kinematics(*robot_, kin2, q);
  const Pose T_world_tip = link_pose(*robot_, kin2, robot_->arm("left").tip_link);
  // Put the board so that it contains the left gripper's endpoint frame.
  const Pose T_world_board_at_tip =
      pose_from_xyz_rpy(T_world_tip.translation(), Eigen::Vector3d::Zero());
  scene_body_poses(scene, kin2, T_world_board_at_tip, poses);
  const auto pairs = all_collisions(scene, ws, poses, resting);
  bool finger_board = false;
  for (const auto& p : pairs) {
    if (p.name_b == "object/board" && p.name_a.find("l_gripper") == 0) finger_board = true;
  }
  EXPECT_TRUE(finger_board);
  // hand_bodies: the left hand and everything below it. Ignoring those against the board
  // clears every left-hand / board pair.
  const std::vector<int> left_hand = hand_bodies(scene, *robot_, robot_->arm("left"));
  std::vector<std::string> names;
  for (const int b : left_hand) names.push_back(scene.body(b).name);
  EXPECT_THAT(names, ::testing::ElementsAre("left_hand", "left_gripper_base", "l_gripper_l_finger",
                                            "l_gripper_l_finger_tip", "l_gripper_r_finger",
                                            "l_gripper_r_finger_tip"));
  std::vector<AllowedPair> ignore_hand = resting;
  for (const int b : left_hand) ignore_hand.push_back({b, object, PairRule::kIgnore});
  for (const auto& p : all_collisions(scene, ws, poses, ignore_hand)) {
    EXPECT_FALSE(p.body_b == object &&
                 std::find(left_hand.begin(), left_hand.end(), p.body_a) != left_hand.end())
        << p.name_a;
  }
}

TEST_F(BaxterCollision, RandomConfigurationsAreAnsweredConsistently) {
  // Many random in-limit configurations: no crash in the narrowphase (FCL 0.7's EPA used to
  // abort on overlapping cylinders), and in_collision agrees with all_collisions and
  // min_distance.
  std::mt19937_64 rng(11);
  KinematicsWorkspace kinematics(*robot_);
  CollisionWorkspace ws(*model_);
  std::vector<Pose> poses;
  int colliding = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q = robot_->zero_configuration();
    for (const ArmChain& arm : robot_->arms()) {
      ArmVector q_arm;
      for (int j = 0; j < ArmChain::kDof; ++j) {
        q_arm[j] = std::uniform_real_distribution<double>(arm.lower[j], arm.upper[j])(rng);
      }
      set_arm_joint_values(arm, q_arm, q);
    }
    forward_kinematics(*robot_, kinematics, q);
    scene_body_poses(*model_, kinematics, Pose::Identity(), poses);
    const bool hit = in_collision(*model_, ws, poses).colliding;
    const auto pairs = all_collisions(*model_, ws, poses);
    EXPECT_EQ(hit, !pairs.empty());
    const DistanceResult d = min_distance(*model_, ws, poses);
    if (hit) {
      EXPECT_LE(d.distance_m, 0.0);
      ++colliding;
    } else {
      EXPECT_GT(d.distance_m, 0.0);
    }
  }
  // Random full-range configurations of both arms often self-collide, but not always.
  EXPECT_GT(colliding, n / 10);
  EXPECT_LT(colliding, n);
}

TEST_F(BaxterCollision, StoolSceneBoardRestsWithoutCollisions) {
  const std::string path = std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/stool.yaml";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present yet";
  const Scene scene = load_scene(path);
  const CollisionModel model =
      make_scene_collision_model(*robot_, scene.object, scene.environment);
  const int object = object_body(model);
  ASSERT_GE(object, 0);
  EXPECT_EQ(model.body(object).name, "object/" + scene.object.name());
  EXPECT_EQ(environment_bodies(model).size(), scene.environment.structures().size());
  KinematicsWorkspace kinematics(*robot_);
  forward_kinematics(*robot_, kinematics, neutral_q());
  std::vector<Pose> poses;
  scene_body_poses(model, kinematics, scene.initial.T_world_object, poses);
  CollisionWorkspace ws(model);
  const auto resting = touch_pairs(object, environment_bodies(model));
  // The board at its initial pose touches its support (an intended contact) and nothing else.
  bool touches_support = false;
  for (const int env : environment_bodies(model)) {
    if (std::abs(signed_distance(model, ws, object, env, poses)) < 1e-6) touches_support = true;
  }
  EXPECT_TRUE(touches_support);
  for (const CollidingPair& p : all_collisions(model, ws, poses, resting)) {
    EXPECT_NE(p.body_b, object) << p.name_a;
    EXPECT_NE(p.body_a, object) << p.name_b;
  }
}

TEST(SceneCollisionHelpers, TouchPairsAndSizes) {
  const auto pairs = touch_pairs(3, {5, 7});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].body_a, 3);
  EXPECT_EQ(pairs[1].body_b, 7);
  EXPECT_EQ(pairs[1].rule, PairRule::kTouch);
  EXPECT_STREQ(to_string(AllowReason::kAlwaysColliding), "always_colliding");
}

}  // namespace
}  // namespace holdfast
