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
with either non-sliding packing (mean +- standard error over the packings, the paper's
value) and the difference packing by packing; the static packing and c0 are the pipeline's.
"""

import argparse
import json
from pathlib import Path

import numpy as np

from granacoustics.paper.ensemble import finished_seeds, mean_and_error, mean_error_text, parse_seeds, verdicts
from granacoustics.paper.figures import MEASUREMENTS, PLAN, amplitude_key
from granacoustics.paper.pipeline import MODES, Plan, deformed_checkpoint, markdown_table, sweep_speeds
from granacoustics.runs.options import ReplayOptions, StateOptions
from granacoustics.runs.states import make_state
from granacoustics.runs.sweep import sweep
from granacoustics.storage.catalog import STATES, Catalog
from report import PAPER_TABLE2

FRICTION = 2.0  # the paper's non-sliding friction ratio
ROWS = ("loss_of_contacts", "sliding_contacts")


def load_seed_plan(seed):
    """The Plan a packing was run with (its plan.json)."""
    fields = json.loads((seed / PLAN).read_text())
    return Plan(**{k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()})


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


def rows_of_packing(measured, prepared, amplitude):
    """(2 rows, 2 modes, 2 signs, 2 ways) of one packing: Table 2's loss of contacts and
    sliding contacts with the pipeline's non-sliding packing (way 0) and the prepared one (1).
    measured: the packing's measurements.json; prepared: prepared_non_sliding's speeds."""

    def speed(mode, experiment, sign):
        return measured[mode][experiment][amplitude_key(sign * amplitude)][0]

    values = np.empty((2, 2, 2, 2))
    for m, mode in enumerate(MODES):
        for s, sign in enumerate((-1, 1)):
            c0, static = speed("compression", "undeformed", sign), speed(mode, "static", sign)
            for way, non_sliding in enumerate((speed(mode, "non_sliding", sign), prepared[mode][sign * amplitude])):
                values[:, m, s, way] = ((non_sliding - c0) / c0, (static - non_sliding) / c0)
    return values


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", type=Path, required=True, help="a `granacoustics paper --seeds` directory")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seeds", default=None, help="e.g. 1-4 (default: every finished packing)")
    args = parser.parse_args()
    seeds = finished_seeds(args.model)
    if args.seeds is not None:
        wanted = parse_seeds(args.seeds)
        seeds = {s: d for s, d in seeds.items() if s in wanted}
    if len(seeds) < 2:
        parser.error(f"--model {args.model}: {len(seeds)} finished packings of those asked for; at least 2")
    values = []
    for directory in seeds.values():
        plan = load_seed_plan(directory)
        measured = json.loads((directory / MEASUREMENTS).read_text())
        values.append(rows_of_packing(measured, prepared_non_sliding(directory, plan), plan.table_amplitude))
    values = np.array(values)  # (packings, row, mode, sign, way)
    mean, error = mean_and_error(values)
    change_mean, change_error = mean_and_error(values[..., 1] - values[..., 0])
    rows = []
    for r, row in enumerate(ROWS):
        for m, mode in enumerate(MODES):
            for s, sign in enumerate(("p_a<0", "p_a>0")):
                paper = PAPER_TABLE2[row][2 * m + s]
                cells = [
                    f"{mean_error_text(mean[r, m, s, w], error[r, m, s, w])} "
                    f"({verdicts(mean[r, m, s, w], error[r, m, s, w], paper).item()})"
                    for w in range(2)
                ]
                change = mean_error_text(change_mean[r, m, s], change_error[r, m, s])
                moves = " (moves)" if abs(change_mean[r, m, s]) > 2 * change_error[r, m, s] else ""
                rows.append([f"{row}, {mode} {sign}", f"{paper:+.3f}", *cells, change + moves])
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
