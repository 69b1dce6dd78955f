#pragma once
// Geometric vocabulary shared by every module: poses, wrenches and primitive shapes.
//
// Frames are named in variables: T_a_b is the pose of frame b expressed in frame a, so
// p_a = T_a_b * p_b. World z points up. Lengths in metres, angles in radians.

#include <algorithm>
#include <string>
#include <variant>

#include <Eigen/Geometry>

namespace holdfast {

/// A rigid transform; see the naming rule above.
using Pose = Eigen::Isometry3d;

/// A force (N) and a torque (N·m), both expressed in the frame the variable names, the torque
/// taken about that frame's origin.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();
};

/// Box centred on its frame's origin, edges along its axes.
struct BoxShape {
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

/// Cylinder centred on its frame's origin, axis along its z.
struct CylinderShape {
  double radius_m = 0.0;
  double length_m = 0.0;
};

/// Sphere centred on its frame's origin.
struct SphereShape {
  double radius_m = 0.0;
};

using Shape = std::variant<BoxShape, CylinderShape, SphereShape>;

/// A shape fixed in some parent frame (a link, an object, the world).
struct PlacedShape {
  std::string name;
  Shape shape;
  Pose T_parent_shape = Pose::Identity();
};

/// Rotation from fixed-axis roll-pitch-yaw (the URDF convention): R = Rz(yaw) Ry(pitch) Rx(roll).
inline Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Pose from a translation (m) and roll-pitch-yaw (rad).
inline Pose pose_from_xyz_rpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad) {
  Pose T = Pose::Identity();
  T.linear() = rotation_from_rpy(rpy_rad);
  T.translation() = xyz_m;
  return T;
}

/// The same wrench expressed in frame a, given it in frame b: T_a_b maps b into a.
inline Wrench transform_wrench(const Pose& T_a_b, const Wrench& wrench_b) {
  Wrench wrench_a;
  wrench_a.force_N = T_a_b.linear() * wrench_b.force_N;
  wrench_a.torque_Nm =
      T_a_b.linear() * wrench_b.torque_Nm + T_a_b.translation().cross(wrench_a.force_N);
  return wrench_a;
}

/// Distance (m) between the segments [p0, p1] and [q0, q1]; either may be a point.
inline double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  // Closest points of two segments: minimise |p0 + s d1 - q0 - t d2| over [0,1]^2.
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}

}  // namespace holdfast
