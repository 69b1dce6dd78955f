#pragma once
// A tiny XML checker for the view tests: well-formedness (tags nest and match, attributes quoted,
// entities known, one root) and element counts by name / class / data-view.

#include <cctype>
#include <map>
#include <string>
#include <vector>

namespace holdfast::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  ///< direct text content (entities left as written)
  int depth = 0;
};

struct XmlCheck {
  bool ok = false;
  std::string error;  ///< why it is not well-formed
  std::vector<XmlElement> elements;  ///< in document order

  /// Elements whose class list contains `cls` (and, when given, with data-view == view).
  int count_class(const std::string& cls, const std::string& view = "") const {
    int n = 0;
    for (const XmlElement& e : elements) {
      const auto c = e.attributes.find("class");
      if (c == e.attributes.end()) continue;
      const std::string padded = " " + c->second + " ";
      if (padded.find(" " + cls + " ") == std::string::npos) continue;
      if (!view.empty()) {
        const auto v = e.attributes.find("data-view");
        if (v == e.attributes.end() || v->second != view) continue;
      }
      ++n;
    }
    return n;
  }
  int count_name(const std::string& name) const {
    int n = 0;
    for (const XmlElement& e : elements) n += e.name == name ? 1 : 0;
    return n;
  }
};

inline XmlCheck check_xml(const std::string& s) {
  XmlCheck out;
  std::vector<std::size_t> stack;  // indices into out.elements
  std::size_t i = 0;
  int roots = 0;
  const auto fail = [&](const std::string& why) {
    out.ok = false;
    out.error = why + " at offset " + std::to_string(i);
    return out;
  };
  const auto valid_entities = [](const std::string& text) {
    for (std::size_t p = text.find('&'); p != std::string::npos; p = text.find('&', p + 1)) {
      const std::size_t semi = text.find(';', p);
      if (semi == std::string::npos) return false;
      const std::string name = text.substr(p + 1, semi - p - 1);
      if (name != "amp" && name != "lt" && name != "gt" && name != "quot" && name != "apos" &&
          !(name.size() > 1 && name[0] == '#')) {
        return false;
      }
    }
    return true;
  };
  if (s.compare(0, 5, "<?xml") == 0) {
    i = s.find("?>");
    if (i == std::string::npos) return fail("unterminated XML declaration");
    i += 2;
  }
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    const std::string text = s.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    if (text.find('>') != std::string::npos) return fail("stray '>' in text");
    if (!valid_entities(text)) return fail("bad entity in text");
    if (!stack.empty()) out.elements[stack.back()].text += text;
    else if (text.find_first_not_of(" \t\r\n") != std::string::npos) return fail("text outside the root");
    if (lt == std::string::npos) break;
    i = lt;
    if (s.compare(i, 4, "<!--") == 0) {
      const std::size_t end = s.find("-->", i);
      if (end == std::string::npos) return fail("unterminated comment");
      i = end + 3;
      continue;
    }
    if (s.compare(i, 2, "</") == 0) {
      const std::size_t end = s.find('>', i);
      if (end == std::string::npos) return fail("unterminated end tag");
      const std::string name = s.substr(i + 2, end - i - 2);
      if (stack.empty() || out.elements[stack.back()].name != name) {
        return fail("end tag </" + name + "> does not match " +
                    (stack.empty() ? std::string("nothing") : "<" + out.elements[stack.back()].name + ">"));
      }
      stack.pop_back();
      i = end + 1;
      continue;
    }
    // start tag
    ++i;
    XmlElement e;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '-' || s[i] == ':' || s[i] == '_')) e.name += s[i++];
    if (e.name.empty()) return fail("empty tag name");
    bool self_closing = false;
    for (;;) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size()) return fail("unterminated start tag");
      if (s[i] == '>') { ++i; break; }
      if (s.compare(i, 2, "/>") == 0) { i += 2; self_closing = true; break; }
      std::string key;
      while (i < s.size() && s[i] != '=' && !std::isspace(static_cast<unsigned char>(s[i])) && s[i] != '>') key += s[i++];
      if (key.empty() || i >= s.size() || s[i] != '=') return fail("attribute without value");
      ++i;
      if (i >= s.size() || s[i] != '"') return fail("unquoted attribute " + key);
      const std::size_t close = s.find('"', i + 1);
      if (close == std::string::npos) return fail("unterminated attribute " + key);
      const std::string value = s.substr(i + 1, close - i - 1);
      if (value.find('<') != std::string::npos || !valid_entities(value)) return fail("bad attribute value " + key);
      if (e.attributes.count(key)) return fail("duplicate attribute " + key);
      e.attributes[key] = value;
      i = close + 1;
    }
    if (stack.empty()) {
      if (++roots > 1) return fail("more than one root element");
    }
    e.depth = static_cast<int>(stack.size());
    out.elements.push_back(e);
    if (!self_closing) stack.push_back(out.elements.size() - 1);
  }
  if (!stack.empty()) return fail("unclosed <" + out.elements[stack.back()].name + ">");
  if (roots != 1) return fail("no root element");
  out.ok = true;
  return out;
}

}  // namespace holdfast::test
