/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_RECORD_SCALARS_H
#define LMP_FIX_RECORD_SCALARS_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// fix ID group record/scalars N M value1 value2 ...
// value = c_ID, c_ID[i], f_ID, f_ID[i] or v_name (an equal-style variable).
// Every N steps, at the end of the step, evaluates the values into row
// k = (step / N - 1) mod M of a local array of M rows held by rank 0 (the
// other ranks hold none, so a `dump local` writes each row once). The frames
// of fix record/velocities follow the same rule, so a driver takes the M rows
// of a block in one call, without a file or a call per value.
class FixRecordScalars : public Fix {
 public:
  FixRecordScalars(class LAMMPS *, int, char **);
  ~FixRecordScalars() override;
  int setmask() override;
  void init() override;
  void end_of_step() override;
  double memory_usage() override;

 private:
  enum Source { COMPUTE, FIX, VARIABLE };
  struct Value {
    Source source;
    std::string id;    // compute or fix ID, variable name
    int index;         // 0: the scalar, i >= 1: element i of the vector
    int ivariable;     // the variable's index, looked up at init
  };
  std::vector<Value> values;
  int rows;    // M
  double **table;

  double evaluate(Value &);
};

}    // namespace LAMMPS_NS

#endif
