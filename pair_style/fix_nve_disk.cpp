/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   A 2D packing moves in x and y and spins about z: nve/sphere disc updates
   all three components of x, v and omega, and enforce2d zeroes the ones
   out of the plane at every step. This fix updates only the in-plane ones,
   with nve/sphere's operations in nve/sphere's order (so that the two give
   the same trajectory bitwise); forces along z and torques about x and y,
   which no contact in the plane makes, are not read.
------------------------------------------------------------------------- */

#include "fix_nve_disk.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "neighbor.h"
#include "update.h"
#include "vector_clones.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

// a disk's moment of inertia, in units of m r^2
static constexpr double INERTIA = 0.5;

/* ---------------------------------------------------------------------- */

FixNVEDisk::FixNVEDisk(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), dtv(0.0), dtf(0.0)
{
  if (narg != 3) error->all(FLERR, "Fix nve/disk takes no arguments, got {}", narg - 3);
  if (domain->dimension != 2) error->all(FLERR, "Fix nve/disk requires a 2d simulation");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix nve/disk requires atom style sphere");
  time_integrate = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
}

/* ---------------------------------------------------------------------- */

int FixNVEDisk::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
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
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::initial_integrate(int /*vflag*/)
{
  kick<true>();
}

/* ----------------------------------------------------------------------
   after this step's forces: where the neighbour lists were built, atoms
   were sorted or moved between ranks
------------------------------------------------------------------------- */

void FixNVEDisk::final_integrate()
{
  if (neighbor->ago == 0) make_kicks();
  kick<false>();
}

/* ----------------------------------------------------------------------
   half a kick of v and omega_z, then (DRIFT) a whole step of x, of the atoms
   of the group (ALL: of every atom, a loop without branches that vectorises);
   LAMMPS's arrays are contiguous, 3 values per atom. Returns whether every
   position moved is finite
------------------------------------------------------------------------- */

namespace {
struct DiskArrays {
  double *x, *v, *omega;
  const double *f, *torque, *kicks;
  const int *mask;
};

template <bool DRIFT, bool ALL>
inline __attribute__((always_inline)) bool advance(const DiskArrays &a, int n, int groupbit, double dtv)
{
  int nonfinite = 0;
  for (int i = 0; i < n; i++) {
    if (!ALL && !(a.mask[i] & groupbit)) continue;
    a.v[3 * i] += a.kicks[2 * i] * a.f[3 * i];
    a.v[3 * i + 1] += a.kicks[2 * i] * a.f[3 * i + 1];
    a.omega[3 * i + 2] += a.kicks[2 * i + 1] * a.torque[3 * i + 2];
    if (DRIFT) {
      a.x[3 * i] += dtv * a.v[3 * i];
      a.x[3 * i + 1] += dtv * a.v[3 * i + 1];
      // an integer reduction, which vectorises (a bool one does not)
      nonfinite |= (std::isfinite(a.x[3 * i]) ? 0 : 1) | (std::isfinite(a.x[3 * i + 1]) ? 0 : 1);
    }
  }
  return nonfinite == 0;
}

GRANACOUSTICS_VECTOR_CLONES bool kick_and_drift_all(const DiskArrays &a, int n, double dtv)
{
  return advance<true, true>(a, n, 0, dtv);
}

GRANACOUSTICS_VECTOR_CLONES bool kick_all(const DiskArrays &a, int n)
{
  return advance<false, true>(a, n, 0, 0.0);
}
}    // namespace

template <bool DRIFT> void FixNVEDisk::kick()
{
  const DiskArrays a{atom->x[0], atom->v[0], atom->omega[0], atom->f[0], atom->torque[0], kicks.data(), atom->mask};
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  const bool all = igroup == 0;
  bool finite;
  if (DRIFT)
    finite = all ? kick_and_drift_all(a, nlocal, dtv) : advance<true, false>(a, nlocal, groupbit, dtv);
  else
    finite = all ? kick_all(a, nlocal) : advance<false, false>(a, nlocal, groupbit, 0.0);
  if (finite) return;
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
  return n == 0 ? kinetic_energy<true, false>() : kinetic_energy<false, true>();
}
