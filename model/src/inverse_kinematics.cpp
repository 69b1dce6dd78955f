// Projected Levenberg-Marquardt IK for one 7-DOF arm, with seeded random restarts.

#include "holdfast/model/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace holdfast {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxDamping = 1e4;     // an attempt whose damping grows past this has stalled
constexpr double kMinDamping = 1e-12;
constexpr int kProgressWindow = 10;   // iterations over which an attempt must halve its cost

struct Evaluation {
  ArmJacobian J;
  Vector6 error;  // [p_target - p; log(R_target R^T)], world frame
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  double cost = 0.0;  // |error|^2
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

void evaluate(const ArmChain& arm, const ArmVector& q, const Pose& T_world_target,
              const Pose& T_tip_frame, bool frame_is_tip, Evaluation& out) {
  Pose T_world_tip;
  arm_tip_pose_and_jacobian(arm, q, T_world_tip, out.J);
  const Pose T_world_frame = frame_is_tip ? T_world_tip : T_world_tip * T_tip_frame;
  if (!frame_is_tip) {
    // Velocity of a point fixed in the tip link: v + w x r = v - [r]x w.
    const Eigen::Vector3d r = T_world_frame.translation() - T_world_tip.translation();
    out.J.topRows<3>() -= skew(r) * out.J.bottomRows<3>();
  }
  out.error.head<3>() = T_world_target.translation() - T_world_frame.translation();
  const Eigen::AngleAxisd rotation_error(T_world_target.linear() *
                                         T_world_frame.linear().transpose());
  out.error.tail<3>() = rotation_error.angle() * rotation_error.axis();
  out.position_error_m = out.error.head<3>().norm();
  out.orientation_error_rad = std::abs(rotation_error.angle());
  out.cost = out.error.squaredNorm();
}

ArmVector clamp_to_limits(const ArmChain& arm, const ArmVector& q) {
  return q.cwiseMax(arm.lower).cwiseMin(arm.upper);
}

double sample_bound(double limit, double fallback) {
  return std::isfinite(limit) ? limit : fallback;
}

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved: return "solved";
    case IkStatus::kNotConverged: return "not_converged";
  }
  return "unknown";
}

IkResult solve_ik(const ArmChain& arm, const Pose& T_world_target, const IkSettings& settings,
                  const std::optional<ArmVector>& q_start, const Pose& T_tip_frame) {
  if (!(settings.position_tolerance_m > 0.0) || !(settings.orientation_tolerance_rad > 0.0)) {
    throw std::invalid_argument("solve_ik: tolerances must be > 0 (got " +
                                std::to_string(settings.position_tolerance_m) + " m, " +
                                std::to_string(settings.orientation_tolerance_rad) + " rad)");
  }
  if (settings.max_iterations < 1 || settings.max_restarts < 0 ||
      !(settings.initial_damping > 0.0)) {
    throw std::invalid_argument(
        "solve_ik: need max_iterations >= 1, max_restarts >= 0, initial_damping > 0 (got " +
        std::to_string(settings.max_iterations) + ", " + std::to_string(settings.max_restarts) +
        ", " + std::to_string(settings.initial_damping) + ")");
  }
  const bool frame_is_tip = T_tip_frame.matrix().isIdentity(0.0);
  // Seeded at the first restart: most calls converge from q_start, and seeding the 312-word
  // state was 16 % of solve_ik's own time in a stool plan (3.5 % of the run).
  std::optional<std::mt19937_64> rng;

  IkResult best;
  best.position_error_m = std::numeric_limits<double>::infinity();
  best.orientation_error_rad = std::numeric_limits<double>::infinity();
  double best_cost = std::numeric_limits<double>::infinity();
  int total_iterations = 0;

  Evaluation evaluations[2];  // the current and the trial evaluation, swapped by pointer
  Evaluation* current = &evaluations[0];
  Evaluation* trial = &evaluations[1];
  for (int attempt = 0; attempt <= settings.max_restarts; ++attempt) {
    ArmVector q;
    if (attempt == 0) {
      q = q_start ? clamp_to_limits(arm, *q_start) : ArmVector(0.5 * (arm.lower + arm.upper));
      for (int i = 0; i < ArmChain::kDof; ++i) {
        if (!std::isfinite(q(i))) q(i) = 0.0;  // continuous joints without a start value
      }
    } else {
      if (!rng) rng.emplace(settings.seed);
      for (int i = 0; i < ArmChain::kDof; ++i) {
        std::uniform_real_distribution<double> dist(sample_bound(arm.lower(i), -kPi),
                                                    sample_bound(arm.upper(i), kPi));
        q(i) = dist(*rng);
      }
    }
    evaluate(arm, q, T_world_target, T_tip_frame, frame_is_tip, *current);
    double damping = settings.initial_damping;
    bool solved = false;
    double cost_window_start = current->cost;
    for (int it = 0;; ++it) {
      solved = current->position_error_m <= settings.position_tolerance_m &&
               current->orientation_error_rad <= settings.orientation_tolerance_rad;
      if (solved || it >= settings.max_iterations) break;
      // A converging attempt at least halves its cost every kProgressWindow iterations; one
      // that does not sits in a local minimum or against limits: restart instead.
      if (it > 0 && it % kProgressWindow == 0) {
        if (current->cost > 0.5 * cost_window_start) break;
        cost_window_start = current->cost;
      }
      ++total_iterations;
      // LM step: dq = J^T (J J^T + lambda I)^-1 e. Joints resting on a limit that the step
      // would push further out are frozen (their column removed) and the step is recomputed,
      // so the other joints do the work; the result is projected into the limits.
      const ArmJacobian* J = &current->J;  // J_free once a joint is frozen
      ArmJacobian J_free;
      ArmVector dq;
      for (int pass = 0; pass < 2; ++pass) {
        Matrix6 A = *J * J->transpose();
        A.diagonal().array() += damping;
        dq = J->transpose() * A.llt().solve(current->error);  // A is SPD (damping > 0)
        bool froze = false;
        for (int i = 0; i < ArmChain::kDof; ++i) {
          const bool out_low = q(i) <= arm.lower(i) && dq(i) < 0.0;
          const bool out_high = q(i) >= arm.upper(i) && dq(i) > 0.0;
          if ((out_low || out_high) && !J->col(i).isZero(0.0)) {
            if (J != &J_free) {
              J_free = *J;
              J = &J_free;
            }
            J_free.col(i).setZero();
            froze = true;
          }
        }
        if (!froze) break;
      }
      const ArmVector q_trial = clamp_to_limits(arm, q + dq);
      evaluate(arm, q_trial, T_world_target, T_tip_frame, frame_is_tip, *trial);
      if (trial->cost < current->cost) {
        q = q_trial;
        std::swap(current, trial);
        damping = std::max(damping * 0.3, kMinDamping);
      } else {
        damping *= 10.0;
        if (damping > kMaxDamping) break;  // stalled (a limit or a local minimum)
      }
    }
    if (current->cost < best_cost || solved) {
      best_cost = current->cost;
      best.q = q;
      best.position_error_m = current->position_error_m;
      best.orientation_error_rad = current->orientation_error_rad;
    }
    best.attempts = attempt + 1;
    if (solved) {
      best.status = IkStatus::kSolved;
      break;
    }
  }
  best.iterations = total_iterations;
  return best;
}

}  // namespace holdfast
