"""Run under mpiexec by test_biaxial.py: a fast compression of a given packing with many
checkpoints, then a slower state from its middle, on all ranks."""

import json
import sys
from pathlib import Path

from mpi4py import MPI

from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import biaxial
from granacoustics.runs.states import make_state

overrides, packing, out, state = json.loads(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), json.loads(sys.argv[4])
catalog = biaxial(load_scene(overrides=overrides), packing, out, quiet=True)
entry = make_state(out, **state)
if MPI.COMM_WORLD.rank == 0:
    print(json.dumps({"ranks": MPI.COMM_WORLD.size, "checkpoints": len(catalog.entries)}))
