#pragma once
// The manipulated object: a rigid body made of boxes, its mass properties and its material.
//
// Frames: every pose and vector here is in the OBJECT frame unless its name says otherwise.
// An ObjectModel is immutable once built and safe to share between threads.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/model/geometry.hpp"

namespace holdfast {

/// A surface material and its Coulomb friction coefficient (dimensionless, >= 0). When two
/// materials touch, later modules decide how to combine the two coefficients.
struct Material {
  std::string name;
  double mu = 0.0;
};

/// Which face of a box, named by its outward normal in the box's own frame.
enum class BoxSide { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };

/// "+x", "-x", "+y", "-y", "+z", "-z".
std::string_view to_string(BoxSide side);
/// Inverse of to_string; returns false (and leaves `side` alone) for any other text.
[[nodiscard]] bool box_side_from_string(std::string_view text, BoxSide& side);

/// One rectangular face of a box, in the frame the box is placed in (the "parent": the object
/// frame for objects, the world frame for structures).
///
/// Face frame T_parent_face: origin at the face centre, z = outward normal, x = axis_u,
/// y = axis_v (right-handed). Points on the face are given in face coordinates (u, v) in metres,
/// measured from the centre along axis_u and axis_v; |u| <= half_extents_m.x(),
/// |v| <= half_extents_m.y(). In the box's own frame the axes are:
///   +z: u = +x, v = +y      -z: u = +x, v = -y
///   +x: u = +y, v = +z      -x: u = -y, v = +z
///   +y: u = -x, v = +z      -y: u = +x, v = +z
/// so the side faces of an upright box have v pointing up.
struct BoxFace {
  std::size_t box_index = 0;  ///< index of the box in its owner's list
  BoxSide side = BoxSide::pos_z;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward unit normal, parent frame
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  ///< parent frame
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  ///< unit, in-plane, parent frame
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  ///< unit, in-plane, parent frame
  Eigen::Vector2d half_extents_m = Eigen::Vector2d::Zero();  ///< along axis_u, axis_v

  /// The face frame in the parent frame (see above).
  Pose T_parent_face() const;
  /// The point at face coordinates (u, v), in the parent frame.
  Eigen::Vector3d point_m(const Eigen::Vector2d& uv_m) const;
  /// True when (u, v) lies on the face, allowing `tolerance_m` beyond its edges.
  bool contains(const Eigen::Vector2d& uv_m, double tolerance_m = 1e-9) const;
};

/// The six faces of a box placed at `box.T_parent_shape`, in the order +x, -x, +y, -y, +z, -z.
/// Precondition: `box.shape` holds a BoxShape with positive sizes (std::invalid_argument if not).
std::array<BoxFace, 6> box_faces(const PlacedShape& box, std::size_t box_index);

/// Mass, centre of mass and inertia of a rigid body.
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d com_object_m = Eigen::Vector3d::Zero();
  /// Inertia tensor about the COM, axes of the object frame, kg·m².
  Eigen::Matrix3d inertia_com_object_kgm2 = Eigen::Matrix3d::Zero();
};

/// Mass properties of solid boxes of uniform density (kg/m³) placed in the object frame.
/// The boxes must not overlap (overlapping volume would be counted twice).
/// Precondition: every shape is a BoxShape with positive sizes; density > 0.
MassProperties box_mass_properties(const std::vector<PlacedShape>& boxes_object,
                                   double density_kg_m3);

/// The rigid object the robot keeps stable. Built from boxes placed in the object frame
/// (PlacedShape::T_parent_shape = T_object_box). Its mass properties come from one of:
///  - from_density: uniform density over the boxes;
///  - from_mass:    the given mass spread uniformly over the boxes' union;
///  - given explicitly (constructor with MassProperties).
/// In the first two cases the boxes must not overlap: the union's volume is taken as the sum of
/// the boxes' volumes. Invalid arguments (non-box shapes, sizes <= 0, mass <= 0, mu < 0) throw
/// std::invalid_argument: user input is validated by the scene loader before it gets here.
class ObjectModel {
 public:
  ObjectModel(std::string name, std::vector<PlacedShape> boxes_object, MassProperties mass,
              Material material);
  static ObjectModel from_density(std::string name, std::vector<PlacedShape> boxes_object,
                                  double density_kg_m3, Material material);
  static ObjectModel from_mass(std::string name, std::vector<PlacedShape> boxes_object,
                               double mass_kg, Material material);

  const std::string& name() const { return name_; }
  /// The boxes, poses T_object_box.
  const std::vector<PlacedShape>& boxes() const { return boxes_; }
  const MassProperties& mass_properties() const { return mass_; }
  double mass_kg() const { return mass_.mass_kg; }
  const Eigen::Vector3d& com_object_m() const { return mass_.com_object_m; }
  const Eigen::Matrix3d& inertia_com_object_kgm2() const { return mass_.inertia_com_object_kgm2; }
  const Material& material() const { return material_; }
  /// Sum of the boxes' volumes (m³).
  double volume_m3() const { return volume_m3_; }
  /// Axis-aligned bounds of all boxes in the object frame.
  const Eigen::AlignedBox3d& bounds_object_m() const { return bounds_; }
  /// The faces of each box (6 per box, box after box, in box_faces() order), object frame.
  /// Faces of different boxes that touch are all listed; nothing is merged or removed.
  const std::vector<BoxFace>& faces() const { return faces_; }
  /// The face `side` of box `box_index`. std::out_of_range if there is no such box.
  const BoxFace& face(std::size_t box_index, BoxSide side) const;
  /// Index of the box called `box_name`, or boxes().size() if none is.
  std::size_t box_index(const std::string& box_name) const;

 private:
  std::string name_;
  std::vector<PlacedShape> boxes_;
  MassProperties mass_;
  Material material_;
  double volume_m3_ = 0.0;
  Eigen::AlignedBox3d bounds_;
  std::vector<BoxFace> faces_;
};

/// Axis-aligned bounds, in the parent frame, of a box placed at box.T_parent_shape.
Eigen::AlignedBox3d placed_box_bounds(const PlacedShape& box);

}  // namespace holdfast
