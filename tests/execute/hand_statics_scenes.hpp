#pragma once
// The hand-statics scenes of shared/notes/simbody-contact.md, shared by the execute tests and
// bench/execute_bench.cpp: a 0.40 x 0.30 x 0.02 m board of 0.5 kg on a finite 0.6 x 0.6 m
// table (top at z = 0), mu_s 0.5, mu_d 0.45, and a two-pad pinch of the same board.

#include <algorithm>
#include <cmath>
#include <functional>

#include "holdfast/execute/physics_scene.hpp"

namespace holdfast::test {

inline constexpr double kMass = 0.5;
inline constexpr double kG = 9.81;
inline constexpr double kMuS = 0.5;
inline constexpr double kTableHalf = 0.3;   // table top spans x, y in [-0.3, 0.3], z = 0
inline constexpr double kBoardHalfX = 0.2;
inline constexpr double kBoardHalfZ = 0.01;
// Verdict tolerances of the execution check (issue 10 defaults).
inline constexpr double kDriftTol_m = 2e-3;
inline constexpr double kRotationTol_rad = M_PI / 180.0;

inline PhysicsObject board(double x_m) {
  PhysicsObject o;
  o.name = "board";
  PlacedBox box;
  box.name = "board";
  box.size_m = Eigen::Vector3d(0.40, 0.30, 0.02);
  o.boxes.push_back(box);
  o.mass_kg = kMass;
  o.inertia_com_kg_m2 = solid_box_inertia(kMass, box.size_m);
  o.friction = {kMuS, 0.45};
  // Start at the self-weight penetration (target_penetration_m), so there is no drop.
  o.T_world_object.translation() = Eigen::Vector3d(x_m, 0.0, kBoardHalfZ - 1e-8);
  return o;
}

inline PhysicsScene table_scene(double board_x_m) {
  PhysicsScene scene;
  scene.object = board(board_x_m);
  PhysicsSupport table;
  table.box.name = "table";
  table.box.size_m = Eigen::Vector3d(0.6, 0.6, 0.05);
  table.box.T_frame_box.translation() = Eigen::Vector3d(0.0, 0.0, -0.025);
  table.friction = {kMuS, 0.45};
  scene.supports.push_back(table);
  return scene;
}

// A force ramped up over 0.1 s, then held.
inline std::function<Wrench(double)> ramped_force(const Eigen::Vector3d& force_tool_N) {
  return [force_tool_N](double t) {
    Wrench w;
    w.force_N = std::min(1.0, t / 0.1) * force_tool_N;
    return w;
  };
}

// Horizontal push along +x at the board's -x end face centre, ratio of mu_s m g.
inline PhysicsScene push_scene(double ratio) {
  PhysicsScene scene = table_scene(0.0);
  ExternalLoad load;
  load.name = "push";
  load.T_object_tool.translation() = Eigen::Vector3d(-kBoardHalfX, 0.0, 0.0);
  load.wrench_tool = ramped_force(Eigen::Vector3d(ratio * kMuS * kMass * kG, 0.0, 0.0));
  scene.loads.push_back(load);
  return scene;
}

// Pressing down on the tip of a 0.15 m overhang whose COM is 0.05 m inside the edge, ratio of
// the tipping force m g 0.05 / 0.15.
inline PhysicsScene press_scene(double ratio) {
  const double com_inside_m = 0.05;
  const double lever_m = kBoardHalfX - com_inside_m;
  PhysicsScene scene = table_scene(kTableHalf - com_inside_m);
  ExternalLoad load;
  load.name = "press";
  load.T_object_tool.translation() = Eigen::Vector3d(kBoardHalfX, 0.0, kBoardHalfZ);
  load.wrench_tool =
      ramped_force(Eigen::Vector3d(0.0, 0.0, -ratio * kMass * kG * com_inside_m / lever_m));
  scene.loads.push_back(load);
  return scene;
}

// Two 0.01 x 0.03 x 0.03 m pads pinch the board's end faces (0.30 x 0.02 m) horizontally with
// force F each; the board hangs in the air: holds while m g < 2 mu_s F.
inline PhysicsScene pinch_scene(double ratio_of_capacity) {
  PhysicsScene scene;
  scene.object = board(0.0);
  scene.object.T_world_object.translation() = Eigen::Vector3d::Zero();
  const double force_N = kMass * kG / (2.0 * kMuS * ratio_of_capacity);
  // Start the pads at their equilibrium penetration F / (k A): the pinch is closed at t = 0,
  // so the board never reaches a slip speed above vt (from there mu_d would apply).
  const double pad_area_m2 = 0.03 * 0.02;
  const double depth_m = force_N / (resolve_contact(scene).stiffness_N_per_m3 * pad_area_m2);
  for (int side : {-1, 1}) {
    PhysicsFingerPad pad;
    pad.name = side < 0 ? "pad_left" : "pad_right";
    pad.size_m = Eigen::Vector3d(0.01, 0.03, 0.03);
    pad.T_world_pad.translation() =
        Eigen::Vector3d(side * (kBoardHalfX + 0.005 - depth_m), 0.0, 0.0);
    pad.press_direction_world = Eigen::Vector3d(-side, 0.0, 0.0);
    pad.friction = {kMuS, 0.45};
    pad.force_N = [force_N](double) { return force_N; };
    scene.pads.push_back(pad);
  }
  return scene;
}

}  // namespace holdfast::test
