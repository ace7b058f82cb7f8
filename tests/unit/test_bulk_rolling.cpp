// Rolling and torsion resistance in the bulk engine (contact/rolling_torsion.hpp through
// ContactLaw's rolling and torsion slots): answers that do not come from the code under test.
//   T1: a sphere rolling on the floor decelerates at mu_r F L l /(I + m l^2) (rigid-body
//       mechanics, l the lever to the contact point), for L = a*' and 2a*', LAMMPS's sds (L = a)
//       and an adhesive Luding floor (F = f_n + kc d); without mu_r it keeps its speed.
//   T1 for torsion: a sphere spinning on the floor about the normal decelerates at M/I, M the
//       limit of Luding's, LAMMPS's sds and Marshall's (a disc of uniform traction) parts.
//   T4: a cluster with every part acting conserves momentum and angular momentum.
//   Images: the periodic wedge gives the same run wherever its seam is (the springs turn with
//   the images), and a checkpoint continues bit-identically with the springs by name.
#define BOOST_TEST_MODULE bulk_rolling
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "mesocontact/bulk/ring_shear.hpp"
#include "mesocontact/bulk/simulation.hpp"

#include "bulk_support.hpp"

using namespace mesocontact;
using bulk::Config;
using bulk::Geometry;
using bulk::Kind;
using bulk::Particles;
using bulk::Simulation;
using bulk::Vec3;

namespace {

constexpr double kA = 1e-3, kRho = 2000.0, kG = 9.81;
double mass(double a) { return 4.0 / 3.0 * std::numbers::pi * a * a * a * kRho; }

// One sphere resting on the floor of a periodic box, rolling without slip at v0 along x.
struct Rolling {
  double v0 = 0.05;
  Config c;
  Rolling(const bulk::ContactLaw& law) {
    c.law = law;
    c.geometry.kind = Geometry::Kind::box;
    c.geometry.length_x = c.geometry.length_y = 0.05;
    c.gravity = {0, 0, -kG};
    c.time_step = 2e-6;
  }
  // v_x(t) at times t_k, after settling at rest first (the spring of the floor contact at mg)
  std::vector<std::pair<double, double>> run(double duration, double d_settle) {
    Particles p;
    p.add({0.025, 0.025, kA - d_settle}, kA, kRho, Kind::mobile, {v0, 0, 0}, {0, v0 / (kA - 0.5 * d_settle), 0});
    Simulation s(c, p);
    std::vector<std::pair<double, double>> out;
    const long every = 100;
    for (long k = 0; k * every * c.time_step < duration; ++k) {
      out.emplace_back(s.time(), s.particles().velocity[0].x);
      s.step(every);
    }
    overlap = s.contacts().empty() ? 0.0 : s.contacts()[0].overlap;
    return out;
  }
  double overlap = 0;
};

// The least-squares slope of v(t) over the samples with t in [t0, t1].
double slope(const std::vector<std::pair<double, double>>& v, double t0, double t1) {
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (auto [t, x] : v)
    if (t >= t0 && t <= t1) n += 1, st += t, sv += x, stt += t * t, stv += t * x;
  return (n * stv - st * sv) / (n * stt - st * st);
}

bulk::ContactLaw floor_law(double k) {
  bulk::ContactLaw l;
  l.normal = contact::NormalLaw::spring_dashpot_law(k, 0.0);
  // enough friction not to slip; the dashpot damps the tangential spring's oscillation about the rolling
  l.tangential = contact::CoulombSpring{2.0 / 7.0 * k, 5e-3, 0.8};
  return l;
}

}  // namespace

BOOST_AUTO_TEST_CASE(t1_a_rolling_sphere_decelerates_as_rigid_body_mechanics_says) {
  const double k = 1000.0, mu_r = 0.1, kr = 500.0, m = mass(kA);
  const double d = m * kG / k;                        // the resting overlap
  const double l = kA - 0.5 * d, inertia = 0.4 * m * kA * kA;  // lever to the contact point, I
  // the torque mu_r F L about the contact, with the no-slip constraint v = w l:
  // (I + m l^2) dv/dt = -l mu_r F L
  auto expected = [&](double L, double load) { return -l * mu_r * load * L / (inertia + m * l * l); };
  struct Case {
    const char* what;
    contact::RollingPart part;
    double L;
  };
  contact::LudingRolling twice{kr, 0.0, mu_r, contact::LeverLength::twice_reduced_radius};
  const Case cases[] = {{"luding, L = a*'", contact::LudingRolling{kr, 0.0, mu_r}, l},
                        {"luding, L = 2a*'", twice, 2.0 * l},
                        {"sds, L = a", contact::SdsRolling{kr, 0.0, mu_r}, kA}};
  for (const Case& cs : cases) {
    bulk::ContactLaw law = floor_law(k);
    law.rolling = cs.part;
    Rolling r(law);
    // the spring saturates within a step (mu_r F/kr = 8e-9 m); it stops after v0/|dv/dt| > 35 ms
    const auto v = r.run(0.03, d);
    const double a = slope(v, 0.003, 0.03), want = expected(cs.L, m * kG);
    BOOST_TEST_MESSAGE(cs.what << ": dv/dt = " << a << " m/s^2, expected " << want);
    // 1e-5: fine enough to tell the corrected lever a - d/2 from the undeformed a (d/2a = 4e-5)
    BOOST_TEST(a == want, boost::test_tools::tolerance(1e-5));
  }
  {  // the control: no rolling resistance, no deceleration
    Rolling r(floor_law(k));
    const auto v = r.run(0.02, d);
    BOOST_TEST(std::fabs(v.back().second - r.v0) < 1e-6 * r.v0);
  }
  {  // stopping: it comes to rest and does not roll back (the spring holds it within mu_r F/kr)
    bulk::ContactLaw law = floor_law(k);
    law.rolling = contact::LudingRolling{kr, 2e-3, mu_r};
    Rolling r(law);
    r.v0 = 0.01;  // stops after v0/|dv/dt| = 14 ms
    const auto v = r.run(0.1, d);
    double lowest = 0, late = 0;
    for (auto [t, x] : v) {
      lowest = std::min(lowest, x);
      if (t > 0.07) late = std::max(late, std::fabs(x));
    }
    BOOST_TEST_MESSAGE("after stopping: lowest v = " << lowest << " m/s, |v| after 70 ms <= " << late);
    BOOST_TEST(lowest > -0.02 * r.v0);  // at most a damped rock, no reverse rolling
    BOOST_TEST(late < 1e-3 * r.v0);
  }
}

BOOST_AUTO_TEST_CASE(t1_on_an_adhesive_floor_the_limit_carries_f_n_plus_kc_d) {
  // A Luding floor contact at rest sits on its unloading branch: f_n = mg, the limit's load
  // mg + kc d (the force above the adhesive line -kc d).
  const double k1 = 1000.0, kp = 5000.0, kc = 2000.0, mu_r = 0.1, m = mass(kA);
  bulk::ContactLaw law;
  law.normal = contact::NormalLaw::luding_law({k1, kp, kc, 0.05, contact::Luding::Interpolation::linear}, 0.0);
  law.tangential = contact::CoulombSpring{2.0 / 7.0 * k1, 0.0, 0.8};
  law.rolling = contact::LudingRolling{500.0, 0.0, mu_r};
  Rolling r(law);
  const auto v = r.run(0.02, m * kG / k1);  // stops after v0/|dv/dt| = 24 ms
  const double d = r.overlap, l = kA - 0.5 * d;
  const double want = -l * mu_r * (m * kG + kc * d) * l / (0.4 * m * kA * kA + m * l * l);
  const double a = slope(v, 0.003, 0.02);
  BOOST_TEST_MESSAGE("adhesive floor: d = " << d << " m, kc d / mg = " << kc * d / (m * kG) << ", dv/dt = " << a
                                            << ", expected " << want);
  BOOST_TEST(kc * d > 0.1 * m * kG);  // the adhesive term is a tenth of the load or more: the test can see it
  BOOST_TEST(a == want, boost::test_tools::tolerance(1e-3));  // without kc d it would be 3 times smaller
}

BOOST_AUTO_TEST_CASE(t1_a_sphere_spinning_on_the_floor_stops_at_the_torsion_limit) {
  // A sphere at rest on the floor spinning about the normal: the contact point does not slide
  // (w is along n), so only the torsion part acts, and in slip its torque is the limit M, a
  // constant: I dw/dt = -M, I = 2/5 m a^2 (rigid-body mechanics). M for each entry: Luding's
  // L mu_o F with L = a (a wall: the uncorrected radius), LAMMPS's sds mu_twist F, Marshall's
  // 2/3 mu_t a_c F with the contact radius a_c = sqrt(a d) (Marshall 2009, eq. 33: the torque of
  // a uniform traction mu_t F/(pi a_c^2) over the disc, integrated here by quadrature rather
  // than taken from the code). F = mg, d = mg/k.
  const double k = 1000.0, m = mass(kA), inertia = 0.4 * m * kA * kA, d = m * kG / k, w0 = 40.0;
  const double mu_t = 0.5, ac = std::sqrt(kA * d);
  double disc = 0.0;  // int_0^ac (mu_t F/(pi ac^2)) r 2 pi r dr, midpoint rule
  const int cells = 20000;
  for (int q = 0; q < cells; ++q) {
    const double r = (q + 0.5) * ac / cells;
    disc += mu_t * m * kG / (std::numbers::pi * ac * ac) * r * 2.0 * std::numbers::pi * r * ac / cells;
  }
  struct Case {
    const char* what;
    contact::TorsionPart part;
    double limit;      // M [N m]
    double stiffness;  // the spring's torque per radian [N m/rad]
  };
  const double kt = 2.0 / 7.0 * k;
  const Case cases[] = {{"luding", contact::LudingTorsion{500.0, 0.0, 0.1}, kA * 0.1 * m * kG, 500.0 * kA * kA},
                        {"sds", contact::SdsTwisting{1e-4, 0.0, 2e-5}, 2e-5 * m * kG, 1e-4},
                        {"marshall", contact::MarshallTwisting{}, disc, 0.5 * kt * ac * ac}};
  for (const Case& cs : cases) {
    bulk::ContactLaw law = floor_law(k);
    law.tangential = contact::CoulombSpring{kt, 5e-3, mu_t};
    law.torsion = cs.part;
    Rolling r(law);
    Particles p;
    p.add({0.025, 0.025, kA - d}, kA, kRho, Kind::mobile, {}, {0, 0, w0});
    Simulation s(r.c, p);
    std::vector<std::pair<double, double>> w;
    const double stop = w0 * inertia / cs.limit;  // when it stops [s]
    while (s.time() < 0.8 * stop) {
      w.emplace_back(s.time(), s.particles().spin[0].z);
      s.step(50);
    }
    const double rate = slope(w, 0.1 * stop, 0.8 * stop), want = -cs.limit / inertia;
    BOOST_TEST_MESSAGE(cs.what << ": dw/dt = " << rate << " rad/s^2, expected " << want << " (stops after " << stop
                               << " s)");
    BOOST_TEST(rate == want, boost::test_tools::tolerance(1e-4));
    // past the stop the spring holds it: it rocks about the stuck twist, |w| at most M/sqrt(k I)
    // (an oscillator let go at the limit), and never spins back
    const double rock = cs.limit / std::sqrt(cs.stiffness * inertia);
    double largest = 0.0;
    while (s.time() < 1.6 * stop) {
      s.step(50);
      if (s.time() > 1.1 * stop) largest = std::max(largest, std::fabs(s.particles().spin[0].z));
    }
    BOOST_TEST_MESSAGE("  after the stop |w| <= " << largest << " rad/s (the rock's bound " << rock << ")");
    BOOST_TEST(largest <= 1.01 * rock);
    BOOST_TEST(largest < 0.05 * w0);
  }
  // Marshall's part reads the tangential part: without friction there it is refused, by name
  bulk::ContactLaw law = floor_law(k);
  law.tangential = contact::CoulombSpring{2.0 / 7.0 * k, 0.0, 0.0};
  law.torsion = contact::MarshallTwisting{};
  Rolling r(law);
  Particles p;
  p.add({0.025, 0.025, kA}, kA, kRho);
  try {
    Simulation s(r.c, p);
    BOOST_ERROR("a Marshall torsion part without tangential friction was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("law.torsion") != std::string::npos, e.what());
    BOOST_TEST(std::string(e.what()).find("mu > 0") != std::string::npos, e.what());
  }
}

namespace {
// A loose random cluster of n spheres with random velocities and spins.
Particles cluster(int n, double L, Vec3 c, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Particles p;
  for (int tries = 0; static_cast<int>(p.size()) < n && tries < 100000; ++tries) {
    const double a = kA * (1.0 + 0.4 * u(g));
    const Vec3 x{c.x + L * u(g), c.y + L * u(g), c.z + L * u(g)};
    bool ok = true;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (norm(p.position[k] - x) < p.radius[k] + a - 0.02 * kA) ok = false;
    if (ok) p.add(x, a, kRho, Kind::mobile, {0.1 * u(g), 0.1 * u(g), 0.1 * u(g)}, {50 * u(g), 50 * u(g), 50 * u(g)});
  }
  return p;
}
// Spring-dashpot contacts with every part acting: friction, rolling and torsion.
Config resisting(double k = 100.0) {
  Config c;
  c.law.normal = contact::NormalLaw::spring_dashpot_law(k, 0.002);
  c.law.tangential = contact::CoulombSpring{2.0 / 7.0 * k, 0.0005, 0.5};
  c.law.rolling = contact::LudingRolling{0.2 * k, 0.0002, 0.2};
  c.law.torsion = contact::LudingTorsion{0.2 * k, 0.0002, 0.2};
  c.gravity = {0, 0, 0};
  c.time_step = std::numbers::pi * std::sqrt(mass(0.6 * kA) / 2 / k) / 50;
  return c;
}
}  // namespace

BOOST_AUTO_TEST_CASE(t4_with_marshall_torsion_a_cluster_conserves_angular_momentum) {
  Config c = resisting();
  c.law.torsion = contact::MarshallTwisting{};
  Simulation s(c, cluster(80, 7 * kA, {0.01, -0.02, 0.005}, 5));
  const Vec3 l0 = s.angular_momentum();
  double scale_l = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    const double m = mass(s.particles().radius[i]);
    scale_l += m * norm(s.particles().position[i]) * norm(s.particles().velocity[i]) +
               0.4 * m * s.particles().radius[i] * s.particles().radius[i] * norm(s.particles().spin[i]);
  }
  std::size_t seen = 0;
  for (int k = 0; k < 30; ++k) s.step(100), seen += s.contacts().size();
  BOOST_TEST(seen > 0u);
  BOOST_TEST(norm(s.angular_momentum() - l0) < 1e-11 * scale_l);
  // and the part acted: without it the spins end elsewhere
  c.law.torsion = {};
  Simulation f(c, cluster(80, 7 * kA, {0.01, -0.02, 0.005}, 5));
  f.step(3000);
  std::vector<Vec3> without(f.particles().size());
  for (std::size_t i = 0; i < f.particles().size(); ++i) without[f.particles().id[i]] = f.particles().spin[i];
  double apart = 0.0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    apart = std::max(apart, norm(s.particles().spin[i] - without[s.particles().id[i]]));
  BOOST_TEST_MESSAGE("Marshall torsion: " << seen << " contacts over 30 samples, spins up to " << apart
                                          << " rad/s from the run without it");
  BOOST_TEST(apart > 1e-3);
}

BOOST_AUTO_TEST_CASE(t4_a_cluster_with_rolling_and_torsion_conserves_momentum_and_angular_momentum) {
  Simulation s(resisting(), cluster(80, 7 * kA, {0.01, -0.02, 0.005}, 5));
  const Vec3 p0 = s.momentum(), l0 = s.angular_momentum();
  double scale_p = 0, scale_l = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    const double m = mass(s.particles().radius[i]);
    scale_p += m * norm(s.particles().velocity[i]);
    scale_l += m * norm(s.particles().position[i]) * norm(s.particles().velocity[i]) +
               0.4 * m * s.particles().radius[i] * s.particles().radius[i] * norm(s.particles().spin[i]);
  }
  const double e0 = s.energies().kinetic;
  s.step(3000);
  BOOST_TEST(s.contacts().size() > 0u);
  BOOST_TEST(norm(s.momentum() - p0) < 1e-13 * scale_p);
  BOOST_TEST(norm(s.angular_momentum() - l0) < 1e-11 * scale_l);
  // the rolling and torsion springs damp the spins: the same run without them keeps more energy
  Config free = resisting();
  free.law.rolling = {}, free.law.torsion = {};
  Simulation f(free, cluster(80, 7 * kA, {0.01, -0.02, 0.005}, 5));
  f.step(3000);
  BOOST_TEST_MESSAGE("kinetic energy after 3000 steps: " << s.energies().kinetic / e0 << " of the start with rolling "
                                                         << "and torsion, " << f.energies().kinetic / e0 << " without");
  BOOST_TEST(s.energies().kinetic < f.energies().kinetic);
}

BOOST_AUTO_TEST_CASE(the_springs_turn_with_the_periodic_images) {
  // The same cluster straddling the wedge's seam and rotated to mid-wedge: with rolling and
  // torsion springs carried across the images, everything invariant under rotation agrees.
  for (const contact::TorsionPart& torsion : {contact::TorsionPart(contact::LudingTorsion{20.0, 0.0002, 0.2}),
                                               contact::TorsionPart(contact::MarshallTwisting{})}) {
    Config c = resisting();
    c.law.torsion = torsion;
    c.geometry.kind = Geometry::Kind::ring;
    c.geometry.inner_radius = 0.02, c.geometry.outer_radius = 0.2, c.geometry.split_radius = 0.1;
    c.geometry.wedge_angle = 30.0 * std::numbers::pi / 180.0;
    c.geometry.walls = false;
    const Particles base = cluster(70, 6 * kA, {0.05, 0.0, 0.01}, 9);
    Particles turned = base;
    const double angle = 0.5 * c.geometry.wedge_angle, co = std::cos(angle), si = std::sin(angle);
    auto rot = [&](Vec3 v) { return Vec3{co * v.x - si * v.y, si * v.x + co * v.y, v.z}; };
    for (std::size_t i = 0; i < turned.size(); ++i)
      turned.position[i] = rot(turned.position[i]), turned.velocity[i] = rot(turned.velocity[i]),
      turned.spin[i] = rot(turned.spin[i]);
    Simulation seam(c, base), middle(c, turned);
    // the elastic energy follows the overlaps: E ~ d^2 (Marshall's torsion spring ~ d s^2), so the
    // two agree to about 2 dx/d, dx the positions' difference (below 1e-9 m) and d the mean overlap
    double worst_energy = 0.0;
    int touching = 0;
    for (int chunk = 0; chunk < 30; ++chunk) {
      seam.step(100), middle.step(100);
      BOOST_TEST(seam.contacts().size() == middle.contacts().size());
      if (middle.contacts().empty()) continue;
      double overlap = 0.0;
      for (const auto& ct : middle.contacts()) overlap += ct.overlap / static_cast<double>(middle.contacts().size());
      const double e = middle.energies().elastic;
      worst_energy = std::max(worst_energy, std::fabs(seam.energies().elastic - e) / e * overlap / 2.0);
      ++touching;
    }
    BOOST_TEST(touching > 0);
    const double worst = test_support::largest_axisymmetric_difference(seam.particles(), middle.particles(), false);
    BOOST_TEST_MESSAGE(torsion.name() << " torsion: largest difference (m, or scaled spins) " << worst);
    BOOST_TEST(worst < 1e-9);
    BOOST_TEST_MESSAGE("  " << touching << " of 30 samples in contact; the elastic energies agree as positions "
                            << worst_energy << " m apart would");
    BOOST_TEST(worst_energy < 1e-9);
  }
}

BOOST_AUTO_TEST_CASE(a_checkpoint_names_the_parts_and_continues_bit_identically) {
  auto s = bulk::preset("ci");
  s.law.rolling = contact::LudingRolling{100.0, 0.0, 0.1};
  s.law.torsion = contact::SdsTwisting{1e-6, 0.0, 1e-4};
  const Config c = bulk::simulation_config(s, 2);  // rotating: springs cross the seam
  const auto path = (std::filesystem::temp_directory_path() / "mesocontact_rolling_restart.bin").string();
  Simulation a(c, bulk::fill(s));
  a.step(3000);
  a.save(path);
  a.step(2000);
  Simulation b = Simulation::load(path);
  BOOST_TEST(b.config().law.rolling.describe() == s.law.rolling.describe());
  BOOST_TEST(b.config().law.torsion.describe() == s.law.torsion.describe());
  b.step(2000);
  const auto& x = a.particles();
  const auto& y = b.particles();
  bool same = x.size() == y.size();
  for (std::size_t i = 0; same && i < x.size(); ++i)
    same = x.position[i].x == y.position[i].x && x.position[i].z == y.position[i].z && x.spin[i].x == y.spin[i].x &&
           x.spin[i].z == y.spin[i].z;
  BOOST_TEST(same);
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(background_friction_damps_a_free_particle_exponentially) {
  // Luding's eq. 22-23 on a particle without contacts: m dv/dt = -gamma_b v and
  // I dw/dt = -gamma_br a^2 w, so v = v0 exp(-gamma_b t/m) and w = w0 exp(-gamma_br a^2 t/I).
  // The forces use the half-step velocities (as every dashpot of the engine), a first-order
  // scheme for a velocity-proportional force: each step multiplies v by 1 - c, c = gamma dt/m,
  // against exp(-c), a relative error of about (t/dt) c^2/2, which halves with dt.
  const double m = mass(kA), inertia = 0.4 * m * kA * kA;
  auto errors = [&](double dt) {
    Config c;
    c.gravity = {0, 0, 0};
    c.time_step = dt;
    c.background_damping = 0.2 * m / 0.01;             // m/gamma_b = 50 ms
    c.background_rotational_damping = 0.5 * m / 0.01;  // I/(gamma_br a^2) = 8 ms
    Particles p;
    p.add({0, 0, 0}, kA, kRho, Kind::mobile, {0.1, -0.05, 0.02}, {30.0, 0.0, -10.0});
    Simulation s(c, p);
    s.step(static_cast<long>(std::lround(0.02 / dt)));  // 20 ms
    const double t = s.time();
    const double fv = std::exp(-c.background_damping * t / m);
    const double fw = std::exp(-c.background_rotational_damping * kA * kA * t / inertia);
    const double cv = c.background_damping * dt / m, cw = c.background_rotational_damping * kA * kA * dt / inertia;
    const double ev = s.particles().velocity[0].x / (0.1 * fv) - 1, ew = s.particles().spin[0].z / (-10.0 * fw) - 1;
    BOOST_TEST(s.particles().velocity[0].y / (-0.05 * fv) - 1 == ev, boost::test_tools::tolerance(1e-9));  // one factor
    BOOST_TEST(std::fabs(ev) <= 1.2 * t / dt * cv * cv / 2);
    BOOST_TEST(std::fabs(ew) <= 1.2 * t / dt * cw * cw / 2);
    return std::pair{ev, ew};
  };
  const auto [ev1, ew1] = errors(1e-5);
  const auto [ev2, ew2] = errors(5e-6);
  BOOST_TEST_MESSAGE("relative errors at dt = 1e-5, 5e-6 s: v " << ev1 << ", " << ev2 << "; w " << ew1 << ", " << ew2);
  BOOST_TEST(ev1 / ev2 == 2.0, boost::test_tools::tolerance(0.05));  // first order: halves with dt
  BOOST_TEST(ew1 / ew2 == 2.0, boost::test_tools::tolerance(0.05));
  // a checkpoint carries it (a restart without it would stop damping)
  Config c;
  c.gravity = {0, 0, 0};
  c.time_step = 1e-5;
  c.background_damping = 1e-3, c.background_rotational_damping = 2e-3;
  Particles p;
  p.add({0, 0, 0}, kA, kRho, Kind::mobile, {0.1, 0, 0});
  const auto path = (std::filesystem::temp_directory_path() / "mesocontact_background.bin").string();
  Simulation(c, p).save(path);
  const Simulation back = Simulation::load(path);
  BOOST_TEST(back.config().background_damping == c.background_damping);
  BOOST_TEST(back.config().background_rotational_damping == c.background_rotational_damping);
  std::filesystem::remove(path);
  Config bad = c;
  bad.background_damping = -1.0;
  BOOST_CHECK_THROW(Simulation(bad, p), std::invalid_argument);
}
