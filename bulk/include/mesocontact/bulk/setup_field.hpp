#pragma once
// A field of a set-up (a ring shear, an agglomerate test) as config files, the bindings and
// setup.json name it: unit, meaning, the values it may take and the member it is. One table per
// set-up is the source of every layer that lists the fields: the validation (check_fields),
// setup.json (detail::field_json), the Python attributes and pickling, the config keys and
// `--keys`.
// Adding a field is its member and its row; nothing restates a name or a range.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mesocontact/bulk/simulation.hpp"
#include "mesocontact/contact/parameter.hpp"

namespace mesocontact::bulk {

enum class FieldType : unsigned char { number, integer, text, numbers };

// The member a field is: a number, an integer, a text, a list of numbers, or a number of the
// set-up's geometry (the ring shear's "geometry.*" fields).
template <class Setup>
using GeometryMember = std::pair<Geometry Setup::*, double Geometry::*>;  // s.*first .* second
template <class Setup>
using FieldMember = std::variant<double Setup::*, int Setup::*, std::uint64_t Setup::*, std::string Setup::*,
                                 std::vector<double> Setup::*, GeometryMember<Setup>>;

template <class Setup>
struct SetupFieldOf {
  using Type = FieldType;
  const char* name;
  const char* unit;
  const char* meaning;
  FieldMember<Setup> member;
  contact::Range range = contact::finite;  // of the number, or of each of the numbers (not of a text)

  [[nodiscard]] Type type() const {
    return std::visit([](auto m) {
      using M = decltype(m);
      if constexpr (std::is_same_v<M, std::string Setup::*>) return Type::text;
      else if constexpr (std::is_same_v<M, std::vector<double> Setup::*>) return Type::numbers;
      else if constexpr (std::is_same_v<M, int Setup::*> || std::is_same_v<M, std::uint64_t Setup::*>) return Type::integer;
      else return Type::number;
    }, member);
  }
  // "number", "integer", "text" or "numbers" (the bindings' and config's names)
  [[nodiscard]] const char* type_name() const {
    switch (type()) {
      case Type::integer: return "integer";
      case Type::text: return "text";
      case Type::numbers: return "numbers";
      default: return "number";
    }
  }
  // A number's or an integer's value (a text or a list: std::logic_error).
  [[nodiscard]] double get(const Setup& s) const {
    return std::visit([&](auto m) -> double {
      using M = decltype(m);
      if constexpr (std::is_same_v<M, GeometryMember<Setup>>) return (s.*(m.first)).*(m.second);
      else if constexpr (std::is_same_v<M, std::string Setup::*> || std::is_same_v<M, std::vector<double> Setup::*>)
        throw std::logic_error(std::string("bulk: the set-up field ") + name + " is not a number");
      else return static_cast<double>(s.*m);
    }, member);
  }
};

// The member of a field, typed: `member_of<std::string>(f, s)` (std::bad_variant_access if it is
// another kind).
template <class T, class Setup>
[[nodiscard]] const T& member_of(const SetupFieldOf<Setup>& f, const Setup& s) {
  return s.*std::get<T Setup::*>(f.member);
}

// Each field's value against its range (std::invalid_argument naming the field, the rule and the
// value; "bulk: " leads the message).
template <class Setup>
void check_fields(const std::vector<SetupFieldOf<Setup>>& fields, const Setup& s) {
  auto refuse = [](const SetupFieldOf<Setup>& f, double x, const std::string& which) {
    char got[40];
    std::snprintf(got, sizeof got, "%.10g", x);
    throw std::invalid_argument(std::string("bulk: ") + f.name + which + (*f.unit ? std::string(" [") + f.unit + "]" : "") +
                                " must be " + f.range.rule() + " (" + f.meaning + "), got " + got);
  };
  for (const auto& f : fields) {
    switch (f.type()) {
      case FieldType::text: break;
      case FieldType::numbers: {
        const std::vector<double>& xs = member_of<std::vector<double>>(f, s);
        for (std::size_t k = 0; k < xs.size(); ++k)
          if (!f.range.contains(xs[k])) refuse(f, xs[k], "[" + std::to_string(k) + "]");
        break;
      }
      default: {
        const double x = f.get(s);
        if (!f.range.contains(x)) refuse(f, x, "");
      }
    }
  }
}

}  // namespace mesocontact::bulk
