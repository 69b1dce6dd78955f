#include "holdfast/view/svg.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace holdfast {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svg_number(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find('.') != std::string::npos) {
    while (!text.empty() && text.back() == '0') text.pop_back();
    if (!text.empty() && text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

SvgWriter::SvgWriter(double width_px, double height_px)
    : width_px_(width_px), height_px_(height_px) {}

void SvgWriter::write_start(std::string_view name, const Attributes& attributes) {
  body_.append(2 * (open_.size() + 1), ' ');
  body_ += '<';
  body_ += name;
  for (const auto& [key, value] : attributes) {
    body_ += ' ';
    body_ += key;
    body_ += "=\"";
    body_ += xml_escape(value);
    body_ += '"';
  }
}

void SvgWriter::element(std::string_view name, const Attributes& attributes) {
  write_start(name, attributes);
  body_ += "/>\n";
}

void SvgWriter::text_element(std::string_view name, const Attributes& attributes,
                             std::string_view text) {
  write_start(name, attributes);
  body_ += '>';
  body_ += xml_escape(text);
  body_ += "</";
  body_ += name;
  body_ += ">\n";
}

void SvgWriter::open(std::string_view name, const Attributes& attributes) {
  write_start(name, attributes);
  body_ += ">\n";
  open_.emplace_back(name);
}

void SvgWriter::close() {
  if (open_.empty()) throw std::logic_error("SvgWriter::close: no open element");
  const std::string name = open_.back();
  open_.pop_back();
  body_.append(2 * (open_.size() + 1), ' ');
  body_ += "</" + name + ">\n";
}

void SvgWriter::title(std::string_view text) { text_element("title", {}, text); }

std::string SvgWriter::finish() const {
  if (!open_.empty()) {
    throw std::logic_error("SvgWriter::finish: " + std::to_string(open_.size()) +
                           " element(s) still open, innermost <" + open_.back() + ">");
  }
  const std::string w = svg_number(width_px_, 1);
  const std::string h = svg_number(height_px_, 1);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
         "\" viewBox=\"0 0 " + w + " " + h + "\" font-family=\"sans-serif\">\n" + body_ +
         "</svg>\n";
}

}  // namespace holdfast
