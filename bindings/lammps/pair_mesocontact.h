// LAMMPS pair style `mesocontact`: the forces of mesocontact's contact models (contact/), the
// same one-contact kernel the bulk engine steps (contact/contact_forces.hpp), inside LAMMPS.
//
//   pair_style mesocontact
//   pair_coeff * * luding k1 100 kp 500 kc 50 phi_f 0.05 gamma 0.002 &
//                  tangential coulomb kt 28.6 gamma_t 5e-4 mu 0.5
//
// The words after the types are a contact law (contact/contact_law_words.hpp): a normal law of
// the registry with its fields, then optionally `tangential`, `rolling` and `twisting` parts.
// Every type pair must have its law (pair_coeff i j, or i i and j j with the same law: laws are
// not mixed), and every type pair the same kinds of model (one normal law and one tangential
// part; rolling and twisting where any pair has them), so that one kernel runs the whole list.
// Each pair takes the normal law for its reduced radius r12 = 2 a_i a_j/(a_i + a_j), as the bulk
// engine does. Units: SI (`units si`).
//
// History (FixNeighHistory, one row per contact): the normal law's state (its history_fields),
// the tangential spring xi [m] (3), and where rolling or twisting acts the rolling spring
// xi_r [m] (3) and the twist s [m] (1). Seen from the other body (LAMMPS's history transfer at
// a neighbour rebuild with newton on): xi turns into -xi, the others stay (contact/tangential.hpp,
// contact/rolling_torsion.hpp: TangentVectorHistory, RollingHistory, TorsionHistory). A row is
// kept while its contact is not apart (the normal law's phase: in contact, or in the attractive
// range of non-contact adhesion); the neighbour cutoff adds that range to the radii.
//
// Requires `atom_style sphere`, `comm_modify vel yes` and `newton on` or `off` (either).
// Restart files hold each type pair's law as its words (every field: a restart rebuilds it
// exactly) and the history in FixNeighHistory's rows.
#ifdef PAIR_CLASS
// not built into LAMMPS's own style list: registered at run time (register.cpp)
#else
#ifndef MESOCONTACT_PAIR_MESOCONTACT_H
#define MESOCONTACT_PAIR_MESOCONTACT_H

#include <memory>
#include <string>
#include <vector>

#include "pair.h"

namespace LAMMPS_NS {

class PairMesocontact : public Pair {
 public:
  explicit PairMesocontact(class LAMMPS*);
  ~PairMesocontact() override;
  void compute(int, int) override;
  void settings(int, char**) override;
  void coeff(int, char**) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE*) override;
  void read_restart(FILE*) override;
  void reset_dt() override;
  void transfer_history(double*, double*) override;
  double single(int, int, int, int, double, double, double, double&) override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;
  double memory_usage() override;

  struct Kernel;  // the laws of all type pairs, compiled for their kinds of model (pair_mesocontact.cpp)
  // What a kernel reads and writes: the atoms, the list and its history rows, this step's dt.
  struct View {
    double **x, **v, **f, **omega, **torque;
    const double* radius;
    const int* type;
    int nlocal, newton_pair;
    double dt;
    const class NeighList* list;
    int** touch;
    double** rows;
    bool tally;  // the virial is wanted this step
    double* last;       // per list entry: this step's force on i (3) [N] and normal force [N] (single); null: not kept
    const int* offset;  // i's first list entry in `last`
  };
  // the virial of one contact (Pair::ev_tally_xyz): f on i, del = x_i - x_j
  void tally(int i, int j, int nlocal, int newton_pair, double fx, double fy, double fz, double dx, double dy,
             double dz) {
    ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fx, fy, fz, dx, dy, dz);
  }

 protected:
  std::vector<std::vector<std::vector<std::string>>> words_;  // each type pair's law as words, [i][j] (empty: not set)
  std::unique_ptr<Kernel> kernel_;
  double dt_ = 0.0;
  int size_history_ = 0;
  double *onerad_ = nullptr, *maxrad_ = nullptr;  // largest radius of each type, this rank and all
  // this step's forces per list entry, for single() (compute pair/local, the contact dump): the
  // force of the step as compute() found it, with the half-step velocities of velocity Verlet
  std::vector<double> last_;
  std::vector<int> offset_;
  // whether compute() keeps them: where a compute that calls single() (pair/local, group/group)
  // exists when the run starts (init_style); elsewhere a step writes no per-entry forces
  bool keep_forces_ = false;
  std::string reported_pass_;  // the pass the log last named (init_style runs at every run)
  class FixDummy* fix_dummy_ = nullptr;
  class FixNeighHistory* fix_history_ = nullptr;

  void allocate();
  void build_kernel();
  [[nodiscard]] View view();
  [[nodiscard]] const std::vector<std::string>& law_words(int, int) const;
};

}  // namespace LAMMPS_NS

#endif
#endif
