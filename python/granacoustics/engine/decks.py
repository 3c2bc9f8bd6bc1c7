"""The plain LAMMPS decks of lammps_inputs/: where they are, and the commands of a
small deck with its variables given, so that Python and the plain decks share one
text of each piece of set-up (the contact law, the integrators).

From a source checkout (an editable install) they are read where they are, so
an edited deck takes effect at once; a regular install carries a copy inside
the package.
"""

import re
from importlib import metadata
from pathlib import Path

from .tokens import token

_SOURCE = Path(__file__).resolve().parents[3] / "lammps_inputs"


def deck_path(name):
    if (_SOURCE / name).is_file():
        return _SOURCE / name
    for file in metadata.files("granacoustics") or ():
        if file.parent.name == "lammps_inputs" and file.name == name:
            return Path(file.locate()).resolve()
    raise FileNotFoundError(f"LAMMPS deck {name} not found in {_SOURCE} nor in the installed package")


def deck_commands(name, **values):
    """The commands of a deck as token tuples for Session.commands, with each ${name}
    replaced by its value (checked as a token by the Session). Only plain decks:
    comments, continuation lines (&) and ${name} references, no other LAMMPS syntax."""

    def value(match):
        if match.group(1) not in values:
            raise KeyError(f"deck {name} needs the variable {match.group(1)}")
        return token(values[match.group(1)])

    commands, pending = [], ""
    for line in deck_path(name).read_text().splitlines():
        line = pending + line.split("#", 1)[0].strip()
        pending = ""
        if line.endswith("&"):
            pending = line[:-1] + " "
        elif line:
            commands.append(tuple(re.sub(r"\$\{(\w+)\}", value, line).split()))
    return tuple(commands)
