// PROBLEM.json reader: a good file, and every kind of malformed file naming its key.

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

const std::string kData = std::string(HOLDFAST_TEST_DATA_DIR) + "/stability";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/holdfast_stability_" + name + ".json";
  std::ofstream(path) << text;
  return path;
}

// A valid document with one field replaced by `replace_from` -> `replace_to`.
std::string good_text() {
  return R"({
  "mass_kg": 1.0,
  "com": [0.0, 0.0, 0.05],
  "gravity": [0.0, 0.0, -9.81],
  "friction_edges": 8,
  "contacts": [
    {"position": [0.1, 0.1, 0.0], "normal": [0, 0, 1], "mu": 0.5, "max_normal_force_N": null},
    {"position": [-0.1, 0.1, 0.0], "normal": [0, 0, 1], "mu": 0.5, "max_normal_force_N": 20}
  ],
  "wrench": {"force": [1, 0, 0], "torque": [0, 0, 0], "point": [0, 0, 0]}
})";
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = good_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expect_error(const std::string& name, const std::string& text, const std::string& key,
                  const std::string& also = "") {
  const std::string path = write_temp(name, text);
  try {
    (void)read_stability_problem(path);
    ADD_FAILURE() << name << ": expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << name;
    EXPECT_EQ(e.key(), key) << name << ": " << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    if (!also.empty()) EXPECT_NE(what.find(also), std::string::npos) << name << ": " << what;
  }
}

TEST(StabilityIo, ReadsTheExampleFile) {
  const StabilityProblemFile f = read_stability_problem(kData + "/box_push.json");
  EXPECT_DOUBLE_EQ(f.problem.mass_kg, 1.0);
  EXPECT_EQ(f.settings.friction_edges, 8);
  ASSERT_EQ(f.problem.contacts.size(), 4u);
  EXPECT_FALSE(f.problem.contacts[0].max_normal_force_N.has_value());
  EXPECT_DOUBLE_EQ(f.problem.contacts[3].position_m.y(), 0.1);
  EXPECT_DOUBLE_EQ(f.problem.wrench_at_point.force_N.x(), 2.4525);
  const StabilityResult r = check_stability(f.problem, f.settings, {true, true});
  EXPECT_TRUE(r.stable());
  EXPECT_NEAR(r.margin, 2.0, 1e-9);
}

TEST(StabilityIo, ReadsBoundsAndOptionalEdges) {
  const StabilityProblemFile f =
      read_stability_problem(write_temp("good", replaced("\"friction_edges\": 8,\n", "")));
  EXPECT_EQ(f.settings.friction_edges, StabilitySettings{}.friction_edges);
  ASSERT_TRUE(f.problem.contacts[1].max_normal_force_N.has_value());
  EXPECT_DOUBLE_EQ(*f.problem.contacts[1].max_normal_force_N, 20.0);
}

TEST(StabilityIo, BadJsonNamesTheLine) {
  const std::string path = write_temp("syntax", "{\n  \"mass_kg\": 1.0,\n  \"com\": [0, 0,, 0]\n}");
  try {
    (void)read_stability_problem(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("column"), std::string::npos) << e.what();
  }
}

TEST(StabilityIo, MissingFile) {
  EXPECT_THROW((void)read_stability_problem(kData + "/does_not_exist.json"), InputError);
}

TEST(StabilityIo, MalformedFilesNameTheKey) {
  expect_error("missing_mass", replaced("\"mass_kg\": 1.0,", ""), "mass_kg", "missing");
  expect_error("unknown_top", replaced("\"mass_kg\": 1.0,", "\"mass_kg\": 1.0, \"colour\": 1,"),
               "colour", "unknown key");
  expect_error("negative_mass", replaced("\"mass_kg\": 1.0", "\"mass_kg\": -2"), "mass_kg", "-2");
  expect_error("string_mass", replaced("\"mass_kg\": 1.0", "\"mass_kg\": \"heavy\""), "mass_kg",
               "\"heavy\"");
  expect_error("short_com", replaced("[0.0, 0.0, 0.05]", "[0.0, 0.05]"), "com", "3 numbers");
  expect_error("huge", replaced("[0.0, 0.0, -9.81]", "[0.0, 0.0, -1e999]"), "", "overflow");
  expect_error("edges", replaced("\"friction_edges\": 8", "\"friction_edges\": 2"),
               "friction_edges", "2");
  expect_error("edges_real", replaced("\"friction_edges\": 8", "\"friction_edges\": 8.5"),
               "friction_edges");
  expect_error("normal", replaced("\"normal\": [0, 0, 1], \"mu\": 0.5, \"max_normal_force_N\": 20",
                                  "\"normal\": [0, 0, 2], \"mu\": 0.5, \"max_normal_force_N\": 20"),
               "contacts[1].normal", "unit vector");
  expect_error("mu", replaced("\"mu\": 0.5, \"max_normal_force_N\": null",
                              "\"mu\": -0.5, \"max_normal_force_N\": null"),
               "contacts[0].mu", "-0.5");
  expect_error("limit", replaced("\"max_normal_force_N\": 20", "\"max_normal_force_N\": -1"),
               "contacts[1].max_normal_force_N", "-1");
  expect_error("contact_key", replaced("\"mu\": 0.5, \"max_normal_force_N\": 20",
                                       "\"mu\": 0.5, \"max_normal_force_N\": 20, \"mew\": 1"),
               "contacts[1].mew", "unknown key");
  expect_error("contact_missing", replaced("\"position\": [0.1, 0.1, 0.0], ", ""),
               "contacts[0].position", "missing");
  expect_error("contacts_type",
               R"({"mass_kg": 1, "com": [0, 0, 0], "gravity": [0, 0, -9.81], "contacts": 5,
                   "wrench": {"force": [0, 0, 0], "torque": [0, 0, 0], "point": [0, 0, 0]}})",
               "contacts", "array");
  expect_error("wrench_missing", replaced("\"torque\": [0, 0, 0], ", ""), "wrench.torque",
               "missing");
  expect_error("wrench_key", replaced("\"point\": [0, 0, 0]", "\"point\": [0, 0, 0], \"at\": 1"),
               "wrench.at", "unknown key");
  expect_error("wrench_type", replaced("\"force\": [1, 0, 0]", "\"force\": [1, \"x\", 0]"),
               "wrench.force[1]", "number");
  expect_error("not_object", "[1, 2, 3]", "(document)", "object");
}

}  // namespace
}  // namespace holdfast
