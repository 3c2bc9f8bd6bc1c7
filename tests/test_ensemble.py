"""The paper over several packings: seeds, the statistics over packings, resuming and
sharing a directory between processes."""

import json
import logging
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.model.scene import SCENE_FILE, load_scene, save_scene
from granacoustics.paper.ensemble import (
    BIAXIAL,
    ENSEMBLE,
    FABRIC,
    RESULTS,
    aggregate,
    claimed,
    copy_results,
    fabric_of,
    finished_seeds,
    independent_difference,
    mean_and_error,
    measured_counts,
    noisy_fits,
    paired_difference,
    parse_seeds,
    run_ensemble,
    seed_directory,
    seed_status,
    sign_gaps,
    tables_of,
    typical_errors,
    verdicts,
    without_noisy_fits,
)
from granacoustics.paper.figures import PAPER_SUMMARY
from granacoustics.paper.pipeline import MODES, TIMINGS, Plan
from granacoustics.runs.states import quiet_checkpoint
from granacoustics.storage.catalog import Catalog
from test_paper import FAST, TINY

PLAN = Plan(**{**TINY, "stiffness": 0.0})  # the second stiffness is not part of the tables
# 64 grains: seeds whose timestep is below the replays' record interval, 0.005 t_a (not 2 or 3)
SEEDS = (1, 4)


@pytest.fixture(scope="module")
def ensemble(tmp_path_factory):
    out = tmp_path_factory.mktemp("ensemble")
    return out, run_ensemble(out, PLAN, SEEDS, overrides=FAST, quiet=True)


@pytest.mark.parametrize(
    "text, seeds", [("1-4", (1, 2, 3, 4)), ("2-3,9", (2, 3, 9)), ("5", (5,)), ("3,1,3", (3, 1)), (" 0 - 1 ", (0, 1))]
)
def test_seeds_are_read_from_ranges_and_lists(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["", "a", "4-1", "1-", "-2", "1;2"])
def test_bad_seeds_are_refused_naming_them(text):
    with pytest.raises(ParameterError, match="seeds"):
        parse_seeds(text)


def test_the_standard_error_is_the_spread_over_the_root_of_the_count():
    mean, error = mean_and_error([[1.0, 10.0], [2.0, 10.0], [3.0, 10.0]])
    assert np.allclose(mean, [2.0, 10.0]) and np.allclose(error, [1.0 / np.sqrt(3.0), 0.0])
    assert np.isnan(mean_and_error([[4.0]])[1]).all()  # one packing: no spread to estimate


def test_a_packing_without_a_value_is_left_out_of_that_entry_alone():
    nan = np.nan
    values = [[1.0, nan, nan], [3.0, 2.0, nan], [5.0, nan, nan], [7.0, 4.0, nan]]
    mean, error = mean_and_error(values)
    # column by column, as over the packings that have a value there
    assert mean[0] == pytest.approx(4.0) and error[0] == pytest.approx(np.std([1, 3, 5, 7], ddof=1) / 2.0)
    assert mean[1] == pytest.approx(3.0) and error[1] == pytest.approx(np.std([2, 4], ddof=1) / np.sqrt(2.0))
    assert np.isnan(mean[2]) and np.isnan(error[2])  # no packing has one
    assert list(measured_counts(values)) == [4, 2, 0]
    assert np.isnan(mean_and_error([[1.0, 2.0], [3.0, nan]])[1][1])  # one packing has it: no spread


def test_a_fit_that_times_no_front_leaves_the_numbers_made_of_it():
    sweep = {f"{sign}1.000e-{k:02d}": [0.9, 0.002] for sign in "+-" for k in (9, 10)}
    measured = {
        mode: {state: dict(sweep) for state in ("undeformed", "non_sliding", "static", "deforming")}
        for mode in ("compression", "extension")
    }
    measured["extension"]["static"]["+1.000e-09"] = [1.7, 0.28]  # the event
    fits = noisy_fits(measured)
    kept = without_noisy_fits(measured, fits)
    assert measured["extension"]["static"]["+1.000e-09"] == [1.7, 0.28]  # the packing's own stays
    table2, table5 = tables_of(kept, 1e-9)
    whole2, whole5 = tables_of(measured, 1e-9)
    # the static speed at p_a > 0 enters the sliding row and the strain rate's share there
    for row in ("sliding_contacts", "strain_rate"):
        assert table2["extension"][row][0] == whole2["extension"][row][0] == 0.0 and np.isnan(
            table2["extension"][row][1]
        )
    assert whole2["extension"]["sliding_contacts"][1] == pytest.approx(0.8 / 0.9)
    assert table2["extension"]["loss_of_contacts"] == [0.0, 0.0] and table2["compression"] == whole2["compression"]
    assert np.isnan(table5["static"][1]) and table5["deforming"] == whole5["deforming"]
    gap, resolution = sign_gaps(kept, [1e-9, 1e-10], "extension")
    assert np.isnan(gap[0]) and np.isnan(resolution[0]) and gap[1] == 0.0


def test_a_timestep_above_the_record_interval_is_refused_before_any_run(tmp_path):
    with pytest.raises(ParameterError, match="grains = 64: the timestep is 0.005094 t_a"):
        run_ensemble(tmp_path, PLAN, (2,), overrides=FAST, quiet=True)
    assert not (seed_directory(tmp_path, 2) / "packing").exists()


def test_a_verdict_is_two_standard_errors():
    judged = verdicts([0.10, 0.10, 0.10, 0.0], [0.01, 0.01, np.nan, 0.0], [0.119, 0.121, 0.10, 0.002])
    assert list(judged) == ["agrees", "differs", "one packing", "no spread"]


def test_models_are_compared_packing_by_packing():
    # the same packings under two models: packing-to-packing spread cancels in the difference
    baseline = np.array([1.0, 2.0, 3.0, 4.0])
    variant = baseline[[2, 0, 3]] + np.array([0.1, 0.3, 0.2])  # seeds 3, 1, 4
    mean, error, counted = paired_difference(variant, [3, 1, 4], baseline, [1, 2, 3, 4])
    assert counted == 3 and mean == pytest.approx(0.2) and error == pytest.approx(0.1 / np.sqrt(3.0))
    with pytest.raises(ParameterError, match="no packing in common"):
        paired_difference([1.0], [7], baseline, [1, 2, 3, 4])


def test_ensembles_of_other_packings_are_compared_by_their_means():
    # two sizes: no packing is shared, the two standard errors add in quadrature
    mean, error = independent_difference([1.0, 3.0], [0.0, 0.5, 1.0])
    assert mean == pytest.approx(1.5) and error == pytest.approx(np.hypot(1.0, 0.5 / np.sqrt(3.0)))
    assert np.isnan(independent_difference([1.0], [0.0, 1.0])[1])  # one packing: no spread to judge by


def test_a_refused_packing_leaves_the_others_their_ensemble(ensemble, tmp_path):
    out, _ = ensemble
    shutil.copytree(seed_directory(out, SEEDS[0]), seed_directory(tmp_path, SEEDS[0]))
    # seed 2 of 64 grains is refused (its timestep exceeds the record interval); the other is finished
    stopped = r"seeds \[2\] stopped \(the finished packings are in .*: seed 2: grains = 64"
    with pytest.raises(ParameterError, match=stopped):
        run_ensemble(tmp_path, PLAN, (2, SEEDS[0]), overrides=FAST, quiet=True)
    assert json.loads((tmp_path / ENSEMBLE).read_text())["seeds"] == [SEEDS[0]]


def test_a_packing_that_fails_leaves_the_others_their_ensemble(ensemble, tmp_path, monkeypatch, caplog):
    import granacoustics.paper.ensemble as ensemble_module

    out, _ = ensemble
    for seed in SEEDS:
        shutil.copytree(seed_directory(out, seed), seed_directory(tmp_path, seed))
    (seed_directory(tmp_path, SEEDS[1]) / PAPER_SUMMARY).unlink()  # unfinished: its pipeline runs
    finished = ensemble_module.run_paper

    def fails_for_the_second(directory, *args):
        if directory == seed_directory(tmp_path, SEEDS[1]):
            raise ValueError("All-NaN slice encountered")
        return finished(directory, *args)

    monkeypatch.setattr(ensemble_module, "run_paper", fails_for_the_second)
    stopped = rf"seeds \[{SEEDS[1]}\] stopped \(the finished .*: seed {SEEDS[1]}: ValueError: All-NaN slice"
    with caplog.at_level(logging.ERROR), pytest.raises(RuntimeError, match=stopped):
        run_ensemble(tmp_path, PLAN, SEEDS, overrides=FAST, quiet=True)
    assert json.loads((tmp_path / ENSEMBLE).read_text())["seeds"] == [SEEDS[0]]
    assert "Traceback" in caplog.text and "All-NaN slice" in caplog.text


def test_the_sign_gap_is_in_units_of_the_undeformed_speed():
    measured = {
        "compression": {
            "undeformed": {"+1.000e-09": [0.8, 0.01], "-1.000e-09": [0.8, 0.01]},
            "static": {"+1.000e-09": [0.6, 0.01], "-1.000e-09": [0.5, 0.01]},
        }
    }
    gap, resolution = sign_gaps(measured, [1e-9])
    assert gap == pytest.approx([0.125])
    assert resolution == pytest.approx([np.sqrt(2) * 0.01 / 0.8])  # two fit errors of 0.01 v_a


def test_a_fit_ten_times_noisier_than_its_sweep_is_named_and_no_other():
    sweep = {f"{sign}1.000e-{k:02d}": [0.9, 0.002] for sign in "+-" for k in (8, 9, 10)}
    measured = {"extension": {"static": {**sweep, "+1.000e-10": [1.7, 0.28]}, "wavelet": {"+1.000e-10": [0.6, 0.05]}}}
    measured["extension"]["wavelet"]["-1.000e-10"] = [0.6, 0.04]  # a sweep noisy throughout is its own measure
    assert noisy_fits(measured) == [
        dict(mode="extension", state="static", amplitude="+1.000e-10", speed=1.7, error=0.28, typical_error=0.002)
    ]
    measured["extension"]["static"]["+1.000e-10"] = [0.9, 0.019]  # under ten times the median
    assert noisy_fits(measured) == []


def test_a_sweep_broken_at_most_amplitudes_is_named_through_the_other_packings():
    clean = {"compression": {"deforming": {f"{s}1.000e-{k:02d}": [0.41, 0.01] for s in "+-" for k in (6, 7, 8, 9)}}}
    broken = json.loads(json.dumps(clean))
    for key in ("+1.000e-06", "-1.000e-06", "+1.000e-07", "-1.000e-07", "-1.000e-08"):
        broken["compression"]["deforming"][key] = [0.95, 0.35]  # five of eight: its own median is broken too
    assert noisy_fits(broken) == []
    typical = typical_errors([clean, broken, clean])
    assert typical == {("compression", "deforming"): 0.01}
    named = noisy_fits(broken, typical)
    assert sorted(fit["amplitude"] for fit in named) == sorted(
        ["+1.000e-06", "-1.000e-06", "+1.000e-07", "-1.000e-07", "-1.000e-08"]
    )
    assert noisy_fits(clean, typical) == []


def test_each_packing_runs_its_own_pipeline_and_the_ensemble_averages_them(ensemble):
    out, result = ensemble
    assert result["seeds"] == list(SEEDS) and result["packings"] == 2
    positions = [json.loads((seed_directory(out, s) / "packing" / "packing.json").read_text()) for s in SEEDS]
    assert positions[0] != positions[1]  # two packings, not one twice
    summaries = [json.loads((seed_directory(out, s) / "summary.json").read_text()) for s in SEEDS]
    for mode, rows in result["table2"].items():
        for row, entry in rows.items():
            values = np.array([s["table2"][mode][row] for s in summaries])
            assert np.allclose(entry["mean"], values.mean(axis=0))
            assert np.allclose(entry["error"], np.abs(values[0] - values[1]) / 2.0)  # two packings
        # the three processes add up to the total, packing by packing and so in the mean
        parts = sum(np.array(rows[k]["mean"]) for k in ("loss_of_contacts", "sliding_contacts", "strain_rate"))
        assert np.allclose(parts, rows["total"]["mean"])
    assert set(result["sign_gap"]) >= {"compression static", "extension static", "compression deforming"}
    assert set(result["noisy_fits"]) == {str(s) for s in SEEDS}
    for gap in result["sign_gap"].values():
        assert len(gap["resolution"]) == len(gap["mean"]) and min(gap["resolution"]) > 0
    assert json.loads((out / ENSEMBLE).read_text())["table5"] == result["table5"]
    assert "± " in (out / "tables" / "table2_ensemble.md").read_text()
    # the pipeline's own tables of each packing, made again from its speeds
    for s, summary in zip(SEEDS, summaries):
        measured = json.loads((seed_directory(out, s) / "measurements.json").read_text())
        assert tables_of(measured, PLAN.table_amplitude) == (summary["table2"], summary["table5"])
    # the fixture's fits all time a front: the numbers without the noisy ones are the same
    assert not any(result["noisy_fits"].values())
    for key in ("table2", "table5", "sign_gap", "pulse_speeds"):
        assert result["fronts"][key] == result[key]
    assert (out / "tables" / "sign_gap_fronts_ensemble.md").read_text().startswith("without the fits")


def test_the_sliding_contacts_of_each_packing_are_counted_once(ensemble):
    out, result = ensemble
    assert set(result["sliding"]) == {f"{m} {s}" for m in ("compression", "extension") for s in ("deforming", "static")}
    for seed in SEEDS:
        path = seed_directory(out, seed) / FABRIC
        fabric, written = json.loads(path.read_text()), path.stat().st_mtime_ns
        for entry in fabric.values():
            sliding = entry["sliding_per_grain"] * PLAN.grains
            assert sliding == pytest.approx(round(sliding), abs=1e-9)  # whole contacts
            fractions = np.array(entry["near"] + entry["bins"])
            assert np.all((fractions[~np.isnan(fractions)] >= 0.0) & (fractions[~np.isnan(fractions)] <= 1.0))
        assert fabric_of(seed_directory(out, seed)) == fabric and path.stat().st_mtime_ns == written
    deforming = result["sliding"]["compression deforming"]
    assert deforming["sliding_per_grain"]["mean"] > 0.0  # a deforming packing has sliding contacts


def test_a_packing_held_by_another_process_is_left_to_it(ensemble, caplog):
    out, result = ensemble
    with claimed(seed_directory(out, 3)) as mine, caplog.at_level(logging.WARNING):
        assert mine
        again = run_ensemble(out, PLAN, (3,), overrides=FAST, quiet=True)
    assert "seed 3: another process" in caplog.text
    assert again["seeds"] == list(SEEDS) and again["table2"] == result["table2"]


def test_the_status_says_where_each_packing_is(ensemble, tmp_path):
    out, _ = ensemble
    shutil.copytree(seed_directory(out, SEEDS[0]), seed_directory(tmp_path, 1))
    stopped = seed_directory(tmp_path, 2)
    shutil.copytree(seed_directory(out, SEEDS[0]), stopped)
    (stopped / "summary.json").unlink()  # stopped after its stages, before it summed up
    shutil.copytree(stopped, seed_directory(tmp_path, 3))
    with claimed(seed_directory(tmp_path, 3)):  # held: another process runs it
        status = seed_status(tmp_path, (1, 2, 3, 4))
    assert [(seed, state) for seed, state, _ in status] == [
        (1, "finished"),
        (2, "stopped"),
        (3, "running"),
        (4, "not started"),
    ]
    assert status[1][2][:3] == ["prepare", "deform", "states"]
    # stopped while deforming: how far each biaxial run got
    deforming = seed_directory(tmp_path, 5)
    shutil.copytree(stopped, deforming)
    (deforming / "timings.json").write_text(json.dumps({"prepare": 1.0}))
    reached = {mode: abs(Catalog(deforming / mode).last["strain_yy"]) for mode in ("compression", "extension")}
    script = [sys.executable, "-m", "granacoustics.cli", "paper", "--out", tmp_path, "--status"]
    done = subprocess.run([*script, "--seeds", "1-2,5"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and done.stdout.splitlines()[0] == "seed 1: finished"
    assert done.stdout.splitlines()[1].startswith("seed 2: stopped (stages done: prepare, deform")
    assert "strain" not in done.stdout.splitlines()[1]
    assert done.stdout.splitlines()[2] == (
        f"seed 5: stopped (stages done: prepare); compression at strain {reached['compression']:.3g}; "
        f"extension at strain {reached['extension']:.3g}"
    )
    assert "--status: give the --seeds" in subprocess.run(script, capture_output=True, text=True, timeout=120).stderr


def test_finished_packings_are_not_run_again(ensemble, tmp_path):
    out, result = ensemble
    for seed in SEEDS:
        shutil.copytree(seed_directory(out, seed), seed_directory(tmp_path, seed))
    aggregate(tmp_path)  # their sliding contacts, taken once from the recordings' checkpoints
    timings = [(seed_directory(tmp_path, s) / "timings.json").read_text() for s in SEEDS]
    # a study that removed a finished packing's recordings (the checkpoints replay them bitwise)
    removed = sorted(seed_directory(tmp_path, SEEDS[0]).glob("sweeps/**/*.h5"))
    for recording in removed:
        recording.unlink()
    again = run_ensemble(tmp_path, PLAN, SEEDS, overrides=FAST, quiet=True)
    assert again["table2"] == result["table2"]
    assert removed and not any(path.exists() for path in removed)  # not replayed
    for s, before in zip(SEEDS, timings):  # no stage ran again
        assert (seed_directory(tmp_path, s) / "timings.json").read_text() == before


def test_a_packings_results_alone_count_as_finished_and_survive_the_loss_of_its_runs(ensemble, tmp_path, caplog):
    out, result = ensemble
    kept = tmp_path / "results"
    # a study keeping its results elsewhere: the finished packings are copied there as they are
    run_ensemble(out, PLAN, SEEDS, overrides=FAST, quiet=True, results=kept)
    for seed in SEEDS:
        files = sorted(p.name for p in seed_directory(kept, seed).iterdir() if not p.name.startswith("."))
        assert files == sorted(RESULTS)  # no checkpoint, state or recording (the lock aside)
        assert sum(p.stat().st_size for p in seed_directory(kept, seed).iterdir()) < 1_000_000
    # its ensemble, from the results alone, is the runs' ensemble
    assert json.loads((kept / ENSEMBLE).read_text()) == json.loads(json.dumps(result))
    # the runs are lost: a new run directory takes the kept packings as finished, runs none
    again = tmp_path / "new_runs"
    assert [state for _, state, _ in seed_status(again, SEEDS, kept)] == ["kept", "kept"]
    status = [sys.executable, "-m", "granacoustics.cli", "paper", "--out", again, "--seeds", "1", "--status"]
    done = subprocess.run([*status, "--results", kept], capture_output=True, text=True, timeout=120)
    assert done.stdout == f"seed 1: finished in {kept} (its results alone; a run takes them from there)\n", done.stderr
    assert run_ensemble(again, PLAN, SEEDS, overrides=FAST, quiet=True, results=kept)["table2"] == result["table2"]
    assert not list(again.glob("seed_*/compression")) and finished_seeds(again).keys() == set(SEEDS)
    # finished in both with other timings (another run of the same packing): nothing to say
    timings = seed_directory(kept, SEEDS[0]) / "timings.json"
    timings.write_text(json.dumps({stage: 1.0 for stage in json.loads(timings.read_text())}))
    with caplog.at_level(logging.WARNING):
        assert copy_results(out, kept, SEEDS) == [] and not caplog.text
    # with other measurements: each side keeps its own, with a warning
    summary = seed_directory(kept, SEEDS[0]) / PAPER_SUMMARY
    summary.write_text(summary.read_text() + "\n")
    before = summary.read_bytes()
    with caplog.at_level(logging.WARNING):
        assert copy_results(out, kept, SEEDS) == []
    assert summary.read_bytes() == before and f"seed {SEEDS[0]}: finished in" in caplog.text
    assert "summary.json" in caplog.text
    # a packing that another process runs in the target is not marked finished under it
    running = tmp_path / "running"
    with claimed(seed_directory(running, SEEDS[1])) as mine:
        assert mine
        call = f"copy_results({str(kept)!r}, {str(running)!r}, {list(SEEDS)!r})"
        script = f"from granacoustics.paper.ensemble import copy_results; print({call})"
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.stdout.strip() == f"[{SEEDS[0]}]" and "another process is running" in done.stderr
    assert not (seed_directory(running, SEEDS[1]) / PAPER_SUMMARY).exists()


def stopped_in_compression(finished, packing, checkpoints):
    """A copy of a finished packing as it was when its compression had made `checkpoints`
    checkpoints (its extension done, no state, sweep or measurement yet)."""
    shutil.copytree(finished, packing)
    for name in set(RESULTS) - {"plan.json", "scene.toml", "timings.json"} | {"tables", "figures", "sweeps"}:
        target = packing / name
        shutil.rmtree(target) if target.is_dir() else target.unlink(missing_ok=True)
    for mode in ("compression", "extension"):
        shutil.rmtree(packing / mode / "states")
        (packing / mode / "states.json").unlink()
    catalog = Catalog(packing / "compression")
    for entry in catalog.entries[checkpoints:]:
        (packing / "compression" / entry["file"]).unlink()
    catalog.replace(catalog.entries[:checkpoints])


def carry(*args):
    """studies/carry.py's (return code, stdout, stderr) with `args`."""
    script = Path(__file__).parent.parent / "studies" / "carry.py"
    done = subprocess.run([sys.executable, script, *args], capture_output=True, text=True, timeout=120)
    return done.returncode, done.stdout, done.stderr


def test_an_unfinished_packing_carried_to_a_new_machine_ends_as_if_never_stopped(ensemble, tmp_path):
    out, result = ensemble
    model = tmp_path / "runs" / "reproduction" / "tiny_64"
    packing = model / f"seed_{SEEDS[0]}"
    stopped_in_compression(seed_directory(out, SEEDS[0]), packing, checkpoints=2)
    shutil.copytree(seed_directory(out, SEEDS[1]), model / f"seed_{SEEDS[1]}")  # finished: not carried
    code, said, error = carry("save", tmp_path / "runs", tmp_path / "carry")
    carried = tmp_path / "carry" / "reproduction" / "tiny_64" / f"seed_{SEEDS[0]}"
    assert code == 0 and said == f"carried {carried}\n", error
    assert not (carried.parent / f"seed_{SEEDS[1]}").exists() and not list(carried.rglob("*.lock"))
    assert (carried / "compression" / "series.h5").exists() and not (carried / "sweeps").exists()
    # compression passed the load strain (1.5e-5) and goes on: the checkpoints around it;
    # extension done: its newest and the one its states start from, no other
    made = [entry["name"] + ".restart" for entry in Catalog(packing / "compression").entries]
    assert sorted(p.name for p in carried.glob("compression/checkpoints/*")) == made
    extension = Catalog(packing / "extension")
    start = quiet_checkpoint(packing / "extension", -PLAN.strain)
    starts = {Path(extension.last["file"]).name, Path(start["file"]).name}
    assert {p.name for p in carried.glob("extension/checkpoints/*")} == starts
    assert len(extension.entries) > len(starts)
    # a new machine, RUNS empty: the packing resumes from the carry and ends as the one never stopped
    new_runs = tmp_path / "new_runs"
    restored = new_runs / "reproduction" / "tiny_64" / f"seed_{SEEDS[0]}"
    assert carry("restore", tmp_path / "carry", new_runs)[:2] == (0, f"restored {restored}\n")
    newest = restored / "compression" / Catalog(packing / "compression").last["file"]
    written = newest.stat().st_mtime_ns
    run_ensemble(restored.parent, PLAN, SEEDS[:1], overrides=FAST, quiet=True)
    assert newest.stat().st_mtime_ns == written  # resumed from it, not made again
    assert len(Catalog(restored / "compression").entries) == len(
        Catalog(seed_directory(out, SEEDS[0]) / "compression").entries
    )
    assert (restored / PAPER_SUMMARY).read_text() == (seed_directory(out, SEEDS[0]) / PAPER_SUMMARY).read_text()
    # a RUNS that holds the packing keeps its own; a finished packing's carry is dropped
    assert carry("restore", tmp_path / "carry", new_runs)[:2] == (0, "")
    assert carry("save", new_runs, tmp_path / "carry")[:2] == (0, f"dropped {carried} (finished)\n")
    assert not carried.exists()


def test_a_carry_without_its_runs_is_refused_in_one_line(tmp_path):
    for verb, name in (("save", "RUNS"), ("restore", "CARRY")):
        assert carry(verb, tmp_path / "none", tmp_path) == (1, "", f"{name} = {tmp_path / 'none'}: not a directory\n")


def test_a_carry_that_cannot_be_written_is_refused_in_one_line(tmp_path):
    runs = tmp_path / "runs"
    (runs / "reproduction" / "tiny_64" / "seed_1").mkdir(parents=True)
    (runs / "reproduction" / "tiny_64" / "seed_1" / "plan.json").write_text("{}")  # unfinished
    (tmp_path / "file").write_text("")
    for verb, source, name in (("save", runs, "CARRY"), ("restore", tmp_path, "RUNS")):
        expected = f"{name} = {tmp_path / 'file' / 'sub'}: cannot be made a directory (Not a directory)\n"
        assert carry(verb, source, tmp_path / "file" / "sub") == (1, "", expected)
    # where the packing's directory cannot be made: one line, nothing carried
    carry_root = tmp_path / "carry"
    carry_root.mkdir()
    (carry_root / "reproduction").write_text("")
    code, said, error = carry("save", runs, carry_root)
    assert (code, said) == (1, "") and error.count("\n") == 1 and error.startswith(f"save {runs} {carry_root}: ")
    assert [p.name for p in carry_root.iterdir()] == ["reproduction"]


def test_kept_results_of_another_plan_or_not_whole_are_refused_and_the_other_packings_go_on(ensemble, tmp_path):
    out, result = ensemble
    kept = tmp_path / "results"
    assert copy_results(out, kept, SEEDS) == list(SEEDS)
    plan = seed_directory(kept, SEEDS[1]) / "plan.json"
    plan.write_text(json.dumps({**json.loads(plan.read_text()), "strain": 0.02}))
    partial = seed_directory(kept, 7)
    partial.mkdir()
    (partial / PAPER_SUMMARY).write_text((seed_directory(kept, SEEDS[0]) / PAPER_SUMMARY).read_text())
    runs = tmp_path / "runs"
    with pytest.raises(ParameterError) as stopped:
        run_ensemble(runs, PLAN, (SEEDS[0], SEEDS[1], 7), overrides=FAST, quiet=True, results=kept)
    message = str(stopped.value)
    assert f"seeds [{SEEDS[1]}, 7] stopped" in message and "made with another plan; use another --results" in message
    assert "seed 7: " in message and "holds no plan.json, scene.toml, timings.json, measurements.json" in message
    # neither was run (nothing but the lock in the run directory), and the whole one was taken
    assert finished_seeds(runs).keys() == {SEEDS[0]}
    assert not list(runs.glob("seed_*/compression")) and not (seed_directory(runs, 7) / PAPER_SUMMARY).exists()
    # a results directory that cannot be written is refused before anything runs
    blocked = tmp_path / "file"
    blocked.write_text("")
    with pytest.raises(ParameterError, match="results = .*file"):
        run_ensemble(tmp_path / "other_runs", PLAN, SEEDS, overrides=FAST, quiet=True, results=blocked / "kept")
    assert not (tmp_path / "other_runs").exists()


def test_results_are_refused_without_seeds_or_as_the_run_directory(tmp_path):
    script = [sys.executable, "-m", "granacoustics.cli", "paper", "--out", tmp_path]
    for extra, message in (
        (["--results", tmp_path / "kept"], "--results: give the --seeds"),
        (["--seeds", "1", "--results", tmp_path], "must be another directory than --out"),
    ):
        done = subprocess.run([*script, *extra], capture_output=True, text=True, timeout=120)
        assert done.returncode != 0 and message in done.stderr and "Traceback" not in done.stderr, done.stderr
        assert len(done.stderr.strip().splitlines()) == 1


def test_packings_of_different_plans_are_not_averaged(ensemble, tmp_path):
    out, _ = ensemble
    for seed in SEEDS:
        shutil.copytree(seed_directory(out, seed), seed_directory(tmp_path, seed))
    plan = seed_directory(tmp_path, SEEDS[1]) / "plan.json"
    plan.write_text(json.dumps({**json.loads(plan.read_text()), "strain": 0.02}))
    with pytest.raises(ParameterError, match="different plans"):
        aggregate(tmp_path)
    with pytest.raises(ParameterError, match="no packing has finished"):
        aggregate(tmp_path / "empty")


def plan_and_scene(out, tmp_path):
    """The ensemble's plan and scene as the files the paper command reads, in tmp_path."""
    plan, scene = tmp_path / "plan.toml", tmp_path / "scene.toml"
    fields = {**TINY, "stiffness": 0.0}
    plan.write_text("\n".join(f"{k} = {list(v) if isinstance(v, tuple) else v!r}" for k, v in fields.items()) + "\n")
    scene.write_text((seed_directory(out, 1) / "scene.toml").read_text())
    return plan, scene


def test_the_paper_command_takes_seeds(ensemble, tmp_path):
    out, result = ensemble
    plan, scene = plan_and_scene(out, tmp_path)
    command = [sys.executable, "-m", "granacoustics.cli", "paper", "--plan", plan, "--scene", scene, "--out", out]
    seeds = ",".join(map(str, SEEDS))
    done = subprocess.run([*command, "--seeds", seeds, "--quiet"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)
    assert printed["seeds"] == list(SEEDS) and printed["table2"] == result["table2"]
    bad = subprocess.run([*command, "--seeds", "2-1"], capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and "seeds = '2-1'" in bad.stderr and "Traceback" not in bad.stderr


def test_the_report_judges_every_entry_against_the_paper(ensemble, tmp_path):
    out, result = ensemble
    runs = tmp_path / "runs"
    for model in ("paper_64", "variant_64", "shifted_64", "larger_128", "walls_128"):
        shutil.copytree(out, runs / model)
    # a model that moves every packing's compression total at p_a < 0 halfway to the paper's -0.527
    shifted = json.loads((runs / "shifted_64" / ENSEMBLE).read_text())
    total = shifted["fronts"]["table2"]["compression"]["total"]
    total["packings"] = [[v + (-0.527 - total["mean"][0]) / 2, w] for v, w in total["packings"]]
    event = dict(mode="extension", state="static", amplitude="+1.000e-10", speed=1.7, error=0.28, typical_error=0.002)
    shifted["noisy_fits"]["1"] = [event]  # and one of its fits times no front: its entries leave that packing out
    static = shifted["fronts"]["table2"]["extension"]["sliding_contacts"]
    static["packings"][0][1], static["mean"][1], static["error"][1] = np.nan, static["packings"][1][1], np.nan
    shifted["fronts"]["sign_gap"]["extension static"]["packings"][0][0] = np.nan
    (runs / "shifted_64" / ENSEMBLE).write_text(json.dumps(shifted))
    # another size: its packings are not the baseline's, so the difference is between ensembles
    larger = json.loads((runs / "larger_128" / ENSEMBLE).read_text())
    # whose extension totals move every packing 0.1 towards the paper's -0.160 at p_a < 0 and
    # away from its -0.158 at p_a > 0
    moved = larger["fronts"]["table2"]["extension"]["total"]
    moved["packings"] = [[v - np.sign(v + 0.160) * 0.1, w + np.sign(w + 0.158) * 0.1] for v, w in moved["packings"]]
    (runs / "larger_128" / ENSEMBLE).write_text(json.dumps({**larger, "grains": 128}))
    # and at that size a model of another choice (its walls' law), which is not the baseline's size trend
    (runs / "walls_128" / ENSEMBLE).write_text(json.dumps({**larger, "grains": 128}))
    for seed in finished_seeds(runs / "walls_128").values():
        scene = load_scene(seed / SCENE_FILE)
        save_scene(replace(scene, walls=replace(scene.walls, absorbing_rule="chain_impedance")), seed / SCENE_FILE)
    # a model whose biaxial runs (two hours and one, side by side) were resumed: the stage's
    # time counts from the last resumption alone, the checkpoints' times from the start
    resumed_hours = []
    for seed in finished_seeds(runs / "variant_64").values():
        stages = json.loads((seed / TIMINGS).read_text())
        (seed / TIMINGS).write_text(json.dumps({**stages, "deform": 60.0}))
        biaxial = json.loads((seed / BIAXIAL).read_text())
        for mode, seconds in zip(MODES, (7200.0, 3600.0)):
            biaxial[mode]["timed_cpu_seconds"] = seconds
        (seed / BIAXIAL).write_text(json.dumps(biaxial))
        resumed_hours.append((sum(stages.values()) - stages["deform"] + 7200.0) / 3600)
    page = tmp_path / "ensemble.md"
    script = Path(__file__).parent.parent / "analysis" / "reproduction_report.py"
    done = subprocess.run(
        [sys.executable, script, "--runs", runs, "--out", page, "--baseline", "paper_64"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    text = page.read_text()
    total = result["table2"]["compression"]["total"]
    mean, error = total["mean"][0], total["error"][0]
    verdict = "agrees" if abs(mean + 0.527) <= 2 * error else "differs"
    assert f"| total, compression p_a<0 | -0.527 | {mean:+.3f} ± {error:.3f} ({verdict}) |" in text
    # the sensitivity's columns: the same packings under the same model (no change, none
    # flagged), a model that moved one entry, another size (the error of two independent ensembles)
    header = next(line for line in text.splitlines() if line.startswith("| entry | larger_128 (independent, 2 and 2"))
    models = [cell.strip() for cell in header.strip("|").split("|")][1:]
    assert models[1:] == [
        "shifted_64 (paired, 2 packings)",
        "variant_64 (paired, 2 packings)",
        "walls_128 (independent, 2 and 2 packings)",
    ]
    sensitivity = next(line for line in text.splitlines() if line.startswith("| total, compression p_a<0 | +0.000 ±"))
    larger, shifted, variant, _ = [cell.strip() for cell in sensitivity.strip("|").split("|")][1:]
    assert larger == f"+0.000 ± {np.hypot(error, error):.3f}" and variant == "+0.000 ± 0.000"
    assert shifted.endswith("(moves)")
    # the verdict names the model that moves a differing entry towards the paper, and how far
    assert verdict == "differs"
    # the static sign gap the paper's Table 2 implies: (loss of contacts + sliding) at p_a > 0 minus at p_a < 0
    compression, extension = (-0.236 - 0.179) - (-0.233 - 0.260), (-0.037 - 0.107) - (-0.038 - 0.090)
    assert f"implies {compression:+.3f} (compression) and {extension:+.3f} (extension)" in text
    static = result["fronts"]["sign_gap"]["compression static"]
    mean, error = static["mean"][0], static["error"][0]  # at the table's amplitude, the plan's only one
    verdict = "agrees" if abs(mean - compression) <= 2 * error else "differs"
    row = next(line for line in text.splitlines() if line.startswith("| paper_64: compression static |"))
    assert row.split("|")[2].strip() == f"{mean:+.3f} ± {error:.3f} ({verdict})"
    # the models' table counts the baseline's verdicts, entry by entry
    verdicts_section = text.split("## Verdicts")[1].split("\n## ")[0]
    judged = [line for line in verdicts_section.splitlines() if line.startswith(("| Table 2: ", "| Table 5: "))]
    agree = sum("| agrees |" in line for line in judged)
    counted = agree + sum("| differs |" in line for line in judged)
    assert len(judged) == 24 and counted >= 16
    assert next(line for line in text.splitlines() if line.startswith("| paper_64 |")).endswith(
        f"| {agree} of {counted} |"
    )
    assert next(line for line in text.splitlines() if line.startswith("| variant_64 |")).split("|")[5].strip() == (
        f"{np.median(resumed_hours):.2f}"
    )
    row = next(line for line in text.splitlines() if line.startswith("| Table 2: total, compression p_a<0 |"))
    assert "| differs | shifted_64 " in row and "(50 % of the gap)" in row and "variant_64" not in row
    # the size section: the baseline's choices at another size (not the same-size models), each
    # entry's change between the two ensembles, marked where it exceeds two standard errors
    header = next(line for line in text.splitlines() if line.startswith("| entry | paper | paper_64 (64 grains"))
    assert header.endswith("| larger_128 (128 grains, 2 packings) | larger_128 - paper_64 |")
    size_section = text.split("## Size")[1].split("\n## ")[0]
    assert "walls_128" not in size_section and "(chain impedance)" in text
    size = [line for line in size_section.splitlines() if line.startswith("| Table 2: total")]
    unchanged = [cell.strip() for cell in size[0].strip("|").split("|")]
    total_error = result["table2"]["compression"]["total"]["error"][0]
    assert unchanged[-1] == f"+0.000 ± {np.hypot(total_error, total_error):.3f}"
    towards, away = ([cell.strip() for cell in line.strip("|").split("|")] for line in size[2:4])
    assert towards[0] == "Table 2: total, extension p_a<0" and towards[-1].endswith("(towards the paper)")
    assert away[0] == "Table 2: total, extension p_a>0" and away[-1].endswith("(away from the paper)")
    for figure in ("ensemble_curves.png", "ensemble_entries.png"):
        assert (tmp_path / figure).stat().st_size > 0 and f"({figure})" in text
    sliding = next(line for line in text.splitlines() if line.startswith("| sliding_contacts, extension p_a>0 |"))
    assert "(one packing; over 1 packing)" in sliding.split("|")[5]  # shifted_64's column
    gaps = next(line for line in text.splitlines() if line.startswith("| shifted_64: extension static |"))
    assert "over 1 packing)" in gaps.split("|")[2] and "over" not in gaps.split("|")[3]
    named = [line for line in text.splitlines() if line.startswith("- ") and " v_a (the state's typical" in line]
    assert named == [
        "- shifted_64, seed 1: extension static p_a = +1.000e-10, 1.700 ± 0.280 v_a (the state's typical error 0.002)"
    ]
    # the paper's size from the largest model's pace: its packings' timed steps and seconds
    packings = [
        [e["timing"] for mode in ("compression", "extension") for e in Catalog(seed / mode).entries]
        for seed in finished_seeds(runs / "larger_128").values()
    ]
    ns = [1e9 * sum(t["cpu_seconds"] for t in timed) / (128 * sum(t["steps"] for t in timed)) for timed in packings]
    assert f"from the pace of larger_128 (128 grains, {np.median(ns):.1f} ns per grain-step)" in text


def test_the_non_sliding_variant_makes_its_packing_with_friction_2_and_keeps_the_tables_sums(ensemble, tmp_path):
    out, result = ensemble
    model = tmp_path / "model"
    shutil.copytree(out, model)
    page = tmp_path / "non_sliding.md"
    script = Path(__file__).parent.parent / "analysis" / "non_sliding_variant.py"
    command = [sys.executable, script, "--model", model, "--out", page]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    for seed in finished_seeds(model).values():
        for mode in ("compression", "extension"):
            states = {e["name"]: e for e in Catalog(seed / mode, "states.json").entries}
            slowest, static = states[f"gamma_{min(PLAN.gammas):g}_mu2"], states[f"stop_{max(PLAN.stop_times):g}_mu2"]
            assert slowest["variables"]["mu"] == static["variables"]["mu"] == 2.0
            assert static["source"] == slowest["name"] and static["variables"]["top_velocity"] == 0.0
    cells = {}
    for line in page.read_text().splitlines():
        if line.startswith(("| loss_of_contacts", "| sliding_contacts", "| Table 5 non_sliding")):
            entry, _, pipeline, prepared, _ = (c.strip() for c in line.strip("|").split("|"))
            cells[entry] = [float(cell.split()[0]) for cell in (pipeline, prepared)]
    # the pipeline's column is the ensemble's Table 2; either way the two rows add up to
    # (static - c0) / c0, which the non-sliding packing does not enter
    for mode in ("compression", "extension"):
        for s, sign in enumerate(("p_a<0", "p_a>0")):
            loss, sliding = cells[f"loss_of_contacts, {mode} {sign}"], cells[f"sliding_contacts, {mode} {sign}"]
            table = result["table2"][mode]
            assert loss[0] == pytest.approx(table["loss_of_contacts"]["mean"][s], abs=6e-4)
            assert sliding[0] == pytest.approx(table["sliding_contacts"]["mean"][s], abs=6e-4)
            assert loss[1] + sliding[1] == pytest.approx(loss[0] + sliding[0], abs=1.2e-3)
    for s, sign in enumerate(("p_a<0", "p_a>0")):
        anisotropy = result["table5"]["non_sliding"]["mean"][s]
        assert cells[f"Table 5 non_sliding {sign}"][0] == pytest.approx(anisotropy, abs=6e-4)
    # made again, it keeps what is there: the same states, the recordings untouched
    made = {p: p.stat().st_mtime_ns for p in model.glob("seed_*/sweeps/*/non_sliding_prepared/*.h5")}
    states = [Catalog(seed / "compression", "states.json").entries for seed in finished_seeds(model).values()]
    text = page.read_text()
    again = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    assert len(made) == 3 * 2 * len(states) and {p: p.stat().st_mtime_ns for p in made} == made
    assert [Catalog(seed / "compression", "states.json").entries for seed in finished_seeds(model).values()] == states
    assert page.read_text() == text


@pytest.mark.parametrize(
    "options, message",
    [
        (("--seeds", "4-1"), "--seeds: seeds"),
        (("--seeds", "7"), "0 finished packings of those asked for"),
        (("--out", "{tmp}"), "not a file that can be written"),
        (("--out", "{tmp}/page.md/below.md"), "page.md is not a directory"),
        (("--out", "{tmp}/page.md/deeper/below.md"), "Not a directory"),
    ],
)
def test_the_non_sliding_variant_refuses_bad_options_in_one_line(ensemble, tmp_path, options, message):
    (tmp_path / "page.md").write_text("a file, not a directory")
    script = Path(__file__).parent.parent / "analysis" / "non_sliding_variant.py"
    command = [sys.executable, script, "--model", ensemble[0], "--out", tmp_path / "new.md"]
    command += [o.format(tmp=tmp_path) for o in options]
    states = sorted(ensemble[0].glob("seed_*/*/states.json"))
    before = [p.read_text() for p in states]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert not (tmp_path / "new.md").exists() and [p.read_text() for p in states] == before


def test_the_packings_curves_are_averaged_on_one_strain_grid(ensemble):
    out, result = ensemble
    for mode in ("compression", "extension"):
        curves = result["curves"][mode]
        assert curves["strain"][0] == 0.0 and curves["strain"][-1] == pytest.approx(PLAN.strain)
        ratio = np.array(curves["stress_ratio"]["packings"])
        assert ratio.shape == (2, len(curves["strain"]))
        assert ratio[:, 0] == pytest.approx(0.0, abs=0.05)  # the packing starts isotropic
        assert np.nanmax(ratio) > 0.01  # and the deviator grows with strain


def test_the_slip_activation_report_compares_every_tau_with_the_papers_rule(ensemble, tmp_path):
    out, result = ensemble
    runs = tmp_path / "runs"
    shutil.copytree(out, runs / "tau_10_64")  # the same packings again: nothing departs
    shutil.copytree(out, runs / "tau_100_128")  # a sweep at another size: not this one's
    # but each packing's sliding row at p_a > 0 is 0.05 lower: the paired change says so exactly
    moved = json.loads((runs / "tau_10_64" / ENSEMBLE).read_text())
    for source in (moved, moved["fronts"]):
        for values in source["table2"]["compression"]["sliding_contacts"]["packings"]:
            values[1] -= 0.05
    # and each packing's stress ratio 1.2 of tau = 0's spreads higher at every strain: the curve
    # departs, packing by packing, where the two means' distance, which holds the packings' own
    # scatter, is below one spread
    curve = moved["curves"]["compression"]["stress_ratio"]
    shift = 1.2 * np.std(curve["packings"], axis=0, ddof=1)
    curve["packings"] = (np.asarray(curve["packings"]) + shift).tolist()
    curve["mean"] = (np.asarray(curve["mean"]) + shift).tolist()
    # and fits that time no front, which the page names: one in the compression's static state,
    # with every fit kept a gap of 2.5 resolutions, without it one packing's gap
    event = dict(mode="extension", state="static", amplitude="+1.000e-10", speed=1.7, error=0.28, typical_error=0.002)
    moved["noisy_fits"] = {"1": [event], "4": [{**event, "mode": "compression"}]}
    gap, fronts_gap = moved["sign_gap"]["compression static"], moved["fronts"]["sign_gap"]["compression static"]
    gap["mean"], gap["error"] = [2.5 * r for r in gap["resolution"]], [0.0] * len(gap["resolution"])
    fronts_gap["mean"], fronts_gap["error"] = [0.5 * r for r in gap["resolution"]], [0.0] * len(gap["resolution"])
    fronts_gap["error"][0], fronts_gap["counted"] = np.nan, [1] + [2] * (len(gap["mean"]) - 1)
    (runs / "tau_10_64" / ENSEMBLE).write_text(json.dumps(moved))
    # more taus whose static sign gaps every packing agrees on (error 0): below one packing's
    # resolution, a gap is gone; beyond two, present; with one packing, no verdict at all
    for tau, scale, packings in (("1000", 1.5, 2), ("10000", 2.5, 2), ("100000", 2.5, 1)):
        gapped = json.loads((out / ENSEMBLE).read_text())
        gap = gapped["fronts"]["sign_gap"]["compression static"]
        spread = 0.0 if packings > 1 else np.nan  # one packing has none
        gap["mean"], gap["error"] = [scale * r for r in gap["resolution"]], [spread] * len(gap["resolution"])
        gapped["packings"], gapped["seeds"] = packings, gapped["seeds"][:packings]
        shutil.copytree(out, runs / f"tau_{tau}_64")
        (runs / f"tau_{tau}_64" / ENSEMBLE).write_text(json.dumps(gapped))
    script = Path(__file__).parent.parent / "analysis" / "slip_activation_report.py"
    done = subprocess.run(
        [sys.executable, script, "--runs", runs, "--tau0", out, "--out", tmp_path / "page"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    for figure in ("stress_ratio.png", "sliding_contacts.png", "sound.png", "window.png"):
        assert (tmp_path / "page" / figure).stat().st_size > 0
    main_table = (tmp_path / "page" / "numbers.md").read_text().split("\nAt ")[0].splitlines()
    rows = [line for line in main_table if line.startswith("| 0 ")] + [
        line for line in main_table if line.startswith("| 10 ")
    ]
    assert len(rows) == 2 and rows[0].startswith("| 0 | 0 | 2 | 0.00 |  |  |") and "| kept |" in rows[0]
    assert f"| {1.2 / np.sqrt(2):.2f} | 1.20 | {shift[-1]:+.4f} ± 0.0000 |" in rows[1]
    # tau eps': tau = 10 t_a times the fixture's strain rate
    scene = load_scene(next(out.glob("seed_*/scene.toml")))
    assert rows[1].startswith(f"| 10 | {10 * scene.acoustic_time * scene.biaxial.strain_rate:.2g} |")
    assert "| +0.000 ± 0.000, -0.050 ± 0.000 (2 packings) |" in rows[1]
    assert not any(line.startswith("| 100 ") for line in main_table)
    verdicts = {
        line.split(" |")[0][2:]: line.rstrip(" |").rsplit("| ", 1)[1]
        for line in main_table
        if line.startswith("| 1000")
    }
    assert verdicts == {"1000": "gone", "10000": "present", "100000": "one packing"}
    # the answer: tau = 1000 keeps the curve (the same packings) with its gap gone; 10 and
    # 100000 have a verdict of one packing, and are named as not judged
    per_strain_time = scene.acoustic_time * scene.biaxial.strain_rate
    assert (
        f"**The window: tau = 1000 t_a (tau eps' {1000 * per_strain_time:.2g})**: the curve kept, the sign gap gone. "
        "Not judged (one packing): tau = 10, 100000 t_a." in main_table
    )
    page = (tmp_path / "page" / "numbers.md").read_text()
    # the last strain's table: tau = 0's stress ratio and M_s as its curves end
    base = json.loads((out / ENSEMBLE).read_text())["curves"]["compression"]
    ratio, sliding = base["stress_ratio"], base["sliding_contacts"]
    assert "| tau (t_a) | stress ratio | M_s | deforming | static | non-sliding |" in page
    assert (
        f"| 0 | {ratio['mean'][-1]:.3f} ± {ratio['error'][-1]:.3f} | "
        f"{sliding['mean'][-1]:.0f} ± {sliding['error'][-1]:.0f} |" in page
    )
    assert "- tau = 10, seed 1: extension static p_a = +1.000e-10, 1.700 ± 0.280 v_a" in page
    assert "- tau = 10, seed 4: compression static p_a = +1.000e-10" in page
    assert page.count("- tau = ") == 2  # the fixture's own fits are fronts
    # tau = 10's gap at the smallest p_a is one packing's without the noisy fit: no verdict;
    # with every fit kept (a table of its own) it is present
    assert rows[1].endswith("| departs | one packing |") and "; 1 packing |" in rows[1]
    every_fit = page.split("with every fit kept")[1].splitlines()
    assert [line for line in every_fit if line.startswith("| 10 ")][0].endswith("| present |")
    # the extension's page says how it was made
    extension = [sys.executable, script, "--runs", runs, "--tau0", out, "--out", tmp_path / "extension"]
    done = subprocess.run([*extension, "--mode", "extension"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    page = (tmp_path / "extension" / "numbers.md").read_text()
    assert page.startswith("# Slip activation: the extension's numbers") and " --mode extension`." in page


@pytest.mark.parametrize("script", ["reproduction_report.py", "slip_activation_report.py"])
def test_a_report_without_its_runs_is_one_line(script, tmp_path):
    path = Path(__file__).parent.parent / "analysis" / script
    command = [sys.executable, path, "--runs", tmp_path / "none", "--tau0", tmp_path, "--out", tmp_path / "out"]
    if script == "reproduction_report.py":
        command = command[:4] + command[6:]  # no --tau0
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--runs" in done.stderr and "no such directory" in done.stderr
    assert "Traceback" not in done.stderr


def test_the_slip_activation_report_before_any_tau_has_finished_is_one_line(ensemble, tmp_path):
    out, _ = ensemble
    (tmp_path / "runs" / "tau_10_64").mkdir(parents=True)  # begun, no ensemble yet
    path = Path(__file__).parent.parent / "analysis" / "slip_activation_report.py"
    command = [sys.executable, path, "--runs", tmp_path / "runs", "--tau0", out, "--out", tmp_path / "page"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "no tau_T_64/ensemble.json yet" in done.stderr and "Traceback" not in done.stderr
    assert not list((tmp_path / "page").glob("*"))


@pytest.mark.parametrize("script", ["reproduction_report.py", "slip_activation_report.py"])
@pytest.mark.parametrize("out", ["{tmp}/page.md/below", "{tmp}/page.md/deeper/below"])
def test_a_report_refuses_an_out_it_cannot_write_in_one_line(ensemble, tmp_path, script, out):
    (tmp_path / "page.md").write_text("a file, not a directory")
    (tmp_path / "runs").mkdir()
    path = Path(__file__).parent.parent / "analysis" / script
    command = [
        sys.executable,
        path,
        "--runs",
        tmp_path / "runs",
        "--tau0",
        ensemble[0],
        "--out",
        out.format(tmp=tmp_path),
    ]
    if script == "reproduction_report.py":
        command = command[:4] + command[6:]  # no --tau0
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--out" in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert "is not a directory" in done.stderr or "Not a directory" in done.stderr


@pytest.mark.parametrize("script", ["reproduction_report.py", "slip_activation_report.py"])
@pytest.mark.parametrize("damage", ['{"grains": 64, "packings"', "[1, 2]", "\udcff"])
def test_a_report_of_a_damaged_ensemble_is_one_line_naming_its_file(ensemble, tmp_path, script, damage):
    out, _ = ensemble
    damaged = tmp_path / "runs" / "tau_10_64"
    shutil.copytree(out, damaged)
    (damaged / ENSEMBLE).write_bytes(damage.encode("utf-8", "surrogateescape"))  # cut short, not a dict, not UTF-8
    path = Path(__file__).parent.parent / "analysis" / script
    command = [sys.executable, path, "--runs", tmp_path / "runs", "--tau0", out, "--out", tmp_path / "page"]
    if script == "reproduction_report.py":
        command = command[:4] + command[6:] + ["--baseline", "tau_10_64"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and f"{damaged / ENSEMBLE}: not an aggregate of packings" in done.stderr, done.stderr
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "page").exists() or not list((tmp_path / "page").glob("*"))


def test_a_slip_report_of_an_ensemble_without_the_fronts_is_one_line(ensemble, tmp_path):
    out, _ = ensemble
    earlier = json.loads((out / ENSEMBLE).read_text())
    del earlier["fronts"]
    shutil.copytree(out, tmp_path / "runs" / "tau_10_64")
    (tmp_path / "runs" / "tau_10_64" / ENSEMBLE).write_text(json.dumps(earlier))
    path = Path(__file__).parent.parent / "analysis" / "slip_activation_report.py"
    command = [sys.executable, path, "--runs", tmp_path / "runs", "--tau0", out, "--out", tmp_path / "page"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "tau = 10: ensemble.json from an earlier granacoustics" in done.stderr
    assert "Traceback" not in done.stderr and not list((tmp_path / "page").glob("*"))


def test_a_slip_report_whose_tau0_has_no_packings_is_one_line(ensemble, tmp_path):
    tau0 = tmp_path / "tau0"
    tau0.mkdir()
    shutil.copy(ensemble[0] / ENSEMBLE, tau0 / ENSEMBLE)  # the ensemble alone, its packings elsewhere
    (tmp_path / "runs").mkdir()
    path = Path(__file__).parent.parent / "analysis" / "slip_activation_report.py"
    command = [sys.executable, path, "--runs", tmp_path / "runs", "--tau0", tau0, "--out", tmp_path / "out"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "no seed_*/scene.toml" in done.stderr and "Traceback" not in done.stderr


def test_one_packing_under_mpiexec_is_refused_before_anything_runs(tmp_path):
    mpiexec = Path(sys.executable).parent / "mpiexec"
    command = [mpiexec, "-n", "2", sys.executable, "-m", "granacoustics.cli", "paper", "--grains", "64"]
    done = subprocess.run([*command, "--out", tmp_path / "out"], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and "paper under mpiexec (2 ranks)" in done.stderr and "give --seeds" in done.stderr
    assert not (tmp_path / "out").exists()


def test_an_mpi_job_runs_a_share_of_the_packings_on_each_rank(ensemble, tmp_path):
    # two ranks, one packing each, in a LAMMPS of its own rank: the ensemble of one process
    out, result = ensemble
    plan, scene = plan_and_scene(out, tmp_path)
    mpiexec = Path(sys.executable).parent / "mpiexec"
    command = [mpiexec, "-n", "2", sys.executable, "-m", "granacoustics.cli", "paper", "--plan", plan, "--scene", scene]
    seeds = ",".join(map(str, SEEDS))
    kept = tmp_path / "kept"
    done = subprocess.run(
        [*command, "--out", tmp_path / "out", "--seeds", seeds, "--results", kept, "--quiet"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)  # printed once, by rank 0
    assert printed["seeds"] == list(SEEDS) and printed["table2"] == result["table2"]
    # each rank kept its packing's results, and their ensemble is the job's
    assert json.loads((kept / ENSEMBLE).read_text())["table2"] == result["table2"]
    # a packing refused on one rank (seed 2: its timestep exceeds the record interval) is told in
    # one line by the job, and the ensemble keeps the finished packings
    done = subprocess.run(
        [*command, "--out", tmp_path / "out", "--seeds", "2,1", "--quiet"], capture_output=True, text=True, timeout=900
    )
    assert done.returncode != 0 and "seeds [2] stopped" in done.stderr and "Traceback" not in done.stderr
    assert json.loads((tmp_path / "out" / ENSEMBLE).read_text())["seeds"] == list(SEEDS)
    for seed in SEEDS:  # each packing's stages in one process, its states catalogued by its own rank
        states = json.loads((seed_directory(tmp_path / "out", seed) / "compression" / "states.json").read_text())
        assert len(states["checkpoints"]) == len(
            json.loads((seed_directory(out, seed) / "compression" / "states.json").read_text())["checkpoints"]
        )


def test_the_static_sliding_response_starts_from_the_static_packings_sliding_contacts(ensemble, tmp_path):
    out, result = ensemble
    page = tmp_path / "static_sliding.md"
    script = Path(__file__).parent.parent / "analysis" / "static_sliding_response.py"
    command = [sys.executable, script, "--model", out, "--out", page, "--duration", "1", "--times", "0.5,1"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    rows = {
        tuple(c.strip() for c in line.strip("|").split("|")[:2]): line.strip("|").split("|")[2:]
        for line in page.read_text().splitlines()
        if line.startswith(f"| {out.name}: ")
    }
    assert len(rows) == 6 and (tmp_path / "static_sliding_curves.png").stat().st_size > 0
    for mode in ("compression", "extension"):
        # before the pulse acts, every replay counts the static state's sliding contacts, which
        # fabric.json counted from the state's contact network in another way
        start = rows[(f"{out.name}: {mode}", "none")][0].split()
        counted = result["sliding"][f"{mode} static"]["sliding_per_grain"]["mean"]
        assert float(start[0]) == pytest.approx(counted, abs=5e-4)  # the page's three decimals
        for pulse in ("p_a>0 minus none", "p_a<0 minus none"):
            assert rows[(f"{out.name}: {mode}", pulse)][0].strip().startswith("+0.000")


def test_the_sliding_orientations_count_the_static_and_deforming_packings_sliding_contacts(ensemble, tmp_path):
    out, result = ensemble
    page = tmp_path / "orientations.md"
    script = Path(__file__).parent.parent / "analysis" / "sliding_orientations.py"
    done = subprocess.run(
        [sys.executable, script, "--model", out, "--out", page], capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    rows = {
        line.strip("|").split("|")[0].strip(): [c.strip() for c in line.strip("|").split("|")[1:]]
        for line in page.read_text().splitlines()
        if line.startswith(f"| {out.name}: ")
    }
    assert len(rows) == 4
    for key, cells in rows.items():
        state = key.split(": ")[1]
        assert int(cells[0]) == len(SEEDS)
        means = [float(c.split()[0]) for c in cells[1:]]
        contacts, sliding, asymmetry, per_grain = means[:4], means[4:8], means[8], means[9]
        # the density's M_s per grain is the one fabric.json counted from the same state
        assert per_grain == pytest.approx(result["sliding"][state]["sliding_per_grain"]["mean"], abs=5e-4)
        assert all(0.0 <= s <= c for s, c in zip(sliding, contacts)) and max(contacts) > 0.0
        # the asymmetry's mean is the difference of the two columns' means (the page's three decimals)
        assert asymmetry == pytest.approx(sliding[2] - sliding[1], abs=2e-3)


@pytest.mark.parametrize("script", ["static_sliding_response.py", "sliding_orientations.py"])
def test_the_analyses_of_runs_refuse_a_model_without_its_runs(ensemble, tmp_path, script):
    results = tmp_path / "results"
    for seed in finished_seeds(ensemble[0]).values():  # the packings' results alone, as studies/results keeps them
        shutil.copytree(seed, results / seed.name, ignore=shutil.ignore_patterns("compression", "extension", "sweeps"))
    script = Path(__file__).parent.parent / "analysis" / script
    command = [sys.executable, script, "--model", results, "--out", tmp_path / "page.md"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert f"--model {results}: seed 1 has no stop_" in done.stderr and not (tmp_path / "page.md").exists()


@pytest.mark.parametrize(
    "options, message",
    [
        (["--times", "0.5,x"], "--times must be numbers separated by commas, got '0.5,x'"),
        (["--times", "4"], "--times must be in [0, --duration = 3], got 4"),
        (["--amplitude", "0"], "--amplitude = 0.0: must be > 0 (both signs are sent)"),
        (["--amplitude", "1"], "signal amplitude = 1.0"),
        (["--interval", "0"], "record_interval = 0.0"),
    ],
)
def test_the_static_sliding_response_refuses_bad_options_in_one_line(ensemble, tmp_path, options, message):
    script = Path(__file__).parent.parent / "analysis" / "static_sliding_response.py"
    command = [sys.executable, script, "--model", ensemble[0], "--out", tmp_path / "page.md", *options]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "page.md").exists()
