/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Keeps velocity frames in memory by atom ID (see the header), so that a
   recording costs a store per atom and frame, and no transposition: a
   frame is one row in ID order, as the recording's file holds it. Frames
   do not move with their atoms. On P ranks each rank stores the atoms it
   holds into every ID's row (zeros for the others), and one reduction per
   M frames sums each share of IDs onto the rank that keeps it.
------------------------------------------------------------------------- */

#include "fix_record_velocities.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixRecordVelocities::FixRecordVelocities(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), frames(0), ids(0), taken(nullptr), shares{nullptr, nullptr}, current(0), unreduced(false)
{
  if (narg != 5) error->all(FLERR, "Fix record/velocities needs N (steps between frames) and M (frames)");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Fix record/velocities N must be >= 1, got {}", nevery);
  frames = utils::inumeric(FLERR, arg[4], false, lmp);
  if (frames <= 0) error->all(FLERR, "Fix record/velocities M must be >= 1, got {}", frames);
  // the local array's interval, local_freq, is N M steps
  if (static_cast<bigint>(nevery) * frames > MAXSMALLINT)
    error->all(FLERR, "Fix record/velocities N = {}, M = {}: N M steps must be at most {}", nevery, frames,
               MAXSMALLINT);
  if (!atom->tag_enable) error->all(FLERR, "Fix record/velocities needs atom IDs");
  ids = atom->natoms;
  if (ids <= 0) error->all(FLERR, "Fix record/velocities needs atoms: there are none yet");
  const bigint largest = largest_id();
  if (largest != ids)
    error->all(FLERR, "Fix record/velocities needs atom IDs 1 .. {} (the atoms' count), the largest is {}", ids,
               largest);

  const int ranks = comm->nprocs;
  first.resize(ranks + 1);
  for (int r = 0; r <= ranks; r++) first[r] = r * ids / ranks;
  bigint widest = 0;
  for (int r = 0; r < ranks; r++) widest = std::max(widest, first[r + 1] - first[r]);
  if (2 * frames * widest > MAXSMALLINT)
    error->all(FLERR, "Fix record/velocities M = {}: {} frames of {} atoms on a rank exceed its local array", frames,
               frames, widest);
  owner.resize(ids);
  counts.resize(ranks);
  frame.resize(ranks);
  for (int r = 0; r < ranks; r++) {
    std::fill(owner.begin() + first[r], owner.begin() + first[r + 1], r);
    counts[r] = static_cast<int>(2 * frames * (first[r + 1] - first[r]));
  }

  const int rows = counts[comm->me] / 2;
  for (auto &share : shares) {
    memory->create(share, std::max(rows, 1), 2, "record/velocities:share");
    std::memset(&share[0][0], 0, sizeof(double) * 2 * std::max(rows, 1));
  }
  if (ranks == 1)
    taken = &shares[current][0][0];    // the one rank's share is every ID
  else {
    memory->create(taken, 2 * frames * ids, "record/velocities:taken");
    std::memset(taken, 0, sizeof(double) * 2 * frames * ids);
  }

  local_flag = 1;
  local_freq = nevery * frames;
  size_local_rows = rows;
  size_local_cols = 2;
  array_local = shares[current];
}

/* ---------------------------------------------------------------------- */

FixRecordVelocities::~FixRecordVelocities()
{
  if (comm->nprocs > 1) memory->destroy(taken);
  for (auto &share : shares) memory->destroy(share);
}

/* ---------------------------------------------------------------------- */

int FixRecordVelocities::setmask()
{
  return END_OF_STEP | POST_RUN;
}

/* ---------------------------------------------------------------------- */

bigint FixRecordVelocities::largest_id()
{
  tagint mine = 0, largest = 0;
  for (int i = 0; i < atom->nlocal; i++) mine = std::max(mine, atom->tag[i]);
  // every rank's atoms: the largest ID anywhere
  MPI_Allreduce(&mine, &largest, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  return largest;
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::init()
{
  if (atom->natoms != ids || largest_id() != ids)
    error->all(FLERR,
               "Fix record/velocities keeps frames of atom IDs 1 .. {}: the atoms have changed since it "
               "was defined; define it again",
               ids);
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::end_of_step()
{
  // a run without a set-up (pre no) after atoms were deleted or created
  if (atom->natoms != ids)
    error->all(FLERR, "Fix record/velocities keeps frames of {} atoms, there are now {}", ids, atom->natoms);
  // frame 0 at step N: a run of N M steps from step 0 fills frames 0 .. M - 1 in order
  const int k = static_cast<int>((update->ntimestep / nevery + frames - 1) % frames);
  const int ranks = comm->nprocs;
  if (k == 0) {
    current = 1 - current;
    array_local = shares[current];
    if (ranks == 1) taken = &shares[current][0][0];
  }
  for (int r = 0; r < ranks; r++) {
    const bigint count = first[r + 1] - first[r];
    frame[r] = taken + 2 * ((frames - 1) * first[r] + k * count);
    // an atom this rank held when the frame was last taken may be elsewhere now
    if (ranks > 1) std::memset(frame[r] + 2 * first[r], 0, sizeof(double) * 2 * count);
  }
  const tagint *tag = atom->tag;
  const int *mask = atom->mask;
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const bigint j = tag[i] - 1;
    if (j < 0 || j >= ids) error->one(FLERR, "Fix record/velocities keeps atom IDs 1 .. {}, got {}", ids, tag[i]);
    double *to = frame[owner[j]] + 2 * j;
    to[0] = v[i][0];
    to[1] = v[i][1];
  }
  unreduced = true;
  if (k == frames - 1) reduce();
}

/* ----------------------------------------------------------------------
   the frames of a run that ended inside a block of M
------------------------------------------------------------------------- */

void FixRecordVelocities::post_run()
{
  if (unreduced) reduce();
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::reduce()
{
  // each entry was stored by the one rank that held its atom and is zero on the others:
  // the sum over the ranks, scattered by share, is the frame
  if (comm->nprocs > 1) MPI_Reduce_scatter(taken, &shares[current][0][0], counts.data(), MPI_DOUBLE, MPI_SUM, world);
  unreduced = false;
}

/* ---------------------------------------------------------------------- */

double FixRecordVelocities::memory_usage()
{
  const double doubles = 2.0 * counts[comm->me] + (comm->nprocs > 1 ? 2.0 * frames * ids : 0.0);
  return doubles * sizeof(double) + static_cast<double>(ids) * sizeof(int);
}
