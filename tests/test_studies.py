"""studies/: the scripts' syntax, and the pruning of finished packings' recordings."""

import os
import shutil
import subprocess
from dataclasses import fields
from pathlib import Path

import pytest

from granacoustics.model.scene import load_scene

STUDIES = Path(__file__).parent.parent / "studies"


@pytest.mark.parametrize("script", sorted(p.relative_to(STUDIES) for p in STUDIES.rglob("*.sh")), ids=str)
def test_each_script_parses(script):
    assert subprocess.run(["bash", "-n", STUDIES / script], capture_output=True, timeout=30).returncode == 0


# each variant of the reproduction, in studies/reproduction/run.sh's order: the paper's scene
# but for the one choice it is named after
VARIANTS = {
    "defaults": {"contact.slip_rule": "lammps", "walls.absorbing": ("left", "bottom")},
    "paper_rolling_0.01": {"rolling.enabled": True},  # mu = 0.01 is the law's default
    "paper_rolling_0.05": {"rolling.enabled": True, "rolling.mu": 0.05},
    "paper_dt_tc23": {"contact.timestep_fraction": 0.0435},
    "paper_walls_impedance": {"walls.absorbing_rule": "chain_impedance"},
}


def flat(scene):
    return {
        f"{part.name}.{key.name}": getattr(getattr(scene, part.name), key.name)
        for part in fields(scene)
        for key in fields(getattr(scene, part.name))
    }


def test_each_variant_is_the_papers_scene_but_for_its_own_choice():
    scenes = STUDIES / "reproduction" / "scenes"
    assert sorted(p.stem for p in scenes.glob("*.toml")) == sorted(VARIANTS)
    paper = flat(load_scene(STUDIES.parent / "scenes" / "paper.toml"))
    for name, change in VARIANTS.items():
        variant = flat(load_scene(scenes / f"{name}.toml"))
        changed = {key: value for key, value in variant.items() if paper[key] != value}
        changed.pop("grains.n_grains", None)  # the study gives each model its size
        assert changed == change, name


def packing(root, *, finished, fabric):
    """A packing directory with a recording and a checkpoint; finished: its summary, fabric: its sliding contacts."""
    (root / "sweeps" / "compression" / "static").mkdir(parents=True)
    (root / "sweeps" / "compression" / "static" / "delta_+1e-09.h5").write_bytes(b"recording")
    (root / "compression" / "checkpoints").mkdir(parents=True)
    (root / "compression" / "checkpoints" / "ckpt_00001.restart").write_bytes(b"checkpoint")
    for name, present in (("summary.json", finished), ("fabric.json", fabric), ("measurements.json", finished)):
        if present:
            (root / name).write_text("{}")
    return root


def test_only_measured_packings_lose_their_recordings_and_keep_the_rest(tmp_path):
    model = tmp_path / "reproduction" / "defaults_1024"
    measured = packing(model / "seed_1", finished=True, fabric=True)
    without_fabric = packing(model / "seed_2", finished=True, fabric=False)  # its fabric reads a recording
    running = packing(model / "seed_3", finished=False, fabric=False)
    restored = model / "seed_4"  # from its kept results: measured, with no sweeps (the last, as in a study)
    restored.mkdir()
    for name in ("summary.json", "fabric.json", "measurements.json"):
        (restored / name).write_text("{}")
    figures = packing(tmp_path / "reproduction" / "paper_1024" / "seed_1", finished=True, fabric=True)
    done = subprocess.run(
        ["bash", STUDIES / "prune.sh", tmp_path / "reproduction" / "paper_1024", model], capture_output=True, timeout=30
    )
    assert done.returncode == 0, done.stderr
    assert not list(measured.glob("sweeps/**/*.h5"))
    assert (measured / "compression" / "checkpoints" / "ckpt_00001.restart").exists()
    assert all((measured / name).exists() for name in ("summary.json", "fabric.json", "measurements.json"))
    for kept in (without_fabric, running, figures):
        assert len(list(kept.glob("sweeps/**/*.h5"))) == 1


@pytest.fixture
def fake_checkout(tmp_path):
    """studies/ in a checkout (a space in its path) whose granacoustics logs its arguments,
    one line per call, each argument on a line of its own after a blank one."""
    root = tmp_path / "a checkout"
    shutil.copytree(STUDIES, root / "studies", ignore=shutil.ignore_patterns("carry"))
    (root / ".venv" / "bin").mkdir(parents=True)
    for name, log in (("granacoustics", "calls"), ("python", "python_calls")):
        fake = root / ".venv" / "bin" / name
        fake.write_text(f'#!/bin/bash\nprintf "\\n" >> "{tmp_path / log}"\nprintf "%s\\n" "$@" >> "{tmp_path / log}"\n')
        fake.chmod(0o755)
    return root, tmp_path / "calls"


def calls_of(log):
    """[(--out's last part, --grains, --seeds, --results, --scene)] of each logged call."""
    found = []
    for call in log.read_text().split("\n\n"):
        words = call.strip("\n").split("\n")
        option = {words[k]: words[k + 1] for k in range(len(words) - 1) if words[k].startswith("--")}
        found.append(
            (Path(option["--out"]).name, option["--grains"], option["--seeds"], option["--results"], option["--scene"])
        )
    return found


def test_the_queue_runs_the_studies_in_order_and_keeps_each_models_results(fake_checkout, tmp_path):
    root, log = fake_checkout
    done = subprocess.run(["bash", root / "studies" / "queue.sh", tmp_path / "runs"], capture_output=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert not (tmp_path / "python_calls").exists()  # nothing carried: nothing restored
    # with packings carried from another machine, they are restored into RUNS first
    (root / "studies" / "carry").mkdir()
    log.unlink()
    done = subprocess.run(["bash", root / "studies" / "queue.sh", tmp_path / "runs"], capture_output=True, timeout=60)
    assert done.returncode == 0, done.stderr
    restore = [str(root / "studies" / "carry.py"), "restore", str(root / "studies" / "carry"), str(tmp_path / "runs")]
    assert (tmp_path / "python_calls").read_text() == "\n" + "\n".join(restore) + "\n"
    calls = calls_of(log)
    models = ["paper_1024", *(f"{name}_1024" for name in VARIANTS)]
    taus = [f"tau_{tau}_1024" for tau in ("10", "1000", "0.1", "1", "0.01")]
    beyond = ["tau_100_1024", "tau_10000_1024"]
    assert [c[0] for c in calls] == ["paper_1024", *taus, *models, "paper_4096", "paper_2304", *beyond]
    assert calls[-4][1:3] == ("4096", "1-2") and calls[-3][1:3] == ("2304", "1-2")
    assert all(c[2] == "1-3" for c in calls[1 : len(taus) + 1])
    # each model's results beside the checkout's studies, by study and model
    kept = root / "studies" / "results"
    assert calls[0][3] == str(kept / "reproduction" / "paper_1024")
    assert calls[1][3] == str(kept / "slip_activation" / "tau_10_1024")
    # each scene whole, whatever the checkout's path
    assert calls[0][4] == str(root / "scenes" / "paper.toml")
    assert calls[-9][4] == str(root / "studies" / "reproduction" / "scenes" / "defaults.toml")
    assert calls[1][4] == str(root / "studies" / "slip_activation" / "scenes" / "tau_10.toml")


def test_one_model_is_run_by_name_and_an_unknown_one_is_refused_naming_the_choices(fake_checkout, tmp_path):
    root, log = fake_checkout
    script = root / "studies" / "reproduction" / "run.sh"
    env = {**os.environ, "RESULTS": str(tmp_path / "kept")}
    done = subprocess.run(["bash", script, tmp_path / "runs", "paper_4096"], capture_output=True, env=env, timeout=60)
    assert done.returncode == 0, done.stderr
    kept = str(tmp_path / "kept" / "reproduction" / "paper_4096")
    assert calls_of(log) == [("paper_4096", "4096", "1-2", kept, str(root / "scenes" / "paper.toml"))]
    done = subprocess.run(["bash", script, tmp_path / "runs", "paper_2048"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "WHICH = paper_2048: must be 1024, 4096, 2304, all or one of paper_1024 defaults_1024" in done.stderr
    assert len(calls_of(log)) == 1  # nothing ran


def test_the_sweep_runs_the_taus_it_is_given_and_refuses_an_unknown_one_before_any_run(fake_checkout, tmp_path):
    root, log = fake_checkout
    script = root / "studies" / "slip_activation" / "run.sh"
    env = {**os.environ, "RESULTS": str(tmp_path / "kept")}
    done = subprocess.run(
        ["bash", script, tmp_path / "runs", "1024", "1", "0.01"], capture_output=True, env=env, timeout=60
    )
    assert done.returncode == 0, done.stderr
    assert [c[0] for c in calls_of(log)] == ["tau_1_1024", "tau_0.01_1024"]
    done = subprocess.run(
        ["bash", script, tmp_path / "runs", "1024", "1", "3"], capture_output=True, text=True, env=env, timeout=60
    )
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "TAU = 3: no scenes/tau_3.toml; one of: 0.01 0.1 1 10 100 1000 10000" in done.stderr
    assert len(calls_of(log)) == 2  # nothing more ran
