"""Checkpoints chosen by strain are taken where there are no events (paper Sec. 3): M_s
and the kinetic energy within a band of their running medians; by name, exactly."""

import json
import shutil

import numpy as np
import pytest

from granacoustics.measure.events import PlateauBand, on_plateau, quiet_nearest, running_median
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.runs.states import checkpoint_setup, quiet_checkpoint
from granacoustics.storage.catalog import CATALOG
from granacoustics.storage.series import read_attributes


def test_running_median_takes_the_neighbours_on_each_side():
    assert running_median([1, 5, 2, 8, 3], 1).tolist() == [3.0, 2.0, 5.0, 3.0, 5.5]


def test_an_event_leaves_the_plateau_and_its_neighbours_on_it():
    sliding = np.array([40, 41, 40, 42, 12, 41, 40, 41, 42, 40, 41], dtype=float)  # M_s collapses at 4
    kinetic = np.full(11, 1e-9)
    kinetic[6] = 5e-9  # and a burst of kinetic energy after it, at 6
    plateau = on_plateau(sliding, kinetic)
    assert np.flatnonzero(~plateau).tolist() == [4, 6]
    strains = np.arange(11) * 1e-5
    assert quiet_nearest(strains, plateau, 4.1e-5) == (5, 4)  # the nearest quiet one, and the nearest
    assert quiet_nearest(strains, plateau, 2e-5) == (2, 2)
    assert quiet_nearest(strains, np.zeros(11, dtype=bool), 4e-5) == (None, 4)


def test_the_band_edges_are_inside():
    band = PlateauBand(neighbours=2, sliding=0.1, sliding_floor=0.0, kinetic=2.0)
    # medians 100 and 1: M_s 110 and E 2 are exactly at the edges
    assert on_plateau([100, 100, 110, 100, 100], [1, 1, 2, 1, 1], band).all()
    assert not on_plateau([100, 100, 110.5, 100, 100], [1, 1, 1, 1, 1], band)[2]
    assert not on_plateau([100, 100, 100, 100, 100], [1, 1, 2.01, 1, 1], band)[2]


@pytest.fixture
def run_with_an_event(compression_run, tmp_path):
    """A copy of the compression run whose catalog says M_s collapsed at ckpt_00002."""
    run = tmp_path / "compression"
    shutil.copytree(compression_run, run)
    catalog = json.loads((run / CATALOG).read_text())
    for entry in catalog["checkpoints"]:
        entry["sliding_contacts"] = 40.0 if entry["name"] != "ckpt_00002" else 10.0
    (run / CATALOG).write_text(json.dumps(catalog))
    return run


def test_a_strain_in_an_event_takes_the_nearest_quiet_checkpoint_and_says_why(run_with_an_event, tmp_path):
    run = run_with_an_event
    event = next(e for e in json.loads((run / CATALOG).read_text())["checkpoints"] if e["name"] == "ckpt_00002")
    chosen = quiet_checkpoint(run, event["strain_yy"])
    assert chosen["name"] in ("ckpt_00001", "ckpt_00003")
    assert "ckpt_00002" in chosen["choice"] and "is in an event (M_s 10" in chosen["choice"]
    # by name: exactly the one named, event or not
    assert checkpoint_setup(run, checkpoint="ckpt_00002")[0]["name"] == "ckpt_00002"
    out = replay(run, Signal("none", 0.0), duration=0.01, strain=event["strain_yy"], out=tmp_path / "r.h5")
    assert read_attributes(out)["checkpoint"] == chosen["name"]
    assert read_attributes(out)["checkpoint_choice"] == chosen["choice"]
