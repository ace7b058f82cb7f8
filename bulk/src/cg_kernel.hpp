#pragma once
// The coarse-graining kernels of coarse_graining.hpp in d = 1, 2, 3 dimensions (weight,
// gradient, 1-D CDF) and Gauss-Legendre rules on [0, 1].
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "mesocontact/bulk/coarse_graining.hpp"

namespace mesocontact::bulk::cg::detail {

// n-point Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n; n <= 64).
struct Rule {
  std::vector<double> x, w;
};
inline Rule gauss_legendre(int n) {
  Rule r;
  r.x.resize(static_cast<std::size_t>(n));
  r.w.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double t = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      if (n == 1) p1 = t, p0 = 1.0;
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    r.x[static_cast<std::size_t>(i)] = 0.5 * (1.0 - t);
    r.w[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - t * t) * dp * dp);
  }
  return r;
}
// Rules of order 1..kMaxOrder, built once.
constexpr int kMaxOrder = 32;
inline const Rule& rule(int n) {
  static const std::vector<Rule> rules = [] {
    std::vector<Rule> v(kMaxOrder + 1);
    for (int k = 1; k <= kMaxOrder; ++k) v[static_cast<std::size_t>(k)] = gauss_legendre(k);
    return v;
  }();
  if (n < 1 || n > kMaxOrder) throw std::logic_error("cg: quadrature order out of range");
  return rules[static_cast<std::size_t>(n)];
}

// A kernel of width w in d dimensions. Gauss is separable: per coordinate, with s = u / w and
// t = c^2 - s^2, e^(-s^2/2) - e^(-c^2/2) (1 + t/2 + t^2/8) on |s| < c, normalised: the
// Gaussian less its second-order Taylor polynomial in t about the cut-off, so that value,
// slope and curvature vanish there (C2). Its analytic derivative is then the derivative of
// the fields (a plain truncation misses the jump's delta terms, 3% of a gradient at c = 3),
// gradient fields do not jump when a particle crosses the cut-off, lattice sums alias little
// and the mesh method's interpolation stays accurate up to the cut-off. Lucy is radial.
// Heaviside is handled by the bin code, not here.
struct Shape {
  Kernel kind = Kernel::gauss;
  int d = 2;
  double w = 0.0;
  double reach = 0.0;  // support half-width along each coordinate [m]
  double g_norm = 0.0;  // gauss: 1 / (sqrt(2 pi) w erf(c / sqrt 2) - (2 c + 2 c^3/3 + 2 c^5/15) w e^(-c^2/2)), per coordinate
  double erf_c = 1.0;   // gauss: erf(c / sqrt 2)
  double g_shift = 0.0; // gauss: e^(-c^2/2), the scale of the subtracted polynomial
  double cut = 3.0;     // gauss: c
  double lucy_a = 0.0;  // lucy: A_d / c^d

  Shape(Kernel k, int dim, double width, double cutoff) : kind(k), d(dim), w(width) {
    if (k == Kernel::gauss) {
      cut = cutoff;
      reach = cutoff * w;
      erf_c = std::erf(cutoff / std::numbers::sqrt2);
      g_shift = std::exp(-0.5 * cutoff * cutoff);
      const double c = cutoff, c3 = c * c * c;
      g_norm = 1.0 / (std::sqrt(2.0 * std::numbers::pi) * w * erf_c - (2.0 * c + 2.0 * c3 / 3.0 + 2.0 * c3 * c * c / 15.0) * w * g_shift);
    } else if (k == Kernel::lucy) {
      // per-coordinate variance of the Lucy polynomial with support c: 2c^2/21, 5c^2/56, c^2/12
      const double var = d == 1 ? 2.0 / 21.0 : d == 2 ? 5.0 / 56.0 : 1.0 / 12.0;
      reach = w / std::sqrt(var);
      const double c = reach;
      lucy_a = d == 1 ? 5.0 / (4.0 * c) : d == 2 ? 5.0 / (std::numbers::pi * c * c)
                                                 : 105.0 / (16.0 * std::numbers::pi * c * c * c);
    }
  }

  // 1-D Gauss factor and its derivative d/du at displacement u (0 outside the cut-off).
  [[nodiscard]] double gauss1(double u, double& du) const {
    if (std::abs(u) >= reach) return du = 0.0, 0.0;
    const double s = u / w, e = std::exp(-0.5 * s * s), t = cut * cut - s * s;
    du = -s / w * g_norm * (e - g_shift * (1.0 + 0.5 * t));
    return g_norm * (e - g_shift * (1.0 + 0.5 * t + 0.125 * t * t));
  }
  // Lucy weight and gradient at the displacement u (|u| the d-dimensional distance).
  [[nodiscard]] double lucy(const double* u, double* grad) const {
    const int n = d < 3 ? d : 3;  // d is 1, 2 or 3 (said so, or GCC's -march=native sees u[3] read)
    double s2 = 0.0;
    for (int k = 0; k < n; ++k) s2 += u[k] * u[k];
    const double c = reach, s = std::sqrt(s2) / c;
    if (s >= 1.0) {
      for (int k = 0; k < n; ++k) grad[k] = 0.0;
      return 0.0;
    }
    const double om = 1.0 - s;
    const double g = -12.0 * lucy_a * om * om / (c * c);  // (dphi/ds) / (s c^2)
    for (int k = 0; k < n; ++k) grad[k] = g * u[k];
    return lucy_a * (1.0 + 3.0 * s) * om * om * om;
  }
  // 1-D cumulative distribution: integral of the 1-D kernel from -inf to u.
  [[nodiscard]] double cdf1(double u) const {
    if (u <= -reach) return 0.0;
    if (u >= reach) return 1.0;
    if (kind == Kernel::gauss) {
      // the polynomial's integral from -c to s = u / w (in units of w)
      const double c = cut, s = u / w;
      auto P = [c](double x) { return (1.0 + 0.5 * c * c + 0.125 * c * c * c * c) * x - (0.5 + 0.25 * c * c) * x * x * x / 3.0 + x * x * x * x * x / 40.0; };
      return g_norm * (std::sqrt(0.5 * std::numbers::pi) * w * (std::erf(u / (std::numbers::sqrt2 * w)) + erf_c) -
                       g_shift * w * (P(s) - P(-c)));
    }
    const double t = std::abs(u) / reach;
    const double half = 1.25 * (t - 2.0 * t * t * t + 2.0 * t * t * t * t - 0.6 * t * t * t * t * t);
    return u < 0 ? 0.5 - half : 0.5 + half;
  }
};

}  // namespace mesocontact::bulk::cg::detail
