#pragma once
// Non-contact adhesion, eq. 3.15-3.16. Adds to the contact force.
//
//   reversible:  f_adh = -f_a                 for d > 0
//                f_adh = -kc_a d - f_a        for d_a < d < 0   (attractive range)
//                f_adh = 0                    for d <= d_a,  d_a = -f_a/kc_a < 0
//   jump-in:     no force while the pair first approaches (d < 0); -f_a at and
//                after contact; from then on (separation, and any later
//                approach of the same pair) the reversible law applies.
// The thesis takes kc_a = kc of the contact law.
// Units: f_a [N], kc_a [N/m], d [m].
#include "mesocontact/contact/validate.hpp"
#include "mesocontact/contact/value_names.hpp"

namespace mesocontact::contact {

struct NonContactAdhesion {
  enum class Mode : unsigned char { jump_in, reversible };

  double force = 0.0;      // f_a  [N], >= 0; 0 switches non-contact adhesion off
  double stiffness = 0.0;  // kc_a [N/m], > 0 when f_a > 0
  Mode mode = Mode::jump_in;

  void validate() const {
    check::non_negative("NonContactAdhesion", "force f_a (fa)", force);
    if (force > 0.0) check::positive("NonContactAdhesion", "stiffness kc_a (kc_adh)", stiffness);
    else check::non_negative("NonContactAdhesion", "stiffness kc_a (kc_adh)", stiffness);
  }
  [[nodiscard]] bool active() const { return force > 0.0; }
  [[nodiscard]] double range() const { return active() ? -force / stiffness : 0.0; }  // d_a [m], eq. 3.16
  // Whether the attractive range acts for a pair that has (not) touched yet.
  [[nodiscard]] bool acts_outside_contact(bool touched) const {
    return active() && (mode == Mode::reversible || touched);
  }
  // Energy of the attractive range, zero beyond it: U(d) = -kc_a (d - d_a)^2/2 for d_a < d < 0.
  [[nodiscard]] double potential(double d) const {
    if (!active()) return 0.0;
    const double da = range();
    if (d <= da) return 0.0;
    if (d < 0.0) return -0.5 * stiffness * (d - da) * (d - da);
    return -0.5 * stiffness * da * da - force * d;
  }
};

inline constexpr ValueNames<NonContactAdhesion::Mode, 3> non_contact_names{
    "non_contact",
    {{{NonContactAdhesion::Mode::jump_in, "jump-in"},
      {NonContactAdhesion::Mode::reversible, "reversible"},
      {NonContactAdhesion::Mode::jump_in, "jump_in"}}}};

}  // namespace mesocontact::contact
