#pragma once
// Private to holdfast::execute (includes Simbody): a RobotModel's kinematic tree added to a
// Simbody matter subsystem, and its joint control (PD + gravity compensation, saturation).

#include <functional>
#include <vector>

#include <Simbody.h>

#include "holdfast/execute/physics_scene.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast::detail {

/// One movable joint as Simbody sees it (one mobility, index 0 of its mobilizer).
struct DrivenJoint {
  SimTK::MobilizedBody mobod;
  int q_index = -1;
  bool prismatic = false;
  double effort = 0.0;
  std::function<double(double)> force_command;  ///< empty: PD towards the reference
};

struct RobotTree {
  std::vector<SimTK::MobilizedBody> link_bodies;  ///< by link index
  std::vector<DrivenJoint> joints;
};

/// Adds the robot (root welded to ground at T_world_root) to `matter`: pins for revolute and
/// continuous joints, sliders for prismatic, welds for fixed ones, the URDF's mass properties
/// (massless links get 1e-6 kg so the mass matrix stays regular).
RobotTree add_robot_tree(SimTK::SimbodyMatterSubsystem& matter, const RobotModel& robot,
                         const Pose& T_world_root);

/// Generalized gravity forces J^T F_g of the whole system (the holding torques are their
/// negative). Needs Stage::Position.
void generalized_gravity(const SimTK::SimbodyMatterSubsystem& matter,
                         const Eigen::Vector3d& gravity_world, const SimTK::State& state,
                         SimTK::Vector& gravity_tau);

/// Joint torques of the controller at the state (Stage::Velocity): PD towards q_ref (or the
/// joint's force command) plus gravity compensation; `raw` before saturation, `tau` after.
void robot_control_torques(const SimTK::SimbodyMatterSubsystem& matter, const RobotTree& tree,
                           const Eigen::VectorXd& q_ref, const RobotControlSettings& control,
                           const Eigen::Vector3d& gravity_world, const SimTK::State& state,
                           std::vector<double>& tau, std::vector<double>& raw);

}  // namespace holdfast::detail
