"""Strain of a packing from its grains' displacements.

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
