// Coarse-graining sums and derived fields (definitions in coarse_graining.hpp).
#include "mesocontact/bulk/coarse_graining.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <omp.h>

#include "cg_kernel.hpp"
#include "cg_mesh.hpp"

namespace mesocontact::bulk::cg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// A 3x3 tensor, row-major, as accumulated per point.
using T9 = std::array<double, 9>;
T9 outer(const Vec3& a, const Vec3& b) {
  return {a.x * b.x, a.x * b.y, a.x * b.z, a.y * b.x, a.y * b.y, a.y * b.z, a.z * b.x, a.z * b.y, a.z * b.z};
}
// Components of a Cartesian vector in the cylindrical basis (e_r, e_phi, e_z) at the azimuth of x.
Vec3 to_cylindrical(const Vec3& v, const Vec3& x) {
  const double r = std::hypot(x.x, x.y);
  if (r == 0.0) return v;
  const double c = x.x / r, s = x.y / r;
  return {c * v.x + s * v.y, -s * v.x + c * v.y, v.z};
}

class Grid {
 public:
  Grid(const Options& o) : o_(o), d_(o.dimension()), shape_(o.kernel, d_, o.width, o.cutoff) {
    for (int k = 0; k < 3; ++k) n_[k] = 1, lo_[k] = 0.0, h_[k] = 1.0;
    for (int k = 0; k < d_; ++k) {
      n_[k] = o.axes[static_cast<std::size_t>(k)].n;
      lo_[k] = o.axes[static_cast<std::size_t>(k)].min;
      h_[k] = o.axes[static_cast<std::size_t>(k)].spacing();
    }
    // the basis direction of each coordinate
    if (o.coordinates == Coordinates::rz) dir_[0] = 0, dir_[1] = 2;
    else if (o.coordinates == Coordinates::z) dir_[0] = 2;
    else dir_[0] = 0, dir_[1] = 1, dir_[2] = 2;
  }

  [[nodiscard]] bool cylindrical() const { return o_.coordinates == Coordinates::rz; }
  [[nodiscard]] bool heaviside() const { return o_.kernel == Kernel::heaviside; }
  [[nodiscard]] std::size_t index(int a, int b, int c) const {
    return (static_cast<std::size_t>(a) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(b)) *
               static_cast<std::size_t>(n_[2]) + static_cast<std::size_t>(c);
  }
  // Coordinates of a Cartesian position.
  void coords(const Vec3& x, double u[3]) const {
    u[0] = u[1] = u[2] = 0.0;
    switch (o_.coordinates) {
      case Coordinates::rz: u[0] = std::hypot(x.x, x.y), u[1] = x.z; break;
      case Coordinates::z: u[0] = x.z; break;
      case Coordinates::xyz: u[0] = x.x, u[1] = x.y, u[2] = x.z; break;
    }
  }
  // A Cartesian vector in the basis of the coordinates at position x.
  [[nodiscard]] Vec3 basis(const Vec3& v, const Vec3& x) const { return cylindrical() ? to_cylindrical(v, x) : v; }

  [[nodiscard]] double point(int k, int i) const { return lo_[k] + (i + 0.5) * h_[k]; }
  // 1/(Theta r) in rz, 1/A in z, 1 in xyz, at radial index a.
  [[nodiscard]] double geometry(int a) const {
    if (o_.coordinates == Coordinates::rz) return 1.0 / (o_.wedge_angle * point(0, a));
    if (o_.coordinates == Coordinates::z) return 1.0 / o_.area;
    return 1.0;
  }
  // The cell containing coordinates u, or false.
  bool cell(const double u[3], int idx[3]) const {
    for (int k = 0; k < 3; ++k) {
      if (k >= d_) {
        idx[k] = 0;
        continue;
      }
      const double f = (u[k] - lo_[k]) / h_[k];
      if (!(f >= 0.0 && f < n_[k])) return false;
      idx[k] = std::min(static_cast<int>(f), n_[k] - 1);
    }
    return true;
  }
  // Volume of a cell; it depends on the first axis's index a only (r in rz).
  [[nodiscard]] double cell_volume(int a) const {
    switch (o_.coordinates) {
      case Coordinates::rz: {
        const double r1 = edge(0, a), r2 = r1 + h_[0];
        return 0.5 * o_.wedge_angle * (r2 * r2 - r1 * r1) * h_[1];
      }
      case Coordinates::z: return o_.area * h_[0];
      case Coordinates::xyz: return h_[0] * h_[1] * h_[2];
    }
    return 1.0;
  }
  [[nodiscard]] double edge(int k, int i) const { return lo_[k] + i * h_[k]; }
  // The cells [i0, i1] of axis k that the interval [lo, hi] reaches (i0 > i1: none).
  void cell_range(int k, double lo, double hi, int& i0, int& i1) const {
    i0 = std::max(0, static_cast<int>(std::floor((lo - lo_[k]) / h_[k])));
    i1 = std::min(n_[k] - 1, static_cast<int>(std::floor((hi - lo_[k]) / h_[k])));
  }
  [[nodiscard]] int n(int k) const { return n_[k]; }
  [[nodiscard]] int dimension() const { return d_; }

  // The grid points [lo, hi] (per axis) within the smooth kernel's reach of coordinates u,
  // or false when there are none.
  bool support(const double u[3], int lo[3], int hi[3]) const {
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0;
    for (int k = 0; k < d_; ++k) {
      lo[k] = std::max(0, static_cast<int>(std::ceil((u[k] - shape_.reach - lo_[k]) / h_[k] - 0.5)));
      hi[k] = std::min(n_[k] - 1, static_cast<int>(std::floor((u[k] + shape_.reach - lo_[k]) / h_[k] - 0.5)));
      if (hi[k] < lo[k]) return false;
    }
    return true;
  }
  // Gauss-Legendre order of a branch of length len (relative error below 1e-9 for the kernel).
  [[nodiscard]] int line_order(double len) const {
    return std::clamp(3 + static_cast<int>(std::ceil(3.0 * len / shape_.w)), 3, detail::kMaxOrder);
  }
  [[nodiscard]] const detail::Shape& shape() const { return shape_; }
  [[nodiscard]] int direction(int k) const { return dir_[k]; }

  // Calls f(point, weight, grad) for every grid point in the smooth kernel's support
  // around coordinates u; grad (in basis directions) is the gradient of the weight with
  // respect to the field point, the geometry factor included.
  template <class F>
  void smooth(const double u[3], F&& f) const {
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    if (!support(u, lo, hi)) return;
    thread_local std::vector<double> g[3], dg[3];
    const bool gauss = shape_.kind == Kernel::gauss;
    for (int k = 0; k < 3; ++k) {
      const int m = hi[k] - lo[k] + 1;
      g[k].assign(static_cast<std::size_t>(m), 1.0);
      dg[k].assign(static_cast<std::size_t>(m), 0.0);
      if (gauss && k < d_)
        for (int i = 0; i < m; ++i) g[k][static_cast<std::size_t>(i)] = shape_.gauss1(point(k, lo[k] + i) - u[k], dg[k][static_cast<std::size_t>(i)]);
    }
    for (int a = lo[0]; a <= hi[0]; ++a) {
      const double fac = geometry(a);
      const double ra = point(0, a);
      for (int b = lo[1]; b <= hi[1]; ++b)
        for (int c = lo[2]; c <= hi[2]; ++c) {
          const std::size_t ia = static_cast<std::size_t>(a - lo[0]), ib = static_cast<std::size_t>(b - lo[1]),
                            ic = static_cast<std::size_t>(c - lo[2]);
          double w, gr[3] = {0, 0, 0};
          if (gauss) {
            w = g[0][ia] * g[1][ib] * g[2][ic];
            gr[0] = dg[0][ia] * g[1][ib] * g[2][ic];
            gr[1] = g[0][ia] * dg[1][ib] * g[2][ic];
            gr[2] = g[0][ia] * g[1][ib] * dg[2][ic];
          } else {
            const double du[3] = {ra - u[0], point(1, b) - u[1], point(2, c) - u[2]};
            w = shape_.lucy(du, gr);
          }
          if (w == 0.0) continue;
          double grad[3] = {0, 0, 0};
          for (int k = 0; k < d_; ++k) grad[dir_[k]] = gr[k] * fac;
          if (cylindrical()) grad[0] -= w * fac / ra;  // d/dr of 1/(Theta r)
          f(index(a, b, c), w * fac, grad);
        }
    }
  }

  // The line integral int_0^1 phi(x - (A + s B)) ds at every grid point: calls
  // f(point, weight, s_a, s_b) with the weight of the sub-interval [s_a, s_b] of the segment
  // (Heaviside: the fraction inside the cell / V_cell), or of a quadrature node s_a = s_b.
  template <class F>
  void line(const Vec3& A, const Vec3& B, F&& f) const {
    if (heaviside()) return line_bins(A, B, f);
    const double len = norm(B);
    if (o_.coordinates == Coordinates::z && std::abs(B.z) > 1e-4 * shape_.w) {
      // exact: (CDF(x - z_A) - CDF(x - z_B)) / (z_B - z_A)
      const double za = A.z, zb = A.z + B.z;
      const int a0 = std::max(0, static_cast<int>(std::ceil((std::min(za, zb) - shape_.reach - lo_[0]) / h_[0] - 0.5)));
      const int a1 = std::min(n_[0] - 1, static_cast<int>(std::floor((std::max(za, zb) + shape_.reach - lo_[0]) / h_[0] - 0.5)));
      for (int a = a0; a <= a1; ++a) {
        const double x = point(0, a);
        const double w = (shape_.cdf1(x - za) - shape_.cdf1(x - zb)) / (zb - za);
        if (w != 0.0) f(index(a, 0, 0), w * geometry(a), 0.0, 1.0);
      }
      return;
    }
    const auto& q = detail::rule(line_order(len));
    for (std::size_t k = 0; k < q.x.size(); ++k) {
      const double sq = q.x[k], wq = q.w[k];
      double u[3];
      coords(A + sq * B, u);
      f.node(sq);  // the payload at this node (the basis turns along the branch in rz)
      smooth(u, [&](std::size_t p, double w, const double*) { f(p, w * wq, sq, sq); });
    }
  }

 private:
  template <class F>
  void line_bins(const Vec3& A, const Vec3& B, F& f) const {
    std::vector<double> cuts{0.0, 1.0};
    auto add_root = [&](double s) {
      if (s > 0.0 && s < 1.0) cuts.push_back(s);
    };
    auto planes = [&](int k, double a0, double b0) {  // coordinate k along the segment: a0 + s b0
      if (b0 == 0.0) return;
      const double c0 = std::min(a0, a0 + b0), c1 = std::max(a0, a0 + b0);
      const int i0 = std::max(0, static_cast<int>(std::floor((c0 - lo_[k]) / h_[k]))),
                i1 = std::min(n_[k], static_cast<int>(std::ceil((c1 - lo_[k]) / h_[k])));
      for (int i = i0; i <= i1; ++i) add_root((edge(k, i) - a0) / b0);
    };
    switch (o_.coordinates) {
      case Coordinates::rz: {
        // |A_perp + s B_perp|^2 = R^2
        const double qa = B.x * B.x + B.y * B.y, qb = 2.0 * (A.x * B.x + A.y * B.y), qc0 = A.x * A.x + A.y * A.y;
        if (qa > 0.0) {
          const double smin = std::clamp(-qb / (2.0 * qa), 0.0, 1.0);
          const double rmin = std::sqrt(std::max(0.0, qc0 + smin * (qb + smin * qa)));
          const double rmax = std::max(std::sqrt(qc0), std::sqrt(qc0 + qb + qa));
          const int i0 = std::max(0, static_cast<int>(std::floor((rmin - lo_[0]) / h_[0]))),
                    i1 = std::min(n_[0], static_cast<int>(std::ceil((rmax - lo_[0]) / h_[0])));
          for (int i = i0; i <= i1; ++i) {
            const double R = edge(0, i), disc = qb * qb - 4.0 * qa * (qc0 - R * R);
            if (disc < 0.0) continue;
            const double sq = std::sqrt(disc);
            add_root((-qb - sq) / (2.0 * qa));
            add_root((-qb + sq) / (2.0 * qa));
          }
        }
        planes(1, A.z, B.z);
        break;
      }
      case Coordinates::z: planes(0, A.z, B.z); break;
      case Coordinates::xyz: planes(0, A.x, B.x), planes(1, A.y, B.y), planes(2, A.z, B.z); break;
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double sa = cuts[k], sb = cuts[k + 1];
      if (sb <= sa) continue;
      double u[3];
      int idx[3];
      coords(A + 0.5 * (sa + sb) * B, u);
      if (!cell(u, idx)) continue;
      f(index(idx[0], idx[1], idx[2]), (sb - sa) / cell_volume(idx[0]), sa, sb);
    }
  }

  const Options& o_;
  int d_;
  detail::Shape shape_;
  int n_[3];
  double lo_[3], h_[3];
  int dir_[3] = {0, 1, 2};
};

void add3(std::vector<double>& v, std::size_t p, const Vec3& x, double w) {
  v[3 * p] += w * x.x, v[3 * p + 1] += w * x.y, v[3 * p + 2] += w * x.z;
}
void add9(std::vector<double>& v, std::size_t p, const T9& t, double w) {
  for (int k = 0; k < 9; ++k) v[9 * p + static_cast<std::size_t>(k)] += w * t[static_cast<std::size_t>(k)];
}

}  // namespace

Kernel kernel_from_name(const std::string& s) {
  if (s == "heaviside" || s == "bins") return Kernel::heaviside;
  if (s == "gauss" || s == "gaussian") return Kernel::gauss;
  if (s == "lucy") return Kernel::lucy;
  throw std::invalid_argument("cg: kernel must be \"heaviside\", \"gauss\" or \"lucy\", got \"" + s + "\"");
}
Coordinates coordinates_from_name(const std::string& s) {
  if (s == "rz") return Coordinates::rz;
  if (s == "z") return Coordinates::z;
  if (s == "xyz") return Coordinates::xyz;
  throw std::invalid_argument("cg: coordinates must be \"rz\", \"z\" or \"xyz\", got \"" + s + "\"");
}
Method method_from_name(const std::string& s) {
  if (s == "automatic" || s == "auto") return Method::automatic;
  if (s == "direct") return Method::direct;
  if (s == "mesh") return Method::mesh;
  throw std::invalid_argument("cg: method must be \"automatic\", \"direct\" or \"mesh\", got \"" + s + "\"");
}
std::string name(Method m) { return m == Method::automatic ? "automatic" : m == Method::direct ? "direct" : "mesh"; }
Method Options::resolved_method() const {
  if (method != Method::automatic) return method;
  return kernel == Kernel::gauss && coordinates != Coordinates::z ? Method::mesh : Method::direct;
}
std::string name(Kernel k) { return k == Kernel::heaviside ? "heaviside" : k == Kernel::gauss ? "gauss" : "lucy"; }
std::string name(Coordinates c) { return c == Coordinates::rz ? "rz" : c == Coordinates::z ? "z" : "xyz"; }

void Options::validate() const {
  const int d = dimension();
  if (static_cast<int>(axes.size()) != d)
    throw std::invalid_argument("cg: coordinates \"" + name(coordinates) + "\" need " + std::to_string(d) +
                                " axes, got " + std::to_string(axes.size()));
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const Axis& a = axes[k];
    if (!(std::isfinite(a.min) && std::isfinite(a.max) && a.max > a.min))
      throw std::invalid_argument("cg: axis " + std::to_string(k) + " needs finite min < max, got [" + num(a.min) + ", " +
                                  num(a.max) + "]");
    if (a.n < 1 || a.n > 100000)
      throw std::invalid_argument("cg: axis " + std::to_string(k) + " needs 1 <= n <= 100000 points, got " + std::to_string(a.n));
  }
  if (coordinates == Coordinates::rz && axes[0].min < 0.0)
    throw std::invalid_argument("cg: the r axis must start at r >= 0, got " + num(axes[0].min));
  if (kernel != Kernel::heaviside && !(std::isfinite(width) && width > 0.0))
    throw std::invalid_argument("cg: kernel \"" + name(kernel) + "\" needs a width > 0 [m], got " + num(width));
  if (kernel == Kernel::gauss && !(std::isfinite(cutoff) && cutoff >= 1.0 && cutoff <= 10.0))
    throw std::invalid_argument("cg: the Gaussian cut-off must be in [1, 10] widths, got " + num(cutoff));
  if (method == Method::mesh && kernel != Kernel::gauss)
    throw std::invalid_argument("cg: method \"mesh\" needs the Gaussian kernel (it factorises along the axes), got \"" +
                                name(kernel) + "\"");
  if (mesh_resolution < 2 || mesh_resolution > 64)
    throw std::invalid_argument("cg: mesh_resolution must be in [2, 64] lattice nodes per width, got " +
                                std::to_string(mesh_resolution));
  if (coordinates == Coordinates::rz && !(wedge_angle > 0.0 && wedge_angle <= 2.0 * std::numbers::pi + 1e-12))
    throw std::invalid_argument("cg: the wedge angle must be in (0, 2 pi] rad, got " + num(wedge_angle));
  if (coordinates == Coordinates::z && !(std::isfinite(area) && area > 0.0))
    throw std::invalid_argument("cg: coordinates \"z\" need the x-y area > 0 [m^2] the fields are averaged over, got " +
                                num(area));
  if (min_samples < 0) throw std::invalid_argument("cg: min_samples must be >= 0, got " + std::to_string(min_samples));
  if (threads < 0) throw std::invalid_argument("cg: threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  for (auto [v, what] : {std::pair{rotation_rate, "rotation_rate"}, {normal_stiffness, "normal_stiffness"},
                         {mean_diameter, "mean_diameter"}, {particle_density, "particle_density"}})
    if (!std::isfinite(v) || (v < 0.0 && std::string(what) != "rotation_rate"))
      throw std::invalid_argument(std::string("cg: ") + what + " must be finite" +
                                  (std::string(what) != "rotation_rate" ? " and >= 0" : "") + ", got " + num(v));
}

std::size_t Options::points() const {
  std::size_t n = 1;
  for (const Axis& a : axes) n *= static_cast<std::size_t>(a.n);
  return n;
}

const std::vector<SumField>& sum_fields() {
  static const std::vector<SumField> table{
      {&Sums::samples, 1, "samples", "1", "mobile particle centres within the kernel's support"},
      {&Sums::density, 1, "density", "kg/m^3", "rho = sum m phi"},
      {&Sums::number_density, 1, "number_density", "1/m^3", "sum phi"},
      {&Sums::volume_fraction, 1, "volume_fraction", "1", "nu = sum V_p phi"},
      {&Sums::momentum, 3, "momentum", "kg/(m^2 s)", "P = sum m v phi"},
      {&Sums::momentum_flux, 9, "momentum_flux", "Pa", "sum m v v phi"},
      {&Sums::contact_stress, 9, "contact_stress", "Pa", "sum f (x) l along the branch (eq. 2.7)"},
      {&Sums::fabric, 9, "fabric", "1", "sum V_p phi sum_c n n (eq. 2.8)"},
      {&Sums::contact_count, 1, "contact_count", "1/m^3", "sum phi C_i over the mobile particles"},
      {&Sums::wall_force, 3, "wall_force", "N/m^3", "force density of walls and glued particles on the material"},
      {&Sums::density_gradient, 3, "density_gradient", "kg/m^4", "grad rho"},
      {&Sums::momentum_gradient, 9, "momentum_gradient", "kg/(m^3 s)", "grad P"},
      {&Sums::angular_momentum, 1, "angular_momentum", "kg/(m^3 s)", "sum m omega_i phi, omega_i = v_phi,i / r_i (rz)"},
      {&Sums::angular_momentum_gradient, 3, "angular_momentum_gradient", "kg/(m^4 s)", "its gradient (rz)"},
  };
  return table;
}

const std::vector<DerivedField>& derived_fields() {
  using F = Fields;
  static const std::vector<DerivedField> table{
      {&F::density, 1, "density", "kg/m^3", "rho = sum m phi"},
      {&F::volume_fraction, 1, "volume_fraction", "1", "nu = sum V_p phi"},
      {&F::number_density, 1, "number_density", "1/m^3", "sum phi"},
      {&F::velocity, 3, "velocity", "m/s", "V = momentum / rho"},
      {&F::omega, 1, "omega", "1", "V_phi / (r Omega), scaled angular velocity"},
      {&F::kinetic_stress, 9, "kinetic_stress", "Pa", "sum m v v phi - rho V V"},
      {&F::contact_stress, 9, "contact_stress", "Pa", "sum f (x) l along the branch (eq. 2.7)"},
      {&F::stress, 9, "stress", "Pa", "kinetic + contact stress, compression positive"},
      {&F::fabric, 9, "fabric", "1", "sum V_p phi sum_c n n (eq. 2.8)"},
      {&F::coordination, 1, "coordination", "1", "C = tr(F) / nu"},
      {&F::velocity_gradient, 9, "velocity_gradient", "1/s", "L_ij = dV_i/dx_j"},
      {&F::strain_rate, 9, "strain_rate", "1/s", "D = (L + L^T)/2"},
      {&F::wall_force, 3, "wall_force", "N/m^3", "force density of walls and glued particles on the material"},
      {&F::stress_eigenvalues, 3, "stress_eigenvalues", "Pa", "of sigma, ascending"},
      {&F::stress_eigenvectors, 9, "stress_eigenvectors", "1", "of sigma, the columns (the last: the major, compressive)"},
      {&F::fabric_eigenvalues, 3, "fabric_eigenvalues", "1", "of F, ascending"},
      {&F::fabric_eigenvectors, 9, "fabric_eigenvectors", "1", "of F, the columns"},
      {&F::strain_rate_eigenvalues, 3, "strain_rate_eigenvalues", "1/s", "of D, ascending"},
      {&F::strain_rate_eigenvectors, 9, "strain_rate_eigenvectors", "1", "of D, the columns (the first: compressive)"},
      {&F::pressure, 1, "pressure", "Pa", "p = tr(sigma)/3"},
      {&F::shear_stress, 1, "shear_stress", "Pa", "tau = sigma_dev"},
      {&F::friction, 1, "friction", "1", "mu = tau / p"},
      {&F::fabric_volumetric, 1, "fabric_volumetric", "1", "F_v = tr(F)/3"},
      {&F::fabric_deviatoric, 1, "fabric_deviatoric", "1", "F_dev"},
      {&F::shear_rate, 1, "shear_rate", "1/s", "gamma_dot = sqrt(2 D':D')"},
      {&F::inertial_number, 1, "inertial_number", "1", "I = gamma_dot <d> sqrt(rho_p / p) (eq. 2.4)"},
      {&F::p_star, 1, "p_star", "1", "p* = p <d> / kn (eq. 6.11)"},
  };
  return table;
}

Sums::Sums(std::size_t n) : points(n) {
  for (const auto& f : sum_fields()) (this->*f.member).assign(f.components * n, 0.0);
}

void Sums::add(const Sums& o, double w) {
  if (o.points != points)
    throw std::invalid_argument("cg: cannot add sums of " + std::to_string(o.points) + " points to " +
                                std::to_string(points));
  for (const auto& f : sum_fields()) {
    auto& v = this->*f.member;
    const auto& u = o.*f.member;
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += w * u[i];
  }
  weight += w * o.weight;
}
void Sums::scale(double s) {
  for (const auto& f : sum_fields())
    for (double& x : this->*f.member) x *= s;
  weight *= s;
}

namespace {
// Threads for `items` particles and contacts, each thread holding its own sums of
// `bytes_per_thread`: Options::threads (0: all cores, one for small snapshots), at most 1 GiB
// of sums in all.
int thread_count(const Options& o, std::size_t items, std::size_t bytes_per_thread) {
  const int nt = o.threads > 0 ? o.threads : (items < 2000 ? 1 : omp_get_max_threads());
  const auto fit = static_cast<int>(std::max<std::size_t>(1, (std::size_t{1} << 30) / bytes_per_thread));
  return std::max(1, std::min(nt, fit));
}
}  // namespace

namespace {
// A snapshot prepared for its sums: the grid, which particles are mobile, and per mobile particle
// the fabric sum n n over its contacts (in the basis at its centre) and their count.
struct Prepared {
  const Snapshot& snap;
  const Particles& p;
  const Options& o;
  Grid grid;
  std::size_t n;
  std::vector<T9> fab;
  std::vector<double> count;

  Prepared(const Snapshot& s, const Options& options)
      : snap(s), p(s.particles), o(options), grid(options), n(s.particles.size()), fab(n, T9{}), count(n, 0.0) {
    if (p.velocity.size() != n || p.radius.size() != n || p.density.size() != n || p.kind.size() != n)
      throw std::invalid_argument("cg: particle arrays of different lengths");
    for (const ContactRecord& c : snap.contacts) {
      if (c.first < 0 || static_cast<std::size_t>(c.first) >= n || c.second >= static_cast<std::int64_t>(n))
        throw std::invalid_argument("cg: a contact refers to particle " + std::to_string(c.first) + "/" +
                                    std::to_string(c.second) + " of " + std::to_string(n));
      const double len = norm(c.branch);
      if (!(len > 0.0)) continue;
      const Vec3 nc = (1.0 / len) * c.branch;
      const std::size_t i = static_cast<std::size_t>(c.first);
      if (is_mobile(c.first)) {
        const Vec3 nl = grid.basis(nc, p.position[i]);
        const T9 t = outer(nl, nl);
        for (int k = 0; k < 9; ++k) fab[i][static_cast<std::size_t>(k)] += t[static_cast<std::size_t>(k)];
        count[i] += 1.0;
      }
      if (is_mobile(c.second)) {
        const std::size_t j = static_cast<std::size_t>(c.second);
        const Vec3 nl = grid.basis(nc, p.position[i] + c.branch);  // at j's image
        const T9 t = outer(nl, nl);
        for (int k = 0; k < 9; ++k) fab[j][static_cast<std::size_t>(k)] += t[static_cast<std::size_t>(k)];
        count[j] += 1.0;
      }
    }
  }

  [[nodiscard]] bool is_mobile(std::int64_t i) const {
    return i >= 0 && static_cast<std::size_t>(i) < n && p.kind[static_cast<std::size_t>(i)] == Kind::mobile;
  }

  // What a mobile particle i carries: mass, volume, momentum and its flux in the basis of the
  // coordinates, m v_phi / r (rz), and its contacts' fabric sum and count.
  struct ParticleTerms {
    double m, vol, mw, count;
    Vec3 mv;
    T9 mvv, fab;
  };
  [[nodiscard]] ParticleTerms terms(std::size_t i) const {
    const double a = p.radius[i], vol = 4.0 / 3.0 * std::numbers::pi * a * a * a, m = vol * p.density[i];
    const Vec3 v = grid.basis(p.velocity[i], p.position[i]);
    const double r = std::hypot(p.position[i].x, p.position[i].y);
    const double mw = grid.cylindrical() && r > 0.0 ? m * v.y / r : 0.0;  // m v_phi / r
    return ParticleTerms{m, vol, mw, count[i], m * v, outer(m * v, v), fab[i]};
  }

  // The contacts [c0, c1): stress(A, B, F) for each branch from A to A + B carrying the force F
  // on the particle at A (the whole branch between two mobile particles; from the mobile
  // centre to the contact point with a wall or glued particle), and wall(x, F) for the force
  // F a wall or glued particle exerts at the contact point x.
  template <class Stress, class Wall>
  void branches(std::size_t c0, std::size_t c1, Stress&& stress, Wall&& wall) const {
    for (std::size_t k = c0; k < c1; ++k) {
      const ContactRecord& c = snap.contacts[k];
      const double len = norm(c.branch);
      if (!(len > 0.0)) continue;
      const std::size_t i = static_cast<std::size_t>(c.first);
      const Vec3& xi = p.position[i];
      const bool mi = is_mobile(c.first), mj = is_mobile(c.second);
      if (mi && mj) {
        stress(xi, c.branch, c.force);
      } else if (mi) {
        // to the contact point: the wall surface (walls), or a_i - d/2 along the branch (glued)
        const Vec3 b = c.second < 0 ? c.branch : ((p.radius[i] - 0.5 * c.overlap) / len) * c.branch;
        stress(xi, b, c.force);
        wall(xi + b, c.force);
      } else if (mj) {
        const std::size_t j = static_cast<std::size_t>(c.second);
        const Vec3 xj = xi + c.branch;  // j's image
        const Vec3 b = (-(p.radius[j] - 0.5 * c.overlap) / len) * c.branch;
        stress(xj, b, -1.0 * c.force);
        wall(xj + b, -1.0 * c.force);
      }
    }
  }
};

// The direct sums of the particles [i0, i1) and contacts [c0, c1) into s (every kernel).
void direct_sums(const Prepared& snapshot, Sums& s, std::size_t i0, std::size_t i1, std::size_t c0, std::size_t c1) {
  const Particles& p = snapshot.p;
  const Grid& grid = snapshot.grid;
  const Options& o = snapshot.o;
  const std::vector<double>& count = snapshot.count;
  const std::vector<T9>& fab = snapshot.fab;
  // Particles.
  for (std::size_t i = i0; i < i1; ++i) {
    if (p.kind[i] != Kind::mobile) continue;
    const Prepared::ParticleTerms t = snapshot.terms(i);
    const double a = p.radius[i], vol = t.vol, m = t.m, mw = t.mw;
    const Vec3 mv = t.mv;
    const T9& mvv = t.mvv;
    double u[3];
    grid.coords(p.position[i], u);
    if (!grid.heaviside()) {
      grid.smooth(u, [&](std::size_t q, double w, const double* g) {
        s.samples[q] += 1.0;
        s.density[q] += m * w;
        s.number_density[q] += w;
        s.volume_fraction[q] += vol * w;
        s.contact_count[q] += count[i] * w;
        add3(s.momentum, q, mv, w);
        add9(s.momentum_flux, q, mvv, w);
        add9(s.fabric, q, fab[i], vol * w);
        s.angular_momentum[q] += mw * w;
        for (int k = 0; k < 3; ++k) {
          s.angular_momentum_gradient[3 * q + static_cast<std::size_t>(k)] += mw * g[k];
          s.density_gradient[3 * q + static_cast<std::size_t>(k)] += m * g[k];
          s.momentum_gradient[9 * q + static_cast<std::size_t>(k)] += mv.x * g[k];
          s.momentum_gradient[9 * q + 3 + static_cast<std::size_t>(k)] += mv.y * g[k];
          s.momentum_gradient[9 * q + 6 + static_cast<std::size_t>(k)] += mv.z * g[k];
        }
      });
      continue;
    }
    int idx[3];
    if (grid.cell(u, idx)) {
      const std::size_t q = grid.index(idx[0], idx[1], idx[2]);
      const double w = 1.0 / grid.cell_volume(idx[0]);
      s.samples[q] += 1.0;
      s.density[q] += m * w;
      s.number_density[q] += w;
      s.contact_count[q] += count[i] * w;
      s.angular_momentum[q] += mw * w;
      add3(s.momentum, q, mv, w);
      add9(s.momentum_flux, q, mvv, w);
      if (o.coordinates == Coordinates::xyz) {
        s.volume_fraction[q] += vol * w;
        add9(s.fabric, q, fab[i], vol * w);
      }
    }
    if (o.coordinates == Coordinates::xyz) continue;
    // the volume of the sphere in each cell it cuts (exact)
    const bool rz = o.coordinates == Coordinates::rz;
    int z0 = 0, z1 = 0, r0 = 0, r1 = 0;
    grid.cell_range(rz ? 1 : 0, u[rz ? 1 : 0] - a, u[rz ? 1 : 0] + a, z0, z1);
    if (rz) grid.cell_range(0, u[0] - a, u[0] + a, r0, r1);
    for (int ra = r0; ra <= r1; ++ra)
      for (int zb = z0; zb <= z1; ++zb) {
        const double vin = rz ? sphere_volume_in_ring_cell(u[0], u[1], a, grid.edge(0, ra), grid.edge(0, ra + 1),
                                                           grid.edge(1, zb), grid.edge(1, zb + 1))
                              : sphere_volume_in_slab(u[0], a, grid.edge(0, zb), grid.edge(0, zb + 1));
        if (vin <= 0.0) continue;
        const std::size_t q = rz ? grid.index(ra, zb, 0) : grid.index(zb, 0, 0);
        const double w = vin / grid.cell_volume(rz ? ra : zb);
        s.volume_fraction[q] += w;
        add9(s.fabric, q, fab[i], w);
      }
  }

  // Contacts: the stress along the branch of each mobile particle (the whole branch between
  // two mobile ones), and the force walls and glued particles exert at the contact point.
  // -F (x) B along the line from A to A + B, in the basis at each point of the line
  auto branch_stress = [&](const Vec3& A, const Vec3& B, const Vec3& F) {
    struct Deposit {
      const Grid& grid;
      Sums& s;
      Vec3 A, B, F;
      T9 t{};
      void node(double sq) {
        const Vec3 x = A + sq * B;
        t = outer(-1.0 * grid.basis(F, x), grid.basis(B, x));
      }
      void operator()(std::size_t q, double w, double sa, double sb) {
        if (sa == sb) return add9(s.contact_stress, q, t, w);  // a quadrature node, payload set by node()
        if (!grid.cylindrical()) return add9(s.contact_stress, q, outer(-1.0 * F, B), w);
        const auto& r = detail::rule(3);  // a bin's sub-segment: the basis turns along it
        for (std::size_t k = 0; k < r.x.size(); ++k) {
          const Vec3 x = A + (sa + (sb - sa) * r.x[k]) * B;
          add9(s.contact_stress, q, outer(-1.0 * grid.basis(F, x), grid.basis(B, x)), w * r.w[k]);
        }
      }
    } deposit{grid, s, A, B, F};
    if (!grid.cylindrical()) deposit.t = outer(-1.0 * F, B);
    grid.line(A, B, deposit);
  };
  auto wall_force = [&](const Vec3& x, const Vec3& F) {
    double u[3];
    grid.coords(x, u);
    const Vec3 Fl = grid.basis(F, x);
    if (!grid.heaviside()) return grid.smooth(u, [&](std::size_t q, double w, const double*) { add3(s.wall_force, q, Fl, w); });
    int idx[3];
    if (grid.cell(u, idx)) add3(s.wall_force, grid.index(idx[0], idx[1], idx[2]), Fl, 1.0 / grid.cell_volume(idx[0]));
  };
  snapshot.branches(c0, c1, branch_stress, wall_force);
}

// Samples, exactly: each mobile centre adds 1 on the box of grid points within its reach
// (a difference array, summed along each axis).
void exact_samples(const Prepared& snapshot, Sums& s) {
  const Particles& p = snapshot.p;
  const Grid& grid = snapshot.grid;
  const std::size_t n = snapshot.n;
  const int d = grid.dimension();
  const int n0 = grid.n(0), n1 = grid.n(1), n2 = grid.n(2);
  std::vector<double> diff(static_cast<std::size_t>(n0 + 1) * static_cast<std::size_t>(n1 + 1) * static_cast<std::size_t>(n2 + 1), 0.0);
  auto at = [&](int a, int b, int c) -> double& {
    return diff[(static_cast<std::size_t>(a) * static_cast<std::size_t>(n1 + 1) + static_cast<std::size_t>(b)) *
                    static_cast<std::size_t>(n2 + 1) + static_cast<std::size_t>(c)];
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != Kind::mobile) continue;
    double u[3];
    int lo[3], hi[3];
    grid.coords(p.position[i], u);
    if (!grid.support(u, lo, hi)) continue;
    for (int corner = 0; corner < (1 << d); ++corner) {
      int idx[3] = {0, 0, 0}, sign = 1;
      for (int k = 0; k < d; ++k)
        if (corner >> k & 1) idx[k] = hi[k] + 1, sign = -sign;
        else idx[k] = lo[k];
      at(idx[0], idx[1], idx[2]) += sign;
    }
  }
  for (int a = 1; a <= n0; ++a)
    for (int b = 0; b <= n1; ++b)
      for (int c = 0; c <= n2; ++c) at(a, b, c) += at(a - 1, b, c);
  for (int a = 0; a <= n0; ++a)
    for (int b = 1; b <= n1; ++b)
      for (int c = 0; c <= n2; ++c) at(a, b, c) += at(a, b - 1, c);
  for (int a = 0; a <= n0; ++a)
    for (int b = 0; b <= n1; ++b)
      for (int c = 1; c <= n2; ++c) at(a, b, c) += at(a, b, c - 1);
  for (int a = 0; a < n0; ++a)
    for (int b = 0; b < n1; ++b)
      for (int c = 0; c < n2; ++c) s.samples[grid.index(a, b, c)] = at(a, b, c);
}

// The Gaussian's sums by the mesh method (cg_mesh.hpp): particles, branch nodes and wall contacts
// deposited on a lattice and convolved, unpacked onto the grid; `samples` are counted exactly.
Sums mesh_sums(const Prepared& snapshot) {
  using namespace detail;
  const Particles& p = snapshot.p;
  const Grid& grid = snapshot.grid;
  const Options& o = snapshot.o;
  const std::size_t n = snapshot.n, m = snapshot.snap.contacts.size();
  const Mesh mesh(o, grid.shape(), grid.dimension());
  const int nt = thread_count(o, n + m, kComponents * sizeof(double) * mesh.nodes());
  // The lattice data (kComponents per node) of the particles [i0, i1) and contacts [c0, c1).
  auto mesh_work = [&](std::vector<double>& D, std::size_t i0, std::size_t i1, std::size_t c0, std::size_t c1) {
    for (std::size_t i = i0; i < i1; ++i) {
      if (p.kind[i] != Kind::mobile) continue;
      const Prepared::ParticleTerms t = snapshot.terms(i);
      double u[3];
      grid.coords(p.position[i], u);
      mesh.deposit(u, [&](std::size_t q, double w) {
        double* d = &D[q * kComponents];
        d[kRho] += t.m * w, d[kAng] += t.mw * w, d[kNum] += w, d[kVol] += t.vol * w, d[kCount] += t.count * w;
        d[kMom] += t.mv.x * w, d[kMom + 1] += t.mv.y * w, d[kMom + 2] += t.mv.z * w;
        for (std::size_t k = 0; k < 9; ++k) d[kFlux + k] += t.mvv[k] * w, d[kFab + k] += t.fab[k] * t.vol * w;
      });
    }
    auto stress = [&](const Vec3& A, const Vec3& B, const Vec3& F) {
      const auto& rule = detail::rule(grid.line_order(norm(B)));
      for (std::size_t k = 0; k < rule.x.size(); ++k) {
        const Vec3 x = A + rule.x[k] * B;
        const T9 t = outer(-1.0 * grid.basis(F, x), grid.basis(B, x));
        double u[3];
        grid.coords(x, u);
        mesh.deposit(u, [&](std::size_t q, double w) {
          for (std::size_t c = 0; c < 9; ++c) D[q * kComponents + kCs + c] += rule.w[k] * w * t[c];
        });
      }
    };
    auto wall = [&](const Vec3& x, const Vec3& F) {
      const Vec3 Fl = grid.basis(F, x);
      double u[3];
      grid.coords(x, u);
      mesh.deposit(u, [&](std::size_t q, double w) {
        double* d = &D[q * kComponents + kWall];
        d[0] += Fl.x * w, d[1] += Fl.y * w, d[2] += Fl.z * w;
      });
    };
    snapshot.branches(c0, c1, stress, wall);
  };
  std::vector<std::vector<double>> part(static_cast<std::size_t>(nt));
  #pragma omp parallel for schedule(static, 1) num_threads(nt)
  for (int t = 0; t < nt; ++t) {
    const auto T = static_cast<std::size_t>(nt), k = static_cast<std::size_t>(t);
    std::vector<double> local(kComponents * mesh.nodes(), 0.0);
    mesh_work(local, n * k / T, n * (k + 1) / T, m * k / T, m * (k + 1) / T);
    part[k] = std::move(local);
  }
  for (std::size_t t = 1; t < part.size(); ++t)
    for (std::size_t q = 0; q < part[0].size(); ++q) part[0][q] += part[t][q];
  std::vector<double> value;
  std::array<std::vector<double>, 3> gradient;
  mesh.convolve(part[0], value, gradient, nt);

  Sums s(o.points());
  exact_samples(snapshot, s);
  const int d = grid.dimension();
  const int n0 = grid.n(0), n1 = grid.n(1), n2 = grid.n(2);
  for (int a = 0; a < n0; ++a) {
    const double fac = grid.geometry(a), ra = grid.point(0, a);
    for (int b = 0; b < n1; ++b)
      for (int c = 0; c < n2; ++c) {
        const std::size_t q = grid.index(a, b, c);
        const double* v = &value[q * kComponents];
        s.density[q] = fac * v[kRho], s.angular_momentum[q] = fac * v[kAng];
        s.number_density[q] = fac * v[kNum], s.volume_fraction[q] = fac * v[kVol], s.contact_count[q] = fac * v[kCount];
        for (std::size_t k = 0; k < 3; ++k)
          s.momentum[3 * q + k] = fac * v[kMom + k], s.wall_force[3 * q + k] = fac * v[kWall + k];
        for (std::size_t k = 0; k < 9; ++k)
          s.momentum_flux[9 * q + k] = fac * v[kFlux + k], s.fabric[9 * q + k] = fac * v[kFab + k],
          s.contact_stress[9 * q + k] = fac * v[kCs + k];
        for (int k = 0; k < d; ++k) {
          const std::size_t dir = static_cast<std::size_t>(grid.direction(k));
          double g[kGradient];
          for (int cmp = 0; cmp < kGradient; ++cmp) {
            g[cmp] = fac * gradient[static_cast<std::size_t>(k)][q * kGradient + static_cast<std::size_t>(cmp)];
            if (grid.cylindrical() && dir == 0) g[cmp] -= fac * v[cmp] / ra;  // d/dr of 1/(Theta r)
          }
          s.density_gradient[3 * q + dir] = g[kRho];
          s.angular_momentum_gradient[3 * q + dir] = g[kAng];
          for (std::size_t cmp = 0; cmp < 3; ++cmp) s.momentum_gradient[9 * q + 3 * cmp + dir] = g[kMom + cmp];
        }
      }
  }
  s.weight = 1.0;
  return s;
}
}  // namespace

Sums coarse_grain(const Snapshot& snap, const Options& o) {
  o.validate();
  const Prepared x(snap, o);
  if (o.resolved_method() == Method::mesh) return mesh_sums(x);
  // One thread per contiguous share of particles and contacts, each into its own sums, added in
  // thread order: identical results for a given thread count.
  const std::size_t n = x.n, m = snap.contacts.size();
  const int nt = thread_count(o, n + m, 60 * sizeof(double) * o.points());
  std::vector<Sums> part(static_cast<std::size_t>(nt));
  #pragma omp parallel for schedule(static, 1) num_threads(nt)
  for (int t = 0; t < nt; ++t) {
    const auto T = static_cast<std::size_t>(nt), k = static_cast<std::size_t>(t);
    Sums local(o.points());
    direct_sums(x, local, n * k / T, n * (k + 1) / T, m * k / T, m * (k + 1) / T);
    part[k] = std::move(local);
  }
  Sums s = std::move(part[0]);
  for (std::size_t t = 1; t < part.size(); ++t) s.add(part[t]);
  s.weight = 1.0;
  return s;
}

Fields derive(const Sums& sums, const Options& o) {
  o.validate();
  if (sums.points != o.points())
    throw std::invalid_argument("cg: sums of " + std::to_string(sums.points) + " points for a grid of " +
                                std::to_string(o.points()));
  if (!(sums.weight > 0.0)) throw std::invalid_argument("cg: sums with weight " + num(sums.weight) + " (nothing added)");
  const std::size_t n = sums.points;
  const double iw = 1.0 / sums.weight;
  Fields f;
  f.points = n;
  for (const auto& t : derived_fields()) (f.*t.member).assign(t.components * n, kNaN);
  const Grid grid(o);
  const bool smooth = o.kernel != Kernel::heaviside;
  using M3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  auto invariants = [](const Eigen::Vector3d& e) {
    return std::sqrt(((e(0) - e(1)) * (e(0) - e(1)) + (e(1) - e(2)) * (e(1) - e(2)) + (e(2) - e(0)) * (e(2) - e(0))) / 6.0);
  };
  auto eig = [](const M3& m, double* values, double* vectors) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (m + m.transpose()));
    for (int k = 0; k < 3; ++k) values[k] = es.eigenvalues()(k);
    Eigen::Map<M3> out(vectors);
    out = es.eigenvectors();
    return Eigen::Vector3d(es.eigenvalues());
  };
  const std::size_t per_r = n / static_cast<std::size_t>(o.axes[0].n);  // points sharing the first axis's index
  for (std::size_t q = 0; q < n; ++q) {
    const int a = static_cast<int>(q / per_r);
    const double rho = sums.density[q] * iw;
    if (sums.samples[q] * iw < o.min_samples || !(rho > 0.0)) continue;
    f.density[q] = rho;
    f.volume_fraction[q] = sums.volume_fraction[q] * iw;
    f.number_density[q] = sums.number_density[q] * iw;
    const Eigen::Vector3d P(sums.momentum[3 * q] * iw, sums.momentum[3 * q + 1] * iw, sums.momentum[3 * q + 2] * iw);
    const Eigen::Vector3d V = P / rho;
    for (int k = 0; k < 3; ++k) {
      f.velocity[3 * q + static_cast<std::size_t>(k)] = V(k);
      f.wall_force[3 * q + static_cast<std::size_t>(k)] = sums.wall_force[3 * q + static_cast<std::size_t>(k)] * iw;
    }
    const double r = grid.point(0, a);
    const double w_ang = sums.angular_momentum[q] * iw / rho;  // rz: the angular velocity field
    if (grid.cylindrical() && o.rotation_rate != 0.0) f.omega[q] = w_ang / o.rotation_rate;
    const M3 flux = Eigen::Map<const M3>(&sums.momentum_flux[9 * q]) * iw;
    const M3 sk = flux - rho * V * V.transpose();
    const M3 sc = Eigen::Map<const M3>(&sums.contact_stress[9 * q]) * iw;
    const M3 sigma = sk + sc;
    const M3 F = Eigen::Map<const M3>(&sums.fabric[9 * q]) * iw;
    Eigen::Map<M3>(&f.kinetic_stress[9 * q]).noalias() = sk;
    Eigen::Map<M3>(&f.contact_stress[9 * q]).noalias() = sc;
    Eigen::Map<M3>(&f.stress[9 * q]).noalias() = sigma;
    Eigen::Map<M3>(&f.fabric[9 * q]).noalias() = F;
    if (f.volume_fraction[q] > 0.0) f.coordination[q] = F.trace() / f.volume_fraction[q];
    const Eigen::Vector3d se = eig(sigma, &f.stress_eigenvalues[3 * q], &f.stress_eigenvectors[9 * q]);
    f.pressure[q] = sigma.trace() / 3.0;
    f.shear_stress[q] = invariants(se);
    if (f.pressure[q] != 0.0) f.friction[q] = f.shear_stress[q] / f.pressure[q];
    const Eigen::Vector3d fe = eig(F, &f.fabric_eigenvalues[3 * q], &f.fabric_eigenvectors[9 * q]);
    f.fabric_volumetric[q] = F.trace() / 3.0;
    f.fabric_deviatoric[q] = invariants(fe);
    if (o.normal_stiffness > 0.0 && o.mean_diameter > 0.0) f.p_star[q] = f.pressure[q] * o.mean_diameter / o.normal_stiffness;
    if (!smooth) continue;
    // grad V = (grad P - V grad rho) / rho, plus the connection terms of the cylindrical basis
    const Eigen::Vector3d grho(sums.density_gradient[3 * q] * iw, sums.density_gradient[3 * q + 1] * iw,
                               sums.density_gradient[3 * q + 2] * iw);
    const M3 gP = Eigen::Map<const M3>(&sums.momentum_gradient[9 * q]) * iw;
    M3 L = (gP - V * grho.transpose()) / rho;
    if (grid.cylindrical()) {
      // V_phi = r w: dV_phi/dr = w + r dw/dr, dV_phi/dz = r dw/dz; connection terms -V_phi/r, V_r/r
      const Eigen::Vector3d gm(sums.angular_momentum_gradient[3 * q] * iw, 0.0, sums.angular_momentum_gradient[3 * q + 2] * iw);
      const Eigen::Vector3d gw = (gm - w_ang * grho) / rho;
      L(1, 0) = w_ang + r * gw(0), L(1, 2) = r * gw(2);
      L(0, 1) -= w_ang, L(1, 1) += V(0) / r;
    }
    const M3 D = 0.5 * (L + L.transpose());
    Eigen::Map<M3>(&f.velocity_gradient[9 * q]).noalias() = L;
    Eigen::Map<M3>(&f.strain_rate[9 * q]).noalias() = D;
    eig(D, &f.strain_rate_eigenvalues[3 * q], &f.strain_rate_eigenvectors[9 * q]);
    const M3 Dd = D - D.trace() / 3.0 * M3::Identity();
    f.shear_rate[q] = std::sqrt(2.0 * (Dd.array() * Dd.array()).sum());
    if (o.mean_diameter > 0.0 && o.particle_density > 0.0 && f.pressure[q] > 0.0)
      f.inertial_number[q] = f.shear_rate[q] * o.mean_diameter * std::sqrt(o.particle_density / f.pressure[q]);
  }
  return f;
}

Snapshot snapshot_of(const Simulation& sim) { return {sim.time(), sim.particles(), sim.contacts(), sim.wall_names()}; }

}  // namespace mesocontact::bulk::cg
