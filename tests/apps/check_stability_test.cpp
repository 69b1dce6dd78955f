// Runs `holdfast check-stability` (HOLDFAST_EXE) on problem files: JSON output, exit codes, errors.

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/program.hpp"

namespace {

using holdfast::test::contains;
using holdfast::test::ProgramRun;
using holdfast::test::run_holdfast;

ProgramRun run(const std::string& arguments) { return run_holdfast(arguments); }


const std::filesystem::path kData = std::filesystem::path(HOLDFAST_TEST_DATA_DIR) / "stability";

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / ("holdfast_cs_" + name + ".json");
  std::ofstream(path) << text;
  return path;
}

TEST(CheckStability, StableBoxPrintsMarginAndForces) {
  const ProgramRun r = run("check-stability " + quoted(kData / "box_push.json"));
  ASSERT_EQ(r.exit_code, 0) << r.all;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("stable"), true);
  EXPECT_EQ(j.at("status"), "stable");
  EXPECT_NEAR(j.at("margin").get<double>(), 2.0, 1e-9);  // mu m g / push = 4.905 / 2.4525
  EXPECT_EQ(j.at("margin_status"), "finite");
  ASSERT_EQ(j.at("forces").size(), 4u);
  double fx = 0.0, fz = 0.0;
  for (const auto& f : j.at("forces")) {
    ASSERT_EQ(f.size(), 3u);
    fx += f[0].get<double>();
    fz += f[2].get<double>();
  }
  EXPECT_NEAR(fx, -2.4525, 1e-9);
  EXPECT_NEAR(fz, 9.81, 1e-9);
}

TEST(CheckStability, UnstablePinchExitsOne) {
  const ProgramRun r = run("check-stability " + quoted(kData / "pinch_unstable.json"));
  ASSERT_EQ(r.exit_code, 1) << r.all;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("stable"), false);
  EXPECT_NEAR(j.at("margin").get<double>(), 10.0 - 9.81, 1e-6);
  EXPECT_TRUE(j.at("forces").empty());
}

TEST(CheckStability, UnboundedMarginIsPrintedAsBigNumber) {
  const std::string text = R"({"mass_kg": 1, "com": [0, 0, 0.1], "gravity": [0, 0, -9.81],
    "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "mu": 0.5}],
    "wrench": {"force": [0, 0, -5], "torque": [0, 0, 0], "point": [0, 0, 0.2]}})";
  const ProgramRun r = run("check-stability " + quoted(write_temp("unbounded", text)));
  ASSERT_EQ(r.exit_code, 0) << r.all;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("margin_status"), "unbounded");
  EXPECT_EQ(j.at("margin").get<double>(), 1e300);
}

TEST(CheckStability, MalformedFilesExitTwoNamingTheKey) {
  struct Case {
    const char* name;
    std::string text;
    std::string expected;
  };
  const std::string tail = R"("wrench": {"force": [0, 0, 0], "torque": [0, 0, 0], "point": [0, 0, 0]}})";
  const std::vector<Case> cases = {
      {"syntax", "{\n \"mass_kg\": 1,\n \"com\": [0, 0 0]\n}", ":3: invalid JSON"},
      {"missing", R"({"com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [], )" + tail,
       "mass_kg: missing required key"},
      {"unknown", R"({"mass_kg": 1, "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [], "extra": 1, )" + tail,
       "extra: unknown key"},
      {"type", R"({"mass_kg": [1], "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [], )" + tail,
       "mass_kg: expected a number"},
      {"negative_mass", R"({"mass_kg": -1, "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [], )" + tail,
       "mass_kg: expected a number >= 0, got -1"},
      {"normal", R"({"mass_kg": 1, "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [{"position": [0, 0, 0], "normal": [0, 0.5, 0.5], "mu": 0.5}], )" + tail,
       "contacts[0].normal: expected a unit vector"},
      {"mu", R"({"mass_kg": 1, "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "mu": -1}], )" + tail,
       "contacts[0].mu: expected a number >= 0, got -1"},
      {"nan", R"({"mass_kg": NaN, "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": [], )" + tail,
       ":1: invalid JSON"},
  };
  for (const Case& c : cases) {
    const std::filesystem::path path = write_temp(c.name, c.text);
    const ProgramRun r = run("check-stability " + quoted(path));
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.all;
    EXPECT_NE(r.all.find(path.string()), std::string::npos) << c.name << ": " << r.all;
    EXPECT_NE(r.all.find(c.expected), std::string::npos) << c.name << ": " << r.all;
    EXPECT_TRUE(r.out.empty()) << c.name << ": " << r.out;
  }
  const ProgramRun missing = run("check-stability " + quoted(kData / "no_such_file.json"));
  EXPECT_EQ(missing.exit_code, 2) << missing.all;
  EXPECT_NE(missing.all.find("cannot open"), std::string::npos) << missing.all;
}

}  // namespace
