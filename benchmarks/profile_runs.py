"""Where the time goes in a biaxial run and in a replay with recording.

    .venv/bin/python benchmarks/profile_runs.py --packing DIR [--checkpoints 5] [--duration 3]
        [--strain-rate R]
    .venv/bin/mpiexec -n 2 .venv/bin/python benchmarks/profile_runs.py --packing DIR

DIR is a prepared packing (granacoustics prepare). Two profiles: a biaxial
compression of `checkpoints` checkpoints from it, and a replay of `duration` t_a
of its first checkpoint recording every 0.005 t_a; --strain-rate (default the
packing's scene's) sets how many steps a checkpoint takes. For each: LAMMPS's own timing
breakdown summed over every run the driver makes (Pair, Neigh, Comm, Output,
Modify: our fixes and LAMMPS's, Other), the time outside LAMMPS's loop (Python,
set-up, HDF5), and the Python functions that take the most of it (cProfile).
Under mpiexec LAMMPS's sections are averages over the ranks and the Python
profile is rank 0's (the rank that writes the file; every rank writes its share
of the velocities).
"""

import argparse
import cProfile
import io
import pstats
import shutil
import tempfile
import time
from pathlib import Path

from mpi4py import MPI

from granacoustics.engine.profiling import SECTIONS, lammps_timing, timing_breakdown
from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import biaxial
from granacoustics.runs.options import ReplayOptions
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay


def profile(function, log):
    """(wall seconds, LAMMPS totals, top Python functions) of function()."""
    profiler = cProfile.Profile()
    with lammps_timing(log):
        start = time.perf_counter()
        profiler.runcall(function)
        wall = time.perf_counter() - start
    text = io.StringIO()
    pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(8)
    # rank 0's LAMMPS wrote the log, and closed it with its instance
    return wall, timing_breakdown(log) if MPI.COMM_WORLD.Get_rank() == 0 else None, text.getvalue()


def report(name, wall, totals, python):
    print(f"\n{name}: {wall:.2f} s, {int(totals['steps'])} steps")
    print(
        f"  in LAMMPS's loop {totals['Loop']:.2f} s ({100 * totals['Loop'] / wall:.1f} %):",
        ", ".join(f"{s} {100 * totals[s] / wall:.1f} %" for s in SECTIONS if totals[s] > 0),
    )
    print(
        f"  outside it (Python, set-up, files): {wall - totals['Loop']:.2f} s "
        f"({100 * (wall - totals['Loop']) / wall:.1f} %)"
    )
    print("  Python, by own time:\n" + "\n".join("    " + line for line in python.splitlines()[-12:] if line.strip()))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--packing", type=Path, required=True)
    parser.add_argument("--checkpoints", type=int, default=5)
    parser.add_argument("--duration", type=float, default=3.0, help="t_a")
    parser.add_argument("--strain-rate", type=float, help="1/t* (default: the packing's scene's)")
    args = parser.parse_args()
    if args.checkpoints < 1:
        parser.error(f"--checkpoints must be >= 1, got {args.checkpoints}")
    faster = {"biaxial": {"strain_rate": args.strain_rate}} if args.strain_rate is not None else None
    try:
        scene = load_scene(args.packing / "scene.toml", overrides=faster)
        ReplayOptions(checkpoint="ckpt_00001", duration=args.duration)
    except (ParameterError, OSError) as err:
        parser.error(str(err))
    comm = MPI.COMM_WORLD
    tmp = Path(comm.bcast(tempfile.mkdtemp() if comm.Get_rank() == 0 else None))  # one run for all ranks
    try:
        run = tmp / "run"
        strain = args.checkpoints * scene.biaxial.checkpoint_strain
        profiles = [
            (
                "biaxial compression",
                profile(lambda: biaxial(scene, args.packing, run, quiet=True, max_strain=strain), tmp / "biaxial.log"),
            ),
            (
                "replay with recording",
                profile(
                    lambda: replay(
                        run, Signal("delta", 1e-6), duration=args.duration, out=tmp / "r.h5", checkpoint="ckpt_00001"
                    ),
                    tmp / "replay.log",
                ),
            ),
        ]
        comm.Barrier()  # every rank is through with tmp
    finally:
        # no barrier here: a rank that raised exits, and mpiexec ends the others
        if comm.Get_rank() == 0:
            shutil.rmtree(tmp, ignore_errors=True)
    if comm.Get_rank() == 0:
        print(f"{comm.Get_size()} rank(s)")
        for name, measured in profiles:
            report(name, *measured)


if __name__ == "__main__":
    main()
