#pragma once
// A tiny SVG (XML) writer: elements with attributes, text escaped, numbers formatted to a fixed
// precision so the same picture gives the same bytes. Used by the configuration pictures and the
// margin plot (render.hpp); exposed for tests.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace holdfast {

/// Escapes &, <, >, " and ' for XML text and attribute values.
[[nodiscard]] std::string xml_escape(std::string_view text);

/// A number as SVG text: fixed with `decimals` digits, trailing zeros removed ("1.5", "-0.25",
/// "3"); non-finite values become "0" (SVG has no NaN).
[[nodiscard]] std::string svg_number(double value, int decimals = 2);

/// Builds an SVG document element by element. Not a DOM: elements are written as they come;
/// open() / close() nest groups. close() without an open() throws std::logic_error, and so does
/// finish() with groups still open.
class SvgWriter {
 public:
  using Attributes = std::vector<std::pair<std::string, std::string>>;

  SvgWriter(double width_px, double height_px);

  /// <name attributes/> (self-closing).
  void element(std::string_view name, const Attributes& attributes);
  /// <name attributes>text</name>, text escaped.
  void text_element(std::string_view name, const Attributes& attributes, std::string_view text);
  /// <name attributes> ... until the matching close().
  void open(std::string_view name, const Attributes& attributes = {});
  void close();
  /// <title>text</title> inside the current element (a tooltip in browsers).
  void title(std::string_view text);

  /// The document, ending with a newline. Throws std::logic_error when a group is still open.
  [[nodiscard]] std::string finish() const;

 private:
  void write_start(std::string_view name, const Attributes& attributes);
  std::string body_;
  std::vector<std::string> open_;
  double width_px_;
  double height_px_;
};

}  // namespace holdfast
