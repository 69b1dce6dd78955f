#pragma once
// Collision model over FCL: rigid bodies made of primitive shapes, an allowed-contact matrix,
// and queries (in collision?, all colliding pairs, signed distance, minimum distance).
//
// Model/workspace split: a CollisionModel is immutable after construction and safe to share
// between threads. Every query writes only into a CollisionWorkspace (the FCL geometry objects,
// the bodies' world AABBs and the broadphase order). One workspace per thread; a workspace must
// not be used by two threads at once.
//
// Poses: every query takes T_world_bodies, one pose per body (index = body index), the pose of
// the body frame in the world. Shapes are placed in their body frame (PlacedShape).
//
// Pair rules (the allowed-contact matrix), per unordered pair of bodies:
//  * kCheck  - the pair collides when its distance is below settings.clearance_m. With the
//              default clearance 0, shapes that touch (distance 0 as FCL reports it, i.e. any
//              intersection of the closed shapes) count as colliding: a pair that must never
//              touch may not touch, and "exactly touching" is numerically undecidable anyway.
//  * kTouch  - an allowed contact (object on a support, fingers on the object, "the intended
//              contacts of a configuration"): the shapes may touch and interpenetrate by up to
//              settings.contact_tolerance_m (default 1 mm); deeper penetration counts as a
//              collision (an object sunk 5 mm into its table is not resting on it).
//  * kIgnore - never checked (adjacent robot links, parts of one rigid body, static
//              environment structures among themselves).
// A model starts with kCheck for every pair except environment-environment pairs (kIgnore; both
// are static) and then applies its base allowed list. A query may add extra allowed pairs; the
// effective rule of a pair is the more permissive of its base and extra rules
// (kCheck < kTouch < kIgnore).
//
// Broadphase: body AABBs (exact world AABBs of the primitives, inflated by the clearance) are
// swept along the axis on which the body centres spread most (sort-and-sweep, insertion sort
// over the previous order; kIgnore pairs skipped before any AABB test), then shape AABBs, then
// FCL's narrowphase (libccd GJK/MPR and FCL's box-box, sphere-x specializations).
//
// Signed distance: overlap is decided by fcl::collide; overlapping shapes get minus the deepest
// penetration of FCL's contacts (exact for box-box and sphere pairs, libccd's MPR estimate
// otherwise), separated shapes FCL's GJK distance. FCL's own signed distance (libccd EPA) is
// avoided on purpose: in FCL 0.7 it aborts on an internal assertion for some overlapping
// cylinders, and without enable_signed_distance fcl::distance returns -1 for any overlap.
//
// Hot-call allocation: in_collision() itself allocates nothing (its buffers live in the
// workspace), and nothing at all is allocated while no two shapes of a checked or touching pair
// intersect (measured with a counting operator new). When shapes do intersect, FCL 0.7 builds
// small std::vectors of contact points internally: 2-3 allocations per intersecting pair, 5-7
// for a kTouch pair in contact (its penetration depth is measured).

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"

namespace holdfast {

enum class CollisionGroup : std::uint8_t { kRobotLink, kObject, kEnvironment };

/// "robot_link", "object" or "environment".
const char* to_string(CollisionGroup group);

/// A rigid body: a name, a group and primitive shapes placed in the body frame.
struct CollisionBody {
  std::string name;
  CollisionGroup group = CollisionGroup::kEnvironment;
  std::vector<PlacedShape> shapes;
  /// Where the body's pose comes from, for builders that fill poses (scene_collision.hpp): the
  /// robot link index for kRobotLink bodies; -1 otherwise. Not used by the queries.
  int source_index = -1;
};

/// How a pair of bodies is treated; see the file comment. Ordered by permissiveness.
enum class PairRule : std::uint8_t { kCheck = 0, kTouch = 1, kIgnore = 2 };

/// "check", "touch" or "ignore".
const char* to_string(PairRule rule);

/// An unordered pair of body indices with the rule that applies to it.
struct AllowedPair {
  int body_a = -1;
  int body_b = -1;
  PairRule rule = PairRule::kTouch;
};

struct CollisionSettings {
  /// kTouch pairs may interpenetrate by up to this depth (m) and still count as touching.
  double contact_tolerance_m = 1e-3;
  /// kCheck pairs collide when their distance is below this (m); 0: any contact collides.
  double clearance_m = 0.0;
};

class CollisionModel {
 public:
  /// An empty model (no bodies).
  CollisionModel() = default;
  /// Validates and freezes the bodies and the base allowed list. Throws std::invalid_argument
  /// on an empty or duplicate body name, a shape with a non-positive or non-finite size, a
  /// non-finite shape pose, an allowed pair with an index out of range or a == b, or negative /
  /// non-finite settings; the message names the body, shape or pair and the value.
  CollisionModel(std::vector<CollisionBody> bodies, const std::vector<AllowedPair>& allowed,
                 CollisionSettings settings = {});

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  /// Total number of shapes over all bodies.
  int num_shapes() const { return num_shapes_; }
  const std::vector<CollisionBody>& bodies() const { return bodies_; }
  /// Body by index; throws std::out_of_range on a bad index.
  const CollisionBody& body(int index) const { return bodies_.at(static_cast<std::size_t>(index)); }
  const CollisionSettings& settings() const { return settings_; }

  std::optional<int> find_body(std::string_view name) const;
  /// As find_body, but throws std::invalid_argument naming the body and listing none found.
  int body_index(std::string_view name) const;

  /// Base rule of the pair (a, b), a != b (kIgnore for a == b). Throws std::out_of_range.
  PairRule rule(int body_a, int body_b) const;
  /// Every pair whose base rule is not kCheck, a < b, in increasing (a, b) order.
  std::vector<AllowedPair> allowed_pairs() const;

  /// Identity pose for every body (environment bodies, whose shapes are given in the world,
  /// keep it).
  std::vector<Pose> default_poses() const;

 private:
  std::vector<CollisionBody> bodies_;
  std::vector<PairRule> rules_;  // num_bodies x num_bodies, symmetric
  CollisionSettings settings_;
  int num_shapes_ = 0;
};

namespace detail {
struct CollisionWorkspaceImpl;
}  // namespace detail

/// Per-query state for one CollisionModel (FCL geometries, world AABBs, broadphase order).
/// Build one per thread; it is tied to the model it was built from (same bodies and shapes).
class CollisionWorkspace {
 public:
  explicit CollisionWorkspace(const CollisionModel& model);
  ~CollisionWorkspace();
  CollisionWorkspace(CollisionWorkspace&&) noexcept;
  CollisionWorkspace& operator=(CollisionWorkspace&&) noexcept;
  CollisionWorkspace(const CollisionWorkspace&) = delete;
  CollisionWorkspace& operator=(const CollisionWorkspace&) = delete;

  detail::CollisionWorkspaceImpl& impl() { return *impl_; }
  const detail::CollisionWorkspaceImpl& impl() const { return *impl_; }

 private:
  std::unique_ptr<detail::CollisionWorkspaceImpl> impl_;
};

/// Answer of in_collision(): the first offending pair found (not necessarily the deepest).
/// The names view the model's strings (valid while the model lives).
struct CollisionResult {
  bool colliding = false;
  int body_a = -1;
  int body_b = -1;
  std::string_view name_a;
  std::string_view name_b;
};

/// One offending pair of all_collisions().
struct CollidingPair {
  int body_a = -1;
  int body_b = -1;
  std::string name_a;
  std::string name_b;
  PairRule rule = PairRule::kCheck;   ///< effective rule (kCheck or kTouch)
  double signed_distance_m = 0.0;     ///< min over the bodies' shape pairs; < 0: penetration
};

/// Answer of min_distance().
struct DistanceResult {
  /// Smallest signed distance (m) over the kCheck pairs, negative when some pair penetrates;
  /// +inf when no kCheck pair exists or all are farther than the max_distance_m given.
  double distance_m = std::numeric_limits<double>::infinity();
  int body_a = -1;
  int body_b = -1;
  std::string_view name_a;
  std::string_view name_b;
  /// Nearest points on body_a and body_b (world frame); for a penetrating pair both are the
  /// position of the deepest contact.
  Eigen::Vector3d point_a_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b_world = Eigen::Vector3d::Zero();
};

// Every query throws std::invalid_argument when T_world_bodies.size() != model.num_bodies() or
// the workspace was built for another model (expected vs actual sizes in the message), or when
// an extra allowed pair's index is out of range.

/// Does anything collide, given the base rules plus `extra_allowed`? Stops at the first
/// offending pair. Thread-safe for distinct workspaces; allocation: see the file comment.
[[nodiscard]] CollisionResult in_collision(const CollisionModel& model, CollisionWorkspace& ws,
                                           const std::vector<Pose>& T_world_bodies,
                                           const std::vector<AllowedPair>& extra_allowed = {});

/// Every offending pair (same rules as in_collision), ordered by (body_a, body_b), a < b.
[[nodiscard]] std::vector<CollidingPair> all_collisions(
    const CollisionModel& model, CollisionWorkspace& ws, const std::vector<Pose>& T_world_bodies,
    const std::vector<AllowedPair>& extra_allowed = {});

/// Signed distance (m) between two bodies regardless of their rule: the minimum over their
/// shape pairs of the distance when separated, or minus the penetration depth estimate (see above)
/// when overlapping. +inf if either body has no shapes. Throws std::out_of_range on bad indices.
[[nodiscard]] double signed_distance(const CollisionModel& model, CollisionWorkspace& ws,
                                     int body_a, int body_b,
                                     const std::vector<Pose>& T_world_bodies);

/// Smallest signed distance over the pairs whose effective rule is kCheck, with the nearest
/// points. Pairs whose AABBs are farther apart than `max_distance_m` are skipped (pass a small
/// value to make the query cheap when only near pairs matter).
[[nodiscard]] DistanceResult min_distance(
    const CollisionModel& model, CollisionWorkspace& ws, const std::vector<Pose>& T_world_bodies,
    const std::vector<AllowedPair>& extra_allowed = {},
    double max_distance_m = std::numeric_limits<double>::infinity());

/// World AABB of a body from the last query's poses (min, max corners; zero if it has no
/// shapes). Mainly for tests and diagnostics.
[[nodiscard]] std::pair<Eigen::Vector3d, Eigen::Vector3d> body_aabb(const CollisionWorkspace& ws,
                                                                    int body);

}  // namespace holdfast
