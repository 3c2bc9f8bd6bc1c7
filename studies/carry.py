"""Carry the unfinished packings of a study from one machine to the next.

A packing of 64 x 64 takes longer than a session, and a new machine starts with an empty
RUNS: the packings in progress would start again from nothing every time. `save` copies
what each unfinished packing needs to go on (its plan and scene, its packing, each biaxial
run's catalog, series and newest checkpoint, the checkpoints its states start from, and its
states) into CARRY, a few MB a packing, to be committed; `restore` puts them back into an
empty RUNS, where the study resumes them (`granacoustics paper` takes the catalog's newest
checkpoint and goes on from there).
Replays are not carried: a packing's sweeps are made again, bitwise the same.

    .venv/bin/python studies/carry.py save RUNS CARRY       (best with the study paused)
    .venv/bin/python studies/carry.py restore CARRY RUNS    (before the study starts)

RUNS holds STUDY/MODEL_GRAINS/seed_S packings (studies/queue.sh's RUNS). `save` replaces
each unfinished packing's carry with its current one and drops the carry of a packing that
has finished (its results are kept by the study); a carried packing that RUNS does not hold
stays carried. `restore` copies a carried packing only into a RUNS that does not hold it.
"""

import argparse
import json
import math
import shutil
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from granacoustics.measure.events import PLATEAU
from granacoustics.model.scene import MODES, SCENE_FILE
from granacoustics.paper.figures import PAPER_SUMMARY, PLAN
from granacoustics.paper.pipeline import TIMINGS
from granacoustics.runs.biaxial import SERIES, VARIABLES
from granacoustics.runs.states import quiet_checkpoint
from granacoustics.storage.catalog import CATALOG, STATES, Catalog
from granacoustics.storage.series import read_series

PACKINGS = "*/*/seed_*"  # RUNS/STUDY/MODEL_GRAINS/seed_S
PACKING = "packing"


def carry_packing(packing, target):
    """Copy what the pipeline of `packing` (an unfinished seed_S directory) needs to go on
    into a new `target`: everything but its replays and the checkpoints no stage starts
    from. Each run's catalog is copied before its series (a checkpoint is entered after
    its rows are written), and the choice of checkpoints is made on the copies: nothing
    a running study writes is opened."""
    packing = Path(packing)
    with _replaced_whole(target) as staging:
        plan = json.loads((packing / PLAN).read_text())
        _copy(packing, staging, [name for name in (PLAN, SCENE_FILE, TIMINGS) if (packing / name).is_file()])
        _copy(packing, staging, [p.relative_to(packing) for p in sorted((packing / PACKING).glob("*")) if _kept(p)])
        for mode in MODES:
            if not (packing / mode / CATALOG).is_file():
                continue
            _copy(packing / mode, staging / mode, [CATALOG, SCENE_FILE, VARIABLES, SERIES])
            catalog = Catalog(staging / mode, writer=False)
            if catalog.last is None:
                continue
            _check_series(staging / mode, catalog, packing / mode / SERIES)
            checkpoints = {catalog.last["file"]} | starts_of_states(staging / mode, catalog, plan, mode)
            _copy(packing / mode, staging / mode, sorted(checkpoints))
            if (packing / mode / STATES).is_file():
                _copy(packing / mode, staging / mode, [STATES])
                states = Catalog(staging / mode, STATES, writer=False).entries
                _copy(packing / mode, staging / mode, [entry["file"] for entry in states])


@contextmanager
def _replaced_whole(target):
    """A new directory to fill, beside `target`, renamed over it once filled (a target left
    by a study stopped before it wrote a plan goes); nothing of it stays if filling fails."""
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        yield staging
        if target.exists():
            shutil.rmtree(target)
        staging.rename(target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def starts_of_states(run, catalog, plan, mode):
    """The files of the checkpoints that the plan's states may start from, of the strains
    the run has passed (the plan's strain, and in compression its load strains): the quiet
    checkpoint nearest each, and while the run goes on the checkpoints around it whose
    running medians later checkpoints can still change (PLATEAU.neighbours on each side)."""
    strains = [plan["strain"]] + (list(plan["load_strains"]) if mode == "compression" else [])
    sign = math.copysign(1.0, catalog.last["strain_yy"])
    done = sign * catalog.last["strain_yy"] >= plan["strain"]
    strains_yy = np.array([entry["strain_yy"] for entry in catalog.entries])
    files = set()
    for strain in (s for s in strains if sign * catalog.last["strain_yy"] >= s):
        files.add(quiet_checkpoint(run, sign * strain)["file"])
        if not done:
            nearest = int(np.argmin(np.abs(strains_yy - sign * strain)))
            around = catalog.entries[max(0, nearest - PLATEAU.neighbours) : nearest + PLATEAU.neighbours + 1]
            files.update(entry["file"] for entry in around)
    return files


def _kept(path):
    return path.is_file() and not path.name.endswith(".lock")


def _copy(source, target, names):
    for name in names:
        (target / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source / name, target / name)


def _check_series(run, catalog, original):
    """Refuse a copied series that HDF5 cannot read, or that ends before the catalog's
    newest checkpoint (caught while the study wrote it): save again."""
    try:
        steps = read_series(run / SERIES)[0]["step"]
    except (OSError, KeyError) as error:
        sys.exit(f"{original}: its copy cannot be read ({error}); save again, or pause the study first")
    if len(steps) == 0 or steps[-1] < catalog.last["step"]:
        sys.exit(f"{original}: its copy ends before its newest checkpoint; save again, or pause the study first")


def save(runs, carry):
    """Carry every unfinished packing of `runs` into `carry`; returns (carried, dropped) paths."""
    carried, dropped = [], []
    for packing in sorted(Path(runs).glob(PACKINGS)):
        target = Path(carry) / packing.relative_to(runs)
        if (packing / PAPER_SUMMARY).exists():
            if target.exists():
                shutil.rmtree(target)
                dropped.append(target)
        elif (packing / PLAN).exists():
            carry_packing(packing, target)
            carried.append(target)
    return carried, dropped


def restore(carry, runs):
    """Copy each packing of `carry` that `runs` does not hold into it; returns their paths."""
    restored = []
    for carried in sorted(Path(carry).glob(PACKINGS)):
        target = Path(runs) / carried.relative_to(carry)
        if (target / PLAN).exists():
            continue
        with _replaced_whole(target) as staging:
            shutil.copytree(carried, staging, dirs_exist_ok=True)
        restored.append(target)
    return restored


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    verbs = parser.add_subparsers(dest="verb", required=True)
    verb = verbs.add_parser("save", help="RUNS' unfinished packings into CARRY")
    verb.add_argument("source", type=Path, metavar="RUNS")
    verb.add_argument("target", type=Path, metavar="CARRY")
    verb = verbs.add_parser("restore", help="CARRY's packings into RUNS, where it lacks them")
    verb.add_argument("source", type=Path, metavar="CARRY")
    verb.add_argument("target", type=Path, metavar="RUNS")
    args = parser.parse_args(argv)
    source_name, target_name = ("RUNS", "CARRY") if args.verb == "save" else ("CARRY", "RUNS")
    if not args.source.is_dir():
        sys.exit(f"{source_name} = {args.source}: not a directory")
    try:
        args.target.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        sys.exit(f"{target_name} = {args.target}: cannot be made a directory ({error.strerror})")
    # a disk that fills or a file that cannot be written: one line, and the staged copy is gone
    try:
        if args.verb == "save":
            carried, dropped = save(args.source, args.target)
            for path in carried:
                print(f"carried {path}")
            for path in dropped:
                print(f"dropped {path} (finished)")
        else:
            for path in restore(args.source, args.target):
                print(f"restored {path}")
    except OSError as error:
        sys.exit(f"{args.verb} {args.source} {args.target}: {error}")


if __name__ == "__main__":
    main()
