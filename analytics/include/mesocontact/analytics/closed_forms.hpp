#pragma once
// Closed forms of chapter 3 (eq. 3.3-3.7, 3.17-3.45). Each states its validity domain:
// the law and the regime in which it is exact. Those domains are checked in
// tests/ against the CVODE and exact collision integrators over
// eta in [0.1, 1000], beta in [0, 100], chi in [1e-4, 1e2].
//
// Dimensionless variables (eq. 3.26): plasticity eta = (kp-k1)/k1 > 0,
// adhesivity beta = kc/k1 >= 0, scaled impact velocity chi = v_i/v_p > 0 with
// v_p = sqrt(k1/m_r) d_max^p (eq. 3.14). Invalid arguments throw
// std::invalid_argument; asking for a quantity where it does not exist (the
// sticking velocity of a pair that never sticks, ...) throws std::domain_error.
#include "mesocontact/contact/luding.hpp"
#include "mesocontact/contact/non_contact_adhesion.hpp"
#include "mesocontact/contact/walton_braun.hpp"
#include "mesocontact/contact/pair.hpp"

namespace mesocontact::analytics {

using Interpolation = contact::Luding::Interpolation;  // linear (3.10) or square_root (3.44)

// ---- linear spring-dashpot, eq. 3.3-3.5 -----------------------------------
// Valid for the under-damped spring-dashpot, gamma0 < 2 sqrt(k m_r), with the
// contact ending at d = 0 (the force may be attractive there); e_n does not depend
// on the impact velocity. An over-damped pair does not separate (e_n = 0).
double spring_dashpot_contact_time(double k, double gamma0, double reduced_mass);  // t_c = pi/omega [s]
double spring_dashpot_restitution(double k, double gamma0, double reduced_mass);   // e_n = exp(-eta0 t_c)
struct SpringDashpot {
  double k;       // [N/m]
  double gamma0;  // [kg/s]
};
// The spring-dashpot that gives restitution e in (0, 1] and contact duration t_c [s].
SpringDashpot spring_dashpot_for(double restitution, double contact_time, double reduced_mass);

// ---- Walton-Braun, eq. 3.7 ------------------------------------------------
// e_n = sqrt(k1/k2), exact for every impact velocity (no viscosity, no adhesion).
double walton_braun_restitution(double k1, double k2);

// ---- adhesive elasto-plastic law, eq. 3.27-3.45 ------------------------------
// Validity domain, measured against the integrators (tests/unit/
// test_collision_vs_closed_forms.cpp, 3300 collisions per interpolation):
//  * gamma0 = 0 and f_a = 0: exact for every eta in [0.1, 1000], beta in [0, 100],
//    chi in [1e-4, 1e2], both interpolations: |de_n^2| <= 3e-15 (exact method),
//    <= 6e-11 (CVODE); the sticking overlap to 2e-14 d_max^p.
//  * viscosity breaks it at first order in gamma0: on the fig. 3.7 law e_n is lower
//    by 0.02-0.03 for gamma0 = 5e-4 kg/s and 0.17-0.32 for 5e-3 kg/s (fig. 3.11).
//  * non-contact adhesion f_a = 5e-7 N (fig. 3.5) changes e_n by <= 8.5e-4 for
//    chi < 1 (the constant -f_a moves d_max) and by <= 3e-10 beyond the plastic
//    limit, where the dissipation no longer depends on d_max.
// k2/k1 at chi: 1 + eta chi (linear) or 1 + eta sqrt(chi) (square root) for chi < 1; 1 + eta beyond (3.27).
double unloading_ratio(double eta, double chi, Interpolation interpolation = Interpolation::linear);
// e_n^2 from the energy balance, eq. 3.28 (chi <= 1) and 3.29-3.30 (chi >= 1).
// Negative values mean the pair sticks; the magnitude is the missing energy.
double restitution_squared(double eta, double beta, double chi, Interpolation interpolation = Interpolation::linear);
// e_n = sqrt(max(e_n^2, 0)).
double restitution(double eta, double beta, double chi, Interpolation interpolation = Interpolation::linear);
// Whether the pair sticks (e_n^2 < 0).
bool sticks(double eta, double beta, double chi, Interpolation interpolation = Interpolation::linear);
// Critical adhesivity beta* = 1/(eta - 1), eq. 3.40; sticking exists only for beta >= beta*.
// For eta <= 1 no adhesivity makes the pair stick: domain_error.
double beta_star(double eta);
// First (slow) sticking velocity, eq. 3.31-3.32: chi_c1 = (1+beta)/(beta eta) (linear),
// its square for the square-root interpolation. Exists for beta >= beta* (domain_error otherwise).
double chi_c1(double eta, double beta, Interpolation interpolation = Interpolation::linear);
// Second (fast) sticking limit, eq. 3.35-3.36: chi_c2 = sqrt(1 - A), A = e_n^2(chi = 1).
// Exists for beta >= beta*; pairs with chi_c1 < chi < chi_c2 stick.
double chi_c2(double eta, double beta, Interpolation interpolation = Interpolation::linear);
// Sticking overlap d_c/d_max^p: the overlap of the first turning point of a stuck
// pair (eq. 3.33-3.39 generalised). Two cases, found by integrating the whole
// (eta, beta, chi) range:
//  (a) the pair reaches the tensile branch and stops on it:
//      d_c = chi sqrt(-e_n^2/beta)  (the thesis's eq. 3.33);
//  (b) the pair stops on the k2 line before reaching d_min, at the lower turning
//      point d0 - u of its oscillation (u: amplitude about d0): this happens when
//      d0 - u > d_min, e.g. for beta > 1 and k2/k1 > 2 beta/(beta - 1) (chi < 1).
// domain_error if the pair does not stick.
double stick_overlap(double eta, double beta, double chi, Interpolation interpolation = Interpolation::linear);
// The thesis's eq. 3.33 alone (valid in case (a) only), for comparison.
double stick_overlap_thesis(double eta, double beta, double chi, Interpolation interpolation = Interpolation::linear);
// Asymptotics for beta = 0 (3.41-3.45): e_n ~ (eta chi)^(-1/2) (linear) or
// (eta sqrt chi)^(-1/2) (square root) for chi <= 1; relative error 1/(2 x) + O(x^-2)
// with x = eta chi (resp. eta sqrt chi), so within 1% for x > 50.
double restitution_asymptotic(double eta, double chi, Interpolation interpolation = Interpolation::linear);

// ---- re-tuning the plastic range, appendix 3.C, eq. 3.46-3.48 -----------------
// The limit stiffness kp' for a new plasticity depth phi_f' such that every collision
// with d_max below the old d_max^p is unchanged: (kp-k1)^2/(kp phi_f) = (kp'-k1)^2/(kp' phi_f').
// Exact for the linear interpolation (it keeps k2(d_max) identical); phi_f' > 0.
double retune_limit_stiffness(double k1, double kp, double phi_f, double phi_f_new);

// ---- non-contact adhesion, eq. 3.18-3.21 ------------------------------------
// Exact for the reversible law of eq. 3.15-3.16 (any contact law inside).
double pull_in_restitution(double f_a, double kc_a, double reduced_mass, double v_inf);       // e_i (3.18b)
double pull_off_restitution(double f_a, double kc_a, double reduced_mass, double v_separation);  // e_o (3.20b); 0 if it cannot leave
double separation_speed_limit(double f_a, double kc_a, double reduced_mass);                  // sqrt(f_a^2/(m_r kc_a)) (3.21)

// ---- set-up helpers ---------------------------------------------------------
// Plastic-limit velocity v_p = sqrt(k1/m_r) d_max^p of a pair (eq. 3.14) [m/s].
double plastic_limit_velocity(const contact::Luding& law, const contact::Pair& pair);
// Time step of an explicit DEM: t_c/steps_per_contact with t_c = pi sqrt(m_r/k) of the stiffest
// branch (kp for the elasto-plastic law), the usual t_c/50 by default [s].
double time_step(double stiffest_stiffness, double reduced_mass, double steps_per_contact = 50.0);
double time_step(const contact::Luding& law, const contact::Pair& pair, double steps_per_contact = 50.0);

}  // namespace mesocontact::analytics
