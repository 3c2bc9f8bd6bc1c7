"""A user's mistake at the command line ends in one line, `granacoustics CMD: error: ...`,
naming what is wrong, with exit status 2 and no traceback."""

import subprocess
import sys
from pathlib import Path

import pytest

CLI = str(Path(sys.executable).parent / "granacoustics")


@pytest.fixture(scope="module")
def places(tmp_path_factory, compression_run):
    here = tmp_path_factory.mktemp("mistakes")
    (here / "bad.toml").write_text("[grains\nn_grains = 64\n")
    (here / "unknown.toml").write_text("[grains]\ngrain_count = 64\n")
    (here / "a_file").write_text("not a directory")
    (here / "into_proc.h5").symlink_to("/proc/granacoustics_test.h5")
    return here, compression_run


CASES = {
    "scene not TOML": (["scene", "--print", "--scene", "{here}/bad.toml"], "not valid TOML"),
    "scene missing": (["scene", "--print", "--scene", "{here}/none.toml"], "no such file"),
    "unknown scene key": (["scene", "--print", "--scene", "{here}/unknown.toml"], "grains.grain_count"),
    "out under a file": (["prepare", "--grains", "16", "--out", "{here}/a_file/packing"], "a_file"),
    "not a packing": (["biaxial", "--packing", "{here}"], "not a packing directory"),
    "not a run": (["replay", "--run", "{here}", "--checkpoint", "ckpt_00001"], "not a biaxial run directory"),
    "unknown checkpoint": (["replay", "--run", "{run}", "--checkpoint", "ckpt_99999"], "no checkpoint named"),
    "amplitudes not numbers": (
        ["sweep", "--run", "{run}", "--strain", "0", "--amplitudes", "1e-6,x", "--out", "{here}/s"],
        "--amplitudes: '1e-6,x': must be numbers",
    ),
    "gamma out of range": (["state", "--run", "{run}", "--name", "n", "--strain", "0", "--gamma", "2"], "gamma = 2.0"),
    "two starts": (["replay", "--run", "{run}", "--strain", "0", "--checkpoint", "c"], "not allowed with argument"),
    "strain not a number": (["replay", "--run", "{run}", "--strain", "nan"], "strain = nan"),
    "duration beyond the disk": (["replay", "--run", "{run}", "--strain", "0", "--duration", "1e300"], "GiB free"),
    "duration NaN": (["replay", "--run", "{run}", "--strain", "0", "--duration", "nan"], "duration = nan"),
    "record interval beyond a run": (
        ["replay", "--run", "{run}", "--strain", "0", "--record-interval", "1e300", "--sliding-interval", "1e300"],
        "record_interval = 1e+300 t_a",
    ),
    "sliding interval beyond a run": (
        ["replay", "--run", "{run}", "--strain", "0", "--sliding-interval", "1e300"],
        "sliding_interval = 1e+300 t_a",
    ),
    "stop time beyond a run": (
        ["state", "--run", "{run}", "--name", "n", "--strain", "0", "--stop-time", "1e300"],
        "stop_time = 1e+300 t_a: more steps than one run takes",
    ),
    "radiate infinite": (["state", "--run", "{run}", "--name", "n", "--strain", "0", "--radiate", "inf"], "radiate"),
}


@pytest.mark.parametrize("case", CASES)
def test_a_mistake_gets_one_line_naming_it(places, case):
    here, run = places
    words, expected = CASES[case]
    command = [CLI, *(w.format(here=here, run=run) for w in words)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    last = done.stderr.strip().splitlines()[-1]
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert last.startswith(f"granacoustics {words[0]}: error: ") and expected in last, done.stderr


MPI_CASES = {
    "output path": (["prepare", "--grains", "16", "--out", "{here}/a_file/packing"], "a_file"),
    "bad input": (["state", "--run", "{run}", "--name", "n", "--strain", "0", "--gamma", "2"], "gamma = 2.0"),
    "a directory for a file": (
        ["replay", "--run", "{run}", "--checkpoint", "ckpt_00001", "--out", "{here}"],
        "is a directory",
    ),
    # rank 0 alone creates the recording, through a link into /proc (which takes no new
    # file): the other rank would wait for it in LAMMPS
    "file open": (
        ["replay", "--run", "{run}", "--checkpoint", "ckpt_00001", "--out", "{here}/into_proc.h5"],
        "Unable to synchronously create file",
    ),
}


@pytest.mark.parametrize("case", MPI_CASES)
def test_a_mistake_under_mpiexec_ends_every_rank(places, case):
    here, run = places
    words, expected = MPI_CASES[case]
    mpiexec = [str(Path(sys.executable).parent / "mpiexec"), "-n", "2"]
    command = [*mpiexec, CLI, *(w.format(here=here, run=run) for w in words)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert f"granacoustics {words[0]}: error: " in done.stderr and expected in done.stderr, done.stderr
    assert "Traceback" not in done.stderr
