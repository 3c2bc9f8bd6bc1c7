"""Stability at the extremes: where runs blow up, and what is refused."""

import numpy as np
import pytest

from granacoustics.engine.contact import sliding_counts
from granacoustics.engine.decks import deck_path
from granacoustics.engine.session import Session
from granacoustics.model.scene import load_scene
from granacoustics.runs.biaxial import SERIES, biaxial, drop_last_step
from granacoustics.runs.prepare import prepare
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.runs.states import checkpoint_setup
from granacoustics.runs.verify import kinetic_energy_growth
from granacoustics.storage.recording import perturbed_velocity, read_recording
from granacoustics.storage.series import read_series


def test_the_validators_timestep_limit_is_where_a_packing_blows_up(compression_run):
    # the limit is that of a dense lattice of the lightest grains (units.lattice_frequency),
    # half the binary contact's here: a sheared packing stays put at the limit and blows up
    # when it is passed (measured on 1024 grains: x1.1 still calm, x1.2 gains 37 times its energy)
    law = load_scene(compression_run / "scene.toml").law
    assert kinetic_energy_growth(compression_run, law.stable_timestep) < 1.5
    assert kinetic_energy_growth(compression_run, 1.5 * law.stable_timestep) > 100.0


def deformed(tmp_path, **sections):
    """A packing of 64 grains of the scene with `sections` overridden, prepared and
    compressed to one checkpoint; (scene, packing summary, series)."""
    overrides = {"grains": {"n_grains": 64}, "biaxial": {"strain_rate": 1e-3, "max_strain": 1e-5}}
    for section, values in sections.items():
        overrides[section] = {**overrides.get(section, {}), **values}
    scene = load_scene(overrides=overrides)
    summary = prepare(scene, tmp_path / "packing", quiet=True)
    biaxial(scene, tmp_path / "packing", tmp_path / "run", quiet=True)
    return scene, summary, read_series(tmp_path / "run" / SERIES)[0]


def test_grains_100_times_stiffer_carry_the_same_stress_at_rest(tmp_path):
    # Kn = 2e5 p* (Fig. 13): overlaps 100 times smaller, the same p* on the walls and in the
    # contacts (Love-Weber) when the packing is at rest. Along y, where no wall is under
    # pressure, the packing's leftover motion (the same kinetic energy as at Kn = 2000 p*)
    # makes forces sqrt(100) times larger: measured 0.9 % on the top wall, 0.2 % inside
    scene, _, series = deformed(tmp_path, contact={"kn_over_p": 2e5})
    assert scene.law.timestep == pytest.approx(scene.law.contact_time / 50)
    for column, tolerance in (
        ("stress_xx_walls", 1e-3),
        ("stress_xx_contacts", 1e-3),
        ("stress_yy_walls", 2e-2),
        ("stress_yy_contacts", 1e-2),
    ):
        assert series[column][0] == pytest.approx(1.0, rel=tolerance)


def test_equal_disks_come_to_rest_under_the_load(tmp_path):
    # monodisperse: quenched from a gas they jam (0.80 at 64 grains between walls, not the
    # triangular crystal), below the densest packing of disks, pi / (2 sqrt 3), under p*
    _, summary, series = deformed(tmp_path, grains={"polydispersity": 0.0})
    assert 0.75 < summary["packing_fraction"] < np.pi / (2 * np.sqrt(3))
    assert series["stress_xx_walls"][0] == pytest.approx(1.0, rel=1e-3)
    assert series["stress_xx_contacts"][0] == pytest.approx(1.0, rel=1e-3)


def test_a_strongly_polydisperse_packing_holds_its_load(tmp_path):
    # diameters from 0.2 to 1.8 times the mean, masses from 0.04 to 3.2: the timestep follows
    # the lightest pair, and the packing comes to rest under p*
    scene, summary, series = deformed(tmp_path, grains={"polydispersity": 0.8})
    diameters = scene.diameters
    assert diameters.max() / diameters.min() > 5
    assert scene.law.timestep == pytest.approx(scene.law.contact_time / 50)
    assert 0.75 < summary["packing_fraction"] < 0.95
    assert series["stress_xx_walls"][0] == pytest.approx(1.0, rel=1e-3)


def _replay(run, tmp_path, amplitude, **options):
    path = replay(
        run,
        Signal("delta", amplitude),
        duration=1.0,
        out=tmp_path / f"{amplitude:+.1e}.h5",
        checkpoint="ckpt_00002",
        **options,
    )
    return read_recording(path)[0]


def test_pulses_from_1e_12_to_1e_2_the_noise_floor_and_where_linearity_breaks(compression_run, tmp_path):
    # non-sliding (mu = 2): v(2 p_a) = 2 v(p_a) until rounding of the background motion
    # (an absolute floor, so a relative error ~ 1/p_a) or the pulse itself (contacts open) spoils it
    reference = _replay(compression_run, tmp_path, 0.0, mu=2.0)

    def linearity(p_a):
        single = perturbed_velocity(_replay(compression_run, tmp_path, p_a, mu=2.0), reference)
        double = perturbed_velocity(_replay(compression_run, tmp_path, 2 * p_a, mu=2.0), reference)
        return np.abs(double - 2 * single).max() / np.abs(2 * single).max()

    errors = {p_a: linearity(p_a) for p_a in (1e-12, 1e-10, 1e-8, 1e-6, 1e-2)}
    assert errors[1e-8] < 1e-4 and errors[1e-6] < 1e-5  # the range the analysis relies on
    # below: rounding, relative error growing as 1/p_a (measured 3e-2 at 1e-12, 3e-4 at 1e-10)
    assert errors[1e-12] > 10 * errors[1e-10] > 100 * errors[1e-8] * 1e-2
    assert errors[1e-12] > 1e-3
    assert errors[1e-2] > 1e-2  # above: the pulse changes the packing it travels through


def test_frictionless_grains_keep_their_spin(compression_run):
    # mu = 0: no tangential force, no torque: every disk's angular velocity stays what it was
    _, _, variables = checkpoint_setup(compression_run, "ckpt_00002")
    with Session() as session:
        session.include(deck_path("biaxial_setup.lmp"), **{**variables, "mu": 0.0})
        drop_last_step(session)  # the checkpoint's torques are of mu = 0.5
        session.run(0)
        spin = session.gather("omega", 3)
        session.run(2000, pre=False)
        assert np.array_equal(session.gather("omega", 3), spin)
        counts = sliding_counts(session, "sliding")
        assert counts["sliding_contacts"] == 0 and counts["contacts"] > 0


def test_with_mu_2_no_contact_slides(compression_run, tmp_path):
    data = _replay(compression_run, tmp_path, 1e-6, mu=2.0)
    assert np.all(data["sliding_contacts"] == 0) and np.all(data["contacts"] > 0)


def test_grains_without_contacts_fly_on_and_no_pulse_reaches_them(compression_run, tmp_path):
    # rattlers: no force, so their velocity stays what it was (Newton's first law) while every
    # grain in contact changes; a pulse cannot reach them: the perturbed velocity is exactly 0,
    # the arrival time NaN, and the strip method measures the speed without them
    from granacoustics.measure.arrivals import peak_arrival_times
    from granacoustics.measure.speeds import pulse_speed, strips_across

    reference = _replay(compression_run, tmp_path, 0.0)
    pulse = _replay(compression_run, tmp_path, 1e-6)
    free = np.ptp(reference["velocity"], axis=0).max(axis=1) == 0.0
    assert 0 < np.count_nonzero(free) < 0.2 * len(free)
    assert np.all(np.abs(reference["velocity"][0, free]).max(axis=1) > 0.0)  # moving, not at rest
    v_x = perturbed_velocity(pulse, reference)[:, :, 0]
    assert np.all(v_x[:, free] == 0.0) and np.all(np.abs(v_x[:, ~free]).max(axis=0) > 0.0)
    arrivals = peak_arrival_times(reference["time"], v_x)
    assert np.all(np.isnan(arrivals[free])) and not np.any(np.isnan(arrivals[~free]))
    positions = reference["initial_positions"]
    speed, error = pulse_speed(positions[:, 0], arrivals, strips_across(positions, reference["diameters"]))
    assert np.isfinite(speed) and error < speed
