#include "holdfast/execute/robot_dynamics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Simbody.h>

#include "cvode_simbody.hpp"
#include "robot_tree.hpp"
#include "simtk_convert.hpp"

namespace holdfast {
namespace {

using detail::from_simtk;
using detail::to_simtk;

// The robot alone in a Simbody system. Subsystems refer to `system`, so it is not movable.
struct RobotSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  detail::RobotTree tree;
  Eigen::VectorXd q_ref;
  RobotControlSettings control;
  Eigen::Vector3d gravity_world;

  RobotSystem(const RobotModel& robot, const Pose& T_world_root, const Eigen::VectorXd& q,
              const RobotControlSettings& settings, const Eigen::Vector3d& g);
  RobotSystem(const RobotSystem&) = delete;
  RobotSystem& operator=(const RobotSystem&) = delete;

  void control_torques(const SimTK::State& state, std::vector<double>& tau,
                       std::vector<double>& raw) const {
    detail::robot_control_torques(matter, tree, q_ref, control, gravity_world, state, tau, raw);
  }
};

class RobotControlForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit RobotControlForce(const RobotSystem& robot) : robot_(robot) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& /*body_forces*/,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                 SimTK::Vector& mobility_forces) const override {
    std::vector<double> tau;
    std::vector<double> raw;
    robot_.control_torques(state, tau, raw);
    for (std::size_t i = 0; i < tau.size(); ++i) {
      robot_.tree.joints[i].mobod.applyOneMobilityForce(state, 0, tau[i], mobility_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& /*state*/) const override { return 0.0; }

 private:
  const RobotSystem& robot_;
};

RobotSystem::RobotSystem(const RobotModel& robot, const Pose& T_world_root,
                         const Eigen::VectorXd& q, const RobotControlSettings& settings,
                         const Eigen::Vector3d& g)
    : q_ref(q), control(settings), gravity_world(g) {
  SimTK::Force::UniformGravity(forces, matter, to_simtk(g));
  tree = detail::add_robot_tree(matter, robot, T_world_root);
  // Force::Custom takes ownership of the implementation (Simbody's API).
  SimTK::Force::Custom(forces, new RobotControlForce(*this));
}

}  // namespace


namespace {
using detail::DrivenJoint;
}  // namespace

Eigen::VectorXd holding_torques_simbody(const RobotModel& robot, const Pose& T_world_root,
                                       const Eigen::VectorXd& q,
                                       const Eigen::Vector3d& gravity_world_mps2) {
  if (q.size() != robot.num_q()) {
    throw std::invalid_argument("holding_torques_simbody: q has " + std::to_string(q.size()) +
                                " entries, the robot has " + std::to_string(robot.num_q()));
  }
  const RobotSystem rs(robot, T_world_root, q, RobotControlSettings{}, gravity_world_mps2);
  SimTK::State state = rs.system.realizeTopology();
  rs.system.realizeModel(state);
  for (const DrivenJoint& j : rs.tree.joints) j.mobod.setOneQ(state, 0, q[j.q_index]);
  rs.system.realize(state, SimTK::Stage::Position);
  SimTK::Vector gravity_tau;
  detail::generalized_gravity(rs.matter, rs.gravity_world, state, gravity_tau);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(robot.num_q());
  for (const DrivenJoint& j : rs.tree.joints) tau[j.q_index] = -gravity_tau[j.mobod.getFirstUIndex(state)];
  return tau;
}

RobotHoldResult simulate_robot_hold(const RobotModel& robot, const Pose& T_world_root,
                                    const Eigen::VectorXd& q_initial,
                                    const Eigen::VectorXd& q_ref,
                                    const RobotControlSettings& control,
                                    const IntegratorSettings& settings, double duration_s,
                                    const Eigen::Vector3d& gravity_world_mps2) {
  for (const auto& [name, v] : {std::pair<const char*, const Eigen::VectorXd*>{"q_initial", &q_initial},
                                {"q_ref", &q_ref}}) {
    if (v->size() != robot.num_q()) {
      throw std::invalid_argument(std::string("simulate_robot_hold: ") + name + " has " +
                                  std::to_string(v->size()) + " entries, the robot has " +
                                  std::to_string(robot.num_q()));
    }
  }
  if (robot.num_links() == 0) throw std::invalid_argument("simulate_robot_hold: empty robot model");
  if (!(duration_s > 0.0)) throw std::invalid_argument("simulate_robot_hold: duration_s must be > 0");
  const auto wall_start = std::chrono::steady_clock::now();
  const RobotSystem rs(robot, T_world_root, q_ref, control, gravity_world_mps2);
  SimTK::State state = rs.system.realizeTopology();
  rs.system.realizeModel(state);
  for (const DrivenJoint& j : rs.tree.joints) j.mobod.setOneQ(state, 0, q_initial[j.q_index]);
  rs.system.realize(state, SimTK::Stage::Velocity);

  RobotHoldResult result;
  std::vector<double> tau;
  std::vector<double> raw;
  auto record = [&](const SimTK::State& s) {
    rs.control_torques(s, tau, raw);
    for (std::size_t i = 0; i < rs.tree.joints.size(); ++i) {
      const DrivenJoint& j = rs.tree.joints[i];
      const double err = std::abs(j.mobod.getOneQ(s, 0) - q_ref[j.q_index]);
      if (err > result.max_joint_error) {
        result.max_joint_error = err;
        result.worst_q_index = j.q_index;
      }
      if (j.effort > 0.0) result.max_effort_ratio = std::max(result.max_effort_ratio, std::abs(raw[i]) / j.effort);
    }
  };
  record(state);
  detail::CvodeSimbodyIntegrator integrator(rs.system, state, settings);
  const long n_out = std::max(1L, static_cast<long>(std::ceil(duration_s / settings.output_interval_s - 1e-9)));
  for (long k = 1; k <= n_out; ++k) {
    const double t = k == n_out ? duration_s : k * settings.output_interval_s;
    const bool ok = integrator.advance_to(t);
    record(integrator.state());
    if (!ok) {
      result.status = SimulationStatus::IntegratorFailed;
      result.message = integrator.message();
      break;
    }
  }
  result.q_final = q_ref;
  for (const DrivenJoint& j : rs.tree.joints) {
    result.q_final[j.q_index] = j.mobod.getOneQ(integrator.state(), 0);
    result.final_joint_error =
        std::max(result.final_joint_error, std::abs(result.q_final[j.q_index] - q_ref[j.q_index]));
  }
  result.counts = integrator.counts();
  result.counts.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace holdfast
