"""What runs leave on disk: the catalog of checkpoints and states (catalog), the
time series of a biaxial run (series), the velocity recordings of replays
(recording) and the share of their frames each MPI rank writes (frames), and recordings
written for other viewers (export: LAMMPS dumps, extended XYZ). No LAMMPS."""

from .catalog import CATALOG, STATES, Catalog, sha256, write_atomically, write_json_atomically
from .frames import id_range
from .recording import FrameWriter, Recording, RecordingFrames, find_reference, perturbed_velocity, read_recording
from .series import Series, read_attributes, read_series

__all__ = [
    "CATALOG",
    "STATES",
    "Catalog",
    "sha256",
    "write_atomically",
    "write_json_atomically",
    "id_range",
    "FrameWriter",
    "Recording",
    "RecordingFrames",
    "find_reference",
    "perturbed_velocity",
    "read_recording",
    "Series",
    "read_attributes",
    "read_series",
]
