"""Run under mpiexec by test_profiling.py: one rank enters lammps_timing a second late."""

import json
import sys
import time
from pathlib import Path

from mpi4py import MPI

from granacoustics.engine.profiling import lammps_timing, timing_breakdown
from granacoustics.engine.session import Session
from test_profiling import soft_gas

log = Path(sys.argv[1])
log.write_text("an old log\n")
MPI.COMM_WORLD.Barrier()
if MPI.COMM_WORLD.rank == 1:
    time.sleep(1.0)
with lammps_timing(log):
    with Session() as session:
        soft_gas(session)
        session.run(100)
MPI.COMM_WORLD.Barrier()
if MPI.COMM_WORLD.rank == 0:
    steps = timing_breakdown(log)["steps"] if log.exists() else None
    print(json.dumps({"ranks": MPI.COMM_WORLD.size, "steps": steps}))
