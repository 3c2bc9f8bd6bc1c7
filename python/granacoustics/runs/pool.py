"""One pool of worker processes for all that runs in parallel on one machine: the
replays of a sweep and the stages of the paper's pipeline.

The workers are spawned, not forked (this process has MPI initialised; a fork would
copy it), and kept for the next call of this process, so their start-up (imports,
MPI, about half a second) is paid once. This process takes jobs from the same queue,
so the workers' start-up does not hold the first jobs up.
"""

import multiprocessing
import queue
import traceback

_workers = None


def _serve(jobs, results):
    """A worker: (key, function, arguments) from `jobs` until a None; each outcome, its
    value or the error's traceback, to `results`."""
    for key, function, arguments in iter(jobs.get, None):
        try:
            value = function(*arguments)
        except Exception:
            results.put((key, None, traceback.format_exc()))
        else:
            results.put((key, value, None))


class _Workers:
    def __init__(self, count):
        context = multiprocessing.get_context("spawn")
        self.jobs, self.results = context.Queue(), context.Queue()
        # daemons: they end with this process
        self.processes = [
            context.Process(target=_serve, args=(self.jobs, self.results), daemon=True) for _ in range(count)
        ]
        for process in self.processes:
            process.start()

    def alive(self):
        return all(process.is_alive() for process in self.processes)

    def close(self):
        for process in self.processes:
            process.terminate()
            process.join()


def _kept_workers(count):
    global _workers
    if _workers is None or len(_workers.processes) != count or not _workers.alive():
        if _workers is not None:
            _workers.close()
        _workers = _Workers(count)
    return _workers


def parallel(function, jobs, workers):
    """[function(*job) for job in jobs], on this process and workers - 1 kept ones.
    `function` must be a module-level function and the jobs picklable. An error in
    this process raises as it is; an error in a worker raises a RuntimeError with
    its traceback once every job has ended."""
    global _workers
    jobs = list(jobs)
    if workers <= 1 or len(jobs) <= 1:
        return [function(*job) for job in jobs]
    helpers = _kept_workers(workers - 1)
    for key, job in enumerate(jobs):
        helpers.jobs.put((key, function, tuple(job)))
    values, ended, failed = [None] * len(jobs), 0, []
    try:
        while True:
            try:
                key, _, job = helpers.jobs.get(timeout=0.05)
            except queue.Empty:
                break
            values[key] = function(*job)
            ended += 1
        while ended < len(jobs):
            try:
                key, value, error = helpers.results.get(timeout=1.0)
            except queue.Empty:
                if not helpers.alive():
                    raise RuntimeError("a worker process died before its jobs were done") from None
                continue
            values[key], ended = value, ended + 1
            if error is not None:
                failed.append((jobs[key], error))
    except BaseException:
        # jobs may be left in the queues: these workers are not reused
        helpers.close()
        _workers = None
        raise
    if failed:
        raise RuntimeError(f"{function.__name__}{failed[0][0]!r} failed in a worker process:\n{failed[0][1]}")
    return values
