"""How many contacts, and how many sliding contacts, lie at each orientation (Fig. 12), over
the packings of finished models.

    python analysis/sliding_orientations.py --model ../runs/reproduction/defaults_1024 [--model ...]
        --out docs/reproduction/sliding_orientations.md

Fig. 12 counts contacts per radian and per grain against theta, all of them and the sliding
ones; Sec. 4.5 says of it that the largest number of sliding contacts lie at theta = +-pi/4,
more at theta < 0 than at theta > 0, and that bringing the strain rate to zero reduces this
asymmetry. For each model, mode and state (the deforming packing at the plan's strain, the
static one, the plan's longest stop), from one step of each packing's own state: the contacts
and the sliding contacts per radian and per grain within pi/16 of 0, pi/4, -pi/4 and pi/2,
the sliding ones near -pi/4 minus near pi/4 (packing by packing), and the sliding contacts
per grain (the density's integral, M_s per grain); mean +- standard error over the packings.
The models need their runs (the packings' checkpoints and states), not their results alone.
"""

import argparse
from pathlib import Path

import numpy as np

from _runs import packings_with_states, refuse_unwritable
from granacoustics.errors import ParameterError
from granacoustics.measure.fabric import contact_angles, orientation_density_near
from granacoustics.paper.ensemble import ORIENTATIONS, mean_and_error, mean_error_text
from granacoustics.paper.pipeline import deformed_checkpoint, markdown_table
from granacoustics.runs.network import contact_network

LABELS = ("0", "pi/4", "-pi/4", "pi/2")


def densities(network):
    """(contacts, sliding contacts) per radian and per grain near each of ORIENTATIONS, two
    arrays (4,), and the sliding contacts per grain, of a contact_network."""
    angles = contact_angles(network["dx"], network["dy"])
    n_grains = int(network["n_grains"])
    return (
        orientation_density_near(angles, n_grains, ORIENTATIONS),
        orientation_density_near(angles[network["sliding"]], n_grains, ORIENTATIONS),
        float(np.count_nonzero(network["sliding"]) / n_grains),
    )


def model_densities(model):
    """{(mode, state): (contacts (K, 4), sliding (K, 4), sliding per grain (K,))} over a
    model's K finished packings."""
    found = {}
    for _, plan, runs in packings_with_states(model):
        for mode, run in runs.items():
            starts = {"deforming": dict(checkpoint=deformed_checkpoint(plan, run)), "static": dict(state=plan.static)}
            for state, start in starts.items():
                found.setdefault((mode, state), []).append(densities(contact_network(run, **start)))
    return {
        key: tuple(np.array([packing[k] for packing in packings]) for k in range(3)) for key, packings in found.items()
    }


def rows_of(name, measured):
    """The page's rows of one model: each mode and state, mean ± standard error over its packings."""
    rows = []
    for (mode, state), (contacts, sliding, per_grain) in measured.items():
        # the asymmetry packing by packing: near -pi/4 minus near pi/4
        asymmetry = sliding[:, LABELS.index("-pi/4")] - sliding[:, LABELS.index("pi/4")]
        cells = [mean_error_text(*mean_and_error(v)) for v in (*contacts.T, *sliding.T, asymmetry, per_grain)]
        rows.append([f"{name}: {mode} {state}", str(len(per_grain)), *cells])
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", type=Path, action="append", required=True, help="a `granacoustics paper` directory")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    refuse_unwritable(parser, "--out", args.out)
    rows = []
    for model in args.model:
        try:
            rows += rows_of(model.name, model_densities(model))
        except ParameterError as error:
            parser.error(str(error))
    lines = [
        "# Contacts and sliding contacts by orientation (Fig. 12)",
        "",
        f"Made by `python analysis/sliding_orientations.py {' '.join(f'--model {m}' for m in args.model)} "
        f"--out {args.out}`. Per radian and per grain within pi/16 of each orientation (a window of pi/8), "
        "wall contacts excluded, one step after each packing's deforming checkpoint and its static state; the "
        "sliding ones near -pi/4 minus near pi/4, packing by packing; M_s per grain. Mean ± standard error over "
        "the packings. The paper (Sec. 4.5, compression): the largest number of sliding contacts at theta = "
        "±pi/4, more at theta < 0 than at theta > 0, the asymmetry reduced at zero strain rate.",
        "",
        markdown_table(
            [
                "model: mode state",
                "packings",
                *[f"contacts near {t}" for t in LABELS],
                *[f"sliding near {t}" for t in LABELS],
                "sliding: -pi/4 minus pi/4",
                "M_s per grain",
            ],
            rows,
        ),
    ]
    args.out.write_text("\n".join(lines) + "\n")
    print(args.out)


if __name__ == "__main__":
    main()
