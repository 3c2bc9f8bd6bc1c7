"""States made once from a checkpoint: slower, stopped, other friction."""

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import read_variables
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.runs.states import make_state
from granacoustics.storage.catalog import STATES, Catalog
from granacoustics.storage.recording import perturbed_velocity, read_recording


@pytest.fixture
def run(compression_run):
    return compression_run, load_scene(compression_run / "scene.toml")


def test_a_slower_state_scales_the_imposed_velocity_and_adds_strain(run, tmp_path):
    directory, _ = run
    v0 = read_variables(directory / "biaxial.vars.lmp")["top_velocity"]
    state = make_state(directory, "slow", checkpoint="ckpt_00002", gamma=0.1, add_strain=2e-6)
    assert state["variables"]["top_velocity"] == 0.1 * v0
    assert state["add_strain"] >= 2e-6 and state["source"] == "ckpt_00002"
    Catalog(directory, STATES).verify(state)
    first = read_recording(replay(directory, Signal(), duration=0.5, out=tmp_path / "a.h5", state="slow"))[0]
    second = read_recording(replay(directory, Signal(), duration=0.5, out=tmp_path / "b.h5", state="slow"))[0]
    assert np.count_nonzero(perturbed_velocity(first, second)) == 0


def test_a_stopped_state_moves_the_wall_by_the_ramps_integral(run, tmp_path):
    directory, scene = run
    source = Catalog(directory).find(name="ckpt_00002")
    v0 = read_variables(directory / "biaxial.vars.lmp")["top_velocity"]
    stop = 5.0  # t_a
    state = make_state(directory, "stopped", checkpoint="ckpt_00002", stop_time=stop, radiate=20.0)
    assert state["variables"]["top_velocity"] == 0.0
    # v0 (1 + cos(pi t / t_s)) / 2 over t_s moves the wall by v0 t_s / 2
    moved = state["walls"]["top"] - source["walls"]["top"]
    assert moved == pytest.approx(v0 * stop * scene.acoustic_time / 2, rel=1e-2)
    moving = read_recording(replay(directory, Signal(), duration=0.5, out=tmp_path / "m.h5", checkpoint="ckpt_00002"))[
        0
    ]
    still = read_recording(replay(directory, Signal(), duration=0.5, out=tmp_path / "s.h5", state="stopped"))[0]
    assert np.median(still["kinetic_energy"]) < np.median(moving["kinetic_energy"])


def test_a_state_made_from_a_state_stops_the_slower_wall(run):
    directory, scene = run
    v0 = read_variables(directory / "biaxial.vars.lmp")["top_velocity"]
    slow = make_state(directory, "slow_for_stop", checkpoint="ckpt_00002", gamma=0.1)
    stop = 5.0  # t_a
    stopped = make_state(directory, "slow_stopped", state="slow_for_stop", stop_time=stop)
    assert stopped["source"] == "slow_for_stop" and stopped["variables"]["top_velocity"] == 0.0
    # the ramp starts from the slower velocity: the wall moves by gamma v0 t_s / 2
    moved = stopped["walls"]["top"] - slow["walls"]["top"]
    assert moved == pytest.approx(0.1 * v0 * stop * scene.acoustic_time / 2, rel=1e-2)


def test_the_packing_is_a_starting_point_at_strain_zero_with_the_top_wall_at_rest(run, tmp_path):
    directory, scene = run
    data, attributes = read_recording(
        replay(directory, Signal(), duration=1.0, out=tmp_path / "p.h5", checkpoint="packing")
    )
    assert attributes["strain_yy"] == 0.0 and attributes["checkpoint"] == "packing"
    # a packing at rest under p* (prepare's threshold: E < 0.1 of the affine energy, so
    # speeds below ~0.3 of the imposed ones): the right wall creeps, far slower than the top would move
    v_imposed = abs(read_variables(directory / "biaxial.vars.lmp")["top_velocity"])
    assert np.max(np.abs(data["right_wall_velocity"])) < 0.1 * v_imposed
    # friction has just been turned on: tangential forces start at zero, next to nothing slides
    assert np.max(data["sliding_contacts"]) <= 0.01 * np.min(data["contacts"])


def test_state_errors_name_the_parameter(run):
    directory, _ = run
    with pytest.raises(ParameterError, match=r"gamma = 2.0: must be in \(0, 1\]"):
        make_state(directory, "bad", checkpoint="ckpt_00001", gamma=2.0)
    make_state(directory, "twice", checkpoint="ckpt_00001")
    with pytest.raises(ParameterError, match="a state of that name already"):
        make_state(directory, "twice", checkpoint="ckpt_00001")


def test_state_and_replay_commands(run, tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    directory, _ = run
    granacoustics = str(Path(sys.executable).parent / "granacoustics")
    made = subprocess.run(
        [granacoustics, "state", "--run", str(directory), "--name", "cli", "--strain", "2e-5", "--mu", "2"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert made.returncode == 0, made.stderr
    assert Catalog(directory, STATES).find(name="cli")["variables"]["mu"] == 2.0
    out = tmp_path / "cli.h5"
    replayed = subprocess.run(
        [granacoustics, "replay", "--run", str(directory), "--state", "cli", "--duration", "0.2", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert replayed.returncode == 0, replayed.stderr
    assert read_recording(out)[1]["mu"] == 2.0


def test_state_and_replay_commands_under_mpirun(run, tmp_path):
    # rank 0 writes the restart, the entry and the recording; the other ranks only compute
    import os
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    directory, _ = run
    bin_dir = Path(sys.executable).parent
    mpiexec = [shutil.which("mpiexec", path=os.path.dirname(sys.executable)), "-n", "2"]
    made = subprocess.run(
        [
            *mpiexec,
            str(bin_dir / "granacoustics"),
            "state",
            "--run",
            str(directory),
            "--name",
            "two_ranks",
            "--checkpoint",
            "ckpt_00002",
            "--radiate",
            "0.1",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert made.returncode == 0, made.stderr
    states = Catalog(directory, STATES)
    assert [e["name"] for e in states.entries].count("two_ranks") == 1
    states.verify(states.find(name="two_ranks"))
    out = tmp_path / "two.h5"
    replayed = subprocess.run(
        [
            *mpiexec,
            str(bin_dir / "granacoustics"),
            "replay",
            "--run",
            str(directory),
            "--state",
            "two_ranks",
            "--duration",
            "0.2",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert replayed.returncode == 0, replayed.stderr
    data, attributes = read_recording(out)
    assert attributes["complete"] and len(data["time"]) == 41


def _add(directory, names, start):
    catalog = Catalog(directory, "parallel.json")  # read before any process has added
    start.wait()
    for name in names:
        catalog.add({"name": name})


def test_catalogs_written_by_processes_side_by_side_keep_every_entry(tmp_path):
    # the paper pipeline makes states in parallel processes, each adding to states.json
    import multiprocessing

    context = multiprocessing.get_context("spawn")
    start = context.Barrier(4)
    processes = [
        context.Process(target=_add, args=(tmp_path, [f"p{k}_{i}" for i in range(20)], start)) for k in range(4)
    ]
    for process in processes:
        process.start()
    for process in processes:
        process.join()
    names = [entry["name"] for entry in Catalog(tmp_path, "parallel.json").entries]
    assert sorted(names) == sorted(f"p{k}_{i}" for k in range(4) for i in range(20))
