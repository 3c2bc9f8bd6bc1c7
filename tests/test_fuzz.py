"""The command line under fuzzing: scene files and option values drawn from a grammar
(the scene's own sections and keys, and others; values of every type, the edges of each
range, text LAMMPS would expand or cut; paths to nothing, to files, to directories that
are not what was asked), each command run as a user runs it. Whatever it is given, a
command ends within a time limit in success or in one error line naming what is wrong,
with no traceback, and changes no file outside its output. The pipeline's plan files, drawn
the same way, make a plan or one ParameterError.

The default suite draws the same examples every time (derandomised, bounded in count);
the `slow` test draws new ones, more of them.
"""

import dataclasses
import inspect
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from granacoustics.errors import ParameterError
from granacoustics.measure.random_walk import fence_walk_options
from granacoustics.model.scene import SECTIONS, load_scene
from granacoustics.paper.pipeline import Plan, load_plan
from granacoustics.runs.biaxial import biaxial
from granacoustics.runs.prepare import prepare

BIN = Path(sys.executable).parent
TIME_LIMIT = 120  # seconds a command may take: the cheap valid values below run in a few
GRAINS = 64

# numbers at and beyond the edges of every range, and what is not a number
EDGES = ["0", "-0", "-1", "1e-300", "1e300", "nan", "inf", "-inf", "2147483648", "1e-12", "", "x", "1,2", "0x10"]
# words a user might give as a name or a path, and what LAMMPS would expand, cut or quote
WORDS = ["a", "ckpt_00001", "packing", "../up", "a b", "$x", "${run}", "#", "'", '"', "é", "-", "--x", "/", "..", "."]


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A packing and a compression run of it (3 checkpoints), copied for each command."""
    place = tmp_path_factory.mktemp("fuzzed")
    scene = load_scene(overrides={"grains": {"n_grains": GRAINS}, "biaxial": {"strain_rate": 1e-4, "max_strain": 3e-5}})
    prepare(scene, place / "packing", quiet=True)
    biaxial(scene, place / "packing", place / "run", quiet=True)
    (place / "a_file").write_text("not a directory\n")
    return place


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and not math.isfinite(value):
        return ("-" if value < 0 else "") + ("nan" if math.isnan(value) else "inf")
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, dict):  # an inline table
        return "{" + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + "}"
    return "[" + ", ".join(toml_value(v) for v in value) + "]"


# the scene file: its own sections and keys (and others), values of any type or at the edges
KEYS = {name: [f.name for f in dataclasses.fields(cls)] for name, cls in SECTIONS.items()}
values = st.one_of(
    st.integers(-(2**40), 2**40),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, -1, 0.5, 1e-9, 1e9, True, False]),
    st.text(max_size=8),
    st.lists(st.integers(-3, 3), max_size=3),
)
section_names = st.sampled_from([*KEYS, "grain", "Units", "x"])


@st.composite
def scene_texts(draw):
    """TOML of a scene (or, now and then, text that is not TOML)."""
    if draw(st.integers(0, 9)) == 0:
        return draw(st.sampled_from(["[grains", "grains = ", "[grains]\nn_grains = = 1", "\x00", "[[grains]]"]))
    lines = []
    for section in draw(st.lists(section_names, max_size=3, unique=True)):
        lines.append(f"[{section}]")
        keys = st.sampled_from([*KEYS.get(section, []), "unknown"])
        for key in draw(st.lists(keys, max_size=3, unique=True)):
            lines.append(f"{key} = {toml_value(draw(values))}")
    return "\n".join(lines) + "\n"


# the pipeline's plan file: its own keys (and others), values of any type, Fig. 6's walk as a table
PLAN_KEYS = [f.name for f in dataclasses.fields(Plan)]
plan_values = st.one_of(
    values,
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3),
    st.dictionaries(st.sampled_from([*inspect.signature(fence_walk_options).parameters, "x"]), values, max_size=3),
)


@st.composite
def plan_texts(draw):
    """TOML of a plan (or, now and then, text that is not TOML)."""
    if draw(st.integers(0, 9)) == 0:
        return draw(st.sampled_from(["gammas = ", "[gammas", "\x00", "[[grains]]", "gammas = [1,"]))
    keys = draw(st.lists(st.sampled_from([*PLAN_KEYS, "unknown"]), max_size=4, unique=True))
    return "".join(f"{key} = {toml_value(draw(plan_values))}\n" for key in keys)


def check_plan(path, text):
    """A plan file is a Plan or a ParameterError (one line at the command line), nothing else."""
    path.write_text(text)
    try:
        load_plan(path)
    except ParameterError as error:
        assert "\n" not in str(error), text


def number(valid):
    """An option's value: one of the cheap valid ones (half the time), or any edge."""
    return st.one_of(st.sampled_from(valid), st.sampled_from(EDGES)) if valid else st.sampled_from(EDGES)


def path(*valid):
    """A path option: a valid choice (half the time), or one to nothing, to a file, to a
    directory of another kind."""
    wrong = ["missing/deeper", "a_file", "a_file/under", "run/checkpoints", "/proc/x", "", "a b", "$x", "#c"]
    return st.one_of(st.sampled_from(valid), st.sampled_from(wrong))


def options(draw, **choices):
    """Some of the options, each with a drawn value (an option given twice now and then)."""
    chosen = draw(st.lists(st.sampled_from(sorted(choices)), max_size=len(choices), unique=True))
    words = []
    for option in chosen:
        value = draw(choices[option])
        words += [option] if value is None else [option, value]
    return words


FLAG = st.none()


COMMANDS = ("scene", "prepare", "biaxial", "replay", "sweep", "state", "catalog", "verify")


@st.composite
def command_lines(draw, command):
    """A command line of `command`: (arguments, the paths it may write)."""
    scene = {"--scene": st.just("scene.toml"), "--grains": number([str(GRAINS)])}
    run = ["--run", draw(path("run", "run", "packing"))]  # required where it is an option
    names = st.one_of(st.sampled_from(["ckpt_00002", "packing"]), st.sampled_from(WORDS))
    start = {"--checkpoint": names, "--strain": number(["1e-5"]), "--state": st.sampled_from(WORDS)}
    replaying = {
        **start,
        "--duration": number(["0.02"]),
        "--record-interval": number(["0.005", "1e-7"]),
        "--sliding-interval": number(["0.01"]),
        "--precision": st.sampled_from(["float32", "float64", "half"]),
        "--mu": number(["0.3"]),
        "--signal": st.sampled_from(["delta", "wavelet", "radius", "none", "x"]),
        "--width": number(["0.05"]),
        "--overwrite": FLAG,
    }
    if command == "scene":
        words = ["--print", *options(draw, **scene)]
        writes = []
    elif command == "prepare":
        out = draw(path("new_packing", "packing", "run"))
        words = ["--out", out, "--grains", draw(number([str(GRAINS)])), "--quiet"]
        words += options(draw, **{"--scene": scene["--scene"]})
        writes = [out]
    elif command == "biaxial":
        out = draw(path("new_run", "run", "packing"))
        words = ["--packing", draw(path("packing", "packing", "run")), "--out", out, "--quiet"] + options(
            draw,
            **scene,
            **{
                "--mode": st.sampled_from(["compression", "extension", "shear"]),
                "--max-strain": number(["1e-5", "4e-5"]),
                "--strain-rate": number(["1e-4"]),
                "--resume": FLAG,
                "--resume-from": st.sampled_from(WORDS),
            },
        )
        writes = [out]
    elif command == "replay":
        out = draw(path("new.h5", "run/catalog.json"))
        words = [*run, "--out", out, "--amplitude", draw(number(["1e-6"])), *options(draw, **replaying)]
        writes = [out]
    elif command == "sweep":
        out = draw(path("new_sweep"))
        words = [*run, "--out", out, "--amplitudes", draw(st.sampled_from(["1e-6", "1e-6,-1e-6", "x", "", "nan"]))]
        words += options(draw, **replaying, **{"--workers": number(["1", "2"]), "--groups": number(["1"])})
        writes = [out]
    elif command == "state":
        words = [*run, "--name", draw(st.sampled_from(WORDS))] + options(
            draw,
            **start,
            **{
                "--gamma": number(["0.5"]),
                "--add-strain": number(["1e-6"]),
                "--stop-time": number(["0.05"]),
                "--radiate": number(["0.05"]),
                "--mu": number(["0.3"]),
            },
        )
        writes = ["run"]  # a state is entered in its run
    elif command == "catalog":
        words = [*run, *options(draw, **{"--rebuild": FLAG})]
        writes = ["run"]
    else:  # verify: its valid values run for tens of seconds (tests/test_verify.py), its edges here
        words = options(draw, **{"--mu": number([]), "--restitution": number([]), "--kt-over-kn": number([])})
        writes = []
        if not words:
            words = ["--mu", "nan"]
    return [command, *words], writes


def snapshot(place):
    """(size, modification time) of every file under `place`."""
    files = {}
    for path in place.rglob("*"):
        if path.is_file():
            stat = path.stat()
            files[path.relative_to(place)] = (stat.st_size, stat.st_mtime_ns)
    return files


def outside(files, writes):
    """The files not under any of the written paths."""
    return {p: v for p, v in files.items() if not any(Path(w) in (p, *p.parents) for w in writes if w)}


def check_command(made, work, scene_text, line):
    arguments, writes = line
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(made, work)
    (work / "scene.toml").write_text(scene_text)
    before = outside(snapshot(work), writes)
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    try:
        done = subprocess.run(
            [str(BIN / "granacoustics"), *arguments],
            cwd=work,
            capture_output=True,
            text=True,
            timeout=TIME_LIMIT,
            env=env,
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"granacoustics {' '.join(arguments)}: no end within {TIME_LIMIT} s\nscene:\n{scene_text}")
    event(f"{arguments[0]} exit {done.returncode}")  # pytest --hypothesis-show-statistics lists them
    shown = f"granacoustics {' '.join(map(repr, arguments))}\nscene:\n{scene_text}\nstderr:\n{done.stderr[-3000:]}"
    assert "Traceback" not in done.stderr, shown
    # verify and catalog exit 1 when a check fails or a checkpoint is damaged: a result, not an error
    assert done.returncode in (0, 1, 2), shown
    if done.returncode == 2:
        last = done.stderr.strip().splitlines()[-1]
        assert last.startswith(f"granacoustics {arguments[0]}: error: "), shown
        # argparse's usage lines come first; ours is the one line alone
        assert len(done.stderr.strip().splitlines()) == 1 or done.stderr.startswith("usage:"), shown
    assert outside(snapshot(work), writes) == before, shown


# each command as often as the others
FUZZ = dict(deadline=None, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_line_ends_in_success_or_one_error_line(made, tmp_path, command):
    @settings(max_examples=6, derandomize=True, **FUZZ)
    @given(scene_text=scene_texts(), line=command_lines(command))
    def fuzz(scene_text, line):
        check_command(made, tmp_path / "work", scene_text, line)

    fuzz()


@pytest.mark.slow
@pytest.mark.parametrize("command", COMMANDS)
def test_many_more_command_lines_end_in_success_or_one_error_line(made, tmp_path, command):
    @settings(max_examples=50, **FUZZ)
    @given(scene_text=scene_texts(), line=command_lines(command))
    def fuzz(scene_text, line):
        check_command(made, tmp_path / "work", scene_text, line)

    fuzz()


def test_every_plan_file_is_a_plan_or_one_error(tmp_path):
    @settings(max_examples=300, derandomize=True, **FUZZ)
    @given(text=plan_texts())
    def fuzz(text):
        check_plan(tmp_path / "plan.toml", text)

    fuzz()


@pytest.mark.slow
def test_many_more_plan_files_are_a_plan_or_one_error(tmp_path):
    @settings(max_examples=5000, **FUZZ)
    @given(text=plan_texts())
    def fuzz(text):
        check_plan(tmp_path / "plan.toml", text)

    fuzz()
