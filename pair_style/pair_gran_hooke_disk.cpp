/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   The paper's contact law (Eqs. 3-5) for disks, in the plane:
     F_n = kn delta - gamman v_n                         (Eq. 3)
     D_t += v_t dt,  F_t = -kt D_t - gammat v_t           (Eq. 4)
     |F_t| <= mu |F_n|                                    (Eq. 5)
   with LAMMPS's conventions, so that it agrees with pair granular `hooke
   KN GN tangential linear_history KT GT/GN MU damping velocity` to rounding:
   the spring is turned into the current tangent line keeping its length;
   when the cap acts the spring is reset to -(F_t + gammat v_t)/kt, so that
   it keeps the dashpot's share (`slip lammps`, the default; `slip paper`
   resets it to -F_t/kt, the paper's rule; `slip activation` with `slip_time
   TAU` relaxes it instead, Eq. 13); a new contact whose dashpot alone exceeds
   the cap carries no tangential force; at set-up the springs neither
   advance nor slip (a set-up changes no state, however often it is
   repeated); the torque arm is the distance to the middle of the overlap.

   Why its own style: pair granular evaluates a general 3D model through
   sub-model objects and a neighbour-history fix; this loop does the 2D law
   alone, on springs laid out in the order of the neighbour list, which it
   streams through, in batches of touching contacts whose law is one
   vectorised loop (also compiled for AVX2 and AVX-512: vector_clones.h). Each disk keeps its own copy of its contacts' springs
   (fix DISK_HISTORY) for moves between ranks and restart files; the copies
   are brought up to date only when something reads or moves them (the
   first per-disk call of the fix, single()), not at every step: writing
   the other disk's copy at every step costs an L2 miss per contact once
   the disks outgrow the cache.
   Newton pair off: a contact with a ghost disk is computed by both ranks,
   each keeping its own disk's copy of the spring; the two copies stay
   equal and opposite because every operation below changes sign exactly
   when the two disks swap.
------------------------------------------------------------------------- */

#include "pair_gran_hooke_disk.h"

#include "atom.h"
#include "comm.h"
#include "contact_slider.h"
#include "domain.h"
#include "error.h"
#include "fix_disk_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "vector_clones.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

static const char HISTORY_ID[] = "GRANACOUSTICS_DISK_HISTORY";
// single(): the tangential force (x, y, z) and its magnitude, as pair granular's first four,
// then how far the contact is into sliding (1 at the cap; |D_t| / D_c under Eq. 13)
static constexpr int SINGLE_EXTRA = 5;
static int SLIP_RATIO_INDEX = 4;
static const char *const ROLLING_NAMES[] = {"k", "gamma", "mu"};
// restart files: kn gamman kt gammat mu, the slip rule (its SlipRule value) and its time,
// the rolling resistance's k, gamma and mu (files from before it hold the first 5 or 7)
static constexpr int RESTART_VALUES = 10;

namespace {
// one touching contact in the frame of disk i: the normal n (from j to i), the overlap,
// the tangential velocity of the contact points and F_n (Eq. 3)
struct Contact {
  double nx, ny, delta, vtx, vty, fn;
};

inline Contact contact(double dx, double dy, double r, double radi, double radj, double vrx, double vry, double wi,
                       double wj, double kn, double gamman)
{
  const double rinv = 1.0 / r;
  Contact c;
  c.nx = dx * rinv;
  c.ny = dy * rinv;
  c.delta = radi + radj - r;
  const double vn = vrx * c.nx + vry * c.ny;    // > 0 when the disks separate
  const double wr = radi * wi + radj * wj;
  c.vtx = vrx - vn * c.nx + wr * c.ny;
  c.vty = vry - vn * c.ny - wr * c.nx;
  c.fn = kn * c.delta - gamman * vn;
  return c;
}

// the force of a spring-dashpot-slider of D components from its displacement h (Eqs. 4-5,
// or 13); `advance`: h advances and slips (not at set-up, nor in single()). ACTIVATION:
// whether `slip` is Eq. 13's rule, so that the capping rules compile without it
template <bool ACTIVATION, int D>
inline void slider_force(double *h, const double *v, double k, double gamma, double cap, double dt, bool advance,
                         const ContactSlider::SlipLaw &slip, double *f)
{
  if (ACTIVATION)
    ContactSlider::spring_force<D>(h, v, k, gamma, cap, dt, advance, slip, f);
  else
    ContactSlider::capped_spring_force<D>(h, v, k, gamma, cap, dt, advance, slip.rule, f);
}

// the tangential force of one contact from its spring h, turned onto the tangent line first
// when it advances
struct Tangential {
  double fx, fy;
};

template <bool ACTIVATION>
inline Tangential tangential_force(double *h, double nx, double ny, double vtx, double vty, double cap, double kt,
                                   double gammat, double dt, bool advance, const ContactSlider::SlipLaw &slip)
{
  const double n[2] = {nx, ny}, v[2] = {vtx, vty};
  if (advance) ContactSlider::turn_into_plane<2>(h, n, kt, cap);
  double f[2];
  slider_force<ACTIVATION, 2>(h, v, kt, gammat, cap, dt, advance, slip, f);
  return {f[0], f[1]};
}

// weak rolling resistance in the plane (LAMMPS's `rolling sds`): the rolling velocity
// R_eff (omega_i - omega_j) z x n lies along the tangent t = (-n_y, n_x), and so does the
// displacement, turned onto the tangent line as it turns: one number s along t, of which
// the slider gives F_r t; its torque R_eff n x F_r t is R_eff F_r about z on i, the
// opposite on j. Returns R_eff F_r
template <bool ACTIVATION, bool ADVANCE>
inline double rolling_torque(double &s, double radi, double radj, double wi, double wj, double fn, double kr,
                             double gammar, double mur, double dt, const ContactSlider::SlipLaw &slip)
{
  const double reff = radi * radj / (radi + radj);
  const double vroll = reff * (wi - wj);
  double fr;
  slider_force<ACTIVATION, 1>(&s, &vroll, kr, gammar, mur * std::fabs(fn), dt, ADVANCE, slip, &fr);
  return reff * fr;
}

}    // namespace

namespace LAMMPS_NS {
// the touching contacts of a stretch of the list, gathered into arrays so that their law
// runs as one loop over them, which the compiler vectorises; the forces are added to the
// disks after it. The open pairs of the list (within the skin) cost only their distance
constexpr int BATCH = 64;
struct ContactBatch {
  int size = 0;
  int i[BATCH], j[BATCH], entry[BATCH];    // the disks and the spring's entry in the list
  // gathered: the separation, the radii, the relative velocity and the spins, the spring
  double dx[BATCH], dy[BATCH], rsq[BATCH], radi[BATCH], radj[BATCH];
  double vrx[BATCH], vry[BATCH], wi[BATCH], wj[BATCH], hx[BATCH], hy[BATCH], roll[BATCH];
  // computed: the force on i and the torques on i and on j
  double fx[BATCH], fy[BATCH], tzi[BATCH], tzj[BATCH];
};

struct ContactLaw {
  double kn, gamman, kt, gammat, mu, kr, gammar, mur, dt;
  ContactSlider::SlipLaw slip;
};
}    // namespace LAMMPS_NS

// contact c's force on i, F_n n + F_t, and the torques on both disks from F_t
static inline __attribute__((always_inline)) void store_forces(ContactBatch &b, int c, double fn, double nx, double ny,
                                                               double delta, double ftx, double fty)
{
  b.fx[c] = fn * nx + ftx;
  b.fy[c] = fn * ny + fty;
  // both disks turn the same way: the force on j is opposite, and so is its arm
  const double tz = ny * ftx - nx * fty;
  b.tzi[c] = (b.radi[c] - 0.5 * delta) * tz;
  b.tzj[c] = (b.radj[c] - 0.5 * delta) * tz;
}

// ADVANCE: whether the springs advance and slip (not at set-up); ROLLING: with rolling
// resistance; constants, so that the loop vectorises
template <bool ACTIVATION, bool ADVANCE, bool ROLLING>
static inline __attribute__((always_inline)) void evaluate(ContactBatch &b, const ContactLaw &law)
{
  for (int c = 0; c < b.size; c++) {
    const Contact k = contact(b.dx[c], b.dy[c], std::sqrt(b.rsq[c]), b.radi[c], b.radj[c], b.vrx[c], b.vry[c], b.wi[c],
                              b.wj[c], law.kn, law.gamman);
    double h[2] = {b.hx[c], b.hy[c]};
    const Tangential fs = tangential_force<ACTIVATION>(h, k.nx, k.ny, k.vtx, k.vty, law.mu * std::fabs(k.fn), law.kt,
                                                       law.gammat, law.dt, ADVANCE, law.slip);
    b.hx[c] = h[0];
    b.hy[c] = h[1];
    store_forces(b, c, k.fn, k.nx, k.ny, k.delta, fs.fx, fs.fy);
    if (ROLLING) {
      const double rolling = rolling_torque<ACTIVATION, ADVANCE>(b.roll[c], b.radi[c], b.radj[c], b.wi[c], b.wj[c],
                                                                 k.fn, law.kr, law.gammar, law.mur, law.dt, law.slip);
      b.tzi[c] += rolling;
      b.tzj[c] -= rolling;
    }
  }
}

// a step of a capping rule, what almost every step runs, without and with rolling resistance
GRANACOUSTICS_VECTOR_CLONES static void evaluate_capped_step(ContactBatch &b, const ContactLaw &law)
{
  evaluate<false, true, false>(b, law);
}

GRANACOUSTICS_VECTOR_CLONES static void evaluate_capped_rolling_step(ContactBatch &b, const ContactLaw &law)
{
  evaluate<false, true, true>(b, law);
}

// a step of slip activation (Eq. 13) without rolling resistance, the operations of evaluate
// in three loops, so that the two around the relaxation (an exponential, only for springs
// beyond D_c) vectorise: the contacts and their springs advanced, each spring's relaxation,
// then the forces
GRANACOUSTICS_VECTOR_CLONES static void evaluate_activation_step(ContactBatch &b, const ContactLaw &law)
{
  double nx[BATCH], ny[BATCH], fn[BATCH], delta[BATCH];
  double startx[BATCH], starty[BATCH], before[BATCH], after[BATCH], scale[BATCH];
  for (int c = 0; c < b.size; c++) {
    const Contact k = contact(b.dx[c], b.dy[c], std::sqrt(b.rsq[c]), b.radi[c], b.radj[c], b.vrx[c], b.vry[c], b.wi[c],
                              b.wj[c], law.kn, law.gamman);
    const double n[2] = {k.nx, k.ny};
    double h[2] = {b.hx[c], b.hy[c]};
    ContactSlider::turn_into_plane<2>(h, n, law.kt, law.mu * std::fabs(k.fn));
    startx[c] = h[0];
    starty[c] = h[1];
    before[c] = std::sqrt(ContactSlider::dot<2>(h, h));
    h[0] += k.vtx * law.dt;
    h[1] += k.vty * law.dt;
    after[c] = std::sqrt(ContactSlider::dot<2>(h, h));
    b.hx[c] = h[0];
    b.hy[c] = h[1];
    nx[c] = k.nx;
    ny[c] = k.ny;
    fn[c] = k.fn;
    delta[c] = k.delta;
  }
  for (int c = 0; c < b.size; c++)
    scale[c] =
        ContactSlider::activation_scale(before[c], after[c], law.mu * std::fabs(fn[c]) / law.kt, law.slip.time, law.dt);
  for (int c = 0; c < b.size; c++) {
    const double hx = b.hx[c] * scale[c], hy = b.hy[c] * scale[c];
    // F_t = -k_t h - gamma_t dh/dt, dh/dt the step's mean rate (ContactSlider::spring_force)
    const double fsx = -law.kt * hx - law.gammat * ((hx - startx[c]) / law.dt);
    const double fsy = -law.kt * hy - law.gammat * ((hy - starty[c]) / law.dt);
    b.hx[c] = hx;
    b.hy[c] = hy;
    store_forces(b, c, fn[c], nx[c], ny[c], delta[c], fsx, fsy);
  }
}

// any other law or set-up
template <bool ROLLING> static void evaluate_any(ContactBatch &b, const ContactLaw &law, bool advance)
{
  if (law.slip.rule == ContactSlider::SlipRule::ACTIVATION && advance && !ROLLING)
    evaluate_activation_step(b, law);
  else if (law.slip.rule == ContactSlider::SlipRule::ACTIVATION)
    advance ? evaluate<true, true, ROLLING>(b, law) : evaluate<true, false, ROLLING>(b, law);
  else if (!advance)
    evaluate<false, false, ROLLING>(b, law);
  else
    ROLLING ? evaluate_capped_rolling_step(b, law) : evaluate_capped_step(b, law);
}

/* ---------------------------------------------------------------------- */

PairGranHookeDisk::PairGranHookeDisk(LAMMPS *lmp) :
    Pair(lmp), kn(-1.0), gamman(-1.0), kt(-1.0), gammat(-1.0), mu(-1.0), kr(0.0), gammar(0.0), mur(0.0), rolling(false),
    maxradius(0.0), history(nullptr), history_lost(false), springs(nullptr), rolls(nullptr), pending(false),
    offset(nullptr), own(nullptr), mirror(nullptr), partner_slot(nullptr), mapped_nlocal(0), maxlocal(0), maxpairs(0),
    new_partners(nullptr)
{
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  restartinfo = 1;
  one_coeff = 1;
  single_extra = SINGLE_EXTRA;
  svector = new double[SINGLE_EXTRA];
}

/* ---------------------------------------------------------------------- */

PairGranHookeDisk::~PairGranHookeDisk()
{
  if (copymode) return;
  delete[] svector;
  svector = nullptr;
  if (history) {
    history->pair = nullptr;
    modify->delete_fix(HISTORY_ID);
  }
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  memory->destroy(springs);
  memory->destroy(rolls);
  memory->destroy(offset);
  memory->destroy(own);
  memory->destroy(mirror);
  memory->destroy(partner_slot);
  memory->destroy(new_partners);
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::settings(int narg, char **arg)
{
  double *targets[] = {&kn, &gamman, &kt, &gammat, &mu};
  const char *names[] = {"kn", "gamman", "kt", "gammat", "mu"};
  for (double *target : targets) *target = -1.0;
  slip = ContactSlider::SlipLaw();
  kr = gammar = mur = 0.0;

  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "rolling") == 0) {
      if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, "pair gran/hooke/disk rolling", error);
      double *rolling_targets[] = {&kr, &gammar, &mur};
      for (int k = 0; k < 3; k++) {
        *rolling_targets[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
        if (*rolling_targets[k] < 0.0)
          error->all(FLERR, "Pair gran/hooke/disk rolling {} must be >= 0, got {}", ROLLING_NAMES[k],
                     *rolling_targets[k]);
      }
      iarg += 4;
      continue;
    }
    if (strcmp(arg[iarg], "slip") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair gran/hooke/disk slip", error);
      if (!ContactSlider::parse_slip_rule(arg[iarg + 1], slip.rule))
        error->all(FLERR, "Pair gran/hooke/disk slip must be lammps, paper or activation, got {}", arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    if (strcmp(arg[iarg], "slip_time") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair gran/hooke/disk slip_time", error);
      slip.time = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (slip.time < 0.0) error->all(FLERR, "Pair gran/hooke/disk slip_time must be >= 0, got {}", slip.time);
      iarg += 2;
      continue;
    }
    int which = -1;
    for (int k = 0; k < 5; k++)
      if (strcmp(arg[iarg], names[k]) == 0) which = k;
    if (which < 0) error->all(FLERR, "Unknown pair gran/hooke/disk keyword: {}", arg[iarg]);
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, fmt::format("pair gran/hooke/disk {}", arg[iarg]), error);
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (value < 0.0) error->all(FLERR, "Pair gran/hooke/disk {} must be >= 0, got {}", names[which], value);
    *targets[which] = value;
    iarg += 2;
  }
  for (int k = 0; k < 5; k++)
    if (*targets[k] < 0.0) error->all(FLERR, "Pair gran/hooke/disk requires the keyword {}", names[k]);
  if (const char *problem = ContactSlider::slip_law_problem(slip, kt))
    error->all(FLERR, "Pair gran/hooke/disk: {} (slip_time {}, kt {})", problem, slip.time, kt);
  rolling = kr > 0.0 || gammar > 0.0;
  if (const char *problem = rolling ? ContactSlider::slip_law_problem(slip, kr) : nullptr)
    error->all(FLERR, "Pair gran/hooke/disk rolling: {} (slip_time {}, k {})", problem, slip.time, kr);
  // a new pair_style command after an unfix of the springs starts without them
  history_lost = false;
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::coeff(int narg, char **arg)
{
  if (narg != 2) error->all(FLERR, "Pair gran/hooke/disk takes its law in pair_style: use pair_coeff * *");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) setflag[i][j] = 1;
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::init_style()
{
  if (domain->dimension != 2) error->all(FLERR, "Pair gran/hooke/disk requires dimension 2");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Pair gran/hooke/disk requires atom style sphere");
  if (comm->ghost_velocity == 0) error->all(FLERR, "Pair gran/hooke/disk requires comm_modify vel yes");
  if (force->newton_pair) error->all(FLERR, "Pair gran/hooke/disk requires newton pair off");
  // springs are keyed by the partner's ID
  if (atom->tag_enable == 0) error->all(FLERR, "Pair gran/hooke/disk requires atom IDs (atom_modify id yes)");
  if (history_lost)
    error->all(FLERR,
               "Pair gran/hooke/disk: its springs were deleted with unfix {}; issue pair_style "
               "gran/hooke/disk again to go on without them",
               HISTORY_ID);

  neighbor->add_request(this, NeighConst::REQ_SIZE);

  Fix *fix = modify->get_fix_by_id(HISTORY_ID);
  if (fix == nullptr) fix = modify->add_fix(fmt::format("{} all DISK_HISTORY", HISTORY_ID));
  if (strcmp(fix->style, "DISK_HISTORY") != 0)
    error->all(FLERR, "Fix ID {} is reserved for pair gran/hooke/disk", HISTORY_ID);
  history = dynamic_cast<FixDiskHistory *>(fix);
  history->pair = this;

  // the largest disk sets the cutoff (the neighbour list then uses each pair's radii)
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++) local = MAX(local, atom->radius[i]);
  MPI_Allreduce(&local, &maxradius, 1, MPI_DOUBLE, MPI_MAX, world);
}

/* ---------------------------------------------------------------------- */

double PairGranHookeDisk::init_one(int /*i*/, int /*j*/)
{
  return 2.0 * maxradius;
}

/* ----------------------------------------------------------------------
   write the springs of the last list back to both disks of each contact;
   valid until a disk moves in memory, which only happens after the fix has
   called this (its copy_arrays, pack_exchange)
------------------------------------------------------------------------- */

void PairGranHookeDisk::store_history()
{
  if (!pending) return;
  double **spring = history->springs.values;
  double **roll = history->rolls.values;
  for (int a = 0; a < mapped_nlocal; a++) {
    const double *mine = &springs[2 * offset[a]];
    for (int s = 0; s < 2 * own[a]; s++) spring[a][s] = mine[s];
    for (int s = 0; s < own[a]; s++) roll[a][s] = rolls[offset[a] + s];
  }
  const int pairs = mapped_nlocal > 0 ? offset[mapped_nlocal - 1] + own[mapped_nlocal - 1] : 0;
  for (int k = 0; k < pairs; k++) {
    if (mirror[k] < 0) continue;
    double *copy = &spring[mirror[k]][2 * partner_slot[k]];
    copy[0] = -springs[2 * k];
    copy[1] = -springs[2 * k + 1];
    // along the other disk's tangent, -t: the same displacement
    roll[mirror[k]][partner_slot[k]] = -rolls[k];
  }
  pending = false;
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::forget_history()
{
  history = nullptr;
  history_lost = true;
  pending = false;
}

/* ----------------------------------------------------------------------
   lay each disk's store out in the order of the new half list: its own
   entries first, then the entries of other owned disks in which it is j;
   springs carried over by partner tag, zero for a pair not seen before;
   then copy the own entries into the list-ordered springs
------------------------------------------------------------------------- */

void PairGranHookeDisk::map_history()
{
  // the disks have not moved since the last force computation, or the fix stored them
  store_history();
  std::vector<int> count(atom->nlocal, 0);
  lay_out_entries(count);
  list_partners(count);
  carry_springs(count);
  mapped_nlocal = atom->nlocal;
}

/* ----------------------------------------------------------------------
   each disk's own entries (its half-list neighbours) and where they start,
   in the order of atom indices, so that store_history needs no list; a disk
   outside the list (neigh_modify include, pair hybrid) has none
------------------------------------------------------------------------- */

void PairGranHookeDisk::lay_out_entries(std::vector<int> &count)
{
  const int nlocal = atom->nlocal;
  if (nlocal > maxlocal) {
    maxlocal = atom->nmax;
    memory->destroy(offset);
    memory->destroy(own);
    memory->destroy(new_partners);
    memory->create(offset, maxlocal, "pair:offset");
    memory->create(own, maxlocal, "pair:own");
    memory->create(new_partners, static_cast<bigint>(maxlocal) * FixDiskHistory::CAPACITY, "pair:new_partners");
  }
  for (int a = 0; a < nlocal; a++) own[a] = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    own[i] = count[i] = list->numneigh[i];
    if (own[i] > FixDiskHistory::CAPACITY) too_many_neighbours(i);
  }
  int pairs = 0;
  for (int a = 0; a < nlocal; a++) {
    offset[a] = pairs;
    pairs += own[a];
  }
  if (pairs > maxpairs) {
    maxpairs = pairs;
    memory->destroy(springs);
    memory->destroy(rolls);
    memory->destroy(mirror);
    memory->destroy(partner_slot);
    memory->create(springs, 2 * maxpairs, "pair:springs");
    memory->create(rolls, maxpairs, "pair:rolls");
    memory->create(mirror, maxpairs, "pair:mirror");
    memory->create(partner_slot, maxpairs, "pair:partner_slot");
  }
}

/* ----------------------------------------------------------------------
   every disk's partners in the new order: its own entries, then those of
   other owned disks in which it is j (where their mirror copy goes)
------------------------------------------------------------------------- */

void PairGranHookeDisk::list_partners(std::vector<int> &count)
{
  constexpr int capacity = FixDiskHistory::CAPACITY;
  const tagint *tag = atom->tag;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    tagint *mine = &new_partners[static_cast<bigint>(i) * capacity];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int k = offset[i] + jj;
      mine[jj] = tag[j];
      mirror[k] = -1;
      if (j < atom->nlocal) {
        const int slot = count[j]++;
        if (slot >= capacity) too_many_neighbours(j);
        new_partners[static_cast<bigint>(j) * capacity + slot] = tag[i];
        mirror[k] = j;
        partner_slot[k] = slot;
      }
    }
  }
}

/* ----------------------------------------------------------------------
   springs carried over by partner ID into the new order (zero for a pair
   not seen before), and each disk's own entries into the list-ordered array
------------------------------------------------------------------------- */

void PairGranHookeDisk::carry_springs(const std::vector<int> &count)
{
  PartnerHistory<2, FixDiskHistory::CAPACITY> &store = history->springs;
  PartnerHistory<1, FixDiskHistory::CAPACITY> &roll_store = history->rolls;
  double carried[2 * FixDiskHistory::CAPACITY], carried_rolls[FixDiskHistory::CAPACITY];
  for (int a = 0; a < atom->nlocal; a++) {
    const tagint *wanted = &new_partners[static_cast<bigint>(a) * FixDiskHistory::CAPACITY];
    for (int s = 0; s < count[a]; s++) {
      const double *old = store.find(a, wanted[s]);
      carried[2 * s] = old ? old[0] : 0.0;
      carried[2 * s + 1] = old ? old[1] : 0.0;
      const double *old_roll = roll_store.find(a, wanted[s]);
      carried_rolls[s] = old_roll ? old_roll[0] : 0.0;
    }
    store.assign(a, atom->tag[a], count[a], wanted, carried);
    roll_store.assign(a, atom->tag[a], count[a], wanted, carried_rolls);
    for (int s = 0; s < 2 * own[a]; s++) springs[2 * offset[a] + s] = carried[s];
    for (int s = 0; s < own[a]; s++) rolls[offset[a] + s] = carried_rolls[s];
  }
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::too_many_neighbours(int a)
{
  error->one(FLERR, "Pair gran/hooke/disk: disk {} has more than {} neighbours; use a smaller neighbor skin",
             atom->tag[a], FixDiskHistory::CAPACITY);
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // the loops for what the scene and the step ask for: rolling resistance, the virial
  if (rolling)
    evflag ? eval<true, true>() : eval<true, false>();
  else
    evflag ? eval<false, true>() : eval<false, false>();
  pending = true;
}

template <bool ROLLING, bool EVFLAG> void PairGranHookeDisk::eval()
{
  // LAMMPS's per-atom arrays are contiguous, 3 values per atom: one load per value
  const double *x = atom->x[0];
  const double *v = atom->v[0];
  const double *omega = atom->omega[0];
  const double *radius = atom->radius;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const ContactLaw law{kn, gamman, kt, gammat, mu, kr, gammar, mur, update->dt, slip};

  ContactBatch batch;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[3 * i], yi = x[3 * i + 1];
    const double vxi = v[3 * i], vyi = v[3 * i + 1], wi = omega[3 * i + 2];
    const double radi = radius[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const int first = offset[i];    // disk i's entries: first + jj
    double *hi = &springs[2 * first];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xi - x[3 * j];
      const double dy = yi - x[3 * j + 1];
      const double rsq = dx * dx + dy * dy;
      const double radj = radius[j];
      const double radsum = radi + radj;
      if (rsq >= radsum * radsum) {
        // an open pair forgets its spring (read, write rarely)
        double *h = &hi[2 * jj];
        if (h[0] != 0.0 || h[1] != 0.0) h[0] = h[1] = 0.0;
        if (ROLLING && rolls[first + jj] != 0.0) rolls[first + jj] = 0.0;
        continue;
      }
      const int c = batch.size++;
      batch.i[c] = i;
      batch.j[c] = j;
      batch.entry[c] = first + jj;
      batch.dx[c] = dx;
      batch.dy[c] = dy;
      batch.rsq[c] = rsq;
      batch.radi[c] = radi;
      batch.radj[c] = radj;
      batch.vrx[c] = vxi - v[3 * j];
      batch.vry[c] = vyi - v[3 * j + 1];
      batch.wi[c] = wi;
      batch.wj[c] = omega[3 * j + 2];
      batch.hx[c] = hi[2 * jj];
      batch.hy[c] = hi[2 * jj + 1];
      if (ROLLING) batch.roll[c] = rolls[first + jj];
      if (batch.size == BATCH) apply_batch<ROLLING, EVFLAG>(batch, law);
    }
  }
  apply_batch<ROLLING, EVFLAG>(batch, law);
}

/* ----------------------------------------------------------------------
   the law of a batch of contacts, then their forces and torques on both
   disks (on j if it is owned: newton pair off) and their springs back
------------------------------------------------------------------------- */

template <bool ROLLING, bool EVFLAG> void PairGranHookeDisk::apply_batch(ContactBatch &batch, const ContactLaw &law)
{
  // set-up recomputes forces without advancing or slipping the springs, as LAMMPS's granular styles
  evaluate_any<ROLLING>(batch, law, update->setupflag == 0);
  double *f = atom->f[0];
  double *torque = atom->torque[0];
  const int nlocal = atom->nlocal;
  for (int c = 0; c < batch.size; c++) {
    const int i = batch.i[c], j = batch.j[c];
    const double fx = batch.fx[c], fy = batch.fy[c];
    f[3 * i] += fx;
    f[3 * i + 1] += fy;
    torque[3 * i + 2] += batch.tzi[c];
    if (j < nlocal) {
      f[3 * j] -= fx;
      f[3 * j + 1] -= fy;
      torque[3 * j + 2] += batch.tzj[c];
    }
    springs[2 * batch.entry[c]] = batch.hx[c];
    springs[2 * batch.entry[c] + 1] = batch.hy[c];
    if (ROLLING) rolls[batch.entry[c]] = batch.roll[c];
    if (EVFLAG) ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fx, fy, 0.0, batch.dx[c], batch.dy[c], 0.0);
  }
  batch.size = 0;
}

/* ----------------------------------------------------------------------
   F_n / r in fforce (damping included) and the capped tangential force in
   svector, from the spring as it is: the springs are not touched
------------------------------------------------------------------------- */

double PairGranHookeDisk::single(int i, int j, int /*itype*/, int /*jtype*/, double rsq, double /*factor_coul*/,
                                 double /*factor_lj*/, double &fforce)
{
  for (int k = 0; k < SINGLE_EXTRA; k++) svector[k] = 0.0;
  fforce = 0.0;
  const double radsum = atom->radius[i] + atom->radius[j];
  if (rsq >= radsum * radsum) return 0.0;

  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  const double r = std::sqrt(rsq);
  const Contact c = contact(x[i][0] - x[j][0], x[i][1] - x[j][1], r, atom->radius[i], atom->radius[j],
                            v[i][0] - v[j][0], v[i][1] - v[j][1], omega[i][2], omega[j][2], kn, gamman);

  store_history();
  const double *stored = history->springs.find(i, atom->tag[j]);
  double h[2] = {stored ? stored[0] : 0.0, stored ? stored[1] : 0.0};
  const Tangential fs =
      tangential_force<true>(h, c.nx, c.ny, c.vtx, c.vty, mu * std::fabs(c.fn), kt, gammat, 0.0, false, slip);

  fforce = c.fn / r;
  svector[0] = fs.fx;
  svector[1] = fs.fy;
  svector[3] = std::sqrt(fs.fx * fs.fx + fs.fy * fs.fy);
  const double cap = mu * std::fabs(c.fn);
  const double load =
      slip.rule == ContactSlider::SlipRule::ACTIVATION ? kt * std::sqrt(h[0] * h[0] + h[1] * h[1]) : svector[3];
  // without a cap (F_n = 0) any tangential load slides, as |F_t| >= mu |F_n| says
  svector[SLIP_RATIO_INDEX] = cap > 0.0 ? load / cap : 1.0;
  return 0.0;
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) fwrite(&setflag[i][j], sizeof(int), 1, fp);
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (comm->me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
    }
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::write_restart_settings(FILE *fp)
{
  // a negative count first (the law's first value, kn, is >= 0): files written before the
  // slip rule was a keyword hold the five numbers of the law alone
  const double law[RESTART_VALUES + 1] = {-static_cast<double>(RESTART_VALUES), kn,        gamman, kt,     gammat, mu,
                                          static_cast<double>(slip.rule),       slip.time, kr,     gammar, mur};
  fwrite(law, sizeof(double), RESTART_VALUES + 1, fp);
}

/* ---------------------------------------------------------------------- */

void PairGranHookeDisk::read_restart_settings(FILE *fp)
{
  double law[RESTART_VALUES + 1] = {0.0};
  int count = 5;    // the law alone, with LAMMPS's slip rule
  if (comm->me == 0) {
    utils::sfread(FLERR, law, sizeof(double), 1, fp, nullptr, error);
    const int skip = law[0] < 0.0 ? 1 : 0;
    if (skip) count = static_cast<int>(-law[0]);
    if (count != 5 && count != 7 && count != RESTART_VALUES)
      error->one(FLERR, "Pair gran/hooke/disk: restart file holds {} values of the law, expected 5, 7 or {}", count,
                 RESTART_VALUES);
    utils::sfread(FLERR, law + 1, sizeof(double), count - 1 + skip, fp, nullptr, error);
    if (skip)
      for (int k = 0; k < count; k++) law[k] = law[k + 1];
  }
  MPI_Bcast(law, RESTART_VALUES, MPI_DOUBLE, 0, world);
  kn = law[0];
  gamman = law[1];
  kt = law[2];
  gammat = law[3];
  mu = law[4];
  slip.rule = static_cast<ContactSlider::SlipRule>(static_cast<int>(law[5]));
  slip.time = law[6];
  kr = law[7];
  gammar = law[8];
  mur = law[9];
  rolling = kr > 0.0 || gammar > 0.0;
}

/* ----------------------------------------------------------------------
   single_slip_ratio: the index of single()'s extra value that says how far a
   contact is into sliding (fix sliding/contacts counts those at 1)
------------------------------------------------------------------------- */

void *PairGranHookeDisk::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "single_slip_ratio") == 0) return &SLIP_RATIO_INDEX;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairGranHookeDisk::memory_usage()
{
  return static_cast<double>(maxlocal) * (2 * sizeof(int) + FixDiskHistory::CAPACITY * sizeof(tagint)) +
      static_cast<double>(maxpairs) * (3 * sizeof(double) + 2 * sizeof(int));
}
