"""Cost of the biaxial scene against bare LAMMPS with stock styles, one run, medians.

    .venv/bin/python benchmarks/biaxial_vs_bare.py [--grains 1024] [--steps 40000] [--repeats 3]
    .venv/bin/python benchmarks/biaxial_vs_bare.py --full --packing DIR [--segments 10] [--keep RUN]
    .venv/bin/python benchmarks/biaxial_vs_bare.py --states RUN --packing DIR [--segments 5] [--steps 40000]

--full: ours compresses to 1 % in --segments parts, each followed by bare
LAMMPS for a tenth of its steps on the same core, from the checkpoint where
ours stopped, so that every ratio is taken under the same load and on the same
state of the packing (a packing at 1 % strain costs 13 % more per step than at
rest, in bare LAMMPS too); the median and the whole-run ratio are printed.
--states RUN: the same comparison on checkpoints of a kept run, without making
the run again: at each of --segments checkpoints spread over it, ours resumes
for --steps and bare runs as long from the same checkpoint, --repeats times.

Ours: `granacoustics biaxial` (plugin walls under pressure and velocity, absorbing
walls, sliding-contact count, Python records and strain regression between
chunks, HDF5 series, checkpoints) at the paper's strain rate. Bare: the same
packing and grain contact law (LAMMPS's pair granular), `fix wall/gran` planes at the
same positions, nve/sphere, plain `run` - what LAMMPS alone would do, without
pressure, absorption, strain or records. Both run about the same number of steps
(ours ends on a checkpoint), alternately, `repeats` times, set-up included; the
ratio of the median times per step is reported, and the time of a compression
to 1 % strain extrapolated from ours.
"""

import argparse
import json
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from granacoustics.engine.contact import stock_pair_commands
from granacoustics.engine.session import Session
from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import SERIES, biaxial, setup_variables
from granacoustics.runs.prepare import PACKING, SUMMARY, prepare
from granacoustics.storage.catalog import Catalog
from granacoustics.storage.series import read_series


def bare_run(scene, packing_dir, steps, state=None):
    """Seconds per step of the packing under LAMMPS alone: fixed `fix wall/gran` planes
    where the walls are, each with the contact law of that wall (the absorbing ones
    soft and damped, as the packing was made: with the grains' law on every wall it
    is not at rest and comes apart), no pressure, no motion, no records.
    state: (restart file, walls) of a checkpoint to start from instead of the packing."""
    law = scene.law
    restart, walls = state or (packing_dir / PACKING, json.loads((packing_dir / SUMMARY).read_text())["walls"])
    v = setup_variables(scene, restart, walls, "compression")
    planes = {
        "left": ("xplane", walls["left"], "NULL"),
        "right": ("xplane", "NULL", walls["right"]),
        "bottom": ("yplane", walls["bottom"], "NULL"),
        "top": ("yplane", "NULL", walls["top"]),
    }
    with Session() as session:
        session.commands(
            ("read_restart", restart),
            ("comm_modify", "vel", "yes"),
            *stock_pair_commands(law),
            ("neighbor", v["skin"], "bin"),
            ("neigh_modify", "delay", 0, "every", 1, "check", "yes"),
            ("timestep", law.timestep),
            ("fix", "integrate", "all", "nve/sphere", "disc"),
            ("fix", "plane", "all", "enforce2d"),
            *(
                (
                    "fix",
                    f"{side}_wall",
                    "all",
                    "wall/gran",
                    "granular",
                    "hooke",
                    v[f"{side}_kn"],
                    v[f"{side}_gamman"],
                    "tangential",
                    "linear_nohistory",
                    0.0,
                    0.0,
                    "damping",
                    "velocity",
                    *plane,
                )
                for side, plane in planes.items()
            ),
            ("thermo", steps),
        )
        start = time.perf_counter()
        session.run(steps)
        return (time.perf_counter() - start) / steps


def ours_run(scene, packing_dir, steps, keep=None):
    """Seconds per step and strain per step of a biaxial run of about `steps` steps
    (it ends on a checkpoint); its run directory is `keep` if given."""
    strain = steps * scene.law.timestep * scene.biaxial.strain_rate
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = keep or Path(tmp) / "run"
        start = time.perf_counter()
        biaxial(scene, packing_dir, run_dir, quiet=True, max_strain=strain)
        elapsed = time.perf_counter() - start
        series = read_series(run_dir / SERIES)[0]
    steps_done = series["step"][-1] - series["step"][0]
    return elapsed / steps_done, series["strain_yy"][-1] / steps_done


def full_compression(scene, packing_dir, run_dir, strain, segments, bare_fraction):
    """Ours: the whole compression to `strain` (regression strain), in `segments`
    resumed parts; after each part, bare LAMMPS for `bare_fraction` of its steps, in
    this process: each ratio compares the two on one core under the same load.
    Returns (ours' seconds, ours' steps, bare seconds per step) of each part."""
    parts = []
    for k in range(1, segments + 1):
        catalog = Catalog(run_dir)
        first = catalog.last["step"] if catalog.last else None
        start = time.perf_counter()
        catalog = biaxial(
            scene, packing_dir, run_dir, quiet=True, resume=first is not None, max_strain=strain * k / segments
        )
        elapsed = time.perf_counter() - start
        begin = first if first is not None else read_series(run_dir / SERIES)[0]["step"][0]
        steps = int(catalog.last["step"] - begin)
        if steps == 0:
            continue  # a part a kept run had done already
        # bare from where ours stopped: a deformed packing costs more per step than the packing at rest
        state = (run_dir / catalog.last["file"], catalog.last["walls"])
        parts.append((elapsed, steps, bare_run(scene, packing_dir, max(1000, round(bare_fraction * steps)), state)))
        print(
            f"part {k}/{segments}: ours {1e9 * elapsed / steps / scene.grains.n_grains:.0f}, bare "
            f"{1e9 * parts[-1][2] / scene.grains.n_grains:.0f} ns per atom-step",
            flush=True,
        )
    return parts


def state_pairs(scene, packing_dir, run_dir, segments, steps, repeats):
    """(checkpoint, ours' seconds per step, bare's) at `segments` checkpoints of a kept
    run: ours resumes a copy of the run cut at the checkpoint, for about `steps`."""
    entries = Catalog(run_dir).entries
    chosen = [entries[round(k * (len(entries) - 1) / max(1, segments - 1))] for k in range(segments)]
    strain_per_step = scene.biaxial.strain_rate * scene.law.timestep
    pairs = []
    for entry in chosen:
        ours, bare = [], []
        for _ in range(repeats):
            with tempfile.TemporaryDirectory() as tmp:
                copy = Path(tmp) / "run"
                (copy / "checkpoints").mkdir(parents=True)
                for name in ("scene.toml", "biaxial.vars.lmp", SERIES):
                    shutil.copy(run_dir / name, copy / name)
                shutil.copy(run_dir / entry["file"], copy / entry["file"])
                cut = entries[: entries.index(entry) + 1]
                (copy / "catalog.json").write_text(json.dumps({"checkpoints": cut}))
                start = time.perf_counter()
                catalog = biaxial(
                    scene,
                    packing_dir,
                    copy,
                    quiet=True,
                    resume=True,
                    max_strain=entry["strain_yy"] + steps * strain_per_step,
                )
                ours.append((time.perf_counter() - start) / (catalog.last["step"] - entry["step"]))
            bare.append(bare_run(scene, packing_dir, steps, (run_dir / entry["file"], entry["walls"])))
        pairs.append((entry, statistics.median(ours), statistics.median(bare)))
        n = scene.grains.n_grains
        print(
            f"{entry['name']} (strain {entry['strain_yy']:.2e}): ours {1e9 * pairs[-1][1] / n:.0f}, "
            f"bare {1e9 * pairs[-1][2] / n:.0f} ns per atom-step",
            flush=True,
        )
    return pairs


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grains", type=int, default=32 * 32)
    parser.add_argument("--steps", type=int, default=40_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--packing", type=Path, help="a prepared packing for these grains (made if absent)")
    parser.add_argument(
        "--full",
        action="store_true",
        help="ours: a whole compression to 1 %% strain in --segments parts, each followed by bare "
        "LAMMPS for --bare-fraction of its steps",
    )
    parser.add_argument("--segments", type=int, default=10)
    parser.add_argument("--strain", type=float, default=0.01, help="with --full: the strain to reach")
    parser.add_argument("--bare-fraction", type=float, default=0.1)
    parser.add_argument("--keep", type=Path, help="with --full: keep our run in this directory (resumed if there)")
    parser.add_argument("--states", type=Path, help="a kept run: compare on --segments of its checkpoints")
    args = parser.parse_args()
    if min(args.steps, args.repeats, args.segments) < 1:
        parser.error(
            f"--steps, --repeats and --segments must be >= 1, got {args.steps}, {args.repeats}, {args.segments}"
        )
    if not 0.0 < args.bare_fraction <= 1.0:
        parser.error(f"--bare-fraction must be in (0, 1], got {args.bare_fraction}")
    try:
        load_scene(overrides={"biaxial": {"max_strain": args.strain}})
    except ParameterError as error:
        parser.error(f"--strain: {error}")
    try:  # a kept run resumes only with its own scene
        scene = (
            load_scene(args.states / "scene.toml")
            if args.states
            else load_scene(overrides={"grains": {"n_grains": args.grains}})
        )
    except ParameterError as error:
        parser.error(f"{'--states' if args.states else '--grains'}: {error}")
    with tempfile.TemporaryDirectory() as tmp:
        packing_dir = args.packing or Path(tmp) / "packing"
        if not (packing_dir / PACKING).exists():
            prepare(scene, packing_dir, quiet=True)
        if args.states:
            pairs = state_pairs(scene, packing_dir, args.states, args.segments, args.steps, args.repeats)
            print(
                f"ratio ours / bare on the same checkpoints, median: "
                f"{statistics.median(o / b for _, o, b in pairs):.3f} (goal <= 1.15)"
            )
            return
        if args.full:
            parts = full_compression(
                scene, packing_dir, args.keep or Path(tmp) / "run", args.strain, args.segments, args.bare_fraction
            )
            wall, steps = sum(p[0] for p in parts), sum(p[1] for p in parts)
            print(
                f"compression of {args.grains} grains to {100 * args.strain:g} % strain: {wall / 60:.1f} min, "
                f"{steps} steps, {args.grains * steps / wall:.3g} atom-steps per second, set-up included"
            )
            print(
                "ns per atom-step, ours / bare, each part: "
                + ", ".join(f"{1e9 * t / n / args.grains:.0f}/{1e9 * b / args.grains:.0f}" for t, n, b in parts)
            )
            print(
                f"ratio ours / bare: median of the parts {statistics.median(t / n / b for t, n, b in parts):.3f}, "
                f"whole run {wall / sum(n * b for _, n, b in parts):.3f} (goal <= 1.15)"
            )
            return
        ours, bare, rates = [], [], []
        for _ in range(args.repeats):
            per_step, strain_per_step = ours_run(scene, packing_dir, args.steps)
            ours.append(per_step)
            rates.append(strain_per_step)
            bare.append(bare_run(scene, packing_dir, args.steps))
    t_ours, t_bare = statistics.median(ours), statistics.median(bare)
    # the regression strain, not the walls', sets the steps: with soft walls it grows slower
    nominal = 0.01 / scene.biaxial.strain_rate / scene.law.timestep
    steps_to_one_percent = 0.01 / statistics.median(rates)
    per_atom = [round(1e9 * t / args.grains) for t in ours], [round(1e9 * t / args.grains) for t in bare]
    print(f"{args.grains} grains, about {args.steps} steps a run, median of {args.repeats}, set-up included")
    print(f"ours: {1e9 * t_ours / args.grains:.0f} ns per atom-step  (runs {per_atom[0]})")
    print(f"bare: {1e9 * t_bare / args.grains:.0f} ns per atom-step  (runs {per_atom[1]})")
    print(f"ratio ours / bare: {t_ours / t_bare:.3f} (goal <= 1.15)")
    print(
        f"compression to 1 % strain: {steps_to_one_percent:.3g} steps at the strain rate measured "
        f"({nominal:.3g} at the walls' rate), about {t_ours * steps_to_one_percent / 60:.0f} min for ours"
    )


if __name__ == "__main__":
    main()
