/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The part of a fix that keeps COLUMNS numbers per atom: they move with
   their atom between ranks, are written to restart files and read back by
   a fix of the same ID, and are the fix's per-atom array. A new atom starts
   with zeros.
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_FIX_PERATOM_COLUMNS_H
#define LMP_GRANACOUSTICS_FIX_PERATOM_COLUMNS_H

#include "atom.h"
#include "fix.h"
#include "memory.h"
#include "peratom_restart.h"

namespace LAMMPS_NS {

template <int COLUMNS> class FixPerAtomColumns : public Fix {
 public:
  FixPerAtomColumns(class LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
  {
    peratom_flag = 1;
    size_peratom_cols = COLUMNS;
    peratom_freq = 1;
    restart_peratom = 1;
    maxexchange = COLUMNS;
    create_attribute = 1;
  }

  ~FixPerAtomColumns() override
  {
    if (copymode) return;
    if (registered) {
      atom->delete_callback(id, Atom::GROW);
      atom->delete_callback(id, Atom::RESTART);
    }
    memory->destroy(columns);
  }

  void grow_arrays(int nmax) override
  {
    memory->grow(columns, nmax, COLUMNS, "fix:columns");
    array_atom = columns;
  }

  void copy_arrays(int i, int j, int /*delflag*/) override
  {
    for (int k = 0; k < COLUMNS; k++) columns[j][k] = columns[i][k];
  }

  void set_arrays(int i) override
  {
    for (int k = 0; k < COLUMNS; k++) columns[i][k] = 0.0;
  }

  int pack_exchange(int i, double *buf) override
  {
    for (int k = 0; k < COLUMNS; k++) buf[k] = columns[i][k];
    return COLUMNS;
  }

  int unpack_exchange(int nlocal, double *buf) override
  {
    for (int k = 0; k < COLUMNS; k++) columns[nlocal][k] = buf[k];
    return COLUMNS;
  }

  int pack_restart(int i, double *buf) override { return pack_restart_record(this, i, buf); }

  void unpack_restart(int nlocal, int nth) override
  {
    unpack_exchange(nlocal, peratom_restart_values(atom, nlocal, nth));
  }

  int size_restart(int /*i*/) override { return COLUMNS + 1; }
  int maxsize_restart() override { return COLUMNS + 1; }
  double memory_usage() override { return static_cast<double>(atom->nmax) * COLUMNS * sizeof(double); }

 protected:
  double **columns = nullptr;

  // at the end of a style's constructor, once its arguments are accepted (a command refused
  // before has registered nothing with the atoms)
  void keep_columns()
  {
    FixPerAtomColumns::grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
    registered = true;
    for (int i = 0; i < atom->nlocal; i++) FixPerAtomColumns::set_arrays(i);
  }

 private:
  bool registered = false;
};

}    // namespace LAMMPS_NS

#endif
