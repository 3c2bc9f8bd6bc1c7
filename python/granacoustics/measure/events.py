"""Checkpoints "when there are no events" (paper Sec. 3): a sliding event shows in the
checkpoints around it as a jump of the sliding contacts M_s and a burst of kinetic energy.
A checkpoint is on a plateau when both stay within a band of their running medians over
the neighbouring checkpoints."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PlateauBand:
    """How far from the running medians over `neighbours` checkpoints on each side a
    checkpoint on a plateau may be: M_s within `sliding` of its median (relative) or
    `sliding_floor` contacts, the kinetic energy at most `kinetic` times its median."""

    neighbours: int = 5
    sliding: float = 0.1
    sliding_floor: float = 2.0
    kinetic: float = 2.0


# the band the drivers choose checkpoints with
PLATEAU = PlateauBand()


def running_median(values, neighbours):
    """(N,) medians of each value with up to `neighbours` values on each side (fewer at the ends)."""
    values = np.asarray(values, dtype=float)
    return np.array([np.median(values[max(0, k - neighbours) : k + neighbours + 1]) for k in range(len(values))])


def on_plateau(sliding_contacts, kinetic_energy, band=PLATEAU):
    """(N,) bool: the checkpoints whose M_s and kinetic energy, arrays (N,) in checkpoint
    order, lie within `band` of their running medians."""
    sliding_contacts = np.asarray(sliding_contacts, dtype=float)
    kinetic_energy = np.asarray(kinetic_energy, dtype=float)
    sliding_median = running_median(sliding_contacts, band.neighbours)
    kinetic_median = running_median(kinetic_energy, band.neighbours)
    allowed = np.maximum(band.sliding * sliding_median, band.sliding_floor)
    return (np.abs(sliding_contacts - sliding_median) <= allowed) & (kinetic_energy <= band.kinetic * kinetic_median)


def quiet_nearest(strains, plateau, strain):
    """Index of the checkpoint on a plateau whose strain (N,) is nearest `strain`, and the
    index of the nearest one of all (the same when that one is on a plateau); None for the
    first if no checkpoint is on a plateau."""
    strains = np.asarray(strains, dtype=float)
    distance = np.abs(strains - strain)
    nearest = int(np.argmin(distance))
    if not np.any(plateau):
        return None, nearest
    return int(np.argmin(np.where(plateau, distance, np.inf))), nearest
