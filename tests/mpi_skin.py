"""Run under mpiexec by test_biaxial.py: a compression of a given packing on all ranks with a
neighbour skin so thin that the lists are built at almost every step, and with a skin of a
grain diameter; the largest difference of the grains' last velocities and the largest velocity."""

import importlib
import json
import sys
from pathlib import Path

import numpy as np
from mpi4py import MPI

from granacoustics.engine.session import Session
from granacoustics.model.scene import load_scene
from granacoustics.storage.catalog import Catalog

# the module: granacoustics.runs.biaxial is also the name of its function
runs_biaxial = importlib.import_module("granacoustics.runs.biaxial")
overrides, packing, out = json.loads(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
scene = load_scene(overrides=overrides)
last = {}
for name, skin in (("thin", 1e-5), ("wide", 1.0)):
    runs_biaxial.NEIGHBOR_SKIN = skin
    runs_biaxial.biaxial(scene, packing, out / name, quiet=True)
    with Session() as session:
        session.command("read_restart", out / name / Catalog(out / name).entries[-1]["file"])
        last[name] = session.gather("v", 3)[:, :2]
if MPI.COMM_WORLD.rank == 0:
    difference, scale = float(np.abs(last["thin"] - last["wide"]).max()), float(np.abs(last["wide"]).max())
    print(json.dumps({"ranks": MPI.COMM_WORLD.size, "difference": difference, "scale": scale}))
