"""Reading biaxial runs for the figure scripts: `--run LABEL=DIR` arguments."""

import argparse
import sys
from pathlib import Path

from granacoustics.runs.biaxial import SERIES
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


def _refuse(message):
    sys.stderr.write(f"{Path(sys.argv[0]).name}: error: {message}\n")
    raise SystemExit(2)
