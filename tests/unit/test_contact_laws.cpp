// contact/: branch definitions, history rules, force continuity across every
// switch (re-loading from the tensile branch included), the explicit update, the
// tangential law, and every validation error.
#define BOOST_TEST_MODULE contact_laws
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mesocontact/contact/tangential.hpp"
#include "support.hpp"

using namespace test_support;
using contact::Luding;
using Interp = contact::Luding::Interpolation;

namespace {

// Drive the explicit update along an overlap path and return (d, f) pairs.
template <class Model>
std::vector<std::pair<double, double>> walk(const Model& model, const std::vector<double>& knots, double step) {
  std::vector<std::pair<double, double>> out;
  auto s = model.far_apart();
  double d = knots.front();
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const double target = knots[k];
    const int n = static_cast<int>(std::ceil(std::abs(target - d) / step));
    const double d_start = d;
    for (int i = 1; i <= n; ++i) {
      d = d_start + (target - d_start) * i / n;
      s = model.update(s, d);
      out.emplace_back(d, model.line(s).force(d, 0.0));
    }
  }
  return out;
}

// A continuous piecewise-linear force changes by at most k_max |dd| per step.
void check_lipschitz(const std::vector<std::pair<double, double>>& path, double k_max, double jump_allowed = 0.0) {
  int violations = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double dd = std::abs(path[i].first - path[i - 1].first);
    const double df = std::abs(path[i].second - path[i - 1].second);
    if (df > k_max * dd * (1 + 1e-9) + jump_allowed + 1e-15) ++violations;
  }
  BOOST_TEST(violations == 0);
}

}  // namespace

BOOST_AUTO_TEST_CASE(branch_geometry_eq_3_8_to_3_11) {
  const auto law = luding_law(4.0, 1.0);
  const double dp = law.plastic_limit_overlap();
  BOOST_TEST(dp == 500.0 / 400.0 * 0.05 * thesis_pair().reduced_radius, boost::test_tools::tolerance(1e-15));
  const double dmax = 0.5 * dp;
  const double k2 = law.unloading_stiffness(dmax);
  BOOST_TEST(k2 == 100.0 + 400.0 * 0.5, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(law.force_free_overlap(dmax) == (1 - 100.0 / k2) * dmax, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(law.tensile_limit_overlap(dmax) == (k2 - 100.0) / (k2 + 100.0) * dmax, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(law.unloading_stiffness(2 * dp) == 500.0);  // limit branch
  const auto sq = luding_law(4.0, 1.0, Interp::square_root);
  BOOST_TEST(sq.unloading_stiffness(0.25 * dp) == 100.0 * (1 + 4.0 * 0.5), boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(every_switch_is_continuous_in_the_elastic_force) {
  // For states on every branch, the line before and after each switch agree at the switching point.
  for (Interp interp : {Interp::linear, Interp::square_root, Interp::constant}) {
    const Luding law = interp == Interp::constant ? contact::WaltonBraun{100.0, 300.0}.law()
                                                  : luding_law(4.0, 2.0, interp);
    const double scale = interp == Interp::constant ? 1e-4 : law.plastic_limit_overlap();
    for (double x : {0.1, 0.5, 0.9, 1.0, 1.7}) {
      const double dmax = x * scale;
      for (auto branch : {Luding::Branch::loading, Luding::Branch::unloading, Luding::Branch::limit, Luding::Branch::tensile}) {
        Luding::State s{branch, dmax};
        if (branch == Luding::Branch::tensile) s.max_overlap = law.reloading_max_overlap(0.3 * dmax);
        if (branch == Luding::Branch::limit && interp == Interp::constant) continue;
        if (branch == Luding::Branch::loading && x > 1.0) continue;  // loading ends at d_max^p
        for (const auto& sw : law.switches(s)) {
          const double at = sw.at;
          const auto before = law.track(s, at);
          const auto after = law.transition(s, sw, at);
          const double f0 = law.line(before).elastic(at), f1 = law.line(after).elastic(at);
          BOOST_TEST_CONTEXT("interp " << int(interp) << " branch " << int(branch) << " target " << sw.target
                                       << " at " << at) {
            BOOST_TEST(std::abs(f1 - f0) <= 1e-12 * (std::abs(f0) + law.stiffest_stiffness() * at));
          }
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(reloading_history_matches_tensile_limit) {
  for (Interp interp : {Interp::linear, Interp::square_root, Interp::constant}) {
    const Luding law = interp == Interp::constant ? contact::WaltonBraun{100.0, 300.0}.law() : luding_law(50.0, 0.7, interp);
    const double scale = interp == Interp::constant ? 1e-4 : law.plastic_limit_overlap();
    for (double y : {1e-6, 1e-3, 0.1, 0.5, 0.8}) {
      const double d = y * (interp == Interp::constant ? scale : law.tensile_limit_overlap(scale));
      const double dmax = law.reloading_max_overlap(d);
      BOOST_TEST(law.tensile_limit_overlap(dmax) == d, boost::test_tools::tolerance(1e-13));
    }
  }
}

BOOST_AUTO_TEST_CASE(explicit_update_follows_history_rules) {
  const auto model = luding_model(4.0, 1.0);
  const auto& law = model.elastic();
  const double dp = law.plastic_limit_overlap();
  auto s = model.update(model.far_apart(), 0.4 * dp);
  BOOST_TEST(s.elastic.max_overlap == 0.4 * dp);
  BOOST_TEST(model.line(s).force(0.4 * dp, 0) == 100.0 * 0.4 * dp, boost::test_tools::tolerance(1e-14));
  // One big step down to below d_min lands on the tensile branch with the re-loading history.
  const double d_min = law.tensile_limit_overlap(0.4 * dp);
  s = model.update(s, 0.5 * d_min);
  BOOST_TEST(int(s.elastic.branch) == int(Luding::Branch::tensile));
  BOOST_TEST(model.line(s).force(0.5 * d_min, 0) == -100.0 * 0.5 * d_min, boost::test_tools::tolerance(1e-14));
  // Re-loading: the force leaves the tensile branch continuously on the matched k2 line.
  const double k2 = law.unloading_stiffness(law.reloading_max_overlap(0.5 * d_min));
  const double d_up = 0.5 * d_min * (1 + 1e-3);
  s = model.update(s, d_up);
  BOOST_TEST(int(s.elastic.branch) == int(Luding::Branch::unloading));
  BOOST_TEST(model.line(s).force(d_up, 0) == -100.0 * 0.5 * d_min + k2 * (d_up - 0.5 * d_min),
             boost::test_tools::tolerance(1e-10));
  // Beyond the limit: elastic on kp.
  s = model.update(s, 1.5 * dp);
  BOOST_TEST(int(s.elastic.branch) == int(Luding::Branch::limit));
  BOOST_TEST(model.line(s).force(1.5 * dp, 0) == 500.0 * (1.5 * dp - (1 - 0.2) * dp), boost::test_tools::tolerance(1e-13));
  // Contact loss resets the history.
  s = model.update(s, -1e-9);
  BOOST_TEST(int(s.phase) == int(contact::LudingModel::Phase::apart));
  BOOST_TEST(s.touched);
  s = model.update(s, 0.1 * dp);
  BOOST_TEST(s.elastic.max_overlap == 0.1 * dp);
}

BOOST_AUTO_TEST_CASE(force_is_continuous_along_cyclic_paths) {
  for (Interp interp : {Interp::linear, Interp::square_root}) {
    const auto model = luding_model(4.0, 2.0, 0.0, interp);
    const double dp = model.elastic().plastic_limit_overlap();
    // load, unload into tension, re-load from tension, plastic again, limit, back out.
    const std::vector<double> knots = {0.0, 0.5 * dp, 0.05 * dp, 0.3 * dp, 0.02 * dp, 0.6 * dp, 1.4 * dp, 0.01 * dp,
                                       0.2 * dp, -0.1 * dp};
    check_lipschitz(walk(model, knots, 1e-4 * dp), 500.0);
  }
  // Walton-Braun and the spring-dashpot.
  const contact::LudingModel wb(contact::WaltonBraun{100.0, 250.0}.law(), 0.0);
  check_lipschitz(walk(wb, {0.0, 1e-4, 2e-5, 8e-5, 0.0, -1e-5}, 1e-8), 250.0);
  const contact::SpringDashpotModel lsd(contact::LinearSpringDashpot(100.0), 0.0);
  check_lipschitz(walk(lsd, {-1e-5, 1e-4, -1e-5}, 1e-8), 100.0);
  // Reversible non-contact adhesion: continuous at d_a and at d = 0.
  const contact::LudingModel adh(luding_law(4.0, 1.0), 0.0, {5e-7, 100.0, contact::NonContactAdhesion::Mode::reversible});
  check_lipschitz(walk(adh, {-2e-8, 1e-6, -2e-8}, 1e-10), 500.0);
  // Jump-in: the only jump is -f_a at first contact.
  const contact::LudingModel jump(luding_law(4.0, 1.0), 0.0, {5e-7, 100.0, contact::NonContactAdhesion::Mode::jump_in});
  const auto path = walk(jump, {-2e-8, 1e-6, -2e-8}, 1e-10);
  check_lipschitz(path, 500.0, 5e-7 * (1 + 1e-12));
}

BOOST_AUTO_TEST_CASE(tangential_spring_and_coulomb_sliding) {
  const contact::CoulombFriction law{2.0 / 7.0 * 100.0, 0.0, 0.5};
  const contact::Vec3 n{0, 0, 1};
  // Sticking: f_t = -kt xi.
  auto r = law.update({}, n, {1e-3, 0, 0}, 1e-3, 1.0);
  BOOST_TEST(!r.sliding);
  BOOST_TEST(r.force.x == -law.stiffness * 1e-6, boost::test_tools::tolerance(1e-14));
  // Sliding: |f_t| = mu |f_n| and the spring matches it.
  r = law.update({1.0, 0, 0}, n, {0, 0, 0}, 1e-3, 1.0);
  BOOST_TEST(r.sliding);
  BOOST_TEST(contact::norm(r.force) == 0.5, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(r.displacement.x == 0.5 / law.stiffness, boost::test_tools::tolerance(1e-14));
  // Rotation into the tangent plane keeps the length.
  r = law.update({3e-4, 0, 4e-4}, n, {0, 0, 0}, 1e-3, 1.0);
  BOOST_TEST(r.displacement.z == 0.0);
  BOOST_TEST(contact::norm(r.displacement) == 5e-4, boost::test_tools::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(the_tangential_registry_gives_each_part_its_model) {
  // Each entry of TangentialParts builds its own model (the engine's kernel is templated on it):
  // the constant spring keeps kt, Mindlin's is 8 G* sqrt(R* d) at the overlap, and both slide
  // with the same Coulomb rule (one stuck step: f_t = -kt v_t dt).
  contact::CoulombSpring c;
  c.kt = 30.0, c.gamma_t = 0.0, c.mu = 0.5;
  contact::MindlinSpring m;
  m.G_star = 4e6, m.gamma_t = 0.0, m.mu = 0.5;
  const contact::TangentialPart pc(c), pm(m);
  BOOST_TEST(std::string(pc.name()) == "coulomb");
  BOOST_TEST(std::string(pm.class_name()) == "Mindlin");
  BOOST_TEST(pm.describe().find("Mindlin(G_star=4e+06") == 0);
  const auto fc = std::get<contact::CoulombFriction>(pc.model());  // a copy: model() returns a value
  const auto fm = std::get<contact::MindlinFriction>(pm.model());
  const double R = 0.5e-3, d = 1e-6, kt_m = 8.0 * 4e6 * std::sqrt(R * d);
  BOOST_TEST(fc.stiffness_at(R, d) == 30.0);
  BOOST_TEST(fm.stiffness_at(R, d) == kt_m, boost::test_tools::tolerance(1e-15));
  const contact::Vec3 n{0, 0, 1}, vt{1e-3, 0, 0};
  BOOST_TEST(fc.update({}, n, vt, 1e-3, 1.0).force.x == -30.0 * 1e-6, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(fm.update({}, n, vt, 1e-3, 1.0, fm.stiffness_at(R, d)).force.x == -kt_m * 1e-6,
             boost::test_tools::tolerance(1e-14));
  // the default part exerts nothing; a bad entry is refused when it becomes a part
  BOOST_TEST(!std::get<contact::CoulombFriction>(contact::TangentialPart().model()).active());
  m.G_star = -1.0;
  expect_invalid([&] { (void)contact::TangentialPart(m); }, "G_star");
  c.kt = 0.0;
  expect_invalid([&] { (void)contact::TangentialPart(c); }, "mu > 0 needs a tangential stiffness kt > 0");
}

BOOST_AUTO_TEST_CASE(validation_errors_name_parameter_and_rule) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto luding = [](double k1, double kp, double kc, double phi, double r = 1e-3) {
    return [=] { (void)Luding({k1, kp, kc, phi}, r); };
  };
  expect_invalid(luding(0, 500, 100, 0.05), "loading_stiffness k1");
  expect_invalid(luding(-1, 500, 100, 0.05), "loading_stiffness k1");
  expect_invalid(luding(nan, 500, 100, 0.05), "loading_stiffness k1");
  expect_invalid(luding(100, 100, 100, 0.05), "limit_stiffness kp");
  expect_invalid(luding(100, 50, 100, 0.05), "must exceed loading_stiffness");
  expect_invalid(luding(100, inf, 100, 0.05), "limit_stiffness kp");
  expect_invalid(luding(100, 500, -1, 0.05), "adhesive_stiffness kc");
  expect_invalid(luding(100, 500, nan, 0.05), "adhesive_stiffness kc");
  expect_invalid(luding(100, 500, 100, 0), "plasticity_depth phi_f");
  expect_invalid(luding(100, 500, 100, -0.1), "plasticity_depth phi_f");
  expect_invalid(luding(100, 500, 100, inf), "plasticity_depth phi_f");
  expect_invalid(luding(100, 500, 100, 0.05, 0.0), "reduced_radius");
  expect_invalid([] { (void)contact::LinearSpringDashpot(0.0); }, "stiffness k");
  expect_invalid([] { (void)contact::WaltonBraun{100, 100}.law(); }, "unloading_stiffness k2");
  expect_invalid([] { (void)contact::WaltonBraun{-1, 100}.law(); }, "loading_stiffness k1");
  expect_invalid([] { contact::NonContactAdhesion{-1e-7, 100}.validate(); }, "force f_a");
  expect_invalid([] { contact::NonContactAdhesion{1e-7, 0}.validate(); }, "stiffness kc_a");
  expect_invalid([] { (void)contact::SpringDashpotModel(contact::LinearSpringDashpot(1.0), -1.0); }, "viscosity gamma0");
  expect_invalid([] { (void)contact::LudingModel(luding_law(4, 1), 0.0, {1e-7, -2.0}); }, "stiffness kc_a");
  expect_invalid([] { (void)contact::Pair::equal_spheres(0.0, 2000); }, "radius");
  expect_invalid([nan] { (void)contact::Pair::equal_spheres(1e-3, nan); }, "density");
  expect_invalid([] { (void)contact::Pair::masses(1e-3, 1e-3, -1, 1e-3); }, "mass m2");
  expect_invalid([] { contact::CoulombFriction{0, 0, 0.5}.validate(); }, "stiffness kt");
  expect_invalid([] { contact::CoulombFriction{1, 0, -0.5}.validate(); }, "friction mu_p");
}

BOOST_AUTO_TEST_CASE(the_registry_builds_every_law_from_its_names_and_values) {
  // Each registered law rebuilds from its registry name and its table's values (what restart
  // files store), and refuses an unknown or missing parameter and a value of the wrong type.
  using contact::NormalLaw;
  std::vector<std::string_view> names, classes;
  contact::NormalLaws::for_each([&]<class E>() {
    names.push_back(E::name), classes.push_back(E::class_name);
    const auto table = NormalLaw::parameters_of(E::name);
    NormalLaw::Values given;
    for (const auto& p : table) {
      BOOST_TEST(std::isnan(std::get_if<double>(&p.default_value) ? *std::get_if<double>(&p.default_value) : 0.0) == p.required,
                 E::name << "." << p.field.name << ": a required number starts as NaN, and only it");
      if (!p.required) continue;
      const double inside = std::isfinite(p.range.hi) ? 0.5 * (p.range.lo + p.range.hi)  // phi_f
                            : std::string(p.field.name) == "k2" ? 300.0 : std::string(p.field.name) == "kp" ? 500.0 : 100.0;
      given.emplace_back(p.field.name, inside);
    }
    // every number refuses NaN and a value just outside its stated range, naming the range
    for (const auto& p : table) {
      if (p.option || p.same_as) continue;
      std::vector<double> outside{std::numeric_limits<double>::quiet_NaN()};
      if (std::isfinite(p.range.lo)) outside.push_back(p.range.lo_closed ? std::nextafter(p.range.lo, -1e300) : p.range.lo);
      if (std::isfinite(p.range.hi)) outside.push_back(p.range.hi_closed ? std::nextafter(p.range.hi, 1e300) : p.range.hi);
      for (double x : outside) {
        auto bad = given;
        std::erase_if(bad, [&](const auto& g) { return g.first == p.field.name; });
        bad.emplace_back(p.field.name, x);
        expect_invalid([&] { (void)NormalLaw::build(E::name, bad); }, std::string(p.field.name) + " [" + p.field.unit +
                                                                          "] must be finite and " + p.range.text());
      }
    }
    const NormalLaw law = NormalLaw::build(E::name, given);
    BOOST_TEST(NormalLaw::build(law.name(), law.values()).describe() == law.describe());
    BOOST_TEST(NormalLaw::build(law.class_name(), law.values()).describe() == law.describe());
    BOOST_TEST(law.values().size() == table.size());
    expect_invalid([&] { (void)NormalLaw::build(E::name, {}); }, "needs");
    auto unknown = given;
    unknown.emplace_back("stiffnes", 1.0);
    expect_invalid([&] { (void)NormalLaw::build(E::name, unknown); }, "no parameter \"stiffnes\"");
    auto text = given;
    text.front().second = std::string("soft");
    expect_invalid([&] { (void)NormalLaw::build(E::name, text); }, "is a number");
  });
  BOOST_TEST(names.size() == contact::NormalLaws::size);
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j) BOOST_TEST((names[i] != names[j] && classes[i] != classes[j]));
  expect_invalid([] { (void)NormalLaw::unset("hooke"); }, "is not one of spring_dashpot");
}
