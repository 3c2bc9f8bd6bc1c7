"""Cost of the biaxial scene against bare LAMMPS with stock styles, one run, medians.

    .venv/bin/python benchmarks/biaxial_vs_bare.py [--grains 1024] [--steps 40000] [--repeats 3]
    .venv/bin/python benchmarks/biaxial_vs_bare.py --full --steps 2000000 [--keep RUN]  # the whole 1 % compression

Ours: `granacoustics biaxial` (plugin walls under pressure and velocity, absorbing
walls, sliding-contact count, Python records and strain regression between
chunks, HDF5 series, checkpoints) at the paper's strain rate. Bare: the same
packing and grain contact law (pair granular), `fix wall/gran` planes at the
same positions, nve/sphere, plain `run` - what LAMMPS alone would do, without
pressure, absorption, strain or records. Both run about the same number of steps
(ours ends on a checkpoint), alternately, `repeats` times, set-up included; the
ratio of the median times per step is reported, and the time of a compression
to 1 % strain extrapolated from ours.
"""

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from granacoustics.biaxial import SERIES, biaxial, setup_variables
from granacoustics.prepare import PACKING, SUMMARY, prepare
from granacoustics.scene import load_scene
from granacoustics.series import read_series
from granacoustics.session import Session


def bare_run(scene, packing_dir, steps):
    """Seconds per step of the packing under LAMMPS alone: fixed `fix wall/gran` planes
    where the walls are, each with the contact law of that wall (the absorbing ones
    soft and damped, as the packing was made: with the grains' law on every wall it
    is not at rest and comes apart), no pressure, no motion, no records."""
    law = scene.law
    walls = json.loads((packing_dir / SUMMARY).read_text())["walls"]
    v = setup_variables(scene, packing_dir / PACKING, walls, "compression")
    planes = {"left": ("xplane", walls["left"], "NULL"), "right": ("xplane", "NULL", walls["right"]),
              "bottom": ("yplane", walls["bottom"], "NULL"), "top": ("yplane", "NULL", walls["top"])}
    with Session() as session:
        session.commands(
            ("read_restart", packing_dir / PACKING),
            ("comm_modify", "vel", "yes"),
            ("pair_style", "granular"),
            ("pair_coeff", "*", "*", "hooke", law.kn, law.gamma_n, "tangential", "linear_history",
             law.kt, law.xgammat, law.mu, "damping", "velocity"),
            ("neighbor", v["skin"], "bin"), ("neigh_modify", "delay", 0, "every", 1, "check", "yes"),
            ("timestep", law.timestep),
            ("fix", "integrate", "all", "nve/sphere", "disc"), ("fix", "plane", "all", "enforce2d"),
            *(("fix", f"{side}_wall", "all", "wall/gran", "granular", "hooke", v[f"{side}_kn"], v[f"{side}_gamman"],
               "tangential", "linear_nohistory", 0.0, 0.0, "damping", "velocity", *plane)
              for side, plane in planes.items()),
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


def full_compression(scene, packing_dir, bare_steps, keep):
    """Ours: a whole compression to 1 % regression strain; bare: `bare_steps` steps at the
    start, side by side with ours (one core each), and again once ours is done."""
    from concurrent.futures import ProcessPoolExecutor

    steps = round(0.01 / scene.biaxial.strain_rate / scene.law.timestep)
    with ProcessPoolExecutor(2) as pool:
        ours = pool.submit(ours_run, scene, packing_dir, steps, keep)
        bare = [pool.submit(bare_run, scene, packing_dir, bare_steps).result()]
        t_ours = ours.result()[0]
        bare.append(pool.submit(bare_run, scene, packing_dir, bare_steps).result())
    return t_ours, bare


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grains", type=int, default=32 * 32)
    parser.add_argument("--steps", type=int, default=40_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--packing", type=Path, help="a prepared packing for these grains (made if absent)")
    parser.add_argument("--full", action="store_true",
                        help="ours: a whole compression to 1 %% strain; bare: --steps steps, at its start and end")
    parser.add_argument("--keep", type=Path, help="with --full: keep our run in this directory")
    args = parser.parse_args()
    scene = load_scene(overrides={"grains": {"n_grains": args.grains}})
    with tempfile.TemporaryDirectory() as tmp:
        packing_dir = args.packing or Path(tmp) / "packing"
        if not (packing_dir / PACKING).exists():
            prepare(scene, packing_dir, quiet=True)
        if args.full:
            start = time.perf_counter()
            t_ours, bare = full_compression(scene, packing_dir, args.steps, args.keep)
            t_bare = statistics.mean(bare)
            print(f"compression of {args.grains} grains to 1 % strain: {(time.perf_counter() - start) / 60:.1f} min")
            print(f"ours {1e9 * t_ours / args.grains:.0f}, bare {1e9 * t_bare / args.grains:.0f} ns per atom-step "
                  f"(at the start and the end: {[round(1e9 * t / args.grains) for t in bare]}), "
                  f"ratio {t_ours / t_bare:.3f} (goal <= 1.15)")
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
    print(f"compression to 1 % strain: {steps_to_one_percent:.3g} steps at the strain rate measured "
          f"({nominal:.3g} at the walls' rate), about {t_ours * steps_to_one_percent / 60:.0f} min for ours")


if __name__ == "__main__":
    main()
