#pragma once
// Compares two plan dumps ("path value" lines, see plan_dump.hpp) with a numeric tolerance.
// Plain C++ (no holdfast, no Eigen): the Fast DDS subscriber uses it too.

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace holdfast_test {

inline std::vector<std::string> dump_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/// "" when both dumps have the same paths in the same order and equal values (numbers within
/// tol * (1 + max(|a|, |b|))); otherwise the first difference, naming the path.
inline std::string compare_dumps(const std::string& got, const std::string& want, double tol) {
  const std::vector<std::string> a = dump_lines(got), b = dump_lines(want);
  for (std::size_t i = 0; i < a.size() || i < b.size(); ++i) {
    if (i >= a.size()) return "missing line " + std::to_string(i) + ": " + b[i];
    if (i >= b.size()) return "extra line " + std::to_string(i) + ": " + a[i];
    if (a[i] == b[i]) continue;
    const std::size_t sa = a[i].find(' '), sb = b[i].find(' ');
    const std::string pa = a[i].substr(0, sa), pb = b[i].substr(0, sb);
    if (pa != pb) return "line " + std::to_string(i) + ": got '" + a[i] + "', want '" + b[i] + "'";
    double x = 0.0, y = 0.0;
    const std::string va = sa == std::string::npos ? "" : a[i].substr(sa + 1);
    const std::string vb = sb == std::string::npos ? "" : b[i].substr(sb + 1);
    if (parse_number(va, x) && parse_number(vb, y) &&
        std::abs(x - y) <= tol * (1.0 + std::max(std::abs(x), std::abs(y)))) {
      continue;
    }
    return pa + ": got '" + va + "', want '" + vb + "'";
  }
  return "";
}

/// A double as the dumps print it (round-trip precision).
inline std::string dump_number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

}  // namespace holdfast_test
