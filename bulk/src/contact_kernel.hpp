#pragma once
// One contact of the bulk engine: the kinematics of the two bodies in, the forces out. The
// normal force is the law's (contact/: update(history, d), then force(d, v)), the tangential
// one the tangential part's (contact/tangential.hpp); nothing here restates a law.
#include "domain.hpp"
#include "mesocontact/bulk/simulation.hpp"
#include "mesocontact/contact/branch.hpp"
#include "mesocontact/contact/tangential.hpp"

namespace mesocontact::bulk::detail {

// The history of one contact: the normal law's state (scalars, the same in every periodic
// image) and the tangential part's (contact/tangential.hpp), each transforming by its part's
// rule: into the frame of a periodic image, and as seen from the other body.
template <class NState, class Friction>
struct ContactHistory {
  using Rule = typename Friction::History;  // the tangential state and its transforms
  using TState = typename Rule::State;
  NState normal;
  TState spring;  // the tangential part's state (xi [m] for the Coulomb and Mindlin springs)
  // the first body wrapped across the seam by image m: the tangential state turns with its frame
  [[nodiscard]] ContactHistory in_frame(const Domain& d, Image m) const {
    return {normal, Rule::in_frame(spring, [&](const Vec3& v) { return d.rotate(m, v); })};
  }
  // the contact seen from its second body (through `image`)
  [[nodiscard]] ContactHistory from_other_side(const Domain& d, Image image) const {
    return {normal, Rule::from_other_side(spring, [&](const Vec3& v) { return d.rotate_back(image, v); })};
  }
};

// The bodies of a contact in the first one's frame: rel = x_j - x_i (through the image),
// radii (0 for a wall: a body of infinite radius), velocities and spins.
struct Kinematics {
  Vec3 rel;
  double ai, aj;
  Vec3 vi, wi, vj, wj;
};
// R* = a_i a_j/(a_i + a_j) [m]; a_j = 0 stands for a wall (infinite radius): R* = a_i.
MESOCONTACT_HOT_INLINE double reduced_radius(double ai, double aj) { return aj > 0.0 ? ai * aj / (ai + aj) : ai; }

struct ContactForces {
  Vec3 on_i;                 // force on i [N] (on j: minus it)
  Vec3 torque_i, torque_j;   // [N m]
  double normal = 0.0;       // signed normal force, repulsive > 0 [N]
};

// The forces of one contact for the normal law m (this pair's) and the tangential part's model
// `friction` (contact/tangential.hpp: CoulombFriction or MindlinFriction), updating its history h.
template <class Model, class Friction, class History>
MESOCONTACT_HOT_INLINE ContactForces contact_forces(const Model& m, const Friction& friction, bool friction_on, double dt,
                                                    History& h, const Kinematics& k) {
  const double dist = norm(k.rel);
  const double d = k.ai + k.aj - dist;
  const Vec3 n = (1.0 / dist) * k.rel;  // from i to j
  const Vec3 vrel = k.vi - k.vj;
  const double vn = dot(vrel, n);  // approach velocity dd/dt
  h.normal = m.update(h.normal, d);
  double fn;
  if constexpr (contact::PiecewiseLinear<Model>) fn = m.line(h.normal).force(d, vn);
  else fn = m.force(h.normal, d, vn);  // Hertz: clipped at zero for the force end
  Vec3 ft{};
  const double li = k.ai - 0.5 * d, lj = k.aj - 0.5 * d;  // lever arms to the contact point
  if (friction_on && d > 0.0) {
    const Vec3 vc = vrel + cross(li * k.wi + lj * k.wj, n);
    const Vec3 vt = vc - dot(vc, n) * n;
    // Mindlin's stiffness only where the part has one: the constant spring's hot path stays free of R* and sqrt
    double kt;
    if constexpr (Friction::constant_stiffness) kt = friction.stiffness;
    else kt = friction.stiffness_at(reduced_radius(k.ai, k.aj), d);
    const auto r = friction.update(h.spring, n, vt, dt, fn, kt);
    ft = r.force;
    h.spring = r.displacement;
  } else {
    h.spring = {};
  }
  const Vec3 nxft = cross(n, ft);
  return {ft - fn * n, li * nxft, lj * nxft, fn};
}

}  // namespace mesocontact::bulk::detail
