/* -*- c++ -*- ----------------------------------------------------------
   granacoustics: acoustics in loaded granular packings (LAMMPS plugin)

   GRANACOUSTICS_VECTOR_CLONES before a function compiles it also for the
   wider vectors of newer x86-64 processors (AVX2, AVX-512); the loader picks
   the one the processor runs. The plugin stays portable (no -march), and the
   hot loops over contacts and atoms use what the machine has. Results do not
   depend on the clone: the loops do the same IEEE operations in the same
   order, and nothing is fused (-ffp-contract=off).
------------------------------------------------------------------------- */

#ifndef LMP_GRANACOUSTICS_VECTOR_CLONES_H
#define LMP_GRANACOUSTICS_VECTOR_CLONES_H

// a build may define it itself, e.g. empty (-DGRANACOUSTICS_VECTOR_CLONES=) for the baseline alone
#ifndef GRANACOUSTICS_VECTOR_CLONES
#  if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#    define GRANACOUSTICS_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#  else
#    define GRANACOUSTICS_VECTOR_CLONES
#  endif
#endif

#endif
