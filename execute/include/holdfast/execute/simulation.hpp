#pragma once
// Simulating a PhysicsScene: Simbody multibody dynamics integrated by SUNDIALS CVODE (BDF,
// Newton, dense direct linear solver, quaternions kept unit by CVODE's projection). Simbody's
// own integrators are available only as a cross-check. Simbody and SUNDIALS stay behind this
// header (other modules compile with -DNDEBUG; see shared/notes/dependencies.md, trap 1).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <holdfast/execute/physics_scene.hpp>
#include <holdfast/model/geometry.hpp>

namespace holdfast {

enum class IntegratorKind {
  Cvode,                    ///< the integrator of the execution check
  SimbodyCPodes,            ///< cross-check only
  SimbodyRungeKuttaMerson,  ///< cross-check only (explicit: very many steps on stiff contact)
};

struct IntegratorSettings {
  IntegratorKind kind = IntegratorKind::Cvode;
  double relative_tolerance = 1e-6;
  double absolute_tolerance_q = 1e-9;   ///< generalized positions (m, quaternion units)
  double absolute_tolerance_u = 1e-7;   ///< generalized speeds (m/s, rad/s); <= vt / 100
  double max_step_s = 5e-3;
  long max_steps = 100000;              ///< CVODE steps per output interval (its mxstep)
  double output_interval_s = 5e-3;      ///< trajectory sampling
  double projection_accuracy = 1e-10;   ///< passed to Simbody's project() (not CVODE's eps)
};

/// Throws std::invalid_argument naming the field and value (tolerances <= 0, atol_u > vt/100 ...).
void validate_integrator_settings(const IntegratorSettings& settings,
                                  const ContactSettings& contact);

enum class SimulationStatus {
  Completed,
  IntegratorFailed,  ///< the integrator gave up (message says why); trajectory up to that time
  Stopped,           ///< the caller's stop condition held at a sample; trajectory up to it
};

struct ObjectSample {
  double time_s = 0.0;
  Pose T_world_object = Pose::Identity();
  Eigen::Vector3d angular_velocity_world_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_velocity_world_mps = Eigen::Vector3d::Zero();  ///< of the object origin
};

/// One contact pair at the end of the simulation.
struct ContactSummary {
  std::string object_box;
  std::string other;  ///< support box or pad name
  bool touching = false;
  double normal_force_N = 0.0;
  double friction_force_N = 0.0;
  double area_m2 = 0.0;
  double max_penetration_m = 0.0;
  double max_slip_speed_mps = 0.0;
  Eigen::Vector3d force_on_object_world_N = Eigen::Vector3d::Zero();
};

struct SimulationCounts {
  long rhs_evaluations = 0;       ///< Simbody realizations to Acceleration (all, incl. Jacobians)
  long steps = 0;
  long jacobian_evaluations = 0;  ///< CVODE only
  long projections = 0;           ///< CVODE only
  double wall_time_s = 0.0;
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  std::vector<ObjectSample> trajectory;     ///< t = 0, every output_interval_s, and the end
  std::vector<ContactSummary> final_contacts;
  SimulationCounts counts;
  /// Largest drift of the object origin / orientation from the initial pose, over the samples.
  double max_translation_drift_m = 0.0;
  double max_rotation_drift_rad = 0.0;
  [[nodiscard]] const ObjectSample& final_sample() const { return trajectory.back(); }
};

/// Evaluated at every recorded sample; true ends the simulation there (e.g. the object is lost,
/// so the rest cannot change a verdict).
using StopCondition = std::function<bool(const ObjectSample&)>;

/// Simulates the scene from t = 0 to duration_s, or until `stop` holds at a sample (status
/// Stopped). Invalid scenes or settings throw std::invalid_argument; an integrator failure is a
/// result (status IntegratorFailed).
[[nodiscard]] SimulationResult simulate(const PhysicsScene& scene,
                                        const IntegratorSettings& settings, double duration_s,
                                        const StopCondition& stop = {});

/// Rotation angle (rad) of R_a^T R_b.
[[nodiscard]] double rotation_angle_between(const Pose& T_a, const Pose& T_b);

}  // namespace holdfast
