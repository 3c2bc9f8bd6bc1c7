"""Run under mpiexec by test_sweep.py: one replay over all ranks (domain decomposition),
as `mpirun granacoustics replay` makes it: no communicator given, rank 0 writes."""

import importlib
import json
import sys

from mpi4py import MPI

from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay

# 60 frames in blocks of 25, 25 and 10: the last block ends within fix record/velocities's
# M frames, so its frames are summed over the ranks at the end of the run
importlib.import_module("granacoustics.runs.replay").FRAMES_PER_BLOCK = 25

run, out = sys.argv[1], sys.argv[2]
# every rank writes into the recording rank 0 makes, whatever path the others are given
# (as when each rank names a temporary directory of its own)
given = out if MPI.COMM_WORLD.rank == 0 else f"{out}.rank{MPI.COMM_WORLD.rank}"
replay(run, Signal("delta", 1e-6), duration=0.3, out=given, checkpoint="ckpt_00002")
if MPI.COMM_WORLD.rank == 0:
    print(json.dumps({"ranks": MPI.COMM_WORLD.Get_size()}))
