"""Signal measurements on recorded series: arrays in, arrays out."""

import numpy as np


def peak_times(times, signals):
    """Time of the maximum of |signal| in each column of `signals` (shape (T, K)),
    refined by the parabola through the largest sample and its two neighbours.

    `times` must be evenly spaced.
    """
    times = np.asarray(times, dtype=float)
    magnitude = np.abs(np.asarray(signals, dtype=float))
    if magnitude.ndim == 1:
        magnitude = magnitude[:, None]
    k = np.clip(np.argmax(magnitude, axis=0), 1, len(times) - 2)
    columns = np.arange(magnitude.shape[1])
    before, peak, after = magnitude[k - 1, columns], magnitude[k, columns], magnitude[k + 1, columns]
    curvature = before - 2.0 * peak + after
    shift = np.divide(0.5 * (before - after), curvature, out=np.zeros_like(peak), where=curvature != 0)
    return times[k] + shift * (times[1] - times[0])


def front_speed(positions, arrival_times):
    """Speed of a front from its arrival times: least-squares slope of position
    against time, and the slope's standard error."""
    (slope, _), cov = np.polyfit(np.asarray(arrival_times), np.asarray(positions), 1, cov=True)
    return float(slope), float(np.sqrt(cov[0, 0]))
