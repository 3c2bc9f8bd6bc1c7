/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_GRAN_HOOKE_DISK_H
#define LMP_PAIR_GRAN_HOOKE_DISK_H

#include "contact_slider.h"
#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

struct ContactBatch;
struct ContactLaw;

// pair_style gran/hooke/disk kn KN gamman GN kt KT gammat GT mu MU
// pair_coeff * *
// The paper's contact law (Eqs. 3-5) for disks in a 2D simulation: Hooke
// normal spring with a constant dashpot, tangential spring-dashpot with
// history capped at mu |F_n|. The same law, slip rule and frame rotation as
// pair granular `hooke KN GN tangential linear_history KT GT/GN MU damping
// velocity`, in two dimensions and with each contact's spring kept by the
// two disks (fix DISK_HISTORY), so that a step costs what the law needs.
// Requires newton pair off.
class PairGranHookeDisk : public Pair {
 public:
  PairGranHookeDisk(class LAMMPS *);
  ~PairGranHookeDisk() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  void map_history();       // by fix DISK_HISTORY after each neighbour list build
  void store_history();     // by fix DISK_HISTORY before its per-disk springs are read or moved
  void forget_history();    // by fix DISK_HISTORY when it is deleted (unfix)

 private:
  double kn, gamman, kt, gammat, mu;
  ContactSlider::SlipLaw slip;    // the slip rule, and tau of `slip activation` (Eq. 13)
  double kr, gammar, mur;         // rolling resistance (keyword rolling; none when kr = gammar = 0)
  bool rolling;
  double maxradius;    // largest disk radius over all ranks, for the cutoff
  class FixDiskHistory *history;
  bool history_lost;    // the user deleted the springs' fix; settings() starts afresh

  // the springs in the order of the half list, 2 per entry (entry k = offset[i] + jj),
  // which the force loop reads and writes in place; rebuilt from the disks' stores
  // after each list build, written back to them (both disks' copies) when asked
  double *springs;
  double *rolls;    // with rolling resistance: its displacement along the tangent, 1 per entry
  bool pending;     // springs hold values the disks' stores do not have yet
  // where each entry goes back: disk i keeps entries offset[i] .. + own[i] as its
  // first partners; the other disk (mirror, -1 if a ghost: its owner keeps that
  // copy) at partner_slot
  int *offset, *own;
  int *mirror, *partner_slot;
  int mapped_nlocal, maxlocal, maxpairs;
  tagint *new_partners;    // scratch for map_history, maxlocal x capacity

  void allocate();
  void lay_out_entries(std::vector<int> &count);
  void list_partners(std::vector<int> &count);
  void carry_springs(const std::vector<int> &count);
  void too_many_neighbours(int);
  template <bool ROLLING, bool EVFLAG> void eval();
  template <bool ROLLING, bool EVFLAG> void apply_batch(ContactBatch &, const ContactLaw &);
};

}    // namespace LAMMPS_NS

#endif
