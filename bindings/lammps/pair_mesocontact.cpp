// LAMMPS pair style `mesocontact` (pair_mesocontact.h): LAMMPS's neighbour list, ghost atoms and
// FixNeighHistory around contact::contact_forces, the kernel the bulk engine runs.
#include "pair_mesocontact.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "error.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include "contact_rows.hpp"
#include "mesocontact/contact/contact_forces.hpp"
#include "pair_block.hpp"  // the bulk engine's vector pair pass (bulk/src/pair_block.hpp)
#include "mesocontact/contact/contact_law_words.hpp"

using namespace LAMMPS_NS;
namespace mc = mesocontact::contact;

namespace {

const char* const kFixHistory = "NEIGH_HISTORY_MESOCONTACT";

}  // namespace

// The laws of all type pairs, for one combination of model kinds; the virtual calls are per
// compute, never per contact.
struct PairMesocontact::Kernel {
  virtual ~Kernel() = default;
  // The forces of every listed pair into f and torque, and the history rows; at a run's set-up
  // (!update) the rows keep their springs and take only the normal law's state of the present
  // overlap (the same state where the run continues one: the update is idempotent).
  virtual void compute(PairMesocontact& pair, const PairMesocontact::View& at, bool update) = 0;
  // which pass compute() runs: "scalar", or the vector pass's instruction set ("avx2", "avx512":
  // where the CPU has it, every type pair has the same law and it has no rolling or torsion part;
  // MESOCONTACT_SIMD=off forces the scalar kernel); both give the same bits
  [[nodiscard]] virtual const char* pass() const = 0;
  [[nodiscard]] virtual int history_size() const = 0;
  virtual void transfer(const double* source, double* target) const = 0;
  [[nodiscard]] virtual double range(int itype, int jtype) const = 0;  // the attractive range beyond contact [m]
};

namespace {

template <class Model, class Friction, class Resist>
struct TypedKernel final : PairMesocontact::Kernel {
  using R = mesocontact::lammps::Rows<Model, Friction, Resist>;
  using History = typename R::History;
  using TState = typename R::TState;
  using Law = mesocontact::lammps::CompiledLaw<Model, Friction, Resist>;
  static constexpr int kSize = R::kSize;

  int ntypes;
  std::vector<Law> laws;  // [i * (ntypes + 1) + j]
  bool uniform = false;   // every type pair has the same law: no per-pair look-up of types

  // The vector pair pass (bulk/src/pair_block.hpp), where the CPU has it, every type pair has the
  // same law and the law has no rolling or torsion part: its kernels compute what the scalar
  // kernel computes, in the same order (the same bits); MESOCONTACT_SIMD=off forces the scalar one.
  static constexpr bool kLanesFit = !Resist::enabled && (std::is_same_v<Friction, mc::CoulombFriction> ||
                                                         std::is_same_v<Friction, mc::MindlinFriction>);
  const mesocontact::bulk::detail::LaneKernels* lanes = nullptr;
  std::unique_ptr<mesocontact::bulk::detail::PairBlock> block;
  // per lane of the block: what the scatter needs beside the block's columns
  struct Lane {
    int i, j;
    double* row;
    int* touch;
    double* last;
    bool fresh;
  };
  Lane lane[mesocontact::bulk::detail::kBlockPairs];
  typename R::NState state[mesocontact::bulk::detail::kBlockPairs];

  TypedKernel(int n, std::vector<Law> l, bool same) : ntypes(n), laws(std::move(l)), uniform(same) {
    if constexpr (kLanesFit)
      if (uniform) lanes = mesocontact::bulk::detail::lane_kernels();
    if (lanes) block = std::make_unique<mesocontact::bulk::detail::PairBlock>();
  }
  [[nodiscard]] const char* pass() const override { return lanes ? lanes->name : "scalar"; }
  const Law& law(int i, int j) const {
    return laws[static_cast<std::size_t>(i * (ntypes + 1) + j)];
  }

  // The contact of i with j as contact_forces takes it: rel = x_j - x_i, i's frame.
  MESOCONTACT_HOT_INLINE static mc::ContactForces forces(const Law& l, double dt, History& h, double** x,
                                  double** v, double** omega, const double* radius, int i, int j) {
    const mc::Vec3 rel{x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
    const double ai = radius[i], aj = radius[j];
    const mc::Vec3 wj{omega[j][0], omega[j][1], omega[j][2]};
    const mc::Kinematics k{rel, ai, aj, {v[i][0], v[i][1], v[i][2]}, {omega[i][0], omega[i][1], omega[i][2]},
                           {v[j][0], v[j][1], v[j][2]}, wj, wj};
    // the normal law for this pair's r12 = 2 a_i a_j/(a_i + a_j) (as the bulk engine's pair_model)
    const Model m = l.model.for_reduced_radius(2.0 * ai * aj / (ai + aj));
    return mc::contact_forces(m, l.friction, l.friction_on, l.resist, dt, h, k);
  }

  void compute(PairMesocontact& p, const PairMesocontact::View& at, bool update) override {
    if constexpr (kLanesFit)
      if (lanes) return run_lanes(p, at, update);
    if (uniform) run<true>(p, at, update);
    else run<false>(p, at, update);
  }

  // run<true> on lanes: every listed pair that is not apart gathered into the block without a
  // branch (written at the block's end, which advances past it only if it is not apart), the
  // geometry and the tangential part on lanes, each pair's normal law as run<true> evaluates it,
  // and the rows, forces and torques written in list order: run<true>'s bits.
  void run_lanes(PairMesocontact& p, const PairMesocontact::View& at, bool update) {
    using mesocontact::bulk::detail::kBlockPairs;
    using mesocontact::bulk::detail::PairBlock;
    const Law& l = law(1, 1);
    PairBlock& b = *block;
    double** x = at.x;
    double** v = at.v;
    double** omega = at.omega;
    const double* radius = at.radius;
    const int inum = at.list->inum;
    const int* ilist = at.list->ilist;
    const int* numneigh = at.list->numneigh;
    int** firstneigh = at.list->firstneigh;
    const TState fresh_spring = R::TRule::fresh();
    auto put = [](PairBlock::Columns& c, std::size_t k, double a, double y, double z) {
      c[0][k] = a, c[1][k] = y, c[2][k] = z;
    };
    std::size_t count = 0;
    for (int ii = 0; ii < inum; ++ii) {
      const int i = ilist[ii];
      double* last = at.last ? at.last + 4 * static_cast<std::ptrdiff_t>(at.offset[i]) : nullptr;
      int* touch = at.touch[i];
      double* rows = at.rows[i];
      const int* jlist = firstneigh[i];
      const int jnum = numneigh[i];
      const double xi = x[i][0], yi = x[i][1], zi = x[i][2], ai = radius[i];
      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        const double dx = x[j][0] - xi, dy = x[j][1] - yi, dz = x[j][2] - zi;
        const double reach = ai + radius[j] + l.range;
        const bool fresh = touch[jj] == 0;
        const bool apart = fresh & (dx * dx + dy * dy + dz * dz >= reach * reach);
        double* row = rows + static_cast<std::ptrdiff_t>(kSize) * jj;
        const std::size_t k = count;
        lane[k] = {i, j, row, touch + jj, last ? last + 4 * jj : nullptr, fresh};
        put(b.rel, k, dx, dy, dz);
        put(b.vi, k, v[i][0], v[i][1], v[i][2]), put(b.vj, k, v[j][0], v[j][1], v[j][2]);
        put(b.wi, k, omega[i][0], omega[i][1], omega[i][2]), put(b.wj, k, omega[j][0], omega[j][1], omega[j][2]);
        b.ai[k] = ai, b.aj[k] = radius[j];
        const double* sp = row + R::kNormal;
        put(b.spring, k, fresh ? fresh_spring.x : sp[0], fresh ? fresh_spring.y : sp[1], fresh ? fresh_spring.z : sp[2]);
        count += static_cast<std::size_t>(!apart);
        if (count == kBlockPairs) b.count = count, block_forces(p, at, update, l), count = 0;
      }
    }
    if (count > 0) b.count = count, block_forces(p, at, update, l);
  }

  void block_forces(PairMesocontact& p, const PairMesocontact::View& at, bool update, const Law& l) {
    using mesocontact::bulk::detail::PairBlock;
    PairBlock& b = *block;
    const std::size_t n = b.count, width = static_cast<std::size_t>(lanes->width);
    mesocontact::bulk::detail::pad_inputs(b, width);
    lanes->geometry(b);
    for (std::size_t k = 0; k < n; ++k) {  // each pair's normal law, as contact_forces evaluates it
      const double ai = b.ai[k], aj = b.aj[k];
      state[k] = lane[k].fresh ? l.model.far_apart() : Model::restore_history(lane[k].row);
      const Model m = l.model.for_reduced_radius(2.0 * ai * aj / (ai + aj));
      b.fn[k] = mc::normal_force(m, state[k], b.d[k], b.vn[k]);
      b.kt[k] = mc::tangential_stiffness(l.friction, l.friction_on, ai, aj, b.d[k]);
    }
    mesocontact::bulk::detail::pad_law(b, width);
    if constexpr (std::is_same_v<Friction, mc::CoulombFriction>) lanes->coulomb(l.friction, l.friction_on, at.dt, b);
    else if constexpr (std::is_same_v<Friction, mc::MindlinFriction>) lanes->mindlin(l.friction, l.friction_on, at.dt, b);
    double** f = at.f;
    double** torque = at.torque;
    const int nlocal = at.nlocal, newton_pair = at.newton_pair;
    for (std::size_t k = 0; k < n; ++k) {
      const Lane& q = lane[k];
      History h{state[k], TState{b.spring[0][k], b.spring[1][k], b.spring[2][k]}, {}};
      R::store(l, h, update, q.fresh, q.row);
      *q.touch = h.normal.phase != Model::Phase::apart;
      const double fx = b.force[0][k], fy = b.force[1][k], fz = b.force[2][k];
      if (q.last) q.last[0] = fx, q.last[1] = fy, q.last[2] = fz, q.last[3] = b.fn[k];
      const int i = q.i, j = q.j;
      f[i][0] += fx, f[i][1] += fy, f[i][2] += fz;
      torque[i][0] += b.torque_i[0][k], torque[i][1] += b.torque_i[1][k], torque[i][2] += b.torque_i[2][k];
      if (newton_pair || j < nlocal) {
        f[j][0] -= fx, f[j][1] -= fy, f[j][2] -= fz;
        torque[j][0] += b.torque_j[0][k], torque[j][1] += b.torque_j[1][k], torque[j][2] += b.torque_j[2][k];
      }
      if (at.tally) p.tally(i, j, nlocal, newton_pair, fx, fy, fz, -b.rel[0][k], -b.rel[1][k], -b.rel[2][k]);
    }
    b.count = 0;
  }

  template <bool Uniform>
  void run(PairMesocontact& p, const PairMesocontact::View& at, bool update) {
    const Law& one = law(1, 1);
    double** x = at.x;
    double** v = at.v;
    double** f = at.f;
    double** omega = at.omega;
    double** torque = at.torque;
    const double* radius = at.radius;
    const int* type = at.type;
    const int nlocal = at.nlocal;
    const int newton_pair = at.newton_pair;
    const double dt = at.dt;
    const int inum = at.list->inum;
    const int* ilist = at.list->ilist;
    const int* numneigh = at.list->numneigh;
    int** firstneigh = at.list->firstneigh;
    int** firsttouch = at.touch;
    double** firstvalue = at.rows;

    for (int ii = 0; ii < inum; ++ii) {
      const int i = ilist[ii];
      const int itype = Uniform ? 1 : type[i];
      double* last = at.last ? at.last + 4 * static_cast<std::ptrdiff_t>(at.offset[i]) : nullptr;
      int* touch = firsttouch[i];
      double* rows = firstvalue[i];
      const int* jlist = firstneigh[i];
      const int jnum = numneigh[i];
      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        const Law& l = Uniform ? one : law(itype, type[j]);
        const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
        const double reach = radius[i] + radius[j] + l.range;
        // apart and out of range: a fresh row, no force (single() reads the untouched flag as that)
        if (!touch[jj] && dx * dx + dy * dy + dz * dz >= reach * reach) continue;
        double* row = rows + static_cast<std::ptrdiff_t>(kSize) * jj;
        History h = R::restore(l, row, touch[jj] == 0);
        const mc::ContactForces c = forces(l, dt, h, x, v, omega, radius, i, j);
        R::store(l, h, update, touch[jj] == 0, row);
        touch[jj] = h.normal.phase != Model::Phase::apart;
        if (last) last[4 * jj] = c.on_i.x, last[4 * jj + 1] = c.on_i.y, last[4 * jj + 2] = c.on_i.z, last[4 * jj + 3] = c.normal;
        f[i][0] += c.on_i.x, f[i][1] += c.on_i.y, f[i][2] += c.on_i.z;
        torque[i][0] += c.torque_i.x, torque[i][1] += c.torque_i.y, torque[i][2] += c.torque_i.z;
        if (newton_pair || j < nlocal) {
          f[j][0] -= c.on_i.x, f[j][1] -= c.on_i.y, f[j][2] -= c.on_i.z;
          torque[j][0] += c.torque_j.x, torque[j][1] += c.torque_j.y, torque[j][2] += c.torque_j.z;
        }
        if (at.tally) p.tally(i, j, nlocal, newton_pair, c.on_i.x, c.on_i.y, c.on_i.z, -dx, -dy, -dz);
      }
    }
  }

  [[nodiscard]] int history_size() const override { return kSize; }
  void transfer(const double* source, double* target) const override { R::transfer(source, target); }
  [[nodiscard]] double range(int i, int j) const override { return law(i, j).range; }
};

// The kernel for the laws of every type pair: their kinds of model decide its template
// arguments (as the bulk's make_system); all type pairs must share them.
std::unique_ptr<PairMesocontact::Kernel> make_kernel(int ntypes, const std::vector<std::vector<mc::ContactLaw>>& laws) {
  const mc::ContactLaw& first = laws[1][1];
  bool resisting = false, same = true;
  for (int i = 1; i <= ntypes; ++i)
    for (int j = 1; j <= ntypes; ++j) {
      resisting = resisting || mc::resists(laws[i][j]);
      same = same && mc::words(laws[i][j]) == mc::words(first);
      if (laws[i][j].normal.model(mc::Pair(1.0, 1.0)).index() != first.normal.model(mc::Pair(1.0, 1.0)).index() ||
          laws[i][j].tangential.model().index() != first.tangential.model().index())
        throw std::invalid_argument("pair mesocontact: types " + std::to_string(i) + " " + std::to_string(j) + " have a " +
                                    laws[i][j].normal.name() + " law with a " + laws[i][j].tangential.name() +
                                    " part, types 1 1 a " + first.normal.name() + " law with a " +
                                    first.tangential.name() +
                                    " part: every type pair must use the same normal law and tangential part (their "
                                    "values may differ)");
    }
  return mc::with_model_kinds(
      first, resisting, [&]<class M, class F, class R>() -> std::unique_ptr<PairMesocontact::Kernel> {
        std::vector<mesocontact::lammps::CompiledLaw<M, F, R>> compiled;
        for (int i = 0; i <= ntypes; ++i)
          for (int j = 0; j <= ntypes; ++j)  // row and column 0: unused (LAMMPS's types count from 1)
            compiled.push_back(mesocontact::lammps::CompiledLaw<M, F, R>::of(laws[std::max(i, 1)][std::max(j, 1)]));
        return std::make_unique<TypedKernel<M, F, R>>(ntypes, std::move(compiled), same);
      });
}

}  // namespace

PairMesocontact::PairMesocontact(LAMMPS* lmp) : Pair(lmp) {
  single_enable = 1;
  // compute pair/local's p1..p8: the force on i (3) [N], the signed normal force [N], the
  // tangential force on i (3) [N], the overlap [m]
  single_extra = 8;
  svector = new double[8];
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  nondefault_history_transfer = 1;  // transfer_history: xi -> -xi, the others as they are
  // a placeholder where FixNeighHistory will be, so that the fixes keep the input's order
  fix_dummy_ = dynamic_cast<FixDummy*>(modify->add_fix(std::string(kFixHistory) + "_DUMMY" +
                                                       std::to_string(instance_me) + " all DUMMY"));
}

PairMesocontact::~PairMesocontact() {
  if (copymode) return;
  delete[] svector;
  if (!fix_history_) modify->delete_fix(std::string(kFixHistory) + "_DUMMY" + std::to_string(instance_me));
  else modify->delete_fix(std::string(kFixHistory) + std::to_string(instance_me));
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    delete[] onerad_;
    delete[] maxrad_;
  }
}

void PairMesocontact::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  onerad_ = new double[n + 1];
  maxrad_ = new double[n + 1];
  words_.assign(static_cast<std::size_t>(n + 1),
                std::vector<std::vector<std::string>>(static_cast<std::size_t>(n + 1)));
}

void PairMesocontact::settings(int narg, char** arg) {
  if (narg != 0)
    error->all(FLERR, std::string("pair_style mesocontact takes no arguments (got '") + arg[0] +
                          "'): the law is given by pair_coeff");
}

void PairMesocontact::coeff(int narg, char** arg) {
  if (narg < 3) error->all(FLERR, "pair_coeff mesocontact: types and a law expected (pair_coeff * * luding k1 100 ...)");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  std::vector<std::string> w(arg + 2, arg + narg);
  try {
    (void)mc::parse_contact_law(w);  // refused here, with the rule, rather than at the run
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("pair_coeff mesocontact: ") + e.what());
  }
  int count = 0;
  for (int i = ilo; i <= ihi; ++i)
    for (int j = std::max(jlo, i); j <= jhi; ++j) {
      words_[i][j] = w;
      setflag[i][j] = 1;
      ++count;
    }
  if (count == 0) error->all(FLERR, "pair_coeff mesocontact: no type pair in " + std::string(arg[0]) + " " + arg[1]);
  kernel_.reset();
}

const std::vector<std::string>& PairMesocontact::law_words(int i, int j) const {
  if (i > j) std::swap(i, j);
  if (!words_[i][j].empty()) return words_[i][j];
  // not set: only where types i and j have the same law (laws are not mixed)
  if (!words_[i][i].empty() && words_[i][i] == words_[j][j]) return words_[i][i];
  error->all(FLERR, "pair mesocontact: no law for types " + std::to_string(i) + " " + std::to_string(j) +
                        " (pair_coeff " + std::to_string(i) + " " + std::to_string(j) +
                        " ...; laws of different types are not mixed)");
  return words_[i][j];
}

void PairMesocontact::build_kernel() {
  const int n = atom->ntypes;
  std::vector<std::vector<mc::ContactLaw>> laws(static_cast<std::size_t>(n + 1),
                                                std::vector<mc::ContactLaw>(static_cast<std::size_t>(n + 1)));
  try {
    for (int i = 1; i <= n; ++i)
      for (int j = 1; j <= n; ++j) laws[i][j] = mc::parse_contact_law(law_words(i, j));
    kernel_ = make_kernel(n, laws);
  } catch (const std::exception& e) {
    error->all(FLERR, e.what());
  }
  size_history_ = kernel_->history_size();
}


void PairMesocontact::init_style() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair mesocontact requires atom_style sphere (radius, rmass, omega, torque)");
  if (comm->ghost_velocity == 0) error->all(FLERR, "pair mesocontact requires comm_modify vel yes");
  build_kernel();
  if (comm->me == 0 && reported_pass_ != kernel_->pass()) {  // once, and again where it changes
    reported_pass_ = kernel_->pass();
    utils::logmesg(lmp, std::string("pair mesocontact: the ") +
                            (std::strcmp(kernel_->pass(), "scalar") == 0 ? "scalar kernel"
                                                                        : std::string("vector pair pass (") + kernel_->pass() + ")") +
                            " computes the forces\n");
  }
  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;
  dt_ = update->dt;
  // FixNeighHistory replaces the placeholder (its place in the fix list is the input's)
  if (fix_history_ == nullptr) {
    const std::string id = std::string(kFixHistory) + std::to_string(instance_me);
    fix_history_ = dynamic_cast<FixNeighHistory*>(
        modify->replace_fix(std::string(kFixHistory) + "_DUMMY" + std::to_string(instance_me),
                            id + " all NEIGH_HISTORY " + std::to_string(size_history_), 1));
    fix_history_->pair = this;
    fix_dummy_ = nullptr;
  } else {
    const int ifix = modify->find_fix(std::string(kFixHistory) + std::to_string(instance_me));
    if (ifix < 0) error->all(FLERR, "pair mesocontact: its FixNeighHistory is gone");
    fix_history_ = dynamic_cast<FixNeighHistory*>(modify->fix[ifix]);
  }
  keep_forces_ = false;
  for (int k = 0; k < modify->ncompute; ++k)
    keep_forces_ = keep_forces_ || std::strcmp(modify->compute[k]->style, "pair/local") == 0 ||
                   std::strcmp(modify->compute[k]->style, "group/group") == 0;
  // the largest radius of each type, for the cutoffs (init_one)
  const int n = atom->ntypes;
  for (int t = 1; t <= n; ++t) onerad_[t] = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) onerad_[atom->type[i]] = std::max(onerad_[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(&onerad_[1], &maxrad_[1], n, MPI_DOUBLE, MPI_MAX, world);
}

double PairMesocontact::init_one(int i, int j) {
  if (!kernel_) build_kernel();
  double ri = maxrad_[i], rj = maxrad_[j];
  if (ri == 0.0 || rj == 0.0) {  // a type without atoms yet: the largest radius of any type
    double r = 0.0;
    for (int t = 1; t <= atom->ntypes; ++t) r = std::max(r, maxrad_[t]);
    if (ri == 0.0) ri = r;
    if (rj == 0.0) rj = r;
  }
  return ri + rj + kernel_->range(i, j);
}

double PairMesocontact::atom2cut(int i) {
  double range = 0.0;
  if (kernel_)
    for (int t = 1; t <= atom->ntypes; ++t) range = std::max(range, kernel_->range(atom->type[i], t));
  return 2.0 * atom->radius[i] + range;
}

double PairMesocontact::radii2cut(double r1, double r2) {
  double range = 0.0;
  if (kernel_)
    for (int i = 1; i <= atom->ntypes; ++i)
      for (int j = 1; j <= atom->ntypes; ++j) range = std::max(range, kernel_->range(i, j));
  return r1 + r2 + range;
}

void PairMesocontact::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  if (keep_forces_) {  // where each local atom's list entries start in last_
    offset_.resize(static_cast<std::size_t>(atom->nmax));
    int entries = 0;
    for (int ii = 0; ii < list->inum; ++ii) offset_[list->ilist[ii]] = entries, entries += list->numneigh[list->ilist[ii]];
    last_.resize(4 * static_cast<std::size_t>(entries));
  }
  // at a run's set-up LAMMPS re-evaluates the forces of the stored state: the springs stay
  kernel_->compute(*this, view(), update->setupflag == 0);
}

PairMesocontact::View PairMesocontact::view() {
  return {atom->x,      atom->v,   atom->f,     atom->omega, atom->torque, atom->radius,
          atom->type,   atom->nlocal, force->newton_pair, dt_, list, fix_history_->firstflag,
          fix_history_->firstvalue, evflag != 0, keep_forces_ ? last_.data() : nullptr, offset_.data()};
}

void PairMesocontact::reset_dt() { dt_ = update->dt; }

void PairMesocontact::transfer_history(double* source, double* target) { kernel_->transfer(source, target); }

double PairMesocontact::single(int i, int j, int, int, double, double, double, double& fforce) {
  // this step's force of the pair (compute() kept it): the force on i, the normal force; zero
  // where i does not have j in its list or they are apart (compute() left the pair's flag unset:
  // an apart contact exerts no force, and compute() wrote no force for it)
  if (!keep_forces_)
    error->one(FLERR, "pair mesocontact: single() gives the forces a step's compute() kept, and they are kept only "
                      "where a compute pair/local or group/group exists when the run starts");
  double f[4] = {0.0, 0.0, 0.0, 0.0};
  if (i < static_cast<int>(offset_.size()) && list != nullptr && fix_history_ != nullptr) {
    const int* jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; ++jj)
      if ((jlist[jj] & NEIGHMASK) == j) {
        const std::size_t k = 4 * (static_cast<std::size_t>(offset_[i]) + static_cast<std::size_t>(jj));
        if (fix_history_->firstflag[i][jj] != 0 && k + 3 < last_.size()) std::copy(&last_[k], &last_[k] + 4, f);
        break;
      }
  }
  const double dx = atom->x[j][0] - atom->x[i][0], dy = atom->x[j][1] - atom->x[i][1], dz = atom->x[j][2] - atom->x[i][2];
  const double r2 = dx * dx + dy * dy + dz * dz, r = std::sqrt(r2);
  const mc::Vec3 n{dx / r, dy / r, dz / r};  // from i to j
  const mc::Vec3 on_i{f[0], f[1], f[2]};
  const mc::Vec3 ft = on_i + f[3] * n;  // the tangential force on i (on_i = ft - fn n)
  svector[0] = on_i.x, svector[1] = on_i.y, svector[2] = on_i.z, svector[3] = f[3];
  svector[4] = ft.x, svector[5] = ft.y, svector[6] = ft.z;
  svector[7] = atom->radius[i] + atom->radius[j] - r;  // the overlap d [m]
  // fforce: the force on i along x_i - x_j per distance, as LAMMPS's pair/local reads it
  fforce = -(on_i.x * dx + on_i.y * dy + on_i.z * dz) / r2;
  return 0.0;
}

void PairMesocontact::write_restart(FILE* fp) {
  // each type pair's law as its words: every field, so that the law is rebuilt exactly
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      std::vector<std::string> w;
      try {
        w = mc::words(mc::parse_contact_law(words_[i][j]));
      } catch (const std::exception& e) {
        error->one(FLERR, e.what());
      }
      const int nw = static_cast<int>(w.size());
      fwrite(&nw, sizeof(int), 1, fp);
      for (const std::string& s : w) {
        const int len = static_cast<int>(s.size());
        fwrite(&len, sizeof(int), 1, fp);
        fwrite(s.data(), 1, s.size(), fp);
      }
    }
}

void PairMesocontact::read_restart(FILE* fp) {
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      int nw = 0;
      if (me == 0) utils::sfread(FLERR, &nw, sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&nw, 1, MPI_INT, 0, world);
      std::vector<std::string> w(static_cast<std::size_t>(nw));
      for (std::string& s : w) {
        int len = 0;
        if (me == 0) utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, error);
        MPI_Bcast(&len, 1, MPI_INT, 0, world);
        s.resize(static_cast<std::size_t>(len));
        if (me == 0 && len > 0) utils::sfread(FLERR, s.data(), 1, static_cast<std::size_t>(len), fp, nullptr, error);
        MPI_Bcast(s.data(), len, MPI_CHAR, 0, world);
      }
      words_[i][j] = w;
    }
}

double PairMesocontact::memory_usage() {
  return Pair::memory_usage() + static_cast<double>(last_.capacity() * sizeof(double) + offset_.capacity() * sizeof(int));
}
