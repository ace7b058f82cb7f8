#pragma once
// The common shape of every normal law in mesocontact (README, "The physics, briefly").
//
// Every law is piecewise linear in the overlap d [m]: on its active branch the
// normal force is
//     f = stiffness * d + offset + damping * v            [N]
// with v = dd/dt [m/s] the approach velocity (positive while approaching) and f
// positive when repulsive, so that the relative motion obeys m_r d'' = -f.
//
// A law leaves its branch when one of its switching functions crosses zero in
// the stated direction:
//   * an overlap switch:   g = d - at   (the overlap reaches `at`)
//   * a turning point:     g = v        (the relative velocity changes sign)
//   * a force zero:        g = f(d, v)  (the law's force, for laws that are not piecewise
//                                        linear: the force end of a damped Hertz contact)
// `direction` is +1 when g increases through zero, -1 when it decreases.
//
// For a turning point, `at` is the overlap the history currently tracks (the
// maximum overlap on the plastic loading branch, the current tensile overlap on
// the tensile branch). A velocity crossing zero in direction s is the same event
// as the overlap moving away from `at` in direction s; that is how the explicit
// stepper (`settle`) sees it. One list of switches thus serves the event-driven
// integrators (as root functions) and the time stepper (as position tests).
#include <concepts>
#include <cstddef>

namespace mesocontact::contact {

struct Line;


// A contact's history as restart files store it: each State declares its fields by name
// (history_fields) and reads and writes them as doubles (save_history / restore_history, which
// refuses values no state has). Scalar histories are the same in every periodic image; the
// tangential spring, a vector, is rotated by the engine.
inline bool is_whole_in(double x, double lo, double hi) { return x >= lo && x <= hi && x == static_cast<double>(static_cast<long>(x)); }
// What the exact integrator needs and the other integrators do not: a law whose force is
// linear in (d, v) on each branch (line(state)). Other laws state force(state, d, v).
template <class Model>
concept PiecewiseLinear = requires(const Model& m, const typename Model::State& s) {
  { m.line(s) } -> std::same_as<Line>;
};

struct Line {
  double stiffness = 0.0;  // K  [N/m]
  double offset = 0.0;     // F0 [N]
  double damping = 0.0;    // gamma0 [kg/s]

  [[nodiscard]] constexpr double elastic(double d) const { return stiffness * d + offset; }
  [[nodiscard]] constexpr double force(double d, double v) const { return elastic(d) + damping * v; }
};

enum class SwitchKind : unsigned char { overlap, turning_point, force_zero };

struct Switch {
  SwitchKind kind = SwitchKind::overlap;
  double at = 0.0;    // [m]
  int direction = 0;  // +1 or -1
  int target = 0;     // law-specific: what the transition does

  // The switching function value for the event-driven integrators (a force zero's value is
  // the law's force, which the integrator evaluates).
  [[nodiscard]] constexpr double value(double d, double v) const {
    return kind == SwitchKind::overlap ? d - at : v;
  }
  // The same event seen by an explicit stepper that only knows the new overlap.
  [[nodiscard]] constexpr bool crossed_by(double d) const { return direction * (d - at) > 0.0; }
};

// A short fixed-capacity list (no allocation on the hot path). The slots beyond `size`
// are left uninitialised: a bulk DEM builds one of these per contact per step.
struct Switches {
  static constexpr std::size_t capacity = 4;
  std::size_t size = 0;

  Switches() {}  // NOLINT: deliberately leaves `slot` uninitialised
  void add(const Switch& s) { slot[size++].value = s; }
  [[nodiscard]] const Switch& operator[](std::size_t i) const { return slot[i].value; }
  [[nodiscard]] const Switch* begin() const { return &slot[0].value; }
  [[nodiscard]] const Switch* end() const { return &slot[0].value + size; }

 private:
  union Slot {
    Slot() {}
    Switch value;
  };
  static_assert(sizeof(Slot) == sizeof(Switch), "slots are laid out as an array of Switch");
  Slot slot[capacity];
};

// Potential energy of motion on a line, zero at the line's force-free point:
// U = K (d - d*)^2 / 2 with d* = -F0/K, so that m_r v^2/2 + U is conserved on the
// branch when gamma0 = 0 (the thesis's "potential energy", appendix 3.B).
[[nodiscard]] constexpr double line_potential(const Line& l, double d) {
  if (l.stiffness == 0.0) return l.offset * d;
  const double shifted = d + l.offset / l.stiffness;
  return 0.5 * l.stiffness * shifted * shifted;
}

// The explicit-stepper update derived from a law's branch definitions:
// apply every switch that the new overlap has crossed, entering each new branch
// at its switching point, then let the history follow the overlap on the branch
// finally reached (plastic loading: d_max = d; tensile: the re-loading history).
// Model must provide switches(State), transition(State, Switch, d_at), track(State, d).
#if defined(__GNUC__)
#define MESOCONTACT_HOT_INLINE [[gnu::always_inline]] inline
#else
#define MESOCONTACT_HOT_INLINE inline
#endif

// (Forced inline: a bulk DEM calls it for every contact at every step.)
template <class Model>
[[nodiscard]] MESOCONTACT_HOT_INLINE typename Model::State settle(const Model& model, typename Model::State state, double d) {
  // A step can cross at most every branch once; more means inconsistent input.
  for (int pass = 0; pass < 16; ++pass) {
    const Switches switches = model.switches(state);
    const Switch* fired = nullptr;
    for (const Switch& s : switches) {
      if (s.crossed_by(d)) {
        fired = &s;
        break;
      }
    }
    if (fired == nullptr) return model.track(state, d);
    state = model.transition(state, *fired, fired->at);
  }
  return model.track(state, d);
}

}  // namespace mesocontact::contact
