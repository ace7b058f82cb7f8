// The closed forms of analytics/ against the CVODE and exact collisions over the
// whole range eta in [0.1, 1000], beta in [0, 100], chi in [1e-4, 1e2]: a grid and
// random samples, tolerance 1e-10 on e_n^2 and on the sticking overlap in units of d_max^p.
#define BOOST_TEST_MODULE collision_vs_closed_forms
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <iomanip>
#include <random>
#include <vector>

#include "support.hpp"

using namespace test_support;
namespace an = mesocontact::analytics;
using collision::Method;

namespace {

struct Case {
  double eta, beta, chi;
};

std::vector<Case> grid_and_samples() {
  std::vector<Case> cases;
  const double etas[] = {0.1, 0.5, 1.0, 2.0, 4.0, 10.0, 50.0, 200.0, 1000.0};
  const double betas[] = {0.0, 0.01, 0.1, 0.3333, 1.0, 3.0, 10.0, 100.0};
  for (double eta : etas)
    for (double beta : betas)
      for (int i = 0; i <= 24; ++i) cases.push_back({eta, beta, std::pow(10.0, -4.0 + 6.0 * i / 24.0)});
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 1500; ++i) {
    const double eta = std::pow(10.0, -1.0 + 4.0 * u(rng));
    const double beta = u(rng) < 0.1 ? 0.0 : std::pow(10.0, -3.0 + 5.0 * u(rng));
    cases.push_back({eta, beta, std::pow(10.0, -4.0 + 6.0 * u(rng))});
  }
  return cases;
}

void compare(Method method, an::Interpolation interpolation) {
  const auto pair = thesis_pair();
  const auto cases = grid_and_samples();
  double worst_e2 = 0, worst_stick = 0;
  int stuck = 0, case_b = 0;
  for (const Case& c : cases) {
    const auto model = luding_model(c.eta, c.beta, 0.0, interpolation);
    const double v_p = an::plastic_limit_velocity(model.elastic(), pair);
    const auto r = collision::collide(model, pair, c.chi * v_p, with(method));
    const double e2 = an::restitution_squared(c.eta, c.beta, c.chi, interpolation);
    const double err = std::abs(r.e_n * r.e_n - std::fmax(e2, 0.0));
    worst_e2 = std::fmax(worst_e2, err);
    BOOST_TEST_CONTEXT(std::setprecision(17) << "eta=" << c.eta << " beta=" << c.beta << " chi=" << c.chi) {
      BOOST_TEST(err <= 1e-10);
      // Where the closed form is clearly on one side, the numerics must agree on sticking.
      if (std::abs(e2) > 1e-9) BOOST_TEST(r.stuck == (e2 < 0.0));
      if (r.stuck && e2 < -1e-9) {
        ++stuck;
        const double dc = an::stick_overlap(c.eta, c.beta, c.chi, interpolation);
        const double got = r.delta_stick / model.elastic().plastic_limit_overlap();
        worst_stick = std::fmax(worst_stick, std::abs(got - dc));
        BOOST_TEST(std::abs(got - dc) <= 1e-10);
        if (c.beta > 0 && std::abs(dc - an::stick_overlap_thesis(c.eta, c.beta, c.chi, interpolation)) > 1e-6) ++case_b;
      }
      // e = e_i e_n e_o with e_i = e_o = 1 without non-contact adhesion.
      BOOST_TEST(r.e == (r.stuck ? 0.0 : r.e_n), boost::test_tools::tolerance(1e-12));
    }
  }
  BOOST_TEST_MESSAGE("method " << (method == Method::cvode ? "cvode" : "exact") << ": " << cases.size()
                               << " collisions, " << stuck << " stuck (" << case_b
                               << " off the thesis's eq. 3.33), max |de_n^2| = " << worst_e2
                               << ", max |d_stick/d_max^p error| = " << worst_stick);
  BOOST_TEST(stuck > 50);  // the sample does cover the sticking regime
}

}  // namespace

BOOST_AUTO_TEST_CASE(exact_method_linear_interpolation) { compare(Method::exact, an::Interpolation::linear); }
BOOST_AUTO_TEST_CASE(exact_method_square_root_interpolation) { compare(Method::exact, an::Interpolation::square_root); }
BOOST_AUTO_TEST_CASE(cvode_linear_interpolation) { compare(Method::cvode, an::Interpolation::linear); }
BOOST_AUTO_TEST_CASE(cvode_square_root_interpolation) { compare(Method::cvode, an::Interpolation::square_root); }
