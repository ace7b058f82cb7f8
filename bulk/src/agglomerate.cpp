// The agglomerate test of appendix 3.D: presets, the sample, the stress-controlled stages, the
// loops and the run folder (agglomerate.hpp; bulk/README.md, "Agglomerate").
#include "mesocontact/bulk/agglomerate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "binary_io.hpp"
#include "run_folder.hpp"

namespace mesocontact::bulk {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr const char* kWallNames[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};

// A part or law with one parameter changed by name (where it has it): the wall laws below are
// the primaries' with other values.
template <class L>
L with(const L& law, const std::string& key, double value) {
  auto values = law.values();
  bool found = false;
  for (auto& [k, v] : values)
    if (k == key) v = value, found = true;
  if (!found) return law;
  return L::build(law.name(), values);
}

// Luding (2008) Table 2 in SI (t_u = 1 us, x_u = 1 mm, m_u = 1 mg: k_p = 5 mg/us^2 = 5e6 N/m,
// gamma = 5e-5 mg/us = 5e-5 kg/s): k1/kp = 0.5, phi_f = 0.05, kt/kp = 0.2, gamma_t/gamma = 0.2,
// mu = 1, kr/kp = ko/kp = 0.1; kc/kp, mu_r = mu_o and gamma_r/gamma = gamma_o/gamma as given.
ContactLaw luding2008_law(double kc_over_kp, double mu_r, double gamma_r_over_gamma) {
  const double kp = 5e6, gamma = 5e-5;
  ContactLaw l;
  l.normal = contact::NormalLaw::luding_law({0.5 * kp, kp, kc_over_kp * kp, 0.05, contact::Luding::Interpolation::linear},
                                            gamma);
  l.tangential = contact::CoulombSpring{0.2 * kp, 0.2 * gamma, 1.0};
  l.rolling = contact::LudingRolling{0.1 * kp, gamma_r_over_gamma * gamma, mu_r};
  l.torsion = contact::LudingTorsion{0.1 * kp, gamma_r_over_gamma * gamma, mu_r};
  return l;
}

double kp_of(const ContactLaw& l) {
  for (const auto& [k, v] : l.normal.values())
    if (k == "kp") return std::get<double>(v);
  return l.normal.loading_stiffness();
}

// Before the tests every wall is frictionless and non-adhesive: kc = 0, mu = 0, no rolling or
// torsion resistance (appendix 3.D's sintering is homogeneous and isotropic; the walls are removed
// or replaced afterwards).
ContactLaw quiet_wall_law(const ContactLaw& l) {
  ContactLaw w = l;
  w.normal = with(l.normal, "kc", 0.0);
  w.tangential = with(l.tangential, "mu", 0.0);
  w.rolling = contact::RollingPart{};
  w.torsion = contact::TorsionPart{};
  return w;
}
// The loading walls in the tests: adhesive kc_wall = loading_wall_adhesion k_p, sliding friction
// loading_wall_friction; the primaries' rolling and torsion resistance (Luding 2008 gives only the
// sliding mu of the walls).
ContactLaw loading_wall_law(const Agglomerate& s) {
  ContactLaw w = s.law;
  w.normal = with(s.law.normal, "kc", s.loading_wall_adhesion * kp_of(s.law));
  w.tangential = with(s.law.tangential, "mu", s.loading_wall_friction);
  return w;
}

std::string fmt(double x, const char* f = "%.6g") {
  char b[48];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

int axis_of(std::size_t wall) { return static_cast<int>(wall / 2); }
double component(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

// The box of the six walls: the distance of each pair [m].
std::array<double, 3> box_lengths(const std::vector<WallState>& w, std::size_t first) {
  std::array<double, 3> L{};
  for (int a = 0; a < 3; ++a)
    L[static_cast<std::size_t>(a)] = component(w[first + 2 * a + 1].point, a) - component(w[first + 2 * a].point, a);
  return L;
}
std::size_t first_plane(const Simulation& sim) {
  const auto names = sim.wall_names();
  for (std::size_t k = 0; k + 6 <= names.size(); ++k)
    if (names[k] == kWallNames[0]) return k;
  throw std::invalid_argument("bulk: the agglomerate's simulation has no planes x_lo ... z_hi (made by agglomerate_gas)");
}
std::size_t first_plane_config(const Simulation& sim) {  // the planes' index in Config::planes
  for (std::size_t k = 0; k < sim.config().planes.size(); ++k)
    if (sim.config().planes[k].name == kWallNames[0]) return k;
  throw std::invalid_argument("bulk: the agglomerate's simulation has no planes x_lo ... z_hi (made by agglomerate_gas)");
}

double coordination_of(const Simulation& sim) {
  std::size_t n = 0;
  for (const ContactRecord& c : sim.contacts())
    if (c.second >= 0 && c.overlap > 0.0) ++n;
  return 2.0 * static_cast<double>(n) / static_cast<double>(sim.particles().size());
}
}  // namespace

std::vector<std::string> agglomerate_preset_names() { return {"thesis", "luding2008", "small"}; }

Agglomerate agglomerate_preset(const std::string& name) {
  Agglomerate s;
  s.name = name;
  if (name == "thesis" || name == "small") {
    s.law = luding2008_law(0.2, 0.2, 0.1);
    s.why =
        "Appendix 3.D: N = 12^3 primaries of d0 = 10 um (Luding 2008's sample), contacts of Luding 2008's Table 2 "
        "but for kc/kp = 0.2, mu_r = mu_o = 0.2, gamma_r/gamma = gamma_o/gamma = 0.1 (the thesis's changes), in every "
        "stage; sintered at p_s d0/kp = 0.02 and released to p_r/p_s = 1e-3 on all walls; then unconfined tension "
        "and compression cycles 0 -> D0 -> 0, four times per amplitude, between walls of kc/kp = 20 and mu = 10 (Luding "
        "2008), at a largest wall speed of 3e-4 d0/t_c (the background drag N gamma_b v/2 stays below 1% of kp d0) "
        "and 4 times slower; the amplitudes are read from the thesis's text (its figures' insets are not in the "
        "available text): tension 0.025-0.2, compression 0.025-0.3; a monotonic tension test to |D| = 9 for fig. "
        "3.19's snapshots. Radii: a Gaussian of sigma_a/a0 = 0.05 truncated at 2 sigma ('some variation'). Time step "
        "t_c/50.";
    if (name == "small") {
      s.per_side = 6;
      s.tension = {0.05, 0.2};
      s.compression = {0.05, 0.2};
      s.cycles = 2;
      s.monotonic = 0.0;
      s.snapshot_displacements.clear();
      s.slow_factor = 1.0;
      s.samples_per_leg = 40;
      s.why = "The thesis preset on 6^3 = 216 primaries, two amplitudes each way, two cycles, no rate check and no "
              "monotonic test: the notebook's and the test suite's agglomerate (a few minutes on one core). " + s.why;
    }
  } else if (name == "luding2008") {
    s.law = luding2008_law(0.5, 0.1, 0.05);
    s.tension.clear(), s.compression.clear();
    s.monotonic = 0.0;
    s.snapshot_displacements.clear();
    s.why = "Luding 2008's Table 2 contacts (kc/kp = 0.5, mu_r = mu_o = 0.1, gamma_r/gamma = 0.05) on the thesis's "
            "sample: sintering and release only, for the cross-check of Luding 2008's nu = 0.675, C = 7.16 after "
            "sintering and C = 6.2 after release.";
  } else {
    std::string all;
    for (const auto& n : agglomerate_preset_names()) all += (all.empty() ? "" : ", ") + n;
    throw std::invalid_argument("bulk: unknown agglomerate preset \"" + name + "\" (one of " + all + ")");
  }
  return s;
}

const std::vector<AgglomerateField>& agglomerate_fields() {
  using S = Agglomerate;
  using contact::interval, contact::positive, contact::non_negative;
  static const std::vector<AgglomerateField> fields{
      {"name", "", "the set-up's name (the preset's by default)", &S::name},
      {"why", "", "the reasons for the set-up's numbers, printed with the run", &S::why},
      {"per_side", "", "n: N = n^3 primaries", &S::per_side, interval(2.0, 60.0, true, true)},
      {"mean_radius", "m", "a0, the primaries' mean radius (d0 = 2 a0)", &S::mean_radius, positive},
      {"radius_spread", "", "sigma_a/a0 of the Gaussian radii, truncated at 2 sigma", &S::radius_spread,
       interval(0.0, 0.2, true, true)},
      {"density", "kg/m^3", "of the primaries", &S::density, positive},
      {"gas_fraction", "", "the solid fraction of the initial gas (random sequential insertion)", &S::gas_fraction,
       interval(0.0, 0.35, false, true)},
      {"sinter_stress", "k_p/d0", "p_s d0/k_p, every wall's stress while sintering", &S::sinter_stress,
       interval(1e-6, 0.2, false, true)},
      {"release_ratio", "", "p_r/p_s, every wall's stress after the release", &S::release_ratio,
       interval(0.0, 1.0, false, true)},
      {"time_step", "s", "dt (0: t_c/50)", &S::time_step, non_negative},
      {"rate", "d0/t_c", "the loading walls' largest relative speed dL/dt", &S::rate, interval(1e-7, 0.05, false, true)},
      {"slow_factor", "", "every cyclic test again at rate/slow_factor (1: no rate check)", &S::slow_factor,
       interval(1.0, 100.0, true, true)},
      {"tension", "", "|D0| of the tension tests", &S::tension, interval(0.0, 20.0, false, true)},
      {"compression", "", "D0 of the compression tests", &S::compression, interval(0.0, 2.0, false, true)},
      {"cycles", "", "0 -> D0 -> 0 this many times per amplitude", &S::cycles, interval(1.0, 100.0, true, true)},
      {"monotonic", "", "|D| of the monotonic tension test (0: none)", &S::monotonic, interval(0.0, 50.0, true, true)},
      {"snapshot_displacements", "", "|D| of the monotonic test's VTK files (fig. 3.19)", &S::snapshot_displacements,
       interval(0.0, 50.0, false, true)},
      {"loading_wall_adhesion", "k_p", "kc of the loading walls' contacts in the tests / k_p", &S::loading_wall_adhesion,
       non_negative},
      {"loading_wall_friction", "", "mu of the loading walls' contacts in the tests", &S::loading_wall_friction,
       non_negative},
      {"background_damping", "gamma", "gamma_b/gamma (Luding 2008, eq. 22)", &S::background_damping, non_negative},
      {"background_rotational_damping", "gamma", "gamma_br/gamma (Luding 2008, eq. 23)",
       &S::background_rotational_damping, non_negative},
      {"stress_tolerance", "", "a stress-controlled stage ends with every wall's stress this close to its target",
       &S::stress_tolerance, interval(1e-6, 0.5, false, true)},
      {"kinetic_tolerance", "k_p d0^2", "... and the kinetic energy per primary below this", &S::kinetic_tolerance,
       positive},
      {"hold_time", "t_c", "... both for this long", &S::hold_time, interval(1.0, 1e5, true, true)},
      {"max_stage_time", "t_c", "a stage that has not settled by then ends unconverged (stages.csv says so)",
       &S::max_stage_time, interval(10.0, 1e7, true, true)},
      {"servo_response_time", "t_c",
       "the servo walls' response time tau (gain 1/(k N tau), speed at most a_min/tau); 0: 20 of the engine's "
       "shortest contact times", &S::servo_response_time, interval(0.0, 1e5, true, true)},
      {"samples_per_leg", "", "rows of a loop's CSV per leg (a monotonic test: per 0.2 of |D|)", &S::samples_per_leg,
       interval(2.0, 100000.0, true, true)},
      {"seed", "", "of the sample's random numbers", &S::seed, interval(0.0, 18446744073709551615.0, true, true)},
  };
  return fields;
}

AgglomerateScales scales(const Agglomerate& s) {
  AgglomerateScales o;
  o.d0 = 2.0 * s.mean_radius;
  o.kp = kp_of(s.law);
  const double m0 = 4.0 / 3.0 * kPi * std::pow(s.mean_radius, 3) * s.density;
  o.contact_time = kPi * std::sqrt(0.5 * m0 / o.kp);
  o.time_step = s.time_step > 0.0 ? s.time_step : o.contact_time / 50.0;
  return o;
}

void check(const Agglomerate& s) {
  check_fields(agglomerate_fields(), s);
  s.law.normal.validate();
  if (!(kp_of(s.law) > 0.0 && std::isfinite(kp_of(s.law))))
    throw std::invalid_argument("bulk: the agglomerate's normal law needs a finite stiffness k_p (the scale of its "
                                "forces and stresses), got " + s.law.normal.describe());
  if (!s.law.normal.piecewise_linear())
    throw std::invalid_argument("bulk: the agglomerate test is built on a piecewise-linear adhesive law (Luding's, or "
                                "a spring); " + s.law.normal.describe() + " has no constant k_p");
  std::vector<double> d = s.snapshot_displacements;
  for (double x : d)
    if (x > s.monotonic)
      throw std::invalid_argument("bulk: snapshot_displacements " + fmt(x) + " lies beyond the monotonic test's |D| = " +
                                  fmt(s.monotonic));
  (void)quiet_wall_law(s.law), (void)loading_wall_law(s);  // their values are valid (the parts' own rules)
}

std::string to_json(const Agglomerate& s) {
  using detail::field_json;
  std::string text, rest;
  for (const AgglomerateField& f : agglomerate_fields())
    (f.type() == FieldType::text ? text : rest) += std::string("  \"") + f.name + "\": " + field_json(f, s) + ",\n";
  rest.erase(rest.size() - 2, 1);  // no comma after the last field
  return "{\n" + text + "  \"law\": " + detail::law_json(s.law) + ",\n" + rest + "}\n";
}

Simulation agglomerate_gas(const Agglomerate& s, int threads) {
  check(s);
  const AgglomerateScales sc = scales(s);
  const int n = s.per_side;
  const std::size_t N = static_cast<std::size_t>(n) * n * n;
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> radii(N);
  double volume = 0.0, amax = 0.0;
  for (double& a : radii) {
    double z = gauss(rng);
    while (std::fabs(z) > 2.0) z = gauss(rng);  // truncated at 2 sigma
    a = s.mean_radius * (1.0 + s.radius_spread * z);
    volume += 4.0 / 3.0 * kPi * a * a * a, amax = std::max(amax, a);
  }
  // random sequential insertion of the centres into a cube of the gas's solid fraction (the walls
  // a largest radius and a gap beyond it), no two primaries closer than a gap of 0.02 d0: a
  // disordered start (a lattice start, even jittered, sinters into a compressed simple-cubic
  // crystal when the contacts have friction)
  const double side = std::cbrt(volume / s.gas_fraction), gap = 0.02 * sc.d0;
  const double cell = 2.0 * amax + gap;
  const int cells = std::max(1, static_cast<int>(side / cell));
  const double h = side / cells;
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(cells) * cells * cells);
  auto cell_of = [&](double x) { return std::clamp(static_cast<int>((x + 0.5 * side) / h), 0, cells - 1); };
  std::uniform_real_distribution<double> inside(0.0, 1.0);
  Particles p;
  const double v0 = 1e-4 * sc.d0 / sc.contact_time;  // small random velocities
  for (std::size_t i = 0; i < N; ++i) {
    const double a = radii[i];
    for (long attempt = 0;; ++attempt) {
      if (attempt > 100000)
        throw std::runtime_error("bulk: agglomerate_gas: no room for primary " + std::to_string(i) + " at gas_fraction " +
                                 fmt(s.gas_fraction) + " after 1e5 attempts: lower gas_fraction");
      const double span = side;
      const Vec3 x{-0.5 * span + span * inside(rng), -0.5 * span + span * inside(rng), -0.5 * span + span * inside(rng)};
      const int cx = cell_of(x.x), cy = cell_of(x.y), cz = cell_of(x.z);
      bool free = true;
      for (int dx = -1; dx <= 1 && free; ++dx)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dz = -1; dz <= 1 && free; ++dz) {
            const int gx = cx + dx, gy = cy + dy, gz = cz + dz;
            if (gx < 0 || gy < 0 || gz < 0 || gx >= cells || gy >= cells || gz >= cells) continue;
            for (std::size_t j : grid[(static_cast<std::size_t>(gx) * cells + gy) * cells + gz]) {
              const Vec3 r = p.position[j] - x;
              const double reach = a + p.radius[j] + gap;
              if (dot(r, r) < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      grid[(static_cast<std::size_t>(cx) * cells + cy) * cells + cz].push_back(p.size());
      p.add(x, a, s.density, Kind::mobile, {v0 * unit(rng), v0 * unit(rng), v0 * unit(rng)});
      break;
    }
  }
  Config c;
  c.law = s.law;
  c.geometry.kind = Geometry::Kind::open;
  c.gravity = {0, 0, 0};  // m g/(k_p d0) ~ 1e-13 for 10-um primaries
  c.time_step = sc.time_step;
  c.threads = threads;
  c.skin = 0.1 * sc.d0;
  const double gamma = s.law.normal.viscosity();
  c.background_damping = s.background_damping * gamma;
  c.background_rotational_damping = s.background_rotational_damping * gamma;
  const double half = 0.5 * side + amax + gap;
  const ContactLaw quiet = quiet_wall_law(s.law);
  for (std::size_t w = 0; w < 6; ++w) {
    PlanarWall pl;
    pl.name = kWallNames[w];
    const double sign = w % 2 == 0 ? 1.0 : -1.0;  // x_lo's normal is +x (towards the primaries)
    const int a = axis_of(w);
    pl.normal = {a == 0 ? sign : 0.0, a == 1 ? sign : 0.0, a == 2 ? sign : 0.0};
    pl.point = -half * pl.normal;
    pl.motion = PlanarWall::Motion::servo;
    pl.response_time = s.servo_response_time * sc.contact_time;
    pl.target_force = s.sinter_stress * sc.kp / sc.d0 * (2 * half) * (2 * half);
    pl.law = quiet;
    c.planes.push_back(pl);
  }
  return Simulation(c, p);
}

namespace {
// The face of wall k (x_lo ... z_hi) in the box of lengths L [m^2].
double face_area(const std::array<double, 3>& L, std::size_t k) {
  const int a = axis_of(k);
  return L[static_cast<std::size_t>((a + 1) % 3)] * L[static_cast<std::size_t>((a + 2) % 3)];
}
// Wall k's normal stress [k_p/d0].
double wall_stress(const std::vector<WallState>& w, std::size_t first, const std::array<double, 3>& L, std::size_t k,
                   const AgglomerateScales& sc) {
  return w[first + k].normal_force / face_area(L, k) * sc.d0 / sc.kp;
}
double kinetic_per_particle(const Simulation& sim, const AgglomerateScales& sc) {
  return sim.energies().kinetic / static_cast<double>(sim.particles().size()) / (sc.kp * sc.d0 * sc.d0);
}
}  // namespace

StageState measure_stage(const Simulation& sim, const Agglomerate& s, const std::string& stage) {
  const AgglomerateScales sc = scales(s);
  const auto w = sim.walls();
  const std::size_t f = first_plane(sim);
  StageState st;
  st.stage = stage;
  st.time = sim.time();
  const std::array<double, 3> L = box_lengths(w, f);
  double volume = 0.0;
  for (double a : sim.particles().radius) volume += 4.0 / 3.0 * kPi * a * a * a;
  st.solid_fraction = volume / (L[0] * L[1] * L[2]);
  st.coordination = coordination_of(sim);
  for (int a = 0; a < 3; ++a) st.length[static_cast<std::size_t>(a)] = L[static_cast<std::size_t>(a)] / sc.d0;
  for (std::size_t k = 0; k < 6; ++k) st.stress[k] = wall_stress(w, f, L, k, sc);
  st.kinetic_per_particle = kinetic_per_particle(sim, sc);
  return st;
}

StageState hold_stress(Simulation& sim, const Agglomerate& s, double stress, const std::string& stage,
                       const std::atomic<bool>* stop) {
  const AgglomerateScales sc = scales(s);
  const std::size_t f = first_plane(sim), fc = first_plane_config(sim);
  const long chunk = std::max(1L, std::lround(sc.contact_time / sim.config().time_step));  // one t_c
  const double t0 = sim.time();
  double held = 0.0;  // [t_c] the criteria have held
  std::vector<WallState> w = sim.walls();
  for (;;) {
    // each wall's target: the stress times its face's present area
    std::array<double, 3> L = box_lengths(w, f);
    for (std::size_t k = 0; k < 6; ++k) {
      PlanarWall pl = sim.config().planes[fc + k];
      pl.motion = PlanarWall::Motion::servo;
      const int a = axis_of(k);  // (the product in this order: the targets' bits as before)
      pl.target_force = stress * sc.kp / sc.d0 * L[static_cast<std::size_t>((a + 1) % 3)] * L[static_cast<std::size_t>((a + 2) % 3)];
      sim.set_plane(fc + k, pl);
    }
    sim.step(chunk);
    // the criteria only (the stage's whole state, contacts included, once it ends)
    w = sim.walls();
    L = box_lengths(w, f);
    bool ok = kinetic_per_particle(sim, sc) < s.kinetic_tolerance;
    for (std::size_t k = 0; k < 6; ++k) ok = ok && std::fabs(wall_stress(w, f, L, k, sc) / stress - 1.0) < s.stress_tolerance;
    held = ok ? held + 1.0 : 0.0;
    const double stage_time = (sim.time() - t0) / sc.contact_time;
    if (held >= s.hold_time || stage_time >= s.max_stage_time || (stop && stop->load())) {
      StageState st = measure_stage(sim, s, stage);
      st.stage_time = stage_time;
      st.converged = held >= s.hold_time;
      return st;
    }
  }
}

std::string LoopTest::file_name() const {
  char b[96];
  std::snprintf(b, sizeof b, "%s_%g_rate%g", kind.c_str(), std::fabs(amplitude), rate);
  return b;
}

std::vector<LoopTest> agglomerate_tests(const Agglomerate& s) {
  std::vector<LoopTest> out;
  auto cyclic = [&](double r) {
    for (double a : s.tension) out.push_back({"tension", -a, r, s.cycles});
    for (double a : s.compression) out.push_back({"compression", a, r, s.cycles});
  };
  cyclic(s.rate);
  if (s.monotonic > 0.0) out.push_back({"monotonic", -s.monotonic, s.rate, 1});
  if (s.slow_factor > 1.0) cyclic(s.rate / s.slow_factor);  // the rate check, last: 4 times the cost
  return out;
}

namespace {
// The schedule of a test: its legs, each of `rows` rows of `row_steps` steps (chunks of
// `chunk` steps), along D(t) = Da + (Db - Da)(1 - cos(pi t/T))/2 with T = rows row_steps dt
// (at least pi |Db - Da| t_c/(2 rate): the largest speed is the rate).
struct Leg {
  double from = 0, to = 0;
  int cycle = 0, index = 0;
  long rows = 0, row_steps = 0, chunk = 0;
};
std::vector<Leg> legs_of(const Agglomerate& s, const LoopTest& t) {
  const AgglomerateScales sc = scales(s);
  std::vector<Leg> out;
  const double span = std::fabs(t.amplitude);
  const long rows = t.kind == "monotonic" ? s.samples_per_leg * std::max(1L, std::lround(std::ceil(span / 0.2)))
                                          : s.samples_per_leg;
  const double T = kPi * span * sc.contact_time / (2.0 * t.rate);
  long row_steps = std::max(1L, static_cast<long>(std::ceil(T / (rows * sc.time_step))));
  const long chunk = std::min(10L, row_steps);
  row_steps = (row_steps + chunk - 1) / chunk * chunk;
  for (int c = 1; c <= t.cycles; ++c) {
    out.push_back({0.0, t.amplitude, c, 1, rows, row_steps, chunk});
    if (t.kind != "monotonic") out.push_back({t.amplitude, 0.0, c, 2, rows, row_steps, chunk});
  }
  return out;
}
double path(const Leg& l, double fraction) {  // D at a fraction of the leg's time
  return l.from + (l.to - l.from) * 0.5 * (1.0 - std::cos(kPi * fraction));
}
}  // namespace

ReleasedBox released_box(const Simulation& sim) {
  const auto w = sim.walls();
  const std::size_t f = first_plane(sim);
  const std::array<double, 3> L = box_lengths(w, f);
  return {w[f].point.x, w[f + 1].point.x, L[1], L[2]};
}

std::vector<LoopSample> run_loop(Simulation& sim, const Agglomerate& s, const LoopTest& t, const ReleasedBox& box,
                                 const std::function<bool(const Simulation&, const LoopSample&)>& on_sample,
                                 const std::string& vtk_prefix, std::size_t done) {
  const AgglomerateScales sc = scales(s);
  const std::size_t f = first_plane(sim), fc = first_plane_config(sim);
  const double dt = sim.config().time_step;
  if (!(box.x_hi > box.x_lo && box.length_y > 0.0 && box.length_z > 0.0))
    throw std::invalid_argument("bulk: run_loop: the released box must have x_hi > x_lo and positive lateral lengths");
  if (done == 0) {
    // unconfined: the four lateral walls withdrawn by a box length; the loading walls adhesive
    const std::array<double, 3> L = box_lengths(sim.walls(), f);
    for (std::size_t k = 2; k < 6; ++k) {
      PlanarWall pl = sim.config().planes[fc + k];
      pl.motion = PlanarWall::Motion::fixed;
      pl.velocity = {};
      pl.point = pl.point - L[static_cast<std::size_t>(axis_of(k))] * pl.normal;
      sim.set_plane(fc + k, pl);
    }
    const ContactLaw loading = loading_wall_law(s);
    for (std::size_t k = 0; k < 2; ++k) {
      PlanarWall pl = sim.config().planes[fc + k];
      pl.motion = PlanarWall::Motion::velocity;
      pl.velocity = {};
      pl.law = loading;
      sim.set_plane(fc + k, pl);
    }
  }
  const double area = box.length_y * box.length_z;  // the released cross-section
  const std::vector<Leg> legs = legs_of(s, t);
  std::vector<double> shots = vtk_prefix.empty() ? std::vector<double>{} : s.snapshot_displacements;
  std::sort(shots.begin(), shots.end());
  std::size_t next_shot = 0;
  if (!vtk_prefix.empty()) {
    // D where the test stands (the schedule's), to skip the snapshots written before a checkpoint
    double D_now = 0.0;
    std::size_t r = 0;
    for (const Leg& l : legs) {
      const std::size_t n = static_cast<std::size_t>(l.rows);
      if (r + n <= done) D_now = l.to, r += n;
      else {
        if (r < done) D_now = path(l, static_cast<double>(done - r) / static_cast<double>(n));
        break;
      }
    }
    while (next_shot < shots.size() && shots[next_shot] <= std::fabs(D_now)) ++next_shot;
    if (done == 0) sim.write_vtu(vtk_prefix + "_D0.vtu");
  }
  std::vector<LoopSample> rows;
  std::size_t row_index = 0;
  double test_time = 0.0;
  for (const Leg& l : legs) {
    const double T = static_cast<double>(l.rows * l.row_steps) * dt;
    for (long r = 0; r < l.rows; ++r, ++row_index) {
      test_time += static_cast<double>(l.row_steps) * dt;
      if (row_index < done) continue;
      double F = 0.0, D = 0.0;
      const long chunks = l.row_steps / l.chunk;
      for (long c = 0; c < chunks; ++c) {
        // each chunk: the walls at the path's D at its start, moving at the speed that brings
        // them to its D at its end (each wall half of the change of L)
        const long k0 = r * l.row_steps + c * l.chunk, k1 = k0 + l.chunk;
        const double Da = path(l, static_cast<double>(k0) * dt / T), Db = path(l, static_cast<double>(k1) * dt / T);
        const double u = 0.5 * (Db - Da) * sc.d0 / (static_cast<double>(l.chunk) * dt);  // inwards
        PlanarWall lo = sim.config().planes[fc], hi = sim.config().planes[fc + 1];
        lo.point.x = box.x_lo + 0.5 * Da * sc.d0, lo.velocity = {u, 0, 0};
        hi.point.x = box.x_hi - 0.5 * Da * sc.d0, hi.velocity = {-u, 0, 0};
        sim.set_plane(fc, lo), sim.set_plane(fc + 1, hi);
        sim.step(l.chunk);
        const auto ws = sim.walls();
        F += 0.5 * (ws[f].normal_force + ws[f + 1].normal_force) / static_cast<double>(chunks);
        D += Db / static_cast<double>(chunks);
        if (next_shot < shots.size() && std::fabs(Db) >= shots[next_shot]) {
          sim.write_vtu(vtk_prefix + "_D" + fmt(shots[next_shot], "%g") + ".vtu");
          ++next_shot;
        }
      }
      const auto ws = sim.walls();
      LoopSample row;
      row.cycle = l.cycle, row.leg = l.index, row.time = test_time, row.displacement = D;
      row.force = F / (sc.kp * sc.d0);
      row.stress = F / area * sc.d0 / sc.kp;
      row.contacts = ws[f].contacts + ws[f + 1].contacts;
      row.coordination = coordination_of(sim);
      rows.push_back(row);
      if (on_sample && !on_sample(sim, row)) return rows;
    }
  }
  return rows;
}

// ---- the run folder ----
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

std::string stages_header() {
  return "stage,time_s,stage_time_tc,converged,solid_fraction,coordination,Lx_d0,Ly_d0,Lz_d0,stress_x_lo,stress_x_hi,"
         "stress_y_lo,stress_y_hi,stress_z_lo,stress_z_hi,kinetic_per_particle\n";
}
std::string stage_row(const StageState& st) {
  std::ostringstream r;  // (a chain of std::string + trips GCC 12's -Wrestrict under -Werror)
  r << st.stage << ',' << fmt(st.time, "%.9g") << ',' << fmt(st.stage_time, "%.6g") << ',' << (st.converged ? 1 : 0) << ','
    << fmt(st.solid_fraction, "%.6f") << ',' << fmt(st.coordination, "%.5f");
  for (double L : st.length) r << ',' << fmt(L, "%.6f");
  for (double x : st.stress) r << ',' << fmt(x, "%.6e");
  r << ',' << fmt(st.kinetic_per_particle, "%.3e") << '\n';
  return r.str();
}
StageState parse_stage(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  if (f.size() != 16) throw std::runtime_error("bulk: stages.csv: a row has " + std::to_string(f.size()) + " fields, not 16");
  StageState st;
  st.stage = f[0], st.time = std::stod(f[1]), st.stage_time = std::stod(f[2]), st.converged = f[3] == "1";
  st.solid_fraction = std::stod(f[4]), st.coordination = std::stod(f[5]);
  for (std::size_t k = 0; k < 3; ++k) st.length[k] = std::stod(f[6 + k]);
  for (std::size_t k = 0; k < 6; ++k) st.stress[k] = std::stod(f[9 + k]);
  st.kinetic_per_particle = std::stod(f[15]);
  return st;
}

std::string loop_header(const Agglomerate& s, const LoopTest& t, const ReleasedBox& box) {
  const AgglomerateScales sc = scales(s);
  std::string name = s.name;
  std::replace(name.begin(), name.end(), '\n', ' ');
  std::ostringstream o;  // key=value lines that a reader parses (mesocontact.agglomerate.read_loop)
  o << "# agglomerate test of set-up '" << name << "'\n# test: name=" << t.file_name() << " kind=" << t.kind
    << " amplitude=" << fmt(t.amplitude, "%.17g") << " cycles=" << t.cycles << " rate=" << fmt(t.rate, "%.17g")
    << "\n# scales: L0=" << fmt(box.x_hi - box.x_lo, "%.17g") << " A0=" << fmt(box.length_y * box.length_z, "%.17g")
    << " d0=" << fmt(sc.d0, "%.17g") << " kp=" << fmt(sc.kp, "%.17g") << " t_c=" << fmt(sc.contact_time, "%.17g")
    << " dt=" << fmt(sc.time_step, "%.17g") << "  (m, m^2, m, N/m, s, s)\n"
    << "# D = (L0 - L)/d0 (> 0 compression); F = mean loading-wall normal force/(k_p d0); sigma_xx = that force/A0 "
       "in k_p/d0; time_s since the test began; wall_contacts on the two loading walls; coordination 2 n_c/N\n"
       "cycle,leg,time_s,D,F,sigma_xx,wall_contacts,coordination\n";
  return o.str();
}
std::string loop_row(const LoopSample& r) {
  std::ostringstream o;
  o << r.cycle << ',' << r.leg << ',' << fmt(r.time, "%.9g") << ',' << fmt(r.displacement, "%.7g") << ','
    << fmt(r.force, "%.7e") << ',' << fmt(r.stress, "%.7e") << ',' << r.contacts << ',' << fmt(r.coordination, "%.5f") << '\n';
  return o.str();
}
std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}
// The data rows of a loop CSV (not its comments and header).
std::vector<std::string> data_lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l[0] != '#' && l.rfind("cycle,", 0) != 0) out.push_back(l + "\n");
  return out;
}
}  // namespace

AgglomerateSummary run(const Agglomerate& s, const AgglomerateOptions& o) {
  namespace fs = std::filesystem;
  check(s);
  if (o.threads < 0) throw std::invalid_argument("bulk: threads must be >= 0 (0: all cores), got " + std::to_string(o.threads));
  if (!(o.checkpoint_interval > 0.0))
    throw std::invalid_argument("bulk: checkpoint_interval must be > 0 [s of wall-clock time]");
  const std::vector<LoopTest> tests = agglomerate_tests(s);
  for (const std::string& name : o.only)
    if (std::none_of(tests.begin(), tests.end(), [&](const LoopTest& t) { return t.file_name() == name; })) {
      std::string all;
      for (const LoopTest& t : tests) all += (all.empty() ? "" : ", ") + t.file_name();
      throw std::invalid_argument("bulk: no test \"" + name + "\" in this set-up (its tests: " + all + ")");
    }
  const fs::path dir(o.output_dir);
  const std::string setup_json = to_json(s);
  // the same set-up's folder resumes; another's is refused unless overwrite (which clears it)
  detail::prepare_run_folder(o.output_dir, fs::exists(dir / "setup.json") && !o.overwrite, o.overwrite, setup_json);
  fs::create_directories(dir / "loops");
  if (o.vtk) fs::create_directories(dir / "vtk");
  detail::write_file_atomically((dir / "setup.json").string(), setup_json);
  detail::RunLog log((dir / "run.log").string(), !o.quiet);
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  using Handler = void (*)(int);
  Handler old_int = nullptr, old_term = nullptr;
  g_stop.store(false);
  if (o.handle_signals) old_int = std::signal(SIGINT, on_stop_signal), old_term = std::signal(SIGTERM, on_stop_signal);
  struct Restore {
    bool on;
    Handler a, b;
    ~Restore() {
      if (on) std::signal(SIGINT, a), std::signal(SIGTERM, b);
    }
  } restore{o.handle_signals, old_int, old_term};

  AgglomerateSummary out;
  const AgglomerateScales sc = scales(s);
  const fs::path released = dir / "released.bin", stages = dir / "stages.csv";
  if (!fs::exists(released)) {
    log.line("agglomerate '" + s.name + "': " + std::to_string(s.per_side * s.per_side * s.per_side) + " primaries, d0 = " +
             fmt(sc.d0) + " m, k_p = " + fmt(sc.kp) + " N/m, t_c = " + fmt(sc.contact_time) + " s, dt = " + fmt(sc.time_step) + " s");
    log.note("why: " + s.why);
    Simulation sim = agglomerate_gas(s, o.threads);
    std::string table = stages_header();
    for (const auto& [stage, stress] : {std::pair{std::string("sintered"), s.sinter_stress},
                                        {std::string("released"), s.sinter_stress * s.release_ratio}}) {
      const StageState st = hold_stress(sim, s, stress, stage, &g_stop);
      if (g_stop.load()) {
        log.line("interrupted while " + stage.substr(0, stage.size() - 1) + "ing; the stage starts again when resumed");
        out.interrupted = true;
        for (const LoopTest& t : tests) out.pending.push_back(t.file_name());
        out.wall_seconds = seconds();
        return out;
      }
      log.line(stage + " after " + fmt(st.stage_time, "%.0f") + " t_c" + (st.converged ? "" : " (NOT converged: max_stage_time)") +
               ": nu = " + fmt(st.solid_fraction, "%.4f") + ", C = " + fmt(st.coordination, "%.3f") + ", box " +
               fmt(st.length[0], "%.3f") + " x " + fmt(st.length[1], "%.3f") + " x " + fmt(st.length[2], "%.3f") + " d0");
      table += stage_row(st);
      out.stages.push_back(st);
      sim.save((dir / (stage + ".bin")).string());
      if (o.vtk) sim.write_vtu((dir / "vtk" / (stage + ".vtu")).string());
    }
    detail::write_file_atomically(stages.string(), table);
  } else {
    const std::vector<std::string> lines = data_lines(read_text(stages));
    for (const std::string& l : lines)
      if (l.rfind("stage,", 0) != 0) out.stages.push_back(parse_stage(l.substr(0, l.size() - 1)));
    log.line("resuming: the released state from " + released.string());
  }
  ReleasedBox box;
  {
    const Simulation r = Simulation::load(released.string(), o.threads);
    box = released_box(r);
  }
  auto last_checkpoint = std::chrono::steady_clock::now();
  for (const LoopTest& t : tests) {
    const std::string name = t.file_name();
    const fs::path csv = dir / "loops" / (name + ".csv");
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), name) == o.only.end()) {
      if (!fs::exists(csv)) out.pending.push_back(name);
      continue;
    }
    if (fs::exists(csv)) {
      out.loops.push_back(csv.string());
      continue;
    }
    if (g_stop.load()) {
      out.pending.push_back(name);
      continue;
    }
    const std::string header = loop_header(s, t, box);
    std::vector<std::string> rows;
    const fs::path ckpt = dir / "test.bin", partial = dir / "test.csv";
    std::optional<Simulation> sim;
    if (fs::exists(ckpt) && fs::exists(partial) && read_text(partial).rfind(header, 0) == 0) {
      rows = data_lines(read_text(partial));
      sim.emplace(Simulation::load(ckpt.string(), o.threads));
      log.line(name + ": resuming after " + std::to_string(rows.size()) + " rows");
    } else {
      sim.emplace(Simulation::load(released.string(), o.threads));
      log.line(name + ": " + t.kind + ", D0 = " + fmt(t.amplitude) + ", " + std::to_string(t.cycles) + " cycle(s), rate " +
               fmt(t.rate) + " d0/t_c");
    }
    bool stopped = false;
    auto on_sample = [&](const Simulation& now, const LoopSample& r) {
      rows.push_back(loop_row(r));
      const bool due = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
                       o.checkpoint_interval;
      if (g_stop.load() || due) {
        now.save(ckpt.string());
        std::string text = header;
        for (const std::string& l : rows) text += l;
        detail::write_file_atomically(partial.string(), text);
        last_checkpoint = std::chrono::steady_clock::now();
      }
      if (g_stop.load()) stopped = true;
      return !stopped;
    };
    const std::string vtk = (o.vtk && t.kind == "monotonic") ? (dir / "vtk" / name).string() : std::string();
    const std::size_t done = rows.size();
    run_loop(*sim, s, t, box, on_sample, vtk, done);
    if (stopped) {
      log.line(name + ": interrupted after " + std::to_string(rows.size()) + " rows; checkpoint " + ckpt.string());
      out.interrupted = true;
      out.pending.push_back(name);
      continue;
    }
    std::string text = header;
    for (const std::string& l : rows) text += l;
    detail::write_file_atomically(csv.string(), text);
    fs::remove(ckpt), fs::remove(partial);
    out.loops.push_back(csv.string());
    log.line(name + ": done (" + std::to_string(rows.size()) + " rows, " + fmt(seconds(), "%.0f") + " s so far)");
  }
  out.wall_seconds = seconds();
  log.line(out.interrupted ? "interrupted: run again to resume" : "done in " + fmt(out.wall_seconds, "%.0f") + " s");
  return out;
}

}  // namespace mesocontact::bulk
