"""A biaxial run's catalog checked against its checkpoints, and rebuilt from them.

The catalog (catalog.json) is an index: each checkpoint file holds the state, and the
run's series holds the row of the step it was written at (its strain, time and contact
counts). A rebuild reads every checkpoint back into LAMMPS in order, as a resume would,
takes its step and walls, and the rest from that row; it stops at the first checkpoint
LAMMPS cannot read or the series has no row for, and sets that one and the later
ones aside (checkpoints/superseded/), so that a resume does not write over them.
"""

from pathlib import Path

import numpy as np

from ..engine.decks import deck_path
from ..engine.session import Session, run_communicator
from ..engine.walls import wall_state
from ..errors import LammpsError, ParameterError
from ..storage.catalog import CATALOG, Catalog, intact, sha256
from ..storage.series import read_series
from .biaxial import SERIES, run_variables


def check_catalog(run):
    """[(entry, intact)] of every checkpoint in the run's catalog, in order."""
    run_variables(run)  # refuses a directory that is not a run (it would list nothing)
    catalog = Catalog(run)
    return [(entry, intact(run, entry)) for entry in catalog.entries]


def rebuild_catalog(run):
    """Rebuild RUN/catalog.json from RUN/checkpoints/ and RUN/series.h5 (all but the CPU
    time of the steps, which neither holds); a catalog already there is kept beside it
    (catalog.json.old, numbered if that exists). Returns (entries, problem): the rebuilt
    entries and why the rebuild stopped before the last file (None if it did not)."""
    run = Path(run)
    variables = run_variables(run)
    if not (run / SERIES).is_file():
        raise ParameterError(f"run = {run}: has no {SERIES}, whose rows the catalog is rebuilt from")
    series = read_series(run / SERIES)[0]
    entries, problem = [], None
    files = sorted((run / "checkpoints").glob("ckpt_*.restart"))
    for path in files:
        try:
            with Session() as session:
                session.include(deck_path("biaxial_setup.lmp"), **{**variables, "packing": path})
                session.run(0)
                step = int(session.lmp.get_thermo("step"))
                walls = wall_state(session, "walls")
        except LammpsError as err:
            problem = f"{path.name}: LAMMPS cannot read it ({err.lammps_message.splitlines()[0]})"
            break
        rows = np.flatnonzero(series["step"] == step)
        if len(rows) == 0:
            problem = f"{path.name}: the series has no row at its step {step}"
            break
        row = {name: float(series[name][rows[-1]]) for name in series}
        entries.append(
            {
                "name": path.stem,
                "file": str(path.relative_to(run)),
                "sha256": sha256(path),
                "strain_yy": row["strain_yy"],
                "strain_xx": row["strain_xx"],
                "time": row["time"],
                "step": step,
                "contacts": row["contacts"],
                "sliding_contacts": row["sliding_contacts"],
                "walls": {side: walls[side]["position"] for side in walls},
            }
        )
    if problem is not None:
        left_out = len(files) - len(entries) - 1
        problem += f"; {left_out} later file(s) left out" if left_out else ""
    writer = run_communicator().Get_rank() == 0  # under mpirun every rank reads, the first writes
    if writer:
        _keep_aside(run / CATALOG)
    catalog = Catalog(run, writer=writer)
    catalog.replace(entries)
    catalog.set_aside_uncatalogued()  # a resume writes their names again
    return entries, problem


def _keep_aside(path):
    """Rename a catalog about to be replaced, never over an earlier one."""
    if not path.exists():
        return
    aside, k = path.with_name(path.name + ".old"), 1
    while aside.exists():
        aside, k = path.with_name(f"{path.name}.old{k}"), k + 1
    path.rename(aside)
