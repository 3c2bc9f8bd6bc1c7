"""Replays of a checkpoint: exact references, linear pulses, recordings that say
whether they are complete."""

import math
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.runs.biaxial import read_variables
from granacoustics.runs.probes import SOURCE_CONTACTS, Signal, centre_source_grain, wavelet
from granacoustics.runs.replay import replay
from granacoustics.storage.catalog import Catalog
from granacoustics.storage.recording import SCALARS, FrameWriter, Recording, perturbed_velocity, read_recording

BIN = Path(sys.executable).parent


@pytest.fixture
def run(compression_run):
    return compression_run


def recorded(run, tmp_path, signal, **options):
    name = f"{signal.kind}_{signal.amplitude:+.1e}_{options.get('mu')}.h5"
    return read_recording(replay(run, signal, duration=1.0, out=tmp_path / name, checkpoint="ckpt_00002", **options))


def test_two_references_are_bitwise_identical(run, tmp_path):
    first, attributes = recorded(run, tmp_path / "a", Signal())
    second, _ = read_recording(replay(run, Signal(), duration=1.0, out=tmp_path / "b.h5", checkpoint="ckpt_00002"))
    assert attributes["complete"] and attributes["checkpoint"] == "ckpt_00002"
    assert np.count_nonzero(perturbed_velocity(second, first)) == 0
    assert np.any(first["velocity"] != 0.0)  # the packing is deforming: not trivially zero


def test_pulses_are_linear_in_a_non_sliding_packing(run, tmp_path):
    # mu = 2 (the paper's non-sliding packing): v(2 p_a) = 2 v(p_a), and v(-p_a) = -v(p_a)
    reference = recorded(run, tmp_path, Signal("delta", 0.0), mu=2.0)[0]
    once, twice, negative = (
        perturbed_velocity(recorded(run, tmp_path, Signal("delta", p), mu=2.0)[0], reference)
        for p in (1e-6, 2e-6, -1e-6)
    )
    scale = np.abs(twice).max()
    assert scale > 0.0
    assert np.abs(twice - 2 * once).max() / scale < 1e-6
    assert np.abs(negative + once).max() / scale < 1e-6


def test_a_pulse_reaches_the_right_wall_grains_first(run, tmp_path):
    reference = recorded(run, tmp_path, Signal())[0]
    pulse, _ = recorded(run, tmp_path, Signal("delta", -1e-6))
    v = np.linalg.norm(perturbed_velocity(pulse, reference), axis=2)
    x = reference["initial_positions"][:, 0]
    first = np.argmax(v > 0.1 * v.max(axis=0), axis=0)  # frame where each grain first moves
    near, far = x > np.quantile(x, 0.9), x < np.quantile(x, 0.1)
    assert np.median(first[near]) < np.median(first[far])


def test_a_wavelet_and_a_radius_change_also_perturb(run, tmp_path):
    reference = recorded(run, tmp_path, Signal())[0]
    for signal in (Signal("wavelet", 1e-6, width=0.1, delay=3.0), Signal("radius", 1e-5)):
        data, attributes = recorded(run, tmp_path, signal)
        assert np.abs(perturbed_velocity(data, reference)).max() > 0.0
    # the grown grain is the one that says so, and it touches others
    source = attributes["source_grain"] - 1
    grown = np.nonzero(data["diameters"] != reference["diameters"])[0]
    assert list(grown) == [source]
    assert data["diameters"][source] / reference["diameters"][source] == pytest.approx(1 + 1e-5, rel=1e-15)
    separation = np.linalg.norm(reference["initial_positions"] - reference["initial_positions"][source], axis=1)
    touching = separation < (reference["diameters"] + reference["diameters"][source]) / 2
    assert np.count_nonzero(touching) - 1 >= SOURCE_CONTACTS


def square_lattice(n, spacing=0.999):
    """n x n disks of radius 0.5 on a square lattice, neighbours overlapping; its walls."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    positions = spacing * np.column_stack([i.ravel(), j.ravel()]).astype(float)
    walls = {"left": -0.5, "right": spacing * (n - 1) + 0.5, "bottom": -0.5, "top": spacing * (n - 1) + 0.5}
    return positions, np.full(n * n, 0.5), walls


def test_the_centre_source_is_the_nearest_grain_held_by_contacts():
    positions, radii, walls = square_lattice(9)
    centre = 4 * 9 + 4
    assert centre_source_grain(positions, radii, walls) == centre
    # shrunk into a rattler (no contact), the centre grain is passed over for a lattice neighbour
    radii[centre] = 0.2
    chosen = centre_source_grain(positions, radii, walls)
    assert chosen != centre and np.isclose(np.linalg.norm(positions[chosen] - positions[centre]), 0.999)
    # one contact is not enough: a grain held by one neighbour carries no load
    radii[:] = 0.5
    positions[centre] = positions[centre] + [0.0, 0.3]  # off the lattice: touches only the grain above
    assert np.count_nonzero(np.linalg.norm(positions - positions[centre], axis=1) < 1.0) - 1 == 1
    assert centre_source_grain(positions, radii, walls) != centre


def test_a_packing_without_contacts_near_the_centre_has_no_source():
    positions, radii, walls = square_lattice(9, spacing=1.5)
    with pytest.raises(ParameterError, match="signal radius: none of the"):
        centre_source_grain(positions, radii, walls)


def test_the_scalars_of_a_frame_are_those_of_its_velocities(run, tmp_path):
    # frictionless grains and walls: no torque, so the rotational energy, E minus the
    # translational energy of the recorded velocities, stays what it was: a row of E
    # recorded beside the wrong frame would not be. 500 frames: blocks of 200, 200, 100.
    from granacoustics.model.scene import load_scene

    data, attributes = read_recording(
        replay(run, Signal(), duration=2.5, out=tmp_path / "r.h5", checkpoint="ckpt_00002", mu=0.0)
    )
    scene = load_scene(run / "scene.toml")
    assert np.array_equal(data["diameters"], scene.diameters)  # recorded in the scene's (atom ID) order
    translation = 0.5 * np.sum(scene.masses * np.sum(data["velocity"] ** 2, axis=2), axis=1)
    rotation = data["kinetic_energy"] - translation
    # the spins the compression left (0.07 % of E here; it varies from one rounding of
    # the run to the next) are 1e6 times the tolerance below
    assert len(rotation) == 501 and rotation[0] > 1e-4 * data["kinetic_energy"][0]
    assert np.ptp(rotation) < 1e-9 * data["kinetic_energy"].max()
    # the right wall: its displacement between frames is its mean velocity over them
    dt = np.diff(data["time"])
    moved = np.diff(data["right_wall_position"])
    trapezoid = dt * (data["right_wall_velocity"][1:] + data["right_wall_velocity"][:-1]) / 2
    assert np.abs(moved - trapezoid).max() < 1e-3 * np.abs(moved).max()
    # M_s every 0.05 t_a: at every tenth frame, from the first
    assert np.array_equal(data["sliding_time"], data["time"][::10])
    assert np.all(data["sliding_contacts"] <= data["contacts"]) and np.all(data["contacts"] > 0)


def test_a_replay_starts_with_the_sliding_contacts_of_its_checkpoint(run, tmp_path):
    # counted by the biaxial run during its last step; a count at set-up would see
    # full-step velocities and find about half the contacts below their cap
    entry = Catalog(run).find(name="ckpt_00003")

    def start(**options):
        data = read_recording(
            replay(run, Signal(), duration=0.1, out=tmp_path / f"{options}.h5", checkpoint=entry["name"], **options)
        )[0]
        return data["sliding_contacts"][0], data["contacts"][0]

    assert start() == (entry["sliding_contacts"], entry["contacts"]) and entry["sliding_contacts"] > 0
    # with mu = 2 those counts do not hold: counted again, nothing at the new cap
    assert start(mu=2.0) == (0, entry["contacts"])


def test_float32_recordings_cost_a_known_error(run, tmp_path):
    full = recorded(run, tmp_path / "64", Signal("delta", 1e-6))[0]
    single, attributes = read_recording(
        replay(
            run,
            Signal("delta", 1e-6),
            duration=1.0,
            out=tmp_path / "32.h5",
            checkpoint="ckpt_00002",
            precision="float32",
        )
    )
    assert attributes["precision"] == "float32"
    error = np.abs(single["velocity"] - full["velocity"]).max() / np.abs(full["velocity"]).max()
    assert 0.0 < error < 1e-7  # float32 rounding: 2^-24 = 6e-8


# a frame's scalars of a packing at rest, its right wall still
AT_REST = dict(kinetic_energy=0.0, right_wall_position=1.0, right_wall_velocity=0.0, right_wall_force=1.0)


@pytest.mark.parametrize("frames", [None, 5])  # growing, or laid out for 5 frames
def test_an_unfinished_recording_says_so(tmp_path, frames):
    recording = Recording(tmp_path / "r.h5", np.zeros((3, 2)), np.ones(3), frames=frames)
    recording.append(np.ones((3, 2)), time=0.0, sliding_contacts=0, contacts=2, **AT_REST)
    recording.file.close()  # as if killed: never finished
    data, attributes = read_recording(tmp_path / "r.h5")
    assert not attributes["complete"] and data["velocity"].shape == (1, 3, 2)
    with h5py.File(tmp_path / "r.h5") as f:
        assert f["velocity"].attrs["units"] == "L*/t*"


def test_a_failed_write_in_the_background_is_raised(tmp_path):
    recording = Recording(tmp_path / "r.h5", np.zeros((3, 2)), np.ones(3), frames=5, background=True)
    recording.append(np.ones((3, 2)), time=0.0, **AT_REST)
    recording.append(np.ones((4, 2)), time=1.0, **AT_REST)  # 4 grains, not 3
    with pytest.raises(TypeError, match="broadcast"):
        recording.finish()
    assert not read_recording(tmp_path / "r.h5")[1]["complete"]


@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_frame_writers_of_two_shares_make_the_whole_recording(tmp_path, precision):
    # as two ranks do: grains 1-3 and 4-5, each writer its own blocks of frames, at once
    velocity = np.arange(4 * 5 * 2, dtype=float).reshape(4, 5, 2) / 7.0
    recording = Recording(tmp_path / "r.h5", np.zeros((5, 2)), np.ones(5), precision, frames=4)
    low, high = (FrameWriter(tmp_path / "r.h5", recording.velocity_place, first) for first in (0, 3))
    for frame in (0, 1, 3):  # blocks of 1, 2 and 1 frames
        upto = {0: 1, 1: 3, 3: 4}[frame]
        low.write(velocity[frame:upto, :3])
        high.write(velocity[frame:upto, 3:])
    low.close(), high.close()
    recording.append(None, **{name: np.zeros(4) for name in SCALARS})
    recording.finish()
    data, attributes = read_recording(tmp_path / "r.h5")
    assert attributes["complete"]
    assert np.array_equal(data["velocity"], velocity.astype(precision))


def test_a_frame_writer_refuses_frames_beyond_the_layout(tmp_path):
    recording = Recording(tmp_path / "r.h5", np.zeros((3, 2)), np.ones(3), frames=2)
    writer = FrameWriter(tmp_path / "r.h5", recording.velocity_place, 1)
    with pytest.raises(ValueError, match="beyond the recording's 2 x 3"):
        writer.write(np.zeros((1, 3, 2)))  # grains 2-4 of 3
    writer.write(np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="frames 2 \\+ 1"):
        writer.write(np.zeros((1, 2, 2)))  # a third frame of 2
    writer.close()
    with pytest.raises(ValueError, match="growing recording"):
        _ = Recording(tmp_path / "g.h5", np.zeros((3, 2)), np.ones(3)).velocity_place


def test_the_wavelet_is_the_papers_fourth_derivative_of_a_gaussian():
    assert wavelet(0.0) == 3.0
    for root in (math.sqrt(3 - math.sqrt(6)), math.sqrt(3 + math.sqrt(6))):
        assert abs(wavelet(root)) < 1e-12


def test_bad_signals_and_options_are_refused(run):
    with pytest.raises(ParameterError, match="signal kind = 'square'"):
        Signal("square")
    with pytest.raises(ParameterError, match="duration = -1"):
        replay(run, Signal(), duration=-1.0, checkpoint="ckpt_00001")
    with pytest.raises(ParameterError, match="no checkpoint named 'ckpt_99999'"):
        replay(run, Signal(), checkpoint="ckpt_99999")


def test_replay_command(run, tmp_path):
    out = tmp_path / "cli.h5"
    result = subprocess.run(
        [
            str(BIN / "granacoustics"),
            "replay",
            "--run",
            str(run),
            "--strain",
            "1e-5",
            "--signal",
            "delta",
            "--amplitude",
            "1e-7",
            "--duration",
            "0.5",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    data, attributes = read_recording(out)
    assert attributes["complete"] and len(data["time"]) == 101


def test_the_wavelet_lammps_evaluates_is_eq_14():
    # the independent reference: Eq. 14 evaluated by Python; LAMMPS gets the expression
    from granacoustics.engine.session import Session
    from granacoustics.runs.probes import wavelet_pressure

    p_a, width, centre = 1e-3, 0.2, 1.0
    with Session() as session:
        session.commands(
            ("region", "box", "block", 0, 1, 0, 1, -0.5, 0.5),
            ("create_box", 1, "box"),
            ("variable", "p", "equal", wavelet_pressure(1.0, p_a, width, centre)),
        )
        for t in (0.2, 0.7, 1.0, 1.3, 1.9):
            session.command("reset_timestep", 0, "time", t)
            expected = 1.0 + p_a * wavelet((t - centre) / width)
            assert session.lmp.extract_variable("p") == pytest.approx(expected, rel=1e-14)


def test_frames_are_taken_at_whole_steps_and_the_recording_says_which(run, tmp_path):
    dt = read_variables(run / "biaxial.vars.lmp")["dt"]
    with pytest.raises(ParameterError, match="record_interval = 0.0001 t_a: below the timestep"):
        replay(run, Signal(), duration=0.1, out=tmp_path / "fine.h5", checkpoint="ckpt_00002", record_interval=1e-4)
    out = replay(run, Signal(), duration=0.1, out=tmp_path / "r.h5", checkpoint="ckpt_00002", record_interval=0.0051)
    data, attributes = read_recording(out)
    used, step = attributes["record_interval"], dt / attributes["t_a"]
    assert attributes["record_interval_requested"] == 0.0051
    assert abs(used - 0.0051) <= step / 2 and round(used / step) * step == pytest.approx(used, rel=1e-12)
    assert np.allclose(np.diff(data["time"]) / attributes["t_a"], used, rtol=1e-9)
