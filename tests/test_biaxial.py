"""Prepare and biaxial runs on a small packing: reproducible, consistent, resumable,
and the same with the plain deck."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from granacoustics.engine.decks import deck_path
from granacoustics.engine.profiling import lammps_timing
from granacoustics.engine.session import Session
from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import SERIES, biaxial, record, record_steps, setup_variables
from granacoustics.runs.prepare import PACKING, prepare
from granacoustics.runs.states import make_state
from granacoustics.storage.catalog import CATALOG, STATES, Catalog, writer_lock
from granacoustics.storage.recording import read_recording
from granacoustics.storage.series import read_series

from conftest import run_lmp, run_on_ranks

BIN = Path(sys.executable).parent
SCENE = {"grains": {"n_grains": 100}, "biaxial": {"strain_rate": 1e-4, "max_strain": 1e-4}}


@pytest.fixture(scope="module")
def scene():
    return load_scene(overrides=SCENE)


@pytest.fixture(scope="module")
def packing(scene, tmp_path_factory):
    directory = tmp_path_factory.mktemp("packing")
    return directory, prepare(scene, directory, quiet=True)


def cli_biaxial(packing, out, *more):
    """`granacoustics biaxial` of the test scene (100 grains at 1e-4), logging lines;
    later options win over the scene's."""
    base = [str(BIN / "granacoustics"), "biaxial", "--packing", str(packing), "--out", str(out), "--quiet"]
    return [*base, "--grains", "100", "--strain-rate", "1e-4", *more]


def restart_positions(path):
    with Session() as session:
        session.command("read_restart", path)
        return session.gather("x", 3), session.gather("radius", 1)


def test_prepare_gives_a_dense_packing_at_rest(packing):
    directory, summary = packing
    assert 0.75 < summary["packing_fraction"] < 0.9
    # frictionless disks jam with about 4 contacts each (isostatic in 2D)
    assert 3.5 < summary["mean_coordination_without_rattlers"] < 4.5
    assert 0.0 <= summary["rattler_fraction"] < 0.25
    assert (directory / PACKING).exists() and (directory / "scene.toml").exists()


def test_prepare_is_reproducible_bitwise(scene, packing, tmp_path):
    again = prepare(scene, tmp_path, quiet=True)
    first_x, first_r = restart_positions(packing[0] / PACKING)
    second_x, second_r = restart_positions(tmp_path / PACKING)
    assert np.array_equal(first_x, second_x) and np.array_equal(first_r, second_r)
    assert again["walls"] == packing[1]["walls"]


def test_a_scene_with_slip_activation_makes_the_packing_of_the_papers_rule_bitwise(tmp_path):
    # made without friction: no tangential force, not one that fades over tau (Eq. 13)
    grains = {"grains": {"n_grains": 64}}
    made = {}
    for name, contact in (
        ("paper", {"slip_rule": "paper"}),
        ("activation", {"slip_rule": "activation", "slip_time": 10.0}),
    ):
        scene = load_scene(overrides={**grains, "contact": contact})
        made[name] = prepare(scene, tmp_path / name, quiet=True), restart_positions(tmp_path / name / PACKING)
        assert load_scene(tmp_path / name / "scene.toml").contact.slip_rule == contact["slip_rule"]  # the scene's own
    (paper, (paper_x, paper_r)), (activation, (activation_x, activation_r)) = made["paper"], made["activation"]
    assert np.array_equal(paper_x, activation_x) and np.array_equal(paper_r, activation_r)
    assert paper["settle_time"] == activation["settle_time"] and paper["walls"] == activation["walls"]


@pytest.fixture(scope="module")
def compression(scene, packing, tmp_path_factory):
    directory = tmp_path_factory.mktemp("compression") / "run"
    biaxial(scene, packing[0], directory, mode="compression", quiet=True)
    return directory


@pytest.fixture(scope="module", params=["stiff top", "soft top"])
def deformed(request, scene, packing, compression, tmp_path_factory):
    """(scene, run) of the compression, with the top wall stiff (the default) or, as in the
    paper (Sec. 2.7: only the right, pressure wall is not softened), soft and absorbing."""
    if request.param == "stiff top":
        return scene, compression
    soft = load_scene(overrides={**SCENE, "biaxial": {**SCENE["biaxial"], "top_absorbing": True}})
    place = tmp_path_factory.mktemp("soft_top")
    prepare(soft, place / "packing", quiet=True)  # a packing at rest against the soft top
    biaxial(soft, place / "packing", place / "run", mode="compression", quiet=True)
    return soft, place / "run"


def test_checkpoints_every_strain_step(deformed):
    scene, compression = deformed
    catalog = Catalog(compression)
    strains = np.array([e["strain_yy"] for e in catalog.entries])
    assert len(strains) >= 8
    assert strains[-1] >= scene.biaxial.max_strain
    steps = np.diff(np.concatenate([[0.0], strains]))
    # one record late at most: a checkpoint is taken at the first record past the step
    assert np.all(steps >= scene.biaxial.checkpoint_strain)
    assert np.all(steps < 1.5 * scene.biaxial.checkpoint_strain)
    for entry in catalog.entries:
        catalog.verify(entry)  # the file is there and has the catalogued hash


def test_series_is_consistent_and_stresses_agree(deformed):
    scene, compression = deformed
    series, attributes = read_series(compression / SERIES)
    assert "n_grains = 100" in attributes["scene"] and attributes["mode"] == "compression"
    assert np.all(np.diff(series["step"]) == record_steps(scene))
    assert np.all(np.diff(series["strain_yy"]) > 0)  # compression > 0
    assert series["stress_yy_walls"][-1] > series["stress_xx_walls"][-1]  # sigma_1 = sigma_yy
    # the right wall holds p*; walls and contacts give nearly the same stress while the
    # packing deforms quasi-statically, once the jolt of the top wall's start has passed
    assert series["stress_xx_walls"] == pytest.approx(1.0, rel=1e-3)
    for axis in ("xx", "yy"):
        walls, contacts = series[f"stress_{axis}_walls"], series[f"stress_{axis}_contacts"]
        settled = slice(scene.biaxial.samples_per_checkpoint, None)
        assert contacts[settled] == pytest.approx(walls[settled], rel=1e-3)
    assert np.all(series["sliding_contacts"] <= series["contacts"])
    assert series["sliding_contacts"][-1] > 0  # friction at work


def test_walls_and_contacts_give_the_same_stress_in_a_static_packing(scene, packing):
    directory, summary = packing
    variables = setup_variables(scene, directory / PACKING, summary["walls"], "compression")
    variables["top_velocity"] = 0.0  # the packing as prepared, at rest
    with Session() as session:
        session.include(deck_path("biaxial_setup.lmp"), **variables)
        session.run(0)
        row, x, _ = record(session, session.gather("x", 3)[:, :2], np.zeros(2))
        for axis in ("xx", "yy"):
            assert row[f"stress_{axis}_contacts"] == pytest.approx(row[f"stress_{axis}_walls"], rel=1e-5)
        assert row["stress_xx_walls"] == pytest.approx(1.0, rel=1e-4)  # the right wall holds p*
        # the rotational energy the series records is a disk's, 1/2 (m r^2 / 2) omega^2
        session.commands(("set", "atom", 1, "omega", 0.0, 0.0, 3.0), ("run", 0))
        mass, radius = session.gather("rmass", 1)[0, 0], session.gather("radius", 1)[0, 0]
        row, _, _ = record(session, x, np.zeros(2))
        assert row["kinetic_rotation"] == pytest.approx(0.25 * mass * radius**2 * 9.0, rel=1e-12)


def test_the_plain_deck_gives_the_same_curve(compression, tmp_path):
    out = tmp_path / "deck"
    deck_variables = {"run": compression, "deckdir": deck_path("in.biaxial").parent, "out": out}
    run_lmp(deck_path("in.biaxial"), variables=deck_variables)
    deck = np.loadtxt(out / "series.txt")
    python, _ = read_series(compression / SERIES)
    assert np.array_equal(deck[:, 0], python["step"])
    for column, name in (
        (2, "strain_yy"),
        (4, "stress_xx_walls"),
        (5, "stress_yy_walls"),
        (6, "stress_xx_contacts"),
        (7, "stress_yy_contacts"),
        (9, "sliding_contacts"),
    ):
        assert deck[:, column] == pytest.approx(python[name], rel=1e-9, abs=1e-15), name
    assert len(list(out.glob("ckpt_*.restart"))) == len(Catalog(compression).entries)


def test_no_contact_is_missed_whatever_the_skin(scene, packing, tmp_path, monkeypatch):
    """The compression with a skin so thin that the lists are built at almost every step goes
    as with every pair within a grain diameter in the list, to rounding (7e-9 seen, the two
    summing the forces in other orders): a contact missed, or a spring lost at a build, would
    part them by far more."""
    runs_biaxial = sys.modules["granacoustics.runs.biaxial"]  # the module: runs.biaxial is the function
    last = {}
    for name, skin in (("thin", 1e-5), ("wide", 1.0)):
        monkeypatch.setattr(runs_biaxial, "NEIGHBOR_SKIN", skin)
        with lammps_timing(tmp_path / f"{name}.log") as log:
            biaxial(scene, packing[0], tmp_path / name, mode="compression", quiet=True)
        builds = sum(int(line.split("=")[1]) for line in log.read_text().splitlines() if "list builds" in line)
        entries = Catalog(tmp_path / name).entries
        with Session() as session:
            session.command("read_restart", tmp_path / name / entries[-1]["file"])
            last[name] = (builds, len(entries), session.gather("v", 3)[:, :2])
    (thin_builds, thin_count, thin_v), (wide_builds, wide_count, wide_v) = last["thin"], last["wide"]
    assert thin_builds > 10 * thin_count and wide_builds <= wide_count
    assert thin_count == wide_count
    assert np.abs(thin_v - wide_v).max() <= 1e-7 * np.abs(wide_v).max()


def test_no_contact_is_missed_whatever_the_skin_on_two_ranks(packing, tmp_path):
    """As above on two ranks, where the integrator's bound on the grains' displacements,
    which has the lists built, is a maximum over the ranks: both build together."""
    result = run_on_ranks("mpi_skin.py", 2, json.dumps(SCENE), packing[0], tmp_path)
    assert result["scale"] > 0.0 and result["difference"] <= 1e-7 * result["scale"]


def test_a_killed_run_resumes_consistently(scene, packing, tmp_path):
    directory = tmp_path / "run"
    command = cli_biaxial(packing[0], directory, "--max-strain", "2e-4")
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and len(Catalog(directory).entries) < 4:
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    killed_at = len(Catalog(directory).entries)
    assert 4 <= killed_at < 20
    rows_before = len(read_series(directory / SERIES)[0]["step"])

    resumed = subprocess.run(command + ["--resume"], capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    catalog = Catalog(directory)
    names = [e["name"] for e in catalog.entries]
    assert len(names) == len(set(names)) and len(names) > killed_at
    assert np.all(np.diff([e["strain_yy"] for e in catalog.entries]) > 0)
    assert catalog.last["strain_yy"] >= 2e-4
    series, _ = read_series(directory / SERIES)
    # no duplicated or missing rows: one every record_steps from the start to the end
    assert np.all(np.diff(series["step"]) == record_steps(scene))
    assert len(series["step"]) > rows_before
    assert np.all(np.diff(series["strain_yy"]) > 0)
    checkpoint_steps = [e["step"] for e in catalog.entries]
    assert set(checkpoint_steps) <= set(series["step"])
    assert not list((directory / "checkpoints").glob("*.tmp"))
    # the pace over both processes: every step to the last checkpoint timed once, the killed
    # process's steps after its last checkpoint in none
    steps, seconds = catalog.pace()
    assert steps == catalog.last["step"] - series["step"][0] and seconds > 0
    assert all(e["timing"]["steps"] > 0 and e["timing"]["cpu_seconds"] > 0 for e in catalog.entries)


@pytest.fixture(scope="module")
def packing_256(tmp_path_factory):
    """256 grains: enough that, on 2 ranks, grains change ranks between checkpoints."""
    directory = tmp_path_factory.mktemp("packing_256")
    prepare(load_scene(overrides={"grains": {"n_grains": 256}}), directory, quiet=True)
    return directory


def on_ranks(ranks, *command):
    """A granacoustics command on `ranks` ranks."""
    mpiexec = [str(BIN / "mpiexec"), "-n", str(ranks)] if ranks > 1 else []
    return [*mpiexec, str(BIN / "granacoustics"), *map(str, command)]


def fast_compression(packing, out, ranks, *more):
    """A compression of the 256 grains with 6 checkpoints, 190 to 480 steps apart."""
    options = ["--grains", "256", "--strain-rate", "1e-3", "--max-strain", "6e-5", "--quiet", *more]
    return on_ranks(ranks, "biaxial", "--packing", packing, "--out", out, *options)


@pytest.mark.parametrize("ranks", [1, 2])
def test_a_run_killed_and_resumed_is_the_uninterrupted_run_bitwise(packing_256, tmp_path, ranks):
    def command(out, *more):
        return fast_compression(packing_256, out, ranks, *more)

    subprocess.run(command(tmp_path / "uninterrupted"), check=True, capture_output=True, timeout=300)
    killed = tmp_path / "killed"
    # its own process group: kill -9 reaches mpiexec and every rank at once
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    process = subprocess.Popen(command(killed), start_new_session=True, **quiet)
    deadline = time.time() + 120
    while time.time() < deadline and len(Catalog(killed).entries) < 3:
        time.sleep(0.01)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    assert 3 <= len(Catalog(killed).entries) < 6
    subprocess.run(command(killed, "--resume"), check=True, capture_output=True, timeout=300)
    uninterrupted = [(e["name"], e["step"], e["sha256"]) for e in Catalog(tmp_path / "uninterrupted").entries]
    assert len(uninterrupted) == 6
    assert [(e["name"], e["step"], e["sha256"]) for e in Catalog(killed).entries] == uninterrupted


@pytest.mark.parametrize("ranks", [1, 2])
def test_replays_and_states_in_stages_follow_the_uninterrupted_run(packing_256, tmp_path, ranks):
    run = tmp_path / "run"
    subprocess.run(fast_compression(packing_256, run, ranks), check=True, capture_output=True, timeout=300)
    entries, scene = Catalog(run).entries, load_scene(run / "scene.toml")

    def replayed(start, end, name):
        """The last frame of a reference replay from checkpoint `start` to the step of `end`,
        and the velocities `end` holds."""
        interval = repr((entries[end]["step"] - entries[start]["step"]) * scene.law.timestep / scene.acoustic_time)
        timing = ("--duration", interval, "--record-interval", interval, "--sliding-interval", interval)
        replay = on_ranks(ranks, "replay", "--run", run, "--checkpoint", entries[start]["name"], *timing)
        subprocess.run([*replay, "--out", tmp_path / name], check=True, capture_output=True, timeout=300)
        with Session() as session:
            session.command("read_restart", run / entries[end]["file"])
            return read_recording(tmp_path / name)[0]["velocity"][-1], session.gather("v", 3)[:, :2]

    # from a checkpoint to the next, the run goes as the replay, bitwise
    replay, run_velocities = replayed(2, 3, "next.h5")
    assert np.array_equal(replay, run_velocities)
    # across the run's checkpoints, where it sorts and splits its grains again: on one rank
    # bitwise (the sort is a function of the positions); on two, rounding grown over 1900 steps
    # where the ranks' shares of the contacts change (1.7e-9 seen); set up with forces from
    # full-step velocities, as LAMMPS does without fix carry/forces, the two part by 1e-6
    replay, run_velocities = replayed(0, 5, "across.h5")
    if ranks == 1:
        assert np.array_equal(replay, run_velocities)
    else:
        assert np.abs(replay - run_velocities).max() <= 1e-8 * np.abs(run_velocities).max()

    def state(name, *options):
        command = on_ranks(ranks, "state", "--run", run, "--name", name, *options)
        subprocess.run(command, check=True, capture_output=True, timeout=300)
        return Catalog(run, STATES).find(name=name)

    whole = state("whole", "--checkpoint", "ckpt_00003", "--gamma", "0.5", "--add-strain", "2e-6", *STOP_RADIATE)
    state("slow", "--checkpoint", "ckpt_00003", "--gamma", "0.5", "--add-strain", "2e-6")
    state("stopped", "--state", "slow", STOP_RADIATE[0], STOP_RADIATE[1])
    staged = state("radiated", "--state", "stopped", *STOP_RADIATE[2:])
    assert staged["step"] > entries[2]["step"] + 100
    assert (staged["sha256"], staged["step"], staged["walls"]) == (whole["sha256"], whole["step"], whole["walls"])


STOP_RADIATE = ("--stop-time", "1", "--radiate", "1")


def test_a_maximum_strain_below_one_checkpoint_ends_at_the_first(scene, packing, tmp_path):
    # the run stops at the first checkpoint at or beyond max_strain: its guard against a
    # packing that does not deform counts the steps to that checkpoint, not to max_strain
    catalog = biaxial(scene, packing[0], tmp_path / "short", max_strain=1e-7, quiet=True)
    assert len(catalog.entries) == 1 and catalog.last["strain_yy"] >= scene.biaxial.checkpoint_strain


def test_an_existing_run_is_not_overwritten(scene, packing, compression):
    with pytest.raises(ParameterError, match="holds a run; --resume"):
        biaxial(scene, packing[0], compression, quiet=True)


def test_quiet_runs_log_plain_lines(packing, tmp_path):
    command = cli_biaxial(packing[0], tmp_path / "q", "--max-strain", "2e-5")
    run = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "ckpt_00001 at strain" in run.stderr and "\r" not in run.stderr  # lines, not a bar
    assert "2 checkpoints" in run.stdout


def test_resuming_with_another_mode_or_scene_is_refused(scene, packing, compression):
    with pytest.raises(ParameterError, match="is a compression run"):
        biaxial(scene, packing[0], compression, mode="extension", resume=True, quiet=True)
    other = load_scene(overrides={**SCENE, "biaxial": {**SCENE["biaxial"], "strain_rate": 2e-4}})
    with pytest.raises(ParameterError, match="made with another scene"):
        biaxial(other, packing[0], compression, resume=True, quiet=True)


def test_a_finished_run_resumed_with_a_larger_maximum_strain_goes_on(scene, packing, compression, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(compression, run)
    before = Catalog(run).entries
    command = cli_biaxial(packing[0], run, "--resume")
    extended = subprocess.run([*command, "--max-strain", "1.3e-4"], capture_output=True, text=True)
    assert extended.returncode == 0, extended.stderr
    after = Catalog(run).entries
    assert after[: len(before)] == before and len(after) > len(before)
    assert abs(after[-1]["strain_yy"]) >= 1.3e-4 > abs(before[-1]["strain_yy"])
    series = read_series(run / SERIES)[0]
    assert (np.diff(series["step"]) > 0).all() and series["step"][-1] == after[-1]["step"]
    assert load_scene(run / "scene.toml").biaxial.max_strain == 1.3e-4
    assert "variable max_strain index 0.00013" in (run / "biaxial.vars.lmp").read_text()
    # a smaller maximum, or any other change of scene, is refused by name
    smaller = subprocess.run([*command, "--max-strain", "1e-5"], capture_output=True, text=True)
    assert smaller.returncode != 0 and "biaxial.max_strain = 1e-05" in smaller.stderr
    faster = subprocess.run([*command, "--strain-rate", "2e-4"], capture_output=True, text=True)
    assert faster.returncode != 0 and "biaxial.strain_rate = 0.0002 (the run's: 0.0001)" in faster.stderr


def test_biaxial_takes_the_packings_own_scene_and_refuses_a_contradicting_one(packing, tmp_path):
    # no --scene, no --grains: the 100-grain packing's scene (not the default 1024 grains)
    base = [str(BIN / "granacoustics"), "biaxial", "--packing", str(packing[0]), "--quiet"]
    own = subprocess.run(
        [*base, "--out", str(tmp_path / "own"), "--max-strain", "2e-5"], capture_output=True, text=True
    )
    assert own.returncode == 0, own.stderr
    made_with = load_scene(tmp_path / "own" / "scene.toml")
    assert made_with.grains.n_grains == 100 and made_with.biaxial.strain_rate == 1e-4
    other = subprocess.run([*base, "--out", str(tmp_path / "other"), "--grains", "64"], capture_output=True, text=True)
    assert other.returncode == 2 and "grains.n_grains = 64 (the packing's: 100)" in other.stderr
    assert other.stderr.count("\n") == 1 and not (tmp_path / "other").exists()


FAST = {"grains": {"n_grains": 256}, "biaxial": {"strain_rate": 1e-2, "max_strain": 2e-3, "checkpoint_strain": 1e-4}}
SLOW_STATE = {"name": "slow", "checkpoint": "ckpt_00010", "gamma": 0.5, "add_strain": 5e-4, "stop_time": 1.0}


def test_checkpoints_on_two_ranks_are_the_one_ranks_when_grains_change_ranks(tmp_path):
    # a fast compression (20 checkpoints, each written between two `run N pre no` of the
    # same lists) in which grains move between the ranks' halves of the box: before
    # checkpoints were written without LAMMPS's re-initialisation, the two-rank series
    # left the one-rank one by 3 % near the 19th checkpoint
    scene = load_scene(overrides=FAST)
    prepare(scene, tmp_path / "packing", quiet=True)
    result = run_on_ranks(
        "mpi_checkpoints.py", 2, json.dumps(FAST), tmp_path / "packing", tmp_path / "two", json.dumps(SLOW_STATE)
    )
    biaxial(scene, tmp_path / "packing", tmp_path / "one", quiet=True)
    make_state(tmp_path / "one", **SLOW_STATE)
    assert result["checkpoints"] == 20
    a, b = read_series(tmp_path / "one" / SERIES)[0], read_series(tmp_path / "two" / SERIES)[0]
    assert np.array_equal(a["step"], b["step"]) and np.array_equal(a["sliding_contacts"], b["sliding_contacts"])
    for column in ("strain_yy", "strain_xx", "stress_xx_walls", "stress_yy_contacts", "kinetic_translation"):
        assert np.abs(a[column] - b[column]).max() <= 1e-7 * np.abs(a[column]).max(), column
    for name in (CATALOG, STATES):
        one, two = Catalog(tmp_path / "one", name).entries, Catalog(tmp_path / "two", name).entries
        assert [e["step"] for e in one] == [e["step"] for e in two]
        for x, y in zip(one, two):
            assert x["sliding_contacts"] == y["sliding_contacts"]
            assert x["strain_yy"] == pytest.approx(y["strain_yy"], rel=1e-7)
            assert x["walls"] == pytest.approx(y["walls"], rel=1e-9)


def test_prepare_and_biaxial_under_mpirun_on_two_ranks(packing, tmp_path):
    # every rank runs the driver, LAMMPS splits the box, rank 0 writes: the files are whole and the
    # compression of the same packing is the one rank's to rounding (summation order)
    overrides = {**SCENE, "biaxial": {**SCENE["biaxial"], "max_strain": 2e-5}}
    result = run_on_ranks("mpi_biaxial.py", 2, json.dumps(overrides), packing[0], tmp_path / "two")
    assert result["checkpoints"] == 2 and 0.75 < result["packing_fraction"] < 0.9
    assert json.loads((tmp_path / "two" / "packing" / "packing.json").read_text())["sha256"]
    catalog = Catalog(tmp_path / "two" / "run")
    for entry in catalog.entries:
        catalog.verify(entry)  # the writer hashed the restart files the ranks wrote together
    one = biaxial(load_scene(overrides=overrides), packing[0], tmp_path / "one", quiet=True)
    assert len(one.entries) == 2
    a, b = read_series(tmp_path / "one" / SERIES)[0], read_series(tmp_path / "two" / "run" / SERIES)[0]
    assert np.array_equal(a["step"], b["step"])
    for column in ("strain_yy", "stress_xx_walls", "stress_yy_contacts", "kinetic_translation"):
        assert np.abs(a[column] - b[column]).max() <= 1e-8 * np.abs(a[column]).max()


def test_a_run_that_cannot_reach_its_strain_stops_with_a_clear_error(scene, packing, tmp_path, monkeypatch):
    runs_biaxial = sys.modules["granacoustics.runs.biaxial"]  # the module: runs.biaxial is the function
    real = runs_biaxial.strain_increment
    # a packing that does not deform as driven: no strain at all
    monkeypatch.setattr(runs_biaxial, "strain_increment", lambda reference, x: 0.0 * real(reference, x))
    fast = load_scene(overrides={**SCENE, "biaxial": {"strain_rate": 1e-2, "max_strain": 2e-5}})
    with pytest.raises(ParameterError, match="the packing does not deform as driven"):
        biaxial(fast, packing[0], tmp_path / "stuck", quiet=True)
    # one gone unstable
    monkeypatch.setattr(runs_biaxial, "strain_increment", lambda reference, x: np.full(2, np.nan))
    with pytest.raises(ParameterError, match="went unstable at step"):
        biaxial(fast, packing[0], tmp_path / "unstable", quiet=True)


def test_a_second_writer_of_a_run_is_refused_by_name(scene, packing, compression, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(compression, run)
    with writer_lock(run, "a test"):
        with pytest.raises(ParameterError, match="a test .pid [0-9]+. is writing this run"):
            biaxial(scene, packing[0], run, resume=True, quiet=True)
    biaxial(scene, packing[0], run, resume=True, quiet=True)  # free again: the finished run resumes
