"""studies/: the scripts' syntax, and the pruning of finished packings' recordings."""

import subprocess
from pathlib import Path

import pytest

STUDIES = Path(__file__).parent.parent / "studies"


@pytest.mark.parametrize("script", sorted(p.relative_to(STUDIES) for p in STUDIES.rglob("*.sh")), ids=str)
def test_each_script_parses(script):
    assert subprocess.run(["bash", "-n", STUDIES / script], capture_output=True, timeout=30).returncode == 0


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
    figures = packing(tmp_path / "reproduction" / "paper_1024" / "seed_1", finished=True, fabric=True)
    done = subprocess.run(
        ["bash", STUDIES / "prune.sh", model, tmp_path / "reproduction" / "paper_1024"], capture_output=True, timeout=30
    )
    assert done.returncode == 0, done.stderr
    assert not list(measured.glob("sweeps/**/*.h5"))
    assert (measured / "compression" / "checkpoints" / "ckpt_00001.restart").exists()
    assert all((measured / name).exists() for name in ("summary.json", "fabric.json", "measurements.json"))
    for kept in (without_fabric, running, figures):
        assert len(list(kept.glob("sweeps/**/*.h5"))) == 1
