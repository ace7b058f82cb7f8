// Split-bottom ring shear: presets, filling and the run driver.
#include "mesocontact/bulk/ring_shear.hpp"

#include "mesocontact/bulk/coarse_graining.hpp"
#include "run_folder.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>
#include <unistd.h>  // isatty: a progress bar on a terminal, lines into files

namespace mesocontact::bulk {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The thesis's non-cohesive contacts (sec. 4.2.1, 6.2.1): kn, gamma_n, kt = 2/7 kn, gamma_t = gamma_n/4, mu_p.
ContactLaw thesis_law(double kn) {
  ContactLaw l;
  l.normal = contact::NormalLaw::spring_dashpot_law(kn, 0.002);
  l.tangential = contact::CoulombSpring{2.0 / 7.0 * kn, 0.002 / 4.0, 0.01};
  return l;
}
}  // namespace

std::vector<std::string> preset_names() { return {"ci", "demo", "thesis", "quarter"}; }

const std::vector<SetupField>& setup_fields() {
  using contact::interval, contact::positive, contact::non_negative, contact::finite;
  using S = RingShear;
  const auto geometry = [](double Geometry::*m) { return std::pair{&S::geometry, m}; };
  static const std::vector<SetupField> fields{
      {"name", "", "the set-up's name (the preset's by default)", &S::name},
      {"why", "", "the reasons for the set-up's numbers, printed with the run", &S::why},
      {"mean_radius", "m", "a; radii uniform in [a/sqrt 2, sqrt 2 a]", &S::mean_radius, positive},
      {"density", "kg/m^3", "particle density", &S::density, positive},
      {"fill_height", "m", "H, the settled height aimed at", &S::fill_height, positive},
      {"solid_fraction", "", "of the settled packing; sets the particle count for H", &S::solid_fraction,
       interval(0.1, 0.74)},
      {"glued_coverage", "", "area fraction of the walls covered by glued particles", &S::glued_coverage,
       interval(0.0, 0.9, true, false)},
      {"time_step", "s", "dt (the engine refuses one above t_c/10 of the shortest contact)", &S::time_step, positive},
      {"settle_time", "s", "settling under gravity before the rotation starts", &S::settle_time, non_negative},
      {"settle_overlap", "", "while settling, no mobile particle moves faster than the speed whose head-on impact on a "
       "wall compresses the largest one by this fraction of its radius (0: no limit)", &S::settle_overlap,
       interval(0.0, 1.0, true, false)},
      {"run_time", "s", "shearing", &S::run_time, non_negative},
      {"output_interval", "s", "between snapshots (and VTK files, time-series rows)", &S::output_interval, positive},
      {"checkpoint_interval", "s", "of wall-clock time between checkpoints", &S::checkpoint_interval, positive},
      {"gravity", "m/s^2", "g, downwards", &S::gravity, non_negative},
      {"seed", "", "of the filling's random numbers", &S::seed, interval(0.0, 18446744073709551615.0, true, true)},
      {"max_impact_speed", "m/s", "the fastest impact expected, for a Hertz law's time-step check (0: none)",
       &S::max_impact_speed, non_negative},
      {"geometry.inner_radius", "m", "R_i", geometry(&Geometry::inner_radius), positive},
      {"geometry.outer_radius", "m", "R_o, > R_i", geometry(&Geometry::outer_radius), positive},
      {"geometry.split_radius", "m", "R_s, where the bottom is split, R_i < R_s < R_o", geometry(&Geometry::split_radius),
       positive},
      {"geometry.wedge_angle", "rad", "of the periodic wedge simulated, at most pi; 2 pi: the full ring (no seam)",
       geometry(&Geometry::wedge_angle),
       interval(0.0, 2 * kPi, false, true)},
      {"geometry.rotation_rate", "rad/s", "Omega of the outer cylinder and bottom ring while shearing",
       geometry(&Geometry::rotation_rate), finite},
  };
  return fields;
}

RingShear preset(const std::string& name) {
  RingShear s;
  s.name = name;
  s.geometry.kind = Geometry::Kind::ring;
  s.geometry.inner_radius = 0.0147;
  s.geometry.outer_radius = 0.11;
  s.geometry.split_radius = 0.085;
  if (name == "thesis" || name == "quarter") {
    s.why =
        "the thesis group's set-up (MercuryDPM Drivers/USER/ShearCell, thesis sec. 2.1.1, 4.2): radii a = 1.1 mm "
        "uniform in [a/sqrt2, sqrt2 a], rho = 2000 kg/m^3, kn = 100 N/m, gamma_n = 0.002 kg/s, kt = 2/7 kn, "
        "gamma_t = gamma_n/4, mu_p = 0.01, Omega/2pi = 0.01 1/s (quasi-static), dt = 1.485e-5 s (t_c/50 of the mean "
        "pair), 50 s of shearing after 1 s of settling; snapshots every 0.5 s (the thesis group wrote every 500 steps)";
    s.law = thesis_law(100.0);
    s.geometry.wedge_angle = (name == "thesis" ? 30.0 : 90.0) * kDeg;
    s.fill_height = name == "thesis" ? 0.036 : 0.037;
    s.solid_fraction = 0.62;  // gives ~9.7e3 mobile particles on 30 deg at H = 0.036 m, as MercuryDPM's 9660
    s.time_step = 1.485e-5;
    s.settle_time = 1.0;
    s.run_time = 50.0;
    s.output_interval = 0.5;
    s.geometry.rotation_rate = 2 * kPi * 0.01;
    if (name == "quarter") s.why += "; a quarter ring (90 deg, H = 0.037 m: about 3.7e4 particles as in the thesis)";
  } else if (name == "demo") {
    s.why =
        "a thin 15 deg wedge of the thesis cell with the thesis particles and contacts (a = 1.1 mm, kn = 100 N/m, "
        "mu_p = 0.01, dt = 1.485e-5 s), shallower (H = 0.024 m, ~3.1e3 particles) and driven faster "
        "(Omega/2pi = 0.05 1/s, inertial number still ~0.01-0.03) so that the band at the split forms within 3 s of "
        "shearing, a few minutes on 2 cores; 15 deg is about the thinnest wedge whose chord at R_i still exceeds "
        "the neighbour cutoff";
    s.law = thesis_law(100.0);
    s.geometry.wedge_angle = 15.0 * kDeg;
    s.fill_height = 0.024;
    s.time_step = 1.485e-5;
    s.settle_time = 0.4;
    s.run_time = 3.0;
    s.output_interval = 0.1;
    s.geometry.rotation_rate = 2 * kPi * 0.05;
  } else if (name == "ci") {
    s.why =
        "a few hundred particles for the test suite: larger particles (a = 2.5 mm) with kn = 500 N/m so that the "
        "global compressibility kappa = <m> g/(kn <d>) stays the thesis's ~5e-4; the inner cylinder moved out to "
        "R_i = 0.05 m so that a 20 deg wedge is wide enough (the band sits at the split, far from it); H = 0.02 m "
        "(4 diameters); Omega/2pi = 0.1 1/s and 2 s of shearing: fast, not quasi-static (I ~ 0.1), enough for "
        "the shear-rate maximum at the split";
    s.law = thesis_law(500.0);
    s.mean_radius = 2.5e-3;
    s.geometry.inner_radius = 0.05;
    s.geometry.wedge_angle = 20.0 * kDeg;
    s.fill_height = 0.02;
    s.time_step = 2.0e-5;  // t_c/50 of the mean pair is 2.3e-5 s
    s.settle_time = 0.3;
    s.run_time = 2.0;
    s.output_interval = 0.05;
    s.geometry.rotation_rate = 2 * kPi * 0.1;
  } else {
    std::string names;
    for (const auto& n : preset_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("bulk: unknown preset '" + name + "' (choose " + names + ")");
  }
  return s;
}

namespace {

struct RadiusDistribution {
  double lo, hi;
  explicit RadiusDistribution(double a) : lo(a / std::numbers::sqrt2), hi(a * std::numbers::sqrt2) {}
  double operator()(std::mt19937_64& g) const { return std::uniform_real_distribution<double>(lo, hi)(g); }
  [[nodiscard]] double mean_volume() const {  // <4/3 pi a^3> for a uniform in [lo, hi]
    return 4.0 / 3.0 * kPi * (std::pow(hi, 4) - std::pow(lo, 4)) / (4.0 * (hi - lo));
  }
  [[nodiscard]] double mean_area() const {  // <pi a^2>
    return kPi * (std::pow(hi, 3) - std::pow(lo, 3)) / (3.0 * (hi - lo));
  }
};

void validate_setup(const RingShear& s) { check_fields(setup_fields(), s); }

}  // namespace

double settle_speed_limit(const RingShear& s) {
  validate_setup(s);
  if (s.settle_overlap == 0.0) return 0.0;
  const double a = std::numbers::sqrt2 * s.mean_radius;  // the largest particle
  const double m = 4.0 / 3.0 * kPi * a * a * a * s.density;
  const double delta = s.settle_overlap * a;
  const double k = s.law.normal.loading_stiffness();
  if (std::isfinite(k)) return delta * std::sqrt(k / m);  // 1/2 m v^2 = 1/2 k delta^2
  const double e_star = std::visit([](const auto& e) {
    if constexpr (requires { e.E_star; }) return e.E_star;
    else return std::numeric_limits<double>::quiet_NaN();
  }, s.law.normal.law);
  if (!(e_star > 0.0))
    throw std::invalid_argument("bulk: settle_overlap needs a normal law with a loading stiffness or E_star; the " +
                                std::string(s.law.normal.name()) + " law has neither (set settle_overlap = 0)");
  return std::sqrt(16.0 / 15.0 * e_star * std::sqrt(a) * std::pow(delta, 2.5) / m);  // 1/2 m v^2 = 8/15 E* sqrt(a) delta^5/2
}

namespace {
// The filling's top particle must reach the packing before the rotation starts: it falls from
// z_top at least for the longer of free fall and z_top at the speed limit.
void check_fall(const RingShear& s, const Particles& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::mobile) top = std::max(top, p.position[i].z);
  if (s.gravity == 0.0) return;  // nothing falls
  const double limit = settle_speed_limit(s);
  const double fall = std::max(std::sqrt(2.0 * top / s.gravity), limit > 0.0 ? top / limit : 0.0);
  if (s.settle_time < fall) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "bulk: settle_time [s] must be at least the filling's fall time, %.3g s (its top particle starts at "
                  "z = %.3g m and falls at g = %.3g m/s^2 or at most %.3g m/s, the settle_overlap limit), got %.10g",
                  fall, top, s.gravity, limit > 0.0 ? limit : std::numeric_limits<double>::infinity(), s.settle_time);
    throw std::invalid_argument(buf);
  }
}
}  // namespace

Config simulation_config(const RingShear& s, int threads) {
  Config c;
  c.law = s.law;
  c.geometry = s.geometry;
  c.time_step = s.time_step;
  c.gravity = {0, 0, -s.gravity};
  c.threads = threads;
  c.max_impact_speed = s.max_impact_speed;
  return c;
}

void check(const RingShear& s) {
  validate_setup(s);
  const Particles p = fill(s);
  check_fall(s, p);
  const Simulation probe(simulation_config(s, 1), p);  // the engine validates its configuration
}

Particles fill(const RingShear& s) {
  validate_setup(s);
  const Geometry& g = s.geometry;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const RadiusDistribution radius(s.mean_radius);
  Particles p;
  const double theta = g.wedge_angle;
  const double wall_height = 1.25 * s.fill_height + 2 * radius.hi;

  // Glued particles: random sequential addition on each wall surface, centres on the
  // surface (half embedded), up to the coverage; those on the moving parts rotate.
  struct Disk {
    Vec3 x;
    double a;
  };
  auto place = [&](auto sample, double area, Kind kind_inside, auto rotating) {
    const long target = static_cast<long>(s.glued_coverage * area / radius.mean_area());
    std::vector<Disk> placed;
    long attempts = 0;
    while (static_cast<long>(placed.size()) < target && attempts < 200 * (target + 1)) {
      ++attempts;
      const double a = radius(rng);
      const Vec3 x = sample(a);
      bool ok = true;
      for (const Disk& d : placed) {
        const Vec3 r = d.x - x;
        if (dot(r, r) < (d.a + a) * (d.a + a)) {
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      placed.push_back({x, a});
      p.add(x, a, s.density, rotating(x) ? Kind::glued_rotating : kind_inside);
    }
  };
  const double ri = g.inner_radius, ro = g.outer_radius;
  // floor: uniform in the annular sector
  place([&](double) {
          const double r = std::sqrt(ri * ri + u01(rng) * (ro * ro - ri * ri));
          const double phi = u01(rng) * theta;
          return Vec3{r * std::cos(phi), r * std::sin(phi), 0.0};
        },
        0.5 * theta * (ro * ro - ri * ri), Kind::glued_fixed,
        [&](const Vec3& x) { return std::hypot(x.x, x.y) > g.split_radius; });
  // inner (standing) and outer (rotating) cylinders
  place([&](double a) {
          const double phi = u01(rng) * theta, z = a + u01(rng) * (wall_height - a);
          return Vec3{ri * std::cos(phi), ri * std::sin(phi), z};
        },
        theta * ri * wall_height, Kind::glued_fixed, [](const Vec3&) { return false; });
  place([&](double a) {
          const double phi = u01(rng) * theta, z = a + u01(rng) * (wall_height - a);
          return Vec3{ro * std::cos(phi), ro * std::sin(phi), z};
        },
        theta * ro * wall_height, Kind::glued_rotating, [](const Vec3&) { return true; });

  // Mobile particles: as many as fill H at the solid fraction, on a jittered cubic
  // lattice (spacing 2.1 a_max) from the floor up, kept clear of walls and of the seam
  // (a wedge lies in x >= 0 up to pi/2; the full ring, with no seam, spans x from -R_o).
  const double volume = 0.5 * theta * (ro * ro - ri * ri) * s.fill_height;
  const long target = std::max(1L, std::lround(s.solid_fraction * volume / radius.mean_volume()));
  const double spacing = 2.1 * radius.hi;
  const double jitter = 0.02 * radius.hi;
  const bool seam = !g.full_ring();
  const double x_first = seam && theta <= 0.5 * kPi + 1e-9 ? 0.0 : -std::floor(ro / spacing) * spacing;
  long added = 0;
  for (long layer = 0; added < target; ++layer) {
    if (layer > 100000) throw std::runtime_error("bulk: cannot place the particles (geometry too small)");
    const double z = 2.05 * radius.hi + layer * spacing;
    std::vector<std::pair<double, double>> sites;  // the layer's lattice sites (x, y)
    for (double x = x_first; x <= ro; x += spacing)
      for (double y = -ro; y <= ro; y += spacing) {
        const double r = std::hypot(x, y), phi = std::atan2(y, x);
        if (r < ri + 1.05 * radius.hi + 0.5 * spacing || r > ro - 1.05 * radius.hi - 0.5 * spacing) continue;
        const double margin = 0.55 * spacing / r;
        if (seam && (phi < margin || phi > theta - margin)) continue;
        sites.emplace_back(x, y);
      }
    // The full ring's last, partial layer must not pile up on one side (a granular surface keeps
    // a tilt): its sites are taken in a random order (Fisher-Yates on the run's generator).
    if (!seam)
      for (std::size_t k = sites.size(); k > 1; --k)
        std::swap(sites[k - 1], sites[std::min(k - 1, static_cast<std::size_t>(u01(rng) * static_cast<double>(k)))]);
    long in_layer = 0;
    for (const auto& [x, y] : sites) {
      if (added >= target) break;
      const Vec3 pos{x + jitter * (2 * u01(rng) - 1), y + jitter * (2 * u01(rng) - 1), z + jitter * (2 * u01(rng) - 1)};
      const Vec3 vel{0.05 * (2 * u01(rng) - 1), 0.05 * (2 * u01(rng) - 1), 0.05 * (2 * u01(rng) - 1)};
      p.add(pos, radius(rng), s.density, Kind::mobile, vel);
      ++added;
      ++in_layer;
    }
    if (in_layer == 0) throw std::invalid_argument("bulk: the wedge is too small for one particle per layer");
  }
  return p;
}

// ---- velocity profile ----

// ---- the run driver ----
namespace {
std::atomic<bool> g_signal{false};
extern "C" void on_signal(int) { g_signal.store(true); }

std::string duration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(buf, sizeof buf, "%.0fh%02.0fm", std::floor(s / 3600), std::fmod(s / 60, 60));
  return buf;
}
}  // namespace

namespace detail {
std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}
}  // namespace detail
using detail::json_number;

namespace detail {
std::string json_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += u;
    } else out += c;
  }
  return out;
}
}  // namespace detail
using detail::json_escaped;

// A law's or a part's parameters as JSON members, by their table's names (contact/).
static std::string parameters_json(const contact::ParameterValues& values) {
  std::ostringstream o;
  o.precision(17);
  bool first = true;
  for (const auto& [key, value] : values) {
    o << (first ? "" : ", ") << "\"" << key << "\": ";
    first = false;
    if (const double* x = std::get_if<double>(&value)) o << json_number(*x);
    else o << "\"" << json_escaped(std::get<std::string>(value)) << "\"";
  }
  return o.str();
}

// Each part of the law as `"<slot>": {"part": name, "parameters": {...}}` (leading comma).
static std::string parts_json(const ContactLaw& l) {
  std::ostringstream o;
  l.for_each_part([&](const auto& part) {
    o << ", \"" << part.what << "\": {\"part\": \"" << part.name() << "\", \"parameters\": {"
      << parameters_json(part.values()) << "}}";
  });
  return o.str();
}

namespace detail {
std::string law_json(const ContactLaw& l) {
  return "{\"normal\": \"" + std::string(l.normal.name()) + "\", \"parameters\": {" + parameters_json(l.normal.values()) +
         "}, \"loading_stiffness\": " + json_number(l.normal.loading_stiffness()) + parts_json(l) + "}";
}
}  // namespace detail

namespace detail {
// A setup.json "law" line of a build before the contact model had parts (its tangential part as
// flat "kt", "gamma_t", "mu" and, later, "G_star_t") as this build writes the same law; any other
// line unchanged.
std::string law_line_of_earlier_build(const std::string& line) {
  // `, "kt": X, "gamma_t": Y, "mu": Z[, "G_star_t": W]},` at the end of the law's line
  const std::size_t at = line.find(", \"kt\": ");
  if (line.rfind("  \"law\": {", 0) != 0 || at == std::string::npos || line.size() < 2 ||
      line.compare(line.size() - 2, 2, "},") != 0)
    return line;
  auto number = [&](const char* key, double& x) {
    const std::size_t k = line.find(key, at);
    if (k == std::string::npos) return false;
    const char* begin = line.c_str() + k + std::strlen(key);
    char* end = nullptr;
    x = std::strtod(begin, &end);
    return end != begin;
  };
  double kt = 0, gamma_t = 0, mu = 0, G = 0;
  if (!number("\"kt\": ", kt) || !number("\"gamma_t\": ", gamma_t) || !number("\"mu\": ", mu)) return line;
  if (line.find("\"G_star_t\": ", at) != std::string::npos && !number("\"G_star_t\": ", G)) return line;
  ContactLaw l;
  try {
    if (G != 0.0) l.tangential = contact::MindlinSpring{G, gamma_t, mu};
    else l.tangential = contact::CoulombSpring{kt, gamma_t, mu};
  } catch (const std::invalid_argument&) {
    return line;  // not a law this build can hold: the comparison reports the line as it is
  }
  return line.substr(0, at) + parts_json(l) + "},";
}
}  // namespace detail

// setup.json: the name and why, the geometry, the law, then every other field of the table but
// the wall-clock checkpoint_interval (not a property of the run), in the table's order.
std::string to_json(const RingShear& s) {
  using detail::field_json;
  std::string text, geometry, rest;
  for (const SetupField& f : setup_fields()) {
    const std::string name = f.name;
    if (f.type() == FieldType::text) {
      text += "  \"" + name + "\": " + field_json(f, s) + ",\n";
    } else if (name.rfind("geometry.", 0) == 0) {
      geometry += (geometry.empty() ? "" : ", ") + ("\"" + name.substr(9) + "\": ") + field_json(f, s);
    } else if (name != "checkpoint_interval") {
      rest += (rest.empty() ? "" : ",\n") + ("  \"" + name + "\": ") + field_json(f, s);
    }
  }
  return "{\n" + text + "  \"geometry\": {" + geometry + "},\n  \"law\": " + detail::law_json(s.law) + ",\n" + rest + "\n}\n";
}

RunSummary run(const RingShear& s, const RunOptions& o) {
  validate_setup(s);
  namespace fs = std::filesystem;
  if (o.run_time && !(std::isfinite(*o.run_time) && *o.run_time >= 0.0))
    throw std::invalid_argument("bulk: the run time must be finite and >= 0 [s], got " + json_number(*o.run_time));
  if (o.threads < 0) throw std::invalid_argument("bulk: threads must be >= 0 (0: all cores), got " + std::to_string(o.threads));
  const double run_time = o.run_time ? *o.run_time : s.run_time;
  RingShear effective = s;
  effective.run_time = run_time;
  const std::string setup_json = to_json(effective);
  const fs::path dir(o.output_dir);
  // the simulation first (the engine validates the set-up; a resumed checkpoint must be this set-up's),
  // then the folder: a refused run leaves a folder as it was, an overwritten one is cleared only now
  auto make = [&]() {
    if (!o.resume.empty()) return Simulation::load(o.resume, o.threads);
    Config c = simulation_config(s, o.threads);
    c.geometry.rotation_rate = 0.0;  // settling first
    Particles p = fill(s);
    check_fall(s, p);
    return Simulation(c, std::move(p));
  };
  Simulation sim = make();
  if (!o.resume.empty()) detail::check_resumable(sim, s);
  detail::prepare_run_folder(o.output_dir, !o.resume.empty(), o.overwrite, setup_json);
  fs::create_directories(dir / "snapshots");
  if (o.vtk) fs::create_directories(dir / "vtk");
  detail::write_file_atomically((dir / "setup.json").string(), setup_json);
  for (const auto& [name, text] : o.records) detail::write_file_atomically((dir / name).string(), text);
  const double t_shear = s.settle_time, t_end = s.settle_time + run_time;
  const std::string checkpoint = (dir / "checkpoint.bin").string();
  detail::RunLog log((dir / "run.log").string(), !o.quiet);
  using contact::table::shortest;
  log.line("ringshear " + s.name + ": " + std::to_string(sim.particles().size()) + " particles (" +
           (o.resume.empty() ? std::string("fresh fill") : "resumed from " + o.resume + " at t = " + shortest(sim.time()) + " s") +
           "), " + shortest(run_time) + " s of shearing after " + shortest(t_shear) + " s of settling, in " + o.output_dir);
  log.line("  why: " + s.why);
  std::size_t mobile = 0;
  for (auto k : sim.particles().kind) mobile += k == Kind::mobile;

  // omega(r) over all heights: one Heaviside cell in z, 40 in r (coarse_graining.hpp)
  cg::Options band;
  band.kernel = cg::Kernel::heaviside;
  band.axes = {{s.geometry.inner_radius, s.geometry.outer_radius, 40}, {0.0, 1.5 * s.fill_height, 1}};
  band.wedge_angle = s.geometry.wedge_angle;
  band.rotation_rate = s.geometry.rotation_rate;
  band.threads = 1;
  cg::Sums profile(band.points());
  void (*old_int)(int) = SIG_DFL;
  void (*old_term)(int) = SIG_DFL;
  if (o.handle_signals) {
    g_signal.store(false);
    old_int = std::signal(SIGINT, on_signal);
    old_term = std::signal(SIGTERM, on_signal);
  }
  RunSummary out;
  out.checkpoint = checkpoint;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0, last_checkpoint = wall0, last_logged = wall0;
  // progress on stderr: a bar rewritten every 2 s on a terminal; into a file or pipe a plain line
  // a minute, no carriage returns
  const bool terminal = isatty(fileno(stderr)) != 0;
  const double progress_every = terminal ? 2.0 : 60.0;
  const long steps0 = sim.steps();
  const double t0 = sim.time();
  const double dt = s.time_step;
  const double interval = s.output_interval;
  double next_output = t_shear + interval * std::ceil((std::max(sim.time(), t_shear) - t_shear) / interval + 1e-9);
  int snapshot = static_cast<int>(std::lround((next_output - t_shear) / interval));
  // the time series: every output interval, settling included; a resumed run keeps the rows up to its checkpoint
  const std::string series = (dir / "timeseries.csv").string();
  std::vector<std::string> rows = detail::timeseries_rows_until(series, sim.time() + 0.5 * dt);
  const std::string walls_series = (dir / "walls.csv").string();  // every wall's force, torque, position
  std::vector<std::string> wall_rows = detail::timeseries_rows_until(walls_series, sim.time() + 0.5 * dt);
  double next_sample = interval * (std::floor(sim.time() / interval + 1e-9) + 1);
  if (next_sample > t_shear + 0.5 * dt) next_sample = next_output;
  auto sample = [&] {
    rows.push_back(detail::timeseries_row(sim, s));
    std::string text = detail::timeseries_header();
    for (const auto& r : rows) text += r;
    detail::write_file_atomically(series, text);
    wall_rows.push_back(detail::walls_rows(sim));
    text = detail::walls_header();
    for (const auto& r : wall_rows) text += r;
    detail::write_file_atomically(walls_series, text);
  };
  if (rows.empty()) sample();  // t = 0 (or the checkpoint's time)
  if (!o.resume.empty()) detail::remove_snapshots_from(o.output_dir, snapshot);
  // the second half's omega profile
  auto add_to_profile = [&](double time, const Particles& particles) {
    if (time >= t_shear + 0.5 * run_time) profile.add(cg::coarse_grain(cg::Snapshot{time, particles, {}, {}}, band));
  };
  // what the snapshots kept by a resumed run (those before its checkpoint) contributed, in time order as the
  // uninterrupted run did: the profile (with a longer run_time, from its own half-time on) and the VTK series
  // (ParaView opens vtk/snapshots.pvd as one)
  std::vector<std::pair<double, std::string>> vtk_files;
  for (int k = 1; k < snapshot; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "snap_%06d", k);
    const fs::path kept = dir / "snapshots" / (std::string(name) + ".bin");
    if (fs::exists(kept)) {
      const cg::Snapshot snap = cg::read_snapshot(kept.string());
      add_to_profile(snap.time, snap.particles);
    } else if (k * interval >= 0.5 * run_time) {
      log.line(std::string("  profile.csv: the kept snapshot ") + name + ".bin is missing; the profile averages the others");
    }
    if (o.vtk && fs::exists(dir / "vtk" / (std::string(name) + ".vtu")))
      vtk_files.emplace_back(t_shear + k * interval, std::string(name) + ".vtu");
  }
  if (sim.time() >= t_shear && sim.config().geometry.rotation_rate == 0.0) sim.set_rotation_rate(s.geometry.rotation_rate);
  // settling: the filling's bounded insertion speed (a run control: a resumed settling sets it again)
  const double speed_limit = settle_speed_limit(s);
  if (sim.time() + 0.5 * dt < t_shear && speed_limit > 0.0) {
    sim.set_speed_limit(speed_limit);
    char buf[200];
    std::snprintf(buf, sizeof buf, "  settling with the speed limit %.3g m/s (settle_overlap = %g of the largest radius in a head-on wall impact)",
                  speed_limit, s.settle_overlap);
    log.line(buf);
  }
  // the end of settling: how settled the packing is, its kinetic energy per mobile particle in units of <m> g <d>
  bool shearing = sim.time() + 0.5 * dt >= t_shear;  // a run resumed after its settling has reported it
  auto report_settling = [&] {
    const RadiusDistribution radius(s.mean_radius);
    const double unit = s.density * radius.mean_volume() * s.gravity * 2.0 * s.mean_radius;
    const double per_particle = mobile > 0 && unit > 0 ? sim.energies().kinetic / static_cast<double>(mobile) / unit : 0.0;
    char buf[240];
    std::snprintf(buf, sizeof buf, "  settled at t = %.4g s: kinetic energy per mobile particle %.3g <m> g <d>%s", sim.time(),
                  per_particle, per_particle > 1e-3 ? " (not at rest: above 1e-3; a longer settle_time lets it come to rest)" : "");
    log.line(buf);
  };
  auto start_shearing = [&] {
    shearing = true;
    sim.set_speed_limit(0.0);
    report_settling();
    if (s.geometry.rotation_rate != 0.0) sim.set_rotation_rate(s.geometry.rotation_rate);
  };
  try {
    while (sim.time() + 0.5 * dt < t_end) {
      if (g_signal.load()) {
        out.interrupted = true;
        break;
      }
      if (!shearing && sim.time() + 0.5 * dt >= t_shear) start_shearing();
      const double target = sim.time() < t_shear ? std::min({t_shear, next_output, next_sample}) : next_output;
      const long chunk = std::clamp(static_cast<long>(std::ceil((target - sim.time()) / dt - 0.5)), 1L, 200L);
      sim.step(chunk);
      const auto now = std::chrono::steady_clock::now();
      if (sim.time() + 0.5 * dt >= next_output) {
        char name[64];
        std::snprintf(name, sizeof name, "snap_%06d", snapshot);
        sim.write_snapshot((dir / "snapshots" / (std::string(name) + ".bin")).string());
        if (o.vtk) {
          sim.write_vtu((dir / "vtk" / (std::string(name) + ".vtu")).string());
          vtk_files.emplace_back(t_shear + snapshot * interval, std::string(name) + ".vtu");
          detail::write_file_atomically((dir / "vtk" / "snapshots.pvd").string(), detail::pvd_collection(vtk_files));
        }
        add_to_profile(sim.time(), sim.particles());  // steady state: the second half
        sample();
        ++snapshot;
        next_output += interval;
        next_sample = next_output;
        if (o.on_snapshot && !o.on_snapshot(sim)) {
          out.interrupted = true;
          break;
        }
      } else if (sim.time() + 0.5 * dt >= next_sample) {  // a sample while settling
        sample();
        next_sample = std::min(next_sample + interval, t_shear);  // the last one as the shearing starts
        if (next_sample <= sim.time() + 0.5 * dt) next_sample = next_output;
      }
      const double wall = std::chrono::duration<double>(now - wall0).count();
      const double rate = static_cast<double>(sim.steps() - steps0) * static_cast<double>(sim.particles().size()) / wall;
      const double eta = (t_end - sim.time()) / (sim.time() - t0) * wall;
      if (!o.quiet && std::chrono::duration<double>(now - last_progress).count() > progress_every) {
        last_progress = now;
        std::fprintf(stderr, terminal ? "\r  t = %.4f / %.4f s (%s)  ETA %s  %.3g particle-steps/s   "
                                      : "  t = %.4f / %.4f s (%s)  ETA %s  %.3g particle-steps/s\n",
                     sim.time(), t_end, sim.time() < t_shear ? "settling" : "shearing", duration(eta).c_str(), rate);
        std::fflush(stderr);
      }
      if (std::chrono::duration<double>(now - last_logged).count() > 60.0) {  // the log: a line a minute
        last_logged = now;
        char buf[160];
        std::snprintf(buf, sizeof buf, "  t = %.4f / %.4f s (%s), ETA %s, %.3g particle-steps/s", sim.time(), t_end,
                      sim.time() < t_shear ? "settling" : "shearing", duration(eta).c_str(), rate);
        log.note(buf);
      }
      if (std::chrono::duration<double>(now - last_checkpoint).count() > s.checkpoint_interval) {
        last_checkpoint = now;
        sim.save(checkpoint);
      }
    }
  } catch (const std::exception& e) {
    if (o.handle_signals) std::signal(SIGINT, old_int), std::signal(SIGTERM, old_term);
    if (!o.quiet && terminal) std::fprintf(stderr, "\n");
    log.line("failed at t = " + shortest(sim.time()) + " s: " + e.what());
    const bool blew_up = dynamic_cast<const std::runtime_error*>(&e) && std::string(e.what()).find("blew up") != std::string::npos;
    if (blew_up && sim.time() < t_shear && s.settle_overlap == 0.0 && s.gravity > 0.0) {
      // the free fall from the filling lattice: name the bounded insertion speed that avoids its impacts
      RingShear bounded = s;
      bounded.settle_overlap = 0.3;
      const double v = settle_speed_limit(bounded);
      char hint[240];
      std::snprintf(hint, sizeof hint, "while settling with free fall from the filling lattice: set settle_overlap (e.g. 0.3, "
                    "the speed limit %.3g m/s here) and a settle_time long enough for it", v);
      log.line(std::string("  ") + hint);
      throw std::runtime_error(std::string(e.what()) + "; " + hint);
    }
    throw;
  }
  if (o.handle_signals) std::signal(SIGINT, old_int), std::signal(SIGTERM, old_term);
  if (!shearing && !out.interrupted && sim.time() + 0.5 * dt >= t_shear) report_settling();  // run_time = 0
  sim.save(checkpoint);
  out.simulated_time = sim.time();
  out.steps = sim.steps();
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.particle_steps_per_second =
      static_cast<double>(sim.steps() - steps0) * static_cast<double>(sim.particles().size()) / out.wall_seconds;
  for (int k = 0; k < band.axes[0].n; ++k) out.r.push_back(band.axes[0].point(k));
  out.omega = profile.weight > 0 ? cg::derive(profile, band).omega : std::vector<double>(out.r.size(), NAN);
  {
    std::ostringstream csv;
    csv << "# scaled angular velocity omega = w/Omega, w = sum m v_phi/r / sum m, all heights, second half of the shearing\nr,omega\n";
    for (std::size_t k = 0; k < out.r.size(); ++k) csv << out.r[k] << ',' << out.omega[k] << '\n';
    detail::write_file_atomically((dir / "profile.csv").string(), csv.str());
  }
  char done[200];
  std::snprintf(done, sizeof done, "%s at t = %.4f s: %ld steps, %zu mobile particles, %.3g particle-steps/s, checkpoint %s",
                out.interrupted ? "stopped" : "done", sim.time(), sim.steps(), mobile, out.particle_steps_per_second,
                checkpoint.c_str());
  if (!o.quiet && terminal) std::fprintf(stderr, "\n");
  log.line(done);
  return out;
}

}  // namespace mesocontact::bulk
