#pragma once
// Numerical inverse kinematics of one 7-DOF arm (ArmChain) to a full 6-D pose.
//
// Method: Levenberg-Marquardt on the pose error e = [p_target - p; log(R_target R^T)] (world
// frame; metres and radians weighted equally), step dq = J^T (J J^T + lambda I)^-1 e with an
// adaptive damping lambda, every iterate clamped into the joint limits (projected LM); joints
// resting on a limit that the step would push outward are frozen for that step. An attempt
// that does not halve its cost within 10 iterations (a local minimum or a limit), or runs out
// of iterations, is abandoned and the solver restarts from a joint vector drawn uniformly
// within the limits by a std::mt19937_64 seeded with IkSettings::seed, so the result depends
// only on (arm, target, settings, start configuration).
//
// Thread safety: solve_ik keeps all its state on the stack (fixed-size Eigen types), allocates
// nothing, and reads the ArmChain (part of a const RobotModel) only, so any number of threads
// may call it at once; no workspace object is needed.

#include <cstdint>
#include <optional>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast {

struct IkSettings {
  double position_tolerance_m = 1e-5;      ///< solved when |p error| <= this ...
  double orientation_tolerance_rad = 1e-4; ///< ... and the rotation error angle <= this
  int max_iterations = 150;                ///< per attempt
  int max_restarts = 40;                   ///< random restarts after the first attempt
  std::uint64_t seed = 1;                  ///< of the restart sampler
  double initial_damping = 1e-3;           ///< lambda of the first step (m^2)
};

enum class IkStatus {
  kSolved,        ///< within both tolerances and within the joint limits
  kNotConverged,  ///< no attempt reached the tolerances; the result is the best attempt
};

/// "solved" or "not_converged".
const char* to_string(IkStatus status);

struct [[nodiscard]] IkResult {
  IkStatus status = IkStatus::kNotConverged;
  ArmVector q = ArmVector::Zero();     ///< s0..w2, always within the joint limits
  double position_error_m = 0.0;       ///< |p_target - p| at q
  double orientation_error_rad = 0.0;  ///< angle of R_target R^T at q
  int iterations = 0;                  ///< LM iterations over all attempts
  int attempts = 0;                    ///< 1 + restarts used

  bool solved() const { return status == IkStatus::kSolved; }
};

/// Joint values putting frame `T_tip_frame` (fixed in the arm's tip link; identity = the tip
/// link ArmChain::tip_link itself, e.g. <side>_gripper) at `T_world_target`. The first attempt
/// starts from `q_start` if given (clamped into the limits), else from the middle of the joint
/// ranges. Settings are validated: throws std::invalid_argument on non-positive tolerances or
/// negative iteration/restart counts.
IkResult solve_ik(const ArmChain& arm, const Pose& T_world_target, const IkSettings& settings = {},
                  const std::optional<ArmVector>& q_start = std::nullopt,
                  const Pose& T_tip_frame = Pose::Identity());

}  // namespace holdfast
