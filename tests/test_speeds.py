"""Pulse speed by the strip method on synthetic fronts and on a LAMMPS lattice
wave (2D Lame speeds); the losses and anisotropy against the paper's tables."""

import math

import numpy as np
import pytest

from granacoustics.engine.disks import disk_scene, integrate_commands, sample
from granacoustics.errors import ParameterError
from granacoustics.measure.arrivals import peak_arrival_times
from granacoustics.measure.speeds import (
    anisotropy,
    centre_front_speeds,
    pulse_speed,
    speed_losses,
    strip_arrivals,
    strips_across,
)
from granacoustics.model.params import ContactParameters
from granacoustics.model.units import contact_law
from granacoustics.runs.verify import UNIT_MASS, triangular_lattice


def leftward_front(c, length=100.0, grains=4000, seed=0):
    """Arrival times of a plane front entering at x = length and moving left at
    speed c, with small noise; three grains in four are in a coda that lags more
    the further the front has gone (Fig. 9), a few grains have no time."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, length, grains)
    t = (length - x) / c + rng.normal(0.0, 0.01, grains)
    coda = rng.random(grains) < 0.75
    t[coda] *= 1.0 + rng.uniform(0.2, 1.0, np.count_nonzero(coda))
    t[rng.random(grains) < 0.02] = np.nan
    return x, t


def test_strip_arrivals_by_hand():
    x = np.array([0.0, 0.2, 0.3, 0.4, 0.5, 0.9, 1.5, 2.0, 1.9])
    t = np.array([5.0, 1.0, 3.0, np.nan, 2.0, 9.0, 7.0, 6.0, 8.0])
    # strips [0, 1), [1, 2]: the first holds 5 timed grains, the second 3 (x = max x included)
    centres, times = strip_arrivals(x, t, 2)
    assert centres == pytest.approx([0.5, 1.5])
    assert times == pytest.approx([3.0, 8.0])
    # rank 4: the second strip has too few grains and is dropped
    centres, times = strip_arrivals(x, t, 2, rank=4)
    assert centres == pytest.approx([0.5])
    assert times == pytest.approx([5.0])


def test_pulse_speed_of_a_front_ignores_the_coda():
    c = 2.5
    x, t = leftward_front(c)
    speed, error = pulse_speed(x, t, 50)
    assert 0.0 < error < 0.02 * c
    assert abs(speed - c) <= 3.0 * error
    # the same fit through every grain is dragged down by the coda
    timed = ~np.isnan(t)
    slope = np.polyfit(x[timed], t[timed], 1)[0]
    assert 1.0 / abs(slope) < 0.8 * c
    # in units of v_a
    assert pulse_speed(x, t, 50, v_a=2.0) == pytest.approx((speed / 2.0, error / 2.0))


def test_pulse_speed_over_a_range_of_x():
    c = 2.5
    x, t = leftward_front(c)
    left = x < 50.0
    t[left] = np.random.default_rng(1).uniform(0.0, 100.0, np.count_nonzero(left))  # no front here
    centres, _ = strip_arrivals(x, t, 25, x_range=(50.0, 100.0))
    assert centres == pytest.approx(51.0 + 2.0 * np.arange(25))
    speed, error = pulse_speed(x, t, 25, x_range=(50.0, 100.0))
    assert abs(speed - c) <= 3.0 * error
    assert not abs(pulse_speed(x, t, 50)[0] - c) <= 0.1 * c
    with pytest.raises(ParameterError, match=r"x_range\[1\]"):
        strip_arrivals(x, t, 25, x_range=(50.0, 50.0))


def test_pulse_speed_needs_three_strips():
    x, t = leftward_front(2.5)
    with pytest.raises(ParameterError, match="strips"):
        pulse_speed(x, t, 2)
    # ten strips, but only two with a timed grain
    t[(x > 10.0) & (x < 90.0)] = np.nan
    with pytest.raises(ParameterError, match="strips"):
        pulse_speed(x, t, 10, rank=1)
    with pytest.raises(ParameterError, match="strips"):
        pulse_speed(x, t, 0)


def test_pulse_speed_of_a_longitudinal_wave_in_a_triangular_lattice():
    """A plane Gaussian pulse of v_x in a precompressed periodic triangular lattice
    (kt/kn = 0.5): per-grain peak times and strips of two columns give the 2D Lame
    speed c_L = d sqrt((9 kn + 3 kt) / (8 m)) of a triangular lattice."""
    columns, rows = 120, 8
    spacing = 1.0 - 1e-3  # overlap 1e-3 d: contacts stay closed under the pulse
    width = 4.0 * spacing  # Gaussian width: long waves, little dispersion
    law = contact_law(ContactParameters(restitution=1.0, kt_over_kn=0.5, mu=1e3), [UNIT_MASS, UNIT_MASS])
    c_l = spacing * math.sqrt((9 * law.kn + 3 * law.kt) / (8 * UNIT_MASS))
    positions, box = triangular_lattice(columns, rows, spacing)
    length = box[0][1] - box[0][0]
    source = box[0][0] + 0.25 * length
    velocities = np.zeros_like(positions)
    velocities[:, 0] = 1e-6 * c_l * np.exp(-0.5 * ((positions[:, 0] - source) / width) ** 2)
    every = 4
    with disk_scene(positions, 1.0, box, law, velocities=velocities) as session:
        session.commands(*integrate_commands())
        frames = int(0.5 * length / c_l / (every * law.timestep)) + 1
        vx = sample(session, frames, every, lambda s: s.gather("v", 3)[:, 0])
    times = every * law.timestep * np.arange(1, frames + 1)
    # the half of the pulse moving right, from where the initial profile has died out
    # to where the half moving left comes round the periodic box
    lo, hi = source + 3 * width, source + 0.5 * length - 3 * width
    speed, error = pulse_speed(
        positions[:, 0], peak_arrival_times(times, vx), round((hi - lo) / (2 * spacing)), x_range=(lo, hi), v_a=c_l
    )
    assert speed == pytest.approx(1.0, abs=0.03)
    assert error < 0.01


# Table 2 of the paper, columns compression p_a < 0, p_a > 0, extension p_a < 0, p_a > 0
TABLE_2 = {
    "loss_of_contacts": [-0.233, -0.236, -0.038, -0.037],
    "sliding_contacts": [-0.260, -0.179, -0.090, -0.107],
    "strain_rate": [-0.034, -0.115, -0.032, -0.014],
    "total": [-0.527, -0.530, -0.160, -0.158],
}


def table_2_speeds(c0):
    """The speeds of the four experiments of Sec. 4.4 that give Table 2."""
    non_sliding = c0 * (1.0 + np.array(TABLE_2["loss_of_contacts"]))
    static = non_sliding + c0 * np.array(TABLE_2["sliding_contacts"])
    deforming = static + c0 * np.array(TABLE_2["strain_rate"])
    return c0, non_sliding, static, deforming


@pytest.mark.parametrize("c0", [1.0, 0.37])
def test_speed_losses_recover_table_2(c0):
    losses = speed_losses(*table_2_speeds(c0))
    assert set(losses) == set(TABLE_2)
    for name, row in TABLE_2.items():
        # the total row is the paper's own, not built from the others
        assert losses[name] == pytest.approx(row, abs=1e-12), name
    parts = losses["loss_of_contacts"] + losses["sliding_contacts"] + losses["strain_rate"]
    assert parts == pytest.approx(losses["total"], abs=1e-12)


def test_speed_losses_of_single_speeds():
    losses = speed_losses(2.0, 1.5, 1.0, 0.9)
    assert losses == pytest.approx(
        {"loss_of_contacts": -0.25, "sliding_contacts": -0.25, "strain_rate": -0.05, "total": -0.55}
    )
    with pytest.raises(ParameterError, match="undeformed"):
        speed_losses(0.0, 1.5, 1.0, 0.9)


def test_anisotropy_by_hand():
    assert anisotropy(3.0, 1.0) == pytest.approx(1.0)
    assert anisotropy(1.1, 0.9) == pytest.approx(0.2)
    assert anisotropy(2.0, 2.0) == 0.0
    rng = np.random.default_rng(2)
    c1, c2 = rng.uniform(0.5, 2.0, (2, 100))
    assert anisotropy(c1, c2) == pytest.approx(-anisotropy(c2, c1), abs=1e-15)
    with pytest.raises(ParameterError, match="c2"):
        anisotropy(1.0, -1.0)


def test_anisotropy_of_table_2_is_table_5():
    # Table 5 from Table 2 (Sec. 5.1): c1 is the extension test's horizontal speed
    # (along its first principal stress), c2 the compression test's
    _, *speeds = table_2_speeds(1.0)
    table_5 = {"non_sliding": [0.228, 0.228], "static": [0.533, 0.372], "deforming": [0.562, 0.563]}
    for (name, row), c in zip(table_5.items(), speeds, strict=True):
        # the paper's tables are rounded: they agree to 0.005
        assert anisotropy(c[2:], c[:2]) == pytest.approx(row, abs=5e-3), name


def test_as_many_strips_as_grains_across():
    # 32 grains of diameter 0.03 side by side: centres span 31 diameters
    x = 0.03 * np.arange(32)
    positions = np.column_stack([x, np.zeros_like(x)])
    assert strips_across(positions, np.full(32, 0.03)) == 31
    assert strips_across(positions[:2], np.full(2, 0.03)) == 3  # never fewer than a fit needs


def test_a_front_from_the_centre_faster_along_y_than_along_x():
    # an elliptical front, t = sqrt((x/c_x)^2 + (y/c_y)^2), from a source at the centre, as in
    # a packing loaded vertically (Fig. 2, compression): both speeds come back
    rng = np.random.default_rng(3)
    positions = rng.uniform(-1.0, 1.0, (20000, 2))
    c_x, c_y = 0.6, 0.9
    arrivals = np.hypot(positions[:, 0] / c_x, positions[:, 1] / c_y) + rng.normal(0.0, 1e-3, len(positions))
    positions = np.vstack([positions, [0.0, 0.0]])  # the source grain: the earliest
    arrivals = np.append(arrivals, -1.0)
    (speed_x, error_x), (speed_y, error_y) = centre_front_speeds(positions, arrivals, band=0.02, strips=20)
    assert speed_x == pytest.approx(c_x, rel=0.02) and speed_y == pytest.approx(c_y, rel=0.02)
    assert error_x < 0.02 * c_x and error_y < 0.02 * c_y


def test_a_front_that_reached_no_grain_is_refused_in_one_line():
    positions = np.random.default_rng(4).uniform(-1.0, 1.0, (50, 2))
    with pytest.raises(ParameterError, match="arrival_times: all NaN, no grain moved"):
        centre_front_speeds(positions, np.full(50, np.nan), band=0.1, strips=5)
