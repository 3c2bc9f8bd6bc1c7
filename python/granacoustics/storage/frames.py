"""Velocity frames of a recording between MPI ranks (no LAMMPS): each rank's share of
the grains by ID, which it writes into the recording (fix record/velocities keeps each
rank the frames of the same share)."""


def id_range(n_atoms, rank, size):
    """(first, count): rank `rank`'s share of `n_atoms` atoms by ID, IDs first + 1 ..
    first + count (the ranks in order, as equal as N allows)."""
    return rank * n_atoms // size, (rank + 1) * n_atoms // size - rank * n_atoms // size
