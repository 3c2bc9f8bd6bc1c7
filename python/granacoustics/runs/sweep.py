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

from ..errors import ParameterError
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


def _take_jobs(jobs, results):
    """A spawned worker: replays from `jobs` until a None; each outcome (an error
    with its traceback) to `results`."""
    for run, signal, path, replay_options in iter(jobs.get, None):
        try:
            _run_one(run, signal, path, replay_options)
        except Exception:
            results.put((path, traceback.format_exc()))
        else:
            results.put((path, None))


class _Workers:
    """Spawned processes (not forked: this process has MPI initialised, a fork would
    copy it) that take replays from one queue. They are kept for the next sweep of
    this process: their start-up (imports, MPI, about half a second) is paid once."""

    def __init__(self, count):
        context = multiprocessing.get_context("spawn")
        self.jobs, self.results = context.Queue(), context.Queue()
        # daemons: they end with this process
        self.processes = [context.Process(target=_take_jobs, args=(self.jobs, self.results), daemon=True)
                          for _ in range(count)]
        for process in self.processes:
            process.start()

    def alive(self):
        return all(process.is_alive() for process in self.processes)

    def close(self):
        for process in self.processes:
            process.terminate()
            process.join()


_workers = None


def _spawned_workers(count):
    global _workers
    if _workers is None or len(_workers.processes) != count or not _workers.alive():
        if _workers is not None:
            _workers.close()
        _workers = _Workers(count)
    return _workers


def _local_sweep(run, todo, workers, replay_options):
    """This process and workers - 1 spawned ones take the replays from one queue;
    this one starts at once, so the others' start-up does not hold the sweep up."""
    global _workers
    helpers = _spawned_workers(workers - 1)
    for signal, path in todo:
        helpers.jobs.put((run, signal, path, replay_options))
    try:
        mine = 0
        while True:
            try:
                job = helpers.jobs.get(timeout=0.05)
            except queue.Empty:
                break
            # this process's own errors raise as they are (a bad option: a ParameterError at once)
            _run_one(*job)
            mine += 1
        failed = []
        for _ in range(len(todo) - mine):
            while True:
                try:
                    path, error = helpers.results.get(timeout=1.0)
                    break
                except queue.Empty:
                    if not helpers.alive():
                        raise RuntimeError("a sweep worker died before its replays were done") from None
            if error is not None:
                failed.append((path, error))
        if failed:
            raise RuntimeError(f"replay {failed[0][0]} failed:\n{failed[0][1]}")
    except BaseException:
        # replays may be left in the queues: these workers are not reused
        helpers.close()
        _workers = None
        raise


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
