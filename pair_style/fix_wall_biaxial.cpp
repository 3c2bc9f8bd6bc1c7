/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Four planar walls bounding a 2D packing (paper Sec. 2.1, 2.7). A wall is
   fixed, moves at an imposed velocity, or moves by Newton's law under a
   pressure times its current length plus the force of the grains. Each
   wall has its own linear spring-dashpot contact law with the grains:
     F_n = kn delta + gamman d(delta)/dt      (gamman absolute, force/velocity)
   and, when mu > 0, a tangential spring with history, capped at mu |F_n|
   (contact_slider.h: the law and slip rule of the grain contacts). Walls
   do not move along themselves.

   Time integration is velocity Verlet, in step with the grains: half kick
   and drift in initial_integrate, contact forces in post_force (with the
   half-step velocities the pair style used), half kick in final_integrate.
------------------------------------------------------------------------- */

#include "fix_wall_biaxial.h"

#include "atom.h"
#include "comm.h"
#include "compute_schedule.h"
#include "contact_slider.h"
#include "domain.h"
#include "error.h"
#include "fix_carry_forces.h"
#include "force.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const SIDE_NAMES[FixWallBiaxial::NWALL] = {"left", "right", "bottom", "top"};

static int side_index(const char *name)
{
  for (int k = 0; k < FixWallBiaxial::NWALL; k++)
    if (strcmp(name, SIDE_NAMES[k]) == 0) return k;
  return -1;
}

/* ---------------------------------------------------------------------- */

FixWallBiaxial::FixWallBiaxial(LAMMPS *lmp, int narg, char **arg) : FixPerAtomColumns<NWALL>(lmp, narg, arg)
{
  if (domain->dimension != 2) error->all(FLERR, "Fix wall/biaxial requires a 2d simulation");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix wall/biaxial requires atom style sphere");

  int iarg = 3;
  while (iarg < narg) iarg = parse_wall(iarg, narg, arg);
  for (int k = 0; k < NWALL; k++)
    if (!walls[k].defined) error->all(FLERR, "Fix wall/biaxial needs all four walls, {} is missing", SIDE_NAMES[k]);
  if (walls[0].position >= walls[1].position || walls[2].position >= walls[3].position)
    error->all(FLERR, "Fix wall/biaxial needs left < right and bottom < top");

  vector_flag = 1;
  size_vector = NOUTPUT * NWALL;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  keep_columns();
}

/* ----------------------------------------------------------------------
   one wall's words from arg[iarg]: side coord motion [contact keywords];
   returns the index of the next side's name
------------------------------------------------------------------------- */

int FixWallBiaxial::parse_wall(int iarg, int narg, char **arg)
{
  const int k = side_index(arg[iarg]);
  if (k < 0) error->all(FLERR, "Fix wall/biaxial expected left, right, bottom or top, got {}", arg[iarg]);
  Wall &w = walls[k];
  if (w.defined) error->all(FLERR, "Fix wall/biaxial wall {} given twice", SIDE_NAMES[k]);
  w.defined = 1;
  w.axis = (k < 2) ? 0 : 1;
  w.inward = (k % 2 == 0) ? 1.0 : -1.0;
  if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, fmt::format("fix wall/biaxial {}", SIDE_NAMES[k]), error);
  w.position = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
  iarg += 2;

  const std::string motion = arg[iarg];
  auto value_or_variable = [&](const char *keyword) {
    if (iarg + 2 > narg)
      utils::missing_cmd_args(FLERR, fmt::format("fix wall/biaxial {} {}", SIDE_NAMES[k], keyword), error);
    if (utils::strmatch(arg[iarg + 1], "^v_")) {
      w.variable = arg[iarg + 1] + 2;
    } else {
      w.value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    }
    iarg += 2;
  };
  if (motion == "fixed") {
    w.motion = FIXED;
    iarg += 1;
  } else if (motion == "velocity") {
    w.motion = VELOCITY;
    value_or_variable("velocity");
  } else if (motion == "pressure") {
    w.motion = PRESSURE;
    value_or_variable("pressure");
    if (iarg + 2 > narg || strcmp(arg[iarg], "mass") != 0)
      error->all(FLERR, "Fix wall/biaxial {} pressure needs the keyword mass after the pressure", SIDE_NAMES[k]);
    w.mass = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (w.mass <= 0.0) error->all(FLERR, "Fix wall/biaxial {} mass must be > 0, got {}", SIDE_NAMES[k], w.mass);
    iarg += 2;
  } else {
    error->all(FLERR, "Fix wall/biaxial {} motion must be fixed, velocity or pressure, got {}", SIDE_NAMES[k], motion);
  }
  // contact law of this wall, up to the next side name
  while (iarg < narg && side_index(arg[iarg]) < 0) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg)
      utils::missing_cmd_args(FLERR, fmt::format("fix wall/biaxial {} {}", SIDE_NAMES[k], key), error);
    if (key == "slip") {
      if (!ContactSlider::parse_slip_rule(arg[iarg + 1], w.slip.rule))
        error->all(FLERR, "Fix wall/biaxial {} slip must be lammps, paper or activation, got {}", SIDE_NAMES[k],
                   arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (value < 0.0) error->all(FLERR, "Fix wall/biaxial {} {} must be >= 0, got {}", SIDE_NAMES[k], key, value);
    if (key == "kn")
      w.kn = value;
    else if (key == "gamman")
      w.gamman = value;
    else if (key == "mu")
      w.mu = value;
    else if (key == "kt")
      w.kt = value;
    else if (key == "gammat")
      w.gammat = value;
    else if (key == "slip_time")
      w.slip.time = value;
    else
      error->all(FLERR, "Unknown fix wall/biaxial {} keyword: {}", SIDE_NAMES[k], key);
    iarg += 2;
  }
  if (w.kn <= 0.0) error->all(FLERR, "Fix wall/biaxial {} requires kn > 0", SIDE_NAMES[k]);
  if (w.mu > 0.0 && w.kt <= 0.0) error->all(FLERR, "Fix wall/biaxial {} with mu > 0 requires kt > 0", SIDE_NAMES[k]);
  if (const char *problem = ContactSlider::slip_law_problem(w.slip, w.mu > 0.0 ? w.kt : 1.0))
    error->all(FLERR, "Fix wall/biaxial {}: {}", SIDE_NAMES[k], problem);
  return iarg;
}

/* ---------------------------------------------------------------------- */

int FixWallBiaxial::setmask()
{
  return INITIAL_INTEGRATE | POST_FORCE | FINAL_INTEGRATE;
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::init()
{
  reset_dt();
  near_valid = false;
  const auto carriers = modify->get_fix_by_style("^carry/forces$");
  carry_forces = carriers.empty() ? nullptr : dynamic_cast<FixCarryForces *>(carriers.front());
  for (int k = 0; k < NWALL; k++) {
    Wall &w = walls[k];
    if (w.variable.empty()) continue;
    w.ivariable = input->variable->find(w.variable.c_str());
    if (w.ivariable < 0)
      error->all(FLERR, "Variable {} for fix wall/biaxial {} does not exist", w.variable, SIDE_NAMES[k]);
    if (!input->variable->equalstyle(w.ivariable))
      error->all(FLERR, "Variable {} for fix wall/biaxial {} must be equal-style", w.variable, SIDE_NAMES[k]);
  }
}

/* ----------------------------------------------------------------------
   also called by the timestep command between runs, where a `run N pre no`
   calls no init()
------------------------------------------------------------------------- */

void FixWallBiaxial::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt;
}

/* ---------------------------------------------------------------------- */

double FixWallBiaxial::current_value(Wall &w)
{
  if (w.ivariable < 0) return w.value;
  modify->clearstep_compute();
  const double value = input->variable->compute_equal(w.ivariable);
  schedule_invoked_computes(modify, update->ntimestep + 1);
  return value;
}

/* ----------------------------------------------------------------------
   a side wall spans the perpendicular walls: its length follows them
------------------------------------------------------------------------- */

double FixWallBiaxial::length(int k) const
{
  return (k < 2) ? walls[3].position - walls[2].position : walls[1].position - walls[0].position;
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::setup(int /*vflag*/)
{
  // an imposed velocity holds from the start, whatever a restart file says it was
  for (auto &w : walls)
    if (w.motion == VELOCITY) w.velocity = current_value(w);
  // like pair granular, set-up recomputes forces without advancing the springs
  contact_forces(false);
  // where fix carry/forces gives the grains their last step's forces back, a pressure
  // wall keeps its own: its first half kick is the one of a run that went on
  const bool carried = carry_forces != nullptr && carry_forces->carries();
  if (!(carried && last_step_force)) pressure_forces();
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::initial_integrate(int /*vflag*/)
{
  for (auto &w : walls) {
    if (w.motion == PRESSURE) {
      w.velocity += dtf * w.total_force / w.mass;
      w.position += dtv * w.velocity;
    } else if (w.motion == VELOCITY) {
      w.velocity = current_value(w);
      w.position += dtv * w.velocity;
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::post_force(int /*vflag*/)
{
  contact_forces(true);
  pressure_forces();
  last_step_force = true;
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::pressure_forces()
{
  for (int k = 0; k < NWALL; k++) {
    Wall &w = walls[k];
    if (w.motion != PRESSURE) continue;
    // the pressure pushes the wall into the box
    w.total_force = w.grain_force + w.inward * current_value(w) * length(k);
  }
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::final_integrate()
{
  for (auto &w : walls)
    if (w.motion == PRESSURE) w.velocity += dtf * w.total_force / w.mass;
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::contact_forces(bool advance_springs)
{
  if (near_lists_stale()) build_near_lists();
  double local[3 * NWALL] = {0.0};    // force, contacts, lever sum of each wall
  for (int k = 0; k < NWALL; k++)
    for (const int i : near[k]) wall_contact(k, i, advance_springs, local);

  // every rank integrates the walls: all need the total force of all grains
  double total[3 * NWALL];
  MPI_Allreduce(local, total, 3 * NWALL, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < NWALL; k++) {
    walls[k].grain_force = total[k];
    walls[k].contacts = total[NWALL + k];
    walls[k].lever = total[2 * NWALL + k];
  }
}

/* ----------------------------------------------------------------------
   the lists hold every grain within a neighbour skin of its wall when made;
   until LAMMPS's next neighbour-list build each grain moves at most half a
   skin (LAMMPS's trigger), so a wall that has also moved at most half a skin
   touches no grain outside its list. Atoms are reordered and migrate only
   at those builds.
------------------------------------------------------------------------- */

bool FixWallBiaxial::near_lists_stale() const
{
  if (!near_valid || neighbor->ago == 0 || near_nlocal != atom->nlocal) return true;
  for (int k = 0; k < NWALL; k++)
    if (std::fabs(walls[k].position - near_made_at[k]) > 0.5 * neighbor->skin) return true;
  return false;
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::build_near_lists()
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (auto &grains : near) grains.clear();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (!std::isfinite(x[i][0]) || !std::isfinite(x[i][1]))
      error->one(FLERR, "Fix wall/biaxial: atom {} has a non-finite position", atom->tag[i]);
    for (int k = 0; k < NWALL; k++) {
      const Wall &w = walls[k];
      if (w.inward * (x[i][w.axis] - w.position) - radius[i] < neighbor->skin) near[k].push_back(i);
    }
  }
  for (int k = 0; k < NWALL; k++) near_made_at[k] = walls[k].position;
  near_nlocal = atom->nlocal;
  near_valid = true;
}

/* ----------------------------------------------------------------------
   the contact of grain i with wall k, if they touch: forces on the grain,
   the wall's sums in local (force, contacts, lever)
------------------------------------------------------------------------- */

void FixWallBiaxial::wall_contact(int k, int i, bool advance_springs, double *local)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const Wall &w = walls[k];
  const int a = w.axis, b = 1 - w.axis;
  const double overlap = radius[i] - w.inward * (x[i][a] - w.position);
  if (!(overlap > 0.0)) {
    if (std::isnan(overlap)) error->one(FLERR, "Fix wall/biaxial: atom {} has a non-finite position", atom->tag[i]);
    // most grains of the list touch no wall: read, and write only a spring to forget
    if (advance_springs && tangential[i][k] != 0.0) tangential[i][k] = 0.0;
    return;
  }
  // normal n = inward along axis a; tangent t = z x n, along axis b
  const double tangent_sign = (a == 0) ? w.inward : -w.inward;
  const double overlap_rate = -w.inward * (v[i][a] - w.velocity);
  if (!std::isfinite(overlap_rate) || !std::isfinite(omega[i][2]))
    error->one(FLERR, "Fix wall/biaxial {}: atom {} touches it with a non-finite velocity", SIDE_NAMES[k],
               atom->tag[i]);
  const double normal_force = w.kn * overlap + w.gamman * overlap_rate;
  double tangential_force = 0.0;
  if (w.mu > 0.0) {
    // velocity of the grain's contact point along t: v.t - r omega_z
    const double slip_rate = tangent_sign * v[i][b] - radius[i] * omega[i][2];
    // at a set-up the spring neither advances nor slips
    ContactSlider::spring_force<1>(&tangential[i][k], &slip_rate, w.kt, w.gammat, w.mu * std::fabs(normal_force), dtv,
                                   advance_springs, w.slip, &tangential_force);
  }
  f[i][a] += w.inward * normal_force;
  f[i][b] += tangent_sign * tangential_force;
  // the force acts at the contact point, -r n from the centre: torque -r F_t z
  torque[i][2] -= radius[i] * tangential_force;
  local[k] -= w.inward * normal_force;
  local[NWALL + k] += 1.0;
  // centre-to-wall distance times F_n: the wall contacts' share of the contact stress
  local[2 * NWALL + k] += (radius[i] - overlap) * normal_force;
}

/* ---------------------------------------------------------------------- */

double FixWallBiaxial::compute_vector(int n)
{
  const Wall &w = walls[n / NOUTPUT];
  switch (n % NOUTPUT) {
    case 0:
      return w.position;
    case 1:
      return w.velocity;
    case 2:
      return w.grain_force;
    case 3:
      return w.contacts;
    default:
      return w.lever;
  }
}

int FixWallBiaxial::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "scale_velocity") == 0) {
    if (narg < 2) utils::missing_cmd_args(FLERR, "fix_modify wall/biaxial scale_velocity", error);
    const double factor = utils::numeric(FLERR, arg[1], false, lmp);
    for (auto &w : walls)
      if (w.motion == PRESSURE) w.velocity *= factor;
    return 2;
  }
  return 0;
}

/* ----------------------------------------------------------------------
   global restart: position, velocity and total force of every wall (with
   fix carry/forces, the force gives a pressure wall its first half kick after
   a restart).
   A moving wall continues where the file has it; a fixed wall stands, at
   rest, where its command puts it. The log names every wall whose command
   and file disagree.
------------------------------------------------------------------------- */

void FixWallBiaxial::write_restart(FILE *fp)
{
  double list[1 + 3 * NWALL];
  list[0] = NWALL;
  for (int k = 0; k < NWALL; k++) {
    list[1 + 3 * k] = walls[k].position;
    list[2 + 3 * k] = walls[k].velocity;
    list[3 + 3 * k] = walls[k].total_force;
  }
  if (comm->me == 0) {
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 1 + 3 * NWALL, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixWallBiaxial::restart(char *buf)
{
  auto list = reinterpret_cast<double *>(buf);
  if (static_cast<int>(list[0]) != NWALL)
    error->all(FLERR, "Fix wall/biaxial restart data holds {} walls, expected {}", list[0], NWALL);
  for (int k = 0; k < NWALL; k++) {
    Wall &w = walls[k];
    const double stored = list[1 + 3 * k];
    if (w.motion == FIXED) {
      if (comm->me == 0 && stored != w.position)
        utils::logmesg(lmp, "Fix wall/biaxial {}: fixed at {} (the restart file has it at {})\n", SIDE_NAMES[k],
                       w.position, stored);
      w.velocity = 0.0;
      w.total_force = 0.0;
      continue;
    }
    if (comm->me == 0 && stored != w.position)
      utils::logmesg(lmp, "Fix wall/biaxial {}: continues at {} from the restart file (the command gives {})\n",
                     SIDE_NAMES[k], stored, w.position);
    w.position = stored;
    w.velocity = list[2 + 3 * k];
    w.total_force = list[3 + 3 * k];
  }
  last_step_force = true;
}
