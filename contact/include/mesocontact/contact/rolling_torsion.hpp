#pragma once
// Rolling and torsion resistance after Luding (2008, "Cohesive, frictional powders", Granular
// Matter 10:235, eq. 15-20): spring-dashpot-slider elements on the rolling and torsion
// displacements, the same scheme as the tangential spring (contact/tangential.hpp).
//
//   rolling (eq. 15):  v_r = -L_r n x (w_i - w_j)            [m/s]
//   torsion (eq. 16):  v_o =  L_o (n . (w_i - w_j)) n          [m/s]
//   f = -k xi - gamma v,   |f| <= mu F                          (eq. 18-20)
//   torques: rolling q_i = L_r n x f_r, torsion q_i = L_o f_o n; q_j = -q_i
// n is the unit normal from i to j, w the spins [rad/s], xi [m] the spring (history). f_r and
// f_o are pseudo-forces: they act through the torques only, never on the centres of mass, and
// the two torques cancel (angular momentum is conserved). With the same L in the velocity and
// the torque, q_i . w_i + q_j . w_j = f . v: the springs store what the torques put in, the
// dashpots and sliders only dissipate.
//
// History rule per time step dt (the tangential slider's, coulomb_slide): rotate xi into the
// current tangent plane keeping its length (rolling only; the torsion spring is along n and is
// stored as the scalar s, xi_o = s n), xi += v dt, trial f = -k xi - gamma v, and when
// |f| > mu F: f is scaled to mu F and xi = -(f + gamma v)/k. F is the normal load of the limit,
// given by the caller (Luding: f_n + kc d, the force above the adhesive branch, floored at 0).
// Transforms: xi_r turns with a periodic image's frame and is unchanged seen from the other body
// (n and w_i - w_j both flip); s is a scalar and is unchanged too (xi_o = s n flips with n).
// Energy (measured by the tests): without damping the elements never create energy; with
// gamma > 0, eq. 20's reset xi = -(f + gamma v)/k leaves a sliding spring holding gamma v/k, so
// a slip step under a vanishing load (F -> 0: the adhesive branch) can store up to
// (gamma |v|)^2/(2k) that no work paid for. That is Luding's eq. 20 as written and LAMMPS's
// `rolling sds` (kept so that their coefficients carry over); the tangential slider shares it.
//
// The length L (uncertain: the sources disagree, so it is a parameter): "a*" (the default) is
// the reduced radius a_i a_j/(a_i + a_j), with the radii corrected for the overlap, a' = a - d/2,
// for rolling and uncorrected for torsion, the most probable reading of Luding (2008), and what
// LAMMPS's `rolling sds` and `twisting sds` use (with uncorrected radii); "2a*" doubles it
// (MercuryDPM's choice): it multiplies the rolling stiffness k L^2 by 4 and the torque cap by 2.
// A wall is a body of infinite radius: L = a_i' (rolling) or a_i (torsion), or twice that.
// Units: k [N/m], gamma [kg/s], mu [-], L [m].
//
// The slots (registry.hpp): rolling = none | luding | sds, torsion = none | luding | sds |
// marshall, the sds entries LAMMPS's `rolling sds` and `twisting sds` with LAMMPS's coefficients,
// marshall LAMMPS's `twisting marshall` (its coefficients from the tangential part's).
#include <array>
#include <cmath>

#include "mesocontact/contact/parameter.hpp"
#include "mesocontact/contact/registry.hpp"
#include "mesocontact/contact/tangential.hpp"  // coulomb_slide
#include "mesocontact/contact/validate.hpp"
#include "mesocontact/contact/value_names.hpp"
#include "mesocontact/contact/vec3.hpp"

namespace mesocontact::contact {

enum class LeverLength : unsigned char { reduced_radius, twice_reduced_radius };
// How the length is written (config, restart files, Python).
inline constexpr ValueNames<LeverLength, 2> lever_length_names{
    "length", {{{LeverLength::reduced_radius, "a*"}, {LeverLength::twice_reduced_radius, "2a*"}}}};

// L [m] for radii ai, aj (aj = 0: a wall, of infinite radius).
[[nodiscard]] inline double lever_length(LeverLength mode, double ai, double aj) {
  const double r = aj > 0.0 ? ai * aj / (ai + aj) : ai;
  return mode == LeverLength::twice_reduced_radius ? 2.0 * r : r;
}

// The history of the rolling spring: a tangent vector, turned with a periodic image's frame,
// the same seen from the other body.
struct RollingHistory {
  using State = Vec3;
  static constexpr std::array<const char*, 3> history_fields{"xi_r_x", "xi_r_y", "xi_r_z"};
  static State fresh() { return {}; }
  template <class Turn>
  static State in_frame(const State& xi, Turn&& turn) {
    return turn(xi);
  }
  template <class TurnBack>
  static State from_other_side(const State& xi, TurnBack&& turn_back) {
    return turn_back(xi);
  }
};
// The torsion spring's history: the scalar s of xi_o = s n, the same in every frame and from
// either body.
struct TorsionHistory {
  using State = double;
  static constexpr std::array<const char*, 1> history_fields{"xi_o"};
  static State fresh() { return 0.0; }
  template <class Turn>
  static State in_frame(const State& s, Turn&&) {
    return s;
  }
  template <class TurnBack>
  static State from_other_side(const State& s, TurnBack&&) {
    return s;
  }
};

struct RollingResult {
  Vec3 torque_i;  // on i [N m]; on j: minus it
  Vec3 force;     // the pseudo-force f_r [N]
  Vec3 spring;    // new xi_r [m]
  bool sliding = false;
};

// Luding's rolling element (eq. 15, 17-20).
struct RollingResistance {
  double stiffness = 0.0;  // k_r [N/m]
  double damping = 0.0;    // gamma_r [kg/s]
  double friction = 0.0;   // mu_r [-]
  LeverLength length = LeverLength::reduced_radius;
  bool corrected_radii = true;  // L from a - d/2 (Luding 2008) or from the undeformed radii (LAMMPS's sds)
  using History = RollingHistory;

  void validate() const {
    check::non_negative("RollingResistance", "stiffness k_r", stiffness);
    check::non_negative("RollingResistance", "damping gamma_r", damping);
    check::non_negative("RollingResistance", "friction mu_r", friction);
  }
  // Whether the element exerts a torque at all (mu_r = 0 caps it at zero; none: no spring).
  [[nodiscard]] bool active() const { return friction > 0.0 && (stiffness > 0.0 || damping > 0.0); }
  // L_r [m] for radii ai, aj (aj = 0: a wall) at overlap d: the corrected radii a - d/2, or the
  // undeformed ones.
  [[nodiscard]] double lever(double ai, double aj, double d) const {
    if (!corrected_radii) return lever_length(length, ai, aj);
    return lever_length(length, ai - 0.5 * d, aj > 0.0 ? aj - 0.5 * d : 0.0);
  }
  // n: unit normal from i to j; wi, wj: the spins [rad/s]; L [m] (lever); F [N] >= 0, the load
  // of the limit. Before eq. 17's projection the spring turns about n with the pair's mean spin,
  // by (w_i + w_j)/2 . n dt: the projection alone follows the tilt of n but not a rigid rotation
  // about n itself, which would leave xi behind the pair (found by the rigid-rotation test).
  [[nodiscard]] RollingResult update(Vec3 xi, const Vec3& n, const Vec3& wi, const Vec3& wj, double L, double load,
                                     double dt) const {
    const double twist = 0.5 * dot(wi + wj, n) * dt;
    xi = std::cos(twist) * xi + std::sin(twist) * cross(n, xi) + (1.0 - std::cos(twist)) * dot(n, xi) * n;
    const Vec3 v = -L * cross(n, wi - wj);  // eq. 15
    const SlideResult r = coulomb_slide(xi, n, v, dt, load, stiffness, damping, friction);
    return {L * cross(n, r.force), r.force, r.displacement, r.sliding};
  }
};

struct TorsionResult {
  Vec3 torque_i;    // on i [N m]; on j: minus it
  double force;     // f_o along n [N]
  double spring;    // new s [m]
  bool sliding = false;
};

// In slip, the capped force takes the sign of the trial force (Luding 2008, eq. 20) or that of
// the twist rate (LAMMPS's twisting sds: the torque opposes the twist; the two agree whenever
// the spring resists the motion, and differ when the spring drives it).
enum class SlipSign : unsigned char { trial_force, twist_rate };

// Luding's torsion element (eq. 16, 18-20), its spring along n.
struct TorsionResistance {
  double stiffness = 0.0;  // k_o [N/m]
  double damping = 0.0;    // gamma_o [kg/s]
  double friction = 0.0;   // mu_o [-]
  LeverLength length = LeverLength::reduced_radius;
  // > 0: L is this fixed length [m] instead of the radii's (LAMMPS's twisting sds: L = 1 m makes
  // s the twist angle [rad m], k_o a torque per radian [N m/rad], mu_o F a torque [N m])
  double fixed_lever = 0.0;
  SlipSign slip_sign = SlipSign::trial_force;
  // true: the coefficients are the tangential part's at each contact (Marshall 2009, eq. 32-33:
  // at_contact); the three above are then unused (LAMMPS's twisting marshall)
  bool from_tangential = false;
  using History = TorsionHistory;

  void validate() const {
    check::non_negative("TorsionResistance", "stiffness k_o", stiffness);
    check::non_negative("TorsionResistance", "damping gamma_o", damping);
    check::non_negative("TorsionResistance", "friction mu_o", friction);
  }
  // Whether the element can exert a torque (from the tangential part: whenever that has friction,
  // check_torsion_with).
  [[nodiscard]] bool active() const { return from_tangential || (friction > 0.0 && (stiffness > 0.0 || damping > 0.0)); }
  // The element at a contact whose tangential spring has stiffness kt [N/m] (this step's: Mindlin's
  // depends on d), dashpot gamma_t [kg/s] and friction mu_t, for reduced radius R* [m] (a wall: a_i)
  // and overlap d [m]: itself, or for from_tangential Marshall's (2009) eq. 32-33 with the contact
  // radius a = sqrt(R* d) (the Hertzian disc, as LAMMPS):
  //   k = kt a^2/2 [N m/rad],  gamma = gamma_t a^2/2 [N m s/rad],  mu = 2 mu_t a/3 [m]
  // on the twist angle (a fixed lever of 1 m: s [rad m]); 2 a/3 is the lever of a uniform shear
  // traction mu_t F/(pi a^2) over the disc, so |M| <= 2 mu_t F a/3 is the disc's full slip.
  [[nodiscard]] TorsionResistance at_contact(double kt, double gamma_t, double mu_t, double reduced_radius,
                                             double d) const {
    if (!from_tangential) return *this;
    const double a2 = reduced_radius * (d > 0.0 ? d : 0.0);
    TorsionResistance m = *this;
    m.stiffness = 0.5 * kt * a2, m.damping = 0.5 * gamma_t * a2, m.friction = 2.0 / 3.0 * mu_t * std::sqrt(a2);
    return m;
  }
  // L_o [m]: the uncorrected radii (or the fixed lever).
  [[nodiscard]] double lever(double ai, double aj, double /*d*/) const {
    return fixed_lever > 0.0 ? fixed_lever : lever_length(length, ai, aj);
  }
  [[nodiscard]] TorsionResult update(double s, const Vec3& n, const Vec3& wi, const Vec3& wj, double L, double load,
                                     double dt) const {
    const double v = L * dot(n, wi - wj);  // eq. 16, along n
    s += v * dt;
    double f = -stiffness * s - damping * v;
    const double limit = friction * std::fabs(load);
    const bool sliding = std::fabs(f) > limit;
    if (sliding) {
      f = slip_sign == SlipSign::trial_force ? std::copysign(limit, f) : -limit * ((v > 0.0) - (v < 0.0));
      s = stiffness > 0.0 ? -(f + damping * v) / stiffness : 0.0;
    }
    return {(L * f) * n, f, s, sliding};
  }
};

// The parts as a user gives them, with their tables (parameter.hpp).
inline constexpr Field length_field{"length", "",
                                    "the length L of the rolling and torsion velocities and torques: a* "
                                    "(the reduced radius, Luding 2008 as read) or 2a*",
                                    "Luding 2008 eq. 15-16"};

struct LudingRolling {
  static constexpr const char* name = "luding";
  static constexpr const char* class_name = "LudingRolling";
  static constexpr const char* doc =
      "Rolling resistance after Luding (2008, eq. 15, 17-20): a spring-dashpot on the rolling\n"
      "displacement, v_r = -L n x (w_i - w_j), capped at mu_r F (F the normal load above the\n"
      "adhesive branch); it acts through the torques L n x f_r only.";

  double kr = required_value, gamma_r = 0.0, mu_r = 0.0;
  LeverLength length = LeverLength::reduced_radius;

  static constexpr auto parameters() {
    using P = LudingRolling;
    return std::array<Parameter<P>, 4>{
        number<P>({"kr", "N/m", "rolling stiffness (Luding 2008, Table 2: 0.1 kp)", "Luding 2008 eq. 18"}, &P::kr, true)
            .in(non_negative),
        number<P>({"gamma_r", "kg/s", "rolling viscosity", "Luding 2008 eq. 18"}, &P::gamma_r).in(non_negative),
        number<P>({"mu_r", "1", "rolling friction coefficient: |f_r| <= mu_r F", "Luding 2008 eq. 19-20"}, &P::mu_r)
            .in(non_negative),
        option<P, &P::length, lever_length_names>(length_field)};
  }
  void validate() const { (void)model(); }
  [[nodiscard]] RollingResistance model() const {
    const RollingResistance m{kr, gamma_r, mu_r, length};
    m.validate();
    return m;
  }
};

struct LudingTorsion {
  static constexpr const char* name = "luding";
  static constexpr const char* class_name = "LudingTorsion";
  static constexpr const char* doc =
      "Torsion resistance after Luding (2008, eq. 16, 18-20): a spring-dashpot on the twist,\n"
      "v_o = L (n . (w_i - w_j)) n, capped at mu_o F; it acts through the torques L f_o n only.";

  double ko = required_value, gamma_o = 0.0, mu_o = 0.0;
  LeverLength length = LeverLength::reduced_radius;

  static constexpr auto parameters() {
    using P = LudingTorsion;
    return std::array<Parameter<P>, 4>{
        number<P>({"ko", "N/m", "torsion stiffness (Luding 2008, Table 2: 0.1 kp)", "Luding 2008 eq. 18"}, &P::ko, true)
            .in(non_negative),
        number<P>({"gamma_o", "kg/s", "torsion viscosity", "Luding 2008 eq. 18"}, &P::gamma_o).in(non_negative),
        number<P>({"mu_o", "1", "torsion friction coefficient: |f_o| <= mu_o F", "Luding 2008 eq. 19-20"}, &P::mu_o)
            .in(non_negative),
        option<P, &P::length, lever_length_names>(length_field)};
  }
  void validate() const { (void)model(); }
  [[nodiscard]] TorsionResistance model() const {
    const TorsionResistance m{ko, gamma_o, mu_o, length};
    m.validate();
    return m;
  }
};

// No rolling or no torsion resistance (the default: the thesis's contacts have neither).
struct NoRolling {
  static constexpr const char* name = "none";
  static constexpr const char* class_name = "NoRolling";
  static constexpr const char* doc = "No rolling resistance: the spins are coupled by the tangential force only.";
  static constexpr std::array<Parameter<NoRolling>, 0> parameters() { return {}; }
  void validate() const { (void)model(); }
  [[nodiscard]] RollingResistance model() const { return {}; }
};
struct NoTorsion {
  static constexpr const char* name = "none";
  static constexpr const char* class_name = "NoTorsion";
  static constexpr const char* doc = "No torsion resistance: nothing resists a relative spin about the normal.";
  static constexpr std::array<Parameter<NoTorsion>, 0> parameters() { return {}; }
  void validate() const { (void)model(); }
  [[nodiscard]] TorsionResistance model() const { return {}; }
};

// LAMMPS's `rolling sds k_roll gamma_roll mu_roll` (pair granular), so that its coefficients
// carry over: Luding's element with L = R* of the undeformed radii. What still differs from
// LAMMPS: the load of the limit is f_n + kc d floored at 0 here (LAMMPS: |f_n|, or its critical
// force for JKR and DMT), and the spring also turns with the pair's mean spin about n.
struct SdsRolling {
  static constexpr const char* name = "sds";
  static constexpr const char* class_name = "SdsRolling";
  static constexpr const char* doc =
      "LAMMPS's rolling sds (pair granular): a spring-dashpot-slider on the rolling displacement,\n"
      "v_r = -R* n x (w_i - w_j) with R* from the undeformed radii, capped at mu_roll F.";

  double k_roll = required_value, gamma_roll = 0.0, mu_roll = 0.0;

  static constexpr auto parameters() {
    using P = SdsRolling;
    return std::array<Parameter<P>, 3>{
        number<P>({"k_roll", "N/m", "rolling stiffness", "LAMMPS pair granular, rolling sds"}, &P::k_roll, true)
            .in(non_negative),
        number<P>({"gamma_roll", "kg/s", "rolling damping", "LAMMPS pair granular, rolling sds"}, &P::gamma_roll)
            .in(non_negative),
        number<P>({"mu_roll", "1", "rolling friction coefficient: |f_r| <= mu_roll F", "LAMMPS pair granular"},
                  &P::mu_roll)
            .in(non_negative)};
  }
  void validate() const { (void)model(); }
  [[nodiscard]] RollingResistance model() const {
    RollingResistance m{k_roll, gamma_roll, mu_roll, LeverLength::reduced_radius};
    m.corrected_radii = false;
    m.validate();
    return m;
  }
};

// LAMMPS's `twisting sds k_twist gamma_twist mu_twist`: a torque spring on the twist angle,
// M = -k_twist theta - gamma_twist (n . (w_i - w_j)), |M| <= mu_twist F, the capped torque
// opposing the twist rate (Marshall 2009 as LAMMPS writes it). It is the torsion element with
// a fixed lever of 1 m (s = theta [rad m]) and SlipSign::twist_rate.
struct SdsTwisting {
  static constexpr const char* name = "sds";
  static constexpr const char* class_name = "SdsTwisting";
  static constexpr const char* doc =
      "LAMMPS's twisting sds (pair granular): a torque spring-dashpot-slider on the twist angle,\n"
      "M = -k_twist theta - gamma_twist (n . (w_i - w_j)), capped at mu_twist F, opposing the twist rate.";

  double k_twist = required_value, gamma_twist = 0.0, mu_twist = 0.0;

  static constexpr auto parameters() {
    using P = SdsTwisting;
    return std::array<Parameter<P>, 3>{
        number<P>({"k_twist", "N m/rad", "twisting stiffness", "LAMMPS pair granular, twisting sds"}, &P::k_twist, true)
            .in(non_negative),
        number<P>({"gamma_twist", "N m s/rad", "twisting damping", "LAMMPS pair granular, twisting sds"},
                  &P::gamma_twist)
            .in(non_negative),
        number<P>({"mu_twist", "m", "twisting friction: |M| <= mu_twist F", "LAMMPS pair granular, twisting sds"},
                  &P::mu_twist)
            .in(non_negative)};
  }
  void validate() const { (void)model(); }
  [[nodiscard]] TorsionResistance model() const {
    TorsionResistance m{k_twist, gamma_twist, mu_twist, LeverLength::reduced_radius, 1.0, SlipSign::twist_rate};
    m.validate();
    return m;
  }
};

// LAMMPS's `twisting marshall` (Marshall 2009, eq. 32-33): no coefficients of its own; at each
// contact k = kt a^2/2, gamma = gamma_t a^2/2 and mu = 2 mu_t a/3 from the tangential part's
// spring, dashpot and friction and the contact radius a = sqrt(R* d) (TorsionResistance::
// at_contact), on the twist angle as SdsTwisting. With a Mindlin part kt is its stiffness at the
// contact, 8 G* a (so k = 4 G* a^3, Marshall's reading; LAMMPS multiplies its Mindlin coefficient
// 8 G*, not the stiffness, by a^2/2). A tangential part with friction is needed
// (check_torsion_with).
struct MarshallTwisting {
  static constexpr const char* name = "marshall";
  static constexpr const char* class_name = "MarshallTwisting";
  static constexpr const char* doc =
      "LAMMPS's twisting marshall (Marshall 2009, eq. 32-33): the twisting spring-dashpot-slider of\n"
      "SdsTwisting with its coefficients from the tangential part and the contact radius a = sqrt(R* d):\n"
      "k_twist = kt a^2/2, gamma_twist = gamma_t a^2/2, mu_twist = 2 mu a/3. Needs a tangential part with mu > 0.";

  static constexpr std::array<Parameter<MarshallTwisting>, 0> parameters() { return {}; }
  void validate() const { (void)model(); }
  [[nodiscard]] TorsionResistance model() const {
    TorsionResistance m{0.0, 0.0, 0.0, LeverLength::reduced_radius, 1.0, SlipSign::twist_rate};
    m.from_tangential = true;
    return m;
  }
};

// The one rule across slots: a torsion part that reads the tangential part's coefficients
// (MarshallTwisting) needs one with a spring and friction (std::invalid_argument otherwise);
// `tangential` is the tangential part's model (CoulombFriction, MindlinFriction).
template <class Tangential>
void check_torsion_with(const TorsionResistance& torsion, const Tangential& tangential) {
  if (torsion.from_tangential && !(tangential.active() && tangential.friction > 0.0))
    check::fail("MarshallTwisting", "the tangential part's mu", tangential.friction,
                "twisting marshall takes its coefficients from the tangential part (Marshall 2009, eq. 32-33): it "
                "needs a tangential spring with mu > 0");
}

// The registries of the rolling and torsion slots: one line per part.
using RollingParts = LawRegistry<NoRolling,     // the default
                                 LudingRolling,  // Luding 2008
                                 SdsRolling>;    // LAMMPS's rolling sds
using TorsionParts = LawRegistry<NoTorsion,      // the default
                                 LudingTorsion,  // Luding 2008
                                 SdsTwisting,    // LAMMPS's twisting sds
                                 MarshallTwisting>;  // LAMMPS's twisting marshall

// The rolling and torsion slots of a contact model (registry.hpp's Part); none given: none.
struct RollingSlot {
  using Registry = RollingParts;
  static constexpr const char* what = "rolling";
  static Registry::Laws none() { return NoRolling{}; }
};
struct TorsionSlot {
  using Registry = TorsionParts;
  static constexpr const char* what = "torsion";
  static Registry::Laws none() { return NoTorsion{}; }
};
using RollingPart = Part<RollingSlot>;
using TorsionPart = Part<TorsionSlot>;

}  // namespace mesocontact::contact
