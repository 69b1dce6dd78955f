#include "robot_tree.hpp"

#include <algorithm>

#include "simtk_convert.hpp"

namespace holdfast {

namespace detail {

namespace {
SimTK::Body::Rigid link_body(const Link& link) {
  // Massless or inertia-free links get a token mass so the mass matrix stays non-singular.
  double mass = link.has_inertial ? link.inertial.mass_kg : 0.0;
  Eigen::Matrix3d I = link.has_inertial ? link.inertial.inertia_com_kgm2 : Eigen::Matrix3d::Zero();
  if (mass < 1e-6) mass = 1e-6;
  for (int k = 0; k < 3; ++k) I(k, k) = std::max(I(k, k), 1e-9);
  return SimTK::Body::Rigid(mass_properties(mass, link.inertial.com_link_m, I));
}
}  // namespace

RobotTree add_robot_tree(SimTK::SimbodyMatterSubsystem& matter, const RobotModel& robot,
                         const Pose& T_world_root) {
  RobotTree tree;
  tree.link_bodies.resize(static_cast<std::size_t>(robot.num_links()));
  tree.link_bodies[0] = SimTK::MobilizedBody::Weld(matter.Ground(), to_simtk(T_world_root),
                                                   link_body(robot.link(0)), SimTK::Transform());
  // Parents precede children (RobotModel's ordering), so one pass builds the tree.
  for (const Joint& joint : robot.joints()) {
    SimTK::MobilizedBody& parent = tree.link_bodies[static_cast<std::size_t>(joint.parent_link)];
    const SimTK::Body::Rigid body = link_body(robot.link(joint.child_link));
    const SimTK::Transform X_PJ = to_simtk(joint.T_parent_joint);
    SimTK::MobilizedBody& child = tree.link_bodies[static_cast<std::size_t>(joint.child_link)];
    const SimTK::UnitVec3 axis(to_simtk(joint.axis_joint));
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous: {
        // Pin turns about the common z of F and M: put z along the joint axis.
        const SimTK::Transform X_BM(SimTK::Rotation(axis, SimTK::ZAxis), SimTK::Vec3(0));
        child = SimTK::MobilizedBody::Pin(parent, X_PJ * X_BM, body, X_BM);
        break;
      }
      case JointType::kPrismatic: {
        const SimTK::Transform X_BM(SimTK::Rotation(axis, SimTK::XAxis), SimTK::Vec3(0));
        child = SimTK::MobilizedBody::Slider(parent, X_PJ * X_BM, body, X_BM);
        break;
      }
      case JointType::kFixed:
        child = SimTK::MobilizedBody::Weld(parent, X_PJ, body, SimTK::Transform());
        break;
    }
    if (joint.movable()) {
      DrivenJoint d;
      d.mobod = child;
      d.q_index = joint.q_index;
      d.prismatic = joint.type == JointType::kPrismatic;
      d.effort = joint.limits.effort;
      tree.joints.push_back(d);
    }
  }
  return tree;
}

void generalized_gravity(const SimTK::SimbodyMatterSubsystem& matter,
                         const Eigen::Vector3d& gravity_world, const SimTK::State& state,
                         SimTK::Vector& gravity_tau) {
  SimTK::Vector_<SimTK::SpatialVec> F_g(matter.getNumBodies(),
                                        SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  const SimTK::Vec3 g = to_simtk(gravity_world);
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
    const SimTK::MassProperties& mp = mb.getBodyMassProperties(state);
    const SimTK::Vec3 com_G = mb.getBodyRotation(state) * mp.getMassCenter();
    const SimTK::Vec3 f = mp.getMass() * g;
    F_g[b] = SimTK::SpatialVec(com_G % f, f);  // torque about the body origin, force
  }
  matter.multiplyBySystemJacobianTranspose(state, F_g, gravity_tau);
}

void robot_control_torques(const SimTK::SimbodyMatterSubsystem& matter, const RobotTree& tree,
                           const Eigen::VectorXd& q_ref, const RobotControlSettings& control,
                           const Eigen::Vector3d& gravity_world, const SimTK::State& state,
                           std::vector<double>& tau, std::vector<double>& raw) {
  SimTK::Vector gravity_tau;
  if (control.gravity_compensation) generalized_gravity(matter, gravity_world, state, gravity_tau);
  tau.resize(tree.joints.size());
  raw.resize(tree.joints.size());
  for (std::size_t i = 0; i < tree.joints.size(); ++i) {
    const DrivenJoint& j = tree.joints[i];
    double t = 0.0;
    if (j.force_command) {
      t = j.force_command(state.getTime());
    } else {
      const double kp = j.prismatic ? control.kp_prismatic_N_per_m : control.kp_revolute_Nm_per_rad;
      const double kd =
          j.prismatic ? control.kd_prismatic_N_s_per_m : control.kd_revolute_Nm_s_per_rad;
      t = kp * (q_ref[j.q_index] - j.mobod.getOneQ(state, 0)) - kd * j.mobod.getOneU(state, 0);
    }
    if (control.gravity_compensation) t -= gravity_tau[j.mobod.getFirstUIndex(state)];
    raw[i] = t;
    if (control.saturate_at_effort_limits && j.effort > 0.0) t = std::clamp(t, -j.effort, j.effort);
    tau[i] = t;
  }
}

}  // namespace detail

}  // namespace holdfast
