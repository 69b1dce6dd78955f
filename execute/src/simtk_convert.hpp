#pragma once
// Private to holdfast::execute (includes Simbody): Eigen <-> SimTK conversions.

#include <Simbody.h>

#include "holdfast/model/geometry.hpp"

namespace holdfast::detail {

inline SimTK::Vec3 to_simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d from_simtk(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

inline SimTK::Transform to_simtk(const Pose& T) {
  SimTK::Mat33 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = T.linear()(r, c);
  return SimTK::Transform(SimTK::Rotation(R, true), to_simtk(T.translation()));
}

inline Pose from_simtk(const SimTK::Transform& X) {
  Pose T = Pose::Identity();
  const SimTK::Mat33& R = X.R().asMat33();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R(r, c);
  T.translation() = from_simtk(X.p());
  return T;
}

/// Inertia about the COM (body axes) as Simbody's inertia about the body origin.
inline SimTK::MassProperties mass_properties(double mass_kg, const Eigen::Vector3d& com_m,
                                             const Eigen::Matrix3d& I_com) {
  const SimTK::Inertia I(SimTK::Vec3(I_com(0, 0), I_com(1, 1), I_com(2, 2)),
                         SimTK::Vec3(I_com(0, 1), I_com(0, 2), I_com(1, 2)));
  const SimTK::Vec3 com = to_simtk(com_m);
  return SimTK::MassProperties(mass_kg, com, I.shiftFromMassCenter(com, mass_kg));
}

}  // namespace holdfast::detail
