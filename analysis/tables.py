"""Tables 2 and 5 of the paper (Markdown) from a `granacoustics paper` directory.

python analysis/tables.py --dir PAPER_DIR [--amplitude 1e-9]
"""

import argparse
import json
from pathlib import Path

from granacoustics.paper.figures import PLAN, speeds
from granacoustics.paper.pipeline import tables

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--dir", type=Path, required=True)
parser.add_argument("--amplitude", type=float, help="|p_a| (default: the plan's table_amplitude)")
args = parser.parse_args()
amplitude = args.amplitude or json.loads((args.dir / PLAN).read_text())["table_amplitude"]
table2, table5 = tables(speeds(args.dir), amplitude)
print(f"Table 2: relative loss of pulse speed, |p_a| = {amplitude:g} (p_a < 0, p_a > 0)")
for mode, losses in table2.items():
    for process, values in losses.items():
        print(f"| {mode} | {process} | {values[0]:+.3f} | {values[1]:+.3f} |")
print("Table 5: anisotropy A = 2 (c1 - c2) / (c1 + c2) (p_a < 0, p_a > 0)")
for experiment, values in table5.items():
    print(f"| {experiment} | {values[0]:+.3f} | {values[1]:+.3f} |")
