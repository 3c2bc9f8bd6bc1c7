"""Shared test helpers."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent


def run_on_ranks(script, ranks, *arguments):
    """Run tests/<script> under the mpich wheel's mpiexec; its last line of output, as JSON."""
    mpiexec = shutil.which("mpiexec", path=os.path.dirname(sys.executable))
    assert mpiexec, "the mpich wheel's mpiexec is not in the venv"
    out = subprocess.run([mpiexec, "-n", str(ranks), sys.executable, str(HERE / script), *map(str, arguments)],
                         capture_output=True, text=True, timeout=300, check=True)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["ranks"] == ranks
    return result


@pytest.fixture(scope="session")
def compression_run(tmp_path_factory):
    """A 100-grain packing compressed to 3e-5 (3 checkpoints), shared by the replay tests."""
    from granacoustics.biaxial import biaxial
    from granacoustics.prepare import prepare
    from granacoustics.scene import load_scene

    scene = load_scene(overrides={"grains": {"n_grains": 100}, "biaxial": {"strain_rate": 1e-4, "max_strain": 3e-5}})
    packing = tmp_path_factory.mktemp("packing")
    prepare(scene, packing, quiet=True)
    directory = tmp_path_factory.mktemp("run") / "compression"
    biaxial(scene, packing, directory, quiet=True)
    return directory
