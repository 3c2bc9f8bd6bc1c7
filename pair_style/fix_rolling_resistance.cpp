/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Weak rolling resistance (paper Sec. 2.4 names it, gives no law): the
   spring-dashpot-slider of LAMMPS's `rolling sds` (Luding, Granular Matter
   10:235, 2008; rolling velocity of Wang et al., Particuology 23:49, 2015):
     v_roll = R_eff (omega_i - omega_j) x n,      xi += v_roll dt,
     F_r = -k xi - gamma v_roll,  |F_r| <= mu |F_n|,  torque_i = R_eff n x F_r,
   with the same slip rule and frame rotation as LAMMPS, so that both agree
   to rounding. The cap needs F_n: the fix computes the paper's Eq. 3,
   F_n = kn delta - gamman v_n (pair gran/hooke/disk, or pair granular's
   `hooke` with `damping velocity`), from its own kn and gamman, which must
   be the pair style's.
   It does not call the pair style's single(): for a sliding contact that
   rewrites the pair style's tangential history (LAMMPS 22Jul2025).

   Each disk keeps its own copy of the displacement of each of its contacts
   (a contact's two copies follow the same update: v_roll and n both flip
   sign seen from the other disk), found by a full neighbour list, so the
   fix writes torques only on owned atoms and needs no reverse communication.
------------------------------------------------------------------------- */

#include "fix_rolling_resistance.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "partner_ids.h"
#include "peratom_restart.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

// LAMMPS granular models rotate a history vector into the tangent plane above this
static constexpr double FRAME_EPSILON = 1.0e-10;

static inline double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cross3(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double len3(const double *a)
{
  return std::sqrt(dot3(a, a));
}

/* ---------------------------------------------------------------------- */

FixRollingResistance::FixRollingResistance(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), kn(-1.0), gamman(-1.0), k(-1.0), gamma(-1.0), mu(-1.0), list(nullptr),
    list_builds(-1), npartner(nullptr),
    partner(nullptr), displacement(nullptr), owner(nullptr)
{
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix rolling/resistance requires atom style sphere");

  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, fmt::format("fix rolling/resistance {}", arg[iarg]), error);
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (value < 0.0) error->all(FLERR, "Fix rolling/resistance {} must be >= 0, got {}", arg[iarg], value);
    if (strcmp(arg[iarg], "kn") == 0) kn = value;
    else if (strcmp(arg[iarg], "gamman") == 0) gamman = value;
    else if (strcmp(arg[iarg], "k") == 0) k = value;
    else if (strcmp(arg[iarg], "gamma") == 0) gamma = value;
    else if (strcmp(arg[iarg], "mu") == 0) mu = value;
    else error->all(FLERR, "Unknown fix rolling/resistance keyword: {}", arg[iarg]);
    iarg += 2;
  }
  if (kn < 0.0 || gamman < 0.0 || k < 0.0 || gamma < 0.0 || mu < 0.0)
    error->all(FLERR, "Fix rolling/resistance requires the keywords kn, gamman, k, gamma and mu");

  restart_peratom = 1;
  maxexchange = 1 + 4 * MAXTOUCH;
  create_attribute = 1;
  stores_ids = 1;    // partners by ID: reset_atoms id would scramble them
  FixRollingResistance::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) {
    npartner[i] = 0;
    owner[i] = atom->tag[i];
  }
}

/* ---------------------------------------------------------------------- */

FixRollingResistance::~FixRollingResistance()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(displacement);
  memory->destroy(owner);
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::init()
{
  if (!force->pair_match("^granular", 0) && !force->pair_match("gran/hooke/disk", 1))
    error->all(FLERR, "Fix rolling/resistance requires pair style gran/hooke/disk, or granular with "
               "hooke and damping velocity");
  if (atom->tag_enable == 0) error->all(FLERR, "Fix rolling/resistance requires atom IDs (atom_modify id yes)");
  // a full list, so every owned disk sees all its contacts; occasional, built when
  // the pair style's list is, so that the pair style's own list (and so the order
  // of its force sums) is the same with and without this fix
  neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL);
  list_builds = -1;
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::setup(int /*vflag*/)
{
  check_partner_owners(lmp, atom->nlocal, atom->tag, npartner, owner, "Fix rolling/resistance");
  // like pair granular, set-up recomputes forces without advancing the springs
  apply(false);
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::post_force(int /*vflag*/)
{
  apply(true);
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::apply(bool advance)
{
  if (neighbor->ncalls != list_builds) {
    neighbor->build_one(list);
    list_builds = neighbor->ncalls;
  }

  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *mask = atom->mask;
  const double dt = update->dt;

  tagint new_partner[MAXTOUCH];
  double new_displacement[3 * MAXTOUCH];

  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    int ntouch = 0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      double dx[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = dot3(dx, dx);
      const double radsum = radius[i] + radius[j];
      if (rsq >= radsum * radsum) continue;
      if (ntouch == MAXTOUCH)
        error->one(FLERR, "Fix rolling/resistance: atom {} has more than {} contacts", tag[i], MAXTOUCH);

      const double r = std::sqrt(rsq);
      const double rinv = 1.0 / r;
      const double nx[3] = {dx[0] * rinv, dx[1] * rinv, dx[2] * rinv};
      // Eq. 3 as pair granular computes it: v_n > 0 when the disks separate
      const double vr[3] = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
      const double normal_force = kn * (radsum - r) - gamman * dot3(vr, nx);
      const double cap = mu * std::fabs(normal_force);
      const double reff = radius[i] * radius[j] / radsum;
      const double relrot[3] = {omega[i][0] - omega[j][0], omega[i][1] - omega[j][1],
                                omega[i][2] - omega[j][2]};
      double vrl[3];
      cross3(relrot, nx, vrl);
      for (double &c : vrl) c *= reff;

      // the stored displacement of this contact, zero for a new one
      double xi[3] = {0.0, 0.0, 0.0};
      for (int p = 0; p < npartner[i]; p++)
        if (partner[i][p] == tag[j]) {
          for (int c = 0; c < 3; c++) xi[c] = displacement[i][3 * p + c];
          break;
        }

      if (advance) {
        // rotate into the current tangent plane, keeping the magnitude
        const double rolldotn = dot3(xi, nx);
        if (std::fabs(rolldotn) * k > FRAME_EPSILON * cap) {
          const double rollmag = len3(xi);
          for (int c = 0; c < 3; c++) xi[c] -= rolldotn * nx[c];
          const double prjmag = len3(xi);
          const double scale = (prjmag > 0.0) ? rollmag / prjmag : 0.0;
          for (double &c : xi) c *= scale;
        }
        for (int c = 0; c < 3; c++) xi[c] += dt * vrl[c];
      }

      double fr[3];
      for (int c = 0; c < 3; c++) fr[c] = -k * xi[c] - gamma * vrl[c];
      const double magfr = len3(fr);
      if (magfr > cap) {
        // slider: the spring keeps the dashpot's share, as in LAMMPS; without a
        // spring (k = 0) the dashpot alone carries the capped torque
        if (len3(xi) != 0.0) {
          const double scale = cap / magfr;
          for (int c = 0; c < 3; c++) {
            if (k > 0.0) xi[c] = -scale / k * fr[c] - gamma / k * vrl[c];
            fr[c] *= scale;
          }
        } else {
          fr[0] = fr[1] = fr[2] = 0.0;
        }
      }

      double rolling_torque[3];
      cross3(nx, fr, rolling_torque);
      for (int c = 0; c < 3; c++) torque[i][c] += reff * rolling_torque[c];

      new_partner[ntouch] = tag[j];
      for (int c = 0; c < 3; c++) new_displacement[3 * ntouch + c] = xi[c];
      ntouch++;
    }

    // a contact that opened forgets its displacement
    if (advance) {
      npartner[i] = ntouch;
      owner[i] = tag[i];
      for (int p = 0; p < ntouch; p++) {
        partner[i][p] = new_partner[p];
        for (int c = 0; c < 3; c++) displacement[i][3 * p + c] = new_displacement[3 * p + c];
      }
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::grow_arrays(int nmax)
{
  memory->grow(npartner, nmax, "rolling/resistance:npartner");
  memory->grow(partner, nmax, MAXTOUCH, "rolling/resistance:partner");
  memory->grow(displacement, nmax, 3 * MAXTOUCH, "rolling/resistance:displacement");
  memory->grow(owner, nmax, "rolling/resistance:owner");
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::copy_arrays(int i, int j, int /*delflag*/)
{
  npartner[j] = npartner[i];
  owner[j] = owner[i];
  for (int p = 0; p < npartner[i]; p++) {
    partner[j][p] = partner[i][p];
    for (int c = 0; c < 3; c++) displacement[j][3 * p + c] = displacement[i][3 * p + c];
  }
}

/* ----------------------------------------------------------------------
   an atom created during a run has no contacts yet
------------------------------------------------------------------------- */

void FixRollingResistance::set_arrays(int i)
{
  npartner[i] = 0;
}

/* ----------------------------------------------------------------------
   one record per atom: count, then (tag, 3 displacements) per contact
------------------------------------------------------------------------- */

int FixRollingResistance::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = npartner[i];
  for (int p = 0; p < npartner[i]; p++) {
    buf[m++] = ubuf(partner[i][p]).d;
    for (int c = 0; c < 3; c++) buf[m++] = displacement[i][3 * p + c];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  npartner[nlocal] = static_cast<int>(buf[m++]);
  owner[nlocal] = atom->tag[nlocal];    // IDs do not change on the way
  for (int p = 0; p < npartner[nlocal]; p++) {
    partner[nlocal][p] = static_cast<tagint>(ubuf(buf[m++]).i);
    for (int c = 0; c < 3; c++) displacement[nlocal][3 * p + c] = buf[m++];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::pack_restart(int i, double *buf)
{
  return pack_restart_record(this, i, buf);
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::unpack_restart(int nlocal, int nth)
{
  unpack_exchange(nlocal, peratom_restart_values(atom, nlocal, nth));
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::size_restart(int i)
{
  return 2 + 4 * npartner[i];
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::maxsize_restart()
{
  return 2 + 4 * MAXTOUCH;
}

/* ---------------------------------------------------------------------- */

double FixRollingResistance::memory_usage()
{
  return static_cast<double>(atom->nmax) *
      (sizeof(int) + sizeof(tagint) + MAXTOUCH * (sizeof(tagint) + 3 * sizeof(double)));
}
