// plan_slide_path (plan/src/slide_path.cpp): the object's path for a slide on its support plane,
// RRTConnect in (u, v, yaw) with the caller's validity test. Straight path on a free plane, a
// detour around a wall (every pose and every 1 cm of every segment valid), determinism for a
// seed, the deterministic check budget, unreachable start/goal, bad goals and bad settings.

#include "holdfast/plan/slide_path.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace holdfast {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

Pose pose_at(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Eigen::Matrix3d turn(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, kUp).toRotationMatrix();
}

// A wall across the straight line from x = 0.5 to x = 0.8 at y = 0: the band x in [0.6, 0.7],
// |y| < 0.2 is occupied (the object is taken as its reference point).
bool outside_wall(const Pose& T) {
  const Eigen::Vector3d p = T.translation();
  return !(p.x() >= 0.6 && p.x() <= 0.7 && std::abs(p.y()) < 0.2);
}

// Pose between a and b at fraction t: translation linear, rotation slerp.
Pose interpolate(const Pose& a, const Pose& b, double t) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  return pose_at((1.0 - t) * a.translation() + t * b.translation(),
                 qa.slerp(t, qb).toRotationMatrix());
}

// The turn of T relative to T_start about up, in radians.
double yaw_between(const Pose& T_start, const Pose& T) {
  const Eigen::AngleAxisd aa(T.linear() * T_start.linear().transpose());
  return aa.angle() * (aa.axis().dot(kUp) >= 0.0 ? 1.0 : -1.0);
}

struct WallCase {
  Pose start = pose_at({0.5, 0.0, 0.1}, Eigen::Matrix3d::Identity());
  Pose goal = pose_at({0.8, 0.0, 0.1}, turn(0.4));
};

TEST(SlidePath, FreePlaneGivesTheStraightTwoPosePath) {
  // A tilted object (its orientation w.r.t. gravity is kept), moved by (0.3, 0.2) and turned
  // 0.5 rad about up: the straight edge is valid, so the path is start and goal exactly.
  const Eigen::Matrix3d R_start = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Pose start = pose_at({0.4, -0.1, 0.25}, R_start);
  const Pose goal = pose_at({0.7, 0.1, 0.25}, turn(0.5) * R_start);
  long calls = 0;
  const SlidePathResult r = plan_slide_path(start, goal, Eigen::Vector3d(0.0, 0.0, 3.0),
                                            [&calls](const Pose&) { ++calls; return true; });
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(r.message.empty()) << r.message;
  ASSERT_EQ(r.poses.size(), 2u);
  EXPECT_TRUE(r.poses[0].matrix() == start.matrix());
  EXPECT_TRUE(r.poses[1].matrix() == goal.matrix());
  // Length in the scaled space: sqrt(0.3^2 + 0.2^2 + (0.2 m/rad * 0.5 rad)^2) = sqrt(0.14).
  EXPECT_NEAR(r.length_m, std::sqrt(0.14), 1e-9);
  // The straight edge was checked at 1 cm steps: at least 0.374 / 0.01 pose tests.
  EXPECT_GE(calls, 37);
}

TEST(SlidePath, GoesAroundAWallWithEveryPoseAndEveryCentimetreValid) {
  const WallCase c;
  SlidePathSettings settings;
  settings.seed = 11;
  long calls = 0;
  const auto valid = [&calls](const Pose& T) {
    ++calls;
    return outside_wall(T);
  };
  const SlidePathResult r = plan_slide_path(c.start, c.goal, kUp, valid, settings);
  ASSERT_TRUE(r.found) << r.message;
  ASSERT_GE(r.poses.size(), 3u);  // not the straight line: it crosses the wall
  EXPECT_TRUE(r.poses.front().matrix() == c.start.matrix());
  EXPECT_TRUE(r.poses.back().matrix() == c.goal.matrix());
  double max_abs_y = 0.0, length_scaled = 0.0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const Pose& T = r.poses[i];
    EXPECT_TRUE(outside_wall(T)) << "pose " << i << " at " << T.translation().transpose();
    // On the support plane: same height, same orientation up to a turn about up.
    EXPECT_NEAR(T.translation().z(), 0.1, 1e-9) << i;
    EXPECT_LT((T.linear() * c.start.linear().transpose() * kUp - kUp).norm(), 1e-9) << i;
    max_abs_y = std::max(max_abs_y, std::abs(T.translation().y()));
    if (i == 0) continue;
    const Pose& A = r.poses[i - 1];
    const double d_m = (T.translation() - A.translation()).norm();
    const double d_yaw = std::abs(yaw_between(A, T));
    length_scaled += std::sqrt(d_m * d_m + std::pow(0.2 * d_yaw, 2));
    const int steps = std::max(1, static_cast<int>(std::ceil(std::max(d_m, 0.2 * d_yaw) / 0.01)));
    for (int s = 1; s < steps; ++s) {
      const Pose P = interpolate(A, T, static_cast<double>(s) / steps);
      EXPECT_TRUE(outside_wall(P)) << "segment " << i << " step " << s << " at "
                                   << P.translation().transpose();
    }
  }
  // The detour passes beside the wall's end (|y| >= 0.2): at least 2 x hypot(0.1, 0.2) + 0.1 =
  // 0.547 m long (the straight line would be 0.31 in the scaled space).
  EXPECT_GE(max_abs_y, 0.2);
  EXPECT_GT(length_scaled, 0.547);
  EXPECT_NEAR(r.length_m, length_scaled, 1e-6);
  EXPECT_GT(calls, 0);
}

// A 0.30 m bar (along its local x) must pass a slot: the wall x in [0.6, 0.7] is open only
// for |y| < 0.08. It starts and ends across the slot (local x along world y), so it has to turn
// by about 90 degrees about up to pass, and back: the yaw of every pose is used.
bool bar_clear(const Pose& T) {
  const Eigen::Vector3d axis = T.linear().col(0);
  for (int i = -15; i <= 15; ++i) {
    const Eigen::Vector3d p = T.translation() + 0.01 * i * axis;
    if (p.x() >= 0.6 && p.x() <= 0.7 && std::abs(p.y()) >= 0.08) return false;
  }
  return true;
}

TEST(SlidePath, ABarTurnsToPassASlot) {
  const Pose start = pose_at({0.4, 0.0, 0.1}, turn(M_PI / 2.0));
  const Pose goal = pose_at({0.9, 0.0, 0.1}, turn(M_PI / 2.0));
  ASSERT_TRUE(bar_clear(start) && bar_clear(goal));
  ASSERT_FALSE(bar_clear(interpolate(start, goal, 0.5)));  // no straight slide
  SlidePathSettings settings;
  settings.max_checks = 20000;
  settings.seed = 3;
  const SlidePathResult r = plan_slide_path(start, goal, kUp, bar_clear, settings);
  ASSERT_TRUE(r.found) << r.message;
  ASSERT_GE(r.poses.size(), 3u);
  double max_turn = 0.0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    EXPECT_TRUE(bar_clear(r.poses[i])) << i;
    EXPECT_NEAR(r.poses[i].translation().z(), 0.1, 1e-9) << i;
    max_turn = std::max(max_turn, std::abs(yaw_between(start, r.poses[i])));
    if (i == 0) continue;
    const Pose& A = r.poses[i - 1];
    const Pose& B = r.poses[i];
    const double d_m = (B.translation() - A.translation()).norm();
    const double d_yaw = std::abs(yaw_between(A, B));
    // 1 cm steps of the centre and of the bar's ends (0.15 m from it; 0.2 m per rad counted).
    const int steps = std::max(1, static_cast<int>(std::ceil(std::max(d_m, 0.2 * d_yaw) / 0.01)));
    for (int k = 1; k < steps; ++k)
      EXPECT_TRUE(bar_clear(interpolate(A, B, static_cast<double>(k) / steps)))
          << "segment " << i << " step " << k;
  }
  // When its centre is mid-slot (x = 0.65) the bar's part inside the wall spans 0.05 tan(phi)
  // either side in y (phi: its angle to x), which must be < 0.08: phi < 58 degrees, so the
  // turn from the start (bar along y) is more than 32 degrees (within the search's +-90).
  EXPECT_GT(max_turn, M_PI / 2.0 - std::atan(0.08 / 0.05)) << max_turn;
  EXPECT_LE(max_turn, M_PI / 2.0 + 1e-9);
}

TEST(SlidePath, SameSeedSamePosesAndSeedsMatter) {
  const WallCase c;
  SlidePathSettings settings;
  settings.seed = 5;
  const SlidePathResult a = plan_slide_path(c.start, c.goal, kUp, outside_wall, settings);
  // Another run in between must not change the next one (own generators, no global seed).
  SlidePathSettings other = settings;
  other.seed = 99;
  const SlidePathResult b = plan_slide_path(c.start, c.goal, kUp, outside_wall, other);
  const SlidePathResult a2 = plan_slide_path(c.start, c.goal, kUp, outside_wall, settings);
  ASSERT_TRUE(a.found && b.found && a2.found) << a.message << b.message << a2.message;
  ASSERT_EQ(a.poses.size(), a2.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i)
    EXPECT_TRUE(a.poses[i].matrix() == a2.poses[i].matrix()) << i;
  EXPECT_EQ(a.length_m, a2.length_m);
  bool differs = a.poses.size() != b.poses.size();
  for (std::size_t i = 0; !differs && i < a.poses.size(); ++i)
    differs = !a.poses[i].isApprox(b.poses[i], 1e-12);
  EXPECT_TRUE(differs) << "seeds 5 and 99 gave the same path";
}

TEST(SlidePath, CheckBudgetStopsTheSearch) {
  const WallCase c;
  SlidePathSettings settings;
  settings.max_checks = 5;
  const SlidePathResult r = plan_slide_path(c.start, c.goal, kUp, outside_wall, settings);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_NE(r.message.find("5 pose checks"), std::string::npos) << r.message;
}

TEST(SlidePath, InvalidStartOrGoalIsAResultWithAMessage) {
  const WallCase c;
  const Pose in_wall = pose_at({0.65, 0.0, 0.1}, Eigen::Matrix3d::Identity());
  SlidePathResult r = plan_slide_path(in_wall, c.goal, kUp, outside_wall);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_NE(r.message.find("start"), std::string::npos) << r.message;
  r = plan_slide_path(c.start, in_wall, kUp, outside_wall);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_NE(r.message.find("goal"), std::string::npos) << r.message;
}

TEST(SlidePath, GoalOffThePlaneThrows) {
  const WallCase c;
  const auto all = [](const Pose&) { return true; };
  Pose higher = c.goal;
  higher.translation().z() += 0.01;  // 1 cm above the start's plane
  EXPECT_THROW((void)plan_slide_path(c.start, higher, kUp, all), std::invalid_argument);
  Pose tilted = c.goal;
  tilted.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix() * c.goal.linear();
  EXPECT_THROW((void)plan_slide_path(c.start, tilted, kUp, all), std::invalid_argument);
  // The same goal is on the plane of a start whose up is x: no, the height along x differs.
  EXPECT_THROW((void)plan_slide_path(c.start, c.goal, Eigen::Vector3d::UnitX(), all),
               std::invalid_argument);
  EXPECT_THROW((void)plan_slide_path(c.start, c.goal, Eigen::Vector3d::Zero(), all),
               std::invalid_argument);
}

TEST(SlidePath, BadSettingsThrowNamingTheField) {
  const WallCase c;
  const auto all = [](const Pose&) { return true; };
  struct Bad {
    const char* field;
    void (*set)(SlidePathSettings&);
    const char* value;
  };
  const Bad bad[] = {
      {"max_checks", [](SlidePathSettings& s) { s.max_checks = 0; }, "0"},
      {"planning_time_s", [](SlidePathSettings& s) { s.planning_time_s = 0.0; }, "0"},
      {"bounds_margin_m", [](SlidePathSettings& s) { s.bounds_margin_m = -0.1; }, "-0.1"},
      {"yaw_weight_m_per_rad", [](SlidePathSettings& s) { s.yaw_weight_m_per_rad = 0.0; }, "0"},
      {"range_m", [](SlidePathSettings& s) { s.range_m = -1.0; }, "-1"},
      {"check_step_m", [](SlidePathSettings& s) { s.check_step_m = 0.0; }, "0"},
      {"simplify_rounds", [](SlidePathSettings& s) { s.simplify_rounds = -1; }, "-1"},
      {"planning_time_s", [](SlidePathSettings& s) { s.planning_time_s = std::nan(""); }, "nan"},
  };
  for (const Bad& b : bad) {
    SlidePathSettings s;
    b.set(s);
    try {
      (void)plan_slide_path(c.start, c.goal, kUp, all, s);
      ADD_FAILURE() << b.field << ": expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("SlidePathSettings.") + b.field), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("got ") + b.value), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace holdfast
