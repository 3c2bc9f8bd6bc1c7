"""Contact orientations and sliding contacts on networks whose answer is known."""

import math

import numpy as np
import pytest

from granacoustics.errors import ParameterError
from granacoustics.measure.fabric import (
    contact_angles,
    orientation_density_near,
    orientation_histogram,
    sliding_fraction,
    sliding_fraction_near,
    sliding_mask,
)
from granacoustics.runs.network import contact_network
from granacoustics.runs.verify import triangular_lattice


def test_contact_angles_fold_into_half_a_turn():
    rng = np.random.default_rng(0)
    dx, dy = rng.normal(size=(2, 1000))
    theta = contact_angles(dx, dy)
    assert np.all((theta >= -0.5 * math.pi) & (theta < 0.5 * math.pi))
    assert contact_angles(-dx, -dy) == pytest.approx(theta, abs=1e-12)
    assert np.tan(theta) == pytest.approx(dy / dx)
    # horizontal and vertical, both ways round; pi/2 is folded onto -pi/2
    assert contact_angles([1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]) == pytest.approx(
        [0.0, 0.0, -0.5 * math.pi, -0.5 * math.pi]
    )


def test_isotropic_contacts_give_a_flat_density():
    rng = np.random.default_rng(1)
    n_contacts, n_grains = 180_000, 50_000
    dx, dy = rng.normal(size=(2, n_contacts))  # isotropic directions
    centres, density = orientation_histogram(contact_angles(dx, dy), n_grains)
    assert centres == pytest.approx(np.linspace(-85.0, 85.0, 18) * math.pi / 180.0)
    flat = n_contacts / (math.pi * n_grains)
    # 10,000 contacts per bin: Poisson scatter of 1 %
    assert density == pytest.approx(np.full(18, flat), rel=0.05)
    assert np.sum(density) * math.pi / 18 == pytest.approx(n_contacts / n_grains, rel=1e-12)


def test_triangular_lattice_has_three_bond_directions():
    spacing = 1.0
    positions, box = triangular_lattice(10, 6, spacing)
    size = np.array([hi - lo for lo, hi in box])
    i, j = np.triu_indices(len(positions), k=1)
    d = positions[j] - positions[i]
    d -= size * np.round(d / size)  # periodic: every grain has its six neighbours
    bonds = np.abs(np.hypot(*d.T) - spacing) < 1e-9
    assert np.count_nonzero(bonds) == 3 * len(positions)
    # 20 degree bins: 0, 60 and -60 (= 120) degrees fall in the middle of bins 4, 7 and 1
    _, density = orientation_histogram(contact_angles(*d[bonds].T), len(positions), bins=9)
    expected = np.zeros(9)
    expected[[1, 4, 7]] = 1.0 / (math.pi / 9)  # one bond per grain in each direction
    assert density == pytest.approx(expected)


def test_sliding_mask_by_hand():
    f_n = np.array([1.0, 1.0, -2.0, 1.0, 1.0, 0.0])
    f_t = np.array([0.2, -0.2, 0.4, 0.19, 0.2 * (1 - 1e-7), 0.0])
    assert list(sliding_mask(f_n, f_t, 0.2, tolerance=1e-6)) == [True, True, True, False, True, True]
    # the default tolerance (fix sliding/contacts') rejects the contact 1e-7 below its cap
    assert list(sliding_mask(f_n, f_t, 0.2)) == [True, True, True, False, False, True]
    assert not np.any(sliding_mask(f_n, f_t, 0.0))  # no friction, nothing slides
    with pytest.raises(ParameterError, match="mu"):
        sliding_mask(f_n, f_t, -0.1)
    with pytest.raises(ParameterError, match="tolerance"):
        sliding_mask(f_n, f_t, 0.2, tolerance=1.0)


def test_sliding_fraction_by_hand():
    # bins of 60 degrees: [-90, -30), [-30, 30), [30, 90)
    angles = np.radians([-80.0, -50.0, -40.0, 0.0, 10.0, 20.0, 25.0])
    sliding = [True, False, False, True, True, False, True]
    centres, fraction = sliding_fraction(angles, sliding, bins=3)
    assert centres == pytest.approx(np.radians([-60.0, 0.0, 60.0]))
    assert fraction[:2] == pytest.approx([1.0 / 3.0, 3.0 / 4.0])
    assert np.isnan(fraction[2])  # no contacts


def test_sliding_fraction_near_an_orientation_by_hand():
    # near 0: -10, 5 (one slides); near 45: 40 (slides); near 90 = -90: 85 and -88 (one slides)
    angles = np.radians([-88.0, -10.0, 5.0, 40.0, 62.0, 85.0])
    sliding = [True, False, True, True, True, False]
    centres = np.radians([0.0, 45.0, -45.0, 90.0, -90.0])
    fraction = sliding_fraction_near(angles, sliding, centres, half_width=math.radians(11.25))
    assert fraction[:2] == pytest.approx([0.5, 1.0]) and np.isnan(fraction[2])
    assert fraction[3] == fraction[4] == pytest.approx(0.5)  # a contact has no direction
    # centred on the bins of sliding_fraction with their half width (no angle on an edge): the same
    bins = np.linspace(-90.0, 90.0, 7)[:-1] + 15.0
    _, by_bins = sliding_fraction(angles, sliding, bins=6)
    assert np.allclose(
        sliding_fraction_near(angles, sliding, np.radians(bins), math.radians(15.0)), by_bins, equal_nan=True
    )
    with pytest.raises(ParameterError, match="half_width"):
        sliding_fraction_near(angles, sliding, [0.0], half_width=0.0)


def test_histograms_reject_bad_input():
    with pytest.raises(ParameterError, match="angles"):
        orientation_histogram([0.5 * math.pi], 10)
    with pytest.raises(ParameterError, match="n_grains"):
        orientation_histogram([0.0], 0)
    with pytest.raises(ParameterError, match="bins"):
        sliding_fraction([0.0], [True], bins=0)
    with pytest.raises(ParameterError, match="sliding"):
        sliding_fraction([0.0, 0.1], [True])


def test_the_network_counts_sliding_contacts_as_the_run_does(compression_run):
    # the network's contacts are read where fix sliding/contacts counts M_s (right after a
    # step's forces), so its sliding contacts are the run's own M_s of that step
    network = contact_network(compression_run, checkpoint="ckpt_00003")
    assert network["sliding"].sum() == network["sliding_contacts"] > 0
    # read where they are counted, the forces say the same: each sliding contact at its cap
    assert np.array_equal(sliding_mask(network["normal_force"], network["tangential_force"], 0.2), network["sliding"])
    assert len(network["dx"]) > network["n_grains"]  # a packing: more contacts than grains


def test_the_density_near_an_orientation_is_flat_for_isotropic_contacts_and_counts_by_hand():
    rng = np.random.default_rng(2)
    n_contacts, n_grains = 400_000, 100_000
    angles = contact_angles(*rng.normal(size=(2, n_contacts)))
    centres = np.array([0.0, 0.25, -0.25, 0.5]) * math.pi
    # 50,000 contacts in each window of pi/8: Poisson scatter of 0.5 %
    flat = n_contacts / (math.pi * n_grains)
    assert orientation_density_near(angles, n_grains, centres) == pytest.approx(np.full(4, flat), rel=0.02)
    # by hand: two contacts within 10 degrees of pi/2 (one each side of the fold), one of 0
    angles = np.radians([-89.0, 85.0, 3.0, 40.0])
    density = orientation_density_near(angles, 2, np.radians([90.0, 0.0, -45.0]), half_width=math.radians(10.0))
    assert density == pytest.approx(np.array([2, 1, 0]) / (2 * math.radians(10.0) * 2))
    # the density over windows that tile the half turn adds up to the contacts per grain
    tiles = np.radians(np.arange(-80.0, 100.0, 20.0))
    total = np.sum(orientation_density_near(angles, 2, tiles, half_width=math.radians(10.0) - 1e-12))
    assert total * 2 * math.radians(10.0) == pytest.approx(len(angles) / 2)
    with pytest.raises(ParameterError, match="n_grains"):
        orientation_density_near(angles, 0, [0.0])
