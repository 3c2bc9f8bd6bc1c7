"""Where the installed LAMMPS plugin lives.

`plugin_dir` is the `lammps.plugins` entry point: the lammps wheel calls it
when `lammps` is imported (and when `lmp` starts) and puts the directory on
LAMMPS_PLUGIN_PATH, so LAMMPS loads the plugin without being told a path.
"""

from importlib import metadata
from pathlib import Path

PLUGIN_FILE = "granacousticsplugin.so"


def plugin_path() -> Path:
    """Path of the built plugin, for a regular and for an editable install."""
    # RECORD lists the installed plugin in both cases: inside the package of a
    # regular install, in site-packages for an editable (redirect) install
    for file in metadata.files("granacoustics") or ():
        if file.name == PLUGIN_FILE:
            path = Path(file.locate())
            if path.is_file():
                return path.resolve()
    raise FileNotFoundError(
        f"{PLUGIN_FILE} is not installed with granacoustics; reinstall it (make setup, or pip install .)"
    )


def plugin_dir() -> str:
    # called by `import lammps`: must not raise, or lammps cannot be imported;
    # a missing plugin is reported by Session, which checks the styles it needs
    try:
        return str(plugin_path().parent)
    except FileNotFoundError:
        return ""
