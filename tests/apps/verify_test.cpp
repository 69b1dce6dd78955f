// `holdfast verify` run as a user would, on tests/data/verify/overhang_plan.json: rectangle_cut's
// board overhanging a table edge, a fingertip pressing it (QP margin about 2.3) against a 40 N
// push on the overhang, reached from q0 by one press step. The plan names its scene relatively
// ("overhang.yaml", beside the plan).

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/program.hpp"

namespace holdfast::test {
namespace {

const std::string kData = std::string(HOLDFAST_TEST_DATA_DIR) + "/verify/";
const std::string kPlan = kData + "overhang_plan.json";

std::string temp_path(const std::string& name) {
  return "/tmp/holdfast_verify_test_" + std::to_string(::getpid()) + "_" + name;
}

TEST(VerifyCommand, AStablePlanExits0AndWritesTheJsonReport) {
  const std::string json = temp_path("report.json");
  const ProgramRun r = run_holdfast("verify '" + kPlan + "' --json '" + json + "'");
  EXPECT_EQ(r.exit_code, 0) << r.all;
  EXPECT_TRUE(contains(r.out, "push down")) << r.out;
  EXPECT_TRUE(contains(r.out, "STABLE: 1 operations (0 unstable), 1 motion steps (0 unstable; 0 slides, 0 of them unstable; 0 not replayed)")) << r.out;
  std::ifstream in(json);
  ASSERT_TRUE(in.good()) << json;
  const nlohmann::json report = nlohmann::json::parse(in);
  std::remove(json.c_str());
  EXPECT_EQ(report["schema_version"], 1);
  EXPECT_EQ(report["force_scale"], 1.0);
  EXPECT_EQ(report["all_stable"], true);
  ASSERT_EQ(report["operations"].size(), 1u);
  const auto& op = report["operations"][0];
  EXPECT_EQ(op["configuration"], 1);
  EXPECT_EQ(op["operation"], 0);
  EXPECT_EQ(op["label"], "push down");
  EXPECT_NEAR(op["planned_margin"].get<double>(), 2.31, 0.05);
  EXPECT_LT(op["drift_m"].get<double>(), 2e-3);
  EXPECT_EQ(op["stable"], true);
  ASSERT_EQ(report["motions"].size(), 1u);
  EXPECT_EQ(report["motions"][0]["kind"], "press");
  EXPECT_EQ(report["motions"][0]["arm"], "left");
  EXPECT_EQ(report["motions"][0]["stable"], true);
  EXPECT_EQ(report["motions"][0]["slide"], false);
  EXPECT_EQ(report["motions"][0]["replayed"], true);
  EXPECT_GE(report["motions"][0]["max_drift_m"].get<double>(),
            report["motions"][0]["drift_m"].get<double>());
  EXPECT_GT(report["simulated_s"].get<double>(), 1.0);
  EXPECT_GT(report["counts"]["rhs_evaluations"].get<long>(), 0);
  EXPECT_GT(report["counts"]["steps"].get<long>(), 0);
  EXPECT_TRUE(report["wall_s"].is_number());
}

TEST(VerifyCommand, ForcesScaledBeyondTheMarginExit1) {
  const ProgramRun r = run_holdfast("verify '" + kPlan + "' --scale-forces 5");
  EXPECT_EQ(r.exit_code, 1) << r.all;
  EXPECT_TRUE(contains(r.out, "UNSTABLE")) << r.out;
}

TEST(VerifyCommand, BadInputExits2NamingTheProblem) {
  ProgramRun r = run_holdfast("verify /nonexistent/plan.json");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.err, "/nonexistent/plan.json")) << r.err;

  r = run_holdfast("verify '" + kPlan + "' --scale-forces -1");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.err, "--scale-forces")) << r.err;

  r = run_holdfast("verify '" + kPlan + "' --scene /nonexistent/scene.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.err, "/nonexistent/scene.yaml")) << r.err;

  // The plan copied elsewhere: its relative scene is found neither beside it nor here.
  const std::string moved = temp_path("plan.json");
  {
    std::ifstream in(kPlan);
    std::ofstream out(moved);
    out << in.rdbuf();
  }
  r = run_holdfast("verify '" + moved + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.err, "overhang.yaml")) << r.err;
  // --scene makes it usable again.
  r = run_holdfast("verify '" + moved + "' --scene '" + kData + "overhang.yaml'");
  EXPECT_EQ(r.exit_code, 0) << r.all;
  std::remove(moved.c_str());

  // Another scene's file: refused before anything is simulated.
  const std::string other =
      std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/rectangle_cut.yaml";
  r = run_holdfast("verify '" + kPlan + "' --scene '" + other + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.err, "the plan has 1 operations, the scene's task 20")) << r.err;
  EXPECT_TRUE(contains(r.err, "rectangle_cut.yaml")) << r.err;
  EXPECT_FALSE(contains(r.out, "STABLE")) << r.out;
}

}  // namespace
}  // namespace holdfast::test
