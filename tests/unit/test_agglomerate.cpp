// The agglomerate test of appendix 3.D (bulk/agglomerate.hpp). Independent answers: one primary
// squeezed and pulled between the two loading walls gives, row by row, the contact law of
// contact/ for a wall contact (r12 = 2a) with the loading walls' adhesion, along the overlaps
// the cosine path imposes; a sintered sample is in static equilibrium, so the walls' forces
// balance the contact network's virial (sum over contacts of f_x b_x = sum over wall contacts
// of x_i f_x); a test resumed from a checkpoint continues bit-identically; the run folder
// refuses another set-up's folder and resumes its own.
#define BOOST_TEST_MODULE agglomerate
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numbers>

#include "mesocontact/bulk/agglomerate.hpp"

using namespace mesocontact;
using namespace mesocontact::bulk;

namespace {

// Luding's law of the preset without viscosity or background friction (a quasi-static path has
// no rate then: the wall force is the law's elastic force at the wall's overlap).
Agglomerate elastic_setup() {
  Agglomerate s = agglomerate_preset("small");
  const double kp = 5e6;
  s.law.normal = contact::NormalLaw::luding_law({0.5 * kp, kp, 0.2 * kp, 0.05, contact::Luding::Interpolation::linear}, 0.0);
  s.law.tangential = contact::CoulombSpring{0.2 * kp, 0.0, 1.0};
  s.law.rolling = contact::RollingPart{};
  s.law.torsion = contact::TorsionPart{};
  s.background_damping = s.background_rotational_damping = 0.0;
  return s;
}

// One primary of radius a at the origin between the x walls at overlap d_i each, the lateral
// walls 2a away (planes in the order agglomerate_gas makes them).
Simulation one_primary(const Agglomerate& s, double a, double di) {
  Config c;
  c.law = s.law;
  c.geometry.kind = Geometry::Kind::open;
  c.gravity = {0, 0, 0};
  c.time_step = scales(s).time_step;
  c.threads = 1;
  const char* names[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  for (int w = 0; w < 6; ++w) {
    PlanarWall p;
    p.name = names[w];
    const double sign = w % 2 == 0 ? 1.0 : -1.0;
    const int axis = w / 2;
    p.normal = {axis == 0 ? sign : 0.0, axis == 1 ? sign : 0.0, axis == 2 ? sign : 0.0};
    p.point = -(axis == 0 ? a - di : 2 * a) * p.normal;
    c.planes.push_back(p);
  }
  Particles p;
  p.add({0, 0, 0}, a, s.density);
  return Simulation(c, p);
}

// The loading walls' law for a wall contact of a primary of radius a (contact/: r12 = 2a).
contact::LudingModel wall_model(const Agglomerate& s, double a) {
  const double kp = scales(s).kp;
  auto values = s.law.normal.values();
  for (auto& [k, v] : values)
    if (k == "kc") v = s.loading_wall_adhesion * kp;
  const contact::NormalLaw l = contact::NormalLaw::build("luding", values);
  return std::get<contact::LudingModel>(l.model(contact::Pair(1.0, 1.0))).for_reduced_radius(2 * a);
}

}  // namespace

BOOST_AUTO_TEST_CASE(one_primary_between_the_loading_walls_follows_the_contact_law) {
  Agglomerate s = elastic_setup();
  s.rate = 3e-3;
  const AgglomerateScales sc = scales(s);
  const double a = s.mean_radius, di = 0.02 * sc.d0;  // d_max/d_max^p = 0.2: adhesive enough to pull
  for (const double D0 : {0.05, -0.05}) {  // compression, then tension through the tensile branch and detachment
    // rows of one chunk each (<= 10 steps): each row's F is the force at its end, at its D
    const double T = std::numbers::pi * std::fabs(D0) * sc.contact_time / (2 * s.rate);
    s.samples_per_leg = static_cast<int>(std::ceil(T / (10 * sc.time_step))) + 1;
    Simulation sim = one_primary(s, a, di);
    const ReleasedBox box = released_box(sim);
    const LoopTest t{D0 > 0 ? "compression" : "tension", D0, s.rate, 2};
    const std::vector<LoopSample> rows = run_loop(sim, s, t, box);
    BOOST_REQUIRE_EQUAL(rows.size(), static_cast<std::size_t>(4 * s.samples_per_leg));
    const contact::LudingModel m = wall_model(s, a);
    auto state = m.update(m.far_apart(), di);  // the first contact at d_i: loaded to it
    double worst = 0, largest = 0, tensile = 0;
    for (const LoopSample& r : rows) {
      const double d = di + 0.5 * r.displacement * sc.d0;  // each wall's overlap
      state = m.update(state, d);
      const double f = (d > 0.0 || state.phase == contact::LudingModel::Phase::in_contact) ? m.line(state).force(d, 0.0) : 0.0;
      worst = std::max(worst, std::fabs(r.force - f / (sc.kp * sc.d0)));
      largest = std::max(largest, std::fabs(f / (sc.kp * sc.d0)));
      tensile = std::min(tensile, r.force);
    }
    BOOST_TEST_MESSAGE(std::setprecision(4) << "one primary, D0 = " << D0 << ": largest |F - F_law| = " << worst
                                            << " of max |F| = " << largest << "; most tensile F = " << tensile);
    BOOST_TEST(largest > 1e-4);
    BOOST_TEST(worst <= 1e-9 * largest);
    if (D0 < 0) BOOST_TEST(tensile < -1e-3);  // the adhesive walls pull
  }
}

BOOST_AUTO_TEST_CASE(a_sintered_sample_holds_its_stress_and_the_walls_balance_the_contact_virial) {
  Agglomerate s = agglomerate_preset("small");
  s.per_side = 4;
  Simulation sim = agglomerate_gas(s, 1);
  const StageState st = hold_stress(sim, s, s.sinter_stress, "sintered");
  BOOST_TEST_MESSAGE(std::setprecision(5) << "64 primaries sintered after " << st.stage_time << " t_c: nu = " << st.solid_fraction
                                          << ", C = " << st.coordination << ", stress x_lo " << st.stress[0]);
  BOOST_TEST(st.converged);
  for (double x : st.stress) BOOST_TEST(x == s.sinter_stress, boost::test_tools::tolerance(s.stress_tolerance));
  // static equilibrium: sum_i x_i F_i = 0, so sum over particle pairs of f_x b_x (f on the first,
  // b = x_second - x_first) equals sum over wall contacts of x_i f_x
  const auto& x = sim.particles().position;
  double pairs = 0, walls = 0, scale = 0;
  for (const ContactRecord& c : sim.contacts()) {
    if (c.second >= 0) pairs += c.force.x * c.branch.x;
    else walls += x[static_cast<std::size_t>(c.first)].x * c.force.x;
    scale += std::fabs(c.force.x) * scales(s).d0;
  }
  BOOST_TEST_MESSAGE(std::setprecision(8) << "virial: pairs " << pairs << ", walls " << walls << " (scale " << scale << ")");
  BOOST_TEST(pairs < 0.0);  // compressive
  BOOST_TEST(std::fabs(pairs - walls) <= 1e-3 * std::fabs(pairs));
}

BOOST_AUTO_TEST_CASE(the_servo_walls_approach_at_the_smallest_radius_per_response_time) {
  // The servo's stated law (PlanarWall): touching nothing, a wall approaches at a_min/tau, tau the
  // set-up's servo_response_time in t_c; the gas starts clear of the walls, so the first steps
  // show that speed on every wall, towards the sample.
  Agglomerate s = agglomerate_preset("small");
  s.per_side = 4;
  s.servo_response_time = 300.0;
  Simulation sim = agglomerate_gas(s, 1);
  double amin = INFINITY;
  for (double a : sim.particles().radius) amin = std::min(amin, a);
  sim.step(3);
  const std::vector<WallState> walls = sim.walls();  // a copy: walls() returns by value
  const std::size_t f = walls.size() - 6;
  const double want = amin / (300.0 * scales(s).contact_time);
  for (std::size_t k = 0; k < 6; ++k) {
    const WallState& w = walls[f + k];
    BOOST_TEST(w.contacts == 0);
    BOOST_TEST(norm(w.velocity) == want, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(dot(w.velocity, w.point) < 0.0);  // inwards: the box is centred on the origin
  }
  BOOST_TEST_MESSAGE("servo walls approach at " << want * scales(s).contact_time / scales(s).d0 << " d0/t_c");
}

BOOST_AUTO_TEST_CASE(a_test_resumed_from_its_checkpoint_continues_bit_identically) {
  Agglomerate s = agglomerate_preset("small");
  s.per_side = 3;
  s.samples_per_leg = 12;
  Simulation sim = agglomerate_gas(s, 1);
  hold_stress(sim, s, s.sinter_stress, "sintered");
  hold_stress(sim, s, s.sinter_stress * s.release_ratio, "released");
  const auto tmp = std::filesystem::temp_directory_path() / "mesocontact_agglomerate_resume";
  std::filesystem::create_directories(tmp);
  sim.save((tmp / "released.bin").string());
  const ReleasedBox box = released_box(sim);
  const LoopTest t{"tension", -0.05, s.rate, 1};
  const std::vector<LoopSample> whole = run_loop(sim, s, t, box);
  Simulation b = Simulation::load((tmp / "released.bin").string());
  std::size_t n = 0;
  run_loop(b, s, t, box, [&](const Simulation&, const LoopSample&) { return ++n < 7; });
  b.save((tmp / "test.bin").string());
  Simulation c = Simulation::load((tmp / "test.bin").string());
  const std::vector<LoopSample> rest = run_loop(c, s, t, box, {}, "", 7);
  BOOST_REQUIRE_EQUAL(rest.size() + 7, whole.size());
  for (std::size_t k = 0; k < rest.size(); ++k) {
    BOOST_TEST(rest[k].force == whole[k + 7].force);
    BOOST_TEST(rest[k].displacement == whole[k + 7].displacement);
    BOOST_TEST(rest[k].time == whole[k + 7].time);
  }
  std::filesystem::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(the_run_folder_resumes_its_own_set_up_and_refuses_another) {
  Agglomerate s = agglomerate_preset("small");
  s.per_side = 3;
  s.tension = {0.05};
  s.compression.clear();
  s.cycles = 1;
  s.samples_per_leg = 10;
  const auto dir = std::filesystem::temp_directory_path() / "mesocontact_agglomerate_folder";
  std::filesystem::remove_all(dir);
  AgglomerateOptions o;
  o.output_dir = dir.string(), o.quiet = true, o.vtk = false, o.handle_signals = false;
  const AgglomerateSummary first = run(s, o);
  BOOST_REQUIRE_EQUAL(first.loops.size(), 1u);
  BOOST_TEST(first.stages.size() == 2u);
  BOOST_TEST(std::filesystem::exists(dir / "released.bin"));
  const AgglomerateSummary again = run(s, o);  // nothing left to do
  BOOST_TEST(again.loops == first.loops);
  BOOST_TEST(again.stages.size() == 2u);
  BOOST_TEST(again.stages[1].coordination == first.stages[1].coordination, boost::test_tools::tolerance(1e-5));
  Agglomerate other = s;
  other.sinter_stress = 0.01;
  BOOST_CHECK_THROW(run(other, o), std::invalid_argument);
  AgglomerateOptions only = o;
  only.only = {"compression_0.1_rate0.0003"};
  BOOST_CHECK_THROW(run(s, only), std::invalid_argument);  // not one of its tests
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(bad_set_ups_are_refused_naming_the_field) {
  Agglomerate s = agglomerate_preset("thesis");
  auto refused = [](const Agglomerate& bad, const std::string& word) {
    try {
      check(bad);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(word) != std::string::npos;
    }
    return false;
  };
  Agglomerate b = s;
  b.gas_fraction = 0.5;  // beyond random sequential insertion's reach
  BOOST_TEST(refused(b, "gas_fraction"));
  b = s, b.snapshot_displacements = {10.0};
  BOOST_TEST(refused(b, "snapshot_displacements"));
  b = s, b.tension = {0.1, -0.2};
  BOOST_TEST(refused(b, "tension[1]"));
  b = s, b.per_side = 1;
  BOOST_TEST(refused(b, "per_side"));
  b = s, b.release_ratio = 0.0;
  BOOST_TEST(refused(b, "release_ratio"));
  BOOST_CHECK_THROW(agglomerate_preset("nope"), std::invalid_argument);
  BOOST_TEST(agglomerate_tests(s).size() == 2 * 9 + 1u);  // 9 amplitudes at two rates, one monotonic test
}
