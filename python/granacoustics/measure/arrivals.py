"""Arrival times of a disturbance at each grain, and the grey maps that show
them (paper Sec. 2.3, 4.1): arrays in, arrays out."""

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count, check_number
from .signals import peak_times


def _record(times, signals, name, samples):
    """times (T,) and signals (T, N) as float arrays, T >= samples, or ParameterError."""
    times = np.asarray(times, dtype=float)
    signals = np.asarray(signals, dtype=float)
    if signals.ndim != 2 or times.shape != (signals.shape[0],) or len(times) < samples:
        raise ParameterError(
            f"{name} has shape {signals.shape} and times {times.shape}: must be (T, N) and (T,) with T >= {samples}"
        )
    return times, signals


def threshold_arrival_times(times, speed, fraction=0.1):
    """Per grain, the first time |v| reaches `fraction` of its maximum over the
    record (Sec. 2.3), interpolated linearly between the two samples that
    bracket the crossing; NaN for a grain that never moves.

    speed: (T, N), |v| of each grain at each of the times (T,).
    """
    times, speed = _record(times, speed, "speed", 2)
    check_number("fraction", fraction, low=0.0, high=1.0, low_open=True)
    if np.any(speed < 0.0):
        raise ParameterError("speed has negative values: must be |v| >= 0")
    threshold = fraction * speed.max(axis=0)
    k = np.argmax(speed >= threshold, axis=0)  # first sample at or above the threshold
    grains = np.arange(speed.shape[1])
    before = np.maximum(k - 1, 0)
    low, high = speed[before, grains], speed[k, grains]
    # k = 0: already above at the first sample, no bracket to interpolate in
    share = np.divide(threshold - low, high - low, out=np.zeros_like(low), where=k > 0)
    arrival = times[before] + share * (times[k] - times[before])
    arrival[threshold == 0.0] = np.nan
    return arrival


def peak_arrival_times(times, vx):
    """Per grain, the time of the maximum of |v_x| (Sec. 4.1), between samples;
    NaN for a grain that never moves.

    vx: (T, N), the x velocity of each grain at each of the times (T,), evenly spaced.
    """
    times, vx = _record(times, vx, "vx", 3)
    arrival = peak_times(times, vx)
    arrival[~np.any(vx != 0.0, axis=0)] = np.nan  # else the first sample would pass for an arrival
    return arrival


def grey_levels(arrival_times, duration, passes):
    """Grey level in [0, 1) of each grain: white to black `passes` times over
    the record (Figs. 2, 8); NaN stays NaN."""
    duration = check_number("duration", duration, low=0.0, low_open=True)
    passes = check_count("passes", passes, low=1)
    scaled = passes * np.asarray(arrival_times, dtype=float) / duration  # J tau, tau = t / t_f
    return scaled - np.floor(scaled)  # Eq. 2


def centre_arrival_times(times, velocity):
    """The paper's rule for a disturbance from the centre grain (Sec. 2.3): |v| at 10 %
    of its maximum; velocity (T, N, 2), the perturbed velocity."""
    return threshold_arrival_times(times, np.linalg.norm(velocity, axis=2))


def pulse_arrival_times(times, velocity):
    """The paper's rule for a pulse from the right wall (Sec. 4.1): the maximum of |v_x|;
    velocity (T, N, 2), the perturbed velocity."""
    return peak_arrival_times(times, velocity[:, :, 0])
