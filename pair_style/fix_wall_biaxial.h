/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_WALL_BIAXIAL_H
#define LMP_FIX_WALL_BIAXIAL_H

#include "contact_slider.h"
#include "fix_peratom_columns.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// fix ID group wall/biaxial  side coord motion [contact keywords]  (x4, one per side)
//   side     = left | right | bottom | top
//   motion   = fixed | velocity V | pressure P mass M   (V, P: number or v_name, equal-style)
//   contact  = kn K  gamman G  mu MU  kt KT  gammat GT  slip lammps|paper|activation  slip_time T
//              (kn required)
// Global vector, 5 values per wall in the order left, right, bottom, top:
//   [5k+1] position, [5k+2] velocity, [5k+3] force of the grains on the wall
//   (along its axis), [5k+4] number of grains touching it, [5k+5] the sum over
//   them of (distance from the grain's centre to the wall) x F_n.
// Per-atom array, one column per wall: the tangential spring displacement.
// Where a fix carry/forces carries the grains' forces, set-up keeps a pressure wall's last one.
// fix_modify ID scale_velocity G: multiply the velocities of the pressure walls by
// G (a replay at a strain rate G times slower scales every velocity by G).
class FixWallBiaxial : public FixPerAtomColumns<4> {
 public:
  FixWallBiaxial(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void reset_dt() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  double compute_vector(int) override;
  int modify_param(int, char **) override;

  void write_restart(FILE *) override;
  void restart(char *) override;

  static constexpr int NWALL = 4;
  static constexpr int NOUTPUT = 5;    // values per wall in the global vector

 private:
  enum Motion { FIXED, VELOCITY, PRESSURE };

  struct Wall {
    int defined = 0;
    int axis = 0;         // 0: x (left, right), 1: y (bottom, top)
    double inward = 1;    // direction of the box interior along the axis
    Motion motion = FIXED;
    double position = 0.0, velocity = 0.0;
    double mass = 0.0;
    double value = 0.0;      // velocity or pressure, when constant
    std::string variable;    // equal-style variable name, or empty
    int ivariable = -1;
    double kn = -1.0, gamman = 0.0, mu = 0.0, kt = 0.0, gammat = 0.0;
    ContactSlider::SlipLaw slip;
    double grain_force = 0.0;    // force of the grains on the wall, along the axis
    double total_force = 0.0;    // grains + pressure, what moves a pressure wall
    double contacts = 0.0;
    double lever = 0.0;    // sum of centre-to-wall distance x F_n over the contacts
  };

  Wall walls[NWALL];
  double dtv, dtf;
  class FixCarryForces *carry_forces = nullptr;    // a fix carry/forces, if one is defined
  bool last_step_force = false;                    // total_force is a step's (or a restart file's), not unset
  double **&tangential = columns;                  // per atom, per wall: tangential spring displacement

  // per wall, the local grains within a neighbour skin of it (see near_lists_stale)
  std::vector<int> near[NWALL];
  double near_made_at[NWALL] = {0.0};    // the wall's position when its list was made
  int near_nlocal = -1;
  bool near_valid = false;

  int parse_wall(int, int, char **);
  double current_value(Wall &);
  double length(int) const;
  void contact_forces(bool advance_springs);
  bool near_lists_stale() const;
  void build_near_lists();
  void wall_contact(int k, int i, bool advance_springs, double *local);
  void pressure_forces();
};

}    // namespace LAMMPS_NS

#endif
