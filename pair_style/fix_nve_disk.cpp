/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   A 2D packing moves in x and y and spins about z: nve/sphere disc updates
   all three components of x, v and omega, and enforce2d zeroes the ones
   out of the plane at every step. This fix updates only the in-plane ones,
   with nve/sphere's operations in nve/sphere's order (so that the two give
   the same trajectory bitwise); forces along z and torques about x and y,
   which no contact in the plane makes, are not read.

   reneighbor yes: LAMMPS builds the neighbour lists once an atom has moved
   half the skin since the last build, which it finds by comparing every
   atom with its position then (neigh_modify check yes, at every step in a
   deck that cannot miss a contact). The drift knows each step's largest
   speed at no cost, and no atom can have moved farther than the sum of
   these steps: the fix has the lists built when that sum passes half the
   skin, so LAMMPS's own check can run rarely. In a loaded packing, where
   the fastest grains move steadily with a wall, the bound is close to their
   true displacement and costs few builds more.

   merge_kicks yes: Velocity Verlet reads the forces twice, in a half-kick
   at the end of a step and in the next step's first one; between the two,
   only the outputs and the fixes at the end of a step look at the atoms.
   On the steps where none of them is due (and not at a run's last step)
   the fix does both half-kicks and the drift in one pass, a pass over the
   atoms fewer: each atom's operations are the same, in the same order.
------------------------------------------------------------------------- */

#include "fix_nve_disk.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "update.h"
#include "vector_clones.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

// a disk's moment of inertia, in units of m r^2
static constexpr double INERTIA = 0.5;

/* ---------------------------------------------------------------------- */

FixNVEDisk::FixNVEDisk(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), dtv(0.0), dtf(0.0), reneighbor(false), merge_kicks(false), kicked_ahead(false),
    ahead_fastest_squared(0.0), merged_steps(0), awaiting_setup(false), moved(0.0)
{
  for (int iarg = 3; iarg < narg;) iarg += parse_keyword(narg - iarg, &arg[iarg], "fix nve/disk");
  if (domain->dimension != 2) error->all(FLERR, "Fix nve/disk requires a 2d simulation");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix nve/disk requires atom style sphere");
  time_integrate = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extscalar = 1;
  // the energies are extensive, the count of merged steps (the same on every rank) is not
  extvector = -1;
  extlist = new int[3]{1, 1, 0};
}

/* ---------------------------------------------------------------------- */

FixNVEDisk::~FixNVEDisk()
{
  delete[] extlist;
}

/* ---------------------------------------------------------------------- */

int FixNVEDisk::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

/* ----------------------------------------------------------------------
   `reneighbor yes|no` or `merge_kicks yes|no` at the start of arg: the words it took
------------------------------------------------------------------------- */

int FixNVEDisk::parse_keyword(int narg, char **arg, const char *command)
{
  const bool renew = strcmp(arg[0], "reneighbor") == 0;
  if (!renew && strcmp(arg[0], "merge_kicks") != 0) error->all(FLERR, "Unknown {} keyword: {}", command, arg[0]);
  if (narg < 2) utils::missing_cmd_args(FLERR, fmt::format("{} {}", command, arg[0]), error);
  const bool yes = utils::logical(FLERR, arg[1], false, lmp) == 1;
  if (!renew) {
    if (yes && igroup != 0)
      error->all(FLERR, "{} merge_kicks yes: the fix must integrate group all, not {}", command, group->names[igroup]);
    merge_kicks = yes;
    kicked_ahead = false;
    return 2;
  }
  reneighbor = yes;
  // Neighbor::init, at every run's set-up, lists the fixes that can ask for a build
  force_reneighbor = reneighbor ? 1 : 0;
  awaiting_setup = reneighbor;
  next_reneighbor = -1;
  return 2;
}

/* ---------------------------------------------------------------------- */

int FixNVEDisk::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "reneighbor") != 0 && strcmp(arg[0], "merge_kicks") != 0) return 0;
  return parse_keyword(narg, arg, "fix_modify nve/disk");
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::init()
{
  // the kicks are made at set-up, once the atoms are in their order for the run
  set_steps();
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] == 0.0)
      error->one(FLERR, "Fix nve/disk requires disks of finite size: atom {} has radius 0", atom->tag[i]);
  end_of_step_intervals.clear();
  for (Fix *fix : modify->get_fix_list())
    if (modify->get_fix_mask(fix) & END_OF_STEP) end_of_step_intervals.push_back(fix->nevery);
  // the bound sees only the drift of this fix; a kick ahead, only its own kicks
  for (const Fix *fix : modify->get_fix_list())
    if ((reneighbor || merge_kicks) && fix != this && fix->time_integrate)
      error->all(FLERR, "Fix nve/disk {} yes: fix {} ({}) also moves atoms; use {} no",
                 reneighbor ? "reneighbor" : "merge_kicks", fix->id, fix->style,
                 reneighbor ? "reneighbor" : "merge_kicks");
  if (!reneighbor) return;
  if (domain->box_change_size || domain->box_change_shape)
    error->all(FLERR, "Fix nve/disk reneighbor yes requires a box of fixed size and shape; use reneighbor no");
}

/* ----------------------------------------------------------------------
   also called by the timestep command between runs
------------------------------------------------------------------------- */

void FixNVEDisk::reset_dt()
{
  set_steps();
  make_kicks();
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::set_steps()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

/* ----------------------------------------------------------------------
   masses and radii are read at each set-up and wherever LAMMPS reorders
   the atoms (at its neighbour-list builds): a `set` of them between runs
   needs a run with a set-up (`pre yes`, the default)
------------------------------------------------------------------------- */

void FixNVEDisk::make_kicks()
{
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const double dtfrotate = dtf / INERTIA;
  kicks.resize(2 * static_cast<size_t>(atom->nlocal));
  for (int i = 0; i < atom->nlocal; i++) {
    kicks[2 * i] = dtf / rmass[i];
    kicks[2 * i + 1] = dtfrotate / (radius[i] * radius[i] * rmass[i]);
  }
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::setup(int /*vflag*/)
{
  make_kicks();
  awaiting_setup = false;
  kicked_ahead = false;
  merged_steps = 0;
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::initial_integrate(int /*vflag*/)
{
  const double fastest_squared = kicked_ahead ? ahead_fastest_squared : kick<Pass::FIRST_HALF_AND_DRIFT>();
  kicked_ahead = false;
  if (reneighbor) bound_displacement(fastest_squared);
}

/* ----------------------------------------------------------------------
   after the drift, before LAMMPS decides on a build (Neighbor::decide): no
   atom has moved farther since the last build than the sum of each step's
   largest dtv |v|; past half the skin, LAMMPS's trigger, this step builds
------------------------------------------------------------------------- */

void FixNVEDisk::bound_displacement(double fastest_squared)
{
  // a run without a set-up (pre no) after fix_modify would ask for builds nobody reads
  if (awaiting_setup)
    error->all(FLERR, "Fix nve/disk reneighbor yes takes effect at a run's set-up: run with pre yes after fix_modify");
  // the lists were built at the positions the drift started from (a set-up, or the last step);
  // a build asked for is done (and a later reset_timestep does not meet its step again)
  if (neighbor->ago == 0) {
    moved = 0.0;
    next_reneighbor = -1;
  }
  double fastest = 0.0;
  // the largest speed on any rank: every rank builds, or none
  MPI_Allreduce(&fastest_squared, &fastest, 1, MPI_DOUBLE, MPI_MAX, world);
  moved += dtv * std::sqrt(fastest);
  if (moved > 0.5 * neighbor->skin) next_reneighbor = update->ntimestep;
}

/* ----------------------------------------------------------------------
   after this step's forces: where the neighbour lists were built, atoms
   were sorted or moved between ranks
------------------------------------------------------------------------- */

void FixNVEDisk::final_integrate()
{
  if (neighbor->ago == 0) make_kicks();
  if (merge_kicks && nothing_reads_before_next_step()) {
    ahead_fastest_squared = kick<Pass::BOTH_HALVES_AND_DRIFT>();
    kicked_ahead = true;
    merged_steps++;
  } else {
    kick<Pass::SECOND_HALF>();
  }
}

/* ----------------------------------------------------------------------
   whether nothing looks at the atoms between this step's final_integrate and
   the next step's initial_integrate: the run goes on, no output is due and
   no fix acting at the end of steps is
------------------------------------------------------------------------- */

bool FixNVEDisk::nothing_reads_before_next_step() const
{
  const bigint step = update->ntimestep;
  if (step >= update->laststep || step == output->next) return false;
  for (const int every : end_of_step_intervals)
    if (every <= 0 || step % every == 0) return false;
  return true;
}

/* ----------------------------------------------------------------------
   half a kick of v and omega_z, then (DRIFT) a whole step of x, of the atoms
   of the group (ALL: of every atom, a loop without branches that vectorises);
   LAMMPS's arrays are contiguous, 3 values per atom. Returns whether every
   position moved is finite and the largest vx^2 + vy^2 it moved with
------------------------------------------------------------------------- */

namespace {
struct DiskArrays {
  double *x, *v, *omega;
  const double *f, *torque, *kicks;
  const int *mask;
};

struct Drift {
  bool finite;
  double fastest_squared;
};

template <bool DRIFT, bool ALL, bool AHEAD = false>
inline __attribute__((always_inline)) Drift advance(const DiskArrays &a, int n, int groupbit, double dtv)
{
  // the arrays are distinct: each atom's values are read once, updated in registers and
  // written once (through the arrays, every update would wait for the store before it)
  double *__restrict__ x = a.x;
  double *__restrict__ v = a.v;
  double *__restrict__ omega = a.omega;
  const double *__restrict__ f = a.f;
  const double *__restrict__ torque = a.torque;
  const double *__restrict__ kicks = a.kicks;
  int nonfinite = 0;
  double fastest_squared = 0.0;
  for (int i = 0; i < n; i++) {
    if (!ALL && !(a.mask[i] & groupbit)) continue;
    const double kick = kicks[2 * i], spin_kick = kicks[2 * i + 1];
    const double fx = f[3 * i], fy = f[3 * i + 1], tz = torque[3 * i + 2];
    double vx = v[3 * i], vy = v[3 * i + 1], wz = omega[3 * i + 2];
    if (AHEAD) {
      // this step's second half-kick, then the next step's first with the same forces
      vx += kick * fx;
      vy += kick * fy;
      wz += spin_kick * tz;
    }
    vx += kick * fx;
    vy += kick * fy;
    wz += spin_kick * tz;
    v[3 * i] = vx;
    v[3 * i + 1] = vy;
    omega[3 * i + 2] = wz;
    if (DRIFT) {
      const double speed_squared = vx * vx + vy * vy;
      fastest_squared = speed_squared > fastest_squared ? speed_squared : fastest_squared;
      const double xi = x[3 * i] + dtv * vx, yi = x[3 * i + 1] + dtv * vy;
      x[3 * i] = xi;
      x[3 * i + 1] = yi;
      // an integer reduction, which vectorises (a bool one does not)
      nonfinite |= (std::isfinite(xi) ? 0 : 1) | (std::isfinite(yi) ? 0 : 1);
    }
  }
  return {nonfinite == 0, fastest_squared};
}

GRANACOUSTICS_VECTOR_CLONES Drift kick_and_drift_all(const DiskArrays &a, int n, double dtv)
{
  return advance<true, true>(a, n, 0, dtv);
}

GRANACOUSTICS_VECTOR_CLONES Drift kick_all(const DiskArrays &a, int n)
{
  return advance<false, true>(a, n, 0, 0.0);
}

GRANACOUSTICS_VECTOR_CLONES Drift kick_kick_and_drift_all(const DiskArrays &a, int n, double dtv)
{
  return advance<true, true, true>(a, n, 0, dtv);
}
}    // namespace

template <FixNVEDisk::Pass PASS> double FixNVEDisk::kick()
{
  const DiskArrays a{atom->x[0], atom->v[0], atom->omega[0], atom->f[0], atom->torque[0], kicks.data(), atom->mask};
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  const bool all = igroup == 0;
  Drift drift;
  if (PASS == Pass::BOTH_HALVES_AND_DRIFT)    // merge_kicks: group all
    drift = kick_kick_and_drift_all(a, nlocal, dtv);
  else if (PASS == Pass::FIRST_HALF_AND_DRIFT)
    drift = all ? kick_and_drift_all(a, nlocal, dtv) : advance<true, false>(a, nlocal, groupbit, dtv);
  else
    drift = all ? kick_all(a, nlocal) : advance<false, false>(a, nlocal, groupbit, 0.0);
  if (drift.finite) return drift.fastest_squared;
  // a run gone unstable stops here, naming a grain, not steps later in LAMMPS's bins
  for (int i = 0; i < nlocal; i++)
    if ((a.mask[i] & groupbit) && !(std::isfinite(a.x[3 * i]) && std::isfinite(a.x[3 * i + 1])))
      error->one(FLERR, "Fix nve/disk: atom {} has a non-finite position (a force or velocity not a number)",
                 atom->tag[i]);
}

/* ----------------------------------------------------------------------
   the group's kinetic energy of translation, sum of m (vx^2 + vy^2) / 2, and of
   rotation, sum of (m r^2 / 2) omega_z^2 / 2, over every rank
------------------------------------------------------------------------- */

template <bool TRANSLATION, bool ROTATION> double FixNVEDisk::kinetic_energy() const
{
  const double *v = atom->v[0];
  const double *omega = atom->omega[0];
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  double mine = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double spin = omega[3 * i + 2] * radius[i];
    const double twice = (TRANSLATION ? v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] : 0.0) +
        (ROTATION ? INERTIA * spin * spin : 0.0);
    mine += rmass[i] * twice;
  }
  // every rank's share, summed on all ranks
  double total = 0.0;
  MPI_Allreduce(&mine, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return 0.5 * total;
}

/* ----------------------------------------------------------------------
   the whole kinetic energy in one pass (compute ke and erotate/sphere take two,
   and the latter the inertia of a sphere)
------------------------------------------------------------------------- */

double FixNVEDisk::compute_scalar()
{
  return kinetic_energy<true, true>();
}

/* ---------------------------------------------------------------------- */

double FixNVEDisk::compute_vector(int n)
{
  if (n == 2) return static_cast<double>(merged_steps);
  return n == 0 ? kinetic_energy<true, false>() : kinetic_energy<false, true>();
}
