// The exact event-driven method: on a branch d'' = -(K d + F + c d') the motion
// is a constant plus two modes, d(t) = C0 + C1 phi1(t) + C2 phi2(t):
//   oscillatory (c^2 < 4K):   e^{-sigma t} cos(omega t), e^{-sigma t} sin(omega t)
//   exponential (c^2 > 4K, also the attractive K < 0 branches): e^{l1 t}, e^{l2 t}
//   critical    (c^2 = 4K):   e^{-sigma t}, t e^{-sigma t}
//   drift       (K = 0, c > 0): t, e^{-c t}
//   ballistic   (K = 0, c = 0): t, t^2
// A switching function g = a d + b v + const lives in the same space, and so do
// its derivatives, whose zeros split time into pieces where g is monotone. The
// first piece on which g changes sign in the switch's direction brackets the
// switching time, which GSL's Brent solver then refines to machine precision.
#include "exact.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <cfloat>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mesocontact::collision::detail {
namespace {

enum class Kind { oscillatory, exponential, critical, drift, ballistic };

struct Basis {
  Kind kind = Kind::ballistic;
  double p = 0, q = 0;  // oscillatory: sigma, omega; exponential: l1, l2; critical: sigma; drift: c
};

struct Fn {
  double c0 = 0, c1 = 0, c2 = 0;
};

double eval(const Basis& b, const Fn& f, double t) {
  switch (b.kind) {
    case Kind::oscillatory: {
      const double e = std::exp(-b.p * t);
      return f.c0 + e * (f.c1 * std::cos(b.q * t) + f.c2 * std::sin(b.q * t));
    }
    case Kind::exponential: return f.c0 + f.c1 * std::exp(b.p * t) + f.c2 * std::exp(b.q * t);
    case Kind::critical: return f.c0 + (f.c1 + f.c2 * t) * std::exp(-b.p * t);
    case Kind::drift: return f.c0 + f.c1 * t + f.c2 * std::exp(-b.p * t);
    case Kind::ballistic: return f.c0 + (f.c1 + f.c2 * t) * t;
  }
  return 0;
}

Fn derivative(const Basis& b, const Fn& f) {
  switch (b.kind) {
    case Kind::oscillatory: return {0, -b.p * f.c1 + b.q * f.c2, -b.q * f.c1 - b.p * f.c2};
    case Kind::exponential: return {0, b.p * f.c1, b.q * f.c2};
    case Kind::critical: return {0, -b.p * f.c1 + f.c2, -b.p * f.c2};
    case Kind::drift: return {f.c1, 0, -b.p * f.c2};
    case Kind::ballistic: return {f.c1, 2 * f.c2, 0};
  }
  return {};
}

Fn combine(double a, const Fn& x, double b, const Fn& y, double constant) {
  return {a * x.c0 + b * y.c0 + constant, a * x.c1 + b * y.c1, a * x.c2 + b * y.c2};
}

struct Motion {
  Basis basis;
  Fn d, v;
};

Motion solve(const Segment& s, double d0, double v0) {
  const double K = s.stiffness, F = s.offset, c = s.damping;
  Motion m;
  if (K == 0.0) {
    if (c == 0.0) {
      m.basis = {Kind::ballistic, 0, 0};
      m.d = {d0, v0, -0.5 * F};
    } else {
      const double u = -F / c;  // terminal velocity
      m.basis = {Kind::drift, c, 0};
      m.d = {d0 + (v0 - u) / c, u, -(v0 - u) / c};
    }
  } else {
    const double dstar = -F / K, x0 = d0 - dstar, sigma = 0.5 * c;
    const double disc = sigma * sigma - K;
    const double tiny = 1e-13 * std::fmax(sigma * sigma, std::fabs(K));
    if (disc < -tiny) {
      const double omega = std::sqrt(-disc);
      m.basis = {Kind::oscillatory, sigma, omega};
      m.d = {dstar, x0, (v0 + sigma * x0) / omega};
    } else if (disc > tiny) {
      const double s2 = std::sqrt(disc);
      // l1 l2 = K, l1 + l2 = -2 sigma; the smaller-magnitude root from the product.
      const double big = sigma >= 0 ? -sigma - s2 : -sigma + s2;
      const double l1 = big, l2 = K / big;
      m.basis = {Kind::exponential, l1, l2};
      const double A = (v0 - l2 * x0) / (l1 - l2);
      m.d = {dstar, A, x0 - A};
    } else {
      m.basis = {Kind::critical, sigma, 0};
      m.d = {dstar, x0, v0 + sigma * x0};
    }
  }
  m.v = derivative(m.basis, m.d);
  return m;
}

// Zeros in (0, inf) of a derivative g' (non-oscillatory bases: at most one).
double single_critical_time(const Basis& b, const Fn& g1) {
  double t = -1;
  switch (b.kind) {
    case Kind::exponential: {
      const double r = -g1.c2 / g1.c1;
      if (g1.c1 != 0.0 && r > 0.0) t = std::log(r) / (b.p - b.q);
      break;
    }
    case Kind::critical:
      if (g1.c2 != 0.0) t = -g1.c1 / g1.c2;
      break;
    case Kind::drift: {
      const double r = -g1.c2 / g1.c0;
      if (g1.c0 != 0.0 && r > 0.0) t = std::log(r) / b.p;
      break;
    }
    case Kind::ballistic:
      if (g1.c1 != 0.0) t = -g1.c0 / g1.c1;
      break;
    case Kind::oscillatory: break;
  }
  return (t > 0.0 && std::isfinite(t)) ? t : -1;
}

struct Brent {
  gsl_root_fsolver* solver = nullptr;
  Brent() {
    gsl_set_error_handler_off();
    solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (solver == nullptr) throw std::runtime_error("exact collision: cannot allocate GSL Brent solver");
  }
  ~Brent() { gsl_root_fsolver_free(solver); }
  Brent(const Brent&) = delete;
  Brent& operator=(const Brent&) = delete;
};

struct Target {
  const Basis* basis;
  const Fn* g;
};

double g_of(double t, void* p) {
  const auto* x = static_cast<const Target*>(p);
  return eval(*x->basis, *x->g, t);
}

// Bracketed root of a monotone g on [a, b] with dir*g(a) < 0 <= dir*g(b); returns
// the end of the final bracket on the far side of the switch. When rounding in
// the closed form already puts g(a) past the switch (a crossing within rounding
// of a, as for a pair at rest on a switch), the answer is a itself.
double refine(const Basis& basis, const Fn& g, double a, double b, int dir) {
  if (dir * eval(basis, g, a) >= 0.0) return a;
  thread_local Brent brent;
  Target target{&basis, &g};
  gsl_function fn{&g_of, &target};
  if (gsl_root_fsolver_set(brent.solver, &fn, a, b) != GSL_SUCCESS)
    throw std::runtime_error("exact collision: Brent bracket rejected");
  double lo = a, hi = b;
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(brent.solver);
    lo = gsl_root_fsolver_x_lower(brent.solver);
    hi = gsl_root_fsolver_x_upper(brent.solver);
    if (gsl_root_test_interval(lo, hi, 0.0, 2 * DBL_EPSILON) == GSL_SUCCESS) break;
  }
  return dir * eval(basis, g, lo) >= 0.0 ? lo : hi;
}

// The first time in [0, limit] where g crosses zero in direction dir; -1 if none.
// g0 is the exact initial value (the closed form reproduces it only to rounding).
double first_crossing(const Basis& basis, const Fn& g, double g0, int dir, double limit) {
  const Fn g1 = derivative(basis, g);
  // A strict sign change: touching zero (a grazing extremum, or a decaying mode
  // that underflows to exactly zero) is not a switch.
  auto crosses = [&](double a, double ga, double b, double gb) { return dir * ga < 0.0 && dir * gb > 0.0 && b > a; };
  double a = 0.0, ga = g0;
  if (basis.kind == Kind::oscillatory) {
    const double sigma = basis.p, omega = basis.q;
    const double amplitude = std::hypot(g.c1, g.c2);
    if (amplitude == 0.0) return -1;
    // g' = e^{-sigma t} R cos(omega t - phi): zeros at omega t = phi + pi/2 + k pi.
    const double phi = std::atan2(g1.c2, g1.c1);
    double theta = std::fmod(phi + 0.5 * std::numbers::pi, std::numbers::pi);
    if (theta <= 0.0) theta += std::numbers::pi;
    for (int k = 0;; ++k) {
      double b = (theta + k * std::numbers::pi) / omega;
      const bool last = b >= limit;
      if (last) b = limit;
      const double gb = eval(basis, g, b);
      if (crosses(a, ga, b, gb)) return refine(basis, g, a, b, dir);
      if (last) return -1;
      // Decayed below the offset: no later crossing.
      if (sigma > 0.0 && amplitude * std::exp(-sigma * b) < std::fabs(g.c0) * (1 - 1e-12)) return -1;
      a = b;
      ga = gb;
    }
  }
  // Non-oscillatory: at most one interior extremum, then monotone to infinity.
  const double tc = single_critical_time(basis, g1);
  if (tc > 0.0 && tc < limit) {
    const double gc = eval(basis, g, tc);
    if (crosses(a, ga, tc, gc)) return refine(basis, g, a, tc, dir);
    a = tc;
    ga = gc;
  }
  // Expand geometrically until a sign change, the time limit, or overflow.
  double scale = 1.0;
  switch (basis.kind) {
    case Kind::exponential: scale = 1.0 / std::fmax(std::fabs(basis.p), std::fabs(basis.q)); break;
    case Kind::critical: scale = basis.p > 0 ? 1.0 / basis.p : 1.0; break;
    case Kind::drift: scale = 1.0 / basis.p; break;
    default: break;
  }
  double step = scale;
  for (int k = 0; k < 2000; ++k) {
    double b = std::fmin(a + step, limit);
    const double gb = eval(basis, g, b);
    if (!std::isfinite(gb)) return -1;
    if (crosses(a, ga, b, gb)) return refine(basis, g, a, b, dir);
    if (b >= limit) return -1;
    a = b;
    ga = gb;
    step *= 2.0;
  }
  return -1;
}

}  // namespace

Hit advance_exact(const Segment& s, double t0, double d0, double v0, Recorder* recorder, int samples) {
  const Motion m = solve(s, d0, v0);
  Hit hit;
  double t_hit = s.time_limit;
  for (int i = 0; i < s.n_roots; ++i) {
    const Root& r = s.roots[i];
    const Fn g = r.kind == contact::SwitchKind::overlap ? combine(1.0, m.d, 0.0, m.v, -r.at) : m.v;
    const double t = first_crossing(m.basis, g, r.value(d0, v0), r.direction, t_hit);
    // Strictly earlier wins; ties go to the earlier root (stuck > change > observe).
    if (t >= 0.0 && (t < t_hit || (t == t_hit && hit.root < 0))) {
      t_hit = t;
      hit.root = i;
    }
  }
  if (recorder != nullptr) {
    for (int k = 0; k < samples; ++k) {
      const double t = t_hit * k / samples;
      (*recorder)(t0 + t, eval(m.basis, m.d, t), eval(m.basis, m.v, t));
    }
  }
  hit.t = t0 + t_hit;
  hit.d = eval(m.basis, m.d, t_hit);
  hit.v = eval(m.basis, m.v, t_hit);
  return hit;
}

}  // namespace mesocontact::collision::detail
