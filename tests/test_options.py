"""Replay and state options: one validated dataclass each, from which the command line
makes its options, so that the CLI, replay, sweep and the pipeline accept the same."""

import argparse
from dataclasses import fields

import pytest

from granacoustics.errors import ParameterError
from granacoustics.runs.options import ReplayOptions, StateOptions, add_arguments, from_arguments


@pytest.mark.parametrize("options_class", [ReplayOptions, StateOptions])
def test_the_command_line_has_an_option_for_every_field_and_gives_the_same_defaults(options_class):
    parser = argparse.ArgumentParser()
    add_arguments(parser, options_class)
    flags = {flag for action in parser._actions for flag in action.option_strings}
    assert {f"--{f.name.replace('_', '-')}" for f in fields(options_class)} <= flags
    parsed = from_arguments(parser.parse_args(["--checkpoint", "ckpt_00001"]), options_class)
    assert parsed == options_class(checkpoint="ckpt_00001")
    with pytest.raises(SystemExit):  # one start, and only one
        parser.parse_args(["--checkpoint", "a", "--strain", "0.01"])


@pytest.mark.parametrize(
    "options_class, values, message",
    [
        (ReplayOptions, dict(checkpoint="c", duration=0.0), "duration = 0.0"),
        (ReplayOptions, dict(checkpoint="c", record_interval=0.01, sliding_interval=0.005), "sliding_interval"),
        (ReplayOptions, dict(checkpoint="c", precision="float16"), "precision = 'float16'"),
        (ReplayOptions, dict(checkpoint="c", mu=-1.0), "mu = -1.0"),
        (ReplayOptions, dict(), "give exactly one of checkpoint, strain, state"),
        (StateOptions, dict(state="s", gamma=2.0), "gamma = 2.0"),
        (StateOptions, dict(state="s", add_strain=0.1), "add_strain = 0.1"),
        (StateOptions, dict(state="s", stop_time=0.0), "stop_time = 0.0"),
        (StateOptions, dict(checkpoint="c", strain=0.01), "give exactly one"),
        (ReplayOptions, dict(strain=float("nan")), "strain = nan"),
        (ReplayOptions, dict(strain=float("inf")), "strain = inf"),
        (ReplayOptions, dict(strain="x"), "strain = 'x': must be a number"),
        (ReplayOptions, dict(checkpoint=3), "checkpoint = 3: must be a name"),
        (StateOptions, dict(state=""), "state = '': must be a name"),
        (ReplayOptions, dict(checkpoint="c", duration=float("nan")), "duration = nan"),
    ],
)
def test_bad_options_are_refused_by_name(options_class, values, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace("[", r"\[")):
        options_class(**values)
