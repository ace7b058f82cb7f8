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
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

namespace mesocontact::contact {

// One parameter of a contact part: the name the bindings, config and restart files use, its
// unit, what it is, and the thesis equation (or reference) it enters.
struct Field {
  const char* name;
  const char* unit;
  const char* meaning;
  const char* equation;
};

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

  [[nodiscard]] constexpr bool is_option() const { return text != nullptr; }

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

}  // namespace mesocontact::contact
