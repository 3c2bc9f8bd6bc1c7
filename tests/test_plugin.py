"""The plugin: found without a path, refuses a foreign LAMMPS, validates its keywords."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from granacoustics._plugin import plugin_path
from granacoustics.session import LammpsError, Session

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
    run = subprocess.run([str(VENV_BIN / "lmp"), "-in", str(deck), "-log", "none"], cwd=tmp_path,
                         capture_output=True, text=True, env=env, timeout=120)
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
    build = tmp_path_factory.mktemp("foreign")
    cmake = [str(VENV_BIN / "cmake"), "-S", str(ROOT / "pair_style"), "-B", str(build), "-G", "Ninja",
             f"-DCMAKE_MAKE_PROGRAM={VENV_BIN / 'ninja'}", f"-DPython_EXECUTABLE={sys.executable}",
             "-DGRANACOUSTICS_EXPECT_LAMMPS_VERSION=20240207"]
    subprocess.run(cmake, check=True, capture_output=True)
    subprocess.run([str(VENV_BIN / "cmake"), "--build", str(build)], check=True, capture_output=True)
    return build / plugin_path().name


REFUSAL = """
import os, sys
from granacoustics.session import Session
os.environ["LAMMPS_PLUGIN_PATH"] = ""  # importing lammps put the installed plugin there
with Session(log=sys.argv[2], plugin=False) as session:
    session.command("plugin", "load", sys.argv[1])
    print("registered" if session.has_plugin() else "refused")
"""


def test_plugin_refuses_a_lammps_of_another_version(foreign_plugin, tmp_path):
    # a fresh process: LAMMPS keeps loaded plugins process-wide
    log = tmp_path / "log.lammps"
    run = subprocess.run([sys.executable, "-c", REFUSAL, str(foreign_plugin), str(log)],
                         capture_output=True, text=True, timeout=120, check=True)
    assert run.stdout.strip() == "refused"
    assert ("was built for LAMMPS version 20240207 and refuses to load into LAMMPS version 20250722"
            in log.read_text())


@pytest.mark.parametrize(
    "arguments, message",
    [
        ((1,), "requires the keyword mu"),
        ((1, "mu", -0.1), "mu must be >= 0"),
        ((0, "mu", 0.2), "N must be >= 1"),
        ((1, "mu", 0.2, "tolerance", 1.0), r"tolerance must be in \[0, 1\)"),
        ((1, "mu", 0.2, "sideways", 1), "Unknown fix sliding/contacts keyword: sideways"),
    ],
)
def test_fix_sliding_contacts_validates_its_keywords(arguments, message):
    with Session() as session:
        for line in DECK.strip().splitlines()[:10]:
            session.command(*line.split())
        with pytest.raises(LammpsError, match=message):
            session.command("fix", "count", "all", "sliding/contacts", *arguments)
