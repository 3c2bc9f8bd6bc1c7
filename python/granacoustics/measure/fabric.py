"""The contact network: orientations of contacts and of sliding contacts
(paper Sec. 4.5, Fig. 12). Arrays in, arrays out, one entry per contact."""

import math

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count, check_number


def contact_angles(dx, dy):
    """Angle theta of the line of centres with the x axis, in [-pi/2, pi/2):
    a contact has no direction, so (dx, dy) and (-dx, -dy) give the same angle."""
    theta = np.arctan2(np.asarray(dy, dtype=float), np.asarray(dx, dtype=float))  # (-pi, pi]
    # exact in floating point (Sterbenz), unlike a modulo, so theta never rounds up to pi/2
    theta = np.where(theta >= 0.5 * math.pi, theta - math.pi, theta)
    return np.where(theta < -0.5 * math.pi, theta + math.pi, theta)


def sliding_mask(normal_force, tangential_force, mu, tolerance=1e-9):
    """True for a contact at the Coulomb cap |F_t| = mu |F_n| (Eq. 5 at equality),
    to a relative `tolerance` (the default of the plugin's fix sliding/contacts,
    so both count the same contacts). With mu = 0 nothing slides (no friction)."""
    mu = check_number("mu", mu, low=0.0)
    tolerance = check_number("tolerance", tolerance, low=0.0, high=1.0, high_open=True)
    f_n, f_t = np.broadcast_arrays(
        np.abs(np.asarray(normal_force, dtype=float)), np.abs(np.asarray(tangential_force, dtype=float))
    )
    return (f_t >= mu * f_n * (1.0 - tolerance)) & (mu > 0.0)


def _bins(angles, bins):
    """Angles as an array checked to lie in [-pi/2, pi/2), and the bin edges over that range."""
    angles = np.asarray(angles, dtype=float)
    bins = check_count("bins", bins, low=1)
    if not np.all((angles >= -0.5 * math.pi) & (angles < 0.5 * math.pi)):
        raise ParameterError("angles must lie in [-pi/2, pi/2) (see contact_angles)")
    return angles, np.linspace(-0.5 * math.pi, 0.5 * math.pi, bins + 1)


def orientation_histogram(angles, n_grains, bins=18):
    """Contacts per radian and per grain against theta (Fig. 12): (bin centres,
    density) over [-pi/2, pi/2).

    Each contact is counted once, so the density integrates to (number of
    contacts) / n_grains. Wall contacts must not be in `angles`: the caller
    excludes them, as the paper does.
    """
    n_grains = check_count("n_grains", n_grains, low=1)
    angles, edges = _bins(angles, bins)
    counts, _ = np.histogram(angles, edges)
    return 0.5 * (edges[:-1] + edges[1:]), counts / (np.diff(edges) * n_grains)


def sliding_fraction(angles, sliding, bins=18):
    """Fraction of the contacts that slide, against theta (Sec. 4.5): (bin
    centres, fraction) over [-pi/2, pi/2), NaN in an empty bin.

    sliding: a boolean per contact, e.g. from sliding_mask.
    """
    angles, edges = _bins(angles, bins)
    sliding = np.asarray(sliding, dtype=bool)
    if sliding.shape != angles.shape:
        raise ParameterError(f"sliding {sliding.shape} and angles {angles.shape}: must have the same shape")
    counts, _ = np.histogram(angles, edges)
    slides, _ = np.histogram(angles[sliding], edges)
    fraction = np.divide(slides, counts, out=np.full(len(counts), np.nan), where=counts > 0)
    return 0.5 * (edges[:-1] + edges[1:]), fraction


def _near(angles, centres, half_width):
    """(m, n) booleans: angle j within `half_width` of centre i, on the circle of period pi
    (a contact has no direction, so pi/2 and -pi/2 are one)."""
    half_width = check_number("half_width", half_width, low=0.0, low_open=True, high=0.5 * math.pi)
    offset = np.abs((angles[None, :] - np.ravel(centres)[:, None] + 0.5 * math.pi) % math.pi - 0.5 * math.pi)
    return offset <= half_width


def sliding_fraction_near(angles, sliding, centres, half_width=math.pi / 16):
    """Fraction of the contacts within `half_width` of each orientation of `centres`
    that slide (the paper's statements of Sec. 4.5 are of this kind: about half near
    theta = 0): an array like `centres`, NaN where no contact lies. Orientations are
    taken modulo pi (a contact has no direction), so pi/2 and -pi/2 are one.

    angles: (n,) from contact_angles; sliding: (n,) booleans; centres: (m,) radians.
    """
    angles, _ = _bins(angles, 1)
    sliding = np.asarray(sliding, dtype=bool)
    if sliding.shape != angles.shape:
        raise ParameterError(f"sliding {sliding.shape} and angles {angles.shape}: must have the same shape")
    centres = np.asarray(centres, dtype=float)
    near = _near(angles, centres, half_width)
    counts = near.sum(axis=1)
    slides = (near & sliding[None, :]).sum(axis=1)
    fraction = np.divide(slides, counts, out=np.full(len(counts), np.nan), where=counts > 0)
    return fraction.reshape(centres.shape)


def orientation_density_near(angles, n_grains, centres, half_width=math.pi / 16):
    """Contacts per radian and per grain within `half_width` of each orientation of
    `centres` (Fig. 12's density, averaged over the window; orientations modulo pi): an
    array like `centres`. Give the angles of the sliding contacts alone for Fig. 12's
    diamonds. angles: (n,) from contact_angles, wall contacts excluded; centres: (m,) radians.
    """
    n_grains = check_count("n_grains", n_grains, low=1)
    angles, _ = _bins(angles, 1)
    centres = np.asarray(centres, dtype=float)
    counts = _near(angles, centres, half_width).sum(axis=1)
    return (counts / (2.0 * half_width * n_grains)).reshape(centres.shape)
