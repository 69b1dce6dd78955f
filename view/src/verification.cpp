// Reading verify's JSON report (format: docs/viewer.md, written by `holdfast verify --json`).

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "holdfast/model/input_error.hpp"
#include "holdfast/view/render.hpp"

namespace holdfast {
namespace {

using nlohmann::json;

const json& member(const json& object, const std::string& name, const std::string& key,
                   const std::string& file) {
  const auto it = object.find(name);
  if (it == object.end()) throw InputError(file, key + name, "missing");
  return *it;
}

double number(const json& object, const std::string& name, const std::string& key, const std::string& file) {
  const json& v = member(object, name, key, file);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InputError(file, key + name, "value " + v.dump() + " is not a finite number");
  }
  return v.get<double>();
}

int integer(const json& object, const std::string& name, const std::string& key, const std::string& file) {
  const json& v = member(object, name, key, file);
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 1000000000LL) {
    throw InputError(file, key + name, "value " + v.dump() + " is not a non-negative integer");
  }
  return v.get<int>();
}

bool boolean(const json& object, const std::string& name, const std::string& key, const std::string& file) {
  const json& v = member(object, name, key, file);
  if (!v.is_boolean()) throw InputError(file, key + name, "value " + v.dump() + " is not true or false");
  return v.get<bool>();
}

}  // namespace

VerificationReport parse_verification(const std::string& json_text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw InputError(file, "(document)", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) throw InputError(file, "(document)", "expected a JSON object");
  const json& version = member(doc, "schema_version", "", file);
  if (version != 1) throw InputError(file, "schema_version", "value " + version.dump() + " unsupported (expected 1)");
  VerificationReport report;
  if (doc.contains("plan") && doc["plan"].is_string()) report.plan_file = doc["plan"].get<std::string>();
  report.force_scale = doc.contains("force_scale") ? number(doc, "force_scale", "", file) : 1.0;
  report.all_stable = boolean(doc, "all_stable", "", file);
  const json& ops = member(doc, "operations", "", file);
  if (!ops.is_array()) throw InputError(file, "operations", "value is not an array");
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string key = "operations[" + std::to_string(i) + "].";
    const json& o = ops[i];
    if (!o.is_object()) throw InputError(file, "operations[" + std::to_string(i) + "]", "not an object");
    VerifiedOperation v;
    v.configuration = integer(o, "configuration", key, file);
    v.operation = integer(o, "operation", key, file);
    if (o.contains("label") && o["label"].is_string()) v.label = o["label"].get<std::string>();
    v.planned_margin = o.contains("planned_margin") && o["planned_margin"].is_number()
                           ? o["planned_margin"].get<double>() : std::nan("");
    v.drift_m = number(o, "drift_m", key, file);
    if (v.drift_m < 0.0) throw InputError(file, key + "drift_m", "value " + std::to_string(v.drift_m) + " is negative");
    v.rotation_rad = o.contains("rotation_rad") ? number(o, "rotation_rad", key, file) : 0.0;
    v.stable = boolean(o, "stable", key, file);
    report.operations.push_back(std::move(v));
  }
  return report;
}

VerificationReport read_verification_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "--verification", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_verification(text.str(), path.string());
}

}  // namespace holdfast
