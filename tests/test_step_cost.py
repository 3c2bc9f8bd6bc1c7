"""benchmarks/step_cost.py: one clear line for every bad option, before any run; a window runs."""

import subprocess
import sys
from pathlib import Path

import pytest

from granacoustics.runs.biaxial import VARIABLES, read_variables

SCRIPT = Path(__file__).parent.parent / "benchmarks" / "step_cost.py"


def step_cost(*arguments):
    command = [sys.executable, str(SCRIPT), *map(str, arguments)]
    return subprocess.run(command, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def packing(compression_run):
    """The packing directory the shared compression was made from."""
    return Path(read_variables(compression_run / VARIABLES)["packing"]).parent


@pytest.mark.parametrize(
    "options, message",
    [
        (("--skins", "0"), "--skins must be finite and > 0, got 0"),
        (("--skins", "0.1,-1"), "--skins must be finite and > 0, got 0.1,-1"),
        (("--skins", "inf"), "--skins must be finite and > 0, got inf"),
        (("--skins", "nan"), "--skins must be finite and > 0, got nan"),
        (("--skins", "thin"), "--skins must be numbers separated by commas, got 'thin'"),
        (("--steps", "0"), "--steps and --repeats must be >= 1"),
        (("--repeats", "0"), "--steps and --repeats must be >= 1"),
        (("--strain-rate", "0"), "--strain-rate: biaxial.strain_rate = 0.0: must be in (0, 0.01]"),
        (("--strain-rate", "nan"), "--strain-rate: biaxial.strain_rate = nan: must be in (0, 0.01]"),
        (("--activation", "0"), "--activation must be a time > 0 in t_a, got 0.0"),
        (("--activation", "inf"), "--activation must be a time > 0 in t_a, got inf"),
        (("--sizes", "0,1"), "--sizes must be fractions in (0, 1], got 0,1"),
        (("--sizes", "1.5"), "--sizes must be fractions in (0, 1], got 1.5"),
        (("--sizes", "half"), "--sizes must be fractions separated by commas, got 'half'"),
        (
            ("--sizes", "0.1,1"),
            "--sizes must leave at least 16 of the packing's 100 grains (fractions >= 0.16), got 0.1,1",
        ),
    ],
)
def test_a_bad_option_is_one_line_naming_it(packing, options, message):
    run = step_cost("--packing", packing, *options)
    assert run.returncode != 0
    assert run.stderr.strip() == message


def test_a_missing_packing_is_one_line(tmp_path):
    run = step_cost("--packing", tmp_path / "none")
    assert run.returncode != 0
    assert run.stderr.strip() == f"--packing {tmp_path / 'none'}: no packing.restart (granacoustics prepare makes one)"


@pytest.mark.parametrize(
    "variant",
    [("--skins", "0.05,1"), ("--rolling",), ("--count",), ("--activation", "10"), ("--sizes", "0.25,1")],
    ids=["skins", "rolling", "count", "activation", "sizes"],
)
def test_a_window_runs_and_reports_each_variant(packing, variant):
    run = step_cost("--packing", packing, "--steps", 1, "--repeats", 1, *variant)
    assert run.returncode == 0, run.stderr[-2000:]
    lines = run.stdout.splitlines()
    assert lines[0].startswith("100 grains, 1 steps")
    if variant[0] == "--rolling":
        assert lines[1].startswith("  without rolling: ") and lines[2].startswith("  with rolling: ")
        assert lines[3].startswith("  with / without rolling: ")
    elif variant[0] == "--activation":
        assert lines[1].startswith("  the paper's slip rule: ") and lines[2].startswith(
            "  slip activation, tau = 10 t_a: "
        )
        assert lines[3].startswith("  slip activation / the paper's rule: ")
    elif variant[0] == "--sizes":
        # the corner holds about a quarter of the grains, the whole packing all of them
        corner, whole = (int(line.split()[0]) for line in lines[1:3])
        assert 15 <= corner <= 35 and whole == 100
        assert "(fraction 0.25): " in lines[1] and "(fraction 1): " in lines[2] and "per contact-step" in lines[2]
    elif variant[0] == "--count":
        assert lines[1].startswith("  with the M_s count: ") and lines[2].startswith("  without: ")
        assert lines[3].startswith("  with / without the M_s count: ")
    else:
        assert lines[1].startswith("  skin 0.05 d: ") and lines[2].startswith("  skin 1 d: ")
