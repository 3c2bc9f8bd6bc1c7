"""The plain LAMMPS decks in lammps_inputs/ run with `lmp` alone."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np

from granacoustics.engine.contact import SLIDING_OUTPUTS, pair_commands, sliding_reference
from granacoustics.engine.disks import integrate_commands
from granacoustics.engine.walls import QUANTITIES, wall_reference
from granacoustics.model.units import ContactLaw
from granacoustics.model.walls import SIDES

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
        [str(LMP), "-in", str(DECKS / "in.walls_example"), "-var", "deckdir", str(DECKS), "-var", "steps", "3000"]
        + ["-log", "none"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr
    header, rows = thermo_table(run.stdout)
    column = {name: rows[:, k] for k, name in enumerate(header)}
    right_position, right_contacts = column["v_walls_right_position"], column["v_walls_right_contacts"]
    top_position = column["v_walls_top_position"]
    assert right_position[-1] < right_position[0]  # the pressure pushes the right wall in
    assert right_contacts[-1] > 0
    assert top_position[-1] < top_position[0]  # the top wall moved down, then stopped
    assert top_position[-1] == top_position[-2]
    contacts, sliding = column["v_contacts"], column["v_sliding_contacts"]
    assert np.all(sliding <= contacts) and contacts[-1] > 0


def test_the_decks_name_the_fix_outputs_as_python_does():
    # one numbering of the outputs: the decks' named variables and the Python mapping
    named = dict(
        re.findall(r"^variable\s+(\w+)\s+equal\s+(f_\w+\[\d+\])$", (DECKS / "wall_outputs.lmp").read_text(), re.M)
    )
    assert named == {f"walls_{side}_{q}": wall_reference("walls", side, q) for side in SIDES for q in QUANTITIES}
    for deck in ("biaxial_setup.lmp", "in.walls_example"):
        counts = dict(re.findall(r"^variable\s+(\w+)\s+equal\s+(f_sliding\[\d+\])$", (DECKS / deck).read_text(), re.M))
        assert counts == {q: sliding_reference("sliding", q) for q in SLIDING_OUTPUTS}, deck


def test_python_issues_the_decks_own_contact_law_and_integrators():
    law = ContactLaw(
        2000.0, 0.1, 1000.0, 0.05, 0.2, "paper", 1e-4, contact_time=5e-3, stable_timestep=1e-3, reference_mass=1e-3
    )
    assert pair_commands(law) == (
        ("newton", "off", "on"),
        (
            "pair_style",
            "gran/hooke/disk",
            "kn",
            "2000.0",
            "gamman",
            "0.1",
            "kt",
            "1000.0",
            "gammat",
            "0.05",
            "mu",
            "0.2",
            "slip",
            "paper",
            "slip_time",
            "0.0",
            "rolling",
            "0.0",
            "0.0",
            "0.0",
        ),
        ("pair_coeff", "*", "*"),
    )
    assert integrate_commands() == (("fix", "integrate", "all", "nve/disk"),)
