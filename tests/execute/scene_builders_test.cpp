#include "holdfast/execute/scene_builders.hpp"

#include <gtest/gtest.h>

#include "test_shapes.hpp"

#include "holdfast/execute/simulation.hpp"

namespace holdfast {
namespace {

using test::box;

TEST(SceneBuilders, BoardOnTableFromTheSceneModels) {
  const ObjectModel board = ObjectModel::from_mass(
      "board", {box("plate", {0.40, 0.30, 0.02}, Eigen::Vector3d::Zero())}, 0.5, Material{"foam", 0.5});
  Structure table;
  table.name = "table";
  table.material = Material{"wood", 0.6};
  table.boxes.push_back(box("top", {0.6, 0.6, 0.05}, {0.0, 0.0, -0.025}));
  const EnvironmentModel environment({table});

  Pose T_world_object = Pose::Identity();
  T_world_object.translation() = Eigen::Vector3d(0.0, 0.0, 0.01 - 1e-8);
  const PhysicsScene scene = physics_scene_from(board, T_world_object, environment, 0.9);
  ASSERT_EQ(scene.object.boxes.size(), 1u);
  EXPECT_EQ(scene.object.boxes[0].size_m, Eigen::Vector3d(0.40, 0.30, 0.02));
  EXPECT_DOUBLE_EQ(scene.object.mass_kg, 0.5);
  EXPECT_NEAR(scene.object.inertia_com_kg_m2(2, 2), 0.5 * (0.16 + 0.09) / 12.0, 1e-12);
  EXPECT_DOUBLE_EQ(scene.object.friction.mu_static, 0.5);
  EXPECT_DOUBLE_EQ(scene.object.friction.mu_dynamic, 0.45);
  ASSERT_EQ(scene.supports.size(), 1u);
  EXPECT_EQ(scene.supports[0].box.name, "table/top");
  EXPECT_DOUBLE_EQ(scene.supports[0].friction.mu_static, 0.6);
  EXPECT_EQ(scene.gravity_world_mps2, Eigen::Vector3d(0.0, 0.0, -9.81));

  const SimulationResult r = simulate(scene, IntegratorSettings{}, 0.2);
  EXPECT_EQ(r.status, SimulationStatus::Completed);
  EXPECT_LT(r.max_translation_drift_m, 1e-6);
  ASSERT_EQ(r.final_contacts.size(), 1u);
  EXPECT_NEAR(r.final_contacts[0].normal_force_N, 0.5 * 9.81, 5e-3);
}

TEST(SceneBuilders, RejectsABadDynamicRatio) {
  const ObjectModel board = ObjectModel::from_mass(
      "board", {box("plate", {0.4, 0.3, 0.02}, Eigen::Vector3d::Zero())}, 0.5, Material{"foam", 0.5});
  try {
    (void)physics_object_from(board, Pose::Identity(), 1.5);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dynamic_over_static = 1.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
