/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_RECORD_VELOCITIES_H
#define LMP_FIX_RECORD_VELOCITIES_H

#include "fix.h"

namespace LAMMPS_NS {

// fix ID group record/velocities N M
// Every N steps, at the end of the step, stores each atom's (vx, vy) in frame
// k = (step / N - 1) mod M of a per-atom array of 2 M columns: frame k in columns
// 2k, 2k+1. A driver runs N M steps and takes the M frames in one gather,
// instead of stopping LAMMPS at every frame. The buffer migrates with its atoms.
// The array holds every frame at the end of a run and every S N steps (S the
// largest divisor of M up to 8: frames are staged S at a time).
class FixRecordVelocities : public Fix {
 public:
  FixRecordVelocities(class LAMMPS *, int, char **);
  ~FixRecordVelocities() override;
  int setmask() override;
  void pre_exchange() override;
  void end_of_step() override;
  void post_run() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 private:
  static constexpr int MAX_STAGE_FRAMES = 8;    // S: 128 bytes per atom
  int frames;                                   // M
  int stage_frames;                             // S
  int staged_from = -1, staged_to = -1;         // frames in the stage, not yet in buffer
  double **buffer;
  double **stage;

  void flush_stage();
};

}    // namespace LAMMPS_NS

#endif
