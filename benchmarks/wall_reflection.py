"""Energy reflection of a pulse at the walls of fix wall/biaxial: stiff walls and
absorbing walls under several damping rules, against 1D impedance theory.

    .venv/bin/python benchmarks/wall_reflection.py [--grains 16384] [--markdown]

A chain of 1024 unit disks (Kn = 2000 p*) ends on the wall under test; the
absorbing walls are those of a packing of --grains grains (stiffness Kn/sqrt(N)).
"""

import argparse
import time

from granacoustics.model.params import ContactParameters
from granacoustics.model.units import contact_law, disk_masses
from granacoustics.model.walls import ABSORBING_RULES, absorbing_wall
from granacoustics.runs.absorption import chain_reflection, impedance_reflection

WIDTHS = (3.0, 10.0, 30.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grains", type=int, default=128 * 128, help="N of the packing the walls are for")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args()
    if args.grains < 1:
        parser.error(f"--grains must be >= 1, got {args.grains}")

    m = float(disk_masses(1.0))
    law = contact_law(ContactParameters(), [m, m])
    walls = [("stiff, undamped", law.kn, 0.0), ("stiff, grain damping", law.kn, law.gamma_n)]
    walls += [(f"absorbing, {rule}", *absorbing_wall(law.kn, args.grains, m, rule)) for rule in ABSORBING_RULES]

    header = ["wall", "k_w / Kn", "gamma_w / sqrt(Kn m)"]
    header += [f"R (w = {w:g} d)" for w in WIDTHS] + [f"theory (w = {w:g} d)" for w in WIDTHS]
    rows = []
    start = time.perf_counter()
    for name, k, gamma in walls:
        measured = [chain_reflection(k, gamma, width=w) for w in WIDTHS]
        theory = [impedance_reflection(k, gamma, law.kn, m, w) for w in WIDTHS]
        rows.append(
            [name, f"{k / law.kn:.4g}", f"{gamma / (law.kn * m) ** 0.5:.3g}"] + [f"{r:.4f}" for r in measured + theory]
        )
    if args.markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for row in rows:
            print("| " + " | ".join(row) + " |")
    else:
        widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
        for row in [header, *rows]:
            print("  ".join(v.ljust(w) for v, w in zip(row, widths)))
    print(f"\n{len(rows) * len(WIDTHS)} runs in {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
