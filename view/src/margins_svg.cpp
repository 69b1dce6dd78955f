// margins.svg: margin per operation over the task, and the simulated drift when verified.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "holdfast/view/render.hpp"
#include "holdfast/view/svg.hpp"
#include "view_detail.hpp"

namespace holdfast {
namespace {

struct Axes {
  double left_px, top_px, width_px, height_px;
  double y_max;
  int count;
  double x(double j) const { return left_px + (count <= 1 ? 0.5 : j / (count - 1.0)) * width_px; }
  double y(double value) const {
    const double clamped = std::clamp(value, 0.0, y_max);
    return top_px + height_px * (1.0 - clamped / y_max);
  }
};

// A "nice" tick step for a range [0, y_max]: 1, 2 or 5 times a power of ten, ~5 ticks.
double tick_step(double y_max) {
  const double raw = y_max / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

void draw_axes(SvgWriter& svg, const Axes& axes, const std::string& y_label, const std::string& title) {
  svg.text_element("text", {{"x", svg_number(axes.left_px)}, {"y", svg_number(axes.top_px - 10)},
                            {"font-size", "14"}, {"font-weight", "bold"}}, title);
  const double step = tick_step(axes.y_max);
  for (double v = 0.0; v <= axes.y_max * (1 + 1e-9); v += step) {
    const double y = axes.y(v);
    svg.element("line", {{"x1", svg_number(axes.left_px)}, {"y1", svg_number(y)},
                         {"x2", svg_number(axes.left_px + axes.width_px)}, {"y2", svg_number(y)},
                         {"stroke", "#e1e4e8"}, {"stroke-width", "1"}});
    svg.text_element("text", {{"x", svg_number(axes.left_px - 6)}, {"y", svg_number(y + 4)},
                              {"font-size", "10"}, {"text-anchor", "end"}}, svg_number(v, 3));
  }
  svg.element("line", {{"x1", svg_number(axes.left_px)}, {"y1", svg_number(axes.top_px)},
                       {"x2", svg_number(axes.left_px)}, {"y2", svg_number(axes.top_px + axes.height_px)},
                       {"stroke", "#333"}});
  svg.element("line", {{"x1", svg_number(axes.left_px)}, {"y1", svg_number(axes.top_px + axes.height_px)},
                       {"x2", svg_number(axes.left_px + axes.width_px)},
                       {"y2", svg_number(axes.top_px + axes.height_px)}, {"stroke", "#333"}});
  for (int j = 0; j < axes.count; ++j) {
    if (axes.count > 30 && j % 5 != 0 && j != axes.count - 1) continue;
    svg.text_element("text", {{"x", svg_number(axes.x(j))}, {"y", svg_number(axes.top_px + axes.height_px + 14)},
                              {"font-size", "10"}, {"text-anchor", "middle"}}, std::to_string(j + 1));
  }
  svg.text_element("text", {{"x", svg_number(axes.left_px + 0.5 * axes.width_px)},
                            {"y", svg_number(axes.top_px + axes.height_px + 30)},
                            {"font-size", "11"}, {"text-anchor", "middle"}}, "operation");
  svg.text_element("text", {{"x", "14"}, {"y", svg_number(axes.top_px + 0.5 * axes.height_px)},
                            {"font-size", "11"}, {"text-anchor", "middle"},
                            {"transform", "rotate(-90 14 " + svg_number(axes.top_px + 0.5 * axes.height_px) + ")"}},
                   y_label);
}

}  // namespace

std::string margins_svg(const Plan& plan, const std::optional<VerificationReport>& verification) {
  const int n = static_cast<int>(plan.operations.size());
  const std::vector<double> margins = operation_margins(plan);
  const std::vector<int> covering = operation_configurations(plan);
  const double panel_h = 300.0;
  const double width = std::max(720.0, 120.0 + 24.0 * n);
  const double height = 20.0 + panel_h + (verification ? panel_h : 0.0);
  SvgWriter svg(width, height);
  svg.element("rect", {{"x", "0"}, {"y", "0"}, {"width", svg_number(width)}, {"height", svg_number(height)},
                       {"fill", "#ffffff"}});

  double max_margin = 1.2;
  for (const double m : margins) {
    if (std::isfinite(m)) max_margin = std::max(max_margin, 1.1 * m);
  }
  Axes axes{70.0, 60.0, width - 110.0, panel_h - 90.0, max_margin, n};
  draw_axes(svg, axes, "stability margin",
            plan.scene_name + ": stability margin per operation (coloured by configuration)");
  // margin 1: the operation's full wrench is just resisted (Eq. 2)
  svg.element("line", {{"class", "hf-margin-one"}, {"x1", svg_number(axes.left_px)}, {"y1", svg_number(axes.y(1.0))},
                       {"x2", svg_number(axes.left_px + axes.width_px)}, {"y2", svg_number(axes.y(1.0))},
                       {"stroke", "#c0392b"}, {"stroke-dasharray", "5,3"}, {"stroke-width", "1"}});

  // One polyline per segment, then one point per operation.
  for (const PlanSegment& s : plan.segments) {
    std::string points;
    for (int j = std::max(0, s.first_operation); j <= s.last_operation && j < n; ++j) {
      const double m = margins[static_cast<std::size_t>(j)];
      if (!std::isfinite(m)) continue;
      points += (points.empty() ? "" : " ") + svg_number(axes.x(j)) + "," + svg_number(axes.y(m));
    }
    if (points.empty()) continue;
    svg.element("polyline", {{"class", "hf-margin-line"}, {"data-configuration", std::to_string(s.configuration)},
                             {"points", points}, {"fill", "none"},
                             {"stroke", detail::configuration_colour(s.configuration)}, {"stroke-width", "2"}});
    svg.text_element("text", {{"x", svg_number(axes.x(std::max(0, s.first_operation)))},
                              {"y", svg_number(axes.top_px + 12)}, {"font-size", "10"},
                              {"fill", detail::configuration_colour(s.configuration)}},
                     "q" + std::to_string(s.configuration));
  }
  for (int j = 0; j < n; ++j) {
    const double m = margins[static_cast<std::size_t>(j)];
    const int k = covering[static_cast<std::size_t>(j)];
    const bool known = std::isfinite(m);
    svg.open("circle", {{"class", "hf-margin-point"}, {"data-operation", std::to_string(j)},
                        {"data-configuration", std::to_string(k)},
                        {"cx", svg_number(axes.x(j))}, {"cy", svg_number(axes.y(known ? m : 0.0))},
                        {"r", "3.5"}, {"fill", known ? detail::configuration_colour(k) : "none"},
                        {"stroke", known ? "#ffffff" : "#999999"}});
    svg.title(std::to_string(j + 1) + ". " + plan.operations[static_cast<std::size_t>(j)].label +
              ": margin " + detail::margin_text(m) + (k >= 0 ? ", configuration " + std::to_string(k) : ""));
    svg.close();
  }

  if (verification) {
    double max_drift_mm = 0.5;
    for (const VerifiedOperation& v : verification->operations) {
      if (std::isfinite(v.drift_m)) max_drift_mm = std::max(max_drift_mm, 1.1e3 * v.drift_m);
    }
    Axes drift{70.0, 60.0 + panel_h, width - 110.0, panel_h - 90.0, max_drift_mm, n};
    draw_axes(svg, drift, "drift (mm)",
              "simulated drift per operation (force scale " + svg_number(verification->force_scale) +
                  "; green stable, red not)");
    const double bar_w = std::max(3.0, 0.6 * drift.width_px / std::max(1, n));
    for (const VerifiedOperation& v : verification->operations) {
      const double mm = std::isfinite(v.drift_m) ? 1e3 * v.drift_m : 0.0;
      const double x = drift.x(v.operation) - 0.5 * bar_w;
      const double y = drift.y(mm);
      svg.open("rect", {{"class", "hf-drift-bar"}, {"data-operation", std::to_string(v.operation)},
                        {"x", svg_number(x)}, {"y", svg_number(y)}, {"width", svg_number(bar_w)},
                        {"height", svg_number(drift.top_px + drift.height_px - y)},
                        {"fill", v.stable ? "#27ae60" : "#c0392b"}});
      svg.title(v.label + ": drift " + svg_number(mm, 3) + " mm, rotation " + svg_number(v.rotation_rad, 4) +
                " rad, " + (v.stable ? "stable" : "NOT stable"));
      svg.close();
    }
  }
  return svg.finish();
}

}  // namespace holdfast
