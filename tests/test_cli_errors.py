"""A user's mistake at the command line ends in one line, `granacoustics CMD: error: ...`,
naming what is wrong, with exit status 2 and no traceback."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from granacoustics.errors import ParameterError
from granacoustics.model.memory import PROCESS_BYTES, available_memory, check_grain_memory, per_grain_bytes
from granacoustics.storage.series import read_attributes

from conftest import run_on_ranks

CLI = str(Path(sys.executable).parent / "granacoustics")


@pytest.fixture(scope="module")
def places(tmp_path_factory, compression_run):
    here = tmp_path_factory.mktemp("mistakes")
    (here / "bad.toml").write_text("[grains\nn_grains = 64\n")
    (here / "scene.toml").write_text("# a user's own scene\n")
    (here / "unknown.toml").write_text("[grains]\ngrain_count = 64\n")
    (here / "binary.toml").write_bytes(b"\xff\xfe")
    (here / "lone.toml").write_text("gammas = 0.001\n")
    (here / "a_file").write_text("not a directory")
    (here / "into_proc.h5").symlink_to("/proc/granacoustics_test.h5")
    (here / "damaged").mkdir()
    (here / "damaged" / "catalog.json").write_text("{")
    (here / "damaged" / "biaxial.vars.lmp").write_text("")  # a run, but for its catalog
    return here, compression_run


CASES = {
    "scene not TOML": (["scene", "--print", "--scene", "{here}/bad.toml"], "not valid TOML"),
    "scene missing": (["scene", "--print", "--scene", "{here}/none.toml"], "no such file"),
    "scene a directory": (["scene", "--print", "--scene", "{here}"], "cannot be read (Is a directory)"),
    "plan not TOML": (["paper", "--plan", "{here}/bad.toml", "--out", "{here}/p"], "plan = {here}/bad.toml: not valid"),
    "plan missing": (
        ["paper", "--plan", "{here}/none.toml", "--out", "{here}/p"],
        "plan = {here}/none.toml: no such file",
    ),
    "plan not text": (
        ["paper", "--plan", "{here}/binary.toml", "--out", "{here}/p"],
        "plan = {here}/binary.toml: not valid",
    ),
    "a lone value for a plan's list": (
        ["paper", "--plan", "{here}/lone.toml", "--out", "{here}/p"],
        "gammas = 0.001: must be a list",
    ),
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
    "a scene beyond memory": (["scene", "--print", "--grains", "100000000000"], "(its scene alone)"),
    "a damaged catalog": (["catalog", "--run", "{here}/damaged"], "not a readable catalog"),
    "a catalog of what is not a run": (["catalog", "--run", "{here}"], "not a biaxial run directory"),
    "an unknown checkpoint to resume from": (
        ["biaxial", "--packing", "{packing}", "--out", "{run}", "--resume-from", "ckpt_99999"],
        "no checkpoint named 'ckpt_99999'",
    ),
    "a path LAMMPS cannot take": (["prepare", "--grains", "16", "--out", "{here}/a b"], "out = '"),
    "an empty path": (["prepare", "--grains", "16", "--out", ""], "argument --out: must name a path, not ''"),
    "another scene's file where a packing would go": (
        ["prepare", "--grains", "16", "--out", "{here}"],
        "holds a scene.toml of another scene, which a prepare would write over",
    ),
    "a state name that is a path": (["state", "--run", "{run}", "--name", "../n", "--strain", "0"], "name = '../n'"),
    "a state name LAMMPS cannot take": (["state", "--run", "{run}", "--name", "$n", "--strain", "0"], "name = '$n'"),
}


@pytest.mark.parametrize("case", CASES)
def test_a_mistake_gets_one_line_naming_it(places, case):
    here, run = places
    words, expected = CASES[case]
    # the run's packing, as the run names it (relative to itself)
    packing = (run / read_attributes(run / "series.h5")["packing"]).parent
    command = [CLI, *(w.format(here=here, run=run, packing=packing) for w in words)]
    expected = expected.format(here=here)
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


def test_a_run_beyond_memory_is_refused_with_the_largest_that_fits(places):
    here, _ = places
    # a scene that fits, a LAMMPS run of it that does not (about 2.3 KiB a grain)
    grains = available_memory() // 1000
    command = [CLI, "prepare", "--grains", str(grains), "--out", str(here / "big")]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
    assert f"grains.n_grains = {grains}: needs" in done.stderr
    assert "(1 LAMMPS process on this machine, with all of them)" in done.stderr
    assert not (here / "big").exists()


def test_ranks_that_each_run_a_packing_share_the_memory_as_separate_jobs():
    job = run_on_ranks("mpi_memory.py", 2)
    assert job["local"] == 2
    # two ranks on packings of their own (COMM_SELF) hold what two jobs of one rank on half
    # the memory each would; sharing one packing, its grains once
    alone = int((2**29 - PROCESS_BYTES) / per_grain_bytes())
    assert job["ceilings"]["own"] == alone < job["ceilings"]["shared"]
    assert "2 LAMMPS processes on this machine, each with all of them" in job["own"]
    assert "2 LAMMPS processes on this machine, each with 1/2 of them" in job["shared"]


@pytest.mark.parametrize("lammps", [True, False])
def test_the_grain_ceiling_is_the_largest_count_that_fits(lammps):
    available = 2**30
    fixed = PROCESS_BYTES if lammps else 0
    ceiling = int((available - fixed) / per_grain_bytes(lammps=lammps))
    check_grain_memory(ceiling, lammps=lammps, available=available)
    with pytest.raises(ParameterError, match=f"at most {ceiling} grains"):
        check_grain_memory(ceiling + 1, lammps=lammps, available=available)


def test_a_reader_that_stops_early_gets_no_traceback():
    # stdout into a pipe nobody reads any more (`granacoustics scene --print | head -1`)
    read, write = os.pipe()
    os.close(read)
    done = subprocess.run([CLI, "scene", "--print"], stdout=write, stderr=subprocess.PIPE, text=True, timeout=60)
    os.close(write)
    assert done.returncode == 1 and done.stderr == ""
