#include "holdfast/plan/containment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "holdfast/plan/stability.hpp"
#include "plan/synthetic_board.hpp"

namespace holdfast {
namespace {

using testing::paper_containment;
using testing::paper_stability;

using Poly = std::vector<Eigen::Vector2d>;
using testing::synthetic_box_faces;

Poly square(double lo, double hi) { return {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}}; }

TEST(ContainmentTest, PolygonInclusion) {
  EXPECT_TRUE(polygon_contains(square(0, 1), square(0.2, 0.8), 1e-9));
  EXPECT_TRUE(polygon_contains(square(0, 1), square(0, 1), 1e-9));   // shared edges
  EXPECT_TRUE(polygon_contains(square(0, 1), square(0, 0.5), 1e-9));
  EXPECT_TRUE(polygon_contains(square(0, 1), {{1.0 + 1e-10, 0.5}}, 1e-9));
  EXPECT_FALSE(polygon_contains(square(0, 1), {{1.0 + 1e-6, 0.5}}, 1e-9));  // pokes out
  EXPECT_FALSE(polygon_contains(square(0, 1), square(0.5, 1.5), 1e-9));
  EXPECT_FALSE(polygon_contains(square(0, 1), {{std::nan(""), 0.5}}, 1e-9));
  // Triangle: the corner (1,1) of the square is outside the hypotenuse.
  const Poly tri{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_FALSE(polygon_contains(tri, square(0, 1), 1e-9));
  EXPECT_TRUE(polygon_contains(tri, {{0.25, 0.25}, {0.5, 0.0}}, 1e-9));
  // Degenerate outer: a segment and a point.
  EXPECT_TRUE(polygon_contains({{0, 0}, {1, 0}}, {{0.5, 0.0}}, 1e-9));
  EXPECT_FALSE(polygon_contains({{0, 0}, {1, 0}}, {{0.5, 0.01}}, 1e-9));
  EXPECT_TRUE(polygon_contains({}, {}, 1e-9));
  EXPECT_FALSE(polygon_contains({}, {{0, 0}}, 1e-9));
}

TEST(ContainmentTest, ConvexCounterClockwiseCheck) {
  EXPECT_TRUE(is_convex_ccw(square(0, 1)));
  Poly cw = square(0, 1);
  std::reverse(cw.begin(), cw.end());
  EXPECT_FALSE(is_convex_ccw(cw));
  EXPECT_FALSE(is_convex_ccw({{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}}));  // reflex vertex
  EXPECT_TRUE(is_convex_ccw({{0, 0}, {1, 0}, {2, 0}, {2, 2}}));             // collinear ok
  EXPECT_TRUE(is_convex_ccw({{0, 0}, {1, 0}}));
}

// ----- random contained pairs ------------------------------------------------------------------

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen); }
  bool chance(double p) { return uniform(0, 1) < p; }
  Eigen::Vector3d unit() {
    Eigen::Vector3d v;
    do {
      v = Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    } while (v.norm() < 0.1 || v.norm() > 1.0);
    return v.normalized();
  }
};

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain, CCW, collinear points dropped.
Poly hull(Poly pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  Poly h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

Poly random_region(Rng& rng, const BoxFace& face) {
  Poly pts;
  const int count = rng.integer(3, 6);
  const double hu = face.half_extents_m.x(), hv = face.half_extents_m.y();
  for (int i = 0; i < count; ++i) pts.emplace_back(rng.uniform(-hu, hu), rng.uniform(-hv, hv));
  Poly h = hull(pts);
  if (h.size() < 3) return {{-hu, -hv}, {hu, -hv}, {hu, hv}};
  return h;
}

// A convex region inside `outer`: the hull of random convex combinations of its vertices, or
// `outer` itself, or `outer` with some vertices pulled inwards (shared edges).
Poly random_subregion(Rng& rng, const Poly& outer) {
  const double r = rng.uniform(0, 1);
  if (r < 0.2) return outer;
  if (r < 0.5) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& v : outer) c += v;
    c /= static_cast<double>(outer.size());
    Poly p = outer;
    for (auto& v : p) {
      if (rng.chance(0.5)) v = c + rng.uniform(0.3, 1.0) * (v - c);
    }
    Poly h = hull(p);
    return h.size() >= 3 ? h : outer;
  }
  Poly pts;
  const int count = rng.integer(3, 5);
  for (int i = 0; i < count; ++i) {
    std::vector<double> w(outer.size());
    double sum = 0;
    for (double& x : w) {
      x = -std::log(rng.uniform(1e-12, 1.0));
      sum += x;
    }
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < outer.size(); ++k) p += (w[k] / sum) * outer[k];
    pts.push_back(p);
  }
  Poly h = hull(pts);
  return h.size() >= 3 ? h : outer;
}

RobotContact random_robot_contact(Rng& rng, Arm arm, int site) {
  RobotContact r;
  r.arm = arm;
  r.site = site;
  r.kind = rng.chance(0.5) ? RobotContactKind::grasp : RobotContactKind::press;
  const Eigen::Vector3d n = rng.unit();
  const Eigen::Vector3d p(rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1));
  PointContact a;
  a.position_m = p;
  a.normal = n;
  r.points_object.push_back(a);
  if (r.kind == RobotContactKind::grasp) {
    PointContact b;
    b.position_m = p + 0.02 * n;
    b.normal = -n;
    r.points_object.push_back(b);
  }
  r.max_normal_force_N = rng.uniform(5.0, 40.0);
  r.mu = rng.uniform(0.2, 1.0);
  return r;
}

struct RandomPair {
  ContactProfile a, b;
};

RandomPair random_contained_pair(Rng& rng, const std::vector<BoxFace>& faces) {
  RandomPair pair;
  ContactProfile& b = pair.b;
  b.gravity_dir_object = rng.unit();
  const int n_env = rng.integer(1, 2);
  std::vector<int> face_ids{0, 1, 2, 3, 4, 5};
  std::shuffle(face_ids.begin(), face_ids.end(), rng.gen);
  for (int k = 0; k < n_env; ++k) {
    EnvironmentContact e;
    e.support_face = k;
    e.object_face = face_ids[static_cast<std::size_t>(k)];
    e.region_face_m = random_region(rng, faces[static_cast<std::size_t>(e.object_face)]);
    e.mu = rng.uniform(0.2, 1.0);
    e.material = "m";
    b.environment.push_back(e);
  }
  const int n_rob = rng.integer(0, 2);
  for (int k = 0; k < n_rob; ++k) {
    b.robot.push_back(random_robot_contact(rng, k == 0 ? Arm::left : Arm::right, k));
  }
  ContactProfile& a = pair.a;
  a.gravity_dir_object = b.gravity_dir_object;
  for (const EnvironmentContact& e : b.environment) {
    if (b.environment.size() > 1 && rng.chance(0.3)) continue;
    EnvironmentContact sub = e;
    sub.support_face = e.support_face + (rng.chance(0.5) ? 7 : 0);  // not compared
    sub.region_face_m = random_subregion(rng, e.region_face_m);
    a.environment.push_back(sub);
  }
  for (const RobotContact& r : b.robot) {
    if (rng.chance(0.5)) a.robot.push_back(r);
  }
  return pair;
}

StabilityProblem random_problem_for(Rng& rng, const ContactProfile& p,
                                    const std::vector<BoxFace>& faces, const ObjectMass& mass,
                                    const Operation& op) {
  StabilityProblem problem;
  build_stability_problem(p, faces, mass, op, problem);
  (void)rng;
  return problem;
}

Operation random_operation(Rng& rng) {
  Operation op;
  op.T_object_tool = Pose::Identity();
  op.T_object_tool.linear() =
      Eigen::AngleAxisd(rng.uniform(0, M_PI), rng.unit()).toRotationMatrix();
  op.T_object_tool.translation() =
      Eigen::Vector3d(rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1));
  op.wrench_tool.force_N = rng.uniform(0.0, 40.0) * rng.unit();
  op.wrench_tool.torque_Nm = rng.uniform(0.0, 2.0) * rng.unit();
  return op;
}

// Counts of the stable(q_a) => stable(q_b) property tests.
struct ImplicationCounts {
  int pairs = 0, a_stable = 0, b_only = 0, failures = 0;
};

// One random mass and operation for the contained pair (q_a, q_b); false when q_a is stable and
// q_b, which contains it, is not.
::testing::AssertionResult implication_holds(Rng& rng, const RandomPair& pair,
                                             const std::vector<BoxFace>& faces,
                                             const StabilitySettings& settings,
                                             StabilityWorkspace& ws, ImplicationCounts& counts) {
  const ObjectMass mass{rng.uniform(0.2, 2.0),
                        Eigen::Vector3d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                        rng.uniform(-0.05, 0.05)),
                        9.81};
  const Operation op = random_operation(rng);
  const StabilityProblem pa = random_problem_for(rng, pair.a, faces, mass, op);
  const StabilityProblem pb = random_problem_for(rng, pair.b, faces, mass, op);
  const StabilityResult ra = check_stability(pa, settings, ws);
  const StabilityResult rb = check_stability(pb, settings, ws);
  ++counts.pairs;
  if (ra.status == StabilityStatus::numerical_failure ||
      rb.status == StabilityStatus::numerical_failure) {
    ++counts.failures;
    return ::testing::AssertionSuccess();
  }
  if (ra.stable()) {
    ++counts.a_stable;
    if (!rb.stable()) return ::testing::AssertionFailure() << "q_a stable, q_b (containing it) not";
  } else if (rb.stable()) {
    ++counts.b_only;
  }
  return ::testing::AssertionSuccess();
}

// Def. 1 soundness with the real check: stable(q_a) => stable(q_b), on >= 10,000 pairs.
TEST(ContainmentTest, PropertyContainedPairsKeepStability) {
  Rng rng(20261212);
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.1);
  StabilityWorkspace ws(32, 8);
  const StabilitySettings settings = paper_stability();
  ImplicationCounts counts;
  for (int trial = 0; trial < 12000; ++trial) {
    const RandomPair pair = random_contained_pair(rng, faces);
    ASSERT_TRUE(is_contained(pair.a, pair.b, paper_containment())) << "trial " << trial;
    ASSERT_TRUE(implication_holds(rng, pair, faces, settings, ws, counts)) << "trial " << trial;
  }
  EXPECT_GE(counts.pairs, 10000);
  // The test must exercise both sides of the implication.
  EXPECT_GE(counts.a_stable, 1000) << "stable q_a cases";
  EXPECT_GE(counts.b_only, 500) << "cases where only the container is stable";
  EXPECT_LE(counts.failures, counts.pairs / 100);
  std::printf("pairs %d, a stable %d, only b stable %d, failures %d\n", counts.pairs,
              counts.a_stable, counts.b_only, counts.failures);
}

ContactProfile simple_profile() {
  ContactProfile p;
  EnvironmentContact e;
  e.support_face = 0;
  e.object_face = 5;
  e.region_face_m = square(-0.1, 0.1);
  e.mu = 0.5;
  e.material = "foam/wood";
  p.environment = {e};
  RobotContact r;
  r.arm = Arm::left;
  r.kind = RobotContactKind::grasp;
  r.site = 2;
  PointContact pc;
  pc.position_m = Eigen::Vector3d(0.1, 0, 0.01);
  pc.normal = -Eigen::Vector3d::UnitZ();
  r.points_object = {pc};
  r.max_normal_force_N = 30;
  r.mu = 0.8;
  p.robot = {r};
  return p;
}

TEST(ContainmentTest, PairsDefinitionOneMustReject) {
  const ContactProfile b = simple_profile();
  ContactProfile a = b;
  a.environment[0].region_face_m = square(-0.05, 0.05);
  a.robot.clear();
  ASSERT_TRUE(is_contained(a, b, paper_containment()));
  ASSERT_FALSE(is_contained(b, a, paper_containment()));  // b has more: not the other way round

  ContactProfile x = a;
  x.environment[0].mu = 0.6;  // different friction
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = a;
  x.environment[0].material = "foam/steel";
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = a;
  x.environment[0].object_face = 4;  // another object face
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = a;
  x.environment[0].region_face_m = {{-0.05, -0.05}, {0.1 + 1e-6, -0.05}, {0.1 + 1e-6, 0.05},
                                    {-0.05, 0.05}};  // pokes out by 1 um
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = a;
  x.gravity_dir_object = Eigen::Vector3d(0, std::sin(1e-3), -std::cos(1e-3));  // tilted 1 mrad
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = b;  // robot contact with another limit
  x.robot[0].max_normal_force_N = 31;
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = b;
  x.robot[0].site = 3;
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = b;
  x.robot[0].kind = RobotContactKind::press;
  EXPECT_FALSE(is_contained(x, b, paper_containment()));
  x = b;  // the same contact held by the other arm: same wrenches, contained
  x.robot[0].arm = Arm::right;
  EXPECT_TRUE(is_contained(x, b, paper_containment()));
  // Two contacts of a cannot share one contact of b... but each is covered by one: contained.
  x = a;
  x.environment.push_back(a.environment[0]);
  EXPECT_TRUE(is_contained(x, b, paper_containment()));
}

// The graph's factored relation equals the pairwise Def. 1 test on every pair.
TEST(ContainmentTest, GraphAgreesWithPairwiseDefinition) {
  Rng rng(7);
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.1);
  std::vector<ContactProfile> profiles;
  const std::vector<Eigen::Vector3d> gravities = {-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  const ContactProfile base = simple_profile();
  std::vector<RobotContact> robots;
  for (int k = 0; k < 4; ++k) robots.push_back(random_robot_contact(rng, k % 2 ? Arm::right : Arm::left, k));
  for (int i = 0; i < 300; ++i) {
    ContactProfile p;
    p.gravity_dir_object = gravities[static_cast<std::size_t>(rng.integer(0, 1))];
    const int n_env = rng.integer(0, 2);
    for (int k = 0; k < n_env; ++k) {
      EnvironmentContact e;
      e.object_face = rng.integer(4, 5);
      const double lo = -0.1 + 0.02 * rng.integer(0, 3), hi = 0.1 - 0.02 * rng.integer(0, 3);
      e.region_face_m = {{lo, -0.1}, {hi, -0.1}, {hi, 0.1}, {lo, 0.1}};
      e.mu = rng.chance(0.8) ? 0.5 : 0.7;
      e.material = "m";
      p.environment.push_back(e);
    }
    for (const RobotContact& r : robots) {
      if (rng.chance(0.3)) p.robot.push_back(r);
    }
    profiles.push_back(p);
  }
  const ContainmentGraph g = ContainmentGraph::build(profiles, paper_containment());
  ASSERT_EQ(g.size(), 300);
  EXPECT_EQ(g.stats().orientation_classes, 2);
  std::int64_t relations = 0;
  for (int a = 0; a < g.size(); ++a) {
    int containers = 0, contained = 0;
    for (int b = 0; b < g.size(); ++b) {
      const bool expected = is_contained(profiles[static_cast<std::size_t>(a)],
                                         profiles[static_cast<std::size_t>(b)],
                                         paper_containment());
      ASSERT_EQ(g.contains(b, a), expected) << "a " << a << " b " << b;
      if (a != b && expected) ++containers;
      if (a != b && is_contained(profiles[static_cast<std::size_t>(b)],
                                 profiles[static_cast<std::size_t>(a)], paper_containment())) {
        ++contained;
      }
    }
    relations += containers;
    EXPECT_EQ(g.container_count(a), containers);
    EXPECT_EQ(g.contained_count(a), contained);
    EXPECT_EQ(static_cast<int>(g.containers(a).size()), containers);
  }
  EXPECT_EQ(g.count_relations(), relations);
  EXPECT_GT(relations, 300);  // the instance has real structure
}

// The fast build (candidate pairs from extent bitsets, containers passed on by transitivity,
// per-face boxes, face/material masks, precomputed half-planes, merged runs) against the brute-force pairwise Def. 1 on a set built to stress it: many equal
// and nested regions, 0-3 contacts per profile, polygons of 3-6 vertices, degenerate regions
// (points, segments, empty), face ids 4 and 68 (equal modulo 64), near-equal mu, two materials,
// vertices nudged just inside / outside the tolerance.
TEST(ContainmentTest, FastBuildMatchesBruteForceOnNestedRegions) {
  Rng rng(20261212);
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.1);
  const std::vector<int> face_ids = {4, 5, 68};
  const std::vector<Eigen::Vector3d> gravities = {-Eigen::Vector3d::UnitZ(),
                                                  Eigen::Vector3d::UnitY()};
  std::vector<RobotContact> robots;
  for (int k = 0; k < 3; ++k) robots.push_back(random_robot_contact(rng, k % 2 ? Arm::right : Arm::left, k));
  std::vector<Poly> pool;
  auto next_region = [&]() -> Poly {
    const double r = rng.uniform(0, 1);
    if (pool.empty() || r < 0.15) {
      pool.push_back(random_region(rng, faces[4]));
      return pool.back();
    }
    const Poly& from = pool[static_cast<std::size_t>(rng.integer(0, static_cast<int>(pool.size()) - 1))];
    if (r < 0.40) return from;  // equal region
    if (r < 0.85) {
      pool.push_back(random_subregion(rng, from));  // nested
      return pool.back();
    }
    if (r < 0.90) return {from.front()};                // a point on a vertex
    if (r < 0.94) return {from[0], from[1]};             // an edge as a segment
    if (r < 0.95) return {};                             // empty region
    Poly nudged = from;  // one vertex pushed out by 0.5 or 50 times the tolerance
    const double step = rng.chance(0.5) ? 0.5e-9 : 50e-9;
    nudged[0] += step * (nudged[0] - nudged[1]).normalized();
    return hull(nudged).size() == nudged.size() ? nudged : from;
  };
  std::vector<ContactProfile> profiles;
  for (int i = 0; i < 500; ++i) {
    ContactProfile p;
    p.gravity_dir_object = gravities[static_cast<std::size_t>(rng.chance(0.8) ? 0 : 1)];
    const int n_env = rng.chance(0.05) ? 0 : rng.integer(1, 3);
    for (int k = 0; k < n_env; ++k) {
      EnvironmentContact e;
      e.object_face = face_ids[static_cast<std::size_t>(rng.chance(0.6) ? 0 : rng.integer(1, 2))];
      e.region_face_m = next_region();
      e.mu = rng.chance(0.9) ? 0.5 : (rng.chance(0.5) ? 0.5 + 1e-13 : 0.5 + 1e-6);
      e.material = rng.chance(0.9) ? "wood" : "steel";
      p.environment.push_back(e);
    }
    for (const RobotContact& r : robots) {
      if (rng.chance(0.2)) p.robot.push_back(r);
    }
    profiles.push_back(p);
    if (rng.chance(0.2)) profiles.push_back(p);  // equal profiles on adjacent nodes
  }
  const ContainmentGraph g = ContainmentGraph::build(profiles, paper_containment());
  const int n = g.size();
  ASSERT_EQ(n, static_cast<int>(profiles.size()));
  std::int64_t relations = 0, multi_contact_relations = 0;
  NodeSet up, down;
  for (int a = 0; a < n; ++a) {
    g.containers_of(a, up);
    g.contained_in(a, down);
    for (int b = 0; b < n; ++b) {
      const ContactProfile& pa = profiles[static_cast<std::size_t>(a)];
      const ContactProfile& pb = profiles[static_cast<std::size_t>(b)];
      const bool expected = is_contained(pa, pb, paper_containment());
      ASSERT_EQ(g.contains(b, a), expected) << "a " << a << " b " << b;
      ASSERT_EQ(up.test(b), expected) << "a " << a << " b " << b;
      ASSERT_EQ(down.test(b), is_contained(pb, pa, paper_containment())) << "a " << a << " b " << b;
      if (a != b && expected) {
        ++relations;
        if (pa.environment.size() > 1) ++multi_contact_relations;
      }
    }
  }
  EXPECT_EQ(g.count_relations(), relations);
  // The instance has real structure: many relations, also between multi-contact profiles, and
  // the build tests fewer pairs than there are.
  EXPECT_GT(relations, 2000);
  EXPECT_GT(multi_contact_relations, 200);
  const std::int64_t env = g.stats().environment_profiles;
  EXPECT_LT(g.stats().environment_pair_tests, env * (env - 1) / 2);
}

// A long chain of nested squares in order, one or two candidates each, then a second, shifted
// chain interleaved with it and a repeat of an early square (a profile on two runs of
// candidates): the build matches the pairwise definition.
TEST(ContainmentTest, LongNestedChainsMatchThePairwiseDefinition) {
  std::vector<ContactProfile> profiles;
  const auto add = [&](double centre_m, double half_m, int copies) {
    ContactProfile p;
    EnvironmentContact e;
    e.object_face = 4;
    e.material = "wood";
    e.mu = 0.5;
    e.region_face_m = square(centre_m - half_m, centre_m + half_m);
    p.environment.push_back(e);
    for (int k = 0; k < copies; ++k) profiles.push_back(p);
  };
  for (int i = 0; i < 300; ++i) {
    add(0.0, 0.001 * (i + 1), i % 5 == 0 ? 2 : 1);
    if (i >= 200 && i % 3 == 0) add(0.5, 0.001 * (i + 1), 1);
  }
  add(0.0, 0.001 * 11, 1);
  const ContainmentGraph g = ContainmentGraph::build(profiles, paper_containment());
  const int n = g.size();
  NodeSet up, down;
  std::int64_t relations = 0;
  for (int a = 0; a < n; ++a) {
    g.containers_of(a, up);
    g.contained_in(a, down);
    for (int b = 0; b < n; ++b) {
      const bool expected = is_contained(profiles[static_cast<std::size_t>(a)],
                                         profiles[static_cast<std::size_t>(b)],
                                         paper_containment());
      ASSERT_EQ(up.test(b), expected) << "a " << a << " b " << b;
      ASSERT_EQ(down.test(b), is_contained(profiles[static_cast<std::size_t>(b)],
                                           profiles[static_cast<std::size_t>(a)],
                                           paper_containment()))
          << "a " << a << " b " << b;
      if (a != b && expected) ++relations;
    }
  }
  EXPECT_EQ(g.count_relations(), relations);
  EXPECT_GT(relations, 40000);
  // Transitivity passes most containers on: far fewer tests than related pairs.
  EXPECT_LT(g.stats().environment_pair_tests, relations / 10);
}

TEST(ContainmentTest, BadRegionsAndGravityAreReported) {
  std::vector<ContactProfile> profiles{simple_profile(), simple_profile()};
  std::reverse(profiles[1].environment[0].region_face_m.begin(),
               profiles[1].environment[0].region_face_m.end());
  try {
    (void)ContainmentGraph::build(profiles, paper_containment());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("candidate 1: environment[0].region_face_m"),
              std::string::npos)
        << e.what();
  }
  profiles[1] = simple_profile();
  profiles[1].gravity_dir_object = Eigen::Vector3d(0, 0, -2);
  try {
    (void)ContainmentGraph::build(profiles, paper_containment());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("candidate 1: gravity_dir_object has norm 2"),
              std::string::npos)
        << e.what();
  }
}

TEST(ContainmentTest, SyntheticBoardStructure) {
  const auto board = testing::make_synthetic_board(testing::synthetic_spec_for(1172));
  const ContainmentGraph g = ContainmentGraph::build(board.candidates, paper_containment());
  EXPECT_EQ(g.stats().orientation_classes, 2);
  EXPECT_EQ(g.stats().environment_profiles, 60);
  // The full-face region with both arms contains the same region with one arm and smaller ones.
  NodeSet set;
  g.containers_of(0, set);  // candidate 0: no overhang, no robot contact: contained in many
  EXPECT_GT(set.count(), 1);
  EXPECT_TRUE(set.test(0));
  EXPECT_EQ(g.container_count(0), set.count() - 1);
}

TEST(ContainmentTest, NodeSetOperations) {
  NodeSet a(130), b(130);
  a.set(0);
  a.set(64);
  a.set(129);
  b.fill();
  EXPECT_EQ(b.count(), 130);
  b.subtract(a);
  EXPECT_EQ(b.count(), 127);
  EXPECT_FALSE(b.test(64));
  EXPECT_EQ(a.indices(), (std::vector<int>{0, 64, 129}));
  EXPECT_EQ(a.first(), 0);
  NodeSet c(129);
  EXPECT_THROW(a |= c, std::invalid_argument);
  // Ranges within a word, across words, empty, to the end.
  for (const auto& [lo, hi] : std::vector<std::pair<int, int>>{{3, 9}, {60, 70}, {5, 5}, {0, 129},
                                                               {64, 128}, {1, 128}}) {
    NodeSet r(129), expected(129);
    r.set_range(lo, hi);
    for (int i = lo; i < hi; ++i) expected.set(i);
    EXPECT_EQ(r, expected) << lo << ", " << hi;
    EXPECT_EQ(r.count(), hi - lo);
    if (hi > lo) EXPECT_EQ(r.nth(hi - lo - 1), hi - 1);
    EXPECT_EQ(r.nth(hi - lo), -1);
  }
  EXPECT_THROW(c.set_range(0, 130), std::out_of_range);
}

// ---------------------------------------------------------------------------------------------
// Issue 10: under the patch friction model (StabilitySettings::friction_model == patch)
// region subsets are not sound, so containment (ContainmentSettings::friction_model == patch)
// keeps only equal regions.

ContainmentSettings patch_containment() {
  ContainmentSettings s;
  s.friction_model = FrictionModel::patch;
  return s;
}

StabilitySettings patch_stability() {
  StabilitySettings s;
  s.friction_model = FrictionModel::patch;
  return s;
}

double margin(const ContactProfile& p, const std::vector<BoxFace>& faces, const ObjectMass& mass,
              const Operation& op, const StabilitySettings& settings) {
  StabilityProblem problem;
  build_stability_problem(p, faces, mass, op, problem);
  StabilityQuery q;
  q.want_margin = true;
  return check_stability(problem, settings, q).margin;
}

TEST(ContainmentPatchFriction, ASmallRegionInABigOnesCornerIsNotContained) {
  // Face -z of a 0.6 x 0.4 x 0.2 box (u = +x, v = -y, centre z = -0.1). b rests on a 0.4 m
  // square, a on the 5 cm square in b's corner; the object's COM sits over a's centre, a push
  // along x acts at the COM.
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.1);
  ContactProfile b;
  EnvironmentContact e;
  e.support_face = 0;
  e.object_face = 5;
  e.region_face_m = square(-0.2, 0.2);
  e.mu = 0.5;
  e.material = "m";
  b.environment = {e};
  ContactProfile a = b;
  a.environment[0].region_face_m = square(0.15, 0.2);
  const ObjectMass mass{1.0, Eigen::Vector3d(0.175, -0.175, -0.1), 9.81};
  Operation op;
  op.T_object_tool.translation() = mass.com_object_m;
  op.wrench_tool.force_N = {1.0, 0.0, 0.0};

  // Def. 1 as in the paper: contained, and sound (the corner model).
  ASSERT_TRUE(is_contained(a, b, paper_containment()));
  const double a_corner = margin(a, faces, mass, op, paper_stability());
  const double b_corner = margin(b, faces, mass, op, paper_stability());
  EXPECT_LE(a_corner, b_corner + 1e-9);
  // The patch model: a slides at mu m g (its friction points surround the COM), b's friction
  // points are pulled toward b's centre, far from where its normal force must act: a holds a
  // push b does not. Containment would be unsound here.
  const double a_patch = margin(a, faces, mass, op, patch_stability());
  const double b_patch = margin(b, faces, mass, op, patch_stability());
  EXPECT_NEAR(a_patch, 0.5 * 9.81, 1e-6);
  ASSERT_GT(a_patch, 1.05 * b_patch);
  Operation between = op;
  between.wrench_tool.force_N *= 0.5 * (a_patch + b_patch);
  StabilityProblem pa, pb;
  build_stability_problem(a, faces, mass, between, pa);
  build_stability_problem(b, faces, mass, between, pb);
  EXPECT_TRUE(check_stability(pa, patch_stability()).stable());
  EXPECT_FALSE(check_stability(pb, patch_stability()).stable());
  // The twist model likewise: the push through a's centre twists b about b's centroid by
  // 0.175 m x F, more than its bound 0.5411 x 0.283 m x mu N allows at F = mu m g.
  StabilitySettings twist;
  twist.friction_model = FrictionModel::twist;
  const double a_twist = margin(a, faces, mass, op, twist);
  EXPECT_NEAR(a_twist, 0.5 * 9.81, 1e-6);
  EXPECT_LT(margin(b, faces, mass, op, twist), 0.95 * a_twist);
  ContainmentSettings twist_containment;
  twist_containment.friction_model = FrictionModel::twist;
  EXPECT_FALSE(is_contained(a, b, twist_containment));
  EXPECT_TRUE(is_contained(b, b, twist_containment));
  // The safe rule: not contained under the patch model, in the pair test and in the graph.
  EXPECT_FALSE(is_contained(a, b, patch_containment()));
  const ContainmentGraph corner_graph =
      ContainmentGraph::build(std::vector<ContactProfile>{a, b}, paper_containment());
  const ContainmentGraph patch_graph =
      ContainmentGraph::build(std::vector<ContactProfile>{a, b}, patch_containment());
  EXPECT_TRUE(corner_graph.contains(1, 0));
  EXPECT_FALSE(patch_graph.contains(1, 0));
  // Equal regions, and robot contacts added on top, stay contained under the patch model.
  ContactProfile c = b;
  c.robot = simple_profile().robot;
  ContactProfile b_reordered = b;  // the same region listed from another vertex
  std::rotate(b_reordered.environment[0].region_face_m.begin(),
              b_reordered.environment[0].region_face_m.begin() + 1,
              b_reordered.environment[0].region_face_m.end());
  EXPECT_TRUE(is_contained(b, c, patch_containment()));
  EXPECT_TRUE(is_contained(b_reordered, c, patch_containment()));
  EXPECT_FALSE(is_contained(c, b, patch_containment()));
  const ContainmentGraph g =
      ContainmentGraph::build(std::vector<ContactProfile>{a, b, c, b_reordered}, patch_containment());
  EXPECT_TRUE(g.contains(2, 1));
  EXPECT_TRUE(g.contains(2, 3));
  EXPECT_TRUE(g.contains(1, 3));
  EXPECT_FALSE(g.contains(2, 0));
  EXPECT_FALSE(g.contains(1, 0));
}

// Soundness of the rule with the real check: pairs contained under the patch rule (equal
// regions, robot subsets) keep stable(q_a) => stable(q_b) under the patch (or twist) friction
// model.
void expect_equal_region_pairs_keep_stability(FrictionModel model) {
  Rng rng(20261213);
  const std::vector<BoxFace> faces = synthetic_box_faces(0.3, 0.2, 0.1);
  StabilityWorkspace ws(32, 8);
  StabilitySettings settings;
  settings.friction_model = model;
  ContainmentSettings rule;
  rule.friction_model = model;
  ImplicationCounts counts;
  int rejected_subsets = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    RandomPair pair = random_contained_pair(rng, faces);
    // Under the rule a subset region is not contained ...
    if (!is_contained(pair.a, pair.b, rule)) ++rejected_subsets;
    // ... an equal one is: give a the regions of b's contacts on the same faces.
    for (EnvironmentContact& ea : pair.a.environment)
      for (const EnvironmentContact& eb : pair.b.environment)
        if (eb.object_face == ea.object_face) ea.region_face_m = eb.region_face_m;
    ASSERT_TRUE(is_contained(pair.a, pair.b, rule)) << "trial " << trial;
    ASSERT_TRUE(implication_holds(rng, pair, faces, settings, ws, counts)) << "trial " << trial;
  }
  EXPECT_GE(counts.a_stable, 200);
  EXPECT_GE(counts.b_only, 50);
  EXPECT_GE(rejected_subsets, 1000);
  EXPECT_LE(counts.failures, counts.pairs / 100);
}

TEST(ContainmentPatchFriction, PropertyEqualRegionPairsKeepStability) {
  expect_equal_region_pairs_keep_stability(FrictionModel::patch);
}

TEST(ContainmentTwistFriction, PropertyEqualRegionPairsKeepStability) {
  expect_equal_region_pairs_keep_stability(FrictionModel::twist);
}

// The graph under the rule equals the pairwise rule on every pair (and is sparser than Def. 1).
TEST(ContainmentPatchFriction, GraphAgreesWithThePairwiseRule) {
  Rng rng(11);
  std::vector<RobotContact> robots;
  for (int k = 0; k < 3; ++k) robots.push_back(random_robot_contact(rng, k % 2 ? Arm::right : Arm::left, k));
  std::vector<ContactProfile> profiles;
  for (int i = 0; i < 200; ++i) {
    ContactProfile p;
    const int n_env = rng.integer(1, 2);
    for (int k = 0; k < n_env; ++k) {
      EnvironmentContact e;
      e.object_face = rng.integer(4, 5);
      const double lo = -0.1 + 0.02 * rng.integer(0, 3), hi = 0.1 - 0.02 * rng.integer(0, 3);
      e.region_face_m = {{lo, -0.1}, {hi, -0.1}, {hi, 0.1}, {lo, 0.1}};
      e.mu = 0.5;
      e.material = "m";
      p.environment.push_back(e);
    }
    for (const RobotContact& r : robots)
      if (rng.chance(0.3)) p.robot.push_back(r);
    profiles.push_back(p);
  }
  const ContainmentGraph patch = ContainmentGraph::build(profiles, patch_containment());
  const ContainmentGraph corner = ContainmentGraph::build(profiles, paper_containment());
  for (int a = 0; a < patch.size(); ++a)
    for (int b = 0; b < patch.size(); ++b)
      ASSERT_EQ(patch.contains(b, a), is_contained(profiles[static_cast<std::size_t>(a)],
                                                   profiles[static_cast<std::size_t>(b)],
                                                   patch_containment()))
          << "a " << a << " b " << b;
  EXPECT_GT(patch.count_relations(), 100);
  EXPECT_LT(patch.count_relations(), corner.count_relations());
}

}  // namespace
}  // namespace holdfast
