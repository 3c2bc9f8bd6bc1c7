"""A pulse through a packing: the arrival-time grey map (Figs. 2, 8) and the
strip-method pulse speed with its standard error (Sec. 4.2, Fig. 9), from a
replay with a pulse and the reference replay of the same checkpoint.

    python analysis/pulse.py --replay PULSE.h5 --reference REFERENCE.h5 --out DIR

Writes DIR/pulse_arrivals.png and DIR/pulse_speed.png and prints the speed.
"""

import argparse
import json
import sys
import tomllib
from pathlib import Path

from granacoustics.measure import grey_levels, pulse_arrival_times, pulse_speed, strip_arrivals, strips_across
from granacoustics.model import acoustic_speed, scene_from_dict
from granacoustics.paper.acoustic_plots import amplitude_label, arrival_strips_figure, grain_map_figure
from granacoustics.storage import perturbed_velocity, read_recording

PASSES = 6  # white-to-black passes of the grey map, the paper's J


def complete_recording(path):
    """A recording's data and attributes, or exit with one line if it is not whole."""
    if not Path(path).is_file():
        sys.exit(f"pulse.py: error: {path}: no such recording (make it with granacoustics replay)")
    data, attributes = read_recording(path)
    if not attributes.get("complete", False):
        sys.exit(f"pulse.py: error: {path} is incomplete (its replay was interrupted): run the replay again")
    return data, attributes


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--replay", type=Path, required=True, help="recording of a replay with a pulse")
    parser.add_argument("--reference", type=Path, required=True, help="recording of the same replay without it")
    parser.add_argument("--out", type=Path, required=True, help="directory for the two figures")
    args = parser.parse_args()
    pulse, attributes = complete_recording(args.replay)
    reference, _ = complete_recording(args.reference)
    scene = scene_from_dict(tomllib.loads(attributes["scene"]))
    times = reference["time"] / attributes["t_a"]
    velocity = perturbed_velocity(pulse, reference) / acoustic_speed(scene.law.kn, scene.units)
    arrivals = pulse_arrival_times(times, velocity)
    positions, diameters = reference["initial_positions"], reference["diameters"]
    x, strips = positions[:, 0], strips_across(positions, diameters)
    speed, error = pulse_speed(x, arrivals, strips)
    strip_x, strip_t = strip_arrivals(x, arrivals, strips)

    label = f"$p_a = {amplitude_label(json.loads(attributes['signal'])['amplitude'])}$"
    args.out.mkdir(parents=True, exist_ok=True)
    grey = grey_levels(arrivals, times[-1], PASSES)
    grain_map_figure({label: (positions, diameters, grey)}, "pulse arrival from the right wall", PASSES).savefig(
        args.out / "pulse_arrivals.png", dpi=150
    )
    panel = f"c = {speed:.3f} $\\pm$ {error:.3f} $v_a$ ({len(strip_x)} strips)"
    arrival_strips_figure({panel: (x, arrivals, strip_x, strip_t, speed)}, f"pulse speed by strips, {label}").savefig(
        args.out / "pulse_speed.png", dpi=150
    )
    print(
        f"pulse speed: c = {speed:.4f} +- {error:.4f} v_a ({len(strip_x)} strips, strain {attributes['strain_yy']:.3g})"
    )


if __name__ == "__main__":
    main()
