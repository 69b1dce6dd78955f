// PROBLEM.json reader for the stability check (schema: docs/stability-problem.md).

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/stability.hpp"
#include "json_input.hpp"

namespace holdfast {
namespace {

using nlohmann::json;

// The shared JSON checks, plus this file's magnitude bound: larger magnitudes overflow the
// check's products (mass times gravity, lever arm times force); no physical problem in SI
// units needs them (docs/degenerate-inputs.md).
class Reader : public detail::JsonInput {
 public:
  explicit Reader(std::string file) : JsonInput(std::move(file), 1e100, "1e100") {}

  void only_keys(const json& object, const std::string& where,
                 std::initializer_list<const char*> allowed) const {
    check_known_keys(object, where, allowed);
  }

  const json& require(const json& object, const std::string& where, const char* key) const {
    auto it = object.find(key);
    if (it == object.end()) fail(detail::child_key(where, key), "missing required key");
    return *it;
  }

  const json& require_object(const json& value, const std::string& key) const {
    if (!value.is_object()) fail(key, "expected an object, got " + show(value));
    return value;
  }

  Eigen::Vector3d vec3(const json& value, const std::string& key) const {
    return vector<3>(value, key);
  }
};

}  // namespace

StabilityProblemFile read_stability_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_stability_problem(buffer.str(), path);
}

StabilityProblemFile parse_stability_problem(const std::string& text, const std::string& path) {
  const json root = detail::parse_json_document(text, path);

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
    r.only_keys(c, where,
                {"position", "normal", "mu", "max_normal_force_N", "limit_group", "friction_point"});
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
    // Where the friction force acts (issue 10, patch friction); null or absent: at position.
    if (auto it = c.find("friction_point"); it != c.end() && !it->is_null())
      pc.friction_point_m = r.vec3(*it, where + ".friction_point");
    if (auto it = c.find("max_normal_force_N"); it != c.end() && !it->is_null())
      pc.max_normal_force_N = r.non_negative(*it, where + ".max_normal_force_N");
    if (auto it = c.find("limit_group"); it != c.end() && !it->is_null()) {
      if (!it->is_number_integer() || it->get<long long>() < 0 || it->get<long long>() > 1000000)
        r.fail(where + ".limit_group", "expected an integer in [0, 1000000], got " + Reader::show(*it));
      pc.limit_group = static_cast<int>(it->get<long long>());
      if (!pc.max_normal_force_N)
        r.fail(where + ".limit_group", "a limit group shares a max_normal_force_N: set one");
      for (std::size_t j = 0; j < p.contacts.size(); ++j) {
        const PointContact& o = p.contacts[j];
        if (o.limit_group == pc.limit_group && o.max_normal_force_N != pc.max_normal_force_N)
          r.fail(where + ".max_normal_force_N",
                 "members of limit group " + std::to_string(pc.limit_group) +
                     " must carry the same bound; contacts[" + std::to_string(j) + "] has " +
                     Reader::show(contacts[j].at("max_normal_force_N")) + ", this one " +
                     Reader::show(c.at("max_normal_force_N")));
      }
    }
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
