"""The LAMMPS layer: where the plugin is (plugin), the one place that opens
LAMMPS and checks every token of every command (session), the plain decks
(decks), the commands of the contact law, the disks and the walls, and a run's
memory check over its ranks (memory).

Its names are imported when first used: importing lammps imports this
package's plugin entry point, which must not import lammps again."""

from .._lazy import lazy_exports

_EXPORTS = {
    "Session": ".session",
    "Expression": ".tokens",
    "token": ".tokens",
    "plugin_path": ".plugin",
    "deck_path": ".decks",
    "pair_commands": ".contact",
    "stock_pair_commands": ".contact",
    "Wall": ".walls",
    "wall_fix_command": ".walls",
    "wall_index": ".walls",
    "wall_state": ".walls",
    "check_run_memory": ".memory",
    "lammps_timing": ".profiling",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
