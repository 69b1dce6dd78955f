#include "holdfast/view/render.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "view/synthetic_plan.hpp"
#include "view/xml_check.hpp"

namespace holdfast {
namespace {

namespace fs = std::filesystem;

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(test::stool_scene());
    robot_ = new RobotModel(load_urdf_file(scene_->urdf_path.string()));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete robot_;
  }
  void SetUp() override { plan_ = test::synthetic_plan(*scene_, *robot_); }

  fs::path temp_dir(const std::string& name) const {
    const fs::path dir = fs::temp_directory_path() /
                         ("holdfast_view_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }

  static Scene* scene_;
  static RobotModel* robot_;
  Plan plan_;
};
Scene* RenderTest::scene_ = nullptr;
RobotModel* RenderTest::robot_ = nullptr;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(RenderTest, ConfigurationPictureDrawsEveryContactAndOperationOncePerView) {
  ASSERT_EQ(plan_.operations.size(), 28u);
  for (const char* view : {"top", "side"}) {
    SCOPED_TRACE(view);
    const test::XmlCheck one = test::check_xml(configuration_svg(plan_, *scene_, 1));
    ASSERT_TRUE(one.ok) << one.error;
    EXPECT_EQ(one.count_class("hf-structure", view), 3);  // table top, shelf, upright
    EXPECT_EQ(one.count_class("hf-object", view), 1);
    EXPECT_EQ(one.count_class("hf-env-contact", view), 1);
    EXPECT_EQ(one.count_class("hf-robot-contact", view), 1);
    EXPECT_EQ(one.count_class("hf-operation", view), 14);

    const test::XmlCheck two = test::check_xml(configuration_svg(plan_, *scene_, 2));
    ASSERT_TRUE(two.ok) << two.error;
    EXPECT_EQ(two.count_class("hf-env-contact", view), 2);
    EXPECT_EQ(two.count_class("hf-robot-contact", view), 2);
    EXPECT_EQ(two.count_class("hf-operation", view), 14);
  }
  // q0 covers nothing and touches nothing.
  const test::XmlCheck zero = test::check_xml(configuration_svg(plan_, *scene_, 0));
  ASSERT_TRUE(zero.ok) << zero.error;
  EXPECT_EQ(zero.count_class("hf-operation"), 0);
  EXPECT_EQ(zero.count_class("hf-env-contact"), 0);
}

TEST_F(RenderTest, OperationsCarryTheirMarginLabelsAndKinds) {
  const test::XmlCheck two = test::check_xml(configuration_svg(plan_, *scene_, 2));
  ASSERT_TRUE(two.ok) << two.error;
  // configuration 2 holds operations 14..27 (0-based) with margins 1.0 + 0.1 j
  std::vector<std::string> labels;
  int drills = 0, inserts = 0, cuts = 0;
  for (const test::XmlElement& e : two.elements) {
    const auto cls = e.attributes.find("class");
    if (cls == e.attributes.end()) continue;
    if (cls->second == "hf-margin-label") labels.push_back(e.text);
    if (cls->second == "hf-operation" && e.attributes.at("data-view") == "top") {
      const std::string kind = e.attributes.at("data-kind");
      drills += kind == "drill";
      inserts += kind == "insert";
      cuts += kind == "cut";
    }
  }
  ASSERT_EQ(labels.size(), 28u);  // 14 per view
  EXPECT_EQ(labels.front(), "2.4");
  EXPECT_EQ(labels[13], "3.7");
  EXPECT_EQ(cuts, 6);  // stool: 20 cuts, 4 drills, 4 inserts; ops 14..27 = cuts 15-20, drills, inserts
  EXPECT_EQ(drills, 4);
  EXPECT_EQ(inserts, 4);
}

TEST_F(RenderTest, ContactsArePlacedWithTheConfigurationsObjectPose) {
  // The left press of configuration 1 sits at (0.1, 0.1, 0.005) in the object frame; the board
  // is turned 90 deg about z at (0.62, 0, 0.005): world (0.52, 0.1, 0.01). Its top-view circle
  // must be where the top view maps that point, i.e. left of the board centre's x, above its y.
  const test::XmlCheck one = test::check_xml(configuration_svg(plan_, *scene_, 1));
  ASSERT_TRUE(one.ok);
  double object_cx = 0, press_cx = 0, press_cy = 0, object_cy = 0;
  int inside = 0;
  bool in_contact = false;
  int contact_depth = -1;
  for (const test::XmlElement& e : one.elements) {
    if (in_contact && e.depth <= contact_depth) in_contact = false;
    const auto cls = e.attributes.find("class");
    if (cls != e.attributes.end() && cls->second == "hf-robot-contact" && e.attributes.at("data-view") == "top") {
      in_contact = true;
      contact_depth = e.depth;
      continue;
    }
    if (in_contact && e.name == "circle") {
      press_cx = std::stod(e.attributes.at("cx"));
      press_cy = std::stod(e.attributes.at("cy"));
      ++inside;
    }
    if (cls != e.attributes.end() && cls->second == "hf-object" && e.attributes.at("data-view") == "top") {
      std::istringstream points(e.attributes.at("points"));
      std::string xy;
      int n = 0;
      while (points >> xy) {
        object_cx += std::stod(xy.substr(0, xy.find(',')));
        object_cy += std::stod(xy.substr(xy.find(',') + 1));
        ++n;
      }
      ASSERT_EQ(n, 4);
      object_cx /= n;
      object_cy /= n;
    }
  }
  ASSERT_EQ(inside, 1);
  EXPECT_LT(press_cx, object_cx);  // world x 0.52 < 0.62
  EXPECT_LT(press_cy, object_cy);  // world y 0.1 > 0: higher on the page (smaller y)
}

TEST_F(RenderTest, BadIndicesAndPlansNotFittingTheSceneAreRejected) {
  EXPECT_THROW((void)configuration_svg(plan_, *scene_, 3), std::out_of_range);
  EXPECT_THROW((void)configuration_svg(plan_, *scene_, -1), std::out_of_range);
  plan_.configurations[1].q.profile.environment[0].object_face = 99;
  try {
    (void)configuration_svg(plan_, *scene_, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("object face 99, the object has 6 faces"), std::string::npos) << e.what();
  }
}

TEST_F(RenderTest, MarginPlotHasOnePointPerOperationAndOneLinePerSegment) {
  const test::XmlCheck plot = test::check_xml(margins_svg(plan_, std::nullopt));
  ASSERT_TRUE(plot.ok) << plot.error;
  EXPECT_EQ(plot.count_class("hf-margin-point"), 28);
  EXPECT_EQ(plot.count_class("hf-margin-line"), 2);
  EXPECT_EQ(plot.count_class("hf-drift-bar"), 0);
  // A missing margin still gets its (hollow) point.
  plan_.segments[0].margins[3] = std::numeric_limits<double>::quiet_NaN();
  const test::XmlCheck with_nan = test::check_xml(margins_svg(plan_, std::nullopt));
  ASSERT_TRUE(with_nan.ok);
  EXPECT_EQ(with_nan.count_class("hf-margin-point"), 28);
  int hollow = 0;
  for (const auto& e : with_nan.elements) hollow += e.name == "circle" && e.attributes.count("fill") && e.attributes.at("fill") == "none";
  EXPECT_EQ(hollow, 1);
}

TEST_F(RenderTest, VerificationAddsOneDriftBarPerVerifiedOperation) {
  const std::string report = R"({"schema_version":1,"plan":"p.json","force_scale":1.5,"all_stable":false,
    "operations":[
      {"configuration":1,"operation":0,"label":"leg 1 cut 1","planned_margin":1.0,"drift_m":0.0004,"rotation_rad":0.001,"final_speed_mps":0.0,"stable":true},
      {"configuration":1,"operation":1,"label":"leg 1 cut 2","planned_margin":1.1,"drift_m":0.012,"rotation_rad":0.02,"final_speed_mps":0.1,"stable":false},
      {"configuration":2,"operation":27,"label":"leg 4 insert","planned_margin":3.7,"drift_m":0.0,"rotation_rad":0.0,"final_speed_mps":0.0,"stable":true}],
    "motions":[],"simulated_s":1.0,"wall_s":2.0,"counts":{"rhs_evaluations":10,"steps":5}})";
  const VerificationReport parsed = parse_verification(report, "verify.json");
  ASSERT_EQ(parsed.operations.size(), 3u);
  EXPECT_DOUBLE_EQ(parsed.force_scale, 1.5);
  EXPECT_FALSE(parsed.all_stable);
  EXPECT_DOUBLE_EQ(parsed.operations[1].drift_m, 0.012);
  EXPECT_FALSE(parsed.operations[1].stable);
  EXPECT_EQ(parsed.operations[2].operation, 27);
  const test::XmlCheck plot = test::check_xml(margins_svg(plan_, parsed));
  ASSERT_TRUE(plot.ok) << plot.error;
  EXPECT_EQ(plot.count_class("hf-drift-bar"), 3);
  EXPECT_EQ(plot.count_class("hf-margin-point"), 28);
  int red = 0;
  for (const auto& e : plot.elements) red += e.attributes.count("class") && e.attributes.at("class") == "hf-drift-bar" && e.attributes.at("fill") == "#c0392b";
  EXPECT_EQ(red, 1);
}

TEST(Verification, MalformedReportsNameTheFileAndKey) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_verification(text, "v.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{nope").find("v.json"), std::string::npos);
  EXPECT_NE(message("{nope").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message(R"({"schema_version":2,"all_stable":true,"operations":[]})").find("schema_version: value 2 unsupported"),
            std::string::npos);
  EXPECT_NE(message(R"({"schema_version":1,"all_stable":true,"operations":[{"configuration":1,"operation":0,"stable":true}]})")
                .find("operations[0].drift_m: missing"),
            std::string::npos);
  EXPECT_NE(message(R"({"schema_version":1,"all_stable":true,"operations":[{"configuration":1,"operation":-3,"drift_m":0,"stable":true}]})")
                .find("operations[0].operation: value -3"),
            std::string::npos);
  EXPECT_NE(message(R"({"schema_version":1,"all_stable":true,"operations":[{"configuration":1,"operation":0,"drift_m":"x","stable":true}]})")
                .find("operations[0].drift_m: value \"x\" is not a finite number"),
            std::string::npos);
  EXPECT_NE(message(R"({"schema_version":1,"operations":[]})").find("all_stable: missing"), std::string::npos);
}

TEST_F(RenderTest, ViewerDataHasLinkPosesByForwardKinematicsAndSubsampledSteps) {
  RenderOptions options;
  options.max_points_per_step = 10;
  const nlohmann::json data = nlohmann::json::parse(viewer_data_json(plan_, *scene_, *robot_, options));
  ASSERT_EQ(data["configurations"].size(), 3u);
  ASSERT_EQ(data["operations"].size(), 28u);
  EXPECT_EQ(data["operations"][20]["configuration"], 2);
  ASSERT_EQ(data["trajectories"].size(), 2u);
  const auto& transfer = data["trajectories"][1]["steps"][1];
  EXPECT_EQ(transfer["kind"], "transfer");
  EXPECT_EQ(transfer["points"], 40);
  ASSERT_EQ(transfer["frames"].size(), 10u);
  EXPECT_DOUBLE_EQ(transfer["frames"][0]["t"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(transfer["frames"][9]["t"].get<double>(), 19.5);  // last point kept
  EXPECT_EQ(data["trajectories"][0]["steps"][0]["frames"].size(), 7u);  // fewer than 10: all kept

  // Drawn links = links with collision geometry; each frame has one pose per drawn link.
  int with_shapes = 0;
  int left_hand_index = -1;
  for (int l = 0; l < robot_->num_links(); ++l) {
    if (robot_->link(l).collision_shapes.empty()) continue;
    if (l == robot_->arm("left").hand_link) left_hand_index = with_shapes;
    ++with_shapes;
  }
  ASSERT_GT(with_shapes, 10);
  ASSERT_GE(left_hand_index, 0);
  const auto& links = data["robot"]["links"];
  ASSERT_EQ(links.size(), static_cast<std::size_t>(with_shapes));
  EXPECT_TRUE(links[left_hand_index]["hand"].get<bool>());
  EXPECT_EQ(links[left_hand_index]["arm"], "left");
  const auto& c1 = data["configurations"][1];
  ASSERT_EQ(c1["links"].size(), static_cast<std::size_t>(with_shapes));
  EXPECT_EQ(c1["first_operation"], 0);
  EXPECT_EQ(c1["last_operation"], 13);
  EXPECT_EQ(c1["environment_contacts"].size(), 1u);
  EXPECT_EQ(c1["environment_contacts"][0].size(), 4u);

  // Compare the left hand's pose with the arm fast path at configuration 1's left joints.
  const Pose T = arm_tip_pose(robot_->arm("left"), plan_.configurations[1].q.q_left);
  KinematicsWorkspace ws(*robot_);
  Eigen::VectorXd q = robot_->zero_configuration();
  set_arm_joint_values(robot_->arm("left"), plan_.configurations[1].q.q_left, q);
  set_arm_joint_values(robot_->arm("right"), plan_.configurations[1].q.q_right, q);
  forward_kinematics(*robot_, ws, q);
  const Pose& hand = link_pose(*robot_, ws, robot_->arm("left").hand_link);
  const auto& p = c1["links"][left_hand_index];
  EXPECT_NEAR(p[0].get<double>(), hand.translation().x(), 1e-4);
  EXPECT_NEAR(p[1].get<double>(), hand.translation().y(), 1e-4);
  EXPECT_NEAR(p[2].get<double>(), hand.translation().z(), 1e-4);
  // and the hand moves with the arm: configuration 0's left hand is elsewhere (s1 + 0.3 rad)
  const auto& p0 = data["configurations"][0]["links"][left_hand_index];
  EXPECT_GT(std::hypot(p0[0].get<double>() - p[0].get<double>(), p0[2].get<double>() - p[2].get<double>()), 0.05);
  (void)T;

  options.max_points_per_step = 1;
  EXPECT_THROW((void)viewer_data_json(plan_, *scene_, *robot_, options), std::invalid_argument);
}

TEST_F(RenderTest, ViewerPageInlinesTheDataSafely) {
  if (!viewer_available()) GTEST_SKIP() << "built with HOLDFAST_BUILD_VIEWER=OFF: no viewer bundle";
  plan_.operations[0].label = "evil </script><script>alert(1)</script>";
  const std::string html = viewer_html(plan_, *scene_, *robot_, RenderOptions{});
  EXPECT_EQ(html.find("<!--HOLDFAST_DATA-->"), std::string::npos);
  const std::size_t start = html.find("<script type=\"application/json\" id=\"holdfast-data\">");
  ASSERT_NE(start, std::string::npos);
  const std::size_t end = html.find("</script>", start);
  ASSERT_NE(end, std::string::npos);
  const std::string block = html.substr(start, end - start);
  EXPECT_EQ(block.find("alert"), block.rfind("alert"));  // the label is inside the block, once
  EXPECT_NE(block.find("\\u003c/script>"), std::string::npos);
  const std::string json_text = block.substr(block.find('>') + 1);
  const nlohmann::json data = nlohmann::json::parse(json_text);
  EXPECT_EQ(data["operations"][0]["label"], "evil </script><script>alert(1)</script>");
  EXPECT_NE(html.find("holdfastViewer"), std::string::npos);  // the bundle is inlined
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);       // nothing loaded from a network
}

TEST_F(RenderTest, RenderPlanWritesEveryFileIntoTheFolder) {
  const fs::path dir = temp_dir("render");
  RenderOptions options;
  options.output_dir = dir;
  const RenderResult result = render_plan(plan_, *scene_, *robot_, options);
  std::vector<std::string> names;
  for (const RenderedFile& f : result.files) {
    names.push_back(f.path.filename().string());
    EXPECT_EQ(fs::file_size(f.path), f.bytes) << f.path;
  }
  std::vector<std::string> expected = {"configuration_1.svg", "configuration_2.svg", "margins.svg"};
  if (viewer_available()) expected.push_back("viewer.html");
  EXPECT_EQ(names, expected);
  EXPECT_EQ(result.notes.size(), viewer_available() ? 0u : 1u);
  EXPECT_TRUE(test::check_xml(read_text(dir / "margins.svg")).ok);
  fs::remove_all(dir);

  options.output_dir = dir / "missing";
  try {
    (void)render_plan(plan_, *scene_, *robot_, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("output folder does not exist"), std::string::npos);
  }
}

// `holdfast render` as a user runs it, on a plan.json written by the plan file writer.
class RenderCommandTest : public RenderTest {
 protected:
  struct Run {
    int exit_code = -1;
    std::string out;
  };
  Run run(const std::string& arguments) const {
    const std::string command = std::string(HOLDFAST_EXE) + " render " + arguments + " 2>&1";
    Run r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return r;
    char buffer[4096];
    while (std::fgets(buffer, sizeof(buffer), pipe)) r.out += buffer;
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
  }
};

TEST_F(RenderCommandTest, RendersAPlanFileAndPrintsTheIndex) {
  const fs::path dir = temp_dir("cli");
  write_plan_file(plan_, dir / "plan.json");
  const Run ok = run((dir / "plan.json").string() + " -o " + (dir / "pictures").string());
  // (the plan file names the scene by its absolute path)
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(dir / "pictures" / "configuration_2.svg"));
  EXPECT_NE(ok.out.find("configuration_1.svg"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("margins.svg"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find(" files in "), std::string::npos) << ok.out;

  const Run missing = run((dir / "nope.json").string() + " -o " + (dir / "pictures").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.out;
  EXPECT_NE(missing.out.find("nope.json"), std::string::npos) << missing.out;

  std::ofstream(dir / "bad_verify.json") << R"({"schema_version":1,"all_stable":true,"operations":[{"configuration":1}]})";
  const Run bad = run((dir / "plan.json").string() + " -o " + (dir / "pictures").string() +
                      " --verification " + (dir / "bad_verify.json").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
  EXPECT_NE(bad.out.find("operations[0].operation: missing"), std::string::npos) << bad.out;

  // Another scene's file (rectangle_cut: 20 operations, not the stool's 28): refused.
  const Run other = run((dir / "plan.json").string() + " -o " + (dir / "other").string() +
                        " --scene " + HOLDFAST_SOURCE_DIR + "/examples/scenes/rectangle_cut.yaml");
  EXPECT_EQ(other.exit_code, 2) << other.out;
  EXPECT_NE(other.out.find("the plan has 28 operations, the scene's task 20; the plan was made "
                           "for another task"),
            std::string::npos)
      << other.out;
  EXPECT_FALSE(fs::exists(dir / "other" / "configuration_1.svg"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace holdfast
