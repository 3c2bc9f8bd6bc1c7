"""lammps_inputs/in.replay, with lmp alone, gives the Python replay's velocities."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granacoustics.engine.decks import deck_path
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.storage.recording import read_dump_velocities, read_recording

LMP = Path(sys.executable).parent / "lmp"


@pytest.fixture
def run(compression_run):
    return compression_run


@pytest.mark.parametrize(
    "signal", [Signal("delta", -1e-6), Signal("wavelet", 1e-6, width=0.05, delay=2.0)], ids=["delta", "wavelet"]
)
def test_the_deck_replays_like_python(run, tmp_path, signal):
    python = read_recording(replay(run, signal, duration=0.3, out=tmp_path / "py.h5", checkpoint="ckpt_00002"))[0]
    out = tmp_path / "deck.txt"
    result = subprocess.run(
        [
            str(LMP),
            "-in",
            str(deck_path("in.replay")),
            "-var",
            "vars",
            str(run / "biaxial.vars.lmp"),
            "-var",
            "checkpoint",
            str(run / "checkpoints" / "ckpt_00002.restart"),
            "-var",
            "deckdir",
            str(deck_path("in.replay").parent),
            "-var",
            "shape",
            signal.kind,
            "-var",
            "p_a",
            repr(signal.amplitude),
            "-var",
            "width",
            repr(signal.width),
            "-var",
            "delay",
            repr(signal.delay),
            "-var",
            "duration",
            "0.3",
            "-var",
            "out",
            str(out),
            "-log",
            "none",
            "-screen",
            "none",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr
    deck = read_dump_velocities(out)
    # the same run: bitwise for the pulse; the wavelet's expression is written
    # differently in the deck (its own variables), which costs rounding
    assert deck.shape == python["velocity"].shape
    assert np.abs(deck - python["velocity"]).max() <= 1e-12 * np.abs(python["velocity"]).max()
    if signal.kind == "delta":
        assert np.array_equal(deck, python["velocity"])
