#pragma once
// A normal contact law as a value: which law and its parameters, not yet bound to a pair.
// This is the one definition every layer takes (collision sweeps and the Python laws, the
// bulk engine's ContactLaw, restart and config files): model(pair) builds the law of
// contact/ for a pair, whose length scale some laws need (the Luding d_max^p = kp/(kp-k1)
// phi_f r12, eq. 3.11; Hertz's R* = r12/2).
//
// The registry (NormalLaws below) lists each law's entry: a plain struct of its parameters as
// the user gives them, declared in the law's own header with
//   name, class_name, doc              how config/restart files, Python and help name it
//   parameters()                       its table (parameter.hpp): Field, number or option,
//                                      required, default
//   model(pair)                        the law of contact/ for a pair (its validation)
//   loading_stiffness()                (piecewise-linear laws) k or k1 [N/m]
//   gamma, adhesion()                  (laws composed as NormalModel) viscosity, adhesion
// Everything else is generic over the registry: the variant of laws and of their models,
// lookup by name, the values by parameter name, describe(), the Python classes (bindings/),
// the restart keys (bulk/src/checkpoint.cpp), setup.json and config files.
//
// Adding a normal law: its header (the law and its entry), its #include and one line in
// NormalLaws here. The integrators that can take it (cvode and verlet always; exact when it
// is piecewise linear), the bulk engine, Python, config and restart files follow.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mesocontact/contact/branch.hpp"
#include "mesocontact/contact/hertz.hpp"
#include "mesocontact/contact/linear_spring_dashpot.hpp"
#include "mesocontact/contact/luding.hpp"
#include "mesocontact/contact/pair.hpp"
#include "mesocontact/contact/parameter.hpp"
#include "mesocontact/contact/registry.hpp"
#include "mesocontact/contact/walton_braun.hpp"

namespace mesocontact::contact {

// The registry of normal laws: one line each.
using NormalLaws = LawRegistry<SpringDashpotLaw,  // linear_spring_dashpot.hpp
                               WaltonBraunLaw,    // walton_braun.hpp
                               LudingLaw,         // luding.hpp
                               HertzLaw>;         // hertz.hpp

// The models of the normal laws for a pair (distinct types: Walton-Braun and Luding share one).
template <class... Entry>
using ModelsOf = typename detail::unique_variant<
    std::variant<>, decltype(std::declval<const Entry&>().model(std::declval<const Pair&>()))...>::type;
template <class R>
struct NormalModels;
template <class... Entry>
struct NormalModels<LawRegistry<Entry...>> {
  using type = ModelsOf<Entry...>;
};

struct NormalLaw {
  using Laws = NormalLaws::Laws;
  using Model = NormalModels<NormalLaws>::type;
  using Values = ParameterValues;

  Laws law{};  // default: a spring-dashpot without stiffness (invalid until set)

  NormalLaw() = default;
  // A law from its entry, validated (std::invalid_argument naming the value).
  template <class E>
    requires requires { E::name; E::parameters(); }
  NormalLaw(E entry) : law(std::move(entry)) {  // NOLINT: a law entry is a law
    validate();
  }

  template <class E>
  [[nodiscard]] bool is() const {
    return std::holds_alternative<E>(law);
  }
  // The entry, or std::invalid_argument naming what it is.
  template <class E>
  [[nodiscard]] const E& as() const {
    if (const E* e = std::get_if<E>(&law)) return *e;
    throw std::invalid_argument(std::string("this is a ") + class_name() + " law, not a " + E::class_name + ": " + describe());
  }

  [[nodiscard]] const char* name() const {
    return std::visit([](const auto& e) { return std::decay_t<decltype(e)>::name; }, law);
  }
  [[nodiscard]] const char* class_name() const {
    return std::visit([](const auto& e) { return std::decay_t<decltype(e)>::class_name; }, law);
  }

  // The registered names (config and restart files), registry order.
  static std::vector<std::string_view> names() { return NormalLaws::names(); }
  // A default entry of the law named `name` (or its class name), its required parameters NaN.
  static NormalLaw unset(std::string_view name) {
    NormalLaw out;
    out.law = NormalLaws::unset(name, "normal law");
    return out;
  }
  // The law named `name` with the given parameter values; the others take their defaults.
  // std::invalid_argument for an unknown or missing parameter, a value of the wrong type, or
  // one the law refuses.
  static NormalLaw build(std::string_view name, const Values& given) {
    NormalLaw out;
    out.law = NormalLaws::build(name, given, "normal law");
    out.validate();
    return out;
  }

  // The table of the law named `name` (or of this law).
  static std::vector<ParameterInfo> parameters_of(std::string_view name) { return unset(name).parameters(); }
  [[nodiscard]] std::vector<ParameterInfo> parameters() const { return NormalLaws::parameters_of(law); }
  // Every parameter's value, in table order (the constructor's arguments).
  [[nodiscard]] Values values() const { return NormalLaws::values(law); }
  // One parameter's value by name (std::invalid_argument when the law has none of that name).
  [[nodiscard]] ParameterValue value(std::string_view key) const {
    return std::visit([&](const auto& e) { return table::value(e, key); }, law);
  }
  [[nodiscard]] double number(std::string_view key) const {
    const ParameterValue v = value(key);
    if (const double* x = std::get_if<double>(&v)) return *x;
    throw std::invalid_argument(std::string(class_name()) + ": " + std::string(key) + " is a name, not a number");
  }
  // "Luding(k1=100, kp=500, ...)": the constructor call that rebuilds the law.
  [[nodiscard]] std::string describe() const { return table::describe(class_name(), values()); }

  [[nodiscard]] Model model(const Pair& pair) const {
    return std::visit([&](const auto& e) { return Model(e.model(pair)); }, law);
  }
  // Validates by building the model once on a unit pair (std::invalid_argument naming the value).
  void validate() const { (void)model(Pair(1.0, 1.0)); }

  [[nodiscard]] bool piecewise_linear() const {
    return std::visit([](const auto& e) { return PiecewiseLinear<decltype(e.model(Pair(1.0, 1.0)))>; }, law);
  }
  // The loading stiffness k or k1 [N/m]; NaN for a law without one (Hertz).
  [[nodiscard]] double loading_stiffness() const {
    return std::visit([](const auto& e) {
      if constexpr (requires { e.loading_stiffness(); }) return e.loading_stiffness();
      else return std::numeric_limits<double>::quiet_NaN();
    }, law);
  }
  // The viscosity gamma0 [kg/s] of a law composed as NormalModel; 0 for the others (Hertz's
  // damping is its dissipation time A).
  [[nodiscard]] double viscosity() const {
    return std::visit([](const auto& e) {
      if constexpr (requires { e.gamma; }) return e.gamma;
      else return 0.0;
    }, law);
  }
  [[nodiscard]] NonContactAdhesion adhesion() const {
    return std::visit([](const auto& e) {
      if constexpr (requires { e.adhesion(); }) return e.adhesion();
      else return NonContactAdhesion{};
    }, law);
  }

  // Constructors of the thesis's two bulk laws.
  static NormalLaw spring_dashpot_law(double k, double gamma0, NonContactAdhesion adhesion = {}) {
    SpringDashpotLaw e;
    e.k = k, e.gamma = gamma0, e.fa = adhesion.force, e.kc_adh = adhesion.stiffness, e.non_contact = adhesion.mode;
    return NormalLaw(e);
  }
  static NormalLaw luding_law(const Luding::Params& p, double gamma0, NonContactAdhesion adhesion = {}) {
    LudingLaw e;
    e.k1 = p.loading_stiffness, e.kp = p.limit_stiffness, e.kc = p.adhesive_stiffness, e.phi_f = p.plasticity_depth;
    e.interpolation = p.interpolation, e.gamma = gamma0;
    e.fa = adhesion.force, e.kc_adh = adhesion.stiffness, e.non_contact = adhesion.mode;
    return NormalLaw(e);
  }

};

}  // namespace mesocontact::contact
