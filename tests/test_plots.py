"""The figure functions on synthetic series whose content is known."""

import numpy as np

from granacoustics.paper.plots import (
    event_figure,
    largest_event,
    sliding_figure,
    stress_strain_figure,
)


def synthetic_series(n=500, burst=321):
    strain = np.linspace(0.0, 0.01, n)
    energy = np.full(n, 1e-10)
    energy[burst] = 1e-6
    return {
        "strain_yy": strain,
        "stress_xx_walls": np.ones(n),
        "stress_yy_walls": 1.0 + 30 * strain,
        "sliding_contacts": np.arange(n) % 7,
        "kinetic_translation": energy,
        "kinetic_rotation": 0.1 * energy,
    }


def test_the_event_window_holds_the_largest_burst():
    series = synthetic_series(burst=321)
    start, stop = largest_event(series, 100)
    assert start <= 321 < stop and stop - start == 100


def test_figures_have_labelled_axes():
    series = synthetic_series()
    for fig in (
        stress_strain_figure({"compression": series}),
        sliding_figure({"compression": series}),
        event_figure(series, 100),
    ):
        for ax in fig.axes:
            assert ax.get_ylabel()
        assert fig.axes[-1].get_xlabel()
    (line,) = stress_strain_figure({"compression": series}).axes[0].get_lines()
    s1, s2 = 1.0 + 30 * series["strain_yy"], 1.0
    assert np.allclose(line.get_ydata(), (s1 - s2) / (s1 + s2))
    assert np.allclose(line.get_xdata(), 100 * series["strain_yy"])  # in %


def test_amplitudes_are_labelled_as_powers_of_ten():
    from granacoustics.paper.acoustic_plots import amplitude_label

    assert [amplitude_label(p) for p in (1e-9, -1e-5, 2e-6, -2.5e-3, 0.0)] == [
        "10^{-9}",
        "-10^{-5}",
        r"2 \times 10^{-6}",
        r"-2.5 \times 10^{-3}",
        "0",
    ]
