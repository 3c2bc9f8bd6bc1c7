/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   A set-up (every `run` with `pre yes`, every run after read_restart)
   recomputes all forces from the current positions and full-step
   velocities, where the step that produced them used half-step velocities:
   every dashpot gives another force, and the run goes on from a different
   first half kick than an uninterrupted one. This fix carries the last
   step's forces and torques across the set-up (see the header).
------------------------------------------------------------------------- */

#include "fix_carry_forces.h"

#include "atom.h"
#include "error.h"
#include "memory.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixCarryForces::FixCarryForces(LAMMPS *lmp, int narg, char **arg) : FixPerAtomColumns<CARRY_COLUMNS>(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "Fix carry/forces takes no arguments, got {}", narg - 3);
  if (!atom->torque_flag) error->all(FLERR, "Fix carry/forces requires atoms with torques (atom style sphere)");
  keep_columns();
}

/* ----------------------------------------------------------------------
   setup() and post_run() are called for every fix, whatever its mask
------------------------------------------------------------------------- */

int FixCarryForces::setmask()
{
  return 0;
}

/* ----------------------------------------------------------------------
   after the set-up's forces and the setup() of every fix defined before
   this one: the forces of the last step replace them
------------------------------------------------------------------------- */

void FixCarryForces::setup(int /*vflag*/)
{
  double **f = atom->f;
  double **torque = atom->torque;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit) || columns[i][CARRIED] == 0.0) continue;
    for (int d = 0; d < 3; d++) {
      f[i][d] = columns[i][d];
      torque[i][d] = columns[i][3 + d];
    }
  }
}

/* ----------------------------------------------------------------------
   every run ends with a whole step (or a set-up): its forces are those
   the next step's first half kick needs. Atoms migrate between runs
   (balance, read_restart) without their forces, so they are kept here.
------------------------------------------------------------------------- */

void FixCarryForces::post_run()
{
  double **f = atom->f;
  double **torque = atom->torque;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; d++) {
      columns[i][d] = f[i][d];
      columns[i][3 + d] = torque[i][d];
    }
    columns[i][CARRIED] = 1.0;
  }
}

/* ---------------------------------------------------------------------- */

int FixCarryForces::modify_param(int /*narg*/, char **arg)
{
  if (strcmp(arg[0], "drop") != 0) return 0;
  for (int i = 0; i < atom->nlocal; i++) columns[i][CARRIED] = 0.0;
  return 1;
}

/* ----------------------------------------------------------------------
   whether the next set-up gives any atom its carried force back; collective
------------------------------------------------------------------------- */

bool FixCarryForces::carries()
{
  const int *mask = atom->mask;
  int local = 0;
  for (int i = 0; i < atom->nlocal && !local; i++) local = (mask[i] & groupbit) && columns[i][CARRIED] != 0.0;
  // every rank takes the answer of all: a rank with no atoms knows nothing by itself
  int any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, world);
  return any != 0;
}
