"""Sweeps: many replays of one checkpoint or state, in parallel (paper Sec. 3.2, 4).

Without MPI the replays go to a pool of processes on this machine (one LAMMPS
per process). Under `mpirun -np K`, the ranks split into `groups`
sub-communicators and each group runs its share of the replays on its own
LAMMPS (domain decomposition within a group), so one sweep can fill a whole
allocation. A replay whose recording is complete is not run again: an
interrupted sweep continues with the ones it has not finished.
"""

import multiprocessing
import queue
import traceback
from pathlib import Path

import h5py

from .params import ParameterError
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


def _run_one(run, signal, out, replay_options, comm=None):
    replay(run, signal, out=out, comm=comm, **replay_options)
    return out


def sweep(run, amplitudes, out_dir, kind="delta", workers=1, groups=None, signal_options=None, **replay_options):
    """Run every replay of a sweep not finished yet; returns the recordings' paths.

    replay_options go to replay (checkpoint, strain or state; duration;
    record_interval; precision; mu). groups: under MPI, how many sub-communicators.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = sweep_jobs(kind, amplitudes, out_dir, **(signal_options or {}))
    if groups is not None:
        _mpi_sweep(run, jobs, groups, replay_options)
        return [path for _, path in jobs]
    todo = [(signal, path) for signal, path in jobs if not complete(path)]
    if workers > 1 and len(todo) > 1:
        _local_sweep(run, todo, workers, replay_options)
    else:
        for signal, path in todo:
            _run_one(run, signal, path, replay_options)
    return [path for _, path in jobs]


def _take_jobs(run, jobs, results, replay_options, report_errors=True):
    """Replays from the `jobs` queue until its first None; each outcome to `results`
    (errors too, with their traceback, unless `report_errors` is false: then they raise)."""
    for signal, path in iter(jobs.get, None):
        try:
            _run_one(run, signal, path, replay_options)
        except Exception:
            if not report_errors:
                raise
            results.put((path, traceback.format_exc()))
        else:
            results.put((path, None))


def _local_sweep(run, todo, workers, replay_options):
    """`workers` processes take the replays from one queue: this one and workers - 1
    spawned ones (not forked: this process has MPI initialised, a fork would copy
    it). This process starts at once, so a spawned worker's start-up (imports,
    MPI) is not a stop for the whole sweep."""
    context = multiprocessing.get_context("spawn")
    jobs, results = context.Queue(), context.Queue()
    for job in todo:
        jobs.put(job)
    for _ in range(workers):
        jobs.put(None)  # one stop for each taker, this process included
    helpers = [context.Process(target=_take_jobs, args=(run, jobs, results, replay_options))
               for _ in range(workers - 1)]
    for helper in helpers:
        helper.start()
    try:
        # this process raises its own errors as they are (a bad option: a ParameterError at once)
        _take_jobs(run, jobs, results, replay_options, report_errors=False)
        outcomes = []
        while len(outcomes) < len(todo):
            try:
                outcomes.append(results.get(timeout=1.0))
            except queue.Empty:
                if not any(helper.is_alive() for helper in helpers) and results.empty():
                    raise RuntimeError(f"a sweep worker died; {len(todo) - len(outcomes)} replays unaccounted for")
        failed = [(path, error) for path, error in outcomes if error is not None]
        if failed:
            raise RuntimeError(f"replay {failed[0][0]} failed:\n{failed[0][1]}")
    finally:
        for helper in helpers:
            helper.join(timeout=10.0)  # done: each has taken its None
            if helper.is_alive():
                helper.terminate()
                helper.join()


def _mpi_sweep(run, jobs, groups, replay_options):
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
                _run_one(run, signal, path, replay_options, comm)
    finally:
        comm.Free()
    world.Barrier()
