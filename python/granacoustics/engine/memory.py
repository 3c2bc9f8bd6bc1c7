"""The memory check of a LAMMPS run: the grains against this machine's free memory, for
the ranks of the job that share it."""

import os

from ..model.memory import check_grain_memory
from .session import run_communicator


def ranks_on_this_machine():
    """Ranks of this job sharing this machine's memory (as the launcher says; all if it does not)."""
    world = run_communicator().Get_size()
    for name in ("MPI_LOCALNRANKS", "OMPI_COMM_WORLD_LOCAL_SIZE"):
        value = os.environ.get(name, "")
        if value.isdigit() and 0 < int(value) <= world:
            return int(value)
    return world


def check_run_memory(n_grains):
    """Refuse a run of `n_grains` that would not fit, before LAMMPS makes any grain."""
    check_grain_memory(n_grains, run_communicator().Get_size(), ranks_on_this_machine())
