"""The curves of a biaxial run against strain: the stress ratio of Fig. 1 by hand, and
curves of several runs read on one strain grid."""

import numpy as np
import pytest

from granacoustics.measure.strain import on_strain_grid, stress_ratio


def test_the_stress_ratio_is_the_deviator_over_the_mean_whichever_axis_is_larger():
    assert stress_ratio([1.0, 3.0, 2.0], [3.0, 1.0, 2.0]) == pytest.approx([0.5, 0.5, 0.0])


def test_a_curve_on_a_strain_grid_is_its_linear_interpolation():
    strain = np.array([0.0, -0.001, -0.003, -0.004])  # an extension: |strain| is read
    values = np.array([0.0, 1.0, 3.0, 4.0])
    assert on_strain_grid(strain, values, [0.0, 0.0005, 0.002, 0.004]) == pytest.approx([0.0, 0.5, 2.0, 4.0])
    assert np.isnan(on_strain_grid(strain, values, [0.005])).all()  # beyond the run's strain


def test_a_reversal_of_strain_does_not_fold_the_curve():
    # an event: the strain steps back a little; the values it brings stay at the strain reached
    strain, values = np.array([0.0, 0.002, 0.0019, 0.003]), np.array([0.0, 2.0, 5.0, 3.0])
    curve = on_strain_grid(strain, values, np.linspace(0.0, 0.003, 7))
    assert np.all(np.isfinite(curve)) and curve[0] == 0.0 and curve[-1] == 3.0
