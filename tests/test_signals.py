"""Signal measurements on synthetic signals whose answer is known."""

import numpy as np
import pytest

from granacoustics.measure.signals import front_speed, peak_times


def test_peak_times_find_a_peak_between_samples():
    times = np.linspace(0.0, 10.0, 1001)
    peaks = np.array([2.3456, 5.0, 7.77777])
    signals = -np.exp(-0.5 * ((times[:, None] - peaks) / 0.4) ** 2)  # sign does not matter
    assert peak_times(times, signals) == pytest.approx(peaks, abs=1e-5)


def test_front_speed_of_a_synthetic_front():
    rng = np.random.default_rng(0)
    x = np.linspace(10.0, 60.0, 40)
    t = 1.0 + x / 3.5 + rng.normal(0.0, 0.01, size=x.size)
    speed, error = front_speed(x, t)
    assert speed == pytest.approx(3.5, rel=5 * error / 3.5 + 1e-3)
    assert 0.0 < error < 0.05
