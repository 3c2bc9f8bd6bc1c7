"""lammps_inputs/in.replay, with lmp alone, gives the Python replay's velocities."""

import numpy as np
import pytest

from granacoustics.engine.decks import deck_path
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.storage.recording import read_dump_velocities, read_recording

from conftest import run_lmp


@pytest.fixture
def run(compression_run):
    return compression_run


@pytest.mark.parametrize(
    "signal", [Signal("delta", -1e-6), Signal("wavelet", 1e-6, width=0.05, delay=2.0)], ids=["delta", "wavelet"]
)
def test_the_deck_replays_like_python(run, tmp_path, signal):
    python = read_recording(replay(run, signal, duration=0.3, out=tmp_path / "py.h5", checkpoint="ckpt_00002"))[0]
    out = tmp_path / "deck.txt"
    variables = {
        "run": run,
        "checkpoint": run / "checkpoints" / "ckpt_00002.restart",
        "deckdir": deck_path("in.replay").parent,
        "shape": signal.kind,
        "p_a": repr(signal.amplitude),
        "width": repr(signal.width),
        "delay": repr(signal.delay),
        "duration": "0.3",
        "out": out,
    }
    run_lmp(deck_path("in.replay"), variables=variables)
    deck = read_dump_velocities(out)
    # the same run: bitwise for the pulse; the wavelet's expression is written
    # differently in the deck (its own variables), which costs rounding
    assert deck.shape == python["velocity"].shape
    assert np.abs(deck - python["velocity"]).max() <= 1e-12 * np.abs(python["velocity"]).max()
    if signal.kind == "delta":
        assert np.array_equal(deck, python["velocity"])
