#pragma once
// Geometry and inertia of a pair of spheres (spec, notation).
#include <numbers>

#include "mesocontact/contact/validate.hpp"

namespace mesocontact::contact {

struct Pair {
  double reduced_mass = 0.0;    // m_r = m1 m2 / (m1 + m2)          [kg]
  double reduced_radius = 0.0;  // r12 = 2 a1 a2 / (a1 + a2), = a for equal radii  [m]

  Pair() = default;
  Pair(double reduced_mass_kg, double reduced_radius_m) : reduced_mass(reduced_mass_kg), reduced_radius(reduced_radius_m) {
    check::positive("Pair", "reduced_mass", reduced_mass);
    check::positive("Pair", "reduced_radius", reduced_radius);
  }

  // Two spheres of radii a1, a2 [m] and densities rho1, rho2 [kg/m^3].
  static Pair spheres(double a1, double rho1, double a2, double rho2) {
    check::positive("Pair", "radius a1", a1);
    check::positive("Pair", "radius a2", a2);
    check::positive("Pair", "density rho1", rho1);
    check::positive("Pair", "density rho2", rho2);
    const double m1 = 4.0 / 3.0 * std::numbers::pi * a1 * a1 * a1 * rho1;
    const double m2 = 4.0 / 3.0 * std::numbers::pi * a2 * a2 * a2 * rho2;
    return Pair(m1 * m2 / (m1 + m2), 2.0 * a1 * a2 / (a1 + a2));
  }
  static Pair equal_spheres(double a, double rho) { return spheres(a, rho, a, rho); }

  // Two spheres of masses m1, m2 [kg] and radii a1, a2 [m].
  static Pair masses(double m1, double a1, double m2, double a2) {
    check::positive("Pair", "mass m1", m1);
    check::positive("Pair", "mass m2", m2);
    check::positive("Pair", "radius a1", a1);
    check::positive("Pair", "radius a2", a2);
    return Pair(m1 * m2 / (m1 + m2), 2.0 * a1 * a2 / (a1 + a2));
  }
};

}  // namespace mesocontact::contact
