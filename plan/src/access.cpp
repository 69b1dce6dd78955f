// Operation access: the tool's swept capsule against supports, grippers and robot links.

#include "holdfast/plan/access.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <variant>

namespace holdfast {
namespace {

// Distance from a point (box frame) to the solid box of half extents h centred at the origin.
double point_box_distance(const Eigen::Vector3d& p_box, const Eigen::Vector3d& h) {
  const Eigen::Vector3d outside = (p_box.cwiseAbs() - h).cwiseMax(0.0);
  return outside.norm();
}

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

ToolSweep tool_sweep(const Operation& operation, const Pose& T_world_object,
                     double approach_length_m) {
  const Pose T_world_tool = T_world_object * operation.T_object_tool;
  const Eigen::Vector3d origin = T_world_tool.translation();
  const Eigen::Vector3d z = T_world_tool.linear().col(2);
  ToolSweep sweep;
  sweep.start_world_m = origin - approach_length_m * z;
  sweep.end_world_m = origin + operation.tool_length_m * z;
  sweep.radius_m = operation.tool_radius_m;
  return sweep;
}

double segment_box_distance(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world,
                            const Pose& T_world_box, const Eigen::Vector3d& size_m) {
  const Pose T_box_world = T_world_box.inverse();
  const Eigen::Vector3d a = T_box_world * a_world;
  const Eigen::Vector3d b = T_box_world * b_world;
  const Eigen::Vector3d h = 0.5 * size_m;
  // The distance along the segment is convex in t: golden-section search down to ~1e-13 of its
  // length, then the better of the bracket and the two ends.
  auto f = [&](double t) { return point_box_distance(a + t * (b - a), h); };
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 64 && f1 > 0.0 && f2 > 0.0; ++i) {
    if (f1 <= f2) {
      hi = x2; x2 = x1; f2 = f1;
      x1 = hi - kInvPhi * (hi - lo); f1 = f(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2;
      x2 = lo + kInvPhi * (hi - lo); f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(0.0), f(1.0)});
}

bool sweep_hits_shape(const ToolSweep& sweep, const Shape& shape, const Pose& T_world_shape,
                      double tolerance_m) {
  const double r = sweep.radius_m;
  if (const auto* box = std::get_if<BoxShape>(&shape)) {
    return segment_box_distance(sweep.start_world_m, sweep.end_world_m, T_world_shape,
                                box->size_m) < r - tolerance_m;
  }
  if (const auto* cyl = std::get_if<CylinderShape>(&shape)) {
    const Eigen::Vector3d axis = T_world_shape.linear().col(2) * (0.5 * cyl->length_m);
    const Eigen::Vector3d c = T_world_shape.translation();
    return segment_segment_distance(sweep.start_world_m, sweep.end_world_m, c - axis, c + axis) <
           r + cyl->radius_m - tolerance_m;
  }
  const auto& sphere = std::get<SphereShape>(shape);
  return point_segment_distance(T_world_shape.translation(), sweep.start_world_m,
                                sweep.end_world_m) < r + sphere.radius_m - tolerance_m;
}

int first_blocking_obstacle(const ToolSweep& sweep, const AccessObstacles& obstacles,
                            double tolerance_m) {
  for (std::size_t i = 0; i < obstacles.shapes_world.size(); ++i) {
    const PlacedShape& s = obstacles.shapes_world[i];
    if (sweep_hits_shape(sweep, s.shape, s.T_parent_shape, tolerance_m)) return static_cast<int>(i);
  }
  return -1;
}

std::size_t AccessMask::count() const {
  std::size_t n = 0;
  for (std::uint64_t w : words_) n += std::bitset<64>(w).count();
  return n;
}

AccessMask operation_access(const TaskModel& task, const Pose& T_world_object,
                            const AccessObstacles& obstacles, double approach_length_m) {
  AccessMask mask(task.operations.size());
  for (std::size_t k = 0; k < task.operations.size(); ++k) {
    const ToolSweep sweep = tool_sweep(task.operations[k], T_world_object, approach_length_m);
    mask.set(k, first_blocking_obstacle(sweep, obstacles) < 0);
  }
  return mask;
}

}  // namespace holdfast
