#pragma once
// A named box shape at a position in its parent's frame, shared by the tests that build
// objects and structures by hand (execute/plan_verify, execute/candidate_check,
// execute/scene_builders, plan/sampler).

#include <string>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"

namespace holdfast::test {

inline PlacedShape box(const std::string& name, const Eigen::Vector3d& size_m,
                       const Eigen::Vector3d& at_m) {
  PlacedShape s;
  s.name = name;
  s.shape = BoxShape{size_m};
  s.T_parent_shape.translation() = at_m;
  return s;
}

}  // namespace holdfast::test
