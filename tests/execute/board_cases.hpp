#pragma once
// Board cases shared by the candidate check's and the plan check's tests.

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "test_shapes.hpp"

#include "holdfast/model/environment.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast::test {

// A pinch of a board's top and bottom faces (at z = +-half_z_m) at object (x_m, 0) from its +x
// edge, as the sampler makes it: the gripper frame's y the closing axis (the top face's normal),
// z the approach (-x, into the board), x = y cross z (contact_regions.cpp).
inline GraspSite end_pinch_site(const ObjectModel& board, double x_m, double half_z_m = 0.005) {
  int top = -1;
  for (std::size_t f = 0; f < board.faces().size(); ++f) {
    if (board.faces()[f].side == BoxSide::pos_z) top = static_cast<int>(f);
  }
  GraspSite site;
  site.face_a = top;
  const BoxFace& face = board.faces()[static_cast<std::size_t>(top)];
  site.edge = std::abs(face.axis_u.x()) > 0.5 ? (face.axis_u.x() > 0.0 ? 0 : 1)   // the +x edge:
                                              : (face.axis_v.x() > 0.0 ? 2 : 3);  // +-u, then +-v
  site.pad_a_object_m = Eigen::Vector3d(x_m, 0.0, half_z_m);
  site.pad_b_object_m = Eigen::Vector3d(x_m, 0.0, -half_z_m);
  site.T_object_gripper.linear().col(0) = -Eigen::Vector3d::UnitY();
  site.T_object_gripper.linear().col(1) = Eigen::Vector3d::UnitZ();
  site.T_object_gripper.linear().col(2) = -Eigen::Vector3d::UnitX();
  site.T_object_gripper.translation() = Eigen::Vector3d(x_m, 0.0, 0.0);
  return site;
}

// A grasp at the +x end of a board hanging beside a wall (its +x face on the wall's, mu 0.8),
// pinching the top and bottom faces, and a push down at the grasp. The pinch alone carries what
// its lower pad's bound allows; the QP adds the wall's friction by squeezing the board into the
// wall with the pads' friction, an internal force: a commanded grasp (GraspForce::robust) makes
// it, a held one does not.
struct WallSqueezeCase {
  ObjectModel board = ObjectModel::from_mass(
      "board", {box("board", {0.50, 0.40, 0.01}, Eigen::Vector3d::Zero())}, 0.25,
      Material{"rubber_board", 0.8});
  EnvironmentModel environment{[] {
    Structure wall;
    wall.name = "wall";
    wall.material = Material{"rubber", 0.8};
    wall.boxes.push_back(box("face", {0.10, 1.40, 0.20}, {1.35, 0.0, -0.095}));
    return std::vector<Structure>{wall};
  }()};
  Candidate candidate;
  Operation push;

  WallSqueezeCase() {
    candidate.T_world_object.translation() = Eigen::Vector3d(1.05, 0.0, -0.095);  // +x face at 1.30
    candidate.profile.environment =
        environment_contacts_at(board, environment, candidate.T_world_object);
    const GraspSite site = end_pinch_site(board, 0.20);
    candidate.profile.robot = {grasp_contact(site, 0, Arm::right, board, GripperGeometry{})};
    push.kind = OperationKind::custom;
    push.label = "push down";
    push.T_object_tool.translation() = Eigen::Vector3d(0.20, 0.0, 0.005);
    push.T_object_tool.linear() = rotation_from_rpy({M_PI, 0.0, 0.0});  // tool z = -z
    push.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 1.0);           // 1 N, scaled
  }

  double margin(const ContactProfile& profile) const {
    StabilityQuery q;
    q.want_margin = true;
    return check_stability(build_stability_problem(profile, board, 9.81, push), {}, q).margin;
  }
};

}  // namespace holdfast::test
