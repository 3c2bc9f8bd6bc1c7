"""The errors granacoustics raises on purpose. A user's mistake is a ParameterError
(the CLI prints its message as one line); LAMMPS's own refusals are LammpsErrors;
a plugin that is missing or built for another LAMMPS is a PluginError."""

__all__ = ["ParameterError", "LammpsError", "PluginError"]


class ParameterError(ValueError):
    """A parameter is out of its allowed range; the message names both."""


class LammpsError(RuntimeError):
    """LAMMPS refused a command; the message is LAMMPS's own."""

    def __init__(self, message, command=None):
        self.lammps_message = message
        self.command = command
        super().__init__(f"{message}\n  in LAMMPS command: {command}" if command else message)


class PluginError(RuntimeError):
    """The granacoustics plugin is missing or refused to load into this LAMMPS."""
