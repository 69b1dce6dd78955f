#pragma once
// An independent re-check of a plan (issue 6 "Done when"): it shares no code path with the
// planner's own checks. Every trajectory is re-interpolated densely (no robot or carried-object
// point moves more than max_link_step_m and no joint more than max_joint_step_rad between checked
// states) and each state checked for collisions; joint positions and velocities against the
// URDF limits; the object stable under gravity (Eq. 2, zero operation wrench) at every waypoint
// with the contacts it has there; starts and ends matching the configurations; segments covering
// every operation once, in order; margins re-solved.

#include <string>
#include <vector>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene.hpp"
#include "holdfast/plan/plan.hpp"

namespace holdfast {

struct PlanCheckSettings {
  double max_link_step_m = 0.01;
  double max_joint_step_rad = 0.017453292519943295;  // 1 degree
  double joint_tolerance_rad = 1e-6;        ///< slack on position limits
  double velocity_tolerance = 1e-6;         ///< relative slack on velocity limits
  double match_tolerance = 1e-6;            ///< start/end vs configuration (rad, m)
  double margin_tolerance = 1e-6;           ///< re-solved margin vs the plan's
  int friction_edges = 8;
};

struct PlanIssue {
  std::string where;  ///< e.g. "trajectories[1].steps[2].points[14]"
  std::string what;   ///< e.g. "left_wrist collides with environment/table"
};

struct PlanCheckReport {
  std::vector<PlanIssue> issues;
  long long states_checked = 0;     ///< collision-checked states (dense)
  long long waypoints_checked = 0;  ///< stability-checked waypoints
  [[nodiscard]] bool ok() const { return issues.empty(); }
};

/// Re-checks `plan` against the scene and robot it was made for.
[[nodiscard]] PlanCheckReport check_plan(const Plan& plan, const Scene& scene,
                                         const RobotModel& robot,
                                         const PlanCheckSettings& settings = {});

}  // namespace holdfast
