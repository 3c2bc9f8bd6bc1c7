/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Buffers velocity frames in a per-atom array (see the header), so that a
   recording costs a copy per frame and one gather per M frames, not a stop
   of the run at every frame. A frame goes first to a stage of S frames per
   atom, which stays in cache, and from there S frames at a time into each
   atom's row: written one frame at a time, every atom's 16 bytes would land
   in a cache line of its own, 2 M doubles away from the next atom's.
------------------------------------------------------------------------- */

#include "fix_record_velocities.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixRecordVelocities::FixRecordVelocities(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), frames(0), stage_frames(1), buffer(nullptr), stage(nullptr)
{
  if (narg != 5) error->all(FLERR, "Fix record/velocities needs N (steps between frames) and M (frames)");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Fix record/velocities N must be >= 1, got {}", nevery);
  frames = utils::inumeric(FLERR, arg[4], false, lmp);
  if (frames <= 0) error->all(FLERR, "Fix record/velocities M must be >= 1, got {}", frames);

  // the largest S <= MAX_STAGE_FRAMES that divides M: a stage never spans the wrap to frame 0
  for (int s = MAX_STAGE_FRAMES; s >= 1; s--)
    if (frames % s == 0) {
      stage_frames = s;
      break;
    }

  peratom_flag = 1;
  size_peratom_cols = 2 * frames;
  maxexchange = 2 * frames;    // beyond LAMMPS's spare room in the exchange buffer
  create_attribute = 1;
  peratom_freq = nevery * stage_frames;
  FixRecordVelocities::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; i++) FixRecordVelocities::set_arrays(i);
}

/* ---------------------------------------------------------------------- */

FixRecordVelocities::~FixRecordVelocities()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(buffer);
  memory->destroy(stage);
}

/* ---------------------------------------------------------------------- */

int FixRecordVelocities::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP | POST_RUN;
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::end_of_step()
{
  // frame 0 at step N: a run of N M steps from step 0 fills frames 0 .. M - 1 in order
  const int frame = static_cast<int>((update->ntimestep / nevery + frames - 1) % frames);
  const int slot = frame % stage_frames;
  if (staged_from < 0) staged_from = frame;
  staged_to = frame;
  double **v = atom->v;
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    stage[i][2 * slot] = v[i][0];
    stage[i][2 * slot + 1] = v[i][1];
  }
  if (slot == stage_frames - 1) flush_stage();
}

/* ----------------------------------------------------------------------
   the staged frames into the atoms' rows: before atoms move or are sorted
   (the stage does not travel with them) and at the end of every run
------------------------------------------------------------------------- */

void FixRecordVelocities::flush_stage()
{
  if (staged_from < 0) return;
  const int first_slot = staged_from % stage_frames, count = 2 * (staged_to - staged_from + 1);
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *from = &stage[i][2 * first_slot];
    double *to = &buffer[i][2 * staged_from];
    for (int c = 0; c < count; c++) to[c] = from[c];
  }
  staged_from = staged_to = -1;
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::pre_exchange()
{
  flush_stage();
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::post_run()
{
  flush_stage();
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::grow_arrays(int nmax)
{
  memory->grow(buffer, nmax, 2 * frames, "record/velocities:buffer");
  memory->grow(stage, nmax, 2 * stage_frames, "record/velocities:stage");
  array_atom = buffer;
}

/* ---------------------------------------------------------------------- */

void FixRecordVelocities::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int c = 0; c < 2 * frames; c++) buffer[j][c] = buffer[i][c];
}

/* ----------------------------------------------------------------------
   an atom created during a run has no frames yet
------------------------------------------------------------------------- */

void FixRecordVelocities::set_arrays(int i)
{
  for (int c = 0; c < 2 * frames; c++) buffer[i][c] = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixRecordVelocities::pack_exchange(int i, double *buf)
{
  for (int c = 0; c < 2 * frames; c++) buf[c] = buffer[i][c];
  return 2 * frames;
}

/* ---------------------------------------------------------------------- */

int FixRecordVelocities::unpack_exchange(int nlocal, double *buf)
{
  for (int c = 0; c < 2 * frames; c++) buffer[nlocal][c] = buf[c];
  return 2 * frames;
}

/* ---------------------------------------------------------------------- */

double FixRecordVelocities::memory_usage()
{
  return static_cast<double>(atom->nmax) * 2 * (frames + stage_frames) * sizeof(double);
}
