// Tests of plan/src/arm_motion.cpp: RRTConnect arm motions on the stool scene, re-checked
// independently (dense 1 cm / 1 degree collision checks, joint position, velocity and
// acceleration limits), invalid goals, a walled-off goal, determinism, the timing law.
#include "holdfast/plan/arm_motion.hpp"

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/model/scene_loader.hpp"

namespace holdfast {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Bounding-sphere radius of a shape about its frame origin (the re-check's own helper).
double shape_radius(const Shape& shape) {
  if (const auto* b = std::get_if<BoxShape>(&shape)) return 0.5 * b->size_m.norm();
  if (const auto* c = std::get_if<CylinderShape>(&shape)) {
    return std::sqrt(c->radius_m * c->radius_m + 0.25 * c->length_m * c->length_m);
  }
  return std::get<SphereShape>(shape).radius_m;
}

// An independent re-check of a motion: collision-free at a resolution of 1 cm of any shape
// point (measured from the actual shape poses: origin displacement + radius * rotation angle,
// bisecting until both are small) and 1 degree of any joint.
class DenseChecker {
 public:
  DenseChecker(const RobotModel& robot, const CollisionModel& model, const ArmChain& chain,
               Eigen::VectorXd q_robot, Pose T_world_object, std::optional<Pose> T_gripper_object,
               std::vector<AllowedPair> allowed)
      : robot_(robot), model_(model), chain_(chain), ws_(model), kin_(robot),
        q_(std::move(q_robot)), T_world_object_(T_world_object),
        T_gripper_object_(T_gripper_object), allowed_(std::move(allowed)) {
    if (T_gripper_object_) {
      for (int b : hand_bodies(model_, robot_, chain_)) {
        allowed_.push_back({b, object_body(model_), PairRule::kTouch});
      }
    }
  }

  // Shape world poses (robot shapes and the object's shapes) at q_arm; also checks collision.
  bool valid(const ArmVector& q_arm, std::vector<std::pair<Pose, double>>* shapes) {
    ++checks;
    set_arm_joint_values(chain_, q_arm, q_);
    forward_kinematics(robot_, kin_, q_);
    Pose T_obj = T_world_object_;
    if (T_gripper_object_) T_obj = link_pose(robot_, kin_, chain_.tip_link) * *T_gripper_object_;
    scene_body_poses(model_, kin_, T_obj, poses_);
    if (shapes != nullptr) {
      shapes->clear();
      for (int l = 0; l < robot_.num_links(); ++l) {
        for (const PlacedShape& s : robot_.link(l).collision_shapes) {
          shapes->emplace_back(kin_.T_world_links()[static_cast<std::size_t>(l)] * s.T_parent_shape,
                               shape_radius(s.shape));
        }
      }
      for (const PlacedShape& s : model_.body(object_body(model_)).shapes) {
        shapes->emplace_back(T_obj * s.T_parent_shape, shape_radius(s.shape));
      }
    }
    const CollisionResult r = in_collision(model_, ws_, poses_, allowed_);
    if (r.colliding) last_pair = std::string(r.name_a) + " / " + std::string(r.name_b);
    return !r.colliding;
  }

  // "" if the straight joint-space segment a -> b is free at the resolution, else a message.
  std::string check_segment(const ArmVector& a, const ArmVector& b) {
    std::vector<std::pair<Pose, double>> sa;
    std::vector<std::pair<Pose, double>> sb;
    if (!valid(a, &sa)) return "collision at segment start: " + last_pair;
    return check_between(a, b, sa, sb, 0);
  }

  int checks = 0;
  std::string last_pair;

 private:
  std::string check_between(const ArmVector& a, const ArmVector& b,
                            const std::vector<std::pair<Pose, double>>& sa,
                            std::vector<std::pair<Pose, double>>& sb, int depth) {
    if (!valid(b, &sb)) return "collision: " + last_pair;
    double move_m = 0.0;
    for (std::size_t i = 0; i < sa.size(); ++i) {
      const double angle =
          Eigen::AngleAxisd(sa[i].first.linear().transpose() * sb[i].first.linear()).angle();
      move_m = std::max(move_m, (sb[i].first.translation() - sa[i].first.translation()).norm() +
                                    sa[i].second * angle);
    }
    const double joint = (b - a).cwiseAbs().maxCoeff();
    if ((move_m <= 0.01 && joint <= 1.0 * kDeg) || depth > 30) return {};
    const ArmVector mid = 0.5 * (a + b);
    std::vector<std::pair<Pose, double>> sm;
    std::string left = check_between(a, mid, sa, sm, depth + 1);
    if (!left.empty()) return left;
    std::vector<std::pair<Pose, double>> sm2;
    valid(mid, &sm2);
    return check_between(mid, b, sm2, sb, depth + 1);
  }

  const RobotModel& robot_;
  const CollisionModel& model_;
  const ArmChain& chain_;
  CollisionWorkspace ws_;
  KinematicsWorkspace kin_;
  Eigen::VectorXd q_;
  std::vector<Pose> poses_;
  Pose T_world_object_;
  std::optional<Pose> T_gripper_object_;
  std::vector<AllowedPair> allowed_;
};

// The trajectory's limits and timing (independent of the planner's code).
std::string check_limits(const RobotModel& robot, const ArmChain& chain,
                         const ArmMotionResult& r, const ArmMotionSettings& s) {
  std::ostringstream os;
  const double tol = 1e-9;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const ArmTrajectoryPoint& p = r.trajectory[k];
    for (int i = 0; i < 7; ++i) {
      const Joint& joint = robot.joint(chain.joints[static_cast<std::size_t>(i)]);
      const double vmax = s.velocity_scale * joint.limits.velocity;
      if (p.q[i] < joint.limits.lower - tol || p.q[i] > joint.limits.upper + tol) {
        os << "point " << k << " " << joint.name << " q = " << p.q[i] << " outside limits";
        return os.str();
      }
      if (std::abs(p.qd[i]) > vmax * (1 + 1e-9)) {
        os << "point " << k << " " << joint.name << " qd = " << p.qd[i] << " > " << vmax;
        return os.str();
      }
      if (k == 0) continue;
      const ArmTrajectoryPoint& prev = r.trajectory[k - 1];
      const double dt = p.t_s - prev.t_s;
      if (!(dt > 0.0)) {
        os << "point " << k << ": time not increasing (dt = " << dt << ")";
        return os.str();
      }
      if (std::abs(p.q[i] - prev.q[i]) / dt > vmax * (1 + 1e-6)) {
        os << "interval " << k << " " << joint.name << " mean velocity "
           << std::abs(p.q[i] - prev.q[i]) / dt << " > " << vmax;
        return os.str();
      }
      if (std::abs(p.qd[i] - prev.qd[i]) / dt > s.acceleration_limit_rad_s2 * (1 + 1e-6)) {
        os << "interval " << k << " " << joint.name << " acceleration "
           << std::abs(p.qd[i] - prev.qd[i]) / dt;
        return os.str();
      }
    }
  }
  return {};
}

class ArmMotionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<Scene>(
        load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/stool.yaml"));
    robot_ = std::make_unique<RobotModel>(
        load_urdf_file(std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf"));
    model_ = std::make_unique<CollisionModel>(
        make_scene_collision_model(*robot_, scene_->object, scene_->environment));
  }
  static void TearDownTestSuite() {
    model_.reset();
    robot_.reset();
    scene_.reset();
  }

  static Eigen::VectorXd neutral_robot() {
    Eigen::VectorXd q = robot_->zero_configuration();
    for (const ArmChain& arm : robot_->arms()) set_arm_joint_values(arm, arm.neutral, q);
    return q;
  }
  static ArmMotionScene stool_state() {
    ArmMotionScene s;
    s.q_robot = neutral_robot();
    s.T_world_object = scene_->initial.T_world_object;
    return s;
  }
  static std::vector<AllowedPair> resting() {
    return touch_pairs(object_body(*model_), environment_bodies(*model_));
  }
  static const ArmChain& left() { return robot_->arms()[0]; }
  static DenseChecker checker() {
    const ArmMotionScene s = stool_state();
    return DenseChecker(*robot_, *model_, left(), s.q_robot, s.T_world_object, std::nullopt,
                        resting());
  }

  // A collision-free left-arm goal (seeded search) whose straight segment from neutral is NOT
  // free, so the search has to go around something.
  static ArmVector blocked_goal() {
    DenseChecker dense = checker();
    std::mt19937_64 rng(42);
    for (int attempt = 0; attempt < 3000; ++attempt) {
      ArmVector q;
      for (int i = 0; i < 7; ++i) {
        std::uniform_real_distribution<double> u(left().lower[i], left().upper[i]);
        q[i] = u(rng);
      }
      if (!dense.valid(q, nullptr)) continue;
      if (!dense.check_segment(left().neutral, q).empty()) return q;
    }
    ADD_FAILURE() << "no blocked goal found";
    return left().neutral;
  }

  static std::unique_ptr<Scene> scene_;
  static std::unique_ptr<RobotModel> robot_;
  static std::unique_ptr<CollisionModel> model_;
};
std::unique_ptr<Scene> ArmMotionTest::scene_;
std::unique_ptr<RobotModel> ArmMotionTest::robot_;
std::unique_ptr<CollisionModel> ArmMotionTest::model_;

TEST_F(ArmMotionTest, FindsMotionAroundObstaclesAndItPassesTheDenseRecheck) {
  const ArmVector q_start = left().neutral;
  const ArmVector q_goal = blocked_goal();
  ArmMotionSettings settings;
  settings.planning_time_s = 1.0;
  const ArmMotionResult r =
      plan_arm_motion(*robot_, *model_, stool_state(), Arm::left, q_start, q_goal, resting(),
                      settings);
  ASSERT_EQ(r.status, ArmMotionStatus::solved) << to_string(r.status) << ": " << r.message;
  ASSERT_GE(r.path.size(), 3u);  // the straight segment collides: at least one via point
  EXPECT_EQ(r.path.front(), q_start);
  EXPECT_EQ(r.path.back(), q_goal);
  ASSERT_GE(r.trajectory.size(), r.path.size());
  EXPECT_EQ(r.trajectory.front().q, q_start);
  EXPECT_EQ(r.trajectory.back().q, q_goal);
  EXPECT_EQ(r.trajectory.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(r.trajectory.back().t_s, r.duration_s);
  EXPECT_EQ(r.trajectory.back().qd, ArmVector::Zero());
  EXPECT_GT(r.checks, 0);
  EXPECT_LT(r.planning_s, settings.planning_time_s + settings.simplify_time_s + 0.5);

  DenseChecker dense = checker();
  for (std::size_t k = 1; k < r.trajectory.size(); ++k) {
    const std::string m = dense.check_segment(r.trajectory[k - 1].q, r.trajectory[k].q);
    ASSERT_TRUE(m.empty()) << "trajectory interval " << k << ": " << m;
  }
  const std::string limits = check_limits(*robot_, left(), r, settings);
  EXPECT_TRUE(limits.empty()) << limits;
  // The re-check's own straight segment start -> goal does collide (the planner went around).
  EXPECT_FALSE(dense.check_segment(q_start, q_goal).empty());
}

TEST_F(ArmMotionTest, SameSeedSamePathOtherSeedStillValid) {
  const ArmVector q_goal = blocked_goal();
  ArmMotionSettings settings;
  settings.seed = 7;
  settings.simplify_time_s = 10.0;  // rounds, not the clock, end the simplification (see header)
  const auto run = [&](const ArmMotionSettings& s) {
    return plan_arm_motion(*robot_, *model_, stool_state(), Arm::left, left().neutral, q_goal,
                           resting(), s);
  };
  const ArmMotionResult a = run(settings);
  const ArmMotionResult b = run(settings);
  ASSERT_TRUE(a.solved()) << a.message;
  ASSERT_TRUE(b.solved()) << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << i;
  EXPECT_EQ(a.checks, b.checks);
  EXPECT_EQ(a.duration_s, b.duration_s);

  settings.seed = 8;
  const ArmMotionResult c = run(settings);
  ASSERT_TRUE(c.solved()) << c.message;
  DenseChecker dense = checker();
  for (std::size_t k = 1; k < c.path.size(); ++k) {
    EXPECT_EQ(dense.check_segment(c.path[k - 1], c.path[k]), "") << k;
  }
}

// One robot and collision model shared by two threads planning at once: each call owns its
// workspaces and OMPL objects, so each gets the serial answer.
TEST_F(ArmMotionTest, ParallelCallsGiveTheSerialAnswer) {
  const ArmVector q_goal = blocked_goal();
  ArmMotionSettings settings;
  settings.seed = 5;
  settings.simplify_time_s = 10.0;  // rounds, not the clock, end the simplification (see header)
  const auto run = [&] {
    return plan_arm_motion(*robot_, *model_, stool_state(), Arm::left, left().neutral, q_goal,
                           resting(), settings);
  };
  const ArmMotionResult serial = run();
  ASSERT_TRUE(serial.solved()) << serial.message;
  ArmMotionResult a;
  ArmMotionResult b;
  std::thread ta([&] { a = run(); });
  std::thread tb([&] { b = run(); });
  ta.join();
  tb.join();
  for (const ArmMotionResult* r : {&a, &b}) {
    ASSERT_TRUE(r->solved()) << r->message;
    ASSERT_EQ(r->path.size(), serial.path.size());
    for (std::size_t i = 0; i < r->path.size(); ++i) EXPECT_EQ(r->path[i], serial.path[i]) << i;
  }
}

TEST_F(ArmMotionTest, StraightMotionWhenFree) {
  ArmVector q_goal = left().neutral;
  q_goal[0] += 0.2;  // a small s0 turn
  const ArmMotionResult r = plan_arm_motion(*robot_, *model_, stool_state(), Arm::left,
                                            left().neutral, q_goal, resting());
  ASSERT_TRUE(r.solved()) << r.message;
  ASSERT_EQ(r.path.size(), 2u);
  // 0.2 rad at 0.5 * 1.5 rad/s and 1.5 rad/s^2: 0.75^2 / 1.5 = 0.375 > 0.2 -> triangular,
  // T = 2 sqrt(0.2 / 1.5).
  EXPECT_NEAR(r.duration_s, 2.0 * std::sqrt(0.2 / 1.5), 1e-12);
  const std::string limits = check_limits(*robot_, left(), r, ArmMotionSettings{});
  EXPECT_TRUE(limits.empty()) << limits;
}

TEST_F(ArmMotionTest, GoalInsideTheTableIsGoalInvalid) {
  // A seeded search for a left-arm configuration whose hand is inside the table.
  DenseChecker dense = checker();
  std::mt19937_64 rng(5);
  std::optional<ArmVector> inside;
  for (int attempt = 0; attempt < 5000 && !inside; ++attempt) {
    ArmVector q;
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(left().lower[i], left().upper[i]);
      q[i] = u(rng);
    }
    if (!dense.valid(q, nullptr) && dense.last_pair.find("table") != std::string::npos &&
        dense.last_pair.find("left_") != std::string::npos) {
      inside = q;
    }
  }
  ASSERT_TRUE(inside.has_value());
  const ArmMotionResult r = plan_arm_motion(*robot_, *model_, stool_state(), Arm::left,
                                            left().neutral, *inside, resting());
  EXPECT_EQ(r.status, ArmMotionStatus::goal_invalid);
  EXPECT_NE(r.message.find("q_goal"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("table"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_TRUE(r.trajectory.empty());

  // Swapped: the same configuration as the start.
  const ArmMotionResult s = plan_arm_motion(*robot_, *model_, stool_state(), Arm::left, *inside,
                                            left().neutral, resting());
  EXPECT_EQ(s.status, ArmMotionStatus::start_invalid);
  EXPECT_NE(s.message.find("q_start"), std::string::npos) << s.message;
}

// check_arm_motion_ends: plan_arm_motion's start and goal checks alone, the same statuses and
// messages; both ends valid is solved without a path, even where only a search gets through.
TEST_F(ArmMotionTest, TheEndChecksAloneGiveTheSameVerdicts) {
  ArmVector outside = left().neutral;
  outside[3] = left().upper[3] + 0.1;
  for (const auto& [q_start, q_goal] :
       {std::make_pair(left().neutral, outside), std::make_pair(outside, left().neutral)}) {
    const ArmMotionResult planned = plan_arm_motion(*robot_, *model_, stool_state(), Arm::left,
                                                    q_start, q_goal, resting());
    const ArmMotionResult ends = check_arm_motion_ends(*robot_, *model_, stool_state(), Arm::left,
                                                       q_start, q_goal, resting());
    EXPECT_EQ(ends.status, planned.status);
    EXPECT_NE(ends.status, ArmMotionStatus::solved);
    EXPECT_EQ(ends.message, planned.message);
  }
  const ArmMotionResult around = check_arm_motion_ends(*robot_, *model_, stool_state(), Arm::left,
                                                       left().neutral, blocked_goal(), resting());
  EXPECT_EQ(around.status, ArmMotionStatus::solved) << around.message;
  EXPECT_TRUE(around.path.empty());
  EXPECT_TRUE(around.trajectory.empty());
}

TEST_F(ArmMotionTest, GoalOutsideJointLimitsIsGoalInvalidNamingTheJoint) {
  ArmVector q_goal = left().neutral;
  q_goal[3] = left().upper[3] + 0.1;
  const ArmMotionResult r = plan_arm_motion(*robot_, *model_, stool_state(), Arm::left,
                                            left().neutral, q_goal, resting());
  EXPECT_EQ(r.status, ArmMotionStatus::goal_invalid);
  EXPECT_NE(r.message.find("left_e1"), std::string::npos) << r.message;
}

TEST_F(ArmMotionTest, BadInputsThrowNamingTheValue) {
  ArmMotionScene s = stool_state();
  s.q_robot.resize(3);
  try {
    (void)plan_arm_motion(*robot_, *model_, s, Arm::left, left().neutral, left().neutral, {});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 entries"), std::string::npos) << e.what();
  }
  ArmMotionSettings bad;
  bad.velocity_scale = 1.5;
  try {
    validate(bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_scale = 1.5"), std::string::npos) << e.what();
  }
  bad = ArmMotionSettings{};
  bad.planning_time_s = 0.0;
  EXPECT_THROW(validate(bad), std::invalid_argument);
  EXPECT_NO_THROW(validate(ArmMotionSettings{}));
}

// The walled-off scene: the left arm carries a 0.50 x 0.40 x 0.01 m board; a large wall
// (4 m square) across the stretched-out arm's wrist has one opening, 0.20 m square (diagonal
// 0.28 m): the wrist fits through, the board never does (its narrowest cross-section is 0.40 m
// wide). The goal holds the board beyond the wall.
struct WallSetup {
  CollisionModel model;
  Eigen::VectorXd q_robot;
  ArmVector q_goal;
  Pose T_gripper_object = Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // wall normal, pointing away from the robot
  Eigen::Vector3d wall_origin = Eigen::Vector3d::Zero();
};

WallSetup make_wall_setup(const RobotModel& robot, Eigen::VectorXd q_robot) {
  const ArmChain& arm = robot.arms()[0];
  WallSetup w;
  w.q_robot = std::move(q_robot);
  w.q_goal = ArmVector::Zero();
  w.q_goal[0] = -0.7854;  // arm stretched out straight ahead (+x)
  Eigen::VectorXd q = w.q_robot;
  set_arm_joint_values(arm, w.q_goal, q);
  KinematicsWorkspace kin(robot);
  forward_kinematics(robot, kin, q);
  w.axis = link_pose(robot, kin, arm.tip_link).linear().col(2);
  w.wall_origin = link_pose(robot, kin, robot.link_index("left_wrist")).translation();
  Pose T_world_wall = Pose::Identity();
  const Eigen::Vector3d x = w.axis.unitOrthogonal();
  T_world_wall.linear().col(0) = x;
  T_world_wall.linear().col(1) = w.axis.cross(x);
  T_world_wall.linear().col(2) = w.axis;
  T_world_wall.translation() = w.wall_origin;
  const double H = 2.0;   // wall half size (m)
  const double h = 0.10;  // hole half size (m)
  const auto box = [&](const char* name, double cx, double cy, double sx, double sy) {
    return PlacedShape{name, BoxShape{Eigen::Vector3d(sx, sy, 0.02)},
                       T_world_wall * Eigen::Translation3d(cx, cy, 0.0)};
  };
  Structure wall{"wall", Material{"concrete", 0.5},
                 {box("top", 0.0, 0.5 * (h + H), 2 * H, H - h),
                  box("bottom", 0.0, -0.5 * (h + H), 2 * H, H - h),
                  box("left", -0.5 * (h + H), 0.0, H - h, 2 * h),
                  box("right", 0.5 * (h + H), 0.0, H - h, 2 * h)}};
  const EnvironmentModel environment({wall});
  const ObjectModel board = ObjectModel::from_mass(
      "board", {PlacedShape{"board", BoxShape{Eigen::Vector3d(0.5, 0.4, 0.01)}, Pose::Identity()}},
      0.25, Material{"foam_board", 0.5});
  w.model = make_scene_collision_model(robot, board, environment);
  // The board 3 cm beyond the tip, its 0.50 m side along the approach axis, flat in tip y-z.
  w.T_gripper_object.linear() << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  w.T_gripper_object.translation() = Eigen::Vector3d(0.0, 0.0, 0.03 + 0.25);
  return w;
}

// Signed distances (min, max) of the board's corners from the wall plane at q_arm.
std::pair<double, double> board_side(const RobotModel& robot, const WallSetup& w,
                                     const ArmVector& q_arm) {
  const ArmChain& arm = robot.arms()[0];
  Eigen::VectorXd q = w.q_robot;
  set_arm_joint_values(arm, q_arm, q);
  KinematicsWorkspace kin(robot);
  forward_kinematics(robot, kin, q);
  const Pose T_world_board = link_pose(robot, kin, arm.tip_link) * w.T_gripper_object;
  double lo = 1e9;
  double hi = -1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1 ? 0.25 : -0.25), (c & 2 ? 0.2 : -0.2),
                                 (c & 4 ? 0.005 : -0.005));
    const double d = w.axis.dot(T_world_board * corner - w.wall_origin);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return {lo, hi};
}

// Seeded search for valid configurations with the carried board entirely on the near side.
std::vector<ArmVector> near_side_configurations(const RobotModel& robot, const WallSetup& w,
                                                DenseChecker& dense, int count) {
  const ArmChain& arm = robot.arms()[0];
  std::mt19937_64 rng(11);
  std::vector<ArmVector> out;
  for (int attempt = 0; attempt < 20000 && static_cast<int>(out.size()) < count; ++attempt) {
    ArmVector c;
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(arm.lower[i], arm.upper[i]);
      c[i] = u(rng);
    }
    if (board_side(robot, w, c).second < -0.02 && dense.valid(c, nullptr)) out.push_back(c);
  }
  return out;
}

// Start and goal are both valid but in different components of the free space: the planner must
// use its whole budget and report a timeout.
TEST_F(ArmMotionTest, CarriedBoardBehindAWallWithASmallHoleIsTimeout) {
  const WallSetup w = make_wall_setup(*robot_, neutral_robot());
  DenseChecker dense(*robot_, w.model, left(), w.q_robot, Pose::Identity(), w.T_gripper_object,
                     {});
  ASSERT_TRUE(dense.valid(w.q_goal, nullptr)) << dense.last_pair;
  ASSERT_GT(board_side(*robot_, w, w.q_goal).first, 0.02);  // the board is beyond the wall
  const std::vector<ArmVector> starts = near_side_configurations(*robot_, w, dense, 1);
  ASSERT_EQ(starts.size(), 1u);

  ArmMotionScene state;
  state.q_robot = w.q_robot;
  state.T_gripper_object = w.T_gripper_object;
  ArmMotionSettings settings;
  settings.planning_time_s = 1.0;
  const ArmMotionResult r =
      plan_arm_motion(*robot_, w.model, state, Arm::left, starts[0], w.q_goal, {}, settings);
  EXPECT_EQ(r.status, ArmMotionStatus::timeout) << to_string(r.status) << ": " << r.message;
  EXPECT_GE(r.planning_s, 0.9 * settings.planning_time_s);
  EXPECT_LT(r.planning_s, settings.planning_time_s + 0.5);  // slack for a loaded machine
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.checks, 1000);
}

// The carried board moves with the gripper: a motion between two near-side configurations is
// found and the dense re-check (board included) finds no collision.
TEST_F(ArmMotionTest, CarriedBoardMotionOnTheNearSidePassesTheDenseRecheck) {
  const WallSetup w = make_wall_setup(*robot_, neutral_robot());
  DenseChecker dense(*robot_, w.model, left(), w.q_robot, Pose::Identity(), w.T_gripper_object,
                     {});
  const std::vector<ArmVector> ends = near_side_configurations(*robot_, w, dense, 2);
  ASSERT_EQ(ends.size(), 2u);
  ArmMotionScene state;
  state.q_robot = w.q_robot;
  state.T_gripper_object = w.T_gripper_object;
  ArmMotionSettings settings;
  settings.planning_time_s = 1.0;
  const ArmMotionResult r =
      plan_arm_motion(*robot_, w.model, state, Arm::left, ends[0], ends[1], {}, settings);
  ASSERT_TRUE(r.solved()) << to_string(r.status) << ": " << r.message;
  for (std::size_t k = 1; k < r.trajectory.size(); ++k) {
    const std::string m = dense.check_segment(r.trajectory[k - 1].q, r.trajectory[k].q);
    ASSERT_TRUE(m.empty()) << "trajectory interval " << k << ": " << m;
  }
  const std::string limits = check_limits(*robot_, left(), r, settings);
  EXPECT_TRUE(limits.empty()) << limits;
  EXPECT_LT(board_side(*robot_, w, r.trajectory.back().q).second, -0.02);

  // The planner sees the carried board too: a goal where only the board hits the wall is
  // goal_invalid, and the message names the board.
  std::mt19937_64 rng(3);
  std::optional<ArmVector> board_in_wall;
  for (int attempt = 0; attempt < 20000 && !board_in_wall; ++attempt) {
    ArmVector c;
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(left().lower[i], left().upper[i]);
      c[i] = u(rng);
    }
    if (!dense.valid(c, nullptr) && dense.last_pair.find("object/board") != std::string::npos &&
        dense.last_pair.find("wall") != std::string::npos) {
      board_in_wall = c;
    }
  }
  ASSERT_TRUE(board_in_wall.has_value());
  const ArmMotionResult bad =
      plan_arm_motion(*robot_, w.model, state, Arm::left, ends[0], *board_in_wall, {}, settings);
  EXPECT_EQ(bad.status, ArmMotionStatus::goal_invalid);
  EXPECT_NE(bad.message.find("object/board"), std::string::npos) << bad.message;
}

TEST(ArmMotionTiming, SynchronizedTrapezoidDurations) {
  const ArmVector v = ArmVector::Constant(1.0);
  ArmVector a = ArmVector::Zero();
  ArmVector b = ArmVector::Zero();
  EXPECT_EQ(segment_duration_s(a, b, v, 1.0), 0.0);
  b[0] = 1.0;  // triangular: exactly reaches v at the midpoint
  EXPECT_NEAR(segment_duration_s(a, b, v, 1.0), 2.0, 1e-12);
  b[0] = 2.0;  // 1 s accelerate, 1 s cruise, 1 s decelerate
  EXPECT_NEAR(segment_duration_s(a, b, v, 1.0), 3.0, 1e-12);
  b[0] = -2.0;
  EXPECT_NEAR(segment_duration_s(a, b, v, 1.0), 3.0, 1e-12);
  // A slow joint with a shorter distance dominates: joint 1 at 0.25 rad/s over 1 rad.
  ArmVector v2 = v;
  v2[1] = 0.25;
  b[0] = 2.0;
  b[1] = 1.0;
  // sd_max = min(1/2, 0.25/1) = 0.25, sdd_max = 1/2: T = 1/0.25 + 0.25/0.5 = 4.5.
  EXPECT_NEAR(segment_duration_s(a, b, v2, 1.0), 4.5, 1e-12);
}

}  // namespace
}  // namespace holdfast
