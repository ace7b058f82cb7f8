#pragma once
// A contact part's parameters as a table. A law's registry entry (normal_law.hpp) is a plain
// struct of its parameters as the user gives them; its table names each member: the Field
// (name, unit, meaning, thesis equation), whether it is a number or a named option, whether it
// is required, and which other parameter it defaults to. Every outside view of a law is built
// from this one table: the Python constructor, its signature, properties, repr and pickling;
// config files; restart files (law.normal.<name>); setup.json.
//
// Defaults are the entry struct's own member initializers. A required number starts as NaN,
// so a law built without it fails its validation naming it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace mesocontact::contact {

// One parameter of a contact part: the name the bindings, config and restart files use, its
// unit, what it is, and the thesis equation (or reference) it enters.
struct Field {
  const char* name;
  const char* unit;
  const char* meaning;
  const char* equation;
};

// The values a number may take, stated as a rule ("> 0", "in (0, 1)"): lo < x or lo <= x, and
// x < hi or x <= hi; never NaN or infinite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false, hi_closed = false;

  [[nodiscard]] constexpr bool contains(double x) const {
    return std::isfinite(x) && (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
  [[nodiscard]] std::string text() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    auto num = [](double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", x);
      return std::string(buf);
    };
    if (has_lo && has_hi)
      return "in " + std::string(lo_closed ? "[" : "(") + num(lo) + ", " + num(hi) + (hi_closed ? "]" : ")");
    if (has_lo) return (lo_closed ? ">= " : "> ") + num(lo);
    if (has_hi) return (hi_closed ? "<= " : "< ") + num(hi);
    return "finite";
  }
  // as an error message states it: "finite and > 0"
  [[nodiscard]] std::string rule() const { return text() == "finite" ? "finite" : "finite and " + text(); }
};
inline constexpr Range finite{};
inline constexpr Range positive{0.0, std::numeric_limits<double>::infinity(), false, false};
inline constexpr Range non_negative{0.0, std::numeric_limits<double>::infinity(), true, false};
// lo < x < hi; closed ends by name: interval(0, 0.9, true, false) is [0, 0.9)
constexpr Range interval(double lo, double hi, bool lo_closed = false, bool hi_closed = false) {
  return {lo, hi, lo_closed, hi_closed};
}

// A parameter's value as files and Python write it: a number, or an option's name.
using ParameterValue = std::variant<double, std::string>;

inline constexpr double required_value = std::numeric_limits<double>::quiet_NaN();

template <class P>
struct Parameter {
  Field field;
  double P::*number = nullptr;                              // a number, or
  std::string_view (*text)(const P&) = nullptr;             // a named option: its name,
  bool (*parse)(P&, std::string_view) = nullptr;            //   set from a name (false: unknown),
  std::string (*choices)() = nullptr;                       //   "a", "b" or "c"
  bool required = false;                                    // no default: the constructor needs it
  const char* same_as = nullptr;                            // default: this other parameter's value
  const char* alias = nullptr;                              // an older name restart files may hold
  Range range = finite;                                     // the values a number may take

  [[nodiscard]] constexpr bool is_option() const { return text != nullptr; }
  // This row with its valid range: number<P>(...).in(positive)
  [[nodiscard]] constexpr Parameter in(Range r) const {
    Parameter p = *this;
    p.range = r;
    return p;
  }

  [[nodiscard]] ParameterValue get(const P& p) const {
    if (is_option()) return std::string(text(p));
    return p.*number;
  }
  // Sets the value; std::invalid_argument naming the parameter when the type or name is wrong.
  void set(P& p, const ParameterValue& v, std::string_view law) const {
    if (is_option()) {
      const std::string* s = std::get_if<std::string>(&v);
      if (!s)
        throw std::invalid_argument(std::string(law) + ": " + field.name + " is a name, one of " + choices() +
                                    ", got the number " + std::to_string(std::get<double>(v)));
      if (!parse(p, *s))
        throw std::invalid_argument(std::string(law) + ": " + field.name + " must be " + choices() + ", got \"" + *s + "\"");
    } else {
      const double* x = std::get_if<double>(&v);
      if (!x)
        throw std::invalid_argument(std::string(law) + ": " + field.name + " [" + field.unit + "] is a number, got \"" +
                                    std::get<std::string>(v) + "\"");
      if (!range.contains(*x)) {
        char got[32];
        std::snprintf(got, sizeof got, "%.10g", *x);
        throw std::invalid_argument(std::string(law) + ": " + field.name + " [" + field.unit + "] must be " +
                                    range.rule() + " (" + field.meaning + "), got " + got);
      }
      p.*number = *x;
    }
  }
};

// A number parameter; `required`: it has no default.
template <class P>
constexpr Parameter<P> number(Field f, double P::*member, bool required = false, const char* same_as = nullptr) {
  Parameter<P> p{f};
  p.number = member, p.required = required, p.same_as = same_as;
  return p;
}

// A named option stored as the enum `member`, spelled by the ValueNames table `names`
// (value_names.hpp).
template <class P, auto Member, const auto& Names>
struct OptionAccess {
  static std::string_view text(const P& p) { return Names(p.*Member); }
  static bool parse(P& p, std::string_view s) {
    const auto v = Names.parse(s);
    if (!v) return false;
    p.*Member = *v;
    return true;
  }
  static std::string choices() { return Names.choices(); }
};
template <class P, auto Member, const auto& Names>
constexpr Parameter<P> option(Field f) {
  using A = OptionAccess<P, Member, Names>;
  Parameter<P> p{f};
  p.text = &A::text, p.parse = &A::parse, p.choices = &A::choices;
  return p;
}

// ---- what any entry with a parameters() table gets (normal laws, tangential parts) ----

// A table row as data, for a part known by name only (restart and config readers, help).
struct ParameterInfo {
  Field field;
  bool option = false;
  bool required = false;
  const char* same_as = nullptr;  // defaults to this other parameter's value
  const char* alias = nullptr;    // an older name restart files may hold
  std::string choices;            // an option's names, "a" or "b"
  ParameterValue default_value;   // the entry's member initializer (NaN when required)
  Range range;                    // a number's valid values
};
using ParameterValues = std::vector<std::pair<std::string, ParameterValue>>;

namespace table {

template <class E>
const Parameter<E>* find(std::string_view key) {
  static constexpr auto rows = E::parameters();
  for (const auto& p : rows)
    if (key == p.field.name) return &p;
  return nullptr;
}
template <class E>
std::string names() {
  std::string s;
  for (const auto& p : E::parameters()) s.append(s.empty() ? "" : ", ").append(p.field.name);
  return s;
}
template <class E>
std::vector<ParameterInfo> infos() {
  std::vector<ParameterInfo> out;
  for (const auto& p : E::parameters())
    out.push_back({p.field, p.is_option(), p.required, p.same_as, p.alias, p.is_option() ? p.choices() : "", p.get(E{}),
                   p.range});
  return out;
}
// Every parameter's value, in table order (the constructor's arguments).
template <class E>
ParameterValues values(const E& e) {
  ParameterValues out;
  for (const auto& p : E::parameters()) out.emplace_back(p.field.name, p.get(e));
  return out;
}
// The row named `key`, or std::invalid_argument listing the names there are.
template <class E>
const Parameter<E>& row(std::string_view key) {
  if (const Parameter<E>* p = find<E>(key)) return *p;
  throw std::invalid_argument(std::string(E::class_name) + " has no parameter \"" + std::string(key) +
                              "\"; its parameters: " + names<E>());
}
template <class E>
ParameterValue value(const E& e, std::string_view key) {
  return row<E>(key).get(e);
}
// The entry with the given values, the others at their defaults (not yet validated).
// std::invalid_argument for an unknown or missing parameter or a value of the wrong type.
template <class E>
E build(const ParameterValues& given) {
  E e{};
  for (const auto& [key, v] : given) row<E>(key).set(e, v, E::class_name);
  for (const auto& p : E::parameters()) {
    bool given_here = false;
    for (const auto& g : given) given_here = given_here || g.first == p.field.name;
    if (given_here) continue;
    if (p.required)
      throw std::invalid_argument(std::string(E::class_name) + " needs " + p.field.name + " [" + p.field.unit + "] (" +
                                  p.field.meaning + ")");
    if (p.same_as) p.set(e, find<E>(p.same_as)->get(e), E::class_name);
  }
  return e;
}
// The shortest decimal that reads back as x.
inline std::string shortest(double x) {
  for (int prec = 6; prec <= 17; ++prec) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x || !std::isfinite(x)) return buf;
  }
  return std::to_string(x);
}
// "Luding(k1=100, kp=500, ...)": the constructor call that rebuilds the entry.
inline std::string describe(const char* class_name, const ParameterValues& values) {
  std::string s = std::string(class_name) + "(";
  bool first = true;
  for (const auto& [key, v] : values) {
    s.append(first ? "" : ", ").append(key).append("=");
    first = false;
    if (const double* x = std::get_if<double>(&v)) s += shortest(*x);
    else s.append("'").append(std::get<std::string>(v)).append("'");
  }
  return s + ")";
}

}  // namespace table

}  // namespace mesocontact::contact
