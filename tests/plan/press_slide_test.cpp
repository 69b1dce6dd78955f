// press_slide.hpp: what one press can slide, and the load of presses dragging an object over
// flat supports, against hand-computed cases.

#include "holdfast/plan/press_slide.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose at_xy_yaw(double x_m, double y_m, double yaw_rad) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(PressOffLine, AngleBetweenTheDragAndThePress) {
  const Eigen::Vector3d com(0.0, 0.0, 0.0);
  const Pose start = at_xy_yaw(0.0, 0.0, 0.0);
  const Pose ahead = at_xy_yaw(0.1, 0.0, 0.0);  // the centre of mass moves along +x
  EXPECT_NEAR(press_off_line_rad(start, ahead, {0.2, 0.0, 0.01}, com), 0.0, 1e-12);  // a pull
  EXPECT_NEAR(press_off_line_rad(start, ahead, {-0.2, 0.0, 0.01}, com), kPi, 1e-12);  // a push
  EXPECT_NEAR(press_off_line_rad(start, ahead, {0.0, 0.2, 0.01}, com), 0.5 * kPi, 1e-12);
  // Right above the centre of mass: no moment; no translation: not judged (NaN).
  EXPECT_EQ(press_off_line_rad(start, ahead, {0.0005, 0.0, 0.01}, com), 0.0);
  EXPECT_TRUE(std::isnan(press_off_line_rad(start, at_xy_yaw(0.0, 0.0, 0.3), {0.2, 0.0, 0.01}, com)));
  // The press point is taken where the object starts (here turned by 90 degrees).
  EXPECT_NEAR(press_off_line_rad(at_xy_yaw(0.0, 0.0, 0.5 * kPi), at_xy_yaw(0.0, 0.1, 0.5 * kPi),
                                 {0.2, 0.0, 0.01}, com),
              0.0, 1e-12);
}

TEST(PressCanSlide, TurnsAndDragsOffTheLineAreRefused) {
  const PressSlideLimits limits;  // 1 degree, 2 degrees
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(press_can_slide(0.0, 0.0, limits));
  EXPECT_TRUE(press_can_slide(0.5 * limits.max_turn_rad, nan, limits));
  EXPECT_FALSE(press_can_slide(2.0 * limits.max_turn_rad, 0.0, limits));
  EXPECT_FALSE(press_can_slide(0.0, 2.0 * limits.max_off_line_rad, limits));
  PressSlideLimits loose;
  loose.max_turn_rad = kPi;
  loose.max_off_line_rad = kPi;
  EXPECT_TRUE(press_can_slide(0.5 * kPi, kPi, loose));
}

TEST(PressSlideLimitsTest, NegativeOrNotFiniteThrowsNamingTheField) {
  PressSlideLimits bad;
  bad.max_turn_rad = -1.0;
  try {
    validate(bad);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_turn_rad"), std::string::npos) << e.what();
  }
  bad = PressSlideLimits{};
  bad.min_translation_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate(bad), std::invalid_argument);
  EXPECT_NO_THROW(validate(PressSlideLimits{}));
}

// A 0.4 x 0.4 m board (weight 5 N at its centre, the origin) on one support under all of it
// (mu 0.4); fingertips of mu 0.5 pushing 20 N.
struct Board {
  std::vector<SupportRegion> supports{{{{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}}, 0.4}};
  double weight_N = 5.0;
  Eigen::Vector2d com_m = Eigen::Vector2d::Zero();
};

PlanarTwist translation(double vx, double vy) {
  PlanarTwist t;
  t.velocity_mps = Eigen::Vector2d(vx, vy);
  return t;
}

TEST(PressDragLoad, TwoPressesTranslatingShareTheSupportsFriction) {
  const Board b;
  // Presses symmetric about the centre: the pressure is uniform, the supports' friction is
  // 0.4 (5 + 40) = 18 N through the centre, each press carries 9 N of its 10 N: 0.9.
  const std::vector<PressPush> presses{{{0.1, 0.0}, 20.0, 0.5}, {{-0.1, 0.0}, 20.0, 0.5}};
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, presses, translation(1.0, 0.0)), 0.9, 1e-9);
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, presses, translation(0.0, -0.3)), 0.9, 1e-9);
  // Speed does not matter; no motion needs nothing.
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, presses, translation(1e-3, 0.0)), 0.9, 1e-9);
  EXPECT_EQ(press_drag_load(b.supports, b.weight_N, b.com_m, presses, translation(0.0, 0.0)), 0.0);
}

TEST(PressDragLoad, TwoPressesTurningNeedTheFrictionMoment) {
  const Board b;
  // Turning about the centre under uniform pressure p = 45 N / 0.16 m^2: the friction moment
  // is mu p times the integral of |r| over the square, 0.4^3 (sqrt 2 + asinh 1) / 6 m^3, so
  // 2.7548 N m; presses 0.2 m apart balance it with a couple of 10 N each at most: 1.377.
  const double integral_m3 = std::pow(0.4, 3) * (std::sqrt(2.0) + std::asinh(1.0)) / 6.0;
  const double moment_Nm = 0.4 * (45.0 / 0.16) * integral_m3;
  const double expected = moment_Nm / 0.2 / 10.0;
  PlanarTwist turn;
  turn.omega_radps = 1.0;
  const std::vector<PressPush> presses{{{0.1, 0.0}, 20.0, 0.5}, {{-0.1, 0.0}, 20.0, 0.5}};
  const double load = press_drag_load(b.supports, b.weight_N, b.com_m, presses, turn);
  EXPECT_NEAR(load, expected, 0.01 * expected) << "expected " << expected;
  // Farther apart, a larger couple: the load falls with the distance (the pressure stays uniform).
  const std::vector<PressPush> wide{{{0.2, 0.0}, 20.0, 0.5}, {{-0.2, 0.0}, 20.0, 0.5}};
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, wide, turn), 0.5 * load, 1e-6 * load);
  // Turning the other way needs as much.
  turn.omega_radps = -2.0;
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, presses, turn), load, 1e-9 * load);
}

TEST(PressDragLoad, OnePressDragsOnlyAlongTheLineThroughTheCentreOfPressure) {
  const Board b;
  // Weight 5 N at the centre, 20 N at (0.05, 0): the pressure's centre is at (0.04, 0) (the
  // pressure stays positive everywhere), the friction of a translation acts on the line y = 0:
  // 0.4 * 25 = 10 N, all of the press's 10 N.
  const std::vector<PressPush> one{{{0.05, 0.0}, 20.0, 0.5}};
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, one, translation(1.0, 0.0)), 1.0, 1e-9);
  EXPECT_NEAR(press_drag_load(b.supports, b.weight_N, b.com_m, one, translation(-1.0, 0.0)), 1.0, 1e-9);
  // Across that line the friction has a moment about the press: it cannot.
  EXPECT_TRUE(std::isinf(press_drag_load(b.supports, b.weight_N, b.com_m, one, translation(0.0, 1.0))));
  PlanarTwist turn;
  turn.omega_radps = 1.0;
  EXPECT_TRUE(std::isinf(press_drag_load(b.supports, b.weight_N, b.com_m, one, turn)));
}

TEST(PressDragLoad, ThePressureFollowsTheLoadOverTheSupports) {
  // Two supports, the board bridging them (x in [-0.2, -0.1] and [0.1, 0.2]); both presses over
  // the right one: it carries more, and a turn about the right press needs less than about the
  // left one (friction nearer the turning centre).
  const std::vector<SupportRegion> supports{
      {{{-0.2, -0.2}, {-0.1, -0.2}, {-0.1, 0.2}, {-0.2, 0.2}}, 0.4},
      {{{0.1, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {0.1, 0.2}}, 0.4}};
  const std::vector<PressPush> presses{{{0.15, 0.15}, 20.0, 0.5}, {{0.15, -0.15}, 20.0, 0.5}};
  PlanarTwist about_presses;
  about_presses.about_m = Eigen::Vector2d(0.15, 0.0);
  about_presses.omega_radps = 1.0;
  PlanarTwist about_far;
  about_far.about_m = Eigen::Vector2d(-0.15, 0.0);
  about_far.omega_radps = 1.0;
  const double near_load = press_drag_load(supports, 5.0, Eigen::Vector2d::Zero(), presses, about_presses);
  const double far_load = press_drag_load(supports, 5.0, Eigen::Vector2d::Zero(), presses, about_far);
  EXPECT_GT(near_load, 0.0);
  EXPECT_LT(near_load, far_load);
}

TEST(PressDragLoad, NotJudgedIsInfinite) {
  const Board b;
  const PlanarTwist t = translation(1.0, 0.0);
  EXPECT_TRUE(std::isinf(press_drag_load(b.supports, b.weight_N, b.com_m, {}, t)));
  const std::vector<PressPush> three(3, PressPush{{0.0, 0.0}, 20.0, 0.5});
  EXPECT_TRUE(std::isinf(press_drag_load(b.supports, b.weight_N, b.com_m, three, t)));
  const std::vector<PressPush> two{{{0.1, 0.0}, 20.0, 0.5}, {{-0.1, 0.0}, 20.0, 0.5}};
  EXPECT_TRUE(std::isinf(press_drag_load({}, b.weight_N, b.com_m, two, t)));
  // Both presses at one point: no couple.
  const std::vector<PressPush> same{{{0.1, 0.0}, 20.0, 0.5}, {{0.1, 0.0}, 20.0, 0.5}};
  EXPECT_TRUE(std::isinf(press_drag_load(b.supports, b.weight_N, b.com_m, same, t)));
}

// press_drag_load_between: a board lying on its whole bottom face, dragged straight by two
// presses at their limit, needs mu_s (W + 2F) / (2 mu_p F) of their friction (the translation
// case of press_drag_load); a face that is not under the board does not count, and a grasp is
// not judged.
TEST(PressDragLoadBetween, ATranslatedBoardOnItsBottomFace) {
  const ObjectModel board = ObjectModel::from_mass(
      "board", {PlacedShape{"board", BoxShape{{0.40, 0.30, 0.01}}}}, 0.25, Material{"foam", 0.5});
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  std::vector<EnvironmentContact> supports;
  for (std::size_t f = 0; f < board.faces().size(); ++f) {
    const BoxFace& face = board.faces()[f];
    if (face.normal.z() > -0.5 && face.normal.x() < 0.5) continue;  // the bottom and the +x side
    EnvironmentContact e;
    e.object_face = static_cast<int>(f);
    e.mu = 0.4;
    const Eigen::Vector2d h = face.half_extents_m;
    e.region_face_m = {{-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
    supports.push_back(e);
  }
  ASSERT_EQ(supports.size(), 2u);
  RobotContact left, right;
  for (RobotContact* c : {&left, &right}) {
    c->kind = RobotContactKind::press;
    c->max_normal_force_N = 20.0;
    c->mu = 0.5;
  }
  left.points_object = {PointContact{{0.0, 0.1, 0.005}, {0.0, 0.0, -1.0}}};
  right.points_object = {PointContact{{0.0, -0.1, 0.005}, {0.0, 0.0, -1.0}}};
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(0.6, 0.0, 0.005);
  Pose T_next = T;
  T_next.translation().x() += 0.01;
  const double W = 0.25 * 9.81;
  EXPECT_NEAR(press_drag_load_between(board, g, supports, {&left, &right}, T, T_next),
              0.4 * (W + 40.0) / (2.0 * 0.5 * 20.0), 1e-6);
  RobotContact grasp = right;
  grasp.kind = RobotContactKind::grasp;
  EXPECT_EQ(press_drag_load_between(board, g, supports, {&left, &grasp}, T, T_next), 0.0);
}

}  // namespace
}  // namespace holdfast
