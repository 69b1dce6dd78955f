// Private to holdfast::plan: the checks shared by the JSON readers (plan_io.cpp,
// stability_io.cpp). Every failure is an InputError(file, key path, message) whose message
// shows the offending value, bounded in length and depth.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace holdfast::detail {

/// "where[i]".
std::string index_key(const std::string& where, std::size_t i);
/// "where.key", or "key" at the top level (where empty).
std::string child_key(const std::string& where, const std::string& key);

/// Parses a whole document; a syntax error becomes InputError(path, "", "invalid JSON: ...")
/// with the line of the error.
nlohmann::json parse_json_document(const std::string& text, const std::string& path);

class JsonInput {
 public:
  /// Numbers of magnitude above max_magnitude are rejected with "expected a number of magnitude
  /// at most MAX_MAGNITUDE_TEXT" (infinity: no bound beyond finiteness).
  explicit JsonInput(std::string file,
                     double max_magnitude = std::numeric_limits<double>::infinity(),
                     std::string max_magnitude_text = "");

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  /// The value as short JSON text for messages (at most 60 characters). Bounded in depth and
  /// length: json::dump() would recurse through a hostile 100,000-deep nesting.
  static std::string show(const nlohmann::json& value);

  /// Fails on the first key of `object` not in `allowed` (key path child_key(where, key)).
  void check_known_keys(const nlohmann::json& object, const std::string& where,
                        std::initializer_list<const char*> allowed) const;

  /// A finite number (within the magnitude bound).
  double number(const nlohmann::json& v, const std::string& key) const;
  double non_negative(const nlohmann::json& v, const std::string& key) const;

  /// An array of exactly N numbers; element i is checked under key "key[i]".
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const nlohmann::json& v, const std::string& key) const {
    if (!v.is_array() || v.size() != static_cast<std::size_t>(N))
      fail(key, "expected an array of " + std::to_string(N) + " numbers, got " + show(v));
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i)
      out[i] = number(v[static_cast<std::size_t>(i)], index_key(key, static_cast<std::size_t>(i)));
    return out;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  double max_magnitude_;
  std::string max_magnitude_text_;
};

}  // namespace holdfast::detail
