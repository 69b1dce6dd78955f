#pragma once
// Operation access (design.md "Operation feasibility"): does the tool reach its application
// point without passing into a support, a gripper or the robot?
//
// The tool is a swept cylinder of the operation's tool_radius_m around its axis, from the
// application point back along -z_tool for the approach length (the side the tool comes from)
// and forward along +z_tool for tool_length_m (a drill or blade exiting the far face must not
// pass into what lies behind it). The object itself is what the tool works on and is never an
// obstacle. The cylinder is tested as a capsule (conservative by the radius at its two ends).
//
// Everything here is plain geometry on primitive shapes (no FCL): exact segment-to-box distance
// (by convex minimisation along the segment), segment-to-segment distance for cylinders and
// capsules, point-to-segment for spheres. Pure functions; safe from any thread.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/task.hpp"

namespace holdfast {

/// A swept tool in the world frame: the segment start -> end with a radius.
struct ToolSweep {
  Eigen::Vector3d start_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_world_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

/// The sweep of `operation` when the object is at T_world_object: from the application point
/// minus approach_length_m along z_tool to the point plus tool_length_m along z_tool.
[[nodiscard]] ToolSweep tool_sweep(const Operation& operation, const Pose& T_world_object,
                                   double approach_length_m);

/// Distance (m) from the segment a-b to the solid box (size_m, centred at T_world_box); 0 when
/// the segment touches or enters the box.
[[nodiscard]] double segment_box_distance(const Eigen::Vector3d& a_world,
                                          const Eigen::Vector3d& b_world, const Pose& T_world_box,
                                          const Eigen::Vector3d& size_m);

/// True when the sweep comes closer than its radius (minus `tolerance_m`) to the shape placed at
/// T_world_shape. Cylinders are taken as capsules (their axis segment with their radius).
[[nodiscard]] bool sweep_hits_shape(const ToolSweep& sweep, const Shape& shape,
                                    const Pose& T_world_shape, double tolerance_m = 1e-9);

/// Obstacles the tool must avoid, all placed in the world frame.
struct AccessObstacles {
  std::vector<PlacedShape> shapes_world;  ///< PlacedShape::T_parent_shape = T_world_shape
};

/// The index of the first obstacle the sweep hits, or -1 when the tool has access.
[[nodiscard]] int first_blocking_obstacle(const ToolSweep& sweep, const AccessObstacles& obstacles,
                                          double tolerance_m = 1e-9);

/// A per-(candidate, operation) access bitset: bit k set = operation k is accessible.
class AccessMask {
 public:
  AccessMask() = default;
  explicit AccessMask(std::size_t operations) : words_((operations + 63) / 64, 0), size_(operations) {}
  std::size_t size() const { return size_; }
  [[nodiscard]] bool test(std::size_t k) const { return (words_.at(k / 64) >> (k % 64)) & 1u; }
  void set(std::size_t k, bool value = true) {
    const std::uint64_t bit = std::uint64_t{1} << (k % 64);
    if (value) words_.at(k / 64) |= bit; else words_.at(k / 64) &= ~bit;
  }
  std::size_t count() const;
  const std::vector<std::uint64_t>& words() const { return words_; }
  bool operator==(const AccessMask& other) const { return size_ == other.size_ && words_ == other.words_; }

 private:
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

/// Access of every operation of `task` for the object at T_world_object among `obstacles`.
[[nodiscard]] AccessMask operation_access(const TaskModel& task, const Pose& T_world_object,
                                          const AccessObstacles& obstacles,
                                          double approach_length_m);

}  // namespace holdfast
