// LAMMPS fix `wall/mesocontact`: walls whose contacts are mesocontact's contact models, the
// bulk engine's walls (bulk/src/walls.hpp: the same geometry, the same one-contact kernel).
//
//   fix ID group wall/mesocontact ring Ri Ro Rs Omega law <contact law words>
//   fix ID group wall/mesocontact plane px py pz nx ny nz [velocity vx vy vz] law <contact law words>
//
// ring: the split-bottom cell's smooth walls behind the glued particles (thesis ch. 2): the
// floor z = 0, turning at Omega [rad/s] about the z axis beyond the split radius Rs, the inner
// cylinder r = Ri at rest and the outer cylinder r = Ro turning at Omega (radii in m). plane: a
// plane through p with unit normal n towards the particles, fixed or moving at the given
// velocity [m/s]. The words after `law` are a contact law as pair_style mesocontact takes them
// (contact/contact_law_words.hpp). A wall is a body of infinite radius and mass: its contacts
// take the normal law for r12 = 2 a (bulk/README.md, "Walls").
//
// History: one row per atom and wall (the pair style's layout, contact_rows.hpp) that follows
// the atom across ranks and into restart files; a run's set-up evaluates forces without
// advancing it. Output: a global vector of 4 per wall, the force of the particles on the wall
// (x, y, z) [N] and its torque about the z axis [N m], summed over ranks (f_ID[1], ...); and a
// per-atom array of 8 per wall and one more column, each atom's wall contacts as the bulk
// engine lists them (ContactRecord): the wall's force on the atom (x, y, z) [N], the branch
// vector from the atom's centre to the wall surface, (a - d) n [m], the overlap d [m] and the
// signed normal force (repulsive > 0) [N], zeros where the atom does not touch that wall; the
// last column counts the walls it touches (a dump's `thresh` on it keeps the touching atoms).
#ifndef MESOCONTACT_FIX_WALL_MESOCONTACT_H
#define MESOCONTACT_FIX_WALL_MESOCONTACT_H

#include <memory>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixWallMesocontact : public Fix {
 public:
  FixWallMesocontact(class LAMMPS*, int, char**);
  ~FixWallMesocontact() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void reset_dt() override;
  double compute_vector(int) override;
  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;
  int pack_restart(int, double*) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  struct Kernel;  // the law compiled for its kinds of model, the walls (fix_wall_mesocontact.cpp)
  // what a kernel reads and writes
  struct View {
    double **x, **v, **f, **omega, **torque;
    const double* radius;
    const int* mask;
    int groupbit, nlocal;
    double dt;
    double** rows;
    bool update;
    double* load;  // 4 per wall, this rank's
    double** out;  // the per-atom array: 8 per wall, then the count
  };

 protected:
  std::unique_ptr<Kernel> kernel_;
  int row_size_ = 0;           // per atom: (1 + the history row) per wall
  double** rows_ = nullptr;    // [atom][wall * (1 + size) + k]; k = 0: whether the row holds a contact
  int out_size_ = 0;           // per atom: 8 per wall + 1 (the per-atom array)
  double** out_ = nullptr;     // [atom][8 w + k], [atom][8 W]: the per-atom array
  int out_rows_ = 0;           // its rows set to zero so far (grow_arrays)
  double dt_ = 0.0;
  bigint time_origin_ = 0;     // the step the moving planes start from
  std::vector<double> load_, load_all_;
  bool load_summed_ = false;

  void run(bool update);
};

}  // namespace LAMMPS_NS

#endif
