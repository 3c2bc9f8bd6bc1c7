"""LAMMPS's timing breakdown summed over a driver's runs."""

import pytest

from granacoustics.engine.profiling import SECTIONS, lammps_timing, timing_breakdown
from granacoustics.engine.session import Session

from conftest import run_on_ranks


def soft_gas(session):
    session.commands(
        ("region", "box", "block", 0, 10, 0, 10, -0.5, 0.5),
        ("create_box", 1, "box"),
        ("create_atoms", 1, "random", 100, 1, "NULL"),
        ("mass", 1, 1.0),
        ("pair_style", "soft", 1.0),
        ("pair_coeff", "*", "*", 1.0),
        ("fix", "move", "all", "nve"),
    )


def test_the_breakdown_sums_every_run_and_its_sections(tmp_path):
    with lammps_timing(tmp_path / "timing.log") as log:
        for steps in (300, 200, 0):  # three instances: all in one log
            with Session() as session:
                soft_gas(session)
                session.run(steps)
    assert Session.timing_log is None  # profiling ends with the block
    totals = timing_breakdown(log)
    assert totals["steps"] == 500
    # the sections are the loop time cut into parts (LAMMPS rounds each to a few digits)
    assert sum(totals[s] for s in SECTIONS) == pytest.approx(totals["Loop"], rel=0.05, abs=1e-4)
    assert totals["Pair"] > 0.0


def test_a_rank_that_enters_late_leaves_the_log_of_the_others(tmp_path):
    # the old log removed once, before any rank's LAMMPS writes the new one
    assert run_on_ranks("mpi_timing_log.py", 2, tmp_path / "timing.log")["steps"] == 100
