// Runs `holdfast sample` (HOLDFAST_EXE) on an example scene: exit codes, counts, the JSON file.

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "apps/program.hpp"

namespace {

using holdfast::test::contains;
using holdfast::test::ProgramRun;
using holdfast::test::run_holdfast;

ProgramRun run_sample(const std::string& arguments) { return run_holdfast("sample " + arguments); }


const std::string kScene = std::string("'") + HOLDFAST_SOURCE_DIR + "/examples/scenes/rectangle_cut.yaml'";

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("holdfast_sample_test_" + name)).string();
}

TEST(Sample, WritesCandidatesAndPrintsCounts) {
  const std::string out = temp_file("ok.json");
  const ProgramRun r = run_sample(kScene + " --target 12 --seed 3 -q -o '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  for (const char* line : {"regions: ", "placements: ", "robot contact choices: ", "IK failures: ",
                           "collisions: ", "torque rejections: ", "kept: 12 (target 12)"}) {
    EXPECT_TRUE(contains(r.all, line)) << line << "\n" << r.all;
  }
  std::ifstream file(out);
  const std::string json((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(json, "\"format\": \"holdfast-candidates\"")) << json.substr(0, 200);
  EXPECT_TRUE(contains(json, "\"q_left\""));
  EXPECT_TRUE(contains(json, "\"access\""));
  // Same seed, same file.
  const std::string again = temp_file("again.json");
  ASSERT_EQ(run_sample(kScene + " --target 12 --seed 3 -q --threads 1 -o '" + again + "'").exit_code, 0);
  std::ifstream file2(again);
  std::string json2((std::istreambuf_iterator<char>(file2)), std::istreambuf_iterator<char>());
  // The files differ only in the timing lines of "seconds".
  auto strip = [](std::string s) {
    const auto a = s.find("\"seconds\"");
    const auto b = s.find('}', a);
    return s.erase(a, b - a);
  };
  EXPECT_EQ(strip(json), strip(json2));
}

TEST(Sample, BadInputExitsTwo) {
  const std::string out = temp_file("bad.json");
  ProgramRun r = run_sample(kScene + " --resolution huge -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.all, "--resolution")) << r.all;
  EXPECT_TRUE(contains(r.all, "huge")) << r.all;
  r = run_sample("/nonexistent/scene.yaml -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  r = run_sample(kScene + " --threads 0 -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.all, "--threads")) << r.all;
  r = run_sample(kScene + " --resolution fine --target 10 -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all;  // mutually exclusive
}

}  // namespace
