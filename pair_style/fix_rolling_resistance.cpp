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
#include "contact_slider.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "peratom_restart.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static inline void cross3(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* ---------------------------------------------------------------------- */

FixRollingResistance::FixRollingResistance(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), kn(-1.0), gamman(-1.0), k(-1.0), gamma(-1.0), mu(-1.0), list(nullptr), list_builds(-1)
{
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix rolling/resistance requires atom style sphere");

  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, fmt::format("fix rolling/resistance {}", arg[iarg]), error);
    if (strcmp(arg[iarg], "slip") == 0) {
      if (!ContactSlider::parse_slip_rule(arg[iarg + 1], slip.rule))
        error->all(FLERR, "Fix rolling/resistance slip must be lammps, paper or activation, got {}", arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (value < 0.0) error->all(FLERR, "Fix rolling/resistance {} must be >= 0, got {}", arg[iarg], value);
    if (strcmp(arg[iarg], "kn") == 0)
      kn = value;
    else if (strcmp(arg[iarg], "gamman") == 0)
      gamman = value;
    else if (strcmp(arg[iarg], "k") == 0)
      k = value;
    else if (strcmp(arg[iarg], "gamma") == 0)
      gamma = value;
    else if (strcmp(arg[iarg], "mu") == 0)
      mu = value;
    else if (strcmp(arg[iarg], "slip_time") == 0)
      slip.time = value;
    else
      error->all(FLERR, "Unknown fix rolling/resistance keyword: {}", arg[iarg]);
    iarg += 2;
  }
  if (kn < 0.0 || gamman < 0.0 || k < 0.0 || gamma < 0.0 || mu < 0.0)
    error->all(FLERR, "Fix rolling/resistance requires the keywords kn, gamman, k, gamma and mu");
  if (const char *problem = ContactSlider::slip_law_problem(slip, k))
    error->all(FLERR, "Fix rolling/resistance: {}", problem);

  restart_peratom = 1;
  maxexchange = contacts.MAXRECORD;
  create_attribute = 1;
  stores_ids = 1;    // partners by ID: reset_atoms id would scramble them
  FixRollingResistance::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) contacts.clear(i, atom->tag[i]);
}

/* ---------------------------------------------------------------------- */

FixRollingResistance::~FixRollingResistance()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  contacts.destroy(memory);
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
    error->all(FLERR,
               "Fix rolling/resistance requires pair style gran/hooke/disk, or granular with "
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
  contacts.check_owners(lmp, atom->nlocal, atom->tag, "Fix rolling/resistance");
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
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *mask = atom->mask;
  tagint touching[MAXTOUCH];
  double displacements[3 * MAXTOUCH];

  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *jlist = list->firstneigh[i];
    int ntouch = 0;
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      const double dx[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double radsum = radius[i] + radius[j];
      if (ContactSlider::dot<3>(dx, dx) >= radsum * radsum) continue;
      if (ntouch == MAXTOUCH)
        error->one(FLERR, "Fix rolling/resistance: atom {} has more than {} contacts", tag[i], MAXTOUCH);
      double *xi = &displacements[3 * ntouch];
      const double *stored = contacts.find(i, tag[j]);
      for (int c = 0; c < 3; c++) xi[c] = stored ? stored[c] : 0.0;    // zero for a new contact
      roll(i, j, dx, xi, advance);
      touching[ntouch++] = tag[j];
    }
    // a contact that opened forgets its displacement
    if (advance) contacts.assign(i, tag[i], ntouch, touching, displacements);
  }
}

/* ----------------------------------------------------------------------
   one touching contact of disk i with j (dx from j to i): its rolling
   displacement xi advanced and capped, its torque added to disk i
------------------------------------------------------------------------- */

void FixRollingResistance::roll(int i, int j, const double *dx, double *xi, bool advance)
{
  double **v = atom->v;
  double **omega = atom->omega;
  const double *radius = atom->radius;
  const double radsum = radius[i] + radius[j];
  const double r = std::sqrt(ContactSlider::dot<3>(dx, dx));
  const double n[3] = {dx[0] / r, dx[1] / r, dx[2] / r};
  // Eq. 3 as pair granular computes it: v_n > 0 when the disks separate
  const double vr[3] = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
  const double cap = mu * std::fabs(kn * (radsum - r) - gamman * ContactSlider::dot<3>(vr, n));
  const double reff = radius[i] * radius[j] / radsum;
  const double relrot[3] = {omega[i][0] - omega[j][0], omega[i][1] - omega[j][1], omega[i][2] - omega[j][2]};
  double vroll[3];
  cross3(relrot, n, vroll);
  for (double &c : vroll) c *= reff;

  if (advance) ContactSlider::turn_into_plane<3>(xi, n, k, cap);
  double fr[3];
  ContactSlider::spring_force<3>(xi, vroll, k, gamma, cap, update->dt, advance, slip, fr);
  double rolling_torque[3];
  cross3(n, fr, rolling_torque);
  for (int c = 0; c < 3; c++) atom->torque[i][c] += reff * rolling_torque[c];
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::grow_arrays(int nmax)
{
  contacts.grow(memory, nmax, "rolling/resistance");
}

/* ---------------------------------------------------------------------- */

void FixRollingResistance::copy_arrays(int i, int j, int /*delflag*/)
{
  contacts.copy(i, j);
}

/* ----------------------------------------------------------------------
   an atom created during a run has no contacts yet
------------------------------------------------------------------------- */

void FixRollingResistance::set_arrays(int i)
{
  contacts.clear(i, 0);
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::pack_exchange(int i, double *buf)
{
  return contacts.pack(i, buf);
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::unpack_exchange(int nlocal, double *buf)
{
  return contacts.unpack(nlocal, buf, atom->tag[nlocal]);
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
  return 1 + contacts.record_size(i);
}

/* ---------------------------------------------------------------------- */

int FixRollingResistance::maxsize_restart()
{
  return 1 + contacts.MAXRECORD;
}

/* ---------------------------------------------------------------------- */

double FixRollingResistance::memory_usage()
{
  return atom->nmax * contacts.bytes_per_atom();
}
