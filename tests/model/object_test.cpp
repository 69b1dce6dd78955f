#include "holdfast/model/object.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;

PlacedShape box(const Eigen::Vector3d& size_m, const Pose& T = Pose::Identity(),
                const std::string& name = "b") {
  PlacedShape placed;
  placed.name = name;
  placed.shape = BoxShape{size_m};
  placed.T_parent_shape = T;
  return placed;
}

TEST(ObjectModel, SingleBoxMassPropertiesMatchTheClosedForm) {
  const Eigen::Vector3d s(0.4, 0.2, 0.01);
  const ObjectModel object =
      ObjectModel::from_mass("board", {box(s, pose_from_xyz_rpy({0.1, -0.2, 0.3}, {0, 0, 0}))},
                             2.0, {"foam", 0.5});
  EXPECT_DOUBLE_EQ(object.mass_kg(), 2.0);
  EXPECT_NEAR((object.com_object_m() - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 0.0, 1e-15);
  const Eigen::Matrix3d& I = object.inertia_com_object_kgm2();
  EXPECT_NEAR(I(0, 0), 2.0 / 12.0 * (0.2 * 0.2 + 0.01 * 0.01), 1e-15);
  EXPECT_NEAR(I(1, 1), 2.0 / 12.0 * (0.4 * 0.4 + 0.01 * 0.01), 1e-15);
  EXPECT_NEAR(I(2, 2), 2.0 / 12.0 * (0.4 * 0.4 + 0.2 * 0.2), 1e-15);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(object.volume_m3(), 0.4 * 0.2 * 0.01, 1e-15);
  EXPECT_EQ(object.material().name, "foam");
  EXPECT_DOUBLE_EQ(object.material().mu, 0.5);
}

TEST(ObjectModel, TwoTouchingHalvesEqualOneBox) {
  // Parallel-axis theorem: two 0.2 m halves side by side are one 0.4 m box.
  const double density = 150.0;
  const ObjectModel halves = ObjectModel::from_density(
      "halves",
      {box({0.2, 0.2, 0.05}, pose_from_xyz_rpy({-0.1, 0, 0}, {0, 0, 0}), "a"),
       box({0.2, 0.2, 0.05}, pose_from_xyz_rpy({0.1, 0, 0}, {0, 0, 0}), "b")},
      density, {"pine", 0.4});
  const ObjectModel whole =
      ObjectModel::from_density("whole", {box({0.4, 0.2, 0.05})}, density, {"pine", 0.4});
  EXPECT_NEAR(halves.mass_kg(), density * 0.4 * 0.2 * 0.05, 1e-12);
  EXPECT_NEAR(halves.mass_kg(), whole.mass_kg(), 1e-12);
  EXPECT_NEAR(halves.com_object_m().norm(), 0.0, 1e-15);
  EXPECT_NEAR((halves.inertia_com_object_kgm2() - whole.inertia_com_object_kgm2()).norm(), 0.0,
              1e-14);
  EXPECT_EQ(halves.faces().size(), 12u);
  EXPECT_EQ(halves.box_index("b"), 1u);
  EXPECT_EQ(halves.box_index("c"), 2u);
}

TEST(ObjectModel, RotatedBoxInertiaIsRotatedAndOffCentreComIsWeighted) {
  const ObjectModel turned = ObjectModel::from_mass(
      "t", {box({0.4, 0.2, 0.1}, pose_from_xyz_rpy({0, 0, 0}, {0, 0, kPi / 2}))}, 1.0, {"m", 0});
  const Eigen::Matrix3d& I = turned.inertia_com_object_kgm2();
  EXPECT_NEAR(I(0, 0), 1.0 / 12.0 * (0.4 * 0.4 + 0.1 * 0.1), 1e-14);  // x now spans 0.2 m
  EXPECT_NEAR(I(1, 1), 1.0 / 12.0 * (0.2 * 0.2 + 0.1 * 0.1), 1e-14);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-14);

  // A 1 kg and a 3 kg cube (same density, volumes 1:3 by length) on the x axis.
  const ObjectModel pair = ObjectModel::from_density(
      "p",
      {box({0.1, 0.1, 0.1}, pose_from_xyz_rpy({0, 0, 0}, {0, 0, 0}), "small"),
       box({0.3, 0.1, 0.1}, pose_from_xyz_rpy({1.0, 0, 0}, {0, 0, 0}), "large")},
      1000.0, {"m", 0.2});
  EXPECT_NEAR(pair.mass_kg(), 4.0, 1e-12);
  EXPECT_NEAR(pair.com_object_m().x(), 0.75, 1e-12);
  // Iyy = sum of own + m d^2: 1*(0.01+0.01)/12 + 1*0.75^2 + 3*(0.09+0.01)/12 + 3*0.25^2.
  const double iyy = 0.02 / 12 + 0.5625 + 0.3 / 12 + 3 * 0.0625;
  EXPECT_NEAR(pair.inertia_com_object_kgm2()(1, 1), iyy, 1e-12);
  EXPECT_NEAR(pair.bounds_object_m().min().x(), -0.05, 1e-15);
  EXPECT_NEAR(pair.bounds_object_m().max().x(), 1.15, 1e-15);
}

TEST(ObjectModel, FacesOfABoxHaveOutwardNormalsAndRightHandedAxes) {
  const Pose T = pose_from_xyz_rpy({0.1, 0.2, 0.3}, {0.3, -0.2, 0.7});
  const Eigen::Vector3d size(0.4, 0.2, 0.06);
  const ObjectModel object = ObjectModel::from_mass("o", {box(size, T)}, 1.0, {"m", 0.1});
  ASSERT_EQ(object.faces().size(), 6u);
  for (const BoxFace& face : object.faces()) {
    SCOPED_TRACE(std::string(to_string(face.side)));
    const Eigen::Vector3d out = face.centre_m - T.translation();
    EXPECT_GT(out.dot(face.normal), 0.0);
    EXPECT_NEAR(face.axis_u.cross(face.axis_v).dot(face.normal), 1.0, 1e-12);
    const Pose Tf = face.T_parent_face();
    EXPECT_NEAR((Tf.linear().transpose() * Tf.linear() - Eigen::Matrix3d::Identity()).norm(), 0,
                1e-12);
    // The face's corners lie on the box's surface: in the box frame, |coord| = half size.
    for (double su : {-1.0, 1.0}) {
      for (double sv : {-1.0, 1.0}) {
        const Eigen::Vector3d corner_box =
            T.inverse() * face.point_m({su * face.half_extents_m.x(), sv * face.half_extents_m.y()});
        EXPECT_NEAR((corner_box.cwiseAbs() - 0.5 * size).norm(), 0.0, 1e-12);
      }
    }
  }
  const BoxFace& top = object.face(0, BoxSide::pos_z);
  EXPECT_NEAR(top.half_extents_m.x(), 0.2, 1e-15);
  EXPECT_NEAR(top.half_extents_m.y(), 0.1, 1e-15);
  EXPECT_NEAR((top.normal - T.linear().col(2)).norm(), 0.0, 1e-15);
  const BoxFace& side = object.face(0, BoxSide::neg_x);
  EXPECT_NEAR(side.half_extents_m.x(), 0.1, 1e-15);   // along -y of the box
  EXPECT_NEAR(side.half_extents_m.y(), 0.03, 1e-15);  // along +z of the box
  EXPECT_TRUE(side.contains({0.1, -0.03}));
  EXPECT_FALSE(side.contains({0.1001, 0.0}));
  EXPECT_THROW((void)object.face(1, BoxSide::pos_z), std::out_of_range);
}

TEST(ObjectModel, SideNamesRoundTrip) {
  for (BoxSide side : {BoxSide::pos_x, BoxSide::neg_x, BoxSide::pos_y, BoxSide::neg_y,
                       BoxSide::pos_z, BoxSide::neg_z}) {
    BoxSide back = BoxSide::pos_x;
    ASSERT_TRUE(box_side_from_string(to_string(side), back));
    EXPECT_EQ(back, side);
  }
  BoxSide unchanged = BoxSide::neg_y;
  EXPECT_FALSE(box_side_from_string("z", unchanged));
  EXPECT_EQ(unchanged, BoxSide::neg_y);
}

TEST(ObjectModel, RejectsProgrammingErrors) {
  EXPECT_THROW(ObjectModel::from_mass("o", {}, 1.0, {"m", 0.1}), std::invalid_argument);
  EXPECT_THROW(ObjectModel::from_mass("o", {box({0.1, 0.0, 0.1})}, 1.0, {"m", 0.1}),
               std::invalid_argument);
  EXPECT_THROW(ObjectModel::from_mass("o", {box({0.1, 0.1, 0.1})}, -1.0, {"m", 0.1}),
               std::invalid_argument);
  EXPECT_THROW(ObjectModel::from_density("o", {box({0.1, 0.1, 0.1})}, 10.0, {"m", -0.1}),
               std::invalid_argument);
  PlacedShape sphere;
  sphere.shape = SphereShape{0.1};
  EXPECT_THROW(ObjectModel::from_mass("o", {sphere}, 1.0, {"m", 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
