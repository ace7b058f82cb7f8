// Benchmark (not a test): median microseconds per collision for each method,
// non-sticking and sticking, at the thesis's fig. 3.7 parameters; the accuracy
// reached; a 1000-point restitution curve on all cores; velocity-Verlet error
// at dt = t_c/50. Usage: bench_collision [rtol atol] [repeats]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "mesocontact/analytics/closed_forms.hpp"
#include "mesocontact/collision/collision.hpp"

using namespace mesocontact;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x[x.size() / 2];
}

template <class F>
double median_us(F&& f, int inner, int repeats) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto a = Clock::now();
    for (int i = 0; i < inner; ++i) f();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count() / inner);
  }
  return median(t);
}

}  // namespace

int main(int argc, char** argv) {
  collision::Options cv;
  if (argc >= 3) {
    cv.rtol = std::atof(argv[1]);
    cv.atol = std::atof(argv[2]);
  }
  const int repeats = argc >= 4 ? std::atoi(argv[3]) : 7;
  collision::Options ex;
  ex.method = collision::Method::exact;

  const auto pair = contact::Pair::equal_spheres(1.1e-3, 2000.0);
  const contact::Luding law({1e2, 5e2, 1e2, 0.05}, pair.reduced_radius);
  const contact::LudingModel model(law, 0.0);
  const double v_p = analytics::plastic_limit_velocity(law, pair);
  const double eta = 4, beta = 1;

  std::printf("fig. 3.7 law (eta = 4, beta = 1), CVODE rtol = %g, atol = %g, %d repeats (median)\n", cv.rtol, cv.atol,
              repeats);
  for (double chi : {0.3, 0.8, 2.0}) {
    const double v = chi * v_p;
    volatile double sink = 0;
    const double t_cv = median_us([&] { sink = sink + collision::collide(model, pair, v, cv).e; }, 200, repeats);
    const double t_ex = median_us([&] { sink = sink + collision::collide(model, pair, v, ex).e; }, 2000, repeats);
    const auto rc = collision::collide(model, pair, v, cv);
    const auto rx = collision::collide(model, pair, v, ex);
    const double e2 = std::fmax(0.0, analytics::restitution_squared(eta, beta, chi));
    std::printf("chi = %.1f (%s): cvode %.1f us (|de^2| = %.1e), exact %.2f us (|de^2| = %.1e), switches %d\n", chi,
                rx.stuck ? "sticking" : "non-sticking", t_cv, std::abs(rc.e_n * rc.e_n - e2), t_ex,
                std::abs(rx.e_n * rx.e_n - e2), rx.switches);
  }

  // Accuracy over the whole curve.
  std::vector<double> v(1000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = v_p * std::pow(10.0, -3.0 + 4.0 * double(i) / 999.0);
  double worst_cv = 0, worst_ex = 0;
  const auto rc = collision::sweep(model, pair, v, cv);
  const auto rx = collision::sweep(model, pair, v, ex);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double e2 = std::fmax(0.0, analytics::restitution_squared(eta, beta, v[i] / v_p));
    worst_cv = std::fmax(worst_cv, std::abs(rc[i].e_n * rc[i].e_n - e2));
    worst_ex = std::fmax(worst_ex, std::abs(rx[i].e_n * rx[i].e_n - e2));
  }
  const double curve_cv = median_us([&] { (void)collision::sweep(model, pair, v, cv); }, 1, repeats) * 1e-6;
  const double curve_ex = median_us([&] { (void)collision::sweep(model, pair, v, ex); }, 1, repeats) * 1e-6;
  const double curve_cv1 = median_us([&] { (void)collision::sweep(model, pair, v, cv, 1); }, 1, repeats) * 1e-6;
  const double curve_ex1 = median_us([&] { (void)collision::sweep(model, pair, v, ex, 1); }, 1, repeats) * 1e-6;
  std::printf("1000-point curve chi in [1e-3, 10]: cvode %.4f s (1 thread %.4f s, x%.2f), max |de^2| %.1e; exact %.4f s "
              "(1 thread %.4f s, x%.2f), max |de^2| %.1e\n",
              curve_cv, curve_cv1, curve_cv1 / curve_cv, worst_cv, curve_ex, curve_ex1, curve_ex1 / curve_ex, worst_ex);

  // Velocity Verlet at dt = t_c/50 of the stiffest branch.
  const double dt = analytics::time_step(law, pair, 50.0);
  collision::Options vv;
  vv.method = collision::Method::verlet;
  vv.dt = dt;
  for (double chi : {0.3, 2.0}) {
    const auto r = collision::collide(model, pair, chi * v_p, vv);
    const auto x = collision::collide(model, pair, chi * v_p, ex);
    const double t = median_us([&] { (void)collision::collide(model, pair, chi * v_p, vv); }, 20, repeats);
    std::printf("verlet dt = t_c/50 = %.3g s, chi = %.1f: e_n %.10f vs exact %.10f, |de| = %.2e, %.1f us\n", dt, chi,
                r.e_n, x.e_n, std::abs(r.e_n - x.e_n), t);
  }
  return 0;
}
