"""The signals that probe a replayed packing (paper Sec. 2.2, 2.3, 5.3).

A pressure signal is the right wall's pressure as a LAMMPS equal-style
expression, p(t) = p* [1 + f(t)] (Eq. 1); adding a shape is one function.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..engine.tokens import Expression
from ..errors import ParameterError
from ..model.params import check_number

KINDS = ("none", "delta", "wavelet", "radius")


@dataclass(frozen=True)
class Signal:
    """kind: "none" (the reference), "delta" (impulse p_a p* L t* in the first step),
    "wavelet" (Eq. 14, width in t_a, centred `delay` widths after the start), or
    "radius" (the grain nearest the centre with two contacts or more, centre_source_grain,
    grows by the factor 1 + amplitude)."""

    kind: str = "none"
    amplitude: float = 0.0  # p_a, or the relative radius change
    width: float = 1.0  # wavelet width, in t_a
    delay: float = 4.0  # wavelet centre, in widths after the start

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ParameterError(f"signal kind = {self.kind!r}: must be one of {', '.join(KINDS)}")
        check_number("signal amplitude", self.amplitude, low=-0.1, high=0.1)
        check_number("signal width", self.width, low=0.0, low_open=True)
        check_number("signal delay", self.delay, low=0.0)


# a grain with fewer grain contacts is a rattler, or held by one contact that carries no
# load: its growth would disturb nothing (the grain nearest the centre can be one)
SOURCE_CONTACTS = 2
# the grains nearest the centre among which the source is sought
SOURCE_CANDIDATES = 64


def centre_source_grain(positions, radii, walls):
    """Index of the grain nearest the centre of the box of walls among those that touch at
    least SOURCE_CONTACTS other grains (overlap: distance < r_i + r_j, as the contact law);
    the source of the "radius" signal (Sec. 2.3).

    positions: (N, 2); radii: (N,); walls: the positions of "left", "right", "bottom", "top".
    """
    positions, radii = np.asarray(positions, dtype=float), np.asarray(radii, dtype=float)
    centre = np.array([(walls["left"] + walls["right"]) / 2, (walls["bottom"] + walls["top"]) / 2])
    distance = np.linalg.norm(positions - centre, axis=1)
    nearest = np.argsort(distance)[:SOURCE_CANDIDATES]
    # the grains that can touch a candidate, and each candidate's distance to them
    around = np.nonzero(distance <= distance[nearest[-1]] + 2.0 * radii.max())[0]
    separation = np.linalg.norm(positions[nearest, None, :] - positions[None, around, :], axis=2)
    touching = (separation < radii[nearest, None] + radii[None, around]) & (nearest[:, None] != around[None, :])
    held = np.nonzero(touching.sum(axis=1) >= SOURCE_CONTACTS)[0]
    if len(held) == 0:
        raise ParameterError(
            f"signal radius: none of the {len(nearest)} grains nearest the centre touches {SOURCE_CONTACTS} others; "
            "the packing has no contact network there"
        )
    return int(nearest[held[0]])


def delta_pressure(p_star, p_a, t_star, pulse_step):
    """p* (1 + p_a t*/dt) during step `pulse_step`: the impulse p_a p* L t* in one step."""
    return Expression(f"{p_star!r}*(1+(step=={pulse_step})*{p_a!r}*{t_star!r}/dt)")


def wavelet_pressure(p_star, p_a, width, centre):
    """Eq. 14: p* [1 + p_a (3 - 6 tau^2 + tau^4) exp(-tau^2 / 2)], tau = (t - centre) / width."""
    tau = f"((time-{centre!r})/{width!r})"
    # LAMMPS reads -x^2 as (-x)^2: the exponent is written -0.5*x^2
    return Expression(f"{p_star!r}*(1+{p_a!r}*(3-6*{tau}^2+{tau}^4)*exp(-0.5*{tau}^2))")


def pressure(signal, p_star, t_star, t_a, start_step, start_time):
    """The right wall's pressure for a signal, in a replay that starts at a checkpoint."""
    if signal.kind == "delta" and signal.amplitude != 0.0:
        return delta_pressure(p_star, signal.amplitude, t_star, start_step + 1)
    if signal.kind == "wavelet" and signal.amplitude != 0.0:
        width = signal.width * t_a
        return wavelet_pressure(p_star, signal.amplitude, width, start_time + signal.delay * width)
    return p_star


def wavelet(tau):
    """The shape of Eq. 14 (for tests and figures)."""
    return (3 - 6 * tau**2 + tau**4) * math.exp(-(tau**2) / 2)
