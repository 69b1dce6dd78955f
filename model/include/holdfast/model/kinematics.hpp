#pragma once
// Forward kinematics, geometric Jacobians and gravity torques over a RobotModel.
//
// Model/workspace split: the RobotModel is const; every per-query value lives in a
// KinematicsWorkspace built once from the model (one per thread). None of the functions below
// allocates once the workspace exists and the output matrices have the right size.
//
// q: one entry per movable joint, ordered as RobotModel documents (Joint::q_index). Every
// function checks q.size() == model.num_q() and throws std::invalid_argument naming expected
// and actual sizes otherwise. Poses are in the URDF root frame, called "world" here (for the
// project's Baxter the robot base frame is the world frame).

#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast {

/// Per-query buffers, sized once for one model. The members are written by the functions below
/// and only read by users (through link_pose() / T_world_links()).
class KinematicsWorkspace {
 public:
  explicit KinematicsWorkspace(const RobotModel& model);

  /// World pose of every link after the last forward_kinematics() (or gravity_torques()).
  const std::vector<Pose>& T_world_links() const { return T_world_link; }

  int num_links = 0;
  int num_q = 0;
  std::vector<Pose> T_world_link;             ///< per link
  std::vector<Pose> T_world_joint;            ///< per joint: joint frame before its motion
  std::vector<double> joint_value;            ///< per joint: q value (0 for fixed joints)
  std::vector<double> subtree_mass_kg;        ///< per link: mass of the link and its subtree
  std::vector<Eigen::Vector3d> subtree_moment_kgm;  ///< per link: sum m * com_world, subtree
  Eigen::VectorXd gravity_torque;             ///< result of gravity_torques()
};

/// Computes the world pose of every link at q (the single forward pass over the tree; URDF
/// semantics: T_parent_child = T_parent_joint * Motion(axis, q)).
void forward_kinematics(const RobotModel& model, KinematicsWorkspace& ws, const Eigen::VectorXd& q);

/// World pose of `link` from the last forward_kinematics(). Throws std::out_of_range on a bad
/// index.
const Pose& link_pose(const RobotModel& model, const KinematicsWorkspace& ws, int link);

/// Geometric Jacobian of the origin of `link` (or of a point fixed in it, `point_link_m` in the
/// link frame) at the configuration of the last forward_kinematics(): rows 0-2 the linear
/// velocity, rows 3-5 the angular velocity, both in the world frame; one column per q entry
/// (zero for joints not between the root and the link; a mimic joint has its own column, add
/// it times its multiplier to the mimicked joint's column if q follows the mimic rule). J is
/// resized if it is not 6 x num_q
/// (pass a sized matrix to avoid the allocation).
void geometric_jacobian(const RobotModel& model, const KinematicsWorkspace& ws, int link,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>& J_world);
void geometric_jacobian(const RobotModel& model, const KinematicsWorkspace& ws, int link,
                        const Eigen::Vector3d& point_link_m,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>& J_world);

/// Generalized forces (N·m for revolute, N for prismatic joints) the joints must exert to hold
/// the robot still at q under gravity, i.e. dV/dq with V = -sum_links m g·com_world. Runs
/// forward_kinematics(q) itself; the result lives in the workspace (valid until its next use).
/// `gravity_world_mps2` e.g. (0, 0, -9.81).
const Eigen::VectorXd& gravity_torques(const RobotModel& model, KinematicsWorkspace& ws,
                                       const Eigen::VectorXd& q,
                                       const Eigen::Vector3d& gravity_world_mps2);

// ---- Per-arm fast paths (fixed sizes, used by IK; no workspace needed) ----

using ArmVector = Eigen::Matrix<double, ArmChain::kDof, 1>;
using ArmJacobian = Eigen::Matrix<double, 6, ArmChain::kDof>;

/// World pose of the arm's tip link (ArmChain::tip_link) for the seven arm joint values q_arm
/// (s0..w2). Assumes the other joints do not move the arm (true for the chains the model finds).
[[nodiscard]] Pose arm_tip_pose(const ArmChain& arm, const ArmVector& q_arm);

/// Tip pose and the geometric Jacobian of the tip origin (rows: linear, angular; world frame;
/// columns s0..w2).
void arm_tip_pose_and_jacobian(const ArmChain& arm, const ArmVector& q_arm, Pose& T_world_tip,
                               ArmJacobian& J_world);

/// The seven arm entries of a full q, and back.
[[nodiscard]] ArmVector arm_joint_values(const ArmChain& arm, const Eigen::VectorXd& q);
void set_arm_joint_values(const ArmChain& arm, const ArmVector& q_arm, Eigen::VectorXd& q);

}  // namespace holdfast
