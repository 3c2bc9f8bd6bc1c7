"""The model: the paper's parameters and units (Sec. 2), scenes (a run's whole
set of parameters, read from TOML and validated before anything runs) and the
walls as the model sees them, and the memory a grain count needs. Plain numbers;
no LAMMPS."""

from .memory import check_grain_memory
from .params import ContactParameters, GrainParameters, check_count, check_number
from .scene import SCENE_FILE, Scene, load_run_scene, load_scene, save_scene, scene_from_dict
from .units import ContactLaw, PaperUnits, acoustic_speed, acoustic_time, contact_law
from .walls import SIDES, absorbing_wall

__all__ = [
    "ContactParameters",
    "GrainParameters",
    "check_count",
    "check_number",
    "SCENE_FILE",
    "Scene",
    "load_run_scene",
    "load_scene",
    "save_scene",
    "scene_from_dict",
    "ContactLaw",
    "PaperUnits",
    "acoustic_speed",
    "acoustic_time",
    "contact_law",
    "SIDES",
    "absorbing_wall",
    "check_grain_memory",
]
