#include "mesocontact/analytics/closed_forms.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mesocontact::analytics {
namespace {

namespace check = contact::check;

void eta_beta_chi(double eta, double beta, double chi) {
  check::positive("analytics", "plasticity eta", eta);
  check::non_negative("analytics", "adhesivity beta", beta);
  check::positive("analytics", "scaled velocity chi", chi);
}

[[noreturn]] void no_sticking(const char* what, double eta, double beta) {
  throw std::domain_error(std::string(what) + ": the pair never sticks for eta = " + std::to_string(eta) +
                          ", beta = " + std::to_string(beta) + " (sticking needs eta > 1 and beta >= beta* = 1/(eta-1))");
}

// The collision in units of k1 = 1, d_max^p = 1 (so m_r v_p^2 = 1): the unloading
// line (stiffness K, force-free overlap d0, tensile limit dmin) and the amplitude u
// of the motion about d0 after the turning point.
struct Unloading {
  double K, d0, dmin, u;
};

Unloading unloading(double eta, double beta, double chi, Interpolation interpolation) {
  const double K = unloading_ratio(eta, chi, interpolation);
  if (chi <= 1.0) {
    // d_max = chi; at d_max the elastic energy K u^2/2 equals (k1 d_max)^2/(2 K).
    return {K, (1.0 - 1.0 / K) * chi, (K - 1.0) / (K + beta) * chi, chi / K};
  }
  // Beyond the limit: k1 up to 1, then the kp line; K u^2 = chi^2 - 1 + 1/K.
  return {K, 1.0 - 1.0 / K, (K - 1.0) / (K + beta), std::sqrt((chi * chi - 1.0 + 1.0 / K) / K)};
}

}  // namespace

double spring_dashpot_contact_time(double k, double gamma0, double m) {
  check::positive("spring_dashpot", "stiffness k", k);
  check::non_negative("spring_dashpot", "damping gamma0", gamma0);
  check::positive("spring_dashpot", "reduced_mass", m);
  const double eta0 = gamma0 / (2 * m);
  const double w2 = k / m - eta0 * eta0;
  if (!(w2 > 0.0))
    throw std::domain_error("spring_dashpot: over-damped (gamma0 >= 2 sqrt(k m_r)): the pair does not separate");
  return std::numbers::pi / std::sqrt(w2);  // eq. 3.4
}

double spring_dashpot_restitution(double k, double gamma0, double m) {
  return std::exp(-gamma0 / (2 * m) * spring_dashpot_contact_time(k, gamma0, m));  // eq. 3.5
}

SpringDashpot spring_dashpot_for(double e, double t_c, double m) {
  check::finite("spring_dashpot_for", "restitution e", e);
  if (!(e > 0.0 && e <= 1.0)) check::fail("spring_dashpot_for", "restitution e", e, "it must be in (0, 1]");
  check::positive("spring_dashpot_for", "contact_time t_c", t_c);
  check::positive("spring_dashpot_for", "reduced_mass", m);
  const double eta0 = -std::log(e) / t_c, omega = std::numbers::pi / t_c;
  return {m * (omega * omega + eta0 * eta0), 2 * m * eta0};
}

double walton_braun_restitution(double k1, double k2) {
  (void)contact::WaltonBraun{k1, k2}.law();  // validates k1 > 0, k2 > k1
  return std::sqrt(k1 / k2);
}

double unloading_ratio(double eta, double chi, Interpolation interpolation) {
  check::positive("analytics", "plasticity eta", eta);
  check::positive("analytics", "scaled velocity chi", chi);
  if (chi >= 1.0) return 1.0 + eta;
  switch (interpolation) {
    case Interpolation::linear: return 1.0 + eta * chi;                   // eq. 3.27
    case Interpolation::square_root: return 1.0 + eta * std::sqrt(chi);  // eq. 3.44
    case Interpolation::constant: break;
  }
  throw std::invalid_argument("analytics: interpolation must be linear or square_root");
}

double restitution_squared(double eta, double beta, double chi, Interpolation interpolation) {
  eta_beta_chi(eta, beta, chi);
  if (chi > 1.0) {
    const double A = restitution_squared(eta, beta, 1.0, interpolation);
    return 1.0 + (A - 1.0) / (chi * chi);  // eq. 3.29-3.30: constant dissipation beyond the limit
  }
  const double K = unloading_ratio(eta, chi, interpolation);
  return 1.0 / K - beta * (K - 1.0) * (K - 1.0) / (K * (K + beta));  // eq. 3.28 with k2/k1 = K
}

double restitution(double eta, double beta, double chi, Interpolation interpolation) {
  return std::sqrt(std::fmax(0.0, restitution_squared(eta, beta, chi, interpolation)));
}

bool sticks(double eta, double beta, double chi, Interpolation interpolation) {
  return restitution_squared(eta, beta, chi, interpolation) < 0.0;
}

double beta_star(double eta) {
  check::positive("beta_star", "plasticity eta", eta);
  if (!(eta > 1.0)) throw std::domain_error("beta_star: for eta <= 1 no adhesivity makes the pair stick");
  return 1.0 / (eta - 1.0);  // eq. 3.40
}

double chi_c1(double eta, double beta, Interpolation interpolation) {
  eta_beta_chi(eta, beta, 1.0);
  if (!(eta > 1.0) || beta < beta_star(eta)) no_sticking("chi_c1", eta, beta);
  const double x = (1.0 + beta) / (beta * eta);  // k2/k1 - 1 = (1+beta)/beta, eq. 3.31-3.32
  return interpolation == Interpolation::square_root ? x * x : x;
}

double chi_c2(double eta, double beta, Interpolation interpolation) {
  eta_beta_chi(eta, beta, 1.0);
  if (!(eta > 1.0) || beta < beta_star(eta)) no_sticking("chi_c2", eta, beta);
  return std::sqrt(1.0 - restitution_squared(eta, beta, 1.0, interpolation));  // eq. 3.35-3.36
}

double stick_overlap(double eta, double beta, double chi, Interpolation interpolation) {
  eta_beta_chi(eta, beta, chi);
  const Unloading l = unloading(eta, beta, chi, interpolation);
  const double lower_turn = l.d0 - l.u;
  if (lower_turn > l.dmin) return lower_turn;  // case (b): at rest on the k2 line
  // case (a): kinetic energy K (u^2 - (d0-dmin)^2)/2 at d_min, spent on the tensile branch
  const double dc2 =
      beta > 0.0 ? l.dmin * l.dmin - l.K * (l.u * l.u - (l.d0 - l.dmin) * (l.d0 - l.dmin)) / beta : -1.0;
  if (!(dc2 > 0.0))
    throw std::domain_error("stick_overlap: the pair does not stick at eta = " + std::to_string(eta) +
                            ", beta = " + std::to_string(beta) + ", chi = " + std::to_string(chi));
  return std::sqrt(dc2);
}

double stick_overlap_thesis(double eta, double beta, double chi, Interpolation interpolation) {
  const double e2 = restitution_squared(eta, beta, chi, interpolation);
  if (!(e2 < 0.0)) throw std::domain_error("stick_overlap_thesis: the pair does not stick");
  return chi * std::sqrt(-e2 / beta);  // eq. 3.33
}

double restitution_asymptotic(double eta, double chi, Interpolation interpolation) {
  return 1.0 / std::sqrt(unloading_ratio(eta, chi, interpolation) - 1.0);  // eq. 3.42-3.45
}

double retune_limit_stiffness(double k1, double kp, double phi_f, double phi_f_new) {
  contact::Luding({k1, kp, 0.0, phi_f}, 1.0);  // validates k1, kp, phi_f
  check::positive("retune_limit_stiffness", "new plasticity_depth phi_f'", phi_f_new);
  const double AB = (kp - k1) * (kp - k1) / kp * (phi_f_new / phi_f);
  return 0.5 * (2 * k1 + AB + std::sqrt(AB * AB + 4 * k1 * AB));  // eq. 3.48
}

double pull_in_restitution(double f_a, double kc_a, double m, double v_inf) {
  contact::NonContactAdhesion{f_a, kc_a}.validate();
  check::positive("pull_in_restitution", "reduced_mass", m);
  check::positive("pull_in_restitution", "velocity v_inf", v_inf);
  if (f_a == 0.0) return 1.0;
  return std::sqrt(1.0 + f_a * f_a / (kc_a * m * v_inf * v_inf));  // eq. 3.18b
}

double pull_off_restitution(double f_a, double kc_a, double m, double v_s) {
  contact::NonContactAdhesion{f_a, kc_a}.validate();
  check::positive("pull_off_restitution", "reduced_mass", m);
  check::positive("pull_off_restitution", "separation speed v_s", v_s);
  if (f_a == 0.0) return 1.0;
  const double x = 1.0 - f_a * f_a / (kc_a * m * v_s * v_s);  // eq. 3.20b
  return x > 0.0 ? std::sqrt(x) : 0.0;                         // eq. 3.21
}

double separation_speed_limit(double f_a, double kc_a, double m) {
  contact::NonContactAdhesion{f_a, kc_a}.validate();
  check::positive("separation_speed_limit", "reduced_mass", m);
  return f_a > 0.0 ? f_a / std::sqrt(m * kc_a) : 0.0;
}

double plastic_limit_velocity(const contact::Luding& law, const contact::Pair& pair) {
  return std::sqrt(law.params().loading_stiffness / pair.reduced_mass) * law.plastic_limit_overlap();  // eq. 3.14
}

double time_step(double k, double m, double steps) {
  check::positive("time_step", "stiffest_stiffness", k);
  check::positive("time_step", "reduced_mass", m);
  check::positive("time_step", "steps_per_contact", steps);
  return std::numbers::pi * std::sqrt(m / k) / steps;
}

double time_step(const contact::Luding& law, const contact::Pair& pair, double steps) {
  return time_step(law.stiffest_stiffness(), pair.reduced_mass, steps);
}

}  // namespace mesocontact::analytics
