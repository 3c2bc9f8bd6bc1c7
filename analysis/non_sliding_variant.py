"""Table 2's non-sliding packing made another way, on the packings of a finished model.

    python analysis/non_sliding_variant.py --model ../runs/reproduction/paper_1024 \
        --out docs/reproduction/non_sliding.md [--seeds 1-4]

The paper's non-sliding experiment is "the same as the static experiment, except that we
set the friction ratio to 2" (Sec. 4.4), without saying from when. The pipeline sets it for
the pulse alone, on the static packing (its replay's friction). This variant sets it from
the deformed checkpoint on: the slowest state (gamma, the added strain) and the stopped one
(the longest stop, the radiation) are made again with friction 2 throughout, as
`gamma_G_mu2` and `stop_T_mu2` in each run's states, and pulsed at +-table_amplitude
(sweeps/MODE/non_sliding_prepared/ of each packing). Resumable: states and recordings
already made are kept. Written to OUT: Table 2's loss-of-contacts and sliding-contact rows
and Table 5's non-sliding row with either non-sliding packing (mean +- standard error over
the packings, the paper's value) and the difference packing by packing; the static packing
and c0 are the pipeline's.
"""

import argparse
import json
from pathlib import Path

import numpy as np

from _runs import refuse_unwritable
from granacoustics.errors import ParameterError
from granacoustics.measure.speeds import anisotropy
from granacoustics.paper.ensemble import finished_seeds, mean_and_error, mean_error_text, parse_seeds, verdicts
from granacoustics.paper.figures import MEASUREMENTS, amplitude_key
from granacoustics.paper.pipeline import MODES, deformed_checkpoint, markdown_table, packing_plan, sweep_speeds
from granacoustics.runs.options import ReplayOptions, StateOptions
from granacoustics.runs.states import make_state
from granacoustics.runs.sweep import sweep
from granacoustics.storage.catalog import STATES, Catalog
from report import PAPER_TABLE2, PAPER_TABLE5

FRICTION = 2.0  # the paper's non-sliding friction ratio
TABLE2_ROWS = ("loss_of_contacts", "sliding_contacts")
SIGNS = ("p_a<0", "p_a>0")


def prepared_non_sliding(seed, plan):
    """{mode: {p_a: speed in v_a}} of the pulses through the packing stopped with friction 2
    throughout, made where missing."""
    speeds = {}
    for mode in MODES:
        run = seed / mode
        slowest, static = f"{plan.slowest}_mu2", f"{plan.static}_mu2"
        made = {entry["name"] for entry in Catalog(run, STATES).entries}
        if slowest not in made:
            start = deformed_checkpoint(plan, run)
            options = StateOptions(checkpoint=start, gamma=min(plan.gammas), add_strain=plan.add_strain, mu=FRICTION)
            make_state(run, slowest, options)
        if static not in made:
            options = StateOptions(state=slowest, stop_time=max(plan.stop_times), radiate=plan.radiate, mu=FRICTION)
            make_state(run, static, options)
        amplitude = plan.table_amplitude
        paths = sweep(
            run,
            [-amplitude, amplitude],
            seed / "sweeps" / mode / "non_sliding_prepared",
            workers=plan.workers,
            options=ReplayOptions(state=static, duration=plan.duration),
        )
        speeds[mode] = {a: c for a, (c, _) in sweep_speeds(paths).items()}
    return speeds


def entries():
    """(label, the paper's value) of each entry the non-sliding packing enters: Table 2's
    loss of contacts and sliding contacts (each mode and sign), Table 5's non-sliding row."""
    table2 = [
        (f"{row}, {mode} {sign}", PAPER_TABLE2[row][2 * m + s])
        for row in TABLE2_ROWS
        for m, mode in enumerate(MODES)
        for s, sign in enumerate(SIGNS)
    ]
    return table2 + [(f"Table 5 non_sliding {sign}", PAPER_TABLE5["non_sliding"][s]) for s, sign in enumerate(SIGNS)]


def packing_entries(measured, prepared, amplitude):
    """(entries, 2) of one packing: each of entries() with the pipeline's non-sliding
    packing (column 0) and the prepared one (column 1). measured: the packing's
    measurements.json; prepared: prepared_non_sliding's speeds."""

    def speed(mode, experiment, sign):
        return measured[mode][experiment][amplitude_key(sign * amplitude)][0]

    signs = np.array([-1, 1])
    c0 = np.array([speed("compression", "undeformed", s) for s in signs])
    # (mode, sign, way): the non-sliding speeds either way, and the static ones
    non_sliding = np.array(
        [[[speed(mode, "non_sliding", s), prepared[mode][s * amplitude]] for s in signs] for mode in MODES]
    )
    static = np.array([[speed(mode, "static", s) for s in signs] for mode in MODES])[..., None]
    losses = (non_sliding - c0[None, :, None]) / c0[None, :, None]
    sliding = (static - non_sliding) / c0[None, :, None]
    # c1 along the first principal stress: the extension's horizontal speed (Table 5)
    table5 = anisotropy(non_sliding[1], non_sliding[0])
    return np.concatenate([losses.reshape(-1, 2), sliding.reshape(-1, 2), table5])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", type=Path, required=True, help="a `granacoustics paper --seeds` directory")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seeds", default=None, help="e.g. 1-4 (default: every finished packing)")
    args = parser.parse_args()
    # the page is written after hours of runs
    refuse_unwritable(parser, "--out", args.out)
    seeds = finished_seeds(args.model)
    if args.seeds is not None:
        try:
            wanted = parse_seeds(args.seeds)
        except ParameterError as error:
            parser.error(f"--seeds: {error}")
        seeds = {s: d for s, d in seeds.items() if s in wanted}
    if len(seeds) < 2:
        parser.error(f"--model {args.model}: {len(seeds)} finished packings of those asked for; at least 2")
    values = []
    for directory in seeds.values():
        plan = packing_plan(directory)
        measured = json.loads((directory / MEASUREMENTS).read_text())
        values.append(packing_entries(measured, prepared_non_sliding(directory, plan), plan.table_amplitude))
    values = np.array(values)  # (packings, entries, 2)
    mean, error = mean_and_error(values)
    change_mean, change_error = mean_and_error(values[..., 1] - values[..., 0])
    rows = []
    for k, (label, paper) in enumerate(entries()):
        cells = [
            f"{mean_error_text(mean[k, w], error[k, w])} ({verdicts(mean[k, w], error[k, w], paper).item()})"
            for w in range(2)
        ]
        change = mean_error_text(change_mean[k], change_error[k], digits=4)
        moves = " (moves)" if abs(change_mean[k]) > 2 * change_error[k] else ""
        rows.append([label, f"{paper:+.3f}", *cells, change + moves])
    lines = [
        "# The non-sliding packing made with friction 2 from the deformed checkpoint on",
        "",
        f"Made by `python analysis/non_sliding_variant.py --model {args.model} --out {args.out}` on "
        f"{len(seeds)} packings (seeds {list(seeds)}) of {args.model.name}: mean ± standard error over the "
        "packings, verdict against the paper (two standard errors), and the change packing by packing.",
        "",
        markdown_table(
            [
                "entry",
                "paper",
                "friction 2 for the pulse (the pipeline)",
                "friction 2 from the checkpoint",
                "change",
            ],
            rows,
        ),
    ]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(args.out)


if __name__ == "__main__":
    main()
