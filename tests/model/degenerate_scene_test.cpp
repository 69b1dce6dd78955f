// Degenerate values in scene files (issue 9; the table is docs/degenerate-inputs.md): a
// massless object, NaN and infinities, mu = 0, zero and enormous wrenches, boxes whose volume
// underflows or whose inertia overflows, a path with absurdly many periods. Each case changes
// one value of tests/data/degenerate/base_scene.yaml and is checked through parse_scene (the
// InputError's key and message, or the value kept) and through `holdfast check-scene` (exit
// code 2 and the message, or exit 0).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/program.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/scene_loader.hpp"

namespace holdfast {
namespace {

const std::filesystem::path kData = std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "degenerate";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The base scene with `from` (which must occur once) replaced by `to`.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = read_text(kData / "base_scene.yaml");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from << " occurs twice";
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;      // InputError::key()
  const char* message;  // part of what()
};

// Rejected, with the key and a message naming the value.
const std::vector<BadCase>& bad_cases() {
  static const std::vector<BadCase> cases = {
      {"massless object", "mass_kg: 0.2", "mass_kg: 0", "object.mass_kg", "must be > 0, got '0'"},
      {"NaN mass", "mass_kg: 0.2", "mass_kg: .nan", "object.mass_kg",
       "expected a finite number, got '.nan'"},
      {"infinite gravity", "[0.0, 0.0, -9.81]", "[0.0, 0.0, -.inf]",
       "environment.gravity_m_s2[2]", "expected a finite number, got '-.inf'"},
      {"NaN friction", "mu: 0.5}", "mu: .NaN}", "object.material.mu",
       "expected a finite number, got '.NaN'"},
      {"infinite force", "force_N: [0.0, 0.0, 20.0]", "force_N: [0.0, 0.0, .inf]",
       "task.operations[0].wrench_tool.force_N[2]", "expected a finite number"},
      {"NaN pose", "xyz_m: [0.7, 0.0, 0.005]", "xyz_m: [0.7, .nan, 0.005]",
       "initial.T_world_object.xyz_m[1]", "expected a finite number"},
      {"number beyond 1e100", "force_N: [0.0, 0.0, 20.0]", "force_N: [0.0, 0.0, 1e101]",
       "task.operations[0].wrench_tool.force_N[2]",
       "expected a number of magnitude at most 1e100, got '1e101'"},
      {"negative friction", "mu: 0.4}", "mu: -0.1}", "environment.structures[0].material.mu",
       "must be >= 0"},
      {"volume underflows to 0", "size_m: [0.4, 0.2, 0.01]", "size_m: [1e-150, 1e-150, 1e-150]",
       "object", "no usable mass properties"},
      {"mass from density underflows", "size_m: [0.4, 0.2, 0.01]\n  mass_kg: 0.2",
       "size_m: [1e-100, 1e-100, 1e-100]\n  density_kg_m3: 1e-100", "object",
       "no usable mass properties"},
      {"inertia overflows", "size_m: [0.4, 0.2, 0.01]\n  mass_kg: 0.2",
       "size_m: [1e100, 1.0, 1.0]\n  density_kg_m3: 1e100", "object",
       "the mass properties overflow"},
      {"zero inertia", "mass_kg: 0.2",
       "mass_kg: 0.2\n  com_object_m: [0, 0, 0]\n  inertia_com_object_kgm2: [0, 0, 0, 0, 0, 0]",
       "object.inertia_com_object_kgm2", "not a physical inertia"},
      {"too many path periods", "periods: 2}", "periods: 5e6}", "task.operations[1].path.periods",
       "must be at most 1000, got '5e6'"},
      {"zero-length sine", "end_m: [0.1, 0.0]", "end_m: [-0.1, 0.0]",
       "task.operations[1].path.end_m", "must differ from start_m"},
      {"zero-size box", "size_m: [0.4, 0.2, 0.01]", "size_m: [0.4, 0.0, 0.01]",
       "object.boxes[0].size_m[1]", "a box size must be > 0"},
  };
  return cases;
}

TEST(DegenerateScene, BaseSceneIsValid) {
  const Scene scene = parse_scene(read_text(kData / "base_scene.yaml"), "base.yaml", kData);
  EXPECT_EQ(scene.task.operations.size(), 5u);
  EXPECT_DOUBLE_EQ(scene.object.mass_kg(), 0.2);
}

TEST(DegenerateScene, BadValuesAreRejectedNamingKeyAndValue) {
  for (const BadCase& c : bad_cases()) {
    try {
      (void)parse_scene(variant(c.from, c.to), "degenerate.yaml", kData);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "degenerate.yaml") << c.name;
      EXPECT_EQ(e.key(), c.key) << c.name << ": " << e.what();
      EXPECT_GT(e.line(), 0) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.name << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": not an InputError: " << e.what();
    }
  }
}

TEST(DegenerateScene, PhysicallyOddButValidValuesAreKept) {
  // Frictionless object and table, zero gravity, a 1e12 N wrench, a zero wrench: all valid
  // input; the verdicts are the stability check's business (tests/plan/degenerate_test.cpp).
  Scene s = parse_scene(variant("mu: 0.5}", "mu: 0}"), "d.yaml", kData);
  EXPECT_EQ(s.object.material().mu, 0.0);
  s = parse_scene(variant("mu: 0.4}", "mu: 0.0}"), "d.yaml", kData);
  EXPECT_EQ(s.environment.structures()[0].material.mu, 0.0);
  s = parse_scene(variant("[0.0, 0.0, -9.81]", "[0.0, 0.0, 0.0]"), "d.yaml", kData);
  EXPECT_EQ(s.environment.gravity_world_m_s2().norm(), 0.0);
  s = parse_scene(variant("force_N: [0.0, 0.0, 20.0]", "force_N: [1e12, 0.0, -1e12]"), "d.yaml",
                  kData);
  EXPECT_EQ(s.task.operations[0].wrench_tool.force_N.x(), 1e12);
  s = parse_scene(variant("force_N: [0.0, 0.0, 20.0]", "force_N: [0.0, 0.0, 0.0]"), "d.yaml",
                  kData);
  EXPECT_EQ(s.task.operations[0].wrench_tool.force_N.norm(), 0.0);
  // 1e100 is the largest magnitude accepted; 1000 periods the most (100 here: a 1000-period
  // path has 256,000 pieces, slow under the sanitizers; 1000.5 is rejected below).
  s = parse_scene(variant("force_N: [0.0, 0.0, 20.0]", "force_N: [0.0, 0.0, -1e100]"), "d.yaml",
                  kData);
  EXPECT_EQ(s.task.operations[0].wrench_tool.force_N.z(), -1e100);
  s = parse_scene(variant("periods: 2}", "periods: 100}"), "d.yaml", kData);
  EXPECT_EQ(s.task.operations.size(), 5u);
  EXPECT_THROW((void)parse_scene(variant("periods: 2}", "periods: 1000.5}"), "d.yaml", kData),
               InputError);
  // A very light object: positive mass is all the format asks for.
  s = parse_scene(variant("mass_kg: 0.2", "mass_kg: 1e-90"), "d.yaml", kData);
  EXPECT_EQ(s.object.mass_kg(), 1e-90);
  EXPECT_TRUE(s.object.inertia_com_object_kgm2().allFinite());
}

// --- the program ------------------------------------------------------------------------------

std::filesystem::path write_variant(const std::string& name, const std::string& text) {
  std::string body = text;
  // The temporary folder has no tiny.urdf: point at the test data's by absolute path.
  const std::string rel = "../scene/tiny.urdf";
  const std::size_t at = body.find(rel);
  if (at != std::string::npos) {
    body.replace(at, rel.size(),
                 (std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "scene" / "tiny.urdf").string());
  }
  std::string file = "holdfast_degenerate_" + name + ".yaml";
  for (char& ch : file)
    if (ch == ' ') ch = '_';
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / file;
  std::ofstream(path) << body;
  return path;
}

TEST(DegenerateSceneProgram, CheckSceneExitsTwoNamingKeyAndValue) {
  if (!std::filesystem::exists(HOLDFAST_EXE)) GTEST_SKIP() << "no program at " << HOLDFAST_EXE;
  for (const BadCase& c : bad_cases()) {
    const std::filesystem::path path = write_variant(c.name, variant(c.from, c.to));
    const test::ProgramRun r = test::run_holdfast("check-scene '" + path.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.all;
    EXPECT_TRUE(test::contains(r.err, path.string() + ":")) << c.name << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, std::string(": ") + c.key + ": ")) << c.name << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, c.message)) << c.name << ": " << r.err;
    std::filesystem::remove(path);
  }
  // Frictionless table and a 1e12 N drill: valid.
  const std::filesystem::path path = write_variant(
      "valid", variant("force_N: [0.0, 0.0, 20.0]", "force_N: [0.0, 0.0, 1e12]"));
  const test::ProgramRun r = test::run_holdfast("check-scene '" + path.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.all;
  EXPECT_TRUE(test::contains(r.out, "scene OK")) << r.out;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace holdfast
