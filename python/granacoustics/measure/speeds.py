"""Pulse speed from per-grain arrival times, and what is derived from it:
the losses of Table 2 and the anisotropy of Eq. 12 (paper Sec. 4.2, 4.4, 5.1)."""

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count, check_number


def strip_arrivals(x, arrival_times, strips, rank=3, x_range=None):
    """The `rank`-th smallest arrival time in each of `strips` vertical strips of
    equal width (Sec. 4.2): the front, not the coda behind it.

    The strips divide [min x, max x], or x_range = (lo, hi) with the grains
    outside it dropped (the paper fits only the right half for stiff grains,
    Sec. 4.6). NaN arrival times are ignored; strips with fewer than `rank`
    timed grains are dropped. Returns (strip centres, times).
    """
    x = np.asarray(x, dtype=float)
    t = np.asarray(arrival_times, dtype=float)
    if x.ndim != 1 or t.shape != x.shape or len(x) == 0:
        raise ParameterError(f"x {x.shape} and arrival_times {t.shape}: must be the same non-empty (N,) shape")
    strips = check_count("strips", strips, low=1)
    rank = check_count("rank", rank, low=1)
    if x_range is None:
        lo, hi = float(x.min()), float(x.max())
    else:
        lo, hi = x_range
        lo = check_number("x_range[0]", lo)
        hi = check_number("x_range[1]", hi, low=lo, low_open=True)
    if not hi > lo:
        raise ParameterError(f"the grains span x = {lo:g} to {hi:g}: must be a range of non-zero width")
    keep = (x >= lo) & (x <= hi) & ~np.isnan(t)
    width = (hi - lo) / strips
    strip = np.minimum(((x[keep] - lo) / width).astype(int), strips - 1)  # x = hi in the last strip
    order = np.lexsort((t[keep], strip))  # by strip, then by time
    strip, t = strip[order], t[keep][order]
    found, first, count = np.unique(strip, return_index=True, return_counts=True)
    full = count >= rank
    return lo + (found[full] + 0.5) * width, t[first[full] + rank - 1]


def strips_across(positions, diameters):
    """As many vertical strips as grains across the packing (Sec. 4.2), at least 3."""
    width = np.ptp(np.asarray(positions, dtype=float)[:, 0])
    return max(3, round(width / np.mean(diameters)))


def pulse_speed(x, arrival_times, strips, rank=3, x_range=None, v_a=1.0):
    """Pulse speed in units of v_a (Eq. 8) and its standard error, from the
    strip times of strip_arrivals (Sec. 4.2).

    The paper uses as many strips as grains across the packing: the caller
    chooses `strips`, e.g. round(width / mean diameter). The fit is t = a + b x
    (the time is the noisy variable), the speed 1/|b|.
    """
    v_a = check_number("v_a", v_a, low=0.0, low_open=True)
    centres, times = strip_arrivals(x, arrival_times, strips, rank, x_range)
    if len(centres) < 3:
        raise ParameterError(
            f"{len(centres)} strips hold at least rank = {rank} timed grains: must be >= 3 "
            "for a fit with an uncertainty"
        )
    (slope, _), cov = np.polyfit(centres, times, 1, cov=True)
    return float(1.0 / abs(slope) / v_a), float(np.sqrt(cov[0, 0]) / slope**2 / v_a)


def centre_front_speeds(positions, arrival_times, band, strips, rank=3):
    """Speeds of the front from a grain near the centre along x and along y (Sec. 2.3,
    Fig. 2): the grains within `band` of the horizontal (vertical) line through the
    source, the earliest grain, by the strip method on their distance from it.
    Returns ((c_x, error), (c_y, error))."""
    positions = np.asarray(positions, dtype=float)
    arrival_times = np.asarray(arrival_times, dtype=float)
    if np.all(np.isnan(arrival_times)):
        raise ParameterError("arrival_times: all NaN, no grain moved: the disturbance reached no grain")
    source = positions[np.nanargmin(arrival_times)]
    distance_x, distance_y = np.abs(positions - source).T
    along_x, along_y = distance_y < band, distance_x < band
    return (
        pulse_speed(distance_x[along_x], arrival_times[along_x], strips, rank),
        pulse_speed(distance_y[along_y], arrival_times[along_y], strips, rank),
    )


def speed_losses(undeformed, non_sliding, static, deforming):
    """Relative losses of sound speed of Table 2, as fractions of the
    undeformed speed c0, from the speeds of the four experiments of Sec. 4.4.

    Each argument is a speed, or an array of them (e.g. one per sign of p_a); a NaN
    speed (not measured) gives NaN losses. The three processes add up to the total.
    """
    c0, non_sliding, static, deforming = np.broadcast_arrays(
        *(np.asarray(c, dtype=float) for c in (undeformed, non_sliding, static, deforming))
    )
    if np.any(c0 <= 0.0):
        raise ParameterError(f"undeformed = {undeformed!r}: must be > 0")
    return {
        "loss_of_contacts": (non_sliding - c0) / c0,
        "sliding_contacts": (static - non_sliding) / c0,
        "strain_rate": (deforming - static) / c0,
        "total": (deforming - c0) / c0,
    }


def anisotropy(c1, c2):
    """Anisotropy of the sound speed; c1 along the first principal stress, c2 across it
    (NaN where either is NaN: not measured)."""
    c1, c2 = np.asarray(c1, dtype=float), np.asarray(c2, dtype=float)
    for name, c in (("c1", c1), ("c2", c2)):
        if np.any(c <= 0.0):
            raise ParameterError(f"{name} = {c!r}: must be > 0")
    return 2.0 * (c1 - c2) / (c1 + c2)  # Eq. 12
