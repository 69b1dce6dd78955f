#pragma once
// The static environment: structures (a table, an L- or U-shaped support) made of boxes fixed in
// the world frame, and gravity. Immutable once built; safe to share between threads.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/object.hpp"

namespace holdfast {

/// One rigid static structure. Its boxes are placed in the WORLD frame
/// (PlacedShape::T_parent_shape = T_world_box).
struct Structure {
  std::string name;
  Material material;
  std::vector<PlacedShape> boxes;
};

/// A face of a structure an object can rest on (normal +z) or lean against (vertical normal).
struct SupportFace {
  std::size_t structure_index = 0;
  std::size_t box_index = 0;  ///< within the structure
  BoxSide side = BoxSide::pos_z;
  /// Face frame in the world: origin at the face centre, z = outward normal, x and y in-plane
  /// along the face's u and v axes (see BoxFace).
  Pose T_world_face = Pose::Identity();
  Eigen::Vector2d half_extents_m = Eigen::Vector2d::Zero();  ///< along face x, y
  double mu = 0.0;  ///< the structure material's friction coefficient
  bool upward = true;  ///< true: normal is +z (rest on it); false: vertical (lean on it)
};

/// All structures and gravity.
class EnvironmentModel {
 public:
  /// Default gravity in the world frame, m/s².
  static Eigen::Vector3d default_gravity_world_m_s2() { return {0.0, 0.0, -9.81}; }

  /// Throws std::invalid_argument for non-box shapes, sizes <= 0, mu < 0 or non-finite gravity.
  explicit EnvironmentModel(std::vector<Structure> structures,
                            const Eigen::Vector3d& gravity_world_m_s2 = default_gravity_world_m_s2());

  const std::vector<Structure>& structures() const { return structures_; }
  const Eigen::Vector3d& gravity_world_m_s2() const { return gravity_world_m_s2_; }
  /// Every box face whose outward normal is +z (|n_z - 1| < 1e-9) or horizontal
  /// (|n_z| < 1e-6), structure after structure, box after box, in box_faces() order. Faces are listed per box as they are: a face partly covered by another box (the
  /// top of an L's base under its upright) is listed whole; the planner's collision checks decide
  /// what is usable. Downward faces are never listed.
  const std::vector<SupportFace>& support_faces() const { return support_faces_; }
  /// Total number of boxes over all structures.
  std::size_t box_count() const;
  /// Axis-aligned bounds of every structure box in the world frame (empty if there are none).
  const Eigen::AlignedBox3d& bounds_world_m() const { return bounds_; }

 private:
  std::vector<Structure> structures_;
  Eigen::Vector3d gravity_world_m_s2_;
  std::vector<SupportFace> support_faces_;
  Eigen::AlignedBox3d bounds_;
};

}  // namespace holdfast
