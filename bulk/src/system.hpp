#pragma once
// The DEM engine behind bulk::Simulation, templated on the normal contact model (each type of
// the registry's contact::NormalLaw::Model variant: today SpringDashpotModel, LudingModel for the
// Luding and Walton-Braun laws, and HertzModel; a law added to contact::NormalLaws is
// instantiated here without an edit), the tangential part's model (contact::CoulombFriction,
// MindlinFriction) and the rolling and torsion parts (NoResistance, RollingTorsion:
// contact/contact_forces.hpp), so that the per-contact update inlines. See simulation.hpp for the scheme.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <omp.h>

#include "binary_io.hpp"
#include "checkpoint.hpp"
#include "contact_kernel.hpp"
#include "domain.hpp"
#include "neighbour_list.hpp"
#include "pair_block.hpp"
#include "step_phases.hpp"
#include "walls.hpp"
#include "mesocontact/bulk/simulation.hpp"
#include "mesocontact/contact/normal_law.hpp"
#include "mesocontact/contact/tangential.hpp"

namespace mesocontact::bulk::detail {

// The type-erased interface of Simulation::Impl.
struct Engine {
  virtual ~Engine() = default;
  Config config;
  Particles p;
  double time = 0;
  long steps = 0;
  std::atomic<bool> stop{false};
  virtual void step(long n) = 0;
  virtual std::vector<Vec3> forces() const = 0;
  virtual std::vector<ContactRecord> contacts() const = 0;
  virtual Energies energies() const = 0;
  virtual Vec3 momentum() const = 0;          // of the mobile particles
  virtual Vec3 angular_momentum() const = 0;  // about the origin, spins included
  virtual std::size_t rebuilds() const = 0;
  virtual std::size_t pair_count() const = 0;
  virtual double shortest_contact_time() const = 0;
  virtual std::string pair_kernel() const = 0;
  virtual void save(CheckpointWriter& w) const = 0;
  virtual void load(const CheckpointReader& r) = 0;
  virtual void set_rotation_rate(double omega) = 0;
  virtual void set_speed_limit(double limit) = 0;  // of the mobile particles [m/s]; 0: none
  [[nodiscard]] virtual double speed_limit() const = 0;
  virtual void refresh() = 0;  // after external changes of the kinematics
  virtual std::vector<std::string> wall_names() const = 0;
  virtual std::vector<WallState> walls() const = 0;
  virtual void set_plane(std::size_t k, const PlanarWall& plane) = 0;
};

template <class Model, class Friction, class Resist>
class System final : public Engine {
 public:
  using NState = typename Model::State;
  using History = ContactHistory<NState, Friction, Resist>;  // the parts' states (contact_kernel.hpp)
  struct Pair {
    std::uint32_t i = 0, j = 0;
    Image image;
    History h;
  };

  // fresh = false: the state comes from a checkpoint next (load), nothing is wrapped or built.
  System(const Config& c, const Particles& particles, const Model& model, const Friction& friction, const Resist& resist,
         bool fresh = true)
      : model_(model), domain_(c.geometry), friction_(friction), friction_on_(friction.active()), resist_(resist) {
    config = c;
    p = particles;
    if (p.id.size() != p.size()) {
      p.id.resize(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = static_cast<std::uint32_t>(i);
    }
    wall_bodies_ = Wall::of(c.geometry);
    geometry_walls_ = static_cast<int>(wall_bodies_.size());
    for (const PlanarWall& w : c.planes) wall_bodies_.push_back(Wall::plane(w));
    // per-particle wall slots: at least the three of the ring (so that every earlier checkpoint
    // reads), one per wall beyond
    slots_ = std::max(3, wall_count());
    radial_walls_ = false;
    for (const Wall& w : wall_bodies_) radial_walls_ = radial_walls_ || w.needs_radial();
    // each wall's contact model: the run's, or a plane's own (of the same kinds: validated before)
    wall_laws_.assign(wall_bodies_.size(), WallLaw{model_, friction_, friction_on_, resist_});
    for (std::size_t k = 0; k < c.planes.size(); ++k)
      wall_laws_[static_cast<std::size_t>(geometry_walls_) + k] = wall_law_of(c.planes[k]);
    const std::size_t n = p.size();
    mass_.resize(n), inv_mass_.resize(n), inv_inertia_.resize(n);
    double amax = 0, asum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = p.radius[i];
      const double m = 4.0 / 3.0 * std::numbers::pi * a * a * a * p.density[i];
      mass_[i] = m;
      const bool mobile = p.kind[i] == Kind::mobile;
      inv_mass_[i] = mobile ? 1.0 / m : 0.0;
      inv_inertia_[i] = mobile ? 1.0 / (0.4 * m * a * a) : 0.0;
      amax = std::max(amax, a);
      asum += a;
    }
    max_radius_ = amax;
    if (config.skin <= 0.0) config.skin = n ? 0.2 * asum / static_cast<double>(n) : 0.0;
    cutoff_ = 2.0 * max_radius_ + config.skin;
    check_domain();
    // the vector pair pass where the CPU has one and the contacts have no rolling or torsion part
    // (theirs are scalar only); the scalar kernel otherwise, and with MESOCONTACT_SIMD=off
    // (and a tangential model with a kernel in pair_lanes.cpp: LaneKernels)
    if constexpr (!Resist::enabled && kFrictionOnLanes) lanes_ = lane_kernels();
    force_.assign(n, {});
    torque_.assign(n, {});
    walls_.assign(n * slots_, History{model_.far_apart(), Friction::History::fresh()});
    wall_force_.assign(n * slots_, {});
    wall_normal_.assign(n * slots_, 0.0);
    if (!fresh) return;
    wrap_all();
    rebuild();
    // The forces at t = 0. The normal laws' states take the overlaps at t = 0 (an idempotent
    // update: a contact present at the start was loaded to its overlap); the springs of the parts
    // start at zero and take their first increment at step 1, as LAMMPS's set-up does.
    compute_forces();
    for (Pair& q : pairs_) q.h.spring = Friction::History::fresh(), q.h.resist = {};
    for (History& h : walls_) h.spring = Friction::History::fresh(), h.resist = {};
  }

  // ---- time stepping ----
  // One parallel region for all `count` steps (velocity Verlet, simulation.hpp). A step is three
  // phases of ranges (step_phases.hpp): the drift of each particle range, the forces of each pair
  // range into its accumulator, and the completion of each particle range (the pair ranges'
  // sums in range order, the walls, the second half-kick). Each thread claims its own range
  // first, so that a thread's particles stay in its core's cache from phase to phase, and takes
  // over a range another thread has not started (another process holds that core). The thread
  // that completes a phase does what lies between phases: after the drift, the neighbour
  // rebuild (when a particle moved by half the skin) and the planes' motion; after the
  // particles, the planes' servo and the clock. The bits depend only on the ranges (each
  // particle's update is its own; the accumulators are summed in range order): the same for a
  // given thread count, whichever thread ran which range.
  void step(long count) override {
    if (count <= 0 || stop.load(std::memory_order_relaxed)) return;
    const double dt = config.time_step;
    const bool planes = !config.planes.empty();
    const int nt = std::max(1, threads());
    split_particles(nt);  // O(n): the kinds may have moved (a sort, a checkpoint)
    prepare_pair_split();
    std::vector<unsigned char> moved(static_cast<std::size_t>(nt), 0);  // per particle range
    StepPhases phases(nt);
    std::exception_ptr error;
    bool halt = false;
    // phase ph = 1, 2, ...: step (ph - 1) / 3 of this call, part (ph - 1) % 3
    auto open_next = [&](std::uint64_t ph) {
      const long s = static_cast<long>((ph - 1) / 3);
      switch ((ph - 1) % 3) {
        case 0: {  // the drift is done
          bool far = false;
          for (unsigned char m : moved) far = far || m != 0;
          try {
            if (far) {
              wrap_all();
              rebuild();
              split_particles(nt);  // the sort reorders the kinds
              prepare_pair_split();
            }
            if (planes) advance_planes(dt);  // to where they are at t + dt, as the particles
          } catch (...) {
            error = std::current_exception();
            phases.open(StepPhases::kEnd);
            return;
          }
          break;
        }
        case 1: halt = stop.load(std::memory_order_relaxed); break;  // the pairs are done
        default:  // the particles are done: the step is
          if (planes) servo_planes();  // their velocities for the next step
          time += dt, ++steps;
          if (halt || s + 1 == count) {
            phases.open(StepPhases::kEnd);
            return;
          }
      }
      phases.open(ph + 1);
    };
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      for (std::uint64_t ph = phases.phase(); ph != StepPhases::kEnd; ph = phases.wait_past(ph)) {
        const auto part = (ph - 1) % 3;
        const int ranges = part == 1 ? static_cast<int>(accumulators_.size()) : nt;
        for (int k; (k = phases.claim(ph, ranges, t)) >= 0;) {
          const auto r = static_cast<std::size_t>(k);
          if (part == 0) moved[r] = drift(particle_split_[r], particle_split_[r + 1], dt);
          else if (part == 1) pair_pass(r);
          else particle_pass(particle_split_[r], particle_split_[r + 1], true);  // with the second half-kick
          if (phases.done(ranges)) open_next(ph);
        }
      }
    }
    if (error) std::rethrow_exception(error);
  }

  std::vector<Vec3> forces() const override { return force_; }
  std::size_t rebuilds() const override { return rebuilds_; }
  std::size_t pair_count() const override { return pairs_.size(); }
  void set_rotation_rate(double omega) override {
    config.geometry.rotation_rate = omega;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::glued_rotating) {
        p.velocity[i] = {-omega * p.position[i].y, omega * p.position[i].x, 0.0};
        p.spin[i] = {0.0, 0.0, omega};
      }
  }
  void set_speed_limit(double limit) override { speed_limit_ = limit; }
  [[nodiscard]] double speed_limit() const override { return speed_limit_; }
  void refresh() override { compute_forces_only(); }
  std::string pair_kernel() const override { return lanes_ ? lanes_->name : "scalar"; }

  double shortest_contact_time() const override {
    // pi sqrt(m_r / k) for the lightest pair on the stiffest branch; a wall contact has m_r = m.
    double mmin = INFINITY;
    int mobile = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::mobile) mmin = std::min(mmin, mass_[i]), ++mobile;
    if (mobile == 0) return INFINITY;
    const double mr = mmin / 2.0;
    double amin = INFINITY;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::mobile) amin = std::min(amin, p.radius[i]);
    auto contact_time = [&](const Model& m) {
      if constexpr (contact::PiecewiseLinear<Model>) {
        return std::numbers::pi * std::sqrt(mr / m.elastic().stiffest_stiffness());
      } else {
        // Hertz: the contact is shortest for the fastest impact (config.max_impact_speed) of the
        // lightest pair with the smallest radius: pi sqrt(m_r / (f/d at the elastic d_max))
        const Model small = m.for_reduced_radius(amin);
        return std::numbers::pi * std::sqrt(mr / small.characteristic_stiffness(mr, config.max_impact_speed));
      }
    };
    double tc = contact_time(model_);
    for (std::size_t w = static_cast<std::size_t>(geometry_walls_); w < wall_laws_.size(); ++w)  // a wall's own law
      tc = std::min(tc, contact_time(wall_laws_[w].model));
    return tc;
  }

  // ---- walls ----
 public:
  std::vector<std::string> wall_names() const override {
    static const char* const kinds[] = {"floor", "inner_cylinder", "outer_cylinder"};
    std::vector<std::string> out;
    for (int w = 0; w < wall_count(); ++w)
      out.push_back(w < geometry_walls_ ? kinds[static_cast<int>(wall_bodies_[static_cast<std::size_t>(w)].kind())]
                                        : config.planes[static_cast<std::size_t>(w - geometry_walls_)].name);
    return out;
  }
  std::vector<WallState> walls() const override {
    const auto names = wall_names();
    std::vector<WallState> out(names.size());
    for (int w = 0; w < wall_count(); ++w) {
      WallState& s = out[static_cast<std::size_t>(w)];
      s.name = names[static_cast<std::size_t>(w)];
      const bool plane = w >= geometry_walls_;
      if (plane) {
        const PlanarWall& pl = config.planes[static_cast<std::size_t>(w - geometry_walls_)];
        s.point = pl.point, s.velocity = pl.velocity;
      }
      for (std::size_t i = 0; i < p.size(); ++i) {
        const std::size_t slot = i * static_cast<std::size_t>(slots_) + static_cast<std::size_t>(w);
        if (wall_normal_[slot] == 0.0 && wall_force_[slot].x == 0.0 && wall_force_[slot].y == 0.0 &&
            wall_force_[slot].z == 0.0)
          continue;
        Vec3 nrm;
        const double d = wall_overlap(i, w, Radial::of(p.position[i]), nrm);
        const Vec3 xc = p.position[i] + (p.radius[i] - 0.5 * d) * nrm;  // the contact point
        const Vec3 f = -1.0 * wall_force_[slot];  // on the wall
        s.force += f;
        s.torque += cross(xc - s.point, f);
        s.normal_force += wall_normal_[slot];
        ++s.contacts;
      }
    }
    return out;
  }
  void set_plane(std::size_t k, const PlanarWall& plane) override {
    const std::size_t w = static_cast<std::size_t>(geometry_walls_) + k;
    if (plane.law != config.planes.at(k).law) {  // another law of the same kinds (validated before): the
      wall_laws_[w] = wall_law_of(plane);          // contacts' histories keep their layout and carry on
      servo_k_ = 0.0;                              // the servo's k and t_c again, from the new law
    }
    config.planes[k] = plane;
    wall_bodies_[w].move_to(plane);
  }

 private:
  // Each moving plane advances by its velocity over the step (before the step's forces).
  void advance_planes(double dt) {
    for (std::size_t k = 0; k < config.planes.size(); ++k) {
      PlanarWall& pl = config.planes[k];
      if (pl.motion == PlanarWall::Motion::fixed) continue;
      pl.point += dt * pl.velocity;
      wall_bodies_[static_cast<std::size_t>(geometry_walls_) + k].move_to(pl);
    }
  }
  // Each servo plane's velocity from the force the particles exert now (the control law of
  // PlanarWall, simulation.hpp).
  void servo_planes() {
    // the particles' normal forces on every servo plane, summed in one pass over the particles
    // (each plane's sum in particle order, as a pass per plane would add them)
    servo_sum_.clear();
    for (std::size_t k = 0; k < config.planes.size(); ++k)
      if (config.planes[k].motion == PlanarWall::Motion::servo) servo_sum_.push_back({k, 0.0, 0});
    if (servo_sum_.empty()) return;
    const std::size_t slots = static_cast<std::size_t>(slots_), first = static_cast<std::size_t>(geometry_walls_);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double* fn = &wall_normal_[i * slots + first];
      for (ServoSum& s : servo_sum_) s.force += fn[s.plane], s.touching += fn[s.plane] != 0.0;
    }
    for (const ServoSum& s : servo_sum_) {
      const std::size_t k = s.plane;
      PlanarWall& pl = config.planes[k];
      const std::size_t w = first + k;
      const double f = s.force;
      const int touching = s.touching;
      if (!(servo_k_ > 0.0)) servo_k_ = servo_stiffness(), contact_time_ = shortest_contact_time();
      const double tau = pl.response_time > 0.0 ? pl.response_time : 20.0 * contact_time_;
      // at most the smallest radius per response time; touching nothing, it approaches at that speed
      const double u_max = smallest_radius_ / tau;
      double u = touching > 0 ? (pl.target_force - f) / (servo_k_ * touching * tau)
                              : (pl.target_force > 0.0 ? u_max : pl.target_force < 0.0 ? -u_max : 0.0);
      u = std::clamp(u, -u_max, u_max);
      pl.velocity = u * pl.normal;
      wall_bodies_[w].move_to(pl);
    }
  }
  // k of the servo's gain: the stiffest contact stiffness, m_r,min (pi/t_c)^2 (what the time
  // step is checked against).
  [[nodiscard]] double servo_stiffness() {
    double mmin = INFINITY;
    smallest_radius_ = INFINITY;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::mobile) mmin = std::min(mmin, mass_[i]), smallest_radius_ = std::min(smallest_radius_, p.radius[i]);
    const double tc = shortest_contact_time();
    return 0.5 * mmin * std::pow(std::numbers::pi / tc, 2);
  }

 public:
  // ---- observables ----
  std::vector<ContactRecord> contacts() const override {
    std::vector<ContactRecord> out;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const Pair& q = pairs_[k];
      if (q.h.normal.phase == Model::Phase::apart) continue;
      Vec3 rel;
      const double d = overlap(q, rel);
      out.push_back({q.i, q.j, pair_force_[k], rel, d, pair_normal_[k]});
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int w = 0; w < wall_count(); ++w) {
        const std::size_t slot = i * slots_ + static_cast<std::size_t>(w);
        if (walls_[slot].normal.phase == Model::Phase::apart) continue;
        Vec3 nrm;
        const double d = wall_overlap(i, w, Radial::of(p.position[i]), nrm);
        out.push_back({static_cast<std::int64_t>(i), -1 - w, wall_force_[slot], (p.radius[i] - d) * nrm, d,
                       wall_normal_[slot]});
      }
    return out;
  }

  Vec3 momentum() const override {
    Vec3 m{};
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::mobile) m += mass_[i] * p.velocity[i];
    return m;
  }
  Vec3 angular_momentum() const override {
    Vec3 l{};
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::mobile)
        l += mass_[i] * cross(p.position[i], p.velocity[i]) + (1.0 / inv_inertia_[i]) * p.spin[i];
    return l;
  }

  Energies energies() const override {
    Energies e;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::mobile) continue;
      e.kinetic += 0.5 * mass_[i] * dot(p.velocity[i], p.velocity[i]) +
                   0.5 / inv_inertia_[i] * dot(p.spin[i], p.spin[i]);
      e.gravitational -= mass_[i] * dot(config.gravity, p.position[i]);
    }
    for (const Pair& q : pairs_) {
      if (q.h.normal.phase == Model::Phase::apart) continue;
      Vec3 rel;
      const double d = overlap(q, rel);
      e.elastic += pair_model(q.i, q.j).potential(q.h.normal, d);
      e.elastic += 0.5 * friction_.stiffness_at(reduced_radius(p.radius[q.i], p.radius[q.j]), d) * dot(q.h.spring, q.h.spring);
      e.elastic += resistance_energy(q.h, resist_, friction_, p.radius[q.i], p.radius[q.j], d);
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int w = 0; w < wall_count(); ++w) {
        const History& h = walls_[i * slots_ + static_cast<std::size_t>(w)];
        if (h.normal.phase == Model::Phase::apart) continue;
        Vec3 nrm;
        const double d = wall_overlap(i, w, Radial::of(p.position[i]), nrm);
        const WallLaw& wl = wall_laws_[static_cast<std::size_t>(w)];
        e.elastic += wall_model(i, w).potential(h.normal, d) +
                     0.5 * wl.friction.stiffness_at(p.radius[i], d) * dot(h.spring, h.spring) + resistance_energy(h, wl.resist, wl.friction, p.radius[i], 0.0, d);
      }
    return e;
  }

  // ---- checkpoint ----
  // The engine's state by name (checkpoint.hpp): the neighbour list's pairs with their images
  // and histories (the fields the law declares, as doubles), the walls' histories, the last
  // forces (velocity Verlet's next half-kick needs them) and the reference positions of the list.
  static constexpr auto kFields = Model::history_fields;
  static std::string field_names() {
    std::string s;
    for (const char* f : kFields) {
      if (!s.empty()) s += ',';
      s += f;
    }
    return s;
  }
  void save(CheckpointWriter& w) const override {
    constexpr std::size_t nf = kFields.size();
    w.key("history", field_names());
    w.key("rebuilds", static_cast<double>(rebuilds_));
    w.section("list.reference_position", ref_position_);
    std::vector<std::uint32_t> pi(pairs_.size()), pj(pairs_.size());
    std::vector<std::int8_t> ia(pairs_.size()), ib(pairs_.size());
    std::vector<double> ph(pairs_.size() * nf);
    std::vector<Vec3> ps(pairs_.size());
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const Pair& q = pairs_[k];
      pi[k] = q.i, pj[k] = q.j, ia[k] = q.image.a, ib[k] = q.image.b, ps[k] = q.h.spring;
      Model::save_history(q.h.normal, ph.data() + k * nf);
    }
    w.section("pair.i", pi), w.section("pair.j", pj), w.section("pair.image_a", ia), w.section("pair.image_b", ib);
    w.section("pair.history", ph), w.section("pair.spring", ps);
    std::vector<double> wh(walls_.size() * nf);
    std::vector<Vec3> ws(walls_.size());
    for (std::size_t k = 0; k < walls_.size(); ++k) Model::save_history(walls_[k].normal, wh.data() + k * nf), ws[k] = walls_[k].spring;
    w.section("wall.history", wh), w.section("wall.spring", ws);
    if constexpr (Resist::enabled) {  // the rolling and torsion springs, by their parts' history fields
      std::vector<Vec3> pr(pairs_.size()), wr(walls_.size());
      std::vector<double> po(pairs_.size()), wo(walls_.size());
      for (std::size_t k = 0; k < pairs_.size(); ++k) pr[k] = pairs_[k].h.resist.rolling, po[k] = pairs_[k].h.resist.torsion;
      for (std::size_t k = 0; k < walls_.size(); ++k) wr[k] = walls_[k].resist.rolling, wo[k] = walls_[k].resist.torsion;
      w.section("pair.rolling", pr), w.section("pair.torsion", po);
      w.section("wall.rolling", wr), w.section("wall.torsion", wo);
    }
    w.section("force", force_), w.section("torque", torque_);
    w.section("pair.force", pair_force_), w.section("pair.normal_force", pair_normal_);
    w.section("wall.force", wall_force_), w.section("wall.normal_force", wall_normal_);
  }
  void load(const CheckpointReader& r) override {
    constexpr std::size_t nf = kFields.size();
    if (r.text("history") != field_names())
      throw std::runtime_error("bulk: checkpoint: the contact history holds " + r.text("history") + ", this law declares " +
                               field_names());
    const std::size_t n = p.size(), np = r.count("pair.i");
    rebuilds_ = static_cast<std::size_t>(r.integer("rebuilds"));
    ref_position_ = r.vectors("list.reference_position", n);
    const auto pi = r.u32("pair.i", np), pj = r.u32("pair.j", np);
    const auto ia = r.i8("pair.image_a", np), ib = r.i8("pair.image_b", np);
    const auto ph = r.doubles("pair.history", np * nf);
    const auto ps = r.vectors("pair.spring", np);
    pairs_.resize(np);
    for (std::size_t k = 0; k < np; ++k) {
      if (pi[k] >= n || pj[k] >= n) throw std::runtime_error("bulk: checkpoint corrupt (pair " + std::to_string(k) + " index)");
      pairs_[k] = {pi[k], pj[k], Image{ia[k], ib[k]}, History{Model::restore_history(ph.data() + k * nf), ps[k]}};
    }
    const auto wh = r.doubles("wall.history", n * slots_ * nf);
    const auto ws = r.vectors("wall.spring", n * slots_);
    walls_.resize(n * slots_);
    for (std::size_t k = 0; k < walls_.size(); ++k) walls_[k] = {Model::restore_history(wh.data() + k * nf), ws[k]};
    if constexpr (Resist::enabled) {
      if (!r.has_section("pair.rolling"))
        throw std::runtime_error("bulk: checkpoint: the law has rolling or torsion resistance, the checkpoint holds no "
                                 "rolling and torsion springs (pair.rolling)");
      const auto pr = r.vectors("pair.rolling", np), wr = r.vectors("wall.rolling", n * slots_);
      const auto po = r.doubles("pair.torsion", np), wo = r.doubles("wall.torsion", n * slots_);
      for (std::size_t k = 0; k < np; ++k) pairs_[k].h.resist = {pr[k], po[k]};
      for (std::size_t k = 0; k < walls_.size(); ++k) walls_[k].resist = {wr[k], wo[k]};
    }
    force_ = r.vectors("force", n), torque_ = r.vectors("torque", n);
    pair_force_ = r.vectors("pair.force", np), pair_normal_ = r.doubles("pair.normal_force", np);
    wall_force_ = r.vectors("wall.force", n * slots_), wall_normal_ = r.doubles("wall.normal_force", n * slots_);
    spans_pairs_ = static_cast<std::size_t>(-1);
  }

 private:
  struct Accumulator {
    std::vector<Vec3> force, torque;  // for the particles [lo, hi]
    std::size_t lo = 0, hi = 0, begin = 0, end = 0;  // particle span, pair range
    std::unique_ptr<PairBlock> block;  // the vector pair pass's (pair_block.hpp), where it runs
  };

  // threads = 0 (automatic): all cores, except below kSerialBelow particles, where a step
  // takes tens of microseconds and the three phase hand-overs per step (step_phases.hpp)
  // would dominate. An explicit thread count is always used as given.
  static constexpr std::size_t kSerialBelow = 1000;
  [[nodiscard]] int threads() const {
    if (config.threads > 0) return config.threads;
    return p.size() < kSerialBelow ? 1 : omp_get_max_threads();
  }

  void check_domain() const {
    const Geometry& g = config.geometry;
    if (g.kind == Geometry::Kind::box) {
      if (!(g.length_x >= cutoff_ && g.length_y >= cutoff_))
        throw std::invalid_argument("bulk: the periodic box (" + std::to_string(g.length_x) + " x " +
                                    std::to_string(g.length_y) + " m) must be at least one neighbour cutoff " +
                                    std::to_string(cutoff_) + " m (2 a_max + skin) wide");
    }
    if (g.kind == Geometry::Kind::ring) {
      if (!(g.wedge_angle > 0.0 && g.wedge_angle <= std::numbers::pi) && !g.full_ring())
        throw std::invalid_argument("bulk: the wedge angle must be in (0, pi] (a periodic wedge) or 2 pi (the full ring), got " +
                                    std::to_string(g.wedge_angle));
      const double chord = g.full_ring() ? INFINITY : 2.0 * g.inner_radius * std::sin(0.5 * g.wedge_angle);
      if (!(chord >= cutoff_))
        throw std::invalid_argument("bulk: the wedge is too thin at the inner cylinder: chord 2 R_i sin(Theta/2) = " +
                                    std::to_string(chord) + " m must be at least the neighbour cutoff " +
                                    std::to_string(cutoff_) + " m (2 a_max + skin); widen the wedge or move R_i out");
      if (!(g.inner_radius > 0 && g.inner_radius < g.split_radius && g.split_radius < g.outer_radius))
        throw std::invalid_argument("bulk: the ring needs 0 < R_i < R_s < R_o");
    }
  }

  // The law for this pair: the Luding law's d_max^p scales with r12 = 2 a_i a_j/(a_i + a_j)
  // (eq. 3.11); a spring-dashpot has no length scale and is used as it is.
  static constexpr bool kLengthScale = !std::is_same_v<Model, contact::SpringDashpotModel>;
  [[nodiscard]] MESOCONTACT_HOT_INLINE auto pair_model(std::uint32_t i, std::uint32_t j) const
      -> std::conditional_t<kLengthScale, Model, const Model&> {
    if constexpr (kLengthScale) {
      const double a = p.radius[i], b = p.radius[j];
      return model_.for_reduced_radius(2.0 * a * b / (a + b));
    } else {
      (void)i, (void)j;
      return model_;
    }
  }
  // The law of particle i's contact with wall w (the wall's own or the run's).
  [[nodiscard]] auto wall_model(std::size_t i, int w) const -> std::conditional_t<kLengthScale, Model, const Model&> {
    const Model& m = wall_laws_[static_cast<std::size_t>(w)].model;
    if constexpr (kLengthScale) return m.for_reduced_radius(2.0 * p.radius[i]);
    else return (void)i, m;
  }

  // Overlap of a listed pair and its branch vector rel = x_j (through the image) - x_i.
  [[nodiscard]] double overlap(const Pair& q, Vec3& rel) const {
    rel = domain_.apply(q.image, p.position[q.j]) - p.position[q.i];
    return p.radius[q.i] + p.radius[q.j] - norm(rel);
  }

  // Overlap with wall w and the unit normal from the particle towards the wall (rad is
  // only read for the cylinders).
  [[nodiscard]] double wall_overlap(std::size_t i, int w, const Radial& rad, Vec3& n) const {
    return wall_bodies_[static_cast<std::size_t>(w)].overlap(p.position[i], p.radius[i], rad, n);
  }
  [[nodiscard]] int wall_count() const { return static_cast<int>(wall_bodies_.size()); }

  // ---- neighbour list ----
  void wrap_all() {
    wrapped_.assign(p.size(), Image{});
    if (!domain_.periodic()) return;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Image m = domain_.wrap(p.position[i]);
      if (m.identity()) continue;
      wrapped_[i] = m;
      p.velocity[i] = domain_.rotate(m, p.velocity[i]);
      p.spin[i] = domain_.rotate(m, p.spin[i]);
      force_[i] = domain_.rotate(m, force_[i]);
      torque_[i] = domain_.rotate(m, torque_[i]);
      for (int w = 0; w < slots_; ++w) {
        History& h = walls_[i * slots_ + static_cast<std::size_t>(w)];
        h = h.in_frame(domain_, m);
      }
    }
    // Pair histories: the image index and the frame of the spring follow the wrap (domain.hpp).
    for (Pair& q : pairs_) {
      const Image mi = wrapped_[q.i], mj = wrapped_[q.j];
      if (mi.identity() && mj.identity()) continue;
      q.image.a = static_cast<std::int8_t>(q.image.a + mi.a - mj.a);
      q.image.b = static_cast<std::int8_t>(q.image.b + mi.b - mj.b);
      q.h = q.h.in_frame(domain_, mi);
    }
  }

  // Reorders every per-particle array by linked cell (z, y, x) so that neighbours sit
  // close in memory; pair keys and springs follow (a pair whose order flips sees the
  // spring from the other side: xi_j = -R^-1 xi_i, and the inverse image).
  void sort_particles() {
    const std::size_t n = p.size();
    const std::vector<std::uint32_t> order = NeighbourList::cell_order(p.position, cutoff_);
    std::vector<std::uint32_t> where(n);
    for (std::size_t k = 0; k < n; ++k) where[order[k]] = static_cast<std::uint32_t>(k);
    auto permute = [&](auto& v) {
      auto old = v;
      for (std::size_t k = 0; k < n; ++k) v[k] = old[order[k]];
    };
    permute(p.position), permute(p.velocity), permute(p.spin), permute(p.radius), permute(p.density);
    permute(p.kind), permute(p.id), permute(mass_), permute(inv_mass_), permute(inv_inertia_);
    permute(force_), permute(torque_);
    if (ref_position_.size() == n) permute(ref_position_);
    {
      auto old = walls_;
      auto old_f = wall_force_;
      auto old_n = wall_normal_;
      for (std::size_t k = 0; k < n; ++k)
        for (int w = 0; w < slots_; ++w) {
          const std::size_t a = k * slots_ + static_cast<std::size_t>(w), b = order[k] * slots_ + static_cast<std::size_t>(w);
          walls_[a] = old[b], wall_force_[a] = old_f[b], wall_normal_[a] = old_n[b];
        }
    }
    for (Pair& q : pairs_) {
      q.i = where[q.i];
      q.j = where[q.j];
      if (q.i > q.j) {
        const Image back{static_cast<std::int8_t>(-q.image.a), static_cast<std::int8_t>(-q.image.b)};
        q.h = q.h.from_other_side(domain_, q.image);
        std::swap(q.i, q.j);
        q.image = back;
      }
    }
    std::sort(pairs_.begin(), pairs_.end(), pair_key_less<Pair>);
  }

  void rebuild() {
    if (rebuilds_ % 16 == 0) sort_particles();
    ++rebuilds_;
    // the candidates of neighbour_list.hpp, each with a fresh history, sorted by (i, j, image)
    const std::vector<Candidate>& found =
        neighbours_.build(p.position, p.radius, p.kind, domain_, cutoff_, config.skin, time);
    std::vector<Pair> fresh;
    fresh.reserve(found.size());
    for (const Candidate& c : found) fresh.push_back({c.i, c.j, c.image, History{model_.far_apart(), Friction::History::fresh()}});
    // carry the history over (both lists sorted by the same key)
    std::size_t o = 0;
    for (Pair& q : fresh) {
      while (o < pairs_.size() && pair_key_less(pairs_[o], q)) ++o;
      if (o < pairs_.size() && !pair_key_less(q, pairs_[o])) q.h = pairs_[o].h;
    }
    pairs_.swap(fresh);
    spans_pairs_ = static_cast<std::size_t>(-1);
    ref_position_ = p.position;
    pair_force_.assign(pairs_.size(), {});
    pair_normal_.assign(pairs_.size(), 0.0);
  }

  // The rolling and torsion springs' energy, 1/2 k_r |xi_r|^2 + 1/2 k_o s^2 [J], of a contact of
  // radii ai, aj (aj = 0: a wall) at overlap d with the tangential model fr (k_o may be its).
  [[nodiscard]] static double resistance_energy(const History& h, const Resist& rs, const Friction& fr, double ai,
                                                double aj, double d) {
    if constexpr (Resist::enabled) {
      return 0.5 * rs.rolling.stiffness * dot(h.resist.rolling, h.resist.rolling) +
             0.5 * rs.torsion_at(fr, ai, aj, d).stiffness * h.resist.torsion * h.resist.torsion;
    } else {
      (void)h, (void)rs, (void)fr, (void)ai, (void)aj, (void)d;
      return 0.0;
    }
  }

  // ---- forces ----
  // One contact (contact/contact_forces.hpp), in the frame of its first particle.
  // `fr`, `on`, `dt`: the tangential model, whether it acts, the time step, as local copies in
  // the pair loop (read through `this` they are reloaded after every force store, which may alias).
  // `spin_j`: the second body's rotation as the rolling and torsion parts see it (a wall's Omega z).
  MESOCONTACT_HOT_INLINE void contact_force(const Friction& fr, bool on, const Resist& rs, double dt, const Model& m,
                                            History& h, const Vec3& rel, double ai, double aj, const Vec3& vi,
                                            const Vec3& wi, const Vec3& vj, const Vec3& wj, const Vec3& spin_j,
                                            Vec3& f_on_i, Vec3& t_on_i, Vec3& t_on_j, double& fn_out) const {
    const ContactForces f = contact_forces(m, fr, on, rs, dt, h, Kinematics{rel, ai, aj, vi, wi, vj, wj, spin_j});
    f_on_i = f.on_i, t_on_i = f.torque_i, t_on_j = f.torque_j, fn_out = f.normal;
  }

  // The pairs [begin, end) of one thread. Pairs are sorted by their first particle, whose
  // force and torque stay in registers until it changes.
  template <bool Rotating>
  void pair_range(std::size_t begin, std::size_t end, Vec3* F, Vec3* T, bool adhesive_range) {
    const Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    const Vec3* w = p.spin.data();
    const double* radius = p.radius.data();
    const Friction fr = friction_;
    const bool on = friction_on_;
    const double dt = config.time_step;
    RunningSum run{begin < end ? pairs_[begin].i : 0, {}, {}};
    for (std::size_t k = begin; k < end; ++k) {
      Pair& q = pairs_[k];
      next_first(q, F, T, run);
      const Vec3 rel = domain_.apply(q.image, x[q.j]) - x[q.i];
      const double ai = radius[q.i], aj = radius[q.j];
      const double sum = ai + aj;
      // A pair apart is left as it is: its springs, force and normal force are zero since the step
      // it parted (contact_forces zeroes them where d <= 0; a new pair starts with zeros).
      if (dot(rel, rel) >= sum * sum && q.h.normal.phase == Model::Phase::apart && !adhesive_range) continue;
      Vec3 f, ti, tj;
      double fn;
      if constexpr (Rotating) {
        const Vec3 wj = domain_.rotate(q.image, w[q.j]);
        contact_force(fr, on, resist_, dt, pair_model(q.i, q.j), q.h, rel, ai, aj, v[q.i], w[q.i],
                      domain_.rotate(q.image, v[q.j]), wj, wj, f, ti, tj, fn);
      } else {
        contact_force(fr, on, resist_, dt, pair_model(q.i, q.j), q.h, rel, ai, aj, v[q.i], w[q.i], v[q.j], w[q.j], w[q.j], f,
                      ti, tj, fn);
      }
      add_pair<Rotating>(q, f, ti, tj, F, T, run);
      pair_force_[k] = f;
      pair_normal_[k] = fn;
    }
    if (begin < end) finish(run, F, T);
  }

  // The first particle's force and torque while its pairs come (pairs are sorted by it).
  struct RunningSum {
    std::uint32_t current = 0;
    Vec3 force{}, torque{};
  };
  // Where pair q starts the pairs of another first particle, the running sum goes into F and T.
  MESOCONTACT_HOT_INLINE static void next_first(const Pair& q, Vec3* F, Vec3* T, RunningSum& run) {
    if (q.i != run.current) finish(run, F, T), run = {q.i, {}, {}};
  }
  MESOCONTACT_HOT_INLINE static void finish(const RunningSum& run, Vec3* F, Vec3* T) {
    F[run.current] += run.force;
    T[run.current] += run.torque;
  }
  // Adds pair q's force f on its first body and the torques ti, tj on both, in pair order (both
  // kernels): the second body's at once (turned back from q's image), the first's into the sum.
  template <bool Rotating>
  MESOCONTACT_HOT_INLINE void add_pair(const Pair& q, const Vec3& f, const Vec3& ti, const Vec3& tj, Vec3* F, Vec3* T,
                                       RunningSum& run) const {
    if constexpr (Rotating) {
      F[q.j] -= domain_.rotate_back(q.image, f);
      T[q.j] += domain_.rotate_back(q.image, tj);
    } else {
      F[q.j] -= f;
      T[q.j] += tj;
    }
    run.force += f;
    run.torque += ti;
  }

  // The vector pair pass over the pairs [begin, end) of one thread: the same contacts, forces and
  // sums as pair_range (the reference), its arithmetic on lanes (pair_block.hpp). The touching
  // pairs are gathered into a block; the kernels evaluate the geometry, the engine each pair's
  // normal law (the law's own code), the kernels the tangential part and the torques; the forces
  // are then added in pair order, as pair_range adds them.
  template <bool Rotating>
  void pair_range_lanes(std::size_t begin, std::size_t end, Vec3* F, Vec3* T, bool adhesive_range, PairBlock& b) {
    const Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    const Vec3* w = p.spin.data();
    const double* radius = p.radius.data();
    RunningSum sum{begin < end ? pairs_[begin].i : 0, {}, {}};
    auto put = [&](PairBlock::Columns& c, std::size_t l, const Vec3& u) { c[0][l] = u.x, c[1][l] = u.y, c[2][l] = u.z; };
    Pair* const pairs = pairs_.data();  // locals: the stores below may alias a member's data pointer
    // Without branches on whether a pair touches (in a packing that is a coin flip per pair, and a
    // mispredicted branch costs more than gathering it): every pair is written at the block's end,
    // which advances past it only if it touches. A pair apart is left as it is (as pair_range
    // leaves it: zero springs and forces since it parted).
    std::size_t count = 0;
    for (std::size_t k = begin; k < end; ++k) {
      Pair& q = pairs[k];
      const Vec3 rel = domain_.apply(q.image, x[q.j]) - x[q.i];
      const double ai = radius[q.i], aj = radius[q.j];
      const double reach = ai + aj;
      const bool apart = (dot(rel, rel) >= reach * reach) & (q.h.normal.phase == Model::Phase::apart) & !adhesive_range;
      const std::size_t l = count;
      b.pair[l] = static_cast<std::uint32_t>(k);
      put(b.rel, l, rel), put(b.vi, l, v[q.i]), put(b.wi, l, w[q.i]), put(b.spring, l, q.h.spring);
      b.ai[l] = ai, b.aj[l] = aj;
      if constexpr (Rotating) put(b.vj, l, domain_.rotate(q.image, v[q.j])), put(b.wj, l, domain_.rotate(q.image, w[q.j]));
      else put(b.vj, l, v[q.j]), put(b.wj, l, w[q.j]);
      count += static_cast<std::size_t>(!apart);
      if (count == kBlockPairs) b.count = count, block_forces<Rotating>(b, F, T, sum), count = 0;
    }
    if (count > 0) b.count = count, block_forces<Rotating>(b, F, T, sum);
    if (begin < end) finish(sum, F, T);
  }
  // One block of pair_range_lanes: the kernels and the laws, then the sums in pair order.
  template <bool Rotating>
  void block_forces(PairBlock& b, Vec3* F, Vec3* T, RunningSum& sum) {
    const std::size_t n = b.count, width = static_cast<std::size_t>(lanes_->width);
    pad_inputs(b, width);
    lanes_->geometry(b);
    const Friction& fr = friction_;
    const bool on = friction_on_;
    for (std::size_t l = 0; l < n; ++l) {  // the normal law of each pair (contact/contact_forces.hpp), as contact_forces
      Pair& q = pairs_[b.pair[l]];
      const double d = b.d[l];
      b.fn[l] = normal_force(pair_model(q.i, q.j), q.h.normal, d, b.vn[l]);
      b.kt[l] = tangential_stiffness(fr, on, b.ai[l], b.aj[l], d);
    }
    pad_law(b, width);
    if constexpr (std::is_same_v<Friction, contact::CoulombFriction>) lanes_->coulomb(fr, on, config.time_step, b);
    else if constexpr (std::is_same_v<Friction, contact::MindlinFriction>) lanes_->mindlin(fr, on, config.time_step, b);
    auto get = [](const PairBlock::Columns& c, std::size_t l) { return Vec3{c[0][l], c[1][l], c[2][l]}; };
    Pair* const pairs = pairs_.data();  // locals, as in pair_range_lanes
    Vec3* const pair_force = pair_force_.data();
    double* const pair_normal = pair_normal_.data();
    RunningSum run = sum;  // a local, kept in registers (the stores below may alias a reference)
    for (std::size_t l = 0; l < n; ++l) {
      const std::size_t k = b.pair[l];
      Pair& q = pairs[k];
      next_first(q, F, T, run);
      q.h.spring = get(b.spring, l);
      const Vec3 f = get(b.force, l);
      add_pair<Rotating>(q, f, get(b.torque_i, l), get(b.torque_j, l), F, T, run);
      pair_force[k] = f;
      pair_normal[k] = b.fn[l];
    }
    sum = run;
    b.count = 0;
  }

  // The particles' split between the threads: contiguous ranges of about equal work, a glued
  // particle weighing a tenth of a mobile one (it has no walls, no kick and no drift: measured,
  // docs/benchmarks.md). Only the particle loops use it; their bits do not depend on it.
  void split_particles(int nt) {
    const std::size_t n = p.size();
    particle_split_.assign(static_cast<std::size_t>(nt) + 1, n);
    particle_split_[0] = 0;
    double total = 0.0;
    auto weight = [&](std::size_t i) { return p.kind[i] == Kind::mobile ? 1.0 : 0.1; };
    for (std::size_t i = 0; i < n; ++i) total += weight(i);
    double sum = 0.0;
    int t = 1;
    for (std::size_t i = 0; i < n && t < nt; ++i) {
      sum += weight(i);
      while (t < nt && sum >= total * t / nt) particle_split_[static_cast<std::size_t>(t++)] = i + 1;
    }
  }

  // The first half of a step for the particles [i0, i1): the half-kick and drift of the mobile
  // ones, the glued ones' turn with the rotating bottom; whether one moved by more than half the
  // skin since the neighbour list was built (1) or not (0).
  unsigned char drift(std::size_t i0, std::size_t i1, double dt) {
    const double half = 0.5 * dt;
    const Vec3 g = config.gravity;
    const double omega = config.geometry.rotation_rate;
    const double co = std::cos(omega * dt), so = std::sin(omega * dt);
    const double limit = 0.25 * config.skin * config.skin;
    unsigned char moved_far = 0;
    for (std::size_t i = i0; i < i1; ++i) {
      switch (p.kind[i]) {
        case Kind::mobile:
          p.velocity[i] += half * (inv_mass_[i] * force_[i] + g);
          if (speed_limit_ > 0.0) {  // the filling's bounded insertion speed (ring_shear.hpp, settle_overlap)
            const double v2 = dot(p.velocity[i], p.velocity[i]);
            if (v2 > speed_limit_ * speed_limit_) p.velocity[i] = (speed_limit_ / std::sqrt(v2)) * p.velocity[i];
          }
          p.spin[i] += half * inv_inertia_[i] * torque_[i];
          p.position[i] += dt * p.velocity[i];
          break;
        case Kind::glued_fixed: break;
        case Kind::glued_rotating: {
          const Vec3 x = p.position[i];
          p.position[i] = {co * x.x - so * x.y, so * x.x + co * x.y, x.z};
          p.velocity[i] = {-omega * p.position[i].y, omega * p.position[i].x, 0.0};
          p.spin[i] = {0.0, 0.0, omega};
          break;
        }
      }
      const Vec3 moved = p.position[i] - ref_position_[i];
      if (dot(moved, moved) > limit) moved_far = 1;
    }
    return moved_far;
  }

  // The pair split: min(threads, pairs/256 + 1) contiguous ranges of the sorted pairs, each
  // with its own accumulator over the particles its pairs touch, [lo, hi] (its first i to its
  // largest j). The accumulators are summed in range order, so that a run's bits depend on the
  // thread count only through this split. Made again when the pairs change (rebuild).
  void prepare_pair_split() {
    const std::size_t np = pairs_.size();
    const int nthreads = std::max(1, std::min<int>(threads(), static_cast<int>(np / 256 + 1)));
    if (accumulators_.size() == static_cast<std::size_t>(nthreads) && spans_pairs_ == np) return;
    accumulators_.resize(static_cast<std::size_t>(nthreads));
    for (int t = 0; t < nthreads; ++t) {
      Accumulator& acc = accumulators_[static_cast<std::size_t>(t)];
      const std::size_t begin = np * static_cast<std::size_t>(t) / static_cast<std::size_t>(nthreads);
      const std::size_t end = np * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nthreads);
      acc.lo = begin < end ? pairs_[begin].i : 0;
      acc.hi = acc.lo;
      for (std::size_t k = begin; k < end; ++k) acc.hi = std::max<std::size_t>(acc.hi, pairs_[k].j);
      acc.begin = begin, acc.end = end;
      const std::size_t span = begin < end ? acc.hi - acc.lo + 1 : 0;
      acc.force.resize(span), acc.torque.resize(span);
    }
    spans_pairs_ = np;
  }

  // Whether the law attracts beyond contact (a pair apart may still feel a force, so no pair
  // or wall contact is skipped as apart without its distance).
  [[nodiscard]] bool in_adhesive_range() const {
    if constexpr (contact::PiecewiseLinear<Model>) return model_.adhesion().active();
    return false;
  }

  // The forces of the pair range t (prepare_pair_split) into its accumulator.
  void pair_pass(std::size_t t) {
    const bool adhesive_range = in_adhesive_range();
    Accumulator& acc = accumulators_[t];
    std::fill(acc.force.begin(), acc.force.end(), Vec3{});
    std::fill(acc.torque.begin(), acc.torque.end(), Vec3{});
    // shifted base pointers: F[i] addresses acc.force[i - lo]
    Vec3* F = acc.force.data() - acc.lo;
    Vec3* T = acc.torque.data() - acc.lo;
    if (lanes_) {
      if (!acc.block) acc.block = std::make_unique<PairBlock>();  // by its thread (its memory near that core)
      if (domain_.rotating_images()) pair_range_lanes<true>(acc.begin, acc.end, F, T, adhesive_range, *acc.block);
      else pair_range_lanes<false>(acc.begin, acc.end, F, T, adhesive_range, *acc.block);
    } else if (domain_.rotating_images()) {
      pair_range<true>(acc.begin, acc.end, F, T, adhesive_range);
    } else {
      pair_range<false>(acc.begin, acc.end, F, T, adhesive_range);
    }
  }

  // The particles [i0, i1) once every pair range is done: the accumulators' sums in range order,
  // the walls' contacts, the background damping; kick = true also applies the second half-kick
  // of velocity Verlet (one pass over the particles instead of two).
  void particle_pass(std::size_t i0, std::size_t i1, bool kick) {
    const bool adhesive_range = in_adhesive_range();
    const int nw = wall_count();
    const double omega = config.geometry.rotation_rate;
    const double half = 0.5 * config.time_step;
    const Vec3 g = config.gravity;
    const double gamma_b = config.background_damping, gamma_br = config.background_rotational_damping;
    const bool background = gamma_b > 0.0 || gamma_br > 0.0;
    for (std::size_t i = i0; i < i1; ++i) {
      Vec3 f{}, t{};
      for (const Accumulator& acc : accumulators_)  // in range order
        if (acc.begin < acc.end && i >= acc.lo && i <= acc.hi) {
          f += acc.force[i - acc.lo];
          t += acc.torque[i - acc.lo];
        }
      // r and e_r (a hypot and two divisions) only where a cylinder may touch the particle; a
      // cylinder it is clear of gives what the exact overlap would: no contact
      std::optional<Radial> radial;
      auto rad = [&]() -> const Radial& {
        if (!radial) radial = radial_walls_ ? Radial::of(p.position[i]) : Radial{};
        return *radial;
      };
      if (p.kind[i] == Kind::mobile)
        for (int w = 0; w < nw; ++w) {
          const std::size_t slot = i * slots_ + static_cast<std::size_t>(w);
          History& h = walls_[slot];
          const Wall& body = wall_bodies_[static_cast<std::size_t>(w)];
          const bool apart = h.normal.phase == Model::Phase::apart && !adhesive_range;
          // clear of a cylinder: d <= 0 without computing it (Wall::clear_of)
          const bool clear = apart && body.clear_of(p.position[i], p.radius[i]);
          Vec3 nrm;
          const double d = clear ? 0.0 : wall_overlap(i, w, body.needs_radial() ? rad() : Radial{}, nrm);
          if (d <= 0.0 && apart) {
            h.spring = {};
            wall_force_[slot] = {};
            wall_normal_[slot] = 0.0;
            continue;
          }
          const double a = p.radius[i];
          // the wall as a body: contact point velocity, no spin, infinite radius
          const Vec3 xc = p.position[i] + (a - 0.5 * d) * nrm;
          const bool moving = !body.is_plane() && body.moves_at(std::hypot(xc.x, xc.y));
          const Vec3 vw = body.is_plane() ? body.velocity() : moving ? Vec3{-omega * xc.y, omega * xc.x, 0.0} : Vec3{};
          const Vec3 ww = moving ? Vec3{0.0, 0.0, omega} : Vec3{};  // its spin: for rolling and torsion only
          const Vec3 rel = (a - d) * nrm;  // to the mirror point: dist = a - d, so a + 0 - dist = d
          Vec3 fw, ti, tj;
          double fn;
          const WallLaw& wl = wall_laws_[static_cast<std::size_t>(w)];
          contact_force(wl.friction, wl.friction_on, wl.resist, config.time_step, wall_model(i, w), h, rel, a, 0.0,
                        p.velocity[i], p.spin[i],
                        vw, {}, ww, fw, ti, tj, fn);
          f += fw;
          t += ti;
          wall_force_[slot] = fw;
          wall_normal_[slot] = fn;
        }
      if (background && p.kind[i] == Kind::mobile) {  // eq. 22-23 of Luding (2008), on the half-step velocities
        f -= gamma_b * p.velocity[i];
        t -= (gamma_br * p.radius[i] * p.radius[i]) * p.spin[i];
      }
      force_[i] = f;
      torque_[i] = t;
      if (kick && p.kind[i] == Kind::mobile) {
        p.velocity[i] += half * (inv_mass_[i] * f + g);
        p.spin[i] += half * inv_inertia_[i] * t;
      }
    }
  }

  // The forces at the current positions (at the start, and refresh()): the pair pass, then the
  // particle pass without a kick, as step() runs them.
  void compute_forces() {
    const int nt = std::max(1, threads());
    split_particles(nt);
    prepare_pair_split();
#pragma omp parallel num_threads(nt)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      if (t < accumulators_.size()) pair_pass(t);
#pragma omp barrier
      particle_pass(particle_split_[t], particle_split_[t + 1], false);
    }
  }
  void compute_forces_only() {
    // Re-evaluates forces without advancing the histories (after set_velocities).
    auto pairs = pairs_;
    auto walls = walls_;
    compute_forces();
    for (std::size_t k = 0; k < pairs_.size(); ++k) pairs_[k].h = pairs[k].h;
    walls_ = walls;
  }

  // the tangential models with a kernel on lanes (LaneKernels: block_forces calls it)
  static constexpr bool kFrictionOnLanes =
      std::is_same_v<Friction, contact::CoulombFriction> || std::is_same_v<Friction, contact::MindlinFriction>;
  Model model_;
  const LaneKernels* lanes_ = nullptr;  // the vector pair pass's kernels (pair_block.hpp); none: the scalar kernel
  std::vector<Wall> wall_bodies_;  // walls.hpp, in slot order: the geometry's, then the planes
  int geometry_walls_ = 0;         // how many of them are the geometry's
  int slots_ = 3;                  // wall slots per particle (max(3, walls))
  bool radial_walls_ = false;      // a cylinder among them
  double servo_k_ = 0.0, contact_time_ = 0.0;  // the servo's k and t_c, once (masses and law are fixed)
  double smallest_radius_ = 0.0;                // of the mobile particles (the servo's speed limit)
  Domain domain_;
  Friction friction_;  // the tangential part's model (contact/tangential.hpp)
  bool friction_on_;
  Resist resist_;  // the rolling and torsion parts (contact/contact_forces.hpp)
  // Each wall's contact model, in slot order (the run's, or a plane's own: PlanarWall::law).
  struct WallLaw {
    Model model;
    Friction friction;
    bool friction_on;
    Resist resist;
  };
  // A plane's contact model: its own law's (of the run's kinds), or the run's.
  [[nodiscard]] WallLaw wall_law_of(const PlanarWall& plane) const {
    if (!plane.law) return {model_, friction_, friction_on_, resist_};
    const ContactLaw& l = *plane.law;
    WallLaw wl{std::get<Model>(l.normal.model(contact::Pair(1.0, 1.0))), std::get<Friction>(l.tangential.model()), false,
               resist_};
    wl.friction_on = wl.friction.active();
    if constexpr (Resist::enabled) wl.resist = rolling_torsion_of(l);
    return wl;
  }
  std::vector<WallLaw> wall_laws_;
  struct ServoSum {
    std::size_t plane;  // index in config.planes
    double force;       // sum of the particles' normal forces on it [N]
    int touching;       // particles touching it
  };
  std::vector<ServoSum> servo_sum_;  // servo_planes' scratch
  double speed_limit_ = 0.0;  // a run control, not part of the state (checkpoints do not hold it)
  double max_radius_ = 0, cutoff_ = 0;
  std::vector<double> mass_, inv_mass_, inv_inertia_;
  std::vector<Vec3> force_, torque_, ref_position_;
  std::vector<Pair> pairs_;
  std::vector<Vec3> pair_force_;  // force on the first particle, in its frame, last step
  std::vector<Accumulator> accumulators_;  // one per pair range (prepare_pair_split)
  std::vector<std::size_t> particle_split_;  // thread t's particles: [split[t], split[t + 1])
  std::size_t spans_pairs_ = static_cast<std::size_t>(-1);  // pair count the spans were made for
  std::vector<double> pair_normal_;
  std::vector<History> walls_;
  std::vector<Vec3> wall_force_ = {};
  std::vector<double> wall_normal_ = {};
  std::vector<Image> wrapped_;
  std::size_t rebuilds_ = 0;
  NeighbourList neighbours_;  // neighbour_list.hpp

};

}  // namespace mesocontact::bulk::detail
