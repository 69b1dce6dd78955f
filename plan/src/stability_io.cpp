// PROBLEM.json reader for the stability check (schema: docs/stability-problem.md).

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw InputError(file_, key, message);
  }

  static std::string show(const json& value) {
    std::string text = value.dump();
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    return text;
  }

  void only_keys(const json& object, const std::string& where,
                 std::initializer_list<const char*> allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      for (const char* name : allowed) known = known || it.key() == name;
      if (!known) {
        std::string list;
        for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
        fail(join(where, it.key()), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  const json& require(const json& object, const std::string& where, const char* key) const {
    auto it = object.find(key);
    if (it == object.end()) fail(join(where, key), "missing required key");
    return *it;
  }

  const json& require_object(const json& value, const std::string& key) const {
    if (!value.is_object()) fail(key, "expected an object, got " + show(value));
    return value;
  }

  double number(const json& value, const std::string& key) const {
    if (!value.is_number()) fail(key, "expected a number, got " + show(value));
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(key, "expected a finite number, got " + show(value));
    // Larger magnitudes overflow the check's products (mass times gravity, lever arm times
    // force); no physical problem in SI units needs them (docs/degenerate-inputs.md).
    if (std::abs(v) > 1e100)
      fail(key, "expected a number of magnitude at most 1e100, got " + show(value));
    return v;
  }

  double non_negative(const json& value, const std::string& key) const {
    const double v = number(value, key);
    if (v < 0.0) fail(key, "expected a number >= 0, got " + show(value));
    return v;
  }

  Eigen::Vector3d vec3(const json& value, const std::string& key) const {
    if (!value.is_array() || value.size() != 3)
      fail(key, "expected an array of 3 numbers, got " + show(value));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(value[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

int line_of_offset(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

}  // namespace

StabilityProblemFile read_stability_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_stability_problem(buffer.str(), path);
}

StabilityProblemFile parse_stability_problem(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.what() carries "line L, column C"; the line also goes into InputError's own field.
    const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    throw InputError(path, "", std::string("invalid JSON: ") + e.what(),
                     line_of_offset(text, offset));
  } catch (const json::exception& e) {
    // e.g. out_of_range 406: a number literal too large for a double (1e999).
    throw InputError(path, "", std::string("invalid JSON: ") + e.what());
  }

  const Reader r(path);
  StabilityProblemFile out;
  StabilityProblem& p = out.problem;
  r.require_object(root, "(document)");
  r.only_keys(root, "", {"mass_kg", "com", "gravity", "friction_edges", "contacts", "wrench"});

  p.mass_kg = r.non_negative(r.require(root, "", "mass_kg"), "mass_kg");
  p.com_m = r.vec3(r.require(root, "", "com"), "com");
  p.gravity_mps2 = r.vec3(r.require(root, "", "gravity"), "gravity");

  if (auto it = root.find("friction_edges"); it != root.end()) {
    if (!it->is_number_integer())
      r.fail("friction_edges", "expected an integer >= 3, got " + Reader::show(*it));
    const long long k = it->get<long long>();
    if (k < 3 || k > 256)
      r.fail("friction_edges", "expected an integer in [3, 256], got " + Reader::show(*it));
    out.settings.friction_edges = static_cast<int>(k);
  }

  const json& contacts = r.require(root, "", "contacts");
  if (!contacts.is_array()) r.fail("contacts", "expected an array, got " + Reader::show(contacts));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    const json& c = r.require_object(contacts[i], where);
    r.only_keys(c, where, {"position", "normal", "mu", "max_normal_force_N"});
    PointContact pc;
    pc.position_m = r.vec3(r.require(c, where, "position"), where + ".position");
    pc.normal = r.vec3(r.require(c, where, "normal"), where + ".normal");
    const double norm = pc.normal.norm();
    if (std::abs(norm - 1.0) > 1e-6) {
      std::ostringstream msg;
      msg.precision(9);
      msg << "expected a unit vector (|n| = 1 within 1e-6), got "
          << Reader::show(c.at("normal")) << " with norm " << norm;
      r.fail(where + ".normal", msg.str());
    }
    pc.mu = r.non_negative(r.require(c, where, "mu"), where + ".mu");
    if (auto it = c.find("max_normal_force_N"); it != c.end() && !it->is_null())
      pc.max_normal_force_N = r.non_negative(*it, where + ".max_normal_force_N");
    p.contacts.push_back(pc);
  }

  const json& wrench = r.require_object(r.require(root, "", "wrench"), "wrench");
  r.only_keys(wrench, "wrench", {"force", "torque", "point"});
  p.wrench_at_point.force_N = r.vec3(r.require(wrench, "wrench", "force"), "wrench.force");
  p.wrench_at_point.torque_Nm = r.vec3(r.require(wrench, "wrench", "torque"), "wrench.torque");
  p.point_m = r.vec3(r.require(wrench, "wrench", "point"), "wrench.point");
  return out;
}

}  // namespace holdfast
