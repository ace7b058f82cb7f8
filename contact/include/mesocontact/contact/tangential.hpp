#pragma once
// Tangential spring with Coulomb sliding (sec. 4.2.1; the bulk runs of chapters 4-6).
//
//   f_t = -kt xi - gamma_t v_t,     |f_t| <= mu_p |f_n|
// xi [m] is the accumulated tangential displacement of the contact point (the
// per-contact history), v_t [m/s] the tangential relative velocity of the
// contact point, f_n [N] the normal force. History rule per time step dt:
//   1. rotate xi into the current tangent plane (normal n), keeping its length;
//   2. xi += v_t dt;
//   3. trial force f_t = -kt xi - gamma_t v_t;
//   4. sliding if |f_t| > mu_p |f_n|: f_t is scaled to mu_p |f_n| and the spring
//      is rescaled to match it, xi = -(f_t + gamma_t v_t)/kt.
// The thesis's runs use kt = 2/7 kn, gamma_t = gamma_n/4. Units: kt [N/m],
// gamma_t [kg/s], mu_p [-].
// Hertz-Mindlin: with an effective shear modulus G* > 0 the spring's stiffness is Mindlin's
// no-slip k_t = 8 G* a, a = sqrt(R* d) the contact radius (Mindlin 1949; R* the reduced
// radius a1 a2/(a1 + a2), a wall one of infinite radius), evaluated each step at the current
// overlap; the stored xi is not rescaled when k_t changes (LAMMPS's "tangential mindlin").
// 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 [Pa].
#include <array>
#include <cmath>
#include <stdexcept>

#include "mesocontact/contact/branch.hpp"  // MESOCONTACT_HOT_INLINE
#include "mesocontact/contact/parameter.hpp"  // Field
#include "mesocontact/contact/validate.hpp"
#include "mesocontact/contact/vec3.hpp"

namespace mesocontact::contact {

// The fields the tangential parts share (the bulk's law.* keys and the Python parts).
inline constexpr Field kt_field{"kt", "N/m", "tangential stiffness (the thesis: 2/7 kn)", "sec. 4.2.1"};
inline constexpr Field gamma_t_field{"gamma_t", "kg/s", "tangential viscosity (the thesis: gamma_n/4)", "sec. 4.2.1"};
inline constexpr Field mu_field{"mu", "1", "Coulomb friction coefficient mu_p: |f_t| <= mu_p |f_n|", "sec. 4.2.1, ch. 4"};

struct CoulombFriction {
  double stiffness = 0.0;  // kt [N/m]
  double damping = 0.0;    // gamma_t [kg/s]
  double friction = 0.0;   // mu_p [-]
  double shear_modulus = 0.0;  // G* [Pa]; > 0: kt is Mindlin's 8 G* sqrt(R* d), not `stiffness`

  // The parameters as the bindings and config files name them (law.kt, law.gamma_t, law.mu).
  static constexpr std::array<Field, 4> fields() {
    return {{kt_field,
             gamma_t_field,
             mu_field,
             {"G_star_t", "Pa", "effective shear modulus G*: > 0 makes kt Mindlin's 8 G* sqrt(R* d) (0: the constant kt)",
              "Mindlin 1949"}}};
  }

  void validate() const {
    check::non_negative("CoulombFriction", "stiffness kt", stiffness);
    check::non_negative("CoulombFriction", "shear modulus G*", shear_modulus);
    if (!(stiffness > 0.0 || shear_modulus > 0.0))
      throw std::invalid_argument("CoulombFriction: the stiffness kt or the shear modulus G* must be > 0");
    check::non_negative("CoulombFriction", "damping gamma_t", damping);
    check::non_negative("CoulombFriction", "friction mu_p", friction);
  }

  // The spring's stiffness at overlap d [m] for reduced radius R* [m] (N/m).
  [[nodiscard]] MESOCONTACT_HOT_INLINE double stiffness_at(double reduced_radius, double d) const {
    return shear_modulus > 0.0 ? 8.0 * shear_modulus * std::sqrt(reduced_radius * (d > 0.0 ? d : 0.0)) : stiffness;
  }

  struct Result {
    Vec3 force;         // f_t [N]
    Vec3 displacement;  // new history xi [m]
    bool sliding = false;
  };

  // normal: unit contact normal; tangential_velocity: v_t (already in the tangent plane).
  // Written with selects rather than early returns: whether a contact slides flips from
  // step to step in a sheared packing, and a mispredicted branch costs more than step 4.
  [[nodiscard]] MESOCONTACT_HOT_INLINE Result update(Vec3 displacement, const Vec3& normal,
                                                     const Vec3& tangential_velocity, double dt,
                                                     double normal_force) const {
    return update(displacement, normal, tangential_velocity, dt, normal_force, stiffness);
  }
  // The same with the spring's stiffness kt [N/m] of this step given (stiffness_at).
  [[nodiscard]] MESOCONTACT_HOT_INLINE Result update(Vec3 displacement, const Vec3& normal,
                                                     const Vec3& tangential_velocity, double dt,
                                                     double normal_force, double kt) const {
    const double length2 = dot(displacement, displacement);
    displacement -= dot(displacement, normal) * normal;  // step 1
    const double projected2 = dot(displacement, displacement);
    const double keep = projected2 > 0.0 ? std::sqrt(length2 / projected2) : 1.0;
    displacement *= keep;
    displacement += dt * tangential_velocity;  // step 2
    Vec3 force = -kt * displacement - damping * tangential_velocity;  // step 3
    const double limit = friction * std::fabs(normal_force);
    const double magnitude2 = dot(force, force);
    const bool sliding = magnitude2 > limit * limit;
    const double scale = sliding ? limit / std::sqrt(magnitude2) : 1.0;  // step 4 (magnitude2 > 0 when sliding)
    force *= scale;
    const Vec3 slid = (kt > 0.0 ? -1.0 / kt : 0.0) * (force + damping * tangential_velocity);
    return {force, sliding ? slid : displacement, sliding};
  }
};

// The tangential parts as a user gives them (Python's mesocontact.Coulomb and .Mindlin), each
// with its table (parameter.hpp), as the normal laws' registry entries: the Python classes,
// their signatures, docstrings, properties, repr and pickling come from these.
struct CoulombSpring {
  static constexpr const char* name = "coulomb";
  static constexpr const char* class_name = "Coulomb";
  static constexpr const char* doc =
      "The tangential part: a spring-dashpot limited by Coulomb friction (thesis sec. 4.2.1): the\n"
      "spring xi follows the tangential slip, f_t = -kt xi - gamma_t v_t, capped at mu f_n (the\n"
      "spring is then reset to the cap). kt = 0 (and mu = 0): no tangential force.";

  double kt = required_value, gamma_t = 0.0, mu = 0.0;

  static constexpr auto parameters() {
    using P = CoulombSpring;
    return std::array<Parameter<P>, 3>{
        number<P>(kt_field, &P::kt, true).in(non_negative), number<P>(gamma_t_field, &P::gamma_t).in(non_negative),
        number<P>(mu_field, &P::mu).in(non_negative)};
  }
  void validate() const {
    check::non_negative("Coulomb", "kt", kt);
    check::non_negative("Coulomb", "gamma_t", gamma_t);
    check::non_negative("Coulomb", "mu", mu);
    if (mu > 0.0 && !(kt > 0.0)) check::fail("Coulomb", "kt", kt, "mu > 0 needs a tangential stiffness kt > 0");
  }
};

struct MindlinSpring {
  static constexpr const char* name = "mindlin";
  static constexpr const char* class_name = "Mindlin";
  static constexpr const char* doc =
      "The tangential part of Hertz-Mindlin contacts: the Coulomb spring with Mindlin's no-slip\n"
      "stiffness k_t = 8 G* sqrt(R* d) at the current overlap d (Mindlin 1949; R* = a1 a2/(a1 + a2),\n"
      "a wall one of infinite radius); xi is not rescaled when k_t changes.";

  double G_star = required_value, gamma_t = 0.0, mu = 0.0;

  static constexpr auto parameters() {
    using P = MindlinSpring;
    return std::array<Parameter<P>, 3>{
        number<P>({"G_star", "Pa", "effective shear modulus G*, 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2", "Mindlin 1949"},
                  &P::G_star, true)
            .in(positive),
        number<P>(gamma_t_field, &P::gamma_t).in(non_negative), number<P>(mu_field, &P::mu).in(non_negative)};
  }
  void validate() const {
    check::positive("Mindlin", "G_star", G_star);
    check::non_negative("Mindlin", "gamma_t", gamma_t);
    check::non_negative("Mindlin", "mu", mu);
  }
};

}  // namespace mesocontact::contact
