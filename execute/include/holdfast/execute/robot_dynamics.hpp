#pragma once
// The robot in Simbody (issue 10): the RobotModel's kinematic tree with the URDF's masses and
// inertias (pin joints for revolute/continuous, sliders for prismatic, welds for fixed), every
// movable joint driven by joint PD + gravity compensation, torques saturated at the URDF's
// effort limits. Integrated by CVODE like the object scenes (simulation.hpp).
//
// Not yet here: contact between the fingers and the object (the replay will add the finger
// pads of the robot to a PhysicsScene), joint limit stops, mimic-joint coupling.

#include <string>

#include <Eigen/Core>

#include <holdfast/execute/simulation.hpp>
#include <holdfast/model/robot_model.hpp>

namespace holdfast {

struct RobotHoldResult {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  Eigen::VectorXd q_final;           ///< full q (RobotModel indexing)
  double max_joint_error = 0.0;      ///< max |q - q_ref| over joints and samples (rad or m)
  int worst_q_index = -1;
  double final_joint_error = 0.0;    ///< max |q - q_ref| over joints at the end
  double max_effort_ratio = 0.0;     ///< max |commanded tau| / effort over samples (before saturation)
  SimulationCounts counts;
};

/// Simulates the robot, its root link welded at T_world_root, starting at rest at q_initial and
/// commanded to hold q_ref, for duration_s under gravity_world. Both must have robot.num_q()
/// entries (std::invalid_argument naming both sizes otherwise).
[[nodiscard]] RobotHoldResult simulate_robot_hold(
    const RobotModel& robot, const Pose& T_world_root, const Eigen::VectorXd& q_initial,
    const Eigen::VectorXd& q_ref, const RobotControlSettings& control,
    const IntegratorSettings& settings, double duration_s,
    const Eigen::Vector3d& gravity_world_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81));

/// The joint torques (N m, N) that hold the robot still at q under gravity, from the Simbody
/// tree this module builds (-J^T F_gravity). Cross-checks the tree against the model's own
/// kinematics (gravity_torques in kinematics.hpp).
[[nodiscard]] Eigen::VectorXd holding_torques_simbody(
    const RobotModel& robot, const Pose& T_world_root, const Eigen::VectorXd& q,
    const Eigen::Vector3d& gravity_world_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81));

}  // namespace holdfast
