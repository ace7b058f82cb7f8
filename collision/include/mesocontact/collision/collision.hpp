#pragma once
// Head-on binary collisions on a contact law (eq. 3.17-3.21; appendix 3.B).
//
// Two spheres approach from infinite separation with relative speed v [m/s].
// The collision starts where the first force acts (d = d_a for reversible
// non-contact adhesion, d = 0 otherwise) and ends when the pair leaves the
// interaction range (d < d_a, or d < 0 without non-contact adhesion) moving apart.
//
// Three integrators, one law definition (contact/branch.hpp):
//   cvode   SUNDIALS CVODE (Adams) on each smooth branch, every branch switch
//           located by CVODE's root finding, restart on the new branch.
//   exact   the branch motion in closed form ((damped) harmonic, exponential,
//           drift), switching times bracketed on monotone pieces and refined
//           with GSL's Brent solver: machine precision, piecewise-linear laws only.
//   verlet  explicit velocity Verlet at a fixed time step, calling the law's
//           explicit update every step, as a bulk DEM does.
// Every law of the registry (contact/normal_law.hpp) is taken, as a contact::NormalLaw (the
// value Python, config and restart files hold) or as its model for the pair. cvode and verlet
// take any law that states force(state, d, v) (contact::Hertz); exact needs a piecewise-linear
// one (contact::PiecewiseLinear: line(state) on each branch).
//
// Sticking: the pair is *stuck* when, after first contact, its relative velocity
// turns from separating to approaching while it is still inside the interaction
// range (a turning point of a separating pair), or when it comes to rest there
// (no switch within the segment time limit, e.g. over-damped creep). An undamped
// stuck pair would oscillate forever; the collision stops at that first
// turning point, whose overlap is reported as delta_stick. With reversible or
// jump-in non-contact adhesion a pair that turns back in the attractive range
// (d_a < d < 0) is stuck as well (delta_stick < 0).
#include <atomic>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <span>
#include <vector>

#include "mesocontact/contact/normal_law.hpp"
#include "mesocontact/contact/pair.hpp"

namespace mesocontact::collision {

using contact::Pair;
using Model = contact::NormalLaw::Model;  // the model of any registered law for a pair

struct Sample {
  double t = 0;          // time since the start of the collision [s]
  double delta = 0;      // overlap d [m]
  double v = 0;          // approach velocity dd/dt [m/s]
  double force = 0;      // normal force f (repulsive > 0) [N]
  double kinetic = 0;    // m_r v^2 / 2 [J]
  double potential = 0;  // branch potential + adhesion energy [J] (appendix 3.B)
  double available = 0;  // available elastic energy f_el^2/(2 k2) [J] (appendix 3.B)
};

struct Result {
  double e = 0;    // |v_f^inf| / v_i^inf (eq. 3.17); 0 when stuck
  double e_i = 1;  // pull-in: v at contact start / v_i^inf (eq. 3.18)
  double e_n = 0;  // contact: v_s at contact end / v at contact start (eq. 3.19); 0 if it never leaves contact
  double e_o = 0;  // pull-off: v_f^inf / v_s (eq. 3.20); 0 when stuck outside contact
  bool stuck = false;
  double delta_max = 0;     // largest overlap [m]
  double delta_stick = 0;   // overlap at the sticking turning point [m] (0 if not stuck)
  double contact_time = 0;  // time with d > 0 [s]; for a stuck pair up to the sticking turning point,
                            // or until the integrator finds a creeping pair at rest (method-dependent)
  int switches = 0;         // branch switches passed
  std::vector<Sample> trajectory;  // only when requested
};

enum class Method { cvode, exact, verlet };

struct Options {
  Method method = Method::cvode;
  double rtol = 2e-13;  // cvode: relative tolerance (2e-13 keeps |de_n^2| below ~5e-11)
  double atol = 1e-15;  // cvode: absolute tolerance on the scaled overlap and velocity
  double dt = 0;        // verlet: time step [s] (required)
  double phase = 0;     // verlet: start phase*dt of free flight before the first force acts, in [0, 1)
  bool record = false;  // keep the trajectory
  int samples_per_branch = 64;  // exact: trajectory samples per branch segment
  // verlet: refuse a collision expected to take more steps than this (about one oscillation of
  // the softest branch, 2 pi sqrt(m_r/k), divided by dt); 0: no limit
  long max_steps = 100'000'000;
  // set from another thread to stop a collision or a sweep: it then throws Cancelled (checked at
  // every branch switch, every 65536 Verlet steps and before each collision of a sweep)
  const std::atomic<bool>* cancel = nullptr;
};

// Thrown when Options::cancel was set.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("collide: cancelled") {}
};

// One collision of the pair at impact speed v [m/s]: on the law's model for this pair
// (law.model(pair)), or on a model already built for it.
Result collide(const contact::NormalLaw& law, const Pair& pair, double impact_velocity, const Options& options = {});
Result collide(const Model& model, const Pair& pair, double impact_velocity, const Options& options = {});

// Many impact velocities [m/s] on `threads` threads (0: all cores). Results in input order,
// identical for any thread count.
std::vector<Result> sweep(const contact::NormalLaw& law, const Pair& pair, std::span<const double> impact_velocities,
                          const Options& options = {}, unsigned threads = 0);
std::vector<Result> sweep(const Model& model, const Pair& pair, std::span<const double> impact_velocities,
                          const Options& options = {}, unsigned threads = 0);

// One impact velocity, many models (a parameter sweep).
std::vector<Result> sweep_models(std::span<const Model> models, const Pair& pair, double impact_velocity,
                                 const Options& options = {}, unsigned threads = 0);

// Runs body(i) for i in [0, n) on `threads` threads (0: all cores).
void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body);

}  // namespace mesocontact::collision
