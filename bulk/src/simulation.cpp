// bulk::Simulation: model selection, validation, output formats, checkpoints
// (formats documented in bulk/README.md), and the LAMMPS data reader.
#include "mesocontact/bulk/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "mesocontact/bulk/coarse_graining.hpp"
#include "system.hpp"

namespace mesocontact::bulk {

struct Simulation::Impl {
  std::unique_ptr<detail::Engine> engine;
};

using detail::get;
using detail::put;

namespace {

using contact::LudingModel;
using contact::SpringDashpotModel;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("bulk: " + what); }

// A planar wall's rules (simulation.hpp, PlanarWall), naming the wall and the value.
void validate_plane(const std::vector<PlanarWall>& planes, std::size_t k) {
  auto finite_vec = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  const PlanarWall& w = planes[k];
  const std::string who = "plane " + std::to_string(k) + " (\"" + w.name + "\")";
  if (w.name.empty() || w.name.find_first_of(" \t\n=,") != std::string::npos)
    bad(who + ": a wall's name must be a non-empty word (no spaces, '=' or ',')");
  for (std::size_t j = 0; j < k; ++j)
    if (planes[j].name == w.name) bad(who + ": the name is taken by plane " + std::to_string(j));
  if (!finite_vec(w.point) || !finite_vec(w.velocity)) bad(who + ": point and velocity must be finite");
  const double len = norm(w.normal);
  if (!(std::fabs(len - 1.0) < 1e-9))
    bad(who + ": the normal must be a unit vector, got length " + std::to_string(len));
  if (!std::isfinite(w.target_force)) bad(who + ": target_force must be finite [N]");
  if (!(w.response_time >= 0.0 && std::isfinite(w.response_time)))
    bad(who + ": response_time must be finite and >= 0 [s] (0: 20 contact times)");
  if (static_cast<unsigned>(w.motion) > 2) bad(who + ": unknown motion");
}
// The rule across slots: a torsion part that reads the tangential part's coefficients needs one
// with friction (contact/rolling_torsion.hpp, check_torsion_with). `who`: the message's prefix.
void check_across_parts(const ContactLaw& l, const std::string& who) {
  try {
    l.check_parts();
  } catch (const std::invalid_argument& e) {
    bad(who + "torsion: " + e.what() + " (the tangential part: " + l.tangential.describe() + ")");
  }
}
// A wall's own law: valid, and of the run's kinds (the engine's kernel is compiled for them).
void validate_wall_law(const ContactLaw& run, const PlanarWall& w, std::size_t k) {
  if (!w.law) return;
  const std::string who = "plane " + std::to_string(k) + " (\"" + w.name + "\")'s law";
  w.law->normal.validate();
  w.law->for_each_part([&](const auto& part) {
    try {
      (void)part.model();
    } catch (const std::invalid_argument& e) {
      bad(who + ": " + part.what + ": " + e.what());
    }
  });
  check_across_parts(*w.law, who + ": ");
  const contact::Pair unit(1.0, 1.0);
  if (w.law->normal.model(unit).index() != run.normal.model(unit).index())
    bad(who + ": its normal law " + w.law->normal.describe() + " is not of the run's kind (" + run.normal.describe() +
        "): a wall's law changes values, not the kind");
  if (w.law->tangential.model().index() != run.tangential.model().index())
    bad(who + ": its tangential part " + w.law->tangential.describe() + " is not of the run's kind (" +
        run.tangential.describe() + ")");
}

void validate(const Config& c, const Particles& p) {
  auto finite_vec = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  const std::size_t n = p.size();
  if (p.velocity.size() != n || p.spin.size() != n || p.radius.size() != n || p.density.size() != n ||
      p.kind.size() != n || (!p.id.empty() && p.id.size() != n))
    bad("particle arrays differ in length");
  if (n == 0) bad("no particles");
  if (n >= (1u << 31)) bad("too many particles");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius[i] > 0.0 && std::isfinite(p.radius[i])))
      bad("radius of particle " + std::to_string(i) + " must be finite and > 0");
    if (!(p.density[i] > 0.0 && std::isfinite(p.density[i])))
      bad("density of particle " + std::to_string(i) + " must be finite and > 0");
    if (!finite_vec(p.position[i]) || !finite_vec(p.velocity[i]) || !finite_vec(p.spin[i]))
      bad("particle " + std::to_string(i) + " has a non-finite position, velocity or spin");
    if (static_cast<unsigned>(p.kind[i]) > 2) bad("particle " + std::to_string(i) + " has an unknown kind");
  }
  if (!(c.time_step > 0.0 && std::isfinite(c.time_step))) bad("time_step must be finite and > 0");
  if (!(c.skin >= 0.0 && std::isfinite(c.skin))) bad("skin must be finite and >= 0");
  if (!finite_vec(c.gravity)) bad("gravity must be finite");
  if (!(c.background_damping >= 0.0 && std::isfinite(c.background_damping)))
    bad("background_damping gamma_b must be finite and >= 0 [kg/s], got " + std::to_string(c.background_damping));
  if (!(c.background_rotational_damping >= 0.0 && std::isfinite(c.background_rotational_damping)))
    bad("background_rotational_damping gamma_br must be finite and >= 0 [kg/s], got " +
        std::to_string(c.background_rotational_damping));
  const ContactLaw& l = c.law;
  l.normal.validate();
  if (l.normal.adhesion().active()) {
    // the attractive range must lie inside the neighbour list's skin
    const double range = -l.normal.adhesion().range();
    double asum = 0.0;
    for (double a : p.radius) asum += a;
    const double skin = c.skin > 0.0 ? c.skin : 0.2 * asum / static_cast<double>(std::max<std::size_t>(1, p.size()));  // the engine's default
    if (range > 0.5 * skin)
      bad("the non-contact adhesion range f_a/kc_a = " + std::to_string(range) + " m exceeds half the neighbour skin (" +
          std::to_string(skin) + " m): raise the skin or shorten the range");
  }
  l.for_each_part([](const auto& part) {  // each part's rules, checked by its model (contact/)
    try {
      (void)part.model();
    } catch (const std::invalid_argument& e) {
      bad(std::string("law.") + part.what + ": " + e.what());
    }
  });
  check_across_parts(l, "law.");
  const Geometry& g = c.geometry;
  if (g.kind == Geometry::Kind::ring && !std::isfinite(g.rotation_rate)) bad("rotation_rate must be finite");
  if (c.planes.size() > 1000) bad("at most 1000 planar walls, got " + std::to_string(c.planes.size()));
  for (std::size_t k = 0; k < c.planes.size(); ++k) validate_plane(c.planes, k), validate_wall_law(c.law, c.planes[k], k);
}

// The engine for the run's normal law and parts: the normal law's model for a unit reduced
// radius (the engine sets each pair's own, for_reduced_radius), the tangential part's model, and
// the rolling and torsion parts where either acts.
std::unique_ptr<detail::Engine> make_system(const Config& c, const Particles& p, bool fresh) {
  const contact::NormalLaw::Model model = c.law.normal.model(contact::Pair(1.0, 1.0));
  // rolling and torsion where the run's law or a wall's has them (otherwise NoResistance: no state)
  bool resisting = contact::resists(c.law);
  for (const PlanarWall& w : c.planes)
    if (w.law) resisting = resisting || contact::resists(*w.law);
  return contact::with_model_kinds(c.law, resisting, [&]<class M, class F, class R>() -> std::unique_ptr<detail::Engine> {
    if constexpr (!contact::PiecewiseLinear<M>) {
      if (!(c.max_impact_speed > 0.0 && std::isfinite(c.max_impact_speed)))
        throw std::invalid_argument(std::string("bulk: a ") + M::name() +
                                    " law needs max_impact_speed [m/s], the fastest impact expected, for its time-step "
                                    "check (its contact is the shorter the faster the impact), got " +
                                    std::to_string(c.max_impact_speed));
    }
    const M& m = std::get<M>(model);
    const F f = std::get<F>(c.law.tangential.model());
    if constexpr (std::is_same_v<R, detail::RollingTorsion>)
      return std::make_unique<detail::System<M, F, R>>(c, p, m, f, detail::rolling_torsion_of(c.law), fresh);
    else return std::make_unique<detail::System<M, F, R>>(c, p, m, f, R{}, fresh);
  });
}

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::unique_ptr<detail::Engine> make_engine(const Config& c, const Particles& p, bool fresh) {
  validate(c, p);
  std::unique_ptr<detail::Engine> e = make_system(c, p, fresh);
  const double tc = e->shortest_contact_time();
  if (c.time_step > tc / 10.0) {
    std::ostringstream s;
    s.precision(4);
    s << "bulk: time step " << c.time_step << " s exceeds t_c/10 = " << tc / 10.0
      << " s (t_c = pi sqrt(m_r/k) = " << tc << " s for the lightest pair on the stiffest branch); t_c/50 = "
      << tc / 50.0 << " s is the usual choice";
    throw std::invalid_argument(s.str());
  }
  // Explicit damping: a velocity-proportional force is stepped stably only while gamma dt / m_r
  // stays below 1 (beyond 2 the velocity grows each step and the run blows up).
  double mmin = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::mobile)
      mmin = std::min(mmin, 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3) * p.density[i]);
  const double gamma_t = std::visit([](const auto& f) { return f.damping; }, c.law.tangential.model());
  for (auto [gamma, what] : {std::pair{c.law.normal.viscosity(), "normal"}, {gamma_t, "tangential"},
                             {c.background_damping, "background"}})
    if (gamma > 0.0 && std::isfinite(mmin) && c.time_step * gamma > 0.5 * mmin)
      throw std::invalid_argument("bulk: time step " + num(c.time_step) + " s with " + what + " viscosity " + num(gamma) +
                                  " kg/s makes gamma dt / m_r = " + num(c.time_step * gamma / (0.5 * mmin)) +
                                  " for the lightest pair (m_r = " + num(0.5 * mmin) +
                                  " kg); explicit damping needs it below 1: reduce dt or the viscosity");
  return e;
}


struct File {
  std::FILE* f;
  File(const std::string& path, const char* mode) : f(std::fopen(path.c_str(), mode)) {
    if (!f) throw std::runtime_error("bulk: cannot open " + path + " (" + std::strerror(errno) + ")");
  }
  ~File() {
    if (f) std::fclose(f);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
};

}  // namespace

Simulation::Simulation(const Config& config, const Particles& particles)
    : impl_(std::make_unique<Impl>(Impl{make_engine(config, particles, true)})) {}
Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step(long count) {
  if (count < 0) throw std::invalid_argument("bulk: step count must be >= 0");
  auto& e = *impl_->engine;
  // in chunks, so that request_stop() (a signal, Ctrl-C from Python) ends a long call
  for (long done = 0; done < count && !e.stop.load();) {
    const long n = std::min(count - done, 100L);
    e.step(n);
    done += n;
    check_health();
  }
}

void Simulation::check_health() const {
  const auto& e = *impl_->engine;
  const auto& p = e.p;
  const Geometry& g = e.config.geometry;
  const double dt = e.config.time_step, tc = e.shortest_contact_time();
  const std::string where = " at step " + std::to_string(e.steps) + " (t = " + num(e.time) + " s)";
  const std::string advice = "; reduce the time step (dt = " + num(dt) + " s is t_c/" + num(tc / dt) +
                             ") or raise the stiffness, or check the set-up's velocities";
  const auto forces = e.forces();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 &x = p.position[i], &v = p.velocity[i], &f = forces[i];
    const std::string who = "particle id " + std::to_string(p.id[i]);
    if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) && std::isfinite(v.x) && std::isfinite(v.y) &&
          std::isfinite(v.z) && std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z)))
      throw std::runtime_error("bulk: the run blew up" + where + ": " + who + " has a non-finite position, velocity or force" +
                               advice);
    if (p.kind[i] != Kind::mobile) continue;
    const double a = p.radius[i];
    bool outside = false;
    if (g.kind == Geometry::Kind::ring) {
      const double r = std::hypot(x.x, x.y);
      outside = r < g.inner_radius - a || r > g.outer_radius + a || x.z < -a;
    } else if (g.kind == Geometry::Kind::box) {
      outside = x.z < -a;
    }
    if (outside)
      throw std::runtime_error("bulk: the run blew up" + where + ": " + who + " left the domain at (" + num(x.x) + ", " +
                               num(x.y) + ", " + num(x.z) + ") m" + advice);
  }
  for (const auto& c : e.contacts()) {
    const double a = c.second >= 0 ? std::min(p.radius[static_cast<std::size_t>(c.first)], p.radius[static_cast<std::size_t>(c.second)])
                                   : p.radius[static_cast<std::size_t>(c.first)];
    if (c.overlap > kMaxOverlap * a)
      throw std::runtime_error("bulk: the run blew up" + where + ": particles id " +
                               std::to_string(p.id[static_cast<std::size_t>(c.first)]) + " and " +
                               (c.second >= 0 ? "id " + std::to_string(p.id[static_cast<std::size_t>(c.second)])
                                              : std::string("wall ") + std::to_string(-c.second)) +
                               " overlap by " + num(c.overlap) + " m, more than " + num(kMaxOverlap) +
                               " of the smaller radius " + num(a) + " m" + advice);
  }
}
void Simulation::run_until(double t_end) {
  if (!std::isfinite(t_end)) throw std::invalid_argument("bulk: run_until needs a finite end time");
  auto& e = *impl_->engine;
  const double dt = e.config.time_step;
  while (e.time + 0.5 * dt < t_end && !e.stop.load()) e.step(1);
}
void Simulation::request_stop() { impl_->engine->stop.store(true); }
void Simulation::clear_stop() { impl_->engine->stop.store(false); }
bool Simulation::stop_requested() const { return impl_->engine->stop.load(); }
double Simulation::time() const { return impl_->engine->time; }
long Simulation::steps() const { return impl_->engine->steps; }
const Config& Simulation::config() const { return impl_->engine->config; }
const Particles& Simulation::particles() const { return impl_->engine->p; }
std::vector<Vec3> Simulation::forces() const { return impl_->engine->forces(); }
std::string Simulation::pair_kernel() const { return impl_->engine->pair_kernel(); }
std::vector<ContactRecord> Simulation::contacts() const { return impl_->engine->contacts(); }
Energies Simulation::energies() const { return impl_->engine->energies(); }
std::size_t Simulation::neighbour_rebuilds() const { return impl_->engine->rebuilds(); }
std::size_t Simulation::pair_count() const { return impl_->engine->pair_count(); }
double Simulation::shortest_contact_time() const { return impl_->engine->shortest_contact_time(); }
std::vector<std::string> Simulation::wall_names() const { return impl_->engine->wall_names(); }
std::vector<WallState> Simulation::walls() const { return impl_->engine->walls(); }
void Simulation::set_plane(std::size_t k, const PlanarWall& plane) {
  auto& e = *impl_->engine;
  if (k >= e.config.planes.size())
    throw std::invalid_argument("bulk: set_plane: plane " + std::to_string(k) + " of " +
                                std::to_string(e.config.planes.size()));
  std::vector<PlanarWall> planes = e.config.planes;
  planes[k] = plane;
  validate_plane(planes, k);
  validate_wall_law(e.config.law, plane, k);
  const PlanarWall before = e.config.planes[k];
  e.set_plane(k, plane);
  if (plane.law != before.law) {  // a new law of the run's kinds: the time step must still resolve its contacts
    const double tc = e.shortest_contact_time();
    if (e.config.time_step > tc / 10.0) {
      e.set_plane(k, before);
      bad("set_plane: plane " + std::to_string(k) + " (\"" + plane.name + "\"): its law makes the shortest contact time " +
          num(tc) + " s, and the run's time step " + num(e.config.time_step) + " s exceeds t_c/10");
    }
  }
}

std::string name(PlanarWall::Motion m) {
  switch (m) {
    case PlanarWall::Motion::fixed: return "fixed";
    case PlanarWall::Motion::velocity: return "velocity";
    case PlanarWall::Motion::servo: return "servo";
  }
  return "?";
}
PlanarWall::Motion wall_motion_from_name(const std::string& n) {
  for (auto m : {PlanarWall::Motion::fixed, PlanarWall::Motion::velocity, PlanarWall::Motion::servo})
    if (n == name(m)) return m;
  throw std::invalid_argument("bulk: a wall's motion is fixed, velocity or servo, got \"" + n + "\"");
}

Vec3 Simulation::momentum() const { return impl_->engine->momentum(); }
Vec3 Simulation::angular_momentum() const { return impl_->engine->angular_momentum(); }

void Simulation::set_velocities(const std::vector<Vec3>& v, const std::vector<Vec3>& w) {
  auto& p = impl_->engine->p;
  if (v.size() != p.size() || w.size() != p.size()) throw std::invalid_argument("bulk: velocity arrays differ in length");
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(std::isfinite(v[i].x) && std::isfinite(v[i].y) && std::isfinite(v[i].z) && std::isfinite(w[i].x) &&
          std::isfinite(w[i].y) && std::isfinite(w[i].z)))
      throw std::invalid_argument("bulk: the velocity and spin of particle " + std::to_string(i) + " (id " +
                                  std::to_string(p.id[i]) + ") must be finite, got v = (" + num(v[i].x) + ", " +
                                  num(v[i].y) + ", " + num(v[i].z) + ") m/s, w = (" + num(w[i].x) + ", " + num(w[i].y) +
                                  ", " + num(w[i].z) + ") rad/s");
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::mobile) p.velocity[i] = v[i], p.spin[i] = w[i];
  impl_->engine->refresh();
}
void Simulation::set_rotation_rate(double omega) {
  if (!std::isfinite(omega)) throw std::invalid_argument("bulk: rotation rate must be finite");
  impl_->engine->set_rotation_rate(omega);
}
void Simulation::set_speed_limit(double limit) {
  if (!(std::isfinite(limit) && limit >= 0.0))
    throw std::invalid_argument("bulk: the speed limit [m/s] must be finite and >= 0 (0: none), got " + num(limit));
  impl_->engine->set_speed_limit(limit);
}
double Simulation::speed_limit() const { return impl_->engine->speed_limit(); }

// ---- snapshot: little-endian binary, layout in bulk/README.md ----
void Simulation::write_snapshot(const std::string& path) const {
  check_health();  // never a NaN in a snapshot
  const auto& e = *impl_->engine;
  const auto contacts = e.contacts();
  const std::string tmp = path + ".part";
  {
    File f(tmp, "wb");
    const char magic[8] = {'M', 'E', 'S', 'O', 'S', 'N', 'A', 'P'};
    std::fwrite(magic, 1, 8, f.f);
    put(f.f, std::uint32_t{3});  // 2: a CRC-32 checksum at the end; 3: the walls' names after the counts
    put(f.f, e.time);
    put(f.f, e.config.geometry.rotation_rate);
    put(f.f, static_cast<std::uint64_t>(e.p.size()));
    put(f.f, static_cast<std::uint64_t>(contacts.size()));
    const std::vector<std::string> walls = e.wall_names();  // wall slot w: a contact's second = -1 - w
    put(f.f, static_cast<std::uint32_t>(walls.size()));
    for (const std::string& w : walls) {
      put(f.f, static_cast<std::uint16_t>(w.size()));
      std::fwrite(w.data(), 1, w.size(), f.f);
    }
    for (std::size_t i = 0; i < e.p.size(); ++i) {
      const double rec[11] = {e.p.position[i].x, e.p.position[i].y, e.p.position[i].z, e.p.velocity[i].x,
                              e.p.velocity[i].y, e.p.velocity[i].z, e.p.spin[i].x, e.p.spin[i].y, e.p.spin[i].z,
                              e.p.radius[i], e.p.density[i]};
      std::fwrite(rec, sizeof(double), 11, f.f);
      put(f.f, static_cast<std::uint8_t>(e.p.kind[i]));
      put(f.f, e.p.id[i]);
    }
    for (const auto& c : contacts) {
      put(f.f, c.first);
      put(f.f, c.second);
      const double rec[8] = {c.force.x, c.force.y, c.force.z, c.branch.x, c.branch.y, c.branch.z, c.overlap,
                             c.normal_force};
      if (std::fwrite(rec, sizeof(double), 8, f.f) != 8) throw std::runtime_error("bulk: write failed: " + path);
    }
  }
  detail::append_checksum(tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("bulk: cannot write " + path);
}

cg::Snapshot cg::read_snapshot(const std::string& path) {
  File f(path, "rb");
  char magic[8];
  if (std::fread(magic, 1, 8, f.f) != 8 || std::memcmp(magic, "MESOSNAP", 8) != 0)
    throw std::invalid_argument("bulk: " + path + " is not a mesocontact snapshot");
  std::uint32_t version = 0;
  get(f.f, version);
  if (version < 1 || version > 3)
    throw std::invalid_argument("bulk: " + path + ": snapshot version " + std::to_string(version) + " is not supported");
  Snapshot s;
  double omega = 0;
  std::uint64_t n = 0, nc = 0;
  get(f.f, s.time), get(f.f, omega), get(f.f, n), get(f.f, nc);
  std::fseek(f.f, 0, SEEK_END);
  const auto size = static_cast<std::uint64_t>(std::ftell(f.f));
  // version 3: the walls' names (u32 count, each u16 length + bytes); before: the ring's three
  std::uint64_t head = 44;
  if (version >= 3) {
    std::fseek(f.f, 44, SEEK_SET);
    std::uint32_t w = 0;
    if (std::fread(&w, 4, 1, f.f) != 1 || w > kMaxWalls)
      throw std::invalid_argument("bulk: " + path + ": its wall table is missing or claims more than " +
                                  std::to_string(kMaxWalls) + " walls");
    head += 4;
    for (std::uint32_t k = 0; k < w; ++k) {
      std::uint16_t len = 0;
      if (std::fread(&len, 2, 1, f.f) != 1 || head + 2 + len > size)
        throw std::invalid_argument("bulk: " + path + ": its wall table runs past the end of the file");
      std::string name(len, '\0');
      if (len && std::fread(name.data(), 1, len, f.f) != len) throw std::runtime_error("bulk: " + path + " truncated");
      s.walls.push_back(name);
      head += 2 + len;
    }
  } else {
    s.walls = {"floor", "inner_cylinder", "outer_cylinder"};
  }
  // refuse counts the file cannot hold before allocating
  const std::uint64_t trailer = version >= 2 ? 4 : 0;
  if (n > size || nc > size || head + n * 93 + nc * 80 + trailer != size)
    throw std::invalid_argument("bulk: " + path + " claims " + std::to_string(n) + " particles and " + std::to_string(nc) +
                                " contacts (" + std::to_string(head + n * 93 + nc * 80 + trailer) + " bytes) but holds " +
                                std::to_string(size) + " bytes");
  if (version >= 2) detail::verified(path, "snapshot");
  std::fseek(f.f, static_cast<long>(head), SEEK_SET);
  for (std::uint64_t i = 0; i < n; ++i) {
    double rec[11];
    std::uint8_t kind = 0;
    std::uint32_t id = 0;
    if (std::fread(rec, sizeof(double), 11, f.f) != 11) throw std::runtime_error("bulk: " + path + " truncated");
    get(f.f, kind), get(f.f, id);
    if (kind > 2) throw std::invalid_argument("bulk: " + path + ": particle kind " + std::to_string(kind) + " is not 0, 1 or 2");
    for (int k = 0; k < 9; ++k)
      if (!std::isfinite(rec[k]))
        throw std::invalid_argument("bulk: " + path + ": particle " + std::to_string(i) + " has a non-finite position, velocity or spin");
    if (!(rec[9] > 0.0 && std::isfinite(rec[9]) && rec[10] > 0.0 && std::isfinite(rec[10])))
      throw std::invalid_argument("bulk: " + path + ": particle " + std::to_string(i) + " has radius " + std::to_string(rec[9]) +
                                  " m and density " + std::to_string(rec[10]) + " kg/m^3 (both must be finite and > 0)");
    s.particles.add({rec[0], rec[1], rec[2]}, rec[9], rec[10], static_cast<Kind>(kind), {rec[3], rec[4], rec[5]},
                    {rec[6], rec[7], rec[8]});
    s.particles.id.back() = id;
  }
  s.contacts.resize(nc);
  for (auto& c : s.contacts) {
    double rec[8];
    get(f.f, c.first), get(f.f, c.second);
    if (std::fread(rec, sizeof(double), 8, f.f) != 8) throw std::runtime_error("bulk: " + path + " truncated");
    c.force = {rec[0], rec[1], rec[2]}, c.branch = {rec[3], rec[4], rec[5]}, c.overlap = rec[6], c.normal_force = rec[7];
    for (double x : rec)
      if (!std::isfinite(x))
        throw std::invalid_argument("bulk: " + path + ": a contact of particles " + std::to_string(c.first) + ", " +
                                    std::to_string(c.second) + " has a non-finite force, branch or overlap");
    if (c.first < 0 || static_cast<std::uint64_t>(c.first) >= n || c.second >= static_cast<std::int64_t>(n) ||
        c.second < -static_cast<std::int64_t>(s.walls.size()))
      throw std::invalid_argument("bulk: " + path + ": a contact refers to particles " + std::to_string(c.first) + ", " +
                                  std::to_string(c.second) + " of " + std::to_string(n));
  }
  return s;
}

void Simulation::write_vtu(const std::string& path) const {
  const auto& p = impl_->engine->p;
  std::ostringstream o;  // written whole (binary_io.hpp)
  o.precision(9);
  const std::size_t n = p.size();
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << n << "\" NumberOfCells=\"" << n << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& x : p.position) o << x.x << ' ' << x.y << ' ' << x.z << '\n';
  o << "</DataArray>\n</Points>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
       "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double a : p.radius) o << a << '\n';
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& v : p.velocity) o << v.x << ' ' << v.y << ' ' << v.z << '\n';
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"angular_velocity_scaled\" format=\"ascii\">\n";
  const double omega = impl_->engine->config.geometry.rotation_rate;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& x = p.position[i];
    const auto& v = p.velocity[i];
    const double r2 = x.x * x.x + x.y * x.y;
    const double w = r2 > 0 ? (x.x * v.y - x.y * v.x) / r2 : 0.0;  // v_phi / r
    o << (omega != 0 ? w / omega : w) << '\n';
  }
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"kind\" format=\"ascii\">\n";
  for (auto k : p.kind) o << static_cast<int>(k) << '\n';
  o << "</DataArray>\n</PointData>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i + 1 << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << "1\n";
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  detail::write_file_atomically(path, o.str());
}

void Simulation::save(const std::string& path) const {
  const auto& e = *impl_->engine;
  detail::CheckpointWriter w;
  detail::write_config(w, e.config);
  w.key("time", e.time);
  w.key("steps", static_cast<double>(e.steps));
  w.section("particles.position", e.p.position);
  w.section("particles.velocity", e.p.velocity);
  w.section("particles.spin", e.p.spin);
  w.section("particles.radius", e.p.radius);
  w.section("particles.density", e.p.density);
  std::vector<std::uint8_t> kind(e.p.size());
  for (std::size_t i = 0; i < kind.size(); ++i) kind[i] = static_cast<std::uint8_t>(e.p.kind[i]);
  w.section("particles.kind", kind);
  w.section("particles.id", e.p.id);
  e.save(w);
  w.write(path);
}

Simulation Simulation::load(const std::string& path, int threads) {
  const detail::CheckpointReader r(path);
  Config c = detail::read_config(r);
  if (threads >= 0) c.threads = threads;
  const std::size_t n = r.count("particles.radius");
  Particles p;
  p.position = r.vectors("particles.position", n);
  p.velocity = r.vectors("particles.velocity", n);
  p.spin = r.vectors("particles.spin", n);
  p.radius = r.doubles("particles.radius", n);
  p.density = r.doubles("particles.density", n);
  for (std::uint8_t k : r.u8("particles.kind", n)) {
    if (k > 2) throw std::runtime_error("bulk: checkpoint " + path + ": a particle kind " + std::to_string(k) + " is not 0, 1 or 2");
    p.kind.push_back(static_cast<Kind>(k));
  }
  p.id = r.u32("particles.id", n);
  auto engine = make_engine(c, p, false);
  engine->time = r.number("time");
  engine->steps = r.integer("steps");
  engine->load(r);
  return Simulation(std::make_unique<Impl>(Impl{std::move(engine)}));
}

std::string name(Geometry::Kind k) {
  switch (k) {
    case Geometry::Kind::open: return "open";
    case Geometry::Kind::box: return "box";
    case Geometry::Kind::ring: return "ring";
  }
  return "?";
}
Geometry::Kind geometry_kind_from_name(const std::string& s) {
  for (auto k : {Geometry::Kind::open, Geometry::Kind::box, Geometry::Kind::ring})
    if (name(k) == s) return k;
  throw std::invalid_argument("geometry kind must be 'open', 'box' or 'ring', got '" + s + "'");
}

// ---- LAMMPS write_data (atom_style sphere) ----
LammpsData read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bulk: cannot open " + path);
  LammpsData out;
  std::string line;
  long natoms = -1;
  struct Atom {
    long id;
    double d, rho, x, y, z;
  };
  std::vector<Atom> atoms;
  std::vector<std::array<double, 7>> vel;  // id vx vy vz wx wy wz
  std::getline(in, line);                  // title
  auto trim = [](std::string s) {
    const auto h = s.find('#');
    if (h != std::string::npos) s.erase(h);
    const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  std::string section;
  while (std::getline(in, line)) {
    const std::string raw = line;
    line = trim(line);
    if (line.empty()) continue;
    std::istringstream s(line);
    if (line.find(" atoms") != std::string::npos && natoms < 0 && section.empty()) {
      s >> natoms;
      continue;
    }
    if (line.find("xlo xhi") != std::string::npos) { s >> out.box[0] >> out.box[1]; continue; }
    if (line.find("ylo yhi") != std::string::npos) { s >> out.box[2] >> out.box[3]; continue; }
    if (line.find("zlo zhi") != std::string::npos) { s >> out.box[4] >> out.box[5]; continue; }
    if (std::isalpha(static_cast<unsigned char>(line[0]))) {
      section = line.substr(0, line.find(' '));
      if (section == "Atoms" && raw.find("sphere") == std::string::npos && raw.find('#') != std::string::npos)
        throw std::runtime_error("bulk: " + path + ": Atoms section is not atom_style sphere");
      continue;
    }
    if (section == "Atoms") {
      Atom a{};
      long type;
      if (!(s >> a.id >> type >> a.d >> a.rho >> a.x >> a.y >> a.z))
        throw std::runtime_error("bulk: " + path + ": cannot read atom line: " + line);
      atoms.push_back(a);
    } else if (section == "Velocities") {
      std::array<double, 7> v{};
      if (!(s >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6]))
        throw std::runtime_error("bulk: " + path + ": cannot read velocity line: " + line);
      vel.push_back(v);
    }
  }
  if (natoms < 0 || static_cast<long>(atoms.size()) != natoms)
    throw std::runtime_error("bulk: " + path + ": expected " + std::to_string(natoms) + " atoms, read " +
                             std::to_string(atoms.size()));
  if (natoms == 0) throw std::runtime_error("bulk: " + path + ": no atoms");
  for (int k = 0; k < 6; k += 2)
    if (!(std::isfinite(out.box[k]) && std::isfinite(out.box[k + 1]) && out.box[k] < out.box[k + 1]))
      throw std::runtime_error("bulk: " + path + ": the box needs finite lo < hi along each axis, got [" +
                               std::to_string(out.box[k]) + ", " + std::to_string(out.box[k + 1]) + "]");
  std::sort(atoms.begin(), atoms.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
  std::sort(vel.begin(), vel.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  if (!vel.empty() && vel.size() != atoms.size())
    throw std::runtime_error("bulk: " + path + ": " + std::to_string(vel.size()) + " velocity lines for " +
                             std::to_string(atoms.size()) + " atoms");
  const bool has_vel = !vel.empty();
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    const Atom& a = atoms[i];
    if (i > 0 && a.id == atoms[i - 1].id) throw std::runtime_error("bulk: " + path + ": atom id " + std::to_string(a.id) + " twice");
    if (has_vel && static_cast<long>(vel[i][0]) != a.id)
      throw std::runtime_error("bulk: " + path + ": the velocities' atom ids differ from the atoms' (atom " +
                               std::to_string(a.id) + ", velocity of " + std::to_string(static_cast<long>(vel[i][0])) + ")");
    if (!(a.d > 0.0 && std::isfinite(a.d) && a.rho > 0.0 && std::isfinite(a.rho)))
      throw std::runtime_error("bulk: " + path + ": atom " + std::to_string(a.id) + " has diameter " + std::to_string(a.d) +
                               " and density " + std::to_string(a.rho) + " (both must be finite and > 0)");
    if (!(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z)))
      throw std::runtime_error("bulk: " + path + ": atom " + std::to_string(a.id) + " has a non-finite position");
    Vec3 v{}, w{};
    if (has_vel) v = {vel[i][1], vel[i][2], vel[i][3]}, w = {vel[i][4], vel[i][5], vel[i][6]};
    if (has_vel)
      for (int k = 1; k < 7; ++k)
        if (!std::isfinite(vel[i][static_cast<std::size_t>(k)]))
          throw std::runtime_error("bulk: " + path + ": atom " + std::to_string(a.id) + " has a non-finite velocity");
    out.particles.add({a.x - out.box[0], a.y - out.box[2], a.z}, 0.5 * a.d, a.rho, Kind::mobile, v, w);
  }
  return out;
}

}  // namespace mesocontact::bulk
