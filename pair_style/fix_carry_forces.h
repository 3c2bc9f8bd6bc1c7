/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_CARRY_FORCES_H
#define LMP_FIX_CARRY_FORCES_H

#include "fix_peratom_columns.h"

namespace LAMMPS_NS {

// fix ID group carry/forces
// Keeps each atom's force and torque of the last step of a run (and writes them to
// restart files), and puts them back at the end of the next set-up, after every
// fix before it: the first half kick of the next run is the one a run that went on
// would give, not one with forces recomputed from full-step velocities. Atoms with
// no last step (new, or read from a file without it) keep the set-up's forces.
// Per-atom array of 7 columns: fx fy fz tx ty tz, and 1 where they are carried.
// fix_modify ID drop: the next set-up keeps the forces it computes (after a change the last
// step did not see: velocities scaled, another friction); the runs after it carry again.
// the per-atom columns: fx fy fz tx ty tz, then CARRIED (1 where they are carried)
constexpr int CARRY_COLUMNS = 7, CARRIED = 6;

class FixCarryForces : public FixPerAtomColumns<CARRY_COLUMNS> {
 public:
  FixCarryForces(class LAMMPS *, int, char **);
  int setmask() override;
  void setup(int) override;
  void post_run() override;
  int modify_param(int, char **) override;
  bool carries();
};

}    // namespace LAMMPS_NS

#endif
