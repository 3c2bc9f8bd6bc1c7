"""The paper's figures of replays (Figs. 2, 5-15): arrays in, matplotlib figures out.

Times are in t_a, speeds in v_a, amplitudes p_a on a log axis with both signs
told apart (filled markers p_a > 0, open markers p_a < 0), as in the paper.
"""

import matplotlib

matplotlib.use("Agg")  # figures go to files; no screen needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402


def amplitude_label(p_a):
    """p_a in the paper's notation: 10^-9, -2 x 10^-6 (mathtext)."""
    if p_a == 0:
        return "0"
    exponent = int(np.floor(np.log10(abs(p_a)) + 1e-12))
    mantissa = p_a / 10.0**exponent
    if np.isclose(abs(mantissa), 1.0):
        return f"{'-' if p_a < 0 else ''}10^{{{exponent}}}"
    return rf"{mantissa:g} \times 10^{{{exponent}}}"


def grain_map_figure(panels, title, passes):
    """Figs. 2 and 8: every grain drawn at its place, its grey level from its arrival
    time (Eq. 2, `passes` white-to-black passes); grains the signal never reached in
    red. panels: {label: (positions, diameters, grey)}."""
    fig, axes = plt.subplots(1, len(panels), figsize=(3.4 * len(panels), 4.0), layout="constrained", squeeze=False)
    greys = plt.get_cmap("Greys").with_extremes(bad="tab:red")
    for ax, (label, (positions, diameters, grey)) in zip(axes[0], panels.items()):
        disks = EllipseCollection(
            diameters,
            diameters,
            0.0,
            units="xy",
            offsets=positions,
            offset_transform=ax.transData,
            cmap=greys,
            edgecolors="none",
        )
        disks.set_array(np.ma.masked_invalid(grey))
        disks.set_clim(0.0, 1.0)
        ax.add_collection(disks)
        ax.set_xlim(positions[:, 0].min() - diameters.max(), positions[:, 0].max() + diameters.max())
        ax.set_ylim(positions[:, 1].min() - diameters.max(), positions[:, 1].max() + diameters.max())
        ax.set_aspect("equal")
        ax.set_xlabel(r"$x$ ($L_*$)")
        ax.set_ylabel(r"$y$ ($L_*$)")
        ax.set_title(label, fontsize=10)
    bar = fig.colorbar(disks, ax=axes[0], shrink=0.8, pad=0.02)
    bar.set_label(f"grey level (Eq. 2): arrival time, {passes} passes white to black", fontsize=8)
    fig.legend(handles=[Patch(color="tab:red", label="not reached")], loc="outside lower center", fontsize=8)
    fig.suptitle(title)
    return fig


def perturbed_velocity_figure(columns, title):
    """Fig. 7: v_x of the perturbed velocity against time for a few grains.
    columns: {label: (times, {row label: v_x / v_a})}; one scale for all panels."""
    rows = list(next(iter(columns.values()))[1])
    fig, axes = plt.subplots(
        len(rows),
        len(columns),
        sharex=True,
        sharey=True,
        squeeze=False,
        figsize=(3.2 * len(columns), 1.7 * len(rows)),
        layout="constrained",
    )
    for j, (label, (times, series)) in enumerate(columns.items()):
        axes[0, j].set_title(label, fontsize=10)
        for i, row in enumerate(rows):
            axes[i, j].plot(times, series[row], lw=0.8)
            axes[i, j].axhline(0.0, color="0.7", lw=0.5)
            axes[-1, j].set_xlabel(r"$t$ ($t_a$)")
            if j == 0:
                axes[i, 0].set_ylabel(f"{row}\n" + r"$v_x$ ($v_a$)")
    fig.suptitle(title)
    return fig


def arrival_strips_figure(panels, title):
    """Fig. 9: above, every grain's arrival time against x; below, the third smallest
    arrival time of each vertical strip and the fit whose slope gives the speed.
    panels: {label: (x, arrivals, strip_x, strip_t, speed)}, speed in v_a."""
    fig, axes = plt.subplots(
        2, len(panels), sharex=True, squeeze=False, figsize=(3.6 * len(panels), 5), layout="constrained"
    )
    for j, (label, (x, arrivals, strip_x, strip_t, speed)) in enumerate(panels.items()):
        axes[0, j].plot(x, arrivals, ".", ms=1.5, color="k")
        axes[0, j].set_title(label, fontsize=10)
        axes[1, j].plot(strip_x, strip_t, "o", ms=3, mfc="none")
        fit = np.polyfit(strip_x, strip_t, 1)
        axes[1, j].plot(strip_x, np.polyval(fit, strip_x), "-", label=rf"$c = {speed:.3f}\,v_a$")
        axes[1, j].legend()
        axes[1, j].set_xlabel(r"$x$ ($L_*$)")
    axes[0, 0].set_ylabel(r"time of max $|v_x|$ ($t_a$)")
    axes[1, 0].set_ylabel(r"3rd smallest per strip ($t_a$)")
    fig.suptitle(title)
    return fig


def speed_figure(curves, title, ylabel=r"pulse speed $c$ ($v_a$)"):
    """Figs. 10, 11, 13, 14, 15: speed against |p_a|; curves: {label: {p_a: (c, error)}}."""
    fig, ax = plt.subplots(figsize=(5.5, 4.6), layout="constrained")
    for k, (label, speeds) in enumerate(curves.items()):
        colour, marker = f"C{k % 10}", "osD^v<>p*h"[k % 10]
        for sign, fill in ((1, colour), (-1, "none")):
            amplitudes = sorted(a for a in speeds if np.sign(a) == sign)
            c, error = np.array([speeds[a] for a in amplitudes]).reshape(-1, 2).T
            ax.errorbar(
                np.abs(amplitudes),
                c,
                yerr=error,
                color=colour,
                marker=marker,
                mfc=fill,
                ms=5,
                lw=0.8,
                ls="-" if sign > 0 else "--",
                capsize=2,
                label=label if sign > 0 else None,
            )
    ax.set_xscale("log")
    ax.set_xlabel(r"$|p_a|$ (filled, solid: $p_a > 0$; open, dashed: $p_a < 0$)")
    ax.set_ylabel(ylabel)
    # below the axes: curves of many states fill the whole range of speeds
    fig.legend(loc="outside lower center", ncol=min(4, len(curves)), fontsize=8)
    fig.suptitle(title)
    return fig


def sliding_after_pulse_figure(curves, title):
    """Fig. 5: M_s after pulses; curves: {p_a: (t / t_a, M_s)}."""
    fig, ax = plt.subplots(figsize=(5.5, 3.8), layout="constrained")
    for p_a, (times, sliding) in sorted(curves.items()):
        ax.plot(times, sliding, lw=0.9, label=f"$p_a = {amplitude_label(p_a)}$")
    ax.set_xlabel(r"$t$ ($t_a$)")
    ax.set_ylabel(r"sliding contacts $M_s$")
    ax.legend(fontsize=8)
    ax.set_title(title)
    return fig


def random_walk_figure(steps, fraction, pulse, title):
    """Fig. 6: the fraction of walkers at the fence; the pulse shaded."""
    fig, ax = plt.subplots(figsize=(5.5, 3.5), layout="constrained")
    ax.plot(steps, fraction, lw=1.0)
    ax.axvspan(*pulse, color="0.9", label="pulse")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_xlabel("step $t$")
    ax.set_ylabel("fraction at the fence")
    ax.set_ylim(0.0, 1.0)
    ax.set_title(title)
    return fig


def orientation_figure(panels, title):
    """Fig. 12: contacts per radian per grain against the angle of the line of centres;
    panels: {label: (centres, all, sliding)}; circles all contacts, diamonds sliding."""
    fig, ax = plt.subplots(figsize=(5.5, 4), layout="constrained")
    for (label, (centres, every, sliding)), style in zip(panels.items(), ("-", "--", ":", "-.")):
        ax.plot(centres, every, "o" + style, mfc="none", color="C0", label=f"all, {label}")
        ax.plot(centres, sliding, "D" + style, mfc="none", color="C3", label=f"sliding, {label}")
    ax.set_xlabel(r"$\theta$ (rad; 0 horizontal, $\pm\pi/2$ vertical)")
    ax.set_ylabel("contacts per radian per grain")
    ax.set_xlim(-np.pi / 2, np.pi / 2)
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(title)
    return fig
