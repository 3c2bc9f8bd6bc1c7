/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The contact springs of pair gran/hooke/disk, kept per disk. After each
   neighbour list build the pair style lays each disk's store out in the
   order of its half list (own entries first, then the contacts in which it
   is the second disk) and copies them into its own list-ordered array, on
   which the force loop works. Whatever reads or moves a disk's springs here
   (copy_arrays, pack_exchange, restart records) first has the pair style
   store them back (a no-op when they are current). Exchange and restart
   records hold only the springs that are not zero: a contact that is open,
   or new, has none.
------------------------------------------------------------------------- */

#include "fix_disk_history.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "pair_gran_hooke_disk.h"
#include "partner_ids.h"
#include "peratom_restart.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixDiskHistory::FixDiskHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pair(nullptr), npartner(nullptr), partner(nullptr), spring(nullptr), owner(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal fix DISK_HISTORY command: it takes no arguments");

  restart_peratom = 1;
  create_attribute = 1;
  stores_ids = 1;    // partners by ID: reset_atoms id would scramble them
  maxexchange = 1 + 3 * CAPACITY;
  FixDiskHistory::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) {
    npartner[i] = 0;
    owner[i] = atom->tag[i];
  }
}

/* ---------------------------------------------------------------------- */

FixDiskHistory::~FixDiskHistory()
{
  if (copymode) return;
  if (pair) pair->forget_history();
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(spring);
  memory->destroy(owner);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::setmask()
{
  return POST_NEIGHBOR | MIN_POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::setup_post_neighbor()
{
  check_partner_owners(lmp, atom->nlocal, atom->tag, npartner, owner, "Pair gran/hooke/disk");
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
  memory->grow(npartner, nmax, "disk/history:npartner");
  memory->grow(partner, nmax, CAPACITY, "disk/history:partner");
  memory->grow(spring, nmax, 2 * CAPACITY, "disk/history:spring");
  memory->grow(owner, nmax, "disk/history:owner");
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  current();
  npartner[j] = npartner[i];
  owner[j] = owner[i];
  for (int p = 0; p < npartner[i]; p++) {
    partner[j][p] = partner[i][p];
    spring[j][2 * p] = spring[i][2 * p];
    spring[j][2 * p + 1] = spring[i][2 * p + 1];
  }
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::set_arrays(int i)
{
  npartner[i] = 0;
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::current()
{
  if (pair) pair->store_history();
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::nonzero(int i) const
{
  int n = 0;
  for (int p = 0; p < npartner[i]; p++)
    if (spring[i][2 * p] != 0.0 || spring[i][2 * p + 1] != 0.0) n++;
  return n;
}

/* ----------------------------------------------------------------------
   one record per atom: count, then (tag, 2 spring components) per contact
------------------------------------------------------------------------- */

int FixDiskHistory::pack_exchange(int i, double *buf)
{
  current();
  int m = 1;
  for (int p = 0; p < npartner[i]; p++) {
    if (spring[i][2 * p] == 0.0 && spring[i][2 * p + 1] == 0.0) continue;
    buf[m++] = ubuf(partner[i][p]).d;
    buf[m++] = spring[i][2 * p];
    buf[m++] = spring[i][2 * p + 1];
  }
  buf[0] = (m - 1) / 3;
  return m;
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  npartner[nlocal] = static_cast<int>(buf[m++]);
  owner[nlocal] = atom->tag[nlocal];    // IDs do not change on the way
  for (int p = 0; p < npartner[nlocal]; p++) {
    partner[nlocal][p] = static_cast<tagint>(ubuf(buf[m++]).i);
    spring[nlocal][2 * p] = buf[m++];
    spring[nlocal][2 * p + 1] = buf[m++];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::pack_restart(int i, double *buf)
{
  return pack_restart_record(this, i, buf);
}

/* ---------------------------------------------------------------------- */

void FixDiskHistory::unpack_restart(int nlocal, int nth)
{
  unpack_exchange(nlocal, peratom_restart_values(atom, nlocal, nth));
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::size_restart(int i)
{
  current();
  return 2 + 3 * nonzero(i);
}

/* ---------------------------------------------------------------------- */

int FixDiskHistory::maxsize_restart()
{
  return 2 + 3 * CAPACITY;
}

/* ---------------------------------------------------------------------- */

double FixDiskHistory::memory_usage()
{
  return static_cast<double>(atom->nmax) *
      (sizeof(int) + sizeof(tagint) + CAPACITY * (sizeof(tagint) + 2 * sizeof(double)));
}
