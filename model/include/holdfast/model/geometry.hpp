#pragma once
// Geometric vocabulary shared by every module: poses, wrenches and primitive shapes.
//
// Frames are named in variables: T_a_b is the pose of frame b expressed in frame a, so
// p_a = T_a_b * p_b. World z points up. Lengths in metres, angles in radians.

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

}  // namespace holdfast
