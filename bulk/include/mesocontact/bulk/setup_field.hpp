#pragma once
// A field of a set-up (a ring shear, an agglomerate test) as config files, the bindings and
// setup.json name it: unit, meaning and the values it may take, with the getter the one
// validation (check_fields) reads. One table per set-up; nothing restates a range.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesocontact/contact/parameter.hpp"

namespace mesocontact::bulk {

enum class FieldType : unsigned char { number, integer, text, numbers };

template <class Setup>
struct SetupFieldOf {
  using Type = FieldType;
  const char* name;
  const char* unit;
  const char* meaning;
  Type type = Type::number;
  contact::Range range = contact::finite;            // of the number, or of each of the numbers
  double (*get)(const Setup&) = nullptr;              // a number's (or integer's) value
  std::vector<double> (*get_list)(const Setup&) = nullptr;  // numbers: the list
};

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
    if (f.get) {
      const double x = f.get(s);
      if (!f.range.contains(x)) refuse(f, x, "");
    }
    if (f.get_list) {
      const std::vector<double> xs = f.get_list(s);
      for (std::size_t k = 0; k < xs.size(); ++k)
        if (!f.range.contains(xs[k])) refuse(f, xs[k], "[" + std::to_string(k) + "]");
    }
  }
}

}  // namespace mesocontact::bulk
