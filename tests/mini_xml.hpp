// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A strict little XML well-formedness check for tests: balanced tags, quoted attributes, known
// entities, one root element. Returns "" when well-formed, else what is wrong and where.
#include <cctype>
#include <string>
#include <vector>

namespace test::xml {

inline std::string check(const std::string& s) {
  std::vector<std::string> stack;
  std::size_t i = 0, roots = 0;
  const auto err = [&](const std::string& what) { return what + " at byte " + std::to_string(i); };
  while (i < s.size()) {
    if (s[i] == '<') {
      if (s.compare(i, 4, "<!--") == 0) {
        const auto e = s.find("-->", i);
        if (e == std::string::npos) return err("unterminated comment");
        i = e + 3;
        continue;
      }
      if (s.compare(i, 2, "<?") == 0) {
        const auto e = s.find("?>", i);
        if (e == std::string::npos) return err("unterminated declaration");
        i = e + 2;
        continue;
      }
      const bool closing = i + 1 < s.size() && s[i + 1] == '/';
      std::size_t j = i + (closing ? 2 : 1);
      std::string name;
      while (j < s.size() &&
             (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '-' || s[j] == ':' || s[j] == '_'))
        name += s[j++];
      if (name.empty()) return err("tag without a name");
      bool self = false;
      while (j < s.size() && s[j] != '>') {
        if (s[j] == '/' && j + 1 < s.size() && s[j + 1] == '>') {
          self = true;
          ++j;
          break;
        }
        if (std::isspace(static_cast<unsigned char>(s[j]))) {
          ++j;
          continue;
        }
        if (closing) return err("attributes in a closing tag");
        std::string attr;
        while (j < s.size() && s[j] != '=' && !std::isspace(static_cast<unsigned char>(s[j]))) attr += s[j++];
        if (j >= s.size() || s[j] != '=' || attr.empty()) return err("attribute without a value");
        ++j;
        if (j >= s.size() || s[j] != '"') return err("unquoted attribute " + attr);
        const auto e = s.find('"', j + 1);
        if (e == std::string::npos) return err("unterminated attribute");
        if (s.substr(j + 1, e - j - 1).find('<') != std::string::npos) return err("'<' in an attribute");
        j = e + 1;
      }
      if (j >= s.size()) return err("unterminated tag");
      if (closing) {
        if (stack.empty() || stack.back() != name) return err("mismatched </" + name + ">");
        stack.pop_back();
      } else if (!self) {
        if (stack.empty()) ++roots;
        stack.push_back(name);
      } else if (stack.empty()) {
        ++roots;
      }
      i = j + 1;
    } else if (s[i] == '&') {
      const auto e = s.find(';', i);
      const std::string ent = e == std::string::npos ? "" : s.substr(i, e - i + 1);
      if (ent != "&amp;" && ent != "&lt;" && ent != "&gt;" && ent != "&quot;" && ent != "&apos;")
        return err("unknown entity");
      i = e + 1;
    } else {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(s[i])))
        return err("text outside the root");
      ++i;
    }
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return "expected one root element, found " + std::to_string(roots);
  return "";
}

}  // namespace test::xml
