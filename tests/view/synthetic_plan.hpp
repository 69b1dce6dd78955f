#pragma once
// A small hand-built plan on the stool scene for the view tests: q0 plus two planned
// configurations (28 operations split 14 / 14) and two trajectories. It needs no planner run.

#include <string>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene.hpp"
#include "holdfast/plan/plan.hpp"

namespace holdfast::test {

/// The stool scene (examples/scenes/stool.yaml), loaded from the source tree.
Scene stool_scene();

/// Configuration 1: board on the shelf, 1 environmental contact (4 vertices), a left press (1
/// point). Configuration 2: board shifted 5 cm, 2 environmental contacts, a left grasp (2 points)
/// and a right press (1 point). Trajectory 0->1: one transit step of 7 points; 1->2: a release
/// step (3 points) and a transfer step (40 points). Margins 1.0 + 0.1 j.
Plan synthetic_plan(const Scene& scene, const RobotModel& robot);

}  // namespace holdfast::test
