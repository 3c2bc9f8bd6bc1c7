"""The method's runs on LAMMPS (paper Secs. 2-3): a packing (prepare), the biaxial
test with its checkpoints (biaxial), slow and stopped states (states), replays
with a pulse and the recording of every grain's velocity (probes, replay), many
replays at once (sweep), the contact network of a checkpoint (network), the
contact law against analytic results (verify), the walls' reflection
(absorption), and a run's catalog checked and rebuilt from its checkpoints (repair)."""

from .biaxial import biaxial
from .network import contact_network
from .options import ReplayOptions, StateOptions
from .prepare import prepare
from .probes import Signal
from .repair import check_catalog, rebuild_catalog
from .replay import replay
from .states import checkpoint_setup, make_state, quiet_checkpoint
from .sweep import sweep
from .verify import run_all

__all__ = [
    "ReplayOptions",
    "StateOptions",
    "biaxial",
    "contact_network",
    "prepare",
    "check_catalog",
    "rebuild_catalog",
    "Signal",
    "replay",
    "checkpoint_setup",
    "make_state",
    "quiet_checkpoint",
    "sweep",
    "run_all",
]
