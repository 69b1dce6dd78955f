// Contact geometry for the sampler: overlap polygons of object faces with support faces,
// placements on the supports, robot contact sites and the gripper's solid parts.

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "holdfast/plan/sampler.hpp"

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d shape_box_size(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) return box->size_m;
  if (const auto* cyl = std::get_if<CylinderShape>(&shape)) {
    return {2.0 * cyl->radius_m, 2.0 * cyl->radius_m, cyl->length_m};
  }
  const double d = 2.0 * std::get<SphereShape>(shape).radius_m;
  return {d, d, d};
}

// True when p (object frame) lies strictly inside box `b` (deeper than tol).
bool inside_box(const PlacedShape& box, const Eigen::Vector3d& p_object, double tol) {
  const Eigen::Vector3d h = 0.5 * std::get<BoxShape>(box.shape).size_m;
  const Eigen::Vector3d p = box.T_parent_shape.inverse() * p_object;
  return (p.cwiseAbs() - h).maxCoeff() < -tol;
}

bool inside_other_box(const ObjectModel& object, std::size_t own_box, const Eigen::Vector3d& p,
                      double tol) {
  for (std::size_t b = 0; b < object.boxes().size(); ++b) {
    if (b != own_box && inside_box(object.boxes()[b], p, tol)) return true;
  }
  return false;
}

// Is the face on the object's convex hull (every box vertex on or behind its plane)?
bool hull_face(const ObjectModel& object, const BoxFace& face) {
  for (const PlacedShape& box : object.boxes()) {
    const Eigen::Vector3d h = 0.5 * std::get<BoxShape>(box.shape).size_m;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                   (i & 4) ? h.z() : -h.z());
      if (face.normal.dot(box.T_parent_shape * corner - face.centre_m) > 1e-9) return false;
    }
  }
  return true;
}

// Evenly spaced positions over [-half, half] inset by margin, at most `step` apart, centred.
std::vector<double> centred_grid(double half, double margin, double step) {
  const double length = 2.0 * (half - margin);
  if (length <= 0.0) return {0.0};
  const int count = static_cast<int>(std::floor(length / step + 1e-9)) + 1;
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(count));
  const double start = -0.5 * (count - 1) * step;
  for (int i = 0; i < count; ++i) out.push_back(start + i * step);
  return out;
}

Pose frame_from_axes(const Eigen::Vector3d& origin, const Eigen::Vector3d& y_axis,
                     const Eigen::Vector3d& z_axis) {
  Pose T = Pose::Identity();
  T.linear().col(2) = z_axis.normalized();
  T.linear().col(1) = y_axis.normalized();
  T.linear().col(0) = T.linear().col(1).cross(T.linear().col(2));
  T.translation() = origin;
  return T;
}

double face_area(const BoxFace& face) { return 4.0 * face.half_extents_m.x() * face.half_extents_m.y(); }

}  // namespace

// ---- polygons ----------------------------------------------------------------------------

double polygon_signed_area(const Polygon2& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

Polygon2 convex_hull(Polygon2 points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  Polygon2 hull(2 * points.size());
  std::size_t k = 0;
  for (const Eigen::Vector2d& p : points) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

Polygon2 clip_convex_polygon(const Polygon2& subject_in, const Polygon2& clip_in) {
  if (subject_in.size() < 3 || clip_in.size() < 3) return {};
  Polygon2 subject = subject_in;
  Polygon2 clip = clip_in;
  if (polygon_signed_area(subject) < 0.0) std::reverse(subject.begin(), subject.end());
  if (polygon_signed_area(clip) < 0.0) std::reverse(clip.begin(), clip.end());
  Polygon2 output = subject;
  for (std::size_t e = 0; e < clip.size() && !output.empty(); ++e) {
    const Eigen::Vector2d a = clip[e];
    const Eigen::Vector2d b = clip[(e + 1) % clip.size()];
    const Eigen::Vector2d d = b - a;
    // Inside = left of the directed edge a -> b.
    auto side = [&](const Eigen::Vector2d& p) { return d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x()); };
    Polygon2 input;
    input.swap(output);
    for (std::size_t i = 0; i < input.size(); ++i) {
      const Eigen::Vector2d& p = input[i];
      const Eigen::Vector2d& q = input[(i + 1) % input.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0.0) output.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) {
        const double t = sp / (sp - sq);
        output.push_back(p + t * (q - p));
      }
    }
  }
  // Merge near-duplicate vertices (clipping at a shared corner produces them).
  Polygon2 merged;
  for (const Eigen::Vector2d& p : output) {
    if (merged.empty() || (merged.back() - p).norm() > 1e-9) merged.push_back(p);
  }
  while (merged.size() > 1 && (merged.front() - merged.back()).norm() <= 1e-9) merged.pop_back();
  if (merged.size() < 3 || polygon_signed_area(merged) <= 0.0) return {};
  return merged;
}

// ---- contacts at a pose -------------------------------------------------------------------

std::vector<EnvironmentContact> environment_contacts_at(const ObjectModel& object,
                                                        const EnvironmentModel& environment,
                                                        const Pose& T_world_object,
                                                        double plane_tolerance_m,
                                                        double angle_tolerance_rad,
                                                        double min_area_m2) {
  std::vector<EnvironmentContact> contacts;
  const auto& supports = environment.support_faces();
  const auto& faces = object.faces();
  const double cos_tol = std::cos(angle_tolerance_rad);
  const Pose T_object_world = T_world_object.inverse();
  for (std::size_t s = 0; s < supports.size(); ++s) {
    const SupportFace& support = supports[s];
    const Eigen::Vector3d n_s = support.T_world_face.linear().col(2);
    const Eigen::Vector3d o_s = support.T_world_face.translation();
    const Eigen::Vector2d h = support.half_extents_m;
    // Built for the first face that faces this support on its plane (most calls have none).
    std::optional<Pose> T_support_world;
    Polygon2 support_rect;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const BoxFace& face = faces[f];
      const Eigen::Vector3d n_f = T_world_object.linear() * face.normal;
      if (n_f.dot(n_s) > -cos_tol) continue;  // normals must be opposite
      const Eigen::Vector3d c_w = T_world_object * face.centre_m;
      if (std::abs((c_w - o_s).dot(n_s)) > plane_tolerance_m) continue;  // coplanar
      if (!T_support_world) {
        T_support_world = support.T_world_face.inverse();
        support_rect = {{-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
      }
      const Eigen::Vector3d u_w = T_world_object.linear() * face.axis_u;
      const Eigen::Vector3d v_w = T_world_object.linear() * face.axis_v;
      const double hu = face.half_extents_m.x(), hv = face.half_extents_m.y();
      Polygon2 face_poly;
      for (const Eigen::Vector2d& k : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1),
                                       Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
        const Eigen::Vector3d p = *T_support_world * (c_w + k.x() * hu * u_w + k.y() * hv * v_w);
        face_poly.emplace_back(p.x(), p.y());
      }
      const Polygon2 overlap = clip_convex_polygon(face_poly, support_rect);
      if (overlap.empty() || polygon_signed_area(overlap) < min_area_m2) continue;
      EnvironmentContact contact;
      contact.support_face = static_cast<int>(s);
      contact.object_face = static_cast<int>(f);
      for (const Eigen::Vector2d& xy : overlap) {
        const Eigen::Vector3d p_o =
            T_object_world * (support.T_world_face * Eigen::Vector3d(xy.x(), xy.y(), 0.0));
        const Eigen::Vector3d d = p_o - face.centre_m;
        contact.region_face_m.emplace_back(d.dot(face.axis_u), d.dot(face.axis_v));
      }
      if (polygon_signed_area(contact.region_face_m) < 0.0) {
        std::reverse(contact.region_face_m.begin(), contact.region_face_m.end());
      }
      const Structure& structure = environment.structures()[support.structure_index];
      contact.mu = std::min(object.material().mu, support.mu);
      contact.material = object.material().name + "/" + structure.material.name;
      contacts.push_back(std::move(contact));
    }
  }
  return contacts;
}

bool boxes_penetrate(const Pose& T_world_a, const Eigen::Vector3d& size_a, const Pose& T_world_b,
                     const Eigen::Vector3d& size_b, double tolerance_m) {
  const Eigen::Matrix3d A = T_world_a.linear(), B = T_world_b.linear();
  const Eigen::Vector3d ha = 0.5 * size_a, hb = 0.5 * size_b;
  const Eigen::Vector3d d = T_world_b.translation() - T_world_a.translation();
  auto separated_along = [&](const Eigen::Vector3d& axis) {
    const double n = axis.norm();
    if (n < 1e-9) return false;  // degenerate (parallel edges): covered by the face axes
    const Eigen::Vector3d L = axis / n;
    const double ra = ha.x() * std::abs(L.dot(A.col(0))) + ha.y() * std::abs(L.dot(A.col(1))) +
                      ha.z() * std::abs(L.dot(A.col(2)));
    const double rb = hb.x() * std::abs(L.dot(B.col(0))) + hb.y() * std::abs(L.dot(B.col(1))) +
                      hb.z() * std::abs(L.dot(B.col(2)));
    return ra + rb - std::abs(L.dot(d)) <= tolerance_m;
  };
  for (int i = 0; i < 3; ++i) {
    if (separated_along(A.col(i)) || separated_along(B.col(i))) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (separated_along(A.col(i).cross(B.col(j)))) return false;
    }
  }
  return true;
}

bool shapes_penetrate_environment(const std::vector<PlacedShape>& shapes, const Pose& T_world_frame,
                                  const EnvironmentModel& environment, double tolerance_m) {
  for (const PlacedShape& shape : shapes) {
    const Pose T_world_shape = T_world_frame * shape.T_parent_shape;
    const Eigen::Vector3d size = shape_box_size(shape.shape);
    for (const Structure& structure : environment.structures()) {
      for (const PlacedShape& box : structure.boxes) {
        if (boxes_penetrate(T_world_shape, size, box.T_parent_shape, shape_box_size(box.shape),
                            tolerance_m)) {
          return true;
        }
      }
    }
  }
  return false;
}

Pose rest_pose(const BoxFace& face_object, const Pose& T_world_support, double x_m, double y_m,
               double yaw_rad) {
  // Face frame at (x, y) of the support frame, turned by yaw, then flipped (Rx(pi)) so its
  // outward normal points into the support: T_world_face = T_world_support Trans Rz Rx(pi).
  Pose T_support_face = Pose::Identity();
  T_support_face.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
  T_support_face.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return T_world_support * T_support_face * face_object.T_parent_face().inverse();
}

// ---- sites ---------------------------------------------------------------------------------

SiteTable make_sites(const ObjectModel& object, const GripperGeometry& gripper, double step_m,
                     double margin_m, double press_step_m) {
  if (!(step_m > 0.0)) throw std::invalid_argument("make_sites: step_m must be > 0, got " + std::to_string(step_m));
  if (!(press_step_m >= 0.0)) throw std::invalid_argument("make_sites: press_step_m must be >= 0");
  if (press_step_m == 0.0) press_step_m = step_m;
  SiteTable table;
  const auto& faces = object.faces();
  constexpr double kProbe = 1e-4;
  for (std::size_t b = 0; b < object.boxes().size(); ++b) {
    const Eigen::Vector3d size = std::get<BoxShape>(object.boxes()[b].shape).size_m;
    // Grasp sites: the pair (+axis, -axis) of faces k = 0 (x), 1 (y), 2 (z).
    for (int k = 0; k < 3; ++k) {
      const double thickness = size[k];
      if (thickness < gripper.min_opening_m || thickness > gripper.max_opening_m) continue;
      const int ia = static_cast<int>(6 * b) + 2 * k, ib = ia + 1;
      const BoxFace& fa = faces[static_cast<std::size_t>(ia)];
      const double hu = fa.half_extents_m.x(), hv = fa.half_extents_m.y();
      for (int edge = 0; edge < 4; ++edge) {
        const bool along_u = edge < 2;  // edges 0,1 at u = +-hu (run along v)
        const double sign = (edge % 2 == 0) ? 1.0 : -1.0;
        const double half_normal = along_u ? hu : hv;   // half extent across the edge
        const double half_along = along_u ? hv : hu;    // half extent along the edge
        if (gripper.pad_depth_m >= 2.0 * half_normal) continue;
        const Eigen::Vector3d out_dir = sign * (along_u ? fa.axis_u : fa.axis_v);
        const Eigen::Vector3d along_dir = along_u ? fa.axis_v : fa.axis_u;
        for (double s : centred_grid(half_along, margin_m, step_m)) {
          const Eigen::Vector3d edge_point = fa.centre_m + half_normal * out_dir + s * along_dir;
          const Eigen::Vector3d pad_a = edge_point - gripper.pad_depth_m * out_dir;
          const Eigen::Vector3d pad_b = pad_a - thickness * fa.normal;
          // Outer edge: just outside the edge (mid thickness) is not inside another box, and
          // neither pad is covered by another box.
          const Eigen::Vector3d outside = edge_point + 5e-3 * out_dir - 0.5 * thickness * fa.normal;
          if (inside_other_box(object, b, outside, 0.0) ||
              inside_other_box(object, b, pad_a + kProbe * fa.normal, 0.0) ||
              inside_other_box(object, b, pad_b - kProbe * fa.normal, 0.0)) {
            continue;
          }
          GraspSite site;
          site.box_index = static_cast<int>(b);
          site.face_a = ia;
          site.face_b = ib;
          site.edge = edge;
          site.pad_a_object_m = pad_a;
          site.pad_b_object_m = pad_b;
          site.approach_object = -out_dir;
          site.opening_m = thickness;
          site.T_object_gripper = frame_from_axes(0.5 * (pad_a + pad_b), fa.normal, -out_dir);
          table.grasp.push_back(site);
        }
      }
    }
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const BoxFace& face = faces[f];
    if (!hull_face(object, face)) continue;
    for (double v : centred_grid(face.half_extents_m.y(), margin_m, press_step_m)) {
      for (double u : centred_grid(face.half_extents_m.x(), margin_m, press_step_m)) {
        const Eigen::Vector3d p = face.point_m({u, v});
        if (inside_other_box(object, face.box_index, p + kProbe * face.normal, 0.0)) continue;
        PressSite site;
        site.face = static_cast<int>(f);
        site.uv_m = {u, v};
        site.point_object_m = p;
        site.T_object_gripper = frame_from_axes(p, face.axis_u, -face.normal);
        table.press.push_back(site);
      }
    }
  }
  return table;
}

std::vector<PlacedShape> gripper_shapes(const GripperGeometry& g, double opening_m) {
  std::vector<PlacedShape> shapes;
  // Fingers from the gripper body up to the fingertip: z in [body_centre_z, tip].
  const double tip = opening_m > 0.0 ? g.tip_beyond_pad_m : 0.0;
  const double body_z = opening_m > 0.0 ? g.body_centre_z_m : g.body_centre_z_m - g.tip_beyond_pad_m;
  const double L = tip - body_z;
  if (opening_m > 0.0) {
    for (int side : {1, -1}) {
      PlacedShape finger;
      finger.name = side > 0 ? "finger_pos_y" : "finger_neg_y";
      finger.shape = BoxShape{Eigen::Vector3d(g.finger_width_m, g.finger_thickness_m, L)};
      finger.T_parent_shape.translation() =
          Eigen::Vector3d(0.0, side * (0.5 * opening_m + 0.5 * g.finger_thickness_m), tip - 0.5 * L);
      shapes.push_back(finger);
    }
  } else {
    PlacedShape fingers;
    fingers.name = "fingers_closed";
    fingers.shape = BoxShape{Eigen::Vector3d(g.finger_width_m, 2.0 * g.finger_thickness_m, L)};
    fingers.T_parent_shape.translation() = Eigen::Vector3d(0.0, 0.0, tip - 0.5 * L);
    shapes.push_back(fingers);
  }
  PlacedShape body;
  body.name = "gripper_body";
  body.shape = BoxShape{g.body_size_m};
  body.T_parent_shape.translation() = Eigen::Vector3d(0.0, 0.0, body_z);
  shapes.push_back(body);
  return shapes;
}

RobotContact grasp_contact(const GraspSite& site, int site_index, Arm arm,
                           const ObjectModel& object, const GripperGeometry& gripper) {
  const BoxFace& face_a = object.faces().at(static_cast<std::size_t>(site.face_a));
  RobotContact contact;
  contact.arm = arm;
  contact.kind = RobotContactKind::grasp;
  contact.site = site_index;
  contact.max_normal_force_N = gripper.grip_force_limit_N;
  contact.mu = gripper.pad_mu;
  // Each pad is its patch (pad_width_m along the edge x pad_length_m along the approach),
  // centred on the pad centre and kept on the face: its four corners, one limit group per pad
  // (the finger's force limit is the patch's total, Eq. 2 with a shared bound).
  const bool along_u = site.edge < 2;
  const double half_across = along_u ? face_a.half_extents_m.x() : face_a.half_extents_m.y();
  const double half_along = along_u ? face_a.half_extents_m.y() : face_a.half_extents_m.x();
  // Along the edge: no farther than the face's side edges from the pad centre.
  const Eigen::Vector3d along_dir = along_u ? face_a.axis_v : face_a.axis_u;
  const double s_along = (site.pad_a_object_m - face_a.centre_m).dot(along_dir);
  const double hw = std::max(0.0, std::min(0.5 * gripper.pad_width_m, half_along - std::abs(s_along)));
  const double hl = std::max(0.0, std::min({0.5 * gripper.pad_length_m, gripper.pad_depth_m,
                                            2.0 * half_across - gripper.pad_depth_m}));
  const Eigen::Vector3d x_edge = site.T_object_gripper.linear().col(0);
  const Eigen::Vector3d z_in = site.T_object_gripper.linear().col(2);
  contact.points_object.clear();
  for (int pad = 0; pad < 2; ++pad) {
    const Eigen::Vector3d centre = pad == 0 ? site.pad_a_object_m : site.pad_b_object_m;
    for (int corner = 0; corner < 4; ++corner) {
      PointContact p;
      p.position_m = centre + ((corner & 1) ? hw : -hw) * x_edge + ((corner & 2) ? hl : -hl) * z_in;
      p.normal = pad == 0 ? Eigen::Vector3d(-face_a.normal) : face_a.normal;  // into the object
      p.mu = gripper.pad_mu;
      p.max_normal_force_N = gripper.grip_force_limit_N;
      p.limit_group = pad;
      contact.points_object.push_back(p);
    }
  }
  return contact;
}

RobotContact press_contact(const PressSite& site, int site_index, Arm arm,
                           const ObjectModel& object, const GripperGeometry& gripper) {
  RobotContact contact;
  contact.arm = arm;
  contact.kind = RobotContactKind::press;
  contact.site = site_index;
  contact.max_normal_force_N = gripper.press_force_limit_N;
  contact.mu = gripper.pad_mu;
  PointContact p;
  p.position_m = site.point_object_m;
  p.normal = -object.faces().at(static_cast<std::size_t>(site.face)).normal;
  p.mu = gripper.pad_mu;
  p.max_normal_force_N = gripper.press_force_limit_N;
  contact.points_object = {p};
  return contact;
}

// ---- placements ----------------------------------------------------------------------------

namespace {

bool object_penetrates(const ObjectModel& object, const EnvironmentModel& environment,
                       const Pose& T_world_object, double tol) {
  return shapes_penetrate_environment(object.boxes(), T_world_object, environment, tol);
}

// Area of the support polygon of `face`: the convex hull of its contact regions (face
// coordinates), so a board bridging two supports counts the span between them.
double support_polygon_area(const std::vector<EnvironmentContact>& contacts, int face) {
  Polygon2 points;
  for (const EnvironmentContact& c : contacts) {
    if (c.object_face == face) points.insert(points.end(), c.region_face_m.begin(), c.region_face_m.end());
  }
  return polygon_signed_area(convex_hull(std::move(points)));
}

}  // namespace

std::vector<Placement> enumerate_placements(const ObjectModel& object,
                                            const EnvironmentModel& environment,
                                            const CandidateSamplerSettings& settings,
                                            const SamplerSteps& steps, std::size_t* rejected) {
  if (!(steps.position_step_m > 0.0) || steps.yaw_steps < 1) {
    throw std::invalid_argument("enumerate_placements: position_step_m must be > 0 and yaw_steps >= 1");
  }
  std::vector<Placement> placements;
  std::size_t dropped = 0;
  const auto& supports = environment.support_faces();
  const auto& faces = object.faces();
  const double tol = settings.penetration_tolerance_m;

  // Resting faces: hull faces on which the object would not tip over at the slightest push:
  // the COM projects into the face with an in-face margin of at least tan(min tipping angle)
  // times the COM's height above the face (a 0.5 m board on its 1 cm edge is excluded).
  // Side faces still serve as the faces that touch a wall (leaning) or a second support.
  std::vector<int> hull_faces, resting_faces;
  const double tan_tip = std::tan(settings.min_tipping_angle_rad);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const BoxFace& face = faces[f];
    if (!hull_face(object, face)) continue;
    hull_faces.push_back(static_cast<int>(f));
    const Eigen::Vector3d d = object.com_object_m() - face.centre_m;
    const double height = -d.dot(face.normal);
    const double margin = std::min(face.half_extents_m.x() - std::abs(d.dot(face.axis_u)),
                                   face.half_extents_m.y() - std::abs(d.dot(face.axis_v)));
    if (margin >= tan_tip * height) resting_faces.push_back(static_cast<int>(f));
  }

  // Groups of coplanar upward support faces (one plane height each), in first-seen order.
  std::vector<double> group_z;
  std::vector<Eigen::AlignedBox2d> group_bounds;
  for (const SupportFace& s : supports) {
    if (!s.upward) continue;
    const double z = s.T_world_face.translation().z();
    std::size_t g = 0;
    while (g < group_z.size() && std::abs(group_z[g] - z) > 1e-6) ++g;
    if (g == group_z.size()) {
      group_z.push_back(z);
      group_bounds.emplace_back();
    }
    for (const Eigen::Vector2d& k : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1),
                                     Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
      const Eigen::Vector3d p = s.T_world_face * Eigen::Vector3d(k.x() * s.half_extents_m.x(),
                                                                 k.y() * s.half_extents_m.y(), 0.0);
      group_bounds[g].extend(Eigen::Vector2d(p.x(), p.y()));
    }
  }

  auto accept = [&](const Pose& T, int resting_face, bool leaning, int wall_face) {
    std::vector<EnvironmentContact> contacts = environment_contacts_at(object, environment, T);
    const BoxFace& rf = faces[static_cast<std::size_t>(resting_face)];
    if (support_polygon_area(contacts, resting_face) < settings.min_support_fraction * face_area(rf)) {
      ++dropped;
      return;
    }
    if (leaning) {
      bool touches_wall = false;
      for (const EnvironmentContact& c : contacts) {
        touches_wall = touches_wall || (c.support_face == wall_face);
      }
      if (!touches_wall) { ++dropped; return; }
    }
    if (object_penetrates(object, environment, T, tol)) { ++dropped; return; }
    Placement p;
    p.T_world_object = T;
    p.environment = std::move(contacts);
    p.resting_face = resting_face;
    p.leaning = leaning;
    placements.push_back(std::move(p));
  };

  const double step = steps.position_step_m;
  for (std::size_t g = 0; g < group_z.size(); ++g) {
    Pose T_world_group = Pose::Identity();
    T_world_group.translation() = Eigen::Vector3d(0.0, 0.0, group_z[g]);
    for (int f : resting_faces) {
      const BoxFace& face = faces[static_cast<std::size_t>(f)];
      const double rho = face.half_extents_m.norm();
      const Eigen::Vector2d lo = group_bounds[g].min() - Eigen::Vector2d::Constant(rho);
      const Eigen::Vector2d hi = group_bounds[g].max() + Eigen::Vector2d::Constant(rho);
      for (int k = 0; k < steps.yaw_steps; ++k) {
        const double yaw = 2.0 * kPi * k / steps.yaw_steps;
        for (double y = lo.y(); y <= hi.y() + 1e-12; y += step) {
          for (double x = lo.x(); x <= hi.x() + 1e-12; x += step) {
            accept(rest_pose(face, T_world_group, x, y, yaw), f, false, -1);
          }
        }
      }
    }
    // Leaning: a side face flush against a vertical support face rising above this plane.
    for (std::size_t w = 0; w < supports.size(); ++w) {
      const SupportFace& wall = supports[w];
      if (wall.upward) continue;
      const double wall_top = wall.T_world_face.translation().z() + wall.half_extents_m.y();
      const double wall_bottom = wall.T_world_face.translation().z() - wall.half_extents_m.y();
      if (!(wall_top > group_z[g] + 1e-3 && wall_bottom <= group_z[g] + 1e-6)) continue;
      const Eigen::Vector3d n_w = wall.T_world_face.linear().col(2);
      const Eigen::Vector3d o_w = wall.T_world_face.translation();
      const Eigen::Vector3d t_w = wall.T_world_face.linear().col(0);
      for (int f : resting_faces) {
        const BoxFace& face = faces[static_cast<std::size_t>(f)];
        for (int sf : hull_faces) {
          const BoxFace& side = faces[static_cast<std::size_t>(sf)];
          if (std::abs(side.normal.dot(face.normal)) > 1e-6) continue;
          const Pose T0 = rest_pose(face, T_world_group, 0.0, 0.0, 0.0);
          const Eigen::Vector3d n0 = T0.linear() * side.normal;
          const double yaw = std::atan2(n0.cross(-n_w).z(), n0.dot(-n_w));
          const Pose Ty = rest_pose(face, T_world_group, 0.0, 0.0, yaw);
          const Eigen::Vector3d c = Ty * side.centre_m;
          const double rho = side.half_extents_m.norm();
          const double reach = wall.half_extents_m.x() + rho;
          const int count = static_cast<int>(std::floor(2.0 * reach / step)) + 1;
          for (int i = 0; i < count; ++i) {
            const double s = -reach + i * step;
            const Eigen::Vector3d shift =
                -(c - o_w).dot(n_w) * n_w + ((o_w - c).dot(t_w) + s) * t_w;
            Pose T = Ty;
            T.translation() += shift;
            accept(T, f, true, static_cast<int>(w));
          }
        }
      }
    }
  }
  if (rejected) *rejected = dropped;
  return placements;
}

}  // namespace holdfast
