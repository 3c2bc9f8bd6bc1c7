"""The README's five-minute tour runs as written, by the command line and by Python, on a
small scene in the place of scenes/demo.toml, finds a pulse speed near the undeformed
packing's (about 0.6-0.8 v_a) and ends with the pulse's movie."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).parent.parent
SMALL_SCENE = """[grains]
n_grains = 100

[biaxial]
mode = "compression"
strain_rate = 1e-3
max_strain = 2e-4
"""


def tour_block(language):
    """The README's tour code block in `language`."""
    readme = (ROOT / "README.md").read_text()
    tour = readme[readme.index("## A five-minute tour") :]
    return re.search(rf"```{language}\n(.*?)```", tour, re.S).group(1)


@pytest.fixture
def directory(tmp_path):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "demo.toml").write_text(SMALL_SCENE)
    (tmp_path / "analysis").symlink_to(ROOT / "analysis")
    return tmp_path


def run(command, cwd, **kwargs):
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=600, **kwargs)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return done.stdout


def speed_in(output):
    return float(re.search(r"c = ([0-9.]+) \+- ([0-9.]+) v_a", output).group(1))


def test_the_tour_by_the_command_line(directory):
    lines = [line for line in tour_block("sh").splitlines() if line.strip()]
    assert len(lines) == 6 and lines[-1].startswith("granacoustics movie")
    outputs = [run(line, directory, shell=True) for line in lines]
    assert (directory / "demo" / "pulse_arrivals.png").is_file() and (directory / "demo" / "pulse_speed.png").is_file()
    assert 0.4 < speed_in(outputs[-2]) < 1.0
    with Image.open(directory / "demo" / "pulse.gif") as movie:  # the tour ends with the pulse's movie
        assert movie.n_frames > 10


def test_the_tour_by_python(directory):
    output = run([sys.executable, "-c", tour_block("python")], directory)
    assert 0.4 < speed_in(output) < 1.0
