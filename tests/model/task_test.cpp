#include "holdfast/model/task.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

#include <gtest/gtest.h>

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;

ObjectModel board(const Pose& T_object_box = Pose::Identity()) {
  PlacedShape placed;
  placed.name = "board";
  placed.shape = BoxShape{Eigen::Vector3d(0.6, 0.4, 0.01)};
  placed.T_parent_shape = T_object_box;
  return ObjectModel::from_mass("board", {placed}, 0.3, {"foam", 0.5});
}

OperationTemplate cut_template() {
  OperationTemplate tmpl;
  tmpl.kind = OperationKind::cut;
  tmpl.label = "cut";
  tmpl.wrench_tool.force_N = {36.0, 0.0, 27.0};
  tmpl.tool_length_m = 0.03;
  tmpl.tool_radius_m = 0.001;
  return tmpl;
}

// Face coordinates of a point on `face`.
Eigen::Vector2d uv_of(const BoxFace& face, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - face.centre_m;
  return {d.dot(face.axis_u), d.dot(face.axis_v)};
}

void expect_tool_frame(const Operation& op, const BoxFace& face, const Eigen::Vector2d& tangent_uv,
                       double tangent_tolerance = 1e-9) {
  const Eigen::Matrix3d R = op.T_object_tool.linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((R.col(2) + face.normal).norm(), 0.0, 1e-12) << "z must point into the face";
  const Eigen::Vector3d x_expected =
      (tangent_uv.x() * face.axis_u + tangent_uv.y() * face.axis_v).normalized();
  EXPECT_NEAR((R.col(0) - x_expected).norm(), 0.0, tangent_tolerance) << "x must follow the path";
  EXPECT_NEAR((op.T_object_tool.translation() - face.centre_m).dot(face.normal), 0.0, 1e-12)
      << "origin must be on the face";
}

TEST(OperationKind, NamesRoundTrip) {
  for (OperationKind kind :
       {OperationKind::drill, OperationKind::cut, OperationKind::insert, OperationKind::custom}) {
    EXPECT_EQ(operation_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_FALSE(operation_kind_from_string("drilling").has_value());
}

TEST(Generators, RectangleCutsAreEvenlySpacedAndFollowTheSides) {
  const ObjectModel object = board();
  const BoxFace& top = object.face(0, BoxSide::pos_z);
  const FacePath path = rectangle_path({0.05, 0.02}, {0.3, 0.2});
  EXPECT_NEAR(path.length_m(), 1.0, 1e-12);
  const std::vector<Operation> ops = cuts_along_path(top, path, 20, cut_template());
  ASSERT_EQ(ops.size(), 20u);
  // Perimeter 1.0 m, 20 pieces of 0.05 m, one cut at each piece's midpoint: s = 0.025 + 0.05 k.
  // Unrolled: bottom side (+u) s in [0, 0.3), right (+v) [0.3, 0.5), top (-u) [0.5, 0.8),
  // left (-v) [0.8, 1.0).
  for (int k = 0; k < 20; ++k) {
    SCOPED_TRACE(k);
    const double s = 0.025 + 0.05 * k;
    Eigen::Vector2d expected;
    Eigen::Vector2d tangent;
    if (s < 0.3) {
      expected = {-0.15 + s, -0.1};
      tangent = {1, 0};
    } else if (s < 0.5) {
      expected = {0.15, -0.1 + (s - 0.3)};
      tangent = {0, 1};
    } else if (s < 0.8) {
      expected = {0.15 - (s - 0.5), 0.1};
      tangent = {-1, 0};
    } else {
      expected = {-0.15, 0.1 - (s - 0.8)};
      tangent = {0, -1};
    }
    expected += Eigen::Vector2d(0.05, 0.02);
    EXPECT_NEAR((uv_of(top, ops[k].T_object_tool.translation()) - expected).norm(), 0.0, 1e-12);
    expect_tool_frame(ops[k], top, tangent);
    EXPECT_EQ(ops[k].label, "cut " + std::to_string(k + 1));
    EXPECT_EQ(ops[k].kind, OperationKind::cut);
    EXPECT_EQ(ops[k].wrench_tool.force_N, Eigen::Vector3d(36, 0, 27));
    EXPECT_DOUBLE_EQ(ops[k].tool_length_m, 0.03);
  }
}

TEST(Generators, ACutOnARectangleCornerTakesTheNextSidesDirection) {
  const ObjectModel object = board();
  const BoxFace& top = object.face(0, BoxSide::pos_z);
  // 0.5 x 0.25: perimeter 1.5, 3 cuts at s = 0.25, 0.75, 1.25 (exact in binary); the last two
  // fall exactly on corners (0.25, 0.125) and (-0.25, 0.125).
  const std::vector<Operation> ops =
      cuts_along_path(top, rectangle_path({0, 0}, {0.5, 0.25}), 3, cut_template());
  ASSERT_EQ(ops.size(), 3u);
  EXPECT_NEAR((uv_of(top, ops[1].T_object_tool.translation()) - Eigen::Vector2d(0.25, 0.125)).norm(),
              0.0, 1e-15);
  expect_tool_frame(ops[1], top, {-1, 0});
  EXPECT_NEAR((uv_of(top, ops[2].T_object_tool.translation()) - Eigen::Vector2d(-0.25, 0.125)).norm(),
              0.0, 1e-15);
  expect_tool_frame(ops[2], top, {0, -1});
}

TEST(Generators, PolylineCutsOnARotatedSideFace) {
  // The board stands on its edge in the object frame; cut its -y side along a bent line.
  const ObjectModel object = board(pose_from_xyz_rpy({0.0, 0.0, 0.2}, {kPi / 2, 0.0, 0.3}));
  const BoxFace& face = object.face(0, BoxSide::pos_z);
  const FacePath path = polyline_path({{-0.2, -0.1}, {0.1, -0.1}, {0.1, 0.1}}, false);
  EXPECT_NEAR(path.length_m(), 0.5, 1e-12);
  const std::vector<Operation> ops = cuts_along_path(face, path, 5, cut_template());
  ASSERT_EQ(ops.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const double s = 0.05 + 0.1 * k;
    const Eigen::Vector2d expected =
        s < 0.3 ? Eigen::Vector2d(-0.2 + s, -0.1) : Eigen::Vector2d(0.1, -0.1 + (s - 0.3));
    EXPECT_NEAR((uv_of(face, ops[k].T_object_tool.translation()) - expected).norm(), 0.0, 1e-12);
    expect_tool_frame(ops[k], face, s < 0.3 ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
  }
}

TEST(Generators, SineCutsAreEvenlySpacedByArcLength) {
  const ObjectModel object = board();
  const BoxFace& top = object.face(0, BoxSide::pos_z);
  const Eigen::Vector2d a(-0.25, -0.05);
  const Eigen::Vector2d b(0.25, 0.05);
  const double amplitude = 0.04;
  const double periods = 2.0;
  const std::vector<Operation> ops =
      cuts_along_path(top, sine_path(a, b, amplitude, periods), 20, cut_template());
  ASSERT_EQ(ops.size(), 20u);

  // Independent reference: the exact curve, its arc length by fine trapezoids.
  const Eigen::Vector2d d = b - a;
  const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()).normalized();
  const double w = 2 * kPi * periods;
  const auto point = [&](double t) -> Eigen::Vector2d {
    return a + t * d + amplitude * std::sin(w * t) * n;
  };
  const auto velocity = [&](double t) -> Eigen::Vector2d {
    return d + amplitude * w * std::cos(w * t) * n;
  };
  const int steps = 200000;
  std::vector<double> s_of(steps + 1, 0.0);
  for (int i = 1; i <= steps; ++i) {
    const double t0 = double(i - 1) / steps;
    const double t1 = double(i) / steps;
    s_of[i] = s_of[i - 1] + 0.5 * (velocity(t0).norm() + velocity(t1).norm()) * (t1 - t0);
  }
  const double length = s_of[steps];
  for (int k = 0; k < 20; ++k) {
    SCOPED_TRACE(k);
    const double target = (k + 0.5) * length / 20;
    int i = 0;
    while (s_of[i + 1] < target) ++i;
    const double t = (i + (target - s_of[i]) / (s_of[i + 1] - s_of[i])) / steps;
    EXPECT_NEAR((uv_of(top, ops[k].T_object_tool.translation()) - point(t)).norm(), 0.0, 2e-5);
    // The sampled curve's interpolated tangent is within about 2e-5 rad of the exact one.
    expect_tool_frame(ops[k], top, velocity(t).normalized(), 1e-4);
  }
  // Neighbouring cuts are about L/20 apart (chord <= arc).
  for (int k = 1; k < 20; ++k) {
    const double chord =
        (ops[k].T_object_tool.translation() - ops[k - 1].T_object_tool.translation()).norm();
    EXPECT_LE(chord, length / 20 + 1e-9);
    EXPECT_GT(chord, 0.9 * length / 20);
  }
}

TEST(Generators, PointOperationsPointAlongTheInwardNormal) {
  const ObjectModel object = board(pose_from_xyz_rpy({0.1, 0, 0}, {0.2, 0.1, -0.4}));
  OperationTemplate drill;
  drill.kind = OperationKind::drill;
  drill.label = "hole";
  drill.wrench_tool.force_N = {0, 0, 20};
  drill.wrench_tool.torque_Nm = {0, 0, 0.2};
  for (BoxSide side : {BoxSide::pos_z, BoxSide::neg_z, BoxSide::pos_x, BoxSide::neg_y}) {
    const BoxFace& face = object.face(0, side);
    const Operation op = operation_at_point(face, {0.001, -0.002}, drill, 0.3);
    EXPECT_EQ(op.label, "hole");
    EXPECT_EQ(op.kind, OperationKind::drill);
    expect_tool_frame(op, face, {std::cos(0.3), std::sin(0.3)});
    EXPECT_NEAR((uv_of(face, op.T_object_tool.translation()) - Eigen::Vector2d(0.001, -0.002)).norm(),
                0.0, 1e-15);
    // The drill's 20 N along tool +z pushes the object into the face: along -normal.
    const Wrench w_object = transform_wrench(op.T_object_tool, op.wrench_tool);
    EXPECT_NEAR((w_object.force_N + 20.0 * face.normal).norm(), 0.0, 1e-12);
  }
}

TEST(Generators, RejectBadArguments) {
  const ObjectModel object = board();
  const BoxFace& top = object.face(0, BoxSide::pos_z);
  EXPECT_THROW(polyline_path({{0, 0}}, false), std::invalid_argument);
  EXPECT_THROW(polyline_path({{0, 0}, {0, 0}}, false), std::invalid_argument);
  EXPECT_THROW(rectangle_path({0, 0}, {0.1, 0.0}), std::invalid_argument);
  EXPECT_THROW(sine_path({0, 0}, {0, 0}, 0.1, 1), std::invalid_argument);
  EXPECT_THROW(cuts_along_path(top, rectangle_path({0, 0}, {0.1, 0.1}), 0, cut_template()),
               std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
