"""Run under mpiexec by test_biaxial.py: prepare a packing, and compress a given one, on all ranks."""

import json
import sys
from pathlib import Path

from mpi4py import MPI

from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import biaxial
from granacoustics.runs.prepare import prepare

overrides, packing, out = json.loads(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
scene = load_scene(overrides=overrides)
summary = prepare(scene, out / "packing", quiet=True)
catalog = biaxial(scene, packing, out / "run", quiet=True)
if MPI.COMM_WORLD.rank == 0:
    print(
        json.dumps(
            {
                "ranks": MPI.COMM_WORLD.size,
                "packing_fraction": summary["packing_fraction"],
                "checkpoints": len(catalog.entries),
            }
        )
    )
