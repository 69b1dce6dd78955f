#include "holdfast/plan/containment.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace holdfast {

// ---------------------------------------------------------------------------------------------
// NodeSet

NodeSet::NodeSet(int size) { reset_size(size); }

void NodeSet::reset_size(int size) {
  if (size < 0) throw std::invalid_argument("NodeSet: negative size " + std::to_string(size));
  size_ = size;
  words_.assign((static_cast<std::size_t>(size) + 63) / 64, 0);
}

void NodeSet::set_range(int lo, int hi) {
  if (lo < 0 || hi > size_ || lo > hi) {
    throw std::out_of_range("NodeSet::set_range: [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + ") outside [0, " + std::to_string(size_) + ")");
  }
  if (lo == hi) return;
  const std::size_t first = static_cast<std::size_t>(lo) >> 6;
  const std::size_t last = static_cast<std::size_t>(hi - 1) >> 6;
  const std::uint64_t head = ~std::uint64_t{0} << (lo & 63);
  const std::uint64_t tail = ~std::uint64_t{0} >> (63 - ((hi - 1) & 63));
  if (first == last) {
    words_[first] |= head & tail;
    return;
  }
  words_[first] |= head;
  for (std::size_t w = first + 1; w < last; ++w) words_[w] = ~std::uint64_t{0};
  words_[last] |= tail;
}

void NodeSet::clear() { std::fill(words_.begin(), words_.end(), 0); }

void NodeSet::fill() {
  std::fill(words_.begin(), words_.end(), ~std::uint64_t{0});
  const int tail = size_ & 63;
  if (tail != 0) words_.back() = (std::uint64_t{1} << tail) - 1;
}

namespace detail {

// Population counts: the hardware instruction where the CPU has it (x86-64 builds without
// -mpopcnt otherwise call a slow library routine), portable code elsewhere.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("popcnt"))) static int popcount_hw(const std::uint64_t* a,
                                                        const std::uint64_t* b, std::size_t n) {
  int total = 0;
  if (b == nullptr) {
    for (std::size_t i = 0; i < n; ++i) total += __builtin_popcountll(a[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i) total += __builtin_popcountll(a[i] & b[i]);
  }
  return total;
}
#endif

static int popcount_sw(const std::uint64_t* a, const std::uint64_t* b, std::size_t n) {
  int total = 0;
  if (b == nullptr) {
    for (std::size_t i = 0; i < n; ++i) total += __builtin_popcountll(a[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i) total += __builtin_popcountll(a[i] & b[i]);
  }
  return total;
}

/// Number of set bits of a (b == nullptr) or of a AND b, over n words.
static int popcount_words(const std::uint64_t* a, const std::uint64_t* b, std::size_t n) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool kHardware = __builtin_cpu_supports("popcnt");  // constant after first use
  if (kHardware) return popcount_hw(a, b, n);
#endif
  return popcount_sw(a, b, n);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("popcnt"))) static int nth_hw(const std::uint64_t* a, std::size_t n, int k) {
  for (std::size_t i = 0; i < n; ++i) {
    const int c = __builtin_popcountll(a[i]);
    if (k < c) {
      std::uint64_t bits = a[i];
      for (; k > 0; --k) bits &= bits - 1;
      return static_cast<int>(i * 64) + __builtin_ctzll(bits);
    }
    k -= c;
  }
  return -1;
}
#endif

static int nth_sw(const std::uint64_t* a, std::size_t n, int k) {
  for (std::size_t i = 0; i < n; ++i) {
    const int c = __builtin_popcountll(a[i]);
    if (k < c) {
      std::uint64_t bits = a[i];
      for (; k > 0; --k) bits &= bits - 1;
      return static_cast<int>(i * 64) + __builtin_ctzll(bits);
    }
    k -= c;
  }
  return -1;
}

static int nth_words(const std::uint64_t* a, std::size_t n, int k) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool kHardware = __builtin_cpu_supports("popcnt");
  if (kHardware) return nth_hw(a, n, k);
#endif
  return nth_sw(a, n, k);
}

}  // namespace detail

int NodeSet::nth(int k) const {
  if (k < 0) return -1;
  return detail::nth_words(words_.data(), words_.size(), k);
}

int NodeSet::count() const { return detail::popcount_words(words_.data(), nullptr, words_.size()); }

bool NodeSet::any() const {
  for (std::uint64_t w : words_) {
    if (w != 0) return true;
  }
  return false;
}

int NodeSet::first() const {
  for (std::size_t w = 0; w < words_.size(); ++w) {
    if (words_[w] != 0) return static_cast<int>(w * 64) + __builtin_ctzll(words_[w]);
  }
  return -1;
}

std::vector<int> NodeSet::indices() const {
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(count()));
  for_each([&out](int i) { out.push_back(i); });
  return out;
}

namespace {
void check_same_size(const NodeSet& a, const NodeSet& b, const char* what) {
  if (a.size() != b.size()) {
    throw std::invalid_argument(std::string("NodeSet::") + what + ": sizes differ, expected " +
                                std::to_string(a.size()) + ", got " + std::to_string(b.size()));
  }
}
}  // namespace

NodeSet& NodeSet::operator|=(const NodeSet& other) {
  check_same_size(*this, other, "operator|=");
  for (std::size_t w = 0; w < words_.size(); ++w) words_[w] |= other.words_[w];
  return *this;
}

void NodeSet::or_words(const NodeSet& other, std::size_t w_lo, std::size_t w_hi) {
  check_same_size(*this, other, "or_words");
  if (w_lo > w_hi || w_hi > words_.size())
    throw std::out_of_range("NodeSet::or_words: words [" + std::to_string(w_lo) + ", " +
                            std::to_string(w_hi) + ") outside [0, " +
                            std::to_string(words_.size()) + ")");
  for (std::size_t w = w_lo; w < w_hi; ++w) words_[w] |= other.words_[w];
}

NodeSet& NodeSet::operator&=(const NodeSet& other) {
  check_same_size(*this, other, "operator&=");
  for (std::size_t w = 0; w < words_.size(); ++w) words_[w] &= other.words_[w];
  return *this;
}

NodeSet& NodeSet::subtract(const NodeSet& other) {
  check_same_size(*this, other, "subtract");
  for (std::size_t w = 0; w < words_.size(); ++w) words_[w] &= ~other.words_[w];
  return *this;
}

bool NodeSet::operator==(const NodeSet& other) const {
  return size_ == other.size_ && words_ == other.words_;
}

void NodeSet::assign_and(const NodeSet& a, const NodeSet& b, const NodeSet& c) {
  check_same_size(*this, a, "assign_and");
  check_same_size(*this, b, "assign_and");
  check_same_size(*this, c, "assign_and");
  for (std::size_t w = 0; w < words_.size(); ++w) {
    words_[w] = a.words_[w] & b.words_[w] & c.words_[w];
  }
}

// ---------------------------------------------------------------------------------------------
// Geometry of regions

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace

bool polygon_contains(const std::vector<Eigen::Vector2d>& outer,
                      const std::vector<Eigen::Vector2d>& inner, double tolerance_m) {
  if (inner.empty()) return true;
  if (outer.empty()) return false;
  const std::size_t n = outer.size();
  if (n < 3) {
    const Eigen::Vector2d& a = outer.front();
    const Eigen::Vector2d& b = outer.back();
    for (const Eigen::Vector2d& v : inner) {
      if (!(distance_to_segment(v, a, b) <= tolerance_m)) return false;
    }
    return true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = outer[i];
    const Eigen::Vector2d edge = outer[(i + 1) % n] - p;
    const double len = edge.norm();
    if (len == 0.0) continue;  // repeated vertex: the neighbouring edges carry the constraint
    for (const Eigen::Vector2d& v : inner) {
      // Signed distance of v to the left of the edge (inside for a CCW polygon). A NaN fails.
      if (!(cross2(edge, v - p) >= -tolerance_m * len)) return false;
    }
  }
  return true;
}

bool is_convex_ccw(const std::vector<Eigen::Vector2d>& polygon) {
  const std::size_t n = polygon.size();
  for (const Eigen::Vector2d& v : polygon) {
    if (!v.allFinite()) return false;
  }
  if (n < 3) return true;
  double area2 = 0.0;
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area2 += cross2(polygon[i], polygon[(i + 1) % n]);
    scale = std::max(scale, polygon[i].cwiseAbs().maxCoeff());
  }
  if (!(area2 > 0.0)) return false;
  const double eps = 1e-12 * std::max(scale * scale, 1e-12);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e1 = polygon[(i + 1) % n] - polygon[i];
    const Eigen::Vector2d e2 = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    if (cross2(e1, e2) < -eps) return false;  // a right turn: reflex vertex or clockwise
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Def. 1 pieces

namespace {

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

// Patch, twist and pressure friction (issue 10): a region's friction points and twist bound
// refer to ITS centroid or pressure centre, so only an equal region carries the same wrench
// set: item 2 of Def. 1 then needs equal regions (ContainmentSettings::friction_model).
bool regions_must_be_equal(const ContainmentSettings& s) {
  return s.friction_model != FrictionModel::corners;
}

bool env_contact_covered(const EnvironmentContact& a, const EnvironmentContact& b,
                         const ContainmentSettings& s) {
  const bool equal_only = regions_must_be_equal(s);
  return a.object_face == b.object_face && near(a.mu, b.mu, s.value_tolerance) &&
         a.material == b.material &&
         polygon_contains(b.region_face_m, a.region_face_m, s.region_tolerance_m) &&
         (!equal_only || polygon_contains(a.region_face_m, b.region_face_m, s.region_tolerance_m));
}

bool robot_contact_equal(const RobotContact& a, const RobotContact& b,
                         const ContainmentSettings& s) {
  if (a.kind != b.kind || a.site != b.site || a.points_object.size() != b.points_object.size() ||
      !near(a.max_normal_force_N, b.max_normal_force_N, s.value_tolerance) ||
      !near(a.mu, b.mu, s.value_tolerance)) {
    return false;
  }
  for (std::size_t k = 0; k < a.points_object.size(); ++k) {
    const PointContact& p = a.points_object[k];
    const PointContact& q = b.points_object[k];
    if (!((p.position_m - q.position_m).cwiseAbs().maxCoeff() <= s.value_tolerance) ||
        !((p.normal - q.normal).cwiseAbs().maxCoeff() <= s.value_tolerance) ||
        p.limit_group != q.limit_group) {
      return false;
    }
  }
  return true;
}

bool same_gravity(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const ContainmentSettings& s) {
  // Chord length of unit vectors ~ the angle for small angles.
  return (a - b).norm() <= s.gravity_tolerance_rad;
}

// True when every contact of `a` is matched by some contact of `b` under `matches`.
template <class Contact, class Matches>
bool every_contact_matched(const std::vector<Contact>& a, const std::vector<Contact>& b,
                           Matches matches) {
  return std::all_of(a.begin(), a.end(), [&](const Contact& ca) {
    return std::any_of(b.begin(), b.end(), [&](const Contact& cb) { return matches(ca, cb); });
  });
}

bool env_profile_contained(const std::vector<EnvironmentContact>& a,
                           const std::vector<EnvironmentContact>& b,
                           const ContainmentSettings& s) {
  return every_contact_matched(a, b, [&](const EnvironmentContact& ca, const EnvironmentContact& cb) {
    return env_contact_covered(ca, cb, s);
  });
}

bool robot_profile_contained(const std::vector<RobotContact>& a,
                             const std::vector<RobotContact>& b, const ContainmentSettings& s) {
  return every_contact_matched(a, b, [&](const RobotContact& ca, const RobotContact& cb) {
    return robot_contact_equal(ca, cb, s);
  });
}

// In place: a[j] bit i <- a[i] bit j (bit 0 the least significant), by swapping ever smaller
// off-diagonal blocks (32 x 32, then 16 x 16, ... 1 x 1; Warren, Hacker's Delight, 7-3).
void transpose64(std::array<std::uint64_t, 64>& a) {
  std::uint64_t mask = 0x00000000FFFFFFFFull;
  for (int j = 32; j != 0; j >>= 1, mask ^= mask << j) {
    for (int k = 0; k < 64; k = ((k | j) + 1) & ~j) {
      std::uint64_t& low = a[static_cast<std::size_t>(k)];
      std::uint64_t& high = a[static_cast<std::size_t>(k | j)];
      const std::uint64_t t = ((low >> j) ^ high) & mask;
      low ^= t << j;
      high ^= t;
    }
  }
}

// Exact de-duplication of profiles: a 64-bit hash of a profile's contacts (independent of their
// order) picks the bucket, a field-by-field comparison decides (numbers bit for bit).
std::uint64_t bits_of(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h = (h ^ v) * 0xbf58476d1ce4e5b9ull;
  return h ^ (h >> 31);
}

std::uint64_t contact_hash(const EnvironmentContact& c) {
  std::uint64_t h = mix(static_cast<std::uint64_t>(c.object_face), bits_of(c.mu));
  h = mix(h, std::hash<std::string>{}(c.material));
  h = mix(h, c.region_face_m.size());
  for (const Eigen::Vector2d& v : c.region_face_m) h = mix(mix(h, bits_of(v.x())), bits_of(v.y()));
  return h;
}

std::uint64_t contact_hash(const RobotContact& c) {
  std::uint64_t h = mix(static_cast<std::uint64_t>(c.kind), static_cast<std::uint64_t>(c.site));
  h = mix(mix(h, bits_of(c.max_normal_force_N)), bits_of(c.mu));
  h = mix(h, c.points_object.size());
  for (const PointContact& p : c.points_object) {
    for (int i = 0; i < 3; ++i) h = mix(mix(h, bits_of(p.position_m[i])), bits_of(p.normal[i]));
    h = mix(h, static_cast<std::uint64_t>(p.limit_group));
  }
  return h;
}

bool same_contact(const EnvironmentContact& a, const EnvironmentContact& b) {
  if (a.object_face != b.object_face || bits_of(a.mu) != bits_of(b.mu) ||
      a.material != b.material || a.region_face_m.size() != b.region_face_m.size())
    return false;
  for (std::size_t i = 0; i < a.region_face_m.size(); ++i) {
    if (bits_of(a.region_face_m[i].x()) != bits_of(b.region_face_m[i].x()) ||
        bits_of(a.region_face_m[i].y()) != bits_of(b.region_face_m[i].y()))
      return false;
  }
  return true;
}

bool same_contact(const RobotContact& a, const RobotContact& b) {
  if (a.kind != b.kind || a.site != b.site ||
      bits_of(a.max_normal_force_N) != bits_of(b.max_normal_force_N) ||
      bits_of(a.mu) != bits_of(b.mu) || a.points_object.size() != b.points_object.size())
    return false;
  for (std::size_t i = 0; i < a.points_object.size(); ++i) {
    const PointContact& p = a.points_object[i];
    const PointContact& q = b.points_object[i];
    if (p.limit_group != q.limit_group) return false;
    for (int k = 0; k < 3; ++k) {
      if (bits_of(p.position_m[k]) != bits_of(q.position_m[k]) ||
          bits_of(p.normal[k]) != bits_of(q.normal[k]))
        return false;
    }
  }
  return true;
}

// The same contacts in any order: each of a's matched to an unused equal one of b's (a profile
// holds a handful).
template <class Contact>
bool same_contacts(const std::vector<Contact>& a, const std::vector<Contact>& b) {
  if (a.size() != b.size()) return false;
  std::vector<char> used_many;  // only for lists longer than the mask
  if (b.size() > 64) used_many.assign(b.size(), 0);
  std::uint64_t used = 0;
  auto is_used = [&](std::size_t k) {
    return b.size() > 64 ? used_many[k] != 0 : ((used >> k) & 1U) != 0;
  };
  for (const Contact& ca : a) {
    std::size_t k = 0;
    while (k < b.size() && (is_used(k) || !same_contact(ca, b[k]))) ++k;
    if (k == b.size()) return false;
    if (b.size() > 64) {
      used_many[k] = 1;
    } else {
      used |= std::uint64_t{1} << k;
    }
  }
  return true;
}

// Ids 0, 1, ... of distinct contact lists under a class prefix, in order of first appearance.
template <class Contact>
class ProfileIds {
 public:
  /// The id of an equal list seen before, else the next id (the list is kept by address).
  int id_of(int prefix, const std::vector<Contact>& contacts) {
    std::uint64_t sum = 0, xors = 0;  // independent of the contacts' order
    for (const Contact& c : contacts) {
      const std::uint64_t h = contact_hash(c);
      sum += h;
      xors ^= mix(h, 0x9e3779b97f4a7c15ull);
    }
    const std::uint64_t key =
        mix(mix(mix(static_cast<std::uint64_t>(prefix), contacts.size()), sum), xors);
    const int fresh = static_cast<int>(lists_.size());
    const auto [it, inserted] = newest_.try_emplace(key, fresh);
    int previous = -1;
    if (!inserted) {
      for (int id = it->second; id >= 0; id = previous_[static_cast<std::size_t>(id)]) {
        const auto& [p, list] = lists_[static_cast<std::size_t>(id)];
        if (p == prefix && same_contacts(*list, contacts)) return id;
      }
      previous = it->second;  // a hash collision: chain the new list in front
      it->second = fresh;
    }
    previous_.push_back(previous);
    lists_.emplace_back(prefix, &contacts);
    return fresh;
  }

 private:
  std::unordered_map<std::uint64_t, int> newest_;  // hash -> the newest id with it
  std::vector<int> previous_;                      // per id: the previous id with its hash, or -1
  std::vector<std::pair<int, const std::vector<Contact>*>> lists_;  // per id
};

int and_popcount(const NodeSet& a, const NodeSet& b) {
  return detail::popcount_words(a.words().data(), b.words().data(), a.words().size());
}

void validate_gravity(const ContactProfile& p, std::size_t index) {
  const double norm = p.gravity_dir_object.norm();
  if (!(std::abs(norm - 1.0) <= 1e-6)) {
    throw std::invalid_argument("containment: candidate " + std::to_string(index) +
                                ": gravity_dir_object has norm " + std::to_string(norm) +
                                ", expected a unit vector");
  }
}

void validate_regions(const ContactProfile& p, std::size_t index) {
  for (std::size_t j = 0; j < p.environment.size(); ++j) {
    if (!is_convex_ccw(p.environment[j].region_face_m)) {
      throw std::invalid_argument("containment: candidate " + std::to_string(index) +
                                  ": environment[" + std::to_string(j) +
                                  "].region_face_m is not a convex counter-clockwise polygon");
    }
  }
}

}  // namespace

bool is_contained(const ContactProfile& a, const ContactProfile& b,
                  const ContainmentSettings& settings) {
  return same_gravity(a.gravity_dir_object, b.gravity_dir_object, settings) &&
         env_profile_contained(a.environment, b.environment, settings) &&
         robot_profile_contained(a.robot, b.robot, settings);
}

// ---------------------------------------------------------------------------------------------
// ContainmentGraph

ContainmentGraph ContainmentGraph::build(const std::vector<Candidate>& candidates,
                                         const ContainmentSettings& settings) {
  std::vector<const ContactProfile*> profiles;
  profiles.reserve(candidates.size());
  for (const Candidate& c : candidates) profiles.push_back(&c.profile);
  return build_from(profiles, settings);
}

ContainmentGraph ContainmentGraph::build(const std::vector<ContactProfile>& profiles,
                                         const ContainmentSettings& settings) {
  std::vector<const ContactProfile*> pointers;
  pointers.reserve(profiles.size());
  for (const ContactProfile& p : profiles) pointers.push_back(&p);
  return build_from(pointers, settings);
}

namespace {
// Calls f(i) for every element i in [lo, hi) of `set` not in `covered`, highest first when
// `descending`, reading `covered` again after each call (f may add to it).
template <class F>
void for_each_uncovered(const NodeSet& set, const NodeSet& covered, int lo, int hi, bool descending,
                        F&& f) {
  if (lo >= hi) return;
  const std::vector<std::uint64_t>& sw = set.words();
  const std::vector<std::uint64_t>& cw = covered.words();
  const std::size_t first = static_cast<std::size_t>(lo) >> 6;
  const std::size_t last = static_cast<std::size_t>(hi - 1) >> 6;
  for (std::size_t k = first; k <= last; ++k) {
    const std::size_t w = descending ? first + last - k : k;
    std::uint64_t range = ~std::uint64_t{0};
    if (w == first) range &= ~std::uint64_t{0} << (lo & 63);
    if (w == last) range &= ~std::uint64_t{0} >> (63 - ((hi - 1) & 63));
    for (std::uint64_t bits = sw[w] & range & ~cw[w]; bits != 0; bits &= ~cw[w]) {
      const int bit = descending ? 63 - __builtin_clzll(bits) : __builtin_ctzll(bits);
      bits &= ~(std::uint64_t{1} << bit);
      f(static_cast<int>(w * 64) + bit);
    }
  }
}

// for_each_uncovered over [0, x) and (x, size), outward from x: the ranks before x first when
// `before_first` (a member's containers, nearest first), else those after (its contained ones).
template <class F>
void for_each_uncovered_outward(const NodeSet& set, const NodeSet& covered, int x,
                                bool before_first, F&& f) {
  if (before_first) for_each_uncovered(set, covered, 0, x, /*descending=*/true, f);
  for_each_uncovered(set, covered, x + 1, set.size(), /*descending=*/false, f);
  if (!before_first) for_each_uncovered(set, covered, 0, x, /*descending=*/true, f);
}
}  // namespace

ContainmentGraph ContainmentGraph::build_from(const std::vector<const ContactProfile*>& profiles,
                                              const ContainmentSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  ContainmentGraph g;
  const int n = static_cast<int>(profiles.size());
  g.size_ = n;
  g.class_of_.resize(profiles.size());
  g.env_of_.resize(profiles.size());
  g.robot_of_.resize(profiles.size());

  // 1. Orientation classes (gravity direction in the object frame), by representative.
  std::vector<Eigen::Vector3d> class_rep;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    validate_gravity(*profiles[i], i);
    const Eigen::Vector3d& gdir = profiles[i]->gravity_dir_object;
    int cls = -1;
    for (std::size_t c = 0; c < class_rep.size(); ++c) {
      if (same_gravity(gdir, class_rep[c], settings)) {
        cls = static_cast<int>(c);
        break;
      }
    }
    if (cls < 0) {
      cls = static_cast<int>(class_rep.size());
      class_rep.push_back(gdir);
    }
    g.class_of_[i] = cls;
  }

  // 2. Distinct environmental profiles per class and distinct robot profiles (exact values).
  ProfileIds<EnvironmentContact> env_ids;
  ProfileIds<RobotContact> robot_ids;
  std::vector<int> env_class;               // class of each env profile
  std::vector<const ContactProfile*> env_rep, robot_rep;
  std::vector<std::vector<int>> env_nodes, robot_nodes;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const ContactProfile& p = *profiles[i];
    const int env_id = env_ids.id_of(g.class_of_[i], p.environment);
    if (env_id == static_cast<int>(env_rep.size())) {
      validate_regions(p, i);  // once per distinct environmental profile
      env_rep.push_back(&p);
      env_class.push_back(g.class_of_[i]);
      env_nodes.emplace_back();
    }
    g.env_of_[i] = env_id;
    env_nodes[static_cast<std::size_t>(env_id)].push_back(static_cast<int>(i));

    const int robot_id = robot_ids.id_of(0, p.robot);
    if (robot_id == static_cast<int>(robot_rep.size())) {
      robot_rep.push_back(&p);
      robot_nodes.emplace_back();
    }
    g.robot_of_[i] = robot_id;
    robot_nodes[static_cast<std::size_t>(robot_id)].push_back(static_cast<int>(i));
  }
  const std::size_t n_env = env_rep.size();
  const std::size_t n_rob = robot_rep.size();
  g.env_up_.assign(n_env, NodeSet(n));
  g.env_down_.assign(n_env, NodeSet(n));
  g.robot_up_.assign(n_rob, NodeSet(n));
  g.robot_down_.assign(n_rob, NodeSet(n));

  // 3. Pairwise env-profile containment inside each class (Def. 1 item 2), on per-profile data
  // computed once. Necessary conditions first, valid for any number of contacts:
  //  - every vertex of a lies within tol of some region of b (polygon_contains), so the box of
  //    all of a's vertices lies inside the box of all of b's vertices grown by tol;
  //  - every (object face, material) of a is one of b's (bitmask subset, bit = a hash mod 64).
  // Pairs that pass them (found without a quadratic scan, below) go to the exact test, per
  // contact: same face/material/mu, contact box inside, then the half-planes of b's edges
  // precomputed (the same arithmetic as polygon_contains, a few multiply-adds per vertex).
  std::vector<std::vector<std::size_t>> class_envs(class_rep.size());
  for (std::size_t e = 0; e < n_env; ++e) {
    class_envs[static_cast<std::size_t>(env_class[e])].push_back(e);
  }
  const double tol = settings.region_tolerance_m;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Box2 {
    double lo_x = kInf, lo_y = kInf, hi_x = -kInf, hi_y = -kInf;
    void add(const Eigen::Vector2d& v) {
      lo_x = std::min(lo_x, v.x());
      lo_y = std::min(lo_y, v.y());
      hi_x = std::max(hi_x, v.x());
      hi_y = std::max(hi_y, v.y());
    }
    // True when `inner` lies inside this box grown by t (empty inner: true).
    bool holds(const Box2& inner, double t) const {
      return !(inner.lo_x < lo_x - t || inner.lo_y < lo_y - t || inner.hi_x > hi_x + t ||
               inner.hi_y > hi_y + t);
    }
  };
  struct HalfPlane {
    double px, py, ex, ey, min_cross;  // inside: ex*(vy-py) - ey*(vx-px) >= min_cross
  };
  // Flat copies (no pointer chasing in the pair loop): face, material id, mu, box, the region's
  // vertices in `verts` and, for >= 3 vertices, the half-planes of its edges in `planes`.
  struct PreparedContact {
    const EnvironmentContact* contact = nullptr;
    int face = -1;
    int material = -1;
    double mu = 0.0;
    Box2 box;
    std::size_t plane_begin = 0, plane_end = 0;
    std::size_t vert_begin = 0, vert_end = 0;
    bool polygon = false;  // >= 3 vertices: half-planes; otherwise polygon_contains
  };
  std::vector<HalfPlane> planes;
  std::vector<Eigen::Vector2d> verts;
  std::unordered_map<std::string, int> material_ids;
  std::vector<PreparedContact> prepared;
  std::vector<std::size_t> contact_begin(n_env + 1, 0);
  std::vector<Box2> env_box(n_env);
  std::vector<std::uint64_t> env_faces(n_env, 0);
  std::vector<char> env_single(n_env, 0);
  std::vector<char> env_rect(n_env, 0);  // single region equal to its axis-aligned box
  for (std::size_t e = 0; e < n_env; ++e) {
    contact_begin[e] = prepared.size();
    const auto& envs = env_rep[e]->environment;
    for (const EnvironmentContact& c : envs) {
      PreparedContact pc;
      pc.contact = &c;
      pc.face = c.object_face;
      pc.mu = c.mu;
      pc.material =
          material_ids.emplace(c.material, static_cast<int>(material_ids.size())).first->second;
      pc.vert_begin = verts.size();
      verts.insert(verts.end(), c.region_face_m.begin(), c.region_face_m.end());
      pc.vert_end = verts.size();
      for (const Eigen::Vector2d& v : c.region_face_m) pc.box.add(v);
      const std::size_t nv = c.region_face_m.size();
      pc.polygon = nv >= 3;
      pc.plane_begin = planes.size();
      if (pc.polygon) {
        for (std::size_t i = 0; i < nv; ++i) {
          const Eigen::Vector2d& p = c.region_face_m[i];
          const Eigen::Vector2d edge = c.region_face_m[(i + 1) % nv] - p;
          const double len = edge.norm();
          if (len == 0.0) continue;  // as polygon_contains: repeated vertex
          planes.push_back(HalfPlane{p.x(), p.y(), edge.x(), edge.y(), -tol * len});
        }
      }
      pc.plane_end = planes.size();
      env_box[e].lo_x = std::min(env_box[e].lo_x, pc.box.lo_x);
      env_box[e].lo_y = std::min(env_box[e].lo_y, pc.box.lo_y);
      env_box[e].hi_x = std::max(env_box[e].hi_x, pc.box.hi_x);
      env_box[e].hi_y = std::max(env_box[e].hi_y, pc.box.hi_y);
      const std::size_t bit =
          (std::hash<std::string>{}(c.material) * 31U + static_cast<std::size_t>(c.object_face)) &
          63U;
      env_faces[e] |= std::uint64_t{1} << bit;
      prepared.push_back(pc);
    }
    if (envs.size() == 1 && !envs[0].region_face_m.empty()) {
      env_single[e] = 1;
      const auto& poly = envs[0].region_face_m;
      const Box2& b = env_box[e];
      if (poly.size() == 4) {
        bool corners = true;
        for (const Eigen::Vector2d& v : poly) {
          corners = corners && (v.x() == b.lo_x || v.x() == b.hi_x) &&
                    (v.y() == b.lo_y || v.y() == b.hi_y);
        }
        // Four corners of the box, all distinct, in convex order (validated CCW before).
        corners = corners && b.lo_x < b.hi_x && b.lo_y < b.hi_y;
        env_rect[e] = corners ? 1 : 0;
      }
    }
  }
  contact_begin[n_env] = prepared.size();
  // Per profile and object face: the box of the regions on that face (a's contacts on face f
  // lie inside b's contacts on face f, hence inside b's box for f: a sharper necessary
  // condition than the whole-profile box when profiles have several contacts).
  struct FaceBox {
    int face;
    Box2 box;
  };
  std::vector<FaceBox> face_boxes;
  std::vector<std::size_t> face_begin(n_env + 1, 0);
  for (std::size_t e = 0; e < n_env; ++e) {
    face_begin[e] = face_boxes.size();
    for (std::size_t k = contact_begin[e]; k < contact_begin[e + 1]; ++k) {
      const int face = prepared[k].contact->object_face;
      FaceBox* slot = nullptr;
      for (std::size_t j = face_begin[e]; j < face_boxes.size(); ++j) {
        if (face_boxes[j].face == face) slot = &face_boxes[j];
      }
      if (slot == nullptr) {
        face_boxes.push_back(FaceBox{face, Box2{}});
        slot = &face_boxes.back();
      }
      const Box2& c = prepared[k].box;
      slot->box.lo_x = std::min(slot->box.lo_x, c.lo_x);
      slot->box.lo_y = std::min(slot->box.lo_y, c.lo_y);
      slot->box.hi_x = std::max(slot->box.hi_x, c.hi_x);
      slot->box.hi_y = std::max(slot->box.hi_y, c.hi_y);
    }
  }
  face_begin[n_env] = face_boxes.size();
  // Every face box of a inside b's box of the same face (false when b lacks the face).
  auto face_boxes_fit = [&](std::size_t ia, std::size_t ib) {
    for (std::size_t ja = face_begin[ia]; ja < face_begin[ia + 1]; ++ja) {
      bool fits = false;
      for (std::size_t jb = face_begin[ib]; jb < face_begin[ib + 1]; ++jb) {
        if (face_boxes[jb].face == face_boxes[ja].face) {
          fits = face_boxes[jb].box.holds(face_boxes[ja].box, tol);
          break;
        }
      }
      if (!fits) return false;
    }
    return true;
  };
  // region of ca inside region of cb (polygon_contains(cb, ca, tol), same result).
  auto region_inside = [&](const PreparedContact& ca, const PreparedContact& cb) {
    if (ca.vert_begin == ca.vert_end) return true;
    if (!cb.box.holds(ca.box, tol)) return false;  // necessary: inner vertices near outer's box
    if (!cb.polygon) {
      return polygon_contains(cb.contact->region_face_m, ca.contact->region_face_m, tol);
    }
    for (std::size_t k = cb.plane_begin; k < cb.plane_end; ++k) {
      const HalfPlane& h = planes[k];
      for (std::size_t i = ca.vert_begin; i < ca.vert_end; ++i) {
        const Eigen::Vector2d& v = verts[i];
        if (!(h.ex * (v.y() - h.py) - h.ey * (v.x() - h.px) >= h.min_cross)) return false;
      }
    }
    return true;
  };
  const bool equal_regions = regions_must_be_equal(settings);
  auto region_covered = [&](const PreparedContact& ca, const PreparedContact& cb) {
    return region_inside(ca, cb) && (!equal_regions || region_inside(cb, ca));
  };
  // env_profile_contained(a, b) on the prepared data.
  auto env_contained = [&](std::size_t ia, std::size_t ib) {
    for (std::size_t ka = contact_begin[ia]; ka < contact_begin[ia + 1]; ++ka) {
      const PreparedContact& ca = prepared[ka];
      bool covered = false;
      for (std::size_t kb = contact_begin[ib]; kb < contact_begin[ib + 1] && !covered; ++kb) {
        const PreparedContact& cb = prepared[kb];
        covered = ca.face == cb.face && ca.material == cb.material &&
                  near(ca.mu, cb.mu, settings.value_tolerance) && region_covered(ca, cb);
      }
      if (!covered) return false;
    }
    return true;
  };
  // Node lists as runs of consecutive indices: candidates sharing a profile tend to be adjacent.
  auto runs_of = [](const std::vector<int>& nodes) {
    std::vector<std::pair<int, int>> runs;
    for (int node : nodes) {
      if (!runs.empty() && runs.back().second == node) {
        ++runs.back().second;
      } else {
        runs.emplace_back(node, node + 1);
      }
    }
    return runs;
  };
  std::vector<std::vector<std::pair<int, int>>> env_runs(n_env);
  // Per env profile, the words [first, second) its candidates lie in (runs ascending, never
  // empty); out_words: the same for its finished containment sets (spread, below).
  std::vector<std::pair<std::size_t, std::size_t>> env_words(n_env), out_words(n_env);
  for (std::size_t e = 0; e < n_env; ++e) {
    env_runs[e] = runs_of(env_nodes[e]);
    env_words[e] = {static_cast<std::size_t>(env_runs[e].front().first) / 64,
                    static_cast<std::size_t>(env_runs[e].back().second - 1) / 64 + 1};
  }
  // Extents along the diagonals (1,1) and (1,-1) of all of a profile's vertices: a vertex within
  // tol of b projects within sqrt(2) tol of b's extent (an 8-sided hull instead of the box).
  // Slack 2 tol + 1e-12 m covers that and the rounding of x +- y.
  const double diag_slack = 2.0 * tol + 1e-12;
  // Per profile, 8 extents: box lo x, lo y, diagonal lo (x+y), lo (x-y), then the his. a ⊆ b
  // needs every lo of b <= a's lo + slack and every hi of b >= a's hi - slack.
  constexpr int kKeys = 8;
  std::vector<std::array<double, kKeys>> extents(n_env);
  for (std::size_t e = 0; e < n_env; ++e) {
    double lo_p = kInf, hi_p = -kInf, lo_m = kInf, hi_m = -kInf;
    for (std::size_t k = contact_begin[e]; k < contact_begin[e + 1]; ++k) {
      for (std::size_t i = prepared[k].vert_begin; i < prepared[k].vert_end; ++i) {
        const double sp = verts[i].x() + verts[i].y(), sm = verts[i].x() - verts[i].y();
        lo_p = std::min(lo_p, sp);
        hi_p = std::max(hi_p, sp);
        lo_m = std::min(lo_m, sm);
        hi_m = std::max(hi_m, sm);
      }
    }
    const Box2& b = env_box[e];
    extents[e] = {b.lo_x, b.lo_y, lo_p, lo_m, b.hi_x, b.hi_y, hi_p, hi_m};
  }
  const std::array<double, kKeys> slack = {tol, tol, diag_slack, diag_slack,
                                           tol, tol, diag_slack, diag_slack};
  // The remaining necessary condition, then the exact test: a ⊆ b. Its callers pass only pairs
  // whose extents and (face, material) masks allow it (with_faces below).
  auto env_pair_contained = [&](std::size_t ia, std::size_t ib) {
    const bool several =
        face_begin[ia + 1] - face_begin[ia] > 1 || face_begin[ib + 1] - face_begin[ib] > 1;
    if (several && !face_boxes_fit(ia, ib)) return false;
    ++g.stats_.environment_pair_tests;
    if (env_single[ia] && env_rect[ib] && !equal_regions) {
      // b's region is its box and a's box lies inside it (the extents): a ⊆ b, given the same
      // face and material; the polygon test would say the same.
      const PreparedContact& ca = prepared[contact_begin[ia]];
      const PreparedContact& cb = prepared[contact_begin[ib]];
      return ca.face == cb.face && ca.material == cb.material &&
             near(ca.mu, cb.mu, settings.value_tolerance);
    }
    return env_contained(ia, ib);
  };

  // The relation inside each orientation class, without a quadratic scan and with few exact
  // tests, closed by transitivity (a ⊆ b ⊆ c => a ⊆ c: region inclusion and contact equality are
  // transitive, Def. 1):
  //  - Candidate containers of a: per extent, the members sorted by it give them as a prefix
  //    (lo) or a suffix (hi) of that order; each prefix is a bitset over the class's members
  //    (stored every 64 ranks, the rest added bit by bit) and the candidates are the AND of the
  //    eight.
  //  - Members are taken by decreasing box size, so a container b with a larger box is done
  //    before a: once b ⊇ a is tested, a takes b's containers untested. Only done members pass
  //    their sets on, so ties in size and the order of trial do not change the result (up to
  //    chains of inclusions each within region_tolerance_m of a boundary, which count). A's
  //    candidates are tried nearest (smallest box) first, whose containers then come free:
  //    48,000 exact tests instead of 165,000 on rectangle_cut at 20,000 candidates.
  //  - The contained ones are the transpose (64 x 64 tiles, transpose64), and both relations
  //    are spread to the candidates of each profile (env_runs) by the same closure, each OR
  //    only over the words the finished set occupies.
  // Transient memory: two bitsets of m x m bits for a class of m profiles.
  std::vector<NodeSet> prefix_block;
  std::vector<std::vector<double>> key_sorted(kKeys);
  std::vector<std::vector<int>> member_at(kKeys);
  std::vector<NodeSet> up, down;  // per member (local index), the members containing / contained
  NodeSet candidates, scratch, covered;
  std::vector<NodeSet> with_faces;
  for (const std::vector<std::size_t>& unordered : class_envs) {
    const int m = static_cast<int>(unordered.size());
    if (m == 0) continue;
    const auto um = static_cast<std::size_t>(m);
    // Local index = rank by decreasing box size, ties by id: area, then half perimeter (segments
    // and points have no area), profiles without vertices last. A container's box is never
    // smaller, so a member's containers rank before it and the nearest of them rank last
    // among those.
    auto size_of = [&](std::size_t e) {
      const Box2& b = env_box[e];
      const double w = b.hi_x - b.lo_x, h = b.hi_y - b.lo_y;
      return b.lo_x <= b.hi_x ? std::pair<double, double>{w * h, w + h}
                              : std::pair<double, double>{-1.0, -1.0};
    };
    std::vector<std::size_t> members = unordered;
    std::stable_sort(members.begin(), members.end(),
                     [&](std::size_t x, std::size_t y) { return size_of(x) > size_of(y); });
    const int blocks = m / 64 + 1;
    prefix_block.assign(static_cast<std::size_t>(kKeys * blocks), NodeSet(m));
    for (int j = 0; j < kKeys; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      std::vector<int>& at = member_at[uj];
      at.resize(um);
      for (int i = 0; i < m; ++i) at[static_cast<std::size_t>(i)] = i;
      std::sort(at.begin(), at.end(), [&](int x, int y) {
        const double kx = extents[members[static_cast<std::size_t>(x)]][uj];
        const double ky = extents[members[static_cast<std::size_t>(y)]][uj];
        return kx < ky || (kx == ky && x < y);
      });
      std::vector<double>& ks = key_sorted[uj];
      ks.resize(um);
      NodeSet running(m);
      for (int r = 0; r < m; ++r) {
        if (r % 64 == 0) prefix_block[static_cast<std::size_t>(j * blocks + r / 64)] = running;
        const int member = at[static_cast<std::size_t>(r)];
        ks[static_cast<std::size_t>(r)] = extents[members[static_cast<std::size_t>(member)]][uj];
        running.set(member);
      }
      if (m % 64 == 0) prefix_block[static_cast<std::size_t>(j * blocks + m / 64)] = running;
    }
    // out &= the members whose extent j is <= v (j a lo) or >= v (j a hi).
    auto restrict_to = [&](int j, double v, NodeSet& out) {
      const auto uj = static_cast<std::size_t>(j);
      const std::vector<double>& ks = key_sorted[uj];
      const bool lo = j < kKeys / 2;
      const int r = static_cast<int>(
          (lo ? std::upper_bound(ks.begin(), ks.end(), v) : std::lower_bound(ks.begin(), ks.end(), v)) -
          ks.begin());
      scratch = prefix_block[static_cast<std::size_t>(j * blocks + r / 64)];
      for (int k = r - r % 64; k < r; ++k) scratch.set(member_at[uj][static_cast<std::size_t>(k)]);
      if (lo) {
        out &= scratch;  // rank < r: extent <= v
      } else {
        out.subtract(scratch);  // rank >= r: extent >= v
      }
    };
    // Per distinct (face, material) bitmask of the class, the members whose mask holds it: a's
    // faces are among b's for a ⊆ b (the stool at 20,000 candidates: 900,000 pairs inside the
    // extents failed on faces alone).
    std::vector<std::uint64_t> masks;
    std::vector<int> mask_of(um);
    for (std::size_t x = 0; x < um; ++x) {
      const std::uint64_t mask = env_faces[members[x]];
      const auto it = std::find(masks.begin(), masks.end(), mask);
      mask_of[x] = static_cast<int>(it - masks.begin());
      if (it == masks.end()) masks.push_back(mask);
    }
    with_faces.assign(masks.size(), NodeSet(m));
    for (std::size_t k = 0; k < masks.size(); ++k) {
      for (std::size_t y = 0; y < um; ++y) {
        if ((masks[k] & ~env_faces[members[y]]) == 0) with_faces[k].set(static_cast<int>(y));
      }
    }
    up.assign(um, NodeSet(m));
    candidates.reset_size(m);
    for (int x = 0; x < m; ++x) {
      const std::size_t ex = members[static_cast<std::size_t>(x)];
      const std::array<double, kKeys>& X = extents[ex];
      candidates = with_faces[static_cast<std::size_t>(mask_of[static_cast<std::size_t>(x)])];
      for (int j = 0; j < kKeys; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        restrict_to(j, j < kKeys / 2 ? X[uj] + slack[uj] : X[uj] - slack[uj], candidates);
      }
      NodeSet& own = up[static_cast<std::size_t>(x)];
      own.set(x);
      // The members done before x, nearest (smallest box) first: a container passes on its
      // containers untested. Then those not done (boxes of x's size), one by one.
      const auto take = [&](int y) {
        if (!env_pair_contained(ex, members[static_cast<std::size_t>(y)])) return;
        if (y < x) {
          own |= up[static_cast<std::size_t>(y)];
        } else {
          own.set(y);
        }
      };
      for_each_uncovered_outward(candidates, own, x, /*before_first=*/true, take);
    }
    // down = the transpose of up, one 64 x 64 tile of bits at a time (transpose64; bit by bit
    // it took 6 ms on rectangle_cut at 20,000 candidates, 5.2 M related pairs).
    down.assign(um, NodeSet(m));
    std::array<std::uint64_t, 64> tile{};
    for (int rb = 0; rb < m; rb += 64) {
      for (int cb = 0; cb < m; cb += 64) {
        bool any = false;
        for (int i = 0; i < 64; ++i) {
          tile[static_cast<std::size_t>(i)] =
              rb + i < m ? up[static_cast<std::size_t>(rb + i)].words()[static_cast<std::size_t>(cb / 64)] : 0;
          any = any || tile[static_cast<std::size_t>(i)] != 0;
        }
        if (!any) continue;
        transpose64(tile);
        for (int j = 0; j < 64 && cb + j < m; ++j) {
          if (tile[static_cast<std::size_t>(j)] != 0)
            down[static_cast<std::size_t>(cb + j)].or_word(static_cast<std::size_t>(rb / 64),
                                                           tile[static_cast<std::size_t>(j)]);
        }
      }
    }
    // Spread to the candidates: env_up_[a] holds every candidate of every profile containing a.
    // By closure, nearest first: a profile's set is its own candidates, then for each member of
    // its relation not covered yet, that member's finished candidate set (covering that
    // member's relation too) or, not finished yet (a tie in size), the member's own candidates.
    // Containers finish by rank, contained ones in reverse. The same sets as pair by pair, with
    // a few bitset ORs per profile instead of one run per related pair.
    // Each finished set's elements lie in its words [first, second): the ORs skip the rest.
    auto spread = [&](const std::vector<NodeSet>& local, std::vector<NodeSet>& out, bool up_side) {
      for (int k = 0; k < m; ++k) {
        const int x = up_side ? k : m - 1 - k;
        NodeSet& target = out[members[static_cast<std::size_t>(x)]];
        std::pair<std::size_t, std::size_t>& span = out_words[members[static_cast<std::size_t>(x)]];
        span = env_words[members[static_cast<std::size_t>(x)]];
        const auto widen = [&span](const std::pair<std::size_t, std::size_t>& words) {
          span.first = std::min(span.first, words.first);
          span.second = std::max(span.second, words.second);
        };
        const auto own_candidates = [&](int y) {
          const std::size_t e = members[static_cast<std::size_t>(y)];
          for (const auto& [lo, hi] : env_runs[e]) target.set_range(lo, hi);
          widen(env_words[e]);
        };
        const auto take = [&](int y) {
          if (up_side ? y < x : y > x) {
            const std::size_t e = members[static_cast<std::size_t>(y)];
            target.or_words(out[e], out_words[e].first, out_words[e].second);
            widen(out_words[e]);
            covered |= local[static_cast<std::size_t>(y)];
          } else {
            own_candidates(y);
            covered.set(y);
          }
        };
        own_candidates(x);
        covered.clear();
        covered.set(x);
        for_each_uncovered_outward(local[static_cast<std::size_t>(x)], covered, x, up_side, take);
      }
    };
    covered.reset_size(m);
    spread(up, g.env_up_, true);
    spread(down, g.env_down_, false);
  }

  // 4. Pairwise robot-profile containment (few distinct sets).
  for (std::size_t ra = 0; ra < n_rob; ++ra) {
    for (std::size_t rb = 0; rb < n_rob; ++rb) {
      bool contained = ra == rb;
      if (!contained) {
        ++g.stats_.robot_pair_tests;
        contained = robot_profile_contained(robot_rep[ra]->robot, robot_rep[rb]->robot, settings);
      }
      if (!contained) continue;
      for (int node : robot_nodes[rb]) g.robot_up_[ra].set(node);
      for (int node : robot_nodes[ra]) g.robot_down_[rb].set(node);
    }
  }

  g.stats_.orientation_classes = static_cast<int>(class_rep.size());
  g.stats_.environment_profiles = static_cast<int>(n_env);
  g.stats_.robot_profiles = static_cast<int>(n_rob);
  g.stats_.build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

namespace {
void check_node(int i, int n, const char* what) {
  if (i < 0 || i >= n) {
    throw std::out_of_range(std::string("ContainmentGraph::") + what + ": node " +
                            std::to_string(i) + " outside [0, " + std::to_string(n) + ")");
  }
}
}  // namespace

bool ContainmentGraph::contains(int b, int a) const {
  check_node(a, size_, "contains");
  check_node(b, size_, "contains");
  const std::size_t ua = static_cast<std::size_t>(a);
  return env_up_[static_cast<std::size_t>(env_of_[ua])].test(b) &&
         robot_up_[static_cast<std::size_t>(robot_of_[ua])].test(b);
}

void ContainmentGraph::containers_of(int a, NodeSet& out) const {
  check_node(a, size_, "containers_of");
  if (out.size() != size_) out.reset_size(size_);
  const std::size_t ua = static_cast<std::size_t>(a);
  const NodeSet& e = env_up_[static_cast<std::size_t>(env_of_[ua])];
  const NodeSet& r = robot_up_[static_cast<std::size_t>(robot_of_[ua])];
  out.assign_and(e, r, r);
}

void ContainmentGraph::contained_in(int b, NodeSet& out) const {
  check_node(b, size_, "contained_in");
  if (out.size() != size_) out.reset_size(size_);
  const std::size_t ub = static_cast<std::size_t>(b);
  const NodeSet& e = env_down_[static_cast<std::size_t>(env_of_[ub])];
  const NodeSet& r = robot_down_[static_cast<std::size_t>(robot_of_[ub])];
  out.assign_and(e, r, r);
}

void ContainmentGraph::containers_of(int a, const NodeSet& mask, NodeSet& out) const {
  check_node(a, size_, "containers_of");
  const std::size_t ua = static_cast<std::size_t>(a);
  out.assign_and(env_up_[static_cast<std::size_t>(env_of_[ua])],
                 robot_up_[static_cast<std::size_t>(robot_of_[ua])], mask);
}

void ContainmentGraph::contained_in(int b, const NodeSet& mask, NodeSet& out) const {
  check_node(b, size_, "contained_in");
  const std::size_t ub = static_cast<std::size_t>(b);
  out.assign_and(env_down_[static_cast<std::size_t>(env_of_[ub])],
                 robot_down_[static_cast<std::size_t>(robot_of_[ub])], mask);
}

int ContainmentGraph::container_count(int a) const {
  check_node(a, size_, "container_count");
  const std::size_t ua = static_cast<std::size_t>(a);
  return and_popcount(env_up_[static_cast<std::size_t>(env_of_[ua])],
                      robot_up_[static_cast<std::size_t>(robot_of_[ua])]) -
         1;
}

int ContainmentGraph::contained_count(int b) const {
  check_node(b, size_, "contained_count");
  const std::size_t ub = static_cast<std::size_t>(b);
  return and_popcount(env_down_[static_cast<std::size_t>(env_of_[ub])],
                      robot_down_[static_cast<std::size_t>(robot_of_[ub])]) -
         1;
}

std::int64_t ContainmentGraph::count_relations() const {
  std::int64_t total = 0;
  for (int a = 0; a < size_; ++a) total += container_count(a);
  return total;
}

std::vector<int> ContainmentGraph::containers(int a) const {
  NodeSet set;
  containers_of(a, set);
  set.reset(a);
  return set.indices();
}

std::vector<int> ContainmentGraph::contained(int b) const {
  NodeSet set;
  contained_in(b, set);
  set.reset(b);
  return set.indices();
}

}  // namespace holdfast
