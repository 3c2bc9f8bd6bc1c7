"""What the biaxial scene's step costs with each neighbour skin, with rolling resistance,
with its M_s count, with slip activation, and at fewer grains of the same packing.

    .venv/bin/python benchmarks/step_cost.py --packing DIR [--skins 0.01,0.02,0.05,0.1]
        [--rolling | --count | --activation TAU | --sizes F1,F2,...] [--steps 3000]
        [--strain-rate R] [--repeats 3]

DIR is a prepared packing (granacoustics prepare). Each variant sets the biaxial
compression up from the packing as `granacoustics biaxial` does and runs --steps
steps at --strain-rate (default the packing's scene's), the variants alternating
in each round so that the machine's drift falls on all alike. Printed: each
variant's median loop time per atom-step (LAMMPS's Pair and Modify sections
beside it) and the list builds in the window.

- skins (in mean grain diameters): also the builds a run to 1 % strain takes (the
  fastest grains, at the driven wall, move by strain x height; a build when one
  moved skin / 2): a smaller skin has fewer open pairs in the list to look at every
  step, and more builds. The integrator has the lists built before any grain can have
  moved half the skin (fix nve/disk reneighbor yes), so no skin misses a contact
  (tests/test_biaxial.py).
- --rolling: the default skin without and with the scene's rolling resistance
  (`[rolling]`, enabled), and the ratio of the two (the goal: at most 1.15).
- --count: the scene as it runs, M_s counted at its records (fix sliding/contacts), and
  the same without that fix: what the count costs when the scene asks for it at its
  records, against a deck that has none.
- --activation TAU: the paper's slip rule against slip activation (Eq. 13) with its time
  TAU in t_a, and the ratio of the two.
- --sizes F1,F2,...: the packing cut to its lower left corner square holding about the
  fraction F of its grains (the others deleted), so that each size has the same contacts
  per grain: how the cost of a step grows with the grains a core holds, with the Pair
  time per contact. The cut's free edges relax: keep --steps short (a few hundred), and
  see the contacts per grain at the window's start and end.
"""

import argparse
import dataclasses
import json
import math
import statistics
import tempfile
from pathlib import Path

from granacoustics.engine.contact import sliding_counts
from granacoustics.engine.decks import deck_path
from granacoustics.engine.profiling import lammps_timing, timing_breakdown
from granacoustics.engine.session import Session
from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import NEIGHBOR_SKIN, setup_variables

MIN_CORNER_GRAINS = 16  # a corner of about 4 x 4 grains, the least that is still a packing
# the M_s count taken out of the set-up: nothing refers to it then
WITHOUT_COUNT = (("thermo_style", "custom", "step"), ("unfix", "sliding"))


def one_window(packing, scene, skin, steps, log, commands=(), contacts=False):
    """(LAMMPS timing totals, list builds, grains, and with `contacts` the grain contacts at
    the start and at the end (M_s's count, as the scene's records take it), else None) of
    `steps` steps of the compression set up with `skin` (mean grain diameters)."""
    summary = json.loads((packing / "packing.json").read_text())
    variables = setup_variables(scene, packing / "packing.restart", summary["walls"], "compression")
    variables["skin"] = skin * float(scene.diameters.mean())
    with lammps_timing(log):
        with Session() as session:
            session.include(deck_path("biaxial_setup.lmp"), **variables)
            session.commands(*commands)
            session.run(0)
            grains = session.lmp.get_natoms()
            counted = [sliding_counts(session, "sliding")["contacts"]] if contacts else None
            session.run(steps, pre=False)
            if contacts:
                counted.append(sliding_counts(session, "sliding")["contacts"])
    return timing_breakdown(log), list_builds(log), grains, counted


def corner_commands(walls, fraction):
    """LAMMPS commands that delete the grains outside the lower left corner square of the
    walls' box whose area is `fraction` of the box's (atom IDs kept: the springs are keyed by them)."""
    side = math.sqrt(fraction)
    x = walls["left"] + side * (walls["right"] - walls["left"])
    y = walls["bottom"] + side * (walls["top"] - walls["bottom"])
    return (
        ("region", "corner", "block", walls["left"], x, walls["bottom"], y, -0.5, 0.5, "units", "box"),
        ("group", "corner", "region", "corner"),
        ("group", "outside", "subtract", "all", "corner"),
        ("delete_atoms", "group", "outside", "compress", "no"),
    )


def list_builds(log):
    """Neighbour list builds of the last run in a LAMMPS log."""
    counts = [int(line.split("=")[1]) for line in Path(log).read_text().splitlines() if "Neighbor list builds" in line]
    return counts[-1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--packing", type=Path, required=True)
    parser.add_argument("--skins", default="0.01,0.02,0.05,0.1", help="mean grain diameters, comma-separated")
    kind = parser.add_mutually_exclusive_group()
    kind.add_argument("--rolling", action="store_true", help="rolling resistance off and on, not the skins")
    kind.add_argument("--count", action="store_true", help="with and without the M_s count, not the skins")
    kind.add_argument("--activation", type=float, metavar="TAU", help="the paper's slip rule and Eq. 13 at TAU t_a")
    kind.add_argument("--sizes", metavar="F1,F2,...", help="fractions in (0, 1] of the grains, comma-separated")
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--strain-rate", type=float, default=None, help="per t* (default the scene's)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    try:
        skins = [float(s) for s in args.skins.split(",")]
    except ValueError:
        raise SystemExit(f"--skins must be numbers separated by commas, got {args.skins!r}") from None
    if not all(0.0 < s < math.inf for s in skins):
        raise SystemExit(f"--skins must be finite and > 0, got {args.skins}")
    if args.steps < 1 or args.repeats < 1:
        raise SystemExit("--steps and --repeats must be >= 1")
    if args.activation is not None and not 0.0 < args.activation < math.inf:
        raise SystemExit(f"--activation must be a time > 0 in t_a, got {args.activation}")
    fractions = None
    if args.sizes is not None:
        try:
            fractions = [float(f) for f in args.sizes.split(",")]
        except ValueError:
            raise SystemExit(f"--sizes must be fractions separated by commas, got {args.sizes!r}") from None
        if not all(0.0 < f <= 1.0 for f in fractions):
            raise SystemExit(f"--sizes must be fractions in (0, 1], got {args.sizes}")
    if not (args.packing / "packing.restart").is_file():
        raise SystemExit(f"--packing {args.packing}: no packing.restart (granacoustics prepare makes one)")
    overrides = {} if args.strain_rate is None else {"biaxial": {"strain_rate": args.strain_rate}}
    try:
        scene = load_scene(args.packing / "scene.toml", overrides=overrides)
    except ParameterError as error:
        raise SystemExit(f"--strain-rate: {error}") from None

    if fractions is not None and min(fractions) * scene.grains.n_grains < MIN_CORNER_GRAINS:
        raise SystemExit(
            f"--sizes must leave at least {MIN_CORNER_GRAINS} of the packing's {scene.grains.n_grains} grains "
            f"(fractions >= {MIN_CORNER_GRAINS / scene.grains.n_grains:g}), got {args.sizes}"
        )

    rolling_on = dataclasses.replace(scene, rolling=dataclasses.replace(scene.rolling, enabled=True))
    if args.rolling:
        variants = {"without rolling": (scene, NEIGHBOR_SKIN, ()), "with rolling": (rolling_on, NEIGHBOR_SKIN, ())}
    elif args.count:
        variants = {"with the M_s count": (scene, NEIGHBOR_SKIN, ()), "without": (scene, NEIGHBOR_SKIN, WITHOUT_COUNT)}
    elif args.activation is not None:
        rules = {
            "the paper's slip rule": {"slip_rule": "paper"},
            f"slip activation, tau = {args.activation:g} t_a": {
                "slip_rule": "activation",
                "slip_time": args.activation,
            },
        }
        variants = {
            name: (load_scene(args.packing / "scene.toml", overrides={**overrides, "contact": rule}), NEIGHBOR_SKIN, ())
            for name, rule in rules.items()
        }
    elif fractions is not None:
        walls = json.loads((args.packing / "packing.json").read_text())["walls"]
        variants = {
            f"fraction {f:g}": (scene, NEIGHBOR_SKIN, corner_commands(walls, f) if f < 1 else ()) for f in fractions
        }
    else:
        variants = {f"skin {skin:g} d": (scene, skin, ()) for skin in skins}
    times = {name: [] for name in variants}
    builds, grains, contacts = {}, {}, {}
    with tempfile.TemporaryDirectory() as scratch:
        for _ in range(args.repeats):
            for name, (variant, skin, commands) in variants.items():
                log = Path(scratch) / "log"
                totals, builds[name], grains[name], counted = one_window(
                    args.packing, variant, skin, args.steps, log, commands, contacts=fractions is not None
                )
                per_atom_step = 1e9 / (totals["steps"] * grains[name])
                times[name].append({k: totals[k] * per_atom_step for k in ("Loop", "Pair", "Modify")})
                if counted:
                    contacts[name] = counted
                    # per contact: the pair's work goes as the contacts, which the cut's edges may lose
                    times[name][-1]["per contact"] = times[name][-1]["Pair"] * grains[name] / (sum(counted) / 2)

    # a square packing's height, in diameters about the square root of its grains
    height = scene.diameters.mean() * scene.grains.n_grains**0.5
    rate = scene.biaxial.strain_rate
    print(f"{scene.grains.n_grains} grains, {args.steps} steps at {rate:g} / t*, median of {args.repeats}")
    for name, (_, skin, _) in variants.items():
        median = {k: statistics.median(t[k] for t in times[name]) for k in ("Loop", "Pair", "Modify")}
        line = (
            f"  {name}: {median['Loop']:.1f} ns per atom-step (Pair {median['Pair']:.1f}, "
            f"Modify {median['Modify']:.1f}), {builds[name]} list builds in the window"
        )
        if fractions is not None:
            start, end = (c / grains[name] for c in contacts[name])
            per_contact = statistics.median(t["per contact"] for t in times[name])
            line = (
                f"  {grains[name]} grains ({name}): {median['Loop']:.1f} ns per atom-step (Pair {median['Pair']:.1f}, "
                f"Modify {median['Modify']:.1f}), Pair {per_contact:.1f} ns per contact-step, contacts per grain "
                f"{start:.2f} -> {end:.2f}"
            )
        elif not (args.rolling or args.count or args.activation is not None):
            line += f", about {0.01 * height / (0.5 * skin * scene.diameters.mean()):.0f} in a run to 1 % strain"
        print(line)
    if args.rolling:
        ratios = [on["Loop"] / off["Loop"] for off, on in zip(times["without rolling"], times["with rolling"])]
        print(f"  with / without rolling: {statistics.median(ratios):.2f} (median of the rounds' ratios; goal <= 1.15)")
    if args.count:
        ratios = [on["Loop"] / off["Loop"] for on, off in zip(times["with the M_s count"], times["without"])]
        print(f"  with / without the M_s count: {statistics.median(ratios):.3f} (median of the rounds' ratios)")
    if args.activation is not None:
        paper, activation = (times[name] for name in variants)
        ratios = [a["Loop"] / p["Loop"] for p, a in zip(paper, activation)]
        print(f"  slip activation / the paper's rule: {statistics.median(ratios):.2f} (median of the rounds' ratios)")


if __name__ == "__main__":
    main()
