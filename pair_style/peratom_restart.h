/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Per-atom restart records in LAMMPS's layout: each fix's record in
   atom->extra starts with its own length (itself included).
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_PERATOM_RESTART_H
#define LMP_GRANACOUSTICS_PERATOM_RESTART_H

#include "atom.h"
#include "fix.h"

namespace LAMMPS_NS {

// a fix's restart record of atom i: its length, then the fix's exchange record
inline int pack_restart_record(Fix *fix, int i, double *buf)
{
  const int n = fix->pack_exchange(i, &buf[1]);
  buf[0] = n + 1;
  return n + 1;
}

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
