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

// A document whose two contacts carry the given bounds and limit_group values (JSON text;
// "" leaves the key out).
std::string grouped_text(const std::string& bound0, const std::string& group0,
                         const std::string& bound1, const std::string& group1) {
  const auto keys = [](const std::string& bound, const std::string& group) {
    std::string out;
    if (!bound.empty()) out += ", \"max_normal_force_N\": " + bound;
    if (!group.empty()) out += ", \"limit_group\": " + group;
    return out;
  };
  return R"({"mass_kg": 1.0, "com": [0.0, 0.0, 0.05], "gravity": [0.0, 0.0, -9.81],
  "contacts": [
    {"position": [0.0, 0.0, 0.0], "normal": [0, 0, 1], "mu": 0.5)" + keys(bound0, group0) + R"(},
    {"position": [0.1, 0.0, 0.0], "normal": [0, 0, 1], "mu": 0.5)" + keys(bound1, group1) + R"(},
    {"position": [-0.1, 0.0, 0.0], "normal": [0, 0, 1], "mu": 0.5}
  ],
  "wrench": {"force": [0, 0, 0], "torque": [0, 0, 0], "point": [0, 0, 0]}
})";
}

TEST(StabilityIo, ReadsLimitGroups) {
  StabilityProblemFile f =
      read_stability_problem(write_temp("groups", grouped_text("4", "3", "4", "3")));
  ASSERT_EQ(f.problem.contacts.size(), 3u);
  EXPECT_EQ(f.problem.contacts[0].limit_group, 3);
  EXPECT_EQ(f.problem.contacts[1].limit_group, 3);
  EXPECT_EQ(f.problem.contacts[2].limit_group, -1);  // absent: ungrouped
  // The group is honoured. 9.81 N at x = 0 on points at x = 0 (g0), 0.1 (g1), -0.1 (e): the
  // moment needs e = g1, so g0 + 2 g1 = 9.81. Each point under 4 N: g1 = 3, g0 = 3.81, held.
  // Sharing 4 N: g0 + g1 <= 4 needs g1 >= 5.81 > 9.81 / 2: not held.
  EXPECT_EQ(check_stability(f.problem, f.settings).status, StabilityStatus::unstable);
  const StabilityProblemFile ungrouped =
      read_stability_problem(write_temp("groups_none", grouped_text("4", "", "4", "")));
  EXPECT_TRUE(check_stability(ungrouped.problem, ungrouped.settings).stable());
  // null is absent; the extremes of the range are accepted; distinct groups are separate.
  f = read_stability_problem(write_temp("groups_null", grouped_text("4", "null", "4", "1000000")));
  EXPECT_EQ(f.problem.contacts[0].limit_group, -1);
  EXPECT_EQ(f.problem.contacts[1].limit_group, 1000000);
  f = read_stability_problem(write_temp("groups_zero", grouped_text("4", "0", "7", "1")));
  EXPECT_EQ(f.problem.contacts[0].limit_group, 0);
  EXPECT_EQ(f.problem.contacts[1].limit_group, 1);
}

TEST(StabilityIo, MalformedLimitGroupsNameTheKeyAndValue) {
  expect_error("group_real", grouped_text("4", "1.5", "4", "1"), "contacts[0].limit_group", "1.5");
  expect_error("group_string", grouped_text("4", "0", "4", "\"pad\""), "contacts[1].limit_group",
               "\"pad\"");
  expect_error("group_negative", grouped_text("4", "-1", "4", "1"), "contacts[0].limit_group", "-1");
  expect_error("group_huge", grouped_text("4", "0", "4", "1000001"), "contacts[1].limit_group",
               "1000001");
  expect_error("group_bool", grouped_text("4", "true", "4", "1"), "contacts[0].limit_group", "true");
  // A member needs a bound: absent or null.
  expect_error("group_no_bound", grouped_text("", "2", "4", "2"), "contacts[0].limit_group",
               "max_normal_force_N");
  expect_error("group_null_bound", grouped_text("4", "2", "null", "2"), "contacts[1].limit_group",
               "max_normal_force_N");
  // Members with different bounds: the second member's bound is named, with both values.
  expect_error("group_mismatch", grouped_text("4", "2", "6.5", "2"), "contacts[1].max_normal_force_N",
               "6.5");
  expect_error("group_mismatch_other", grouped_text("4", "2", "6.5", "2"), "contacts[1].max_normal_force_N",
               "contacts[0] has 4");
}

// Issue 10: the optional per-contact friction point (patch friction).
TEST(StabilityIo, ReadsFrictionPoints) {
  const StabilityProblemFile none = parse_stability_problem(good_text(), "none.json");
  EXPECT_FALSE(none.problem.contacts[0].friction_point_m.has_value());
  const StabilityProblemFile f = parse_stability_problem(
      replaced(R"("mu": 0.5, "max_normal_force_N": null})",
               R"("mu": 0.5, "max_normal_force_N": null, "friction_point": [0.05, 0.04, 0.0]})"),
      "fp.json");
  ASSERT_TRUE(f.problem.contacts[0].friction_point_m.has_value());
  EXPECT_EQ(*f.problem.contacts[0].friction_point_m, Eigen::Vector3d(0.05, 0.04, 0.0));
  EXPECT_FALSE(f.problem.contacts[1].friction_point_m.has_value());
  const StabilityProblemFile n = parse_stability_problem(
      replaced(R"("max_normal_force_N": 20})", R"("max_normal_force_N": 20, "friction_point": null})"),
      "null.json");
  EXPECT_FALSE(n.problem.contacts[1].friction_point_m.has_value());
  // No friction model is read from a problem file: the library's default (a problem file's
  // contacts carry no patches, so every model gives the paper's Eq. 2 for them).
  EXPECT_EQ(n.settings.friction_model, StabilitySettings{}.friction_model);
}

TEST(StabilityIo, MalformedFrictionPointsNameTheKeyAndValue) {
  const std::string from = R"("max_normal_force_N": 20})";
  expect_error("fp_short", replaced(from, R"("max_normal_force_N": 20, "friction_point": [0, 1]})"),
               "contacts[1].friction_point");
  expect_error("fp_string",
               replaced(from, R"("max_normal_force_N": 20, "friction_point": "centre"})"),
               "contacts[1].friction_point", "centre");
  expect_error("fp_huge",
               replaced(from, R"("max_normal_force_N": 20, "friction_point": [0, 1e200, 0]})"),
               "contacts[1].friction_point[1]", "magnitude");
  expect_error("fp_name",
               replaced(from, R"("max_normal_force_N": 20, "friction_points": [0, 0, 0]})"),
               "contacts[1].friction_points");
}

}  // namespace
}  // namespace holdfast
