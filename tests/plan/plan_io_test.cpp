// plan.json (plan_io): exact round trip of a randomised plan, deterministic text, atomic
// writing, the sample plans and fuzz regression inputs, and every kind of malformed file naming
// its key path.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/plan_io.hpp"

namespace holdfast {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- a randomised plan ---------------------------------------------------------------------

class RandomPlan {
 public:
  explicit RandomPlan(std::uint64_t seed) : rng_(seed) {}

  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  Eigen::Vector3d vec3() { return {real(-1, 1), real(-1, 1), real(-1, 1)}; }
  Eigen::Vector3d unit() { return vec3().normalized(); }
  ArmVector arm() {
    ArmVector q;
    for (int i = 0; i < 7; ++i) q[i] = real(-3, 3);
    return q;
  }
  Pose pose() {
    Pose T = Pose::Identity();
    T.translation() = vec3();
    Eigen::Quaterniond q(real(-1, 1), real(-1, 1), real(-1, 1), real(-1, 1));
    T.linear() = q.normalized().toRotationMatrix();
    return T;
  }

  RobotContact robot(Arm arm) {
    RobotContact c;
    c.arm = arm;
    c.kind = integer(0, 1) == 0 ? RobotContactKind::grasp : RobotContactKind::press;
    c.site = integer(0, 50);
    c.mu = real(0, 1);
    c.max_normal_force_N = real(1, 40);
    const int points = c.kind == RobotContactKind::grasp ? 2 : 1;
    for (int i = 0; i < points; ++i) {
      PointContact p;
      p.position_m = vec3();
      p.normal = unit();
      p.mu = c.mu;
      p.max_normal_force_N = c.max_normal_force_N;
      c.points_object.push_back(p);
    }
    return c;
  }

  EnvironmentContact environment() {
    EnvironmentContact c;
    c.support_face = integer(0, 9);
    c.object_face = integer(0, 5);
    const int n = integer(3, 6);
    for (int i = 0; i < n; ++i) c.region_face_m.emplace_back(real(-0.3, 0.3), real(-0.3, 0.3));
    c.mu = real(0, 1);
    c.material = "foam \"board\"/wood\n" + std::to_string(integer(0, 9));
    return c;
  }

  PlannedConfiguration configuration(int candidate) {
    PlannedConfiguration pc;
    pc.candidate = candidate;
    Candidate& q = pc.q;
    q.q_left = arm();
    q.q_right = arm();
    q.T_world_object = pose();
    q.profile.gravity_dir_object = unit();
    const int env = integer(0, 2);
    for (int i = 0; i < env; ++i) q.profile.environment.push_back(environment());
    if (integer(0, 1)) q.profile.robot.push_back(robot(Arm::right));
    if (integer(0, 1)) q.profile.robot.push_back(robot(Arm::left));
    q.gripper_left_m = real(0, 0.04);
    q.gripper_right_m = real(0, 0.04);
    return pc;
  }

  TrajectoryPoint point(double t) {
    TrajectoryPoint p;
    p.t_s = t;
    p.q_left = arm();
    p.q_right = arm();
    p.gripper_left_m = real(0, 0.04);
    p.gripper_right_m = real(0, 0.04);
    p.T_world_object = pose();
    return p;
  }

  Plan plan() {
    Plan plan;
    plan.scene_file = "examples/scenes/stool.yaml";
    plan.scene_name = "stool";
    plan.settings.strategy = "naive";
    plan.settings.resolution = "fine";
    plan.settings.target_count = 1172;
    plan.settings.seed = 18446744073709551615ull;  // largest uint64: must survive
    plan.settings.friction_model = "twist";
    plan.settings.required_margin = 1.2;
    plan.settings.carry_margin = 1.15;
    const int n_ops = 7;
    const char* kinds[] = {"drill", "cut", "insert", "custom"};
    for (int i = 0; i < n_ops; ++i) {
      Operation op;
      op.kind = *operation_kind_from_string(kinds[i % 4]);
      op.label = std::string(kinds[i % 4]) + " " + std::to_string(i + 1);
      op.wrench_tool.force_N = vec3() * 40.0;
      op.wrench_tool.torque_Nm = vec3();
      op.T_object_tool = pose();
      op.tool_length_m = real(0, 0.1);
      op.tool_radius_m = real(0, 0.01);
      plan.operations.push_back(op);
    }
    plan.configurations.push_back(configuration(-1));
    for (int c = 1; c <= 3; ++c) plan.configurations.push_back(configuration(integer(0, 1000)));
    const int bounds[][2] = {{0, 2}, {3, 3}, {4, 6}};
    for (int j = 0; j < 3; ++j) {
      PlanSegment s;
      s.configuration = j + 1;
      s.first_operation = bounds[j][0];
      s.last_operation = bounds[j][1];
      for (int i = s.first_operation; i <= s.last_operation; ++i) s.margins.push_back(real(1, 9));
      plan.segments.push_back(s);
    }
    plan.segments[0].margins[1] = std::numeric_limits<double>::infinity();
    plan.segments[2].margins[0] = -std::numeric_limits<double>::infinity();
    plan.segments[2].margins[2] = std::numeric_limits<double>::quiet_NaN();
    for (int j = 0; j < 3; ++j) {
      Trajectory t;
      t.from = j;
      t.to = j + 1;
      const int steps = j == 1 ? 0 : integer(1, 4);
      for (int k = 0; k < steps; ++k) {
        TrajectoryStep s;
        s.kind = static_cast<StepKind>(integer(0, 4));
        s.arm = integer(0, 1) ? Arm::left : Arm::right;
        if (integer(0, 1)) s.holding.push_back(robot(Arm::left));
        double time = 0.0;
        const int points = integer(1, 5);
        for (int p = 0; p < points; ++p) {
          s.points.push_back(point(time));
          time += p == 0 ? 0.0 : real(0, 0.5);  // includes an equal time
        }
        t.steps.push_back(s);
      }
      plan.trajectories.push_back(t);
    }
    plan.statistics.candidates = 1172;
    plan.statistics.operations = n_ops;
    plan.statistics.configuration_changes = 3;
    plan.statistics.baseline_changes = -1;
    plan.statistics.stability_solves = 12345678901LL;
    plan.statistics.removed_links = 2;
    plan.statistics.searches = 3;
    plan.statistics.motions = 9;
    plan.statistics.trajectory_duration_s = real(0, 100);
    plan.complete = false;
    plan.incomplete_reason = "motion budget (2 s) ran out";
    return plan;
  }

 private:
  std::mt19937_64 rng_;
};

// ---- field-by-field comparison ---------------------------------------------------------------

// Bit-exact for every double except a pose's rotation, stored as a quaternion: the matrix
// read back is the normalised quaternion's, within a few ulp of the original (measured: at
// most 1.1e-15 = 5 ulp of 1 over these plans).
void expect_pose(const Pose& a, const Pose& b, const std::string& where) {
  EXPECT_EQ(a.translation(), b.translation()) << where;
  EXPECT_LE((a.linear() - b.linear()).cwiseAbs().maxCoeff(), 4e-15) << where;
}

void expect_same_double(double a, double b, const std::string& where) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b)) << where;
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

void expect_robot(const RobotContact& a, const RobotContact& b, const std::string& where) {
  EXPECT_EQ(a.arm, b.arm) << where;
  EXPECT_EQ(a.kind, b.kind) << where;
  EXPECT_EQ(a.site, b.site) << where;
  EXPECT_EQ(a.mu, b.mu) << where;
  EXPECT_EQ(a.max_normal_force_N, b.max_normal_force_N) << where;
  ASSERT_EQ(a.points_object.size(), b.points_object.size()) << where;
  for (std::size_t i = 0; i < a.points_object.size(); ++i) {
    EXPECT_EQ(a.points_object[i].position_m, b.points_object[i].position_m) << where;
    EXPECT_EQ(a.points_object[i].normal, b.points_object[i].normal) << where;
    EXPECT_EQ(a.points_object[i].mu, b.points_object[i].mu) << where;
    EXPECT_EQ(a.points_object[i].max_normal_force_N, b.points_object[i].max_normal_force_N)
        << where;
  }
}

void expect_same_plan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.schema_version, b.schema_version);
  EXPECT_EQ(a.scene_file, b.scene_file);
  EXPECT_EQ(a.scene_name, b.scene_name);
  EXPECT_EQ(a.settings.strategy, b.settings.strategy);
  EXPECT_EQ(a.settings.resolution, b.settings.resolution);
  EXPECT_EQ(a.settings.target_count, b.settings.target_count);
  EXPECT_EQ(a.settings.seed, b.settings.seed);
  EXPECT_EQ(a.settings.friction_model, b.settings.friction_model);
  EXPECT_EQ(a.settings.required_margin, b.settings.required_margin);
  EXPECT_EQ(a.settings.carry_margin, b.settings.carry_margin);
  EXPECT_EQ(a.complete, b.complete);
  EXPECT_EQ(a.incomplete_reason, b.incomplete_reason);
  ASSERT_EQ(a.operations.size(), b.operations.size());
  for (std::size_t i = 0; i < a.operations.size(); ++i) {
    const std::string w = "operations[" + std::to_string(i) + "]";
    EXPECT_EQ(a.operations[i].kind, b.operations[i].kind) << w;
    EXPECT_EQ(a.operations[i].label, b.operations[i].label) << w;
    EXPECT_EQ(a.operations[i].wrench_tool.force_N, b.operations[i].wrench_tool.force_N) << w;
    EXPECT_EQ(a.operations[i].wrench_tool.torque_Nm, b.operations[i].wrench_tool.torque_Nm) << w;
    expect_pose(a.operations[i].T_object_tool, b.operations[i].T_object_tool, w);
    EXPECT_EQ(a.operations[i].tool_length_m, b.operations[i].tool_length_m) << w;
    EXPECT_EQ(a.operations[i].tool_radius_m, b.operations[i].tool_radius_m) << w;
  }
  ASSERT_EQ(a.configurations.size(), b.configurations.size());
  for (std::size_t i = 0; i < a.configurations.size(); ++i) {
    const std::string w = "configurations[" + std::to_string(i) + "]";
    const Candidate& qa = a.configurations[i].q;
    const Candidate& qb = b.configurations[i].q;
    EXPECT_EQ(a.configurations[i].candidate, b.configurations[i].candidate) << w;
    EXPECT_EQ(qa.q_left, qb.q_left) << w;
    EXPECT_EQ(qa.q_right, qb.q_right) << w;
    EXPECT_EQ(qa.gripper_left_m, qb.gripper_left_m) << w;
    EXPECT_EQ(qa.gripper_right_m, qb.gripper_right_m) << w;
    expect_pose(qa.T_world_object, qb.T_world_object, w);
    EXPECT_EQ(qa.profile.gravity_dir_object, qb.profile.gravity_dir_object) << w;
    ASSERT_EQ(qa.profile.environment.size(), qb.profile.environment.size()) << w;
    for (std::size_t k = 0; k < qa.profile.environment.size(); ++k) {
      const EnvironmentContact& ea = qa.profile.environment[k];
      const EnvironmentContact& eb = qb.profile.environment[k];
      EXPECT_EQ(ea.support_face, eb.support_face) << w;
      EXPECT_EQ(ea.object_face, eb.object_face) << w;
      EXPECT_EQ(ea.region_face_m, eb.region_face_m) << w;
      EXPECT_EQ(ea.mu, eb.mu) << w;
      EXPECT_EQ(ea.material, eb.material) << w;
    }
    ASSERT_EQ(qa.profile.robot.size(), qb.profile.robot.size()) << w;
    for (std::size_t k = 0; k < qa.profile.robot.size(); ++k)
      expect_robot(qa.profile.robot[k], qb.profile.robot[k], w);
  }
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t j = 0; j < a.segments.size(); ++j) {
    EXPECT_EQ(a.segments[j].configuration, b.segments[j].configuration);
    EXPECT_EQ(a.segments[j].first_operation, b.segments[j].first_operation);
    EXPECT_EQ(a.segments[j].last_operation, b.segments[j].last_operation);
    ASSERT_EQ(a.segments[j].margins.size(), b.segments[j].margins.size());
    for (std::size_t k = 0; k < a.segments[j].margins.size(); ++k)
      expect_same_double(a.segments[j].margins[k], b.segments[j].margins[k], "margin");
  }
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (std::size_t j = 0; j < a.trajectories.size(); ++j) {
    const Trajectory& ta = a.trajectories[j];
    const Trajectory& tb = b.trajectories[j];
    EXPECT_EQ(ta.from, tb.from);
    EXPECT_EQ(ta.to, tb.to);
    ASSERT_EQ(ta.steps.size(), tb.steps.size());
    for (std::size_t k = 0; k < ta.steps.size(); ++k) {
      const std::string w = "trajectories[" + std::to_string(j) + "].steps[" +
                            std::to_string(k) + "]";
      EXPECT_EQ(ta.steps[k].kind, tb.steps[k].kind) << w;
      EXPECT_EQ(ta.steps[k].arm, tb.steps[k].arm) << w;
      ASSERT_EQ(ta.steps[k].holding.size(), tb.steps[k].holding.size()) << w;
      for (std::size_t h = 0; h < ta.steps[k].holding.size(); ++h)
        expect_robot(ta.steps[k].holding[h], tb.steps[k].holding[h], w);
      ASSERT_EQ(ta.steps[k].points.size(), tb.steps[k].points.size()) << w;
      for (std::size_t p = 0; p < ta.steps[k].points.size(); ++p) {
        const TrajectoryPoint& pa = ta.steps[k].points[p];
        const TrajectoryPoint& pb = tb.steps[k].points[p];
        EXPECT_EQ(pa.t_s, pb.t_s) << w;
        EXPECT_EQ(pa.q_left, pb.q_left) << w;
        EXPECT_EQ(pa.q_right, pb.q_right) << w;
        EXPECT_EQ(pa.gripper_left_m, pb.gripper_left_m) << w;
        EXPECT_EQ(pa.gripper_right_m, pb.gripper_right_m) << w;
        expect_pose(pa.T_world_object, pb.T_world_object, w);
      }
    }
  }
  const PlanStatistics& sa = a.statistics;
  const PlanStatistics& sb = b.statistics;
  EXPECT_EQ(sa.candidates, sb.candidates);
  EXPECT_EQ(sa.operations, sb.operations);
  EXPECT_EQ(sa.configuration_changes, sb.configuration_changes);
  EXPECT_EQ(sa.baseline_changes, sb.baseline_changes);
  EXPECT_EQ(sa.stability_solves, sb.stability_solves);
  EXPECT_EQ(sa.removed_links, sb.removed_links);
  EXPECT_EQ(sa.searches, sb.searches);
  EXPECT_EQ(sa.motions, sb.motions);
  EXPECT_EQ(sa.trajectory_duration_s, sb.trajectory_duration_s);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// ---- round trip and determinism -------------------------------------------------------------

TEST(PlanIo, RandomisedPlansRoundTripFieldByField) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Plan plan = RandomPlan(seed).plan();
    const std::string text = plan_to_json(plan);
    const Plan back = parse_plan(text, "random.json");
    expect_same_plan(plan, back);
    // A second round trip stays within the same bounds (rotation errors do not grow).
    expect_same_plan(back, parse_plan(plan_to_json(back), "again.json"));
  }
}

TEST(PlanIo, TextIsDeterministicAndHoldsNoWallClockFigures) {
  Plan plan = RandomPlan(7).plan();
  const std::string a = plan_to_json(plan);
  plan.statistics.total_s = 12.5;
  plan.statistics.stage_times = {{"sample", 1.25}, {"motion", 3.5}};
  const std::string b = plan_to_json(plan);
  EXPECT_EQ(a, b);  // timings are not written
  EXPECT_EQ(a, plan_to_json(RandomPlan(7).plan()));
  EXPECT_NE(a, plan_to_json(RandomPlan(8).plan()));
  EXPECT_EQ(a.find("total_s"), std::string::npos);
  EXPECT_EQ(a.find("stage_times"), std::string::npos);
  EXPECT_EQ(a.back(), '\n');
  const Plan back = parse_plan(a, "x.json");
  EXPECT_EQ(back.statistics.total_s, 0.0);
  EXPECT_TRUE(back.statistics.stage_times.empty());
  // Fixed key order at the top level.
  const json doc = json::parse(a);
  EXPECT_LT(a.find("\"schema_version\""), a.find("\"scene\""));
  EXPECT_LT(a.find("\"configurations\""), a.find("\"segments\""));
  EXPECT_LT(a.find("\"segments\""), a.find("\"trajectories\""));
  EXPECT_EQ(doc["schema_version"], kPlanSchemaVersion);
  EXPECT_EQ(doc["settings"]["seed"].get<std::uint64_t>(), 18446744073709551615ull);
}

TEST(PlanIo, PoseIsPositionAndUnitQuaternionXyzw) {
  Plan plan = RandomPlan(3).plan();
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(0.5, -0.25, 0.75);
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  plan.configurations[1].q.T_world_object = T;
  const json doc = json::parse(plan_to_json(plan));
  const json& pose = doc["configurations"][1]["object_pose"];
  EXPECT_EQ(pose["position"], json::parse("[0.5, -0.25, 0.75]"));
  const std::vector<double> q = pose["quaternion"].get<std::vector<double>>();
  ASSERT_EQ(q.size(), 4u);
  EXPECT_NEAR(q[0], 0.0, 1e-15);
  EXPECT_NEAR(q[1], 0.0, 1e-15);
  EXPECT_NEAR(q[2], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(doc["configurations"][1]["contacts"].size(),
            plan.configurations[1].q.profile.environment.size() +
                plan.configurations[1].q.profile.robot.size());
}

TEST(PlanIo, QuaternionIsNormalisedOnRead) {
  json doc = json::parse(plan_to_json(RandomPlan(4).plan()));
  doc["configurations"][0]["object_pose"]["quaternion"] = json::parse("[0, 0, 2, 2]");
  const Plan plan = parse_plan(doc.dump(), "q.json");
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LE((plan.configurations[0].q.T_world_object.linear() - expected).cwiseAbs().maxCoeff(),
            1e-15);
}

TEST(PlanIo, WritesAtomicallyAndReadsBack) {
  const fs::path dir = fs::path(::testing::TempDir()) / "holdfast_plan_io";
  fs::create_directories(dir);
  const fs::path path = dir / "plan.json";
  const Plan plan = RandomPlan(11).plan();
  write_plan_file(plan, path);
  EXPECT_EQ(read_text(path), plan_to_json(plan));
  expect_same_plan(plan, read_plan_file(path));
  // A failing write (missing folder) throws InputError and leaves nothing behind.
  EXPECT_THROW(write_plan_file(plan, dir / "no_such_folder" / "plan.json"), InputError);
  try {
    (void)read_plan_file(dir / "missing.json");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
}

// ---- the sample plans and the fuzz regression inputs ----------------------------------------

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(PlanIo, SamplePlansParseAndRoundTrip) {
  const std::vector<fs::path> files = files_in(fs::path(HOLDFAST_TEST_DATA_DIR) / "plan");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const Plan plan = read_plan_file(file);
    EXPECT_FALSE(plan.configurations.empty());
    // Written by plan_to_json; read, written and read again: the same plan.
    expect_same_plan(plan, parse_plan(plan_to_json(plan), file.filename().string()));
  }
}

TEST(PlanIo, FuzzRegressionInputsParseOrThrowInputError) {
  const fs::path dir = fs::path(HOLDFAST_TEST_DATA_DIR) / "fuzz" / "plan";
  const std::vector<fs::path> files = files_in(dir);
  ASSERT_FALSE(files.empty());
  int rejected = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string name = file.filename().string();
    try {
      (void)parse_plan(read_text(file), name);
    } catch (const InputError& e) {
      ++rejected;
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "non-InputError exception: " << e.what();
    }
  }
  EXPECT_GE(rejected, 1);
}

// ---- malformed files -------------------------------------------------------------------------

json good_doc() { return json::parse(plan_to_json(RandomPlan(5).plan())); }

void expect_error(const std::string& text, const std::string& key, const std::string& also = "") {
  try {
    (void)parse_plan(text, "bad.json");
    ADD_FAILURE() << key << ": expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.key(), key) << e.what();
    if (!also.empty()) EXPECT_NE(std::string(e.what()).find(also), std::string::npos) << e.what();
  }
}

void expect_error(const json& doc, const std::string& key, const std::string& also = "") {
  expect_error(doc.dump(), key, also);
}

TEST(PlanIo, RejectsAnotherSchemaVersionNamingBoth) {
  json doc = good_doc();
  doc["schema_version"] = 2;
  expect_error(doc, "schema_version", "version 1, the file has 2");
  doc.erase("schema_version");
  expect_error(doc, "schema_version", "missing");
}

TEST(PlanIo, RejectsWrongTypesAndNonFiniteNumbersNamingThePath) {
  json doc = good_doc();
  doc["configurations"][2]["left"][3] = "x";
  expect_error(doc, "configurations[2].left[3]", "expected a number, got \"x\"");
  doc = good_doc();
  doc["configurations"][2]["left"].erase(6);
  expect_error(doc, "configurations[2].left", "array of 7 numbers");
  // 1e999 overflows a double: nlohmann reports it while parsing.
  std::string text = good_doc().dump();
  const auto at = text.find("\"trajectory_duration_s\":");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + std::string("\"trajectory_duration_s\":").size(), "1e999,\"x\":");
  expect_error(text, "", "invalid JSON");
  doc = good_doc();
  doc["operations"][0]["force_N"][1] = nullptr;
  expect_error(doc, "operations[0].force_N[1]", "expected a number");
  doc = good_doc();
  doc["statistics"]["searches"] = 1.5;
  expect_error(doc, "statistics.searches", "integer");
  doc = good_doc();
  doc["complete"] = 1;
  expect_error(doc, "complete", "true or false");
  doc = good_doc();
  doc["settings"]["seed"] = -1;
  expect_error(doc, "settings.seed", ">= 0");
  doc = good_doc();
  doc["settings"]["strategy"] = "greedy";
  expect_error(doc, "settings.strategy", "\"greedy\"");
  doc = good_doc();
  doc["settings"]["friction_model"] = "soft";
  expect_error(doc, "settings.friction_model", "\"soft\"");
  doc = good_doc();
  doc["settings"]["friction_model"] = 3;
  expect_error(doc, "settings.friction_model", "string");
  doc = good_doc();
  doc["settings"]["required_margin"] = 0.5;
  expect_error(doc, "settings.required_margin", ">= 1");
  doc = good_doc();
  doc["settings"]["carry_margin"] = 0.9;
  expect_error(doc, "settings.carry_margin", ">= 1");
  doc = good_doc();
  doc["settings"]["carry_margin"] = "strong";
  expect_error(doc, "settings.carry_margin", "\"strong\"");
  doc = good_doc();
  doc["segments"][0]["margins"][0] = "infinite";
  expect_error(doc, "segments[0].margins[0]", "\"infinite\"");
}

// settings.friction_model is optional: plans written before it read with it empty, and an
// empty one is not written (so such a plan, written again, still reads).
TEST(PlanIo, TheFrictionModelIsOptional) {
  json doc = good_doc();
  ASSERT_EQ(doc["settings"]["friction_model"], "twist");
  doc["settings"].erase("friction_model");
  const Plan old = parse_plan(doc.dump(), "old.json");
  EXPECT_EQ(old.settings.friction_model, "");
  const json again = json::parse(plan_to_json(old));
  EXPECT_FALSE(again["settings"].contains("friction_model"));
  EXPECT_EQ(parse_plan(again.dump(), "again.json").settings.friction_model, "");
}

// settings.required_margin is optional too: plans written before it planned at margin 1.
TEST(PlanIo, TheRequiredMarginIsOptional) {
  json doc = good_doc();
  ASSERT_EQ(doc["settings"]["required_margin"], 1.2);
  doc["settings"].erase("required_margin");
  EXPECT_EQ(parse_plan(doc.dump(), "old.json").settings.required_margin, 1.0);
}

// settings.carry_margin is optional: plans written before it read without one, and none is
// written for them.
TEST(PlanIo, TheCarryMarginIsOptional) {
  json doc = good_doc();
  ASSERT_EQ(doc["settings"]["carry_margin"], 1.15);
  doc["settings"].erase("carry_margin");
  const Plan old = parse_plan(doc.dump(), "old.json");
  EXPECT_FALSE(old.settings.carry_margin.has_value());
  EXPECT_FALSE(json::parse(plan_to_json(old))["settings"].contains("carry_margin"));
}

TEST(PlanIo, RejectsUnknownAndMissingKeys) {
  json doc = good_doc();
  doc["configurations"][1]["colour"] = "red";
  expect_error(doc, "configurations[1].colour", "unknown key");
  doc = good_doc();
  doc["extra"] = 1;
  expect_error(doc, "extra", "unknown key");
  doc = good_doc();
  doc["statistics"]["total_s"] = 1.0;  // timings are never stored
  expect_error(doc, "statistics.total_s", "unknown key");
  doc = good_doc();
  doc["trajectories"][0]["steps"][0]["points"][0].erase("object_pose");
  expect_error(doc, "trajectories[0].steps[0].points[0].object_pose", "missing");
  expect_error(std::string("[1, 2]"), "(document)", "expected an object");
}

TEST(PlanIo, RejectsBadPosesContactsAndModes) {
  json doc = good_doc();
  doc["configurations"][0]["object_pose"]["quaternion"] = json::parse("[0, 0, 0, 0]");
  expect_error(doc, "configurations[0].object_pose.quaternion", "non-zero quaternion");
  doc = good_doc();
  doc["configurations"][0]["gravity_direction_object"] = json::parse("[0, 0, -2]");
  expect_error(doc, "configurations[0].gravity_direction_object", "unit vector");
  // The generated plan (seed 5) has a robot contact in configuration 1 or 2; find one.
  doc = good_doc();
  bool found = false;
  for (std::size_t i = 0; i < doc["configurations"].size() && !found; ++i) {
    json& contacts = doc["configurations"][i]["contacts"];
    for (std::size_t k = 0; k < contacts.size() && !found; ++k) {
      if (contacts[k]["kind"] == "environment") continue;
      found = true;
      const std::string arm = contacts[k]["arm"];
      const std::string base = "configurations[" + std::to_string(i) + "]";
      json mode_doc = doc;
      mode_doc["configurations"][i][arm + "_gripper"]["mode"] = "open";
      expect_error(mode_doc, base + "." + arm + "_gripper.mode", "the contacts say");
      json twice = doc;
      twice["configurations"][i]["contacts"].push_back(contacts[k]);
      expect_error(twice, base + ".contacts[" + std::to_string(contacts.size()) + "].arm",
                   "at most one per arm");
      json kind = doc;
      kind["configurations"][i]["contacts"][k]["kind"] = "glue";
      expect_error(kind, base + ".contacts[" + std::to_string(k) + "].kind", "\"glue\"");
      json points = doc;
      points["configurations"][i]["contacts"][k]["points"] = json::array();
      expect_error(points, base + ".contacts[" + std::to_string(k) + "].points", "at least one");
    }
  }
  EXPECT_TRUE(found);
}

TEST(PlanIo, RejectsSegmentsThatDoNotCoverTheOperationsInOrder) {
  json doc = good_doc();
  doc["segments"][1]["first_operation"] = 4;  // a gap at 3
  expect_error(doc, "segments[1].first_operation", "expected 3");
  doc = good_doc();
  doc["segments"][1]["configuration"] = 9;
  expect_error(doc, "segments[1].configuration", "[1, 3]");
  doc = good_doc();
  doc["segments"][2]["margins"].erase(0);
  expect_error(doc, "segments[2].margins", "expected 3 margins");
  doc = good_doc();
  doc["segments"][2]["last_operation"] = 7;
  expect_error(doc, "segments[2].last_operation", "[4, 6]");
  doc = good_doc();
  doc["segments"].erase(2);
  doc["complete"] = true;
  expect_error(doc, "segments", "all 7 operations");
}

TEST(PlanIo, RejectsTrajectoriesOutOfOrderAndDecreasingTimes) {
  json doc = good_doc();
  doc["trajectories"][1]["from"] = 0;
  expect_error(doc, "trajectories[1].from", "expected 1, got 0");
  doc = good_doc();
  doc["trajectories"][2]["to"] = 2;
  expect_error(doc, "trajectories[2].to", "expected 3, got 2");
  doc = good_doc();
  doc["trajectories"].push_back(doc["trajectories"][0]);
  expect_error(doc, "trajectories", "expected 3 trajectories");
  doc = good_doc();
  doc["trajectories"][0]["steps"][0]["points"] = json::array();
  expect_error(doc, "trajectories[0].steps[0].points", "at least one point");
  doc = good_doc();
  json& points = doc["trajectories"][0]["steps"][0]["points"];
  points.push_back(points[0]);
  points.push_back(points[0]);
  points[points.size() - 2]["t"] = 5.0;
  points[points.size() - 1]["t"] = 4.0;
  expect_error(doc, "trajectories[0].steps[0].points[" + std::to_string(points.size() - 1) +
                        "].t",
               "must not decrease");
  doc = good_doc();
  doc["trajectories"][0]["steps"][0]["kind"] = "teleport";
  expect_error(doc, "trajectories[0].steps[0].kind", "\"teleport\"");
}

// A hostile nesting (tests/data/fuzz/plan/deep_nesting.json: 100,000 brackets where a
// configuration belongs) is rejected with a short message, not a stack overflow.
TEST(PlanIo, DeepNestingIsRejectedWithAShortMessage) {
  const std::string text =
      read_text(fs::path(HOLDFAST_TEST_DATA_DIR) / "fuzz" / "plan" / "deep_nesting.json");
  ASSERT_GT(text.size(), 200000u);
  try {
    (void)parse_plan(text, "deep.json");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "configurations[0]");
    EXPECT_LT(std::string(e.what()).size(), 200u) << e.what();
  }
}

// Invalid UTF-8 in a string does not make the writer throw.
TEST(PlanIo, InvalidUtf8InALabelIsReplacedNotThrown) {
  Plan plan = RandomPlan(2).plan();
  plan.operations[0].label = std::string("cut \xff\xfe 1");
  std::string text;
  EXPECT_NO_THROW(text = plan_to_json(plan));
  const Plan back = parse_plan(text, "utf8.json");
  EXPECT_EQ(back.operations[0].label, "cut \xef\xbf\xbd\xef\xbf\xbd 1");  // two U+FFFD
}

TEST(PlanIo, SyntaxErrorsNameTheLine) {
  try {
    (void)parse_plan("{\n  \"schema_version\": 1,\n  oops\n}", "syntax.json");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("syntax.json:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
