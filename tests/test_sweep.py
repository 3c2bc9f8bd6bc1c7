"""Sweeps: parallel replays that are bitwise those run alone, and that resume."""

import importlib

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.runs.sweep import sweep
from granacoustics.storage.recording import read_recording

from conftest import run_on_ranks

# the worker pool sweeps and the pipeline share
pool = importlib.import_module("granacoustics.runs.pool")


@pytest.fixture
def run(compression_run):
    return compression_run


def alone(run, amplitude, tmp_path):
    out = tmp_path / f"alone_{amplitude:+.1e}.h5"
    return read_recording(replay(run, Signal("delta", amplitude), duration=0.3, out=out, checkpoint="ckpt_00002"))[0]


def test_a_parallel_sweep_gives_the_replays_run_alone_and_resumes(run, tmp_path):
    paths = sweep(run, [1e-6, -1e-6], tmp_path / "sweep", workers=2, checkpoint="ckpt_00002", duration=0.3)
    assert len(paths) == 3 and paths[0].name == "delta_+0.0.h5"  # the reference is added
    for path, amplitude in zip(paths, (0.0, -1e-6, 1e-6)):
        assert np.array_equal(read_recording(path)[0]["velocity"], alone(run, amplitude, tmp_path)["velocity"])
    # an interrupted sweep: one recording lost, one left incomplete; only those run again
    paths[1].unlink()
    paths[0].unlink()
    stamp = paths[2].stat().st_mtime_ns
    workers = [process.pid for process in pool._workers.processes]
    sweep(run, [1e-6, -1e-6], tmp_path / "sweep", workers=2, checkpoint="ckpt_00002", duration=0.3)
    assert paths[1].exists() and paths[0].exists() and paths[2].stat().st_mtime_ns == stamp
    # the spawned worker of the first sweep took part in the second: started once
    assert [process.pid for process in pool._workers.processes] == workers


def test_an_mpi_sweep_gives_the_replays_run_alone(run, tmp_path):
    # two groups of one rank each, each with its own LAMMPS on its own sub-communicator
    paths = run_on_ranks("mpi_sweep.py", 2, run, tmp_path / "mpi")["paths"]
    for path, amplitude in zip(paths, (0.0, -1e-6, 1e-6, 2e-6)):
        data, attributes = read_recording(path)
        assert attributes["complete"]
        assert np.array_equal(data["velocity"], alone(run, amplitude, tmp_path)["velocity"])


def test_a_replay_over_two_ranks_records_what_one_rank_does(run, tmp_path):
    # domain decomposition: each rank keeps the frames of its share of the grains by ID,
    # whichever rank holds a grain at each frame (blocks of 25, 25 and 10 frames there)
    run_on_ranks("mpi_replay.py", 2, run, tmp_path / "two.h5")
    two, attributes = read_recording(tmp_path / "two.h5")
    one = alone(run, 1e-6, tmp_path)
    assert attributes["complete"] and two["velocity"].shape == one["velocity"].shape
    assert not (tmp_path / "two.h5.rank1").exists()  # rank 1 wrote into rank 0's file
    # two ranks sum the forces in another order: rounding differences, which the packing
    # amplifies (2e-9 of the largest velocity by the last frame, zero in the first)
    assert np.abs(two["velocity"] - one["velocity"]).max() <= 1e-7 * np.abs(one["velocity"]).max()
    assert np.allclose(two["sliding_contacts"], one["sliding_contacts"])
    # the kinetic energy (fix nve/disk's scalar) sums every rank's grains
    assert np.allclose(two["kinetic_energy"], one["kinetic_energy"], rtol=1e-6, atol=0.0)


def test_a_replay_that_fails_in_a_parallel_sweep_fails_the_sweep(run, tmp_path):
    # whichever process takes it (this one or a spawned one), the error names the recording
    (tmp_path / "sweep").mkdir()
    blocked = tmp_path / "sweep" / "delta_+1e-06.h5"
    blocked.mkdir()  # a directory where the recording should go
    with pytest.raises(Exception, match="delta_\\+1e-06.h5"):
        sweep(run, [1e-6, -1e-6], tmp_path / "sweep", workers=2, checkpoint="ckpt_00002", duration=0.3)
    # the other replays were done
    assert (tmp_path / "sweep" / "delta_-1e-06.h5").is_file()


def test_a_complete_recording_is_replaced_only_when_asked(run, tmp_path):
    out = tmp_path / "once.h5"
    replay(run, Signal(), duration=0.1, out=out, checkpoint="ckpt_00002")
    stamp = out.stat().st_mtime_ns
    with pytest.raises(ParameterError, match="holds a complete recording; give another --out, or --overwrite"):
        replay(run, Signal(), duration=0.2, out=out, checkpoint="ckpt_00002")
    assert out.stat().st_mtime_ns == stamp
    replay(run, Signal(), duration=0.2, out=out, checkpoint="ckpt_00002", overwrite=True)
    assert len(read_recording(out)[0]["time"]) == 41


def test_a_sweep_resumes_only_the_same_request_and_names_every_amplitude(run, tmp_path):
    paths = sweep(run, [1e-6, 1.0000001e-6], tmp_path / "s", checkpoint="ckpt_00002", duration=0.1)
    assert len(set(paths)) == 3  # the two amplitudes are two recordings, with the reference
    with pytest.raises(ParameterError, match="a complete recording of another request"):
        sweep(run, [1e-6], tmp_path / "s", checkpoint="ckpt_00002", duration=0.2)
    with pytest.raises(ParameterError, match="a complete recording of another request"):
        sweep(run, [1e-6], tmp_path / "s", checkpoint="ckpt_00001", duration=0.1)
    again = sweep(run, [1e-6], tmp_path / "s", checkpoint="ckpt_00002", duration=0.2, overwrite=True)
    assert len(read_recording(again[1])[0]["time"]) == 41
