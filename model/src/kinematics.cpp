// Forward kinematics, Jacobians and gravity torques: single passes over the link tree.

#include "holdfast/model/kinematics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace holdfast {
namespace {

void check_q(const RobotModel& model, const Eigen::VectorXd& q, const char* where) {
  if (q.size() != model.num_q()) {
    throw std::invalid_argument(std::string(where) + ": q has " + std::to_string(q.size()) +
                                " entries, expected " + std::to_string(model.num_q()) +
                                " (one per movable joint of '" + model.name() + "')");
  }
}

void check_workspace(const RobotModel& model, const KinematicsWorkspace& ws, const char* where) {
  if (ws.num_links != model.num_links() || ws.num_q != model.num_q()) {
    throw std::invalid_argument(std::string(where) + ": workspace sized for " +
                                std::to_string(ws.num_links) + " links / " +
                                std::to_string(ws.num_q) + " q entries, model has " +
                                std::to_string(model.num_links()) + " / " +
                                std::to_string(model.num_q()));
  }
}

// The joint's motion: URDF child = joint frame * Rot(axis, q) or * Trans(axis q).
Pose joint_motion(const Joint& joint, double value) {
  Pose M = Pose::Identity();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      M.linear() = Eigen::AngleAxisd(value, joint.axis_joint).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      M.translation() = joint.axis_joint * value;
      break;
    case JointType::kFixed:
      break;
  }
  return M;
}

}  // namespace

KinematicsWorkspace::KinematicsWorkspace(const RobotModel& model)
    : num_links(model.num_links()),
      num_q(model.num_q()),
      T_world_link(static_cast<std::size_t>(model.num_links()), Pose::Identity()),
      T_world_joint(static_cast<std::size_t>(model.num_joints()), Pose::Identity()),
      joint_value(static_cast<std::size_t>(model.num_joints()), 0.0),
      subtree_mass_kg(static_cast<std::size_t>(model.num_links()), 0.0),
      subtree_moment_kgm(static_cast<std::size_t>(model.num_links()), Eigen::Vector3d::Zero()),
      gravity_torque(Eigen::VectorXd::Zero(model.num_q())) {}

void forward_kinematics(const RobotModel& model, KinematicsWorkspace& ws,
                        const Eigen::VectorXd& q) {
  check_q(model, q, "forward_kinematics");
  check_workspace(model, ws, "forward_kinematics");
  if (model.num_links() == 0) return;
  ws.T_world_link[0] = Pose::Identity();
  const std::vector<Joint>& joints = model.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const double value = joint.q_index >= 0 ? q(joint.q_index) : 0.0;
    ws.joint_value[j] = value;
    ws.T_world_joint[j] =
        ws.T_world_link[static_cast<std::size_t>(joint.parent_link)] * joint.T_parent_joint;
    ws.T_world_link[static_cast<std::size_t>(joint.child_link)] =
        ws.T_world_joint[j] * joint_motion(joint, value);
  }
}

const Pose& link_pose(const RobotModel& model, const KinematicsWorkspace& ws, int link) {
  check_workspace(model, ws, "link_pose");
  return ws.T_world_link.at(static_cast<std::size_t>(link));
}

void geometric_jacobian(const RobotModel& model, const KinematicsWorkspace& ws, int link,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>& J_world) {
  geometric_jacobian(model, ws, link, Eigen::Vector3d::Zero(), J_world);
}

void geometric_jacobian(const RobotModel& model, const KinematicsWorkspace& ws, int link,
                        const Eigen::Vector3d& point_link_m,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>& J_world) {
  check_workspace(model, ws, "geometric_jacobian");
  if (link < 0 || link >= model.num_links()) {
    throw std::out_of_range("geometric_jacobian: link index " + std::to_string(link) +
                            " outside [0, " + std::to_string(model.num_links()) + ")");
  }
  if (J_world.cols() != model.num_q()) J_world.resize(6, model.num_q());
  J_world.setZero();
  const Eigen::Vector3d p_world = ws.T_world_link[static_cast<std::size_t>(link)] * point_link_m;
  // Walk from the link to the root; each movable joint on the way contributes its column.
  for (int l = link; l > 0;) {
    const Link& current = model.links()[static_cast<std::size_t>(l)];
    const int j = current.parent_joint;
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    if (joint.q_index >= 0) {
      const Pose& T_world_joint = ws.T_world_joint[static_cast<std::size_t>(j)];
      const Eigen::Vector3d axis_world = T_world_joint.linear() * joint.axis_joint;
      if (joint.type == JointType::kPrismatic) {
        J_world.col(joint.q_index).head<3>() = axis_world;
      } else {
        J_world.col(joint.q_index).head<3>() =
            axis_world.cross(p_world - T_world_joint.translation());
        J_world.col(joint.q_index).tail<3>() = axis_world;
      }
    }
    l = current.parent_link;
  }
}

const Eigen::VectorXd& gravity_torques(const RobotModel& model, KinematicsWorkspace& ws,
                                       const Eigen::VectorXd& q,
                                       const Eigen::Vector3d& gravity_world_mps2) {
  forward_kinematics(model, ws, q);
  const std::vector<Link>& links = model.links();
  // Backward pass: subtree mass and first moment (sum m * com) in the world frame.
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Inertial& in = links[l].inertial;
    ws.subtree_mass_kg[l] = in.mass_kg;
    ws.subtree_moment_kgm[l] = in.mass_kg * (ws.T_world_link[l] * in.com_link_m);
  }
  for (std::size_t l = links.size(); l-- > 1;) {
    const auto parent = static_cast<std::size_t>(links[l].parent_link);
    ws.subtree_mass_kg[parent] += ws.subtree_mass_kg[l];
    ws.subtree_moment_kgm[parent] += ws.subtree_moment_kgm[l];
  }
  // tau_j = dV/dq_j, V = -sum m g.c: revolute -a.((sum m (c - o)) x g), prismatic -M g.a.
  ws.gravity_torque.setZero();
  for (const Joint& joint : model.joints()) {
    if (joint.q_index < 0) continue;
    const auto j = static_cast<std::size_t>(&joint - model.joints().data());
    const auto child = static_cast<std::size_t>(joint.child_link);
    const Pose& T_world_joint = ws.T_world_joint[j];
    const Eigen::Vector3d axis_world = T_world_joint.linear() * joint.axis_joint;
    const double mass = ws.subtree_mass_kg[child];
    if (joint.type == JointType::kPrismatic) {
      ws.gravity_torque(joint.q_index) = -mass * gravity_world_mps2.dot(axis_world);
    } else {
      const Eigen::Vector3d lever =
          ws.subtree_moment_kgm[child] - mass * T_world_joint.translation();
      ws.gravity_torque(joint.q_index) = -axis_world.dot(lever.cross(gravity_world_mps2));
    }
  }
  return ws.gravity_torque;
}

namespace {

// R p += R Z_pre t; R = R Z_pre R_z(q): one sincos and a 2-column update per joint (the chain
// is z-aligned, robot_model.hpp).
inline void step_joint(const Pose& Z_pre, double q, Eigen::Matrix3d& R, Eigen::Vector3d& p) {
  p += R * Z_pre.translation();
  R = R * Z_pre.linear();
  const double c = std::cos(q);
  const double s = std::sin(q);
  const Eigen::Vector3d x = R.col(0);
  R.col(0) = c * x + s * R.col(1);
  R.col(1) = c * R.col(1) - s * x;
}

Pose tip_pose(const ArmChain& arm, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Pose T = Pose::Identity();
  T.linear() = R * arm.Z_post.linear();
  T.translation() = p + R * arm.Z_post.translation();
  return T;
}

}  // namespace

Pose arm_tip_pose(const ArmChain& arm, const ArmVector& q_arm) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < ArmChain::kDof; ++i) {
    step_joint(arm.Z_pre[static_cast<std::size_t>(i)], q_arm(i), R, p);
  }
  return tip_pose(arm, R, p);
}

void arm_tip_pose_and_jacobian(const ArmChain& arm, const ArmVector& q_arm, Pose& T_world_tip,
                               ArmJacobian& J_world) {
  Eigen::Matrix<double, 3, ArmChain::kDof> origins_world;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < ArmChain::kDof; ++i) {
    step_joint(arm.Z_pre[static_cast<std::size_t>(i)], q_arm(i), R, p);
    J_world.col(i).tail<3>() = R.col(2);  // the joint's axis: z, unchanged by its own rotation
    origins_world.col(i) = p;
  }
  T_world_tip = tip_pose(arm, R, p);
  const Eigen::Vector3d p_tip = T_world_tip.translation();
  for (int i = 0; i < ArmChain::kDof; ++i) {
    const Eigen::Vector3d a = J_world.col(i).tail<3>();
    J_world.col(i).head<3>() = a.cross(p_tip - origins_world.col(i));
  }
}

ArmVector arm_joint_values(const ArmChain& arm, const Eigen::VectorXd& q) {
  ArmVector q_arm;
  for (int i = 0; i < ArmChain::kDof; ++i) {
    const int index = arm.q_indices[static_cast<std::size_t>(i)];
    if (index < 0 || index >= q.size()) {
      throw std::invalid_argument("arm_joint_values: arm '" + arm.name + "' needs q entry " +
                                  std::to_string(index) + ", q has " + std::to_string(q.size()));
    }
    q_arm(i) = q(index);
  }
  return q_arm;
}

void set_arm_joint_values(const ArmChain& arm, const ArmVector& q_arm, Eigen::VectorXd& q) {
  for (int i = 0; i < ArmChain::kDof; ++i) {
    const int index = arm.q_indices[static_cast<std::size_t>(i)];
    if (index < 0 || index >= q.size()) {
      throw std::invalid_argument("set_arm_joint_values: arm '" + arm.name + "' needs q entry " +
                                  std::to_string(index) + ", q has " + std::to_string(q.size()));
    }
    q(index) = q_arm(i);
  }
}

}  // namespace holdfast
