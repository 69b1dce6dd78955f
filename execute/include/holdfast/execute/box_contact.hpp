#pragma once
// Compliant box-box contact of the dynamic execution check (issue 10,
// shared/notes/simbody-contact.md): the touching faces are found by separating axes over the
// face normals, the object's face polygon is clipped against the other box's face rectangle and
// the penetration half-plane, and a penalty pressure p = k d (1 + c d_dot) with regularized
// Coulomb/Stribeck friction is integrated over the overlap polygon (3-point rule per triangle).
//
// Pure geometry and force law in Eigen; no Simbody here, so it is testable on its own and the
// Simbody force element (execute/src/simulation.cpp) only forwards to it. No heap allocation.

#include <Eigen/Core>

#include <holdfast/model/geometry.hpp>

namespace holdfast {

/// One box at one instant: pose, half sizes, and the velocity of its centre, all in world.
struct ContactBox {
  Pose T_world_box = Pose::Identity();
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_velocity_world_mps = Eigen::Vector3d::Zero();   ///< of the box centre
  Eigen::Vector3d angular_velocity_world_rad_s = Eigen::Vector3d::Zero();
};

/// Penalty pressure and friction of one contact pair.
struct ContactLaw {
  double stiffness_N_per_m3 = 4e9;    ///< k: pressure per metre of penetration (Pa/m)
  double dissipation_s_per_m = 3.2e3; ///< c: Hunt-Crossley dissipation
  double mu_static = 0.5;
  double mu_dynamic = 0.45;
  double transition_speed_mps = 1e-4; ///< vt: friction reaches mu_static at this slip speed
};

/// The forces of one pair at one instant. Wrenches are in world axes, each torque taken about
/// the centre of the box it acts on.
struct BoxContactResult {
  bool touching = false;             ///< the boxes overlap along every face axis
  Wrench wrench_on_object_world;     ///< about the object box's centre
  Wrench wrench_on_other_world;      ///< about the other box's centre (equal and opposite)
  Eigen::Vector3d normal_world = Eigen::Vector3d::Zero();  ///< other's face normal, towards the object
  double normal_force_N = 0.0;       ///< sum of the pressure forces
  double friction_force_N = 0.0;     ///< magnitude of the summed friction force
  double area_m2 = 0.0;              ///< area of the clipped overlap polygon
  double max_penetration_m = 0.0;    ///< over the polygon's vertices
  double max_slip_speed_mps = 0.0;   ///< over the quadrature points
  int polygon_vertices = 0;
  int quadrature_points = 0;
};

/// Friction coefficient at slip speed s (m/s): rises smoothly from 0 to mu_static at s = vt
/// (mu_s x (2 - x), x = s/vt), then decays towards mu_dynamic (Stribeck).
[[nodiscard]] double stribeck_friction_coefficient(double slip_speed_mps, const ContactLaw& law);

/// Contact forces between `other` (a support or a finger pad: its face is the reference
/// rectangle) and `object` (its face polygon is clipped). Returns touching = false and zero
/// forces when the boxes are separated.
[[nodiscard]] BoxContactResult compute_box_contact(const ContactBox& other, const ContactBox& object,
                                                   const ContactLaw& law);

}  // namespace holdfast
