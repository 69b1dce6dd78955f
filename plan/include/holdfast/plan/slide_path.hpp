#pragma once
// The object's path for a slide along its support plane (issue 6: slides planned around
// obstacles). The object keeps its orientation with respect to gravity and its height: a pose is
// (u, v, yaw), a translation in the plane perpendicular to `up_world` and a turn about it,
// relative to the start pose. RRTConnect searches that space (yaw scaled by yaw_weight_m_per_rad
// so that distances mix metres and radians), every state and every edge (at check_step_m)
// tested by the caller's `valid`, then the path is simplified.
//
// Deterministic for settings.seed (own seeded generators): the search stops after max_checks
// pose tests; planning_time_s is only a safety net (when it cuts the search, results vary).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"

namespace holdfast {

struct SlidePathSettings {
  long long max_checks = 3000;     ///< pose tests before giving up (deterministic budget)
  double planning_time_s = 2.0;   ///< wall-clock safety net
  /// The search box: the start and goal positions' bounding box grown by this much (m).
  double bounds_margin_m = 0.4;
  double yaw_weight_m_per_rad = 0.2;  ///< 1 rad of turn counts as this many metres
  double range_m = 0.1;               ///< RRTConnect step (m in the scaled space)
  double check_step_m = 0.01;         ///< edge checks every this much (scaled space)
  int simplify_rounds = 5;
  std::uint64_t seed = 1;
};

struct SlidePathResult {
  bool found = false;
  std::string message;        ///< why not, when not found
  std::vector<Pose> poses;    ///< start, the path's vertices, goal (start and goal exact)
  double length_m = 0.0;      ///< in the scaled space
};

/// Throws std::invalid_argument for settings out of range (naming the field) or a goal whose
/// orientation w.r.t. up_world or height differs from the start's by more than 1e-6.
[[nodiscard]] SlidePathResult plan_slide_path(const Pose& T_start, const Pose& T_goal,
                                              const Eigen::Vector3d& up_world,
                                              const std::function<bool(const Pose&)>& valid,
                                              const SlidePathSettings& settings = {});

}  // namespace holdfast
