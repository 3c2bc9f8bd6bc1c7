"""Where the time goes: LAMMPS's own timing breakdown of every run a driver makes,
summed, beside the time spent outside LAMMPS's loop (Python, set-up, files)."""

import re
from contextlib import contextmanager
from pathlib import Path

from .session import Session, run_communicator

SECTIONS = ("Pair", "Bond", "Kspace", "Neigh", "Comm", "Output", "Modify", "Other")
# the average over ranks is the second column (Other has no min or max)
_SECTION = re.compile(r"^(" + "|".join(SECTIONS) + r")\s*\|[^|]*\|\s*(\S+)\s*\|")
_LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps")


@contextmanager
def lammps_timing(path):
    """Every LAMMPS instance opened inside appends its log, with the timing
    breakdown of each run, to `path`. Under mpirun every rank enters it together."""
    path = Path(path)
    comm = run_communicator()
    # a rank that removed the old log late would remove the one a faster rank's LAMMPS began
    if comm.Get_rank() == 0:
        path.unlink(missing_ok=True)
    comm.Barrier()
    previous, Session.timing_log = Session.timing_log, path
    try:
        yield path
    finally:
        Session.timing_log = previous


def timing_breakdown(log):
    """Seconds per section (average over ranks) summed over every run of a LAMMPS
    log, with "Loop" (the runs' loop time) and "steps"."""
    totals = dict.fromkeys(("Loop", "steps", *SECTIONS), 0.0)
    for line in Path(log).read_text().splitlines():
        if match := _LOOP.match(line):
            totals["Loop"] += float(match.group(1))
            totals["steps"] += int(match.group(3))
        elif match := _SECTION.match(line):
            totals[match.group(1)] += float(match.group(2))
    return totals
