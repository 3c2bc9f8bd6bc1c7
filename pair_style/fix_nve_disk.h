/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_NVE_DISK_H
#define LMP_FIX_NVE_DISK_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

// fix ID group nve/disk [reneighbor yes|no] [merge_kicks yes|no]
// Velocity Verlet for disks in the plane: x, y, vx, vy and omega_z, with a disk's moment of
// inertia m r^2 / 2; the same arithmetic as nve/sphere disc, whose trajectory with enforce2d
// it gives bitwise, without the components a 2D packing never has (no enforce2d needed).
// Its scalar is the group's kinetic energy, translation and rotation with that inertia; its
// vector the two apart and the steps whose kicks were merged since the last set-up. With
// `reneighbor yes` (also a fix_modify keyword) it has the neighbour lists built once the
// fastest atoms' steps since the last build add up to half the skin, so that LAMMPS's own
// check (neigh_modify every N check yes) can run rarely. With `merge_kicks yes` (also a
// fix_modify keyword; group all) a step's second half-kick and the next step's first
// half-kick and drift are one pass over the atoms wherever nothing reads positions or
// velocities between them: the same operations, the same trajectory bitwise.
class FixNVEDisk : public Fix {
 public:
  FixNVEDisk(class LAMMPS *, int, char **);
  ~FixNVEDisk() override;
  int setmask() override;
  void init() override;
  void reset_dt() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  int modify_param(int, char **) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  double dtv, dtf;
  bool reneighbor;
  bool merge_kicks;
  // the next step's first half-kick and drift were done with this step's second half-kick,
  // whose drift's largest vx^2 + vy^2 the next step's bound takes
  bool kicked_ahead;
  double ahead_fastest_squared;
  bigint merged_steps;    // since the last set-up: the third value of the vector
  // the intervals of the fixes that act at the end of steps (they may read x and v)
  std::vector<int> end_of_step_intervals;
  // set to yes since the last set-up: LAMMPS lists the fixes that ask for builds only then
  bool awaiting_setup;
  // an upper bound of how far any atom has moved since the neighbour lists were built
  double moved;
  // per local atom: dtf / m and the same for the spin, (dtf / inertia) / (r^2 m), as
  // nve/sphere computes them at every step; made again when atoms are reordered
  std::vector<double> kicks;
  int parse_keyword(int narg, char **arg, const char *command);
  bool nothing_reads_before_next_step() const;
  void set_steps();
  void make_kicks();
  // a pass over the atoms: the second half-kick of a step, the first with the drift, or both
  enum class Pass { SECOND_HALF, FIRST_HALF_AND_DRIFT, BOTH_HALVES_AND_DRIFT };
  template <Pass PASS> double kick();
  void bound_displacement(double fastest_squared);
  template <bool TRANSLATION, bool ROTATION> double kinetic_energy() const;
};

}    // namespace LAMMPS_NS

#endif
