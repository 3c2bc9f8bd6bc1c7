"""Strain of a packing from its grains' displacements, and the stress and sliding
curves against strain of a biaxial run (Figs. 1 and 3) on a common strain grid.

With soft walls the walls' displacement is not the strain: a large part of the
deformation happens between a wall and the first layer of grains. The strain
increment is the slope of the least-squares fit u = -eps * x_ref + b of the
displacements against the reference positions, compression positive.
"""

import numpy as np


def strain_increment(reference, current):
    """(eps_xx, eps_yy) since `reference`, both (N, 2) positions; compression positive."""
    reference = np.asarray(reference, dtype=float)
    displacement = np.asarray(current, dtype=float) - reference
    centred = reference - reference.mean(axis=0)
    slopes = np.sum(centred * (displacement - displacement.mean(axis=0)), axis=0) / np.sum(centred**2, axis=0)
    return -slopes


def stress_ratio(stress_xx, stress_yy):
    """(sigma_1 - sigma_2) / (sigma_1 + sigma_2) of Fig. 1 from the walls' normal stresses
    (the walls carry no shear, so they are the principal stresses); arrays alike."""
    s_xx, s_yy = np.asarray(stress_xx, dtype=float), np.asarray(stress_yy, dtype=float)
    return np.abs(s_xx - s_yy) / (s_xx + s_yy)


def on_strain_grid(strain, values, grid):
    """`values` (n,) sampled at a run's strains (n,) read at the |strain| of `grid` (m,), by
    linear interpolation: runs of several packings, sampled at strains of their own, become
    comparable point by point. The strain is taken as its running maximum, so that the
    small reversals of an event do not fold the curve. NaN beyond the run's last strain."""
    reached = np.maximum.accumulate(np.abs(np.asarray(strain, dtype=float)))
    grid = np.asarray(grid, dtype=float)
    curve = np.interp(grid, reached, np.asarray(values, dtype=float))
    return np.where(grid <= reached[-1], curve, np.nan)
