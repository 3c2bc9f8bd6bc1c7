"""Run under mpiexec by test_sweep.py: a sweep split over MPI groups of one rank."""

import json
import sys

from mpi4py import MPI

from granacoustics.runs.sweep import sweep

run, out = sys.argv[1], sys.argv[2]
paths = sweep(run, [1e-6, -1e-6, 2e-6], out, groups=MPI.COMM_WORLD.Get_size(), checkpoint="ckpt_00002", duration=0.3)
if MPI.COMM_WORLD.rank == 0:
    print(json.dumps({"ranks": MPI.COMM_WORLD.Get_size(), "paths": [str(p) for p in paths]}))
