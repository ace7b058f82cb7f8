#pragma once
// The neighbour list of the bulk engine: candidate pairs of spheres closer than
// a_i + a_j + skin, found in linked cells of side `cutoff` (>= the largest reach), the
// ghosts of the periodic images included (domain.hpp: a pair across the seam is (i, j, image)
// with j's position seen through `image`), and the cell order in which the engine keeps its
// particles in memory. It knows positions, radii and kinds, nothing of laws or histories: the
// engine carries each pair's history over by the pair's key (i, j, image).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "domain.hpp"
#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk::detail {

struct Candidate {
  std::uint32_t i, j;  // i < j
  Image image;         // through which j is seen from i
};

// The order in which a list of pairs is kept: by i, then j, then the image.
template <class P>
bool pair_key_less(const P& a, const P& b) {
  if (a.i != b.i) return a.i < b.i;
  if (a.j != b.j) return a.j < b.j;
  if (a.image.a != b.image.a) return a.image.a < b.image.a;
  return a.image.b < b.image.b;
}

class NeighbourList {
 public:
  // order[k]: the particle that goes to place k when sorted by linked cell (z, y, x) of side
  // `cell`, so that neighbours sit close in memory.
  [[nodiscard]] static std::vector<std::uint32_t> cell_order(const std::vector<Vec3>& x, double cell) {
    const std::size_t n = x.size();
    Vec3 lo{INFINITY, INFINITY, INFINITY};
    for (const auto& y : x) lo = {std::min(lo.x, y.x), std::min(lo.y, y.y), std::min(lo.z, y.z)};
    std::vector<std::pair<std::uint64_t, std::uint32_t>> key(n);
    // 21 bits per axis; a cell index beyond them, or of a non-finite position (which build()
    // then refuses), is clamped before the cast (converting it unclamped is undefined)
    auto index = [&](double d) {
      const double q = d / cell;
      return static_cast<std::uint64_t>(q >= 0.0 && q < 2097151.0 ? q : 2097151.0);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx = index(x[i].x - lo.x), cy = index(x[i].y - lo.y), cz = index(x[i].z - lo.z);
      key[i] = {(cz << 42) | (cy << 21) | cx, static_cast<std::uint32_t>(i)};
    }
    std::sort(key.begin(), key.end());
    std::vector<std::uint32_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = key[k].second;
    return order;
  }

  // The candidate pairs i < j with |x_j - x_i| < a_i + a_j + skin (pairs of two glued
  // particles skipped), sorted by pair_key_less. `time` [s] only names the moment in the error
  // thrown for a non-finite position.
  const std::vector<Candidate>& build(const std::vector<Vec3>& x, const std::vector<double>& radius,
                                      const std::vector<Kind>& kind, const Domain& domain, double cutoff, double skin,
                                      double time) {
    const std::size_t n = x.size();
    points_.clear();
    points_.reserve(n + n / 4);
    for (std::size_t i = 0; i < n; ++i) points_.push_back({x[i], static_cast<std::uint32_t>(i), {}});
    if (domain.periodic())  // the ghosts: periodic images near the domain
      for (std::size_t i = 0; i < n; ++i)
        domain.for_each_image([&](Image im) {
          const Vec3 y = domain.apply(im, x[i]);
          if (domain.near(y, cutoff)) points_.push_back({y, static_cast<std::uint32_t>(i), im});
        });
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (const auto& q : points_) {
      if (!std::isfinite(q.x.x) || !std::isfinite(q.x.y) || !std::isfinite(q.x.z))
        throw std::runtime_error("bulk: a particle position is not finite at t = " + std::to_string(time) +
                                 " s (time step too large for the forces, or overlapping input)");
      lo = {std::min(lo.x, q.x.x), std::min(lo.y, q.x.y), std::min(lo.z, q.x.z)};
      hi = {std::max(hi.x, q.x.x), std::max(hi.y, q.x.y), std::max(hi.z, q.x.z)};
    }
    // the cell counts in floating point first: a particle thrown far out would overflow a long
    auto dim = [&](double a, double b) { return std::floor((b - a) / cutoff) + 1.0; };
    const double cells_x = dim(lo.x, hi.x), cells_y = dim(lo.y, hi.y), cells_z = dim(lo.z, hi.z);
    if (!(cells_x * cells_y * cells_z <= 1e8))
      throw std::runtime_error("bulk: the particles spread over more than 1e8 neighbour cells at t = " +
                               std::to_string(time) + " s (particles escaping?)");
    const long nx = static_cast<long>(cells_x), ny = static_cast<long>(cells_y), nz = static_cast<long>(cells_z);
    const std::size_t ncell = static_cast<std::size_t>(nx * ny * nz);
    auto cell_of = [&](const Vec3& y) {
      const long cx = std::min(nx - 1, static_cast<long>((y.x - lo.x) / cutoff));
      const long cy = std::min(ny - 1, static_cast<long>((y.y - lo.y) / cutoff));
      const long cz = std::min(nz - 1, static_cast<long>((y.z - lo.z) / cutoff));
      return (cz * ny + cy) * nx + cx;
    };
    cell_start_.assign(ncell + 1, 0);
    cell_of_point_.resize(points_.size());
    for (std::size_t k = 0; k < points_.size(); ++k) {
      cell_of_point_[k] = static_cast<std::uint32_t>(cell_of(points_[k].x));
      ++cell_start_[cell_of_point_[k] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_points_.resize(points_.size());
    {
      std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
      for (std::size_t k = 0; k < points_.size(); ++k) cell_points_[fill[cell_of_point_[k]]++] = static_cast<std::uint32_t>(k);
    }
    candidates_.clear();
    for (std::size_t i = 0; i < n; ++i) {  // the particles come first in points_: cell_of_point_[i] is i's own
      const Vec3 xi = x[i];
      const long c = cell_of_point_[i];
      const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      const bool glued_i = kind[i] != Kind::mobile;
      for (long dz = -1; dz <= 1; ++dz) {
        const long z = cz + dz;
        if (z < 0 || z >= nz) continue;
        for (long dy = -1; dy <= 1; ++dy) {
          const long y = cy + dy;
          if (y < 0 || y >= ny) continue;
          for (long dx = -1; dx <= 1; ++dx) {
            const long xx = cx + dx;
            if (xx < 0 || xx >= nx) continue;
            const std::size_t cc = static_cast<std::size_t>((z * ny + y) * nx + xx);
            for (std::uint32_t s = cell_start_[cc]; s < cell_start_[cc + 1]; ++s) {
              const auto& q = points_[cell_points_[s]];
              if (q.index <= i) continue;
              if (glued_i && kind[q.index] != Kind::mobile) continue;
              const Vec3 r = q.x - xi;
              const double reach = radius[i] + radius[q.index] + skin;
              if (dot(r, r) < reach * reach) candidates_.push_back({static_cast<std::uint32_t>(i), q.index, q.image});
            }
          }
        }
      }
    }
    std::sort(candidates_.begin(), candidates_.end(), pair_key_less<Candidate>);
    return candidates_;
  }

 private:
  struct Point {
    Vec3 x;
    std::uint32_t index;
    Image image;
  };
  std::vector<Point> points_;
  std::vector<std::uint32_t> cell_start_, cell_of_point_, cell_points_;
  std::vector<Candidate> candidates_;
};

}  // namespace mesocontact::bulk::detail
