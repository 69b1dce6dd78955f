#include "holdfast/model/task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::size_t piece_count(const FacePath& path) {
  const std::size_t n = path.points_face_m.size();
  if (n < 2) return 0;
  return path.closed ? n : n - 1;
}

const Eigen::Vector2d& piece_end(const FacePath& path, std::size_t piece) {
  return path.points_face_m[(piece + 1) % path.points_face_m.size()];
}

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// Tool frame on a face: z = inward normal, x = the in-plane direction, y = z × x.
Pose tool_frame_on_face(const BoxFace& face, const Eigen::Vector2d& point_face_m,
                        const Eigen::Vector2d& direction_face) {
  const Eigen::Vector3d z = -face.normal.normalized();
  Eigen::Vector3d x = direction_face.x() * face.axis_u + direction_face.y() * face.axis_v;
  x = (x - x.dot(z) * z).normalized();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = face.point_m(point_face_m);
  return T;
}

Operation from_template(const OperationTemplate& tmpl, std::string label, const Pose& T) {
  Operation op;
  op.kind = tmpl.kind;
  op.label = std::move(label);
  op.wrench_tool = tmpl.wrench_tool;
  op.T_object_tool = T;
  op.tool_length_m = tmpl.tool_length_m;
  op.tool_radius_m = tmpl.tool_radius_m;
  return op;
}

}  // namespace

std::string_view to_string(OperationKind kind) {
  switch (kind) {
    case OperationKind::drill: return "drill";
    case OperationKind::cut: return "cut";
    case OperationKind::insert: return "insert";
    case OperationKind::custom: return "custom";
  }
  return "?";
}

std::optional<OperationKind> operation_kind_from_string(std::string_view text) {
  for (OperationKind kind : {OperationKind::drill, OperationKind::cut, OperationKind::insert,
                             OperationKind::custom}) {
    if (text == to_string(kind)) return kind;
  }
  return std::nullopt;
}

Operation operation_at_point(const BoxFace& face_object, const Eigen::Vector2d& point_face_m,
                             const OperationTemplate& tmpl, double angle_rad) {
  const Eigen::Vector2d direction = rotate(Eigen::Vector2d::UnitX(), angle_rad);
  return from_template(tmpl, tmpl.label, tool_frame_on_face(face_object, point_face_m, direction));
}

double FacePath::length_m() const {
  double length = 0.0;
  for (std::size_t i = 0; i < piece_count(*this); ++i) {
    length += (piece_end(*this, i) - points_face_m[i]).norm();
  }
  return length;
}

FacePath polyline_path(std::vector<Eigen::Vector2d> points_face_m, bool closed) {
  if (points_face_m.size() < 2) {
    throw std::invalid_argument("a polyline needs at least 2 points, got " +
                                std::to_string(points_face_m.size()));
  }
  FacePath path;
  path.points_face_m = std::move(points_face_m);
  path.closed = closed;
  for (std::size_t i = 0; i < piece_count(path); ++i) {
    if ((piece_end(path, i) - path.points_face_m[i]).norm() <= 0.0) {
      throw std::invalid_argument("polyline piece " + std::to_string(i) + " has zero length");
    }
  }
  return path;
}

FacePath rectangle_path(const Eigen::Vector2d& centre_face_m, const Eigen::Vector2d& size_m,
                        double angle_rad) {
  if (!(size_m.array() > 0.0).all()) {
    throw std::invalid_argument("a rectangle needs positive sizes");
  }
  const Eigen::Vector2d h = 0.5 * size_m;
  std::vector<Eigen::Vector2d> corners = {
      {-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
  for (Eigen::Vector2d& corner : corners) corner = centre_face_m + rotate(corner, angle_rad);
  return polyline_path(std::move(corners), true);
}

FacePath sine_path(const Eigen::Vector2d& start_face_m, const Eigen::Vector2d& end_face_m,
                   double amplitude_m, double periods, int samples_per_period) {
  const Eigen::Vector2d d = end_face_m - start_face_m;
  if (!(d.norm() > 0.0)) throw std::invalid_argument("a sine path needs start != end");
  if (!(periods >= 0.0) || samples_per_period < 1) {
    throw std::invalid_argument("a sine path needs periods >= 0 and samples_per_period >= 1");
  }
  const Eigen::Vector2d n(-d.y() / d.norm(), d.x() / d.norm());  // d turned +90 deg
  const int pieces = std::max(64, static_cast<int>(std::ceil(periods * samples_per_period)));
  FacePath path;
  path.closed = false;
  path.points_face_m.reserve(pieces + 1);
  path.tangents_face.reserve(pieces + 1);
  const double w = 2.0 * kPi * periods;
  for (int i = 0; i <= pieces; ++i) {
    const double t = static_cast<double>(i) / pieces;
    path.points_face_m.push_back(start_face_m + t * d + amplitude_m * std::sin(w * t) * n);
    // dp/dt = d + amplitude w cos(w t) n
    path.tangents_face.push_back((d + amplitude_m * w * std::cos(w * t) * n).normalized());
  }
  return path;
}

void path_point_at(const FacePath& path, double s_m, Eigen::Vector2d& point_face_m,
                   Eigen::Vector2d& tangent_face) {
  const std::size_t pieces = piece_count(path);
  if (pieces == 0) throw std::invalid_argument("a path needs at least 2 points");
  if (!path.tangents_face.empty() && path.tangents_face.size() != path.points_face_m.size()) {
    throw std::invalid_argument("path tangents: expected " +
                                std::to_string(path.points_face_m.size()) + ", got " +
                                std::to_string(path.tangents_face.size()));
  }
  double start_s = 0.0;
  for (std::size_t i = 0; i < pieces; ++i) {
    const Eigen::Vector2d& a = path.points_face_m[i];
    const Eigen::Vector2d& b = piece_end(path, i);
    const double piece_length = (b - a).norm();
    // A position on a vertex belongs to the piece that starts there (the last piece keeps the end).
    if (s_m < start_s + piece_length || i + 1 == pieces) {
      const double f = piece_length > 0.0
                           ? std::clamp((s_m - start_s) / piece_length, 0.0, 1.0)
                           : 0.0;
      point_face_m = a + f * (b - a);
      if (path.tangents_face.empty()) {
        tangent_face = (b - a).normalized();
      } else {
        const std::size_t j = (i + 1) % path.points_face_m.size();
        tangent_face =
            ((1.0 - f) * path.tangents_face[i] + f * path.tangents_face[j]).normalized();
      }
      return;
    }
    start_s += piece_length;
  }
}

std::vector<Operation> cuts_along_path(const BoxFace& face_object, const FacePath& path, int count,
                                       const OperationTemplate& tmpl) {
  if (count < 1) throw std::invalid_argument("count must be >= 1, got " + std::to_string(count));
  const double length = path.length_m();
  if (!(length > 0.0)) throw std::invalid_argument("the path has zero length");
  std::vector<Operation> operations;
  operations.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double s = (k + 0.5) * length / count;  // midpoint of piece k
    Eigen::Vector2d point;
    Eigen::Vector2d tangent;
    path_point_at(path, s, point, tangent);
    operations.push_back(from_template(tmpl, tmpl.label + " " + std::to_string(k + 1),
                                       tool_frame_on_face(face_object, point, tangent)));
  }
  return operations;
}

}  // namespace holdfast
