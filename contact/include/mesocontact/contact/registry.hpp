#pragma once
// A registry of a contact model's slot (the normal laws; the tangential, rolling and torsion
// parts): the entries in order, their variant, and a loop over them. Each entry is a plain
// struct with its name, class_name, doc and parameters() table (parameter.hpp); a part's entry
// also builds its runtime model (model(), validated there, once).
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mesocontact/contact/parameter.hpp"

namespace mesocontact::contact {

namespace detail {
// std::variant of the distinct types among Ts (Walton-Braun and Luding share LudingModel).
template <class Variant, class... Ts>
struct unique_variant {
  using type = Variant;
};
template <class... Us, class T, class... Ts>
struct unique_variant<std::variant<Us...>, T, Ts...>
    : std::conditional_t<(std::is_same_v<T, Us> || ...), unique_variant<std::variant<Us...>, Ts...>,
                         unique_variant<std::variant<Us..., T>, Ts...>> {};
}  // namespace detail

template <class... Entry>
struct LawRegistry {
  using Laws = std::variant<Entry...>;
  static constexpr std::size_t size = sizeof...(Entry);
  // Calls f.template operator()<E>() for each entry, in registry order.
  template <class F>
  static void for_each(F&& f) {
    (f.template operator()<Entry>(), ...);
  }
  // The registered names (config and restart files), in registry order.
  static std::vector<std::string_view> names() { return {std::string_view(Entry::name)...}; }
  // A default entry named `name` (or by its class name), its required parameters NaN;
  // std::invalid_argument naming the slot (`what`: "normal law", "tangential part") otherwise.
  static Laws unset(std::string_view name, const char* what) {
    Laws out;
    bool found = false;
    for_each([&]<class E>() {
      if (!found && (name == E::name || name == E::class_name)) out = E{}, found = true;
    });
    if (!found) {
      std::string all;
      for (std::string_view n : names()) all.append(all.empty() ? "" : ", ").append(n);
      throw std::invalid_argument(std::string(what) + " \"" + std::string(name) + "\" is not one of " + all);
    }
    return out;
  }
  // The entry named `name` with the given values, the others at their defaults (table::build:
  // std::invalid_argument for an unknown or missing parameter or a value of the wrong type).
  static Laws build(std::string_view name, const ParameterValues& given, const char* what) {
    Laws out = unset(name, what);
    std::visit([&](auto& e) { e = table::build<std::decay_t<decltype(e)>>(given); }, out);
    return out;
  }
  static std::vector<ParameterInfo> parameters_of(const Laws& entry) {
    return std::visit([](const auto& e) { return table::infos<std::decay_t<decltype(e)>>(); }, entry);
  }
  static ParameterValues values(const Laws& entry) {
    return std::visit([](const auto& e) { return table::values(e); }, entry);
  }
};

// The distinct models of a slot whose entries build theirs without a pair (the tangential parts).
template <class R>
struct PartModels;
template <class... Entry>
struct PartModels<LawRegistry<Entry...>> {
  using type = typename detail::unique_variant<std::variant<>, decltype(std::declval<const Entry&>().model())...>::type;
};

// A part of a contact model as a value (the tangential, rolling and torsion slots): which entry
// of the slot's registry and its parameters. Slot supplies `Registry`, `what` (the slot's name in
// config and restart files and in messages: "tangential", "rolling", "torsion") and `none()`,
// the part a contact has when none is given.
template <class Slot>
struct Part {
  using Registry = typename Slot::Registry;
  using Parts = typename Registry::Laws;
  using Model = typename PartModels<Registry>::type;
  static constexpr const char* what = Slot::what;

  Parts part = Slot::none();

  Part() = default;
  template <class E>
    requires requires { E::name; E::parameters(); E{}.model(); }
  Part(E entry) : part(std::move(entry)) {  // NOLINT: an entry of the slot is a part
    (void)model();
  }
  [[nodiscard]] const char* name() const {
    return std::visit([](const auto& e) { return std::decay_t<decltype(e)>::name; }, part);
  }
  [[nodiscard]] const char* class_name() const {
    return std::visit([](const auto& e) { return std::decay_t<decltype(e)>::class_name; }, part);
  }
  template <class E>
  [[nodiscard]] bool is() const {
    return std::holds_alternative<E>(part);
  }
  // The entry named `name` (config and restart files) with the given values, the others at
  // their defaults, validated (std::invalid_argument naming what is wrong).
  static Part build(std::string_view name, const ParameterValues& given) {
    Part out;
    out.part = Registry::build(name, given, (std::string(what) + " part").c_str());
    (void)out.model();
    return out;
  }
  static std::vector<ParameterInfo> parameters_of(std::string_view name) {
    return Registry::parameters_of(Registry::unset(name, (std::string(what) + " part").c_str()));
  }
  // Every parameter's value, in table order.
  [[nodiscard]] ParameterValues values() const { return Registry::values(part); }
  // "Coulomb(kt=28.6, gamma_t=0.0005, mu=0.01)": the constructor call that rebuilds it.
  [[nodiscard]] std::string describe() const { return table::describe(class_name(), values()); }
  // The part's model, validated (std::invalid_argument naming the value and the rule).
  [[nodiscard]] Model model() const {
    return std::visit([](const auto& e) { return Model(e.model()); }, part);
  }
  friend bool operator==(const Part& a, const Part& b) {
    return std::string_view(a.name()) == b.name() && a.values() == b.values();
  }
};

}  // namespace mesocontact::contact
