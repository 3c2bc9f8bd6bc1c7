"""LAMMPS command tokens from checked values: numbers (finite, written exactly), words
from a safe alphabet, paths without spaces or LAMMPS's special characters, and
equal-style expressions. Nothing a LAMMPS input line would expand ($), cut (#) or
quote can pass, so no string from a scene file reaches LAMMPS unchecked."""

import math
import numbers
import re
from pathlib import Path

from ..errors import ParameterError

# words: style names, IDs, group names, keywords, v_/c_/f_ references, "*"
_WORD = re.compile(r"^[A-Za-z0-9_.:/*+\-\[\]=,@]+$")
# paths: the same alphabet, so nothing a LAMMPS input line would expand or cut
_PATH = re.compile(r"^[A-Za-z0-9_.:/+\-=,@]+$")
# equal-style expressions: arithmetic, comparisons, functions, v_/c_/f_ references
_EXPRESSION = re.compile(r"^[A-Za-z0-9_.+\-*/^()<>=!&|,\[\]]+$")


# names of files LAMMPS writes in a run directory (a state's): no slash, not hidden
_NAME = re.compile(r"^[A-Za-z0-9_+\-=,@][A-Za-z0-9_.+\-=,@]*$")


def check_lammps_path(parameter, path):
    """Refuse, naming the parameter, a path LAMMPS would have to read or write that a
    LAMMPS command cannot hold (before any run, not when LAMMPS first meets it)."""
    if not _PATH.match(str(path)):
        raise ParameterError(
            f"{parameter} = {str(path)!r}: LAMMPS reads or writes there, and a LAMMPS path may only hold letters, "
            "digits and _ . : / + - = , @"
        )


def check_file_name(parameter, name):
    """Refuse a name that is to become a file of a run directory, naming the parameter."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise ParameterError(
            f"{parameter} = {name!r}: a name may only hold letters, digits and _ . + - = , @ (no leading dot)"
        )


class Expression(str):
    """A LAMMPS variable expression, e.g. Expression("1.0+(step==50)*2.0"): no
    spaces, no $ or # or quotes, so LAMMPS reads it as one word and expands nothing."""


def token(value):
    """One LAMMPS command token from a checked value."""
    if isinstance(value, bool):
        raise TypeError(f"LAMMPS token {value!r}: booleans are ambiguous, use a word or 0/1")
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"LAMMPS token {value!r}: numbers must be finite")
        return repr(value)  # round-trips exactly
    if isinstance(value, Expression):
        if not _EXPRESSION.match(value) or value.endswith("&"):
            raise ValueError(
                f"LAMMPS expression {str(value)!r}: may only hold letters, digits and "
                "_ . + - * / ^ ( ) < > = ! & | , [ ]"
            )
        return str(value)
    if isinstance(value, Path):
        text = str(value)
        if not _PATH.match(text):
            raise ValueError(f"LAMMPS path {text!r}: may only hold letters, digits and _ . : / + - = , @")
        return text
    if isinstance(value, str):
        if not _WORD.match(value):
            raise ValueError(f"LAMMPS word {value!r}: may only hold letters, digits and _ . : / * + - [ ] = , @")
        return value
    raise TypeError(f"LAMMPS token {value!r}: must be a number, a word or a pathlib.Path")
