"""Scenes: the paper's defaults, TOML round trips, and errors naming the key."""

import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.measure.strain import strain_increment
from granacoustics.model.scene import Scene, load_scene, scene_from_dict

GRANACOUSTICS = str(Path(sys.executable).parent / "granacoustics")


def test_defaults_are_the_papers():
    scene = Scene()
    assert scene.contact.kn_over_p == 2000.0 and scene.contact.restitution == 0.92
    assert scene.contact.kt_over_kn == 0.5 and scene.contact.gammat_over_gamman == 0.5
    assert scene.contact.mu == 0.2
    assert scene.walls.mass_fraction == 0.01 and scene.walls.absorbing == ("left", "bottom")
    assert scene.biaxial.strain_rate == 2e-5 and scene.biaxial.checkpoint_strain == 1e-5
    assert scene.grains.n_grains <= 32 * 32  # a laptop's size, not the paper's 128 x 128
    assert "right" not in scene.absorbing_sides  # the right wall emits the signals


def test_toml_round_trip(tmp_path):
    scene = load_scene(overrides={"grains": {"n_grains": 100}, "walls": {"absorbing": ["left", "top"]}})
    path = tmp_path / "scene.toml"
    path.write_text(scene.to_toml())
    assert load_scene(path) == scene


@pytest.mark.parametrize(
    "data, message",
    [
        ({"biaxial": {"strain_rat": 1e-5}}, "biaxial.strain_rat: unknown key"),
        ({"grainz": {}}, "grainz: unknown section"),
        ({"contact": {"restitution": 1.5}}, r"contact.restitution = 1.5: must be in \(0, 1\]"),
        ({"grains": {"n_grains": -4}}, "grains.n_grains = -4: must be an integer >= 1"),
        ({"biaxial": {"mode": "shear"}}, "biaxial.mode = 'shear'"),
        ({"walls": {"absorbing": ["right"]}}, "walls.absorbing"),
        # a lone value where the list of sides belongs (found by tests/test_fuzz.py)
        ({"walls": {"absorbing": 0}}, "^walls.absorbing = 0: must be a list$"),
        ({"walls": {"absorbing": "left"}}, "^walls.absorbing = 'left': must be a list$"),
        ({"contact": {"timestep_fraction": 0.9}}, r"timestep_fraction = 0.9: must be in \(0, 0\.\d+\]"),
        ({"rolling": {"enabled": "yes"}}, "rolling.enabled = 'yes': must be true or false"),
    ],
)
def test_bad_scenes_name_the_key(data, message):
    with pytest.raises(ParameterError, match=message):
        scene_from_dict(data)


@pytest.mark.parametrize("text", ["[[grains]]\n", "grains = 3\n"])
def test_a_section_that_is_not_a_table_is_named_with_or_without_overrides(tmp_path, text):
    # an array of tables or a value where a table belongs (found by tests/test_fuzz.py)
    path = tmp_path / "s.toml"
    path.write_text(text)
    for overrides in (None, {"grains": {"n_grains": 64}}):
        with pytest.raises(ParameterError, match=r"^grains: must be a table \[grains\]$"):
            load_scene(path, overrides)


def test_scene_print_shows_derived_values(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("[grains]\nn_grains = 576\n[biaxial]\nstrain_rate = 1e-4\n")
    run = subprocess.run(
        [GRANACOUSTICS, "scene", "--print", "--scene", str(path)], capture_output=True, text=True, timeout=60
    )
    assert run.returncode == 0, run.stderr
    assert "n_grains = 576" in run.stdout and "strain_rate = 0.0001" in run.stdout
    for name in ("v_a", "t_a", "timestep", "wall velocity"):
        assert f"# {name}" in run.stdout
    assert tomllib.loads(run.stdout)["grains"]["n_grains"] == 576  # the output is a scene file


def test_bad_scene_file_is_refused_before_lammps(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("[biaxial]\nstrain_rate = -1\n")
    run = subprocess.run(
        [GRANACOUSTICS, "prepare", "--scene", str(path), "--out", str(tmp_path / "run")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 2
    assert "biaxial.strain_rate = -1" in run.stderr
    assert not (tmp_path / "run").exists()


def test_strain_of_an_affine_deformation():
    rng = np.random.default_rng(0)
    reference = rng.uniform(0.0, 1.0, size=(500, 2))
    strain = np.array([-3e-5, 1e-5])  # compression > 0
    current = reference * (1.0 - strain) + np.array([0.2, -0.1])  # plus a translation
    assert strain_increment(reference, current) == pytest.approx(strain, rel=1e-9)
    assert strain_increment(reference, reference + 0.3) == pytest.approx([0.0, 0.0], abs=1e-15)
