#include "holdfast/model/environment.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace holdfast {

EnvironmentModel::EnvironmentModel(std::vector<Structure> structures,
                                   const Eigen::Vector3d& gravity_world_m_s2)
    : structures_(std::move(structures)), gravity_world_m_s2_(gravity_world_m_s2) {
  if (!gravity_world_m_s2_.allFinite()) throw std::invalid_argument("gravity must be finite");
  bounds_.setEmpty();
  for (std::size_t s = 0; s < structures_.size(); ++s) {
    const Structure& structure = structures_[s];
    if (!(structure.material.mu >= 0.0) || !std::isfinite(structure.material.mu)) {
      throw std::invalid_argument("structure '" + structure.name +
                                  "': friction coefficient must be >= 0 and finite");
    }
    for (std::size_t b = 0; b < structure.boxes.size(); ++b) {
      bounds_.extend(placed_box_bounds(structure.boxes[b]));  // also validates the box
      for (const BoxFace& face : box_faces(structure.boxes[b], b)) {
        const double n_z = face.normal.z();
        const bool upward = std::abs(n_z - 1.0) < 1e-9;
        const bool vertical = std::abs(n_z) < 1e-6;
        if (!upward && !vertical) continue;
        SupportFace support;
        support.structure_index = s;
        support.box_index = b;
        support.side = face.side;
        support.T_world_face = face.T_parent_face();
        support.half_extents_m = face.half_extents_m;
        support.mu = structure.material.mu;
        support.upward = upward;
        support_faces_.push_back(support);
      }
    }
  }
}

std::size_t EnvironmentModel::box_count() const {
  std::size_t count = 0;
  for (const Structure& structure : structures_) count += structure.boxes.size();
  return count;
}

}  // namespace holdfast
