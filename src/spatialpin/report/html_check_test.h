#pragma once

// Test support: a small well-formedness checker for the report's HTML (the
// XHTML-compatible subset it writes) and the files it references.

#include <cctype>
#include <set>
#include <string>
#include <vector>

namespace spatialpin::testing {

// "" when every element is closed in order (void elements may be
// self-closed), attribute values are quoted, entities are complete and the
// document has exactly one root <html>; else the first problem and its offset.
inline std::string CheckWellFormedHtml(const std::string& h) {
  static const std::set<std::string> kVoid{"meta", "img", "br", "hr", "link", "input", "source"};
  std::vector<std::string> open;
  int roots = 0;
  const auto at = [](size_t i, const std::string& what) { return what + " at offset " + std::to_string(i); };
  const auto is_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == ':' || c == '_'; };
  size_t i = 0;
  while (i < h.size()) {
    if (h[i] == '&') {
      size_t j = i + 1;
      while (j < h.size() && (std::isalnum(static_cast<unsigned char>(h[j])) || h[j] == '#')) ++j;
      if (j == i + 1 || j >= h.size() || h[j] != ';') return at(i, "bare '&'");
      i = j + 1;
      continue;
    }
    if (h[i] != '<') {
      ++i;
      continue;
    }
    if (h.compare(i, 4, "<!--") == 0) {
      const size_t e = h.find("-->", i);
      if (e == std::string::npos) return at(i, "unclosed comment");
      i = e + 3;
      continue;
    }
    if (h.compare(i, 2, "<!") == 0) {
      const size_t e = h.find('>', i);
      if (e == std::string::npos) return at(i, "unclosed doctype");
      i = e + 1;
      continue;
    }
    if (h.compare(i, 2, "</") == 0) {
      size_t j = i + 2;
      while (j < h.size() && is_name(h[j])) ++j;
      const std::string name = h.substr(i + 2, j - i - 2);
      if (j >= h.size() || h[j] != '>') return at(i, "malformed end tag");
      if (open.empty() || open.back() != name)
        return at(i, "</" + name + "> closes " + (open.empty() ? std::string("nothing") : "<" + open.back() + ">"));
      open.pop_back();
      i = j + 1;
      continue;
    }
    size_t j = i + 1;
    while (j < h.size() && is_name(h[j])) ++j;
    const std::string name = h.substr(i + 1, j - i - 1);
    if (name.empty()) return at(i, "stray '<'");
    bool self_closed = false;
    for (;;) {
      while (j < h.size() && std::isspace(static_cast<unsigned char>(h[j]))) ++j;
      if (j >= h.size()) return at(i, "unclosed tag <" + name + ">");
      if (h[j] == '>') break;
      if (h.compare(j, 2, "/>") == 0) {
        self_closed = true;
        ++j;
        break;
      }
      const size_t a = j;
      while (j < h.size() && is_name(h[j])) ++j;
      if (j == a) return at(j, "bad attribute in <" + name + ">");
      if (j < h.size() && h[j] == '=') {
        ++j;
        if (j >= h.size() || (h[j] != '"' && h[j] != '\'')) return at(j, "unquoted attribute in <" + name + ">");
        const size_t e = h.find(h[j], j + 1);
        if (e == std::string::npos) return at(j, "unclosed attribute value");
        if (h.substr(j + 1, e - j - 1).find('<') != std::string::npos) return at(j, "'<' in an attribute value");
        j = e + 1;
      }
    }
    i = j + 1;
    if (open.empty()) ++roots;
    if (self_closed || kVoid.count(name)) continue;
    if (name == "style" || name == "script") {  // raw text up to the end tag
      const size_t e = h.find("</" + name + ">", i);
      if (e == std::string::npos) return at(i, "unclosed <" + name + ">");
      i = e;
    }
    open.push_back(name);
  }
  if (!open.empty()) return "unclosed <" + open.back() + "> at the end";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

// The values of every src="..." and href="..." (entities &amp; undone).
inline std::vector<std::string> ReferencedPaths(const std::string& h) {
  std::vector<std::string> paths;
  for (const std::string attr : {" src=\"", " href=\""}) {
    for (size_t i = h.find(attr); i != std::string::npos; i = h.find(attr, i + 1)) {
      const size_t b = i + attr.size(), e = h.find('"', b);
      std::string v = h.substr(b, e - b);
      for (size_t k = v.find("&amp;"); k != std::string::npos; k = v.find("&amp;", k + 1)) v.replace(k, 5, "&");
      paths.push_back(v);
    }
  }
  return paths;
}

}  // namespace spatialpin::testing
