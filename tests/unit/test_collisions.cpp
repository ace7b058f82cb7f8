// collision/: the three integrators against each other and against the closed
// forms of the spring-dashpot, Walton-Braun, non-contact adhesion and the
// plastic-range re-tuning; energy conservation; velocity-Verlet orders; sweeps;
// input errors.
#define BOOST_TEST_MODULE collisions
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "support.hpp"

using namespace test_support;
namespace an = mesocontact::analytics;
using collision::Method;
using contact::NonContactAdhesion;
namespace tt = boost::test_tools;

namespace {

const auto pair = thesis_pair();
const double m = thesis_pair().reduced_mass;

contact::SpringDashpotModel lsd(double k, double gamma, NonContactAdhesion adh = {}) {
  return contact::SpringDashpotModel(contact::LinearSpringDashpot(k), gamma, adh);
}

// Least-squares slope of log(err) against log(dt).
double fitted_order(const std::vector<double>& dt, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(dt.size());
  for (std::size_t i = 0; i < dt.size(); ++i) {
    const double x = std::log(dt[i]), y = std::log(err[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Velocity-Verlet error in e, averaged over where contact starts within a step.
template <class Model>
double verlet_order(const Model& model, double v, double t_c, const char* label) {
  const double e_ref = collision::collide(model, pair, v, with(Method::exact)).e;
  std::vector<double> dts, errs;
  for (int k = 0; k < 5; ++k) {
    collision::Options o = with(Method::verlet);
    o.dt = t_c / 50.0 / std::pow(2.0, k);
    double err = 0;
    constexpr int phases = 32;
    for (int p = 0; p < phases; ++p) {
      o.phase = (p + 0.5) / phases;
      err += std::abs(collision::collide(model, pair, v, o).e - e_ref) / phases;
    }
    dts.push_back(o.dt);
    errs.push_back(err);
  }
  const double order = fitted_order(dts, errs);
  BOOST_TEST_MESSAGE("velocity Verlet, " << label << ": mean |de| = " << errs.front() << " at t_c/50, "
                                         << errs.back() << " at t_c/800, fitted order " << order);
  return order;
}

}  // namespace

BOOST_AUTO_TEST_CASE(spring_dashpot_restitution_and_contact_time) {
  const double k = 100.0, critical = 2 * std::sqrt(k * m);
  for (double g : {0.0, 0.01 * critical, 0.3 * critical, 0.9 * critical}) {
    const double e = an::spring_dashpot_restitution(k, g, m), t_c = an::spring_dashpot_contact_time(k, g, m);
    for (Method method : {Method::exact, Method::cvode}) {
      for (double v : {1e-4, 0.1, 10.0}) {
        const auto r = collision::collide(lsd(k, g), pair, v, with(method));
        BOOST_TEST_CONTEXT("gamma " << g << " v " << v << " method " << int(method)) {
          BOOST_TEST(std::abs(r.e * r.e - e * e) <= 1e-10);
          BOOST_TEST(r.contact_time == t_c, tt::tolerance(1e-9));
          BOOST_TEST(!r.stuck);
        }
      }
    }
  }
  // Over-damped: the pair creeps back to zero overlap and never leaves: e = 0.
  const auto r = collision::collide(lsd(k, 3 * critical), pair, 0.1, with(Method::exact));
  BOOST_TEST(r.stuck);
  BOOST_TEST(r.e == 0.0);
  BOOST_CHECK_THROW(an::spring_dashpot_contact_time(k, 3 * critical, m), std::domain_error);
  // A spring-dashpot set up from (e, t_c) gives them back.
  const auto sd = an::spring_dashpot_for(0.8, 1e-4, m);
  const auto back = collision::collide(lsd(sd.k, sd.gamma0), pair, 0.05, with(Method::exact));
  BOOST_TEST(back.e == 0.8, tt::tolerance(1e-13));
  BOOST_TEST(back.contact_time == 1e-4, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(walton_braun_restitution_is_sqrt_k1_over_k2) {
  for (double k2 : {101.0, 200.0, 1e4}) {
    const contact::LudingModel wb(contact::WaltonBraun{100.0, k2}.law(), 0.0);
    for (Method method : {Method::exact, Method::cvode})
      for (double v : {1e-5, 1e-2, 10.0}) {
        const auto r = collision::collide(wb, pair, v, with(method));
        BOOST_TEST(std::abs(r.e * r.e - 100.0 / k2) <= 1e-10);
      }
  }
}

BOOST_AUTO_TEST_CASE(thesis_sticking_overlap_at_chi_1) {
  const auto model = luding_model(4.0, 1.0);
  const double v_p = an::plastic_limit_velocity(model.elastic(), pair);
  for (Method method : {Method::exact, Method::cvode}) {
    const auto r = collision::collide(model, pair, v_p, with(method));
    BOOST_TEST(r.stuck);
    BOOST_TEST(r.delta_stick / model.elastic().plastic_limit_overlap() == 1 / std::sqrt(3.0), tt::tolerance(1e-10));
    BOOST_TEST(r.delta_max / model.elastic().plastic_limit_overlap() == 1.0, tt::tolerance(1e-10));
  }
}

BOOST_AUTO_TEST_CASE(elastic_collisions_conserve_energy) {
  // Undamped spring-dashpot, with and without reversible non-contact adhesion.
  for (const auto& model : {lsd(100.0, 0.0), lsd(100.0, 0.0, {5e-7, 100.0, NonContactAdhesion::Mode::reversible})}) {
    for (Method method : {Method::exact, Method::cvode}) {
      collision::Options o = with(method);
      o.record = true;
      const auto r = collision::collide(model, pair, 1e-4, o);
      BOOST_TEST(std::abs(r.e - 1.0) <= (method == Method::exact ? 1e-13 : 1e-10));
      BOOST_TEST(r.trajectory.size() > 20u);
      const double e0 = r.trajectory.front().kinetic + r.trajectory.front().potential;
      double worst = 0;
      for (const auto& s : r.trajectory) worst = std::max(worst, std::abs(s.kinetic + s.potential - e0));
      BOOST_TEST(worst / e0 <= (method == Method::exact ? 1e-12 : 1e-9));
    }
  }
  // On the elasto-plastic law the available elastic energy stays >= 0 and equals
  // (k1 d_max)^2/(2 k2) at the turning point (appendix 3.B).
  const auto model = luding_model(4.0, 1.0);
  collision::Options o = with(Method::exact);
  o.record = true;
  const auto r = collision::collide(model, pair, 0.3 * an::plastic_limit_velocity(model.elastic(), pair), o);
  double at_turn = 0, d_turn = 0;
  for (const auto& s : r.trajectory) {
    BOOST_TEST(s.available >= -1e-20);
    if (s.delta > d_turn) d_turn = s.delta, at_turn = s.available;
  }
  const double k2 = model.elastic().unloading_stiffness(d_turn);
  BOOST_TEST(at_turn == 0.5 * (100.0 * d_turn) * (100.0 * d_turn) / k2, tt::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(non_contact_adhesion_pull_in_and_pull_off) {
  const double f_a = 5e-7, kc = 100.0;
  const auto law = luding_law(4.0, 1.0);
  const contact::LudingModel reversible(law, 0.0, {f_a, kc, NonContactAdhesion::Mode::reversible});
  const contact::LudingModel jump_in(law, 0.0, {f_a, kc, NonContactAdhesion::Mode::jump_in});
  const double v_limit = an::separation_speed_limit(f_a, kc, m);
  int stuck_outside = 0, separated = 0;
  for (Method method : {Method::exact, Method::cvode}) {
    for (int i = 0; i <= 30; ++i) {
      const double v = 1e-6 * std::pow(10.0, 5.0 * i / 30.0);
      const auto r = collision::collide(reversible, pair, v, with(method));
      BOOST_TEST_CONTEXT("v " << v << " method " << int(method)) {
        BOOST_TEST(r.e_i == an::pull_in_restitution(f_a, kc, m, v), tt::tolerance(1e-10));  // eq. 3.18b
        const auto j = collision::collide(jump_in, pair, v, with(method));
        BOOST_TEST(j.e_i == 1.0);
        if (r.e_n > 0) {
          const double v_s = r.e_n * r.e_i * v;
          BOOST_TEST(r.e_o == an::pull_off_restitution(f_a, kc, m, v_s), tt::tolerance(1e-8));  // eq. 3.20b
          if (v_s < v_limit * (1 - 1e-9)) {  // eq. 3.21: turns back inside the range
            BOOST_TEST(r.stuck);
            BOOST_TEST(r.delta_stick < 0.0);
            BOOST_TEST(r.delta_stick > reversible.adhesion().range());
            ++stuck_outside;
          } else if (v_s > v_limit * (1 + 1e-9)) {
            BOOST_TEST(!r.stuck);
            BOOST_TEST(r.e == r.e_i * r.e_n * r.e_o, tt::tolerance(1e-12));  // eq. 3.17
            ++separated;
          }
        }
      }
    }
  }
  BOOST_TEST(stuck_outside > 0);
  BOOST_TEST(separated > 0);
}

BOOST_AUTO_TEST_CASE(cvode_and_exact_agree_with_viscosity_and_adhesion) {
  const auto law = luding_law(4.0, 1.0);
  const double v_p = an::plastic_limit_velocity(law, pair);
  double worst = 0;
  for (double gamma : {0.0, 5e-3, 2e-2})
    for (auto mode : {NonContactAdhesion::Mode::jump_in, NonContactAdhesion::Mode::reversible})
      for (double f_a : {0.0, 5e-7, 5e-5}) {
        const contact::LudingModel model(law, gamma, {f_a, 100.0, mode});
        for (int i = 0; i <= 20; ++i) {
          const double v = v_p * std::pow(10.0, -3.0 + 4.0 * i / 20.0);
          const auto a = collision::collide(model, pair, v, with(Method::exact));
          const auto b = collision::collide(model, pair, v, with(Method::cvode));
          BOOST_TEST_CONTEXT("gamma " << gamma << " f_a " << f_a << " mode " << int(mode) << " v " << v) {
            BOOST_TEST(a.stuck == b.stuck);
            BOOST_TEST(std::abs(a.e * a.e - b.e * b.e) <= 1e-10);
            BOOST_TEST(std::abs(a.e_n * a.e_n - b.e_n * b.e_n) <= 1e-10);
            BOOST_TEST(std::abs(a.delta_max - b.delta_max) <= 1e-10 * law.plastic_limit_overlap());
            worst = std::max(worst, std::abs(a.e * a.e - b.e * b.e));
          }
        }
      }
  BOOST_TEST_MESSAGE("max |e^2 cvode - e^2 exact| with viscosity and adhesion: " << worst);
}

BOOST_AUTO_TEST_CASE(retuned_plastic_range_leaves_slow_collisions_unchanged) {
  const double k1 = 100, kp = 500, phi = 0.05;
  for (double phi_new : {0.1, 0.5, 1.0}) {
    const double kp_new = an::retune_limit_stiffness(k1, kp, phi, phi_new);
    BOOST_TEST((kp - k1) * (kp - k1) / (kp * phi) == (kp_new - k1) * (kp_new - k1) / (kp_new * phi_new),
               tt::tolerance(1e-12));  // eq. 3.46
    const contact::LudingModel ref(contact::Luding({k1, kp, 100, phi}, pair.reduced_radius), 0.0);
    const contact::LudingModel tuned(contact::Luding({k1, kp_new, 100, phi_new}, pair.reduced_radius), 0.0);
    const double v_p = an::plastic_limit_velocity(ref.elastic(), pair);
    for (double chi : {1e-3, 0.01, 0.1, 0.3, 0.6, 0.99}) {
      const auto a = collision::collide(ref, pair, chi * v_p, with(Method::exact));
      const auto b = collision::collide(tuned, pair, chi * v_p, with(Method::exact));
      BOOST_TEST(a.e == b.e, tt::tolerance(1e-12));
      BOOST_TEST(a.stuck == b.stuck);
    }
    // Beyond the old limit the tuned law keeps dissipating: it differs.
    const auto a = collision::collide(ref, pair, 3 * v_p, with(Method::exact));
    const auto b = collision::collide(tuned, pair, 3 * v_p, with(Method::exact));
    BOOST_TEST(std::abs(a.e - b.e) > 1e-3);
  }
}

BOOST_AUTO_TEST_CASE(velocity_verlet_converges_at_the_order_the_force_allows) {
  const auto law = luding_law(4.0, 1.0);
  const double v_p = an::plastic_limit_velocity(law, pair);
  const double t_c = std::numbers::pi * std::sqrt(m / 500.0);
  // Continuous force (its slope jumps at the switches): second order.
  BOOST_TEST(verlet_order(contact::LudingModel(law, 0.0), 0.3 * v_p, t_c, "elasto-plastic, chi 0.3") >= 1.7);
  BOOST_TEST(verlet_order(contact::LudingModel(law, 0.0), 2.0 * v_p, t_c, "elasto-plastic, chi 2") >= 1.7);
  BOOST_TEST(verlet_order(lsd(100, 0.0), 0.1, std::numbers::pi * std::sqrt(m / 100), "undamped spring") >= 1.7);
  // The viscous force jumps from 0 to gamma0 v at contact start: first order.
  const double o = verlet_order(contact::LudingModel(law, 5e-3), 2.0 * v_p, t_c, "elasto-plastic, gamma0 5e-3");
  BOOST_TEST(o >= 0.7);
  BOOST_TEST(o <= 1.4);
}

BOOST_AUTO_TEST_CASE(sweeps_are_identical_for_any_thread_count) {
  const auto model = luding_model(4.0, 1.0, 1e-3);
  std::vector<double> v(101);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1e-3 * std::pow(1e3, double(i) / 100.0);
  for (Method method : {Method::exact, Method::cvode}) {
    const auto one = collision::sweep(model, pair, v, with(method), 1);
    const auto two = collision::sweep(model, pair, v, with(method), 2);
    for (std::size_t i = 0; i < v.size(); ++i) {
      BOOST_TEST(one[i].e == two[i].e);
      BOOST_TEST(one[i].delta_max == two[i].delta_max);
      BOOST_TEST(one[i].e == collision::collide(model, pair, v[i], with(method)).e);
    }
  }
  std::vector<collision::Model> models;
  for (double beta : {0.0, 0.5, 1.0, 2.0}) models.emplace_back(luding_model(4.0, beta));
  const auto r = collision::sweep_models(models, pair, 0.05, with(Method::exact), 2);
  for (std::size_t i = 0; i < models.size(); ++i)
    BOOST_TEST(r[i].e == collision::collide(models[i], pair, 0.05, with(Method::exact)).e);
}

BOOST_AUTO_TEST_CASE(bad_input_is_rejected) {
  const auto model = luding_model(4.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double v : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()})
    BOOST_CHECK_THROW(collision::collide(model, pair, v), std::invalid_argument);
  collision::Options o = with(Method::verlet);
  BOOST_CHECK_THROW(collision::collide(model, pair, 0.1, o), std::invalid_argument);  // no dt
  o.dt = 1e-3;
  BOOST_CHECK_THROW(collision::collide(model, pair, 0.1, o), std::invalid_argument);  // dt > t_c/5
  o.dt = 1e-7;
  o.phase = 1.0;
  BOOST_CHECK_THROW(collision::collide(model, pair, 0.1, o), std::invalid_argument);
  collision::Options c;
  c.rtol = 0;
  BOOST_CHECK_THROW(collision::collide(model, pair, 0.1, c), std::invalid_argument);
  c.rtol = 1e-17;  // below what double precision can deliver
  BOOST_CHECK_THROW(collision::collide(model, pair, 0.1, c), std::invalid_argument);
  c.rtol = 1e-10;
  c.atol = -1;
  BOOST_CHECK_THROW(collision::collide(model, pair, 0.1, c), std::invalid_argument);
  const std::vector<double> vs = {0.1, -0.1};
  BOOST_CHECK_THROW(collision::sweep(model, pair, vs, with(Method::exact), 2), std::invalid_argument);
}
