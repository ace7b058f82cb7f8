#pragma once
// Shared set-up for the tests: the thesis's particles and laws built from the
// dimensionless (eta, beta) of eq. 3.26.
#include "mesocontact/analytics/closed_forms.hpp"
#include "mesocontact/collision/collision.hpp"
#include "mesocontact/contact/normal_law.hpp"

#include <stdexcept>
#include <string>

namespace test_support {

using namespace mesocontact;

inline contact::Pair thesis_pair() { return contact::Pair::equal_spheres(1.1e-3, 2000.0); }

// k1 = 100 N/m, kp = k1 (1 + eta), kc = beta k1, phi_f = 0.05 (fig. 3.7).
inline contact::Luding luding_law(double eta, double beta,
                                  contact::Luding::Interpolation interpolation = contact::Luding::Interpolation::linear,
                                  double phi_f = 0.05) {
  const double k1 = 100.0;
  return contact::Luding({k1, k1 * (1.0 + eta), beta * k1, phi_f, interpolation}, thesis_pair().reduced_radius);
}

inline contact::LudingModel luding_model(double eta, double beta, double viscosity = 0.0,
                                         contact::Luding::Interpolation interpolation =
                                             contact::Luding::Interpolation::linear) {
  return contact::LudingModel(luding_law(eta, beta, interpolation), viscosity);
}

inline collision::Options with(collision::Method m) {
  collision::Options o;
  o.method = m;
  return o;
}

// f() must throw std::invalid_argument whose message contains `needle` (the value and the rule).
// Needs the Boost.Test macros (include it after the test runner).
template <class F>
void expect_invalid(F&& f, const std::string& needle) {
  try {
    f();
    BOOST_ERROR("no exception for " << needle);
  } catch (const std::invalid_argument& e) {
    BOOST_TEST_CONTEXT(e.what()) { BOOST_TEST(std::string(e.what()).find(needle) != std::string::npos); }
  }
}

}  // namespace test_support
