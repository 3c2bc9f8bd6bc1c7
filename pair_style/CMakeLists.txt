# granacoustics LAMMPS plugin, built against the PyPI lammps wheel.
# The wheel's LAMMPSConfig.cmake has a wrong prefix, so the
# include directory and liblammps.so.0 are located through Python instead.
cmake_minimum_required(VERSION 3.20)
project(granacoustics_plugin LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python COMPONENTS Interpreter REQUIRED)

# the lammps package directory, without importing it (its __init__ loads plugins)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
    "import importlib.util as u; print(u.find_spec('lammps').submodule_search_locations[0])"
  OUTPUT_VARIABLE LAMMPS_PACKAGE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE lammps_found)
if(NOT lammps_found EQUAL 0 OR NOT EXISTS "${LAMMPS_PACKAGE_DIR}/include/lammps/lammps.h")
  message(FATAL_ERROR "The lammps wheel (pip install 'lammps[mpi]') is not installed for ${Python_EXECUTABLE}")
endif()

# MPI headers and library from the mpich wheel that the lammps wheel links to
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
    "import importlib.metadata as m; fs=m.files('mpich'); print(';'.join(str(f.locate().parent) for f in fs if f.name in ('mpi.h','libmpi.so.12')))"
  OUTPUT_VARIABLE MPICH_DIRS OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE mpich_found)
list(LENGTH MPICH_DIRS n_mpich_dirs)
if(NOT mpich_found EQUAL 0 OR NOT n_mpich_dirs EQUAL 2)
  message(FATAL_ERROR "The mpich wheel (pip install 'lammps[mpi]') is not installed for ${Python_EXECUTABLE}")
endif()
foreach(dir IN LISTS MPICH_DIRS)
  if(EXISTS "${dir}/mpi.h")
    set(MPI_INCLUDE_DIR "${dir}")
  else()
    set(MPI_LIBRARY "${dir}/libmpi.so.12")
  endif()
endforeach()

# numeric version of the LAMMPS the plugin is built for (checked when it loads)
file(STRINGS "${LAMMPS_PACKAGE_DIR}/__init__.py" version_line REGEX "^__version__ *= *[0-9]+")
string(REGEX MATCH "[0-9]+" GRANACOUSTICS_LAMMPS_VERSION "${version_line}")
if(NOT GRANACOUSTICS_LAMMPS_VERSION)
  message(FATAL_ERROR "Cannot read the LAMMPS version from ${LAMMPS_PACKAGE_DIR}/__init__.py")
endif()
if(DEFINED GRANACOUSTICS_EXPECT_LAMMPS_VERSION)
  # only for the test that checks the refusal to load into another LAMMPS
  set(GRANACOUSTICS_LAMMPS_VERSION ${GRANACOUSTICS_EXPECT_LAMMPS_VERSION})
endif()
if(NOT DEFINED GRANACOUSTICS_VERSION)
  set(GRANACOUSTICS_VERSION "dev")
endif()
message(STATUS "granacoustics plugin for LAMMPS ${GRANACOUSTICS_LAMMPS_VERSION} in ${LAMMPS_PACKAGE_DIR}")

add_library(granacousticsplugin MODULE
  granacoustics_plugin.cpp
  fix_sliding_contacts.cpp
  fix_wall_biaxial.cpp
  fix_rolling_resistance.cpp
  fix_record_velocities.cpp
  fix_record_scalars.cpp
  fix_disk_history.cpp
  fix_carry_forces.cpp
  fix_nve_disk.cpp
  pair_gran_hooke_disk.cpp)
# LAMMPS loads files named *plugin.so from LAMMPS_PLUGIN_PATH
set_target_properties(granacousticsplugin PROPERTIES PREFIX "" SUFFIX "plugin.so" OUTPUT_NAME "granacoustics")
target_include_directories(granacousticsplugin PRIVATE
  "${LAMMPS_PACKAGE_DIR}/include/lammps" "${MPI_INCLUDE_DIR}")
target_compile_definitions(granacousticsplugin PRIVATE
  LAMMPS_SMALLBIG
  GRANACOUSTICS_LAMMPS_VERSION=${GRANACOUSTICS_LAMMPS_VERSION}
  GRANACOUSTICS_VERSION="${GRANACOUSTICS_VERSION}")
# none changes a result: sqrt need not set errno, floating-point operations may be computed
# where they are not used (selects), so that the loops over contacts vectorise, and a*b + c
# is never fused where the processor could (fused, the two disks of a contact would not
# compute its force as exact opposites)
target_compile_options(granacousticsplugin PRIVATE -Wall -Wextra -fno-math-errno -fno-trapping-math
  -ffp-contract=off)
target_link_libraries(granacousticsplugin PRIVATE "${LAMMPS_PACKAGE_DIR}/liblammps.so.0" "${MPI_LIBRARY}")

install(TARGETS granacousticsplugin LIBRARY DESTINATION granacoustics/lib)
# the plain decks travel with the package, for a regular (non-editable) install
install(DIRECTORY ../lammps_inputs/ DESTINATION granacoustics/lammps_inputs)
