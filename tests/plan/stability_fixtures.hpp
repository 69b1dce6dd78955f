#pragma once
// Small stability problems shared by the stability tests (stability_test.cpp,
// degenerate_test.cpp).

#include <optional>

#include <Eigen/Core>

#include "holdfast/plan/stability.hpp"

namespace holdfast::test {

inline PointContact contact(Eigen::Vector3d p, Eigen::Vector3d n, double mu,
                            std::optional<double> max_N = std::nullopt) {
  PointContact c;
  c.position_m = p;
  c.normal = n.normalized();
  c.mu = mu;
  c.max_normal_force_N = max_N;
  return c;
}

// A 0.2 x 0.2 m footprint on its four bottom corners, COM 0.05 m above the table; the
// operation acts at the COM. Tipping under a horizontal push F at the COM: F <= m g 0.1 / 0.05.
inline StabilityProblem box_on_table(double mass_kg, double mu) {
  StabilityProblem p;
  p.mass_kg = mass_kg;
  p.com_m = {0.0, 0.0, 0.05};
  for (double x : {-0.1, 0.1})
    for (double y : {-0.1, 0.1}) p.contacts.push_back(contact({x, y, 0.0}, {0, 0, 1}, mu));
  p.point_m = p.com_m;
  return p;
}

}  // namespace holdfast::test
