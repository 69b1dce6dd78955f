// Runs the `holdfast` program (HOLDFAST_EXE) on scene files and checks exit codes and output.

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "apps/program.hpp"

namespace {

using holdfast::test::contains;
using holdfast::test::ProgramRun;
using holdfast::test::run_holdfast;

ProgramRun run_program(const std::string& arguments) { return run_holdfast(arguments); }


const std::filesystem::path kData = std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "scene";

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

TEST(CheckScene, PrintsASummaryAndExitsZero) {
  const ProgramRun r = run_program("check-scene " + quoted(kData / "full.yaml"));
  EXPECT_EQ(r.exit_code, 0) << r.all;
  EXPECT_TRUE(contains(r.all, "urdf: " + (kData / "tiny.urdf").string())) << r.all;
  EXPECT_TRUE(contains(r.all, "object: plank")) << r.all;
  EXPECT_TRUE(contains(r.all, "mass: 2.000 kg, 2 boxes")) << r.all;
  EXPECT_TRUE(contains(r.all, "material: pine, mu 0.45")) << r.all;
  EXPECT_TRUE(contains(r.all, "environment: 2 structures")) << r.all;
  EXPECT_TRUE(contains(r.all, "wall: 1 box, material steel (mu 0.30)")) << r.all;
  EXPECT_TRUE(contains(r.all, "support faces: 10 (2 upward, 8 vertical)")) << r.all;
  EXPECT_TRUE(contains(r.all, "task: 18 operations")) << r.all;
  EXPECT_TRUE(contains(r.all, "cut: 16, |force| 45.0 N")) << r.all;
  EXPECT_TRUE(contains(r.all, "insert: 1, |force| 16.0 N")) << r.all;
  EXPECT_TRUE(contains(r.all, "left arm: neutral")) << r.all;
  EXPECT_TRUE(contains(r.all, "right arm: [0.100, -0.200")) << r.all;
  EXPECT_TRUE(contains(r.all, "stability.friction_edges: 6")) << r.all;
  EXPECT_TRUE(contains(r.all, "stability.friction_model: pressure")) << r.all;
  EXPECT_TRUE(contains(r.all, "stability.required_margin: 1.1\n")) << r.all;
  EXPECT_TRUE(contains(r.all, "sampler.resolution: fine")) << r.all;
  EXPECT_TRUE(contains(r.all, "sampler.seed: 42")) << r.all;
  EXPECT_TRUE(contains(r.all, "scene OK")) << r.all;
}

TEST(CheckScene, BadValueExitsTwoNamingFileKeyLineAndValue) {
  const ProgramRun r = run_program("check-scene " + quoted(kData / "bad_mass.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.all, (kData / "bad_mass.yaml").string() + ":6: object.mass_kg: "))
      << r.all;
  EXPECT_TRUE(contains(r.all, "'-1.5'")) << r.all;
  EXPECT_FALSE(contains(r.all, "scene OK")) << r.all;
}

TEST(CheckScene, MissingFileAndMissingArgumentExitTwo) {
  const ProgramRun missing = run_program("check-scene " + quoted(kData / "nope.yaml"));
  EXPECT_EQ(missing.exit_code, 2) << missing.all;
  EXPECT_TRUE(contains(missing.all, "nope.yaml")) << missing.all;
  const ProgramRun no_argument = run_program("check-scene");
  EXPECT_EQ(no_argument.exit_code, 2) << no_argument.all;
  EXPECT_TRUE(contains(no_argument.all, "SCENE")) << no_argument.all;
}

TEST(CheckScene, HelpExitsZero) {
  const ProgramRun r = run_program("check-scene --help");
  EXPECT_EQ(r.exit_code, 0) << r.all;
  EXPECT_TRUE(contains(r.all, "Validate a scene file")) << r.all;
}

}  // namespace
