#include "holdfast/model/object.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace holdfast {
namespace {

const BoxShape& require_box(const PlacedShape& placed) {
  const auto* box = std::get_if<BoxShape>(&placed.shape);
  if (box == nullptr) {
    throw std::invalid_argument("shape '" + placed.name + "' must be a BoxShape");
  }
  if (!(box->size_m.array() > 0.0).all() || !box->size_m.allFinite()) {
    throw std::invalid_argument("box '" + placed.name + "' must have positive finite sizes");
  }
  return *box;
}

double box_volume_m3(const BoxShape& box) { return box.size_m.prod(); }

// Face axes in the box frame, per side: outward normal, u, v (see object.hpp).
struct SideAxes {
  BoxSide side;
  int normal_axis;
  double normal_sign;
  Eigen::Vector3d u;
  Eigen::Vector3d v;
};

const std::array<SideAxes, 6>& side_axes() {
  static const std::array<SideAxes, 6> kAxes = {{
      {BoxSide::pos_x, 0, +1.0, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
      {BoxSide::neg_x, 0, -1.0, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
      {BoxSide::pos_y, 1, +1.0, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
      {BoxSide::neg_y, 1, -1.0, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
      {BoxSide::pos_z, 2, +1.0, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()},
      {BoxSide::neg_z, 2, -1.0, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()},
  }};
  return kAxes;
}

int axis_index(const Eigen::Vector3d& unit_axis) {
  int index = 0;
  unit_axis.cwiseAbs().maxCoeff(&index);
  return index;
}

}  // namespace

std::string_view to_string(BoxSide side) {
  switch (side) {
    case BoxSide::pos_x: return "+x";
    case BoxSide::neg_x: return "-x";
    case BoxSide::pos_y: return "+y";
    case BoxSide::neg_y: return "-y";
    case BoxSide::pos_z: return "+z";
    case BoxSide::neg_z: return "-z";
  }
  return "?";
}

bool box_side_from_string(std::string_view text, BoxSide& side) {
  for (const SideAxes& axes : side_axes()) {
    if (text == to_string(axes.side)) {
      side = axes.side;
      return true;
    }
  }
  return false;
}

Pose BoxFace::T_parent_face() const {
  Pose T = Pose::Identity();
  T.linear().col(0) = axis_u;
  T.linear().col(1) = axis_v;
  T.linear().col(2) = normal;
  T.translation() = centre_m;
  return T;
}

Eigen::Vector3d BoxFace::point_m(const Eigen::Vector2d& uv_m) const {
  return centre_m + uv_m.x() * axis_u + uv_m.y() * axis_v;
}

bool BoxFace::contains(const Eigen::Vector2d& uv_m, double tolerance_m) const {
  return std::abs(uv_m.x()) <= half_extents_m.x() + tolerance_m &&
         std::abs(uv_m.y()) <= half_extents_m.y() + tolerance_m;
}

std::array<BoxFace, 6> box_faces(const PlacedShape& placed, std::size_t box_index) {
  const BoxShape& box = require_box(placed);
  const Eigen::Vector3d half = 0.5 * box.size_m;
  const Eigen::Matrix3d& R = placed.T_parent_shape.linear();
  std::array<BoxFace, 6> faces;
  for (std::size_t i = 0; i < 6; ++i) {
    const SideAxes& axes = side_axes()[i];
    Eigen::Vector3d normal_box = Eigen::Vector3d::Zero();
    normal_box[axes.normal_axis] = axes.normal_sign;
    BoxFace& face = faces[i];
    face.box_index = box_index;
    face.side = axes.side;
    face.normal = R * normal_box;
    face.axis_u = R * axes.u;
    face.axis_v = R * axes.v;
    face.centre_m = placed.T_parent_shape * Eigen::Vector3d(half[axes.normal_axis] * normal_box);
    face.half_extents_m = {half[axis_index(axes.u)], half[axis_index(axes.v)]};
  }
  return faces;
}

MassProperties box_mass_properties(const std::vector<PlacedShape>& boxes_object,
                                   double density_kg_m3) {
  if (!(density_kg_m3 > 0.0) || !std::isfinite(density_kg_m3)) {
    throw std::invalid_argument("density must be positive and finite");
  }
  if (boxes_object.empty()) throw std::invalid_argument("an object needs at least one box");
  MassProperties result;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (const PlacedShape& placed : boxes_object) {
    const double m = density_kg_m3 * box_volume_m3(require_box(placed));
    result.mass_kg += m;
    first_moment += m * placed.T_parent_shape.translation();
  }
  result.com_object_m = first_moment / result.mass_kg;
  for (const PlacedShape& placed : boxes_object) {
    const Eigen::Vector3d& s = std::get<BoxShape>(placed.shape).size_m;
    const double m = density_kg_m3 * box_volume_m3(std::get<BoxShape>(placed.shape));
    // Solid cuboid about its centre: I = m/12 diag(b²+c², a²+c², a²+b²).
    const Eigen::Vector3d sq = s.cwiseAbs2();
    const Eigen::Matrix3d I_box =
        (m / 12.0) * Eigen::Vector3d(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y()).asDiagonal();
    const Eigen::Matrix3d& R = placed.T_parent_shape.linear();
    const Eigen::Vector3d d = placed.T_parent_shape.translation() - result.com_object_m;
    // Rotate into the object frame, then the parallel-axis theorem to the COM.
    result.inertia_com_object_kgm2 += R * I_box * R.transpose() +
                                      m * (d.squaredNorm() * Eigen::Matrix3d::Identity() -
                                           d * d.transpose());
  }
  return result;
}

Eigen::AlignedBox3d placed_box_bounds(const PlacedShape& placed) {
  const BoxShape& box = require_box(placed);
  const Eigen::Vector3d half_extent =
      placed.T_parent_shape.linear().cwiseAbs() * (0.5 * box.size_m);
  const Eigen::Vector3d centre = placed.T_parent_shape.translation();
  return Eigen::AlignedBox3d(centre - half_extent, centre + half_extent);
}

ObjectModel::ObjectModel(std::string name, std::vector<PlacedShape> boxes_object,
                         MassProperties mass, Material material)
    : name_(std::move(name)),
      boxes_(std::move(boxes_object)),
      mass_(std::move(mass)),
      material_(std::move(material)) {
  if (boxes_.empty()) throw std::invalid_argument("object '" + name_ + "' needs at least one box");
  if (!(mass_.mass_kg > 0.0) || !std::isfinite(mass_.mass_kg)) {
    throw std::invalid_argument("object '" + name_ + "': mass must be positive and finite");
  }
  if (!(material_.mu >= 0.0) || !std::isfinite(material_.mu)) {
    throw std::invalid_argument("object '" + name_ + "': friction coefficient must be >= 0");
  }
  bounds_.setEmpty();
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    volume_m3_ += box_volume_m3(require_box(boxes_[i]));
    bounds_.extend(placed_box_bounds(boxes_[i]));
    const std::array<BoxFace, 6> faces = box_faces(boxes_[i], i);
    faces_.insert(faces_.end(), faces.begin(), faces.end());
  }
}

ObjectModel ObjectModel::from_density(std::string name, std::vector<PlacedShape> boxes_object,
                                      double density_kg_m3, Material material) {
  MassProperties mass = box_mass_properties(boxes_object, density_kg_m3);
  return ObjectModel(std::move(name), std::move(boxes_object), mass, std::move(material));
}

ObjectModel ObjectModel::from_mass(std::string name, std::vector<PlacedShape> boxes_object,
                                   double mass_kg, Material material) {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) {
    throw std::invalid_argument("object '" + name + "': mass must be positive and finite");
  }
  double volume_m3 = 0.0;
  for (const PlacedShape& placed : boxes_object) volume_m3 += box_volume_m3(require_box(placed));
  if (!(volume_m3 > 0.0)) throw std::invalid_argument("object '" + name + "' has no volume");
  MassProperties mass = box_mass_properties(boxes_object, mass_kg / volume_m3);
  mass.mass_kg = mass_kg;  // exact, not re-summed
  return ObjectModel(std::move(name), std::move(boxes_object), mass, std::move(material));
}

const BoxFace& ObjectModel::face(std::size_t box_index, BoxSide side) const {
  if (box_index >= boxes_.size()) {
    throw std::out_of_range("object '" + name_ + "' has " + std::to_string(boxes_.size()) +
                            " boxes, asked for box " + std::to_string(box_index));
  }
  return faces_[6 * box_index + static_cast<std::size_t>(side)];
}

std::size_t ObjectModel::box_index(const std::string& box_name) const {
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (boxes_[i].name == box_name) return i;
  }
  return boxes_.size();
}

}  // namespace holdfast
