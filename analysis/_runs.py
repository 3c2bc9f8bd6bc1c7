"""Reading biaxial runs for the figure scripts (`--run LABEL=DIR` arguments), the packings of a
model whose states the analyses of runs start from, and the check of an --out that the report
scripts make before their work."""

import argparse
import os
import sys
from pathlib import Path

from granacoustics.errors import ParameterError
from granacoustics.runs.biaxial import SERIES
from granacoustics.storage.catalog import STATES, Catalog
from granacoustics.storage.series import read_series


def parser(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument(
        "--run",
        action="append",
        required=True,
        metavar="LABEL=DIR",
        help="a biaxial run directory, e.g. compression=RUN/biaxial_compression",
    )
    p.add_argument("--out", type=Path, required=True, help="the figure file (PNG, PDF, SVG)")
    return p


def load_runs(arguments):
    runs = {}
    for argument in arguments:
        label, _, directory = argument.partition("=")
        if not directory:
            _refuse(f"--run {argument!r}: expected LABEL=DIR")
        if not (Path(directory) / SERIES).is_file():
            _refuse(f"--run {argument!r}: {directory} holds no {SERIES} (make the run with granacoustics biaxial)")
        runs[label] = read_series(Path(directory) / SERIES)[0]
    return runs


def packings_with_states(model):
    """[(seed, plan, {mode: run directory})] of a `granacoustics paper` directory's finished
    packings, each with its plan's static state in both runs; ParameterError naming --model
    if it has none, or a packing whose runs (not its results alone) are not kept."""
    # the pipeline's modules load in the analyses of runs alone, not in every figure script
    from granacoustics.paper.ensemble import finished_seeds
    from granacoustics.paper.pipeline import MODES, packing_plan

    seeds = finished_seeds(model)
    if not seeds:
        raise ParameterError(f"--model {model}: no finished packing (granacoustics paper --seeds makes them)")
    found = []
    for seed, directory in seeds.items():
        plan, runs = packing_plan(directory), {mode: directory / mode for mode in MODES}
        for run in runs.values():
            if plan.static not in {entry["name"] for entry in Catalog(run, STATES, writer=False).entries}:
                raise ParameterError(
                    f"--model {model}: seed {seed} has no {plan.static} state in {run} (its results alone are kept?)"
                )
        found.append((seed, plan, runs))
    return found


def _refuse(message):
    sys.stderr.write(f"{Path(sys.argv[0]).name}: error: {message}\n")
    raise SystemExit(2)


def refuse_unwritable(parser, option, path, directory=False):
    """Stop with parser.error, in one line, unless `path` can be written: a file whose
    folder is made where missing, or (directory) a folder made where missing. A page is
    written after its runs are read: a place it cannot go is refused before that."""
    folder = path if directory else path.parent
    if folder.exists() and not folder.is_dir():
        parser.error(f"{option} {path}: {folder} is not a directory")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        parser.error(f"{option} {path}: {error.strerror}")
    if not os.access(folder, os.W_OK) or (not directory and path.is_dir()):
        parser.error(f"{option} {path}: not a {'directory' if directory else 'file'} that can be written")
