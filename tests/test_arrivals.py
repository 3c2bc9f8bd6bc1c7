"""Arrival times and grey levels on synthetic signals whose answer is known."""

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.measure.arrivals import grey_levels, peak_arrival_times, threshold_arrival_times

TIMES = np.linspace(0.0, 10.0, 1001)  # dt = 0.01


def ramps(onsets, rise, amplitudes):
    """|v| rising linearly from 0 at each onset to its amplitude over `rise`,
    held for 1, then falling linearly to 0 over 2 (crossing the threshold again)."""
    t = TIMES[:, None] - onsets
    up = np.clip(t / rise, 0.0, 1.0)
    down = np.clip(1.0 - (t - rise - 1.0) / 2.0, 0.0, 1.0)
    return amplitudes * np.minimum(up, down)


@pytest.mark.parametrize("fraction", [0.1, 0.5])
def test_threshold_arrival_is_the_first_crossing_between_samples(fraction):
    onsets = np.array([1.2345, 3.5, 6.00111])
    rise = np.array([1.0, 0.5, 2.0])
    speed = ramps(onsets, rise, np.array([1.0, 3e-6, 50.0]))
    # a linear rise is interpolated exactly; picking a sample would be off by up to dt = 0.01
    expected = onsets + fraction * rise
    assert threshold_arrival_times(TIMES, speed, fraction) == pytest.approx(expected, abs=1e-9)


def test_threshold_arrival_of_a_still_grain_and_of_one_moving_from_the_start():
    speed = np.column_stack([np.zeros_like(TIMES), np.ones_like(TIMES)])
    arrival = threshold_arrival_times(TIMES, speed)
    assert np.isnan(arrival[0])
    assert arrival[1] == TIMES[0]


def test_threshold_arrival_rejects_bad_input():
    speed = ramps(np.array([1.0]), np.array([1.0]), np.array([1.0]))
    for fraction in (0.0, 1.5):
        with pytest.raises(ParameterError, match="fraction"):
            threshold_arrival_times(TIMES, speed, fraction)
    with pytest.raises(ParameterError, match="speed"):
        threshold_arrival_times(TIMES, -speed)  # v_x, not |v|
    with pytest.raises(ParameterError, match="speed"):
        threshold_arrival_times(TIMES[:-1], speed)


def test_peak_arrival_is_the_largest_excursion_of_vx():
    peaks = np.array([2.3456, 5.0, 7.77777])
    pulse = np.exp(-0.5 * ((TIMES[:, None] - peaks) / 0.3) ** 2)
    # the pulse is negative (an inward wall, Fig. 7); a coda of smaller amplitude follows
    coda = 0.6 * np.exp(-0.5 * ((TIMES[:, None] - peaks - 1.5) / 0.3) ** 2)
    vx = np.column_stack([-pulse + coda, np.zeros_like(TIMES)])
    arrival = peak_arrival_times(TIMES, vx)
    assert arrival[:3] == pytest.approx(peaks, abs=1e-4)
    assert np.isnan(arrival[3])  # a grain the pulse never reached


def test_grey_levels_by_hand():
    # Fig. 8: a record of 3 t_a, white to black six times
    times = np.array([0.0, 0.25, 0.5, 1.2, 2.999, np.nan])
    levels = grey_levels(times, 3.0, 6)  # g = 2 t - floor(2 t)
    assert levels[:5] == pytest.approx([0.0, 0.5, 0.0, 0.4, 0.998])
    assert np.isnan(levels[5])


def test_grey_levels_repeat_every_duration_over_passes():
    rng = np.random.default_rng(3)
    times = rng.uniform(0.0, 2.0, 1000)
    duration, passes = 3.0, 6
    levels = grey_levels(times, duration, passes)
    assert np.all((levels >= 0.0) & (levels < 1.0))
    # successive wavefronts t_f / J apart have the same grey (Fig. 8: t_a / 2)
    again = grey_levels(times + duration / passes, duration, passes)
    assert np.abs((again - levels + 0.5) % 1.0 - 0.5) == pytest.approx(0.0, abs=1e-12)


def test_grey_levels_reject_bad_parameters():
    with pytest.raises(ParameterError, match="passes"):
        grey_levels([1.0], 3.0, 0)
    with pytest.raises(ParameterError, match="passes"):
        grey_levels([1.0], 3.0, 2.5)
    with pytest.raises(ParameterError, match="duration"):
        grey_levels([1.0], 0.0, 4)
