#include "holdfast/model/environment.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace holdfast {
namespace {

PlacedShape box(const Eigen::Vector3d& size_m, const Pose& T) {
  PlacedShape placed;
  placed.name = "b";
  placed.shape = BoxShape{size_m};
  placed.T_parent_shape = T;
  return placed;
}

TEST(EnvironmentModel, TableOffersItsTopAndFourWallsButNotItsBottom) {
  Structure table{"table", {"wood", 0.4},
                  {box({1.0, 0.6, 0.1}, pose_from_xyz_rpy({0.7, 0.0, -0.05}, {0, 0, 0}))}};
  const EnvironmentModel env({table});
  EXPECT_EQ(env.gravity_world_m_s2(), Eigen::Vector3d(0, 0, -9.81));
  ASSERT_EQ(env.support_faces().size(), 5u);
  int upward = 0;
  for (const SupportFace& f : env.support_faces()) {
    EXPECT_EQ(f.structure_index, 0u);
    EXPECT_DOUBLE_EQ(f.mu, 0.4);
    const Eigen::Matrix3d R = f.T_world_face.linear();
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    if (f.upward) {
      ++upward;
      EXPECT_EQ(f.side, BoxSide::pos_z);
      EXPECT_NEAR((f.T_world_face.translation() - Eigen::Vector3d(0.7, 0, 0)).norm(), 0, 1e-15);
      EXPECT_NEAR(R.col(2).z(), 1.0, 1e-15);
      EXPECT_NEAR(f.half_extents_m.x(), 0.5, 1e-15);
      EXPECT_NEAR(f.half_extents_m.y(), 0.3, 1e-15);
    } else {
      EXPECT_NEAR(R.col(2).z(), 0.0, 1e-15);
      EXPECT_NEAR(f.T_world_face.translation().z(), -0.05, 1e-15);
    }
  }
  EXPECT_EQ(upward, 1);
  EXPECT_EQ(env.box_count(), 1u);
  EXPECT_NEAR(env.bounds_world_m().max().z(), 0.0, 1e-15);
}

TEST(EnvironmentModel, TiltedBoxKeepsOnlyItsStillVerticalFaces) {
  // Tilted 0.1 rad about world x: +z and +-y faces tilt, the +-x faces stay vertical.
  Structure ramp{"ramp", {"steel", 0.2},
                 {box({0.3, 0.3, 0.3}, pose_from_xyz_rpy({0.6, 0, 0}, {0.1, 0, 0}))}};
  Structure l_shape{"l", {"wood", 0.5},
                    {box({0.3, 0.5, 0.1}, pose_from_xyz_rpy({0.7, 0, 0.05}, {0, 0, 0})),
                     box({0.05, 0.5, 0.2}, pose_from_xyz_rpy({0.875, 0, 0.2}, {0, 0, 0}))}};
  const EnvironmentModel env({ramp, l_shape}, {0, 0, -9.8});
  std::size_t ramp_faces = 0;
  std::size_t l_faces = 0;
  for (const SupportFace& f : env.support_faces()) {
    if (f.structure_index == 0) {
      ++ramp_faces;
      EXPECT_FALSE(f.upward);
      EXPECT_TRUE(f.side == BoxSide::pos_x || f.side == BoxSide::neg_x);
    } else {
      ++l_faces;
      EXPECT_DOUBLE_EQ(f.mu, 0.5);
    }
  }
  EXPECT_EQ(ramp_faces, 2u);
  EXPECT_EQ(l_faces, 10u);
  EXPECT_EQ(env.gravity_world_m_s2().z(), -9.8);
}

TEST(EnvironmentModel, RejectsBadStructures) {
  EXPECT_THROW(EnvironmentModel({Structure{"t", {"w", -0.1}, {box({1, 1, 1}, Pose::Identity())}}}),
               std::invalid_argument);
  EXPECT_THROW(EnvironmentModel({Structure{"t", {"w", 0.1}, {box({1, 0, 1}, Pose::Identity())}}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
