// The main job: the restitution curve e_n(chi) of the thesis's fig. 3.7
// (k1 = 1e2, kp = 5e2, kc = 1e2 N/m, phi_f = 0.05: eta = 4, beta = 1; equal
// spheres a = 1.1 mm, rho = 2000 kg/m^3), integrated by CVODE and by the exact
// event-driven method, beside the closed form eq. 3.28-3.30. Prints the table
// and writes it as CSV.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "mesocontact/analytics/closed_forms.hpp"
#include "mesocontact/collision/collision.hpp"

using namespace mesocontact;

namespace {

// A dependency-free SVG of e_n(chi): closed form as a line, numerics as markers.
void write_svg(const std::string& path, const std::vector<double>& chi, const std::vector<double>& closed,
               const std::vector<double>& cvode, const std::vector<double>& exact, double chi_c1, double chi_c2) {
  std::ofstream svg(path);
  const double W = 640, H = 400, L = 70, R = 20, T = 30, B = 50;
  const double lx0 = std::log10(chi.front()), lx1 = std::log10(chi.back());
  auto X = [&](double c) { return L + (std::log10(c) - lx0) / (lx1 - lx0) * (W - L - R); };
  auto Y = [&](double e) { return H - B - e * (H - T - B); };
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
      << "' font-family='sans-serif' font-size='13'>\n<rect width='100%' height='100%' fill='white'/>\n";
  svg << "<rect x='" << X(chi_c1) << "' y='" << T << "' width='" << X(chi_c2) - X(chi_c1) << "' height='"
      << H - T - B << "' fill='#fde8e8'/>\n";
  for (int d = static_cast<int>(std::ceil(lx0)); d <= static_cast<int>(std::floor(lx1)); ++d) {
    const double x = X(std::pow(10.0, d));
    svg << "<line x1='" << x << "' y1='" << T << "' x2='" << x << "' y2='" << H - B << "' stroke='#ddd'/>"
        << "<text x='" << x << "' y='" << H - B + 18 << "' text-anchor='middle'>1e" << d << "</text>\n";
  }
  for (int k = 0; k <= 4; ++k) {
    const double y = Y(k / 4.0);
    svg << "<line x1='" << L << "' y1='" << y << "' x2='" << W - R << "' y2='" << y << "' stroke='#ddd'/>"
        << "<text x='" << L - 8 << "' y='" << y + 4 << "' text-anchor='end'>" << k / 4.0 << "</text>\n";
  }
  svg << "<polyline fill='none' stroke='black' stroke-width='1.5' points='";
  for (std::size_t i = 0; i < chi.size(); ++i) svg << X(chi[i]) << ',' << Y(closed[i]) << ' ';
  svg << "'/>\n";
  for (std::size_t i = 0; i < chi.size(); i += 2)
    svg << "<circle cx='" << X(chi[i]) << "' cy='" << Y(cvode[i]) << "' r='4' fill='none' stroke='#1f77b4'/>";
  for (std::size_t i = 1; i < chi.size(); i += 2)
    svg << "<rect x='" << X(chi[i]) - 3 << "' y='" << Y(exact[i]) - 3
        << "' width='6' height='6' fill='none' stroke='#d62728'/>";
  svg << "\n<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>chi = v / v_p</text>"
      << "<text x='18' y='" << (T + H - B) / 2 << "' transform='rotate(-90 18 " << (T + H - B) / 2
      << ")' text-anchor='middle'>e_n</text>"
      << "<text x='" << L << "' y='20'>fig. 3.7, eta = 4, beta = 1: closed form (line), CVODE (o), exact (squares),"
         " sticking (shaded)</text>\n</svg>\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "restitution_fig3.7.csv", svg = "restitution_fig3.7.svg";
  int points = 61;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--svg") && i + 1 < argc) svg = argv[++i];
    else if (!std::strcmp(argv[i], "--points") && i + 1 < argc) points = std::stoi(argv[++i]);
    else {
      std::cout << "usage: mesocontact-restitution [--csv FILE] [--svg FILE] [--points N]\n"
                   "Restitution e_n(chi) of the thesis's fig. 3.7 (eta = 4, beta = 1): CVODE and exact\n"
                   "numerics beside the closed form eq. 3.28-3.30, printed and written as CSV and SVG.\n";
      return std::strcmp(argv[i], "--help") == 0 ? 0 : 2;
    }
  }
  if (points < 2) {
    std::cerr << "--points must be >= 2\n";
    return 2;
  }
  const auto pair = contact::Pair::equal_spheres(1.1e-3, 2000.0);
  const contact::Luding law({1e2, 5e2, 1e2, 0.05}, pair.reduced_radius);
  const contact::LudingModel model(law, 0.0);
  const double v_p = analytics::plastic_limit_velocity(law, pair);
  const double eta = law.plasticity(), beta = law.adhesivity();

  std::vector<double> chi(points), v(points);
  for (int i = 0; i < points; ++i) {
    chi[i] = std::pow(10.0, -2.0 + 3.0 * i / (points - 1));  // 1e-2 .. 1e1
    v[i] = chi[i] * v_p;
  }
  collision::Options cv, ex;
  ex.method = collision::Method::exact;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r_cvode = collision::sweep(model, pair, v, cv);
  const auto t1 = std::chrono::steady_clock::now();
  const auto r_exact = collision::sweep(model, pair, v, ex);
  const auto t2 = std::chrono::steady_clock::now();

  std::ofstream out(csv);
  if (!out) {
    std::cerr << "cannot write " << csv << "\n";
    return 1;
  }
  out << "chi,v_m_per_s,e_n_closed_form,e_n_cvode,e_n_exact,stuck,delta_max_over_dmaxp,delta_stick_over_dmaxp\n";
  std::printf("Luding law, fig. 3.7: eta = %g, beta = %g, v_p = %.6g m/s, d_max^p = %.6g m\n", eta, beta, v_p,
              law.plastic_limit_overlap());
  std::printf("chi_c1 = %.10g, chi_c2 = %.10g, beta* = %.6g\n\n", analytics::chi_c1(eta, beta),
              analytics::chi_c2(eta, beta), analytics::beta_star(eta));
  std::printf("%12s %14s %14s %14s %9s %12s\n", "chi", "e_n closed", "e_n CVODE", "e_n exact", "stuck", "|de^2| max");
  double worst = 0;
  out.precision(17);
  std::vector<double> closed_curve, cvode_curve, exact_curve;
  for (int i = 0; i < points; ++i) {
    const double e2 = analytics::restitution_squared(eta, beta, chi[i]);
    const double closed = std::sqrt(std::max(0.0, e2));
    const double dc = std::abs(r_cvode[i].e_n * r_cvode[i].e_n - closed * closed);
    const double dx = std::abs(r_exact[i].e_n * r_exact[i].e_n - closed * closed);
    worst = std::max({worst, dc, dx});
    closed_curve.push_back(closed);
    cvode_curve.push_back(r_cvode[i].e_n);
    exact_curve.push_back(r_exact[i].e_n);
    std::printf("%12.5g %14.10f %14.10f %14.10f %9s %12.2e\n", chi[i], closed, r_cvode[i].e_n, r_exact[i].e_n,
                r_exact[i].stuck ? "yes" : "no", std::max(dc, dx));
    out << chi[i] << ',' << v[i] << ',' << closed << ',' << r_cvode[i].e_n << ',' << r_exact[i].e_n << ','
        << (r_exact[i].stuck ? 1 : 0) << ',' << r_exact[i].delta_max / law.plastic_limit_overlap() << ','
        << r_exact[i].delta_stick / law.plastic_limit_overlap() << '\n';
  }
  const double ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); }(t0, t1);
  const double mx = std::chrono::duration<double, std::milli>(t2 - t1).count();
  std::printf("\nlargest |e_n^2 numerics - closed form| = %.2e\n", worst);
  std::printf("sweep of %d collisions: CVODE %.2f ms, exact %.2f ms (all cores)\n", points, ms, mx);
  write_svg(svg, chi, closed_curve, cvode_curve, exact_curve, analytics::chi_c1(eta, beta), analytics::chi_c2(eta, beta));
  std::printf("written: %s, %s\n", csv.c_str(), svg.c_str());
  return 0;
}
