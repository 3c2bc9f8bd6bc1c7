"""granacoustics: acoustics in loaded granular packings, on LAMMPS.

McNamara's numerical method (Granular Matter 17:311, 2015): LAMMPS does the
stepping, a plugin adds the styles it lacks, this package prepares, drives and
analyses the runs.
"""

__version__ = "0.1.0"
