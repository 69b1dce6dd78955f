// configuration_<k>.svg: top and side views of one planned configuration (render.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/plan/sampler.hpp"
#include "holdfast/view/render.hpp"
#include "holdfast/view/svg.hpp"
#include "view_detail.hpp"

namespace holdfast {
namespace {

using Point2 = Eigen::Vector2d;

// A view projects world points onto two world axes (a to the right, b up).
struct View {
  const char* name;
  int axis_a;
  int axis_b;
  const char* label;
};
constexpr std::array<View, 2> kViews = {{
    {"top", 0, 1, "top view (world x right, y up)"},
    {"side", 0, 2, "side view (world x right, z up)"},
}};

Point2 project(const View& view, const Eigen::Vector3d& p_world) {
  return {p_world[view.axis_a], p_world[view.axis_b]};
}

std::vector<Eigen::Vector3d> box_corners_world(const PlacedShape& box, const Pose& T_world_parent) {
  const Eigen::Vector3d half = 0.5 * std::get<BoxShape>(box.shape).size_m;
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                            (i & 4) ? half.z() : -half.z());
    corners.push_back(T_world_parent * (box.T_parent_shape * c));
  }
  return corners;
}

// Maps view coordinates (m) into the panel's pixels.
struct Frame2 {
  double origin_x_px = 0.0;
  double origin_y_px = 0.0;
  double scale_px_per_m = 1.0;
  double min_a = 0.0;
  double max_b = 0.0;
  Point2 px(const Point2& p) const {
    return {origin_x_px + scale_px_per_m * (p.x() - min_a),
            origin_y_px + scale_px_per_m * (max_b - p.y())};
  }
};

std::string points_attribute(const Frame2& frame, const std::vector<Point2>& points) {
  std::string text;
  for (const Point2& p : points) {
    const Point2 q = frame.px(p);
    if (!text.empty()) text += ' ';
    text += svg_number(q.x()) + "," + svg_number(q.y());
  }
  return text;
}

// Half the length drawn for cut k: half the distance to the nearest other cut, within limits.
double cut_half_length_m(const std::vector<Operation>& operations, std::size_t k) {
  double nearest = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d p = operations[k].T_object_tool.translation();
  for (std::size_t i = 0; i < operations.size(); ++i) {
    if (i == k || operations[i].kind != OperationKind::cut) continue;
    nearest = std::min(nearest, (operations[i].T_object_tool.translation() - p).norm());
  }
  if (!std::isfinite(nearest)) nearest = 0.04;
  return std::clamp(0.5 * nearest, 0.004, 0.04);
}

constexpr double kForceArrowMPerN = 0.0015;  // force arrows: 1.5 mm per N in the world

}  // namespace

std::string configuration_svg(const Plan& plan, const Scene& scene, int k,
                              const RenderOptions& options) {
  if (k < 0 || k >= static_cast<int>(plan.configurations.size())) {
    throw std::out_of_range("configuration_svg: configuration " + std::to_string(k) +
                            " outside [0, " + std::to_string(plan.configurations.size()) + ")");
  }
  const Candidate& q = plan.configurations[static_cast<std::size_t>(k)].q;
  const Pose& T_world_object = q.T_world_object;
  const ObjectModel& object = scene.object;
  const std::vector<int> covering = operation_configurations(plan);
  const std::vector<double> margins = operation_margins(plan);

  // World geometry, drawn in both views.
  std::vector<std::vector<Eigen::Vector3d>> structure_boxes;
  for (const Structure& s : scene.environment.structures()) {
    for (const PlacedShape& box : s.boxes) structure_boxes.push_back(box_corners_world(box, Pose::Identity()));
  }
  std::vector<std::vector<Eigen::Vector3d>> object_boxes;
  for (const PlacedShape& box : object.boxes()) object_boxes.push_back(box_corners_world(box, T_world_object));
  std::vector<std::vector<Eigen::Vector3d>> regions;
  for (const EnvironmentContact& c : q.profile.environment) {
    regions.push_back(detail::region_world(c, object, T_world_object));
  }
  std::vector<int> ops;
  for (std::size_t j = 0; j < plan.operations.size(); ++j) {
    if (covering[j] == k) ops.push_back(static_cast<int>(j));
  }

  const double view_w = options.svg_view_width_px;
  const double view_h = options.svg_view_height_px;
  const double header_px = 64.0;
  SvgWriter svg(2.0 * view_w, view_h + header_px);
  svg.element("rect", {{"x", "0"}, {"y", "0"}, {"width", svg_number(2.0 * view_w)},
                       {"height", svg_number(view_h + header_px)}, {"fill", "#ffffff"}});
  std::string heading = plan.scene_name + ": configuration " + std::to_string(k);
  if (k == 0) heading += " (q0, the start)";
  const PlanSegment* segment = detail::segment_of(plan, k);
  if (segment) {
    heading += ", operations " + std::to_string(segment->first_operation + 1) + "-" +
               std::to_string(segment->last_operation + 1);
  }
  svg.text_element("text", {{"x", "12"}, {"y", "22"}, {"font-size", "16"}, {"font-weight", "bold"}},
                   heading);
  std::string subtitle = std::to_string(q.profile.environment.size()) + " environmental contact(s), " +
                         std::to_string(q.profile.robot.size()) + " robot contact(s)";
  for (const RobotContact& rc : q.profile.robot) {
    subtitle += "; " + std::string(to_string(rc.arm)) + " " + to_string(rc.kind) + " (site " +
                std::to_string(rc.site) + ", " + svg_number(rc.max_normal_force_N, 1) + " N)";
  }
  svg.text_element("text", {{"x", "12"}, {"y", "42"}, {"font-size", "12"}, {"fill", "#444"}}, subtitle);
  svg.text_element("text", {{"x", "12"}, {"y", "58"}, {"font-size", "11"}, {"fill", "#666"}},
                   "green: environmental contact regions; blue/red: left/right gripper contacts; "
                   "arrows: operation forces; numbers: stability margins");

  for (std::size_t v = 0; v < kViews.size(); ++v) {
    const View& view = kViews[v];
    // Fit the object and its surroundings: the object's bounds grown by 0.25 m, clipped to
    // the structures' extent (a large table would make the object tiny).
    Eigen::AlignedBox2d object_bounds;
    for (const auto& corners : object_boxes) for (const auto& c : corners) object_bounds.extend(project(view, c));
    Eigen::AlignedBox2d all_bounds = object_bounds;
    for (const auto& corners : structure_boxes) for (const auto& c : corners) all_bounds.extend(project(view, c));
    Eigen::AlignedBox2d fit(object_bounds.min() - Point2(0.25, 0.25), object_bounds.max() + Point2(0.25, 0.25));
    fit = fit.intersection(all_bounds);
    if (fit.isEmpty() || object_bounds.isEmpty()) fit = all_bounds;
    const double pad = 24.0;
    const Point2 extent = fit.sizes().cwiseMax(1e-3);
    Frame2 frame;
    frame.scale_px_per_m = std::min((view_w - 2 * pad) / extent.x(), (view_h - 2 * pad - 16) / extent.y());
    frame.min_a = fit.min().x() - 0.5 * ((view_w - 2 * pad) / frame.scale_px_per_m - extent.x());
    frame.max_b = fit.max().y() + 0.5 * ((view_h - 2 * pad - 16) / frame.scale_px_per_m - extent.y());
    frame.origin_x_px = v * view_w + pad;
    frame.origin_y_px = header_px + pad + 16;

    svg.open("g", {{"class", "hf-view"}, {"data-view", view.name}});
    const std::string clip = std::string("clip-") + view.name;
    svg.open("clipPath", {{"id", clip}});
    svg.element("rect", {{"x", svg_number(v * view_w + 4)}, {"y", svg_number(header_px + 20)},
                         {"width", svg_number(view_w - 8)}, {"height", svg_number(view_h - 24)}});
    svg.close();
    svg.element("rect", {{"x", svg_number(v * view_w + 4)}, {"y", svg_number(header_px + 20)},
                         {"width", svg_number(view_w - 8)}, {"height", svg_number(view_h - 24)},
                         {"fill", "#f7f8fa"}, {"stroke", "#c8ccd2"}});
    svg.text_element("text", {{"x", svg_number(v * view_w + 10)}, {"y", svg_number(header_px + 14)},
                              {"font-size", "12"}, {"fill", "#333"}}, view.label);
    svg.open("g", {{"clip-path", "url(#" + clip + ")"}});

    for (const auto& corners : structure_boxes) {
      std::vector<Point2> p;
      for (const auto& c : corners) p.push_back(project(view, c));
      svg.element("polygon", {{"class", "hf-structure"}, {"data-view", view.name},
                              {"points", points_attribute(frame, convex_hull(p))},
                              {"fill", "#d9c4a3"}, {"stroke", "#8a6d45"}, {"stroke-width", "1"},
                              {"fill-opacity", "0.8"}});
    }
    for (const auto& corners : object_boxes) {
      std::vector<Point2> p;
      for (const auto& c : corners) p.push_back(project(view, c));
      svg.element("polygon", {{"class", "hf-object"}, {"data-view", view.name},
                              {"points", points_attribute(frame, convex_hull(p))},
                              {"fill", "#f3ead2"}, {"stroke", "#333333"}, {"stroke-width", "1.2"},
                              {"fill-opacity", "0.85"}});
    }
    for (std::size_t r = 0; r < regions.size(); ++r) {
      std::vector<Point2> p;
      for (const auto& c : regions[r]) p.push_back(project(view, c));
      svg.open("polygon", {{"class", "hf-env-contact"}, {"data-view", view.name},
                           {"points", points_attribute(frame, convex_hull(p))},
                           {"fill", "#27ae60"}, {"fill-opacity", "0.45"}, {"stroke", "#1e8449"},
                           {"stroke-width", "1.5"}});
      svg.title("environmental contact " + std::to_string(r) + ": object face " +
                std::to_string(q.profile.environment[r].object_face) + " on support face " +
                std::to_string(q.profile.environment[r].support_face) + ", mu " +
                svg_number(q.profile.environment[r].mu));
      svg.close();
    }
    for (const RobotContact& rc : q.profile.robot) {
      const std::string colour = detail::arm_colour(rc.arm);
      svg.open("g", {{"class", "hf-robot-contact"}, {"data-view", view.name},
                     {"data-arm", to_string(rc.arm)}, {"data-kind", to_string(rc.kind)}});
      svg.title(std::string(to_string(rc.arm)) + " " + to_string(rc.kind) + ", site " +
                std::to_string(rc.site));
      std::vector<Point2> pts;
      for (const PointContact& pc : rc.points_object) pts.push_back(frame.px(project(view, T_world_object * pc.position_m)));
      if (pts.size() >= 2) {
        std::string line;
        for (const Point2& p : pts) line += (line.empty() ? "" : " ") + svg_number(p.x()) + "," + svg_number(p.y());
        svg.element("polyline", {{"points", line}, {"fill", "none"}, {"stroke", colour},
                                 {"stroke-width", "1"}, {"stroke-dasharray", "3,2"}});
      }
      for (const Point2& p : pts) {
        svg.element("circle", {{"cx", svg_number(p.x())}, {"cy", svg_number(p.y())}, {"r", "4.5"},
                               {"fill", colour}, {"stroke", "#ffffff"}, {"stroke-width", "1"}});
      }
      svg.close();
    }
    for (const int j : ops) {
      const Operation& op = plan.operations[static_cast<std::size_t>(j)];
      const Pose T_world_tool = T_world_object * op.T_object_tool;
      const Eigen::Vector3d p_world = T_world_tool.translation();
      const Point2 p = frame.px(project(view, p_world));
      const std::string colour = detail::kind_colour(op.kind);
      svg.open("g", {{"class", "hf-operation"}, {"data-view", view.name},
                     {"data-operation", std::to_string(j)}, {"data-kind", std::string(to_string(op.kind))}});
      svg.title(std::to_string(j + 1) + ". " + op.label + " (" + std::string(to_string(op.kind)) +
                "), margin " + detail::margin_text(margins[static_cast<std::size_t>(j)]));
      if (op.kind == OperationKind::cut) {
        const double half = cut_half_length_m(plan.operations, static_cast<std::size_t>(j));
        const Eigen::Vector3d x_world = T_world_tool.linear().col(0);
        const Point2 a = frame.px(project(view, p_world - half * x_world));
        const Point2 b = frame.px(project(view, p_world + half * x_world));
        svg.element("line", {{"x1", svg_number(a.x())}, {"y1", svg_number(a.y())},
                             {"x2", svg_number(b.x())}, {"y2", svg_number(b.y())},
                             {"stroke", colour}, {"stroke-width", "3"}, {"stroke-linecap", "round"}});
      } else {
        svg.element("circle", {{"cx", svg_number(p.x())}, {"cy", svg_number(p.y())}, {"r", "5"},
                               {"fill", "none"}, {"stroke", colour}, {"stroke-width", "2"}});
        svg.element("circle", {{"cx", svg_number(p.x())}, {"cy", svg_number(p.y())}, {"r", "1.5"},
                               {"fill", colour}});
      }
      // The force the tool applies to the object, ending at the application point.
      const Eigen::Vector3d force_world = T_world_tool.linear() * op.wrench_tool.force_N;
      const Point2 tail = frame.px(project(view, p_world - kForceArrowMPerN * force_world));
      const Point2 d = p - tail;
      if (d.norm() > 2.0) {
        const Point2 u = d.normalized();
        const Point2 n(-u.y(), u.x());
        const Point2 h1 = p - 6.0 * u + 3.0 * n;
        const Point2 h2 = p - 6.0 * u - 3.0 * n;
        svg.element("line", {{"class", "hf-force"}, {"x1", svg_number(tail.x())}, {"y1", svg_number(tail.y())},
                             {"x2", svg_number(p.x())}, {"y2", svg_number(p.y())},
                             {"stroke", colour}, {"stroke-width", "1.5"}});
        svg.element("polygon", {{"points", svg_number(p.x()) + "," + svg_number(p.y()) + " " +
                                               svg_number(h1.x()) + "," + svg_number(h1.y()) + " " +
                                               svg_number(h2.x()) + "," + svg_number(h2.y())},
                                {"fill", colour}});
      }
      svg.text_element("text", {{"class", "hf-margin-label"}, {"x", svg_number(p.x() + 5)},
                                {"y", svg_number(p.y() - 5)}, {"font-size", "9"}, {"fill", "#222"}},
                       detail::margin_text(margins[static_cast<std::size_t>(j)]));
      svg.close();
    }
    svg.close();  // clip group
    // scale bar: 0.1 m
    const double bar_px = 0.1 * frame.scale_px_per_m;
    const double bx = v * view_w + 16;
    const double by = header_px + view_h - 14;
    svg.element("line", {{"x1", svg_number(bx)}, {"y1", svg_number(by)}, {"x2", svg_number(bx + bar_px)},
                         {"y2", svg_number(by)}, {"stroke", "#000"}, {"stroke-width", "2"}});
    svg.text_element("text", {{"x", svg_number(bx + bar_px + 4)}, {"y", svg_number(by + 4)},
                              {"font-size", "10"}}, "0.1 m");
    svg.close();  // view
  }
  return svg.finish();
}

}  // namespace holdfast
