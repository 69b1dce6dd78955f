// Runs `holdfast fk` (HOLDFAST_EXE) as a user would and checks its JSON and exit codes.

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/program.hpp"

namespace {

using holdfast::test::contains;
using holdfast::test::ProgramRun;
using holdfast::test::run_holdfast;

ProgramRun run_fk(const std::string& arguments) { return run_holdfast("fk " + arguments); }


const std::string kBaxter = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";

// The numbers of the JSON array after "key": [.
std::vector<double> array_of(const std::string& json, const std::string& key) {
  std::vector<double> values;
  std::size_t at = json.find("\"" + key + "\":[");
  if (at == std::string::npos) return values;
  at = json.find('[', at) + 1;
  const std::size_t end = json.find(']', at);
  std::string body = json.substr(at, end - at);
  std::size_t start = 0;
  while (start < body.size()) {
    std::size_t comma = body.find(',', start);
    if (comma == std::string::npos) comma = body.size();
    values.push_back(std::stod(body.substr(start, comma - start)));
    start = comma + 1;
  }
  return values;
}

TEST(Fk, PrintsOneJsonObjectForTheLeftHandAtZero) {
  const ProgramRun r = run_fk("--urdf '" + kBaxter + "' --link left_hand");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  // Exactly one line, one object, keys in order.
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  EXPECT_EQ(r.out.rfind("{\"link\":\"left_hand\",\"position\":[", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("],\"quaternion_xyzw\":["), std::string::npos) << r.out;
  const std::vector<double> p = array_of(r.out, "position");
  const std::vector<double> quat = array_of(r.out, "quaternion_xyzw");
  ASSERT_EQ(p.size(), 3u);
  ASSERT_EQ(quat.size(), 4u);
  // Facts section 11, q = 0.
  EXPECT_NEAR(p[0], 0.797462, 1e-6);
  EXPECT_NEAR(p[1], 0.992465, 1e-6);
  EXPECT_NEAR(p[2], 0.320976, 1e-6);
  EXPECT_NEAR(quat[0], -0.270599, 1e-6);
  EXPECT_NEAR(quat[1], 0.653281, 1e-6);
  EXPECT_NEAR(quat[2], 0.270599, 1e-6);
  EXPECT_NEAR(quat[3], 0.653281, 1e-6);
}

TEST(Fk, NamedJointsMoveTheLinkAndOthersStayAtZero) {
  const ProgramRun r = run_fk("--urdf '" + kBaxter +
                       "' --link right_gripper --joints 'right_s1=-0.55, right_e1=0.75,right_w1=1.26'");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  const std::vector<double> p = array_of(r.out, "position");
  ASSERT_EQ(p.size(), 3u);
  // Facts section 11, neutral, electric gripper with extended fingers.
  EXPECT_NEAR(p[0], 0.646258, 1e-6);
  EXPECT_NEAR(p[1], -0.841260, 1e-6);
  EXPECT_NEAR(p[2], 0.062618, 1e-6);
}

TEST(Fk, MimicFingerFollowsItsJoint) {
  const ProgramRun r = run_fk("--urdf '" + kBaxter +
                       "' --link l_gripper_r_finger --joints l_gripper_l_finger_joint=0.02");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  const ProgramRun closed = run_fk("--urdf '" + kBaxter + "' --link l_gripper_r_finger");
  const std::vector<double> a = array_of(r.out, "position");
  const std::vector<double> b = array_of(closed.out, "position");
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  const double moved = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                 (a[2] - b[2]) * (a[2] - b[2]));
  EXPECT_NEAR(moved, 0.02, 1e-12);
}

TEST(Fk, UnknownLinkOrJointAndMalformedJointsExitTwo) {
  const ProgramRun bad_link = run_fk("--urdf '" + kBaxter + "' --link left_elbow");
  EXPECT_EQ(bad_link.exit_code, 2) << bad_link.all;
  EXPECT_NE(bad_link.all.find("--link: unknown link 'left_elbow'"), std::string::npos) << bad_link.all;
  EXPECT_TRUE(bad_link.out.empty()) << bad_link.out;

  const ProgramRun joint = run_fk("--urdf '" + kBaxter + "' --link left_hand --joints left_knee=1");
  EXPECT_EQ(joint.exit_code, 2) << joint.all;
  EXPECT_NE(joint.all.find("unknown joint 'left_knee'"), std::string::npos) << joint.all;

  const ProgramRun form = run_fk("--urdf '" + kBaxter + "' --link left_hand --joints left_s0");
  EXPECT_EQ(form.exit_code, 2) << form.all;
  EXPECT_NE(form.all.find("'left_s0' is not of the form name=value"), std::string::npos)
      << form.all;

  const ProgramRun value = run_fk("--urdf '" + kBaxter + "' --link left_hand --joints left_s0=1.2.3");
  EXPECT_EQ(value.exit_code, 2) << value.all;
  EXPECT_NE(value.all.find("'1.2.3' is not a finite number"), std::string::npos) << value.all;

  const ProgramRun fixed_joint = run_fk("--urdf '" + kBaxter + "' --link left_hand --joints left_hand=0.1");
  EXPECT_EQ(fixed_joint.exit_code, 2) << fixed_joint.all;
  EXPECT_NE(fixed_joint.all.find("'left_hand' is fixed"), std::string::npos) << fixed_joint.all;

  const ProgramRun twice = run_fk("--urdf '" + kBaxter + "' --link left_hand --joints left_s0=1,left_s0=2");
  EXPECT_EQ(twice.exit_code, 2) << twice.all;
  EXPECT_NE(twice.all.find("given twice"), std::string::npos) << twice.all;
}

TEST(Fk, MissingOrBrokenUrdfExitsTwo) {
  const ProgramRun missing = run_fk("--urdf /nonexistent/robot.urdf --link base");
  EXPECT_EQ(missing.exit_code, 2) << missing.all;
  EXPECT_NE(missing.all.find("/nonexistent/robot.urdf"), std::string::npos) << missing.all;
  const ProgramRun no_link = run_fk("--urdf '" + kBaxter + "'");
  EXPECT_EQ(no_link.exit_code, 2) << no_link.all;
  EXPECT_NE(no_link.all.find("--link"), std::string::npos) << no_link.all;
}

}  // namespace
