/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Per-atom contact histories keyed by the partner's atom ID. Each atom's
   list also notes the ID of the atom it was made for, so that a command
   that renumbers atoms between runs (delete_atoms with its default
   `compress yes`) is caught at the next set-up instead of handing springs
   to the wrong contacts.
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_PARTNER_IDS_H
#define LMP_GRANACOUSTICS_PARTNER_IDS_H

#include "error.h"
#include "lammps.h"

#include <mpi.h>

namespace LAMMPS_NS {

// error on all ranks if any atom with partners has another ID than its list was made for
inline void check_partner_owners(LAMMPS *lmp, int nlocal, const tagint *tag, const int *npartner,
                                 const tagint *owner, const char *style)
{
  int renumbered = 0;
  for (int i = 0; i < nlocal; i++)
    if (npartner[i] > 0 && owner[i] != tag[i]) renumbered = 1;
  int any = 0;
  // a collective decision: every rank stops, or none
  MPI_Allreduce(&renumbered, &any, 1, MPI_INT, MPI_MAX, lmp->world);
  if (any)
    lmp->error->all(FLERR, "{}: atom IDs changed since its contact histories were stored (delete_atoms renumbers "
                    "atoms unless given compress no)", style);
}

}    // namespace LAMMPS_NS

#endif
