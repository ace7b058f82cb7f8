// Exact volume of a sphere inside a ring cell (two cylinders about the z axis, two
// planes) and inside a slab: the Heaviside kernel's volume fraction (coarse_graining.hpp).
//
// Slab: spherical caps, V(h) = pi h^2 (3 a - h) / 3. Ring cell: the volume is the
// integral over the sphere's slices z of the area of the slice disc (radius
// rho = sqrt(a^2 - (z - z_c)^2), centre at distance r_c from the axis) inside the annulus,
// each the difference of two circle-circle lens areas (closed form). With z = z_c + a sin t
// the integrand is analytic in t between the tangencies rho = |r_c - R|, r_c + R of the slice
// with each cylinder R; each piece is integrated by Gauss-Legendre after the substitution
// s = 3u^2 - 2u^3, which makes the (t - t_0)^(3/2) behaviour at a tangency smooth, so the
// result is exact to rounding (tested against the on-axis closed form and an independent
// integration over the plane).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "cg_kernel.hpp"
#include "mesocontact/bulk/coarse_graining.hpp"

namespace mesocontact::bulk::cg {
namespace {

constexpr double kPi = std::numbers::pi;

// Area of the disc (centre at distance D from the origin, radius rho) inside the circle
// of radius R about the origin.
double lens(double D, double rho, double R) {
  if (R <= 0.0 || rho <= 0.0) return 0.0;
  if (D + rho <= R) return kPi * rho * rho;
  if (D >= R + rho) return 0.0;
  if (D + R <= rho) return kPi * R * R;
  const double c1 = std::clamp((D * D + rho * rho - R * R) / (2.0 * D * rho), -1.0, 1.0);
  const double c2 = std::clamp((D * D + R * R - rho * rho) / (2.0 * D * R), -1.0, 1.0);
  const double k = (-D + rho + R) * (D + rho - R) * (D - rho + R) * (D + rho + R);
  return rho * rho * std::acos(c1) + R * R * std::acos(c2) - 0.5 * std::sqrt(std::max(k, 0.0));
}

double cap_below(double h, double a) {  // volume of the sphere below height h above its bottom
  h = std::clamp(h, 0.0, 2.0 * a);
  return kPi * h * h * (3.0 * a - h) / 3.0;
}

}  // namespace

double sphere_volume_in_slab(double z_c, double a, double z1, double z2) {
  if (!(z2 > z1)) return 0.0;
  return cap_below(z2 - (z_c - a), a) - cap_below(z1 - (z_c - a), a);
}

double sphere_volume_in_ring_cell(double r_c, double z_c, double a, double r1, double r2, double z1, double z2) {
  r1 = std::max(r1, 0.0);
  if (!(r2 > r1) || !(z2 > z1) || r_c - a >= r2 || r_c + a <= r1 || z_c - a >= z2 || z_c + a <= z1) return 0.0;
  if (r_c - a >= r1 && r_c + a <= r2) return sphere_volume_in_slab(z_c, a, z1, z2);
  const double t_lo = std::asin(std::clamp((z1 - z_c) / a, -1.0, 1.0));
  const double t_hi = std::asin(std::clamp((z2 - z_c) / a, -1.0, 1.0));
  // breakpoints: rho = a cos t equals a tangency radius
  std::vector<double> cuts{t_lo, t_hi};
  for (double R : {r1, r2})
    for (double rho0 : {std::abs(r_c - R), r_c + R})
      if (rho0 > 0.0 && rho0 < a) {
        const double t0 = std::acos(rho0 / a);
        for (double t : {t0, -t0})
          if (t > t_lo && t < t_hi) cuts.push_back(t);
      }
  std::sort(cuts.begin(), cuts.end());
  const auto& q = detail::rule(24);
  double v = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double lo = cuts[k], span = cuts[k + 1] - lo;
    if (span <= 0.0) continue;
    for (std::size_t n = 0; n < q.x.size(); ++n) {
      const double u = q.x[n], s = u * u * (3.0 - 2.0 * u), ds = 6.0 * u * (1.0 - u);
      const double t = lo + span * s, rho = a * std::cos(t);
      v += q.w[n] * ds * span * (lens(r_c, rho, r2) - lens(r_c, rho, r1)) * a * std::cos(t);
    }
  }
  return v;
}

}  // namespace mesocontact::bulk::cg
