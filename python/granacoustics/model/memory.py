"""The memory a scene needs, checked against what the machine has before any grain is made.

A grain costs LAMMPS about 1.2 KiB in a biaxial set-up (its per-atom arrays, neighbour
list, contact histories and ghosts: 1271 bytes with 160,000 disks with friction on one
rank, benchmarks/grain_memory.py); GRAIN_BYTES allows for the denser neighbour lists of
a polydisperse packing. LAMMPS divides the grains over the ranks, but every rank also
holds the driver's gathered copies of the positions and velocities of all of them, and
a scene its diameters and masses.
"""

from pathlib import Path

from ..errors import ParameterError

SCENE_BYTES = 64  # a scene's per-grain arrays (diameters, masses) and their temporaries
GRAIN_BYTES = 2048  # LAMMPS, per grain, shared by the ranks
GATHERED_BYTES = 256  # the driver's whole-packing arrays, per grain and rank
PROCESS_BYTES = 100 * 2**20  # a rank's Python, LAMMPS and MPI before any grain (79 MiB measured)


def available_memory():
    """Bytes this machine can give without swapping (MemAvailable), or None if unknown."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def per_grain_bytes(ranks=1, local_ranks=1, lammps=True):
    """Bytes a grain costs the `local_ranks` processes on one machine, each running LAMMPS
    on a communicator of `ranks` ranks: 1 when each runs a packing of its own (lammps=False:
    a scene alone, as analysis holds it)."""
    if not lammps:
        return SCENE_BYTES
    return local_ranks * (SCENE_BYTES + GATHERED_BYTES) + GRAIN_BYTES * local_ranks / ranks


def check_grain_memory(n_grains, ranks=1, local_ranks=1, lammps=True, available=None):
    """Refuse a grain count that would not fit into this machine's free memory."""
    available = available_memory() if available is None else available
    if available is None:
        return
    fixed = local_ranks * PROCESS_BYTES if lammps else 0
    per_grain = per_grain_bytes(ranks, local_ranks, lammps)
    needed = fixed + n_grains * per_grain
    if needed > available:
        share = "all" if ranks == 1 else f"1/{ranks}"
        processes = f"{local_ranks} LAMMPS process" + ("es" if local_ranks > 1 else "")
        each = "each " if local_ranks > 1 else ""
        where = f"{processes} on this machine, {each}with {share} of them" if lammps else "its scene alone"
        raise ParameterError(
            f"grains.n_grains = {n_grains}: needs {needed / 2**30:.3g} GiB ({where}), {available / 2**30:.3g} GiB "
            f"are free; at most {max(0, int((available - fixed) / per_grain))} grains"
        )
