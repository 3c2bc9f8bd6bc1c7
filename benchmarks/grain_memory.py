"""What a grain costs in memory: the peak resident size of a process holding N disks in
LAMMPS (pair gran/hooke/disk with friction, the sliding-contacts fix, 100 steps, the
driver's gathers of positions and velocities), at two sizes; the slope is the cost of a
grain, the intercept a process's own. granacoustics.engine.memory's constants come from it.

    .venv/bin/python benchmarks/grain_memory.py [--sizes 10000,160000]

Disks on a triangular lattice, touching: six contacts each, more than the four of a
packing, so the slope is an upper bound for the contacts' share.
"""

import argparse
import json
import math
import resource
import subprocess
import sys

import numpy as np


def one_size(n_grains):
    from granacoustics.engine.disks import disk_scene
    from granacoustics.model.params import ContactParameters
    from granacoustics.model.units import contact_law
    from granacoustics.runs.verify import triangular_lattice

    columns = math.isqrt(n_grains)
    positions, box = triangular_lattice(columns, 2 * (n_grains // columns // 2), 1.0)
    diameters = np.ones(len(positions))
    law = contact_law(ContactParameters(mu=0.3), np.full(len(positions), math.pi / 4))
    with disk_scene(positions, diameters, box, law) as session:
        session.commands(
            ("fix", "move", "all", "nve/sphere", "disc"),
            ("fix", "sliding", "all", "sliding/contacts", 1, "mu", 0.3),
        )
        session.run(100)
        session.gather("x", 3), session.gather("v", 3)
    # ru_maxrss is in KiB on Linux
    return len(positions), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10000,160000")
    parser.add_argument("--one", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one_size(args.one)))
        return
    try:
        sizes = [int(size) for size in args.sizes.split(",")]
    except ValueError:
        parser.error(f"--sizes must be grain counts separated by commas, got {args.sizes!r}")
    if min(sizes) < 4 or len(set(sizes)) < 2:
        parser.error(f"--sizes must be at least two different counts >= 4 (a line through them), got {args.sizes}")
    points = [
        json.loads(
            subprocess.run([sys.executable, __file__, "--one", str(size)], capture_output=True, check=True).stdout
        )
        for size in sizes
    ]
    (n0, b0), (n1, b1) = points[0], points[-1]
    per_grain = (b1 - b0) / (n1 - n0)
    for n, b in points:
        print(f"{n:>9} grains: peak {b / 2**20:8.1f} MiB")
    print(f"per grain {per_grain:.0f} bytes; a process without grains {(b0 - per_grain * n0) / 2**20:.0f} MiB")


if __name__ == "__main__":
    main()
