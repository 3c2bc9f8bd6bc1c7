"""What a second rank buys: `granacoustics biaxial` on one rank against two, one run, medians.

    .venv/bin/python benchmarks/mpi_scaling.py --packing DIR [--strain-rate 2e-4] [--max-strain 2e-5]
        [--ranks 1,2] [--repeats 3] [--stock [--steps 20000]]

DIR is a packing of `granacoustics prepare` (e.g. `mpiexec -n 2 granacoustics
prepare --grains 16384`, the issue's size). Each round runs the same compression
(start-up, checkpoints and records included, as a user runs it) with
`mpiexec -n R` for every R of --ranks, alternately, so that the machine's drift
falls on all of them alike. Printed: each rank count's wall times, their median,
ns per atom-step, and the speed-up of each against the first (goal >= 1.8 for 2
against 1 at 16384 grains). Nothing else may run on the cores meanwhile: an MPICH
rank that shares its core with other work slows down many times over.

With --stock, the same for LAMMPS alone: benchmarks/peers/bare.lmp (pair granular,
nve/sphere disc, enforce2d, a fix wall/gran at each wall, LAMMPS's neighbour check
at every step; the grains evened out between the ranks), --steps timed steps of the
packing at rest after 1000 untimed, by LAMMPS's "Loop time": what a second rank
buys any LAMMPS deck of this packing on this machine, beside what it buys ours.
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import SERIES
from granacoustics.runs.prepare import SUMMARY
from granacoustics.storage.series import read_series

BIN = Path(sys.executable).parent  # the venv's MPICH launcher and CLI, as the README installs them
STOCK_WARMUP = 1000


def compression(packing, grains, ranks, out, strain_rate, max_strain):
    """Wall seconds and timesteps of one compression on `ranks` ranks."""
    command = [
        str(BIN / "mpiexec"),
        "-n",
        str(ranks),
        str(BIN / "granacoustics"),
        "biaxial",
        "--quiet",
        "--packing",
        str(packing),
        "--grains",
        str(grains),
        "--out",
        str(out),
        "--strain-rate",
        str(strain_rate),
        "--max-strain",
        str(max_strain),
    ]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode:
        sys.exit(f"{' '.join(command)} failed:\n{done.stderr}")
    step = read_series(out / SERIES)[0]["step"]
    return seconds, int(step[-1] - step[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--packing", type=Path, required=True)
    parser.add_argument("--strain-rate", type=float, default=2e-4, help="per t*")
    parser.add_argument("--max-strain", type=float, default=2e-5)
    parser.add_argument("--ranks", default="1,2", help="rank counts, comma-separated; the first is the reference")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--stock", action="store_true", help="LAMMPS's stock styles instead of our scene")
    parser.add_argument("--steps", type=int, default=20000, help="timed steps with --stock")
    args = parser.parse_args()
    if not (args.packing / SUMMARY).is_file():
        parser.error(f"--packing {args.packing}: no {SUMMARY} (granacoustics prepare makes one)")
    grains = json.loads((args.packing / SUMMARY).read_text())["grains"]
    try:
        counts = [int(r) for r in args.ranks.split(",")]
    except ValueError:
        parser.error(f"--ranks must be counts separated by commas, got {args.ranks!r}")
    if any(r < 1 for r in counts):
        parser.error(f"--ranks: every count must be >= 1, got {args.ranks}")
    if args.steps < 1 or args.repeats < 1:
        parser.error(f"--steps and --repeats must be >= 1, got {args.steps} and {args.repeats}")
    try:  # the ranges `granacoustics biaxial` accepts, checked before any run
        load_scene(
            args.packing / "scene.toml",
            overrides={"biaxial": {"strain_rate": args.strain_rate, "max_strain": args.max_strain}},
        )
    except (ParameterError, OSError) as error:
        parser.error(str(error))
    if args.stock:
        sys.path.insert(0, str(Path(__file__).parent / "peers"))
        from peers import load_packing, run_bare

        stock_packing = load_packing(args.packing)
    times, steps = {r: [] for r in counts}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeats):
            for r in counts:
                if args.stock:
                    result = run_bare(stock_packing, STOCK_WARMUP, args.steps, tmp, ranks=r)
                    seconds, steps[r] = result.seconds_per_step * args.steps, args.steps
                else:
                    seconds, steps[r] = compression(
                        args.packing, grains, r, Path(tmp) / f"np{r}_{k}", args.strain_rate, args.max_strain
                    )
                times[r].append(seconds)
    reference = statistics.median(times[counts[0]])
    if args.stock:
        print(f"{grains} grains, LAMMPS's stock styles at rest (peers/bare.lmp), median of {args.repeats}")
    else:
        print(
            f"{grains} grains, compression at {args.strain_rate:g} / t* to {args.max_strain:g}, "
            f"median of {args.repeats}"
        )
    for r in counts:
        median = statistics.median(times[r])
        print(
            f"  {r} rank(s): {median:.1f} s [{', '.join(f'{t:.1f}' for t in times[r])}], "
            f"{steps[r]} steps, {1e9 * median / (steps[r] * grains):.0f} ns per atom-step, "
            f"speed-up {reference / median:.2f}"
        )


if __name__ == "__main__":
    main()
