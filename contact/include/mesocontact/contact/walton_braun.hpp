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

}  // namespace mesocontact::contact
