#include "holdfast/model/collision.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace holdfast {

const char* to_string(CollisionGroup group) {
  switch (group) {
    case CollisionGroup::kRobotLink: return "robot_link";
    case CollisionGroup::kObject: return "object";
    case CollisionGroup::kEnvironment: return "environment";
  }
  return "?";
}

const char* to_string(PairRule rule) {
  switch (rule) {
    case PairRule::kCheck: return "check";
    case PairRule::kTouch: return "touch";
    case PairRule::kIgnore: return "ignore";
  }
  return "?";
}

namespace detail {

enum class ShapeKind : std::uint8_t { kBox, kCylinder, kSphere };

/// One primitive of one body, with its FCL geometry and its world placement of the last query.
struct ShapeSlot {
  int body = -1;
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();  // box: half sizes; cylinder: (r, r, L/2)
  Pose T_body_shape = Pose::Identity();
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Pose T_world_shape = Pose::Identity();
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

struct CollisionWorkspaceImpl {
  int num_bodies = 0;
  int num_shapes = 0;
  std::vector<ShapeSlot> shapes;      // grouped by body
  std::vector<int> body_begin;        // shapes of body b: [body_begin[b], body_begin[b+1])
  std::vector<Eigen::Vector3d> body_lo, body_hi;
  // The body poses body_lo / body_hi and the shapes' world poses were computed for (a body
  // whose pose is bit-identical next time keeps them: the environment, the arm not moving).
  std::vector<Pose> placed_at;
  std::vector<unsigned char> placed;
  std::vector<int> order;             // bodies with shapes, sorted by (body_lo[axis], index)
  int axis = 0;                       // sweep axis: largest spread of the body centres
  std::vector<PairRule> base_rules;   // the model's rules, num_bodies x num_bodies
  std::vector<PairRule> rules;        // this query's effective rules (base + extra allowed)
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;
  fcl::CollisionRequestd contact_request;
  fcl::CollisionResultd contact_result;
  fcl::DistanceRequestd distance_request;
  fcl::DistanceResultd distance_result;
};

}  // namespace detail

namespace {

using detail::CollisionWorkspaceImpl;
using detail::ShapeKind;
using detail::ShapeSlot;

std::string pair_text(const CollisionModel& model, int a, int b) {
  std::ostringstream out;
  out << "(" << a;
  if (a >= 0 && a < model.num_bodies()) out << " '" << model.bodies()[a].name << "'";
  out << ", " << b;
  if (b >= 0 && b < model.num_bodies()) out << " '" << model.bodies()[b].name << "'";
  out << ")";
  return out.str();
}

void check_finite_positive(double value, const std::string& what) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream out;
    out << "CollisionModel: " << what << " must be finite and > 0, got " << value;
    throw std::invalid_argument(out.str());
  }
}

void validate_shape(const CollisionBody& body, const PlacedShape& placed) {
  const std::string where = "body '" + body.name + "' shape '" + placed.name + "'";
  if (!placed.T_parent_shape.matrix().allFinite()) {
    throw std::invalid_argument("CollisionModel: " + where + " has a non-finite pose");
  }
  std::visit(
      [&](const auto& shape) {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, BoxShape>) {
          for (int i = 0; i < 3; ++i) check_finite_positive(shape.size_m[i], where + " box size");
        } else if constexpr (std::is_same_v<T, CylinderShape>) {
          check_finite_positive(shape.radius_m, where + " cylinder radius");
          check_finite_positive(shape.length_m, where + " cylinder length");
        } else {
          check_finite_positive(shape.radius_m, where + " sphere radius");
        }
      },
      placed.shape);
}

void check_sizes(const CollisionModel& model, const CollisionWorkspaceImpl& w,
                 const std::vector<Pose>& T_world_bodies) {
  if (w.num_bodies != model.num_bodies() || w.num_shapes != model.num_shapes()) {
    std::ostringstream out;
    out << "collision query: the workspace was built for a model with " << w.num_bodies
        << " bodies / " << w.num_shapes << " shapes, the model has " << model.num_bodies()
        << " / " << model.num_shapes();
    throw std::invalid_argument(out.str());
  }
  if (static_cast<int>(T_world_bodies.size()) != model.num_bodies()) {
    std::ostringstream out;
    out << "collision query: expected " << model.num_bodies() << " body poses, got "
        << T_world_bodies.size();
    throw std::invalid_argument(out.str());
  }
}

void check_extra(const CollisionModel& model, const std::vector<AllowedPair>& extra) {
  for (const AllowedPair& p : extra) {
    if (p.body_a < 0 || p.body_a >= model.num_bodies() || p.body_b < 0 ||
        p.body_b >= model.num_bodies()) {
      throw std::invalid_argument("collision query: extra allowed pair " +
                                  pair_text(model, p.body_a, p.body_b) +
                                  " has an index outside [0, " +
                                  std::to_string(model.num_bodies()) + ")");
    }
  }
}

/// This query's rules: the more permissive of the base rule and any extra rule of each pair.
void set_effective_rules(CollisionWorkspaceImpl& w, const std::vector<AllowedPair>& extra) {
  std::copy(w.base_rules.begin(), w.base_rules.end(), w.rules.begin());
  const std::size_t n = static_cast<std::size_t>(w.num_bodies);
  for (const AllowedPair& p : extra) {
    const std::size_t a = static_cast<std::size_t>(p.body_a), b = static_cast<std::size_t>(p.body_b);
    const PairRule r = std::max(w.rules[a * n + b], p.rule);
    w.rules[a * n + b] = r;
    w.rules[b * n + a] = r;
  }
}

PairRule rule_of(const CollisionWorkspaceImpl& w, int a, int b) {
  return w.rules[static_cast<std::size_t>(a) * static_cast<std::size_t>(w.num_bodies) +
                 static_cast<std::size_t>(b)];
}

/// Places every shape at its body's pose and recomputes the exact world AABBs of the
/// primitives, then the body AABBs and the sweep order.
void update_poses(CollisionWorkspaceImpl& w, const std::vector<Pose>& T_world_bodies) {
  const double inf = std::numeric_limits<double>::infinity();
  for (int b = 0; b < w.num_bodies; ++b) {
    const Pose& T = T_world_bodies[static_cast<std::size_t>(b)];
    if (w.placed[b] && w.placed_at[b].matrix() == T.matrix()) {
      w.placed[b] = 2;  // unchanged: its shapes keep their world poses and boxes
      continue;
    }
    w.placed[b] = 1;
    w.placed_at[b] = T;
    w.body_lo[b].setConstant(inf);
    w.body_hi[b].setConstant(-inf);
  }
  for (ShapeSlot& s : w.shapes) {
    if (w.placed[s.body] == 2) continue;
    s.T_world_shape = T_world_bodies[static_cast<std::size_t>(s.body)] * s.T_body_shape;
    const Eigen::Matrix3d& R = s.T_world_shape.linear();
    Eigen::Vector3d extent = Eigen::Vector3d::Zero();
    switch (s.kind) {
      case ShapeKind::kBox:
        extent = R.cwiseAbs() * s.half_m;
        break;
      case ShapeKind::kCylinder: {
        // Disc of radius r with normal a spans r*sqrt(1 - a_i^2) along axis i; plus the axis.
        const Eigen::Vector3d axis = R.col(2);
        for (int i = 0; i < 3; ++i) {
          extent[i] = s.half_m.x() * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i])) +
                      s.half_m.z() * std::abs(axis[i]);
        }
        break;
      }
      case ShapeKind::kSphere:
        extent.setConstant(s.half_m.x());
        break;
    }
    const Eigen::Vector3d centre = s.T_world_shape.translation();
    s.lo = centre - extent;
    s.hi = centre + extent;
    w.body_lo[s.body] = w.body_lo[s.body].cwiseMin(s.lo);
    w.body_hi[s.body] = w.body_hi[s.body].cwiseMax(s.hi);
  }
  // Sweep along the axis on which the body centres spread most.
  Eigen::Vector3d c_lo = Eigen::Vector3d::Constant(inf), c_hi = Eigen::Vector3d::Constant(-inf);
  for (const int b : w.order) {
    const Eigen::Vector3d centre = 0.5 * (w.body_lo[b] + w.body_hi[b]);
    c_lo = c_lo.cwiseMin(centre);
    c_hi = c_hi.cwiseMax(centre);
  }
  if (!w.order.empty()) (c_hi - c_lo).maxCoeff(&w.axis);
  const int axis = w.axis;
  // Insertion sort over the previous order: nearly sorted between nearby queries. Ties broken by
  // index so the order (and the first pair reported) does not depend on the query history.
  auto before = [&](int a, int b) {
    const double xa = w.body_lo[a][axis], xb = w.body_lo[b][axis];
    return xa < xb || (xa == xb && a < b);
  };
  for (std::size_t i = 1; i < w.order.size(); ++i) {
    const int v = w.order[i];
    std::size_t j = i;
    while (j > 0 && before(v, w.order[j - 1])) {
      w.order[j] = w.order[j - 1];
      --j;
    }
    w.order[j] = v;
  }
}

bool boxes_overlap(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a,
                   const Eigen::Vector3d& lo_b, const Eigen::Vector3d& hi_b, double margin) {
  return lo_a.x() <= hi_b.x() + margin && lo_b.x() <= hi_a.x() + margin &&
         lo_a.y() <= hi_b.y() + margin && lo_b.y() <= hi_a.y() + margin &&
         lo_a.z() <= hi_b.z() + margin && lo_b.z() <= hi_a.z() + margin;
}

/// Distance between two AABBs (0 when they overlap).
double box_gap(const Eigen::Vector3d& lo_a, const Eigen::Vector3d& hi_a,
               const Eigen::Vector3d& lo_b, const Eigen::Vector3d& hi_b) {
  const Eigen::Vector3d gap =
      (lo_b - hi_a).cwiseMax(lo_a - hi_b).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

/// Two cylinders whose capsules (same axis segment and radius, which contain them) are apart:
/// certainly apart, without FCL's GJK (most robot link pairs the sweep passes on).
bool cylinders_certainly_apart(const ShapeSlot& a, const ShapeSlot& b) {
  const Eigen::Vector3d ha = a.half_m.z() * a.T_world_shape.linear().col(2);
  const Eigen::Vector3d hb = b.half_m.z() * b.T_world_shape.linear().col(2);
  const Eigen::Vector3d& ca = a.T_world_shape.translation();
  const Eigen::Vector3d& cb = b.T_world_shape.translation();
  const double reach = a.half_m.x() + b.half_m.x();
  return segment_segment_distance(ca - ha, ca + ha, cb - hb, cb + hb) > reach * (1.0 + 1e-9);
}

bool shapes_intersect(CollisionWorkspaceImpl& w, const ShapeSlot& a, const ShapeSlot& b) {
  if (a.kind == ShapeKind::kCylinder && b.kind == ShapeKind::kCylinder &&
      cylinders_certainly_apart(a, b))
    return false;
  w.collision_result.clear();
  return fcl::collide(a.geometry.get(), a.T_world_shape, b.geometry.get(), b.T_world_shape,
                      w.collision_request, w.collision_result) > 0;
}

/// If the shapes intersect: true, with the deepest penetration of FCL's contacts (exact box-box
/// and sphere specializations, else libccd's MPR estimate) and that contact's position.
bool shapes_penetration(CollisionWorkspaceImpl& w, const ShapeSlot& a, const ShapeSlot& b,
                        double& depth, Eigen::Vector3d* position) {
  w.contact_result.clear();
  if (fcl::collide(a.geometry.get(), a.T_world_shape, b.geometry.get(), b.T_world_shape,
                   w.contact_request, w.contact_result) == 0) {
    return false;
  }
  depth = 0.0;
  for (std::size_t i = 0; i < w.contact_result.numContacts(); ++i) {
    const fcl::Contactd& contact = w.contact_result.getContact(i);
    if (i == 0 || contact.penetration_depth > depth) {
      depth = contact.penetration_depth;
      if (position != nullptr) *position = contact.pos;
    }
  }
  depth = std::max(depth, 0.0);
  return true;
}

/// Signed distance of two shapes. Overlapping: minus shapes_penetration's depth, both points at
/// its contact position. Separated: FCL's GJK distance and nearest points.
/// FCL's own signed distance (enable_signed_distance, libccd EPA) is not used: FCL 0.7's EPA
/// aborts on an internal assertion (ComputeVisiblePatch) for some overlapping cylinders.
double shapes_signed_distance(CollisionWorkspaceImpl& w, const ShapeSlot& a, const ShapeSlot& b,
                              Eigen::Vector3d* point_a, Eigen::Vector3d* point_b) {
  double depth = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  if (shapes_penetration(w, a, b, depth, &position)) {
    if (point_a != nullptr) *point_a = position;
    if (point_b != nullptr) *point_b = position;
    return -depth;
  }
  w.distance_result.clear();
  const double d = fcl::distance(a.geometry.get(), a.T_world_shape, b.geometry.get(),
                                 b.T_world_shape, w.distance_request, w.distance_result);
  if (point_a != nullptr) *point_a = w.distance_result.nearest_points[0];
  if (point_b != nullptr) *point_b = w.distance_result.nearest_points[1];
  return std::max(d, 0.0);  // GJK may say "overlapping" (-1) where MPR said "apart": touching
}

/// Does the body pair (a, b) violate its rule? Poses must be current.
bool pair_offends(const CollisionModel& model, CollisionWorkspaceImpl& w, int a, int b,
                  PairRule rule) {
  if (rule == PairRule::kIgnore) return false;
  const CollisionSettings& settings = model.settings();
  const double margin = rule == PairRule::kCheck ? settings.clearance_m : 0.0;
  for (int i = w.body_begin[a]; i < w.body_begin[a + 1]; ++i) {
    const ShapeSlot& sa = w.shapes[i];
    for (int j = w.body_begin[b]; j < w.body_begin[b + 1]; ++j) {
      const ShapeSlot& sb = w.shapes[j];
      if (!boxes_overlap(sa.lo, sa.hi, sb.lo, sb.hi, margin)) continue;
      if (rule == PairRule::kCheck) {
        if (settings.clearance_m <= 0.0) {
          if (shapes_intersect(w, sa, sb)) return true;
        } else if (shapes_signed_distance(w, sa, sb, nullptr, nullptr) < settings.clearance_m) {
          return true;
        }
      } else {
        double depth = 0.0;
        if (shapes_penetration(w, sa, sb, depth, nullptr) &&
            depth > settings.contact_tolerance_m) {
          return true;
        }
      }
    }
  }
  return false;
}

/// Minimum signed distance over the shape pairs of bodies a and b whose AABBs are within
/// `bound` of each other (+inf if none); the nearest points of the minimum.
double pair_signed_distance(CollisionWorkspaceImpl& w, int a, int b, double bound,
                            Eigen::Vector3d* point_a, Eigen::Vector3d* point_b) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d pa, pb;
  for (int i = w.body_begin[a]; i < w.body_begin[a + 1]; ++i) {
    const ShapeSlot& sa = w.shapes[i];
    for (int j = w.body_begin[b]; j < w.body_begin[b + 1]; ++j) {
      const ShapeSlot& sb = w.shapes[j];
      const double limit = std::min(best, bound);
      // The AABB gap bounds the distance from below only when positive (overlapping boxes say
      // nothing about the penetration depth).
      if (box_gap(sa.lo, sa.hi, sb.lo, sb.hi) > std::max(limit, 0.0)) continue;
      const double d = shapes_signed_distance(w, sa, sb, &pa, &pb);
      if (d < best) {
        best = d;
        if (point_a != nullptr) *point_a = pa;
        if (point_b != nullptr) *point_b = pb;
      }
    }
  }
  return best;
}

/// Sort-and-sweep over the body AABBs (inflated by `margin`): calls visit(a, b, rule) with
/// a < b for every overlapping pair of bodies with shapes whose rule is not kIgnore; stops when
/// visit returns true.
template <typename Visit>
bool sweep(CollisionWorkspaceImpl& w, double margin, Visit&& visit) {
  const std::size_t n = w.order.size();
  const int axis = w.axis;
  for (std::size_t i = 0; i < n; ++i) {
    const int bi = w.order[i];
    const double limit = w.body_hi[bi][axis] + margin;
    for (std::size_t j = i + 1; j < n; ++j) {
      const int bj = w.order[j];
      if (w.body_lo[bj][axis] > limit) break;
      const PairRule rule = rule_of(w, bi, bj);
      if (rule == PairRule::kIgnore) continue;
      if (!boxes_overlap(w.body_lo[bi], w.body_hi[bi], w.body_lo[bj], w.body_hi[bj], margin)) {
        continue;
      }
      if (visit(std::min(bi, bj), std::max(bi, bj), rule)) return true;
    }
  }
  return false;
}

CollisionWorkspaceImpl& prepare(const CollisionModel& model, CollisionWorkspace& ws,
                                const std::vector<Pose>& T_world_bodies,
                                const std::vector<AllowedPair>& extra) {
  CollisionWorkspaceImpl& w = ws.impl();
  check_sizes(model, w, T_world_bodies);
  check_extra(model, extra);
  set_effective_rules(w, extra);
  update_poses(w, T_world_bodies);
  return w;
}

}  // namespace

// ---- CollisionModel ----

CollisionModel::CollisionModel(std::vector<CollisionBody> bodies,
                               const std::vector<AllowedPair>& allowed,
                               CollisionSettings settings)
    : bodies_(std::move(bodies)), settings_(settings) {
  if (!std::isfinite(settings_.contact_tolerance_m) || settings_.contact_tolerance_m < 0.0 ||
      !std::isfinite(settings_.clearance_m) || settings_.clearance_m < 0.0) {
    std::ostringstream out;
    out << "CollisionModel: settings must be finite and >= 0, got contact_tolerance_m = "
        << settings_.contact_tolerance_m << ", clearance_m = " << settings_.clearance_m;
    throw std::invalid_argument(out.str());
  }
  const int n = num_bodies();
  for (int i = 0; i < n; ++i) {
    const CollisionBody& body = bodies_[i];
    if (body.name.empty()) {
      throw std::invalid_argument("CollisionModel: body " + std::to_string(i) +
                                  " has an empty name");
    }
    for (int j = 0; j < i; ++j) {
      if (bodies_[j].name == body.name) {
        throw std::invalid_argument("CollisionModel: duplicate body name '" + body.name +
                                    "' (bodies " + std::to_string(j) + " and " +
                                    std::to_string(i) + ")");
      }
    }
    for (const PlacedShape& shape : body.shapes) validate_shape(body, shape);
    num_shapes_ += static_cast<int>(body.shapes.size());
  }
  rules_.assign(static_cast<std::size_t>(n) * n, PairRule::kCheck);
  for (int a = 0; a < n; ++a) {
    rules_[a * n + a] = PairRule::kIgnore;
    for (int b = 0; b < n; ++b) {
      if (bodies_[a].group == CollisionGroup::kEnvironment &&
          bodies_[b].group == CollisionGroup::kEnvironment) {
        rules_[a * n + b] = PairRule::kIgnore;
      }
    }
  }
  for (const AllowedPair& p : allowed) {
    if (p.body_a < 0 || p.body_a >= n || p.body_b < 0 || p.body_b >= n || p.body_a == p.body_b) {
      throw std::invalid_argument("CollisionModel: allowed pair " +
                                  pair_text(*this, p.body_a, p.body_b) +
                                  " must name two different bodies in [0, " + std::to_string(n) +
                                  ")");
    }
    rules_[p.body_a * n + p.body_b] = p.rule;
    rules_[p.body_b * n + p.body_a] = p.rule;
  }
}

std::optional<int> CollisionModel::find_body(std::string_view name) const {
  for (int i = 0; i < num_bodies(); ++i) {
    if (bodies_[i].name == name) return i;
  }
  return std::nullopt;
}

int CollisionModel::body_index(std::string_view name) const {
  if (const auto index = find_body(name)) return *index;
  throw std::invalid_argument("CollisionModel: no body named '" + std::string(name) + "' among " +
                              std::to_string(num_bodies()) + " bodies");
}

PairRule CollisionModel::rule(int body_a, int body_b) const {
  const int n = num_bodies();
  if (body_a < 0 || body_a >= n || body_b < 0 || body_b >= n) {
    throw std::out_of_range("CollisionModel::rule: pair " + pair_text(*this, body_a, body_b) +
                            " outside [0, " + std::to_string(n) + ")");
  }
  return rules_[static_cast<std::size_t>(body_a) * n + body_b];
}

std::vector<AllowedPair> CollisionModel::allowed_pairs() const {
  std::vector<AllowedPair> out;
  const int n = num_bodies();
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const PairRule r = rules_[static_cast<std::size_t>(a) * n + b];
      if (r != PairRule::kCheck) out.push_back({a, b, r});
    }
  }
  return out;
}

std::vector<Pose> CollisionModel::default_poses() const {
  return std::vector<Pose>(bodies_.size(), Pose::Identity());
}

// ---- CollisionWorkspace ----

CollisionWorkspace::CollisionWorkspace(const CollisionModel& model)
    : impl_(std::make_unique<detail::CollisionWorkspaceImpl>()) {
  CollisionWorkspaceImpl& w = *impl_;
  w.num_bodies = model.num_bodies();
  w.num_shapes = model.num_shapes();
  w.shapes.reserve(static_cast<std::size_t>(w.num_shapes));
  w.body_begin.assign(static_cast<std::size_t>(w.num_bodies) + 1, 0);
  for (int b = 0; b < w.num_bodies; ++b) {
    w.body_begin[b] = static_cast<int>(w.shapes.size());
    for (const PlacedShape& placed : model.body(b).shapes) {
      ShapeSlot slot;
      slot.body = b;
      slot.T_body_shape = placed.T_parent_shape;
      std::visit(
          [&](const auto& shape) {
            using T = std::decay_t<decltype(shape)>;
            if constexpr (std::is_same_v<T, BoxShape>) {
              slot.kind = ShapeKind::kBox;
              slot.half_m = 0.5 * shape.size_m;
              slot.geometry =
                  std::make_shared<fcl::Boxd>(shape.size_m.x(), shape.size_m.y(), shape.size_m.z());
            } else if constexpr (std::is_same_v<T, CylinderShape>) {
              slot.kind = ShapeKind::kCylinder;
              slot.half_m = Eigen::Vector3d(shape.radius_m, shape.radius_m, 0.5 * shape.length_m);
              slot.geometry = std::make_shared<fcl::Cylinderd>(shape.radius_m, shape.length_m);
            } else {
              slot.kind = ShapeKind::kSphere;
              slot.half_m.setConstant(shape.radius_m);
              slot.geometry = std::make_shared<fcl::Sphered>(shape.radius_m);
            }
          },
          placed.shape);
      w.shapes.push_back(std::move(slot));
    }
  }
  w.body_begin[w.num_bodies] = static_cast<int>(w.shapes.size());
  w.body_lo.assign(static_cast<std::size_t>(w.num_bodies), Eigen::Vector3d::Zero());
  w.body_hi.assign(static_cast<std::size_t>(w.num_bodies), Eigen::Vector3d::Zero());
  w.placed_at.assign(static_cast<std::size_t>(w.num_bodies), Pose::Identity());
  w.placed.assign(static_cast<std::size_t>(w.num_bodies), 0);
  for (int b = 0; b < w.num_bodies; ++b) {
    if (w.body_begin[b + 1] > w.body_begin[b]) w.order.push_back(b);
  }
  w.base_rules.resize(static_cast<std::size_t>(w.num_bodies) * w.num_bodies);
  for (int a = 0; a < w.num_bodies; ++a) {
    for (int b = 0; b < w.num_bodies; ++b) {
      w.base_rules[static_cast<std::size_t>(a) * w.num_bodies + b] = model.rule(a, b);
    }
  }
  w.rules = w.base_rules;
  // Boolean narrowphase: one contact, no contact details (the cheap path).
  w.collision_request.num_max_contacts = 1;
  w.collision_request.enable_contact = false;
  w.collision_request.gjk_solver_type = fcl::GST_LIBCCD;
  w.collision_result.clear();
  // Penetration depth of overlapping shapes: contacts (box-box gives up to 8).
  w.contact_request.num_max_contacts = 16;
  w.contact_request.enable_contact = true;
  w.contact_request.gjk_solver_type = fcl::GST_LIBCCD;
  w.contact_result.clear();
  // Distance of separated shapes only (overlap is decided by collide() first): FCL's unsigned
  // distance, which would return -1 for overlapping shapes (enable_signed_distance is false).
  w.distance_request.enable_signed_distance = false;
  w.distance_request.enable_nearest_points = true;
  w.distance_request.gjk_solver_type = fcl::GST_LIBCCD;
}

CollisionWorkspace::~CollisionWorkspace() = default;
CollisionWorkspace::CollisionWorkspace(CollisionWorkspace&&) noexcept = default;
CollisionWorkspace& CollisionWorkspace::operator=(CollisionWorkspace&&) noexcept = default;

// ---- Queries ----

CollisionResult in_collision(const CollisionModel& model, CollisionWorkspace& ws,
                             const std::vector<Pose>& T_world_bodies,
                             const std::vector<AllowedPair>& extra_allowed) {
  CollisionWorkspaceImpl& w = prepare(model, ws, T_world_bodies, extra_allowed);
  CollisionResult result;
  sweep(w, model.settings().clearance_m, [&](int a, int b, PairRule rule) {
    if (!pair_offends(model, w, a, b, rule)) return false;
    result.colliding = true;
    result.body_a = a;
    result.body_b = b;
    result.name_a = model.body(a).name;
    result.name_b = model.body(b).name;
    return true;
  });
  return result;
}

std::vector<CollidingPair> all_collisions(const CollisionModel& model, CollisionWorkspace& ws,
                                          const std::vector<Pose>& T_world_bodies,
                                          const std::vector<AllowedPair>& extra_allowed) {
  CollisionWorkspaceImpl& w = prepare(model, ws, T_world_bodies, extra_allowed);
  std::vector<CollidingPair> pairs;
  sweep(w, model.settings().clearance_m, [&](int a, int b, PairRule rule) {
    if (pair_offends(model, w, a, b, rule)) {
      CollidingPair p;
      p.body_a = a;
      p.body_b = b;
      p.name_a = model.body(a).name;
      p.name_b = model.body(b).name;
      p.rule = rule;
      p.signed_distance_m = pair_signed_distance(w, a, b, model.settings().clearance_m, nullptr,
                                                 nullptr);
      pairs.push_back(std::move(p));
    }
    return false;
  });
  std::sort(pairs.begin(), pairs.end(), [](const CollidingPair& x, const CollidingPair& y) {
    return x.body_a < y.body_a || (x.body_a == y.body_a && x.body_b < y.body_b);
  });
  return pairs;
}

double signed_distance(const CollisionModel& model, CollisionWorkspace& ws, int body_a, int body_b,
                       const std::vector<Pose>& T_world_bodies) {
  if (body_a < 0 || body_a >= model.num_bodies() || body_b < 0 || body_b >= model.num_bodies()) {
    throw std::out_of_range("signed_distance: pair " + pair_text(model, body_a, body_b) +
                            " outside [0, " + std::to_string(model.num_bodies()) + ")");
  }
  CollisionWorkspaceImpl& w = prepare(model, ws, T_world_bodies, {});
  return pair_signed_distance(w, body_a, body_b, std::numeric_limits<double>::infinity(), nullptr,
                              nullptr);
}

DistanceResult min_distance(const CollisionModel& model, CollisionWorkspace& ws,
                            const std::vector<Pose>& T_world_bodies,
                            const std::vector<AllowedPair>& extra_allowed,
                            double max_distance_m) {
  CollisionWorkspaceImpl& w = prepare(model, ws, T_world_bodies, extra_allowed);
  DistanceResult result;
  const std::size_t n = w.order.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int a = std::min(w.order[i], w.order[j]);
      const int b = std::max(w.order[i], w.order[j]);
      if (rule_of(w, a, b) != PairRule::kCheck) continue;
      const double bound = std::min(result.distance_m, max_distance_m);
      if (box_gap(w.body_lo[a], w.body_hi[a], w.body_lo[b], w.body_hi[b]) > std::max(bound, 0.0)) {
        continue;
      }
      Eigen::Vector3d pa, pb;
      const double d = pair_signed_distance(w, a, b, bound, &pa, &pb);
      if (d < result.distance_m && d <= max_distance_m) {
        result.distance_m = d;
        result.body_a = a;
        result.body_b = b;
        result.name_a = model.body(a).name;
        result.name_b = model.body(b).name;
        result.point_a_world = pa;
        result.point_b_world = pb;
      }
    }
  }
  return result;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> body_aabb(const CollisionWorkspace& ws, int body) {
  const CollisionWorkspaceImpl& w = ws.impl();
  if (body < 0 || body >= w.num_bodies) {
    throw std::out_of_range("body_aabb: body " + std::to_string(body) + " outside [0, " +
                            std::to_string(w.num_bodies) + ")");
  }
  if (w.body_begin[body + 1] == w.body_begin[body]) {
    return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  }
  return {w.body_lo[body], w.body_hi[body]};
}

}  // namespace holdfast
