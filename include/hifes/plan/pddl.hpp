// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief PDDL for STRIPS with typing: a data model, a reader with line:column errors, a writer.
///
/// Supported: `(define (domain ...))` with `:requirements` (:strips, :typing), `:types` (with
/// `- parent`), `:constants`, `:predicates`, and `:action`s whose `:precondition` is a conjunction
/// of positive atoms and whose `:effect` is a conjunction of atoms and `(not atom)`; `(define
/// (problem ...))` with `:domain`, `:objects`, `:init` and a conjunctive `:goal` of positive atoms.
/// Names are case-insensitive and kept lower case; `;` starts a comment. Anything else is refused
/// with `source:line:column: expected ..., found ...`.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hifes::pddl {

/// @brief A position in a PDDL text (1-based).
struct Location {
  std::size_t line = 0;    ///< 1-based line in the source (0: not from a file)
  std::size_t column = 0;  ///< 1-based column
};

/// @brief A name with a type ("?x - dish" or "dish-green - item").
struct TypedName {
  std::string name;             ///< the name
  std::string type = "object";  ///< its type ("object" when none is given)
  Location where;               ///< of the name
  Location type_where;          ///< of the type (the name's, when no type is written)
};

/// @brief An atom: a predicate applied to variables (?x) or names. A comment is written after it.
struct Atom {
  std::string predicate;          ///< the predicate's name
  std::vector<std::string> args;  ///< its arguments: objects, constants or ?variables
  Location where;                 ///< where it was read
  std::string comment;            ///< a comment to print after it (the emitter's provenance), or empty
  /// @brief Equal predicate and arguments (the location and comment are not compared).
  friend bool operator==(const Atom& a, const Atom& b) {
    return a.predicate == b.predicate && a.args == b.args;
  }
  /// @brief Order by predicate, then arguments (for sorted, duplicate-free lists).
  friend bool operator<(const Atom& a, const Atom& b) {
    return std::tie(a.predicate, a.args) < std::tie(b.predicate, b.args);
  }
};

/// @brief A predicate of a domain: its name and typed parameters.
struct Predicate {
  std::string name;               ///< its name
  std::vector<TypedName> params;  ///< its parameters
  std::string comment;            ///< a comment to print after it, or empty
};

/// @brief A STRIPS action schema: typed parameters, a conjunctive precondition, add and delete lists.
struct Action {
  std::string name;                ///< its name
  std::vector<TypedName> params;   ///< its parameters
  std::vector<Atom> precondition;  ///< the atoms that must hold (a conjunction)
  std::vector<Atom> add;           ///< the atoms it makes true
  std::vector<Atom> del;           ///< the atoms it makes false (the (not ...) effects)
  std::string comment;             ///< a comment to print before it, or empty
  Location where;                  ///< where it was read
};

/// @brief A PDDL domain (STRIPS with types and constants).
struct Domain {
  std::string name;                       ///< its name
  std::vector<std::string> requirements;  ///< its :requirements, as written
  std::vector<TypedName> types;           ///< each type with its parent ("object" at the root)
  std::vector<TypedName> constants;       ///< its :constants
  std::vector<Predicate> predicates;      ///< its :predicates
  std::vector<Action> actions;            ///< its actions, in order
  std::string comment;                    ///< written at the top
  std::string source;  ///< the name it was read from (for messages), empty when built in code

  /// @brief True when @p type is @p ancestor or derives from it.
  [[nodiscard]] bool is_a(const std::string& type, const std::string& ancestor) const {
    std::string t = type;
    for (std::size_t guard = 0; guard <= types.size() + 1; ++guard) {
      if (t == ancestor) return true;
      const auto it =
          std::find_if(types.begin(), types.end(), [&](const TypedName& x) { return x.name == t; });
      if (it == types.end() || it->type == t) return false;
      t = it->type;
    }
    return false;
  }
  /// @brief The predicate named @p n, or null.
  [[nodiscard]] const Predicate* predicate(const std::string& n) const {
    for (const auto& p : predicates)
      if (p.name == n) return &p;
    return nullptr;
  }
};

/// @brief A PDDL problem: objects, the initial state and a conjunctive goal.
struct Problem {
  std::string name;                ///< its name
  std::string domain;              ///< the domain it is for
  std::vector<TypedName> objects;  ///< its :objects
  std::vector<Atom> init;          ///< the atoms true at the start
  std::vector<Atom> goal;          ///< the atoms to make true
  std::string comment;             ///< written at the top
  std::string source;              ///< the name it was read from (for messages), empty when built in code
};

namespace detail {

struct Token {
  enum Kind { Open, Close, Symbol, End } kind = End;
  std::string text;
  Location where;
};

class Lexer {
 public:
  Lexer(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[noreturn]] void fail(Location at, const std::string& what) const {
    ::hifes::detail::fail_parse(source_, at.line, at.column, what);
  }
  const Token& peek() {
    if (!have_) {
      tok_ = lex();
      have_ = true;
    }
    return tok_;
  }
  Token next() {
    peek();
    have_ = false;
    return tok_;
  }

 private:
  Token lex() {
    for (;;) {
      if (i_ >= text_.size()) return {Token::End, "", {line_, col_}};
      const char c = text_[i_];
      if (c == ';') {
        while (i_ < text_.size() && text_[i_] != '\n') adv();
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f') {
        adv();
      } else {
        break;
      }
    }
    const Location at{line_, col_};
    const char c = text_[i_];
    if (c == '(') return adv(), Token{Token::Open, "(", at};
    if (c == ')') return adv(), Token{Token::Close, ")", at};
    std::string s;
    while (i_ < text_.size()) {
      const char d = text_[i_];
      if (d == '(' || d == ')' || d == ';' || d == ' ' || d == '\t' || d == '\r' || d == '\n' || d == '\f')
        break;
      const auto u = static_cast<unsigned char>(d);
      if (u < 0x21 || u > 0x7e)
        fail({line_, col_}, "expected a printable ASCII character, found byte " + std::to_string(u));
      if (s.size() >= 256) fail(at, "expected a name of at most 256 characters");
      s += static_cast<char>(std::tolower(u));
      adv();
    }
    return {Token::Symbol, s, at};
  }
  void adv() {
    if (text_[i_] == '\n')
      ++line_, col_ = 1;
    else
      ++col_;
    ++i_;
  }
  std::string_view text_;
  std::string source_;
  std::size_t i_ = 0, line_ = 1, col_ = 1;
  Token tok_;
  bool have_ = false;
};

HIFES_INLINE bool valid_name(const std::string& s)
#if HIFES_BODIES
{
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}
#else
    ;
#endif
inline bool valid_variable(const std::string& s) {
  return s.size() >= 2 && s[0] == '?' && valid_name(s.substr(1));
}

class Parser {
 public:
  Parser(std::string_view text, std::string source) : lx_(text, std::move(source)) {}

  Domain domain() {
    Domain d;
    d.source = lx_.source();
    header("domain", d.name);
    d.types.push_back({"object", "object", {}, {}});
    std::set<std::string> seen;
    while (lx_.peek().kind == Token::Open) {
      const Token open = lx_.next();
      const Token key = symbol("a section such as :requirements, :types, :predicates or :action");
      if (key.text != ":action" && !seen.insert(key.text).second)
        lx_.fail(key.where, "expected each section once, found " + key.text + " again");
      if (key.text == ":requirements") {
        while (lx_.peek().kind == Token::Symbol) {
          const Token r = lx_.next();
          if (r.text != ":strips" && r.text != ":typing") {
            lx_.fail(r.where, "expected :strips or :typing (the supported subset), found " + r.text);
          }
          d.requirements.push_back(r.text);
        }
        close();
      } else if (key.text == ":types") {
        for (auto& t : typed_list(false)) {
          if (t.name == "object") continue;
          if (std::any_of(d.types.begin(), d.types.end(),
                          [&](const TypedName& x) { return x.name == t.name; }))
            lx_.fail(t.where, "expected a new type name, found '" + t.name + "' again");
          d.types.push_back(t);
        }
        std::map<std::string, std::string> parent;
        for (const auto& t : d.types) {
          if (!std::any_of(d.types.begin(), d.types.end(),
                           [&](const TypedName& x) { return x.name == t.type; }))
            lx_.fail(t.type_where, "expected a declared parent type, found '" + t.type + "'");
          parent[t.name] = t.type;
        }
        // Every type reaches object through its parents: a cycle would make is_a() meaningless.
        for (const auto& t : d.types) {
          std::string at = t.name;
          for (std::size_t steps = 0; at != "object"; at = parent[at]) {
            if (++steps > d.types.size())
              lx_.fail(t.type_where, "expected a type hierarchy without cycles, found '" + t.name +
                                         "' among its own ancestors");
          }
        }
        close();
      } else if (key.text == ":constants") {
        d.constants = typed_list(false);
        close();
        check_types(d, d.constants);
      } else if (key.text == ":predicates") {
        while (lx_.peek().kind == Token::Open) {
          lx_.next();
          const Token n = symbol("a predicate name");
          if (!valid_name(n.text)) lx_.fail(n.where, "expected a predicate name, found '" + n.text + "'");
          if (d.predicate(n.text))
            lx_.fail(n.where, "expected a new predicate, found '" + n.text + "' again");
          Predicate p{n.text, typed_list(true), ""};
          check_types(d, p.params);
          d.predicates.push_back(p);
          close();
        }
        close();
      } else if (key.text == ":action") {
        d.actions.push_back(action(d, open.where));
      } else {
        lx_.fail(key.where,
                 "expected :requirements, :types, :constants, :predicates or :action, found " + key.text);
      }
    }
    close();
    end();
    return d;
  }

  Problem problem(const Domain& d) {
    Problem p;
    p.source = lx_.source();
    header("problem", p.name);
    bool have_domain = false, have_goal = false;
    std::set<std::string> sections;
    std::map<std::string, std::string> objects;
    for (const auto& c : d.constants) objects[c.name] = c.type;
    while (lx_.peek().kind == Token::Open) {
      lx_.next();
      const Token key = symbol("a section such as :domain, :objects, :init or :goal");
      if (!sections.insert(key.text).second)
        lx_.fail(key.where, "expected each section once, found " + key.text + " again");
      if (key.text == ":domain") {
        const Token n = symbol("the domain name");
        if (n.text != d.name) lx_.fail(n.where, "expected domain '" + d.name + "', found '" + n.text + "'");
        p.domain = n.text;
        have_domain = true;
        close();
      } else if (key.text == ":objects") {
        p.objects = typed_list(false);
        check_types(d, p.objects);
        for (const auto& o : p.objects) {
          if (!objects.emplace(o.name, o.type).second)
            lx_.fail(o.where, "expected a new object name, found '" + o.name + "' again");
        }
        close();
      } else if (key.text == ":init") {
        while (lx_.peek().kind == Token::Open) p.init.push_back(ground_atom(d, objects));
        close();
      } else if (key.text == ":goal") {
        have_goal = true;
        p.goal = conjunction(d, objects, false).first;
        close();
      } else {
        lx_.fail(key.where, "expected :domain, :objects, :init or :goal, found " + key.text);
      }
    }
    const Token c = lx_.peek();
    if (!have_domain) lx_.fail(c.where, "expected a (:domain NAME) section");
    if (!have_goal) lx_.fail(c.where, "expected a (:goal ...) section");
    close();
    end();
    return p;
  }

 private:
  Token symbol(const std::string& what) {
    const Token t = lx_.next();
    if (t.kind != Token::Symbol) lx_.fail(t.where, "expected " + what + ", found " + describe(t));
    return t;
  }
  static std::string describe(const Token& t) {
    return t.kind == Token::End ? "end of file" : "'" + t.text + "'";
  }
  void open() {
    const Token t = lx_.next();
    if (t.kind != Token::Open) lx_.fail(t.where, "expected '(', found " + describe(t));
  }
  void close() {
    const Token t = lx_.next();
    if (t.kind != Token::Close) lx_.fail(t.where, "expected ')', found " + describe(t));
  }
  void end() {
    const Token t = lx_.next();
    if (t.kind != Token::End) lx_.fail(t.where, "expected end of file, found " + describe(t));
  }
  void header(const char* kind, std::string& name) {
    const Token first = lx_.peek();
    if (first.kind == Token::End) lx_.fail(first.where, "expected '(define', found an empty file");
    open();
    const Token def = symbol("define");
    if (def.text != "define") lx_.fail(def.where, "expected define, found '" + def.text + "'");
    open();
    const Token k = symbol(kind);
    if (k.text != kind) lx_.fail(k.where, std::string("expected ") + kind + ", found '" + k.text + "'");
    const Token n = symbol(std::string("the ") + kind + " name");
    if (!valid_name(n.text)) lx_.fail(n.where, "expected a name, found '" + n.text + "'");
    name = n.text;
    close();
  }
  std::vector<TypedName> typed_list(bool variables) {
    std::vector<TypedName> out;
    std::set<std::string> names;
    std::size_t untyped = 0;
    while (lx_.peek().kind == Token::Symbol) {
      const Token t = lx_.next();
      if (t.text == "-") {
        const Token ty = symbol("a type name after '-'");
        if (!valid_name(ty.text)) lx_.fail(ty.where, "expected a type name, found '" + ty.text + "'");
        if (untyped == out.size()) lx_.fail(t.where, "expected names before '-'");
        for (std::size_t i = untyped; i < out.size(); ++i)
          out[i].type = ty.text, out[i].type_where = ty.where;
        untyped = out.size();
        continue;
      }
      if (variables ? !valid_variable(t.text) : !valid_name(t.text)) {
        lx_.fail(t.where, std::string("expected ") + (variables ? "a variable ?name" : "a name") +
                              ", found '" + t.text + "'");
      }
      if (!names.insert(t.text).second)
        lx_.fail(t.where, "expected distinct names, found '" + t.text + "' twice");
      out.push_back({t.text, "object", t.where, t.where});
    }
    return out;
  }
  void check_types(const Domain& d, const std::vector<TypedName>& names) {
    for (const auto& n : names) {
      if (!std::any_of(d.types.begin(), d.types.end(), [&](const TypedName& t) { return t.name == n.type; }))
        lx_.fail(n.type_where, "expected a declared type, found '" + n.type + "'");
    }
  }
  // An atom whose arguments are checked against the predicate's arity and types.
  Atom atom(const Domain& d, const std::map<std::string, std::string>& scope) {
    const Token o = lx_.peek();
    open();
    return atom_after_open(d, scope, o.where);
  }
  Atom ground_atom(const Domain& d, const std::map<std::string, std::string>& objects) {
    return atom(d, objects);
  }
  // (and a b (not c)) | a | () ; returns positive and negated atoms.
  std::pair<std::vector<Atom>, std::vector<Atom>> conjunction(const Domain& d,
                                                              const std::map<std::string, std::string>& scope,
                                                              bool allow_not) {
    std::vector<Atom> pos, neg;
    const Token o = lx_.peek();
    if (o.kind != Token::Open) lx_.fail(o.where, "expected '(', found " + describe(o));
    // Look at the head without consuming the atom.
    lx_.next();
    const Token head = lx_.peek();
    if (head.kind == Token::Close) {
      lx_.next();
      return {pos, neg};
    }
    if (head.kind == Token::Symbol && head.text == "and") {
      lx_.next();
      while (lx_.peek().kind == Token::Open) {
        auto [p, n] = literal(d, scope, allow_not);
        pos.insert(pos.end(), p.begin(), p.end());
        neg.insert(neg.end(), n.begin(), n.end());
      }
      close();
      return {pos, neg};
    }
    // a single literal: we consumed '(' already
    if (head.kind == Token::Symbol &&
        (head.text == "not" || head.text == "or" || head.text == "forall" || head.text == "exists" ||
         head.text == "when" || head.text == "imply" || head.text == "=")) {
      if (head.text == "not" && allow_not) {
        lx_.next();
        neg.push_back(atom(d, scope));
        close();
        return {pos, neg};
      }
      lx_.fail(head.where, "expected a conjunction of " +
                               std::string(allow_not ? "literals" : "positive atoms") + " (STRIPS), found '" +
                               head.text + "'");
    }
    pos.push_back(atom_after_open(d, scope, o.where));
    return {pos, neg};
  }
  std::pair<std::vector<Atom>, std::vector<Atom>> literal(const Domain& d,
                                                          const std::map<std::string, std::string>& scope,
                                                          bool allow_not) {
    const Token o = lx_.next();  // '('
    const Token head = lx_.peek();
    if (head.kind == Token::Symbol && head.text == "not") {
      if (!allow_not)
        lx_.fail(head.where,
                 "expected a positive atom (STRIPS has no negative preconditions or goals), found 'not'");
      lx_.next();
      Atom a = atom(d, scope);
      close();
      return {{}, {a}};
    }
    if (head.kind == Token::Symbol &&
        (head.text == "and" || head.text == "or" || head.text == "forall" || head.text == "exists" ||
         head.text == "when" || head.text == "imply" || head.text == "=")) {
      lx_.fail(head.where, "expected an atom (STRIPS), found '" + head.text + "'");
    }
    return {{atom_after_open(d, scope, o.where)}, {}};
  }
  Atom atom_after_open(const Domain& d, const std::map<std::string, std::string>& scope, Location where) {
    const Token n = symbol("a predicate name");
    const Predicate* p = d.predicate(n.text);
    if (!p) lx_.fail(n.where, "expected a declared predicate, found '" + n.text + "'");
    Atom a{n.text, {}, where, ""};
    std::vector<Location> at;
    while (lx_.peek().kind == Token::Symbol) {
      const Token t = lx_.next();
      a.args.push_back(t.text);
      at.push_back(t.where);
    }
    if (a.args.size() != p->params.size()) {
      lx_.fail(n.where, "expected " + std::to_string(p->params.size()) + " arguments for '" + p->name +
                            "', found " + std::to_string(a.args.size()));
    }
    for (std::size_t i = 0; i < a.args.size(); ++i) {
      const auto it = scope.find(a.args[i]);
      if (it == scope.end()) {
        lx_.fail(at[i], std::string(a.args[i][0] == '?' ? "expected a declared parameter"
                                                        : "expected a declared object or constant") +
                            ", found '" + a.args[i] + "'");
      }
      if (!d.is_a(it->second, p->params[i].type)) {
        lx_.fail(at[i], "expected an argument of type " + p->params[i].type + ", found '" + a.args[i] +
                            "' of type " + it->second);
      }
    }
    close();
    return a;
  }
  Action action(const Domain& d, Location where) {
    Action a;
    a.where = where;
    const Token n = symbol("an action name");
    if (!valid_name(n.text)) lx_.fail(n.where, "expected an action name, found '" + n.text + "'");
    for (const auto& x : d.actions)
      if (x.name == n.text) lx_.fail(n.where, "expected a new action name, found '" + n.text + "' again");
    a.name = n.text;
    std::map<std::string, std::string> scope;
    for (const auto& c : d.constants) scope[c.name] = c.type;
    bool pre = false, eff = false, par = false;
    while (lx_.peek().kind == Token::Symbol) {
      const Token k = lx_.next();
      if (k.text == ":parameters" && !par) {
        par = true;
        open();
        a.params = typed_list(true);
        check_types(d, a.params);
        for (const auto& p : a.params) scope[p.name] = p.type;
        close();
      } else if (k.text == ":precondition" && !pre) {
        pre = true;
        a.precondition = conjunction(d, scope, false).first;
      } else if (k.text == ":effect" && !eff) {
        eff = true;
        auto [add, del] = conjunction(d, scope, true);
        a.add = add;
        a.del = del;
      } else {
        lx_.fail(k.where, "expected :parameters, :precondition or :effect (each once), found " + k.text);
      }
    }
    if (!eff) lx_.fail(lx_.peek().where, "expected an :effect for action '" + a.name + "'");
    close();
    return a;
  }

  Lexer lx_;
};

HIFES_INLINE void write_atom(std::string& out, const Atom& a, bool upper = false)
#if HIFES_BODIES
{
  out += '(';
  out += a.predicate;
  for (const auto& x : a.args) out += ' ' + x;
  out += ')';
  if (upper)
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
}
#else
    ;
#endif
HIFES_INLINE std::string typed(const std::vector<TypedName>& v)
#if HIFES_BODIES
{
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out += (i ? " " : "") + v[i].name;
    if (i + 1 == v.size() || v[i + 1].type != v[i].type) out += " - " + v[i].type;
  }
  return out;
}
#else
    ;
#endif
HIFES_INLINE void write_comment(std::string& out, const std::string& c, const std::string& indent)
#if HIFES_BODIES
{
  if (c.empty()) return;
  std::size_t b = 0;
  while (b <= c.size()) {
    const std::size_t e = c.find('\n', b);
    out += indent + "; " + c.substr(b, e == std::string::npos ? std::string::npos : e - b) + "\n";
    if (e == std::string::npos) break;
    b = e + 1;
  }
}
#else
    ;
#endif

}  // namespace detail

/// @brief Reads a domain. @throws ParseError with source:line:column.
[[nodiscard]] inline Domain parse_domain(std::string_view text, const std::string& source = "<domain>") {
  return detail::Parser(text, source).domain();
}
/// @brief Reads a problem of @p domain. @throws ParseError with source:line:column.
[[nodiscard]] inline Problem parse_problem(std::string_view text, const Domain& domain,
                                           const std::string& source = "<problem>") {
  return detail::Parser(text, source).problem(domain);
}

/// @brief Writes @p d as PDDL that standard tools (Fast Downward, FF, VAL) read.
[[nodiscard]] HIFES_INLINE std::string to_pddl(const Domain& d)
#if HIFES_BODIES
{
  std::string out;
  detail::write_comment(out, d.comment, "");
  out += "(define (domain " + d.name + ")\n  (:requirements";
  for (const auto& r : d.requirements) out += " " + r;
  out += ")\n  (:types";
  for (const auto& t : d.types) {
    if (t.name != "object") out += "\n    " + t.name + " - " + t.type;
  }
  out += ")\n";
  if (!d.constants.empty()) out += "  (:constants " + detail::typed(d.constants) + ")\n";
  out += "  (:predicates\n";
  for (const auto& p : d.predicates) {
    detail::write_comment(out, p.comment, "    ");
    out += "    (" + p.name + (p.params.empty() ? "" : " " + detail::typed(p.params)) + ")\n";
  }
  out += "  )\n";
  for (const auto& a : d.actions) {
    out += "\n";
    detail::write_comment(out, a.comment, "  ");
    out += "  (:action " + a.name + "\n    :parameters (" + detail::typed(a.params) +
           ")\n    :precondition (and";
    for (const auto& x : a.precondition) detail::write_atom(out += "\n      ", x);
    out += ")\n    :effect (and";
    for (const auto& x : a.add) detail::write_atom(out += "\n      ", x);
    for (const auto& x : a.del) {
      out += "\n      (not ";
      detail::write_atom(out, x);
      out += ")";
    }
    out += "))\n";
  }
  out += ")\n";
  return out;
}
#else
    ;
#endif

/// @brief Writes @p p as PDDL; each fact's comment follows it on its line.
[[nodiscard]] HIFES_INLINE std::string to_pddl(const Problem& p)
#if HIFES_BODIES
{
  std::string out;
  detail::write_comment(out, p.comment, "");
  out += "(define (problem " + p.name + ")\n  (:domain " + p.domain + ")\n  (:objects";
  std::vector<TypedName> objs = p.objects;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    out += "\n    " + objs[i].name + " - " + objs[i].type;
  }
  out += ")\n  (:init";
  const auto facts = [&out](const std::vector<Atom>& v) {
    for (const auto& a : v) {
      std::string s;
      detail::write_atom(s, a);
      out += "\n    " + s;
      if (!a.comment.empty()) out += std::string(s.size() < 40 ? 40 - s.size() : 1, ' ') + "; " + a.comment;
    }
  };
  facts(p.init);
  out += "\n  )\n  (:goal (and";  // a newline first: the last fact's comment runs to the end of its line
  facts(p.goal);
  out += "\n  ))\n)\n";
  return out;
}
#else
    ;
#endif

}  // namespace hifes::pddl
