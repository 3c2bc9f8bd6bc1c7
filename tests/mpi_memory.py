"""Run under mpiexec by test_cli_errors.py: the largest run the memory check lets the
job's ranks make, sharing one packing and each on a packing of its own (COMM_SELF)."""

import json
import re

from mpi4py import MPI

import granacoustics.model.memory as memory
from granacoustics.engine.memory import check_run_memory, ranks_on_this_machine
from granacoustics.engine.session import on_communicator
from granacoustics.errors import ParameterError

memory.available_memory = lambda: 2**30


def refusal():
    try:
        check_run_memory(10**9)
    except ParameterError as refused:
        return str(refused)
    raise AssertionError("a billion grains fitted into 1 GiB")


shared = refusal()
with on_communicator(MPI.COMM_SELF):
    own = refusal()
if MPI.COMM_WORLD.rank == 0:
    texts = {"shared": shared, "own": own}
    ceilings = {name: int(re.search(r"at most (\d+) grains", text)[1]) for name, text in texts.items()}
    print(
        json.dumps(
            {
                "ranks": MPI.COMM_WORLD.Get_size(),
                "local": ranks_on_this_machine(),
                "shared": shared,
                "own": own,
                "ceilings": ceilings,
            }
        )
    )
