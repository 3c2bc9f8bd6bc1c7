"""Scene parameters in the paper's units, validated before LAMMPS sees them.

Each dataclass checks its fields when it is made; a bad value raises
ParameterError naming the field and the range it must lie in.
"""

import math
from dataclasses import dataclass

from ..errors import ParameterError


def check_number(name, value, low=None, high=None, low_open=False, high_open=False):
    """Return `value` as a float if it lies in the interval, else raise ParameterError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{name} = {value!r}: must be a number")
    value = float(value)
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    interval = f"{'(' if low_open or low is None else '['}{lo}, {hi}{')' if high_open or high is None else ']'}"
    inside = math.isfinite(value)
    if inside and low is not None:
        inside = value > low if low_open else value >= low
    if inside and high is not None:
        inside = value < high if high_open else value <= high
    if not inside:
        raise ParameterError(f"{name} = {value!r}: must be in {interval}")
    return value


def check_count(name, value, low=1, high=None):
    """Return `value` if it is an integer >= low (and <= high), else raise ParameterError."""
    if isinstance(value, bool) or not isinstance(value, int) or value < low or (high is not None and value > high):
        bounds = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ParameterError(f"{name} = {value!r}: must be an integer {bounds}")
    return value


def check_list(name, values):
    """Return `values` as a tuple if it is a list or a tuple, else raise ParameterError (a
    lone number or string where a list belongs, e.g. `gammas = 0.001` in a TOML file)."""
    if not isinstance(values, (list, tuple)):
        raise ParameterError(f"{name} = {values!r}: must be a list")
    return tuple(values)


SLIP_RULES = ("lammps", "paper", "activation")


@dataclass(frozen=True)
class ContactParameters:
    """The grain contact law of Eqs. 3-5, dimensionless (paper Sec. 2.4)."""

    kn_over_p: float = 2000.0  # Kn / p*
    restitution: float = 0.92  # of a binary collision of two grains of the mean mass
    kt_over_kn: float = 0.5  # Kt / Kn
    gammat_over_gamman: float = 0.5  # gamma_t / gamma_n
    mu: float = 0.2  # friction ratio, Eq. 5
    timestep_fraction: float = 1.0 / 50.0  # dt / t_c of the stiffest (lightest) contact
    # what a sliding contact's spring becomes: "lammps", D_t = -(F_t + gamma_t v_t) / Kt (it
    # keeps the dashpot's share), "paper", D_t = -F_t / Kt (Sec. 2.4), or "activation": no
    # cap, D_t relaxes towards D_c = mu F_n / Kt over slip_time (Eq. 13)
    slip_rule: str = "lammps"
    slip_time: float = 0.0  # tau of Eq. 13, in t_a; > 0 with "activation", 0 otherwise

    def __post_init__(self):
        check_number("kn_over_p", self.kn_over_p, low=0.0, low_open=True)
        check_number("restitution", self.restitution, low=0.0, high=1.0, low_open=True)
        check_number("kt_over_kn", self.kt_over_kn, low=0.0)
        check_number("gammat_over_gamman", self.gammat_over_gamman, low=0.0)
        check_number("mu", self.mu, low=0.0)
        # the upper bound depends on the grains: units.contact_law checks it
        check_number("timestep_fraction", self.timestep_fraction, low=0.0, low_open=True)
        if self.slip_rule not in SLIP_RULES:
            raise ParameterError(f"slip_rule = {self.slip_rule!r}: must be one of {', '.join(SLIP_RULES)}")
        if self.slip_rule == "activation":
            check_number("slip_time", self.slip_time, low=0.0, low_open=True)
            check_number("kt_over_kn (with slip_rule = activation)", self.kt_over_kn, low=0.0, low_open=True)
        elif self.slip_time != 0.0:
            raise ParameterError(f'slip_time = {self.slip_time!r}: acts only with slip_rule = "activation"')


@dataclass(frozen=True)
class GrainParameters:
    """Polydisperse disks: diameters uniform in [d_mean (1 - w), d_mean (1 + w)]."""

    n_grains: int = 16 * 16
    polydispersity: float = 0.2  # w, the half width of the diameter distribution
    seed: int = 1

    def __post_init__(self):
        check_count("n_grains", self.n_grains, low=1)
        check_number("polydispersity", self.polydispersity, low=0.0, high=1.0, high_open=True)
        check_count("seed", self.seed, low=0)
