"""granacoustics: acoustics in loaded granular packings, on LAMMPS.

McNamara's numerical method (Granular Matter 17:311, 2015): LAMMPS does the
stepping, a plugin adds the styles it lacks, this package prepares, drives and
analyses the runs. Its layers, each importing only those below it:

- ``errors``: the errors raised on purpose.
- ``model``: the paper's parameters, units, scenes and walls (no LAMMPS).
- ``engine``: the LAMMPS layer: the plugin, the Session, the decks, the commands.
- ``storage``: catalogs, time series, recordings and their frames (no LAMMPS).
- ``measure``: measurements on arrays: strain, arrivals, pulse speeds, fabric.
- ``runs``: the method's runs: prepare, biaxial, states, replays, sweeps, verify.
- ``paper``: the paper's plan, its stages, figures and tables.
"""

from ._lazy import lazy_exports

__version__ = "0.1.0"

_EXPORTS = {
    "ParameterError": ".errors",
    "LammpsError": ".errors",
    "PluginError": ".errors",
    "Scene": ".model",
    "load_scene": ".model",
    "PaperUnits": ".model",
    "acoustic_speed": ".model",
    "acoustic_time": ".model",
    "Session": ".engine",
    "Catalog": ".storage",
    "read_series": ".storage",
    "read_recording": ".storage",
    "perturbed_velocity": ".storage",
    "strain_increment": ".measure",
    "pulse_arrival_times": ".measure",
    "centre_arrival_times": ".measure",
    "grey_levels": ".measure",
    "pulse_speed": ".measure",
    "strip_arrivals": ".measure",
    "strips_across": ".measure",
    "contact_angles": ".measure",
    "orientation_histogram": ".measure",
    "prepare": ".runs",
    "biaxial": ".runs",
    "make_state": ".runs",
    "replay": ".runs",
    "sweep": ".runs",
    "Signal": ".runs",
    "ReplayOptions": ".runs",
    "StateOptions": ".runs",
    "contact_network": ".runs",
    "load_plan": ".paper",
    "run_paper": ".paper",
}
__all__ = ["__version__", *_EXPORTS]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
