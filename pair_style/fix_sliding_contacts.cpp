/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Counts sliding contacts (the paper's M_s, Eq. 5 at equality) from the
   pair style's single(), which for LAMMPS granular styles returns F_n / r
   (damping included) in fforce and the capped |F_t| in svector[3].

   Why a fix and not a compute: single() re-evaluates the tangential force
   from the stored spring with the velocities it finds. Right after the pair
   style ran (post_force) these are the half-step velocities the pair style
   used, so a sliding contact gives |F_t| = mu F_n to rounding. At the end of
   a step (where computes run) the velocities have moved on by half a step,
   and a decelerating sliding contact reads gamma_t |dv| / 2 below its cap.
   The same holds at setup, where the pair style runs with full-step
   velocities and without updating the springs: about half the sliding
   contacts would read below their cap. So setup counts only when no count
   is known; the counts of the last counted step go into restart files and
   come back with them (if mu is the same), which gives a replay the M_s of
   its checkpoint at step 0.
------------------------------------------------------------------------- */

#include "fix_sliding_contacts.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

// the local array's columns: dx dy F_n |F_t| sliding
static constexpr int LOCAL_COLUMNS = 5;
// index of |F_t| in the svector of LAMMPS granular pair styles
static constexpr int SVECTOR_TANGENTIAL_MAGNITUDE = 3;

/* ---------------------------------------------------------------------- */

FixSlidingContacts::FixSlidingContacts(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), mu(-1.0), tolerance(1.0e-9), counts{0.0, 0.0}, counted(false), pair(nullptr), slip_ratio(-1),
    keep_local(false), max_local(0)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix sliding/contacts", error);
  if (!atom->radius_flag) error->all(FLERR, "Fix sliding/contacts requires atom attribute radius");

  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Fix sliding/contacts N must be >= 1, got {}", nevery);

  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "mu") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sliding/contacts mu", error);
      mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (mu < 0.0) error->all(FLERR, "Fix sliding/contacts mu must be >= 0, got {}", mu);
      iarg += 2;
    } else if (strcmp(arg[iarg], "tolerance") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sliding/contacts tolerance", error);
      tolerance = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (tolerance < 0.0 || tolerance >= 1.0)
        error->all(FLERR, "Fix sliding/contacts tolerance must be in [0, 1), got {}", tolerance);
      iarg += 2;
    } else if (strcmp(arg[iarg], "local") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sliding/contacts local", error);
      keep_local = utils::logical(FLERR, arg[iarg + 1], false, lmp) == 1;
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown fix sliding/contacts keyword: {}", arg[iarg]);
    }
  }
  if (mu < 0.0) error->all(FLERR, "Fix sliding/contacts requires the keyword mu");

  vector_flag = 1;
  size_vector = 2;
  global_freq = nevery;
  extvector = 0;    // counts, not divided by the atom count when thermo normalizes
  restart_global = 1;
  if (keep_local) {
    local_flag = 1;
    size_local_rows = 0;
    size_local_cols = LOCAL_COLUMNS;
    local_freq = nevery;
  }
}

/* ---------------------------------------------------------------------- */

FixSlidingContacts::~FixSlidingContacts()
{
  memory->destroy(array_local);
}

/* ---------------------------------------------------------------------- */

double FixSlidingContacts::memory_usage()
{
  return static_cast<double>(max_local) * LOCAL_COLUMNS * sizeof(double);
}

/* ---------------------------------------------------------------------- */

int FixSlidingContacts::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixSlidingContacts::init()
{
  if (force->pair == nullptr) error->all(FLERR, "Fix sliding/contacts requires a pair style");
  // the pair style, or under hybrid its only granular sub-style (nullptr if none or several)
  pair = force->pair_match("^gran", 0);
  if (pair == nullptr || pair->single_enable == 0 || pair->single_extra <= SVECTOR_TANGENTIAL_MAGNITUDE)
    error->all(FLERR,
               "Fix sliding/contacts requires one granular pair style with single() (gran/hooke/disk, "
               "granular), alone or as the only granular sub-style of pair hybrid; found {}",
               force->pair_style);
  // a pair style that says how far into sliding a contact is (gran/hooke/disk: under Eq. 13
  // a contact slides beyond the cap) is asked; pair granular's contacts slide at the cap
  int dim = 0;
  const int *index = static_cast<int *>(pair->extract("single_slip_ratio", dim));
  slip_ratio = index != nullptr && *index < pair->single_extra ? *index : -1;
}

/* ---------------------------------------------------------------------- */

void FixSlidingContacts::setup(int /*vflag*/)
{
  if (!counted) count();
}

/* ---------------------------------------------------------------------- */

void FixSlidingContacts::post_force(int /*vflag*/)
{
  if (update->ntimestep % nevery == 0) count();
}

/* ---------------------------------------------------------------------- */

double FixSlidingContacts::compute_vector(int n)
{
  return counts[n];
}

/* ---------------------------------------------------------------------- */

void FixSlidingContacts::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[3] = {mu, counts[0], counts[1]};
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 3, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixSlidingContacts::restart(char *buf)
{
  auto list = reinterpret_cast<double *>(buf);
  // counts made with another friction coefficient say nothing of this one's
  if (list[0] != mu) return;
  counts[0] = list[1];
  counts[1] = list[2];
  counted = true;
}

/* ----------------------------------------------------------------------
   loop over the pair style's own half list: the pairs it just computed,
   and the list single() looks the contact history up in
------------------------------------------------------------------------- */

void FixSlidingContacts::count()
{
  NeighList *list = pair->list;
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  double local_counts[2] = {0.0, 0.0};
  size_local_rows = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;

      // with newton off, a pair with a ghost atom is in the lists of two ranks: keep one
      if (newton_pair == 0 && j >= nlocal) {
        const tagint itag = tag[i], jtag = tag[j];
        if (itag > jtag) {
          if ((itag + jtag) % 2 == 0) continue;
        } else if ((itag + jtag) % 2 == 1)
          continue;
      }

      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radsum = radius[i] + radius[j];
      if (rsq >= radsum * radsum) continue;

      double fpair = 0.0;
      pair->single(i, j, type[i], type[j], rsq, 1.0, 1.0, fpair);
      const double normal = std::fabs(fpair * std::sqrt(rsq));
      const double tangential = pair->svector[SVECTOR_TANGENTIAL_MAGNITUDE];
      local_counts[0] += 1.0;
      // Eq. 5 at equality (under Eq. 13: |D_t| at or beyond D_c); with mu = 0 nothing slides
      const bool sliding = slip_ratio >= 0 ? pair->svector[slip_ratio] >= 1.0 - tolerance
                                           : tangential >= mu * normal * (1.0 - tolerance);
      if (mu > 0.0 && sliding) local_counts[1] += 1.0;
      if (keep_local) {
        if (size_local_rows == max_local) {
          max_local = MAX(2 * max_local, 1024);
          memory->grow(array_local, max_local, LOCAL_COLUMNS, "sliding/contacts:array_local");
        }
        double *row = array_local[size_local_rows++];
        row[0] = delx;
        row[1] = dely;
        row[2] = normal;
        row[3] = tangential;
        row[4] = (mu > 0.0 && sliding) ? 1.0 : 0.0;
      }
    }
  }

  // each contact is counted on exactly one rank, so the sum over ranks is the total
  MPI_Allreduce(local_counts, counts, 2, MPI_DOUBLE, MPI_SUM, world);
  counted = true;
}
