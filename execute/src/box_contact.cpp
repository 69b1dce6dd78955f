#include "holdfast/execute/box_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace holdfast {
namespace {

using Eigen::Vector3d;

// A convex polygon of at most 4 + 5 vertices (a quad clipped by five planes); fixed storage so
// the hot call never allocates.
struct Polygon {
  std::array<Vector3d, 12> v;
  int n = 0;
};

// Sutherland-Hodgman step: keeps the part of `in` with normal . p <= offset.
void clip_half_space(const Polygon& in, const Vector3d& normal, double offset, Polygon& out) {
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const Vector3d& a = in.v[i];
    const Vector3d& b = in.v[(i + 1) % in.n];
    const double da = normal.dot(a) - offset;
    const double db = normal.dot(b) - offset;
    if (da <= 0.0) out.v[out.n++] = a;
    if ((da <= 0.0) != (db <= 0.0)) out.v[out.n++] = a + (da / (da - db)) * (b - a);
  }
}

// Half the overlap of the two boxes' projections on `axis` (negative: separated).
double overlap_on_axis(const ContactBox& a, const ContactBox& b, const Vector3d& axis,
                       const Vector3d& a_to_b) {
  const auto& Ra = a.T_world_box.linear();
  const auto& Rb = b.T_world_box.linear();
  double ra = 0.0;
  double rb = 0.0;
  for (int k = 0; k < 3; ++k) {
    ra += a.half_size_m[k] * std::abs(Ra.col(k).dot(axis));
    rb += b.half_size_m[k] * std::abs(Rb.col(k).dot(axis));
  }
  return ra + rb - std::abs(a_to_b.dot(axis));
}

int most_aligned_axis(const Eigen::Matrix3d& R, const Vector3d& direction) {
  int best = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(R.col(k).dot(direction)) > std::abs(R.col(best).dot(direction))) best = k;
  }
  return best;
}

}  // namespace

double stribeck_friction_coefficient(double slip_speed_mps, const ContactLaw& law) {
  const double x = slip_speed_mps / law.transition_speed_mps;
  if (x < 1.0) return law.mu_static * x * (2.0 - x);
  const double e = x - 1.0;
  return law.mu_dynamic + (law.mu_static - law.mu_dynamic) / (1.0 + e * e);
}

BoxContactResult compute_box_contact(const ContactBox& other, const ContactBox& object,
                                     const ContactLaw& law) {
  BoxContactResult result;
  const Eigen::Matrix3d Ra = other.T_world_box.linear();
  const Eigen::Matrix3d Rb = object.T_world_box.linear();
  const Vector3d ca = other.T_world_box.translation();
  const Vector3d cb = object.T_world_box.translation();
  const Vector3d a_to_b = cb - ca;

  // Separating axes over the six face normals; the least overlap gives the contact normal n
  // (from `other` towards `object`). Ties go to the other box's axes (checked first).
  double min_overlap = std::numeric_limits<double>::infinity();
  Vector3d n = Vector3d::UnitZ();
  for (int k = 0; k < 6; ++k) {
    const Vector3d axis = k < 3 ? Vector3d(Ra.col(k)) : Vector3d(Rb.col(k - 3));
    const double overlap = overlap_on_axis(other, object, axis, a_to_b);
    if (overlap < 0.0) return result;
    if (overlap < min_overlap) {
      min_overlap = overlap;
      n = a_to_b.dot(axis) >= 0.0 ? axis : Vector3d(-axis);
    }
  }
  result.touching = true;

  // Reference face: the other box's face most aligned with n.
  const int ia = most_aligned_axis(Ra, n);
  const double sa = Ra.col(ia).dot(n) >= 0.0 ? 1.0 : -1.0;
  const Vector3d normal = sa * Ra.col(ia);
  const Vector3d face_centre = ca + other.half_size_m[ia] * normal;
  result.normal_world = normal;

  // Incident face: the object's face most anti-aligned with the reference normal.
  const int ib = most_aligned_axis(Rb, normal);
  const double sb = Rb.col(ib).dot(normal) >= 0.0 ? -1.0 : 1.0;
  const int jb = (ib + 1) % 3;
  const int kb = (ib + 2) % 3;
  const Vector3d inc_centre = cb + sb * object.half_size_m[ib] * Rb.col(ib);
  const Vector3d u = object.half_size_m[jb] * Rb.col(jb);
  const Vector3d w = object.half_size_m[kb] * Rb.col(kb);
  Polygon poly;
  poly.n = 4;
  poly.v[0] = inc_centre + u + w;
  poly.v[1] = inc_centre - u + w;
  poly.v[2] = inc_centre - u - w;
  poly.v[3] = inc_centre + u - w;

  // Clip against the reference face's rectangle (its four side planes) and the penetration
  // half-plane (below the reference face).
  Polygon tmp;
  for (int side = 1; side <= 2; ++side) {
    const int j = (ia + side) % 3;
    const Vector3d axis = Ra.col(j);
    const double h = other.half_size_m[j];
    clip_half_space(poly, axis, axis.dot(ca) + h, tmp);
    clip_half_space(tmp, -axis, -axis.dot(ca) + h, poly);
  }
  clip_half_space(poly, normal, normal.dot(face_centre), tmp);
  poly = tmp;
  result.polygon_vertices = poly.n;
  if (poly.n < 3) return result;
  for (int i = 0; i < poly.n; ++i) {
    result.max_penetration_m =
        std::max(result.max_penetration_m, (face_centre - poly.v[i]).dot(normal));
  }

  // Integrate the pressure and friction over the polygon: fan of triangles, 3-point rule
  // (barycentric 2/3, 1/6, 1/6; exact for quadratics) per triangle.
  Vector3d force = Vector3d::Zero();
  Vector3d torque_b = Vector3d::Zero();
  Vector3d torque_a = Vector3d::Zero();
  Vector3d friction_total = Vector3d::Zero();
  for (int t = 1; t + 1 < poly.n; ++t) {
    const Vector3d& p0 = poly.v[0];
    const Vector3d& p1 = poly.v[t];
    const Vector3d& p2 = poly.v[t + 1];
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    if (area <= 0.0) continue;
    result.area_m2 += area;
    const double weight = area / 3.0;
    for (int q = 0; q < 3; ++q) {
      const double b0 = q == 0 ? 4.0 / 6.0 : 1.0 / 6.0;
      const double b1 = q == 1 ? 4.0 / 6.0 : 1.0 / 6.0;
      const double b2 = q == 2 ? 4.0 / 6.0 : 1.0 / 6.0;
      const Vector3d p = b0 * p0 + b1 * p1 + b2 * p2;
      const double depth = (face_centre - p).dot(normal);
      if (depth <= 0.0) continue;
      const Vector3d v_rel = (object.linear_velocity_world_mps +
                              object.angular_velocity_world_rad_s.cross(p - cb)) -
                             (other.linear_velocity_world_mps +
                              other.angular_velocity_world_rad_s.cross(p - ca));
      const double depth_rate = -v_rel.dot(normal);
      // Hunt-Crossley penalty pressure, never pulling.
      const double pressure =
          law.stiffness_N_per_m3 * depth * (1.0 + law.dissipation_s_per_m * depth_rate);
      if (pressure <= 0.0) continue;
      const double fn = pressure * weight;
      const Vector3d slip = v_rel - v_rel.dot(normal) * normal;
      const double s = slip.norm();
      // Regularized Coulomb/Stribeck friction: f = -mu(s) fn slip/s; mu(s)/s stays finite at 0.
      const double x = s / law.transition_speed_mps;
      const double mu_over_s =
          x < 1.0 ? law.mu_static * (2.0 - x) / law.transition_speed_mps
                  : stribeck_friction_coefficient(s, law) / s;
      const Vector3d friction = -mu_over_s * fn * slip;
      const Vector3d f = fn * normal + friction;
      force += f;
      friction_total += friction;
      torque_b += (p - cb).cross(f);
      torque_a -= (p - ca).cross(f);
      result.normal_force_N += fn;
      result.max_slip_speed_mps = std::max(result.max_slip_speed_mps, s);
      ++result.quadrature_points;
    }
  }
  result.wrench_on_object_world.force_N = force;
  result.wrench_on_object_world.torque_Nm = torque_b;
  result.wrench_on_other_world.force_N = -force;
  result.wrench_on_other_world.torque_Nm = torque_a;
  result.friction_force_N = friction_total.norm();
  return result;
}

}  // namespace holdfast
