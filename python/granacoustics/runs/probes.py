"""The signals that probe a replayed packing (paper Sec. 2.2, 2.3, 5.3).

A pressure signal is the right wall's pressure as a LAMMPS equal-style
expression, p(t) = p* [1 + f(t)] (Eq. 1); adding a shape is one function.
"""

import math
from dataclasses import dataclass

from ..engine.tokens import Expression
from ..errors import ParameterError
from ..model.params import check_number

KINDS = ("none", "delta", "wavelet", "radius")


@dataclass(frozen=True)
class Signal:
    """kind: "none" (the reference), "delta" (impulse p_a p* L t* in the first step),
    "wavelet" (Eq. 14, width in t_a, centred `delay` widths after the start), or
    "radius" (the grain nearest the centre grows by the factor 1 + amplitude)."""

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
