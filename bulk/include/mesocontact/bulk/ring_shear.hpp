#pragma once
// The split-bottom ring shear cell (thesis sec. 2.1.1, 4.2): presets, filling,
// the run driver (snapshots, VTK, checkpoints, progress, clean stop on signals,
// the height-averaged omega(r) of the band from coarse_graining.hpp).
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "mesocontact/bulk/setup_field.hpp"
#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk {

struct RingShear {
  std::string name;
  std::string why;  // the reasons for the numbers, printed with the run
  Geometry geometry;     // kind = ring; rotation_rate is Omega during shearing
  ContactLaw law;
  double mean_radius = 1.1e-3;  // a [m]; radii uniform in [a/sqrt 2, sqrt 2 a]
  double density = 2000.0;      // [kg/m^3]
  double fill_height = 0.036;   // H [m], the settled height aimed at
  double solid_fraction = 0.6;  // of the settled packing, sets the particle count for H
  double glued_coverage = 0.5;  // area fraction of the walls covered by glued particles
  double time_step = 1.485e-5;  // [s]
  double settle_time = 0.5;     // [s] of settling under gravity before the rotation starts
  // The filling's bounded insertion speed (settle_speed_limit): while settling, no mobile particle
  // moves faster than the speed whose head-on impact on a wall compresses the largest particle by
  // settle_overlap of its radius. 0 (every preset's): no limit, free fall from the filling lattice,
  // which soft or heavy packings (kappa above about 5e-3 on the demo preset) do not survive.
  double settle_overlap = 0.0;
  double run_time = 50.0;       // [s] of shearing
  double output_interval = 0.5; // [s] between snapshots (and VTK files)
  double checkpoint_interval = 60.0;  // [s] of wall-clock time between checkpoints
  double gravity = 9.81;        // [m/s^2]
  std::uint64_t seed = 1;
  // The fastest impact expected [m/s], for the time-step check of a Hertz law (0: none; the
  // piecewise-linear laws do not need it). Settling from the filling lattice and the wall's
  // speed Omega R_o bound it.
  double max_impact_speed = 0.0;
};

// The ring shear's set-up fields as config files, the bindings and setup.json name them
// ("fill_height", "geometry.wedge_angle"): unit, meaning and the values each may take
// (setup_field.hpp); validate_setup checks each number against its range (the geometry's cross
// rules, R_i < R_s < R_o, are the engine's).
using SetupField = SetupFieldOf<RingShear>;
const std::vector<SetupField>& setup_fields();

// "ci", "demo", "thesis", "quarter" (the thesis set-up on a 90 deg wedge).
RingShear preset(const std::string& name);
std::vector<std::string> preset_names();

// The engine configuration of a set-up while shearing (its law, geometry with Omega,
// time step and gravity).
Config simulation_config(const RingShear& setup, int threads = 0);

// Glued wall particles and the mobile particles inserted on a jittered lattice above
// the floor (to be settled), from the preset's size distribution.
Particles fill(const RingShear& setup);

// The speed limit [m/s] of the mobile particles while settling (0 when settle_overlap is 0): the
// heaviest particle (radius sqrt2 a) hitting a wall head-on at this speed compresses it by
// settle_overlap sqrt2 a, undamped: 1/2 m v^2 = 1/2 k delta^2 for a law with a loading stiffness k
// (eq. 3.6, 3.9), = 8/15 E* sqrt(a) delta^(5/2) for Hertz (hertz-contacts, R* = a against a wall).
// Damping, and a pile softer than a wall, only make the overlaps smaller.
double settle_speed_limit(const RingShear& setup);

// Refuses a set-up that run() would refuse (std::invalid_argument naming the field and the rule):
// its own fields, then the engine's checks on its filling (the time step against the shortest
// contact time, explicit damping, the adhesion range against the skin). Cheap: fills, steps nothing.
void check(const RingShear& setup);

// The set-up as JSON (every field; run() writes it to <output_dir>/setup.json so that a run
// directory says what it ran with).
std::string to_json(const RingShear& setup);

struct RunOptions {
  std::string output_dir = "ringshear-out";  // the run folder: one run (bulk/README.md, "Run folders")
  std::string resume;           // a checkpoint to continue from (into its own run folder)
  bool overwrite = false;       // clear a non-empty output_dir first (without it, one is refused)
  std::optional<double> run_time;  // [s] of shearing instead of the set-up's (>= 0)
  int threads = 0;              // >= 0; 0: all cores
  bool vtk = true;
  bool quiet = false;
  bool handle_signals = true;   // SIGINT/SIGTERM: finish the step, write a checkpoint, return
  // files (name, text) the folder records beside the run's own (e.g. the resolved config.toml),
  // written once the folder has been checked
  std::vector<std::pair<std::string, std::string>> records;
  // called after each snapshot (time, simulation); return false to stop
  std::function<bool(const Simulation&)> on_snapshot;
};

struct RunSummary {
  double simulated_time = 0;
  long steps = 0;
  double wall_seconds = 0;
  double particle_steps_per_second = 0;
  bool interrupted = false;
  std::string checkpoint;
  // omega(r) = w / Omega, w the mass-weighted angular velocity sum m (v_phi/r) / sum m over all
  // heights (Heaviside cells of cg), over the snapshots of the second half of the shearing
  std::vector<double> r, omega;
};

// Settle (if not resuming), then shear for run_time, writing into the run folder: setup.json,
// snapshots/, vtk/ with snapshots.pvd, timeseries.csv, run.log, checkpoint.bin and profile.csv,
// each file whole (a temporary name, then renamed). A non-empty folder is refused unless the run
// resumes (the same set-up's run) or overwrites it; std::invalid_argument for bad options.
RunSummary run(const RingShear& setup, const RunOptions& options);

}  // namespace mesocontact::bulk
