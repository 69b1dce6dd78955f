// What one fingertip press can slide: see press_slide.hpp.

#include "holdfast/plan/press_slide.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace holdfast {

void validate(const PressSlideLimits& limits) {
  const auto check = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument(std::string("PressSlideLimits::") + name +
                                  " must be finite and >= 0, got " + std::to_string(v));
    }
  };
  check(limits.max_turn_rad, "max_turn_rad");
  check(limits.max_off_line_rad, "max_off_line_rad");
  check(limits.min_translation_m, "min_translation_m");
}

double press_off_line_rad(const Pose& T_world_object_start, const Pose& T_world_object_end,
                          const Eigen::Vector3d& press_object_m, const Eigen::Vector3d& com_object_m,
                          const PressSlideLimits& limits) {
  constexpr double kPressOverComM = 1e-3;
  const Eigen::Vector2d d =
      (T_world_object_end * com_object_m - T_world_object_start * com_object_m).head<2>();
  if (d.norm() < limits.min_translation_m) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d to_press =
      (T_world_object_start * press_object_m - T_world_object_start * com_object_m).head<2>();
  if (to_press.norm() < kPressOverComM) return 0.0;
  return std::acos(std::clamp(d.dot(to_press) / (d.norm() * to_press.norm()), -1.0, 1.0));
}

bool press_can_slide(double turn_rad, double off_line_rad, const PressSlideLimits& limits) {
  return turn_rad <= limits.max_turn_rad &&
         !(std::isfinite(off_line_rad) && off_line_rad > limits.max_off_line_rad);
}

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Integration points of the supports: every region fanned into triangles, each split into
// kSplit^2 similar sub-triangles, three points per sub-triangle (its edge midpoints, a third of
// its area each: exact for quadratic integrands, so the force and moment of a translation's
// friction under linear pressure are exact).
struct AreaPoint {
  Eigen::Vector2d r;
  double area_m2;
  double mu;
};

void add_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  double area_m2, double mu, std::vector<AreaPoint>& points) {
  const std::array<Eigen::Vector2d, 3> midpoints{0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)};
  for (const Eigen::Vector2d& m : midpoints) points.push_back({m, area_m2 / 3.0, mu});
}

std::vector<AreaPoint> area_points(const std::vector<SupportRegion>& supports) {
  constexpr int kSplit = 6;
  std::vector<AreaPoint> points;
  for (const SupportRegion& region : supports) {
    const std::vector<Eigen::Vector2d>& c = region.corners_m;
    for (std::size_t k = 1; k + 1 < c.size(); ++k) {
      const Eigen::Vector2d a = c[0], e1 = (c[k] - c[0]) / kSplit, e2 = (c[k + 1] - c[0]) / kSplit;
      const double area = 0.5 * std::abs(cross(e1, e2));
      if (area <= 0.0) continue;
      for (int i = 0; i < kSplit; ++i) {
        for (int j = 0; i + j < kSplit; ++j) {
          const Eigen::Vector2d o = a + i * e1 + j * e2;
          add_triangle(o, o + e1, o + e2, area, region.mu, points);
          if (i + j + 1 < kSplit) add_triangle(o + e1, o + e1 + e2, o + e2, area, region.mu, points);
        }
      }
    }
  }
  return points;
}

}  // namespace

double press_drag_load(const std::vector<SupportRegion>& supports, double weight_N,
                       const Eigen::Vector2d& com_m, const std::vector<PressPush>& presses,
                       const PlanarTwist& twist) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (presses.empty() || presses.size() > 2) return kInf;
  const std::vector<AreaPoint> points = area_points(supports);
  double area = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const AreaPoint& p : points) {
    area += p.area_m2;
    centroid += p.area_m2 * p.r;
  }
  if (!(area > 0.0)) return kInf;
  centroid /= area;
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();  // second moment of area about the centroid
  for (const AreaPoint& p : points) {
    J += p.area_m2 * (p.r - centroid) * (p.r - centroid).transpose();
  }
  // The normal load and its centre (weight at the centre of mass, presses at their points).
  double load_N = weight_N;
  Eigen::Vector2d moment = weight_N * com_m;
  for (const PressPush& push : presses) {
    load_N += push.normal_force_N;
    moment += push.normal_force_N * push.point_m;
  }
  const Eigen::Vector2d centre = moment / load_N;
  // p(r) = load/A + (r - c)^T J^-1 (centre - c) load: total load, its moment about c balanced.
  const Eigen::Vector2d slope = J.ldlt().solve(centre - centroid) * load_N;
  // The supports' kinetic friction force and moment about `about_m`.
  Eigen::Vector2d friction_N = Eigen::Vector2d::Zero();
  double friction_Nm = 0.0;
  double slip_scale = twist.velocity_mps.norm();
  for (const AreaPoint& p : points) {
    slip_scale = std::max(slip_scale, std::abs(twist.omega_radps) * (p.r - twist.about_m).norm());
  }
  if (!(slip_scale > 0.0)) return 0.0;
  double friction_scale = 0.0;
  for (const AreaPoint& p : points) {
    const double pressure = std::max(0.0, load_N / area + (p.r - centroid).dot(slope));
    const Eigen::Vector2d d = p.r - twist.about_m;
    const Eigen::Vector2d slip =
        twist.velocity_mps + twist.omega_radps * Eigen::Vector2d(-d.y(), d.x());
    if (slip.norm() <= 1e-9 * slip_scale) continue;  // the turning centre
    const Eigen::Vector2d f = -p.mu * pressure * p.area_m2 * slip.normalized();
    friction_N += f;
    friction_Nm += cross(d, f);
    friction_scale += f.norm() * (d.norm() + 1e-3);
  }
  // The presses supply -friction: force and moment about `about_m`.
  const Eigen::Vector2d need_N = -friction_N;
  const double need_Nm = -friction_Nm;
  const auto capacity = [&](const PressPush& push) { return push.mu * push.normal_force_N; };
  if (presses.size() == 1) {
    const PressPush& push = presses.front();
    const double residual_Nm = need_Nm - cross(push.point_m - twist.about_m, need_N);
    if (std::abs(residual_Nm) > 1e-9 * friction_scale) return kInf;
    return capacity(push) > 0.0 ? need_N.norm() / capacity(push) : kInf;
  }
  // f1 + f2 = need_N, cross(p1 - o, f1) + cross(p2 - o, f2) = need_Nm. With e = p1 - p2:
  // cross(e, f1) = need_Nm - cross(p2 - o, need_N) =: k, so f1 = k e_perp / |e|^2 + t e / |e|.
  const PressPush& a = presses[0];
  const PressPush& b = presses[1];
  const Eigen::Vector2d e = a.point_m - b.point_m;
  const double e_m = e.norm();
  if (!(e_m > 1e-6) || !(capacity(a) > 0.0) || !(capacity(b) > 0.0)) return kInf;
  const double k = need_Nm - cross(b.point_m - twist.about_m, need_N);
  const Eigen::Vector2d f1_0 = k * Eigen::Vector2d(-e.y(), e.x()) / (e_m * e_m);
  const Eigen::Vector2d along = e / e_m;
  const auto load = [&](double t) {
    const Eigen::Vector2d f1 = f1_0 + t * along;
    return std::max(f1.norm() / capacity(a), (need_N - f1).norm() / capacity(b));
  };
  double lo = -(need_N.norm() + f1_0.norm()) - 1.0, hi = -lo;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
  double l1 = load(x1), l2 = load(x2);
  for (int it = 0; it < 80; ++it) {  // the bracket shrinks by 0.618 each time
    if (l1 < l2) {
      hi = x2;
      x2 = x1;
      l2 = l1;
      x1 = hi - golden * (hi - lo);
      l1 = load(x1);
    } else {
      lo = x1;
      x1 = x2;
      l1 = l2;
      x2 = lo + golden * (hi - lo);
      l2 = load(x2);
    }
  }
  return std::min(l1, l2);
}

double press_drag_load_between(const ObjectModel& object, const Eigen::Vector3d& gravity_world_mps2,
                               const std::vector<EnvironmentContact>& supports,
                               const std::vector<const RobotContact*>& presses,
                               const Pose& T_world_object, const Pose& T_world_object_next) {
  const Pose& T = T_world_object;
  const Eigen::Vector3d up = -gravity_world_mps2.normalized();
  const Eigen::Vector3d x =
      (std::abs(up.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(up).normalized();
  const Eigen::Vector3d y = up.cross(x);
  const auto plane = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.dot(x), p.dot(y)); };
  std::vector<SupportRegion> regions;
  for (const EnvironmentContact& e : supports) {
    const BoxFace& face = object.faces()[static_cast<std::size_t>(e.object_face)];
    if ((T.linear() * face.normal).dot(up) > -0.99) continue;  // not under the object
    SupportRegion r;
    r.mu = e.mu;
    for (const Eigen::Vector2d& uv : e.region_face_m) r.corners_m.push_back(plane(T * face.point_m(uv)));
    regions.push_back(std::move(r));
  }
  std::vector<PressPush> pushes;
  for (const RobotContact* c : presses) {
    if (c->kind != RobotContactKind::press || c->points_object.empty()) return 0.0;
    pushes.push_back({plane(T * c->points_object.front().position_m), c->max_normal_force_N, c->mu});
  }
  const Eigen::Vector3d com = object.com_object_m();
  PlanarTwist twist;
  twist.about_m = plane(T * com);
  twist.velocity_mps = plane(T_world_object_next * com) - twist.about_m;
  const Eigen::AngleAxisd turn(T_world_object_next.linear() * T.linear().transpose());
  twist.omega_radps = turn.angle() * turn.axis().dot(up);
  const double weight_N = object.mass_kg() * gravity_world_mps2.norm();
  return press_drag_load(regions, weight_N, twist.about_m, pushes, twist);
}

}  // namespace holdfast
