// Tests of model/src/collision.cpp: the collision model over FCL on hand-built bodies.

#include "holdfast/model/collision.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace holdfast {
namespace {

using ::testing::HasSubstr;

PlacedShape box(const std::string& name, double x, double y, double z,
                const Pose& T = Pose::Identity()) {
  return PlacedShape{name, BoxShape{Eigen::Vector3d(x, y, z)}, T};
}
PlacedShape cylinder(const std::string& name, double r, double l,
                     const Pose& T = Pose::Identity()) {
  return PlacedShape{name, CylinderShape{r, l}, T};
}
PlacedShape sphere(const std::string& name, double r, const Pose& T = Pose::Identity()) {
  return PlacedShape{name, SphereShape{r}, T};
}
Pose at(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  return pose_from_xyz_rpy(Eigen::Vector3d(x, y, z), Eigen::Vector3d(roll, pitch, yaw));
}

CollisionBody body(const std::string& name, CollisionGroup group, std::vector<PlacedShape> shapes) {
  CollisionBody b;
  b.name = name;
  b.group = group;
  b.shapes = std::move(shapes);
  return b;
}

/// Two bodies "a" and "b" (robot links, so pairs are checked), one shape each.
CollisionModel two_bodies(PlacedShape a, PlacedShape b, std::vector<AllowedPair> allowed = {},
                          CollisionSettings settings = {}) {
  return CollisionModel({body("a", CollisionGroup::kRobotLink, {std::move(a)}),
                         body("b", CollisionGroup::kObject, {std::move(b)})},
                        allowed, settings);
}

double pair_distance(const CollisionModel& model, const Pose& T_world_b) {
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  poses[1] = T_world_b;
  return signed_distance(model, ws, 0, 1, poses);
}

// ---- Hand-computed distances ----

TEST(CollisionDistance, BoxBoxSeparatedBy5cm) {
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), box("b", 0.2, 0.2, 0.2));
  // Centres 0.25 apart along x, half sizes 0.1 + 0.1: gap 0.05.
  EXPECT_NEAR(pair_distance(model, at(0.25, 0.0, 0.0)), 0.05, 1e-6);
  // Offset sideways within the face: still 0.05.
  EXPECT_NEAR(pair_distance(model, at(0.25, 0.07, -0.03)), 0.05, 1e-6);
  // Diagonal gap: 0.05 along x and 0.03 along y -> sqrt(0.05^2 + 0.03^2).
  EXPECT_NEAR(pair_distance(model, at(0.25, 0.23, 0.0)), std::hypot(0.05, 0.03), 1e-6);
}

TEST(CollisionDistance, BoxBoxOverlapping1cm) {
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), box("b", 0.2, 0.2, 0.2));
  EXPECT_NEAR(pair_distance(model, at(0.19, 0.0, 0.0)), -0.01, 1e-4);
  EXPECT_NEAR(pair_distance(model, at(0.0, 0.02, -0.19)), -0.01, 1e-4);
  // Deeper: 0.2 - 0.03 = 0.17 along x is the smallest way out.
  EXPECT_NEAR(pair_distance(model, at(0.03, 0.01, 0.0)), -0.17, 1e-4);
}

TEST(CollisionDistance, RotatedBoxAgainstBox) {
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), box("b", 0.2, 0.2, 0.2));
  // b turned 45 degrees about z: its edge reaches 0.1*sqrt(2) towards a.
  const double reach = 0.1 * std::sqrt(2.0);
  EXPECT_NEAR(pair_distance(model, at(0.1 + reach + 0.03, 0, 0, 0, 0, M_PI / 4)), 0.03, 1e-6);
  EXPECT_NEAR(pair_distance(model, at(0.1 + reach - 0.01, 0, 0, 0, 0, M_PI / 4)), -0.01, 1e-4);
}

TEST(CollisionDistance, BoxCylinder) {
  // Cylinder r 0.1, length 0.4 along its z.
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), cylinder("b", 0.1, 0.4));
  EXPECT_NEAR(pair_distance(model, at(0.25, 0, 0)), 0.05, 1e-6);    // side of the cylinder
  EXPECT_NEAR(pair_distance(model, at(0.19, 0, 0)), -0.01, 1e-4);
  EXPECT_NEAR(pair_distance(model, at(0, 0, 0.35)), 0.05, 1e-6);    // cap: 0.1 + 0.2 + 0.05
  EXPECT_NEAR(pair_distance(model, at(0, 0, 0.29)), -0.01, 1e-4);
  // Lying along y (roll 90 deg), beside the box along x.
  EXPECT_NEAR(pair_distance(model, at(0.25, 0, 0, M_PI / 2, 0, 0)), 0.05, 1e-6);
  EXPECT_NEAR(pair_distance(model, at(0.19, 0, 0, M_PI / 2, 0, 0)), -0.01, 1e-4);
}

TEST(CollisionDistance, SphereCases) {
  const CollisionModel box_sphere = two_bodies(box("a", 0.2, 0.2, 0.2), sphere("b", 0.1));
  EXPECT_NEAR(pair_distance(box_sphere, at(0.25, 0, 0)), 0.05, 1e-6);
  EXPECT_NEAR(pair_distance(box_sphere, at(0.19, 0, 0)), -0.01, 1e-4);
  // Towards a corner: distance from the corner (0.1, 0.1, 0.1) to the centre, minus r.
  EXPECT_NEAR(pair_distance(box_sphere, at(0.2, 0.2, 0.2)), std::sqrt(0.03) - 0.1, 1e-6);

  const CollisionModel sphere_sphere = two_bodies(sphere("a", 0.1), sphere("b", 0.05));
  EXPECT_NEAR(pair_distance(sphere_sphere, at(0.0, 0.2, 0.0)), 0.05, 1e-6);
  EXPECT_NEAR(pair_distance(sphere_sphere, at(0.0, 0.0, 0.14)), -0.01, 1e-4);

  const CollisionModel sphere_cylinder = two_bodies(sphere("a", 0.1), cylinder("b", 0.05, 0.3));
  EXPECT_NEAR(pair_distance(sphere_cylinder, at(0.2, 0.0, 0.0)), 0.05, 1e-6);
  EXPECT_NEAR(pair_distance(sphere_cylinder, at(0.14, 0.0, 0.0)), -0.01, 1e-4);
}

TEST(CollisionDistance, CylinderCylinder) {
  const CollisionModel model = two_bodies(cylinder("a", 0.1, 0.4), cylinder("b", 0.1, 0.4));
  EXPECT_NEAR(pair_distance(model, at(0.25, 0, 0)), 0.05, 1e-5);
  EXPECT_NEAR(pair_distance(model, at(0.19, 0, 0)), -0.01, 1e-4);
  EXPECT_NEAR(pair_distance(model, at(0, 0, 0.45)), 0.05, 1e-5);
  EXPECT_NEAR(pair_distance(model, at(0, 0, 0.39)), -0.01, 1e-4);
}

// in_collision answers a cylinder pair whose capsules are apart without FCL (collision.cpp): on
// random pairs, most of them near touching, its verdict is the signed distance's every time.
TEST(CollisionDistance, CylinderPairVerdictsAgreeWithTheirDistance) {
  std::mt19937_64 rng(1224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int colliding = 0, free = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double ra = 0.03 + 0.03 * (u(rng) + 1.0), rb = 0.03 + 0.03 * (u(rng) + 1.0);
    const double la = 0.05 + 0.2 * (u(rng) + 1.0), lb = 0.05 + 0.2 * (u(rng) + 1.0);
    const CollisionModel model = two_bodies(cylinder("a", ra, la), cylinder("b", rb, lb));
    const Pose T_b = at(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng), 3.2 * u(rng), 3.2 * u(rng),
                        3.2 * u(rng));
    const double d = pair_distance(model, T_b);
    if (std::abs(d) < 1e-6) continue;  // touching: either answer
    CollisionWorkspace ws(model);
    std::vector<Pose> poses = model.default_poses();
    poses[1] = T_b;
    const bool hit = in_collision(model, ws, poses).colliding;
    EXPECT_EQ(hit, d < 0.0) << "trial " << trial << ": distance " << d;
    (hit ? colliding : free)++;
  }
  EXPECT_GT(colliding, 500);
  EXPECT_GT(free, 500);
}

TEST(CollisionDistance, BodyPoseMovesItsShapes) {
  // Body b: two boxes, one of them 0.5 away in b's x; b turned 180 deg about z puts that box
  // on a's other side.
  CollisionModel model({body("a", CollisionGroup::kRobotLink, {box("a0", 0.2, 0.2, 0.2)}),
                        body("b", CollisionGroup::kObject,
                             {box("near", 0.1, 0.1, 0.1, at(0.0, 0.0, 0.0)),
                              box("far", 0.1, 0.1, 0.1, at(0.5, 0.0, 0.0))})},
                       {});
  // b at x = 0.35: near box spans [0.3, 0.4] (gap 0.2), far box at 0.85.
  EXPECT_NEAR(pair_distance(model, at(0.35, 0, 0)), 0.2, 1e-6);
  // Turned by pi about z, the far box comes to x - 0.5: at 0.75 it spans [0.2, 0.3] (gap 0.1).
  EXPECT_NEAR(pair_distance(model, at(0.75, 0, 0, 0, 0, M_PI)), 0.1, 1e-6);
  // At 0.6 it spans [0.05, 0.15]: 5 cm into a.
  EXPECT_NEAR(pair_distance(model, at(0.6, 0, 0, 0, 0, M_PI)), -0.05, 1e-4);
}

TEST(CollisionDistance, BodyWithoutShapesIsInfinitelyFar) {
  CollisionModel model({body("a", CollisionGroup::kRobotLink, {box("a0", 0.2, 0.2, 0.2)}),
                        body("empty", CollisionGroup::kRobotLink, {})},
                       {});
  CollisionWorkspace ws(model);
  const auto poses = model.default_poses();
  EXPECT_TRUE(std::isinf(signed_distance(model, ws, 0, 1, poses)));
  EXPECT_FALSE(in_collision(model, ws, poses).colliding);
}

TEST(CollisionAabb, RotatedCylinderBoundsAreExact) {
  CollisionModel model({body("c", CollisionGroup::kRobotLink, {cylinder("c0", 0.1, 0.4)})}, {});
  CollisionWorkspace ws(model);
  // Axis tilted 30 deg about x: axis (0, -sin30, cos30).
  std::vector<Pose> poses{at(1.0, 2.0, 3.0, M_PI / 6, 0, 0)};
  (void)in_collision(model, ws, poses);
  const auto [lo, hi] = body_aabb(ws, 0);
  const double s = 0.5, c = std::sqrt(3.0) / 2;
  const Eigen::Vector3d half(0.1, 0.1 * c + 0.2 * s, 0.1 * s + 0.2 * c);
  EXPECT_LT((hi - Eigen::Vector3d(1, 2, 3) - half).norm(), 1e-12);
  EXPECT_LT((Eigen::Vector3d(1, 2, 3) - lo - half).norm(), 1e-12);
}

// ---- Rules: checked, touching, ignored ----

TEST(CollisionRules, NonAllowedOverlapIsReportedWithNames) {
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), box("b", 0.2, 0.2, 0.2));
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  poses[1] = at(0.25, 0, 0);
  EXPECT_FALSE(in_collision(model, ws, poses).colliding);
  poses[1] = at(0.199, 0, 0);
  const CollisionResult hit = in_collision(model, ws, poses);
  ASSERT_TRUE(hit.colliding);
  EXPECT_EQ(hit.body_a, 0);
  EXPECT_EQ(hit.body_b, 1);
  EXPECT_EQ(hit.name_a, "a");
  EXPECT_EQ(hit.name_b, "b");
  // Default clearance 0: exact touching of a non-allowed pair counts as a collision.
  poses[1] = at(0.2, 0, 0);
  EXPECT_TRUE(in_collision(model, ws, poses).colliding);
  poses[1] = at(0.2005, 0, 0);
  EXPECT_FALSE(in_collision(model, ws, poses).colliding);
}

TEST(CollisionRules, IgnoredPairIsNeverReported) {
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), box("b", 0.2, 0.2, 0.2),
                                          {{0, 1, PairRule::kIgnore}});
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();  // fully overlapping
  EXPECT_FALSE(in_collision(model, ws, poses).colliding);
  EXPECT_TRUE(all_collisions(model, ws, poses).empty());
  EXPECT_EQ(model.rule(1, 0), PairRule::kIgnore);
  // signed_distance ignores rules.
  EXPECT_NEAR(signed_distance(model, ws, 0, 1, poses), -0.2, 1e-4);
}

TEST(CollisionRules, TouchPairMayPenetrateUpToTheTolerance) {
  // An object resting on a table: allowed contact with the default 1 mm tolerance.
  const CollisionModel model = two_bodies(box("table", 1.0, 1.0, 0.1), box("board", 0.3, 0.2, 0.02),
                                          {{0, 1, PairRule::kTouch}});
  EXPECT_DOUBLE_EQ(model.settings().contact_tolerance_m, 1e-3);
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  const double resting_z = 0.05 + 0.01;
  for (const double sink_m : {-0.002, 0.0, 0.0005, 0.0009}) {
    poses[1] = at(0.1, 0.0, resting_z - sink_m);
    EXPECT_FALSE(in_collision(model, ws, poses).colliding) << "sink " << sink_m;
  }
  for (const double sink_m : {0.0012, 0.005, 0.03}) {
    poses[1] = at(0.1, 0.0, resting_z - sink_m);
    const CollisionResult hit = in_collision(model, ws, poses);
    EXPECT_TRUE(hit.colliding) << "sink " << sink_m;
    const auto pairs = all_collisions(model, ws, poses);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].rule, PairRule::kTouch);
    EXPECT_NEAR(pairs[0].signed_distance_m, -sink_m, 1e-4);
  }
}

TEST(CollisionRules, ExtraAllowedPairsApplyToOneQueryOnly) {
  // Gripper finger, board, table: the finger pinching the board is an intended contact of one
  // configuration only.
  CollisionModel model({body("finger", CollisionGroup::kRobotLink, {box("pad", 0.02, 0.02, 0.05)}),
                        body("board", CollisionGroup::kObject, {box("b", 0.3, 0.2, 0.02)}),
                        body("table", CollisionGroup::kEnvironment, {box("t", 1, 1, 0.1)})},
                       {{1, 2, PairRule::kTouch}});
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  poses[1] = at(0.0, 0.0, 0.06);             // board on the table
  poses[0] = at(0.14, 0.0, 0.06 + 0.0345);   // pad 0.5 mm into the board's top near its edge
  const CollisionResult plain = in_collision(model, ws, poses);
  ASSERT_TRUE(plain.colliding);
  EXPECT_EQ(plain.name_a, "finger");
  EXPECT_EQ(plain.name_b, "board");
  const std::vector<AllowedPair> grasp{{0, 1, PairRule::kTouch}};
  EXPECT_FALSE(in_collision(model, ws, poses, grasp).colliding);
  // An extra rule cannot tighten a base rule: (board, table) stays kTouch even if kCheck is given.
  EXPECT_FALSE(in_collision(model, ws, poses, {{0, 1, PairRule::kTouch}, {2, 1, PairRule::kCheck}})
                   .colliding);
  // The base model is unchanged after the query.
  EXPECT_TRUE(in_collision(model, ws, poses).colliding);
  // Pushing the pad 5 mm in is more than a touch.
  poses[0] = at(0.14, 0.0, 0.06 + 0.030);
  EXPECT_TRUE(in_collision(model, ws, poses, grasp).colliding);
  EXPECT_FALSE(in_collision(model, ws, poses, {{1, 0, PairRule::kIgnore}}).colliding);
}

TEST(CollisionRules, EnvironmentPairsAreIgnoredByDefault) {
  CollisionModel model({body("table", CollisionGroup::kEnvironment, {box("t", 1, 1, 0.1)}),
                        body("wall", CollisionGroup::kEnvironment, {box("w", 0.1, 1, 1)}),
                        body("board", CollisionGroup::kObject, {box("b", 0.3, 0.2, 0.02)})},
                       {});
  EXPECT_EQ(model.rule(0, 1), PairRule::kIgnore);
  EXPECT_EQ(model.rule(0, 2), PairRule::kCheck);
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  poses[2] = at(0, 0, 1.0);
  EXPECT_FALSE(in_collision(model, ws, poses).colliding);  // table and wall overlap: ignored
  poses[2] = at(0, 0, 0.0);
  const auto pairs = all_collisions(model, ws, poses);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].name_a, "table");
  EXPECT_EQ(pairs[0].name_b, "board");
  EXPECT_EQ(pairs[1].name_a, "wall");
  EXPECT_EQ(pairs[1].name_b, "board");
  const auto allowed = model.allowed_pairs();
  ASSERT_EQ(allowed.size(), 1u);
  EXPECT_EQ(allowed[0].body_a, 0);
  EXPECT_EQ(allowed[0].body_b, 1);
}

TEST(CollisionRules, ClearanceMakesNearPairsCollide) {
  CollisionSettings settings;
  settings.clearance_m = 0.02;
  const CollisionModel model =
      two_bodies(box("a", 0.2, 0.2, 0.2), sphere("b", 0.1), {}, settings);
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  poses[1] = at(0.215, 0, 0);  // gap 0.015 < clearance
  EXPECT_TRUE(in_collision(model, ws, poses).colliding);
  poses[1] = at(0.225, 0, 0);  // gap 0.025
  EXPECT_FALSE(in_collision(model, ws, poses).colliding);
  // The broadphase inflates by the clearance: a gap along y only.
  poses[1] = at(0.0, 0.215, 0);
  EXPECT_TRUE(in_collision(model, ws, poses).colliding);
}

TEST(CollisionMinDistance, ClosestNonAllowedPairWithPoints) {
  CollisionModel model({body("a", CollisionGroup::kRobotLink, {box("a0", 0.2, 0.2, 0.2)}),
                        body("b", CollisionGroup::kRobotLink, {sphere("b0", 0.1)}),
                        body("c", CollisionGroup::kObject, {sphere("c0", 0.1)})},
                       {{0, 1, PairRule::kIgnore}});
  CollisionWorkspace ws(model);
  std::vector<Pose> poses = model.default_poses();
  poses[1] = at(0.15, 0, 0);   // overlaps a, but ignored
  poses[2] = at(0, 0, 0.27);   // 0.07 above a, 0.17*... from b
  const DistanceResult d = min_distance(model, ws, poses);
  EXPECT_NEAR(d.distance_m, 0.07, 1e-6);
  EXPECT_EQ(d.name_a, "a");
  EXPECT_EQ(d.name_b, "c");
  EXPECT_NEAR(d.point_a_world.z(), 0.1, 1e-6);
  EXPECT_NEAR(d.point_b_world.z(), 0.17, 1e-6);
  // With the pair (a, c) allowed, the closest kCheck pair is (b, c).
  const DistanceResult d2 = min_distance(model, ws, poses, {{0, 2, PairRule::kTouch}});
  EXPECT_EQ(d2.name_a, "b");
  EXPECT_NEAR(d2.distance_m, std::hypot(0.15, 0.27) - 0.2, 1e-6);
  // Nothing within 1 cm.
  const DistanceResult d3 = min_distance(model, ws, poses, {}, 0.01);
  EXPECT_TRUE(std::isinf(d3.distance_m));
  EXPECT_EQ(d3.body_a, -1);
}

// ---- Broadphase against brute force, and threads ----

struct RandomScene {
  CollisionModel model;
  std::vector<std::vector<Pose>> pose_sets;
};

RandomScene random_scene(std::uint64_t seed, int num_bodies, int num_pose_sets) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> size(0.03, 0.25);
  std::uniform_real_distribution<double> pos(-0.6, 0.6);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  std::uniform_int_distribution<int> kind(0, 2);
  std::vector<CollisionBody> bodies;
  for (int i = 0; i < num_bodies; ++i) {
    std::vector<PlacedShape> shapes;
    const int num_shapes = 1 + i % 3;
    for (int s = 0; s < num_shapes; ++s) {
      const Pose T = at(0.3 * pos(rng), 0.3 * pos(rng), 0.3 * pos(rng), ang(rng), ang(rng), ang(rng));
      const std::string name = "s" + std::to_string(s);
      switch (kind(rng)) {
        case 0: shapes.push_back(box(name, size(rng), size(rng), size(rng), T)); break;
        case 1: shapes.push_back(cylinder(name, 0.5 * size(rng), size(rng), T)); break;
        default: shapes.push_back(sphere(name, 0.5 * size(rng), T)); break;
      }
    }
    bodies.push_back(body("body" + std::to_string(i),
                          i % 5 == 0 ? CollisionGroup::kEnvironment : CollisionGroup::kRobotLink,
                          std::move(shapes)));
  }
  std::vector<AllowedPair> allowed;
  for (int i = 1; i < num_bodies; i += 4) allowed.push_back({i, i + 1 < num_bodies ? i + 1 : 0,
                                                             PairRule::kIgnore});
  for (int i = 2; i < num_bodies; i += 6) allowed.push_back({i, (i + 3) % num_bodies,
                                                             PairRule::kTouch});
  RandomScene scene{CollisionModel(std::move(bodies), allowed), {}};
  for (int k = 0; k < num_pose_sets; ++k) {
    std::vector<Pose> poses;
    for (int i = 0; i < num_bodies; ++i) {
      poses.push_back(at(2 * pos(rng), 2 * pos(rng), pos(rng), ang(rng), ang(rng), ang(rng)));
    }
    scene.pose_sets.push_back(std::move(poses));
  }
  return scene;
}

TEST(CollisionBroadphase, AgreesWithBruteForceOnRandomScenes) {
  const RandomScene scene = random_scene(42, 30, 60);
  const CollisionModel& model = scene.model;
  CollisionWorkspace ws(model);
  const double tol = model.settings().contact_tolerance_m;
  // Per-query extra rules on top of the base ones.
  const std::vector<AllowedPair> extra{{0, 3, PairRule::kTouch}, {7, 4, PairRule::kIgnore},
                                       {10, 11, PairRule::kTouch}, {12, 20, PairRule::kTouch}};
  auto effective = [&](int a, int b) {
    PairRule r = model.rule(a, b);
    for (const AllowedPair& p : extra) {
      if ((p.body_a == a && p.body_b == b) || (p.body_a == b && p.body_b == a)) {
        r = std::max(r, p.rule);
      }
    }
    return r;
  };
  int colliding_sets = 0, total_pairs = 0, touch_pairs = 0;
  for (const auto& poses : scene.pose_sets) {
    // Brute force: every pair by its signed distance (boundary cases within 1e-6 skipped).
    std::vector<std::pair<int, int>> expected;
    bool ambiguous = false;
    for (int a = 0; a < model.num_bodies(); ++a) {
      for (int b = a + 1; b < model.num_bodies(); ++b) {
        const PairRule rule = effective(a, b);
        if (rule == PairRule::kIgnore) continue;
        const double d = signed_distance(model, ws, a, b, poses);
        const double threshold = rule == PairRule::kCheck ? 0.0 : -tol;
        if (std::abs(d - threshold) < 1e-6) ambiguous = true;
        if (d < threshold) expected.emplace_back(a, b);
      }
    }
    if (ambiguous) continue;
    const auto pairs = all_collisions(model, ws, poses, extra);
    std::vector<std::pair<int, int>> got;
    for (const auto& p : pairs) {
      got.emplace_back(p.body_a, p.body_b);
      if (p.rule == PairRule::kTouch) ++touch_pairs;
    }
    EXPECT_EQ(got, expected);
    EXPECT_EQ(in_collision(model, ws, poses, extra).colliding, !expected.empty());
    colliding_sets += expected.empty() ? 0 : 1;
    total_pairs += static_cast<int>(expected.size());
  }
  // The scenes are meant to mix free and colliding cases.
  EXPECT_GT(colliding_sets, 10);
  EXPECT_LT(colliding_sets, 60);
  EXPECT_GT(total_pairs, 20);
  EXPECT_GT(touch_pairs, 0);
}

TEST(CollisionBroadphase, ClearanceAgreesWithBruteForce) {
  RandomScene scene = random_scene(5, 24, 40);
  CollisionSettings settings;
  settings.clearance_m = 0.03;
  const CollisionModel model(scene.model.bodies(), scene.model.allowed_pairs(), settings);
  CollisionWorkspace ws(model);
  int near_only = 0;  // pairs closer than the clearance without touching
  for (const auto& poses : scene.pose_sets) {
    std::vector<std::pair<int, int>> expected;
    bool ambiguous = false;
    for (int a = 0; a < model.num_bodies(); ++a) {
      for (int b = a + 1; b < model.num_bodies(); ++b) {
        const PairRule rule = model.rule(a, b);
        if (rule == PairRule::kIgnore) continue;
        const double d = signed_distance(model, ws, a, b, poses);
        // kTouch pairs keep their penetration tolerance; the clearance is for kCheck pairs.
        const double threshold =
            rule == PairRule::kCheck ? settings.clearance_m : -settings.contact_tolerance_m;
        if (std::abs(d - threshold) < 1e-6) ambiguous = true;
        if (d < threshold) expected.emplace_back(a, b);
        if (rule == PairRule::kCheck && d > 0.0 && d < settings.clearance_m) ++near_only;
      }
    }
    if (ambiguous) continue;
    std::vector<std::pair<int, int>> got;
    for (const auto& p : all_collisions(model, ws, poses)) got.emplace_back(p.body_a, p.body_b);
    EXPECT_EQ(got, expected);
  }
  EXPECT_GT(near_only, 0);
}

TEST(CollisionBroadphase, MinDistanceAgreesWithBruteForce) {
  const RandomScene scene = random_scene(7, 20, 30);
  const CollisionModel& model = scene.model;
  CollisionWorkspace ws(model);
  for (const auto& poses : scene.pose_sets) {
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < model.num_bodies(); ++a) {
      for (int b = a + 1; b < model.num_bodies(); ++b) {
        if (model.rule(a, b) != PairRule::kCheck) continue;
        best = std::min(best, signed_distance(model, ws, a, b, poses));
      }
    }
    EXPECT_NEAR(min_distance(model, ws, poses).distance_m, best, 1e-9);
  }
}

TEST(CollisionThreads, TwoWorkspacesOnTwoThreadsGiveTheSameAnswers) {
  const RandomScene scene = random_scene(99, 30, 200);
  const CollisionModel& model = scene.model;
  // Reference answers on this thread.
  std::vector<int> reference_pair;
  std::vector<double> reference_distance;
  {
    CollisionWorkspace ws(model);
    for (const auto& poses : scene.pose_sets) {
      const CollisionResult r = in_collision(model, ws, poses);
      reference_pair.push_back(r.colliding ? r.body_a * 1000 + r.body_b : -1);
      reference_distance.push_back(min_distance(model, ws, poses, {}, 0.05).distance_m);
    }
  }
  auto run = [&](std::vector<int>& pairs, std::vector<double>& distances, bool reverse) {
    CollisionWorkspace ws(model);
    pairs.assign(scene.pose_sets.size(), -2);
    distances.assign(scene.pose_sets.size(), 0.0);
    for (int rep = 0; rep < 3; ++rep) {
      for (std::size_t k = 0; k < scene.pose_sets.size(); ++k) {
        const std::size_t i = reverse ? scene.pose_sets.size() - 1 - k : k;
        const CollisionResult r = in_collision(model, ws, scene.pose_sets[i]);
        pairs[i] = r.colliding ? r.body_a * 1000 + r.body_b : -1;
        distances[i] = min_distance(model, ws, scene.pose_sets[i], {}, 0.05).distance_m;
      }
    }
  };
  std::vector<int> pairs1, pairs2;
  std::vector<double> dist1, dist2;
  std::thread t1(run, std::ref(pairs1), std::ref(dist1), false);
  std::thread t2(run, std::ref(pairs2), std::ref(dist2), true);
  t1.join();
  t2.join();
  EXPECT_EQ(pairs1, reference_pair);
  EXPECT_EQ(pairs2, reference_pair);
  EXPECT_EQ(dist1, reference_distance);
  EXPECT_EQ(dist2, reference_distance);
}

// ---- Errors ----

TEST(CollisionErrors, BadModelsAreRejectedWithNames) {
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_THAT(message([] {
                CollisionModel({body("a", CollisionGroup::kRobotLink, {box("a0", 0.1, -0.2, 0.1)})},
                               {});
              }),
              AllOf(HasSubstr("'a'"), HasSubstr("'a0'"), HasSubstr("-0.2")));
  EXPECT_THAT(message([] {
                CollisionModel({body("a", CollisionGroup::kRobotLink, {sphere("s", NAN)})}, {});
              }),
              AllOf(HasSubstr("sphere radius"), HasSubstr("nan")));
  EXPECT_THAT(message([] {
                CollisionModel({body("a", CollisionGroup::kRobotLink, {}),
                                body("a", CollisionGroup::kObject, {})},
                               {});
              }),
              HasSubstr("duplicate body name 'a'"));
  EXPECT_THAT(message([] {
                CollisionModel({body("a", CollisionGroup::kRobotLink, {})}, {{0, 3}});
              }),
              AllOf(HasSubstr("(0 'a', 3)"), HasSubstr("[0, 1)")));
  EXPECT_THAT(message([] {
                CollisionSettings s;
                s.contact_tolerance_m = -1e-3;
                CollisionModel({}, {}, s);
              }),
              HasSubstr("contact_tolerance_m = -0.001"));
}

TEST(CollisionErrors, BadQueriesThrowWithSizes) {
  const CollisionModel model = two_bodies(box("a", 0.2, 0.2, 0.2), box("b", 0.2, 0.2, 0.2));
  CollisionWorkspace ws(model);
  const std::vector<Pose> one_pose{Pose::Identity()};
  try {
    (void)in_collision(model, ws, one_pose);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 2 body poses, got 1"));
  }
  EXPECT_THROW((void)in_collision(model, ws, model.default_poses(), {{0, 5}}),
               std::invalid_argument);
  EXPECT_THROW((void)signed_distance(model, ws, 0, 2, model.default_poses()), std::out_of_range);
  const CollisionModel other({body("x", CollisionGroup::kObject, {sphere("s", 0.1)})}, {});
  try {
    (void)in_collision(other, ws, other.default_poses());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("built for a model with 2 bodies"));
  }
  EXPECT_EQ(model.body_index("b"), 1);
  EXPECT_FALSE(model.find_body("c").has_value());
  EXPECT_THROW((void)model.body_index("c"), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
