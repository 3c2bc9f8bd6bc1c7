/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_RECORD_VELOCITIES_H
#define LMP_FIX_RECORD_VELOCITIES_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

// fix ID group record/velocities N M
// Every N steps, at the end of the step, stores each atom's (vx, vy) in frame
// k = (step / N - 1) mod M, by atom ID (IDs 1 .. n). Of P ranks, rank r holds the
// frames of IDs first_r + 1 .. first_{r+1} (first_r = r n / P, integer division) as
// a local array of M count_r rows and 2 columns, row k count_r + id - first_r - 1,
// complete at every step that takes frame M - 1 and at the end of every run. A driver
// runs N M steps and takes its rank's M frames in ID order from memory, instead of
// stopping LAMMPS at every frame or moving frames with their atoms. Each block of M
// frames (from frame 0) goes into the other of two such arrays: the block before
// stays as it is while the next is taken, so a driver can write it meanwhile.
class FixRecordVelocities : public Fix {
 public:
  FixRecordVelocities(class LAMMPS *, int, char **);
  ~FixRecordVelocities() override;
  int setmask() override;
  void init() override;
  void end_of_step() override;
  void post_run() override;
  double memory_usage() override;

 private:
  int frames;                     // M
  bigint ids;                     // n
  std::vector<int> owner;         // owner[id - 1]: the rank whose share holds the ID
  std::vector<bigint> first;      // first[r]: IDs before rank r's share; first[P] = n
  std::vector<double *> frame;    // frame[r]: where id - 1 of rank r's share goes in the current frame
  std::vector<int> counts;        // doubles each rank receives from the reduction
  double *taken;                  // every ID's frames, by share: this rank's atoms only (P > 1)
  double **shares[2];             // this rank's share, summed over the ranks, block after block
  int current;                    // the block being taken is in shares[current]: the local array
  bool unreduced;                 // frames taken since the last reduction

  bigint largest_id();
  void reduce();
};

}    // namespace LAMMPS_NS

#endif
