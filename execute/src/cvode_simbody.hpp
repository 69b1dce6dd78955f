#pragma once
// Private to holdfast::execute (includes Simbody): SUNDIALS CVODE driving a Simbody
// MultibodySystem (shared/notes/dependencies.md, trap 8). y = [q; u]; the right-hand side sets
// the time, copies y into the state, realizes to Acceleration and returns [q_dot; u_dot].
// Quaternion (and any constraint) drift is removed by CVODE's projection calling
// System::project(). BDF, Newton iteration, dense direct linear solver (difference-quotient
// Jacobian).

#include <memory>
#include <string>

#include <Simbody.h>

#include "holdfast/execute/simulation.hpp"

namespace holdfast::detail {

class CvodeSimbodyIntegrator {
 public:
  /// `system` must outlive the integrator and have its topology realized; `initial` gives t0.
  /// Throws std::runtime_error if CVODE cannot be set up.
  CvodeSimbodyIntegrator(const SimTK::MultibodySystem& system, const SimTK::State& initial,
                         const IntegratorSettings& settings);
  ~CvodeSimbodyIntegrator();
  CvodeSimbodyIntegrator(const CvodeSimbodyIntegrator&) = delete;
  CvodeSimbodyIntegrator& operator=(const CvodeSimbodyIntegrator&) = delete;

  /// Integrates to t_out (CVODE interpolates at t_out). False on failure, see message().
  [[nodiscard]] bool advance_to(double t_out);

  /// The state at the last reached time, realized to Stage::Velocity.
  [[nodiscard]] const SimTK::State& state() const;
  [[nodiscard]] const std::string& message() const;
  /// Counts so far (wall time not filled in).
  [[nodiscard]] SimulationCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace holdfast::detail
