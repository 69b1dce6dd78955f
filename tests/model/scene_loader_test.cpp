#include "holdfast/model/scene_loader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "holdfast/model/input_error.hpp"

namespace holdfast {
namespace {

const std::filesystem::path kData = std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "scene";
const std::filesystem::path kExamples =
    std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples" / "scenes";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A valid scene; the bad-path tests change one thing in it. Line numbers matter below.
const char* const kBase = R"(robot: {urdf: tiny.urdf}
object:
  material: {name: foam_board, mu: 0.5}
  boxes:
    - size_m: [0.4, 0.2, 0.01]
  mass_kg: 0.2
environment:
  structures:
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - {size_m: [1.0, 1.0, 0.1], xyz_m: [0.7, 0.0, -0.05]}
task:
  operations:
    - kind: drill
      wrench_tool: {force_N: [0, 0, 20]}
      at: {face: {side: +z}, point_m: [0.1, 0.05]}
    - kind: cut
      wrench_tool: {force_N: [36, 0, 27]}
      path: {face: {side: +z}, count: 4, shape: rectangle, centre_m: [0, 0], size_m: [0.2, 0.1]}
initial:
  T_world_object: {xyz_m: [0.7, 0.0, 0.005]}
)";

Scene parse(const std::string& yaml) { return parse_scene(yaml, "test.yaml", kData); }

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = kBase;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the base scene";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Expects parsing `yaml` to throw an InputError at `key` and `line` whose text names `value`.
void expect_error(const std::string& yaml, const std::string& key, const std::string& value,
                  int line) {
  try {
    (void)parse(yaml);
    ADD_FAILURE() << "no error for key " << key;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "test.yaml") << what;
    EXPECT_EQ(e.key(), key) << what;
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_NE(what.find(value), std::string::npos) << "'" << value << "' not in: " << what;
    const std::string where = line > 0 ? "test.yaml:" + std::to_string(line) : "test.yaml";
    EXPECT_EQ(what.rfind(where + ": " + key + ": ", 0), 0u) << what;
  }
}

TEST(SceneLoader, BaseSceneLoadsWithDefaults) {
  const Scene scene = parse(kBase);
  EXPECT_EQ(scene.source_file, "test.yaml");
  EXPECT_EQ(scene.urdf_path, (kData / "tiny.urdf").lexically_normal());
  EXPECT_EQ(scene.object.name(), "object");
  EXPECT_EQ(scene.object.boxes().at(0).name, "box0");
  EXPECT_DOUBLE_EQ(scene.object.mass_kg(), 0.2);
  EXPECT_DOUBLE_EQ(scene.object.material().mu, 0.5);
  EXPECT_EQ(scene.environment.gravity_world_m_s2(), Eigen::Vector3d(0, 0, -9.81));
  ASSERT_EQ(scene.task.operations.size(), 5u);
  EXPECT_EQ(scene.task.operations[0].label, "drill 1");
  EXPECT_EQ(scene.task.operations[1].label, "cut 2 1");
  EXPECT_EQ(scene.task.operations[4].label, "cut 2 4");
  EXPECT_EQ(scene.task.operations[0].wrench_tool.torque_Nm, Eigen::Vector3d::Zero());
  EXPECT_EQ(scene.task.operations[0].tool_length_m, 0.0);
  EXPECT_FALSE(scene.initial.left_arm_rad.has_value());
  EXPECT_FALSE(scene.initial.right_arm_rad.has_value());
  EXPECT_EQ(scene.initial.left_gripper_opening_m, 0.0);
  EXPECT_EQ(scene.settings.stability.friction_edges, 8);
  EXPECT_EQ(scene.settings.sampler.resolution, SamplerResolution::medium);
  EXPECT_EQ(scene.settings.sampler.seed, 1u);
  // The drill sits at (0.1, 0.05) on the board's top face, pointing down into it.
  const Pose& T = scene.task.operations[0].T_object_tool;
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(0.1, 0.05, 0.005)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((T.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
}

TEST(SceneLoader, FullSceneReadsEveryValueBack) {
  const Scene scene = load_scene(kData / "full.yaml");
  EXPECT_EQ(scene.source_file, kData / "full.yaml");
  EXPECT_EQ(scene.object.name(), "plank");
  EXPECT_EQ(scene.object.material().name, "pine");
  EXPECT_DOUBLE_EQ(scene.object.material().mu, 0.45);
  ASSERT_EQ(scene.object.boxes().size(), 2u);
  EXPECT_EQ(scene.object.boxes()[1].name, "back");
  EXPECT_NEAR(scene.object.boxes()[1].T_parent_shape.translation().x(), -0.21, 1e-15);
  EXPECT_DOUBLE_EQ(scene.object.mass_kg(), 2.0);
  EXPECT_EQ(scene.object.com_object_m(), Eigen::Vector3d(-0.01, 0.0, 0.01));
  const Eigen::Matrix3d& I = scene.object.inertia_com_object_kgm2();
  EXPECT_DOUBLE_EQ(I(0, 0), 0.02);
  EXPECT_DOUBLE_EQ(I(1, 1), 0.03);
  EXPECT_DOUBLE_EQ(I(2, 2), 0.04);
  EXPECT_DOUBLE_EQ(I(0, 1), 0.001);
  EXPECT_DOUBLE_EQ(I(1, 0), 0.001);

  EXPECT_EQ(scene.environment.gravity_world_m_s2(), Eigen::Vector3d(0, 0, -9.8));
  ASSERT_EQ(scene.environment.structures().size(), 2u);
  EXPECT_EQ(scene.environment.structures()[1].name, "wall");
  EXPECT_EQ(scene.environment.structures()[1].material.name, "steel");
  EXPECT_DOUBLE_EQ(scene.environment.structures()[1].material.mu, 0.3);
  // Table: top + 4 sides; wall (yawed, upright): top + 4 sides.
  EXPECT_EQ(scene.environment.support_faces().size(), 10u);

  const auto& ops = scene.task.operations;
  ASSERT_EQ(ops.size(), 1u + 8u + 3u + 5u + 1u);
  EXPECT_EQ(ops[0].kind, OperationKind::custom);
  EXPECT_EQ(ops[0].label, "push");
  EXPECT_EQ(ops[0].wrench_tool.force_N, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(ops[0].wrench_tool.torque_Nm, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(ops[0].tool_length_m, 0.05);
  EXPECT_DOUBLE_EQ(ops[0].tool_radius_m, 0.004);
  EXPECT_NEAR((ops[0].T_object_tool.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-12);
  EXPECT_EQ(ops[1].label, "outline 1");
  EXPECT_EQ(ops[8].label, "outline 8");
  EXPECT_DOUBLE_EQ(ops[8].tool_length_m, 0.03);
  EXPECT_EQ(ops[9].label, "zigzag 1");
  EXPECT_EQ(ops[12].label, "wave 1");
  EXPECT_EQ(ops[17].kind, OperationKind::insert);
  // The insert on the back panel's -x face: tool z along +x of the object, at (u, v) =
  // (0.05, 0.02) with u = -y, v = +z: point (-0.22, -0.05, 0.11).
  EXPECT_NEAR((ops[17].T_object_tool.translation() - Eigen::Vector3d(-0.22, -0.05, 0.11)).norm(), 0,
              1e-12);
  EXPECT_NEAR((ops[17].T_object_tool.linear().col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 0, 1e-12);

  EXPECT_NEAR(scene.initial.T_world_object.translation().y(), 0.1, 1e-15);
  EXPECT_FALSE(scene.initial.left_arm_rad.has_value());
  ASSERT_TRUE(scene.initial.right_arm_rad.has_value());
  EXPECT_DOUBLE_EQ((*scene.initial.right_arm_rad)[6], 0.7);
  EXPECT_DOUBLE_EQ(scene.initial.left_gripper_opening_m, 0.02);
  EXPECT_DOUBLE_EQ(scene.initial.right_gripper_opening_m, 0.03);
  EXPECT_EQ(scene.settings.stability.friction_edges, 6);
  EXPECT_EQ(scene.settings.sampler.resolution, SamplerResolution::fine);
  EXPECT_EQ(scene.settings.sampler.seed, 42u);
}

TEST(SceneLoader, MinimalDataSceneLoads) {
  const Scene scene = load_scene(kData / "minimal.yaml");
  EXPECT_EQ(scene.task.operations.size(), 1u);
}

// The example scenes, with their robot swapped for the tiny test URDF so that these tests do not
// depend on the robot model's files.
Scene load_example(const std::string& name) {
  std::string text = read_text(kExamples / name);
  const std::string robot = "../../robots/baxter/baxter.urdf";
  const std::size_t at = text.find(robot);
  EXPECT_NE(at, std::string::npos) << name << " should use " << robot;
  if (at != std::string::npos) text.replace(at, robot.size(), (kData / "tiny.urdf").string());
  return parse_scene(text, name, kExamples);
}

struct KindCounts {
  int drill = 0, cut = 0, insert = 0, custom = 0;
};
KindCounts count_kinds(const TaskModel& task) {
  KindCounts c;
  for (const Operation& op : task.operations) {
    switch (op.kind) {
      case OperationKind::drill: ++c.drill; break;
      case OperationKind::cut: ++c.cut; break;
      case OperationKind::insert: ++c.insert; break;
      case OperationKind::custom: ++c.custom; break;
    }
  }
  return c;
}

double max_force(const TaskModel& task, OperationKind kind) {
  double f = 0.0;
  for (const Operation& op : task.operations) {
    if (op.kind == kind) f = std::max(f, op.wrench_tool.force_N.norm());
  }
  return f;
}

TEST(ExampleScenes, StoolHasThePapersTwentyEightOperations) {
  const Scene scene = load_example("stool.yaml");
  const KindCounts c = count_kinds(scene.task);
  EXPECT_EQ(scene.task.operations.size(), 28u);
  EXPECT_EQ(c.cut, 20);
  EXPECT_EQ(c.drill, 4);
  EXPECT_EQ(c.insert, 4);
  // The order of the paper: cut the legs, drill, insert.
  EXPECT_EQ(scene.task.operations[19].kind, OperationKind::cut);
  EXPECT_EQ(scene.task.operations[20].kind, OperationKind::drill);
  EXPECT_EQ(scene.task.operations[27].kind, OperationKind::insert);
  EXPECT_NEAR(max_force(scene.task, OperationKind::drill), 20.0, 1e-9);
  EXPECT_NEAR(max_force(scene.task, OperationKind::cut), 45.0, 1e-9);
  EXPECT_NEAR(max_force(scene.task, OperationKind::insert), 16.0, 1e-9);
  EXPECT_GE(scene.environment.structures().size(), 1u);
}

TEST(ExampleScenes, TheOtherThreePaperTasks) {
  {
    const Scene scene = load_example("rectangle_cut.yaml");
    EXPECT_EQ(scene.task.operations.size(), 20u);
    EXPECT_EQ(count_kinds(scene.task).cut, 20);
    EXPECT_NEAR(max_force(scene.task, OperationKind::cut), 45.0, 1e-9);
  }
  {
    const Scene scene = load_example("chair_assembly.yaml");
    const KindCounts c = count_kinds(scene.task);
    EXPECT_EQ(scene.task.operations.size(), 20u);
    EXPECT_EQ(c.drill, 8);
    EXPECT_EQ(c.insert, 12);
    const auto& ops = scene.task.operations;
    for (int i = 0; i < 20; ++i) {
      const OperationKind expected = (i < 4 || (i >= 12 && i < 16)) ? OperationKind::drill
                                                                     : OperationKind::insert;
      EXPECT_EQ(ops[i].kind, expected) << i;
    }
  }
  {
    const Scene scene = load_example("wave_cut.yaml");
    EXPECT_EQ(scene.task.operations.size(), 20u);
    EXPECT_EQ(count_kinds(scene.task).cut, 20);
    EXPECT_GE(scene.environment.box_count(), 3u);  // the U: base and two walls, plus the table
  }
}

TEST(ExampleScenes, EveryExampleRestsItsObjectOnAStructureInReach) {
  for (const char* name : {"stool.yaml", "rectangle_cut.yaml", "chair_assembly.yaml", "wave_cut.yaml"}) {
    SCOPED_TRACE(name);
    const Scene scene = load_example(name);
    const Eigen::Vector3d p = scene.initial.T_world_object.translation();
    EXPECT_GE(p.x(), 0.5);
    EXPECT_LE(p.x(), 0.85);
    EXPECT_LT(std::abs(p.y()), 0.3);
    // The object's lowest point touches the highest structure top below it (within 1 mm).
    double lowest = 1e9;
    for (const PlacedShape& box : scene.object.boxes()) {
      PlacedShape world = box;
      world.T_parent_shape = scene.initial.T_world_object * box.T_parent_shape;
      lowest = std::min(lowest, placed_box_bounds(world).min().z());
    }
    double best_gap = 1e9;
    for (const SupportFace& f : scene.environment.support_faces()) {
      if (!f.upward) continue;
      const double gap = lowest - f.T_world_face.translation().z();
      if (gap >= -1e-9) best_gap = std::min(best_gap, gap);
    }
    EXPECT_LT(best_gap, 1e-3);
    // Every operation's application point is on the object's surface.
    for (const Operation& op : scene.task.operations) {
      EXPECT_TRUE(scene.object.bounds_object_m()
                      .exteriorDistance(op.T_object_tool.translation()) < 1e-9)
          << op.label;
    }
  }
}

TEST(ExampleScenes, LoadWithTheirRealRobotWhenItExists) {
  const std::filesystem::path urdf =
      std::filesystem::path(HOLDFAST_SOURCE_DIR) / "robots" / "baxter" / "baxter.urdf";
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << urdf << " not written yet";
  for (const char* name : {"stool.yaml", "rectangle_cut.yaml", "chair_assembly.yaml", "wave_cut.yaml"}) {
    const Scene scene = load_scene(kExamples / name);
    EXPECT_EQ(std::filesystem::weakly_canonical(scene.urdf_path),
              std::filesystem::weakly_canonical(urdf));
  }
}

// ---- bad input: every error names the file, the key, the line and the value -----------------

TEST(SceneLoaderErrors, UnknownKeys) {
  expect_error(replaced("  mass_kg: 0.2", "  mass_kgg: 0.2"), "object.mass_kgg", "'mass_kgg'", 6);
  expect_error(std::string(kBase) + "extra: 1\n", "extra", "'extra'", 23);
  expect_error(std::string(kBase) + "settings: {stability: {friction_edge: 8}}\n",
               "settings.stability.friction_edge", "'friction_edge'", 23);
  expect_error(std::string(kBase) + "settings: {planner: 1}\n", "settings.planner", "expected one of",
               23);
}

TEST(SceneLoaderErrors, DuplicateKeys) {
  expect_error(replaced("  mass_kg: 0.2", "  mass_kg: 0.2\n  mass_kg: 0.3"), "object.mass_kg",
               "duplicate key 'mass_kg'", 7);
}

TEST(SceneLoaderErrors, WrongTypes) {
  expect_error(replaced("mass_kg: 0.2", "mass_kg: heavy"), "object.mass_kg", "'heavy'", 6);
  expect_error(replaced("mass_kg: 0.2", "mass_kg: [0.2]"), "object.mass_kg", "a list", 6);
  expect_error(replaced("xyz_m: [0.7, 0.0, 0.005]", "xyz_m: [0.7, 0.0]"),
               "initial.T_world_object.xyz_m", "a list of 2", 22);
  expect_error(replaced("count: 4", "count: 4.5"), "task.operations[1].path.count", "'4.5'", 20);
  expect_error(replaced("robot: {urdf: tiny.urdf}", "robot: tiny.urdf"), "robot", "'tiny.urdf'", 1);
  expect_error(replaced("      boxes:\n        - {size_m: [1.0, 1.0, 0.1], xyz_m: [0.7, 0.0, -0.05]}",
                        "      boxes: oak"),
               "environment.structures[0].boxes", "expected a list, got 'oak'", 11);
}

TEST(SceneLoaderErrors, MissingFields) {
  expect_error(replaced("  material: {name: foam_board, mu: 0.5}\n", ""), "object.material",
               "missing required key 'material'", 3);
  expect_error(replaced("  mass_kg: 0.2\n", ""), "object.mass_kg", "mass_kg or density_kg_m3", 3);
  expect_error(replaced("      wrench_tool: {force_N: [0, 0, 20]}\n", ""),
               "task.operations[0].wrench_tool", "missing required key", 15);
  expect_error(replaced("initial:\n  T_world_object: {xyz_m: [0.7, 0.0, 0.005]}\n", ""), "initial",
               "missing required key 'initial'", 1);
}

TEST(SceneLoaderErrors, NegativeMassesFrictionAndSizes) {
  expect_error(replaced("mass_kg: 0.2", "mass_kg: -0.2"), "object.mass_kg", "-0.2", 6);
  expect_error(replaced("mass_kg: 0.2", "mass_kg: 0"), "object.mass_kg", "must be > 0", 6);
  expect_error(replaced("{name: wood, mu: 0.4}", "{name: wood, mu: -0.4}"),
               "environment.structures[0].material.mu", "-0.4", 10);
  expect_error(replaced("{name: foam_board, mu: 0.5}", "{name: foam_board, mu: -1}"),
               "object.material.mu", "must be >= 0, got '-1'", 3);
  expect_error(replaced("[0.4, 0.2, 0.01]", "[0.4, 0.0, 0.01]"), "object.boxes[0].size_m[1]",
               "'0.0'", 5);
  expect_error(replaced("size_m: [1.0, 1.0, 0.1]", "size_m: [1.0, -1.0, 0.1]"),
               "environment.structures[0].boxes[0].size_m[1]", "'-1.0'", 12);
  expect_error(replaced("size_m: [0.2, 0.1]", "size_m: [0.2, 0]"),
               "task.operations[1].path.size_m[1]", "'0'", 20);
}

TEST(SceneLoaderErrors, NanAndInfinity) {
  expect_error(replaced("force_N: [0, 0, 20]", "force_N: [0, 0, .nan]"),
               "task.operations[0].wrench_tool.force_N[2]", "'.nan'", 16);
  expect_error(replaced("mass_kg: 0.2", "mass_kg: .inf"), "object.mass_kg", "finite number, got '.inf'",
               6);
  expect_error(replaced("xyz_m: [0.7, 0.0, 0.005]", "xyz_m: [0.7, -.inf, 0.005]"),
               "initial.T_world_object.xyz_m[1]", "'-.inf'", 22);
  expect_error(replaced("mass_kg: 0.2", "mass_kg: 1e999"), "object.mass_kg", "'1e999'", 6);
}

TEST(SceneLoaderErrors, UnknownNames) {
  expect_error(replaced("kind: drill", "kind: drilling"), "task.operations[0].kind", "'drilling'", 15);
  expect_error(replaced("side: +z}, point", "side: top}, point"), "task.operations[0].at.face.side",
               "'top'", 17);
  expect_error(replaced("shape: rectangle", "shape: circle"), "task.operations[1].path.shape",
               "'circle'", 20);
  expect_error(replaced("{face: {side: +z}, point_m", "{face: {box: lid, side: +z}, point_m"),
               "task.operations[0].at.face.box", "'lid'", 17);
  expect_error(std::string(kBase) + "settings: {sampler: {resolution: ultra}}\n",
               "settings.sampler.resolution", "'ultra'", 23);
  expect_error(std::string(kBase) + "settings: {stability: {friction_edges: 2}}\n",
               "settings.stability.friction_edges", "'2'", 23);
  expect_error(replaced("initial:\n  T_world", "initial:\n  arms: {left: neutrall}\n  T_world"),
               "initial.arms.left", "'neutrall'", 22);
  expect_error(replaced("initial:\n  T_world", "initial:\n  arms: {right: [1, 2, 3]}\n  T_world"),
               "initial.arms.right", "a list of 3", 22);
}

TEST(SceneLoaderErrors, InconsistentOrOffFaceValues) {
  expect_error(replaced("point_m: [0.1, 0.05]", "point_m: [0.3, 0.05]"),
               "task.operations[0].at.point_m", "(0.3, 0.05)", 17);
  expect_error(replaced("size_m: [0.2, 0.1]", "size_m: [0.5, 0.1]"), "task.operations[1].path.shape",
               "off the face", 20);
  expect_error(replaced("  mass_kg: 0.2", "  mass_kg: 0.2\n  density_kg_m3: 100"),
               "object.density_kg_m3", "not both", 7);
  expect_error(replaced("  mass_kg: 0.2", "  mass_kg: 0.2\n  com_object_m: [0, 0, 0]"),
               "object.com_object_m", "inertia_com_object_kgm2", 7);
  expect_error(replaced("  mass_kg: 0.2",
                        "  mass_kg: 0.2\n  com_object_m: [0, 0, 0]\n"
                        "  inertia_com_object_kgm2: [0.01, 0.01, 0.05, 0, 0, 0]"),
               "object.inertia_com_object_kgm2", "not a physical inertia", 8);
  expect_error(replaced("      at: {face", "      T_object_tool: {xyz_m: [0, 0, 0]}\n      at: {face"),
               "task.operations[0]", "exactly one of", 15);
  expect_error(replaced("shape: rectangle,", "shape: rectangle, amplitude_m: 0.1,"),
               "task.operations[1].path.amplitude_m", "does not apply", 20);
}

TEST(SceneLoaderErrors, UrdfThatDoesNotExist) {
  expect_error(replaced("tiny.urdf", "nothere.urdf"), "robot.urdf", "'nothere.urdf'", 1);
  expect_error(replaced("tiny.urdf", "''"), "robot.urdf", "expected a file path", 1);
}

TEST(SceneLoaderErrors, SyntaxErrorsAndEmptyFiles) {
  try {
    (void)parse(replaced("  boxes:\n", "  boxes: [\n"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
  }
  expect_error("", "(top level)", "expected a map, got nothing (null)", 0);
  expect_error("- 1\n- 2\n", "(top level)", "a list", 1);
}

TEST(SceneLoaderErrors, UnreadableFiles) {
  const std::filesystem::path missing = kData / "does_not_exist.yaml";
  try {
    (void)load_scene(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing.string());
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)load_scene(kData), InputError);  // a folder
}

// Issue 10: the friction models of contact patches (settings.stability.friction_model).
TEST(SceneLoaderFrictionModel, DefaultPressureAndEveryModelAccepted) {
  // The default is the model whose verdicts agree with the simulation (issue 10).
  EXPECT_EQ(parse(kBase).settings.stability.friction_model, FrictionModel::pressure);
  const Scene patch = parse(std::string(kBase) + "settings: {stability: {friction_model: patch}}\n");
  EXPECT_EQ(patch.settings.stability.friction_model, FrictionModel::patch);
  EXPECT_EQ(patch.settings.stability.friction_edges, 8);
  const Scene corners =
      parse(std::string(kBase) + "settings: {stability: {friction_model: corners, friction_edges: 6}}\n");
  EXPECT_EQ(corners.settings.stability.friction_model, FrictionModel::corners);
  EXPECT_EQ(corners.settings.stability.friction_edges, 6);
  EXPECT_EQ(to_string(FrictionModel::patch), "patch");
  EXPECT_EQ(parse(std::string(kBase) + "settings: {stability: {friction_model: twist}}\n")
                .settings.stability.friction_model,
            FrictionModel::twist);
  EXPECT_EQ(to_string(FrictionModel::twist), "twist");
  EXPECT_EQ(parse(std::string(kBase) + "settings: {stability: {friction_model: pressure}}\n")
                .settings.stability.friction_model,
            FrictionModel::pressure);
  EXPECT_FALSE(friction_model_from_string("Patch").has_value());
}

TEST(SceneLoaderFrictionModel, UnknownValueRejected) {
  expect_error(std::string(kBase) + "settings: {stability: {friction_model: soft}}\n",
               "settings.stability.friction_model", "'soft'", 23);
  expect_error(std::string(kBase) + "settings: {stability: {friction_model: [patch]}}\n",
               "settings.stability.friction_model", "a list", 23);
}

// The planner's safety factors (settings.stability.required_margin on the operations,
// carry_margin on the carries): their defaults, values from 1 up, errors below 1 or not finite.
TEST(SceneLoaderSafetyFactors, DefaultsAndValuesFromOneUp) {
  const auto with = [](const std::string& entry) {
    return std::string(kBase) + "settings: {stability: {" + entry + "}}\n";
  };
  EXPECT_EQ(parse(kBase).settings.stability.required_margin, 1.1);
  EXPECT_EQ(parse(kBase).settings.stability.carry_margin, 1.1);
  EXPECT_EQ(parse(with("required_margin: 1.25")).settings.stability.required_margin, 1.25);
  EXPECT_EQ(parse(with("carry_margin: 1")).settings.stability.carry_margin, 1.0);
  EXPECT_EQ(parse(with("required_margin: 1")).settings.stability.required_margin, 1.0);
  for (const char* key : {"required_margin", "carry_margin"}) {
    const std::string full = std::string("settings.stability.") + key;
    expect_error(with(std::string(key) + ": 0.95"), full, "0.95", 23);
    expect_error(with(std::string(key) + ": big"), full, "'big'", 23);
    expect_error(with(std::string(key) + ": .inf"), full, "'.inf'", 23);
  }
}

}  // namespace
}  // namespace holdfast
