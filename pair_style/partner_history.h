/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Per-atom contact histories keyed by the partner's atom ID, as the fixes
   that own them keep them: for each atom its partners, VALUES numbers per
   partner (a spring, a rolling displacement) and the ID of the atom the
   list was made for. One atom's record (exchange between ranks, restart
   files) holds only the partners with a nonzero value: an open or new
   contact has none. The owner ID catches a command that renumbers atoms
   between runs (delete_atoms with its default `compress yes`) at the next
   set-up, instead of handing springs to the wrong contacts.
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_PARTNER_HISTORY_H
#define LMP_GRANACOUSTICS_PARTNER_HISTORY_H

#include "error.h"
#include "lammps.h"
#include "memory.h"

#include <mpi.h>
#include <string>

namespace LAMMPS_NS {

template <int VALUES, int CAPACITY> class PartnerHistory {
 public:
  static constexpr int MAXRECORD = 1 + (1 + VALUES) * CAPACITY;    // count, then (ID, values) per partner

  int *npartner = nullptr;
  tagint **partner = nullptr;
  double **values = nullptr;    // VALUES per partner
  tagint *owner = nullptr;      // the ID of the atom its partners were listed for

  void grow(Memory *memory, int nmax, const std::string &style)
  {
    memory->grow(npartner, nmax, (style + ":npartner").c_str());
    memory->grow(partner, nmax, CAPACITY, (style + ":partner").c_str());
    memory->grow(values, nmax, VALUES * CAPACITY, (style + ":values").c_str());
    memory->grow(owner, nmax, (style + ":owner").c_str());
  }

  void destroy(Memory *memory)
  {
    memory->destroy(npartner);
    memory->destroy(partner);
    memory->destroy(values);
    memory->destroy(owner);
  }

  // atom i without partners (a new atom, or every atom when the fix is made)
  void clear(int i, tagint id)
  {
    npartner[i] = 0;
    owner[i] = id;
  }

  // atom i's partners from now on: n partner IDs and VALUES numbers for each
  void assign(int i, tagint id, int n, const tagint *partners, const double *partner_values)
  {
    npartner[i] = n;
    owner[i] = id;
    for (int p = 0; p < n; p++) {
      partner[i][p] = partners[p];
      for (int c = 0; c < VALUES; c++) values[i][VALUES * p + c] = partner_values[VALUES * p + c];
    }
  }

  void copy(int i, int j) { assign(j, owner[i], npartner[i], partner[i], values[i]); }

  // the values of atom i's contact with the atom of ID `id`, or nullptr
  const double *find(int i, tagint id) const
  {
    for (int p = 0; p < npartner[i]; p++)
      if (partner[i][p] == id) return &values[i][VALUES * p];
    return nullptr;
  }

  // the length of pack(i)
  int record_size(int i) const { return 1 + (1 + VALUES) * nonzero(i); }

  int pack(int i, double *buf) const
  {
    int m = 1;
    for (int p = 0; p < npartner[i]; p++) {
      if (!any(&values[i][VALUES * p])) continue;
      buf[m++] = ubuf(partner[i][p]).d;
      for (int c = 0; c < VALUES; c++) buf[m++] = values[i][VALUES * p + c];
    }
    buf[0] = (m - 1) / (1 + VALUES);
    return m;
  }

  // atom i's record, arriving for the atom of ID `id` (IDs do not change on the way)
  int unpack(int i, const double *buf, tagint id)
  {
    int m = 0;
    npartner[i] = static_cast<int>(buf[m++]);
    owner[i] = id;
    for (int p = 0; p < npartner[i]; p++) {
      partner[i][p] = static_cast<tagint>(ubuf(buf[m++]).i);
      for (int c = 0; c < VALUES; c++) values[i][VALUES * p + c] = buf[m++];
    }
    return m;
  }

  // error on all ranks if any atom with partners has another ID than its list was made for
  void check_owners(LAMMPS *lmp, int nlocal, const tagint *tag, const char *style) const
  {
    int renumbered = 0;
    for (int i = 0; i < nlocal; i++)
      if (npartner[i] > 0 && owner[i] != tag[i]) renumbered = 1;
    int any_rank = 0;
    // a collective decision: every rank stops, or none
    MPI_Allreduce(&renumbered, &any_rank, 1, MPI_INT, MPI_MAX, lmp->world);
    if (any_rank)
      lmp->error->all(FLERR,
                      "{}: atom IDs changed since its contact histories were stored (delete_atoms renumbers "
                      "atoms unless given compress no)",
                      style);
  }

  static double bytes_per_atom()
  {
    return sizeof(int) + sizeof(tagint) + CAPACITY * (sizeof(tagint) + VALUES * sizeof(double));
  }

 private:
  static bool any(const double *v)
  {
    for (int c = 0; c < VALUES; c++)
      if (v[c] != 0.0) return true;
    return false;
  }

  int nonzero(int i) const
  {
    int n = 0;
    for (int p = 0; p < npartner[i]; p++)
      if (any(&values[i][VALUES * p])) n++;
    return n;
  }
};

}    // namespace LAMMPS_NS

#endif
