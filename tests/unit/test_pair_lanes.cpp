// The vector pair pass (bulk/src/pair_block.hpp) against the scalar kernel, the reference: for
// every law family and tangential part it vectorises, in open space, a periodic box and the
// rotating periodic wedge of the ci preset (glued particles, walls, images across the seam), on
// one and two threads, every SIMD set this build holds and this CPU runs gives the same bits
// (positions, velocities, spins, forces, contacts; the snapshot files byte for byte).
// MESOCONTACT_SIMD selects the kernels when a run starts.
#define BOOST_TEST_MODULE pair_lanes
#include <boost/test/included/unit_test.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>

#include "mesocontact/bulk/ring_shear.hpp"
#include "mesocontact/bulk/simulation.hpp"

using namespace mesocontact;
using bulk::Config;
using bulk::Geometry;
using bulk::Kind;
using bulk::Particles;
using bulk::Simulation;
using bulk::Vec3;

namespace {

constexpr double kA = 1.1e-3, kRho = 2000.0;

// MESOCONTACT_SIMD for the runs started in this scope.
struct SimdSet {
  explicit SimdSet(const char* set) { ::setenv("MESOCONTACT_SIMD", set, 1); }
  ~SimdSet() { ::unsetenv("MESOCONTACT_SIMD"); }
  SimdSet(const SimdSet&) = delete;
  SimdSet& operator=(const SimdSet&) = delete;
};

// The sets the CPU runs: each one a run can be started with.
std::vector<std::string> runnable_sets(const Config& c, const Particles& p) {
  std::vector<std::string> out;
  for (const char* set : {"avx2", "avx512"}) {
    SimdSet use(set);
    try {
      const Simulation s(c, p);
      out.emplace_back(s.pair_kernel());
    } catch (const std::invalid_argument& e) {
      BOOST_TEST_MESSAGE("not run here: " << e.what());
    }
  }
  return out;
}

// A block of n^3 spheres on a cubic lattice of spacing 2a from `corner`, radii 0.9-1.1 a (about half
// the neighbours overlap, by up to a tenth of a radius), converging at `speed` from the block's
// edge to its centre and moving and spinning at random: contacts load, slide and part from the
// first steps.
Particles lattice(int n, Vec3 corner, std::uint64_t seed, double speed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Particles p;
  const double h = 2 * kA, half = 0.5 * (n - 1) * h;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 from_centre{i * h - half, j * h - half, k * h - half};
        const Vec3 v = (-speed / half) * from_centre + Vec3{speed * u(g), speed * u(g), speed * u(g)};
        const Vec3 w{1e3 * speed * u(g), 1e3 * speed * u(g), 1e3 * speed * u(g)};
        p.add(corner + Vec3{i * h, j * h, k * h}, kA * (1.0 + 0.2 * u(g)), kRho, Kind::mobile, v, w);
      }
  return p;
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Runs c on p with the scalar kernel and with each runnable set for `steps` steps, and checks
// that every set's run is the scalar run, bit for bit.
void same_bits(const std::string& what, const Config& c, const Particles& p, long steps) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string ref_path = (dir / "mesocontact_lanes_scalar.snap").string();
  Particles ref_state;
  std::vector<bulk::ContactRecord> ref_contacts;
  std::vector<Vec3> ref_forces;
  {
    SimdSet off("off");
    Simulation s(c, p);
    BOOST_TEST(s.pair_kernel() == "scalar");
    s.step(steps);
    ref_state = s.particles(), ref_contacts = s.contacts(), ref_forces = s.forces();
    s.write_snapshot(ref_path);
  }
  BOOST_TEST_MESSAGE(what << ": " << ref_contacts.size() << " contacts after " << steps << " steps");
  BOOST_TEST(ref_contacts.size() > 10u);  // the comparison is about contacts
  const std::vector<std::string> sets = runnable_sets(c, p);
  for (const std::string& set : sets) {
    SimdSet use(set.c_str());
    Simulation s(c, p);
    BOOST_TEST(s.pair_kernel() == set);
    s.step(steps);
    const Particles& q = s.particles();
    auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
    };
    BOOST_TEST(same(q.id, ref_state.id), what << ", " << set << ": particle order");
    BOOST_TEST(same(q.position, ref_state.position), what << ", " << set << ": positions");
    BOOST_TEST(same(q.velocity, ref_state.velocity), what << ", " << set << ": velocities");
    BOOST_TEST(same(q.spin, ref_state.spin), what << ", " << set << ": spins");
    BOOST_TEST(same(s.forces(), ref_forces), what << ", " << set << ": forces");
    const auto contacts = s.contacts();
    bool contacts_same = contacts.size() == ref_contacts.size();
    for (std::size_t k = 0; contacts_same && k < contacts.size(); ++k) {
      const auto &x = contacts[k], &y = ref_contacts[k];
      contacts_same = x.first == y.first && x.second == y.second && std::memcmp(&x.force, &y.force, sizeof x.force) == 0 &&
                      std::memcmp(&x.overlap, &y.overlap, sizeof x.overlap) == 0 &&
                      std::memcmp(&x.normal_force, &y.normal_force, sizeof x.normal_force) == 0;
    }
    BOOST_TEST(contacts_same, what << ", " << set << ": contacts");
    const std::string path = (dir / ("mesocontact_lanes_" + set + ".snap")).string();
    s.write_snapshot(path);
    BOOST_TEST((bytes_of(path) == bytes_of(ref_path)), what << ", " << set << ": snapshot files");
    std::filesystem::remove(path);
  }
  std::filesystem::remove(ref_path);
}

Config open_config(const contact::NormalLaw& law, const contact::TangentialPart& tangential, double stiffest) {
  Config c;
  c.law.normal = law;
  c.law.tangential = tangential;
  c.gravity = {0, 0, 0};
  const double m = 4.0 / 3.0 * std::numbers::pi * std::pow(0.6 * kA, 3) * kRho;
  c.time_step = std::numbers::pi * std::sqrt(m / 2 / stiffest) / 50;
  c.max_impact_speed = 0.5;
  return c;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_vectorised_law_gives_the_scalar_kernels_bits) {
  using contact::NormalLaw;
  using Mode = contact::NonContactAdhesion::Mode;
  contact::HertzLaw hertz;
  hertz.E_star = 2e5, hertz.A = 1e-5;
  struct Case {
    const char* what;
    NormalLaw law;
    contact::TangentialPart tangential;
    double stiffest;
  };
  const Case cases[] = {
      {"spring-dashpot, Coulomb", NormalLaw::spring_dashpot_law(100.0, 0.002), contact::CoulombSpring{200.0 / 7, 5e-4, 0.5},
       100.0},
      {"spring-dashpot with reversible adhesion, Coulomb",
       NormalLaw::spring_dashpot_law(100.0, 0.002, {1e-4, 20.0, Mode::reversible}), contact::CoulombSpring{200.0 / 7, 0.0, 0.3},
       100.0},
      {"Luding with adhesion, Coulomb",
       NormalLaw::luding_law({1e2, 5e2, 20.0, 0.05, contact::Luding::Interpolation::linear}, 5e-4, {5e-5, 1e2, Mode::jump_in}),
       contact::CoulombSpring{200.0 / 7, 1e-4, 0.5}, 500.0},
      {"Hertz, Mindlin", NormalLaw(hertz), contact::MindlinSpring{1e5, 1e-4, 0.5}, 2000.0},
  };
  for (const Case& k : cases) {
    Config c = open_config(k.law, k.tangential, k.stiffest);
    same_bits(std::string(k.what) + ", open", c, lattice(7, {0, 0, 0}, 7, 0.05), 400);
    c.geometry.kind = Geometry::Kind::box;  // periodic images (translations) and a floor
    c.geometry.length_x = c.geometry.length_y = 14 * kA;  // 7 lattice spacings: contacts across the seams
    c.gravity = {0, 0, -9.81};
    same_bits(std::string(k.what) + ", periodic box", c, lattice(7, {kA, kA, 1.2 * kA}, 8, 0.05), 600);
  }
}

BOOST_AUTO_TEST_CASE(the_ci_preset_gives_the_scalar_kernels_bits_on_one_and_two_threads) {
  // the rotating periodic wedge: glued particles, the three walls, springs turned across the seam
  const auto s = bulk::preset("ci");
  const Particles p = bulk::fill(s);
  for (int threads : {1, 2}) same_bits("ci preset, " + std::to_string(threads) + " thread(s)", bulk::simulation_config(s, threads), p, 6000);
}

BOOST_AUTO_TEST_CASE(an_unknown_simd_set_is_refused_with_the_choices) {
  const auto s = bulk::preset("ci");
  const Particles p = bulk::fill(s);
  SimdSet use("sse9");
  try {
    const Simulation sim(bulk::simulation_config(s, 1), p);
    BOOST_TEST(false, "MESOCONTACT_SIMD=sse9 was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST_MESSAGE(e.what());
    BOOST_TEST(std::string(e.what()).find("'sse9'") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("off") != std::string::npos);
  }
}
