"""Shared test helpers."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent
DECKS = HERE / "decks"
BIN = Path(sys.executable).parent


def run_lmp(deck, ranks=1, cwd=None, variables=None, check=True):
    """Run a deck with the venv's lmp on `ranks` ranks (mpiexec); the finished process.
    Oversubscribed ranks yield the core while they wait for a message."""
    command = [str(BIN / "lmp"), "-in", str(deck), "-log", "none", "-nocite"]
    for name, value in (variables or {}).items():
        command += ["-var", name, str(value)]
    env = dict(os.environ)
    if ranks > 1:
        command = [str(BIN / "mpiexec"), "-n", str(ranks), *command]
        if ranks > (os.cpu_count() or 1):
            env["MPIR_CVAR_ENABLE_HEAVY_YIELD"] = "1"
    run = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=300, env=env)
    if check:
        assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return run


def build_plugin(directory, *definitions):
    """The plugin built from pair_style/ into `directory` with extra CMake definitions
    (-DNAME=VALUE); the path of its library."""
    from granacoustics.engine.plugin import plugin_path

    cmake = [
        str(BIN / "cmake"),
        "-S",
        str(HERE.parent / "pair_style"),
        "-B",
        str(directory),
        "-G",
        "Ninja",
        f"-DCMAKE_MAKE_PROGRAM={BIN / 'ninja'}",
        f"-DPython_EXECUTABLE={sys.executable}",
        *definitions,
    ]
    subprocess.run(cmake, check=True, capture_output=True)
    subprocess.run([str(BIN / "cmake"), "--build", str(directory)], check=True, capture_output=True)
    return Path(directory) / plugin_path().name


def run_on_ranks(script, ranks, *arguments):
    """Run tests/<script> under the mpich wheel's mpiexec; its last line of output, as JSON."""
    mpiexec = shutil.which("mpiexec", path=os.path.dirname(sys.executable))
    assert mpiexec, "the mpich wheel's mpiexec is not in the venv"
    out = subprocess.run(
        [mpiexec, "-n", str(ranks), sys.executable, str(HERE / script), *map(str, arguments)],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["ranks"] == ranks
    return result


@pytest.fixture(scope="session")
def compression_run(tmp_path_factory):
    """A 100-grain packing compressed to 3e-5 (3 checkpoints), shared by the replay tests."""
    from granacoustics.model.scene import load_scene
    from granacoustics.runs.biaxial import biaxial
    from granacoustics.runs.prepare import prepare

    scene = load_scene(overrides={"grains": {"n_grains": 100}, "biaxial": {"strain_rate": 1e-4, "max_strain": 3e-5}})
    packing = tmp_path_factory.mktemp("packing")
    prepare(scene, packing, quiet=True)
    directory = tmp_path_factory.mktemp("run") / "compression"
    biaxial(scene, packing, directory, quiet=True)
    return directory
