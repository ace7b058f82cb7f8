#pragma once
// A 3-D DEM for polydisperse spheres on the contact laws of contact/ (bulk/README.md, "The
// engine"; the conventions and the thesis's readings: docs/thesis-readings.md).
//
// Forces come only from contact/: the normal force from NormalModel::update
// (history + new overlap -> new history) and NormalModel::line(...).force(d, v),
// the tangential force from the tangential part's model (contact/tangential.hpp), the
// rolling and torsion torques from theirs (contact/rolling_torsion.hpp). Nothing here
// restates a law.
//
// Integration: velocity Verlet for positions and spins (the force of a step uses
// the half-step velocities, as LAMMPS's nve/sphere), gravity, spheres with
// moment of inertia 2/5 m a^2. Glued (wall) particles follow a prescribed motion:
// at rest, or rigidly rotating about the z axis at Omega.
//
// Neighbours: a Verlet list with a skin, built from a linked-cell grid (O(N)),
// rebuilt when a particle has moved more than skin/2. Per-contact history (the
// normal law's state, the parts' springs) lives in the pair list and is
// carried across rebuilds, matched by (i, j, periodic image).
//
// Periodicity: none; a box periodic in x and y (a floor at z = 0); or a wedge
// 0 <= phi < Theta about the z axis, periodic in phi (images rotate positions,
// velocities, spins and the tangential spring). Particles are wrapped back at
// rebuilds and the history follows them. A ring with Theta = 2 pi is the full ring:
// closed on itself, it has no images and no seam.
//
// Parallelism: OpenMP over pairs and particles; a run repeats bit for bit at a given
// thread count, not across thread counts (the per-thread force sums are added in another
// order; bulk/README.md, "Parallelism").
//
// Units: SI (m, kg, s, N).
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mesocontact/contact/contact_law.hpp"
#include "mesocontact/contact/normal_law.hpp"
#include "mesocontact/contact/rolling_torsion.hpp"
#include "mesocontact/contact/tangential.hpp"
#include "mesocontact/contact/vec3.hpp"

namespace mesocontact::bulk {

using contact::Vec3;

// The contact model of a run, made of parts: contact/contact_law.hpp.
using contact::ContactLaw;

struct Geometry {
  enum class Kind : unsigned char { open, box, ring };
  Kind kind = Kind::open;
  // box: periodic in x in [0, length_x), y in [0, length_y); a flat floor at z = 0.
  double length_x = 0, length_y = 0;
  // ring (split-bottom shear cell): inner radius, outer radius, split radius [m],
  // wedge angle Theta [rad] (periodic in phi), rotation rate Omega [rad/s] of the outer
  // cylinder and of the bottom beyond the split. Smooth walls back the glued particles:
  // the floor z = 0 and the two cylinders.
  double inner_radius = 0.0147, outer_radius = 0.11, split_radius = 0.085;
  // Theta in (0, pi] is a periodic wedge; Theta = 2 pi (within 1e-9 rad) the full ring.
  double wedge_angle = 0, rotation_rate = 0;
  bool walls = true;  // the smooth floor/cylinder walls (box: the floor)
  [[nodiscard]] bool full_ring() const {
    return kind == Kind::ring && std::fabs(wedge_angle - 2.0 * std::numbers::pi) <= 1e-9;
  }
};

// "open", "box", "ring": the geometry kinds as the bindings and checkpoints spell them.
std::string name(Geometry::Kind k);
Geometry::Kind geometry_kind_from_name(const std::string& name);  // std::invalid_argument otherwise

enum class Kind : std::uint8_t { mobile = 0, glued_fixed = 1, glued_rotating = 2 };

// The engine keeps particles sorted in space for cache locality (re-sorted every few
// neighbour-list rebuilds); `id` is each particle's index in the input it was built from.
struct Particles {
  std::vector<Vec3> position, velocity, spin;  // [m], [m/s], [rad/s]
  std::vector<double> radius, density;         // [m], [kg/m^3]
  std::vector<Kind> kind;
  std::vector<std::uint32_t> id;
  [[nodiscard]] std::size_t size() const { return position.size(); }
  void add(Vec3 x, double a, double rho, Kind k = Kind::mobile, Vec3 v = {}, Vec3 w = {}) {
    id.push_back(static_cast<std::uint32_t>(position.size()));
    position.push_back(x), velocity.push_back(v), spin.push_back(w), radius.push_back(a), density.push_back(rho),
        kind.push_back(k);
  }
};

// A flat wall, an object of the run beside its geometry's walls (bulk/README.md, "Walls"): the
// plane through `point` with the unit `normal` pointing to the particles' side. Its contacts take
// the run's contact model (or its own, `law`) with the wall as a body of infinite radius and
// mass (as the floor's).
// It stays where it is (fixed), moves at `velocity` (any direction; a driver may change it
// between steps, set_plane: a prescribed path), or is servo-controlled along its normal to hold
// the normal force `target_force` the particles push it with. The servo's control law: the
// normal velocity u = (F* - F)/(k N tau), F the force the particles exert now, k the stiffest
// contact stiffness of the law, N >= 1 the particles touching the wall, tau the response time
// (default 20 contact times): F relaxes to F* in about tau when the packing is as stiff as the
// wall's contacts, slower when it is softer, and each step moves the wall by (F* - F) dt/(k N
// tau), a fraction dt/tau of the gap (stable for any packing stiffness up to about 2 tau/dt times
// k N: no gain to tune). |u| is capped at a_min/tau (the smallest radius per response time), the
// speed at which it approaches while it touches nothing. A servo wall starts at rest.
struct PlanarWall {
  enum class Motion : std::uint8_t { fixed, velocity, servo };
  std::string name = "wall";  // in wall_names(), checkpoints and the Python time series
  Vec3 point{};               // a point of the plane [m]; the wall's position, updated as it moves
  Vec3 normal{0, 0, 1};       // unit normal towards the particles
  Motion motion = Motion::fixed;
  Vec3 velocity{};            // velocity: its velocity [m/s]; servo: its current one (u along the normal)
  double target_force = 0;    // servo: F* [N] (> 0: the particles press on the wall)
  double response_time = 0;   // servo: tau [s]; 0: 20 times the shortest contact time
  // Its contacts' model; none: the run's. Another model's values, of the run's kinds (the same
  // normal model and tangential part: the 3.D loading walls are more adhesive than the primaries).
  std::optional<ContactLaw> law;
};
// "fixed", "velocity", "servo" (config files, checkpoints, Python).
std::string name(PlanarWall::Motion m);
PlanarWall::Motion wall_motion_from_name(const std::string& name);  // std::invalid_argument otherwise

struct Config {
  ContactLaw law;
  Geometry geometry;
  // The planar walls (after the geometry's own walls in the wall slots: wall_names()).
  std::vector<PlanarWall> planes;
  double time_step = 0;             // dt [s]; refused above t_c/10 of the shortest contact
  Vec3 gravity{0, 0, -9.81};        // [m/s^2]
  double skin = 0;                  // Verlet skin [m]; 0: 0.1 mean diameter
  int threads = 0;                  // OpenMP threads; 0: all cores (one below 1000 particles)
  // The fastest impact expected [m/s]: a Hertz contact is the shorter the faster the impact, so
  // the time-step check of a Hertz law needs it (the piecewise-linear laws do not).
  double max_impact_speed = 0;
  // Background friction (Luding 2008, eq. 22-23), on each mobile particle's absolute motion:
  // f_i -= gamma_b v_i and q_i -= gamma_br a_i^2 w_i (the length of eq. 23 taken as the particle's
  // radius a_i: an uncertain reading, stated). It damps the slow collective modes of a
  // quasi-static test; it is not objective (a rigid motion is damped too) and does not conserve
  // momentum. 0 (the default): off.
  double background_damping = 0;             // gamma_b [kg/s]
  double background_rotational_damping = 0;  // gamma_br [kg/s]
};

// One contact of a snapshot (both particles, force on the first, branch vector from
// the first to the second centre, overlap). Walls appear with second = -1 - wall slot
// (Simulation::wall_names()).
struct ContactRecord {
  std::int64_t first = 0, second = 0;
  Vec3 force;   // on `first` (normal + tangential) [N]
  Vec3 branch;  // x_second - x_first (through the periodic image) [m]
  double overlap = 0;  // [m]
  double normal_force = 0;  // signed, repulsive > 0 [N]
};

// A wall's state after the last step: the force and the torque (about the wall's point, or the
// origin for the geometry's walls) the particles exert on it, and how many touch it.
struct WallState {
  std::string name;
  Vec3 point, velocity;  // the plane's point and velocity (zero for the geometry's walls)
  Vec3 force, torque;    // [N], [N m]
  double normal_force = 0;  // along -normal for a plane: the particles press on it (> 0) [N]
  int contacts = 0;
};

struct Energies {
  double kinetic = 0;      // translational + rotational of the mobile particles [J]
  double elastic = 0;      // stored in the normal contacts (the law's branch potential) [J]
  double gravitational = 0;  // -m g . x [J]
};

class Simulation {
 public:
  Simulation(const Config& config, const Particles& particles);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // Advance count steps. Every 100 steps (and before a snapshot) the run is checked for a
  // blow-up (check_health); a failed check throws std::runtime_error naming the particles, the
  // step and what to change.
  void step(long count = 1);
  // Throws std::runtime_error if a position, velocity or force is not finite, a mobile particle
  // has left the domain (ring: r outside [R_i - a, R_o + a] or z below -a; box: z below -a), or
  // an overlap exceeds kMaxOverlap of the smaller radius.
  void check_health() const;
  static constexpr double kMaxOverlap = 1.0;  // a surface reaching the other centre: nothing physical is left
  // Advance until time() >= t_end or stop() was called (SIGINT/SIGTERM handlers call it).
  void run_until(double t_end);
  void request_stop();  // step() and run_until() return after the current step
  void clear_stop();
  [[nodiscard]] bool stop_requested() const;

  [[nodiscard]] double time() const;
  [[nodiscard]] long steps() const;
  [[nodiscard]] const Config& config() const;
  [[nodiscard]] const Particles& particles() const;  // positions wrapped at the last rebuild
  [[nodiscard]] std::vector<Vec3> forces() const;     // total force on each particle, last step [N]
  [[nodiscard]] std::vector<ContactRecord> contacts() const;  // active contacts (d > 0 or in adhesive range)
  [[nodiscard]] Energies energies() const;
  [[nodiscard]] Vec3 momentum() const;          // sum m v of mobile particles
  [[nodiscard]] Vec3 angular_momentum() const;  // sum m x cross v + I w of mobile particles
  [[nodiscard]] std::size_t neighbour_rebuilds() const;
  [[nodiscard]] std::size_t pair_count() const;
  [[nodiscard]] double shortest_contact_time() const;  // pi sqrt(m_r,min / k_stiffest) [s]
  // The pair kernel this run uses: "avx512" or "avx2" (the vector pair pass, where the CPU has
  // it and the contacts have no rolling or torsion part), or "scalar" (the reference; forced by
  // MESOCONTACT_SIMD=off). Every kernel gives the same bits (bulk/README.md, "Parallelism").
  [[nodiscard]] std::string pair_kernel() const;
  // Every wall in slot order (a contact with slot w has second = -1 - w): the geometry's
  // ("floor", "inner_cylinder", "outer_cylinder") then the planes by their names.
  [[nodiscard]] std::vector<std::string> wall_names() const;
  [[nodiscard]] std::vector<WallState> walls() const;  // in slot order
  // Re-set plane k (its motion, velocity, target, position) between steps: a driver's path. Its law
  // may change too, to another of the run's kinds (the 3.D loading walls turn adhesive when the test
  // starts): its contacts keep their histories; refused if the time step no longer resolves it.
  void set_plane(std::size_t k, const PlanarWall& plane);

  // Output (formats in bulk/README.md): a binary snapshot, a VTK unstructured grid,
  // and a checkpoint from which load() continues bit-identically.
  void write_snapshot(const std::string& path) const;
  void write_vtu(const std::string& path) const;
  void save(const std::string& path) const;
  static Simulation load(const std::string& path, int threads = -1);

  // Re-set the kinematics (e.g. after filling); clears nothing else.
  void set_velocities(const std::vector<Vec3>& v, const std::vector<Vec3>& w);
  void set_rotation_rate(double omega);  // ring: the rotating parts' Omega [rad/s]
  // The fastest a mobile particle may move [m/s] (0, the default: no limit): after each half-kick
  // a faster velocity is scaled down to it, direction kept. A run control for settling a filling
  // (ring_shear.hpp, settle_overlap), like a sedimenting particle's terminal speed; it is not part
  // of the state, and save()/load() do not carry it.
  void set_speed_limit(double limit);
  [[nodiscard]] double speed_limit() const;

  struct Impl;

 private:
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Reads a LAMMPS `write_data` file of atom_style sphere (Atoms: id type diameter
// density x y z [ix iy iz]; optional Velocities: id vx vy vz wx wy wz). Returns the
// particles in id order and the box bounds.
struct LammpsData {
  Particles particles;
  std::array<double, 6> box{};  // xlo xhi ylo yhi zlo zhi
};
LammpsData read_lammps_data(const std::string& path);

}  // namespace mesocontact::bulk
