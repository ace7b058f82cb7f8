// Planar walls of the bulk engine (Config::planes): fixed, moving at a prescribed velocity, and
// servo-controlled to a normal force. Independent answers: a plane at z = 0 is the box's floor
// (the same run, bit for bit); a sphere struck elastically by a wall of infinite mass leaves at
// twice the wall's speed; a servo lid on a packing under gravity holds its target and the floor
// carries the target plus the weight (force balance).
#define BOOST_TEST_MODULE bulk_walls
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <iomanip>
#include <filesystem>
#include <numbers>
#include <random>

#include "mesocontact/bulk/coarse_graining.hpp"
#include "mesocontact/bulk/simulation.hpp"
#include "mesocontact/collision/collision.hpp"

using namespace mesocontact;
using bulk::Config;
using bulk::Geometry;
using bulk::Kind;
using bulk::Particles;
using bulk::PlanarWall;
using bulk::Simulation;
using bulk::Vec3;

namespace {

constexpr double kA = 1e-3, kRho = 2000.0;
double mass(double a) { return 4.0 / 3.0 * std::numbers::pi * a * a * a * kRho; }

Config box(double k = 1000.0, double gamma = 0.002) {
  Config c;
  c.law.normal = contact::NormalLaw::spring_dashpot_law(k, gamma);
  c.law.tangential = contact::CoulombSpring{2.0 / 7.0 * k, gamma / 4, 0.5};
  c.geometry.kind = Geometry::Kind::box;
  c.geometry.length_x = c.geometry.length_y = 0.012;
  c.time_step = std::numbers::pi * std::sqrt(mass(0.8 * kA) / 2 / k) / 50;
  return c;
}

// n spheres dropped in loose layers above the floor of the box, radii in [0.8, 1.2] a.
Particles pile(int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  for (int tries = 0; static_cast<int>(p.size()) < n && tries < 200000; ++tries) {
    const double a = kA * (0.8 + 0.4 * u(g));
    const Vec3 x{0.012 * u(g), 0.012 * u(g), a + 0.03 * u(g)};
    bool ok = true;
    for (std::size_t k = 0; k < p.size() && ok; ++k) {
      Vec3 d = p.position[k] - x;
      d.x -= 0.012 * std::round(d.x / 0.012), d.y -= 0.012 * std::round(d.y / 0.012);  // periodic
      ok = norm(d) > p.radius[k] + a;
    }
    if (ok) p.add(x, a, kRho);
  }
  return p;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_plane_at_z0_is_the_floor_bit_for_bit) {
  const Particles p = pile(60, 3);
  Config floor = box(1000.0, 0.02);  // restitution about 0.6: they come to rest on it
  Config plane = floor;
  plane.geometry.walls = false;
  PlanarWall w;
  w.name = "bottom", w.point = {0, 0, 0}, w.normal = {0, 0, 1};
  plane.planes.push_back(w);
  Simulation a(floor, p), b(plane, p);
  const long steps = static_cast<long>(0.3 / floor.time_step);  // they land (30 mm: 80 ms) and settle
  a.step(steps), b.step(steps);
  bool same = true;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    same = same && a.particles().position[i].z == b.particles().position[i].z &&
           a.particles().velocity[i].x == b.particles().velocity[i].x && a.particles().spin[i].y == b.particles().spin[i].y;
  BOOST_TEST(same);
  BOOST_TEST(b.wall_names() == std::vector<std::string>{"bottom"}, boost::test_tools::per_element());
  BOOST_TEST(a.wall_names() == std::vector<std::string>{"floor"}, boost::test_tools::per_element());
  const auto wa = a.walls(), wb = b.walls();
  BOOST_TEST(wa[0].force.z == wb[0].force.z);
  BOOST_TEST(wb[0].contacts > 0);
}

BOOST_AUTO_TEST_CASE(a_wall_of_infinite_mass_throws_a_sphere_at_twice_its_speed) {
  // elastic (no damping, no friction): in the wall's frame the sphere comes in at -u and leaves
  // at +u, so in the lab it leaves at 2u (u the wall's speed), whatever the spring's stiffness
  Config c = box(1000.0, 0.0);
  c.law.tangential = contact::CoulombSpring{0.0, 0.0, 0.0};
  c.geometry.kind = Geometry::Kind::open;
  c.gravity = {0, 0, 0};
  const double u = 0.05;
  PlanarWall w;
  w.name = "piston", w.point = {-2 * kA, 0, 0}, w.normal = {1, 0, 0};
  w.motion = PlanarWall::Motion::velocity, w.velocity = {u, 0, 0};
  c.planes.push_back(w);
  Particles p;
  p.add({0, 0, 0}, kA, kRho);
  Simulation s(c, p);
  const double tc = std::numbers::pi * std::sqrt(mass(kA) / 1000.0);
  s.step(static_cast<long>((kA / u + 3 * tc) / c.time_step));  // reach it, then a contact and more
  BOOST_TEST(s.contacts().empty());
  BOOST_TEST(s.particles().velocity[0].x == 2 * u, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(s.walls()[0].point.x == -2 * kA + u * s.time(), boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(a_servo_lid_holds_its_force_and_the_floor_carries_it_plus_the_weight) {
  Config c = box();
  const Particles p = pile(150, 7);
  double weight = 0;
  for (std::size_t i = 0; i < p.size(); ++i) weight += mass(p.radius[i]) * 9.81;
  const double target = 5.0 * weight;
  PlanarWall lid;
  lid.name = "lid", lid.point = {0, 0, 0.036}, lid.normal = {0, 0, -1};
  lid.motion = PlanarWall::Motion::servo, lid.target_force = target;
  c.planes.push_back(lid);
  Simulation s(c, p);
  // the pile settles (about 7 mm high) and the lid comes down to it, at F*/(k tau) = 2 cm/s
  // while it touches nothing, and holds
  const double tc = s.shortest_contact_time();
  s.step(static_cast<long>(2.0 / c.time_step));
  double lid_force = 0, floor_force = 0;
  const int samples = 200;
  for (int k = 0; k < samples; ++k) {
    s.step(static_cast<long>(2 * tc / c.time_step));
    const auto w = s.walls();
    floor_force += w[0].normal_force / samples, lid_force += w[1].normal_force / samples;
  }
  BOOST_TEST_MESSAGE(std::setprecision(5) << "servo lid: " << lid_force / target << " of its target; floor: " << floor_force / (target + weight)
                                   << " of target + weight; lid at z = " << s.walls()[1].point.z << " m");
  BOOST_TEST(s.walls()[1].contacts > 5);
  BOOST_TEST(lid_force == target, boost::test_tools::tolerance(1e-3));  // measured: within 1e-5 (the servo stops where F = F*)
  BOOST_TEST(floor_force == target + weight, boost::test_tools::tolerance(1e-3));
}

BOOST_AUTO_TEST_CASE(planes_are_refused_when_wrong_and_restart_bit_identically) {
  Config c = box();
  PlanarWall lid;
  lid.name = "lid", lid.point = {0, 0, 0.03}, lid.normal = {0, 0, -1};
  lid.motion = PlanarWall::Motion::servo, lid.target_force = 0.01;
  c.planes.push_back(lid);
  const Particles p = pile(60, 5);
  Config bad = c;
  bad.planes[0].normal = {0, 0, -2};
  BOOST_CHECK_THROW(Simulation(bad, p), std::invalid_argument);
  bad = c;
  bad.planes.push_back(lid);  // the name twice
  BOOST_CHECK_THROW(Simulation(bad, p), std::invalid_argument);
  const auto path = (std::filesystem::temp_directory_path() / "mesocontact_planes.bin").string();
  Simulation a(c, p);
  a.step(4000);
  a.save(path);
  a.step(3000);
  Simulation b = Simulation::load(path);
  b.step(3000);
  BOOST_TEST(a.walls()[1].point.z == b.walls()[1].point.z);
  BOOST_TEST(a.walls()[1].velocity.z == b.walls()[1].velocity.z);
  bool same = true;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    same = same && a.particles().position[i].z == b.particles().position[i].z;
  BOOST_TEST(same);
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(a_plane_with_its_own_law_bounces_a_sphere_as_that_law_does) {
  // The run's primaries are not adhesive (kc = 0); the plane's law is (kc = k1): a sphere
  // thrown at it leaves with the restitution collision/ gives for the plane's law and the pair
  // (m, r12 = 2a) of a sphere on a wall of infinite mass, not the run's.
  using contact::NormalLaw;
  const auto run_law = NormalLaw::luding_law({1e2, 5e2, 0.0, 0.05, contact::Luding::Interpolation::linear}, 0.0);
  const auto wall_law = NormalLaw::luding_law({1e2, 5e2, 1e2, 0.05, contact::Luding::Interpolation::linear}, 0.0);
  const double m = mass(kA);
  const contact::Pair pair(m, 2.0 * kA);
  auto restitution = [&](bool own, double v) {
    Config c;
    c.law.normal = run_law;
    c.law.tangential = contact::CoulombSpring{0.0, 0.0, 0.0};
    c.gravity = {0, 0, 0};
    c.time_step = std::numbers::pi * std::sqrt(pair.reduced_mass / 5e2) / 50.0;
    PlanarWall w;
    w.name = "sticky", w.point = {0, 0, 0}, w.normal = {0, 0, 1};
    if (own) {
      bulk::ContactLaw l = c.law;
      l.normal = wall_law;
      w.law = l;
    }
    c.planes.push_back(w);
    Particles p;
    const double gap = 0.37 * v * c.time_step;
    p.add({0, 0, kA + gap}, kA, kRho, Kind::mobile, {0, 0, -v});
    Simulation s(c, p);
    for (int k = 0; k < 400000; ++k) {
      s.step(1);
      if (k > 10 && s.particles().position[0].z - kA > 2 * gap + 1e-9) return s.particles().velocity[0].z / v;
    }
    return 0.0;  // stuck
  };
  collision::Options exact;
  exact.method = collision::Method::exact;
  for (double v : {0.05, 0.3}) {
    const double e_wall = std::visit([&](const auto& md) { return collision::collide(md, pair, v, exact).e; },
                                     wall_law.model(pair));
    const double e_run = std::visit([&](const auto& md) { return collision::collide(md, pair, v, exact).e; },
                                    run_law.model(pair));
    const double own = restitution(true, v), shared = restitution(false, v);
    BOOST_TEST_MESSAGE("v = " << v << ": e with the plane's law " << own << " (collision/: " << e_wall
                              << "), with the run's " << shared << " (" << e_run << ")");
    BOOST_TEST(std::fabs(e_wall - e_run) > 0.02);  // the two laws differ visibly
    BOOST_TEST(std::fabs(own - e_wall) < 2e-3);
    BOOST_TEST(std::fabs(shared - e_run) < 2e-3);
  }
  // a law of another kind than the run's is refused, naming the plane
  Config c;
  c.law.normal = run_law;
  c.time_step = 1e-6;
  PlanarWall w;
  w.name = "other";
  bulk::ContactLaw spring = c.law;
  spring.normal = NormalLaw::spring_dashpot_law(100.0, 0.0);
  w.law = spring;
  c.planes.push_back(w);
  Particles p;
  p.add({0, 0, 0.01}, kA, kRho);
  try {
    Simulation s(c, p);
    BOOST_ERROR("a spring-dashpot wall in a Luding run was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("plane 0 (\"other\")'s law") != std::string::npos, e.what());
  }
}

BOOST_AUTO_TEST_CASE(a_snapshot_names_its_walls_and_its_contacts_refer_to_them) {
  Config c = box();
  const Particles p = pile(150, 7);
  PlanarWall lid;
  lid.name = "lid", lid.point = {0, 0, 0.036}, lid.normal = {0, 0, -1};  // above the pile; it comes down
  lid.motion = PlanarWall::Motion::servo, lid.target_force = 0.05;
  c.planes.push_back(lid);
  Simulation s(c, p);
  s.step(static_cast<long>(2.0 / c.time_step));
  const auto path = std::filesystem::temp_directory_path() / "mesocontact_walls_snapshot.bin";
  s.write_snapshot(path.string());
  const bulk::cg::Snapshot snap = bulk::cg::read_snapshot(path.string());
  std::filesystem::remove(path);
  BOOST_TEST(snap.walls == s.wall_names());
  BOOST_TEST(snap.walls == (std::vector<std::string>{"floor", "lid"}));
  int on_lid = 0, on_floor = 0;
  for (const bulk::ContactRecord& r : snap.contacts)
    if (r.second < 0) (snap.walls.at(static_cast<std::size_t>(-1 - r.second)) == "lid" ? on_lid : on_floor) += 1;
  BOOST_TEST(on_floor > 0);
  BOOST_TEST(on_lid > 0);
  BOOST_TEST(on_lid == s.walls()[1].contacts);  // the lid's contacts, as walls() counts them
}
