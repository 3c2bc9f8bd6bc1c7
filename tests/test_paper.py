"""The paper pipeline end to end on a tiny plan: every stage, every figure and table, resuming."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.paper import pipeline
from granacoustics.paper.figures import FIGURES, PAPER_SUMMARY, speeds
from granacoustics.paper.pipeline import EXPERIMENTS, STAGES, Plan, load_plan, run_paper

TINY = dict(
    grains=64,
    strain=3e-5,
    amplitudes=(1e-6,),
    table_amplitude=1e-6,
    gammas=(0.5,),
    stop_times=(2.0,),
    radiate=1.0,
    load_strains=(1.5e-5,),
    duration=2.0,
    sliding_amplitudes=(1e-5,),
    sliding_duration=1.0,
    wavelet_width=0.05,
    stiffness=8000.0,
    workers=1,
)
FAST = {"biaxial": {"strain_rate": 1e-3}}  # 50 x the paper's: three checkpoints in seconds


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    return out, run_paper(out, Plan(**TINY), overrides=FAST, quiet=True)


def test_every_figure_and_table_is_written(paper):
    out, summary = paper
    assert sorted(p.stem for p in (out / "figures").glob("*.png")) == sorted(FIGURES)
    for name in ("table2", "table5"):
        assert (out / "tables" / f"{name}.csv").read_text().count("\n") == 5
        assert (out / "tables" / f"{name}.md").read_text().startswith("| ")
    assert set(summary["table2"]) == {"compression", "extension"}
    assert set(summary["table5"]) == set(EXPERIMENTS)
    assert json.loads((out / "summary.json").read_text()) == summary
    timings = json.loads((out / "timings.json").read_text())
    assert list(timings) == list(STAGES) and all(seconds > 0.0 for seconds in timings.values())


def test_the_pulse_crosses_the_undeformed_packing_slower_than_an_ordered_lattice(paper):
    out, _ = paper
    for speed, error in speeds(out)["compression"]["undeformed"].values():
        # a disordered packing is softer than the triangular lattice:
        # c_L = d sqrt((9 Kn + 3 Kt)/(8 m)) = 1.17 v_a at Kt = Kn/2, and a pulse does get across
        assert 0.3 < speed < 1.17 and error < 0.2 * speed


def test_a_stiffer_packing_carries_the_pulse_at_nearly_the_same_speed_in_v_a(paper):
    # Fig. 13: in units of v_a (proportional to sqrt(Kn)) the speeds of Kn = 2000 and 4x that nearly agree
    out, _ = paper
    measured = speeds(out)
    for p_a, (soft, soft_error) in measured["compression"]["static"].items():
        stiff, stiff_error = measured["stiff"]["static"][p_a]
        assert abs(stiff - soft) < 2 * np.hypot(soft_error, stiff_error) and stiff_error < 0.3 * stiff


def test_table_5_of_one_packing_is_zero_before_deformation(paper):
    # compression and extension start from the same packing: the same undeformed speed
    _, summary = paper
    assert summary["table5"]["undeformed"] == [0.0, 0.0]


def test_a_finished_pipeline_resumes_without_running_again(paper):
    out, summary = paper
    recordings = sorted((out / "sweeps").rglob("*.h5"))
    stamps = [p.stat().st_mtime_ns for p in recordings]
    catalogs = [(out / mode / "catalog.json").read_text() for mode in ("compression", "extension")]
    again = run_paper(out, Plan(**TINY), overrides=FAST, quiet=True)
    assert again == summary
    assert [p.stat().st_mtime_ns for p in recordings] == stamps
    assert [(out / mode / "catalog.json").read_text() for mode in ("compression", "extension")] == catalogs


def test_a_pipeline_stopped_while_drawing_is_not_finished_and_its_rerun_times_every_stage(paper, tmp_path, monkeypatch):
    out, summary = paper
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / PAPER_SUMMARY).unlink()
    timings = json.loads((copy / "timings.json").read_text())
    (copy / "timings.json").write_text(json.dumps({k: v for k, v in timings.items() if k not in ("measure", "draw")}))

    def broken(_out):
        raise OSError("disk full")

    monkeypatch.setattr(pipeline, "write_figures", broken)
    with pytest.raises(OSError, match="disk full"):
        run_paper(copy, Plan(**TINY), overrides=FAST, quiet=True)
    assert not (copy / PAPER_SUMMARY).exists()  # a study would not take it as finished
    monkeypatch.undo()
    assert run_paper(copy, Plan(**TINY), overrides=FAST, quiet=True) == summary
    assert json.loads((copy / PAPER_SUMMARY).read_text()) == json.loads((out / PAPER_SUMMARY).read_text())
    assert set(json.loads((copy / "timings.json").read_text())) == set(STAGES)


def test_another_plan_in_the_same_directory_is_refused(paper):
    out, summary = paper
    with pytest.raises(ParameterError, match="made with another plan"):
        run_paper(out, Plan(**{**TINY, "amplitudes": (1e-6, 1e-5)}), overrides=FAST, quiet=True)
    # more workers is the same plan
    assert run_paper(out, Plan(**{**TINY, "workers": 2}), overrides=FAST, quiet=True)["table2"] == summary["table2"]


def test_plans_are_checked_before_anything_runs(tmp_path):
    with pytest.raises(ParameterError, match="table_amplitude = 1e-09: must be one of amplitudes"):
        Plan(amplitudes=(1e-6,))
    with pytest.raises(ParameterError, match=r"gammas = 2.0: must be in \(0, 1\]"):
        Plan(gammas=(2.0,))
    (tmp_path / "plan.toml").write_text("grains = 64\nstrains = [0.01]\n")
    with pytest.raises(ParameterError, match="plan key 'strains': unknown"):
        load_plan(tmp_path / "plan.toml")
    # a lone value where a list belongs, and Fig. 6's walk, drawn after every run, checked first
    for line, message in (
        ("gammas = 0.001", r"^gammas = 0.001: must be a list$"),
        ("amplitudes = ['x']", r"^amplitudes = 'x': must be a number$"),
        ("fence_walk = 3", r"^fence_walk = 3: must be a table"),
        ("fence_walk = {walker = 3}", r"^fence_walk.walker: unknown; the options are drift, fence, pulse,"),
        ("fence_walk = {walkers = 0}", r"^fence_walk.walkers = 0: must be an integer in \[1, 1000000\]$"),
        ("fence_walk = {steps = 1e12}", r"^fence_walk.steps = 1000000000000.0: must be an integer in \[1, 10000\]$"),
        ("fence_walk = {pulse = 5}", r"^fence_walk.pulse = 5: must be a list$"),
    ):
        (tmp_path / "plan.toml").write_text(line + "\n")
        with pytest.raises(ParameterError, match=message):
            load_plan(tmp_path / "plan.toml")
    assert load_plan(fence_walk={"walkers": 10, "pulse": [5, 8]}).fence_walk["walkers"] == 10


def test_the_paper_command_resumes_a_directory(paper, tmp_path):
    out, summary = paper
    plan = tmp_path / "plan.toml"
    plan.write_text("\n".join(f"{k} = {list(v) if isinstance(v, tuple) else v!r}" for k, v in TINY.items()) + "\n")
    scene = tmp_path / "scene.toml"
    scene.write_text((out / "packing" / "scene.toml").read_text())
    result = subprocess.run(
        [sys.executable, "-m", "granacoustics.cli", "paper", "--plan", plan, "--scene", scene, "--out", out, "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    printed = json.loads(result.stdout)
    assert np.allclose(printed["table2"]["compression"]["total"], summary["table2"]["compression"]["total"])


def test_the_analysis_scripts_draw_from_the_directory(paper, tmp_path):
    out, summary = paper
    analysis = Path(__file__).parent.parent / "analysis"
    figure = subprocess.run(
        [sys.executable, analysis / "fig09_strip_speed.py", "--dir", out, "--out", tmp_path / "fig9.png"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert figure.returncode == 0, figure.stderr
    assert (tmp_path / "fig9.png").stat().st_size > 10_000
    table = subprocess.run(
        [sys.executable, analysis / "tables.py", "--dir", out], capture_output=True, text=True, timeout=300
    )
    assert table.returncode == 0, table.stderr
    total = summary["table2"]["compression"]["total"]
    assert f"| compression | total | {total[0]:+.3f} | {total[1]:+.3f} |" in table.stdout


def test_the_report_sets_our_tables_beside_the_papers(paper, tmp_path):
    out, summary = paper
    result = subprocess.run(
        [sys.executable, Path(__file__).parent.parent / "analysis" / "report.py", "--dir", out, "--out", tmp_path],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    text = (tmp_path / "numbers.md").read_text()
    total = summary["table2"]["compression"]["total"][0]
    assert f"| total | {total:+.3f} (-0.527) |" in text  # ours, then the paper's
    assert len(list((tmp_path / "figures").glob("*.png"))) == len(FIGURES)


def test_figures_refuse_incomplete_or_missing_recordings(tmp_path):
    from granacoustics.paper import figures
    from granacoustics.storage.recording import Recording

    killed = Recording(tmp_path / "killed.h5", np.zeros((3, 2)), np.ones(3))
    killed.file.close()  # as if its replay was killed
    with pytest.raises(ParameterError, match="incomplete .*granacoustics paper --out DIR"):
        figures._recording(tmp_path / "killed.h5")
    with pytest.raises(ParameterError, match="no recordings; make them with granacoustics paper"):
        figures.sweep_files(tmp_path, "compression", "static")
    script = Path(__file__).parent.parent / "analysis" / "fig08_pulse_arrival.py"
    done = subprocess.run(
        [sys.executable, str(script), "--dir", str(tmp_path), "--out", str(tmp_path / "f.png")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines()[-1].startswith("fig08_pulse_arrival.py: error: ")
