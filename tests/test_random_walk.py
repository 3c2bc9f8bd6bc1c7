"""The random walk with a fence (Sec. 3.3, Fig. 6) against exact statements and
an independent computation of the walkers' probability distribution."""

import math

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.measure.random_walk import fence_walk


def fence_probability(steps, drift, spread, fence, pulse, pulse_factor, h=0.005, bottom=-40.0):
    """Probability that a walker is at the fence after each step, from its
    distribution: an atom at the fence and the masses of cells of width h below
    it, each taken as spread evenly across its cell. A step carries a mass by a
    uniform offset in [drift - s, drift + s]; what lands beyond the fence joins
    the atom."""
    cells = round((fence - bottom) / h)  # cell k: [bottom + k h, bottom + (k + 1) h)
    mass = np.zeros(cells)
    point, weight = round(-bottom / h), 1.0  # all walkers at x = 0, the lower edge of a cell
    at_fence = []
    for t in range(steps):
        s = spread * (pulse_factor if pulse[0] <= t < pulse[1] else 1.0)
        a = drift - s
        z = h * np.arange(math.floor(a / h) - 1, math.ceil((drift + s) / h) + 2)  # n h across a step's range
        cdf = np.clip((z - a) / (2 * s), 0.0, 1.0)  # of a step
        integral = np.where(z < a, 0.0, np.where(z <= drift + s, (z - a) ** 2 / (4 * s), z - drift))  # of the cdf
        # into the cell n above: from a mass at a cell's lower edge, from a mass spread across a cell
        from_point = np.diff(cdf)[1:]
        from_cell = np.diff(integral[1:] - integral[:-1]) / h
        first = round(z[1] / h)  # n of the first entry of both
        moved = np.concatenate([np.convolve(mass, from_cell), weight * from_point])
        index = np.concatenate([np.arange(cells + len(from_cell) - 1), point + np.arange(len(from_point))]) + first
        assert moved[index < 0].sum() < 1e-12, "walkers below the bottom of the grid"
        inside = (index >= 0) & (index < cells)
        mass = np.bincount(index[inside], moved[inside], minlength=cells)
        point, weight = cells, moved[index >= cells].sum()  # the atom, at the upper edge of the last cell
        at_fence.append(weight)
    return np.array(at_fence)


def test_the_reference_distribution_converges():
    # second order in h: halving h changes the probabilities by much less than the walk's noise
    coarse = fence_probability(150, 0.1, 0.2, 1.0, (50, 60), 10.0, h=0.01)
    fine = fence_probability(150, 0.1, 0.2, 1.0, (50, 60), 10.0, h=0.005)
    assert np.max(np.abs(coarse - fine)) < 1e-3


def test_no_walker_reaches_the_fence_before_it_can():
    for drift, spread, fence in ((0.1, 0.2, 1.0), (0.05, 0.3, 2.0)):
        t, fraction = fence_walk(walkers=10_000, drift=drift, spread=spread, fence=fence)
        too_early = t < fence / (drift + spread)  # the longest steps have not got there yet
        assert np.count_nonzero(too_early) >= 3
        assert np.all(fraction[too_early] == 0.0)
        assert fraction.max() > 0.1  # and they do get there


@pytest.mark.parametrize("drift, spread", [(0.1, 0.2), (0.0, 0.2), (-0.05, 0.1)])
def test_a_walker_at_the_fence_stays_with_the_probability_of_a_positive_step(drift, spread):
    # a fence at x = 0: every walker starts on it
    walkers = 100_000
    _, fraction = fence_walk(walkers=walkers, steps=1, drift=drift, spread=spread, fence=0.0)
    stay = (drift + spread) / (2 * spread)  # 0.75 for (0.1, 0.2)
    assert abs(fraction[0] - stay) <= 5 * math.sqrt(stay * (1 - stay) / walkers)


@pytest.mark.parametrize("drift, spread, pulse, pulse_factor", [(0.1, 0.2, (50, 60), 10.0), (0.05, 0.3, (30, 35), 4.0)])
def test_the_fraction_at_the_fence_follows_the_walkers_distribution(drift, spread, pulse, pulse_factor):
    walkers = 20_000
    t, fraction = fence_walk(walkers=walkers, drift=drift, spread=spread, pulse=pulse, pulse_factor=pulse_factor)
    p = fence_probability(len(t), drift, spread, 1.0, pulse, pulse_factor)
    # the walkers are independent: the fraction is binomial about p (1e-3 for where p is nearly 0 or 1)
    assert np.all(np.abs(fraction - p) <= 5 * np.sqrt(p * (1 - p) / walkers) + 1e-3)


def test_a_pulse_knocks_walkers_off_the_fence_and_they_come_back():
    """The shape of Fig. 6: 1000 walkers, the spread ten times larger for 50 <= t < 60."""
    t, fraction = fence_walk()
    before = fraction[(t > 40) & (t <= 50)].mean()
    assert 0.6 < before < 0.75  # below the probability of staying on the fence
    dropped = fraction[(t > 50) & (t <= 70)].min()
    assert dropped < 0.5 * before
    recovering = fraction[(t > 70) & (t <= 90)].mean()
    assert dropped < recovering < fraction[t > 140].mean()
    assert fraction[t > 140].mean() > 0.9 * before
    # the pulse starts with the step taken at t = 50: until then, the walk without one
    _, unpulsed = fence_walk(pulse=(0, 0))
    assert np.array_equal(fraction[t <= 50], unpulsed[t <= 50])
    assert fraction[t == 51] < unpulsed[t == 51]


def test_the_walk_is_seeded():
    assert np.array_equal(fence_walk(seed=7)[1], fence_walk(seed=7)[1])
    assert not np.array_equal(fence_walk(seed=7)[1], fence_walk(seed=8)[1])


@pytest.mark.parametrize(
    "name, value",
    [
        ("spread", 0.0),
        ("spread", -0.2),
        ("walkers", 0),
        ("walkers", 10**6 + 1),  # a walk's cost goes as walkers x steps
        ("steps", 10**4 + 1),
        ("steps", 1.5),
        ("fence", -1.0),
        ("pulse_factor", 0.0),
        ("seed", -1),
    ],
)
def test_bad_parameters_are_named(name, value):
    with pytest.raises(ParameterError, match=name):
        fence_walk(**{name: value})


@pytest.mark.parametrize("pulse, name", [((60, 50), r"pulse\[1\]"), ((-1, 10), r"pulse\[0\]"), ((50,), "pulse")])
def test_a_pulse_must_start_before_it_ends(pulse, name):
    with pytest.raises(ParameterError, match=name):
        fence_walk(pulse=pulse)
