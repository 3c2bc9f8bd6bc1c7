"""The paper's figures of the biaxial test, from a run's time series (series.h5).

Functions take series (dicts of arrays, as read_series returns) and return
matplotlib figures; analysis/ scripts only read files and save figures.
"""

import matplotlib

matplotlib.use("Agg")  # figures go to files; no screen needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..measure.strain import stress_ratio  # noqa: E402


def stress_strain_figure(runs):
    """Fig. 1: (sigma_1 - sigma_2) / (sigma_1 + sigma_2) against |eps_yy|, one curve per run.

    runs: {label: series}, e.g. {"compression": ..., "extension": ...}.
    """
    fig, ax = plt.subplots(figsize=(5, 3.6), layout="constrained")
    for label, series in runs.items():
        ratio = stress_ratio(series["stress_xx_walls"], series["stress_yy_walls"])
        ax.plot(100 * np.abs(series["strain_yy"]), ratio, label=label)
    ax.set_xlabel(r"$|\varepsilon_{yy}|$ (%)")
    ax.set_ylabel(r"$(\sigma_1 - \sigma_2)/(\sigma_1 + \sigma_2)$")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend()
    ax.set_title("stress-strain (Fig. 1)")
    return fig


def sliding_figure(runs):
    """Fig. 3: the number of sliding contacts M_s against |eps_yy|."""
    fig, ax = plt.subplots(figsize=(5, 3.6), layout="constrained")
    for label, series in runs.items():
        ax.plot(100 * np.abs(series["strain_yy"]), series["sliding_contacts"], label=label, lw=0.8)
    ax.set_xlabel(r"$|\varepsilon_{yy}|$ (%)")
    ax.set_ylabel(r"sliding contacts $M_s$")
    ax.set_xlim(left=0)
    ax.legend()
    ax.set_title("sliding contacts (Fig. 3)")
    return fig


def largest_event(series, width):
    """(start, stop) row indices of a window of `width` rows around the largest
    burst of kinetic energy, the mark of a rearrangement (Fig. 4)."""
    energy = series["kinetic_translation"] + series["kinetic_rotation"]
    peak = int(np.argmax(energy[1:])) + 1  # row 0 is the packing at rest
    start = max(0, peak - width // 2)
    return start, min(len(energy), start + width)


def event_figure(series, width=200):
    """Fig. 4: M_s and the kinetic energy E around the largest event, against |eps_yy|."""
    start, stop = largest_event(series, width)
    strain = 100 * np.abs(series["strain_yy"][start:stop])
    energy = (series["kinetic_translation"] + series["kinetic_rotation"])[start:stop]
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(5, 4.5), layout="constrained")
    top.plot(strain, series["sliding_contacts"][start:stop], color="C0")
    top.set_ylabel(r"$M_s$")
    bottom.semilogy(strain, energy, color="C3")
    bottom.set_ylabel(r"$E$ ($E_*$)")
    bottom.set_xlabel(r"$|\varepsilon_{yy}|$ (%)")
    top.set_title("an event: sliding contacts and kinetic energy (Fig. 4)")
    return fig
