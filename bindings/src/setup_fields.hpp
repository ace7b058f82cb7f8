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

// fn(the member pointer) for a field that is a member of the set-up itself; nothing for a nested
// (geometry.*) one.
template <class Setup, class Fn>
void with_own_member(const bulk::SetupFieldOf<Setup>& f, Fn&& fn) {
  std::visit([&](auto m) {
    if constexpr (!std::is_same_v<decltype(m), bulk::GeometryMember<Setup>>) fn(m);
  }, f.member);
}

// One read-write attribute per field of the table.
template <class Setup, class Class>
void def_fields(Class& cls, const std::vector<bulk::SetupFieldOf<Setup>>& fields) {
  for (const auto& f : fields) {
    const std::string doc = std::string(f.meaning) + (*f.unit ? std::string(" [") + f.unit + "]" : std::string());
    with_own_member(f, [&](auto m) { cls.def_readwrite(f.name, m, doc.c_str()); });  // (pybind11 copies the doc)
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
  for (const auto& f : fields) with_own_member(f, [&](auto m) { d[f.name] = py::cast(s.*m); });
  return d;
}

// The inverse of fields_state: every field must be there (ValueError naming the first missing).
template <class Setup>
void set_fields_state(const std::vector<bulk::SetupFieldOf<Setup>>& fields, Setup& s, const py::dict& d) {
  for (const auto& f : fields)
    with_own_member(f, [&](auto m) {
      if (!d.contains(f.name)) throw std::invalid_argument(std::string("a pickled set-up without its field ") + f.name);
      s.*m = d[f.name].template cast<std::remove_reference_t<decltype(s.*m)>>();
    });
}

}  // namespace mesocontact::bindings
