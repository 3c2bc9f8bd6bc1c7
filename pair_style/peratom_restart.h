/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Per-atom restart records in LAMMPS's layout: each fix's record in
   atom->extra starts with its own length (itself included).
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_PERATOM_RESTART_H
#define LMP_GRANACOUSTICS_PERATOM_RESTART_H

#include "atom.h"

namespace LAMMPS_NS {

// the values of the nth fix's record of atom i, after its length
inline double *peratom_restart_values(Atom *atom, int i, int nth)
{
  double *record = atom->extra[i];
  int m = 0;
  for (int n = 0; n < nth; n++) m += static_cast<int>(record[m]);
  return &record[m + 1];
}

}    // namespace LAMMPS_NS

#endif
