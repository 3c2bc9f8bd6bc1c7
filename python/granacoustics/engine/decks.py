"""Where the plain LAMMPS decks of lammps_inputs/ are.

From a source checkout (an editable install) they are read where they are, so
an edited deck takes effect at once; a regular install carries a copy inside
the package.
"""

from importlib import metadata
from pathlib import Path

_SOURCE = Path(__file__).resolve().parents[3] / "lammps_inputs"


def deck_path(name):
    if (_SOURCE / name).is_file():
        return _SOURCE / name
    for file in metadata.files("granacoustics") or ():
        if file.parent.name == "lammps_inputs" and file.name == name:
            return Path(file.locate()).resolve()
    raise FileNotFoundError(f"LAMMPS deck {name} not found in {_SOURCE} nor in the installed package")
