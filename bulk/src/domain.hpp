#pragma once
// Periodic images of the bulk domain: a box periodic in x and y, or a wedge
// 0 <= phi < Theta periodic in phi (the full ring, Theta = 2 pi, has none: it is not periodic). An image is a pair of integers (a, b):
// box: translation by (a Lx, b Ly); wedge: rotation by a Theta about z (b = 0).
// Pair geometry is always taken in the frame of the pair's first particle:
// rel = T(image) x_j - x_i; vectors of j (velocity, spin) are rotated by R(image).
#include <cmath>
#include <cstdint>

#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk::detail {

struct Image {
  std::int8_t a = 0, b = 0;
  [[nodiscard]] bool identity() const { return a == 0 && b == 0; }
};

class Domain {
 public:
  explicit Domain(const Geometry& g) : g_(g) {
    if (g.full_ring()) g_.kind = Geometry::Kind::open;  // closed on itself: no images, no wrap
    if (g_.kind == Geometry::Kind::ring) {
      c_ = std::cos(g.wedge_angle);
      s_ = std::sin(g.wedge_angle);
    }
  }
  [[nodiscard]] bool periodic() const { return g_.kind != Geometry::Kind::open; }
  [[nodiscard]] bool rotating_images() const { return g_.kind == Geometry::Kind::ring; }

  // Position of image `im` of x.
  [[nodiscard]] Vec3 apply(Image im, const Vec3& x) const {
    if (im.identity()) return x;
    if (g_.kind == Geometry::Kind::box) return {x.x + im.a * g_.length_x, x.y + im.b * g_.length_y, x.z};
    return rotate_by(im.a, x);
  }
  // A vector (velocity, spin, force) carried by image `im`.
  [[nodiscard]] Vec3 rotate(Image im, const Vec3& v) const {
    if (im.identity() || g_.kind != Geometry::Kind::ring) return v;
    return rotate_by(im.a, v);
  }
  [[nodiscard]] Vec3 rotate_back(Image im, const Vec3& v) const {
    if (im.identity() || g_.kind != Geometry::Kind::ring) return v;
    return rotate_by(-im.a, v);
  }
  // Rotation about z by n Theta (n = +-1 exact from the cached cos/sin).
  [[nodiscard]] Vec3 rotate_by(int n, const Vec3& v) const {
    double c = c_, s = s_;
    if (n == -1) s = -s;
    else if (n != 1) {
      c = std::cos(n * g_.wedge_angle);
      s = std::sin(n * g_.wedge_angle);
    }
    return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
  }

  // Maps x into the domain; returns the image applied (x_new = T(image) x_old).
  Image wrap(Vec3& x) const {
    Image moved;
    if (g_.kind == Geometry::Kind::box) {
      const double fx = std::floor(x.x / g_.length_x), fy = std::floor(x.y / g_.length_y);
      if (fx != 0.0 || fy != 0.0) {
        moved.a = static_cast<std::int8_t>(-fx);
        moved.b = static_cast<std::int8_t>(-fy);
        x.x -= fx * g_.length_x;
        x.y -= fy * g_.length_y;
        if (x.x >= g_.length_x) x.x -= g_.length_x;  // rounding at the upper edge
        if (x.y >= g_.length_y) x.y -= g_.length_y;
      }
    } else if (g_.kind == Geometry::Kind::ring) {
      for (int guard = 0; guard < 64; ++guard) {
        const double phi = std::atan2(x.y, x.x);  // the wedge angle is at most pi (checked)
        if (phi < 0.0) {
          x = rotate_by(1, x);
          ++moved.a;
        } else if (phi >= g_.wedge_angle) {
          x = rotate_by(-1, x);
          --moved.a;
        } else {
          break;
        }
      }
    }
    return moved;
  }

  // Whether point y lies within `cutoff` of the domain (ghost candidates).
  [[nodiscard]] bool near(const Vec3& y, double cutoff) const {
    if (g_.kind == Geometry::Kind::box)
      return y.x > -cutoff && y.x < g_.length_x + cutoff && y.y > -cutoff && y.y < g_.length_y + cutoff;
    // wedge: inside, or within cutoff of one of the two bounding half-planes
    const double phi = std::atan2(y.y, y.x);
    if (phi >= 0.0 && phi < g_.wedge_angle) return true;
    auto ray_distance = [](const Vec3& p) { return p.x > 0 ? std::fabs(p.y) : std::hypot(p.x, p.y); };
    return ray_distance(y) < cutoff || ray_distance(rotate_by(-1, y)) < cutoff;
  }

  // The candidate images for ghosts.
  template <class F>
  void for_each_image(F&& f) const {
    if (g_.kind == Geometry::Kind::box) {
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          if (a != 0 || b != 0) f(Image{static_cast<std::int8_t>(a), static_cast<std::int8_t>(b)});
    } else if (g_.kind == Geometry::Kind::ring) {
      f(Image{1, 0});
      f(Image{-1, 0});
    }
  }

 private:
  Geometry g_;
  double c_ = 1.0, s_ = 0.0;
};

}  // namespace mesocontact::bulk::detail
