// Coarse-graining against independent truths: exact sphere volumes in bins, a uniformly
// compressed lattice (stress f/l^2, fabric 2 nu I), a rigid rotation (no strain rate),
// the kinetic stress of known velocities, a linear shear, and the momentum balance of a
// packing at rest under gravity (sigma_zz is the weight above).
#define BOOST_TEST_MODULE cg
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "mesocontact/bulk/coarse_graining.hpp"
#include "mesocontact/bulk/simulation.hpp"

using namespace mesocontact;
using namespace mesocontact::bulk;
namespace cgn = mesocontact::bulk::cg;
constexpr double kPi = std::numbers::pi;

namespace {

double sphere(double a) { return 4.0 / 3.0 * kPi * a * a * a; }

// Volume of a sphere inside the ring cell by integrating column heights over the plane
// (an integration independent of the slice-disc method): polar midpoint rule about the
// sphere's centre.
double column_volume(double rc, double zc, double a, double r1, double r2, double z1, double z2, int n) {
  double v = 0.0;
  for (int i = 0; i < n; ++i) {
    const double rho = (i + 0.5) * a / n;
    const double h = std::sqrt(a * a - rho * rho);
    const double len = std::max(0.0, std::min(zc + h, z2) - std::max(zc - h, z1));
    if (len == 0.0) continue;
    for (int k = 0; k < 4 * n; ++k) {
      const double t = (k + 0.5) * 2 * kPi / (4 * n);
      const double R = std::hypot(rc + rho * std::cos(t), rho * std::sin(t));
      if (R >= r1 && R <= r2) v += len * rho * (a / n) * (2 * kPi / (4 * n));
    }
  }
  return v;
}

// A simple cubic lattice n^3 of spacing l, every neighbour pair pressed with normal force f.
cgn::Snapshot lattice(int n, double a, double l, double f, Vec3 origin = {}) {
  cgn::Snapshot s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) s.particles.add(origin + Vec3{i * l, j * l, k * l}, a, 2000.0);
  auto id = [n](int i, int j, int k) { return static_cast<std::int64_t>((i * n + j) * n + k); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int ax = 0; ax < 3; ++ax) {
          int q[3] = {i, j, k};
          if (++q[ax] >= n) continue;
          Vec3 e{ax == 0 ? 1.0 : 0.0, ax == 1 ? 1.0 : 0.0, ax == 2 ? 1.0 : 0.0};
          // force on the first pushes it away from the second (compression)
          s.contacts.push_back({id(i, j, k), id(q[0], q[1], q[2]), -f * e, l * e, 2 * a - l, f});
        }
  return s;
}

cgn::Options xyz_options(cgn::Kernel k, double w, double lo, double hi, int n) {
  cgn::Options o;
  o.coordinates = cgn::Coordinates::xyz;
  o.kernel = k;
  o.width = w;
  o.axes = {{lo, hi, n}, {lo, hi, n}, {lo, hi, n}};
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(sphere_volumes_in_bins_are_exact) {
  const double a = 1.1e-3;
  // the cells of a grid that covers the sphere add up to the sphere, for any position
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double rc = 0.3e-3 + 3e-3 * u(g), zc = 2e-3 + 1e-3 * u(g), h = 0.37e-3 + 1e-3 * u(g);
    double total = 0.0;
    for (int i = 0; i < 40; ++i)
      for (int k = 0; k < 40; ++k) total += cgn::sphere_volume_in_ring_cell(rc, zc, a, i * h, (i + 1) * h, k * h, (k + 1) * h);
    BOOST_TEST(std::abs(total / sphere(a) - 1.0) < 1e-13);
  }
  // centred on the axis inside a cylinder R < a: (4 pi / 3)(a^3 - (a^2 - R^2)^(3/2))
  for (double R : {0.1e-3, 0.5e-3, 1.0e-3}) {
    const double exact = 4.0 / 3.0 * kPi * (a * a * a - std::pow(a * a - R * R, 1.5));
    BOOST_TEST(std::abs(cgn::sphere_volume_in_ring_cell(0.0, 0.0, a, 0.0, R, -1.0, 1.0) / exact - 1.0) < 1e-13);
  }
  // cut by a plane: the cap pi h^2 (3a - h)/3, and its complement
  const double h = 0.4e-3;
  BOOST_TEST(std::abs(cgn::sphere_volume_in_slab(0.0, a, -1.0, -a + h) / (kPi * h * h * (3 * a - h) / 3) - 1) < 1e-14);
  // off the axis, cut by both cylinders and both planes: against column heights over the plane
  const double rc = 5e-3, zc = 1e-3;
  for (auto [r1, r2, z1, z2] : {std::array{4.5e-3, 5.3e-3, 0.5e-3, 1.7e-3}, std::array{3.0e-3, 5.9e-3, 1.2e-3, 3.0e-3},
                                std::array{5.4e-3, 9.0e-3, -1.0, 1.0}}) {
    const double exact = cgn::sphere_volume_in_ring_cell(rc, zc, a, r1, r2, z1, z2);
    const double ref = column_volume(rc, zc, a, r1, r2, z1, z2, 1500);
    BOOST_TEST_MESSAGE("ring cell volume " << exact << " vs column integration " << ref);
    BOOST_TEST(std::abs(exact / ref - 1.0) < 2e-5);  // the midpoint rule's error at n = 1500 (edges cut cells)
  }
}

BOOST_AUTO_TEST_CASE(compressed_lattice_has_the_exact_stress_and_fabric) {
  const double a = 1e-3, l = 1.98e-3, f = 0.5;
  const int n = 12;
  const auto s = lattice(n, a, l, f);
  const double p = f / (l * l), nu = sphere(a) / (l * l * l);
  // Heaviside bins of one lattice cell around lattice sites: exact (each bin holds one centre and
  // half of each of its six branches)
  {
    cgn::Options o = xyz_options(cgn::Kernel::heaviside, 0, 4.5 * l, 7.5 * l, 3);
    const auto fld = cgn::derive(cgn::coarse_grain(s, o), o);
    for (std::size_t q = 0; q < fld.points; ++q) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          BOOST_TEST(std::abs(fld.stress[9 * q + 3 * i + j] - (i == j ? p : 0.0)) < 1e-12 * p);
          BOOST_TEST(std::abs(fld.fabric[9 * q + 3 * i + j] - (i == j ? 2 * nu : 0.0)) < 1e-12);
        }
      BOOST_TEST(std::abs(fld.coordination[q] - 6.0) < 1e-12);
      BOOST_TEST(std::abs(fld.pressure[q] / p - 1) < 1e-12);
      BOOST_TEST(std::abs(fld.shear_stress[q]) < 1e-9 * p);
    }
  }
  // smooth kernels deep inside the lattice: lattice sums of a kernel of width 1.5 l differ from
  // the continuum integral only by the kernel's roughness (Lucy and the cut-off Gaussian are
  // both C2; errors 4e-6 and 1.4e-5 measured, both methods; bounds a few times that)
  for (auto [k, method, tol] : {std::tuple{cgn::Kernel::lucy, cgn::Method::direct, 2e-5},
                                std::tuple{cgn::Kernel::gauss, cgn::Method::direct, 5e-5},
                                std::tuple{cgn::Kernel::gauss, cgn::Method::mesh, 5e-5}}) {
    cgn::Options o = xyz_options(k, 1.5 * l, 5.0 * l, 6.0 * l, 2);
    o.method = method;
    const auto fld = cgn::derive(cgn::coarse_grain(s, o), o);
    for (std::size_t q = 0; q < fld.points; ++q) {
      BOOST_TEST_MESSAGE(cgn::name(k) << " " << cgn::name(method) << ": p / (f/l^2) = " << fld.pressure[q] / p << ", F_xx / 2nu = " << fld.fabric[9 * q] / (2 * nu));
      BOOST_TEST(std::abs(fld.pressure[q] / p - 1) < tol);
      BOOST_TEST(std::abs(fld.fabric[9 * q + 4] / (2 * nu) - 1) < tol);
      BOOST_TEST(std::abs(fld.stress[9 * q + 1]) < 1e-9 * p);
      BOOST_TEST(std::abs(fld.coordination[q] - 6.0) < 1e-9);  // a ratio of two identical sums
    }
  }
}

BOOST_AUTO_TEST_CASE(rigid_rotation_has_no_strain_rate) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cgn::Snapshot s;
  const double omega = 0.7, theta = 0.4;
  for (int i = 0; i < 3000; ++i) {
    const double r = 0.05 + 0.03 * u(g), ph = theta * u(g), z = 0.02 * u(g);
    const Vec3 x{r * std::cos(ph), r * std::sin(ph), z};
    s.particles.add(x, (0.8 + 0.4 * u(g)) * 1e-3, 2000.0, Kind::mobile, {-omega * x.y, omega * x.x, 0.0});
  }
  for (auto [kernel, method] : {std::pair{cgn::Kernel::gauss, cgn::Method::direct}, std::pair{cgn::Kernel::gauss, cgn::Method::mesh},
                                std::pair{cgn::Kernel::lucy, cgn::Method::direct}}) {
    cgn::Options o;
    o.kernel = kernel;
    o.method = method;
    o.width = 2e-3;
    o.axes = {{0.052, 0.078, 26}, {0.002, 0.018, 16}};
    o.wedge_angle = theta;
    o.rotation_rate = omega;
    const auto f = cgn::derive(cgn::coarse_grain(s, o), o);
    double worst = 0.0;
    for (std::size_t q = 0; q < f.points; ++q) {
      BOOST_TEST(std::isfinite(f.shear_rate[q]));
      BOOST_TEST(std::abs(f.omega[q] - 1.0) < 1e-13);
      for (int k = 0; k < 9; ++k) worst = std::max(worst, std::abs(f.strain_rate[9 * q + k]));
      BOOST_TEST(std::abs(f.velocity[3 * q]) < 1e-14);       // no radial flow
      BOOST_TEST(std::abs(f.velocity[3 * q + 1] / (omega * 0.065) - 1) < 0.25);  // V_phi ~ Omega r
    }
    BOOST_TEST_MESSAGE(cgn::name(kernel) << " " << cgn::name(method) << ": largest |D| of a rigid rotation " << worst << " 1/s (Omega " << omega << ")");
    BOOST_TEST(worst < 1e-12 * omega);
  }
}

BOOST_AUTO_TEST_CASE(kinetic_stress_of_known_velocities) {
  // pairs of equal particles at the same places moving at V0 +- u e_x: V = V0 and the kinetic
  // stress is rho u^2 e_x e_x exactly, for every kernel
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cgn::Snapshot s;
  const Vec3 V0{0.3, -0.2, 0.1};
  const double du = 0.05;
  for (int i = 0; i < 400; ++i) {
    const Vec3 x{0.01 * u(g), 0.01 * u(g), 0.01 * u(g)};
    const double a = (0.8 + 0.4 * u(g)) * 1e-3;
    s.particles.add(x, a, 2000.0, Kind::mobile, V0 + Vec3{du, 0, 0});
    s.particles.add(x, a, 2000.0, Kind::mobile, V0 - Vec3{du, 0, 0});
  }
  for (auto k : {cgn::Kernel::heaviside, cgn::Kernel::gauss, cgn::Kernel::lucy}) {
    auto o = xyz_options(k, 1.5e-3, 0.002, 0.008, 4);
    const auto f = cgn::derive(cgn::coarse_grain(s, o), o);
    int finite = 0;
    for (std::size_t q = 0; q < f.points; ++q) {
      if (!std::isfinite(f.density[q])) continue;
      ++finite;
      for (int i = 0; i < 9; ++i) {
        const double want = i == 0 ? f.density[q] * du * du : 0.0;
        BOOST_TEST(std::abs(f.kinetic_stress[9 * q + i] - want) < 1e-12 * f.density[q] * du * du);
      }
      BOOST_TEST(std::abs(f.velocity[3 * q] - V0.x) < 1e-14);
      BOOST_TEST(std::abs(f.velocity[3 * q + 2] - V0.z) < 1e-14);
    }
    BOOST_TEST(finite > 0);
  }
}

BOOST_AUTO_TEST_CASE(linear_shear_on_a_lattice_has_the_imposed_rate_for_every_kernel) {
  // v_x = gdot z on a fine lattice: L_xz = gdot in the interior for the smooth kernels
  const double l = 1e-3, gdot = 2.0;
  auto s = lattice(16, 0.45e-3, l, 0.0);
  s.contacts.clear();
  for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.velocity[i] = {gdot * s.particles.position[i].z, 0, 0};
  // lattice sums differ from the continuum by the kernel's aliasing at the lattice's wave
  // number: at w = 1.5 l measured 6e-5 (Gaussian, both methods) and 7e-4 (Lucy)
  for (auto [k, method, tol] : {std::tuple{cgn::Kernel::gauss, cgn::Method::direct, 3e-4},
                                std::tuple{cgn::Kernel::gauss, cgn::Method::mesh, 3e-4},
                                std::tuple{cgn::Kernel::lucy, cgn::Method::direct, 2e-3}}) {
    auto o = xyz_options(k, 1.5 * l, 6.5 * l, 8.5 * l, 2);
    o.method = method;
    const auto f = cgn::derive(cgn::coarse_grain(s, o), o);
    for (std::size_t q = 0; q < f.points; ++q) {
      BOOST_TEST_MESSAGE(cgn::name(k) << " " << cgn::name(method) << ": L_xz / gdot = " << f.velocity_gradient[9 * q + 2] / gdot);
      BOOST_TEST(std::abs(f.velocity_gradient[9 * q + 2] / gdot - 1.0) < tol);
      BOOST_TEST(std::abs(f.shear_rate[q] / gdot - 1.0) < tol);
    }
  }
}

BOOST_AUTO_TEST_CASE(packing_at_rest_carries_its_weight) {
  // A box periodic in x and y, settled on its floor: above the floor's contacts,
  // sigma_zz(z) = g sum_i m_i (1 - CDF(z - z_i)) / A, the weight above z per area.
  Config c;
  c.geometry.kind = Geometry::Kind::box;
  const double L = 0.012, a = 1e-3;
  c.geometry.length_x = c.geometry.length_y = L;
  c.law.normal = contact::NormalLaw::spring_dashpot_law(200, 0.02);
  c.law.tangential = contact::CoulombSpring{50.0, 0.005, 0.3};
  c.time_step = 2e-5;
  c.threads = 1;
  Particles p;
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) p.add({(i + 0.5) * L / 5, (j + 0.5) * L / 5, 1.2e-3 + k * 2.3e-3}, a * (1 + u(g)), 2000.0);
  Simulation sim(c, p);
  sim.run_until(1.5);
  const auto snap = cgn::snapshot_of(sim);
  double weight = 0.0, vmax = 0.0;
  for (std::size_t i = 0; i < snap.particles.size(); ++i) {
    weight += sphere(snap.particles.radius[i]) * 2000.0 * 9.81;
    vmax = std::max(vmax, norm(snap.particles.velocity[i]));
  }
  BOOST_TEST_MESSAGE("settled: largest speed " << vmax << " m/s");
  BOOST_TEST(vmax < 1e-3);
  for (auto k : {cgn::Kernel::gauss, cgn::Kernel::lucy}) {
    cgn::Options o;
    o.coordinates = cgn::Coordinates::z;
    o.kernel = k;
    o.width = 1e-3;
    o.area = L * L;
    o.axes = {{0.0, 0.02, 40}};
    const auto f = cgn::derive(cgn::coarse_grain(snap, o), o);
    const double reach = k == cgn::Kernel::gauss ? 3.0 * o.width : 3.24 * o.width;
    int checked = 0;
    for (int q = 0; q < 40; ++q) {
      const double z = o.axes[0].point(q);
      if (z < 2.4e-3 + reach || !std::isfinite(f.stress[9 * q + 8])) continue;  // above the floor's contact points
      double above = 0.0;
      for (std::size_t i = 0; i < snap.particles.size(); ++i) {
        const double m = sphere(snap.particles.radius[i]) * 2000.0;
        const double zi = snap.particles.position[i].z;
        // weight of the part of the kernel-smeared mass above z
        const double t = (z - zi);
        double cdf;
        if (k == cgn::Kernel::gauss) {
          // the C1 cut-off Gaussian, integrated numerically (Simpson, 2000 intervals)
          const double w = 1e-3, e3 = std::exp(-4.5);
          auto gk = [&](double x) { const double r2 = 9 - x * x / (w * w); return std::exp(-0.5 * x * x / (w * w)) - e3 * (1 + r2 / 2 + r2 * r2 / 8); };
          auto simpson = [&](double lo, double hi) {
            if (hi <= lo) return 0.0;
            const int n = 2000;
            const double h = (hi - lo) / n;
            double sum = gk(lo) + gk(hi);
            for (int j = 1; j < n; ++j) sum += (j % 2 ? 4 : 2) * gk(lo + j * h);
            return sum * h / 3;
          };
          const double tt = std::clamp(t, -3 * w, 3 * w);
          cdf = simpson(-3 * w, tt) / simpson(-3 * w, 3 * w);
        } else {
          const double c0 = std::sqrt(21.0 / 2.0) * 1e-3, s = std::min(std::abs(t) / c0, 1.0);
          const double half = 1.25 * (s - 2 * s * s * s + 2 * s * s * s * s - 0.6 * std::pow(s, 5));
          cdf = t < 0 ? 0.5 - half : 0.5 + half;
        }
        above += m * 9.81 * (1.0 - cdf);
      }
      const double want = above / (L * L);
      if (want < 0.05 * weight / (L * L)) continue;
      ++checked;
      BOOST_TEST_MESSAGE(cgn::name(k) << " z = " << z << ": sigma_zz = " << f.stress[9 * q + 8] << " Pa, weight above " << want);
      BOOST_TEST(std::abs(f.stress[9 * q + 8] / want - 1.0) < 2e-3);
    }
    BOOST_TEST(checked >= 5);
  }
}

BOOST_AUTO_TEST_CASE(threads_share_the_work) {
  // the same thread count gives identical sums; another count the same fields up to rounding
  auto s = lattice(10, 1e-3, 1.98e-3, 0.5);
  for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.velocity[i] = {1e-3 * static_cast<double>(i % 7), 0, 0};
  auto o = xyz_options(cgn::Kernel::lucy, 3e-3, 0.005, 0.015, 4);
  o.threads = 2;
  const auto a = cgn::coarse_grain(s, o), b = cgn::coarse_grain(s, o);
  o.threads = 1;
  const auto c = cgn::coarse_grain(s, o);
  BOOST_TEST(a.contact_stress == b.contact_stress);
  BOOST_TEST(a.momentum_flux == b.momentum_flux);
  for (std::size_t k = 0; k < a.contact_stress.size(); ++k)
    BOOST_TEST(std::abs(a.contact_stress[k] - c.contact_stress[k]) <= 1e-12 * (1.0 + std::abs(c.contact_stress[k])));
  for (std::size_t k = 0; k < a.density.size(); ++k) BOOST_TEST(std::abs(a.density[k] - c.density[k]) <= 1e-12 * c.density[k] + 1e-300);
  BOOST_TEST(a.weight == 1.0);
  o.threads = -1;
  BOOST_CHECK_THROW(cgn::coarse_grain(s, o), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(mesh_method_agrees_with_the_direct_sums) {
  // A random wedge of the ring with mobile and glued particles, contacts between mobile ones,
  // with glued ones and with a wall: every sum of the mesh method against the direct one.
  // Measured deviations (largest / largest magnitude of the field): values 2e-5, gradients
  // 8e-5 at the default resolution 6; bounds a few times that. Support counts are exact.
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cgn::Snapshot s;
  const double theta = 0.5;
  for (int i = 0; i < 4000; ++i) {
    const double r = 0.03 + 0.04 * u(g), ph = theta * u(g), z = 0.025 * u(g);
    s.particles.add({r * std::cos(ph), r * std::sin(ph), z}, (0.8 + 0.4 * u(g)) * 1e-3, 2000.0,
                    i % 50 == 0 ? Kind::glued_fixed : Kind::mobile, {0.01 * (u(g) - 0.5), 0.05 * u(g), 0.01 * (u(g) - 0.5)});
  }
  for (int c = 0; c < 12000; ++c) {
    const auto i = static_cast<std::int64_t>(g() % 4000);
    const double t = 2 * kPi * u(g), cz = 2 * u(g) - 1, sz = std::sqrt(1 - cz * cz);
    const Vec3 n{sz * std::cos(t), sz * std::sin(t), cz};
    const std::int64_t j = c % 10 == 0 ? -1 : static_cast<std::int64_t>((static_cast<std::uint64_t>(i) + 1 + g() % 3999) % 4000);
    s.contacts.push_back({i, j, (-1e-3 * (1 + u(g))) * n + Vec3{2e-4 * u(g), 0, 0}, (j < 0 ? 1e-3 : 2.1e-3) * n, 1e-5, 1e-3});
  }
  cgn::Options o;
  o.width = 2e-3;
  o.axes = {{0.035, 0.065, 30}, {0.0, 0.025, 25}};
  o.wedge_angle = theta;
  o.threads = 1;
  BOOST_TEST(cgn::name(o.resolved_method()) == "mesh");  // automatic: the Gaussian in (r, z)
  o.method = cgn::Method::direct;
  const auto direct = cgn::coarse_grain(s, o);
  o.method = cgn::Method::mesh;
  const auto mesh = cgn::coarse_grain(s, o);
  auto dev = [](const std::vector<double>& x, const std::vector<double>& y) {
    double big = 0.0, d = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) big = std::max(big, std::abs(y[k])), d = std::max(d, std::abs(x[k] - y[k]));
    return d / big;
  };
  BOOST_TEST(mesh.samples == direct.samples);
  using F = std::vector<double> cgn::Sums::*;
  for (auto [what, field, tol] : {std::tuple<const char*, F, double>{"density", &cgn::Sums::density, 1e-4},
                                  {"volume fraction", &cgn::Sums::volume_fraction, 1e-4},
                                  {"momentum", &cgn::Sums::momentum, 1e-4},
                                  {"momentum flux", &cgn::Sums::momentum_flux, 1e-4},
                                  {"contact stress", &cgn::Sums::contact_stress, 1e-4},
                                  {"fabric", &cgn::Sums::fabric, 1e-4},
                                  {"contact count", &cgn::Sums::contact_count, 1e-4},
                                  {"wall force", &cgn::Sums::wall_force, 1e-4},
                                  {"angular momentum", &cgn::Sums::angular_momentum, 1e-4},
                                  {"density gradient", &cgn::Sums::density_gradient, 3e-4},
                                  {"momentum gradient", &cgn::Sums::momentum_gradient, 3e-4},
                                  {"angular momentum gradient", &cgn::Sums::angular_momentum_gradient, 3e-4}}) {
    const double d = dev(mesh.*field, direct.*field);
    BOOST_TEST_MESSAGE("mesh - direct, " << what << ": " << d);
    BOOST_TEST(d < tol, what << ": " << d);
  }
  // finer lattices converge on the direct sums
  o.mesh_resolution = 12;
  const auto fine = cgn::coarse_grain(s, o);
  BOOST_TEST(dev(fine.contact_stress, direct.contact_stress) < 0.2 * dev(mesh.contact_stress, direct.contact_stress));
  // same thread count, same sums; the mesh is refused for other kernels and resolutions
  o.threads = 2;
  BOOST_TEST(cgn::coarse_grain(s, o).contact_stress == cgn::coarse_grain(s, o).contact_stress);
  o.mesh_resolution = 1;
  BOOST_CHECK_THROW(cgn::coarse_grain(s, o), std::invalid_argument);
  o.mesh_resolution = 6;
  o.kernel = cgn::Kernel::lucy;
  BOOST_CHECK_THROW(cgn::coarse_grain(s, o), std::invalid_argument);
  o.method = cgn::Method::automatic;
  BOOST_TEST(cgn::name(o.resolved_method()) == "direct");
  BOOST_CHECK_THROW(cgn::method_from_name("fft"), std::invalid_argument);
}
