#pragma once
// Forceful tasks (Eq. 1 of the paper): an ordered list of operations F_i = (f_i, p_i), each a
// wrench f in a tool frame and the tool frame's pose p on the object; and generators that turn
// continuous operations (a cut along a path) into N discrete operations.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/object.hpp"

namespace holdfast {

enum class OperationKind { drill, cut, insert, custom };

/// "drill", "cut", "insert", "custom".
std::string_view to_string(OperationKind kind);
/// Inverse of to_string; std::nullopt for any other text.
std::optional<OperationKind> operation_kind_from_string(std::string_view text);

/// One forceful operation F = (f, p) of Eq. 1.
///
/// Tool frame: origin at the application point (on the object's surface); z = the tool's axis,
/// pointing INTO the object (the direction the tool advances); for cuts x = the cutting
/// direction along the path. The wrench is what the tool applies TO THE OBJECT, expressed in
/// the tool frame, torque about the tool frame origin.
struct Operation {
  OperationKind kind = OperationKind::custom;
  std::string label;
  Wrench wrench_tool;                    ///< Eq. 1's f (N, N·m), tool frame
  Pose T_object_tool = Pose::Identity();  ///< Eq. 1's p
  double tool_length_m = 0.0;  ///< how far the tool reaches beyond the origin along +z
  double tool_radius_m = 0.0;  ///< radius of the tool's swept cylinder, for access checks
};

/// A task: operations applied in this order.
struct TaskModel {
  std::vector<Operation> operations;
};

/// Everything a generated operation shares: what the generators copy into each operation.
/// Generated labels are `label + " " + k` with k = 1..N.
struct OperationTemplate {
  OperationKind kind = OperationKind::cut;
  std::string label;
  Wrench wrench_tool;
  double tool_length_m = 0.0;
  double tool_radius_m = 0.0;
};

/// A single-point operation (drill, insert) at face coordinates `point_face_m` (see BoxFace):
/// tool z = the face's inward normal, tool x = the face's u axis rotated by `angle_rad` about
/// the tool z. Origin on the face. `face` must be given in the object frame.
Operation operation_at_point(const BoxFace& face_object, const Eigen::Vector2d& point_face_m,
                             const OperationTemplate& tmpl, double angle_rad = 0.0);

/// A path on a face, in face coordinates (m), as a polyline with, optionally, exact tangents.
/// Generators below build one; cuts_along_path() discretizes it.
struct FacePath {
  std::vector<Eigen::Vector2d> points_face_m;
  /// Same size as points_face_m, or empty. When given, the tangent at an arc-length position is
  /// interpolated linearly between the vertices' tangents (used for smooth curves sampled
  /// finely); when empty, the tangent is the direction of the piece the position lies on.
  std::vector<Eigen::Vector2d> tangents_face;
  bool closed = false;  ///< if true, a last piece joins the last point back to the first

  /// Total arc length (m).
  double length_m() const;
};

/// An open or closed polyline through `points_face_m`. Precondition: >= 2 points, no two
/// consecutive points equal (std::invalid_argument otherwise).
FacePath polyline_path(std::vector<Eigen::Vector2d> points_face_m, bool closed);

/// The closed rectangle centred at `centre_face_m`, sides `size_m` along u and v, rotated by
/// `angle_rad` about the face normal; it starts at the corner (-w/2, -h/2) (before rotation)
/// and runs counter-clockwise seen from outside the face (+u first).
FacePath rectangle_path(const Eigen::Vector2d& centre_face_m, const Eigen::Vector2d& size_m,
                        double angle_rad = 0.0);

/// A sine wave along the segment start -> end: p(t) = start + t (end - start) +
/// amplitude sin(2 pi periods t) n, t in [0, 1], n the segment direction turned +90 deg in the
/// (u, v) plane. Sampled with `samples_per_period` pieces per period (at least 64 pieces in all),
/// with exact tangents.
FacePath sine_path(const Eigen::Vector2d& start_face_m, const Eigen::Vector2d& end_face_m,
                   double amplitude_m, double periods, int samples_per_period = 256);

/// Discretizes `path` into `count` operations spaced evenly by arc length: the path of length L
/// is split into `count` pieces of length L / count and operation k (0-based) sits at the
/// MIDPOINT of piece k, arc length s_k = (k + 0.5) L / count from the path's start. Its tool
/// frame: origin at the path point on the face, z = the face's inward normal, x = the local
/// tangent (direction of travel), y = z × x. At a polyline vertex (a rectangle corner) the
/// tangent is that of the piece that starts there. `face_object` is in the object frame.
/// Precondition: count >= 1, path length > 0.
std::vector<Operation> cuts_along_path(const BoxFace& face_object, const FacePath& path, int count,
                                       const OperationTemplate& tmpl);

/// Where the generators put a path point: the arc-length position s (clamped to [0, L]) gives
/// the face coordinates and the unit tangent there. Used by cuts_along_path; exposed for tests.
void path_point_at(const FacePath& path, double s_m, Eigen::Vector2d& point_face_m,
                   Eigen::Vector2d& tangent_face);

}  // namespace holdfast
