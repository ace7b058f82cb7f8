// The collision driver: one event loop over the law's branches, shared by the
// CVODE and the exact integrators; and the velocity-Verlet collision that calls
// the law's explicit update as a bulk DEM does.
#include "mesocontact/collision/collision.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>

#include "cvode.hpp"
#include "exact.hpp"

namespace mesocontact::collision {
namespace {

using contact::SwitchKind;
using detail::Hit;
using detail::Role;
using detail::Root;
using detail::Segment;

std::string num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

// The smallest impact velocity the driver takes: its energies v^2 m_r / 2 must stay far
// above the smallest normal double (2.2e-308); at v ~ 1e-154 m/s they underflow to zero and
// the scaled units below divide by zero.
constexpr double kSlowestImpact = 1e-150;  // [m/s]
// The smallest overlap, relative to the plastic limit d_max^p, that a law with a plastic
// range resolves: its un-loading stiffness k2 = k1 + (kp - k1) d_max/d_max^p (eq. 3.10) loses
// the plastic part to rounding near d_max/d_max^p ~ 1e-16 (the integrators then report a
// stuck pair, e = 0, near chi = 1e-17, where e_n -> 1 by eq. 3.28).
constexpr double kSmallestPlasticFraction = 1e-14;

void check_velocity(double v) {
  if (!std::isfinite(v) || !(v > 0.0))
    throw std::invalid_argument("collide: impact velocity v = " + num(v) + " m/s must be finite and > 0");
  if (v < kSlowestImpact)
    throw std::invalid_argument("collide: impact velocity v = " + num(v) + " m/s is below " + num(kSlowestImpact) +
                                " m/s, where the collision's energies underflow the double range");
}

// Units of the driver: T = sqrt(m_r/k1), v_ref, L = v_ref T, where v_ref^2 m_r/2
// is the largest kinetic energy the pair can reach: the impact energy plus the
// work of the non-contact range (eq. 3.18) and of -f_a down to the contact's
// force-free overlap f_a/k1.
struct Scales {
  double time, velocity, length;
};

// (A law that is not piecewise linear: T = sqrt(m_r/k) with its characteristic stiffness at
// this impact, f/d at the elastic largest overlap for Hertz.)
template <class Model>
Scales scales_of(const Model& model, const Pair& pair, double v_inf) {
  const double m = pair.reduced_mass;
  double v2 = v_inf * v_inf, k = 0.0;
  if constexpr (contact::PiecewiseLinear<Model>) {
    const auto& adh = model.adhesion();
    k = model.elastic().softest_stiffness();
    if (adh.active()) {
      v2 += adh.force * adh.force / (k * m);
      if (adh.acts_outside_contact(false)) v2 += adh.force * adh.force / (adh.stiffness * m);
    }
  } else {
    k = model.characteristic_stiffness(m, v_inf);
  }
  const double T = std::sqrt(m / k);
  const double v = std::sqrt(v2);
  return {T, v, v * T};
}

// Duration (scaled) after which a branch without switch counts as at rest: many
// oscillation (or run-away) times, plus many over-damped decay times where
// damping acts. (The CVODE path also stops a segment once the pair is at rest.)
double time_limit(double K, double c) {
  double limit = 1e3 * 2 * std::numbers::pi * (1.0 + (K != 0.0 ? 1.0 / std::sqrt(std::fabs(K)) : 0.0));
  if (c > 0.0) limit += 50.0 * (K > 0.0 ? c / K + 1.0 / c : 1.0 / c);
  // An unstable branch (K < 0, the tensile -kc d) grows at most like exp(sqrt(-K) t): 200
  // e-foldings without a switch means the pair sits on the separatrix (e.g. chi = 1 at
  // beta = beta*, where it reaches d = 0 with zero velocity only asymptotically); the
  // segment then ends as "at rest" instead of overflowing.
  if (K < 0.0) limit = std::fmin(limit, 200.0 / std::sqrt(-K));
  return limit;
}

// The law's force in state s [N].
template <class Model>
double force_of(const Model& model, const typename Model::State& s, double d, double v) {
  if constexpr (contact::PiecewiseLinear<Model>) return model.line(s).force(d, v);
  else return model.force(s, d, v);
}

// One trajectory sample with the energies of appendix 3.B.
template <class Model>
Sample sample_of(const Model& model, const typename Model::State& state, double m, double t, double d, double v) {
  return {t, d, v, force_of(model, state, d, v), 0.5 * m * v * v, model.potential(state, d),
          model.available_energy(state, d)};
}

// A law that is not piecewise linear on one branch, in the driver's scaled units.
template <class Model>
struct ScaledLaw {
  const Model* model;
  typename Model::State state;
  double L, V, T, m;
  static void eval(const void* self, double d, double v, double out[3]) {
    const auto& s = *static_cast<const ScaledLaw*>(self);
    const double D = d * s.L, W = v * s.V, a = s.T * s.T / s.m;
    out[0] = -s.model->force(s.state, D, W) * a / s.L;
    const bool on = s.state.phase == Model::Phase::in_contact;
    out[1] = on ? -s.model->force_slope(D, W) * a : 0.0;
    out[2] = on ? -s.model->force_damping(D) * s.T / s.m : 0.0;
  }
};

template <class Model>
struct Recording final : detail::Recorder {
  const Model* model;
  const typename Model::State* state;
  double m, T, V, L;
  std::vector<Sample>* out;
  void operator()(double t, double d, double v) override { push(t * T, d * L, v * V); }
  void push(double t, double d, double v) { out->push_back(sample_of(*model, *state, m, t, d, v)); }
};

// Bookkeeping common to every integrator.
struct Tally {
  double v_inf, v_contact = 0, v_separation = 0, t_contact_start = 0;
  bool contact_open = false;
  void contact_started(Result& r, double t, double v) {
    if (v_contact == 0.0) {
      v_contact = v;
      r.e_i = v / v_inf;
    }
    t_contact_start = t;
    contact_open = true;
  }
  void contact_ended(Result& r, double t, double v) {
    r.contact_time += t - t_contact_start;
    contact_open = false;
    v_separation = -v;
    r.e_n = v_separation / v_contact;
  }
  void stuck(Result& r, double t, double d) {
    if (contact_open) r.contact_time += t - t_contact_start;
    r.stuck = true;
    r.delta_stick = d;
    r.e = 0;
    r.e_o = 0;
    if (contact_open) r.e_n = 0;
  }
  void separated(Result& r, double v) {
    r.e = -v / v_inf;
    r.e_o = -v / v_separation;
  }
};

// The initial state: at the outer edge of the interaction range, moving inwards.
template <class Model>
typename Model::State initial_state(const Model& model, double& d) {
  const auto far = model.far_apart();
  const contact::Switch entry = *model.switches(far).begin();
  d = entry.at;
  return model.transition(far, entry, d);
}

// A law with a plastic range refuses a collision whose largest overlap (the length scale of
// the driver, which includes the adhesion's work) is below kSmallestPlasticFraction d_max^p.
template <class Model>
void check_resolution(const Model& model, double v_inf, const Scales& sc) {
  if constexpr (requires { model.elastic().plastic_limit_overlap(); }) {
    const double dp = model.elastic().plastic_limit_overlap();
    if (std::isfinite(dp) && dp > 0.0 && sc.length < kSmallestPlasticFraction * dp)
      throw std::invalid_argument("collide: impact velocity v = " + num(v_inf) + " m/s reaches an overlap of about " +
                                  num(sc.length / dp) + " d_max^p, below " + num(kSmallestPlasticFraction) +
                                  ", where k2 - k1 (eq. 3.10) is lost to rounding; there e_n -> 1 (eq. 3.28, "
                                  "analytics.restitution)");
  }
}

void check_cancel(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

template <class Model, class Advance>
Result drive(const Model& model, const Pair& pair, double v_inf, bool record, const std::atomic<bool>* cancel,
             Advance&& advance) {
  using Phase = typename Model::Phase;
  check_velocity(v_inf);
  const Scales sc = scales_of(model, pair, v_inf);
  check_resolution(model, v_inf, sc);
  Result r;
  Tally tally{v_inf};
  double d = 0, v = v_inf, t = 0;
  auto s = initial_state(model, d);
  Recording<Model> rec;
  rec.model = &model;
  rec.state = &s;
  rec.m = pair.reduced_mass;
  rec.T = sc.time;
  rec.V = sc.velocity;
  rec.L = sc.length;
  rec.out = &r.trajectory;
  if (s.phase == Phase::in_contact) tally.contact_started(r, 0.0, v);
  const double force_scale = sc.time * sc.time / (pair.reduced_mass * sc.length);
  [[maybe_unused]] ScaledLaw<Model> scaled{};
  for (int guard = 0; guard < 100000; ++guard) {
    check_cancel(cancel);
    // The branch, its switches, and the driver's own roots, in priority order.
    const contact::Switches sw = model.switches(s);
    Segment seg;
    if constexpr (contact::PiecewiseLinear<Model>) {
      const contact::Line line = model.line(s);
      seg.stiffness = line.stiffness * sc.time * sc.time / pair.reduced_mass;
      seg.offset = line.offset * force_scale;
      seg.damping = line.damping * sc.time / pair.reduced_mass;
    } else {
      scaled = {&model, s, sc.length, sc.velocity, sc.time, pair.reduced_mass};
      seg.law = &scaled;
      seg.eval = &ScaledLaw<Model>::eval;
      // representative values (the scaled characteristic stiffness is 1)
      seg.stiffness = s.phase == Phase::in_contact ? 1.0 : 0.0;
      seg.damping = s.phase == Phase::in_contact ? model.force_damping(sc.length) * sc.time / pair.reduced_mass : 0.0;
    }
    seg.time_limit = time_limit(seg.stiffness, seg.damping);
    if (s.touched) seg.roots[seg.n_roots++] = {SwitchKind::turning_point, 0, +1, Role::stuck, -1};
    bool has_turn = false;
    for (std::size_t i = 0; i < sw.size; ++i) {
      const contact::Switch& x = sw[i];
      // A separating pair turning back is stuck: the stuck root stands for that switch.
      if (s.touched && x.kind == SwitchKind::turning_point && x.direction > 0) continue;
      has_turn |= x.kind == SwitchKind::turning_point && x.direction < 0;
      seg.roots[seg.n_roots++] = {x.kind, x.at / sc.length, x.direction, Role::change, static_cast<int>(i)};
    }
    if (!has_turn) seg.roots[seg.n_roots++] = {SwitchKind::turning_point, 0, -1, Role::observe, -1};

    bool restart = true;
    Hit hit;
    for (;;) {
      if (record) rec.push(t, d, v);
      hit = advance(seg, t / sc.time, d / sc.length, v / sc.velocity, restart, record ? &rec : nullptr);
      t = hit.t * sc.time;
      d = hit.d * sc.length;
      v = hit.v * sc.velocity;
      if (!std::isfinite(d) || !std::isfinite(v))
        throw std::runtime_error("collide: the integration left the finite range (internal error)");
      r.delta_max = std::max(r.delta_max, d);
      if (hit.root < 0 || seg.roots[hit.root].role != Role::observe) break;
      restart = false;  // a turning point inside a branch: same branch, go on
    }
    if (hit.root < 0 || seg.roots[hit.root].role == Role::stuck) {
      if (hit.root >= 0) v = 0.0;
      tally.stuck(r, t, d);
      if (record) rec.push(t, d, v);
      return r;
    }
    const contact::Switch x = sw[seg.roots[hit.root].law_index];
    if (x.kind == SwitchKind::overlap) d = x.at;
    else if (x.kind == SwitchKind::turning_point) v = 0.0;
    if (record) rec.push(t, d, v);
    if (x.target == Model::contact_start) tally.contact_started(r, t, v);
    if (x.target == Model::contact_end) tally.contact_ended(r, t, v);
    s = model.transition(s, x, d);
    ++r.switches;
    if (s.phase == Phase::apart && s.touched) {
      tally.separated(r, v);
      return r;
    }
  }
  throw std::runtime_error("collide: more than 1e5 branch switches in one collision");
}

template <class Model>
Result collide_verlet(const Model& model, const Pair& pair, double v_inf, double dt, double phase, bool record,
                      long step_limit, const std::atomic<bool>* cancel) {
  using Phase = typename Model::Phase;
  check_velocity(v_inf);
  if (!std::isfinite(dt) || !(dt > 0.0))
    throw std::invalid_argument("collide(method=verlet): time step dt = " + num(dt) + " s must be > 0");
  const double m = pair.reduced_mass;
  double t_c = 0.0;  // the shortest contact time: of the stiffest branch, or Hertz's at this impact
  if constexpr (contact::PiecewiseLinear<Model>) t_c = std::numbers::pi * std::sqrt(m / model.elastic().stiffest_stiffness());
  else t_c = std::numbers::pi * std::sqrt(m / model.characteristic_stiffness(m, v_inf));
  if (dt > t_c / 5.0)
    throw std::invalid_argument("collide(method=verlet): dt = " + num(dt) +
                                " s exceeds t_c/5 = " + num(t_c / 5) + " s of the stiffest branch");
  if (!(phase >= 0.0 && phase < 1.0))
    throw std::invalid_argument("collide(method=verlet): phase = " + num(phase) + " must be in [0, 1)");
  Result r;
  Tally tally{v_inf};
  double d = 0, v = v_inf, t = 0;
  auto s = initial_state(model, d);
  if (phase > 0.0) {  // free flight up to the first force, phase*dt into the first step
    d -= phase * v_inf * dt;
    s = model.far_apart();
  }
  if (s.phase == Phase::in_contact) tally.contact_started(r, 0.0, v);
  double f = force_of(model, s, d, v);
  auto push = [&] {
    if (record) r.trajectory.push_back(sample_of(model, s, m, t, d, v));
  };
  push();
  const Scales sc = scales_of(model, pair, v_inf);
  check_resolution(model, v_inf, sc);
  const double expected = 2 * std::numbers::pi * sc.time / dt;  // one oscillation of the softest branch
  if (step_limit > 0 && expected > static_cast<double>(step_limit))
    throw std::invalid_argument("collide(method=verlet): dt = " + num(dt) + " s needs about " + num(expected) +
                                " steps for one oscillation, beyond max_steps = " + num(static_cast<double>(step_limit)) +
                                "; pass a larger max_steps (0: no limit) to run it anyway");
  const long max_steps = static_cast<long>(std::ceil(2e4 * expected)) + 1000000;
  for (long step = 0; step < max_steps; ++step) {
    if ((step & 0xFFFF) == 0) check_cancel(cancel);
    const double d_old = d, v_old = v;
    const Phase phase_old = s.phase;
    const double v_half = v - 0.5 * dt * f / m;
    d += dt * v_half;
    s = model.update(s, d);
    f = force_of(model, s, d, v_half);
    v = v_half - 0.5 * dt * f / m;
    t += dt;
    push();
    r.delta_max = std::max(r.delta_max, d);
    // Crossing times and velocities by linear interpolation within the step.
    auto at_zero = [&](double& tz, double& vz) {
      const double w = d_old / (d_old - d);
      tz = t - dt + w * dt;
      vz = v_old + w * (v - v_old);
    };
    if (phase_old != Phase::in_contact && s.phase == Phase::in_contact) {
      double tz, vz;
      at_zero(tz, vz);
      tally.contact_started(r, tz, vz);
    }
    if (phase_old == Phase::in_contact && s.phase != Phase::in_contact) {
      double tz, vz;
      at_zero(tz, vz);
      tally.contact_ended(r, tz, vz);
    }
    if (s.touched && v_old < 0.0 && v >= 0.0) {
      tally.stuck(r, t, d);
      return r;
    }
    if (s.phase == Phase::apart && s.touched) {
      tally.separated(r, v);
      return r;
    }
  }
  tally.stuck(r, t, d);  // never left: at rest inside the range
  return r;
}

template <class Model>
Result collide_model(const Model& model, const Pair& pair, double impact_velocity, const Options& o) {
  switch (o.method) {
    case Method::cvode: {
      if (!(o.rtol >= 1e-15 && o.rtol < 1.0) || !(o.atol > 0.0 && o.atol < 1.0))
        throw std::invalid_argument("collide(method=cvode): rtol = " + num(o.rtol) + " must be in [1e-15, 1) and atol = " +
                                    num(o.atol) + " in (0, 1) (atol is on the scaled overlap and velocity)");
      const detail::CvodeSettings cs{o.rtol, o.atol};
      return drive(model, pair, impact_velocity, o.record, o.cancel,
                   [&](const Segment& seg, double t0, double d0, double v0, bool restart, detail::Recorder* rec) {
                     return detail::advance_cvode(seg, t0, d0, v0, restart, cs, rec);
                   });
    }
    case Method::exact: {
      if constexpr (!contact::PiecewiseLinear<Model>)
        throw std::invalid_argument(std::string("collide(method=exact): the exact method needs a piecewise-linear law; ") +
                                    Model::name() + " is not: use method cvode or verlet");
      if (o.samples_per_branch < 1) throw std::invalid_argument("collide(method=exact): samples_per_branch must be >= 1");
      return drive(model, pair, impact_velocity, o.record, o.cancel,
                   [&](const Segment& seg, double t0, double d0, double v0, bool, detail::Recorder* rec) {
                     return detail::advance_exact(seg, t0, d0, v0, rec, o.samples_per_branch);
                   });
    }
    case Method::verlet:
      if (o.max_steps < 0) throw std::invalid_argument("collide(method=verlet): max_steps must be >= 0 (0: no limit)");
      return collide_verlet(model, pair, impact_velocity, o.dt, o.phase, o.record, o.max_steps, o.cancel);
  }
  throw std::invalid_argument("collide: unknown method");
}

}  // namespace

void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)));
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned w = 0; w < threads; ++w) {
    pool.emplace_back([&, w] {
      try {
        for (std::size_t i = w; i < n; i += threads) body(i);  // interleaved: balances sticking/non-sticking
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// Every law of the registry (contact/normal_law.hpp) through its model's alternative.
Result collide(const Model& model, const Pair& pair, double impact_velocity, const Options& o) {
  return std::visit([&](const auto& m) { return collide_model(m, pair, impact_velocity, o); }, model);
}
Result collide(const contact::NormalLaw& law, const Pair& pair, double impact_velocity, const Options& o) {
  return collide(law.model(pair), pair, impact_velocity, o);
}

std::vector<Result> sweep(const Model& model, const Pair& pair, std::span<const double> v, const Options& o,
                          unsigned threads) {
  std::vector<Result> out(v.size());
  parallel_for(v.size(), threads, [&](std::size_t i) { out[i] = collide(model, pair, v[i], o); });
  return out;
}
std::vector<Result> sweep(const contact::NormalLaw& law, const Pair& pair, std::span<const double> v, const Options& o,
                          unsigned threads) {
  return sweep(law.model(pair), pair, v, o, threads);
}

std::vector<Result> sweep_models(std::span<const Model> models, const Pair& pair, double v, const Options& o,
                                 unsigned threads) {
  std::vector<Result> out(models.size());
  parallel_for(models.size(), threads, [&](std::size_t i) { out[i] = collide(models[i], pair, v, o); });
  return out;
}

}  // namespace mesocontact::collision
