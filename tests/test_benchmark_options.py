"""The benchmarks refuse a missing packing or run and a bad option in one line naming it, before any run."""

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


@pytest.mark.parametrize(
    "script, options, message",
    [
        ("wall_reflection.py", ("--grains", "0"), "--grains must be >= 1, got 0"),
        (
            "grain_memory.py",
            ("--sizes", "1000,many"),
            "--sizes must be grain counts separated by commas, got '1000,many'",
        ),
        ("grain_memory.py", ("--sizes", "1000"), "--sizes must be at least two different counts >= 4"),
        ("grain_memory.py", ("--sizes", "2,1000"), "--sizes must be at least two different counts >= 4"),
        ("biaxial_vs_bare.py", ("--steps", "0"), "--steps, --repeats and --segments must be >= 1, got 0, 3, 10"),
        ("biaxial_vs_bare.py", ("--segments", "0"), "--steps, --repeats and --segments must be >= 1, got 40000, 3, 0"),
        ("biaxial_vs_bare.py", ("--bare-fraction", "0"), "--bare-fraction must be in (0, 1], got 0.0"),
        ("biaxial_vs_bare.py", ("--bare-fraction", "nan"), "--bare-fraction must be in (0, 1], got nan"),
        ("biaxial_vs_bare.py", ("--strain", "0.6"), "--strain: biaxial.max_strain = 0.6: must be in (0, 0.5]"),
        ("biaxial_vs_bare.py", ("--grains", "0"), "--grains: grains.n_grains = 0: must be an integer >= 1"),
        ("accuracy_vs_cost.py", ("--grains", "0"), "--grains: grains.n_grains = 0: must be an integer >= 1"),
        (
            "accuracy_vs_cost.py",
            ("--rate-factor", "1e4"),
            "--rate-factor: biaxial.strain_rate = 0.2: must be in (0, 0.01]",
        ),
        ("accuracy_vs_cost.py", ("--strain", "-1"), "--strain: biaxial.max_strain = -1.0: must be in (0, 0.5]"),
        ("accuracy_vs_cost.py", ("--duration", "0"), "--duration: duration = 0.0"),
        (
            "accuracy_vs_cost.py",
            ("--families", "dt,speed"),
            "--families: speed unknown; among dt, kn, grains, rate, recording",
        ),
    ],
)
def test_a_bad_option_is_one_line_before_any_run(tmp_path, script, options, message):
    out = tmp_path / "out"
    extra = ("--out", out) if script == "accuracy_vs_cost.py" else ()
    line = error_line(benchmark(script, *extra, *options))
    assert message in line
    assert not out.exists()


def test_biaxial_vs_bare_refuses_a_missing_kept_run(tmp_path):
    line = error_line(benchmark("biaxial_vs_bare.py", "--states", tmp_path / "none"))
    assert line.endswith(f"--states: scene = {tmp_path / 'none'}/scene.toml: no such file")


@pytest.mark.parametrize(
    "options, message",
    [
        (("--checkpoint", "ckpt_09999"), "no checkpoint named 'ckpt_09999'"),
        (("--duration", "0"), "duration = 0.0"),
        (("--sliding-interval", "0.001"), "sliding_interval = 0.001"),
    ],
)
def test_replay_costs_refuses_a_bad_replay(compression_run, options, message):
    assert message in error_line(benchmark("replay_costs.py", "--run", compression_run, *options))


@pytest.mark.parametrize(
    "options, message",
    [
        (("--checkpoints", "0"), "--checkpoints must be >= 1, got 0"),
        (("--duration", "-1"), "duration = -1.0"),
        (("--strain-rate", "1"), "biaxial.strain_rate = 1.0: must be in (0, 0.01]"),
    ],
)
def test_profile_runs_refuses_a_bad_option(packing, options, message):
    assert message in error_line(benchmark("profile_runs.py", "--packing", packing, *options))


@pytest.mark.parametrize(
    "options, message",
    [
        (
            ("--steps", "0"),
            "--steps, --repeats and --check-steps must be >= 1 and --warmup >= 0, got 0, 3, 2000 and 1000",
        ),
        (("--warmup", "-1"), "--steps, --repeats and --check-steps must be >= 1 and --warmup >= 0"),
        (("--tolerance", "0"), "--tolerance must be in (0, 1), got 0.0"),
        (("--grains", "0"), "--grains: grains.n_grains = 0: must be an integer >= 1"),
    ],
)
def test_peers_refuses_a_bad_option(tmp_path, options, message):
    command = [sys.executable, str(BENCHMARKS / "peers" / "peers.py"), "--packing", str(tmp_path / "new"), *options]
    command += ["--codes", "bare"]  # LIGGGHTS and YADE need not be installed
    run = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert message in error_line(run)
    assert not (tmp_path / "new").exists()
