"""The plugin: found without a path, refuses a foreign LAMMPS, validates its keywords, records rows."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granacoustics.engine.session import Session
from granacoustics.errors import LammpsError

from conftest import build_plugin

ROOT = Path(__file__).parent.parent
VENV_BIN = Path(sys.executable).parent

DECK = """
dimension 2
atom_style sphere
comm_modify vel yes
region box block -5 5 -5 5 -0.5 0.5
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0.99 0 0
set type 1 density/disc 1.0
pair_style granular
pair_coeff * * hooke 1000 0 tangential linear_history 500 0 0.2 damping velocity
fix count all sliding/contacts 1 mu 0.2
thermo_style custom step f_count[1] f_count[2]
run 0
"""


def test_plain_lmp_finds_the_plugin_without_a_path(tmp_path):
    deck = tmp_path / "in.count"
    deck.write_text(DECK)
    env = {k: v for k, v in os.environ.items() if k != "LAMMPS_PLUGIN_PATH"}
    run = subprocess.run(
        [str(VENV_BIN / "lmp"), "-in", str(deck), "-log", "none"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    # one contact, not sliding (no tangential load)
    assert any(line.split() == ["0", "1", "0"] for line in run.stdout.splitlines()), run.stdout


def test_session_loads_the_plugin():
    with Session() as session:
        assert session.has_plugin()
        assert ["fix", "sliding/contacts"] in session.lmp.available_plugins()


@pytest.fixture(scope="module")
def foreign_plugin(tmp_path_factory):
    """The plugin built for another LAMMPS version (20240207)."""
    return build_plugin(tmp_path_factory.mktemp("foreign"), "-DGRANACOUSTICS_EXPECT_LAMMPS_VERSION=20240207")


REFUSAL = """
import os, sys
from granacoustics.engine.session import Session
os.environ["LAMMPS_PLUGIN_PATH"] = ""  # importing lammps put the installed plugin there
with Session(log=sys.argv[2], plugin=False) as session:
    session.command("plugin", "load", sys.argv[1])
    print("registered" if session.has_plugin() else "refused")
"""


def test_plugin_refuses_a_lammps_of_another_version(foreign_plugin, tmp_path):
    # a fresh process: LAMMPS keeps loaded plugins process-wide
    log = tmp_path / "log.lammps"
    run = subprocess.run(
        [sys.executable, "-c", REFUSAL, str(foreign_plugin), str(log)],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    assert run.stdout.strip() == "refused"
    assert "was built for LAMMPS version 20240207 and refuses to load into LAMMPS version 20250722" in log.read_text()


@pytest.mark.parametrize(
    "arguments, message",
    [
        ((1,), "requires the keyword mu"),
        ((1, "mu", -0.1), "mu must be >= 0"),
        ((0, "mu", 0.2), "N must be >= 1"),
        ((1, "mu", 0.2, "tolerance", 1.0), r"tolerance must be in \[0, 1\)"),
        ((1, "mu", 0.2, "sideways", 1), "Unknown fix sliding/contacts keyword: sideways"),
        ((1, "mu", 0.2, "local", "maybe"), "Expected boolean parameter instead of 'maybe'"),
        ((1, "mu", 0.2, "local"), "Illegal fix sliding/contacts local command: missing argument"),
    ],
)
def test_fix_sliding_contacts_validates_its_keywords(arguments, message):
    with Session() as session:
        for line in DECK.strip().splitlines()[:10]:
            session.command(*line.split())
        with pytest.raises(LammpsError, match=message):
            session.command("fix", "count", "all", "sliding/contacts", *arguments)


def test_fix_record_scalars_keeps_a_ring_of_rows():
    # one free disc of mass pi/4 (diameter 1, density/disc 1) at v = (0.1, 0): E = pi/800
    with Session() as session:
        for line in DECK.strip().splitlines()[:6]:
            session.command(*line.split())
        session.commands(
            ("set", "type", 1, "density/disc", 1.0),
            ("velocity", "all", "set", 0.1, 0, 0),
            ("pair_style", "zero", 1.0),
            ("pair_coeff", "*", "*"),
            ("fix", "move", "all", "nve/sphere"),
            ("compute", "ke", "all", "ke"),
            ("variable", "s", "equal", "step"),
            ("fix", "rows", "all", "record/scalars", 3, 4, "v_s", "c_ke"),
        )
        session.run(12)
        assert np.array_equal(session.fix_rows("rows")[:, 0], [3, 6, 9, 12])
        session.run(6)  # steps 15 and 18 take rows 0 and 1
        rows = session.fix_rows("rows")
    assert np.array_equal(rows[:, 0], [15, 18, 9, 12])
    assert np.allclose(rows[:, 1], np.pi / 800, rtol=1e-14, atol=0)


@pytest.mark.parametrize(
    "arguments, message",
    [
        ((0, 4, "c_ke"), "N must be >= 1"),
        ((1, 0, "c_ke"), "M must be >= 1"),
        ((1, 4), "needs N .* and at least one value"),
        ((1, 4, "ke"), "value ke must be c_ID, c_ID.i., f_ID, f_ID.i. or v_name"),
        ((1, 4, "c_ke[0]"), "the index must be >= 1"),
        ((1, 4, "v_s[1]"), "malformed index"),
        ((1, 4, "c_none"), "compute none does not exist"),
        ((1, 4, "c_ke[1]"), "compute ke has no global vector element 1"),
        ((2, 4, "f_count[1]"), "N = 2 is not a multiple of the interval 3 of fix count"),
        ((1, 4, "v_none"), "variable none does not exist"),
    ],
)
def test_fix_record_scalars_validates_its_values(arguments, message):
    with Session() as session:
        for line in DECK.strip().splitlines()[:10]:
            session.command(*line.split())
        session.commands(
            ("fix", "count", "all", "sliding/contacts", 3, "mu", 0.2),
            ("compute", "ke", "all", "ke"),
            ("variable", "s", "equal", "step"),
        )
        with pytest.raises(LammpsError, match=message):
            session.command("fix", "rows", "all", "record/scalars", *arguments)
            session.run(0)
