/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_SLIDING_CONTACTS_H
#define LMP_FIX_SLIDING_CONTACTS_H

#include "fix.h"

namespace LAMMPS_NS {

// fix ID group sliding/contacts N mu <mu> [tolerance <tol>] [local yes|no]
// Every N steps, right after the forces are computed, counts the grain-grain
// contacts (overlap > 0) and the sliding ones, |F_t| >= mu |F_n| (1 - tol)
// (the paper's M_s), among pairs with both atoms in the group.
// Under pair hybrid it counts the pairs of its one granular sub-style.
// Global vector: [1] contacts, [2] sliding contacts. Setup counts only if no
// count is known (none made, none restored from a restart file).
// With `local yes`, a local array of the contacts of the last count, one row each:
// dx dy (line of centres, j to i) F_n |F_t| sliding (1 or 0).
class FixSlidingContacts : public Fix {
 public:
  FixSlidingContacts(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;
  ~FixSlidingContacts() override;

 private:
  double mu;           // the friction coefficient the pair style caps F_t with
  double tolerance;    // relative tolerance of the sliding test
  double counts[2];    // contacts, sliding contacts at the last counted step
  bool counted;        // counts holds a count (made, or restored with the same mu)
  class Pair *pair;    // the granular pair style (a sub-style of pair hybrid, or the pair style)
  int slip_ratio;      // index of single()'s extra value that says how far a contact slides, or -1
  bool keep_local;     // keep the last count's contacts as a local array
  int max_local;       // rows allocated in array_local

  void count();
};

}    // namespace LAMMPS_NS

#endif
