"""Sweeps: many replays of one checkpoint or state, in parallel (paper Sec. 3.2, 4).

Without MPI the replays go to the pool of processes on this machine (runs.pool,
one LAMMPS per process). Under `mpirun -np K`, the ranks split into `groups`
sub-communicators and each group runs its share of the replays on its own
LAMMPS (domain decomposition within a group), so one sweep can fill a whole
allocation. A replay whose recording is complete is not run again: an
interrupted sweep continues with the ones it has not finished.
"""

from pathlib import Path

import h5py

from ..errors import ParameterError
from .options import ReplayOptions, options_of
from .pool import parallel
from .probes import Signal
from .replay import replay


def sweep_jobs(kind, amplitudes, out_dir, **options):
    """(signal, recording path) of each replay; the zero-amplitude reference always first."""
    values = [0.0] + sorted({float(a) for a in amplitudes if a != 0.0})
    return [(Signal(kind, a, **options), Path(out_dir) / f"{kind}_{a:+.6e}.h5") for a in values]


def complete(path):
    try:
        with h5py.File(path, "r") as f:
            return bool(f.attrs.get("complete", False))
    except (OSError, KeyError):
        return False


def _run_one(run, signal, out, options, comm=None):
    replay(run, signal, options, out=out, comm=comm)
    return out


def sweep(run, amplitudes, out_dir, kind="delta", workers=1, groups=None, signal_options=None, options=None, **fields):
    """Run every replay of a sweep not finished yet; returns the recordings' paths.

    options: the ReplayOptions of every replay (where to start, what to record), or its
    fields as keywords. groups: under MPI, how many sub-communicators.
    """
    options = options_of(ReplayOptions, options, fields)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = sweep_jobs(kind, amplitudes, out_dir, **(signal_options or {}))
    if groups is not None:
        _mpi_sweep(run, jobs, groups, options)
        return [path for _, path in jobs]
    todo = [(run, signal, path, options) for signal, path in jobs if not complete(path)]
    parallel(_run_one, todo, workers)
    return [path for _, path in jobs]


def _mpi_sweep(run, jobs, groups, options):
    from mpi4py import MPI

    world = MPI.COMM_WORLD
    if not 1 <= groups <= world.Get_size():
        raise ParameterError(f"groups = {groups!r}: must be in [1, {world.Get_size()}] (the MPI ranks)")
    # rank 0 decides what is left to do, so that all ranks share out the same list
    todo = world.bcast([(s, p) for s, p in jobs if not complete(p)] if world.Get_rank() == 0 else None, root=0)
    color = world.Get_rank() % groups
    comm = world.Split(color, world.Get_rank())
    try:
        for k, (signal, path) in enumerate(todo):
            if k % groups == color:
                _run_one(run, signal, path, options, comm)
    finally:
        comm.Free()
    world.Barrier()
