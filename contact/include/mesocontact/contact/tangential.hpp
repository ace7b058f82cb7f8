#pragma once
// The tangential part of a contact: a spring with Coulomb sliding (sec. 4.2.1; the bulk runs of
// chapters 4-6), with a constant stiffness (CoulombFriction) or Mindlin's (MindlinFriction).
//
//   f_t = -kt xi - gamma_t v_t,     |f_t| <= mu_p |f_n|
// xi [m] is the accumulated tangential displacement of the contact point (the
// per-contact history), v_t [m/s] the tangential relative velocity of the
// contact point, f_n [N] the normal force. History rule per time step dt (coulomb_slide):
//   1. rotate xi into the current tangent plane (normal n), keeping its length;
//   2. xi += v_t dt;
//   3. trial force f_t = -kt xi - gamma_t v_t;
//   4. sliding if |f_t| > mu_p |f_n|: f_t is scaled to mu_p |f_n| and the spring
//      is rescaled to match it, xi = -(f_t + gamma_t v_t)/kt.
// The thesis's runs use kt = 2/7 kn, gamma_t = gamma_n/4. Units: kt [N/m],
// gamma_t [kg/s], mu_p [-].
// Hertz-Mindlin: the spring's stiffness is Mindlin's no-slip k_t = 8 G* a, a = sqrt(R* d) the
// contact radius (Mindlin 1949; R* the reduced radius a1 a2/(a1 + a2), a wall one of infinite
// radius), evaluated each step at the current overlap; the stored xi is not rescaled when k_t
// changes (LAMMPS's "tangential mindlin"). 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 [Pa].
//
// History (both models): xi, a vector in the tangent plane of the first body's frame. Across a
// periodic image it turns with the frame; seen from the other body (the labels swapped) it is
// -xi (the slip of j over i is minus that of i over j).
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mesocontact/contact/branch.hpp"  // MESOCONTACT_HOT_INLINE
#include "mesocontact/contact/registry.hpp"
#include "mesocontact/contact/parameter.hpp"  // Field
#include "mesocontact/contact/validate.hpp"
#include "mesocontact/contact/vec3.hpp"

namespace mesocontact::contact {

// The fields the tangential parts share (the bulk's law.* keys and the Python parts).
inline constexpr Field kt_field{"kt", "N/m", "tangential stiffness (the thesis: 2/7 kn)", "sec. 4.2.1"};
inline constexpr Field gamma_t_field{"gamma_t", "kg/s", "tangential viscosity (the thesis: gamma_n/4)", "sec. 4.2.1"};
inline constexpr Field mu_field{"mu", "1", "Coulomb friction coefficient mu_p: |f_t| <= mu_p |f_n|", "sec. 4.2.1, ch. 4"};
inline constexpr Field G_star_field{"G_star", "Pa", "effective shear modulus G*, 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2",
                                    "Mindlin 1949"};

// One step of the slider (steps 1-4 above) with the spring's stiffness kt [N/m] of this step.
// T: double, or a pack of SIMD lanes (vec3.hpp): one definition for the scalar kernel and the
// bulk engine's vector one, which computes in each lane exactly what this computes.
template <class T>
struct BasicSlideResult {
  BasicVec3<T> force;         // f_t [N]
  BasicVec3<T> displacement;  // new history xi [m]
  decltype(T{} > T{}) sliding{};  // bool, or the lanes' mask
};
using SlideResult = BasicSlideResult<double>;
// normal: unit contact normal; tangential_velocity: v_t (already in the tangent plane).
// Written with selects rather than early returns: whether a contact slides flips from
// step to step in a sheared packing, and a mispredicted branch costs more than step 4.
template <class T>
[[nodiscard]] MESOCONTACT_HOT_INLINE BasicSlideResult<T> coulomb_slide(
    BasicVec3<T> displacement, const BasicVec3<T>& normal, const BasicVec3<T>& tangential_velocity,
    const Scalar<T>& dt, const Scalar<T>& normal_force, const Scalar<T>& kt, const Scalar<T>& damping,
    const Scalar<T>& friction) {
  using std::fabs;
  using std::sqrt;
  const T length2 = dot(displacement, displacement);
  displacement -= dot(displacement, normal) * normal;  // step 1
  const T projected2 = dot(displacement, displacement);
  const T keep = select(projected2 > T(0.0), sqrt(length2 / projected2), T(1.0));
  displacement *= keep;
  displacement += dt * tangential_velocity;  // step 2
  BasicVec3<T> force = -kt * displacement - damping * tangential_velocity;  // step 3
  const T limit = friction * fabs(normal_force);
  const T magnitude2 = dot(force, force);
  const auto sliding = magnitude2 > limit * limit;
  const T scale = select(sliding, limit / sqrt(magnitude2), T(1.0));  // step 4 (magnitude2 > 0 when sliding)
  force *= scale;
  const BasicVec3<T> slid = select(kt > T(0.0), T(-1.0) / kt, T(0.0)) * (force + damping * tangential_velocity);
  return {force, select(sliding, slid, displacement), sliding};
}

// The history both tangential models keep, and how it transforms (LAMMPS's history transfer):
// xi [m], a tangent vector in the first body's frame. `turn` is the rotation into a periodic
// image's frame (the bulk's Domain); seen from the other body, the slip of j over i is -xi.
struct TangentVectorHistory {
  using State = Vec3;
  static constexpr std::array<const char*, 3> history_fields{"xi_x", "xi_y", "xi_z"};  // restart files
  static State fresh() { return {}; }
  template <class Turn>
  static State in_frame(const State& xi, Turn&& turn) {
    return turn(xi);
  }
  template <class TurnBack>
  static State from_other_side(const State& xi, TurnBack&& turn_back) {
    return -1.0 * turn_back(xi);
  }
};

// The constant spring (the thesis's chapters 4-6). kt = 0: no tangential force.
struct CoulombFriction {
  double stiffness = 0.0;  // kt [N/m]
  double damping = 0.0;    // gamma_t [kg/s]
  double friction = 0.0;   // mu_p [-]

  using Result = SlideResult;
  using History = TangentVectorHistory;
  static constexpr bool constant_stiffness = true;

  // The part's rules, checked here only (the entry CoulombSpring checks through its model).
  void validate() const {
    check::non_negative("Coulomb", "stiffness kt", stiffness);
    check::non_negative("Coulomb", "damping gamma_t", damping);
    check::non_negative("Coulomb", "friction mu_p", friction);
    if (friction > 0.0 && !(stiffness > 0.0))
      check::fail("Coulomb", "stiffness kt", stiffness, "mu > 0 needs a tangential stiffness kt > 0");
  }
  // Whether the part exerts a force at all (kt = 0: none, and its history stays zero).
  [[nodiscard]] bool active() const { return stiffness > 0.0; }
  // The spring's stiffness at overlap d [m] for reduced radius R* [m] (N/m).
  [[nodiscard]] MESOCONTACT_HOT_INLINE double stiffness_at(double /*reduced_radius*/, double /*d*/) const {
    return stiffness;
  }
  [[nodiscard]] MESOCONTACT_HOT_INLINE Result update(Vec3 displacement, const Vec3& normal,
                                                     const Vec3& tangential_velocity, double dt,
                                                     double normal_force) const {
    return coulomb_slide(displacement, normal, tangential_velocity, dt, normal_force, stiffness, damping, friction);
  }
  // The same with the spring's stiffness kt [N/m] of this step given (stiffness_at); T: double
  // or the bulk engine's lanes (one contact per lane).
  template <class T>
  [[nodiscard]] MESOCONTACT_HOT_INLINE BasicSlideResult<T> update(BasicVec3<T> displacement, const BasicVec3<T>& normal,
                                                                  const BasicVec3<T>& tangential_velocity,
                                                                  const Scalar<T>& dt, const Scalar<T>& normal_force,
                                                                  const Scalar<T>& kt) const {
    return coulomb_slide(displacement, normal, tangential_velocity, dt, normal_force, kt, T(damping), T(friction));
  }
};

// Mindlin's no-slip spring k_t = 8 G* sqrt(R* d) at the current overlap, with the same slider.
struct MindlinFriction {
  double shear_modulus = 0.0;  // G* [Pa]
  double damping = 0.0;        // gamma_t [kg/s]
  double friction = 0.0;       // mu_p [-]

  using Result = SlideResult;
  using History = TangentVectorHistory;
  static constexpr bool constant_stiffness = false;

  // The part's rules, checked here only (the entry MindlinSpring checks through its model).
  void validate() const {
    check::positive("Mindlin", "G_star", shear_modulus);
    check::non_negative("Mindlin", "damping gamma_t", damping);
    check::non_negative("Mindlin", "friction mu_p", friction);
  }
  [[nodiscard]] bool active() const { return true; }
  [[nodiscard]] MESOCONTACT_HOT_INLINE double stiffness_at(double reduced_radius, double d) const {
    return 8.0 * shear_modulus * std::sqrt(reduced_radius * (d > 0.0 ? d : 0.0));
  }
  template <class T>  // double or lanes, as CoulombFriction::update
  [[nodiscard]] MESOCONTACT_HOT_INLINE BasicSlideResult<T> update(BasicVec3<T> displacement, const BasicVec3<T>& normal,
                                                                  const BasicVec3<T>& tangential_velocity,
                                                                  const Scalar<T>& dt, const Scalar<T>& normal_force,
                                                                  const Scalar<T>& kt) const {
    return coulomb_slide(displacement, normal, tangential_velocity, dt, normal_force, kt, T(damping), T(friction));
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
  void validate() const { (void)model(); }
  // The part's model, validated (CoulombFriction::validate: the rules, once).
  [[nodiscard]] CoulombFriction model() const {
    const CoulombFriction m{kt, gamma_t, mu};
    m.validate();
    return m;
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
        number<P>(G_star_field, &P::G_star, true).in(positive),
        number<P>(gamma_t_field, &P::gamma_t).in(non_negative), number<P>(mu_field, &P::mu).in(non_negative)};
  }
  void validate() const { (void)model(); }
  [[nodiscard]] MindlinFriction model() const {
    const MindlinFriction m{G_star, gamma_t, mu};
    m.validate();
    return m;
  }
};

// The registry of tangential parts: one line each (as NormalLaws).
using TangentialParts = LawRegistry<CoulombSpring,   // the constant spring
                                    MindlinSpring>;  // Mindlin's k_t(d)

// The tangential slot of a contact model: a part as a value (registry.hpp's Part), which entry
// and its parameters; none given: a Coulomb spring without stiffness (no tangential force).
struct TangentialSlot {
  using Registry = TangentialParts;
  static constexpr const char* what = "tangential";
  static Registry::Laws none() {
    CoulombSpring e;
    e.kt = 0.0;
    return e;
  }
};
using TangentialPart = Part<TangentialSlot>;

}  // namespace mesocontact::contact
