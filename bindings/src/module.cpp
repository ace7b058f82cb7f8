// The compiled part of the Python package `mesocontact` (mesocontact._core).
// Laws, pairs, single collisions, sweeps and the closed forms of chapter 3; the
// Python package around it (bindings/python/mesocontact) adds calibration,
// re-tuning, figures and the command line. Units are SI throughout.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <sstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <algorithm>
#include <tuple>
#include <variant>
#include <string>
#include <vector>

#include "interrupt.hpp"
#include "law.hpp"
#include "mesocontact/analytics/closed_forms.hpp"
#include "mesocontact/analytics/hertz.hpp"
#include "mesocontact/collision/collision.hpp"
#include "mesocontact/contact/rolling_torsion.hpp"
#include "mesocontact/contact/tangential.hpp"
#include "mesocontact/version.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace mesocontact;
using bindings::Law;
using bindings::Model;
using contact::Pair;

namespace {

[[noreturn]] void value_error(const std::string& what) { throw std::invalid_argument(what); }

contact::Luding::Interpolation interpolation_of(const std::string& name) {
  const auto i = contact::interpolation_names.parse(name);
  if (!i) value_error("interpolation must be " + contact::interpolation_names.choices() + ", got \"" + name + "\"");
  return *i;
}
collision::Method method_of(const std::string& name) {
  if (name == "cvode") return collision::Method::cvode;
  if (name == "exact") return collision::Method::exact;
  if (name == "verlet") return collision::Method::verlet;
  value_error("method must be \"auto\", \"cvode\", \"exact\" or \"verlet\", got \"" + name + "\"");
}

// "auto": the best method the law allows, exact for the piecewise-linear laws, CVODE otherwise.
std::string resolved_method(const std::string& method, const Law& law) {
  if (method != "auto") return method;
  return law.piecewise_linear() ? "exact" : "cvode";
}

collision::Options options_of(const std::string& method, double rtol, double atol, std::optional<double> dt,
                              double phase, bool record, long max_steps) {
  collision::Options o;
  o.max_steps = max_steps;
  o.method = method_of(method);
  // checked whichever method runs: a tolerance the method ignores is still a caller's mistake when invalid
  if (!(std::isfinite(rtol) && rtol > 0.0)) value_error("rtol must be finite and > 0 (CVODE's relative tolerance), got " + std::to_string(rtol));
  if (!(std::isfinite(atol) && atol > 0.0)) value_error("atol must be finite and > 0 (CVODE's absolute tolerance [m, m/s]), got " + std::to_string(atol));
  o.rtol = rtol;
  o.atol = atol;
  o.phase = phase;
  o.record = record;
  if (o.method == collision::Method::verlet) {
    if (!dt) value_error("method=\"verlet\" needs a time step dt [s] (e.g. law.time_step(pair))");
    o.dt = *dt;
  } else if (dt) {
    value_error("dt is the time step of method=\"verlet\"; method=\"" + method + "\" locates every switch itself");
  }
  return o;
}

template <class F>
auto visit_model(const Law& law, const Pair& pair, F&& f) {
  const Model m = law.model(pair);
  return std::visit(std::forward<F>(f), m);
}

// ---- trajectories and sweep results as numpy arrays ----
struct Trajectory {
  py::array_t<double> t, delta, v, force, kinetic, potential, available;
};

Trajectory trajectory_of(const std::vector<collision::Sample>& s) {
  const auto n = static_cast<py::ssize_t>(s.size());
  Trajectory tr{py::array_t<double>(n), py::array_t<double>(n), py::array_t<double>(n), py::array_t<double>(n),
                py::array_t<double>(n), py::array_t<double>(n), py::array_t<double>(n)};
  auto t = tr.t.mutable_unchecked<1>(), d = tr.delta.mutable_unchecked<1>(), v = tr.v.mutable_unchecked<1>(),
       f = tr.force.mutable_unchecked<1>(), k = tr.kinetic.mutable_unchecked<1>(),
       p = tr.potential.mutable_unchecked<1>(), a = tr.available.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& x = s[static_cast<std::size_t>(i)];
    t(i) = x.t, d(i) = x.delta, v(i) = x.v, f(i) = x.force, k(i) = x.kinetic, p(i) = x.potential,
    a(i) = x.available;
  }
  return tr;
}

struct SweepResult {
  py::array_t<double> v, e, e_i, e_n, e_o, delta_max, delta_stick, contact_time;
  py::array_t<bool> stuck;
  py::array_t<int> switches;
};

SweepResult sweep_result_of(const std::vector<double>& velocities, const std::vector<collision::Result>& r) {
  const auto n = static_cast<py::ssize_t>(r.size());
  SweepResult out;
  auto make = [n](py::array_t<double>& a, auto field) {
    a = py::array_t<double>(n);
    auto m = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) m(i) = field(static_cast<std::size_t>(i));
  };
  make(out.v, [&](std::size_t i) { return velocities[i]; });
  make(out.e, [&](std::size_t i) { return r[i].e; });
  make(out.e_i, [&](std::size_t i) { return r[i].e_i; });
  make(out.e_n, [&](std::size_t i) { return r[i].e_n; });
  make(out.e_o, [&](std::size_t i) { return r[i].e_o; });
  make(out.delta_max, [&](std::size_t i) { return r[i].delta_max; });
  make(out.delta_stick, [&](std::size_t i) { return r[i].delta_stick; });
  make(out.contact_time, [&](std::size_t i) { return r[i].contact_time; });
  out.stuck = py::array_t<bool>(n);
  out.switches = py::array_t<int>(n);
  auto s = out.stuck.mutable_unchecked<1>();
  auto w = out.switches.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    s(i) = r[static_cast<std::size_t>(i)].stuck;
    w(i) = r[static_cast<std::size_t>(i)].switches;
  }
  return out;
}

std::vector<double> velocities_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& v) {
  if (v.ndim() > 1) value_error("impact velocities must be a scalar or a 1-d array, got " + std::to_string(v.ndim()) + " dimensions");
  const double* p = v.data();
  return {p, p + v.size()};
}

// ---- laws ----
// The Python class of each registered law (contact/normal_law.hpp): a view of Law
// (contact::NormalLaw) whose constructor, signature, properties, repr and docstring all come
// from the law's parameter table. A law's own closed forms are added to its class below.
template <class E>
struct LawOf : Law {};

py::object to_python(const contact::ParameterValue& v) {
  if (const double* x = std::get_if<double>(&v)) return py::float_(*x);
  return py::str(std::get<std::string>(v));
}

py::dict as_dict(const contact::ParameterValues& values) {
  py::dict d;
  for (const auto& [k, v] : values) d[py::str(k)] = to_python(v);
  return d;
}
py::list field_list(const std::vector<contact::ParameterInfo>& table) {
  py::list out;
  for (const auto& p : table)
    out.append(py::dict("name"_a = p.field.name, "unit"_a = p.field.unit, "meaning"_a = p.field.meaning,
                        "equation"_a = p.field.equation, "range"_a = p.option ? "one of " + p.choices : p.range.text()));
  return out;
}
// One read-only property per table row, its value got by value_of(object, name).
template <class Class, class ValueOf>
void add_parameter_properties(Class& c, const std::vector<contact::ParameterInfo>& table, ValueOf value_of) {
  for (const auto& p : table) {
    const std::string name = p.field.name;
    const std::string doc = std::string(p.field.meaning) + (*p.field.unit ? " [" + std::string(p.field.unit) + "]" : "");
    c.def_property_readonly(name.c_str(), [name, value_of](const typename Class::type& x) { return to_python(value_of(x, name)); },
                            doc.c_str());
  }
}

// repr(x), cut to 60 characters
std::string short_repr(py::handle x) {
  std::string r = py::str(py::repr(x));
  return r.size() > 60 ? r.substr(0, 57) + "..." : r;
}

contact::ParameterValue from_python(py::handle x, const contact::ParameterInfo& p, const std::string& law) {
  const std::string what = law + ": " + p.field.name;
  if (p.option) {
    if (!py::isinstance<py::str>(x)) value_error(what + " must be " + p.choices + ", got " + short_repr(x));
    return x.cast<std::string>();
  }
  if (py::isinstance<py::bool_>(x) || py::isinstance<py::str>(x) || x.is_none())
    value_error(what + " [" + p.field.unit + "] must be a number, got " + short_repr(x));
  const double d = PyFloat_AsDouble(x.ptr());  // floats, ints, numpy scalars
  if (d == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    value_error(what + " [" + p.field.unit + "] must be a number, got " + short_repr(x));
  }
  return d;
}

std::string parameter_list(const std::vector<contact::ParameterInfo>& table) {
  std::string s;
  for (const auto& p : table) s.append(s.empty() ? "" : ", ").append(p.field.name);
  return s;
}

// Positional arguments in table order, then keywords; None for a parameter that defaults to
// another's value means that default.
contact::ParameterValues values_from_arguments(const std::string& cls, const std::vector<contact::ParameterInfo>& table,
                                               const py::args& args, const py::kwargs& kwargs) {
  if (args.size() > table.size())
    value_error(cls + " takes at most " + std::to_string(table.size()) + " parameters (" + parameter_list(table) +
                "), got " + std::to_string(args.size()) + " positional");
  contact::ParameterValues given;
  for (std::size_t i = 0; i < args.size(); ++i) given.emplace_back(table[i].field.name, from_python(args[i], table[i], cls));
  for (const auto& [k, v] : kwargs) {
    const std::string key = py::str(k);
    const auto p = std::find_if(table.begin(), table.end(), [&](const auto& q) { return key == q.field.name; });
    if (p == table.end()) value_error(cls + " has no parameter '" + key + "'; its parameters: " + parameter_list(table));
    if (static_cast<std::size_t>(p - table.begin()) < args.size())
      value_error(cls + ": " + key + " given both by position and by name");
    if (v.is_none() && p->same_as) continue;
    given.emplace_back(key, from_python(v, *p, cls));
  }
  return given;
}

// The numpy-style docstring and the inspect.Signature of a constructor, from its table.
std::string table_docstring(const char* doc, const std::vector<contact::ParameterInfo>& table,
                            const std::string& footer) {
  std::ostringstream s;
  // (no "Luding(k1, ...)" line: help() shows the signature from __signature__ already)
  s << doc << "\n\nParameters\n----------\n";
  for (const auto& p : table) {
    s << p.field.name << " : " << (p.option ? "str" : "float") << (p.required ? "" : ", optional") << "\n    "
      << p.field.meaning;
    if (*p.field.unit && std::string(p.field.unit) != "1") s << " [" << p.field.unit << "]";
    s << " (" << p.field.equation << ").";
    if (p.option) s << " One of " << p.choices << ".";
    else if (p.range.text() != "finite") s << " Valid: " << p.range.text() << ".";
    if (p.same_as) s << " Default: the value of " << p.same_as << ".";
    else if (!p.required) s << " Default: " << std::string(py::str(py::repr(to_python(p.default_value)))) << ".";
    s << "\n";
  }
  s << "\n" << footer;
  return s.str();
}
py::object table_signature(const std::vector<contact::ParameterInfo>& table) {
  const py::module_ inspect = py::module_::import("inspect");
  const py::object Parameter = inspect.attr("Parameter");
  py::list params;
  for (const auto& p : table) {
    py::object dflt = p.required ? Parameter.attr("empty") : p.same_as ? py::none() : to_python(p.default_value);
    params.append(Parameter(p.field.name, Parameter.attr("POSITIONAL_OR_KEYWORD"), "default"_a = dflt));
  }
  return inspect.attr("Signature")(params);
}

template <class E>
py::class_<LawOf<E>, Law> bind_law(py::module_& m) {
  const Law unset = Law::unset(E::name);
  const std::string footer = std::string("The law is a value: collide, sweep and a bulk run (mesocontact.Contact) take it; its\n"
                                         "registry name '") + E::name + "' is how config and restart files name it.";
  py::class_<LawOf<E>, Law> c(m, E::class_name, table_docstring(E::doc, unset.parameters(), footer).c_str());
  c.def(py::init([](const py::args& args, const py::kwargs& kwargs) {
    LawOf<E> l;
    static_cast<Law&>(l) = Law::build(E::name, values_from_arguments(E::class_name, contact::table::infos<E>(), args, kwargs));
    return l;
  }));
  add_parameter_properties(c, unset.parameters(), [](const Law& l, const std::string& n) { return l.value(n); });
  c.attr("__signature__") = table_signature(unset.parameters());
  return c;
}

// A part of a contact model (contact/tangential.hpp, contact/rolling_torsion.hpp) as a Python
// value class from its table: constructor, signature, docstring, properties, repr, ==, pickling.
template <class E>
void bind_part(py::module_& m) {
  const auto table = contact::table::infos<E>();
  py::class_<E> c(m, E::class_name,
                  table_docstring(E::doc, table, "mc.Contact(normal=..., tangential=...) takes it.").c_str());
  auto make = [](const contact::ParameterValues& given) {
    E e = contact::table::build<E>(given);
    e.validate();
    return e;
  };
  c.def(py::init([make](const py::args& args, const py::kwargs& kwargs) {
    return make(values_from_arguments(E::class_name, contact::table::infos<E>(), args, kwargs));
  }));
  add_parameter_properties(c, table, [](const E& e, const std::string& n) { return contact::table::value(e, n); });
  c.def_property_readonly("parameters", [](const E& e) { return as_dict(contact::table::values(e)); },
                          "The constructor arguments as a dict.");
  c.def_property_readonly("fields", [](const E&) { return field_list(contact::table::infos<E>()); },
                          "The field table: each parameter's name, unit, meaning and the thesis equation it enters.");
  c.def("__repr__", [](const E& e) { return contact::table::describe(E::class_name, contact::table::values(e)); });
  c.def("__eq__", [](const E& a, py::object b) {
    return py::isinstance<E>(b) && contact::table::values(a) == contact::table::values(b.cast<const E&>());
  });
  c.def("__hash__", [](const E& e) { return py::hash(py::str(contact::table::describe(E::class_name, contact::table::values(e)))); });
  c.def(py::pickle([](const E& e) { return as_dict(contact::table::values(e)); }, [make](const py::dict& d) {
    return make(values_from_arguments(E::class_name, contact::table::infos<E>(), py::args(), py::kwargs(d)));
  }));
  c.attr("__signature__") = table_signature(table);
  c.attr("field_table") = field_list(table);  // the same table on the class (config keys, docs)
}
template <class... E>
auto bind_laws(py::module_& m, std::variant<E...>*) {
  return std::tuple<py::class_<LawOf<E>, Law>...>(bind_law<E>(m)...);
}

// A Hertz law's closed form f(model, pair, v), element-wise over impact speeds v, as a method.
const contact::Hertz hertz_model(const Law& l, const Pair& p) {
  (void)l.as<contact::HertzLaw>();
  return std::get<contact::Hertz>(l.model(p));
}
template <class F>
auto at_speeds(F f) {
  return [f](const Law& l, const Pair& p, py::object v) {
    const contact::Hertz h = hertz_model(l, p);
    return py::vectorize([f, h, p](double x) { return f(h, p, x); })(v);
  };
}

const contact::Luding& luding_of(const Model& m) { return std::get<contact::LudingModel>(m).elastic(); }

void require_elasto_plastic(const Law& l, const char* what) {
  if (!l.is<contact::LudingLaw>())
    value_error(std::string(what) + " exists for the elasto-plastic Luding law only (a " + l.describe() +
                " has no plastic limit)");
}
// k1, the limit (or constant unloading) stiffness and kc of the hysteretic laws (eq. 3.26).
struct Hysteresis {
  double k1, kp, kc;
};
Hysteresis hysteresis_of(const Law& l, const char* what) {
  if (const auto* w = std::get_if<contact::WaltonBraunLaw>(&l.law)) return {w->k1, w->k2, 0.0};
  if (const auto* u = std::get_if<contact::LudingLaw>(&l.law)) return {u->k1, u->kp, u->kc};
  value_error(std::string(what) + " is defined for the hysteretic laws (Luding, WaltonBraun), not for " + l.describe());
}

// Element-wise closed forms over numpy arrays (scalars stay scalars). As in scipy.special, an
// element outside a form's domain (the form throws std::domain_error: no sticking, eta <= 1,
// over-damped, ...) gives NaN instead of failing the whole array; invalid parameters (a
// negative stiffness, a bad interpolation name) still raise ValueError.
template <class R, class... A>
auto vec_of(R (*f)(A...)) {
  if constexpr (std::is_floating_point_v<R>) {
    return py::vectorize([f](A... a) -> R {
      try {
        return f(a...);
      } catch (const std::domain_error&) {
        return std::numeric_limits<R>::quiet_NaN();
      }
    });
  } else {
    return py::vectorize(f);
  }
}
template <class F>
auto vec(F f) {
  return vec_of(+f);  // a function pointer (captureless lambdas convert)
}
// Whether f is inside its domain at the element: the predicate that goes with a closed form
// (the form's own rule, not a second copy of it).
template <class R, class... A>
auto domain_of(R (*f)(A...)) {
  return py::vectorize([f](A... a) -> bool {
    try {
      return std::isfinite(static_cast<double>(f(a...)));
    } catch (const std::domain_error&) {
      return false;
    }
  });
}

}  // namespace

py::object mesocontact::bindings::law_object(const Law& law) {
  return std::visit([&](const auto& e) {
    LawOf<std::decay_t<decltype(e)>> x;
    static_cast<Law&>(x) = law;
    return py::cast(x);
  }, law.law);
}

void bind_bulk(py::module_& root);  // bulk.cpp
void bind_cg(py::module_& root);    // cg.cpp
void bind_agglomerate(py::module_& root);  // agglomerate.cpp

namespace {
// The sections of the module, each bound by one function.
void bind_pair(py::module_& m) {
  py::class_<Pair>(m, "Pair", R"doc(
Two spheres colliding head-on.

Pair(radius, density)                       equal spheres, radius a [m], density rho [kg/m^3]
Pair(radius=(a1, a2), density=(rho1, rho2)) unequal spheres
Pair.from_reduced(reduced_mass, reduced_radius)

reduced_mass m_r = m1 m2/(m1+m2) [kg]; reduced_radius r12 = 2 a1 a2/(a1+a2) [m]
(the radius that sets d_max^p, eq. 3.11).)doc")
      .def(py::init([](py::object radius, py::object density) {
             auto pairs = [](py::object o, const char* name) -> std::pair<double, double> {
               const std::string rule = std::string(name) + " must be one number or a pair (" + name + "1, " + name + "2)";
               try {
                 if (py::isinstance<py::tuple>(o) || py::isinstance<py::list>(o)) {
                   auto seq = o.cast<std::vector<double>>();
                   if (seq.size() != 2) value_error(rule);
                   return {seq[0], seq[1]};
                 }
                 if (py::isinstance<py::str>(o) || o.is_none()) throw py::cast_error();
                 const double x = o.cast<double>();
                 return {x, x};
               } catch (const py::cast_error&) {
                 value_error(rule + ", got " + std::string(py::str(py::repr(o))));
               }
             };
             const auto [a1, a2] = pairs(radius, "radius");
             const auto [r1, r2] = pairs(density, "density");
             return Pair::spheres(a1, r1, a2, r2);
           }),
           "radius"_a, "density"_a)
      .def_static("from_reduced", [](double mr, double r12) { return Pair(mr, r12); }, "reduced_mass"_a,
                  "reduced_radius"_a, "A pair given directly by m_r [kg] and r12 [m].")
      .def_readonly("reduced_mass", &Pair::reduced_mass, "m_r [kg]")
      .def_readonly("reduced_radius", &Pair::reduced_radius, "r12 = 2 a1 a2/(a1+a2) [m]")
      .def("__repr__", [](const Pair& p) {
        std::ostringstream s;
        s.precision(6);
        s << "Pair(reduced_mass=" << p.reduced_mass << ", reduced_radius=" << p.reduced_radius << ")";
        return s.str();
      });
}

// The law base class, one class per registered law (and per part), and the laws' own closed forms.
void bind_law_classes(py::module_& m) {
  py::class_<Law> law(m, "Law", "A normal contact law (base class): parameters, not yet bound to a pair.");
  law.def_property_readonly("parameters", [](const Law& l) { return as_dict(l.values()); },
                            "The constructor arguments as a dict: type(law)(**law.parameters) rebuilds the law.")
      .def_property_readonly("fields", [](const Law& l) { return field_list(l.parameters()); },
                             "The field table: each parameter's name, unit, meaning and the thesis equation it enters.")
      .def_property_readonly("registry_name", [](const Law& l) { return std::string(l.name()); },
                             "The law's name in config and restart files (law.normal = ...).")
      .def_property_readonly("piecewise_linear", &Law::piecewise_linear,
                             "Whether the force is linear in (d, v) on each branch (what method=\"exact\" needs).")
      .def("time_step", [](const Law& l, const Pair& p, double steps, std::optional<double> v) {
             return visit_model(l, p, [&](const auto& mod) {
               if constexpr (contact::PiecewiseLinear<std::decay_t<decltype(mod)>>) {
                 if (v) value_error("time_step: v is for the Hertz law, whose contact time depends on the impact speed");
                 return analytics::time_step(mod.elastic().stiffest_stiffness(), p.reduced_mass, steps);
               } else {
                 if (!v) value_error("time_step: the Hertz contact time depends on the impact speed: pass v [m/s], the fastest impact expected");
                 if (!(steps > 0.0)) value_error("time_step: steps_per_contact must be > 0");
                 return analytics::hertz::contact_time(mod, p, *v) / steps;
               }
             });
           }, "pair"_a, "steps_per_contact"_a = 50.0, "v"_a = py::none(),
           "Explicit DEM time step t_c/steps [s]: t_c = pi sqrt(m_r/k) of the stiffest branch, or for\n"
           "Hertz its elastic contact time at the impact speed v [m/s] (shorter for faster impacts).")
      .def("__repr__", &Law::describe);

  // One class per registered law, then each law's own closed forms.
  auto classes = bind_laws(m, static_cast<Law::Laws*>(nullptr));
  {
    py::list all;
    py::dict names, fields;
    contact::NormalLaws::for_each([&]<class E>() {
      all.append(m.attr(E::class_name));
      names[py::str(E::name)] = m.attr(E::class_name);
      fields[py::str(E::class_name)] = field_list(contact::table::infos<E>());
    });
    m.attr("law_classes") = py::tuple(all);
    m.attr("law_names") = names;    // registry name ("luding", config and restart files) -> class
    m.attr("law_fields") = fields;  // class name -> its field table (name, unit, meaning, equation, range)
  }
  {
    // the parts of each slot (mesocontact.Coulomb, .Mindlin; .NoRolling, .LudingRolling,
    // .SdsRolling; .NoTorsion, .LudingTorsion, .SdsTwisting), from their registries
    py::dict slots;
    auto slot = [&]<class Registry>(const char* what, Registry*) {
      py::dict names;
      Registry::for_each([&]<class E>() {
        bind_part<E>(m);
        names[py::str(E::name)] = m.attr(E::class_name);
      });
      slots[what] = names;
    };
    slot(contact::TangentialSlot::what, static_cast<contact::TangentialParts*>(nullptr));
    slot(contact::RollingSlot::what, static_cast<contact::RollingParts*>(nullptr));
    slot(contact::TorsionSlot::what, static_cast<contact::TorsionParts*>(nullptr));
    m.attr("part_names") = slots;  // slot ("tangential", "rolling", "torsion") -> {registry name -> class}
  }
  using contact::HertzLaw;
  using contact::SpringDashpotLaw;

  std::get<py::class_<LawOf<SpringDashpotLaw>, Law>>(classes)
      .def("contact_time", [](const Law& l, const Pair& p) {
             const auto& e = l.as<SpringDashpotLaw>();
             return analytics::spring_dashpot_contact_time(e.k, e.gamma, p.reduced_mass);
           }, "pair"_a, "t_c = pi/omega [s] (eq. 3.4; without non-contact adhesion)")
      .def("restitution", [](const Law& l, const Pair& p) {
             const auto& e = l.as<SpringDashpotLaw>();
             return analytics::spring_dashpot_restitution(e.k, e.gamma, p.reduced_mass);
           }, "pair"_a, "e_n = exp(-eta0 t_c) (eq. 3.5; without non-contact adhesion)")
      .def_static("for_restitution", [](double e, double tc, const Pair& p) {
             const auto sd = analytics::spring_dashpot_for(e, tc, p.reduced_mass);
             return mesocontact::bindings::law_object(Law::spring_dashpot_law(sd.k, sd.gamma0));
           }, "restitution"_a, "contact_time"_a, "pair"_a,
           "The spring-dashpot with restitution e in (0, 1] and contact duration t_c [s] for this pair.");

  std::get<py::class_<LawOf<HertzLaw>, Law>>(classes)
      .def("stiffness", [](const Law& l, const Pair& p) { return hertz_model(l, p).stiffness(); }, "pair"_a,
           "k_H = (4/3) E* sqrt(R*) [N/m^1.5]")
      .def("max_overlap", at_speeds(&analytics::hertz::max_overlap), "pair"_a, "v"_a, "Elastic largest overlap (5 m_r v^2/(4 k_H))^{2/5} [m] (exact for A = 0).")
      .def("contact_time", at_speeds(&analytics::hertz::contact_time), "pair"_a, "v"_a, "Elastic contact time 2.94326 d_max/v [s] (exact for A = 0).")
      .def("damping_parameter", at_speeds(&analytics::hertz::damping_parameter), "pair"_a, "v"_a, "b = (3/2) A (k_H/m_r)^{2/5} v^{1/5}, the one number e depends on.")
      .def("restitution", at_speeds([](const contact::Hertz& h, const Pair& p, double x) {
             const double b = analytics::hertz::damping_parameter(h, p, x);
             try {
               if (h.params().end == contact::Hertz::End::force) return analytics::hertz::restitution_pade(b);
               return analytics::hertz::restitution_series(b, contact::Hertz::End::overlap);
             } catch (const std::domain_error&) {
               return std::numeric_limits<double>::quiet_NaN();
             }
           }), "pair"_a, "v"_a,
           "Closed-form restitution at impact speed v: the Pade form (force end, b <= 3) or the series\n"
           "(overlap end, b <= 0.1); NaN beyond (integrate with collide there).")
      .def_static("for_restitution", [](double e, double v, const Pair& p, double E_star, const std::string& end) {
             HertzLaw h = contact::table::build<HertzLaw>({{"E_star", E_star}, {"end", end}});  // the table's own checks
             if (h.end != contact::Hertz::End::force)
               value_error("for_restitution inverts the force end's Pade form; for end=\"overlap\" find A with collide");
             const contact::Hertz elastic(h.params(), p.reduced_radius);
             h.A = analytics::hertz::dissipation_time_for(e, elastic, p, v);
             return mesocontact::bindings::law_object(Law(h));
           }, "restitution"_a, "v"_a, "pair"_a, "E_star"_a, "end"_a = "force",
           "The Hertz law of modulus E* whose damping gives restitution e at impact speed v for this pair\n"
           "(e in [0.134, 1]; within the Pade form's accuracy: 2.1e-6 for e >= 0.722, 6.4e-5 for e >= 0.394,\n"
           "5.2e-4 below).");

  // eta, beta: the hysteretic laws (Walton-Braun: beta = 0); d_max^p, v_p: the Luding law.
  law.def_property_readonly("eta", [](const Law& l) {
        const Hysteresis h = hysteresis_of(l, "eta = (kp-k1)/k1");
        return (h.kp - h.k1) / h.k1;
      }, "plasticity eta = (kp-k1)/k1 (eq. 3.26; Walton-Braun: (k2-k1)/k1)")
      .def_property_readonly("beta", [](const Law& l) {
        const Hysteresis h = hysteresis_of(l, "beta = kc/k1");
        return h.kc / h.k1;
      }, "adhesivity beta = kc/k1 (eq. 3.26; Walton-Braun: 0)")
      .def("delta_max_p", [](const Law& l, const Pair& p) {
             require_elasto_plastic(l, "delta_max_p");
             return luding_of(l.model(p)).plastic_limit_overlap();
           }, "pair"_a, "plastic limit overlap d_max^p = kp/(kp-k1) phi_f r12 [m] (eq. 3.11)")
      .def("v_p", [](const Law& l, const Pair& p) {
             require_elasto_plastic(l, "v_p");
             return analytics::plastic_limit_velocity(luding_of(l.model(p)), p);
           }, "pair"_a, "plastic limit velocity v_p = sqrt(k1/m_r) d_max^p [m/s] (eq. 3.14)")
      .def("max_attraction", [](const Law& l, const Pair& p, py::object max_overlap) {
             require_elasto_plastic(l, "max_attraction");
             const contact::Luding lu = luding_of(l.model(p));
             return py::vectorize([lu](double d) {
               // f_a = kc d_min(d_max), d_min = (k2 - k1)/(k2 + kc) d_max (eq. 3.9, 5.10)
               return d >= 0.0 ? lu.params().adhesive_stiffness * lu.tensile_limit_overlap(d)
                               : std::numeric_limits<double>::quiet_NaN();
             })(max_overlap);
           }, "pair"_a, "max_overlap"_a,
           "The largest attraction f_a = kc d_min(d_max) [N] a contact can exert after loading to the\n"
           "overlap d_max [m] (eq. 3.9 and 5.10; k2(d_max) by the law's interpolation, eq. 3.10/3.44).\n"
           "Element-wise over arrays; NaN for d_max < 0.");
}

// collide, sweep, sweep_models and their results.
void bind_collisions(py::module_& m) {
  py::class_<Trajectory>(m, "Trajectory", "Samples of one collision, numpy arrays of equal length (SI units).")
      .def_readonly("t", &Trajectory::t, "time since the collision started [s]")
      .def_readonly("delta", &Trajectory::delta, "overlap d [m]")
      .def_readonly("v", &Trajectory::v, "approach velocity dd/dt [m/s]")
      .def_readonly("force", &Trajectory::force, "normal force, repulsive > 0 [N]")
      .def_readonly("kinetic", &Trajectory::kinetic, "m_r v^2/2 [J]")
      .def_readonly("potential", &Trajectory::potential, "branch potential + adhesion energy [J] (appendix 3.B)")
      .def_readonly("available", &Trajectory::available, "available elastic energy f_el^2/(2 k2) [J]")
      .def("__len__", [](const Trajectory& t) { return t.t.size(); });

  py::class_<collision::Result>(m, "CollisionResult", "The outcome of one head-on collision.")
      .def_readonly("e", &collision::Result::e, "total restitution |v_f|/v_i (eq. 3.17); 0 when stuck")
      .def_readonly("e_i", &collision::Result::e_i, "pull-in factor (eq. 3.18)")
      .def_readonly("e_n", &collision::Result::e_n, "contact restitution (eq. 3.19)")
      .def_readonly("e_o", &collision::Result::e_o, "pull-off factor (eq. 3.20)")
      .def_readonly("stuck", &collision::Result::stuck)
      .def_readonly("delta_max", &collision::Result::delta_max, "largest overlap [m]")
      .def_readonly("delta_stick", &collision::Result::delta_stick, "overlap at the sticking turning point [m]")
      .def_readonly("contact_time", &collision::Result::contact_time, "time with d > 0 [s]")
      .def_readonly("switches", &collision::Result::switches, "branch switches passed")
      .def_property_readonly("trajectory", [](const collision::Result& r) -> py::object {
        if (r.trajectory.empty()) return py::none();
        return py::cast(trajectory_of(r.trajectory));
      }, "the recorded samples (record=True), else None")
      .def("__repr__", [](const collision::Result& r) {
        std::ostringstream s;
        s.precision(10);
        s << "CollisionResult(e=" << r.e << ", e_n=" << r.e_n << ", stuck=" << (r.stuck ? "True" : "False")
          << ", delta_max=" << r.delta_max << ", contact_time=" << r.contact_time << ")";
        return s.str();
      });

  py::class_<SweepResult>(m, "SweepResult", "Sweep outcome: numpy arrays, one entry per impact velocity.")
      .def_readonly("v", &SweepResult::v, "impact velocities [m/s]")
      .def_readonly("e", &SweepResult::e)
      .def_readonly("e_i", &SweepResult::e_i)
      .def_readonly("e_n", &SweepResult::e_n)
      .def_readonly("e_o", &SweepResult::e_o)
      .def_readonly("stuck", &SweepResult::stuck)
      .def_readonly("delta_max", &SweepResult::delta_max, "[m]")
      .def_readonly("delta_stick", &SweepResult::delta_stick, "[m]")
      .def_readonly("contact_time", &SweepResult::contact_time, "[s]")
      .def_readonly("switches", &SweepResult::switches)
      .def("__len__", [](const SweepResult& s) { return s.v.size(); })
      .def("__repr__", [](const SweepResult& s) {
        const auto n = s.v.size();
        if (n == 0) return std::string("SweepResult(0 impact velocities)");
        const auto v = s.v.unchecked<1>();
        const auto e = s.e.unchecked<1>();
        const auto st = s.stuck.unchecked<1>();
        double lo = v(0), hi = v(0), elo = e(0), ehi = e(0);
        long stuck = 0;
        for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(n); ++i)
          lo = std::min(lo, v(i)), hi = std::max(hi, v(i)), elo = std::min(elo, e(i)), ehi = std::max(ehi, e(i)),
          stuck += st(i);
        char buf[200];
        std::snprintf(buf, sizeof buf, "SweepResult(%zu impact velocities %.4g-%.4g m/s, e in [%.4g, %.4g], %ld stuck)", n,
                      lo, hi, elo, ehi, stuck);
        return std::string(buf);
      })
      .def("as_dict", [](const SweepResult& s) {
        return py::dict("v"_a = s.v, "e"_a = s.e, "e_i"_a = s.e_i, "e_n"_a = s.e_n, "e_o"_a = s.e_o, "stuck"_a = s.stuck,
                        "delta_max"_a = s.delta_max, "delta_stick"_a = s.delta_stick, "contact_time"_a = s.contact_time,
                        "switches"_a = s.switches);
      });

  m.def("collide", [](const Law& l, const Pair& p, double v, const std::string& method, double rtol, double atol,
                      std::optional<double> dt, double phase, bool record, long max_steps) {
          auto o = options_of(resolved_method(method, l), rtol, atol, dt, phase, record, max_steps);
          const Model mod = l.model(p);
          auto run = [&] { return collision::collide(mod, p, v, o); };
          // Only a long Verlet collision (over 1e5 steps per oscillation) runs where Ctrl-C can stop
          // it: the worker thread would cost more than a whole exact or CVODE collision.
          const double k = std::visit([&](const auto& x) {
            if constexpr (contact::PiecewiseLinear<std::decay_t<decltype(x)>>) return x.elastic().softest_stiffness();
            else return x.characteristic_stiffness(p.reduced_mass, v);
          }, mod);
          if (o.method != collision::Method::verlet || 2 * std::numbers::pi * std::sqrt(p.reduced_mass / k) < 1e5 * o.dt)
            return run();
          std::atomic<bool> cancel{false};
          o.cancel = &cancel;
          return bindings::interruptible(run, [&] { cancel = true; });
        },
        "law"_a, "pair"_a, "v"_a, "method"_a = "auto", "rtol"_a = 2e-13, "atol"_a = 1e-15, "dt"_a = py::none(),
        "phase"_a = 0.0, "record"_a = false, "max_steps"_a = 100'000'000, R"doc(
One head-on collision at impact velocity v [m/s] (relative, from infinite separation).

method "auto"   the best the law allows: "exact" for the piecewise-linear laws, "cvode" for Hertz
       "cvode"  SUNDIALS CVODE with root finding at every branch switch (rtol, atol)
       "exact"  the piecewise-linear branch motion in closed form (machine precision, fastest)
       "verlet" explicit velocity Verlet with time step dt [s], as a bulk DEM steps;
                phase in [0, 1) shifts where in a step the first force acts; a collision
                expected to take more than max_steps steps (one oscillation / dt) is refused
                with ValueError (max_steps=0: no limit), and Ctrl-C stops a long one.
record=True keeps the trajectory (t, delta, v, force, kinetic, potential, available).
Impact velocities below 1e-150 m/s, and for the Luding law overlaps below 1e-14 d_max^p
(chi < ~1e-14), are refused: there the arithmetic cannot resolve the collision.)doc");

  m.def("sweep", [](const Law& l, const Pair& p, const py::array_t<double, py::array::c_style | py::array::forcecast>& v,
                    long threads, const std::string& method, double rtol, double atol, std::optional<double> dt,
                    double phase, long max_steps) {
          if (threads < 0 || threads > 4096)
            value_error("threads must be in [0, 4096] (0: all cores), got " + std::to_string(threads));
          auto o = options_of(resolved_method(method, l), rtol, atol, dt, phase, false, max_steps);
          const std::vector<double> vs = velocities_of(v);
          const Model mod = l.model(p);
          std::atomic<bool> cancel{false};
          o.cancel = &cancel;
          const auto r = bindings::interruptible(
              [&] { return collision::sweep(mod, p, std::span<const double>(vs), o, static_cast<unsigned>(threads)); },
              [&] { cancel = true; });
          return sweep_result_of(vs, r);
        },
        "law"_a, "pair"_a, "v"_a, "threads"_a = 0, "method"_a = "auto", "rtol"_a = 2e-13, "atol"_a = 1e-15,
        "dt"_a = py::none(), "phase"_a = 0.0, "max_steps"_a = 100'000'000, R"doc(
Collisions at every impact velocity of the array v [m/s] on `threads` threads
(0: all cores; ValueError outside [0, 4096]); method as in collide (default "auto": exact for
the piecewise-linear laws, CVODE for Hertz). Returns a SweepResult of numpy arrays in input order, identical
for any thread count. Ctrl-C stops it (KeyboardInterrupt); max_steps as in collide.)doc");
}

// The analytics submodule: the closed forms of chapter 3 and of the Hertz law.
void bind_closed_forms(py::module_& m) {
  auto a = m.def_submodule("analytics", R"doc(
Closed forms of chapter 3 (exact for gamma0 = 0, fa = 0 unless stated). Each accepts
numpy arrays element-wise. eta = (kp-k1)/k1, beta = kc/k1, chi = v_i/v_p (eq. 3.26).
interpolation: "linear" (eq. 3.10) or "sqrt" (eq. 3.44). As in scipy.special, an element
outside a form's domain gives NaN (no sticking for chi_c1, chi_c2 and stick_overlap; eta <= 1
for beta_star; an over-damped spring-dashpot); the predicates sticks, has_chi_c,
has_beta_star and spring_dashpot_underdamped say where each form is defined. Invalid
parameters (negative stiffnesses, a bad interpolation name) raise ValueError.)doc");
  using I = std::string;
  a.def("unloading_ratio", vec([](double eta, double chi, I i) { return analytics::unloading_ratio(eta, chi, interpolation_of(i)); }),
        "eta"_a, "chi"_a, "interpolation"_a = "linear", "k2/k1 = 1 + eta chi (chi < 1), 1 + eta beyond (eq. 3.27)");
  a.def("restitution_squared", vec([](double eta, double beta, double chi, I i) {
          return analytics::restitution_squared(eta, beta, chi, interpolation_of(i));
        }), "eta"_a, "beta"_a, "chi"_a, "interpolation"_a = "linear",
        "e_n^2 from the energy balance, eq. 3.28 (chi <= 1) and 3.29-3.30; negative: the pair sticks");
  a.def("restitution", vec([](double eta, double beta, double chi, I i) {
          return analytics::restitution(eta, beta, chi, interpolation_of(i));
        }), "eta"_a, "beta"_a, "chi"_a, "interpolation"_a = "linear", "e_n = sqrt(max(e_n^2, 0)), eq. 3.28-3.30");
  a.def("sticks", vec([](double eta, double beta, double chi, I i) {
          return analytics::sticks(eta, beta, chi, interpolation_of(i));
        }), "eta"_a, "beta"_a, "chi"_a, "interpolation"_a = "linear", "whether e_n^2 < 0");
  a.def("beta_star", vec([](double eta) { return analytics::beta_star(eta); }), "eta"_a,
        "critical adhesivity beta* = 1/(eta-1), eq. 3.40; NaN for eta <= 1 (has_beta_star)");
  a.def("chi_c1", vec([](double eta, double beta, I i) { return analytics::chi_c1(eta, beta, interpolation_of(i)); }),
        "eta"_a, "beta"_a, "interpolation"_a = "linear", "first sticking velocity, eq. 3.31-3.32; NaN where no sticking exists (has_chi_c)");
  a.def("chi_c2", vec([](double eta, double beta, I i) { return analytics::chi_c2(eta, beta, interpolation_of(i)); }),
        "eta"_a, "beta"_a, "interpolation"_a = "linear", "second sticking limit, eq. 3.35-3.36; NaN where no sticking exists (has_chi_c)");
  a.def("stick_overlap", vec([](double eta, double beta, double chi, I i) {
          return analytics::stick_overlap(eta, beta, chi, interpolation_of(i));
        }), "eta"_a, "beta"_a, "chi"_a, "interpolation"_a = "linear", R"doc(
Sticking overlap d_c/d_max^p (eq. 3.33 generalised): (a) on the tensile branch
chi sqrt(-e_n^2/beta) (thesis); (b) on the k2 line at d0 - u when that lies above
d_min (beta > 1, k2/k1 > 2 beta/(beta-1)). NaN where the pair does not stick (sticks()).)doc");
  a.def("stick_overlap_thesis", vec([](double eta, double beta, double chi, I i) {
          return analytics::stick_overlap_thesis(eta, beta, chi, interpolation_of(i));
        }), "eta"_a, "beta"_a, "chi"_a, "interpolation"_a = "linear", "eq. 3.33 alone (case (a) of stick_overlap); NaN where the pair does not stick");
  a.def("restitution_asymptotic", vec([](double eta, double chi, I i) {
          return analytics::restitution_asymptotic(eta, chi, interpolation_of(i));
        }), "eta"_a, "chi"_a, "interpolation"_a = "linear",
        "beta = 0: e_n ~ (eta chi)^(-1/2) (eq. 3.41-3.45); relative error ~ 1/(2 eta chi)");
  a.def("retune_kp", vec([](double k1, double kp, double phi_f, double phi_f_new) {
          return analytics::retune_limit_stiffness(k1, kp, phi_f, phi_f_new);
        }), "k1"_a, "kp"_a, "phi_f"_a, "phi_f_new"_a,
        "kp' for phi_f' keeping every collision with d_max < d_max^p unchanged, eq. 3.48 [N/m]");
  a.def("has_chi_c", domain_of(+[](double eta, double beta, I i) { return analytics::chi_c1(eta, beta, interpolation_of(i)); }),
        "eta"_a, "beta"_a, "interpolation"_a = "linear",
        "whether sticking exists, so that chi_c1 and chi_c2 are defined (beta >= beta*, eta > 1; eq. 3.40)");
  a.def("has_beta_star", domain_of(+[](double eta) { return analytics::beta_star(eta); }), "eta"_a,
        "whether some adhesivity makes the pair stick, so that beta_star is defined (eta > 1)");
  a.def("spring_dashpot_underdamped", domain_of(&analytics::spring_dashpot_restitution), "k"_a, "gamma"_a,
        "reduced_mass"_a, "whether gamma0 < 2 sqrt(k m_r), where the spring-dashpot's t_c and e_n are defined");
  a.def("spring_dashpot_contact_time", vec(&analytics::spring_dashpot_contact_time), "k"_a, "gamma"_a, "reduced_mass"_a,
        "t_c = pi/omega [s], eq. 3.4");
  a.def("spring_dashpot_restitution", vec(&analytics::spring_dashpot_restitution), "k"_a, "gamma"_a, "reduced_mass"_a,
        "e_n = exp(-eta0 t_c), eq. 3.5");
  a.def("walton_braun_restitution", vec(&analytics::walton_braun_restitution), "k1"_a, "k2"_a, "sqrt(k1/k2), eq. 3.7");
  a.def("pull_in_restitution", vec(&analytics::pull_in_restitution), "fa"_a, "kc_adh"_a, "reduced_mass"_a, "v"_a,
        "e_i, eq. 3.18b");
  a.def("pull_off_restitution", vec(&analytics::pull_off_restitution), "fa"_a, "kc_adh"_a, "reduced_mass"_a,
        "v_separation"_a, "e_o, eq. 3.20b (0 if the pair cannot leave)");
  a.def("separation_speed_limit", vec(&analytics::separation_speed_limit), "fa"_a, "kc_adh"_a, "reduced_mass"_a,
        "v_a = fa/sqrt(m_r kc_adh) [m/s], eq. 3.21");
  a.def("time_step", vec([](double k, double mr, double steps) { return analytics::time_step(k, mr, steps); }), "k"_a,
        "reduced_mass"_a, "steps_per_contact"_a = 50.0, "t_c/steps with t_c = pi sqrt(m_r/k) [s]");

  // Hertz (analytics/hertz.hpp): element-wise in b and e
  a.def("hertz_restitution_series", vec([](double b, bool overlap_end) {
          return analytics::hertz::restitution_series(b, overlap_end ? contact::Hertz::End::overlap : contact::Hertz::End::force);
        }), "b"_a, "overlap_end"_a = false,
        "Series e(b) for b <= 0.1: force end 1 + sum h_k b^{k/2} (Schwager and Poeschel 2008), overlap end\n"
        "sum (-1)^k C_k b^k (Ramirez et al. 1999); NaN beyond.");
  a.def("hertz_restitution_pade", vec(&analytics::hertz::restitution_pade), "b"_a,
        "The Mueller-Poeschel [3/6] Pade form of e(b), force end; within 2.1e-6 for b <= 0.3, 6.4e-5 for\n"
        "b <= 1, 5.2e-4 for b <= 3 (measured); NaN beyond b = 3.");
  a.def("hertz_damping_parameter_for", vec(&analytics::hertz::damping_parameter_for), "e"_a,
        "The b with hertz_restitution_pade(b) = e, for e in [0.1337, 1]; NaN below.");
  a.def("hertz_effective_modulus", vec(&analytics::hertz::effective_modulus), "E1"_a, "nu1"_a, "E2"_a, "nu2"_a,
        "E* = 1/((1-nu1^2)/E1 + (1-nu2^2)/E2) [Pa] (E2 = inf: a rigid wall)");
  a.def("hertz_effective_shear_modulus", vec(&analytics::hertz::effective_shear_modulus), "E1"_a, "nu1"_a, "E2"_a,
        "nu2"_a, "G* = 1/((2-nu1)/G1 + (2-nu2)/G2), G = E/(2(1+nu)) [Pa]");
  a.def("mindlin_tangential_stiffness", [](double G_star, double R_star, py::object d) {
          if (!(G_star > 0.0 && R_star > 0.0)) value_error("mindlin_tangential_stiffness: G* and R* must be > 0");
          const contact::Hertz h({1.0, 0.0, contact::Hertz::End::force}, 2.0 * R_star);
          return py::vectorize([G_star, h](double x) { return analytics::hertz::mindlin_tangential_stiffness(G_star, h, x); })(d);
        }, "G_star"_a, "R_star"_a, "d"_a, "k_t = 8 G* sqrt(R* d) [N/m], Mindlin's no-slip stiffness");
}
}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "mesocontact compiled core: contact laws, binary collisions (CVODE / exact / Verlet), closed forms.";

  // C++ std::invalid_argument and std::domain_error arrive as ValueError (pybind11's default
  // mapping); anything else unexpected as RuntimeError with the C++ message.
  bind_pair(m);
  bind_law_classes(m);
  bind_collisions(m);
  bind_closed_forms(m);
  bind_bulk(m);
  bind_cg(m);
  bind_agglomerate(m);
  m.attr("__version__") = mesocontact::version;
}
