// Bulk DEM benchmark on LAMMPS's settled packing (tests/bench/lammps, not a test).
//
//   bench_bulk DATA MU STEPS THREADS [TILE] [CROP] [LAW]
//
// The problem of tests/bench/lammps/problem.lmp: polydisperse spheres periodic in x and y on a
// granular floor at z = 0, gravity 9.81, linear spring-dashpot kn = 100 N/m with exactly
// 0.002 kg/s normal viscosity (pair granular's "damping velocity"), kt = 2/7 kn, no
// tangential damping, Coulomb mu, dt = t_c/50 = 5.28332e-6 s, skin 0.11 mm.
// TILE n copies the periodic box n x n times (N = 1e4 n^2); CROP L > 0 keeps the full-depth
// column x, y < L [m] as a periodic box of side L, without the particles that would overlap
// an image across the new seam (N ~ 1e4 (L/24 mm)^2, the same packing structure).
// LAW: spring_dashpot (the default, LAMMPS's law), luding (k1 = 100, k2 = 500, kc = 20 N/m,
// phi_f = 0.05, the same viscosity: the plastic adhesive law of ch. 5 on the same packing) or
// hertz (E* = 1e6 Pa, which puts the packing's weight-bearing overlaps near the spring's, with
// Mindlin's tangential spring G* = 4e5 Pa and the same mu). MESOCONTACT_SIMD picks the pair
// kernel (bulk/README.md); it is printed.
// min(1000, STEPS) warm-up steps, then STEPS timed ones; prints particle-steps per second.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "mesocontact/bulk/simulation.hpp"

using namespace mesocontact::bulk;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: bench_bulk DATA MU STEPS THREADS [TILE] [SLAB_HEIGHT]\n");
    return 2;
  }
  const std::string path = argv[1];
  const double mu = std::atof(argv[2]);
  const long steps = std::atol(argv[3]);
  const int threads = std::atoi(argv[4]);
  const int tile = argc > 5 ? std::atoi(argv[5]) : 1;
  const double crop = argc > 6 ? std::atof(argv[6]) : 0.0;
  const std::string law = argc > 7 ? argv[7] : "spring_dashpot";
  if (law != "spring_dashpot" && law != "luding" && law != "hertz") {
    std::fprintf(stderr, "bench_bulk: LAW must be spring_dashpot, luding or hertz, got %s\n", law.c_str());
    return 2;
  }
  const LammpsData data = read_lammps_data(path);
  const double lx = data.box[1] - data.box[0], ly = data.box[3] - data.box[2];
  Particles p;
  const double box_x = crop > 0 ? crop : tile * lx, box_y = crop > 0 ? crop : tile * ly;
  for (int a = 0; a < tile; ++a)
    for (int b = 0; b < tile; ++b)
      for (std::size_t i = 0; i < data.particles.size(); ++i) {
        Vec3 x = data.particles.position[i];
        const double ai = data.particles.radius[i];
        if (crop > 0) {
          if (x.x >= crop || x.y >= crop) continue;
          bool clash = false;  // against the kept particles' images across the new seam
          for (std::size_t k = 0; k < p.size() && !clash; ++k)
            for (int sx = -1; sx <= 1 && !clash; ++sx)
              for (int sy = -1; sy <= 1 && !clash; ++sy) {
                if (sx == 0 && sy == 0) continue;
                const Vec3 y{p.position[k].x + sx * crop, p.position[k].y + sy * crop, p.position[k].z};
                clash = norm(y - x) < ai + p.radius[k];
              }
          if (clash) continue;
        }
        x.x += a * lx;
        x.y += b * ly;
        p.add(x, data.particles.radius[i], data.particles.density[i], Kind::mobile, data.particles.velocity[i],
              data.particles.spin[i]);
      }
  Config c;
  c.geometry.kind = Geometry::Kind::box;
  c.geometry.length_x = box_x;
  c.geometry.length_y = box_y;
  namespace mc = mesocontact::contact;
  c.law.normal = mc::NormalLaw::spring_dashpot_law(100.0, 0.002);
  c.law.tangential = mc::CoulombSpring{2.0 / 7.0 * 100.0, 0.0, mu};
  if (law == "luding") c.law.normal = mc::NormalLaw::luding_law({100.0, 500.0, 20.0, 0.05, mc::Luding::Interpolation::linear}, 0.002);
  if (law == "hertz") {
    mc::HertzLaw h;
    h.E_star = 1e6;
    c.law.normal = mc::NormalLaw(h);
    c.law.tangential = mc::MindlinSpring{4e5, 0.0, mu};
    c.max_impact_speed = 0.05;
  }
  // params.lmp: dt = t_c/50 of the mean pair (d = 1.1 mm), t_c = pi / sqrt(k/m_r - (gamma/2m_r)^2)
  const double m = 2000.0 * std::numbers::pi / 6.0 * std::pow(1.1e-3, 3), mr = m / 2;
  const double tc = std::numbers::pi / std::sqrt(100.0 / mr - std::pow(0.002 / (2 * mr), 2));
  c.time_step = tc / 50.0;
  c.skin = 0.11e-3;
  c.threads = threads;
  Simulation sim(c, p);
  sim.step(std::min(1000L, steps));  // warm-up
  const std::size_t rebuilds0 = sim.neighbour_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = static_cast<double>(p.size()) * static_cast<double>(steps) / wall;
  std::printf("mesocontact N=%zu law=%s kernel=%s mu=%g threads=%d steps=%ld wall=%.3f s rebuilds=%zu pairs=%zu "
              "contacts=%zu particle_steps_per_s=%.4e ns_per_particle_step=%.1f kinetic=%.17g\n",
              p.size(), law.c_str(), sim.pair_kernel().c_str(), mu, threads, steps, wall,
              sim.neighbour_rebuilds() - rebuilds0, sim.pair_count(), sim.contacts().size(), rate, 1e9 / rate,
              sim.energies().kinetic);
  return 0;
}
