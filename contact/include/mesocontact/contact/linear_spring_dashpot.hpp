#pragma once
// Linear spring (the elastic part of the linear spring-dashpot, eq. 3.3-3.5).
//
//   f = k d          for d > 0 (one branch, no history)
//
// The dashpot gamma0 v is the viscosity of the composed NormalModel (eq. 3.3),
// added on every contact branch; contact ends when the overlap returns to zero,
// where the force may be attractive (-gamma0 |v|), as in the closed form
// t_c = pi/omega, e_n = exp(-eta0 t_c).
// Units: k [N/m], d [m].
#include <array>

#include "mesocontact/contact/branch.hpp"
#include "mesocontact/contact/normal_model.hpp"
#include "mesocontact/contact/pair.hpp"
#include "mesocontact/contact/parameter.hpp"
#include "mesocontact/contact/validate.hpp"

namespace mesocontact::contact {

class LinearSpringDashpot {
 public:
  struct State {};
  static constexpr std::array<const char*, 0> history_fields{};
  static void save_history(const State&, double*) {}
  static State restore_history(const double*) { return {}; }

  explicit LinearSpringDashpot(double stiffness) : stiffness_(stiffness) {
    check::positive("LinearSpringDashpot", "stiffness k", stiffness_);
  }

  [[nodiscard]] double stiffness() const { return stiffness_; }
  // No length scale: the same law for every pair.
  [[nodiscard]] LinearSpringDashpot for_reduced_radius(double) const { return *this; }

  [[nodiscard]] State contact_start() const { return {}; }
  [[nodiscard]] Line line(const State&) const { return {stiffness_, 0.0, 0.0}; }  // eq. 3.3
  [[nodiscard]] Switches switches(const State&) const { return {}; }
  [[nodiscard]] State transition(const State& s, const Switch&, double) const { return s; }
  [[nodiscard]] State track(const State& s, double) const { return s; }
  // Stiffness of the line one would un- or re-load along from (s, d).
  [[nodiscard]] double unloading_stiffness(const State&, double) const { return stiffness_; }
  // Softest and stiffest branch stiffness (time scales, time-step limits).
  [[nodiscard]] double softest_stiffness() const { return stiffness_; }
  [[nodiscard]] double stiffest_stiffness() const { return stiffness_; }
  [[nodiscard]] static constexpr const char* name() { return "linear spring-dashpot"; }

 private:
  double stiffness_;
};

using SpringDashpotModel = NormalModel<LinearSpringDashpot>;

// The registry entry (normal_law.hpp): the spring-dashpot as the user gives it, with the
// composed model's viscosity and non-contact adhesion.
struct SpringDashpotLaw : ViscosityAndAdhesion {
  static constexpr const char* name = "spring_dashpot";  // config and restart files
  static constexpr const char* class_name = "LinearSpringDashpot";  // Python
  static constexpr const char* doc =
      "Linear spring-dashpot, eq. 3.3-3.5: f = k d + gamma v for d > 0, with optional non-contact\n"
      "adhesion (eq. 3.15-3.16). No history; without adhesion e_n = exp(-eta0 t_c) with\n"
      "eta0 = gamma/(2 m_r), t_c = pi/sqrt(k/m_r - eta0^2).";

  double k = required_value;  // [N/m]

  static constexpr auto parameters() {
    using P = SpringDashpotLaw;
    const auto a = adhesion_parameters<P>();
    return std::array<Parameter<P>, 5>{number<P>({"k", "N/m", "spring stiffness", "eq. 3.3"}, &P::k, true).in(positive),
                                       viscosity_parameter<P>(), a[0], a[1], a[2]};
  }
  [[nodiscard]] SpringDashpotModel model(const Pair&) const {
    return SpringDashpotModel(LinearSpringDashpot(k), gamma, adhesion());
  }
  [[nodiscard]] double loading_stiffness() const { return k; }
};

}  // namespace mesocontact::contact
