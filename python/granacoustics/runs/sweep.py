"""Sweeps: many replays of one checkpoint or state, in parallel (paper Sec. 3.2, 4).

Without MPI the replays go to the pool of processes on this machine (runs.pool,
one LAMMPS per process). Under `mpirun -np K`, the ranks split into `groups`
sub-communicators and each group runs its share of the replays on its own
LAMMPS (domain decomposition within a group), so one sweep can fill a whole
allocation. A replay whose recording is complete is not run again: an
interrupted sweep continues with the ones it has not finished.
"""

from pathlib import Path

from ..errors import ParameterError
from ..storage.recording import completed_request
from .options import ReplayOptions, options_of
from .pool import parallel
from .probes import Signal
from .replay import replay, request


def sweep_jobs(kind, amplitudes, out_dir, **options):
    """(signal, recording path) of each replay; the zero-amplitude reference always first."""
    values = [0.0] + sorted({float(a) for a in amplitudes if a != 0.0})
    # every digit of the amplitude: 1e-6 and 1.0000001e-6 are two recordings
    return [(Signal(kind, a, **options), Path(out_dir) / f"{kind}_{a:+}.h5") for a in values]


def to_do(jobs, options, overwrite):
    """The jobs whose recording is not complete. A complete one of another request is
    replaced with `overwrite`, else refused: the directory holds another sweep's data."""
    todo = []
    for signal, path in jobs:
        made, wanted = completed_request(path), request(signal, options)
        if made is None or (overwrite and made != wanted):
            todo.append((signal, path))
        elif made != wanted:
            raise ParameterError(
                f"{path}: a complete recording of another request (signal or replay options) is there; "
                "use another --out, or --overwrite to replace it"
            )
    return todo


def _run_one(run, signal, out, options, comm=None):
    # the sweep decided what to run: a file still there is one to replace
    replay(run, signal, options, out=out, comm=comm, overwrite=True)
    return out


def sweep(
    run,
    amplitudes,
    out_dir,
    kind="delta",
    workers=1,
    groups=None,
    signal_options=None,
    options=None,
    overwrite=False,
    **fields,
):
    """Run every replay of a sweep not finished yet; returns the recordings' paths.

    options: the ReplayOptions of every replay (where to start, what to record), or its
    fields as keywords. groups: under MPI, how many sub-communicators. A recording that
    is complete for the same request is kept; one of another request is refused, or
    replaced with `overwrite`.
    """
    options = options_of(ReplayOptions, options, fields)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = sweep_jobs(kind, amplitudes, out_dir, **(signal_options or {}))
    if groups is not None:
        _mpi_sweep(run, jobs, groups, options, overwrite)
        return [path for _, path in jobs]
    parallel(_run_one, [(run, signal, path, options) for signal, path in to_do(jobs, options, overwrite)], workers)
    return [path for _, path in jobs]


def _mpi_sweep(run, jobs, groups, options, overwrite):
    from ..engine.session import run_communicator

    world = run_communicator()
    if not 1 <= groups <= world.Get_size():
        raise ParameterError(f"groups = {groups!r}: must be in [1, {world.Get_size()}] (the MPI ranks)")
    # rank 0 decides what is left to do, so that all ranks share out the same list
    todo = world.bcast(_decided(jobs, options, overwrite) if world.Get_rank() == 0 else None, root=0)
    if isinstance(todo, ParameterError):
        raise todo  # on every rank
    color = world.Get_rank() % groups
    comm = world.Split(color, world.Get_rank())
    try:
        for k, (signal, path) in enumerate(todo):
            if k % groups == color:
                _run_one(run, signal, path, options, comm)
    finally:
        comm.Free()
    world.Barrier()


def _decided(jobs, options, overwrite):
    """to_do, or the refusal itself, for rank 0 to hand to every rank."""
    try:
        return to_do(jobs, options, overwrite)
    except ParameterError as refusal:
        return refusal
