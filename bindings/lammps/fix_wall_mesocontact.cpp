// LAMMPS fix `wall/mesocontact` (fix_wall_mesocontact.h): the bulk engine's walls (walls.hpp)
// and its one-contact kernel (contact/contact_forces.hpp), per atom of the group.
#include "fix_wall_mesocontact.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "contact_rows.hpp"
#include "mesocontact/contact/contact_law_words.hpp"
#include "walls.hpp"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace mc = mesocontact::contact;
namespace mb = mesocontact::bulk;

struct FixWallMesocontact::Kernel {
  virtual ~Kernel() = default;
  [[nodiscard]] virtual int history_size() const = 0;
  [[nodiscard]] virtual int walls() const = 0;
  // the walls' forces on the group's atoms at `steps` steps since the planes' origin
  virtual void compute(const FixWallMesocontact::View& at, bigint steps) = 0;
};

namespace {

// A plane's motion: where it is `steps` steps after the fix began.
struct PlaneMotion {
  mb::PlanarWall start;
  [[nodiscard]] mb::PlanarWall at(double elapsed) const {
    mb::PlanarWall p = start;
    p.point = start.point + elapsed * start.velocity;
    return p;
  }
};

template <class Model, class Friction, class Resist>
struct WallKernel final : FixWallMesocontact::Kernel {
  using R = mesocontact::lammps::Rows<Model, Friction, Resist>;
  using Law = mesocontact::lammps::CompiledLaw<Model, Friction, Resist>;
  Law law;
  std::vector<mb::detail::Wall> bodies;
  std::vector<PlaneMotion> planes;  // one per body where the walls are planes
  double omega = 0.0;               // the ring's rotation rate [rad/s]

  WallKernel(Law l, std::vector<mb::detail::Wall> b, std::vector<PlaneMotion> p, double w)
      : law(std::move(l)), bodies(std::move(b)), planes(std::move(p)), omega(w) {}

  [[nodiscard]] int history_size() const override { return R::kSize; }
  [[nodiscard]] int walls() const override { return static_cast<int>(bodies.size()); }

  void compute(const FixWallMesocontact::View& at, bigint steps) override {
    for (std::size_t k = 0; k < planes.size(); ++k)
      bodies[k].move_to(planes[k].at(static_cast<double>(steps) * at.dt));
    const bool adhesive = law.range > 0.0;
    const int stride = 1 + R::kSize;
    bool radial = false;
    for (const mb::detail::Wall& b : bodies) radial = radial || b.needs_radial();
    const int walls = static_cast<int>(bodies.size());
    for (int i = 0; i < at.nlocal; ++i) {
      double* out = at.out[i];
      if (out[8 * walls] != 0.0) std::fill(out, out + 8 * walls + 1, 0.0);  // rows of no contact stay zero
      if (!(at.mask[i] & at.groupbit)) continue;
      const mc::Vec3 x{at.x[i][0], at.x[i][1], at.x[i][2]};
      const double a = at.radius[i];
      // r and e_r (a hypot and two divisions) only where a cylinder may touch (as the bulk engine)
      bool near = radial && adhesive;
      for (std::size_t w = 0; radial && !near && w < bodies.size(); ++w)
        near = bodies[w].needs_radial() &&
               (at.rows[i][static_cast<std::ptrdiff_t>(stride) * static_cast<std::ptrdiff_t>(w)] != 0.0 ||
                !bodies[w].clear_of(x, a));
      const mb::detail::Radial rad = near ? mb::detail::Radial::of(x) : mb::detail::Radial{};
      for (std::size_t w = 0; w < bodies.size(); ++w) {
        double* row = at.rows[i] + static_cast<std::ptrdiff_t>(stride) * static_cast<std::ptrdiff_t>(w);
        const mb::detail::Wall& body = bodies[w];
        const bool apart = row[0] == 0.0 && !adhesive;  // no contact held and no attractive range
        if (apart && body.needs_radial() && !near) continue;  // clear of the cylinders
        mc::Vec3 n;
        const double d = body.overlap(x, a, rad, n);
        if (d <= 0.0 && apart) continue;  // the row stays fresh (zeros)
        // the wall as a body (as the bulk engine's): contact-point velocity, spin, infinite radius
        const mc::Vec3 xc = x + (a - 0.5 * d) * n;
        const bool moving = !body.is_plane() && body.moves_at(std::hypot(xc.x, xc.y));
        const mc::Vec3 vw =
            body.is_plane() ? body.velocity() : moving ? mc::Vec3{-omega * xc.y, omega * xc.x, 0.0} : mc::Vec3{};
        const mc::Vec3 ww = moving ? mc::Vec3{0.0, 0.0, omega} : mc::Vec3{};
        typename R::History h = R::restore(law, row + 1, row[0] == 0.0);
        const Model m = law.model.for_reduced_radius(2.0 * a);  // r12 = 2 a against a wall
        const mc::ContactForces c = mc::contact_forces(
            m, law.friction, law.friction_on, law.resist, at.dt, h,
            mc::Kinematics{(a - d) * n, a, 0.0, {at.v[i][0], at.v[i][1], at.v[i][2]},
                           {at.omega[i][0], at.omega[i][1], at.omega[i][2]}, vw, {}, ww});
        R::store(law, h, at.update, row[0] == 0.0, row + 1);
        row[0] = h.normal.phase != Model::Phase::apart ? 1.0 : 0.0;
        if (row[0] == 0.0)
          for (int k = 1; k < stride; ++k) row[k] = 0.0;
        if (row[0] != 0.0) {  // the contact as the bulk engine lists it (ContactRecord)
          double* o = out + 8 * static_cast<std::ptrdiff_t>(w);
          const mc::Vec3 b = (a - d) * n;
          o[0] = c.on_i.x, o[1] = c.on_i.y, o[2] = c.on_i.z, o[3] = b.x, o[4] = b.y, o[5] = b.z, o[6] = d;
          o[7] = c.normal;
          out[8 * walls] += 1.0;
        }
        at.f[i][0] += c.on_i.x, at.f[i][1] += c.on_i.y, at.f[i][2] += c.on_i.z;
        at.torque[i][0] += c.torque_i.x, at.torque[i][1] += c.torque_i.y, at.torque[i][2] += c.torque_i.z;
        // the particle's force on the wall, and its torque about the z axis (at the contact point)
        double* load = at.load + 4 * w;
        load[0] -= c.on_i.x, load[1] -= c.on_i.y, load[2] -= c.on_i.z;
        load[3] -= xc.x * c.on_i.y - xc.y * c.on_i.x;
      }
    }
  }
};

double number(const char* s, const char* what, Error* error) {
  char* end = nullptr;
  const double x = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(x))
    error->all(FLERR, std::string("fix wall/mesocontact: ") + what + " = '" + s + "' is not a number");
  return x;
}

}  // namespace

FixWallMesocontact::FixWallMesocontact(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (!atom->sphere_flag) error->all(FLERR, "fix wall/mesocontact requires atom_style sphere");
  const std::string usage =
      "fix ID group wall/mesocontact ring Ri Ro Rs Omega law <words> | plane px py pz nx ny nz [velocity vx vy vz] "
      "law <words>";
  if (narg < 4) error->all(FLERR, "fix wall/mesocontact: " + usage);
  int k = 3;
  std::vector<mb::detail::Wall> bodies;
  std::vector<PlaneMotion> planes;
  double omega = 0.0;
  const std::string style = arg[k++];
  if (style == "ring") {
    if (narg < k + 4) error->all(FLERR, "fix wall/mesocontact ring: Ri Ro Rs Omega expected (" + usage + ")");
    mb::Geometry g;
    g.kind = mb::Geometry::Kind::ring;
    g.inner_radius = number(arg[k], "Ri", error), g.outer_radius = number(arg[k + 1], "Ro", error);
    g.split_radius = number(arg[k + 2], "Rs", error), g.rotation_rate = omega = number(arg[k + 3], "Omega", error);
    k += 4;
    if (!(0.0 < g.inner_radius && g.inner_radius < g.split_radius && g.split_radius < g.outer_radius))
      error->all(FLERR, "fix wall/mesocontact ring: 0 < Ri < Rs < Ro is required, got Ri = " +
                            std::to_string(g.inner_radius) + ", Rs = " + std::to_string(g.split_radius) +
                            ", Ro = " + std::to_string(g.outer_radius));
    bodies = mb::detail::Wall::of(g);
  } else if (style == "plane") {
    if (narg < k + 6) error->all(FLERR, "fix wall/mesocontact plane: px py pz nx ny nz expected (" + usage + ")");
    mb::PlanarWall p;
    p.point = {number(arg[k], "px", error), number(arg[k + 1], "py", error), number(arg[k + 2], "pz", error)};
    const mc::Vec3 nrm{number(arg[k + 3], "nx", error), number(arg[k + 4], "ny", error), number(arg[k + 5], "nz", error)};
    k += 6;
    const double len = std::sqrt(dot(nrm, nrm));
    if (!(std::fabs(len - 1.0) < 1e-12))
      error->all(FLERR, "fix wall/mesocontact plane: the normal must be a unit vector, |n| = " + std::to_string(len));
    p.normal = nrm;
    if (k < narg && std::strcmp(arg[k], "velocity") == 0) {
      if (narg < k + 4) error->all(FLERR, "fix wall/mesocontact plane: velocity vx vy vz expected");
      p.motion = mb::PlanarWall::Motion::velocity;
      p.velocity = {number(arg[k + 1], "vx", error), number(arg[k + 2], "vy", error), number(arg[k + 3], "vz", error)};
      k += 4;
    }
    bodies.push_back(mb::detail::Wall::plane(p));
    planes.push_back({p});
  } else {
    error->all(FLERR, "fix wall/mesocontact: wall style '" + style + "' is not ring or plane (" + usage + ")");
  }
  if (k >= narg || std::strcmp(arg[k], "law") != 0)
    error->all(FLERR, "fix wall/mesocontact: 'law <words>' expected after the walls (" + usage + ")");
  std::vector<std::string> words(arg + k + 1, arg + narg);
  try {
    const mc::ContactLaw law = mc::parse_contact_law(words);
    kernel_ = mc::with_model_kinds(
        law, mc::resists(law), [&]<class M, class F, class R>() -> std::unique_ptr<Kernel> {
          return std::make_unique<WallKernel<M, F, R>>(mesocontact::lammps::CompiledLaw<M, F, R>::of(law), bodies,
                                                       planes, omega);
        });
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("fix wall/mesocontact: ") + e.what());
  }
  row_size_ = kernel_->walls() * (1 + kernel_->history_size());
  out_size_ = 8 * kernel_->walls() + 1;
  peratom_flag = 1;
  size_peratom_cols = out_size_;
  peratom_freq = 1;
  load_.assign(static_cast<std::size_t>(4 * kernel_->walls()), 0.0);
  load_all_ = load_;
  vector_flag = 1;
  size_vector = 4 * kernel_->walls();
  global_freq = 1;
  extvector = 1;
  restart_peratom = 1;
  create_attribute = 1;
  dt_ = update->dt;
  time_origin_ = update->ntimestep;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; ++i) set_arrays(i);
}

FixWallMesocontact::~FixWallMesocontact() {
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(rows_);
  memory->destroy(out_);
}

int FixWallMesocontact::setmask() { return POST_FORCE; }

void FixWallMesocontact::init() { dt_ = update->dt; }

void FixWallMesocontact::setup(int) { run(false); }  // a run's set-up: the springs stay

void FixWallMesocontact::post_force(int) { run(true); }

void FixWallMesocontact::run(bool update_rows) {
  std::fill(load_.begin(), load_.end(), 0.0);
  load_summed_ = false;
  const View at{atom->x,     atom->v,   atom->f,      atom->omega, atom->torque, atom->radius, atom->mask,
                groupbit,    atom->nlocal, dt_,       rows_,       update_rows,  load_.data(), out_};
  kernel_->compute(at, update->ntimestep - time_origin_);
}

void FixWallMesocontact::reset_dt() { dt_ = update->dt; }

double FixWallMesocontact::compute_vector(int n) {
  if (!load_summed_) {
    MPI_Allreduce(load_.data(), load_all_.data(), static_cast<int>(load_.size()), MPI_DOUBLE, MPI_SUM, world);
    load_summed_ = true;
  }
  return load_all_[static_cast<std::size_t>(n)];
}

double FixWallMesocontact::memory_usage() {
  return static_cast<double>(atom->nmax) * (row_size_ + out_size_) * sizeof(double);
}

void FixWallMesocontact::grow_arrays(int nmax) {
  memory->grow(rows_, nmax, row_size_, "wall/mesocontact:rows");
  memory->grow(out_, nmax, out_size_, "wall/mesocontact:array");
  // new rows of the per-atom array start as "no wall contact" (its rows are zero or hold a count)
  for (int i = out_rows_; i < nmax; ++i) std::fill(out_[i], out_[i] + out_size_, 0.0);
  out_rows_ = std::max(out_rows_, nmax);
  array_atom = out_;
}

void FixWallMesocontact::copy_arrays(int i, int j, int) {
  std::memcpy(rows_[j], rows_[i], sizeof(double) * row_size_);
  std::memcpy(out_[j], out_[i], sizeof(double) * out_size_);
}

void FixWallMesocontact::set_arrays(int i) {
  std::fill(rows_[i], rows_[i] + row_size_, 0.0);
  std::fill(out_[i], out_[i] + out_size_, 0.0);
}

int FixWallMesocontact::pack_exchange(int i, double* buf) {
  std::memcpy(buf, rows_[i], sizeof(double) * row_size_);
  return row_size_;
}

int FixWallMesocontact::unpack_exchange(int nlocal, double* buf) {
  std::memcpy(rows_[nlocal], buf, sizeof(double) * row_size_);
  std::fill(out_[nlocal], out_[nlocal] + out_size_, 0.0);  // the per-atom array: this step's, not carried
  return row_size_;
}

int FixWallMesocontact::pack_restart(int i, double* buf) {
  buf[0] = row_size_ + 1;  // the count first: other fixes skip this atom's values by it
  std::memcpy(buf + 1, rows_[i], sizeof(double) * row_size_);
  return row_size_ + 1;
}

void FixWallMesocontact::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  const int count = static_cast<int>(extra[nlocal][m]) - 1;
  if (count != row_size_)
    error->one(FLERR, "fix wall/mesocontact: the restart file's rows have " + std::to_string(count) +
                          " values per atom, this fix " + std::to_string(row_size_) +
                          " (another law kind or other walls)");
  std::memcpy(rows_[nlocal], &extra[nlocal][m + 1], sizeof(double) * row_size_);
  std::fill(out_[nlocal], out_[nlocal] + out_size_, 0.0);
}

int FixWallMesocontact::size_restart(int) { return row_size_ + 1; }

int FixWallMesocontact::maxsize_restart() { return row_size_ + 1; }
