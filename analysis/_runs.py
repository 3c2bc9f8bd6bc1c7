"""Reading biaxial runs for the figure scripts (`--run LABEL=DIR` arguments), and the check of
an --out that the report scripts make before their work."""

import argparse
import os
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
