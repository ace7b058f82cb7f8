#pragma once
// The agglomerate test of the thesis's appendix 3.D (after Luding 2008, "Cohesive, frictional
// powders"): a cubic sample of adhesive elasto-plastic primaries with rolling and torsion
// resistance, pressure-sintered between six servo walls, released, then pulled and pushed
// between two loading walls in cycles: the mesoscopic force law of an agglomerate
// (figs. 3.18-3.20). The set-up, its reasons and the run folder: bulk/README.md, "Agglomerate".
//
// Stages (each a function of the one below it, all in one run folder):
//   1. gas: N = n^3 primaries inserted at random (no overlaps) in a cube at solid fraction
//      gas_fraction, inside six planar walls;
//   2. sintering: every wall servo-controlled to p_s times its face's area, until the walls'
//      stresses are within stress_tolerance of p_s and the kinetic energy per primary stays below
//      kinetic_tolerance k_p d0^2 for hold_time contact times (released.bin's predecessor,
//      sintered.bin);
//   3. release: the same to p_r = release_ratio p_s (released.bin: every test starts from it);
//   4. tests: the four lateral walls withdrawn (unconfined), the two x-walls made adhesive and
//      driven along a cosine path, 0 -> D0 -> 0 repeated `cycles` times, at the rate and at
//      rate/slow_factor; a monotonic tension test to |D| = monotonic with VTK snapshots.
//
// Measured: D = (L0 - L)/d0 (> 0 compression, < 0 tension: figs. 3.18, 3.20's axes; fig. 3.19's
// labels are (L - L0)/d0 = -D), L the distance of the loading walls, L0 after release;
// F = the mean of the two loading walls' normal forces / (k_p d0) (> 0 compression);
// sigma_xx = that force / (L_y0 L_z0) in units k_p/d0, L_y0 L_z0 the released cross-section.
// d0 = 2 a0 the mean diameter; k_p the normal law's stiffest stiffness; t_c = pi sqrt(m0/(2 k_p))
// for two primaries of radius a0.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mesocontact/bulk/setup_field.hpp"
#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk {

struct Agglomerate {
  std::string name;
  std::string why;  // the reasons for the numbers, printed with the run
  // The primaries' contact model in every stage (appendix 3.D: Luding 2008's Table 2 but for
  // kc/kp = 0.2, mu_r = mu_o = 0.2, gamma_r/gamma = gamma_o/gamma = 0.1).
  ContactLaw law;
  int per_side = 12;              // n: N = n^3 primaries
  double mean_radius = 5e-6;      // a0 [m]
  double radius_spread = 0.05;    // sigma_a/a0 of the Gaussian radii, truncated at +-2 sigma
  double density = 2000.0;        // [kg/m^3]
  double gas_fraction = 0.3;      // the initial gas's solid fraction (random sequential insertion)
  double sinter_stress = 0.02;    // p_s d0/k_p
  double release_ratio = 1e-3;    // p_r/p_s
  double time_step = 0.0;         // dt [s]; 0: t_c/50
  double rate = 3e-4;             // the loading walls' largest relative speed dL/dt [d0/t_c]
  double slow_factor = 4.0;       // the rate check: every cyclic test again at rate/slow_factor (1: none)
  std::vector<double> tension{0.025, 0.05, 0.1, 0.2};            // |D0| of the tension tests
  std::vector<double> compression{0.025, 0.05, 0.1, 0.2, 0.3};   // D0 of the compression tests
  int cycles = 4;                 // 0 -> D0 -> 0, this many times per amplitude
  double monotonic = 9.0;         // |D| of the monotonic tension test (0: none)
  std::vector<double> snapshot_displacements{0.81, 1.8, 3.1, 4.7, 7.4, 8.6};  // |D| of its VTK files (fig. 3.19)
  // The loading walls' contacts during the tests: the primaries' model with kc = this times k_p
  // and the sliding friction mu = loading_wall_friction (Luding 2008: 20 and 10); before the
  // tests every wall is frictionless and non-adhesive (kc = mu = mu_r = mu_o = 0).
  double loading_wall_adhesion = 20.0;
  double loading_wall_friction = 10.0;
  // Background friction (Luding 2008, eq. 22-23) as fractions of the normal viscosity gamma.
  double background_damping = 4.0;             // gamma_b/gamma
  double background_rotational_damping = 1.0;  // gamma_br/gamma
  // When a stress-controlled stage is done (stress within stress_tolerance, kinetic energy per
  // primary below kinetic_tolerance k_p d0^2, both for hold_time t_c), at most max_stage_time t_c.
  double stress_tolerance = 0.01;
  double kinetic_tolerance = 1e-8;
  double hold_time = 100.0;
  double max_stage_time = 40000.0;
  // The servo walls' response time tau [t_c] in those stages (PlanarWall::response_time: the
  // gain 1/(k N tau), the speed at most a_min/tau); 0: the engine's default, 20 of its shortest
  // contact times (about 0.02 d0/t_c at most for the thesis's primaries).
  double servo_response_time = 0.0;
  int samples_per_leg = 100;      // rows of a loop's CSV per leg 0 -> D0 or D0 -> 0
  std::uint64_t seed = 1;
};

// "thesis" (appendix 3.D: 1728 primaries), "luding2008" (Table 2's contacts, kc/kp = 0.5: the
// cross-check of the sintered and released states against Luding 2008), "small" (216 primaries,
// two amplitudes each way: the notebook's and the suite's).
Agglomerate agglomerate_preset(const std::string& name);
std::vector<std::string> agglomerate_preset_names();
using AgglomerateField = SetupFieldOf<Agglomerate>;
const std::vector<AgglomerateField>& agglomerate_fields();
// Refuses a set-up the run would refuse (std::invalid_argument naming the field and the rule).
void check(const Agglomerate& setup);
std::string to_json(const Agglomerate& setup);

// The scales of a set-up: d0 [m], k_p [N/m], t_c [s], the time step [s].
struct AgglomerateScales {
  double d0 = 0, kp = 0, contact_time = 0, time_step = 0;
};
AgglomerateScales scales(const Agglomerate& setup);

// The primaries of the gas (stage 1), at rest but for small random velocities (seed), and the six
// walls around them ("x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi": planes 0-5), servo walls
// with the sintering target, frictionless and non-adhesive.
Simulation agglomerate_gas(const Agglomerate& setup, int threads = 1);

// What a stress-controlled stage ends with.
struct StageState {
  std::string stage;              // "sintered", "released"
  double time = 0;                // [s] since the start of the run
  double stage_time = 0;          // [t_c] the stage took
  bool converged = false;         // the stage's criteria held for hold_time (else it hit max_stage_time)
  double solid_fraction = 0;      // sum of the primaries' volumes / the walls' box
  double coordination = 0;        // 2 (primary-primary contacts with overlap > 0) / N
  std::array<double, 3> length{}; // the walls' box [d0]
  std::array<double, 6> stress{}; // each wall's normal force / face area [k_p/d0]
  double kinetic_per_particle = 0;  // [k_p d0^2]
};
// Stage 2 and 3 on the simulation (its planes are the gas's six): servo-controls the walls to
// `stress` [k_p/d0] until the stage criteria hold. stop: checked every contact time; a stop
// returns early with converged = false.
StageState hold_stress(Simulation& sim, const Agglomerate& setup, double stress, const std::string& stage,
                       const std::atomic<bool>* stop = nullptr);
StageState measure_stage(const Simulation& sim, const Agglomerate& setup, const std::string& stage);

// One row of a loop: the averages over a sample interval.
struct LoopSample {
  int cycle = 0;          // 1.. (the monotonic test: 1)
  int leg = 0;            // 1: 0 -> D0, 2: D0 -> 0
  double time = 0;        // [s] since the test began (the interval's end)
  double displacement = 0;  // D
  double force = 0;       // F/(k_p d0)
  double stress = 0;      // sigma_xx d0/k_p
  int contacts = 0;       // primaries touching the loading walls (at the interval's end)
  double coordination = 0;  // 2 (primary-primary contacts) / N (at the interval's end)
};
struct LoopTest {
  std::string kind;        // "tension", "compression", "monotonic"
  double amplitude = 0;    // D0 (signed: < 0 tension)
  double rate = 0;         // the largest dL/dt [d0/t_c]
  int cycles = 0;
  [[nodiscard]] std::string file_name() const;  // loops/<kind>_<|D0|>_rate<rate>.csv
};
// Every test of a set-up, in the order run: tension and compression at the rate, the monotonic
// tension test, then tension and compression at rate/slow_factor.
std::vector<LoopTest> agglomerate_tests(const Agglomerate& setup);
// The released sample's box: the loading walls' positions and the lateral lengths [m].
struct ReleasedBox {
  double x_lo = 0, x_hi = 0, length_y = 0, length_z = 0;
};
ReleasedBox released_box(const Simulation& released);
// Runs one test on a released sample (`box` its released_box): the lateral walls withdrawn by a
// box length and the loading walls made adhesive (loading_wall_*), then the loading walls driven
// along the cosine path. on_sample after each row (return false: stop there); vtk_prefix
// non-empty: VTK files <prefix>_D<|D|>.vtu at D = 0 and the snapshot displacements. Resumable:
// with `done` > 0, sim is a checkpoint of this test after that many rows, which are skipped.
std::vector<LoopSample> run_loop(Simulation& sim, const Agglomerate& setup, const LoopTest& test, const ReleasedBox& box,
                                 const std::function<bool(const Simulation&, const LoopSample&)>& on_sample = {},
                                 const std::string& vtk_prefix = "", std::size_t done = 0);

struct AgglomerateOptions {
  std::string output_dir = "agglomerate-out";
  bool overwrite = false;      // clear a folder of another set-up (else refused); the same set-up resumes
  int threads = 1;             // >= 0; 0: all cores
  bool vtk = true;
  bool quiet = false;
  bool handle_signals = true;  // SIGINT/SIGTERM: a checkpoint of the running test, then return
  std::vector<std::string> only;  // run only these tests (file names without .csv; empty: all)
  double checkpoint_interval = 300.0;  // [s] of wall-clock time between checkpoints of a test
};
struct AgglomerateSummary {
  std::vector<StageState> stages;   // sintered, released
  std::vector<std::string> loops;   // the loop CSVs written or found, in test order
  std::vector<std::string> pending; // tests not run (interrupted or excluded by `only`)
  bool interrupted = false;
  double wall_seconds = 0;
};
// The whole test into its run folder (bulk/README.md, "Agglomerate"): setup.json, run.log,
// stages.csv, sintered.bin, released.bin, loops/*.csv, vtk/ (the monotonic test's snapshots and
// the released state), test.bin and test.csv (a running test's checkpoint). Resumes whatever an
// earlier run of the same set-up in the folder left undone; a folder of another set-up is
// refused unless overwrite.
AgglomerateSummary run(const Agglomerate& setup, const AgglomerateOptions& options);

}  // namespace mesocontact::bulk
