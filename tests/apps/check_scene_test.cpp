// Runs the `holdfast` program (HOLDFAST_EXE) on scene files and checks exit codes and output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace {

const std::filesystem::path kData = std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "scene";

struct ProgramRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

ProgramRun run_program(const std::string& arguments) {
  const std::string command = std::string("'") + HOLDFAST_EXE + "' " + arguments + " 2>&1";
  ProgramRun result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(CheckScene, PrintsASummaryAndExitsZero) {
  const ProgramRun r = run_program("check-scene " + quoted(kData / "full.yaml"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "urdf: " + (kData / "tiny.urdf").string())) << r.output;
  EXPECT_TRUE(contains(r.output, "object: plank")) << r.output;
  EXPECT_TRUE(contains(r.output, "mass: 2.000 kg, 2 boxes")) << r.output;
  EXPECT_TRUE(contains(r.output, "material: pine, mu 0.45")) << r.output;
  EXPECT_TRUE(contains(r.output, "environment: 2 structures")) << r.output;
  EXPECT_TRUE(contains(r.output, "wall: 1 box, material steel (mu 0.30)")) << r.output;
  EXPECT_TRUE(contains(r.output, "support faces: 10 (2 upward, 8 vertical)")) << r.output;
  EXPECT_TRUE(contains(r.output, "task: 18 operations")) << r.output;
  EXPECT_TRUE(contains(r.output, "cut: 16, |force| 45.0 N")) << r.output;
  EXPECT_TRUE(contains(r.output, "insert: 1, |force| 16.0 N")) << r.output;
  EXPECT_TRUE(contains(r.output, "left arm: neutral")) << r.output;
  EXPECT_TRUE(contains(r.output, "right arm: [0.100, -0.200")) << r.output;
  EXPECT_TRUE(contains(r.output, "stability.friction_edges: 6")) << r.output;
  EXPECT_TRUE(contains(r.output, "sampler.resolution: fine")) << r.output;
  EXPECT_TRUE(contains(r.output, "sampler.seed: 42")) << r.output;
  EXPECT_TRUE(contains(r.output, "scene OK")) << r.output;
}

TEST(CheckScene, BadValueExitsTwoNamingFileKeyLineAndValue) {
  const ProgramRun r = run_program("check-scene " + quoted(kData / "bad_mass.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, (kData / "bad_mass.yaml").string() + ":6: object.mass_kg: "))
      << r.output;
  EXPECT_TRUE(contains(r.output, "'-1.5'")) << r.output;
  EXPECT_FALSE(contains(r.output, "scene OK")) << r.output;
}

TEST(CheckScene, MissingFileAndMissingArgumentExitTwo) {
  const ProgramRun missing = run_program("check-scene " + quoted(kData / "nope.yaml"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_TRUE(contains(missing.output, "nope.yaml")) << missing.output;
  const ProgramRun no_argument = run_program("check-scene");
  EXPECT_EQ(no_argument.exit_code, 2) << no_argument.output;
  EXPECT_TRUE(contains(no_argument.output, "SCENE")) << no_argument.output;
}

TEST(CheckScene, HelpExitsZero) {
  const ProgramRun r = run_program("check-scene --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "Validate a scene file")) << r.output;
}

}  // namespace
