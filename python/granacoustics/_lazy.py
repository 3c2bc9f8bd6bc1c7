"""Re-exports that are imported when first used (PEP 562).

`import lammps` imports the plugin's entry point (granacoustics.engine.plugin), and
with it the packages above it: those must not import lammps themselves on the way.
"""

from importlib import import_module


def lazy_exports(package, exports):
    """(__getattr__, __dir__) for a package whose names `exports` maps to their modules."""

    def __getattr__(name):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(exports[name], package), name)
        globals_of_package = import_module(package).__dict__
        globals_of_package[name] = value  # the next lookup is a plain attribute
        return value

    def __dir__():
        return sorted(set(import_module(package).__dict__) | set(exports))

    return __getattr__, __dir__
