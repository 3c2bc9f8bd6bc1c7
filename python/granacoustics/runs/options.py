"""The options of a replay and of a state, each one validated frozen dataclass that the
command line, `replay`, `sweep`, `make_state` and the paper's pipeline all take.

Each field's metadata holds its help text (and choices), from which the command line
makes its options (`add_arguments`, `from_arguments`), so an option is written once.
"""

import argparse
import types
import typing
from dataclasses import MISSING, dataclass, field, fields

from ..errors import ParameterError
from ..model.params import check_number

PRECISIONS = ("float64", "float32")
# the most steps one LAMMPS run command takes (2^31 - 1)
MAX_RUN_STEPS = 2**31 - 1


def _option(default, help, **extra):
    return field(default=default, metadata={"help": help, **extra})


@dataclass(frozen=True)
class Start:
    """Where a replay or a state starts: exactly one of a checkpoint of the run (a catalog
    name, or "packing" for the packing at rest), the checkpoint nearest a strain, or a
    state made before."""

    checkpoint: str | None = _option(
        None, "catalog name, e.g. ckpt_00012, or 'packing' (strain 0, at rest)", start=True
    )
    strain: float | None = _option(None, "the checkpoint nearest this eps_yy", start=True)
    state: str | None = _option(None, "a state made by `granacoustics state`", start=True)

    def __post_init__(self):
        given = [f.name for f in fields(Start) if getattr(self, f.name) is not None]
        if len(given) != 1:
            raise ParameterError(f"start: give exactly one of checkpoint, strain, state (got {given or 'none'})")
        if self.strain is not None:
            check_number("strain", self.strain, low=-1.0, high=1.0)
        for name in ("checkpoint", "state"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, str) or not value):
                raise ParameterError(f"{name} = {value!r}: must be a name")

    @property
    def start(self):
        """(checkpoint, strain, state), as runs.states.checkpoint_setup takes them."""
        return self.checkpoint, self.strain, self.state


@dataclass(frozen=True)
class ReplayOptions(Start):
    """What a replay records: `duration` t_a, velocities every `record_interval` t_a, M_s
    every `sliding_interval` t_a (a multiple of it: a count is a pass over all contacts);
    `mu` overrides the grains' friction (2: the paper's non-sliding packing)."""

    duration: float = _option(3.0, "recorded time, in t_a")
    record_interval: float = _option(0.005, "velocities, energy, wall; in t_a")
    sliding_interval: float = _option(0.05, "M_s counts, in t_a")
    precision: str = _option("float64", "of the recorded velocities", choices=PRECISIONS)
    mu: float | None = _option(None, "override the grains' friction (2: non-sliding)")

    def __post_init__(self):
        super().__post_init__()
        check_number("duration", self.duration, low=0.0, low_open=True)
        check_number("record_interval", self.record_interval, low=0.0, low_open=True)
        check_number("sliding_interval", self.sliding_interval, low=self.record_interval)
        if self.precision not in PRECISIONS:
            raise ParameterError(f"precision = {self.precision!r}: must be one of {', '.join(PRECISIONS)}")
        if self.mu is not None:
            check_number("mu", self.mu, low=0.0)


@dataclass(frozen=True)
class StateOptions(Start):
    """How a state is made (paper Secs. 3.2, 4.1): every velocity and the imposed one
    scaled by `gamma`, `add_strain` reached at that rate, the top wall stopped smoothly
    over `stop_time` t_a, then `radiate` t_a with the walls at rest; `mu` overrides the
    grains' friction."""

    gamma: float = _option(1.0, "scale every velocity by gamma, in (0, 1]")
    add_strain: float = _option(0.0, "strain to add at the scaled rate, in [0, 0.01]")
    stop_time: float | None = _option(None, "stop the top wall smoothly over this time, in t_a")
    radiate: float = _option(0.0, "then let the packing radiate, in t_a")
    mu: float | None = _option(None, "override the grains' friction (2: non-sliding)")

    def __post_init__(self):
        super().__post_init__()
        check_number("gamma", self.gamma, low=0.0, low_open=True, high=1.0)
        check_number("add_strain", self.add_strain, low=0.0, high=1e-2)
        check_number("radiate", self.radiate, low=0.0)
        if self.stop_time is not None:
            check_number("stop_time", self.stop_time, low=0.0, low_open=True)
        if self.mu is not None:
            check_number("mu", self.mu, low=0.0)


def options_of(options_class, options, fields_given):
    """`options` if given, else `options_class(**fields_given)` (a function's keywords)."""
    if options is None:
        return options_class(**fields_given)
    if fields_given:
        raise TypeError(f"give a {options_class.__name__} or its fields, not both ({', '.join(fields_given)})")
    if not isinstance(options, options_class):
        raise TypeError(f"options must be a {options_class.__name__}, got {type(options).__name__}")
    return options


def _value_type(annotation):
    """float for `float | None`, str for `str`, ..."""
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        return next(a for a in typing.get_args(annotation) if a is not type(None))
    return annotation


def add_arguments(parser, options_class):
    """The command-line options of `options_class`'s fields (--record-interval for
    record_interval, ...); the start fields as one required choice."""
    start = parser.add_mutually_exclusive_group(required=True)
    for f in fields(options_class):
        where = start if f.metadata.get("start") else parser
        default = None if f.default is MISSING else f.default
        where.add_argument(
            f"--{f.name.replace('_', '-')}",
            type=_value_type(f.type),
            default=default,
            choices=f.metadata.get("choices"),
            help=f.metadata["help"],
        )


def from_arguments(args: argparse.Namespace, options_class):
    """The options of parsed command-line arguments."""
    return options_class(**{f.name: getattr(args, f.name) for f in fields(options_class)})
