/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   A fix that evaluates variables during a run schedules the computes they
   use for its next evaluation. Only the computes the variables invoked:
   Modify::addstep_compute schedules every compute that stores its steps,
   the pair virial and energy among them, and a pair tallies those at every
   step a compute is due (a wall pressure evaluated at every step then costs
   the virial at every step).
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_COMPUTE_SCHEDULE_H
#define LMP_GRANACOUSTICS_COMPUTE_SCHEDULE_H

#include "compute.h"
#include "modify.h"

namespace LAMMPS_NS {

// after Modify::clearstep_compute() and the evaluations: the invoked computes are due at `step`
inline void schedule_invoked_computes(Modify *modify, bigint step)
{
  for (Compute *compute : modify->get_compute_list())
    if (compute->timeflag && compute->invoked_flag) compute->addstep(step);
}

}    // namespace LAMMPS_NS

#endif
