/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Keeps a block of rows of global values (see the header) in memory, so
   that a recording of per-frame scalars costs an evaluation per frame and
   one call per block, like the velocity frames of fix record/velocities.
------------------------------------------------------------------------- */

#include "fix_record_scalars.h"

#include "comm.h"
#include "compute.h"
#include "compute_schedule.h"
#include "error.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixRecordScalars::FixRecordScalars(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), rows(0), table(nullptr)
{
  if (narg < 6) error->all(FLERR, "Fix record/scalars needs N (steps between rows), M (rows) and at least one value");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Fix record/scalars N must be >= 1, got {}", nevery);
  rows = utils::inumeric(FLERR, arg[4], false, lmp);
  if (rows <= 0) error->all(FLERR, "Fix record/scalars M must be >= 1, got {}", rows);

  for (int iarg = 5; iarg < narg; iarg++) {
    const std::string word = arg[iarg];
    Value value{COMPUTE, "", 0, -1};
    if (utils::strmatch(word, "^c_"))
      value.source = COMPUTE;
    else if (utils::strmatch(word, "^f_"))
      value.source = FIX;
    else if (utils::strmatch(word, "^v_"))
      value.source = VARIABLE;
    else
      error->all(FLERR, "Fix record/scalars value {} must be c_ID, c_ID[i], f_ID, f_ID[i] or v_name", word);
    value.id = word.substr(2);
    const auto bracket = value.id.find('[');
    if (bracket != std::string::npos) {
      if (value.source == VARIABLE || value.id.back() != ']')
        error->all(FLERR, "Fix record/scalars value {} has a malformed index", word);
      value.index = utils::inumeric(FLERR, value.id.substr(bracket + 1, value.id.size() - bracket - 2), false, lmp);
      if (value.index < 1) error->all(FLERR, "Fix record/scalars value {}: the index must be >= 1", word);
      value.id.resize(bracket);
    }
    values.push_back(value);
  }

  local_flag = 1;
  local_freq = nevery;
  size_local_cols = static_cast<int>(values.size());
  // rank 0 holds the rows: the values are global, the same on every rank
  size_local_rows = (comm->me == 0) ? rows : 0;
  memory->create(table, rows, size_local_cols, "record/scalars:table");
  for (int i = 0; i < rows; i++)
    for (int j = 0; j < size_local_cols; j++) table[i][j] = 0.0;
  array_local = table;
}

/* ---------------------------------------------------------------------- */

FixRecordScalars::~FixRecordScalars()
{
  memory->destroy(table);
}

/* ---------------------------------------------------------------------- */

int FixRecordScalars::setmask()
{
  return END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixRecordScalars::init()
{
  // every source is looked up again at each run: it may have been redefined in between
  for (auto &value : values) {
    if (value.source == COMPUTE) {
      Compute *compute = modify->get_compute_by_id(value.id);
      if (!compute) error->all(FLERR, "Fix record/scalars: compute {} does not exist", value.id);
      if (value.index == 0 && !compute->scalar_flag)
        error->all(FLERR, "Fix record/scalars: compute {} has no global scalar", value.id);
      if (value.index > 0 && (!compute->vector_flag || value.index > compute->size_vector))
        error->all(FLERR, "Fix record/scalars: compute {} has no global vector element {}", value.id, value.index);
    } else if (value.source == FIX) {
      Fix *fix = modify->get_fix_by_id(value.id);
      if (!fix) error->all(FLERR, "Fix record/scalars: fix {} does not exist", value.id);
      if (value.index == 0 && !fix->scalar_flag)
        error->all(FLERR, "Fix record/scalars: fix {} has no global scalar", value.id);
      if (value.index > 0 && (!fix->vector_flag || value.index > fix->size_vector))
        error->all(FLERR, "Fix record/scalars: fix {} has no global vector element {}", value.id, value.index);
      if (nevery % fix->global_freq)
        error->all(FLERR, "Fix record/scalars N = {} is not a multiple of the interval {} of fix {}", nevery,
                   fix->global_freq, value.id);
    } else {
      value.ivariable = input->variable->find(value.id.c_str());
      if (value.ivariable < 0) error->all(FLERR, "Fix record/scalars: variable {} does not exist", value.id);
      if (!input->variable->equalstyle(value.ivariable))
        error->all(FLERR, "Fix record/scalars: variable {} is not equal-style", value.id);
    }
  }
  // the computes are due at the next row
  modify->addstep_compute_all((update->ntimestep / nevery) * nevery + nevery);
}

/* ---------------------------------------------------------------------- */

double FixRecordScalars::evaluate(Value &value)
{
  if (value.source == VARIABLE) return input->variable->compute_equal(value.ivariable);
  if (value.source == FIX) {
    Fix *fix = modify->get_fix_by_id(value.id);
    return value.index == 0 ? fix->compute_scalar() : fix->compute_vector(value.index - 1);
  }
  Compute *compute = modify->get_compute_by_id(value.id);
  if (value.index == 0) {
    if (!(compute->invoked_flag & Compute::INVOKED_SCALAR)) {
      compute->compute_scalar();
      compute->invoked_flag |= Compute::INVOKED_SCALAR;
    }
    return compute->scalar;
  }
  if (!(compute->invoked_flag & Compute::INVOKED_VECTOR)) {
    compute->compute_vector();
    compute->invoked_flag |= Compute::INVOKED_VECTOR;
  }
  return compute->vector[value.index - 1];
}

/* ---------------------------------------------------------------------- */

void FixRecordScalars::end_of_step()
{
  // row 0 at step N: a run of N M steps from step 0 fills rows 0 .. M - 1 in order
  const int row = static_cast<int>((update->ntimestep / nevery + rows - 1) % rows);
  // computes and variables reduce over all ranks: every rank evaluates, rank 0 keeps
  modify->clearstep_compute();
  for (std::size_t j = 0; j < values.size(); j++) table[row][j] = evaluate(values[j]);
  schedule_invoked_computes(modify, update->ntimestep + nevery);
}

/* ---------------------------------------------------------------------- */

double FixRecordScalars::memory_usage()
{
  return static_cast<double>(rows) * values.size() * sizeof(double);
}
