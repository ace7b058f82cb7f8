// Bulk DEM benchmark on LAMMPS's settled packing (tests/bench/lammps, not a test).
//
//   bench_bulk DATA MU STEPS THREADS [TILE] [CROP]
//
// The problem of tests/bench/lammps/problem.lmp: polydisperse spheres periodic in x and y on a
// granular floor at z = 0, gravity 9.81, linear spring-dashpot kn = 100 N/m with exactly
// 0.002 kg/s normal viscosity (pair granular's "damping velocity"), kt = 2/7 kn, no
// tangential damping, Coulomb mu, dt = t_c/50 = 5.28332e-6 s, skin 0.11 mm.
// TILE n copies the periodic box n x n times (N = 1e4 n^2); CROP L > 0 keeps the full-depth
// column x, y < L [m] as a periodic box of side L, without the particles that would overlap
// an image across the new seam (N ~ 1e4 (L/24 mm)^2, the same packing structure).
// 1000 warm-up steps, then STEPS timed ones; prints particle-steps per second.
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
  c.law.normal = mesocontact::contact::NormalLaw::spring_dashpot_law(100.0, 0.002);
  c.law.tangential = mesocontact::contact::CoulombSpring{2.0 / 7.0 * 100.0, 0.0, mu};
  // params.lmp: dt = t_c/50 of the mean pair (d = 1.1 mm), t_c = pi / sqrt(k/m_r - (gamma/2m_r)^2)
  const double m = 2000.0 * std::numbers::pi / 6.0 * std::pow(1.1e-3, 3), mr = m / 2;
  const double tc = std::numbers::pi / std::sqrt(100.0 / mr - std::pow(0.002 / (2 * mr), 2));
  c.time_step = tc / 50.0;
  c.skin = 0.11e-3;
  c.threads = threads;
  Simulation sim(c, p);
  sim.step(1000);
  const std::size_t rebuilds0 = sim.neighbour_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = static_cast<double>(p.size()) * static_cast<double>(steps) / wall;
  std::printf("mesocontact N=%zu mu=%g threads=%d steps=%ld wall=%.3f s rebuilds=%zu pairs=%zu "
              "particle_steps_per_s=%.4e ns_per_particle_step=%.1f kinetic=%.17g\n",
              p.size(), mu, threads, steps, wall, sim.neighbour_rebuilds() - rebuilds0, sim.pair_count(), rate,
              1e9 / rate, sim.energies().kinetic);
  return 0;
}
