"""Shared test helpers."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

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
