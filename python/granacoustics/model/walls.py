"""The four walls of the biaxial box as the model sees them, and the paper's
soft absorbing wall (Sec. 2.7)."""

import math

from ..errors import ParameterError
from .params import check_count, check_number

SIDES = ("left", "right", "bottom", "top")
ABSORBING_RULES = ("longest_mode", "grain", "chain_impedance")


def absorbing_wall(kn, n_grains, mean_mass, rule="longest_mode"):
    """(stiffness, damping) of a soft absorbing wall (paper Sec. 2.7): stiffness Kn/sqrt(N).

    rule "longest_mode" (the default, the paper's): the packing's longest mode is
    its whole mass M = N m bouncing on the sqrt(N) grain-wall springs of one side;
    critical damping of that mode spread over those contacts is
    2 sqrt(k_w M / sqrt(N)) = 2 sqrt(Kn m) per contact.
    "grain": each grain-wall contact alone critically damped, 2 sqrt(k_w m).
    "chain_impedance": the impedance of a chain of grains, sqrt(Kn m), which
    absorbs a long wave arriving through a chain on a rigid dashpot.
    """
    check_number("kn", kn, low=0.0, low_open=True)
    check_number("mean_mass", mean_mass, low=0.0, low_open=True)
    check_count("n_grains", n_grains)
    stiffness = kn / math.sqrt(n_grains)
    damping = {
        "longest_mode": 2.0 * math.sqrt(kn * mean_mass),
        "grain": 2.0 * math.sqrt(stiffness * mean_mass),
        "chain_impedance": math.sqrt(kn * mean_mass),
    }
    if rule not in damping:
        raise ParameterError(f"rule = {rule!r}: must be one of {', '.join(ABSORBING_RULES)}")
    return stiffness, damping[rule]
