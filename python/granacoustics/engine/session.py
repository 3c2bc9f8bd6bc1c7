"""The one place that opens LAMMPS.

A Session preloads the MPI library, opens a LAMMPS instance with the
granacoustics plugin, and issues commands assembled only from checked tokens:
numbers (finite, written exactly), words from a safe alphabet and paths
without spaces or LAMMPS's special characters. A LAMMPS error becomes a
LammpsError carrying LAMMPS's own message and the command that raised it.
"""

import contextlib
import re
from pathlib import Path

# a LAMMPS instance needs libmpi.so.12 loaded before it opens; mpi4py loads the mpich
# wheel's library, which is also what lammps links to
from mpi4py import MPI

# isort: split
import lammps
import numpy as np
from lammps import (
    LMP_SIZE_COLS,
    LMP_STYLE_GLOBAL,
    LMP_STYLE_LOCAL,
    LMP_TYPE_ARRAY,
    LMP_TYPE_SCALAR,
    LMP_TYPE_VECTOR,
)

from ..errors import LammpsError, PluginError
from .plugin import plugin_path
from .tokens import token

PLUGIN_STYLES = (
    ("fix", "sliding/contacts"),
    ("fix", "wall/biaxial"),
    ("fix", "rolling/resistance"),
    ("fix", "record/velocities"),
    ("fix", "record/scalars"),
    ("fix", "carry/forces"),
    ("fix", "nve/disk"),
    ("pair", "gran/hooke/disk"),
)

# pair styles whose history fix takes its ID from a process-wide counter: in the
# second LAMMPS instance of a process, read_restart silently drops their contact
# history. pair_style granular has a fixed ID and is safe.
_COUNTER_HISTORY_STYLES = re.compile(r"^gran/(hooke|hertz)/history$")


_run_comm = None  # set by on_communicator


def run_communicator():
    """The communicator a run uses when it is given none: the job's (COMM_WORLD), or the
    one on_communicator set."""
    return _run_comm if _run_comm is not None else MPI.COMM_WORLD


@contextlib.contextmanager
def on_communicator(comm):
    """Within it, every Session opened without a communicator, and every choice of the rank
    that writes a run's files, uses `comm` (e.g. COMM_SELF: each rank of an MPI job runs
    packings of its own)."""
    global _run_comm
    before, _run_comm = _run_comm, comm
    try:
        yield
    finally:
        _run_comm = before


def _rows(data, columns):
    """A ctypes buffer of a LAMMPS gather as an owned (N, columns) array."""
    return np.ctypeslib.as_array(data).reshape(-1, columns).copy()


class Session:
    """A LAMMPS instance with the plugin loaded; use as a context manager."""

    instances_opened = 0  # in this process: the history-ID guard needs it
    timing_log = None  # profiling.lammps_timing: every run appends its timing breakdown here

    def __init__(self, comm=None, log=None, screen=False, plugin=True):
        # under mpirun every rank runs the driver; they step together, rank 0 writes the files
        self.comm = comm if comm is not None else run_communicator()
        args = ["-nocite", "-log", token(Path(log)) if log else "none"]
        if not screen:
            args += ["-screen", "none"]
        try:
            self.lmp = lammps.lammps(cmdargs=args, comm=self.comm)
        except Exception as err:  # lammps raises bare Exception
            raise LammpsError(str(err)) from err
        if not self.lmp.has_exceptions:
            raise LammpsError("this LAMMPS library was built without C++ exceptions")
        Session.instances_opened += 1
        self.instance_number = Session.instances_opened
        if Session.timing_log is not None:
            self.command("log", Session.timing_log, "append")
        if plugin:
            self._require_plugin()

    def _require_plugin(self):
        if not self.has_plugin():
            # not auto-loaded: granacoustics is not installed as a package (entry point)
            self.command("plugin", "load", plugin_path())
        if not self.has_plugin():
            version = self.lmp.version()
            self.close()
            raise PluginError(
                f"the granacoustics plugin {plugin_path()} registered no styles in LAMMPS "
                f"{version}: it was built for another LAMMPS version and refuses to "
                "load. Rebuild it against this one (make setup, or pip install .)."
            )

    def has_plugin(self):
        return all(self.lmp.has_style(kind, name) for kind, name in PLUGIN_STYLES)

    def command(self, *tokens):
        """Issue one command built from checked tokens."""
        words = [token(t) for t in tokens]
        if (
            len(words) >= 2
            and words[0] == "pair_style"
            and _COUNTER_HISTORY_STYLES.match(words[1])
            and self.instance_number > 1
        ):
            raise LammpsError(
                f"pair_style {words[1]} in LAMMPS instance {self.instance_number} of this process: "
                "its contact history would be dropped by read_restart (history fix ID from a "
                "process-wide counter). Use pair_style granular, or one instance per process.",
                " ".join(words),
            )
        line = " ".join(words)
        try:
            self.lmp.command(line)
        except Exception as err:  # lammps raises bare Exception with LAMMPS's message
            raise LammpsError(str(err), line) from err

    def commands(self, *lines):
        """Issue several commands, each a tuple of tokens."""
        for line in lines:
            self.command(*line)

    def include(self, deck, **variables):
        """Define variables as `lmp -var name value` would (index style), then include a deck."""
        existing = set(self.lmp.available_ids("variable"))
        for name, value in variables.items():
            if name in existing:
                # LAMMPS would keep the old value without a word
                raise LammpsError(f"variable {name} is defined already: the deck would not see {value!r}")
            self.command("variable", name, "index", value)
        self.command("include", Path(deck))

    def run(self, steps, pre=True, post=False):
        """`run N` without LAMMPS's set-up and timing summary where they are not needed
        (the summary is kept while profiling.lammps_timing is on)."""
        post = post or Session.timing_log is not None
        self.command("run", int(steps), "pre", "yes" if pre else "no", "post", "yes" if post else "no")

    def write_restart(self, path):
        """`write_restart PATH noinit`. Without noinit LAMMPS re-initialises and
        re-distributes the atoms first, which on several ranks can reorder them under the
        neighbour lists that a following `run N pre no` keeps: that run then computes
        wrong pairs."""
        self.command("write_restart", Path(path), "noinit")

    def gather(self, name, count=1):
        """A per-atom double quantity of all atoms, ordered by atom ID, as an (N, count) array."""
        return _rows(self.lmp.gather_atoms(name, 1, count), count)

    def local_view(self, fix_id):
        """A fix's local data on this rank as fix_rows gives it, but as LAMMPS holds it: a
        view, no copy, which the fix's next steps overwrite."""
        return self._local(self.lmp.extract_fix, self.lmp.numpy.extract_fix, fix_id, copy=False)

    def gather_compute(self, compute_id, columns=1):
        """A compute's per-atom values of all atoms, ordered by atom ID, as an (N, columns) array."""
        return _rows(self.lmp.gather(f"c_{compute_id}", 1, columns), columns)

    def scatter(self, name, values):
        """Set a per-atom double quantity of all atoms, ordered by atom ID, from an (N, count) array."""
        values = np.ascontiguousarray(values, dtype=float)
        count = 1 if values.ndim == 1 else values.shape[1]
        self.lmp.scatter_atoms(name, 1, count, np.ctypeslib.as_ctypes(values.ravel()))

    def compute_scalar(self, compute_id):
        """A compute's global scalar (get_thermo knows only thermo keywords, not c_ID)."""
        return self.lmp.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)

    def compute_vector(self, compute_id):
        """A compute's global vector as a numpy array."""
        return np.array(self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))

    def fix_value(self, fix_id, index):
        """Element `index` (0-based) of a fix's global vector."""
        return self.lmp.extract_fix(fix_id, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, index)

    def local_array(self, compute_id):
        """The local data of a compute on this rank as an (rows, columns) array;
        a compute of one value has one column."""
        return self._local(self.lmp.extract_compute, self.lmp.numpy.extract_compute, compute_id)

    def fix_rows(self, fix_id):
        """The local data of a fix on this rank, as local_array (fix record/scalars:
        its rows on rank 0, none elsewhere)."""
        return self._local(self.lmp.extract_fix, self.lmp.numpy.extract_fix, fix_id)

    @staticmethod
    def _local(size_of, extract, source_id, copy=True):
        columns = size_of(source_id, LMP_STYLE_LOCAL, LMP_SIZE_COLS)
        data = extract(source_id, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY if columns else LMP_TYPE_VECTOR)
        if data is None:
            return np.empty((0, max(columns, 1)))
        data = np.array(data) if copy else np.asarray(data)
        return data.reshape(len(data), max(columns, 1))

    @property
    def writer(self):
        """True on the one rank of this instance's communicator that writes files."""
        return self.comm.Get_rank() == 0

    def barrier(self):
        self.comm.Barrier()

    @property
    def numpy(self):
        return self.lmp.numpy

    @property
    def version(self):
        return self.lmp.version()

    def close(self):
        if self.lmp is not None:
            self.lmp.close()
            self.lmp = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
