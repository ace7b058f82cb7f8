#pragma once
// The walls of a run (bulk/README.md, "Walls"): the geometry's smooth walls behind the glued
// particles (the flat floor z = 0 of the box and the ring, which in the ring rotates at Omega
// beyond the split radius R_s, and the two cylinders of the ring, r = R_i at rest and r = R_o
// rotating), then the run's planar walls (Config::planes: fixed, moving or servo-controlled).
// A wall is a body of infinite radius and mass: its contacts take the normal law for r12 = 2 a
// and m_r = m. Each offers a sphere its overlap, the normal towards it and the velocity of its
// surface there.
#include <cmath>
#include <cstdint>
#include <vector>

#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk::detail {

// A sphere's distance from the z axis and its radial unit vector (what the cylinders need).
struct Radial {
  double r = 0.0;
  Vec3 er{1.0, 0.0, 0.0};
  static Radial of(const Vec3& x) {
    const double r = std::hypot(x.x, x.y);
    return {r, r > 0 ? Vec3{x.x / r, x.y / r, 0} : Vec3{1, 0, 0}};
  }
};

class Wall {
 public:
  enum class Kind : std::uint8_t { floor, inner_cylinder, outer_cylinder, plane };

  // The walls of a geometry, in the order of the engine's per-particle wall slots (floor,
  // inner, outer); none for an open domain or walls = false.
  static std::vector<Wall> of(const Geometry& g) {
    std::vector<Wall> w;
    if (!g.walls || g.kind == Geometry::Kind::open) return w;
    const bool ring = g.kind == Geometry::Kind::ring;
    w.push_back({Kind::floor, 0.0, ring ? g.split_radius : INFINITY});
    if (ring) w.push_back({Kind::inner_cylinder, g.inner_radius, INFINITY}), w.push_back({Kind::outer_cylinder, g.outer_radius, 0.0});
    return w;
  }
  // A planar wall (its point and velocity follow the plane: move_to).
  static Wall plane(const PlanarWall& p) {
    Wall w{Kind::plane, 0.0, INFINITY};
    w.move_to(p);
    return w;
  }
  void move_to(const PlanarWall& p) { point_ = p.point, normal_ = p.normal, velocity_ = p.velocity; }

  // The overlap of a sphere (centre x, radius a; rad its radial position) with the wall [m],
  // and n, the unit normal from the sphere's centre towards the wall.
  [[nodiscard]] double overlap(const Vec3& x, double a, const Radial& rad, Vec3& n) const {
    switch (kind_) {
      case Kind::floor: n = {0, 0, -1}; return a - x.z;
      case Kind::inner_cylinder: n = -1.0 * rad.er; return a - (rad.r - radius_);
      case Kind::outer_cylinder: n = rad.er; return a - (radius_ - rad.r);
      case Kind::plane: n = -1.0 * normal_; return a - dot(x - point_, normal_);
    }
    return -INFINITY;
  }
  // Whether the wall's surface moves (rigidly at Omega about z) where a sphere at distance r
  // from the axis touches it: the floor beyond R_s, the outer cylinder everywhere.
  [[nodiscard]] bool moves_at(double r) const { return r > moves_beyond_; }
  // Whether a cylinder certainly does not touch a sphere of radius a at x, by more than the
  // rounding of r^2 = x^2 + y^2 against hypot's r (1e-12 relative): overlap() would give d < 0. Lets
  // the engine skip the hypot and divisions of Radial::of for particles clear of both cylinders.
  [[nodiscard]] bool clear_of(const Vec3& x, double a) const {
    const double r2 = x.x * x.x + x.y * x.y;
    if (kind_ == Kind::inner_cylinder) return r2 > (radius_ + a) * (radius_ + a) * (1.0 + 1e-12);
    if (kind_ == Kind::outer_cylinder) return radius_ > a && r2 < (radius_ - a) * (radius_ - a) * (1.0 - 1e-12);
    return false;
  }
  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] bool needs_radial() const { return kind_ == Kind::inner_cylinder || kind_ == Kind::outer_cylinder; }
  [[nodiscard]] bool is_plane() const { return kind_ == Kind::plane; }
  [[nodiscard]] const Vec3& velocity() const { return velocity_; }  // a plane's (translation)
  [[nodiscard]] const Vec3& point() const { return point_; }

 private:
  Wall(Kind k, double radius, double moves_beyond) : kind_(k), radius_(radius), moves_beyond_(moves_beyond) {}
  Kind kind_;
  double radius_;        // cylinders [m]
  double moves_beyond_;  // the surface moves where r > this [m] (inf: never)
  Vec3 point_{}, normal_{0, 0, 1}, velocity_{};  // a plane's
};

}  // namespace mesocontact::bulk::detail
