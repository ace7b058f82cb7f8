// The bulk DEM: conservation laws, a single collision against collision/, the
// periodic wedge, restart bit-identity, input checks, and the ci preset's shear band.
#define BOOST_TEST_MODULE bulk
#include <boost/test/included/unit_test.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "mesocontact/bulk/ring_shear.hpp"
#include "mesocontact/bulk/simulation.hpp"
#include "mesocontact/analytics/hertz.hpp"
#include "bulk_support.hpp"
#include "support.hpp"
#include "step_phases.hpp"  // bulk/src: the step's phases, tested on their own below

using namespace mesocontact;
using bulk::Config;
using bulk::ContactLaw;
using bulk::Geometry;
using bulk::Kind;
using bulk::Particles;
using bulk::Simulation;
using bulk::Vec3;

namespace {

constexpr double kA = 1.1e-3, kRho = 2000.0;

double mass(double a) { return 4.0 / 3.0 * std::numbers::pi * a * a * a * kRho; }

// A loose random cluster of n spheres in a box of side L around c, radii in [0.8, 1.2] a,
// with overlaps of at most 2% of a radius (so contacts start at once), random velocities.
Particles cluster(int n, double L, Vec3 c, std::uint64_t seed, double speed = 0.05) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Particles p;
  for (int tries = 0; static_cast<int>(p.size()) < n && tries < 100000; ++tries) {
    const double a = kA * (1.0 + 0.4 * u(g));
    const Vec3 x{c.x + L * u(g), c.y + L * u(g), c.z + L * u(g)};
    bool ok = true;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (norm(p.position[k] - x) < p.radius[k] + a - 0.02 * kA) ok = false;
    if (ok) p.add(x, a, kRho, Kind::mobile, {speed * u(g), speed * u(g), speed * u(g)}, {50 * u(g), 50 * u(g), 50 * u(g)});
  }
  return p;
}

Config open_config(double k, double gamma, double kt, double mu) {
  Config c;
  c.law.normal = contact::NormalLaw::spring_dashpot_law(k, gamma);
  c.law.tangential = contact::CoulombSpring{kt, gamma / 4, mu};
  c.gravity = {0, 0, 0};
  const double tc = std::numbers::pi * std::sqrt(mass(0.6 * kA) / 2 / k);  // lightest pair
  c.time_step = tc / 50;
  return c;
}

// A 30 deg periodic wedge without walls or gravity, frictional damped spring contacts.
Config open_wedge() {
  Config c = open_config(100.0, 0.002, 200.0 / 7.0, 0.5);
  c.geometry.kind = Geometry::Kind::ring;
  c.geometry.inner_radius = 0.02, c.geometry.outer_radius = 0.2, c.geometry.split_radius = 0.1;
  c.geometry.wedge_angle = 30.0 * std::numbers::pi / 180.0;
  c.geometry.walls = false;
  return c;
}

double total_energy(const Simulation& s) {
  const auto e = s.energies();
  return e.kinetic + e.elastic + e.gravitational;
}

}  // namespace

BOOST_AUTO_TEST_CASE(undamped_frictionless_packet_conserves_energy_at_second_order) {
  // Max |E(t) - E(0)| / E(0) over the run, at dt and dt/2: bounded, and falling ~4x.
  double drift[2];
  for (int refine = 0; refine < 2; ++refine) {
    Config c = open_config(100.0, 0.0, 0.0, 0.0);
    c.time_step /= (refine + 1);
    Simulation s(c, cluster(60, 6 * kA, {0, 0, 0}, 3, 0.1));
    const double e0 = total_energy(s);
    double worst = 0;
    for (int k = 0; k < 40; ++k) {
      s.step(50 * (refine + 1));
      worst = std::max(worst, std::fabs(total_energy(s) - e0) / e0);
    }
    drift[refine] = worst;
    BOOST_TEST_MESSAGE("dt/" << refine + 1 << ": max relative energy error " << worst);
  }
  BOOST_TEST(drift[0] < 2e-3);
  BOOST_TEST(drift[0] / drift[1] > 2.8);  // second order: 4 in theory (3.0 measured), first order would give 2
}

BOOST_AUTO_TEST_CASE(momentum_and_angular_momentum_are_conserved_with_friction_and_damping) {
  Config c = open_config(100.0, 0.002, 200.0 / 7.0, 0.5);
  Simulation s(c, cluster(80, 7 * kA, {0.01, -0.02, 0.005}, 5, 0.1));
  const Vec3 p0 = s.momentum(), l0 = s.angular_momentum();
  double scale_p = 0, scale_l = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    scale_p += mass(s.particles().radius[i]) * norm(s.particles().velocity[i]);
    scale_l += mass(s.particles().radius[i]) * norm(s.particles().position[i]) * norm(s.particles().velocity[i]);
  }
  s.step(2000);
  BOOST_TEST(s.contacts().size() > 0u);
  BOOST_TEST(norm(s.momentum() - p0) < 1e-13 * scale_p);
  BOOST_TEST(norm(s.angular_momentum() - l0) < 1e-11 * scale_l);
}

BOOST_AUTO_TEST_CASE(a_bulk_collision_reproduces_the_collision_module_for_every_law) {
  // The same contact::NormalLaw value in the bulk engine and in collision/: two unequal spheres
  // head-on in open space, and a sphere on the floor of a box (a wall is a sphere of infinite
  // radius and mass: m_r = m, r12 = 2 a), at dt = t_c/50 of the stiffest branch; every law,
  // the square-root interpolation and non-contact adhesion (jump-in and reversible) included.
  using contact::NormalLaw;
  using Interp = contact::Luding::Interpolation;
  auto luding = [](Interp i, double gamma, contact::NonContactAdhesion adh = {}) {
    return NormalLaw::luding_law({1e2, 5e2, 1e2, 0.05, i}, gamma, adh);
  };
  using Mode = contact::NonContactAdhesion::Mode;
  contact::WaltonBraunLaw wbe;
  wbe.k1 = 1e2, wbe.k2 = 4e2;
  const NormalLaw wb(wbe);
  wbe.gamma = 5e-4, wbe.fa = 5e-5, wbe.kc_adh = 1e2, wbe.non_contact = Mode::jump_in;
  const NormalLaw wb_viscous_adhesive(wbe);
  struct Law {
    const char* name;
    NormalLaw law;
    double stiffest;
  };
  const Law laws[] = {{"spring-dashpot", NormalLaw::spring_dashpot_law(100.0, 0.002), 100.0},
                      // Verlet is first order where this contact ends (f jumps by gamma v at d = 0 while
                      // -f_a pulls): 3e-3 off the exact e at t_c/50, 1e-5 at t_c/200 (in collision/
                      // too), so this one runs at t_c/200 (k = 100 N/m, stepped as 16 times stiffer)
                      {"spring-dashpot, adhesion reversible",
                       NormalLaw::spring_dashpot_law(100.0, 0.002, {1e-4, 2.0, Mode::reversible}), 1600.0},
                      {"Walton-Braun", wb, 400.0},
                      {"Walton-Braun, viscous, adhesion jump-in", wb_viscous_adhesive, 400.0},
                      {"Luding linear", luding(Interp::linear, 0.0), 500.0},
                      {"Luding sqrt, viscous", luding(Interp::square_root, 5e-4), 500.0},
                      {"Luding, adhesion jump-in", luding(Interp::linear, 0.0, {5e-5, 1e2, Mode::jump_in}), 500.0},
                      {"Luding, adhesion reversible", luding(Interp::linear, 0.0, {5e-5, 1e2, Mode::reversible}), 500.0}};
  const double a1 = 0.8 * kA, a2 = 1.3 * kA, rho1 = kRho, rho2 = 1.5 * kRho;
  const double m1 = mass(a1) * rho1 / kRho, m2 = mass(a2) * rho2 / kRho;
  // The bulk's restitution of one impact at speed v: sphere 1 on the floor of a box, or spheres
  // 1 and 2 head-on (momentum zero); surfaces `gap` apart, run until they are `range` + 2 gap
  // apart again (range: the attractive range a reversible adhesion acts over).
  auto bulk_restitution = [&](Config c, bool floor, double v, double gap, double range) {
    c.law.tangential = contact::CoulombSpring{0.0, 0.0, 0.0};
    c.gravity = {0, 0, 0};
    Particles p;
    if (floor) {
      c.geometry.kind = Geometry::Kind::box;
      c.geometry.length_x = c.geometry.length_y = 40 * kA;
      p.add({20 * kA, 20 * kA, a1 + gap}, a1, rho1, Kind::mobile, {0, 0, -v});
    } else {
      p.add({-a1 - gap / 2, 0, 0}, a1, rho1, Kind::mobile, {v * m2 / (m1 + m2), 0, 0});
      p.add({a2 + gap / 2, 0, 0}, a2, rho2, Kind::mobile, {-v * m1 / (m1 + m2), 0, 0});
    }
    Simulation s(c, p);
    for (int k = 0; k < 200000; ++k) {
      s.step(1);
      const auto& q = s.particles();
      const double sep = floor ? q.position[0].z - a1 : norm(q.position[1] - q.position[0]) - a1 - a2;
      if (k > 10 && sep > range + 2 * gap + 1e-9)
        return floor ? q.velocity[0].z / v : (q.velocity[1].x - q.velocity[0].x) / v;
    }
    return 0.0;  // never separated
  };
  int compared = 0;
  for (const Law& L : laws)
    for (bool floor : {false, true}) {
      const contact::Pair pair = floor ? contact::Pair(m1, 2.0 * a1) : contact::Pair::spheres(a1, rho1, a2, rho2);
      for (double chi : {0.3, 2.0}) {
        const auto model = L.law.model(pair);
        // impact speeds relative to the plastic limit velocity (the spring: 0.1 m/s)
        double v = 0.1 * chi / 0.3;
        std::visit([&](const auto& m) {
          if constexpr (requires { m.elastic().plastic_limit_overlap(); })
            if (std::isfinite(m.elastic().plastic_limit_overlap())) v = chi * analytics::plastic_limit_velocity(m.elastic(), pair);
        }, model);
        Config c;
        c.law.normal = L.law;
        c.time_step = std::numbers::pi * std::sqrt(pair.reduced_mass / L.stiffest) / 50.0;
        const double range = -L.law.adhesion().range() * (L.law.adhesion().mode == Mode::reversible ? 1.0 : 0.0);
        const double gap = range + 0.37 * v * c.time_step;  // the first force acts inside a step
        const double e_bulk = bulk_restitution(c, floor, v, gap, range);
        collision::Options exact, verlet;
        exact.method = collision::Method::exact;
        verlet.method = collision::Method::verlet;
        verlet.dt = c.time_step;
        verlet.phase = 0.63;
        const double e_exact = std::visit([&](const auto& m) { return collision::collide(m, pair, v, exact).e; }, model);
        const double e_verlet = std::visit([&](const auto& m) { return collision::collide(m, pair, v, verlet).e; }, model);
        BOOST_TEST_MESSAGE(L.name << (floor ? ", on the floor" : ", unequal spheres") << ", v = " << v << ": e bulk "
                                  << e_bulk << ", exact " << e_exact << ", collision verlet " << e_verlet);
        BOOST_TEST(std::fabs(e_bulk - e_exact) < 2e-3, L.name << (floor ? " floor" : " pair") << ": bulk " << e_bulk << " exact " << e_exact);
        BOOST_TEST(std::fabs(e_bulk - e_verlet) < 2e-3, L.name);
        ++compared;
      }
    }
  BOOST_TEST(compared == 32);

  // Hertz (not piecewise linear), both end rules, at dt = t_c/100 of the impact
  for (auto end : {contact::Hertz::End::force, contact::Hertz::End::overlap})
    for (bool floor : {false, true}) {
      const contact::Pair pair = floor ? contact::Pair(m1, 2.0 * a1) : contact::Pair::spheres(a1, rho1, a2, rho2);
      contact::HertzLaw he;
      he.E_star = 1e7, he.end = end;
      const double v = 0.2;
      const contact::Hertz elastic(he.params(), pair.reduced_radius);
      he.A = analytics::hertz::dissipation_time_for(0.7, elastic, pair, v);  // e = 0.7 at v
      const NormalLaw hz(he);
      const auto model = std::get<contact::Hertz>(hz.model(pair));
      Config c;
      c.law.normal = hz;
      c.max_impact_speed = v;
      c.time_step = analytics::hertz::contact_time(model, pair, v) / 100.0;
      const double e_bulk = bulk_restitution(c, floor, v, 0.37 * v * c.time_step, 0.0);
      collision::Options cv;
      cv.method = collision::Method::cvode;
      const double e = collision::collide(model, pair, v, cv).e;
      BOOST_TEST_MESSAGE("Hertz, " << (end == contact::Hertz::End::force ? "force" : "overlap") << " end"
                                   << (floor ? ", on the floor" : ", unequal spheres") << ": e bulk " << e_bulk << ", cvode " << e);
      BOOST_TEST(std::fabs(e_bulk - e) < 2e-3);
      if (end == contact::Hertz::End::force) BOOST_TEST(std::fabs(e - 0.7) < 1e-4);
    }
}

BOOST_AUTO_TEST_CASE(the_periodic_wedge_is_invariant_under_moving_the_seam) {
  // The same cluster, once straddling the seam phi = 0 and once rotated to mid-wedge:
  // everything invariant under rotation about z must agree.
  const Config c = open_wedge();
  const Geometry& g = c.geometry;
  const Particles base = cluster(70, 6 * kA, {0.05, 0.0, 0.01}, 9, 0.1);
  auto rotated = [&](double angle) {
    Particles p = base;
    const double co = std::cos(angle), si = std::sin(angle);
    auto rot = [&](Vec3 v) { return Vec3{co * v.x - si * v.y, si * v.x + co * v.y, v.z}; };
    for (std::size_t i = 0; i < p.size(); ++i)
      p.position[i] = rot(p.position[i]), p.velocity[i] = rot(p.velocity[i]), p.spin[i] = rot(p.spin[i]);
    return p;
  };
  Simulation seam(c, base), middle(c, rotated(0.5 * g.wedge_angle));
  seam.step(3000);
  middle.step(3000);
  BOOST_TEST(seam.contacts().size() == middle.contacts().size());
  const double worst = test_support::largest_axisymmetric_difference(seam.particles(), middle.particles(), true);
  BOOST_TEST_MESSAGE("largest difference (m, or scaled velocities) " << worst);
  BOOST_TEST(worst < 1e-9);
  BOOST_TEST(std::fabs(seam.energies().elastic - middle.energies().elastic) <= 1e-8 * middle.energies().elastic);
}

BOOST_AUTO_TEST_CASE(the_full_ring_is_the_periodic_wedge_repeated) {
  // The full ring (Theta = 2 pi: no images, no seam) holding 12 copies of a 30 deg wedge's
  // packing, each turned by k Theta, steps as the periodic wedge: each copy's particles keep
  // the wedge's (r, z, |v|, |w|, w_z) to the rounding of the turn, grown over the run, and
  // the ring has 12 times the wedge's contacts and elastic energy.
  const Config c = open_wedge();
  const double theta = c.geometry.wedge_angle;
  Simulation wedge(c, cluster(70, 6 * kA, {0.05, 0.0, 0.01}, 9, 0.1));  // straddling the seam
  const Particles& start = wedge.particles();
  std::vector<std::size_t> at(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) at[start.id[i]] = i;
  const int copies = 12;
  Particles ring;
  for (int k = 0; k < copies; ++k) {
    const double co = std::cos(k * theta), si = std::sin(k * theta);
    auto rot = [&](Vec3 v) { return Vec3{co * v.x - si * v.y, si * v.x + co * v.y, v.z}; };
    for (std::size_t id = 0; id < start.size(); ++id) {
      const std::size_t i = at[id];
      ring.add(rot(start.position[i]), start.radius[i], start.density[i], start.kind[i], rot(start.velocity[i]),
               rot(start.spin[i]));
    }
  }
  Config full = c;
  full.geometry.wedge_angle = 2.0 * std::numbers::pi;
  Simulation whole(full, ring);
  wedge.step(3000);
  whole.step(3000);
  BOOST_TEST(whole.contacts().size() == copies * wedge.contacts().size());
  BOOST_TEST(std::fabs(whole.energies().elastic - copies * wedge.energies().elastic) <=
             1e-8 * copies * wedge.energies().elastic);
  const Particles& w = wedge.particles();
  const Particles& f = whole.particles();
  const std::size_t n = w.size();
  for (int k = 0; k < copies; ++k) {
    Particles copy;  // copy k of the ring, ids as in the wedge
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.id[i] / n == static_cast<std::size_t>(k))
        copy.add(f.position[i], f.radius[i], f.density[i], f.kind[i], f.velocity[i], f.spin[i]),
            copy.id.back() = static_cast<std::uint32_t>(f.id[i] % n);
    BOOST_REQUIRE(copy.size() == n);
    const double worst = test_support::largest_axisymmetric_difference(w, copy, true);
    BOOST_TEST_MESSAGE("copy " << k << ": largest difference (m, or scaled velocities) " << worst);
    BOOST_TEST(worst < 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(the_full_ring_fills_all_round) {
  // The ci preset on Theta = 2 pi: about 2 pi / Theta_ci times the wedge's mobile particles,
  // spread evenly over the four quadrants, glued particles on the whole floor and cylinders.
  auto s = bulk::preset("ci");
  const Particles wedge = bulk::fill(s);
  const double theta = s.geometry.wedge_angle;
  s.geometry.wedge_angle = 2.0 * std::numbers::pi;
  const Particles ring = bulk::fill(s);
  std::array<int, 4> quadrant{};
  int mobile = 0, mobile_wedge = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (ring.kind[i] != Kind::mobile) continue;
    ++mobile;
    const double phi = std::atan2(ring.position[i].y, ring.position[i].x) + std::numbers::pi;
    ++quadrant[std::min<std::size_t>(3, static_cast<std::size_t>(phi / (0.5 * std::numbers::pi)))];
  }
  for (std::size_t i = 0; i < wedge.size(); ++i) mobile_wedge += wedge.kind[i] == Kind::mobile;
  const double ratio = mobile / (mobile_wedge * 2.0 * std::numbers::pi / theta);
  BOOST_TEST_MESSAGE("full ring: " << mobile << " mobile particles, " << ratio << " of the wedge's times 2 pi/Theta");
  BOOST_TEST(std::fabs(ratio - 1.0) < 0.01);
  for (int q : quadrant) BOOST_TEST(std::fabs(q - 0.25 * mobile) < 0.05 * mobile);
  Config c;
  c.geometry = s.geometry;
  c.law = s.law;
  c.time_step = s.time_step;
  Simulation sim(c, ring);  // accepted: no chord to check, no seam
  sim.step(10);
  BOOST_TEST(sim.particles().size() == ring.size());
}

BOOST_AUTO_TEST_CASE(a_rigidly_rotating_packing_stays_rigid_across_the_seam) {
  // Force-free spheres given the rigid rotation v = Omega z x r, w = Omega z move on straight
  // lines, so every distance, measured through the wedge images, grows by the same factor
  // sqrt(1 + (Omega t)^2); the particles cross the seam on the way (positions and velocities wrapped).
  const Config c = open_wedge();
  const Geometry& g = c.geometry;
  const double omega = 20.0;
  Particles p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (p.size() < 40) {
    const double r = 0.04 + 0.03 * u(rng), phi = g.wedge_angle * u(rng), z = 0.02 * u(rng);
    const Vec3 x{r * std::cos(phi), r * std::sin(phi), z};
    bool ok = true;
    for (const Vec3& y : p.position) ok = ok && norm(y - x) > 4 * kA;
    if (ok) p.add(x, kA, kRho, Kind::mobile, {-omega * x.y, omega * x.x, 0.0}, {0.0, 0.0, omega});
  }
  auto rotate = [&](const Vec3& b, int k) {
    const double t = k * g.wedge_angle;
    return Vec3{std::cos(t) * b.x - std::sin(t) * b.y, std::sin(t) * b.x + std::cos(t) * b.y, b.z};
  };
  Simulation s(c, p);
  const long steps = static_cast<long>(0.3 / omega / c.time_step);  // turns each by atan(0.3) < Theta
  s.step(steps);
  const double grow = std::sqrt(1.0 + std::pow(omega * s.time(), 2));
  const auto& q = s.particles();
  std::vector<std::size_t> at(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) at[q.id[i]] = i;
  double worst = 0;
  int crossed = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const Vec3& xa = q.position[at[a]];
    crossed += std::atan2(xa.y, xa.x) < std::atan2(p.position[a].y, p.position[a].x);
    worst = std::max(worst, std::fabs(std::hypot(xa.x, xa.y) / (std::hypot(p.position[a].x, p.position[a].y) * grow) - 1));
    worst = std::max(worst, std::fabs(norm(q.velocity[at[a]]) / norm(p.velocity[a]) - 1));
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      // through the images: R_k commutes with the rotation, so each image's in-plane offset grows alike
      double actual = INFINITY, expected = INFINITY;
      for (int k = -3; k <= 3; ++k) {
        actual = std::min(actual, norm(rotate(q.position[at[b]], k) - xa));
        const Vec3 d0 = rotate(p.position[b], k) - p.position[a];
        expected = std::min(expected, std::hypot(std::hypot(d0.x, d0.y) * grow, d0.z));
      }
      worst = std::max(worst, std::fabs(actual / expected - 1));
    }
  }
  BOOST_TEST_MESSAGE(crossed << " of " << p.size() << " particles crossed the seam; worst relative error " << worst);
  BOOST_TEST(crossed > 10);
  BOOST_TEST(s.contacts().empty());
  // rounding of ~1500 drift steps and the wraps (n eps ~ 1e-12); a velocity or image not
  // rotated with its particle would be off by O(Theta)
  BOOST_TEST(worst < 1e-10);
}

BOOST_AUTO_TEST_CASE(glued_particles_rotate_rigidly_across_the_seam) {
  auto s = bulk::preset("ci");
  s.settle_time = 0;
  Particles p = bulk::fill(s);
  Config c = bulk::simulation_config(s);
  c.geometry.rotation_rate = 2 * std::numbers::pi * 2.0;  // fast: many seam crossings
  Simulation sim(c, p);
  auto invariants = [](const Particles& q) {
    std::vector<std::array<double, 2>> out(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) out[q.id[i]] = {std::hypot(q.position[i].x, q.position[i].y), q.position[i].z};
    return out;
  };
  const auto before = invariants(sim.particles());
  sim.step(10000);  // 0.2 s: 0.4 turns, each rotating particle crosses the 20 deg seam 7 times
  const auto after = invariants(sim.particles());
  double worst = 0;
  for (std::size_t id = 0; id < p.size(); ++id)
    if (p.kind[id] == Kind::glued_rotating)
      worst = std::max({worst, std::fabs(before[id][0] - after[id][0]), std::fabs(before[id][1] - after[id][1])});
    else if (p.kind[id] == Kind::glued_fixed)
      worst = std::max({worst, std::fabs(before[id][0] - after[id][0]), std::fabs(before[id][1] - after[id][1])});
  BOOST_TEST(worst < 1e-12);
}

BOOST_AUTO_TEST_CASE(restart_continues_bit_identically) {
  auto s = bulk::preset("ci");
  const Config c = bulk::simulation_config(s, 2);  // rotating, so springs and images cross the seam
  const auto path = (std::filesystem::temp_directory_path() / "mesocontact_restart_test.bin").string();
  Simulation a(c, bulk::fill(s));
  a.step(4000);
  a.save(path);
  a.step(3000);
  Simulation b = Simulation::load(path);
  b.step(3000);
  BOOST_TEST(a.steps() == b.steps());
  BOOST_TEST(a.time() == b.time());
  const auto& x = a.particles();
  const auto& y = b.particles();
  bool same = x.size() == y.size();
  for (std::size_t i = 0; same && i < x.size(); ++i)
    same = x.id[i] == y.id[i] && x.position[i].x == y.position[i].x && x.position[i].y == y.position[i].y &&
           x.position[i].z == y.position[i].z && x.velocity[i].x == y.velocity[i].x && x.spin[i].z == y.spin[i].z;
  BOOST_TEST(same);
  const auto ca = a.contacts(), cb = b.contacts();
  BOOST_TEST(ca.size() == cb.size());
  for (std::size_t k = 0; k < std::min(ca.size(), cb.size()); ++k)
    if (ca[k].force.x != cb[k].force.x || ca[k].overlap != cb[k].overlap) {
      BOOST_TEST(false, "contact " << k << " differs");
      break;
    }
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(a_run_repeats_bit_for_bit_at_a_given_thread_count) {
  auto s = bulk::preset("ci");
  const Config c = bulk::simulation_config(s, 2);
  const Particles p = bulk::fill(s);
  Simulation a(c, p), b(c, p);
  a.step(2000);
  b.step(2000);
  BOOST_TEST(a.particles().position[7].x == b.particles().position[7].x);
  BOOST_TEST(a.energies().kinetic == b.energies().kinetic);
}

BOOST_AUTO_TEST_CASE(an_error_inside_the_threads_step_arrives_as_an_exception) {
  // The steps run in one parallel region (system.hpp); a neighbour rebuild that fails there (a
  // particle thrown out of the cell at 1e200 m/s) must end every thread and reach the caller as
  // the rebuild's exception, on one thread and on two, not terminate the process.
  for (int threads : {1, 2}) {
    auto s = bulk::preset("ci");
    Simulation sim(bulk::simulation_config(s, threads), bulk::fill(s));
    sim.step(10);
    std::vector<Vec3> v = sim.particles().velocity, w = sim.particles().spin;
    std::size_t k = 0;
    while (sim.particles().kind[k] != Kind::mobile) ++k;
    v[k] = {1e200, 0.0, 0.0};
    sim.set_velocities(v, w);
    const long before = sim.steps();
    BOOST_CHECK_EXCEPTION(sim.step(10), std::runtime_error, [](const std::runtime_error& e) {
      return std::string(e.what()).find("neighbour cells") != std::string::npos;
    });
    BOOST_TEST(sim.steps() == before);  // the step that failed is not counted
    v[k] = {NAN, 0.0, 0.0};
    BOOST_CHECK_THROW(sim.set_velocities(v, w), std::invalid_argument);
  }
}

// The phases of a step (bulk/src/step_phases.hpp), on plain threads: every range runs exactly
// once per phase, the phases open in order, and a thread that starts late finds its ranges
// taken over by the running one (what keeps two threads at one thread's speed when another
// process holds a core).
BOOST_AUTO_TEST_CASE(the_step_phases_run_each_range_once_and_a_late_thread_is_taken_over) {
  using mesocontact::bulk::detail::StepPhases;
  constexpr int kRanges = 3, kPhases = 40;
  auto work = [](double us) {  // a range's work
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double, std::micro>(us);
    while (std::chrono::steady_clock::now() < end) {
    }
  };
  for (const bool late : {false, true}) {
    StepPhases phases(kRanges);
    std::vector<std::array<std::atomic<int>, kRanges>> runs(kPhases + 1);
    std::vector<std::array<int, kRanges>> by(kPhases + 1);
    std::atomic<int> out_of_order{0};
    auto run = [&](int t) {
      for (std::uint64_t ph = phases.phase(); ph != StepPhases::kEnd; ph = phases.wait_past(ph)) {
        for (int k; (k = phases.claim(ph, kRanges, t)) >= 0;) {
          for (std::uint64_t q = 1; q < ph; ++q)  // every earlier phase complete
            for (int r = 0; r < kRanges; ++r) out_of_order += runs[q][static_cast<std::size_t>(r)].load() != 1;
          ++runs[ph][static_cast<std::size_t>(k)];
          by[ph][static_cast<std::size_t>(k)] = t;
          work(50.0);
          if (phases.done(kRanges)) phases.open(ph == kPhases ? StepPhases::kEnd : ph + 1);
        }
      }
    };
    std::vector<std::thread> others;
    for (int t = 1; t < kRanges; ++t)
      others.emplace_back([&, t] {
        if (late) std::this_thread::sleep_for(std::chrono::milliseconds(200));
        run(t);
      });
    run(0);
    for (auto& th : others) th.join();
    int once = 0, by_zero = 0;
    for (int ph = 1; ph <= kPhases; ++ph)
      for (int r = 0; r < kRanges; ++r) {
        once += runs[static_cast<std::size_t>(ph)][static_cast<std::size_t>(r)].load() == 1;
        by_zero += by[static_cast<std::size_t>(ph)][static_cast<std::size_t>(r)] == 0;
      }
    BOOST_TEST(once == kPhases * kRanges);
    BOOST_TEST(out_of_order.load() == 0);
    // 40 phases of 3 ranges of 50 us take 6 ms on one thread, well before the others wake
    if (late) BOOST_TEST(by_zero == kPhases * kRanges);
  }
}

BOOST_AUTO_TEST_CASE(bad_input_is_refused_with_a_reason) {
  Config c = open_config(100.0, 0.002, 0.0, 0.0);
  const Particles p = cluster(5, 5 * kA, {0, 0, 0}, 1);
  auto refused = [&](Config cc, Particles pp, const std::string& words) {
    try {
      Simulation s(cc, pp);
    } catch (const std::invalid_argument& e) {
      const bool ok = std::string(e.what()).find(words) != std::string::npos;
      BOOST_TEST(ok, e.what());
      return;
    }
    BOOST_TEST(false, "accepted: " << words);
  };
  Config big = c;
  big.time_step *= 10;  // t_c/5 of the lightest possible pair: above t_c/10 of the lightest one present
  refused(big, p, "exceeds t_c/10");
  Particles bad = p;
  bad.radius[2] = -1;
  refused(c, bad, "radius of particle 2");
  bad = p;
  bad.position[1].x = NAN;
  refused(c, bad, "non-finite");
  // a part is validated where it is made (contact/tangential.hpp), so no run holds an invalid one
  test_support::expect_invalid([] { (void)contact::TangentialPart(contact::CoulombSpring{0.0, 0.0, 0.3}); },
                               "mu > 0 needs a tangential stiffness kt > 0");
  test_support::expect_invalid([] { (void)contact::RollingPart(contact::LudingRolling{-1.0}); }, "k_r = -1");
  Config lud = c;
  contact::LudingLaw bad_luding;
  bad_luding.k1 = 100.0, bad_luding.kp = 50.0, bad_luding.kc = 0.0, bad_luding.phi_f = 0.05;  // kp below k1
  lud.law.normal.law = bad_luding;
  refused(lud, p, "limit_stiffness");
  Config hz = c;
  contact::HertzLaw he;
  he.E_star = 1e8;
  hz.law.normal = he;
  refused(hz, p, "max_impact_speed");
  Config far = c;  // an attractive range beyond the neighbour skin
  far.law.normal = contact::NormalLaw::luding_law({100.0, 500.0, 100.0, 0.05}, 0.0, {1e-2, 1.0});
  refused(far, p, "adhesion range");
  Config thin = c;
  thin.geometry.kind = Geometry::Kind::ring;
  thin.geometry.wedge_angle = 0.01;
  refused(thin, p, "too thin");
  BOOST_CHECK_THROW(bulk::preset("huge"), std::invalid_argument);
  BOOST_CHECK_THROW(Simulation::load("/nonexistent/checkpoint.bin"), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(the_ci_preset_shears_at_the_split) {
  const auto s = bulk::preset("ci");
  bulk::RunOptions o;
  o.output_dir = (std::filesystem::temp_directory_path() / "mesocontact_ci_preset").string();
  o.overwrite = true;  // the test's own folder (a failed earlier run may have left it)
  o.quiet = true;
  o.vtk = false;
  o.handle_signals = false;
  const auto r = bulk::run(s, o);
  // omega(r) = <v_phi>/(r Omega): ~0 inside, ~1 outside, steepest near R_s.
  std::vector<double> rs, om;
  for (std::size_t k = 0; k < r.r.size(); ++k)
    if (std::isfinite(r.omega[k])) rs.push_back(r.r[k]), om.push_back(r.omega[k]);
  BOOST_REQUIRE(rs.size() > 10u);
  double best = -1, at = 0;
  for (std::size_t k = 2; k + 2 < rs.size(); ++k) {
    const double slope = (om[k + 2] - om[k - 2]) / (rs[k + 2] - rs[k - 2]);  // smoothed gradient
    if (slope > best) best = slope, at = rs[k];
  }
  double inner = 0, outer = 0;
  int ni = 0, no = 0;
  for (std::size_t k = 0; k < rs.size(); ++k) {
    if (rs[k] < s.geometry.split_radius - 0.02) inner += om[k], ++ni;
    if (rs[k] > s.geometry.split_radius + 0.012) outer += om[k], ++no;
  }
  BOOST_TEST_MESSAGE("shear-rate maximum at r = " << at << " m (split at " << s.geometry.split_radius
                                                  << "), inner omega " << inner / ni << ", outer " << outer / no);
  BOOST_TEST(std::fabs(at - s.geometry.split_radius) < 0.012);
  BOOST_TEST(inner / ni < 0.3);
  BOOST_TEST(outer / no > 0.75);
  std::filesystem::remove_all(o.output_dir);
}
