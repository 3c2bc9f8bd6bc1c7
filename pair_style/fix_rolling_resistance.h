/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_ROLLING_RESISTANCE_H
#define LMP_FIX_ROLLING_RESISTANCE_H

#include "contact_slider.h"
#include "fix.h"
#include "partner_history.h"

namespace LAMMPS_NS {

// fix ID group rolling/resistance kn KN gamman GN k K gamma G mu MU
// Spring-dashpot-slider on the relative rolling displacement of touching
// disks, capped at mu R_eff |F_n|: the law of LAMMPS's `rolling sds`, added
// on top of pair granular (hooke KN GN ... damping velocity) without rolling.
class FixRollingResistance : public Fix {
 public:
  FixRollingResistance(class LAMMPS *, int, char **);
  ~FixRollingResistance() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void post_force(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

  static constexpr int MAXTOUCH = 16;    // contacts a disk can have

 private:
  double kn, gamman;    // the pair style's normal law, for F_n in the cap
  double k, gamma, mu;
  ContactSlider::SlipLaw slip;
  class NeighList *list;
  bigint list_builds;    // neighbor->ncalls when the list was last built

  // per atom: its touching contacts (partner IDs) and their rolling displacements
  PartnerHistory<3, MAXTOUCH> contacts;

  void apply(bool advance);
  void roll(int i, int j, const double *dx, double *xi, bool advance);
};

}    // namespace LAMMPS_NS

#endif
