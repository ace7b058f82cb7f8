#pragma once
// Walton-Braun hysteretic spring, eq. 3.7: loading with k1, unloading
// and re-loading with a constant k2 > k1, no adhesion, no plastic limit.
// e_n = sqrt(k1/k2) for every impact velocity.
//
// It is the adhesive elasto-plastic law (luding.hpp) with kc = 0 and a constant
// unloading stiffness, so it shares that law's branches instead of copying them:
// loading (k1 d), unloading (k2 (d - d0), d0 = (1-k1/k2) d_max), and the force-free
// "tensile" branch (f = 0 for 0 < d < d0) where the spheres still overlap but no
// longer push.
#include "mesocontact/contact/luding.hpp"

namespace mesocontact::contact {

struct WaltonBraun {
  double loading_stiffness = 0.0;    // k1 [N/m]
  double unloading_stiffness = 0.0;  // k2 [N/m], k2 > k1

  [[nodiscard]] Luding law() const {
    check::positive("WaltonBraun", "loading_stiffness k1", loading_stiffness);
    check::finite("WaltonBraun", "unloading_stiffness k2", unloading_stiffness);
    if (!(unloading_stiffness > loading_stiffness))
      check::fail("WaltonBraun", "unloading_stiffness k2", unloading_stiffness, "it must exceed loading_stiffness k1");
    return Luding({loading_stiffness, unloading_stiffness, 0.0, 0.0, Luding::Interpolation::constant}, 1.0);
  }
};

// The registry entry (normal_law.hpp): Walton-Braun as the user gives it, with the composed
// model's viscosity and non-contact adhesion (both off by default).
struct WaltonBraunLaw : ViscosityAndAdhesion {
  static constexpr const char* name = "walton_braun";
  static constexpr const char* class_name = "WaltonBraun";
  static constexpr const char* doc =
      "Walton-Braun hysteretic spring, eq. 3.7: loading k1 d, unloading and re-loading k2 (d - d0)\n"
      "with a constant k2 > k1; without viscosity and adhesion e_n = sqrt(k1/k2) for every impact\n"
      "velocity. It is the Luding law with kc = 0 and constant k2 (same branches, no copy).";

  double k1 = required_value, k2 = required_value;

  static constexpr auto parameters() {
    using P = WaltonBraunLaw;
    const auto a = adhesion_parameters<P>();
    auto k2_field = number<P>({"k2", "N/m", "unloading and re-loading stiffness, > k1", "eq. 3.7"}, &P::k2, true).in(positive);
    k2_field.alias = "kp";  // restart files of version 1 wrote Walton-Braun's k2 as law.normal.kp
    return std::array<Parameter<P>, 6>{number<P>({"k1", "N/m", "loading stiffness", "eq. 3.7"}, &P::k1, true).in(positive), k2_field,
                                       viscosity_parameter<P>(), a[0], a[1], a[2]};
  }
  [[nodiscard]] LudingModel model(const Pair&) const {
    return LudingModel(WaltonBraun{k1, k2}.law(), gamma, adhesion());
  }
  [[nodiscard]] double loading_stiffness() const { return k1; }
};

}  // namespace mesocontact::contact
