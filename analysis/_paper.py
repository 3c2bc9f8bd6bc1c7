"""Reading a `granacoustics paper` directory for the figure scripts: `--dir DIR --out FILE`."""

import argparse
from pathlib import Path


def main(name, description):
    from granacoustics.errors import ParameterError
    from granacoustics.paper.figures import FIGURES

    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--dir", type=Path, required=True, help="the directory of granacoustics paper")
    parser.add_argument("--out", type=Path, required=True, help="the figure file (PNG, PDF, SVG)")
    args = parser.parse_args()
    try:
        FIGURES[name](args.dir).savefig(args.out, dpi=150)
    except (ParameterError, FileNotFoundError) as err:
        parser.exit(2, f"{parser.prog}: error: {err}\n")
