#include "holdfast/plan/containment.hpp"

#include <algorithm>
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

bool env_contact_covered(const EnvironmentContact& a, const EnvironmentContact& b,
                         const ContainmentSettings& s) {
  // Patch friction (issue 10): a region's friction points scale toward ITS centroid, so only
  // an equal region carries the same wrench set (ContainmentSettings::friction_model).
  const bool equal_only = s.friction_model == FrictionModel::patch;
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

// Byte keys for exact de-duplication of profiles.
void append_bytes(std::string& key, const void* data, std::size_t size) {
  key.append(static_cast<const char*>(data), size);
}
template <class T>
void append_value(std::string& key, const T& value) {
  append_bytes(key, &value, sizeof(T));
}

void append_env_contact_key(std::string& key, const EnvironmentContact& c) {
  append_value(key, c.object_face);
  append_value(key, c.mu);
  append_value(key, c.material.size());
  key += c.material;
  append_value(key, c.region_face_m.size());
  for (const Eigen::Vector2d& v : c.region_face_m) {
    append_value(key, v.x());
    append_value(key, v.y());
  }
}

void append_robot_contact_key(std::string& key, const RobotContact& c) {
  append_value(key, static_cast<int>(c.kind));
  append_value(key, c.site);
  append_value(key, c.max_normal_force_N);
  append_value(key, c.mu);
  append_value(key, c.points_object.size());
  for (const PointContact& p : c.points_object) {
    for (int i = 0; i < 3; ++i) append_value(key, p.position_m[i]);
    for (int i = 0; i < 3; ++i) append_value(key, p.normal[i]);
    append_value(key, p.limit_group);
  }
}

// key = prefix + the contacts' keys in sorted order (order-independent), reusing buffers.
template <class Contact, class AppendFn>
void set_profile_key(std::string& key, int prefix, const std::vector<Contact>& contacts,
                     std::vector<std::string>& parts, AppendFn append_contact) {
  key.clear();
  append_value(key, prefix);
  append_value(key, contacts.size());
  if (contacts.size() == 1) {
    append_contact(key, contacts.front());
    return;
  }
  if (parts.size() < contacts.size()) parts.resize(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    parts[k].clear();
    append_contact(parts[k], contacts[k]);
  }
  std::sort(parts.begin(), parts.begin() + static_cast<std::ptrdiff_t>(contacts.size()));
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    append_value(key, parts[k].size());
    key += parts[k];
  }
}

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

  // 2. Distinct environmental profiles per class and distinct robot profiles (exact bytes).
  std::unordered_map<std::string, int> env_ids, robot_ids;
  std::vector<int> env_class;               // class of each env profile
  std::vector<const ContactProfile*> env_rep, robot_rep;
  std::vector<std::vector<int>> env_nodes, robot_nodes;
  std::vector<std::string> parts;
  std::string key;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const ContactProfile& p = *profiles[i];
    set_profile_key(key, g.class_of_[i], p.environment, parts, append_env_contact_key);
    auto eit = env_ids.find(key);
    if (eit == env_ids.end()) {
      validate_regions(p, i);  // once per distinct environmental profile
      eit = env_ids.emplace(key, static_cast<int>(env_rep.size())).first;
      env_rep.push_back(&p);
      env_class.push_back(g.class_of_[i]);
      env_nodes.emplace_back();
    }
    g.env_of_[i] = eit->second;
    env_nodes[static_cast<std::size_t>(eit->second)].push_back(static_cast<int>(i));

    set_profile_key(key, 0, p.robot, parts, append_robot_contact_key);
    auto rit = robot_ids.find(key);
    if (rit == robot_ids.end()) {
      rit = robot_ids.emplace(key, static_cast<int>(robot_rep.size())).first;
      robot_rep.push_back(&p);
      robot_nodes.emplace_back();
    }
    g.robot_of_[i] = rit->second;
    robot_nodes[static_cast<std::size_t>(rit->second)].push_back(static_cast<int>(i));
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
  // Members of a class are sorted by box lo.x, so the possible containers b of a are a prefix
  // (B.lo.x <= A.lo.x + tol), scanned over flat arrays. Pairs passing go to the exact test,
  // per contact: same face/material/mu, contact box inside, then the half-planes of b's edges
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
  // Under the patch friction model only equal regions are contained (env_contact_covered).
  const bool equal_regions = settings.friction_model == FrictionModel::patch;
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
  for (std::size_t e = 0; e < n_env; ++e) env_runs[e] = runs_of(env_nodes[e]);
  std::vector<std::pair<int, int>> contained_pairs;  // (container, contained)
  std::vector<std::size_t> sorted;
  // Extents along the diagonals (1,1) and (1,-1) of all of a profile's vertices: a vertex within
  // tol of b projects within sqrt(2) tol of b's extent (an 8-sided hull instead of the box).
  // Slack 2 tol + 1e-12 m covers that and the rounding of x +- y.
  struct Diag {
    double lo_p = kInf, hi_p = -kInf, lo_m = kInf, hi_m = -kInf;
  };
  std::vector<Diag> env_diag(n_env);
  for (std::size_t e = 0; e < n_env; ++e) {
    for (std::size_t k = contact_begin[e]; k < contact_begin[e + 1]; ++k) {
      for (std::size_t i = prepared[k].vert_begin; i < prepared[k].vert_end; ++i) {
        const double sp = verts[i].x() + verts[i].y(), sm = verts[i].x() - verts[i].y();
        Diag& d = env_diag[e];
        d.lo_p = std::min(d.lo_p, sp);
        d.hi_p = std::max(d.hi_p, sp);
        d.lo_m = std::min(d.lo_m, sm);
        d.hi_m = std::max(d.hi_m, sm);
      }
    }
  }
  const double diag_slack = 2.0 * tol + 1e-12;
  std::vector<double> s_lo_x, s_lo_y, s_hi_x, s_hi_y;
  std::vector<Diag> s_diag;
  std::vector<std::uint64_t> s_faces;
  for (const std::vector<std::size_t>& members : class_envs) {
    sorted = members;
    std::sort(sorted.begin(), sorted.end(), [&](std::size_t x, std::size_t y) {
      return env_box[x].lo_x < env_box[y].lo_x || (env_box[x].lo_x == env_box[y].lo_x && x < y);
    });
    const std::size_t m = sorted.size();
    s_lo_x.resize(m);
    s_lo_y.resize(m);
    s_hi_x.resize(m);
    s_hi_y.resize(m);
    s_faces.resize(m);
    s_diag.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      s_diag[k] = env_diag[sorted[k]];
      const Box2& b = env_box[sorted[k]];
      s_lo_x[k] = b.lo_x;
      s_lo_y[k] = b.lo_y;
      s_hi_x[k] = b.hi_x;
      s_hi_y[k] = b.hi_y;
      s_faces[k] = env_faces[sorted[k]];
    }
    for (std::size_t ia : members) {
      const Box2& A = env_box[ia];
      const std::uint64_t faces_a = env_faces[ia];
      const Diag& DA = env_diag[ia];
      // Containers b need B.lo.x - tol <= A.lo.x: a prefix of the sorted order.
      const std::size_t end = static_cast<std::size_t>(
          std::upper_bound(s_lo_x.begin(), s_lo_x.end(), A.lo_x + tol) - s_lo_x.begin());
      for (std::size_t k = 0; k < end; ++k) {
        if (A.lo_x < s_lo_x[k] - tol || A.lo_y < s_lo_y[k] - tol || A.hi_x > s_hi_x[k] + tol ||
            A.hi_y > s_hi_y[k] + tol || (faces_a & ~s_faces[k]) != 0) {
          continue;
        }
        const Diag& DB = s_diag[k];
        if (DA.lo_p < DB.lo_p - diag_slack || DA.hi_p > DB.hi_p + diag_slack ||
            DA.lo_m < DB.lo_m - diag_slack || DA.hi_m > DB.hi_m + diag_slack) {
          continue;
        }
        const std::size_t ib = sorted[k];
        const bool several = face_begin[ia + 1] - face_begin[ia] > 1 ||
                             face_begin[ib + 1] - face_begin[ib] > 1;
        if (several && !face_boxes_fit(ia, ib)) continue;
        bool contained = false;
        if (ia == ib) {
          contained = true;
        } else {
          ++g.stats_.environment_pair_tests;
          if (env_single[ia] && env_rect[ib] && !equal_regions) {
            // b's region is its box and a's box lies inside it (tested above): a ⊆ b, given
            // the same face and material — the polygon test would say the same.
            const PreparedContact& ca = prepared[contact_begin[ia]];
            const PreparedContact& cb = prepared[contact_begin[ib]];
            contained = ca.face == cb.face && ca.material == cb.material &&
                        near(ca.mu, cb.mu, settings.value_tolerance);
          } else {
            contained = env_contained(ia, ib);
          }
        }
        if (!contained) continue;
        for (const auto& [lo, hi] : env_runs[ib]) g.env_up_[ia].set_range(lo, hi);
        contained_pairs.emplace_back(static_cast<int>(ib), static_cast<int>(ia));
      }
    }
  }
  // env_down in a second pass grouped by container (writes stay within one bitset at a time).
  {
    std::vector<int> start(n_env + 1, 0);  // counting sort by container
    for (const auto& pr : contained_pairs) ++start[static_cast<std::size_t>(pr.first) + 1];
    for (std::size_t e = 0; e < n_env; ++e) start[e + 1] += start[e];
    std::vector<int> contained_by(contained_pairs.size());
    std::vector<int> fill = start;
    for (const auto& [ib, ia] : contained_pairs) {
      contained_by[static_cast<std::size_t>(fill[static_cast<std::size_t>(ib)]++)] = ia;
    }
    for (std::size_t ib = 0; ib < n_env; ++ib) {
      for (int k = start[ib]; k < start[ib + 1]; ++k) {
        for (const auto& [lo, hi] : env_runs[static_cast<std::size_t>(contained_by[static_cast<std::size_t>(k)])]) {
          g.env_down_[ib].set_range(lo, hi);
        }
      }
    }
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
