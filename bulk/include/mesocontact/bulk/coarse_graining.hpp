#pragma once
// Coarse-graining: continuum fields from particles and contacts (the micro-macro
// transition of the thesis, sec. 2.3.2; Goldhirsch 2010, Weinhart et al. 2012).
//
// A field at a point x is a kernel-weighted sum over particles and contacts,
//   density            rho(x)   = sum_i m_i phi(x - x_i)
//   momentum density   P(x)     = sum_i m_i v_i phi(x - x_i),          V = P / rho
//   volume fraction    nu(x)    = sum_i V_i phi(x - x_i)
//   kinetic stress     sk(x)    = sum_i m_i v_i v_i phi(x - x_i) - rho V V
//   contact stress     sc(x)    = sum_c f_c (x) l_c int_0^1 phi(x - x_i + s l_c) ds     (eq. 2.7)
//   fabric             F(x)     = sum_i V_i phi(x - x_i) sum_{c of i} n_c n_c          (eq. 2.8)
//   wall force density t(x)     = sum_{wall contacts} f_c phi(x - x_c)
// with f_c the force on particle i, l_c = x_i - x_j (so compression has positive trace:
// p = tr(sigma)/3 > 0) and n_c the unit vector from x_i towards contact c. The kinetic
// stress is the fluctuation about the coarse-grained velocity at the field point x,
// the definition for which the momentum balance
//   dP/dt + div(rho V V) = -div(sigma) + rho g + t,   sigma = sk + sc
// holds exactly for any kernel (Weinhart et al. 2012); t is the force density the walls
// and glued particles exert, at their contact points.
//
// Who is material: mobile particles carry mass, momentum, volume and fabric. A contact
// between two mobile particles contributes along the whole branch; one with a glued
// particle or a wall contributes along the branch from the mobile particle's centre to
// the contact point only, and its force also enters t. Contacts among glued particles
// and walls are not part of the material and are skipped.
//
// Kernels (the width w is a length; fields are read on the plateau where they do not
// depend on w, usually w ~ one mean diameter):
//   heaviside: the grid's cells are bins, phi = 1/V_bin inside. In rz and z the volume
//              fraction and the fabric weight V_i are the particle volume inside the bin,
//              exact for a sphere cut by planes and cylinders (in xyz: the whole particle
//              in the bin of its centre); a contact counts with the fraction of its branch
//              inside the bin (exact segment-bin intersections).
//   gauss:     phi = prod_k g(dx_k), with s = u/w and t = c^2 - s^2,
//              g(u) prop. to e^(-s^2/2) - e^(-c^2/2) (1 + t/2 + t^2/8) for |s| < c (c = cutoff,
//              default 3), normalised: the Gaussian of width w less its Taylor polynomial
//              about the cut-off, so that value, slope and curvature vanish there (C2, like
//              Lucy): analytic gradients are exact and continuous in the particle positions
//              (17% below the Gaussian at its centre; standard deviation 0.87 w at c = 3).
//   lucy:      phi = A_d (1 + 3 s)(1 - s)^3, s = |dx| / c < 1 (C2, compact), in the
//              dimension d of the coordinates, with c chosen so that its standard
//              deviation along each coordinate is w (c = 3.24 w, 3.35 w, 3.46 w in
//              d = 1, 2, 3).
// Line integrals along the branch: Gauss-Legendre in (r, z) and (x, y, z), of an order
// set by |l| / w (relative error below 1e-9); exact (kernel CDFs) in z.
//
// Coordinates:
//   rz:  averaged over the azimuth (the ring): vectors and tensors are taken in the local
//        cylindrical basis (e_r, e_phi, e_z) at each particle's (or branch point's) own
//        azimuth before summing, and the kernel is the 2-D kernel in (r - r_i, z - z_i)
//        divided by Theta r, Theta the wedge angle (2 pi for a full ring).
//   z:   averaged over x and y of a box of area A: the 1-D kernel in z divided by A;
//        Cartesian components.
//   xyz: full 3-D, Cartesian components.
// Grid points lie at the centres of n cells between min and max of each axis.
//
// Gradients (velocity gradient, strain rate) come from the kernel's analytic derivative:
// grad V = (grad P - V grad rho) / rho, with the cylindrical connection terms in rz. In rz
// the azimuthal part uses the mass-weighted angular velocity w(r, z) = sum m_i (v_phi,i / r_i)
// phi / rho (thesis sec. 2.3.2: omega = v_phi / r): V_phi = r w in the velocity gradient, so
// D_rphi = (r/2) dw/dr and D_zphi = (r/2) dw/dz vanish exactly for a rigid rotation (V = P/rho
// would leave the kernel-weighted spread of r_i as a spurious shear); omega = w / Omega.
// The Heaviside kernel has no derivative: its gradient fields are NaN.
//
// Units: SI. Stress [Pa], densities [kg/m^3], fabric [1], strain rate [1/s].
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk::cg {

enum class Kernel : std::uint8_t { heaviside, gauss, lucy };
enum class Coordinates : std::uint8_t { rz, z, xyz };
// How the smooth kernels' sums are evaluated:
//   direct: every grid point in each particle's (and branch node's) support, exact;
//   mesh:   the Gaussian only, in rz and xyz: deposit on a fine lattice of spacing
//           w / mesh_resolution with cubic Lagrange weights, then convolve axis by axis
//           (cg_mesh.hpp): the exact coarse-graining with the kernel's cubic interpolant,
//           which conserves mass and centre of mass and differs from the Gaussian by
//           about 1e-4 of its peak at resolution 6; some 50 times faster at w = 2 <d>;
//   automatic: mesh where it applies, direct otherwise.
enum class Method : std::uint8_t { automatic, direct, mesh };

Kernel kernel_from_name(const std::string& name);  // "heaviside", "gauss", "lucy"
Coordinates coordinates_from_name(const std::string& name);  // "rz", "z", "xyz"
Method method_from_name(const std::string& name);  // "automatic", "direct", "mesh"
std::string name(Method m);
std::string name(Kernel k);
std::string name(Coordinates c);

// n points at the centres of n equal cells spanning [min, max].
struct Axis {
  double min = 0.0, max = 1.0;
  int n = 1;
  [[nodiscard]] double spacing() const { return (max - min) / n; }
  [[nodiscard]] double point(int k) const { return min + (k + 0.5) * spacing(); }
};

struct Options {
  Coordinates coordinates = Coordinates::rz;
  Kernel kernel = Kernel::gauss;
  double width = 0.0;   // w [m]: gauss and lucy; unused by heaviside (the cells are the bins)
  double cutoff = 3.0;  // gauss: cut off at cutoff * w
  Method method = Method::automatic;
  int mesh_resolution = 6;  // mesh: lattice nodes per width w (2 .. 64)
  // rz: (r, z); z: (z); xyz: (x, y, z)
  std::vector<Axis> axes;
  double wedge_angle = 6.283185307179586;  // rz: Theta [rad] of the periodic wedge
  double area = 0.0;                        // z: area A [m^2] of the x-y cross-section
  double rotation_rate = 0.0;               // Omega [rad/s], for omega = V_phi / (r Omega)
  int min_samples = 1;  // fewer mobile particle centres within the kernel's support: NaN
  // For the derived p* = p <d> / kn (eq. 6.11) and I = gamma_dot <d> sqrt(rho_p / p) (2.4);
  // 0: p* and I are NaN.
  double normal_stiffness = 0.0;  // kn [N/m]
  double mean_diameter = 0.0;     // <d> [m]
  double particle_density = 0.0;  // rho_p [kg/m^3]
  int threads = 0;  // OpenMP threads (0: all cores, one for small snapshots); same count, same result

  void validate() const;  // std::invalid_argument naming the value and the rule
  [[nodiscard]] std::size_t points() const;
  [[nodiscard]] int dimension() const { return coordinates == Coordinates::xyz ? 3 : coordinates == Coordinates::rz ? 2 : 1; }
  // The method coarse_grain uses: automatic resolves to mesh for the Gaussian in rz and xyz.
  [[nodiscard]] Method resolved_method() const;
};

// What is coarse-grained: particles (mobile ones are material) and contacts as the
// engine reports them (ContactRecord: indices into `particles`, walls second < 0, force
// on `first`, branch x_second - x_first; for walls the vector to the wall surface).
struct Snapshot {
  double time = 0.0;
  Particles particles;
  std::vector<ContactRecord> contacts;
  std::vector<std::string> walls;  // by slot: a contact's second = -1 - w names walls[w] (Simulation::wall_names)
};
inline constexpr std::uint32_t kMaxWalls = 1003;  // the geometry's three and at most 1000 planes
Snapshot snapshot_of(const Simulation& simulation);  // the live state, for coarse-graining during a run
Snapshot read_snapshot(const std::string& path);     // a file written by Simulation::write_snapshot

// The linear fields: kernel sums, additive over snapshots (time averages average these).
// Per point, components row-major; vectors and tensors in the basis of the coordinates
// ((r, phi, z) for rz, (x, y, z) otherwise). Gradients are along (r, z) or (x, y, z) as
// the basis's directions, the phi-derivative being zero: grad[3 * i + j] = d/dx_j of component i.
struct Sums {
  std::size_t points = 0;
  std::vector<double> samples;           // mobile particle centres within the kernel's support
  std::vector<double> density;           // rho [kg/m^3]
  std::vector<double> number_density;    // [1/m^3]
  std::vector<double> volume_fraction;   // nu [-]
  std::vector<double> momentum;          // P, 3 per point [kg/(m^2 s)]
  std::vector<double> momentum_flux;     // sum m v v phi, 9 per point [Pa]
  std::vector<double> contact_stress;    // sc, 9 per point [Pa]
  std::vector<double> fabric;            // F, 9 per point [-]
  std::vector<double> contact_count;     // sum_i phi(x - x_i) C_i (mobile i) [1/m^3]
  std::vector<double> wall_force;        // t, 3 per point [N/m^3]
  std::vector<double> density_gradient;  // grad rho, 3 per point [kg/m^4]
  std::vector<double> momentum_gradient; // grad P, 9 per point
  // rz: sum m omega_i phi with omega_i = v_phi,i / r_i, and its gradient (3 per point): the
  // angular velocity field from which omega and the shear rate come (exact for rigid rotation).
  std::vector<double> angular_momentum;  // [kg/(m^3 s)]
  std::vector<double> angular_momentum_gradient;
  double weight = 0.0;                   // number of snapshots (or total time weight) summed

  explicit Sums(std::size_t n = 0);
  void add(const Sums& other, double w = 1.0);  // this += w * other (weight too)
  void scale(double s);
};

// A row of a field table: the member of `Of` (Sums or Fields), its components per point, its
// name (the bindings' and the Dataset's), unit and meaning with its equation.
template <class Of>
struct FieldRow {
  std::vector<double> Of::*member;
  std::size_t components;
  const char* name;
  const char* unit;
  const char* meaning;
};
// The table of the kernel sums: the one list that sizes, adds, scales and binds them.
using SumField = FieldRow<Sums>;
const std::vector<SumField>& sum_fields();

Sums coarse_grain(const Snapshot& snapshot, const Options& options);

// Derived fields of (time-averaged) sums: sums are divided by their weight first.
// Masked points (samples / weight < min_samples, or rho = 0) are NaN in every field.
struct Fields {
  std::size_t points = 0;
  std::vector<double> density, volume_fraction, number_density;
  std::vector<double> velocity;               // V, 3 per point [m/s]
  std::vector<double> omega;                  // V_phi / (r Omega) (rz; NaN otherwise) [-]
  std::vector<double> kinetic_stress, contact_stress, stress;  // 9 per point [Pa]
  std::vector<double> fabric;                 // 9 per point
  std::vector<double> coordination;           // C = tr(F) / nu [-]
  std::vector<double> velocity_gradient;      // L_ij = dV_i/dx_j, 9 per point [1/s]
  std::vector<double> strain_rate;            // D = (L + L^T)/2, 9 per point [1/s]
  std::vector<double> wall_force;             // 3 per point [N/m^3]
  // Eigen-decompositions of the symmetric parts, ascending eigenvalues; eigenvectors as the
  // columns of a row-major 3x3 (stress: the last is the major, compressive direction;
  // strain rate: the first is the compressive direction).
  std::vector<double> stress_eigenvalues, stress_eigenvectors;
  std::vector<double> fabric_eigenvalues, fabric_eigenvectors;
  std::vector<double> strain_rate_eigenvalues, strain_rate_eigenvectors;
  // Invariants: T_v = tr/3, T_dev = sqrt(((T1-T2)^2 + (T2-T3)^2 + (T3-T1)^2)/6).
  std::vector<double> pressure, shear_stress, friction;   // p, tau [Pa], mu = tau / p
  std::vector<double> fabric_volumetric, fabric_deviatoric;  // F_v, F_dev
  std::vector<double> shear_rate;        // gamma_dot = sqrt(2 D':D') [1/s]; rz: sqrt((r dw/dr)^2 + (r dw/dz)^2)
  std::vector<double> inertial_number;   // I = gamma_dot <d> sqrt(rho_p / p)   (eq. 2.4)
  std::vector<double> p_star;            // p* = p <d> / kn                       (eq. 6.11)
};

// The table of the derived fields: the one list that sizes them (NaN where masked), binds them
// and gives the Dataset its units and long names.
using DerivedField = FieldRow<Fields>;
const std::vector<DerivedField>& derived_fields();

Fields derive(const Sums& sums, const Options& options);

// Exact volume of a sphere (centre (r_c, z_c) in cylindrical coordinates, radius a)
// inside the ring cell r1 <= r <= r2, z1 <= z <= z2 over all azimuths [m^3].
double sphere_volume_in_ring_cell(double r_c, double z_c, double a, double r1, double r2, double z1, double z2);
// ... inside the slab z1 <= z <= z2 (spherical caps) [m^3].
double sphere_volume_in_slab(double z_c, double a, double z1, double z2);

}  // namespace mesocontact::bulk::cg
