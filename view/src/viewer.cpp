// viewer.html: the plan's data (JSON, docs/viewer.md) inlined into the page bundled at build time
// by viewer/build.mjs. Forward kinematics runs here, in C++, over the project's RobotModel: the
// page gets every link's pose per configuration and per (sub-sampled) waypoint, so the viewer
// never re-implements URDF parsing, mimic joints or the gripper-opening rule.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "holdfast/model/kinematics.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/view/render.hpp"
#include "view_detail.hpp"

namespace holdfast {
namespace {

using nlohmann::json;

double round_to(double value, double unit) {
  if (!std::isfinite(value)) return 0.0;
  const double r = std::round(value / unit) * unit;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

json vec3(const Eigen::Vector3d& v) {
  return json::array({round_to(v.x(), 1e-4), round_to(v.y(), 1e-4), round_to(v.z(), 1e-4)});
}

// [x, y, z, qx, qy, qz, qw]: 0.1 mm and 1e-4 in the quaternion.
json pose7(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return json::array({round_to(p.x(), 1e-4), round_to(p.y(), 1e-4), round_to(p.z(), 1e-4),
                      round_to(q.x(), 1e-4), round_to(q.y(), 1e-4), round_to(q.z(), 1e-4),
                      round_to(q.w(), 1e-4)});
}

json shape_json(const PlacedShape& shape) {
  json out;
  if (const auto* box = std::get_if<BoxShape>(&shape.shape)) {
    out["type"] = "box";
    out["size"] = vec3(box->size_m);
  } else if (const auto* cylinder = std::get_if<CylinderShape>(&shape.shape)) {
    out["type"] = "cylinder";
    out["radius"] = round_to(cylinder->radius_m, 1e-4);
    out["length"] = round_to(cylinder->length_m, 1e-4);
  } else {
    out["type"] = "sphere";
    out["radius"] = round_to(std::get<SphereShape>(shape.shape).radius_m, 1e-4);
  }
  out["pose"] = pose7(shape.T_parent_shape);
  return out;
}

// Poses the robot (both arms and grippers) and returns the world pose of each drawn link.
class RobotPoser {
 public:
  RobotPoser(const RobotModel& robot, std::vector<int> links)
      : robot_(robot), links_(std::move(links)), ws_(robot), q_(robot.zero_configuration()) {
    if (robot.arms().empty() && robot.num_q() > 0) {
      throw std::invalid_argument("render: the robot '" + robot.name() + "' has no Baxter-style arms");
    }
  }

  json poses(const ArmVector& q_left, const ArmVector& q_right, double open_left_m, double open_right_m) {
    if (!robot_.arms().empty()) {
      set_arm_joint_values(robot_.arms()[0], q_left, q_);
      if (robot_.arms().size() > 1) set_arm_joint_values(robot_.arms()[1], q_right, q_);
      const double openings[2] = {open_left_m, open_right_m};
      for (std::size_t a = 0; a < robot_.arms().size() && a < 2; ++a) {
        for (const int j : robot_.arms()[a].finger_joints) {
          const Joint& joint = robot_.joint(j);
          if (joint.mimic || joint.q_index < 0) continue;
          // the sampler's rule: gap = closed_gap + 2 q (GripperGeometry)
          q_[joint.q_index] = std::clamp(0.5 * (openings[a] - gripper_.closed_gap_m), joint.limits.lower,
                                         joint.limits.upper);
        }
      }
      apply_mimic_joints(robot_, q_);
    }
    forward_kinematics(robot_, ws_, q_);
    json out = json::array();
    for (const int l : links_) out.push_back(pose7(ws_.T_world_link[static_cast<std::size_t>(l)]));
    return out;
  }

 private:
  const RobotModel& robot_;
  std::vector<int> links_;
  KinematicsWorkspace ws_;
  Eigen::VectorXd q_;
  GripperGeometry gripper_;
};

// Arm and "is a hand link" for each link: links in the subtree of an arm's hand link.
void hand_membership(const RobotModel& robot, int link, std::string& arm, bool& hand) {
  hand = false;
  for (int l = link; l >= 0; l = robot.link(l).parent_link) {
    for (const ArmChain& chain : robot.arms()) {
      if (l == chain.hand_link) {
        arm = chain.name;
        hand = true;
        return;
      }
    }
  }
}

// Evenly spaced indices of `count` points, at most `max_points`, first and last included.
std::vector<std::size_t> subsample(std::size_t count, int max_points) {
  std::vector<std::size_t> out;
  if (count == 0) return out;
  const std::size_t keep = std::min<std::size_t>(count, static_cast<std::size_t>(std::max(2, max_points)));
  if (keep == count) {
    for (std::size_t i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < keep; ++i) {
    out.push_back(static_cast<std::size_t>(std::llround(static_cast<double>(i) * (count - 1) / (keep - 1))));
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

std::string viewer_data_json(const Plan& plan, const Scene& scene, const RobotModel& robot,
                             const RenderOptions& options) {
  if (options.max_points_per_step < 2) {
    throw std::invalid_argument("RenderOptions::max_points_per_step: expected >= 2, got " +
                                std::to_string(options.max_points_per_step));
  }
  json data;
  data["schema_version"] = 1;
  data["scene"] = plan.scene_name;
  data["complete"] = plan.complete;
  data["floor_z"] = scene.environment.bounds_world_m().isEmpty()
                        ? -0.9
                        : round_to(scene.environment.bounds_world_m().min().z(), 1e-4);

  const std::vector<int> covering = operation_configurations(plan);
  const std::vector<double> margins = operation_margins(plan);
  json operations = json::array();
  for (std::size_t j = 0; j < plan.operations.size(); ++j) {
    const Operation& op = plan.operations[j];
    Eigen::Vector3d force_object = op.T_object_tool.linear() * op.wrench_tool.force_N;
    if (force_object.norm() < 1e-12) force_object = op.T_object_tool.linear().col(2);
    json o;
    o["label"] = op.label;
    o["kind"] = std::string(to_string(op.kind));
    o["point_object"] = vec3(op.T_object_tool.translation());
    o["force_dir_object"] = vec3(force_object.normalized());
    o["force_N"] = round_to(op.wrench_tool.force_N.norm(), 1e-3);
    o["configuration"] = covering[j];
    o["margin"] = std::isfinite(margins[j]) ? json(round_to(margins[j], 1e-4)) : json(nullptr);
    operations.push_back(std::move(o));
  }
  data["operations"] = std::move(operations);

  json object_boxes = json::array();
  for (const PlacedShape& box : scene.object.boxes()) {
    json b = shape_json(box);
    b.erase("type");
    object_boxes.push_back(std::move(b));
  }
  data["object"] = {{"name", scene.object.name()}, {"boxes", std::move(object_boxes)}};

  json environment = json::array();
  for (const Structure& s : scene.environment.structures()) {
    json boxes = json::array();
    for (const PlacedShape& box : s.boxes) {
      json b = shape_json(box);
      b.erase("type");
      boxes.push_back(std::move(b));
    }
    environment.push_back({{"name", s.name}, {"boxes", std::move(boxes)}});
  }
  data["environment"] = std::move(environment);

  // The robot: links that have collision geometry, their shapes in the link frame.
  std::vector<int> drawn_links;
  json links = json::array();
  for (int l = 0; l < robot.num_links(); ++l) {
    const Link& link = robot.link(l);
    if (link.collision_shapes.empty()) continue;
    drawn_links.push_back(l);
    json shapes = json::array();
    for (const PlacedShape& shape : link.collision_shapes) shapes.push_back(shape_json(shape));
    std::string arm;
    bool hand = false;
    hand_membership(robot, l, arm, hand);
    json entry = {{"name", link.name}, {"shapes", std::move(shapes)}, {"hand", hand}};
    if (hand) entry["arm"] = arm;
    links.push_back(std::move(entry));
  }
  data["robot"] = {{"name", robot.name()}, {"links", std::move(links)}};
  RobotPoser poser(robot, drawn_links);

  json configurations = json::array();
  for (std::size_t k = 0; k < plan.configurations.size(); ++k) {
    const PlannedConfiguration& pc = plan.configurations[k];
    const Candidate& q = pc.q;
    json c;
    c["candidate"] = pc.candidate;
    const PlanSegment* segment = detail::segment_of(plan, static_cast<int>(k));
    c["first_operation"] = segment ? segment->first_operation : -1;
    c["last_operation"] = segment ? segment->last_operation : -1;
    json segment_margins = json::array();
    if (segment) {
      for (const double m : segment->margins) {
        segment_margins.push_back(std::isfinite(m) ? json(round_to(m, 1e-4)) : json(nullptr));
      }
    }
    c["margins"] = std::move(segment_margins);
    c["object_pose"] = pose7(q.T_world_object);
    c["links"] = poser.poses(q.q_left, q.q_right, q.gripper_left_m, q.gripper_right_m);
    json regions = json::array();
    for (const EnvironmentContact& contact : q.profile.environment) {
      json polygon = json::array();
      for (const Eigen::Vector3d& p : detail::region_object(contact, scene.object)) polygon.push_back(vec3(p));
      regions.push_back(std::move(polygon));
    }
    c["environment_contacts"] = std::move(regions);
    json robot_contacts = json::array();
    for (const RobotContact& rc : q.profile.robot) {
      json points = json::array();
      for (const PointContact& p : rc.points_object) points.push_back(vec3(p.position_m));
      robot_contacts.push_back({{"arm", to_string(rc.arm)}, {"kind", to_string(rc.kind)},
                                {"site", rc.site}, {"points", std::move(points)}});
    }
    c["robot_contacts"] = std::move(robot_contacts);
    configurations.push_back(std::move(c));
  }
  data["configurations"] = std::move(configurations);

  json path = json::array();
  for (const PlanSegment& s : plan.segments) {
    path.push_back({{"configuration", s.configuration},
                    {"first_operation", s.first_operation},
                    {"last_operation", s.last_operation}});
  }
  data["path"] = std::move(path);

  json trajectories = json::array();
  for (const Trajectory& t : plan.trajectories) {
    json steps = json::array();
    for (const TrajectoryStep& step : t.steps) {
      json frames = json::array();
      for (const std::size_t i : subsample(step.points.size(), options.max_points_per_step)) {
        const TrajectoryPoint& p = step.points[i];
        frames.push_back({{"t", round_to(p.t_s, 1e-3)},
                          {"object", pose7(p.T_world_object)},
                          {"links", poser.poses(p.q_left, p.q_right, p.gripper_left_m, p.gripper_right_m)}});
      }
      steps.push_back({{"kind", to_string(step.kind)}, {"arm", to_string(step.arm)},
                       {"duration_s", round_to(step_duration_s(step), 1e-3)},
                       {"points", step.points.size()}, {"frames", std::move(frames)}});
    }
    trajectories.push_back({{"from", t.from}, {"to", t.to}, {"steps", std::move(steps)}});
  }
  data["trajectories"] = std::move(trajectories);
  return data.dump();
}

bool viewer_available() { return detail::viewer_available(); }

std::string viewer_html(const Plan& plan, const Scene& scene, const RobotModel& robot,
                        const RenderOptions& options) {
  if (!detail::viewer_available()) {
    throw std::logic_error("viewer_html: this build has no viewer bundle (HOLDFAST_BUILD_VIEWER=OFF)");
  }
  const std::string_view page = detail::viewer_template();
  const std::string marker = "<!--HOLDFAST_DATA-->";
  const std::size_t at = page.find(marker);
  if (at == std::string_view::npos) throw std::logic_error("viewer_html: the page template has no data marker");
  // "<" only occurs inside JSON strings: \u003c keeps "</script>" out of the data block.
  std::string data;
  for (const char ch : viewer_data_json(plan, scene, robot, options)) {
    if (ch == '<') data += "\\u003c"; else data += ch;
  }
  std::string html;
  html.reserve(page.size() + data.size() + 128);
  html.append(page.substr(0, at));
  html += "<script type=\"application/json\" id=\"holdfast-data\">";
  html += data;
  html += "</script>";
  html.append(page.substr(at + marker.size()));
  return html;
}

}  // namespace holdfast
