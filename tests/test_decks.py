"""The plain LAMMPS decks in lammps_inputs/ run with `lmp` alone."""

import subprocess
import sys
from pathlib import Path

import numpy as np

DECKS = Path(__file__).parent.parent / "lammps_inputs"
LMP = Path(sys.executable).parent / "lmp"


def thermo_table(output):
    """The thermo rows of a LAMMPS run: header names and a float array."""
    lines = output.splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:2] == ["Step", "Time"])
    header = lines[start].split()
    rows = []
    for line in lines[start + 1 :]:
        if line.startswith("Loop time"):
            break
        rows.append([float(v) for v in line.split()])
    return header, np.array(rows)


def test_walls_example_runs_with_plain_lmp(tmp_path):
    run = subprocess.run(
        [str(LMP), "-in", str(DECKS / "in.walls_example"), "-var", "steps", "3000", "-log", "none"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr
    header, rows = thermo_table(run.stdout)
    column = {name: rows[:, k] for k, name in enumerate(header)}
    right_position, right_contacts = column["f_walls[6]"], column["f_walls[9]"]
    top_position = column["f_walls[16]"]
    assert right_position[-1] < right_position[0]  # the pressure pushes the right wall in
    assert right_contacts[-1] > 0
    assert top_position[-1] < top_position[0]  # the top wall moved down, then stopped
    assert top_position[-1] == top_position[-2]
    contacts, sliding = column["f_sliding[1]"], column["f_sliding[2]"]
    assert np.all(sliding <= contacts) and contacts[-1] > 0
