"""Velocity frames of a recording between MPI ranks (no LAMMPS): each rank's share
of the grains by ID, and the one exchange that brings every rank the frames of its
share in frame order, so that each rank writes its own share of a recording."""

import numpy as np

# atoms per pass of frames_in_id_order: each pass writes a short stretch of every
# frame's row, so a pass's reads and writes stay in cache (128 measured best at 1024
# and 16384 atoms, 200 frames; 3x faster than passes of half a megabyte of rows)
PASS_ATOMS = 128


def frames_in_id_order(rows, ids, frames, out=None):
    """(frames, N, 2) velocities from the rows of a fix record/velocities: row k holds
    atom ids[k]'s (vx, vy) of frame 0, 1, ... in turn; IDs are 1 .. N (a rank's share
    of them, shifted to start at 1). out: a C-contiguous float64 array of that shape to
    fill and return (a replay fills one array block after block: a new one each time
    costs its pages' first touch, more than the transposition)."""
    n = len(ids)
    order = np.argsort(ids, kind="stable")
    if not np.array_equal(ids[order], np.arange(1, n + 1)):
        raise ValueError(f"atom IDs must be 1 .. {n}, each once (LAMMPS's gather needs the same)")
    # (vx, vy) as one 16-byte item, so the transposition moves pairs, not single values
    pairs = np.ascontiguousarray(rows, dtype=np.float64).reshape(n, 2 * frames).view(np.complex128)
    if out is None:
        out = np.empty((frames, n, 2))
    if out.shape != (frames, n, 2) or out.dtype != np.float64 or not out.flags.c_contiguous:
        raise ValueError(f"out: must be a C-contiguous float64 array of shape {(frames, n, 2)}")
    ordered = out.reshape(frames, 2 * n).view(np.complex128)
    for first in range(0, n, PASS_ATOMS):
        ordered[:, first : first + PASS_ATOMS] = pairs[order[first : first + PASS_ATOMS]].T
    return out


def id_range(n_atoms, rank, size):
    """(first, count): rank `rank`'s share of `n_atoms` atoms by ID, IDs first + 1 ..
    first + count (the ranks in order, as equal as N allows)."""
    return rank * n_atoms // size, (rank + 1) * n_atoms // size - rank * n_atoms // size


def exchange_frames(comm, ids, rows, n_atoms, frames, out=None):
    """The first `frames` frames of this rank's share of the atoms (id_range) as a
    (frames, count, 2) array, from the rows of a fix record/velocities each rank holds
    (ids: (n,), rows: (n, >= 2 frames)): every rank sends each row to the rank whose ID
    it is, in one exchange, and puts the rows it receives in frame order (into `out`, as
    frames_in_id_order)."""
    size = comm.Get_size()
    first = id_range(n_atoms, comm.Get_rank(), size)[0]
    rows = np.ascontiguousarray(rows[:, : 2 * frames])
    if size > 1:
        # rank r's IDs are r n // size + 1 .. (r + 1) n // size, as id_range says
        owner = np.searchsorted(np.arange(1, size) * n_atoms // size, ids - 1, side="right")
        order = np.argsort(owner, kind="stable")
        sent = np.bincount(owner, minlength=size)
        received = np.empty(size, dtype=np.int64)
        comm.Alltoall(sent, received)
        every_id, every_row = np.empty(received.sum(), dtype=np.int64), np.empty((received.sum(), 2 * frames))
        comm.Alltoallv([ids[order], sent], [every_id, received])
        comm.Alltoallv([rows[order], 2 * frames * sent], [every_row, 2 * frames * received])
        ids, rows = every_id, every_row
    return frames_in_id_order(rows, ids - first, frames, out)
