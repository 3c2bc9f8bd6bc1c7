"""Seeing a pulse: movies of a recording, and exports read back by a reader that is not
ours (ASE's extended XYZ and LAMMPS dump readers)."""

import shutil
import subprocess
import sys
from pathlib import Path

import ase.io
import h5py
import numpy as np
import pytest
from PIL import Image

from granacoustics.errors import ParameterError
from granacoustics.runs.snapshot import export_checkpoint
from granacoustics.runs.sweep import sweep
from granacoustics.storage.export import export_recording
from granacoustics.storage.recording import find_reference, perturbed_velocity, read_recording
from granacoustics.view import MovieOptions, panel_of, write_movie
from granacoustics.view import movie as movie_module


@pytest.fixture(scope="module")
def pulse(compression_run, tmp_path_factory):
    """(reference, replay) of a delta pulse of 1e-6 through the shared 100-grain packing."""
    out = tmp_path_factory.mktemp("pulse")
    return sweep(compression_run, [1e-6], out, checkpoint="ckpt_00002", duration=1.0)


def test_a_replays_reference_is_found_beside_it(pulse):
    reference, replay = pulse
    assert find_reference(replay) == reference
    assert find_reference(reference) is None  # the reference has none


def test_extended_xyz_reads_back_in_ase_frame_by_frame(pulse, tmp_path):
    reference, replay = pulse
    out = export_recording(replay, tmp_path / "pulse.xyz", "xyz", reference, every=3)
    data, _ = read_recording(replay)
    frames = ase.io.read(out, index=":", format="extxyz")
    assert len(frames) == len(range(0, len(data["time"]), 3))
    perturbation = perturbed_velocity(data, read_recording(reference)[0])
    for atoms, k in zip(frames, range(0, len(data["time"]), 3)):
        assert np.array_equal(atoms.positions[:, :2], data["initial_positions"])
        assert np.array_equal(2.0 * atoms.arrays["radius"], data["diameters"])
        assert np.array_equal(atoms.arrays["velo"][:, :2], data["velocity"][k])
        assert np.array_equal(atoms.arrays["perturbation"], perturbation[k])
        assert atoms.info["Time"] == data["time"][k]
    assert np.abs(frames[-1].arrays["perturbation"]).max() > 0.0  # the pulse is in it


def test_a_lammps_dump_reads_back_in_ase(pulse, tmp_path):
    reference, replay = pulse
    out = export_recording(replay, tmp_path / "pulse.dump", "dump", reference)
    data, _ = read_recording(replay)
    frames = ase.io.read(out, index=":", format="lammps-dump-text")
    assert len(frames) == len(data["time"])
    assert np.allclose(frames[5].positions[:, :2], data["initial_positions"], rtol=0, atol=1e-14)
    header = out.read_text().splitlines()[:11]
    assert header[9] == "-0.5 0.5" and header[10].split()[-2:] == ["dvx", "dvy"]


def test_a_checkpoint_is_one_snapshot(compression_run, tmp_path):
    checkpoint = compression_run / "checkpoints" / "ckpt_00002.restart"
    atoms = ase.io.read(export_checkpoint(checkpoint, tmp_path / "c.dump"), format="lammps-dump-text", index=":")
    assert len(atoms) == 1 and len(atoms[0]) == 100
    xyz = ase.io.read(export_checkpoint(checkpoint, tmp_path / "c.xyz", "xyz"), format="extxyz")
    assert np.allclose(xyz.positions, atoms[0].positions, rtol=0, atol=1e-14)


def test_exports_overwrite_nothing_unasked_and_refuse_bad_options(pulse, tmp_path):
    reference, replay = pulse
    out = export_recording(replay, tmp_path / "a.xyz", "xyz")
    with pytest.raises(ParameterError, match="exists; give another name, or --overwrite"):
        export_recording(replay, out, "xyz")
    assert export_recording(replay, out, "xyz", overwrite=True) == out
    for kwargs, message in (({"fmt": "vtk"}, "format = 'vtk'"), ({"every": 0}, "every = 0")):
        with pytest.raises(ParameterError, match=message):
            export_recording(replay, tmp_path / "b.xyz", **{"fmt": "xyz", **kwargs})
    assert not (tmp_path / "b.xyz").exists()


def gif_frames(path):
    with Image.open(path) as image:
        frames = []
        for k in range(image.n_frames):
            image.seek(k)
            frames.append(np.asarray(image.convert("RGB")))
        return frames


def test_the_movie_shows_the_pulse_arrive(pulse, tmp_path):
    reference, replay = pulse
    options = MovieOptions(every=5, dpi=40)
    out = write_movie([panel_of(replay)], tmp_path / "pulse.gif", options)
    frames = gif_frames(out)
    assert len(frames) == len(range(0, len(read_recording(replay)[0]["time"]), 5))
    frames = [f[f.shape[0] // 6 :] for f in frames]  # below the title, which is the time

    # at the start nothing is perturbed (every disk has the scale's lowest colour); the
    # front enters from the right wall and crosses the packing in about t_a: the disks it
    # has reached change colour, few in the first frames, most by the end
    def recoloured(frame):  # beyond the few levels each frame's own 256-colour palette moves a pixel
        return np.abs(frame.astype(int) - frames[0].astype(int)).sum(axis=2) > 60

    changed = [recoloured(f).mean() for f in frames]
    assert changed[1] < 0.5 * changed[-1] and changed[-1] > 0.1
    early, late = (np.flatnonzero(recoloured(frames[k]).any(axis=0)) for k in (2, -1))
    assert early.mean() > late.mean()  # first on the right


def test_panels_sit_side_by_side(pulse, tmp_path):
    reference, replay = pulse
    options = MovieOptions(every=50, dpi=40)
    one = gif_frames(write_movie([panel_of(replay)], tmp_path / "one.gif", options))
    two = write_movie(
        [panel_of(replay, label="compression"), panel_of(replay, reference, "again")], tmp_path / "two.gif", options
    )
    # one more panel, one more panel's width (panel_size inches at dpi), the same height
    assert gif_frames(two)[0].shape[1] - one[0].shape[1] == round(options.panel_size * options.dpi)
    assert gif_frames(two)[0].shape[0] == one[0].shape[0]


def test_an_mp4_needs_ffmpeg_and_says_so(pulse, tmp_path, monkeypatch):
    reference, replay = pulse
    out = write_movie([panel_of(replay)], tmp_path / "pulse.mp4", MovieOptions(every=20, dpi=40))
    assert out.read_bytes()[4:8] == b"ftyp"  # an MP4 container
    monkeypatch.setattr(movie_module.shutil, "which", lambda name: None)
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(ParameterError, match="needs ffmpeg, which is not installed"):
        write_movie([panel_of(replay)], tmp_path / "again.mp4")


def cut_recording(source, out, frames=None, grains=None):
    """A copy of a recording with its first `frames` frames or its first `grains` grains."""
    with h5py.File(source) as f, h5py.File(out, "w") as copy:
        for name in f:
            data = f[name][:]
            if frames is not None and name in ("time", "velocity", "kinetic_energy"):
                data = data[:frames]
            if grains is not None and name in ("initial_positions", "diameters"):
                data = data[:grains]
            if grains is not None and name == "velocity":
                data = data[:, :grains]
            copy[name] = data
        copy.attrs.update(f.attrs)
    return out


def test_panels_of_other_packings_sit_side_by_side(pulse, tmp_path):
    # another grain count is drawn beside (its own disks); fewer frames are refused
    reference, replay = pulse
    small = cut_recording(replay, tmp_path / "small.h5", grains=50)
    small_reference = cut_recording(reference, tmp_path / "small_reference.h5", grains=50)
    both = [panel_of(replay), panel_of(small, small_reference, "50 grains")]
    assert write_movie(both, tmp_path / "both.gif", MovieOptions(every=50, dpi=30)).exists()
    short = cut_recording(replay, tmp_path / "short.h5", frames=10)
    with pytest.raises(ParameterError, match="10 frames, the first panel's"):
        write_movie([panel_of(replay), panel_of(short, short, "short")], tmp_path / "x.gif")


def test_a_place_that_cannot_be_written_is_refused_before_drawing(pulse, tmp_path):
    reference, replay = pulse
    for out in (tmp_path / "missing" / "m.gif", tmp_path / "missing" / "m.mp4"):
        with pytest.raises(ParameterError, match="its directory .* does not exist"):
            write_movie([panel_of(replay)], out)
    with pytest.raises(ParameterError, match="its directory .* does not exist"):
        export_recording(replay, tmp_path / "missing" / "e.xyz", "xyz")
    with pytest.raises(ParameterError, match="is a directory"):
        export_recording(replay, tmp_path, "dump")


def test_an_ffmpeg_that_stops_is_reported_and_leaves_no_file(pulse, tmp_path, monkeypatch):
    reference, replay = pulse
    monkeypatch.setattr(movie_module, "find_ffmpeg", lambda out: shutil.which("false"))
    with pytest.raises(RuntimeError, match="ffmpeg (stopped|failed)"):
        write_movie([panel_of(replay)], tmp_path / "m.mp4", MovieOptions(dpi=30))
    assert list(tmp_path.iterdir()) == []


def test_movies_refuse_what_they_cannot_draw(pulse, tmp_path):
    reference, replay = pulse
    with pytest.raises(ParameterError, match="must end in .gif or .mp4"):
        write_movie([panel_of(replay)], tmp_path / "pulse.avi")
    with pytest.raises(ParameterError, match="no reference beside it"):
        panel_of(reference)
    with pytest.raises(ParameterError, match="the perturbation is zero in every frame"):
        write_movie([panel_of(reference, reference)], tmp_path / "zero.gif")
    with pytest.raises(ParameterError, match="every"):
        MovieOptions(every=0)
    (tmp_path / "text.h5").write_text("not HDF5")
    with pytest.raises(ParameterError, match="not a readable recording"):
        write_movie([panel_of(replay, tmp_path / "text.h5")], tmp_path / "text.gif")
    (tmp_path / "taken.gif").write_text("a user's file")
    with pytest.raises(ParameterError, match="exists"):
        write_movie([panel_of(replay)], tmp_path / "taken.gif")
    assert (tmp_path / "taken.gif").read_text() == "a user's file"


def test_the_movie_and_export_commands(pulse, tmp_path):
    reference, replay = pulse
    command = [sys.executable, "-m", "granacoustics.cli"]
    done = subprocess.run(
        [*command, "movie", replay, replay, "--panel", "a", "--panel", "b", "--every", "25", "--dpi", "30"]
        + ["--out", tmp_path / "m.gif", "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "m.gif").exists()
    bad = subprocess.run(
        [*command, "movie", replay, "--panel", "a", "--panel", "b", "--out", tmp_path / "n.gif"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert bad.returncode == 2 and "--panel: give it once per recording (1)" in bad.stderr
    done = subprocess.run(
        [*command, "export", replay, "--format", "xyz", "--every", "10", "--out", tmp_path / "e.xyz", "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert "perturbation" in ase.io.read(tmp_path / "e.xyz", format="extxyz").arrays  # the reference was found


def test_the_movie_benchmark_runs_and_refuses_bad_options(pulse):
    reference, replay = pulse
    script = [sys.executable, str(Path(__file__).parent.parent / "benchmarks" / "movie_cost.py")]
    done = subprocess.run(
        [*script, "--recording", replay, "--every", "50", "--repeats", "1", "--formats", "gif"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert "100 grains" in done.stdout and "gif:" in done.stdout
    bad = subprocess.run([*script, "--recording", replay, "--formats", "avi"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--formats among gif, mp4" in bad.stderr


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_a_movie_at_the_edges_of_its_options(pulse, tmp_path, suffix):
    # the smallest picture, the widest colour scale, one frame, one frame a second
    reference, replay = pulse
    frames = len(read_recording(replay)[0]["time"])
    options = MovieOptions(every=frames, fps=1, decades=16.0, dpi=10, panel_size=0.5)
    out = write_movie([panel_of(replay)], tmp_path / f"edge{suffix}", options)
    assert out.stat().st_size > 0
    if suffix == ".gif":
        assert len(gif_frames(out)) == 1
    for bad in (dict(decades=16.5), dict(dpi=9), dict(panel_size=0.4), dict(fps=0)):
        with pytest.raises(ParameterError, match=next(iter(bad))):
            MovieOptions(**bad)
