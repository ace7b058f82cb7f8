// Random laws, pairs and impact velocities over many decades: every collision
// finishes with finite results, never creates energy (e <= 1), and the CVODE and
// exact integrators agree. (CVODE's error on e^2 grows with e_i^2 when the pull-in
// speed dwarfs the impact speed: the pull-off then cancels almost all of it.)
#define BOOST_TEST_MODULE robustness
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <iomanip>
#include <random>

#include "support.hpp"

using namespace test_support;
using collision::Method;
using contact::NonContactAdhesion;

BOOST_AUTO_TEST_CASE(random_collisions_finish_and_agree) {
  std::mt19937_64 rng(12122026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto decades = [&](double lo, double hi) { return std::pow(10.0, lo + (hi - lo) * u(rng)); };
  int stuck = 0, separated = 0;
  for (int i = 0; i < 800; ++i) {
    const auto pair = contact::Pair::equal_spheres(decades(-6, -2), decades(2, 4));
    const double k1 = decades(0, 6);
    const contact::Luding law({k1, k1 * (1 + decades(-2, 3)), u(rng) < 0.2 ? 0.0 : k1 * decades(-3, 2), decades(-4, 0),
                               u(rng) < 0.5 ? contact::Luding::Interpolation::linear
                                            : contact::Luding::Interpolation::square_root},
                              pair.reduced_radius);
    const double critical = 2 * std::sqrt(k1 * pair.reduced_mass);
    const double gamma = u(rng) < 0.3 ? 0.0 : critical * decades(-4, 0.5);
    const NonContactAdhesion adhesion{u(rng) < 0.5 ? 0.0 : decades(-9, -3), k1 * decades(-2, 1),
                                      u(rng) < 0.5 ? NonContactAdhesion::Mode::jump_in : NonContactAdhesion::Mode::reversible};
    const contact::LudingModel model(law, gamma, adhesion);
    const double v = decades(-8, 2);
    BOOST_TEST_CONTEXT(std::setprecision(17) << "case " << i << " k1 " << k1 << " gamma " << gamma << " f_a "
                                             << adhesion.force << " v " << v) {
      const auto a = collision::collide(model, pair, v, with(Method::exact));
      const auto b = collision::collide(model, pair, v, with(Method::cvode));
      for (const auto& r : {a, b}) {
        BOOST_TEST(std::isfinite(r.e));
        BOOST_TEST(r.e >= 0.0);
        BOOST_TEST(r.e <= 1.0 + 1e-9);
        BOOST_TEST(std::isfinite(r.delta_max));
        BOOST_TEST(std::isfinite(r.delta_stick));
        BOOST_TEST(std::isfinite(r.contact_time));
      }
      BOOST_TEST(std::abs(a.e * a.e - b.e * b.e) <= 1e-9 * std::fmax(1.0, a.e_i * a.e_i));
      (a.stuck ? stuck : separated)++;
    }
  }
  BOOST_TEST(stuck > 50);
  BOOST_TEST(separated > 50);
}

// At beta = beta* the two sticking limits meet at chi = 1 (chi_c1 = chi_c2 = 1): the pair
// reaches d = 0 on the unstable tensile branch with zero velocity, only asymptotically.
// Both integrators must end that collision (stuck, at rest on the separatrix) instead of
// following the exponential to overflow; just off it, e_n follows eq. 3.28-3.30.
BOOST_AUTO_TEST_CASE(separatrix_at_beta_star_and_chi_1_ends_cleanly) {
  using namespace test_support;
  const double eta = 4.0, beta = analytics::beta_star(eta);
  const auto model = luding_model(eta, beta);
  const auto pair = thesis_pair();
  const double vp = analytics::plastic_limit_velocity(model.elastic(), pair);
  for (auto m : {collision::Method::exact, collision::Method::cvode}) {
    const auto r = collision::collide(model, pair, vp, with(m));
    BOOST_TEST(std::isfinite(r.contact_time));
    BOOST_TEST(r.e_n < 1e-6);
    for (double chi : {1.0 - 1e-6, 1.0 + 1e-6}) {
      const auto s = collision::collide(model, pair, chi * vp, with(m));
      const double e2 = analytics::restitution_squared(eta, beta, chi);
      BOOST_TEST(std::fabs(s.e_n * s.e_n - std::max(e2, 0.0)) < 1e-9, "chi " << chi << " e_n " << s.e_n);
    }
  }
}
