/* ----------------------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   Registration of the plugin's styles. The wheel ships no lammpsplugin.h,
   so the registration record (the layout of LAMMPS's lammpsplugin_t since
   2021) is declared here. Nothing in LAMMPS checks that a plugin matches the
   ABI of the library it is loaded into, so the plugin refuses to register
   anything into a LAMMPS whose version differs from the one it was built
   against (GRANACOUSTICS_LAMMPS_VERSION, read from the wheel by CMake).
------------------------------------------------------------------------- */

#include "fix_carry_forces.h"
#include "fix_disk_history.h"
#include "fix_nve_disk.h"
#include "fix_record_scalars.h"
#include "fix_record_velocities.h"
#include "fix_rolling_resistance.h"
#include "fix_sliding_contacts.h"
#include "fix_wall_biaxial.h"
#include "pair_gran_hooke_disk.h"

#include "comm.h"
#include "lammps.h"
#include "utils.h"

#include <string>

#ifndef GRANACOUSTICS_LAMMPS_VERSION
#  error "GRANACOUSTICS_LAMMPS_VERSION (numeric LAMMPS version, e.g. 20250722) must be defined"
#endif
#ifndef GRANACOUSTICS_VERSION
#  define GRANACOUSTICS_VERSION "unknown"
#endif

extern "C" {
typedef void *(lammpsplugin_factory1)(void *);
typedef void *(lammpsplugin_factory2)(void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

using namespace LAMMPS_NS;

static Pair *gran_hooke_disk_creator(LAMMPS *lmp)
{
  return new PairGranHookeDisk(lmp);
}

template <class Style> static Fix *fix_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new Style(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *ptr, void *handle, void *regfunc)
{
  auto lmp = static_cast<LAMMPS *>(ptr);
  if (lmp->num_ver != GRANACOUSTICS_LAMMPS_VERSION) {
    if (lmp->comm->me == 0)
      utils::logmesg(lmp,
                     "ERROR: granacoustics plugin {} was built for LAMMPS version {} and refuses "
                     "to load into LAMMPS version {} ({}): no styles registered. Rebuild the "
                     "plugin against this LAMMPS (make setup, or pip install .).\n",
                     GRANACOUSTICS_VERSION, GRANACOUSTICS_LAMMPS_VERSION, lmp->num_ver, lmp->version);
    return;
  }

  auto register_plugin = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  lammpsplugin_t plugin;
  plugin.version = lmp->version;
  plugin.author = "granacoustics developers";
  plugin.handle = handle;

  struct {
    const char *name, *info;
    lammpsplugin_factory2 *creator;
  } const fixes[] = {
      {"sliding/contacts", "granacoustics sliding contact count (M_s) " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixSlidingContacts>)},
      {"wall/biaxial", "granacoustics Newtonian and absorbing walls " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixWallBiaxial>)},
      {"rolling/resistance", "granacoustics rolling resistance (sds law) " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixRollingResistance>)},
      {"record/velocities", "granacoustics buffered velocity frames " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixRecordVelocities>)},
      {"record/scalars", "granacoustics buffered rows of global values " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixRecordScalars>)},
      {"nve/disk", "granacoustics velocity Verlet for disks in the plane " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixNVEDisk>)},
      {"carry/forces", "granacoustics last step's forces carried across set-ups " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixCarryForces>)},
      // the contact springs of pair gran/hooke/disk, which creates it
      {"DISK_HISTORY", "granacoustics contact springs of pair gran/hooke/disk " GRANACOUSTICS_VERSION,
       reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixDiskHistory>)},
  };
  plugin.style = "fix";
  for (const auto &fix : fixes) {
    plugin.name = fix.name;
    plugin.info = fix.info;
    plugin.creator.v2 = fix.creator;
    (*register_plugin)(&plugin, lmp);
  }

  plugin.style = "pair";
  plugin.name = "gran/hooke/disk";
  plugin.info = "granacoustics contact law of the paper for disks (Eqs. 3-5) " GRANACOUSTICS_VERSION;
  plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(&gran_hooke_disk_creator);
  (*register_plugin)(&plugin, lmp);
}
