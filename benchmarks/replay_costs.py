"""What replays cost: recording every grain's velocity, and running a sweep in parallel.

    .venv/bin/python benchmarks/replay_costs.py --run RUN [--checkpoint ckpt_00001] [--duration 3] [--repeats 11]
        [--measure recording|sweep|both]
    .venv/bin/mpiexec -n 2 .venv/bin/python benchmarks/replay_costs.py --run RUN --measure recording

RUN is a biaxial run (e.g. of granacoustics prepare --grains 1024 then biaxial
--max-strain 2e-5). Measured in one run, medians of the repeats:
- recording overhead: a replay of `duration` t_a recording velocities, energy and
  wall every 0.005 t_a, against the same replay recording once at the end; goal
  <= 1.10 for the median of each repeat's ratio (the two replays of a repeat run one
  after the other, so a change of the machine's speed between repeats falls out of it;
  the ratio of the medians, printed too, takes it in). And
  the same with M_s counted every --sliding-interval t_a (a count is a pass over
  all contacts through the pair style, dearer than a step): what the counts add,
  apart;
- sweep scaling: 8 replays with 2 worker processes against one after the other;
  goal >= 1.8. The spawned worker is kept between sweeps (as in any process that
  runs several): the first parallel sweep pays its start-up, the list shows it.
Under mpiexec each replay runs over all the ranks (domain decomposition), as
`mpirun granacoustics replay` does; only the recording overhead is measured.
"""

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from mpi4py import MPI

from granacoustics.errors import ParameterError
from granacoustics.runs.biaxial import run_variables
from granacoustics.runs.options import ReplayOptions
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.runs.sweep import sweep
from granacoustics.storage.catalog import Catalog


def runs(times):
    return "[" + ", ".join(f"{t:.3f}" for t in times) + "]"


def paired(times, references):
    """Median of each repeat's ratio: the machine's drift between repeats falls out of it."""
    return statistics.median(t / r for t, r in zip(times, references))


def timed(function):
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", type=Path, required=True)
    parser.add_argument("--checkpoint", default="ckpt_00001")
    parser.add_argument("--duration", type=float, default=3.0, help="t_a")
    parser.add_argument("--sliding-interval", type=float, default=0.05, help="t_a between M_s counts")
    parser.add_argument("--repeats", type=int, default=11)
    parser.add_argument(
        "--measure",
        choices=("recording", "sweep", "both"),
        default="both",
        help="recording alone takes one core, the sweep two",
    )
    args = parser.parse_args()
    ranks = MPI.COMM_WORLD.Get_size()
    if ranks > 1 and args.measure != "recording":
        parser.error(f"under mpiexec ({ranks} ranks) only --measure recording: a sweep spreads its own processes")
    try:
        run_variables(args.run)
        Catalog(args.run).find(args.checkpoint)
        ReplayOptions(checkpoint=args.checkpoint, duration=args.duration, sliding_interval=args.sliding_interval)
    except ParameterError as error:
        parser.error(str(error))
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    options = dict(checkpoint=args.checkpoint, duration=args.duration)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        recorded, counted, bare, parallel, serial = [], [], [], [], []

        def pulse(name, **intervals):
            """Seconds of one replay with a delta pulse into tmp/name."""
            return timed(lambda: replay(args.run, Signal("delta", 1e-6), out=tmp / name, **options, **intervals))

        for k in range(args.repeats if args.measure != "sweep" else 0):
            recorded.append(pulse(f"r{k}.h5", sliding_interval=args.duration))
            counted.append(pulse(f"c{k}.h5", sliding_interval=args.sliding_interval))
            bare.append(pulse(f"b{k}.h5", record_interval=args.duration, sliding_interval=args.duration))
        amplitudes = [1e-9, -1e-9, 1e-7, -1e-7, 1e-5, -1e-5, 1e-3]  # with the reference: 8 replays
        for k in range(args.repeats if args.measure != "recording" else 0):
            parallel.append(timed(lambda k=k: sweep(args.run, amplitudes, tmp / f"p{k}", workers=2, **options)))
            serial.append(timed(lambda k=k: sweep(args.run, amplitudes, tmp / f"s{k}", workers=1, **options)))
    if MPI.COMM_WORLD.Get_rank() > 0:
        return
    print(
        f"replay of {args.duration} t_a from {args.run} ({args.checkpoint}) on {ranks} rank(s), "
        f"median of {args.repeats}"
    )
    if recorded:
        r, c, b = statistics.median(recorded), statistics.median(counted), statistics.median(bare)
        print(
            f"recording every 0.005 t_a: {r:.3f} s {runs(recorded)}, once: {b:.3f} s {runs(bare)}, "
            f"median of the repeats' ratios {paired(recorded, bare):.3f} (goal <= 1.10), "
            f"ratio of the medians {r / b:.3f}"
        )
        print(
            f"  and M_s every {args.sliding_interval} t_a: {c:.3f} s {runs(counted)}, "
            f"median of the repeats' ratios {paired(counted, bare):.3f}, ratio of the medians {c / b:.3f}"
        )
    if parallel:
        p, s = statistics.median(parallel), statistics.median(serial)
        print(
            f"sweep of 8 replays: 2 workers {p:.2f} s {runs(parallel)}, "
            f"one after the other {s:.2f} s {runs(serial)}, "
            f"speed-up {s / p:.2f} (goal >= 1.8)"
        )


if __name__ == "__main__":
    main()
