#pragma once
// Shared by the bulk engine's tests: comparing two runs of the same particles.
#include <algorithm>
#include <cmath>
#include <vector>

#include "mesocontact/bulk/simulation.hpp"

namespace test_support {

// The largest difference between two runs of the same particles (matched by id), one of them
// turned about the z axis: each particle's |r| and z [m], the spin's magnitude and its z part
// (scaled by 1e-5 and 1e-3 to compare with metres), and where `velocities`, the speed (1e-3).
inline double largest_axisymmetric_difference(const mesocontact::bulk::Particles& a,
                                              const mesocontact::bulk::Particles& b, bool velocities) {
  using mesocontact::contact::norm;
  std::vector<std::size_t> at_a(a.size()), at_b(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) at_a[a.id[i]] = i, at_b[b.id[i]] = i;
  double worst = 0;
  for (std::size_t id = 0; id < a.size(); ++id) {
    const std::size_t i = at_a[id], j = at_b[id];
    worst = std::max({worst, std::fabs(std::hypot(a.position[i].x, a.position[i].y) - std::hypot(b.position[j].x, b.position[j].y)),
                      std::fabs(a.position[i].z - b.position[j].z), 1e-5 * std::fabs(norm(a.spin[i]) - norm(b.spin[j])),
                      1e-3 * std::fabs(a.spin[i].z - b.spin[j].z)});
    if (velocities) worst = std::max(worst, 1e-3 * std::fabs(norm(a.velocity[i]) - norm(b.velocity[j])));
  }
  return worst;
}

}  // namespace test_support
