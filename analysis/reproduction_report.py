"""The reproduction study beside the paper: every model's ensemble, with verdicts.

    python analysis/reproduction_report.py --runs ../runs/reproduction --out docs/reproduction/ensemble.md
        [--baseline paper_1024]

RUNS holds one `granacoustics paper --seeds` directory per model and size
(studies/reproduction/run.sh makes them: NAME_GRAINS/ensemble.json), or their results
alone (studies/results/reproduction). Written: each model's choices and packings, and
how many of its entries agree; Tables 2 and 5 with the paper's value, each model's mean
+- standard error over its packings and the verdict (agrees within two standard errors,
or differs); each model's change of every entry from the baseline, packing by
packing where they share packings (the same seeds and size), else between independent
packings (another size); the verdicts of the baseline entry by entry, with the models
whose change moves a differing entry towards the paper's value beyond two standard
errors (the measured causes); the static states' sign gap at every amplitude (judged at
the tables' amplitude against the one Table 2 implies); the baseline's model at every size
it was run at, with each entry's change from the baseline and whether it moves towards the
paper's value; the sliding contacts beside the paper's statements of Sec. 4.5; the fits that time no front
(noisy_fits), which every number of sound leaves out (the ensembles' "fronts"); the
compute each packing took, the biaxial runs' pace and from it the cost of the paper's 128 x 128;
OUT_entries.png, every entry of each model beside the paper's; and OUT_curves.png, each model's
stress ratio and M_s against strain.
"""

import argparse
import json
from pathlib import Path

import numpy as np

from _runs import refuse_unwritable
from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.paper.ensemble import (
    ENSEMBLE,
    NOISY_FIT,
    biaxial_of,
    finished_seeds,
    independent_difference,
    mean_error_text,
    measured_counts,
    noisy_fit_lines,
    paired_difference,
    read_ensemble,
    verdicts,
)
from granacoustics.paper.pipeline import EXPERIMENTS, MODES, TIMINGS, markdown_table
from report import PAPER_TABLE2, PAPER_TABLE5

SIGNS = ("p_a<0", "p_a>0")
PAPER_GRAINS = 128 * 128
# Sec. 4.5, the compression: about half the contacts near theta = 0 slide, a third to a half
# at +-pi/4, about 14 % at +-pi/2
PAPER_SLIDING = ("about 0.5", "1/3 to 1/2", "1/3 to 1/2", "about 0.14")


def cell(mean, error, verdict=None, counted=None):
    """mean ± error (verdict); "over K packings" where the entry has fewer than its model."""
    notes = [verdict] if verdict else []
    if counted is not None:
        notes.append(f"over {counted} packing" + "s" * (counted != 1))
    text = mean_error_text(mean, error)
    return text if not notes else f"{text} ({'; '.join(notes)})"


def choices(directory):
    """A model's choices, from the scene its first packing was run with."""
    scene = load_scene(next(iter(finished_seeds(directory).values())) / "scene.toml")
    rolling = f"mu_r = {scene.rolling.mu:g}" if scene.rolling.enabled else "off"
    return (
        f"slip {scene.contact.slip_rule}"
        + (f" (tau = {scene.contact.slip_time:g} t_a)" if scene.contact.slip_time else ""),
        "absorbing " + ", ".join(scene.walls.absorbing) + f" ({scene.walls.absorbing_rule.replace('_', ' ')})",
        f"rolling {rolling}",
        f"dt = t_c / {1.0 / scene.contact.timestep_fraction:.3g}",
    )


def entries(ensemble, name):
    """(labels, mean, error, per-packing values (K, n)) of Table 2 ("table2") or Table 5 ("table5")
    of an ensemble's fits that time a front (its "fronts": a packing's value NaN where a fit of it
    does not)."""
    ensemble = ensemble["fronts"]
    labels, means, errors, values = [], [], [], []
    if name == "table2":
        items = [(f"{row}, {mode}", ensemble["table2"][mode][row]) for row in PAPER_TABLE2 for mode in MODES]
    else:
        items = [(e, ensemble["table5"][e]) for e in EXPERIMENTS]
    for label, entry in items:
        for k, sign in enumerate(SIGNS):
            labels.append(f"{label} {sign}")
            means.append(entry["mean"][k])
            errors.append(entry["error"][k])
            values.append(np.asarray(entry["packings"])[:, k])
    return labels, np.array(means), np.array(errors), np.array(values).T


def fewer_packings(values, i):
    """How many packings entry i of `values` (K, n) is over, if fewer than the K of its model; else None."""
    counted = int(measured_counts(values)[i])
    return counted if counted < len(values) else None


def paper_values(name):
    if name == "table2":
        return np.array([PAPER_TABLE2[row][2 * m + k] for row in PAPER_TABLE2 for m in range(2) for k in range(2)])
    return np.array([v for e in EXPERIMENTS for v in PAPER_TABLE5[e]])


def difference(models, name, baseline, values, baseline_values):
    """(mean, error, how) of a model's entries minus the baseline's: packing by packing if
    both ran the same packings (one size, shared seeds), else between their ensembles."""
    if models[name]["grains"] == models[baseline]["grains"]:
        mean, error, counted = paired_difference(
            values, models[name]["seeds"], baseline_values, models[baseline]["seeds"]
        )
        return mean, error, f"paired, {np.max(counted)} packings"
    mean, error = independent_difference(values, baseline_values)
    return mean, error, f"independent, {models[name]['packings']} and {models[baseline]['packings']} packings"


def causes(gap, changes):
    """The models whose change moves an entry towards the paper's value beyond two
    standard errors, with the share of the gap (paper - ours) it closes. gap: a number;
    changes: {model: (change, error)}."""
    found = [
        f"{n} {mean_error_text(m, e)} ({100 * m / gap:.0f} % of the gap)"
        for n, (m, e) in changes.items()
        if np.sign(m) == np.sign(gap) and abs(m) > 2 * e
    ]
    return "; ".join(found) if found else ("none of the models" if changes else "no other model yet")


def size_trend(gap, change, error):
    """Where a change of size moves an entry beyond two standard errors: "towards the paper"
    if along gap (paper - baseline), "away from the paper" if against it, else None."""
    if not abs(change) > 2 * error:
        return None
    return "towards the paper" if np.sign(change) == np.sign(gap) else "away from the paper"


def size_rows(models, baseline, sizes, columns, gaps, table_amplitude):
    """One row per entry of Tables 2 and 5 and per static sign gap at the tables' amplitude:
    the paper's value, the baseline's model at each size, and each size's change from the
    baseline between independent packings, with its trend. sizes: the models of the
    baseline's choices at other numbers of grains; gaps: {mode: the sign gap Table 2 implies}."""
    rows = []
    for name in columns:
        reference = paper_values(name)
        labels, mean, error, values = columns[name][baseline]
        for i, label in enumerate(labels):
            row = [f"{'Table 2' if name == 'table2' else 'Table 5'}: {label}", f"{reference[i]:+.3f}"]
            row += [mean_error_text(columns[name][n][1][i], columns[name][n][2][i]) for n in (baseline, *sizes)]
            for n in sizes:
                change, change_error = independent_difference(columns[name][n][3][:, i], values[:, i])
                row.append(cell(change, change_error, size_trend(reference[i] - mean[i], change, change_error)))
            rows.append(row)
    for mode, implied in gaps.items():
        at_sizes = {n: sign_gap_at(models[n], f"{mode} static", table_amplitude) for n in (baseline, *sizes)}
        mean, _, values = at_sizes[baseline]
        row = [f"static sign gap, {mode}", f"{implied:+.3f} (implied)"]
        row += [mean_error_text(m, e) for m, e, _ in at_sizes.values()]
        for n in sizes:
            change, change_error = independent_difference(at_sizes[n][2], values)
            row.append(cell(change, change_error, size_trend(implied - mean, change, change_error)))
        rows.append(row)
    return rows


def sign_gap_at(ensemble, state, amplitude):
    """(mean, error, per-packing values (K,)) of a state's sign gap at |p_a| = amplitude."""
    entry = ensemble["fronts"]["sign_gap"][state]
    k = int(np.flatnonzero(np.isclose(ensemble["amplitudes"], amplitude, rtol=1e-9, atol=0.0))[0])
    return entry["mean"][k], entry["error"][k], np.asarray(entry["packings"], dtype=float)[:, k]


def agreeing(columns, name):
    """ "A of J" for a model: of its J entries of Tables 2 and 5 that can be judged (those with a
    spread over packings), the A that agree with the paper's within two standard errors."""
    judged = np.concatenate(
        [verdicts(columns[table][name][1], columns[table][name][2], paper_values(table)) for table in columns]
    )
    return f"{np.sum(judged == 'agrees')} of {np.sum(np.isin(judged, ('agrees', 'differs')))}"


def cost_hours(directory):
    """Median wall hours of a packing's whole pipeline: its stages added up (timings.json),
    the biaxial runs at least as long as the longer mode's timed checkpoints (the two run side
    by side), whose CPU seconds add up over every resumption, where timings.json's stage
    counts only from the last one."""
    hours = []
    for seed in finished_seeds(directory).values():
        stages = json.loads((seed / TIMINGS).read_text())
        runs = biaxial_of(seed)
        stages["deform"] = max(stages.get("deform", 0.0), *(runs[mode]["timed_cpu_seconds"] for mode in MODES))
        hours.append(sum(stages.values()) / 3600)
    return float(np.median(hours))


def biaxial_pace(directory, grains):
    """(CPU ns per grain-step of the packings' biaxial runs, both modes side by side, one
    core each: the median over packings; the median steps of their compressions), or None
    if no run timed its checkpoints."""
    paces, steps = [], []
    for seed in finished_seeds(directory).values():
        runs = biaxial_of(seed)
        counted = sum(runs[mode]["timed_steps"] for mode in MODES)
        if counted:
            paces.append(1e9 * sum(runs[mode]["timed_cpu_seconds"] for mode in MODES) / (counted * grains))
            steps.append(runs["compression"]["last_step"])
    return (float(np.median(paces)), float(np.median(steps))) if paces else None


def paper_size_cost(pace, grains):
    """A biaxial run of the paper's 128 x 128 grains at `pace` = (ns per grain-step, steps
    at `grains`): (its steps, the hours on one core). The timestep goes as the grain size,
    1/sqrt(N) at a fixed box, so the steps to a strain go as sqrt(N)."""
    ns, steps = pace
    paper_steps = steps * np.sqrt(PAPER_GRAINS / grains)
    return paper_steps, ns * 1e-9 * PAPER_GRAINS * paper_steps / 3600


def entries_figure(columns, names):
    """Every entry of Tables 2 and 5: each model's mean with a bar of two standard errors (the
    verdict's reach; none for a model of one packing), the paper's value as a black diamond; the
    entries of no spread (every packing of every model the same) left out."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spread = {table: np.any([columns[table][n][2] != 0 for n in names], axis=0) for table in columns}
    heights = [max(int(np.sum(spread[table])), 1) for table in columns]
    figure, axes = plt.subplots(
        1, len(columns), figsize=(12, 0.32 * max(heights) + 1.5), layout="constrained", width_ratios=heights
    )
    offsets = 0.6 * (np.arange(len(names)) - (len(names) - 1) / 2) / max(len(names), 2)
    for ax, (table, title) in zip(axes, (("table2", "Table 2"), ("table5", "Table 5"))):
        shown = np.flatnonzero(spread[table])
        rows = np.arange(len(shown))[::-1]
        for k, name in enumerate(names):
            labels, mean, error, _ = columns[table][name]
            ax.errorbar(
                mean[shown], rows - offsets[k], xerr=2 * error[shown], fmt="o", ms=3, lw=1, color=f"C{k}", label=name
            )
        ax.plot(paper_values(table)[shown], rows, "D", color="black", ms=5, label="paper")
        ax.set_yticks(rows, [labels[i] for i in shown], fontsize=7)
        ax.axvline(0.0, color="grey", lw=0.5)
        ax.set_title(title)
        ax.set_xlabel(r"$\Delta c / c_0$" if table == "table2" else "anisotropy")
    axes[0].legend(fontsize=7, loc="lower left")
    return figure


def curves_figure(models, names):
    """Each model's stress ratio and M_s against |eps_yy| in both modes: the mean over its
    packings and a band of one spread (the packings' standard deviation)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(2, 2, figsize=(10, 7), layout="constrained", sharex=True)
    for k, name in enumerate(names):
        for column, mode in enumerate(MODES):
            curves = models[name]["curves"][mode]
            strain = 100 * np.asarray(curves["strain"])
            for row, key in enumerate(("stress_ratio", "sliding_contacts")):
                mean, error = np.asarray(curves[key]["mean"]), np.asarray(curves[key]["error"])
                spread = error * np.sqrt(models[name]["packings"])
                ax = axes[row, column]
                ax.plot(strain, mean, color=f"C{k}", lw=1, label=name)
                ax.fill_between(strain, mean - spread, mean + spread, color=f"C{k}", alpha=0.2, lw=0)
                ax.set_title(mode)
    axes[0, 0].set_ylabel(r"$(\sigma_1 - \sigma_2)/(\sigma_1 + \sigma_2)$")
    axes[1, 0].set_ylabel(r"sliding contacts $M_s$")
    for ax in axes[1]:
        ax.set_xlabel(r"$|\varepsilon_{yy}|$ (%)")
    axes[0, 0].legend(fontsize=7)
    return figure


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=Path, required=True)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--baseline", default="paper_1024", help="the model the others are compared with")
    args = parser.parse_args()
    if not args.runs.is_dir():
        parser.error(f"--runs {args.runs}: no such directory")
    refuse_unwritable(parser, "--out", args.out)
    try:
        models = {d.name: read_ensemble(d) for d in sorted(args.runs.iterdir()) if d.is_dir()}
    except ParameterError as error:
        parser.error(str(error))
    models = {name: ensemble for name, ensemble in models.items() if ensemble is not None}
    if args.baseline not in models:
        parser.error(f"--baseline {args.baseline}: no {ENSEMBLE} in {args.runs / args.baseline}")
    earlier = [n for n, ensemble in models.items() if "fronts" not in ensemble]
    if earlier:
        parser.error(
            f"{', '.join(earlier)}: {ENSEMBLE} from an earlier granacoustics, without the fits that time no front "
            "left out: run its `granacoustics paper` command again (it aggregates the finished packings)"
        )
    names = [args.baseline] + [n for n in models if n != args.baseline]
    paces = {n: biaxial_pace(args.runs / n, models[n]["grains"]) for n in names}
    tables = (("table2", "Table 2: relative losses of sound speed"), ("table5", "Table 5: anisotropy"))
    columns = {name: {n: entries(models[n], name) for n in names} for name, _ in tables}
    lines = [
        "# The reproduction study, model by model",
        "",
        f"Made by `python analysis/reproduction_report.py --runs {args.runs} --out {args.out}` from the runs of",
        "`studies/reproduction/run.sh`. Each entry: mean ± standard error of the mean over the packings (grain",
        "seeds); a verdict against the paper: agrees within two standard errors, or differs. The fits that time no",
        "front (listed at the end) are left out: such an entry is over the packings whose fits all time one.",
        "",
        "## Models",
        "",
        markdown_table(
            [
                "model",
                "grains",
                "packings (seeds)",
                "choices",
                "wall-clock hours per packing (both cores; pauses included)",
                "biaxial: CPU ns per grain-step",
                "entries of Tables 2 and 5 that agree",
            ],
            [
                [
                    n,
                    str(models[n]["grains"]),
                    f"{models[n]['packings']} ({models[n]['seeds']})",
                    "; ".join(choices(args.runs / n)),
                    f"{cost_hours(args.runs / n):.2f}",
                    f"{paces[n][0]:.1f}" if paces[n] else "not timed",
                    agreeing(columns, n),
                ]
                for n in names
            ],
        ),
    ]
    timed = [n for n in names if paces[n]]
    if timed:
        largest = max(timed, key=lambda n: models[n]["grains"])
        steps, hours = paper_size_cost(paces[largest], models[largest]["grains"])
        grains, (ns, compression_steps) = models[largest]["grains"], paces[largest]
        lines += [
            "",
            f"The paper's size from the pace of {largest} ({grains} grains, {ns:.1f} ns per grain-step): a biaxial "
            f"run of {PAPER_GRAINS} grains to the same strain takes about {steps:.3g} steps (its compression's "
            f"{compression_steps:.3g} x sqrt({PAPER_GRAINS}/{grains}): the timestep goes as the grain size), "
            f"**{hours:.0f} hours on one core** at that pace, each of its two modes; the states after it add what "
            "they add here (the table's hours).",
        ]
    changes = {
        name: {
            n: difference(models, n, args.baseline, columns[name][n][3], columns[name][args.baseline][3])
            for n in names[1:]
        }
        for name, _ in tables
    }
    rows, base = [], models[args.baseline]
    for name, title in tables:
        reference = paper_values(name)
        labels, mean, error, values = columns[name][args.baseline]
        judged = verdicts(mean, error, reference)
        for i, label in enumerate(labels):
            moved = {n: (changes[name][n][0][i], changes[name][n][1][i]) for n in names[1:]}
            cause = causes(reference[i] - mean[i], moved) if judged[i] == "differs" else ""
            counted = fewer_packings(values, i)
            rows.append(
                [
                    f"{title.split(':')[0]}: {label}",
                    f"{reference[i]:+.3f}",
                    cell(mean[i], error[i], counted=counted),
                    judged[i],
                    cause,
                ]
            )
    overview = args.out.with_name(args.out.stem + "_entries.png")
    entries_figure(columns, names).savefig(overview, dpi=110)
    lines += [
        "",
        "## Every entry beside the paper's",
        "",
        "Each model's mean and a bar of two standard errors (an entry agrees where its bar reaches the paper's",
        "diamond); the entries without spread over packings are left out.",
        "",
        f"![entries]({overview.name})",
        "",
        f"## Verdicts: {args.baseline} ({base['packings']} packings of {base['grains']} grains)",
        "",
        "Where the baseline differs from the paper, the models whose change (next sections) moves the entry towards",
        "the paper's value by more than two standard errors, and the share of the gap each closes.",
        "",
        markdown_table(["entry", "paper", args.baseline, "verdict", "moved towards the paper by"], rows),
    ]
    for name, title in tables:
        reference = paper_values(name)
        labels = columns[name][args.baseline][0]
        rows = []
        for i, label in enumerate(labels):
            row = [label, f"{reference[i]:+.3f}"]
            for n in names:
                _, mean, error, values = columns[name][n]
                verdict = verdicts(mean[i], error[i], reference[i]).item()
                row.append(cell(mean[i], error[i], verdict, fewer_packings(values, i)))
            rows.append(row)
        lines += [
            "",
            f"## {title} (p_a = ±{models[names[0]]['table_amplitude']:g})",
            "",
            markdown_table(["entry", "paper", *names], rows),
        ]
        if changes[name]:
            rows = [
                [label]
                + [
                    cell(mean[i], error[i], "moves" if abs(mean[i]) > 2 * error[i] else None)
                    for mean, error, _ in changes[name].values()
                ]
                for i, label in enumerate(labels)
            ]
            lines += [
                "",
                f"### Sensitivity: each model minus {args.baseline}",
                "",
                "(moves: the change exceeds two standard errors; each model's column says which packings it shares)",
                "",
                markdown_table(["entry", *[f"{n} ({how})" for n, (_, _, how) in changes[name].items()]], rows),
            ]
    amplitudes = models[names[0]]["amplitudes"]
    # the static speed is c0 (1 + loss of contacts + sliding contacts) at each sign (Table 2's rows)
    gap = {
        mode: sum(
            PAPER_TABLE2[row][2 * m + 1] - PAPER_TABLE2[row][2 * m] for row in ("loss_of_contacts", "sliding_contacts")
        )
        for m, mode in enumerate(MODES)
    }
    table_amplitude = models[names[0]]["table_amplitude"]

    def judged(m, e, mode, amplitude):
        return verdicts(m, e, gap[mode]).item() if np.isclose(amplitude, table_amplitude, rtol=1e-9, atol=0.0) else None

    rows = [
        [f"{n}: {state}"]
        + [
            cell(m, e, judged(m, e, state.split()[0], a), counted=fewer_packings(np.array(gaps["packings"]), k))
            for k, (m, e, a) in enumerate(zip(gaps["mean"], gaps["error"], amplitudes))
        ]
        for n in names
        for state in ("compression static", "extension static")
        if (gaps := models[n]["fronts"]["sign_gap"].get(state))
    ]
    lines += [
        "",
        "## The static state's sign gap (c(+p_a) - c(-p_a)) / c0",
        "",
        f"The paper's Table 2 implies {gap['compression']:+.3f} (compression) and {gap['extension']:+.3f} "
        f"(extension) at p_a = ±{table_amplitude:g}; the verdicts at that amplitude are against these.",
        "",
        markdown_table(["model: state", *[f"±{a:g}" for a in amplitudes]], rows),
    ]
    baseline_choices = choices(args.runs / args.baseline)
    sizes = sorted(
        (n for n in names[1:] if models[n]["grains"] != base["grains"] and choices(args.runs / n) == baseline_choices),
        key=lambda n: models[n]["grains"],
    )
    if sizes:
        described = [
            f"{n} ({models[n]['grains']} grains, {models[n]['packings']} packing{'s' * (models[n]['packings'] != 1)})"
            for n in (args.baseline, *sizes)
        ]
        lines += [
            "",
            f"## Size: {args.baseline}'s model at every size",
            "",
            f"The baseline's choices at each number of grains run, p_a = ±{table_amplitude:g}; each size's change from",
            "the baseline is between independent packings (the two standard errors in quadrature), marked where it",
            "exceeds two standard errors: towards the paper's value or away from it.",
            "",
            markdown_table(
                ["entry", "paper", *described, *[f"{n} - {args.baseline}" for n in sizes]],
                size_rows(models, args.baseline, sizes, columns, gap, table_amplitude),
            ),
        ]
    rows = []
    for n in names:
        for state, entry in models[n]["sliding"].items():
            rows.append(
                [
                    f"{n}: {state}",
                    cell(entry["sliding_per_grain"]["mean"], entry["sliding_per_grain"]["error"]),
                    cell(entry["sliding_fraction"]["mean"], entry["sliding_fraction"]["error"]),
                ]
                + [cell(m, e) for m, e in zip(entry["near"]["mean"], entry["near"]["error"])]
            )
    lines += [
        "",
        "## Sliding contacts (Fig. 12, Sec. 4.5)",
        "",
        "Fraction of the contacts within pi/16 of each orientation that slide; the paper's (compression): "
        + ", ".join(f"{t}: {v}" for t, v in zip(("0", "pi/4", "-pi/4", "pi/2"), PAPER_SLIDING))
        + ".",
        "",
        markdown_table(
            ["model: state", "M_s per grain", "sliding fraction", "near 0", "near pi/4", "near -pi/4", "near pi/2"],
            rows,
        ),
    ]
    lines += [
        "",
        "## Fits that time no front",
        "",
        f"Every fit whose error is over {NOISY_FIT:g} times the median of its state's fits over the model's",
        "packings (arrival times that are not a front's, e.g. of an event the pulse sets off); every mean above",
        "leaves them out.",
        "",
        *noisy_fit_lines({n: models[n] for n in names}),
    ]
    figure = args.out.with_name(args.out.stem + "_curves.png")
    curves_figure(models, names).savefig(figure, dpi=110)
    lines += [
        "",
        "## Stress ratio and sliding contacts against strain (Figs. 1 and 3)",
        "",
        f"![curves]({figure.name})",
    ]
    args.out.write_text("\n".join(lines) + "\n")
    print(args.out)


if __name__ == "__main__":
    main()
