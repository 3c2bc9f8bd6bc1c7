/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_DISK_HISTORY_H
#define LMP_FIX_DISK_HISTORY_H

#include "fix.h"
#include "partner_history.h"

namespace LAMMPS_NS {

// fix ID all DISK_HISTORY (created by pair gran/hooke/disk, not by users)
// Per disk, the tangential springs of its contacts with its neighbours
// (partner IDs, 2 components each, seen from this disk), and their rolling
// displacements when the pair style has rolling resistance. Both disks of a
// contact hold it, so a disk takes its springs along when it moves to
// another rank or into a restart file; the pair style brings them up to
// date whenever this fix is about to read or move them.
class FixDiskHistory : public Fix {
 public:
  FixDiskHistory(class LAMMPS *, int, char **);
  ~FixDiskHistory() override;
  int setmask() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_post_neighbor() override;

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

  // neighbours within contact + skin a disk can have; 2D dense packings have 4-8
  static constexpr int CAPACITY = 32;

  class PairGranHookeDisk *pair;
  PartnerHistory<2, CAPACITY> springs;    // the tangential spring D_t (Eq. 4) of each partner
  PartnerHistory<1, CAPACITY> rolls;      // the rolling displacement along the tangent t of each

 private:
  void current();    // have the pair style store its springs here
};

}    // namespace LAMMPS_NS

#endif
