"""Measurements: functions of arrays that return arrays (no LAMMPS, no files):
the strain of a packing (strain), peaks and fronts (signals), arrival times and
grey maps (arrivals, Figs. 2, 8), strip-method pulse speeds and their losses
(speeds, Table 2), contact orientations (fabric, Fig. 12), the fenced random
walk (random_walk, Sec. 3.3) and checkpoints without events (events, Sec. 3)."""

from .arrivals import centre_arrival_times, grey_levels, peak_arrival_times, pulse_arrival_times
from .events import PlateauBand, on_plateau, quiet_nearest, running_median
from .fabric import (
    contact_angles,
    orientation_density_near,
    orientation_histogram,
    sliding_fraction,
    sliding_fraction_near,
    sliding_mask,
)
from .random_walk import fence_walk
from .signals import front_speed, peak_times
from .speeds import anisotropy, centre_front_speeds, pulse_speed, speed_losses, strip_arrivals, strips_across
from .strain import on_strain_grid, strain_increment, stress_ratio

__all__ = [
    "PlateauBand",
    "on_plateau",
    "quiet_nearest",
    "running_median",
    "centre_arrival_times",
    "grey_levels",
    "peak_arrival_times",
    "pulse_arrival_times",
    "contact_angles",
    "orientation_density_near",
    "orientation_histogram",
    "sliding_fraction",
    "sliding_fraction_near",
    "sliding_mask",
    "fence_walk",
    "front_speed",
    "peak_times",
    "anisotropy",
    "centre_front_speeds",
    "pulse_speed",
    "speed_losses",
    "strip_arrivals",
    "strips_across",
    "strain_increment",
    "stress_ratio",
    "on_strain_grid",
]
