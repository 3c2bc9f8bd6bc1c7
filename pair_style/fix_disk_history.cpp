/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The contact springs of pair gran/hooke/disk, and the rolling displacements
   of its rolling resistance, kept per disk. After each
   neighbour list build the pair style lays each disk's store out in the
   order of its half list (own entries first, then the contacts in which it
   is the second disk) and copies them into its own list-ordered array, on
   which the force loop works. Whatever reads or moves a disk's springs here
   (copy_arrays, pack_exchange, restart records) first has the pair style
   store them back (a no-op when they are current).
------------------------------------------------------------------------- */

#include "fix_disk_history.h"

#include "atom.h"
#include "error.h"
#include "pair_gran_hooke_disk.h"
#include "peratom_restart.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixDiskHistory::FixDiskHistory(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), pair(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal fix DISK_HISTORY command: it takes no arguments");

  restart_peratom = 1;
  create_attribute = 1;
  stores_ids = 1;    // partners by ID: reset_atoms id would scramble them
  maxexchange = springs.MAXRECORD + rolls.MAXRECORD;
  FixDiskHistory::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) {
    springs.clear(i, atom->tag[i]);
    rolls.clear(i, atom->tag[i]);
  }
}

/* ---------------------------------------------------------------------- */

FixDiskHistory::~FixDiskHistory()
{
  if (copymode) return;
  if (pair) pair->forget_history();
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  springs.destroy(memory);
  rolls.destroy(memory);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::setmask()
{
  return POST_NEIGHBOR | MIN_POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::setup_post_neighbor()
{
  springs.check_owners(lmp, atom->nlocal, atom->tag, "Pair gran/hooke/disk");
  rolls.check_owners(lmp, atom->nlocal, atom->tag, "Pair gran/hooke/disk");
  post_neighbor();
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::post_neighbor()
{
  if (pair == nullptr) error->all(FLERR, "Fix DISK_HISTORY is used by pair gran/hooke/disk only");
  pair->map_history();
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::min_post_neighbor()
{
  post_neighbor();
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::grow_arrays(int nmax)
{
  springs.grow(memory, nmax, "disk/history");
  rolls.grow(memory, nmax, "disk/history:rolls");
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  current();
  springs.copy(i, j);
  rolls.copy(i, j);
}

/* ----------------------------------------------------------------------
   an atom created during a run has no contacts yet
------------------------------------------------------------------------- */

void FixDiskHistory::set_arrays(int i)
{
  springs.clear(i, 0);
  rolls.clear(i, 0);
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::current()
{
  if (pair) pair->store_history();
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::pack_exchange(int i, double *buf)
{
  current();
  const int m = springs.pack(i, buf);
  return m + rolls.pack(i, &buf[m]);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::unpack_exchange(int nlocal, double *buf)
{
  const int m = springs.unpack(nlocal, buf, atom->tag[nlocal]);
  return m + rolls.unpack(nlocal, &buf[m], atom->tag[nlocal]);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::pack_restart(int i, double *buf)
{
  return pack_restart_record(this, i, buf);
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::unpack_restart(int nlocal, int nth)
{
  const double *values = peratom_restart_values(atom, nlocal, nth);
  const int m = springs.unpack(nlocal, values, atom->tag[nlocal]);
  // files written before the rolling displacements were kept here end after the springs
  const int length = static_cast<int>(values[-1]) - 1;
  if (m < length)
    rolls.unpack(nlocal, &values[m], atom->tag[nlocal]);
  else
    rolls.clear(nlocal, atom->tag[nlocal]);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::size_restart(int i)
{
  current();
  return 1 + springs.record_size(i) + rolls.record_size(i);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::maxsize_restart()
{
  return 1 + springs.MAXRECORD + rolls.MAXRECORD;
}

/* ---------------------------------------------------------------------- */

double FixDiskHistory::memory_usage()
{
  return atom->nmax * (springs.bytes_per_atom() + rolls.bytes_per_atom());
}
