#pragma once
// Deterministic field values for the DDS tests, as plain formulas (no holdfast or Eigen types)
// so that the holdfast publisher and the independent Fast DDS subscriber compute the same
// expected values. Every value depends on the sample's index so a reordered, duplicated or
// corrupted sample cannot pass.

#include <cstdint>
#include <string>

namespace holdfast_test {

// ---- ExecutionState sample i ----
inline double state_time_s(std::uint64_t i) { return 0.001 * static_cast<double>(i); }
inline double state_joint(std::uint64_t i, int arm, int kind, int j) {
  // arm 0 left, 1 right; kind 0 position, 1 velocity; j joint 0..6
  return 0.5 * arm - 0.25 * kind + 0.01 * j + 1e-4 * static_cast<double>(i % 1000);
}
inline double state_gripper_m(std::uint64_t i, int arm) { return 0.02 + 0.001 * arm + 1e-6 * static_cast<double>(i % 100); }
inline double state_object_position_m(std::uint64_t i, int axis) { return 0.6 + 0.1 * axis + 1e-5 * static_cast<double>(i % 500); }
// A unit quaternion (x, y, z, w) with w > 0: a rotation of angle a about z, a = 1e-3 * (i % 300).
inline double state_object_quaternion(std::uint64_t i, int c) {
  const double half = 0.5e-3 * static_cast<double>(i % 300);
  const double q[4] = {0.0, 0.0, __builtin_sin(half), __builtin_cos(half)};
  return q[c];
}
inline double state_twist(std::uint64_t i, int linear, int axis) { return (linear ? 0.01 : 0.02) * axis + 1e-6 * static_cast<double>(i % 7); }
inline std::int32_t state_configuration(std::uint64_t i) { return static_cast<std::int32_t>(i / 2500); }
inline std::int32_t state_operation(std::uint64_t i) { return static_cast<std::int32_t>(i % 17) - 1; }
inline double state_drift_m(std::uint64_t i) { return 1e-7 * static_cast<double>(i % 1000); }
inline double state_drift_rad(std::uint64_t i) { return 2e-7 * static_cast<double>(i % 1000); }
inline int state_verdict(std::uint64_t i) { return static_cast<int>(i % 3); }  // PENDING..UNSTABLE

// ---- Plan p (request id "plan-<p>") ----
inline std::string plan_request_id(int p) { return "plan-" + std::to_string(p); }
inline std::string plan_scene(int p) { return "examples/scenes/task" + std::to_string(p % 4 + 1) + ".yaml"; }
inline int plan_configurations(int p) { return 2 + p % 3; }
inline double plan_joint(int p, int c, int arm, int j) { return 0.1 * p + 0.01 * c + 0.5 * arm - 0.05 * j; }
inline double plan_object_position_m(int p, int c, int axis) { return 0.5 + 0.01 * p + 0.1 * c + 0.2 * axis; }
inline int plan_contacts(int c) { return 1 + c % 3; }
inline std::string plan_site(int c, int k) { return "support-" + std::to_string(c) + "-" + std::to_string(k); }
inline int plan_region_vertices(int k) { return 3 + k; }
inline double plan_vertex_m(int c, int k, int v, int axis) { return 0.001 * (100 * c + 10 * k + v) + 0.05 * axis; }
inline int plan_operations(int p) { return 4 + p; }
inline std::string plan_operation_label(int o) { return "op-" + std::to_string(o); }
inline double plan_force_N(int o, int axis) { return axis == 2 ? -(10.0 + o) : 0.5 * o + axis; }
inline int plan_points(int t, int s) { return 5 + 3 * t + s; }
inline double plan_point_time_s(int t, int s, int k) { return 0.1 * k + 10.0 * t + 1.0 * s; }
inline double plan_margin(int g, int k) { return 1.0 + 0.125 * g + 0.0625 * k; }

}  // namespace holdfast_test
