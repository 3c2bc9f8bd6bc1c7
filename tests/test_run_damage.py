"""A run directory against damage and moves: an unreadable or missing catalog stops a
resume and is rebuilt from the checkpoints as the run wrote it; a changed checkpoint is
named with the last intact one, and a resume from that one gives the run uninterrupted;
a moved run works from anywhere; a packing a run was made from is never replaced."""

import json
import shutil
import sys

import pytest

from granacoustics.engine.decks import deck_path
from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.paper.pipeline import Plan, _keep_choices
from granacoustics.runs.biaxial import SERIES, VARIABLES, biaxial
from granacoustics.runs.prepare import PACKING, SUMMARY, prepare
from granacoustics.runs.probes import Signal
from granacoustics.runs.repair import check_catalog, rebuild_catalog
from granacoustics.runs.replay import replay
from granacoustics.runs.states import make_state
from granacoustics.storage.catalog import CATALOG, Catalog, write_atomically
from granacoustics.storage.series import read_attributes

from conftest import run_lmp

SCENE = {"grains": {"n_grains": 100}, "biaxial": {"strain_rate": 1e-4, "max_strain": 3e-5}}


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A packing and a compression run of it to 3e-5 (3 checkpoints), side by side."""
    place = tmp_path_factory.mktemp("made")
    scene = load_scene(overrides=SCENE)
    prepare(scene, place / "packing", quiet=True)
    biaxial(scene, place / "packing", place / "run", quiet=True)
    return place


@pytest.fixture
def place(made, tmp_path):
    """A copy of the packing and the run, for a test to damage."""
    shutil.copytree(made, tmp_path / "copy")
    return tmp_path / "copy"


def resume(place, **options):
    scene = load_scene(overrides=SCENE)
    return biaxial(scene, place / "packing", place / "run", quiet=True, **options)


def flip_a_byte(path, offset=20000):
    data = bytearray(path.read_bytes())
    data[offset] ^= 0xFF
    path.write_bytes(bytes(data))


def test_an_unreadable_catalog_stops_a_resume_and_is_rebuilt_as_the_run_wrote_it(place):
    written = Catalog(place / "run").entries
    (place / "run" / CATALOG).write_text('{"checkpoints": [{"name": "ckpt_00001",')
    with pytest.raises(ParameterError, match=r"not a readable catalog .*granacoustics catalog --run .* --rebuild"):
        resume(place, resume=True)
    entries, problem = rebuild_catalog(place / "run")
    # read back from the checkpoints and the series: what the run measured while it ran,
    # but for the CPU time its steps took, which neither holds
    untimed = [{key: value for key, value in entry.items() if key != "timing"} for entry in written]
    assert problem is None and entries == untimed == Catalog(place / "run").entries
    assert all("timing" in entry for entry in written)
    assert (place / "run" / "catalog.json.old").read_text().startswith('{"checkpoints": [{"name"')
    assert all(intact for _, intact in check_catalog(place / "run"))


def test_a_missing_catalog_stops_a_resume_and_a_new_run_in_the_directory(place):
    (place / "run" / CATALOG).unlink()
    with pytest.raises(ParameterError, match="catalog.json: missing, and the run has checkpoints; rebuild"):
        resume(place, resume=True)
    with pytest.raises(ParameterError, match="holds a run; --resume"):
        resume(place)
    assert len(rebuild_catalog(place / "run")[0]) == 3


def test_a_changed_checkpoint_is_named_with_the_last_intact_one_which_resumes_the_run_as_it_was(place):
    uninterrupted = Catalog(place / "run").entries
    changed = place / "run" / "checkpoints" / "ckpt_00003.restart"
    flip_a_byte(changed)
    kept = changed.read_bytes()
    assert [intact for _, intact in check_catalog(place / "run")] == [True, True, False]
    with pytest.raises(ParameterError, match=r"ckpt_00003 .* changed .* ckpt_00002 .*--resume-from ckpt_00002"):
        resume(place, resume=True)
    resumed = resume(place, resume_from="ckpt_00002").entries
    # the run without the damage: the same steps; strains and walls up to the rounding a
    # resume's new neighbour lists add (its forces are summed in another order)
    assert [e["step"] for e in resumed] == [e["step"] for e in uninterrupted]
    for again, before in zip(resumed, uninterrupted):
        assert again["strain_yy"] == pytest.approx(before["strain_yy"], rel=1e-9)
        assert again["walls"] == pytest.approx(before["walls"], rel=1e-12)
    assert (place / "run" / "checkpoints" / "superseded" / "1" / "ckpt_00003.restart").read_bytes() == kept


def test_a_rebuild_stops_at_a_checkpoint_lammps_cannot_read_and_sets_it_and_the_later_ones_aside(place):
    (place / "run" / CATALOG).unlink()
    truncated = place / "run" / "checkpoints" / "ckpt_00002.restart"
    truncated.write_bytes(truncated.read_bytes()[:15000])
    entries, problem = rebuild_catalog(place / "run")
    assert [e["name"] for e in entries] == ["ckpt_00001"]
    assert problem.startswith("ckpt_00002.restart: LAMMPS cannot read it") and "1 later file(s) left out" in problem
    aside = sorted(p.name for p in (place / "run" / "checkpoints" / "superseded" / "1").iterdir())
    assert aside == ["ckpt_00002.restart", "ckpt_00003.restart"]
    assert len(resume(place, resume=True).entries) == 3


def test_a_moved_run_replays_and_makes_states_from_anywhere(place, tmp_path, monkeypatch):
    moved = tmp_path / "elsewhere" / "deeper"
    shutil.move(place, moved)
    monkeypatch.chdir(tmp_path)
    run = moved / "run"
    assert "/copy" not in (run / VARIABLES).read_text() and str(tmp_path) not in (run / VARIABLES).read_text()
    assert read_attributes(run / SERIES)["packing"] == "../packing/packing.restart"
    from_packing = replay(run, Signal("delta", 1e-6), duration=0.05, checkpoint="packing", out=tmp_path / "a.h5")
    assert from_packing.exists()
    state = make_state(run, "slower", checkpoint="ckpt_00002", gamma=0.5, add_strain=1e-6)
    assert state["source"] == "ckpt_00002"
    # LAMMPS alone, from another directory, as the deck's header says
    deck = {"run": run, "deckdir": deck_path("in.biaxial").parent, "out": tmp_path / "deck"}
    run_lmp(deck_path("in.biaxial"), cwd=tmp_path, variables=deck)
    assert len(list((tmp_path / "deck").glob("ckpt_*.restart"))) == 3


def test_prepare_never_replaces_a_packing_and_a_run_refuses_another(place):
    scene = load_scene(overrides=SCENE)
    with pytest.raises(ParameterError, match="holds a packing already"):
        prepare(scene, place / "packing", quiet=True)
    # a packing replaced behind the run's back (its summary too): the run knows its own
    other = load_scene(overrides={**SCENE, "grains": {"n_grains": 100, "seed": 2}})
    prepare(other, place / "other", quiet=True)
    for name in (PACKING, SUMMARY):
        shutil.copy(place / "other" / name, place / "packing" / name)
    with pytest.raises(ParameterError, match="not the packing .* was made from"):
        resume(place, resume=True)
    with pytest.raises(ParameterError, match="packing .* is missing or changed since the run was made from it"):
        replay(place / "run", Signal("delta", 1e-6), duration=0.05, checkpoint="packing")
    assert (
        json.loads((place / "packing" / SUMMARY).read_text())["sha256"]
        != read_attributes(place / "run" / SERIES)["packing_sha256"]
    )


def test_a_prepare_stopped_before_its_summary_starts_again(tmp_path, monkeypatch):
    # the summary marks a packing done (the pipeline resumes past it): every other file is
    # in place before it, and a prepare stopped before writing it is made again in full
    prepare_module, catalog = sys.modules["granacoustics.runs.prepare"], sys.modules["granacoustics.storage.catalog"]
    written, write = [], catalog.write_atomically

    def stop_at_summary(path, *args, **kwargs):
        if path.name == SUMMARY:
            raise KeyboardInterrupt  # as a kill would, between two files
        written.append(path.name)
        return write(path, *args, **kwargs)

    scene = load_scene(overrides=SCENE)
    for module in (prepare_module, catalog):  # prepare's own writes, and those through write_json_atomically
        monkeypatch.setattr(module, "write_atomically", stop_at_summary)
    with pytest.raises(KeyboardInterrupt):
        prepare(scene, tmp_path / "packing", quiet=True)
    assert sorted(written) == sorted([PACKING, "scene.toml"]) and not (tmp_path / "packing" / SUMMARY).exists()
    monkeypatch.undo()
    result = prepare(scene, tmp_path / "packing", quiet=True)
    assert (tmp_path / "packing" / "scene.toml").is_file()
    assert json.loads((tmp_path / "packing" / SUMMARY).read_text())["sha256"] == result["sha256"]


def test_the_pipeline_refuses_another_scene_in_a_used_directory(tmp_path):
    plan = Plan(grains=64)
    _keep_choices(tmp_path, plan, load_scene(overrides={"grains": {"n_grains": 64}}))
    _keep_choices(tmp_path, plan, load_scene(overrides={"grains": {"n_grains": 64}}))  # the same: resumed
    with pytest.raises(ParameterError, match=r"another scene: contact.mu = 0.5 \(the directory's: 0.2\)"):
        _keep_choices(tmp_path, plan, load_scene(overrides={"grains": {"n_grains": 64}, "contact": {"mu": 0.5}}))


def test_two_writers_of_one_file_each_write_their_own_and_a_failed_write_leaves_the_old(tmp_path):
    path = tmp_path / "ensemble.json"
    path.write_text("old")

    def write_while_another_writes(tmp):
        tmp.write_text("first, half")
        write_atomically(path, lambda other: other.write_text("second"))  # another process, meanwhile
        assert tmp.read_text() == "first, half"  # its file was not this one
        tmp.write_text("first")

    write_atomically(path, write_while_another_writes)
    assert path.read_text() == "first" and sorted(p.name for p in tmp_path.iterdir()) == ["ensemble.json"]

    def fails(tmp):
        tmp.write_text("part")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_atomically(path, fails)
    assert path.read_text() == "first" and sorted(p.name for p in tmp_path.iterdir()) == ["ensemble.json"]
