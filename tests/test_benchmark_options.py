"""The benchmarks that take a packing or a run: one clear line for a missing one or a bad option, before any run."""

import subprocess
import sys
from pathlib import Path

import pytest

from granacoustics.runs.biaxial import VARIABLES, read_variables

BENCHMARKS = Path(__file__).parent.parent / "benchmarks"


def benchmark(script, *arguments):
    command = [sys.executable, str(BENCHMARKS / script), *map(str, arguments)]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def error_line(run):
    """The last line of a failed run's stderr (argparse's usage lines come before it)."""
    assert run.returncode != 0
    assert "Traceback" not in run.stderr
    return run.stderr.strip().splitlines()[-1]


@pytest.fixture(scope="module")
def packing(compression_run):
    """The packing directory the shared compression was made from."""
    return Path(read_variables(compression_run / VARIABLES)["packing"]).parent


@pytest.mark.parametrize(
    "script, option, message",
    [
        ("mpi_scaling.py", "--packing", "--packing {path}: no packing.json (granacoustics prepare makes one)"),
        ("replay_costs.py", "--run", "run = {path}: not a biaxial run directory (it has no biaxial.vars.lmp)"),
        ("timestep_limit.py", "--run", "scene = {path}/scene.toml: no such file"),
    ],
)
def test_a_missing_input_is_one_line(tmp_path, script, option, message):
    path = tmp_path / "none"
    assert error_line(benchmark(script, option, path)).endswith(message.format(path=path))
    assert not path.exists()


@pytest.mark.parametrize(
    "options, message",
    [
        (("--ranks", "1,two"), "--ranks must be counts separated by commas, got '1,two'"),
        (("--ranks", "1,0"), "--ranks: every count must be >= 1, got 1,0"),
        (("--repeats", "0"), "--steps and --repeats must be >= 1, got 20000 and 0"),
        (("--stock", "--steps", "0"), "--steps and --repeats must be >= 1, got 0 and 3"),
        (("--strain-rate", "0"), "biaxial.strain_rate = 0.0: must be in (0, 0.01]"),
        (("--strain-rate", "nan"), "biaxial.strain_rate = nan: must be in (0, 0.01]"),
        (("--max-strain", "0.6"), "biaxial.max_strain = 0.6: must be in (0, 0.5]"),
    ],
)
def test_mpi_scaling_refuses_a_bad_option(packing, options, message):
    assert error_line(benchmark("mpi_scaling.py", "--packing", packing, *options)).endswith(message)


@pytest.mark.parametrize(
    "factors, message",
    [
        ("1,x", "--factors must be numbers separated by commas, got '1,x'"),
        ("1,0", "--factors must be finite and > 0, got 1,0"),
        ("inf", "--factors must be finite and > 0, got inf"),
    ],
)
def test_timestep_limit_refuses_bad_factors(compression_run, factors, message):
    assert error_line(benchmark("timestep_limit.py", "--run", compression_run, "--factors", factors)).endswith(message)


def test_replay_costs_refuses_no_repeats(compression_run):
    assert error_line(benchmark("replay_costs.py", "--run", compression_run, "--repeats", "0")).endswith(
        "--repeats must be >= 1, got 0"
    )
