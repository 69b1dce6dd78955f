#include "json_input.hpp"

#include <cmath>
#include <utility>

#include "holdfast/model/input_error.hpp"

namespace holdfast::detail {
namespace {

using json = nlohmann::json;

int line_of_offset(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

void show_into(const json& value, std::string& out, int depth) {
  if (out.size() > 60) return;
  if (!value.is_array() && !value.is_object()) {
    std::string scalar = value.dump();
    if (scalar.size() > 60) scalar = scalar.substr(0, 60);
    out += scalar;
    return;
  }
  const bool array = value.is_array();
  out += array ? '[' : '{';
  if (depth >= 3 && !value.empty()) {
    out += "...";
  } else {
    bool first = true;
    for (auto it = value.begin(); it != value.end() && out.size() <= 60; ++it) {
      if (!first) out += ',';
      first = false;
      if (!array) out += json(it.key()).dump() + ':';
      show_into(*it, out, depth + 1);
    }
  }
  out += array ? ']' : '}';
}

}  // namespace

std::string index_key(const std::string& where, std::size_t i) {
  return where + "[" + std::to_string(i) + "]";
}

std::string child_key(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

json parse_json_document(const std::string& text, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.what() carries "line L, column C"; the line also goes into InputError's own field.
    const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    throw InputError(path, "", std::string("invalid JSON: ") + e.what(),
                     line_of_offset(text, offset));
  } catch (const json::exception& e) {
    // e.g. out_of_range 406: a number literal too large for a double (1e999).
    throw InputError(path, "", std::string("invalid JSON: ") + e.what());
  }
}

JsonInput::JsonInput(std::string file, double max_magnitude, std::string max_magnitude_text)
    : file_(std::move(file)),
      max_magnitude_(max_magnitude),
      max_magnitude_text_(std::move(max_magnitude_text)) {}

void JsonInput::fail(const std::string& key, const std::string& message) const {
  throw InputError(file_, key, message);
}

std::string JsonInput::show(const json& value) {
  std::string text;
  show_into(value, text, 0);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

void JsonInput::check_known_keys(const json& object, const std::string& where,
                                 std::initializer_list<const char*> allowed) const {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const char* name : allowed) known = known || it.key() == name;
    if (!known) {
      std::string list;
      for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      fail(child_key(where, it.key()), "unknown key (expected one of: " + list + ")");
    }
  }
}

double JsonInput::number(const json& v, const std::string& key) const {
  if (!v.is_number()) fail(key, "expected a number, got " + show(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, "expected a finite number, got " + show(v));
  if (std::abs(d) > max_magnitude_)
    fail(key, "expected a number of magnitude at most " + max_magnitude_text_ + ", got " + show(v));
  return d;
}

double JsonInput::non_negative(const json& v, const std::string& key) const {
  const double d = number(v, key);
  if (!(d >= 0.0)) fail(key, "expected a number >= 0, got " + show(v));
  return d;
}

}  // namespace holdfast::detail
