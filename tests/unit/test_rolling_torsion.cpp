// contact/rolling_torsion.hpp at the contact level (Luding 2008, eq. 15-20): objectivity under a
// rigid rotation (T2), energy never created by the springs, sliders
// and dashpots over random stick-slip histories with a shrinking load (T3), label symmetry and
// the cancelling torques (T4), and the length L as a documented choice. The run-level tests
// (T1, a sphere rolling to rest on a wall) need the bulk engine's rolling slot.
#define BOOST_TEST_MODULE rolling_torsion
#include <boost/test/included/unit_test.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <string>

#include "mesocontact/contact/rolling_torsion.hpp"
#include "support.hpp"

using namespace test_support;
using contact::cross;
using contact::dot;
using contact::norm;
using contact::Vec3;

namespace {

// Rotation of v about the unit axis u by angle t (Rodrigues).
Vec3 rotate(const Vec3& v, const Vec3& u, double t) {
  return std::cos(t) * v + std::sin(t) * cross(u, v) + (1.0 - std::cos(t)) * dot(u, v) * u;
}

const contact::RollingResistance kRolling{1e3, 2e-3, 0.2, contact::LeverLength::reduced_radius};
const contact::TorsionResistance kTorsion{1e3, 2e-3, 0.2, contact::LeverLength::reduced_radius};

}  // namespace

BOOST_AUTO_TEST_CASE(a_rigid_rotation_moves_no_spring_and_turns_a_loaded_one_with_the_pair) {
  // T2: two spheres of unequal radii turning together as one rigid body (spins equal, the normal
  // turning at Omega): w_i - w_j = 0, so v_r = v_o = 0. From zero springs the torques stay exactly
  // zero; a preloaded rolling spring keeps its length, stays in the tangent plane and follows the
  // rotation, for Omega perpendicular to n, along n and mixed, over more than a revolution.
  const double ai = 1.0e-3, aj = 0.6e-3, d = 1e-6, dt = 1e-4, load = 1.0;
  const double L = kRolling.lever(ai, aj, d);
  const Vec3 n0 = {1.0, 0.0, 0.0};
  for (const Vec3 axis : {Vec3{0, 0, 1}, Vec3{1, 0, 0}, (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1}}) {
    const double omega = 7.0;  // rad/s: > 1 revolution in 1e4 steps
    const Vec3 spin = omega * axis;
    Vec3 xi{}, xi_loaded = {0.0, 2e-5, 0.0};
    double s = 0.0;
    const Vec3 xi0 = xi_loaded;
    for (int k = 1; k <= 10000; ++k) {
      const Vec3 n = rotate(n0, axis, omega * k * dt);
      const auto r = kRolling.update(xi, n, spin, spin, L, load, dt);
      const auto o = kTorsion.update(s, n, spin, spin, kTorsion.lever(ai, aj, d), load, dt);
      BOOST_REQUIRE(norm(r.torque_i) == 0.0);
      BOOST_REQUIRE(norm(o.torque_i) == 0.0);
      xi = r.spring, s = o.spring;
      xi_loaded = kRolling.update(xi_loaded, n, spin, spin, L, load, dt).spring;
      BOOST_TEST(norm(xi_loaded) == norm(xi0), boost::test_tools::tolerance(1e-12));
      BOOST_TEST(std::fabs(dot(xi_loaded, n)) < 1e-12 * norm(xi0));
    }
    // it follows Q(t) xi0 (the rotation about n by the mean spin, the tilt by the projection)
    const Vec3 expected = rotate(xi0, axis, omega * 10000 * dt);
    BOOST_TEST(norm(xi_loaded - expected) < 10.0 * omega * dt * norm(xi0));
  }
}

BOOST_AUTO_TEST_CASE(the_springs_never_create_energy) {
  // T3: the work the torques do on the spins, W = sum (q_i . w_i + q_j . w_j) dt, and the stored
  // energy E = k |xi|^2 / 2: the dissipated D = -W - (E - E0) never falls (each step's share is at
  // least -1e-12 of the energies involved), over random spin histories that stick and slip and
  // reverse, with a load that shrinks to 0 (the limit collapses) and comes back.
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const auto& [mode, damping] : {std::pair{contact::LeverLength::reduced_radius, 0.0},
                                      {contact::LeverLength::twice_reduced_radius, 0.0},
                                      {contact::LeverLength::reduced_radius, 2e-3}}) {
    contact::RollingResistance roll = kRolling;
    contact::TorsionResistance tors = kTorsion;
    roll.length = tors.length = mode;
    roll.damping = tors.damping = damping;
    double created = 0.0;
    const double ai = 1e-3, aj = 0.7e-3, d = 2e-6, dt = 2e-5;
    Vec3 xi{}, wi{}, wj{};
    double s = 0.0, D = 0.0, E = 0.0, slid = 0;
    Vec3 n{0, 0, 1};
    for (int k = 0; k < 20000; ++k) {
      n = rotate(n, {1, 0, 0}, 1e-4);  // the pair turns slowly
      wi += 40.0 * Vec3{g(rng), g(rng), g(rng)}, wj += 40.0 * Vec3{g(rng), g(rng), g(rng)};
      const double load = std::max(0.0, 0.5 + 0.5 * std::sin(k * 1e-3));  // shrinks to 0 and back
      const double Lr = roll.lever(ai, aj, d), Lo = tors.lever(ai, aj, d);
      const auto r = roll.update(xi, n, wi, wj, Lr, load, dt);
      const auto o = tors.update(s, n, wi, wj, Lo, load, dt);
      const Vec3 qi = r.torque_i + o.torque_i, qj = -1.0 * qi;
      const double work = (dot(qi, wi) + dot(qj, wj)) * dt;
      const double e_new = 0.5 * roll.stiffness * dot(r.spring, r.spring) + 0.5 * tors.stiffness * o.spring * o.spring;
      const double step = -work - (e_new - E);
      // the scheme's one source (header): a sliding spring held at gamma v/k, at most
      // (gamma |v|)^2/(2k) per element and step; without damping, nothing
      const double vr = Lr * norm(cross(n, wi - wj)), vo = Lo * std::fabs(dot(n, wi - wj));
      const double held = damping > 0.0 ? (r.sliding ? std::pow(damping * vr, 2) / (2 * roll.stiffness) : 0.0) +
                                               (o.sliding ? std::pow(damping * vo, 2) / (2 * tors.stiffness) : 0.0)
                                         : 0.0;
      BOOST_REQUIRE(step >= -held * (1 + 1e-9) - 1e-12 * (std::fabs(work) + e_new + E + 1e-30));
      created += std::max(0.0, -step);
      D += step, E = e_new, xi = r.spring, s = o.spring;
      slid += r.sliding || o.sliding;
    }
    BOOST_TEST(D > 0.0);
    BOOST_TEST(slid > 1000);  // the history slid often: the test covered stick and slip
    BOOST_TEST_MESSAGE("damping " << damping << ": dissipated " << D << " J, created in slip steps " << created << " J");
    if (damping == 0.0) BOOST_TEST(created <= 1e-12 * D);
  }
}

BOOST_AUTO_TEST_CASE(the_torques_cancel_and_do_not_depend_on_the_labels) {
  // T4 at the contact: q_j = -q_i (angular momentum conserved); swapping i and j flips n and
  // w_i - w_j, and with the stored springs unchanged (xi_r, and s of xi_o = s n: the parts'
  // history rules) the new first body's torque is the old second body's.
  const Vec3 n = (1.0 / std::sqrt(14.0)) * Vec3{1, 2, 3}, dw = {3.0, -1.0, 2.0};
  const Vec3 xi = cross(n, Vec3{0.0, 0.0, 1e-5});
  const double s = 3e-6, L = 4e-4, load = 0.7, dt = 1e-5;
  const Vec3 wi = {1.0, 0.5, -2.0}, wj = wi - dw;
  const auto r = kRolling.update(xi, n, wi, wj, L, load, dt);
  const auto o = kTorsion.update(s, n, wi, wj, L, load, dt);
  const auto r_swapped = kRolling.update(contact::RollingHistory::from_other_side(xi, [](const Vec3& v) { return v; }),
                                         -1.0 * n, wj, wi, L, load, dt);
  const auto o_swapped = kTorsion.update(contact::TorsionHistory::from_other_side(s, [](const Vec3& v) { return v; }),
                                         -1.0 * n, wj, wi, L, load, dt);
  for (const auto& [a, b] : {std::pair{r_swapped.torque_i, -1.0 * r.torque_i}, {o_swapped.torque_i, -1.0 * o.torque_i}}) {
    BOOST_TEST(a.x == b.x, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(a.y == b.y, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(a.z == b.z, boost::test_tools::tolerance(1e-14));
  }
  BOOST_TEST(norm(r.spring - r_swapped.spring) <= 1e-14 * norm(r.spring));
  BOOST_TEST(o.spring == o_swapped.spring, boost::test_tools::tolerance(1e-14));
  // the pseudo-forces never act on the centres: only torques come out; they are perpendicular
  // to n (rolling) and along n (torsion)
  BOOST_TEST(std::fabs(dot(r.torque_i, n)) < 1e-15 * norm(r.torque_i));
  BOOST_TEST(norm(cross(o.torque_i, n)) < 1e-15 * norm(o.torque_i));
}

BOOST_AUTO_TEST_CASE(sticking_and_sliding_follow_eq_18_to_20) {
  // One stuck step from rest: f = -k v dt - gamma v with v_r = -L n x dw (eq. 15); one step far
  // beyond the cap: |f| = mu F and the spring matches it (eq. 20); the torque is L n x f.
  const Vec3 n{0, 0, 1}, dw{0.0, 2.0, 0.0};
  const double L = 5e-4, dt = 1e-5;
  const Vec3 v = -L * cross(n, dw);
  const auto stick = kRolling.update({}, n, dw, {}, L, 10.0, dt);
  const Vec3 f = -kRolling.stiffness * dt * v - kRolling.damping * v;
  BOOST_TEST(!stick.sliding);
  BOOST_TEST(stick.force.x == f.x, boost::test_tools::tolerance(1e-13));
  const Vec3 q = L * cross(n, f);
  BOOST_TEST(stick.torque_i.y == q.y, boost::test_tools::tolerance(1e-13));
  const auto slide = kRolling.update({1e-2, 0.0, 0.0}, n, 0.5 * dw, -0.5 * dw, L, 1.0, dt);  // mean spin 0: no twist
  BOOST_TEST(slide.sliding);
  BOOST_TEST(norm(slide.force) == kRolling.friction * 1.0, boost::test_tools::tolerance(1e-13));
  const Vec3 back = -1.0 / kRolling.stiffness * (slide.force + kRolling.damping * v);
  BOOST_TEST(norm(slide.spring - back) < 1e-15);
  // torsion: v_o = L n . dw along n
  const auto twist = kTorsion.update(0.0, n, {0.0, 0.0, 3.0}, {}, L, 10.0, dt);
  BOOST_TEST(twist.force == -kTorsion.stiffness * L * 3.0 * dt - kTorsion.damping * L * 3.0,
             boost::test_tools::tolerance(1e-13));
  BOOST_TEST(twist.torque_i.z == L * twist.force, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(the_length_is_a_stated_choice_and_the_parts_refuse_bad_values) {
  // L = a* (corrected radii for rolling, uncorrected for torsion) or 2a*; a wall: a' (or a)
  contact::RollingResistance r = kRolling;
  BOOST_TEST(r.lever(1e-3, 1e-3, 2e-6) == 0.5 * (1e-3 - 1e-6), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(r.lever(1e-3, 0.0, 2e-6) == 1e-3 - 1e-6, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(kTorsion.lever(1e-3, 1e-3, 2e-6) == 0.5e-3, boost::test_tools::tolerance(1e-14));
  r.length = contact::LeverLength::twice_reduced_radius;
  BOOST_TEST(r.lever(1e-3, 1e-3, 2e-6) == 1e-3 - 1e-6, boost::test_tools::tolerance(1e-14));
  // the entries: names, tables and validation as for every part
  const std::vector<std::string_view> rolling{"none", "luding", "sds"}, torsion{"none", "luding", "sds", "marshall"};
  BOOST_TEST(contact::RollingParts::names() == rolling, boost::test_tools::per_element());
  BOOST_TEST(contact::TorsionParts::names() == torsion, boost::test_tools::per_element());
  BOOST_TEST(contact::RollingPart().is<contact::NoRolling>());  // the default: none
  BOOST_TEST(!contact::NoRolling{}.model().active());
  const auto roll = contact::table::build<contact::LudingRolling>({{"kr", 100.0}, {"mu_r", 0.1}, {"length", std::string("2a*")}});
  BOOST_TEST((roll.model().length == contact::LeverLength::twice_reduced_radius));
  expect_invalid([] { (void)contact::table::build<contact::LudingRolling>({{"mu_r", 0.1}}); }, "needs kr");
  expect_invalid([] { (void)contact::table::build<contact::LudingTorsion>({{"ko", 1.0}, {"length", std::string("3a*")}}); },
                 "length must be \"a*\" or \"2a*\"");
  expect_invalid([] { (void)contact::table::build<contact::LudingTorsion>({{"ko", -1.0}}); }, "ko [N/m] must be");
}

BOOST_AUTO_TEST_CASE(marshall_twisting_is_the_tangential_spring_and_slider_over_the_contact_disc) {
  // Marshall (2009, eq. 32-33): the twisting spring, dashpot and limit of a contact disc of
  // radius a = sqrt(R* d) whose tangential spring kt, dashpot gamma_t and friction mu_t act as
  // uniform tractions over it: a twist theta moves the disc's points by r theta, so
  //   k     = int_disc (kt/(pi a^2)) r^2 dA,   gamma = the same with gamma_t,
  //   mu F  = int_disc (mu_t F/(pi a^2)) r dA (full slip),
  // integrated here by quadrature over rings, against the part's coefficients at the contact.
  const double kt = 300.0, gamma_t = 4e-3, mu_t = 0.4, rstar = 0.6e-3, d = 3e-6;
  const double a = std::sqrt(rstar * d);
  double polar = 0.0, first = 0.0;  // int r^2 dA / (pi a^2), int r dA / (pi a^2)
  const int rings = 100000;
  for (int q = 0; q < rings; ++q) {
    const double r = (q + 0.5) * a / rings, area = 2.0 * std::numbers::pi * r * a / rings;
    polar += r * r * area / (std::numbers::pi * a * a), first += r * area / (std::numbers::pi * a * a);
  }
  const contact::TorsionResistance part = contact::MarshallTwisting{}.model();
  BOOST_TEST(part.from_tangential);
  BOOST_TEST(part.active());
  const contact::TorsionResistance at = part.at_contact(kt, gamma_t, mu_t, rstar, d);
  BOOST_TEST(at.stiffness == kt * polar, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(at.damping == gamma_t * polar, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(at.friction == mu_t * first, boost::test_tools::tolerance(1e-8));
  // on the twist angle (a lever of 1 m), the torque opposing the twist rate in slip (LAMMPS's)
  BOOST_TEST(at.lever(1e-3, 1e-3, d) == 1.0);
  const Vec3 n{0, 0, 1};
  const double load = 2.0, dt = 1e-6;
  const auto stick = at.update(0.0, n, {0.0, 0.0, 0.5}, {}, 1.0, load, dt);
  BOOST_TEST(!stick.sliding);
  BOOST_TEST(stick.torque_i.z == -kt * polar * 0.5 * dt - gamma_t * polar * 0.5, boost::test_tools::tolerance(1e-8));
  const auto slip = at.update(1e3, n, {0.0, 0.0, -0.5}, {}, 1.0, load, dt);  // wound far past the limit, turning back
  BOOST_TEST(slip.sliding);
  BOOST_TEST(slip.torque_i.z == mu_t * load * first, boost::test_tools::tolerance(1e-8));  // opposes w = -0.5
  // a part without its own coefficients: its own are zero, out of contact nothing
  BOOST_TEST(part.at_contact(kt, gamma_t, mu_t, rstar, 0.0).stiffness == 0.0);
  const contact::TorsionResistance own = contact::LudingTorsion{5.0, 0.0, 0.1}.model();
  BOOST_TEST(own.at_contact(kt, gamma_t, mu_t, rstar, d).stiffness == 5.0);
  // the rule across slots: it needs a tangential part with friction
  contact::check_torsion_with(part, contact::CoulombFriction{kt, gamma_t, mu_t});
  expect_invalid([&] { contact::check_torsion_with(part, contact::CoulombFriction{kt, gamma_t, 0.0}); }, "mu > 0");
  expect_invalid([&] { contact::check_torsion_with(part, contact::CoulombFriction{0.0, 0.0, 0.0}); }, "mu > 0");
  contact::check_torsion_with(own, contact::CoulombFriction{});  // a part with its own coefficients: no rule
}
