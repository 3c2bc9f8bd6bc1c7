"""The memory check of a LAMMPS run: the grains against this machine's free memory, for
the processes of the job that share it."""

import os

from mpi4py import MPI

from ..model.memory import check_grain_memory
from .session import run_communicator


def ranks_on_this_machine():
    """Processes of this job sharing this machine's memory (as the launcher says; all of the
    job's if it does not). Counted over the whole job, not the run's communicator: under
    COMM_SELF each of them runs a packing of its own, all at once."""
    job = MPI.COMM_WORLD.Get_size()
    for name in ("MPI_LOCALNRANKS", "OMPI_COMM_WORLD_LOCAL_SIZE"):
        value = os.environ.get(name, "")
        if value.isdigit() and 0 < int(value) <= job:
            return int(value)
    return job


def check_run_memory(n_grains):
    """Refuse a run of `n_grains` that would not fit, before LAMMPS makes any grain: each of
    the job's processes on this machine holds its share of the run's communicator."""
    check_grain_memory(n_grains, run_communicator().Get_size(), ranks_on_this_machine())
