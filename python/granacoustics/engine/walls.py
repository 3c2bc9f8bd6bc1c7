"""The walls of the biaxial box (`fix wall/biaxial`) from Python.

A Wall holds one side's motion and contact law; `wall_fix_command` turns
four of them into the fix command; `wall_state` reads the fix's global
vector by name.
"""

import re
from dataclasses import dataclass

from ..errors import ParameterError
from ..model.params import SLIP_RULES, check_number
from ..model.walls import SIDES

# the fix's global vector: these values for each wall, walls in SIDES order; "lever"
# is the sum over the wall's contacts of (centre-to-wall distance) x F_n
QUANTITIES = ("position", "velocity", "force", "contacts", "lever")
MOTIONS = ("fixed", "velocity", "pressure")
_VARIABLE = re.compile(r"^v_[A-Za-z0-9_]+$")


@dataclass(frozen=True)
class Wall:
    """One wall: where it is, how it moves, how it touches the grains.

    value: the velocity (motion "velocity", along the axis) or the pressure
    (motion "pressure", force per length pushing into the box), a number or
    an equal-style variable reference "v_name".
    """

    side: str
    position: float
    kn: float
    gamman: float = 0.0
    motion: str = "fixed"
    value: float | str = 0.0
    mass: float = 0.0
    mu: float = 0.0
    kt: float = 0.0
    gammat: float = 0.0
    slip_rule: str = "lammps"  # of a sliding wall contact (mu > 0), as the grains' (model.params)
    slip_time: float = 0.0  # tau of slip_rule "activation", time units

    def __post_init__(self):
        if self.side not in SIDES:
            raise ParameterError(f"side = {self.side!r}: must be one of {', '.join(SIDES)}")
        if self.motion not in MOTIONS:
            raise ParameterError(f"{self.side} motion = {self.motion!r}: must be one of {', '.join(MOTIONS)}")
        check_number(f"{self.side} position", self.position)
        check_number(f"{self.side} kn", self.kn, low=0.0, low_open=True)
        for name in ("gamman", "mu", "kt", "gammat"):
            check_number(f"{self.side} {name}", getattr(self, name), low=0.0)
        if self.mu > 0.0:
            check_number(f"{self.side} kt (with mu > 0)", self.kt, low=0.0, low_open=True)
        if self.slip_rule not in SLIP_RULES:
            raise ParameterError(f"{self.side} slip_rule = {self.slip_rule!r}: must be one of {', '.join(SLIP_RULES)}")
        if isinstance(self.value, str):
            if not _VARIABLE.match(self.value):
                raise ParameterError(f"{self.side} value = {self.value!r}: must be a number or 'v_name'")
        else:
            check_number(f"{self.side} value", self.value)
        if self.motion == "pressure":
            check_number(f"{self.side} mass", self.mass, low=0.0, low_open=True)

    def tokens(self):
        motion = {
            "fixed": ("fixed",),
            "velocity": ("velocity", self.value),
            "pressure": ("pressure", self.value, "mass", self.mass),
        }[self.motion]
        contact = ("kn", self.kn, "gamman", self.gamman)
        if self.mu > 0.0:
            contact += ("mu", self.mu, "kt", self.kt, "gammat", self.gammat, "slip", self.slip_rule)
            contact += ("slip_time", self.slip_time) if self.slip_rule == "activation" else ()
        return (self.side, self.position, *motion, *contact)


def wall_fix_command(fix_id, group, walls):
    """`fix ID group wall/biaxial ...` as tokens, from one Wall per side."""
    by_side = {w.side: w for w in walls}
    missing = [s for s in SIDES if s not in by_side]
    if missing or len(walls) != len(SIDES):
        raise ParameterError(f"walls: need exactly one per side ({', '.join(SIDES)}), missing {missing}")
    return ("fix", fix_id, group, "wall/biaxial", *(t for side in SIDES for t in by_side[side].tokens()))


def wall_index(side, quantity):
    """1-based index of a wall quantity in the fix's global vector (f_ID[k] in a deck)."""
    return len(QUANTITIES) * SIDES.index(side) + QUANTITIES.index(quantity) + 1


def wall_reference(fix_id, side, quantity):
    """A wall quantity as a LAMMPS reference, f_ID[k], for a compute, a variable or a record."""
    return f"f_{fix_id}[{wall_index(side, quantity)}]"


def wall_state(session, fix_id):
    """{side: {quantity: value}} read from the fix's global vector."""
    return {side: {q: session.fix_value(fix_id, wall_index(side, q) - 1) for q in QUANTITIES} for side in SIDES}
