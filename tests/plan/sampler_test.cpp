// Tests of plan/src/sampler.cpp, plan/src/sampler_reach.cpp (the reach bound: never rejects a
// reached pose, tight, agrees with the IK) and plan/src/contact_regions.cpp: regions re-derived by point
// sampling, placements on flat, L- and U-shaped supports, site rules, rejected violations, and
// determinism (same seed, different thread counts). With the project's Baxter: every kept
// candidate's IK residual, joint limits, collisions and torques re-checked independently.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/environment.hpp"
#include "holdfast/model/inverse_kinematics.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"
#include "test_shapes.hpp"

namespace holdfast {
namespace {

using test::box;

ObjectModel make_board(double thickness = 0.01) {
  return ObjectModel::from_mass("board", {box("board", {0.30, 0.20, thickness}, Eigen::Vector3d::Zero())},
                                0.2, Material{"foam", 0.5});
}

// A table whose top is at z = -0.10, in front of Baxter.
EnvironmentModel flat_table() {
  Structure t{"table", {"wood", 0.4}, {box("top", {0.5, 1.0, 0.05}, {0.75, 0.0, -0.125})}};
  return EnvironmentModel({t});
}

// An L: shelf top at z = -0.10 with an upright at its far end (near face at x = 0.90).
EnvironmentModel l_shape() {
  Structure l{"l", {"plywood", 0.4},
              {box("shelf", {0.4, 0.8, 0.05}, {0.70, 0.0, -0.125}),
               box("upright", {0.05, 0.8, 0.25}, {0.925, 0.0, -0.025})}};
  return EnvironmentModel({l});
}

// A U: two blocks, tops at z = -0.10, with a 0.10 m gap between y = -0.05 and y = 0.05.
EnvironmentModel u_shape() {
  Structure u{"u", {"plywood", 0.4},
              {box("left", {0.4, 0.3, 0.1}, {0.7, 0.20, -0.15}),
               box("right", {0.4, 0.3, 0.1}, {0.7, -0.20, -0.15}),
               box("base", {0.4, 0.7, 0.05}, {0.7, 0.0, -0.225})}};
  return EnvironmentModel({u});
}

const SupportFace& first_upward(const EnvironmentModel& env) {
  for (const SupportFace& f : env.support_faces()) {
    if (f.upward) return f;
  }
  throw std::logic_error("no upward support face");
}

bool point_in_polygon(const Polygon2& poly, const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < 0.0) return false;
  }
  return true;
}

// Independent re-derivation of a region: sample points on the object face, map them to the
// world, and test whether they lie on the support face rectangle; compare with the polygon.
void expect_region_matches_geometry(const ObjectModel& object, const EnvironmentModel& env,
                                    const Pose& T_world_object, const EnvironmentContact& c) {
  const BoxFace& face = object.faces()[static_cast<std::size_t>(c.object_face)];
  const SupportFace& s = env.support_faces()[static_cast<std::size_t>(c.support_face)];
  const Pose T_support_world = s.T_world_face.inverse();
  int inside_support = 0, mismatches = 0, total = 0;
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d uv((-1.0 + (2.0 * i + 1.0) / n) * face.half_extents_m.x(),
                               (-1.0 + (2.0 * j + 1.0) / n) * face.half_extents_m.y());
      const Eigen::Vector3d p = T_support_world * (T_world_object * face.point_m(uv));
      ASSERT_NEAR(p.z(), 0.0, 1e-6);  // the face lies in the support plane
      const bool on_support = std::abs(p.x()) <= s.half_extents_m.x() && std::abs(p.y()) <= s.half_extents_m.y();
      const bool in_poly = point_in_polygon(c.region_face_m, uv);
      inside_support += on_support;
      mismatches += (on_support != in_poly);
      ++total;
    }
  }
  // Sample points exactly on a boundary may differ; none do with these midpoint grids unless
  // the boundary passes through a sample, so allow one row's worth.
  EXPECT_LE(mismatches, n);
  const double sampled_area = 4.0 * face.half_extents_m.prod() * inside_support / total;
  EXPECT_NEAR(polygon_signed_area(c.region_face_m), sampled_area, 4.0 * face.half_extents_m.prod() / n + 1e-9);
}

TEST(ContactRegions, ClipSquares) {
  const Polygon2 a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Polygon2 b{{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  const Polygon2 c = clip_convex_polygon(a, b);
  EXPECT_NEAR(polygon_signed_area(c), 1.0, 1e-12);
  EXPECT_EQ(c.size(), 4u);
  const Polygon2 far{{5, 5}, {6, 5}, {6, 6}};
  EXPECT_TRUE(clip_convex_polygon(a, far).empty());
  // Clockwise input is accepted; output is counter-clockwise.
  const Polygon2 cw{{0, 0}, {0, 2}, {2, 2}, {2, 0}};
  EXPECT_GT(polygon_signed_area(clip_convex_polygon(cw, b)), 0.0);
}

TEST(ContactRegions, ConvexHullKeepsTheCornersCounterClockwise) {
  // Two separated squares, an interior point and a point on an edge: the hull is their span.
  const Polygon2 points{{2, 0}, {0, 0}, {0, 1}, {1, 0.5}, {3, 1}, {3, 0}, {2, 1}, {1.5, 0}};
  const Polygon2 hull = convex_hull(points);
  const Polygon2 expected{{0, 0}, {3, 0}, {3, 1}, {0, 1}};
  ASSERT_EQ(hull.size(), expected.size());
  for (std::size_t i = 0; i < hull.size(); ++i) EXPECT_TRUE(hull[i].isApprox(expected[i])) << i;
  EXPECT_NEAR(polygon_signed_area(hull), 3.0, 1e-12);
  // Fewer than three points: sorted, nothing dropped.
  const Polygon2 two = convex_hull({{1, 0}, {0, 0}});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_TRUE(two[0].isApprox(Eigen::Vector2d(0, 0)));
}

TEST(ContactRegions, OverhangingBoardTouchesWithPartOfItsFace) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  // Table top x in [0.5, 1.0]. Board centre at x = 0.95, turned 30 degrees: overhangs.
  const BoxFace& bottom = board.face(0, BoxSide::neg_z);
  const SupportFace& top = first_upward(env);
  ASSERT_TRUE(top.upward);
  const Pose T = rest_pose(bottom, top.T_world_face, 0.2, 0.1, 0.5236);
  const auto contacts = environment_contacts_at(board, env, T);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].object_face, 5);  // -z face of box 0
  const double area = polygon_signed_area(contacts[0].region_face_m);
  EXPECT_GT(area, 0.005);
  EXPECT_LT(area, 0.06 - 1e-4);  // part of the face only
  expect_region_matches_geometry(board, env, T, contacts[0]);
  EXPECT_NEAR(contacts[0].mu, 0.4, 1e-12);
  EXPECT_EQ(contacts[0].material, "foam/wood");
}

TEST(ContactRegions, FloatingObjectHasNoContact) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  Pose T = rest_pose(board.face(0, BoxSide::neg_z), first_upward(env).T_world_face, 0.0, 0.0, 0.0);
  EXPECT_EQ(environment_contacts_at(board, env, T).size(), 1u);
  T.translation().z() += 0.01;  // 1 cm above the table
  EXPECT_TRUE(environment_contacts_at(board, env, T).empty());
  // The sampler's "object stays where the profile says" check rejects it: no contact holds it.
  ContactProfile floating;
  floating.environment = environment_contacts_at(board, env, T);
  EXPECT_FALSE(check_stability(build_stability_problem(floating, board, 9.81, Operation{})).stable());
  ContactProfile resting;
  resting.environment = environment_contacts_at(board, env, T * Eigen::Translation3d(0, 0, -0.01));
  EXPECT_TRUE(check_stability(build_stability_problem(resting, board, 9.81, Operation{})).stable());
  T.translation().z() -= 0.02;  // sunk 1 cm into it
  EXPECT_TRUE(shapes_penetrate_environment(board.boxes(), T, env, 1e-6));
}

TEST(ContactRegions, PlacementsOnFlatTableMatchGeometry) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  CandidateSamplerSettings settings;
  const SamplerSteps steps{0.08, 4, 0.08, 100};
  std::size_t rejected = 0;
  const auto placements = enumerate_placements(board, env, settings, steps, &rejected);
  ASSERT_GT(placements.size(), 50u);
  EXPECT_GT(rejected, 0u);
  int partial = 0;
  for (const Placement& p : placements) {
    ASSERT_FALSE(p.environment.empty());
    EXPECT_FALSE(shapes_penetrate_environment(board.boxes(), p.T_world_object, env, 1e-6));
    for (const EnvironmentContact& c : p.environment) {
      expect_region_matches_geometry(board, env, p.T_world_object, c);
      const BoxFace& f = board.faces()[static_cast<std::size_t>(c.object_face)];
      if (polygon_signed_area(c.region_face_m) < 4.0 * f.half_extents_m.prod() - 1e-6) ++partial;
    }
    // At least min_support_fraction of the resting face is supported.
    double area = 0.0;
    for (const EnvironmentContact& c : p.environment) {
      if (c.object_face == p.resting_face) area += polygon_signed_area(c.region_face_m);
    }
    const BoxFace& rf = board.faces()[static_cast<std::size_t>(p.resting_face)];
    EXPECT_GE(area, settings.min_support_fraction * 4.0 * rf.half_extents_m.prod() - 1e-9);
  }
  EXPECT_GT(partial, 10);  // overhanging placements exist
}

TEST(ContactRegions, LeaningOnAWallGivesTwoContacts) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = l_shape();
  CandidateSamplerSettings settings;
  const auto placements = enumerate_placements(board, env, settings, {0.05, 4, 0.05, 100});
  int leaning = 0;
  for (const Placement& p : placements) {
    if (!p.leaning) continue;
    ++leaning;
    std::set<int> supports;
    for (const EnvironmentContact& c : p.environment) {
      supports.insert(c.support_face);
      expect_region_matches_geometry(board, env, p.T_world_object, c);
    }
    EXPECT_GE(supports.size(), 2u);
    bool wall = false;
    for (int s : supports) wall = wall || !env.support_faces()[static_cast<std::size_t>(s)].upward;
    EXPECT_TRUE(wall);
    EXPECT_FALSE(shapes_penetrate_environment(board.boxes(), p.T_world_object, env, 1e-6));
  }
  EXPECT_GT(leaning, 5);
}

TEST(ContactRegions, BridgingAGapGivesTwoRegionsOfOneFace) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = u_shape();
  CandidateSamplerSettings settings;
  const auto placements = enumerate_placements(board, env, settings, {0.05, 4, 0.05, 100});
  int bridging = 0;
  for (const Placement& p : placements) {
    std::set<int> supports;
    for (const EnvironmentContact& c : p.environment) {
      if (c.object_face == p.resting_face) supports.insert(c.support_face);
      expect_region_matches_geometry(board, env, p.T_world_object, c);
    }
    if (supports.size() >= 2) ++bridging;
  }
  EXPECT_GT(bridging, 5);
}

TEST(ContactRegions, ABoardAcrossTwoNarrowRailsRestsOnTheSpanBetweenThem) {
  // Rails 4 cm wide with centres 26 cm apart: the board (0.30 x 0.20 m) across them touches them
  // on 27 % of its face, under min_support_fraction (30 %), but its support polygon (the hull
  // of both regions) spans the face. On one rail alone it would rest on 13 %: not a placement.
  const ObjectModel board = make_board();
  const Structure rails{"rails",
                        {"plywood", 0.4},
                        {box("a", {0.40, 0.04, 0.05}, {0.70, 0.13, -0.125}),
                         box("b", {0.40, 0.04, 0.05}, {0.70, -0.13, -0.125})}};
  const EnvironmentModel env({rails});
  const CandidateSamplerSettings settings;
  const auto placements = enumerate_placements(board, env, settings, {0.05, 4, 0.05, 100});
  int across = 0;
  for (const Placement& p : placements) {
    std::set<int> supports;
    double area = 0.0;
    for (const EnvironmentContact& c : p.environment) {
      if (c.object_face != p.resting_face) continue;
      supports.insert(c.support_face);
      area += polygon_signed_area(c.region_face_m);
    }
    const BoxFace& rf = board.faces()[static_cast<std::size_t>(p.resting_face)];
    const double face_area = 4.0 * rf.half_extents_m.prod();
    if (supports.size() == 1) {
      EXPECT_GE(area, settings.min_support_fraction * face_area - 1e-9);
    } else if (area < settings.min_support_fraction * face_area) {
      ++across;
    }
  }
  EXPECT_GT(across, 0);
}

TEST(Sites, GraspSitesRespectTheGripperOpening) {
  GripperGeometry g;
  const SiteTable thin = make_sites(make_board(0.01), g, 0.05, 0.02);
  ASSERT_FALSE(thin.grasp.empty());
  for (const GraspSite& s : thin.grasp) {
    EXPECT_NEAR(s.opening_m, 0.01, 1e-12);
    EXPECT_NEAR((s.pad_a_object_m - s.pad_b_object_m).norm(), 0.01, 1e-12);
    // The pad centre lies pad_depth_m inside an edge of the board.
    const Eigen::Vector3d p = s.pad_a_object_m;
    const double to_edge = std::min(0.15 - std::abs(p.x()), 0.10 - std::abs(p.y()));
    EXPECT_NEAR(to_edge, g.pad_depth_m, 1e-12);
    // Gripper frame: z = approach (into the object), y = closing axis (the face normal).
    EXPECT_NEAR(s.T_object_gripper.linear().col(2).dot(s.approach_object), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(s.T_object_gripper.linear().col(1).z()), 1.0, 1e-12);
  }
  EXPECT_FALSE(thin.press.empty());
  // A 5 cm thick block is wider than the gripper opens (38.7 mm): no grasp site.
  const ObjectModel block = ObjectModel::from_mass(
      "block", {box("b", {0.30, 0.20, 0.05}, Eigen::Vector3d::Zero())}, 1.0, Material{"foam", 0.5});
  EXPECT_TRUE(make_sites(block, g, 0.05, 0.02).grasp.empty());
  EXPECT_THROW((void)make_sites(block, g, 0.0, 0.02), std::invalid_argument);
}

TEST(Sites, PadInsideSupportIsRejected) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  GripperGeometry g;
  const SiteTable sites = make_sites(board, g, 0.05, 0.02);
  // The site on the board's +x edge, middle.
  const GraspSite* site = nullptr;
  for (const GraspSite& s : sites.grasp) {
    if (s.pad_a_object_m.x() > 0.1 && std::abs(s.pad_a_object_m.y()) < 0.03) site = &s;
  }
  ASSERT_NE(site, nullptr);
  const BoxFace& bottom = board.face(0, BoxSide::neg_z);
  const Pose T_world_face = first_upward(env).T_world_face;
  // Board fully on the table (centre at x = 0.75, table x in [0.5, 1.0], y in [-0.5, 0.5]):
  // the lower finger would be inside the table.
  const Pose on = rest_pose(bottom, T_world_face, 0.0, 0.0, 0.0);
  const std::vector<PlacedShape> shapes = gripper_shapes(g, site->opening_m);
  EXPECT_TRUE(shapes_penetrate_environment(shapes, on * site->T_object_gripper, env, 1e-6));
  // Shift the board so that the site's edge overhangs the table edge by 8 cm.
  const Eigen::Vector3d d = -(on.linear() * site->approach_object);  // outward, horizontal
  const Eigen::Vector3d edge = on * (site->pad_a_object_m - g.pad_depth_m * site->approach_object);
  const double table_edge = std::abs(d.x()) > 0.5 ? 0.75 + 0.25 * d.x() : 0.5 * d.y();
  const double along = std::abs(d.x()) > 0.5 ? edge.x() * d.x() : edge.y() * d.y();
  Pose over = on;
  over.translation() += (table_edge * (std::abs(d.x()) > 0.5 ? d.x() : d.y()) - along + 0.08) * d;
  EXPECT_FALSE(shapes_penetrate_environment(shapes, over * site->T_object_gripper, env, 1e-6));
  // Only 1 cm of overhang: the finger (reaching 3.85 cm in from the edge) is inside the table.
  Pose little = over;
  little.translation() -= 0.07 * d;
  EXPECT_TRUE(shapes_penetrate_environment(shapes, little * site->T_object_gripper, env, 1e-6));
}

// ---- Grasp pads as patches (grasp_contact): two pads x four corners, one limit group each.

// The 0.50 x 0.40 x 0.01 m, 0.25 kg board and its grasp site nearest the middle of the +x edge.
struct PatchBoard {
  ObjectModel board = ObjectModel::from_mass(
      "board", {box("board", {0.50, 0.40, 0.01}, Eigen::Vector3d::Zero())}, 0.25,
      Material{"foam_board", 0.5});
  GripperGeometry gripper;
  // Step 0.06 m: 7 sites along the 0.40 m edges (margin 0.02), the middle one at y = 0.
  SiteTable sites = make_sites(board, gripper, 0.06, 0.02);

  int site_at(const Eigen::Vector3d& outward) const {
    int best = -1;
    double best_along = 1e9;
    for (std::size_t i = 0; i < sites.grasp.size(); ++i) {
      const GraspSite& s = sites.grasp[i];
      if (s.approach_object.dot(outward) > -0.999) continue;  // approach = -outward
      const double along = (s.pad_a_object_m - s.pad_a_object_m.dot(outward) * outward).norm();
      if (along < best_along) {
        best_along = along;
        best = static_cast<int>(i);
      }
    }
    return best;
  }
};

TEST(GraspPads, AGraspIsEightCornersInTwoLimitGroups) {
  const PatchBoard b;
  const int i = b.site_at(Eigen::Vector3d::UnitX());
  ASSERT_GE(i, 0);
  const GraspSite& site = b.sites.grasp[static_cast<std::size_t>(i)];
  EXPECT_NEAR(site.pad_a_object_m.x(), 0.25 - 0.02, 1e-12);
  const RobotContact c = grasp_contact(site, i, Arm::left, b.board, b.gripper);
  EXPECT_EQ(c.kind, RobotContactKind::grasp);
  EXPECT_DOUBLE_EQ(c.max_normal_force_N, 20.0);
  ASSERT_EQ(c.points_object.size(), 8u);
  const Eigen::Vector3d n_a = b.board.faces()[static_cast<std::size_t>(site.face_a)].normal;
  EXPECT_NEAR(std::abs(n_a.z()), 1.0, 1e-12);  // the grasp pinches the 1 cm thickness
  for (int pad = 0; pad < 2; ++pad) {
    const Eigen::Vector3d centre = pad == 0 ? site.pad_a_object_m : site.pad_b_object_m;
    std::set<std::pair<long, long>> corners;  // (offset along the edge, depth from the edge) in 0.1 mm
    for (int k = 0; k < 4; ++k) {
      const PointContact& p = c.points_object[static_cast<std::size_t>(4 * pad + k)];
      EXPECT_EQ(p.limit_group, pad);
      ASSERT_TRUE(p.max_normal_force_N.has_value());
      EXPECT_DOUBLE_EQ(*p.max_normal_force_N, 20.0);
      EXPECT_DOUBLE_EQ(p.mu, 0.5);
      // Pad a pushes into the object against face a's outward normal, pad b along it.
      EXPECT_TRUE(p.normal.isApprox(pad == 0 ? Eigen::Vector3d(-n_a) : n_a, 1e-12));
      // On its face (the board's top or bottom, z = +-0.005), inside the board.
      EXPECT_NEAR((p.position_m - centre).dot(n_a), 0.0, 1e-12);
      EXPECT_NEAR(std::abs(p.position_m.z()), 0.005, 1e-12);
      EXPECT_LE(p.position_m.x(), 0.25 + 1e-12);
      // The 16 x 36 mm patch: 8 mm either side along the edge (y), 2 mm and 38 mm from the
      // edge (the pad centre 20 mm in, half the 36 mm length either way).
      const double along_mm = (p.position_m.y() - centre.y()) * 1e3;
      const double depth_mm = (0.25 - p.position_m.x()) * 1e3;
      corners.insert({std::lround(along_mm * 10.0), std::lround(depth_mm * 10.0)});
    }
    const std::set<std::pair<long, long>> expected{{-80, 20}, {-80, 380}, {80, 20}, {80, 380}};
    EXPECT_EQ(corners, expected) << "pad " << pad;
  }
}

TEST(GraspPads, ClippedToTheFaceNearAShortDepth) {
  // A 30 mm wide strip: the pad (20 mm deep, +-18 mm long) would reach 38 mm in, beyond the
  // far edge at 30 mm; the patch is clipped to min(18, 20, 30 - 20) = 10 mm either side.
  const ObjectModel strip = ObjectModel::from_mass(
      "strip", {box("strip", {0.30, 0.03, 0.01}, Eigen::Vector3d::Zero())}, 0.05,
      Material{"foam_board", 0.5});
  GripperGeometry g;
  const SiteTable sites = make_sites(strip, g, 0.05, 0.02);
  const GraspSite* site = nullptr;
  for (const GraspSite& s : sites.grasp)
    if (s.approach_object.y() < -0.999) site = &s;  // on the +y edge (the long one)
  ASSERT_NE(site, nullptr);
  const RobotContact c = grasp_contact(*site, 0, Arm::right, strip, g);
  ASSERT_EQ(c.points_object.size(), 8u);
  double lo = 1e9, hi = -1e9;
  for (const PointContact& p : c.points_object) {
    lo = std::min(lo, p.position_m.y());
    hi = std::max(hi, p.position_m.y());
    EXPECT_LE(std::abs(p.position_m.y()), 0.015 + 1e-12);
  }
  EXPECT_NEAR(hi, 0.015 - 0.01, 1e-12);  // 10 mm from the grasped edge
  EXPECT_NEAR(lo, 0.015 - 0.03, 1e-12);  // at the far edge
}

TEST(GraspPads, PatchStaysOnTheFaceAtASiteNearTheFaceCorner) {
  // Sites 5 mm from the face corners (margin 0.005, step 0.039: the +x edge's sites at
  // y = -0.195 ... 0.195). The 16 mm wide patch must be clipped to the face (|y| <= 0.2), as
  // it is along the approach; found: hw = min(8 mm, half the edge) ignores the pad centre's
  // distance to the face's side edge, so two corners sit at |y| = 0.203, off the board.
  const PatchBoard b;
  const SiteTable sites = make_sites(b.board, b.gripper, 0.039, 0.005);
  int checked = 0, off_face = 0;
  double worst_y = 0.0;
  for (std::size_t i = 0; i < sites.grasp.size(); ++i) {
    const GraspSite& site = sites.grasp[i];
    if (site.approach_object.x() > -0.999) continue;  // the +x edge
    const RobotContact c = grasp_contact(site, static_cast<int>(i), Arm::left, b.board, b.gripper);
    for (const PointContact& p : c.points_object) {
      worst_y = std::max(worst_y, std::abs(p.position_m.y()));
      off_face += std::abs(p.position_m.y()) > 0.2 + 1e-12 ? 1 : 0;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 11);
  EXPECT_EQ(off_face, 0) << "corners off the face; the farthest at |y| = " << worst_y;
}

TEST(GraspPads, OneEdgeGraspHoldsTheBoardOnlyAsPatches) {
  // The board hangs from one grasp at its +x edge (no environment). Gravity's moment about the
  // grasp, 0.25 x 9.81 x 0.23 = 0.564 N m, needs a couple: two points at the pad centres only
  // offer their friction across the 1 cm thickness (<= 0.5 x 20 N x 0.01 m = 0.1 N m); the
  // patches' corners 36 mm apart offer up to (20 + 20) N x 0.018 m = 0.72 N m (Eq. 2 with the
  // pads' shared 20 N bounds: B - T = 2.45 N, 0.018 (B + T) = 0.564 -> B = 16.9, T = 14.4 N).
  const PatchBoard b;
  const int i = b.site_at(Eigen::Vector3d::UnitX());
  ASSERT_GE(i, 0);
  const GraspSite& site = b.sites.grasp[static_cast<std::size_t>(i)];
  ASSERT_LT(std::abs(site.pad_a_object_m.y()), 1e-9);  // in line with the COM
  ContactProfile patches;
  patches.robot = {grasp_contact(site, i, Arm::left, b.board, b.gripper)};
  const StabilityProblem p = build_stability_problem(patches, b.board, 9.81, Operation{});
  ASSERT_EQ(p.contacts.size(), 8u);
  const StabilityResult held = check_stability(p, {}, {true, false});
  ASSERT_TRUE(held.stable());
  double bottom_N = 0.0, top_N = 0.0;
  for (std::size_t k = 0; k < 8; ++k) {
    const double fn = held.forces[k].dot(p.contacts[k].normal);
    (p.contacts[k].normal.z() > 0.0 ? bottom_N : top_N) += fn;
  }
  EXPECT_LE(bottom_N, 20.0 + 1e-9);
  EXPECT_LE(top_N, 20.0 + 1e-9);
  EXPECT_GT(bottom_N - top_N, 0.0);  // the net lift

  ContactProfile points = patches;
  RobotContact& rc = points.robot[0];
  rc.points_object.clear();
  for (int pad = 0; pad < 2; ++pad) {
    PointContact pc;
    pc.position_m = pad == 0 ? site.pad_a_object_m : site.pad_b_object_m;
    pc.normal = patches.robot[0].points_object[static_cast<std::size_t>(4 * pad)].normal;
    rc.points_object.push_back(pc);  // ungrouped: each its own 20 N
  }
  EXPECT_EQ(check_stability(build_stability_problem(points, b.board, 9.81, Operation{})).status,
            StabilityStatus::unstable);
  // The patches resist a heavier board up to about the 0.72 N m couple (plus friction): twice
  // the weight is not held.
  const StabilityProblem heavy = [&] {
    StabilityProblem q = p;
    q.mass_kg *= 2.0;
    return q;
  }();
  EXPECT_EQ(check_stability(heavy).status, StabilityStatus::unstable);
}

TEST(GraspPads, TwoGraspsGetDistinctLimitGroups) {
  const PatchBoard b;
  const int right_edge = b.site_at(Eigen::Vector3d::UnitX());
  const int left_edge = b.site_at(-Eigen::Vector3d::UnitX());
  ASSERT_GE(right_edge, 0);
  ASSERT_GE(left_edge, 0);
  // On a table: the environmental points stay ungrouped.
  const EnvironmentModel env = flat_table();
  const Pose T = rest_pose(b.board.face(0, BoxSide::neg_z), first_upward(env).T_world_face,
                           0.0, 0.0, 0.0);
  ContactProfile profile;
  profile.environment = environment_contacts_at(b.board, env, T);
  ASSERT_EQ(profile.environment.size(), 1u);
  profile.robot = {grasp_contact(b.sites.grasp[static_cast<std::size_t>(right_edge)], right_edge,
                                 Arm::right, b.board, b.gripper),
                   grasp_contact(b.sites.grasp[static_cast<std::size_t>(left_edge)], left_edge,
                                 Arm::left, b.board, b.gripper)};
  const StabilityProblem p = build_stability_problem(profile, b.board, 9.81, Operation{});
  const std::size_t env_points = profile.environment[0].region_face_m.size();
  ASSERT_EQ(p.contacts.size(), env_points + 16u);
  for (std::size_t k = 0; k < env_points; ++k) {
    EXPECT_EQ(p.contacts[k].limit_group, -1) << k;
    EXPECT_FALSE(p.contacts[k].max_normal_force_N.has_value()) << k;
  }
  const int expected[16] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3};
  for (std::size_t k = 0; k < 16; ++k)
    EXPECT_EQ(p.contacts[env_points + k].limit_group, expected[k]) << k;
  // The input contacts keep their own numbering (0, 1 each).
  EXPECT_EQ(profile.robot[1].points_object[0].limit_group, 0);
  // A press in between is ungrouped and does not take a group number.
  PressSite press = b.sites.press.front();
  profile.robot = {grasp_contact(b.sites.grasp[static_cast<std::size_t>(right_edge)], right_edge,
                                 Arm::right, b.board, b.gripper),
                   press_contact(press, 0, Arm::left, b.board, b.gripper)};
  const StabilityProblem q = build_stability_problem(profile, b.board, 9.81, Operation{});
  ASSERT_EQ(q.contacts.size(), env_points + 9u);
  EXPECT_EQ(q.contacts.back().limit_group, -1);
  EXPECT_EQ(q.contacts[env_points + 7].limit_group, 1);
  EXPECT_TRUE(check_stability(q).stable());
}

bool same_candidates(const SampledCandidates& a, const SampledCandidates& b) {
  if (a.candidates.size() != b.candidates.size()) return false;
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const Candidate& x = a.candidates[i];
    const Candidate& y = b.candidates[i];
    if (x.T_world_object.matrix() != y.T_world_object.matrix()) return false;
    if (x.q_left != y.q_left || x.q_right != y.q_right) return false;
    if (x.profile.robot.size() != y.profile.robot.size() || x.profile.environment.size() != y.profile.environment.size()) return false;
    for (std::size_t k = 0; k < x.profile.robot.size(); ++k) {
      if (x.profile.robot[k].site != y.profile.robot[k].site || x.profile.robot[k].arm != y.profile.robot[k].arm ||
          x.profile.robot[k].kind != y.profile.robot[k].kind) return false;
    }
    if (!(a.access[i] == b.access[i])) return false;
  }
  return true;
}

TaskModel board_task(const ObjectModel& board) {
  OperationTemplate drill;
  drill.kind = OperationKind::drill;
  drill.wrench_tool.force_N = Eigen::Vector3d(0, 0, 20);
  drill.tool_length_m = 0.03;
  drill.tool_radius_m = 0.004;
  TaskModel task;
  const BoxFace& top = board.face(0, BoxSide::pos_z);
  task.operations.push_back(operation_at_point(top, {0.0, 0.0}, drill));
  task.operations.push_back(operation_at_point(top, {0.12, 0.0}, drill));
  task.operations.push_back(operation_at_point(top, {-0.12, 0.07}, drill));
  return task;
}

TEST(Sampler, GeometryOnlyIsDeterministicAndThreadIndependent) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = l_shape();
  const TaskModel task = board_task(board);
  SamplerInputs in{board, env, task, nullptr};
  CandidateSamplerSettings s;
  s.resolution = SamplerResolution::coarse;
  s.seed = 42;
  s.threads = 1;
  const SampledCandidates a = sample_candidates(in, s);
  s.threads = 2;
  std::size_t calls = 0;
  const SampledCandidates b = sample_candidates(in, s, [&](const SamplerProgress&) { ++calls; });
  s.threads = 3;
  const SampledCandidates c = sample_candidates(in, s);
  EXPECT_EQ(a.candidates.size(), 144u);
  EXPECT_TRUE(same_candidates(a, b));
  EXPECT_TRUE(same_candidates(a, c));
  EXPECT_GT(calls, 0u);
  s.seed = 43;
  const SampledCandidates d = sample_candidates(in, s);
  EXPECT_FALSE(same_candidates(a, d));
  EXPECT_FALSE(a.counts.robot_checked);

  // Every kept candidate: regions match the geometry, the object does not penetrate, it is
  // stable under gravity with its contacts, access agrees with an independent recomputation.
  int accessible = 0;
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const Candidate& cand = a.candidates[i];
    ASSERT_FALSE(cand.profile.environment.empty());
    for (const EnvironmentContact& ec : cand.profile.environment) {
      expect_region_matches_geometry(board, env, cand.T_world_object, ec);
    }
    EXPECT_FALSE(shapes_penetrate_environment(board.boxes(), cand.T_world_object, env, 1e-6));
    const StabilityProblem problem = build_stability_problem(cand.profile, board, 9.81, Operation{});
    EXPECT_TRUE(check_stability(problem).stable()) << i;
    EXPECT_EQ(a.access[i].size(), task.operations.size());
    const AccessMask again = operation_access(task, cand.T_world_object,
                                              candidate_obstacles(cand, a.sites, env, s.gripper, nullptr), 0.3);
    EXPECT_TRUE(again == a.access[i]);
    accessible += static_cast<int>(a.access[i].count());
  }
  EXPECT_GT(accessible, 0);
  EXPECT_LT(accessible, static_cast<int>(3 * a.candidates.size()));

  // The per-placement site lists (sphere and row prefilters before the separating-axis test)
  // against shapes_penetrate_environment on every placement and site: the same pad rejections
  // and the same choice space.
  const std::vector<Placement> placements = enumerate_placements(board, env, s, a.steps);
  std::size_t pads = 0, choices = 0;
  for (const Placement& p : placements) {
    std::size_t valid = 0;
    for (const GraspSite& site : a.sites.grasp) {
      const bool in_support = shapes_penetrate_environment(gripper_shapes(s.gripper, site.opening_m),
                                                           p.T_world_object * site.T_object_gripper, env, 1e-6);
      pads += in_support ? 1 : 0;
      valid += in_support ? 0 : 1;
    }
    for (const PressSite& site : a.sites.press) {
      const Eigen::Vector3d n = p.T_world_object.linear() * board.faces()[static_cast<std::size_t>(site.face)].normal;
      if (n.z() < s.press_min_normal_z) continue;
      const bool in_support = shapes_penetrate_environment(gripper_shapes(s.gripper, 0.0),
                                                           p.T_world_object * site.T_object_gripper, env, 1e-6);
      pads += in_support ? 1 : 0;
      valid += in_support ? 0 : 1;
    }
    choices += 1 + 2 * valid + valid * (valid > 0 ? valid - 1 : 0);
  }
  EXPECT_GT(pads, 0u);
  EXPECT_EQ(a.counts.pad_in_support, pads);
  EXPECT_EQ(a.counts.robot_contact_choices, choices);
}

TEST(Sampler, SettingsAreValidated) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  const TaskModel task;
  SamplerInputs in{board, env, task, nullptr};
  CandidateSamplerSettings s;
  s.threads = 0;
  EXPECT_THROW((void)sample_candidates(in, s), std::invalid_argument);
  s.threads = 1;
  s.friction_edges = 2;
  EXPECT_THROW((void)sample_candidates(in, s), std::invalid_argument);
}

TEST(Sampler, TargetCountRefinesSteps) {
  CandidateSamplerSettings s;
  s.target_count = 4688;
  const SamplerSteps st = effective_steps(s);
  EXPECT_EQ(st.target_count, 4688u);
  EXPECT_NEAR(st.position_step_m, sampler_steps(SamplerResolution::fine).position_step_m / 2.0, 1e-3);
  s.target_count = 300;
  EXPECT_EQ(effective_steps(s).position_step_m, sampler_steps(SamplerResolution::medium).position_step_m);
  EXPECT_EQ(effective_steps(s).target_count, 300u);
  s.target_count = 0;
  s.resolution = SamplerResolution::coarse;
  EXPECT_EQ(effective_steps(s).target_count, 144u);
}

// ---- with the project's Baxter ------------------------------------------------------------

class SamplerWithRobot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = new RobotModel(load_urdf_file(std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf"));
  }
  static void TearDownTestSuite() { delete robot_; robot_ = nullptr; }
  static RobotModel* robot_;
};
RobotModel* SamplerWithRobot::robot_ = nullptr;

TEST_F(SamplerWithRobot, KeptCandidatesPassIndependentChecks) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  const TaskModel task = board_task(board);
  SamplerInputs in{board, env, task, robot_};
  CandidateSamplerSettings s;
  s.target_count = 24;
  s.seed = 5;
  s.threads = 2;
  const SampledCandidates out = sample_candidates(in, s);
  ASSERT_TRUE(out.counts.robot_checked);
  ASSERT_EQ(out.candidates.size(), 24u);
  EXPECT_GT(out.counts.ik_failures + out.counts.out_of_reach, 0u);

  const CollisionModel collision = make_scene_collision_model(*robot_, board, env);
  CollisionWorkspace cws(collision);
  KinematicsWorkspace kin(*robot_);
  std::vector<Pose> poses;
  int with_robot = 0;
  for (const Candidate& c : out.candidates) {
    const ArmVector q[2] = {c.q_left, c.q_right};
    for (int a = 0; a < 2; ++a) {
      const ArmChain& arm = robot_->arms()[static_cast<std::size_t>(a)];
      EXPECT_TRUE(((q[a] - arm.lower).array() >= 0.0).all() && ((arm.upper - q[a]).array() >= 0.0).all());
    }
    for (const RobotContact& rc : c.profile.robot) {
      ++with_robot;
      const int a = rc.arm == Arm::left ? 0 : 1;
      const ArmChain& arm = robot_->arms()[static_cast<std::size_t>(a)];
      const Pose T_tip = arm_tip_pose(arm, q[a]);
      // IK residual: the tip (endpoint) sits where the site puts it, up to a turn about z.
      const Pose T_site = c.T_world_object * (rc.kind == RobotContactKind::grasp
                                                  ? out.sites.grasp[static_cast<std::size_t>(rc.site)].T_object_gripper
                                                  : out.sites.press[static_cast<std::size_t>(rc.site)].T_object_gripper);
      const double offset = rc.kind == RobotContactKind::grasp ? s.gripper.endpoint_beyond_pad_m : -s.gripper.endpoint_behind_tip_m;
      const Eigen::Vector3d expected = T_site * Eigen::Vector3d(0, 0, offset);
      EXPECT_LT((T_tip.translation() - expected).norm(), 2e-4);
      EXPECT_GT(T_tip.linear().col(2).dot(T_site.linear().col(2)), 1.0 - 1e-5);  // same approach axis
      // The contact points lie on the object (pads on opposite faces) where the gripper is.
      for (const PointContact& p : rc.points_object) {
        EXPECT_LT((c.T_world_object * p.position_m - T_site.translation()).norm(), 0.03);
      }
    }
    // Collision-free except the listed contacts: object on its supports, fingers on the object.
    Eigen::VectorXd qf = robot_->zero_configuration();
    set_arm_joint_values(robot_->arms()[0], c.q_left, qf);
    set_arm_joint_values(robot_->arms()[1], c.q_right, qf);
    const double openings[2] = {c.gripper_left_m, c.gripper_right_m};
    for (int a = 0; a < 2; ++a) {
      for (int j : robot_->arms()[static_cast<std::size_t>(a)].finger_joints) {
        const Joint& joint = robot_->joint(j);
        if (!joint.mimic) qf[joint.q_index] = std::clamp(0.5 * (openings[a] + 0.003), joint.limits.lower, joint.limits.upper);
      }
    }
    apply_mimic_joints(*robot_, qf);
    forward_kinematics(*robot_, kin, qf);
    scene_body_poses(collision, kin, c.T_world_object, poses);
    for (const CollidingPair& cp : all_collisions(collision, cws, poses)) {
      const CollisionBody& A = collision.body(cp.body_a);
      const CollisionBody& B = collision.body(cp.body_b);
      const bool obj_env = (A.group == CollisionGroup::kObject && B.group == CollisionGroup::kEnvironment) ||
                           (B.group == CollisionGroup::kObject && A.group == CollisionGroup::kEnvironment);
      const bool finger_obj = (A.group == CollisionGroup::kObject || B.group == CollisionGroup::kObject) &&
                              (A.name.find("finger") != std::string::npos || B.name.find("finger") != std::string::npos);
      const bool robot_robot = A.group == CollisionGroup::kRobotLink && B.group == CollisionGroup::kRobotLink;
      if (robot_robot) continue;  // structural overlaps (torso box around the shoulders) are ignored
      EXPECT_TRUE(obj_env || finger_obj) << A.name << " - " << B.name;
      if (obj_env || finger_obj) EXPECT_GT(cp.signed_distance_m, -1.5e-3) << A.name << " - " << B.name;
    }
    // Torque: every polytope vertex within the effort limits (recomputed here by brute force
    // over the point forces' pyramid edges and the zero force).
    const Eigen::VectorXd tau_g = gravity_torques(*robot_, kin, qf, env.gravity_world_m_s2());
    for (const RobotContact& rc : c.profile.robot) {
      const int a = rc.arm == Arm::left ? 0 : 1;
      const ArmChain& arm = robot_->arms()[static_cast<std::size_t>(a)];
      Pose T_tip;
      ArmJacobian J;
      arm_tip_pose_and_jacobian(arm, q[a], T_tip, J);
      for (const PointContact& p : rc.points_object) {
        const Eigen::Vector3d n = c.T_world_object.linear() * p.normal;
        const Eigen::Vector3d f = rc.max_normal_force_N * n;  // pure normal push at the limit
        Eigen::Matrix<double, 6, 1> w;
        w.head<3>() = f;
        w.tail<3>() = (c.T_world_object * p.position_m - T_tip.translation()).cross(f);
        const ArmVector tau = J.transpose() * w;
        for (int j = 0; j < 7; ++j) {
          const int qi = arm.q_indices[static_cast<std::size_t>(j)];
          EXPECT_LE(std::abs(tau_g[qi] + tau[j]),
                    robot_->joint(arm.joints[static_cast<std::size_t>(j)]).limits.effort + 1e-9);
        }
      }
    }
  }
  EXPECT_GE(with_robot, 18);  // at most 25 % without robot contact

  // Access as operation_access gives it over candidate_obstacles (robot links included), and
  // stable under gravity with exactly its own contacts (the sampler skips that check for
  // family members whose sub-profile passed it).
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    const Candidate& c = out.candidates[i];
    const AccessMask again =
        operation_access(task, c.T_world_object, candidate_obstacles(c, out.sites, env, s.gripper, robot_), 0.3);
    EXPECT_TRUE(again == out.access[i]) << i;
    const StabilityProblem problem = build_stability_problem(c.profile, board, 9.81, Operation{});
    EXPECT_TRUE(check_stability(problem).stable()) << i;
  }
}

TEST_F(SamplerWithRobot, SameSeedSameSetAcrossThreadCounts) {
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  const TaskModel task = board_task(board);
  SamplerInputs in{board, env, task, robot_};
  CandidateSamplerSettings s;
  s.target_count = 10;
  s.seed = 9;
  s.threads = 1;
  const SampledCandidates a = sample_candidates(in, s);
  s.threads = 2;
  const SampledCandidates b = sample_candidates(in, s);
  s.threads = 3;
  const SampledCandidates c = sample_candidates(in, s);
  EXPECT_TRUE(same_candidates(a, b));
  EXPECT_TRUE(same_candidates(a, c));
  EXPECT_EQ(a.counts.ik_failures, b.counts.ik_failures);
  EXPECT_EQ(a.counts.collisions, b.counts.collisions);
  EXPECT_EQ(a.counts.evaluated, b.counts.evaluated);
  EXPECT_EQ(a.counts.out_of_reach, c.counts.out_of_reach);
  EXPECT_EQ(a.counts.evaluated, c.counts.evaluated);
  EXPECT_EQ(a.counts.pad_in_support, c.counts.pad_in_support);
}

TEST_F(SamplerWithRobot, KeptSetIsStructuredInContainmentFamilies) {
  // Structured selection: every kept two-arm candidate comes with each of its single-arm
  // sub-candidates at the same placement (they pass alone first), so Def. 1 relates them.
  const ObjectModel board = make_board();
  const EnvironmentModel env = flat_table();
  const TaskModel task = board_task(board);
  SamplerInputs in{board, env, task, robot_};
  CandidateSamplerSettings s;
  s.target_count = 40;
  s.seed = 3;
  s.threads = 2;
  const SampledCandidates out = sample_candidates(in, s);
  ASSERT_EQ(out.candidates.size(), 40u);
  auto same_pose = [](const Candidate& a, const Candidate& b) {
    return a.T_world_object.isApprox(b.T_world_object, 1e-12);
  };
  int pairs = 0;
  const std::size_t n = out.candidates.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Candidate& c = out.candidates[i];
    if (c.profile.robot.size() != 2) continue;
    // The last family may be cut by the target: only check pairs before the last placement.
    if (same_pose(c, out.candidates.back())) continue;
    ++pairs;
    for (const RobotContact& rc : c.profile.robot) {
      bool found = false;
      for (const Candidate& d : out.candidates) {
        found = found || (same_pose(c, d) && d.profile.robot.size() == 1 &&
                          d.profile.robot[0].kind == rc.kind && d.profile.robot[0].site == rc.site &&
                          d.profile.robot[0].arm == rc.arm);
      }
      EXPECT_TRUE(found) << "candidate " << i << " site " << rc.site;
    }
  }
  EXPECT_GT(pairs, 0);
  // Kept in families: at most 1 + 2 k + k^2 candidates per placement (k = sites_per_arm).
  const std::size_t k = static_cast<std::size_t>(s.sites_per_arm);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t same = 0;
    for (const Candidate& d : out.candidates) same += same_pose(out.candidates[i], d) ? 1 : 0;
    EXPECT_LE(same, 1 + 2 * k + k * k);
  }
}

TEST_F(SamplerWithRobot, ReachBoundNeverRejectsAReachedPoseAndIsTight) {
  // Tip poses of random joint vectors within the limits are reached by construction: the bound
  // must never call them out of reach. Its largest excess over them shows it is close to tight.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int a = 0; a < 2; ++a) {
    const ArmChain& arm = robot_->arms()[static_cast<std::size_t>(a)];
    const ArmReachBound bound = make_arm_reach_bound(arm);
    EXPECT_GT(bound.shoulder_radius_m, 0.0);
    EXPECT_GT(bound.upper_chain_m, 0.5);
    double max_excess = -1e9;
    for (int k = 0; k < 20000; ++k) {
      ArmVector q;
      for (int j = 0; j < ArmChain::kDof; ++j) q[j] = arm.lower[j] + unit(rng) * (arm.upper[j] - arm.lower[j]);
      const double excess = arm_reach_excess_m(bound, arm_tip_pose(arm, q));
      ASSERT_LE(excess, 0.0) << "arm " << a << " sample " << k;
      max_excess = std::max(max_excess, excess);
    }
    EXPECT_GT(max_excess, -0.05) << "arm " << a;  // a loose bound would stay far below 0
    // A pose 2 m in front of the shoulder is out of reach by more than 0.8 m.
    Pose far = Pose::Identity();
    far.translation() = bound.shoulder_centre_m + Eigen::Vector3d(2.0, 0.0, 0.0);
    EXPECT_GT(arm_reach_excess_m(bound, far), 0.8);
  }
}

TEST_F(SamplerWithRobot, PosesTheReachBoundRejectsDefeatIk) {
  // Independent of the bound's derivation: random tip poses near the limit of the workspace
  // that the bound rejects are not solved by the IK either, with many restarts.
  const ArmChain& arm = robot_->arms()[0];
  const ArmReachBound bound = make_arm_reach_bound(arm);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  IkSettings ik;
  ik.max_restarts = 20;
  ik.position_tolerance_m = 1e-4;
  ik.orientation_tolerance_rad = 1e-3;
  int rejected = 0, tried = 0;
  while (rejected < 25 && tried < 5000) {
    ++tried;
    Pose T = Pose::Identity();
    T.linear() = Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized()).toRotationMatrix();
    T.translation() = bound.shoulder_centre_m + 1.1 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    if (arm_reach_excess_m(bound, T) <= 2e-3) continue;
    ++rejected;
    ik.seed = static_cast<std::uint64_t>(tried);
    EXPECT_FALSE(solve_ik(arm, T, ik, arm.neutral).solved()) << "pose " << tried;
  }
  EXPECT_EQ(rejected, 25);
}

TEST_F(SamplerWithRobot, UnreachableTableKeepsNothingWithTheRobot) {
  // A table 3 m in front of the robot: every robot contact is out of reach; only candidates
  // without robot contact (that rest stably alone) can be kept.
  const ObjectModel board = make_board();
  Structure t{"far_table", {"wood", 0.4}, {box("top", {0.5, 1.0, 0.05}, {3.0, 0.0, -0.125})}};
  const EnvironmentModel env({t});
  const TaskModel task = board_task(board);
  SamplerInputs in{board, env, task, robot_};
  CandidateSamplerSettings s;
  s.target_count = 8;
  s.max_robot_free_share = 1.0;
  const SampledCandidates out = sample_candidates(in, s);
  EXPECT_EQ(out.candidates.size(), 8u);
  for (const Candidate& c : out.candidates) EXPECT_TRUE(c.profile.robot.empty());
  EXPECT_GT(out.counts.out_of_reach, 0u);
}

}  // namespace
}  // namespace holdfast
