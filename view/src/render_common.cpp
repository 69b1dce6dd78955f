#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "holdfast/view/render.hpp"
#include "holdfast/view/svg.hpp"
#include "view_detail.hpp"

namespace holdfast {
namespace detail {

std::vector<Eigen::Vector3d> region_object(const EnvironmentContact& contact, const ObjectModel& object) {
  if (contact.object_face < 0 || contact.object_face >= static_cast<int>(object.faces().size())) {
    throw std::invalid_argument("render: environment contact names object face " +
                                std::to_string(contact.object_face) + ", the object has " +
                                std::to_string(object.faces().size()) + " faces");
  }
  const BoxFace& face = object.faces()[static_cast<std::size_t>(contact.object_face)];
  std::vector<Eigen::Vector3d> points;
  points.reserve(contact.region_face_m.size());
  for (const Eigen::Vector2d& uv : contact.region_face_m) points.push_back(face.point_m(uv));
  return points;
}

std::vector<Eigen::Vector3d> region_world(const EnvironmentContact& contact, const ObjectModel& object,
                                          const Pose& T_world_object) {
  std::vector<Eigen::Vector3d> points = region_object(contact, object);
  for (Eigen::Vector3d& p : points) p = T_world_object * p;
  return points;
}

const PlanSegment* segment_of(const Plan& plan, int k) {
  for (const PlanSegment& s : plan.segments) {
    if (s.configuration == k) return &s;
  }
  return nullptr;
}

std::string arm_colour(Arm arm) { return arm == Arm::left ? "#2f6fdf" : "#d9342b"; }

std::string kind_colour(OperationKind kind) {
  switch (kind) {
    case OperationKind::drill: return "#8e44ad";
    case OperationKind::cut: return "#e67e22";
    case OperationKind::insert: return "#16a085";
    case OperationKind::custom: return "#7f8c8d";
  }
  return "#7f8c8d";
}

std::string configuration_colour(int k) {
  static const std::array<const char*, 10> kPalette = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                       "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                       "#bcbd22", "#17becf"};
  return kPalette[static_cast<std::size_t>(std::abs(k)) % kPalette.size()];
}

std::string margin_text(double margin) { return std::isfinite(margin) ? svg_number(margin, 2) : "n/a"; }

}  // namespace detail

std::vector<int> operation_configurations(const Plan& plan) {
  std::vector<int> covering(plan.operations.size(), -1);
  for (const PlanSegment& s : plan.segments) {
    for (int j = s.first_operation; j <= s.last_operation; ++j) {
      if (j >= 0 && j < static_cast<int>(covering.size())) covering[static_cast<std::size_t>(j)] = s.configuration;
    }
  }
  return covering;
}

std::vector<double> operation_margins(const Plan& plan) {
  std::vector<double> margins(plan.operations.size(), std::numeric_limits<double>::quiet_NaN());
  for (const PlanSegment& s : plan.segments) {
    for (int j = s.first_operation; j <= s.last_operation; ++j) {
      const std::size_t i = static_cast<std::size_t>(j - s.first_operation);
      if (j >= 0 && j < static_cast<int>(margins.size()) && i < s.margins.size()) {
        margins[static_cast<std::size_t>(j)] = s.margins[i];
      }
    }
  }
  return margins;
}

}  // namespace holdfast
