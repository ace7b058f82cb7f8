#pragma once
// A set-up's field table (bulk/setup_field.hpp) as Python sees it: an attribute per field with
// its meaning and unit as the docstring, the table as a list of dicts, and the fields' state for
// pickling. The nested "geometry.*" fields are the geometry object's own attributes.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mesocontact/bulk/setup_field.hpp"

namespace mesocontact::bindings {

namespace py = pybind11;

template <class Setup>
bool is_nested(const bulk::SetupFieldOf<Setup>& f) {
  return std::holds_alternative<std::pair<bulk::Geometry Setup::*, double bulk::Geometry::*>>(f.member);
}

// One read-write attribute per field of the table.
template <class Setup, class Class>
void def_fields(Class& cls, const std::vector<bulk::SetupFieldOf<Setup>>& fields) {
  for (const auto& f : fields) {
    if (is_nested(f)) continue;
    const std::string doc = std::string(f.meaning) + (*f.unit ? std::string(" [") + f.unit + "]" : std::string());
    std::visit([&](auto m) {  // (pybind11 copies a property's docstring)
      if constexpr (!std::is_same_v<decltype(m), std::pair<bulk::Geometry Setup::*, double bulk::Geometry::*>>)
        cls.def_readwrite(f.name, m, doc.c_str());
    }, f.member);
  }
}

// The table: name, unit, meaning, type and valid range of each field.
template <class Setup>
py::list field_table(const std::vector<bulk::SetupFieldOf<Setup>>& fields) {
  using namespace pybind11::literals;
  py::list out;
  for (const auto& f : fields) {
    const bulk::FieldType t = f.type();
    out.append(py::dict("name"_a = f.name, "unit"_a = f.unit, "meaning"_a = f.meaning, "type"_a = f.type_name(),
                        "range"_a = t == bulk::FieldType::text      ? std::string("text")
                                    : t == bulk::FieldType::integer ? std::string("an integer ") + f.range.text()
                                                                    : f.range.text()));
  }
  return out;
}

// {name: value} of the fields that are not nested (pickling).
template <class Setup>
py::dict fields_state(const std::vector<bulk::SetupFieldOf<Setup>>& fields, const Setup& s) {
  py::dict d;
  for (const auto& f : fields) {
    if (is_nested(f)) continue;
    std::visit([&](auto m) {
      if constexpr (!std::is_same_v<decltype(m), std::pair<bulk::Geometry Setup::*, double bulk::Geometry::*>>)
        d[f.name] = py::cast(s.*m);
    }, f.member);
  }
  return d;
}

// The inverse of fields_state: every field must be there (ValueError naming the first missing).
template <class Setup>
void set_fields_state(const std::vector<bulk::SetupFieldOf<Setup>>& fields, Setup& s, const py::dict& d) {
  for (const auto& f : fields) {
    if (is_nested(f)) continue;
    if (!d.contains(f.name)) throw std::invalid_argument(std::string("a pickled set-up without its field ") + f.name);
    std::visit([&](auto m) {
      if constexpr (!std::is_same_v<decltype(m), std::pair<bulk::Geometry Setup::*, double bulk::Geometry::*>>)
        s.*m = d[f.name].template cast<std::remove_reference_t<decltype(s.*m)>>();
    }, f.member);
  }
}

}  // namespace mesocontact::bindings
