"""How the sliding contacts of a static packing answer a weak pulse, over the packings of
finished models.

    python analysis/static_sliding_response.py --model ../runs/reproduction/defaults_1024 [--model ...]
        --out docs/reproduction/static_sliding.md [--amplitude 1e-9] [--duration 3] [--interval 0.05]
        [--times 0.25,0.5,1,2,3]

Each packing's static state (the plan's longest stop: the paper's stopped packing, Sec. 4.3)
is replayed with a delta pulse of +amplitude, one of -amplitude (default: the plan's
table_amplitude, that of Tables 2 and 5) and none, M_s counted every --interval t_a, into a
temporary directory (a fraction of a second each at 32 x 32; the pipeline's own recordings of
these pulses are pruned once measured). Written to OUT: for each model and mode, M_s per grain
without a pulse at the start and at each of --times t_a after it, and each pulse's M_s minus
that (packing by packing), mean +- standard error over the packings; OUT's stem +
_curves.png: M_s per grain against time, the mean over the packings. The models need their runs (the
packings' states), not their results alone.
"""

import argparse
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from _runs import packings_with_states, refuse_unwritable
from granacoustics.errors import ParameterError
from granacoustics.paper.ensemble import mean_and_error, mean_error_text
from granacoustics.paper.pipeline import MODES, markdown_table
from granacoustics.runs.options import ReplayOptions
from granacoustics.runs.probes import Signal
from granacoustics.runs.replay import replay
from granacoustics.storage.recording import read_recording

PULSES = ("none", "p_a>0", "p_a<0")


def sliding_response(run, amplitude, options, directory):
    """(times (m,) in t_a, counts (3, m)) of M_s in replays of a biaxial run as `options`
    (a ReplayOptions) say, with no pulse, a delta pulse of +amplitude and one of -amplitude
    (PULSES' order)."""
    signals = (Signal("none"), Signal("delta", amplitude), Signal("delta", -amplitude))
    counts = []
    for label, signal in zip(PULSES, signals):
        path = replay(run, signal, options, out=Path(directory) / f"{label}.h5")
        data, attributes = read_recording(path)
        times, counted = data["sliding_time"] / attributes["t_a"], np.asarray(data["sliding_contacts"], dtype=float)
        counts.append(counted)
    return times, np.array(counts)


def model_response(model, amplitude, options, scratch):
    """(times (m,), M_s per grain (K, modes, 3, m)) of sliding_response over a model's K
    finished packings, each from its plan's static state (`options` with that state);
    amplitude None: each plan's table_amplitude."""
    packings, times = [], None
    for seed, plan, runs in packings_with_states(model):
        modes = []
        for mode, run in runs.items():
            scratch_dir = Path(scratch) / model.name / f"seed_{seed}" / mode
            start = replace(options, state=plan.static)
            times, counts = sliding_response(run, amplitude or plan.table_amplitude, start, scratch_dir)
            modes.append(counts / plan.grains)
        packings.append(modes)
    return times, np.array(packings)


def samples_at(times, values, wanted):
    """values (..., m) at the samples of `times` (m,) nearest each of `wanted` (w,): (..., w)."""
    return values[..., [int(np.argmin(np.abs(times - t))) for t in wanted]]


def curves_figure(responses):
    """Each mode's M_s per grain against time: the mean over a model's packings, one colour
    per model, one line style per pulse."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(MODES), figsize=(11, 4), layout="constrained", sharey=True)
    styles = {"none": ":", "p_a>0": "-", "p_a<0": "--"}
    for k, (name, (times, counts)) in enumerate(responses.items()):
        mean = np.mean(counts, axis=0)  # (modes, 3, m)
        for ax, mode, curves in zip(axes, MODES, mean):
            for pulse, curve in zip(PULSES, curves):
                ax.plot(times, curve, styles[pulse], color=f"C{k}", lw=1, label=f"{name}, {pulse}")
            ax.set_title(f"{mode}, static")
            ax.set_xlabel("time after the pulse (t_a)")
    axes[0].set_ylabel("sliding contacts per grain")
    axes[0].legend(fontsize=7)
    return figure


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", type=Path, action="append", required=True, help="a `granacoustics paper` directory")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--amplitude", type=float, help="|p_a| (default: each plan's table_amplitude)")
    parser.add_argument("--duration", type=float, default=3.0, help="t_a recorded after the pulse")
    parser.add_argument("--interval", type=float, default=0.05, help="t_a between M_s counts")
    parser.add_argument("--times", default="0.25,0.5,1,2,3", help="t_a at which M_s is given")
    args = parser.parse_args()
    refuse_unwritable(parser, "--out", args.out)
    try:  # the replays' options as they run, each packing's static state put in later
        options = ReplayOptions(
            state="static", duration=args.duration, record_interval=args.interval, sliding_interval=args.interval
        )
        if args.amplitude is not None:
            Signal("delta", args.amplitude)
            if args.amplitude <= 0.0:
                raise ParameterError(f"--amplitude = {args.amplitude!r}: must be > 0 (both signs are sent)")
    except ParameterError as error:
        parser.error(str(error))
    try:
        wanted = np.array([float(t) for t in args.times.split(",")])
    except ValueError:
        parser.error(f"--times must be numbers separated by commas, got {args.times!r}")
    if not np.all((wanted >= 0.0) & (wanted <= args.duration)):
        parser.error(f"--times must be in [0, --duration = {args.duration:g}], got {args.times}")
    responses, rows = {}, []
    with tempfile.TemporaryDirectory() as scratch:
        for model in args.model:
            try:
                responses[model.name] = model_response(model, args.amplitude, options, scratch)
            except ParameterError as error:
                parser.error(str(error))
    for name, (times, counts) in responses.items():
        sampled = samples_at(times, counts, np.concatenate([[0.0], wanted]))  # (K, modes, 3, w + 1)
        # a pulse's effect packing by packing: its replay minus the one without, same state, same times
        sampled[:, :, 1:] -= sampled[:, :, :1]
        mean, error = mean_and_error(sampled)
        for m, mode in enumerate(MODES):
            for p, pulse in enumerate(PULSES):
                label = pulse if pulse == "none" else f"{pulse} minus none"
                rows.append(
                    [f"{name}: {mode}", label] + [mean_error_text(v, e) for v, e in zip(mean[m, p], error[m, p])]
                )
    figure = args.out.with_name(args.out.stem + "_curves.png")
    curves_figure(responses).savefig(figure, dpi=110)
    packings = ", ".join(f"{name} {len(counts)}" for name, (_, counts) in responses.items())
    amplitude = f"{args.amplitude:g}" if args.amplitude is not None else "each plan's table amplitude"
    lines = [
        "# The sliding contacts of the static packings under a weak pulse",
        "",
        f"Made by `python analysis/static_sliding_response.py {' '.join(f'--model {m}' for m in args.model)} "
        f"--out {args.out}` (|p_a| = {amplitude}; packings: {packings}). M_s in a replay of each packing's static "
        "state with a delta pulse of each sign and with none, per grain, at the start and at each time after the "
        "pulse: without a pulse, and each pulse's minus that (the same packing, the same time); mean ± standard "
        "error over the packings.",
        "",
        markdown_table(["model: mode", "pulse", "at the start", *[f"{t:g} t_a" for t in wanted]], rows),
        "",
        f"![M_s against time]({figure.name})",
    ]
    args.out.write_text("\n".join(lines) + "\n")
    print(args.out)


if __name__ == "__main__":
    main()
