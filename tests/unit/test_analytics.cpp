// analytics/: the thesis's own numbers, internal consistency of the closed
// forms, and their stated domains (errors outside them).
#define BOOST_TEST_MODULE analytics
#include <boost/test/included/unit_test.hpp>
#include <cmath>

#include "support.hpp"

using namespace test_support;
namespace an = mesocontact::analytics;
namespace tt = boost::test_tools;
using Interp = an::Interpolation;

BOOST_AUTO_TEST_CASE(thesis_figure_values) {
  // eta = 4, beta = 1 (fig. 3.7): chi_c1 = 0.5, chi_c2 = 2/sqrt(3), d_c/d_max^p = 1/sqrt(3) at chi = 1.
  BOOST_TEST(an::chi_c1(4, 1) == 0.5, tt::tolerance(1e-15));
  BOOST_TEST(an::chi_c2(4, 1) == 2 / std::sqrt(3.0), tt::tolerance(1e-15));
  BOOST_TEST(an::stick_overlap(4, 1, 1.0) == 1 / std::sqrt(3.0), tt::tolerance(1e-15));
  BOOST_TEST(an::stick_overlap_thesis(4, 1, 1.0) == 1 / std::sqrt(3.0), tt::tolerance(1e-15));
  BOOST_TEST(an::beta_star(4) == 1.0 / 3.0, tt::tolerance(1e-15));
  // The thesis's form of chi_c1 (eq. 3.32) is the same number.
  for (double beta : {0.4, 1.0, 7.0}) {
    const double thesis = (1 + std::sqrt(1 + 4 * beta * (1 + beta))) / (2 * beta * 4);
    BOOST_TEST(an::chi_c1(4, beta) == thesis, tt::tolerance(1e-14));
  }
  // The reference pair: reduced mass 5.6e-6 kg (radius 1.1 mm, 2000 kg/m^3) and v_p.
  const auto pair = thesis_pair();
  BOOST_TEST(pair.reduced_mass == 5.575e-6, tt::tolerance(1e-3));
  const auto law = luding_law(4, 1);
  BOOST_TEST(an::plastic_limit_velocity(law, pair) ==
                 std::sqrt(100 / pair.reduced_mass) * 1.25 * 0.05 * 1.1e-3,
             tt::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(sticking_thresholds_are_roots_of_the_restitution) {
  for (Interp interp : {Interp::linear, Interp::square_root})
    for (double eta : {1.5, 4.0, 50.0, 1000.0})
      for (double f : {1.0, 1.5, 10.0, 100.0}) {
        const double beta = f * an::beta_star(eta);
        const double c1 = an::chi_c1(eta, beta, interp), c2 = an::chi_c2(eta, beta, interp);
        BOOST_TEST(std::abs(an::restitution_squared(eta, beta, c1, interp)) <= 1e-12);
        BOOST_TEST(std::abs(an::restitution_squared(eta, beta, c2, interp)) <= 1e-12);
        BOOST_TEST(c1 <= 1.0 + 1e-12);
        BOOST_TEST(c2 >= 1.0 - 1e-12);
        if (f > 1.0) BOOST_TEST(an::sticks(eta, beta, std::sqrt(c1 * c2), interp));
        BOOST_TEST(!an::sticks(eta, beta, 0.5 * c1, interp));
      }
  // beta = beta*: sticking only at chi = 1.
  BOOST_TEST(an::chi_c1(4, 1.0 / 3.0) == 1.0, tt::tolerance(1e-14));
  BOOST_TEST(an::chi_c2(4, 1.0 / 3.0) == 1.0, tt::tolerance(1e-7));
}

BOOST_AUTO_TEST_CASE(restitution_regimes_and_asymptotics) {
  // Continuous at chi = 1; -> 1 for chi -> 0 and chi -> inf.
  BOOST_TEST(an::restitution(4, 1, 1 - 1e-12) == an::restitution(4, 1, 1 + 1e-12), tt::tolerance(1e-9));
  BOOST_TEST(an::restitution(50, 0.1, 1e-9) == 1.0, tt::tolerance(1e-6));
  BOOST_TEST(an::restitution(50, 0.1, 1e6) == 1.0, tt::tolerance(1e-6));
  // beta = 0: Walton-Braun with load-dependent k2 (eq. 3.41-3.45).
  BOOST_TEST(an::restitution(5, 0, 0.3) == 1 / std::sqrt(1 + 5 * 0.3), tt::tolerance(1e-15));
  for (double eta : {50.0, 500.0}) {
    const double chi = 0.5;
    BOOST_TEST(an::restitution(eta, 0, chi) / an::restitution_asymptotic(eta, chi) == 1.0, tt::tolerance(2.0 / (eta * chi)));
    BOOST_TEST(an::restitution(eta, 0, chi, Interp::square_root) / an::restitution_asymptotic(eta, chi, Interp::square_root) ==
                   1.0,
               tt::tolerance(2.0 / (eta * std::sqrt(chi))));
  }
  // Local log-log slopes -1/2 (linear) and -1/4 (square root) for eta chi >> 1.
  const double eta = 1e6, a = 1e-3, b = 1e-2;
  BOOST_TEST(std::log(an::restitution(eta, 0, b) / an::restitution(eta, 0, a)) / std::log(b / a) == -0.5,
             tt::tolerance(1e-3));
  BOOST_TEST(std::log(an::restitution(eta, 0, b, Interp::square_root) / an::restitution(eta, 0, a, Interp::square_root)) /
                     std::log(b / a) ==
                 -0.25,
             tt::tolerance(1e-2));
  BOOST_TEST(an::walton_braun_restitution(100, 400) == 0.5);
}

BOOST_AUTO_TEST_CASE(setup_helpers_round_trip) {
  const double m = thesis_pair().reduced_mass;
  for (double e : {0.1, 0.5, 0.9, 1.0}) {
    const auto sd = an::spring_dashpot_for(e, 2e-4, m);
    BOOST_TEST(an::spring_dashpot_restitution(sd.k, sd.gamma0, m) == e, tt::tolerance(1e-14));
    BOOST_TEST(an::spring_dashpot_contact_time(sd.k, sd.gamma0, m) == 2e-4, tt::tolerance(1e-14));
  }
  const auto law = luding_law(4, 1);
  BOOST_TEST(an::time_step(law, thesis_pair()) == std::acos(-1.0) * std::sqrt(m / 500.0) / 50, tt::tolerance(1e-15));
  // The thesis's bulk runs: k = 100 N/m, a = 1.1 mm, dt = 1.485e-5 s is about t_c/50 for the lightest pair.
  BOOST_TEST(an::time_step(100, 0.5 * 2000 * 4.0 / 3.0 * std::acos(-1.0) * std::pow(1.1e-3 / std::sqrt(2), 3), 50) > 0);
  // Re-tuning to the same depth is the identity.
  BOOST_TEST(an::retune_limit_stiffness(100, 500, 0.05, 0.05) == 500.0, tt::tolerance(1e-14));
  BOOST_TEST(an::retune_limit_stiffness(100, 500, 0.05, 0.5) > 500.0);
}

BOOST_AUTO_TEST_CASE(outside_the_domain_is_an_error) {
  BOOST_CHECK_THROW(an::restitution(0, 1, 0.5), std::invalid_argument);
  BOOST_CHECK_THROW(an::restitution(4, -1, 0.5), std::invalid_argument);
  BOOST_CHECK_THROW(an::restitution(4, 1, 0), std::invalid_argument);
  BOOST_CHECK_THROW(an::restitution(4, 1, std::nan("")), std::invalid_argument);
  BOOST_CHECK_THROW(an::chi_c1(4, 0.1), std::domain_error);  // beta < beta*
  BOOST_CHECK_THROW(an::chi_c2(0.5, 10), std::domain_error);  // eta <= 1
  BOOST_CHECK_THROW(an::beta_star(1.0), std::domain_error);
  BOOST_CHECK_THROW(an::stick_overlap(4, 1, 0.1), std::domain_error);  // does not stick
  BOOST_CHECK_THROW(an::stick_overlap(4, 0, 0.7), std::domain_error);
  BOOST_CHECK_THROW(an::retune_limit_stiffness(100, 500, 0.05, 0), std::invalid_argument);
  BOOST_CHECK_THROW(an::retune_limit_stiffness(100, 90, 0.05, 0.1), std::invalid_argument);
  BOOST_CHECK_THROW(an::spring_dashpot_for(0, 1e-4, 1e-6), std::invalid_argument);
  BOOST_CHECK_THROW(an::spring_dashpot_for(1.2, 1e-4, 1e-6), std::invalid_argument);
  BOOST_CHECK_THROW(an::pull_in_restitution(-1, 100, 1e-6, 0.1), std::invalid_argument);
  BOOST_CHECK_THROW(an::time_step(0, 1e-6), std::invalid_argument);
  BOOST_CHECK_THROW(an::walton_braun_restitution(100, 50), std::invalid_argument);
}
