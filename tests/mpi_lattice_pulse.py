"""Run under mpiexec by test_session.py: a lattice pulse through Session on all ranks."""

import json

from mpi4py import MPI

from granacoustics.runs.verify import check_lattice

check = check_lattice(0.5, length=80)[0]
if MPI.COMM_WORLD.rank == 0:
    print(json.dumps({"ranks": MPI.COMM_WORLD.size, "speed": check.measured}))
