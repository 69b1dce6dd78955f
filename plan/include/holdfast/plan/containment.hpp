#pragma once
// The containment relation over candidate configurations (paper Def. 1, Sec. IV-C-1/2) and the
// containment graph used by Alg. 3.
//
// q_a ⊆ q_b ("q_b contains q_a") iff
//   1. the object has the same orientation with respect to gravity: gravity_dir_object equal
//      within ContainmentSettings::gravity_tolerance_rad;
//   2. every environmental contact of a is covered by ONE contact of b with the same object face,
//      the same material and mu, and region_a ⊆ region_b (convex polygon inclusion);
//   3. every robot contact of a is present in b: same kind, site, points, normal-force limit, mu
//      (the arm holding it is not compared: the wrenches are the same).
// Sound by construction (design.md "Containment"): a's region vertices are convex combinations of
// b's, every point carries the same cone (same face normal, same mu), so any force distribution
// for a maps to one for b with the same resultant; robot contacts are literally shared. Hence
// stable(q_a) => stable(q_b) for every operation. The support face index is not compared: with
// the same object face and the same orientation w.r.t. gravity, the support's normal in the
// object frame is minus the object face's normal for both, and material/mu carry the rest.
//
// Storage (fast to build as |Q_s| grows): candidates are grouped into orientation classes; inside
// a class, distinct environmental profiles are related once (candidate pairs from bitsets of
// their extents, most pairs then by transitivity rather than by a test), distinct robot profiles
// (few, global) pairwise, and the graph keeps, per distinct profile, the bitset of candidates
// containing it and the bitset of candidates it contains. A candidate's containers ("predecessors" in the
// paper) are then env_up[e] AND robot_up[r], its contained ones ("successors") env_down[e] AND
// robot_down[r]: the full (transitively closed) relation without storing |Q_s|² pairs.
// Memory: (distinct env profiles + distinct robot profiles) x |Q_s| x 2 bits (while building,
// also 2 bits per pair of env profiles in one orientation class).
//
// A ContainmentGraph is immutable once built and safe to share between threads.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "holdfast/plan/candidate.hpp"

namespace holdfast {

/// A fixed-size set of node (candidate) indices as a bitset.
class NodeSet {
 public:
  NodeSet() = default;
  /// An empty set over indices [0, size).
  explicit NodeSet(int size);

  int size() const { return size_; }
  /// Resizes and empties.
  void reset_size(int size);
  bool test(int i) const { return (words_[static_cast<std::size_t>(i) >> 6] >> (i & 63)) & 1U; }
  void set(int i) { words_[static_cast<std::size_t>(i) >> 6] |= std::uint64_t{1} << (i & 63); }
  void reset(int i) { words_[static_cast<std::size_t>(i) >> 6] &= ~(std::uint64_t{1} << (i & 63)); }
  /// Adds 64 w + i for every set bit i of `bits` (the caller keeps indices below size()).
  void or_word(std::size_t w, std::uint64_t bits) { words_[w] |= bits; }
  /// Adds every index in [lo, hi).
  void set_range(int lo, int hi);
  void clear();      ///< no element
  void fill();       ///< every index in [0, size)
  int count() const;
  bool any() const;
  /// Smallest element, or -1 when empty.
  int first() const;
  /// The k-th smallest element (k = 0 is the smallest), or -1 when k < 0 or k >= count().
  int nth(int k) const;
  /// Sorted list of the elements.
  std::vector<int> indices() const;

  NodeSet& operator|=(const NodeSet& other);
  /// this |= other on the words [w_lo, w_hi) only (the elements 64 w_lo .. 64 w_hi - 1), for
  /// callers that know where other's elements lie. Same size; w_lo <= w_hi <= words().size().
  void or_words(const NodeSet& other, std::size_t w_lo, std::size_t w_hi);
  NodeSet& operator&=(const NodeSet& other);
  /// Removes every element of `other`.
  NodeSet& subtract(const NodeSet& other);
  bool operator==(const NodeSet& other) const;
  bool operator!=(const NodeSet& other) const { return !(*this == other); }

  /// this = a AND b AND c (all of this set's size). No allocation.
  void assign_and(const NodeSet& a, const NodeSet& b, const NodeSet& c);

  /// Calls f(i) for every element in increasing order.
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t w = 0; w < words_.size(); ++w) {
      std::uint64_t bits = words_[w];
      while (bits != 0) {
        const int bit = __builtin_ctzll(bits);
        f(static_cast<int>(w * 64) + bit);
        bits &= bits - 1;
      }
    }
  }

  const std::vector<std::uint64_t>& words() const { return words_; }

 private:
  int size_ = 0;
  std::vector<std::uint64_t> words_;
};

struct ContainmentSettings {
  /// Two gravity directions are the same orientation class when the angle between the candidate's
  /// and the class representative's is at most this (rad).
  double gravity_tolerance_rad = 1e-6;
  /// A vertex of region_a may lie at most this far outside region_b (m) and still count as inside
  /// (shared edges of nested regions). Anything farther out: not contained.
  double region_tolerance_m = 1e-9;
  /// Absolute tolerance for equal mu, equal force limits (N) and equal robot contact points (m,
  /// unit normals).
  double value_tolerance = 1e-12;
  /// The stability check's friction model (StabilitySettings::friction_model). Under `patch`,
  /// `twist` and `pressure` region subsets are NOT sound (a small region near a big one's
  /// corner twists about its own centre; the big region's friction points and twist bound
  /// refer to the big one's and cannot reproduce it), so item 2 requires region_a EQUAL to
  /// region_b (mutual inclusion within region_tolerance_m); robot contacts are equal already.
  /// Must be set equal to the stability settings' (issue 10); the same default.
  FrictionModel friction_model = FrictionModel::pressure;
};

/// Figures of one build.
struct ContainmentStats {
  int orientation_classes = 0;
  int environment_profiles = 0;  ///< distinct (class, environmental contacts)
  int robot_profiles = 0;        ///< distinct robot contact sets
  std::int64_t environment_pair_tests = 0;
  std::int64_t robot_pair_tests = 0;
  double build_s = 0.0;          ///< wall time of build()
};

/// True when the convex counter-clockwise polygon `outer` contains every vertex of `inner`, no
/// vertex lying more than tolerance_m outside. `outer` with 1 or 2 vertices is a point or a
/// segment (distance test). An empty `inner` is contained in anything; an empty `outer` contains
/// only an empty `inner`.
[[nodiscard]] bool polygon_contains(const std::vector<Eigen::Vector2d>& outer,
                                    const std::vector<Eigen::Vector2d>& inner, double tolerance_m);

/// True when `polygon` (>= 3 vertices) is convex and counter-clockwise (collinear vertices
/// allowed, positive area); polygons of 1 or 2 vertices are accepted as degenerate regions.
[[nodiscard]] bool is_convex_ccw(const std::vector<Eigen::Vector2d>& polygon);

/// Def. 1 for one pair, directly: true when q_a ⊆ q_b.
/// Precondition: regions convex CCW (is_convex_ccw), gravity directions unit.
[[nodiscard]] bool is_contained(const ContactProfile& a, const ContactProfile& b,
                                const ContainmentSettings& settings = {});

class ContainmentGraph {
 public:
  ContainmentGraph() = default;

  /// Builds the graph over `profiles` (node i = profiles[i]). Throws std::invalid_argument naming
  /// the candidate and contact for a region that is not a convex CCW polygon or a gravity
  /// direction that is not a unit vector.
  [[nodiscard]] static ContainmentGraph build(const std::vector<ContactProfile>& profiles,
                                              const ContainmentSettings& settings = {});
  [[nodiscard]] static ContainmentGraph build(const std::vector<Candidate>& candidates,
                                              const ContainmentSettings& settings = {});

  int size() const { return size_; }
  /// True when q_a ⊆ q_b (b contains a). Reflexive.
  [[nodiscard]] bool contains(int b, int a) const;
  /// out = every b with q_a ⊆ q_b, a itself included (the paper's predecessors of a, plus a).
  /// `out` is resized to size() if needed (allocates only then).
  void containers_of(int a, NodeSet& out) const;
  /// out = every c with q_c ⊆ q_b, b itself included (the paper's successors of b, plus b).
  void contained_in(int b, NodeSet& out) const;
  /// out = containers_of(a) AND mask, without a temporary. `out` must have size().
  void containers_of(int a, const NodeSet& mask, NodeSet& out) const;
  void contained_in(int b, const NodeSet& mask, NodeSet& out) const;
  /// Number of other nodes containing a / contained in b (O(size/64) each: a popcount).
  [[nodiscard]] int container_count(int a) const;
  [[nodiscard]] int contained_count(int b) const;
  /// Number of ordered pairs (a, b), a != b, with q_a ⊆ q_b (O(size^2/64)).
  [[nodiscard]] std::int64_t count_relations() const;
  /// Sorted lists (allocate; for tests and reports): the containers / contained ones, excluding
  /// the node itself.
  [[nodiscard]] std::vector<int> containers(int a) const;
  [[nodiscard]] std::vector<int> contained(int b) const;

  const ContainmentStats& stats() const { return stats_; }
  /// The orientation class / environmental profile / robot profile id of node i.
  int orientation_class(int i) const { return class_of_[static_cast<std::size_t>(i)]; }
  int environment_profile(int i) const { return env_of_[static_cast<std::size_t>(i)]; }
  int robot_profile(int i) const { return robot_of_[static_cast<std::size_t>(i)]; }

 private:
  static ContainmentGraph build_from(const std::vector<const ContactProfile*>& profiles,
                                     const ContainmentSettings& settings);

  int size_ = 0;
  std::vector<int> class_of_, env_of_, robot_of_;
  std::vector<NodeSet> env_up_, env_down_, robot_up_, robot_down_;
  ContainmentStats stats_;
};

}  // namespace holdfast
