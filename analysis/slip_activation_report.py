"""The slip-activation study (Eq. 13, Sec. 5.2): stress, sliding and sound against tau.

    python analysis/slip_activation_report.py --runs ../runs/slip_activation \
        --tau0 ../runs/reproduction/paper_1024 --out docs/slip_activation

RUNS holds the ensembles of studies/slip_activation/run.sh (tau_T_GRAINS/ensemble.json,
T in t_a); --tau0 is the paper's slip rule on the same packings (tau = 0), whose grain
count picks the sweep's ensembles. Written to OUT: stress_ratio.png and sliding_contacts.png
(the mode's curves, mean and spread over the packings, one per tau), sound.png (the static
state's sign gap at the smallest amplitudes, the Table 2 sliding-contact row and the deforming
packing's speed against tau), window.png (the stress ratio's change at the last strain and the
sign gap at the smallest amplitude against tau, each beside the band it must stay in), and
numbers.md: the same numbers, and for each tau whether its stress curve stays within the spread
of tau = 0 (each packing against itself) and whether its sign gap is still there (beyond two
standard errors over the packings and two fit resolutions of one packing's gap), with tau also
in units of the imposed strain rate's time (tau eps'), and the answer over them: the taus that
keep the curve with the gap gone (the window), or the largest that keeps the curve and the
smallest whose gap is gone; then the last strain's stress ratio, M_s and pulse speeds. The sound
leaves out the fits that time no front (the ensembles' "fronts"); numbers.md also gives it with
every fit kept, for the taus that have such fits.
"""

import argparse
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from _runs import refuse_unwritable  # noqa: E402
from granacoustics.errors import ParameterError  # noqa: E402
from granacoustics.model.scene import load_scene  # noqa: E402
from granacoustics.paper.ensemble import (  # noqa: E402
    ENSEMBLE,
    NOISY_FIT,
    mean_error_text,
    noisy_fit_lines,
    paired_difference,
    read_ensemble,
)
from granacoustics.paper.figures import amplitude_key  # noqa: E402
from granacoustics.paper.pipeline import markdown_table  # noqa: E402


def load(runs, tau0):
    """{tau: ensemble} with tau = 0 from tau0, the rest from RUNS/tau_T_N, N the grains of
    tau0's (a sweep at another size is another study)."""
    found = {0.0: read_ensemble(tau0)}
    grains = found[0.0]["grains"]
    for directory in runs.iterdir():
        match = re.fullmatch(rf"tau_([0-9.e+-]+)_{grains}", directory.name)
        if match and (ensemble := read_ensemble(directory)) is not None:
            found[float(match[1])] = ensemble
    return dict(sorted(found.items()))


def curve_departure(curve, reference):
    """Largest |mean - reference mean| over the strain grid, in units of the spread (the
    packings' standard deviation, sqrt(K) x the standard error) of both, added in quadrature."""
    spread = np.hypot(np.asarray(curve["error"]), np.asarray(reference["error"])) * np.sqrt(len(curve["packings"]))
    difference = np.abs(np.asarray(curve["mean"]) - np.asarray(reference["mean"]))
    finite = np.isfinite(difference) & (spread > 0)
    return float(np.max(difference[finite] / spread[finite])) if finite.any() else float("nan")


def paired_curve_change(curve, seeds, reference, reference_seeds):
    """The curve minus tau = 0's packing by packing (the seeds both have: the same packing
    twice): its largest |mean| over the strains in units of tau = 0's spread there (the
    packings' standard deviation), and at the last strain its mean, standard error and tau =
    0's spread. A sharper look than curve_departure, which also holds the packings' own scatter."""
    mean, error, _ = paired_difference(curve["packings"], seeds, reference["packings"], reference_seeds)
    spread = np.nanstd(np.asarray(reference["packings"], dtype=float), axis=0, ddof=1)
    finite = np.isfinite(mean) & (spread > 0)
    largest = float(np.max(np.abs(mean[finite]) / spread[finite])) if finite.any() else float("nan")
    return largest, float(mean[-1]), float(error[-1]), float(spread[-1])


def draw_window(path, mode, taus, changes, gaps, reference_gap, amplitude, last_strain):
    """window.png: against tau, the stress ratio at the last strain (%) minus tau = 0's (packing
    by packing, two standard errors) inside tau = 0's spread, and the static sign gap at the
    smallest |p_a| (two standard errors) inside two resolutions: where both points lie in
    their bands, the window. changes: (T, 4) of paired_curve_change; gaps: (T, 3) mean, error,
    resolution; reference_gap: tau = 0's mean gap."""
    changes, gaps = np.asarray(changes), np.asarray(gaps)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained")
    axes[0].fill_between(
        taus, -changes[:, 3], changes[:, 3], color="0.85", label=f"tau = 0's spread at {last_strain:g} %"
    )
    axes[0].errorbar(taus, changes[:, 1], 2 * changes[:, 2], marker="o", capsize=2)
    axes[0].set_ylabel(f"stress ratio at {last_strain:g} % minus tau = 0's")
    axes[1].fill_between(taus, -2 * gaps[:, 2], 2 * gaps[:, 2], color="0.85", label="two resolutions")
    axes[1].errorbar(taus, gaps[:, 0], 2 * gaps[:, 1], marker="o", capsize=2)
    axes[1].axhline(reference_gap, ls=":", color="k", label=f"tau = 0: {reference_gap:+.3f}")
    axes[1].set_ylabel(f"static sign gap at p_a = ±{amplitude:g}")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("tau (t_a)")
        ax.legend(fontsize=7)
    fig.suptitle(f"{mode}: the same packings at every tau; error bars two standard errors")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def last_values(tau, ensemble, mode, amplitude):
    """A row of the table at the last strain: tau, the stress ratio and M_s there, and the
    pulse speeds of the deforming, static and non-sliding states at `amplitude` (a
    measurements key), each "mean ± error" (the mean alone for one packing)."""
    curves, speeds = ensemble["curves"][mode], ensemble["fronts"]["pulse_speeds"][mode]
    entries = [
        {key: curves[name][key][-1] for key in ("mean", "error")} for name in ("stress_ratio", "sliding_contacts")
    ]
    entries += [speeds.get(state, {}).get(amplitude) for state in ("deforming", "static", "non_sliding")]
    digits = [3, 0, 3, 3, 3]
    return [f"{tau:g}"] + [
        (f"{e['mean']:.{d}f}" + ("" if np.isnan(e["error"]) else f" ± {e['error']:.{d}f}")) if e else ""
        for e, d in zip(entries, digits, strict=True)
    ]


def sign_gap_present(gap, error, resolution):
    """Whether a mean sign gap is beyond two standard errors over the packings and two
    resolutions of one packing's gap: one below what a packing's strip fits resolve is no gap,
    however many packings agree on it. Arrays of one shape in, booleans out."""
    return np.abs(gap) > 2 * np.maximum(error, resolution)


def packings_text(counts):
    """ "K packings", or "K1, K2 packings" where the entries are over different numbers."""
    counts = [int(c) for c in np.atleast_1d(counts)]
    numbers = f"{counts[0]}" if len(set(counts)) == 1 else ", ".join(map(str, counts))
    return numbers + (" packing" if counts == [1] * len(counts) else " packings")


def sliding_change(source, seeds, reference, reference_seeds, mode):
    """The Table 2 sliding-contact row of `source` (an ensemble, or its "fronts") minus that
    of tau = 0's, taken packing by packing over the seeds both have (a seed's packing is the
    same under either rule: it is made without friction), as "mean ± error, mean ± error
    (K packings)"."""
    row, base = source["table2"][mode]["sliding_contacts"], reference["table2"][mode]["sliding_contacts"]
    mean, error, counted = paired_difference(row["packings"], seeds, base["packings"], reference_seeds)
    return ", ".join(mean_error_text(m, e) for m, e in zip(mean, error)) + f" ({packings_text(counted)})"


def sound_cells(source, seeds, reference, reference_seeds, mode, amplitudes):
    """A row's sound columns for `source` (an ensemble, or its "fronts", against tau = 0's
    alike): the static sign gap at each of the first `amplitudes` (mean ± error; the
    resolution; the packings where not all have it) and the sliding row's change; and the
    gap's verdict: "present" (sign_gap_present) at one of them at least, else "gone" if each
    has two packings or more, else "one packing" (no spread to judge by)."""
    gap = source["sign_gap"][f"{mode} static"]
    mean, error, resolution = (np.asarray(gap[key][:amplitudes]) for key in ("mean", "error", "resolution"))
    counted = gap.get("counted", [len(seeds)] * amplitudes)[:amplitudes]
    cells = [
        f"{mean_error_text(g, e, digits=4)}; resolution {r:.4f}" + ("" if c == len(seeds) else f"; {packings_text(c)}")
        for g, e, r, c in zip(mean, error, resolution, counted)
    ]
    cells.append(sliding_change(source, seeds, reference, reference_seeds, mode))
    if sign_gap_present(mean, error, resolution).any():
        return cells, "present"
    return cells, "gone" if min(counted) > 1 else "one packing"


def tau_window(verdicts, per_strain_time):
    """The answer of Sec. 5.2's question over the taus measured, one sentence: the taus whose
    stress curve is kept and whose sign gap is gone (the window, in t_a and tau eps'), or that
    none is, with the largest tau that keeps the curve and the smallest whose gap is gone.
    verdicts: {tau: (curve, gap)} of the taus > 0, each "kept"/"departs", "present"/"gone" or
    "one packing" (not judged: left out, and named)."""
    judged = {t: v for t, v in sorted(verdicts.items()) if "one packing" not in v}
    unjudged = [f"{t:g}" for t in sorted(verdicts) if t not in judged]
    window = [t for t, (curve, gap) in judged.items() if curve == "kept" and gap == "gone"]
    kept = [t for t, (curve, _) in judged.items() if curve == "kept"]
    gone = [t for t, (_, gap) in judged.items() if gap == "gone"]

    def taus(values):
        return ", ".join(f"{t:g} t_a (tau eps' {t * per_strain_time:.2g})" for t in values)

    if window:
        answer = f"**The window: tau = {taus(window)}**: the curve kept, the sign gap gone."
    else:
        clauses = "; ".join(
            [
                f"the largest tau that keeps the curve: {taus([max(kept)])}" if kept else "no tau keeps the curve",
                f"the smallest whose sign gap is gone: {taus([min(gone)])}" if gone else "no tau removes the sign gap",
            ]
        )
        answer = f"**No tau measured keeps the curve with the sign gap gone.** {clauses[0].upper()}{clauses[1:]}."
    if not judged:
        answer = "No tau has two packings yet: no answer."
    return answer + (f" Not judged (one packing): tau = {', '.join(unjudged)} t_a." if unjudged else "")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=Path, required=True)
    parser.add_argument("--tau0", type=Path, required=True, help="the ensemble of the paper's slip rule")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--mode", default="compression", choices=("compression", "extension"))
    args = parser.parse_args()
    if not args.runs.is_dir():
        parser.error(f"--runs {args.runs}: no such directory")
    if not (args.tau0 / ENSEMBLE).exists():
        parser.error(f"--tau0 {args.tau0}: no {ENSEMBLE}")
    scenes = sorted(args.tau0.glob("seed_*/scene.toml"))
    if not scenes:
        parser.error(f"--tau0 {args.tau0}: no seed_*/scene.toml, whose times tau eps' needs")
    refuse_unwritable(parser, "--out", args.out, directory=True)
    try:
        ensembles = load(args.runs, args.tau0)
    except ParameterError as error:
        parser.error(str(error))
    if len(ensembles) < 2:
        parser.error(f"--runs {args.runs}: no tau_T_{ensembles[0.0]['grains']}/{ENSEMBLE} yet to set beside tau = 0")
    earlier = [f"{tau:g}" for tau, ensemble in ensembles.items() if "fronts" not in ensemble]
    if earlier:
        parser.error(
            f"tau = {', '.join(earlier)}: {ENSEMBLE} from an earlier granacoustics, without the fits that time "
            "no front left out: run its `granacoustics paper` command again (it aggregates the finished packings)"
        )
    taus = list(ensembles)
    reference = ensembles[0.0]
    mode, amplitudes = args.mode, reference["amplitudes"]
    smallest = amplitudes[: max(1, len(amplitudes) // 2)]  # the small-amplitude half

    for key, label, name in (
        ("stress_ratio", r"$(\sigma_1 - \sigma_2)/(\sigma_1 + \sigma_2)$", "stress_ratio.png"),
        ("sliding_contacts", r"sliding contacts $M_s$ ($|D_t| \geq D_c$)", "sliding_contacts.png"),
    ):
        fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
        for k, (tau, ensemble) in enumerate(ensembles.items()):
            curves = ensemble["curves"][mode]
            strain = 100 * np.asarray(curves["strain"])
            mean, error = np.asarray(curves[key]["mean"]), np.asarray(curves[key]["error"])
            spread = error * np.sqrt(ensemble["packings"])
            colour = plt.cm.viridis(k / max(1, len(ensembles) - 1))
            ax.plot(strain, mean, color=colour, label=f"tau = {tau:g} t_a", lw=1)
            ax.fill_between(strain, mean - spread, mean + spread, color=colour, alpha=0.2, lw=0)
        ax.set_xlabel(r"$|\varepsilon_{yy}|$ (%)")
        ax.set_ylabel(label)
        ax.set_title(f"{mode}: mean and spread over the packings")
        ax.legend(fontsize=7)
        fig.savefig(args.out / name, dpi=120)
        plt.close(fig)

    # the sound as the fits that time a front give it (a fit that times an event is no speed)
    fronts = [e["fronts"] for e in ensembles.values()]
    x = np.array([t if t > 0 else min(t for t in taus if t > 0) / 10 for t in taus])  # tau = 0 drawn a decade left
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), layout="constrained")
    gaps, gap_errors = (np.array([f["sign_gap"][f"{mode} static"][key] for f in fronts]) for key in ("mean", "error"))
    for k, a in enumerate(smallest):
        axes[0].errorbar(x, gaps[:, k], 2 * gap_errors[:, k], marker="o", capsize=2, label=f"p_a = ±{a:g}")
    axes[0].set_ylabel("static sign gap (c(+) - c(-)) / c0")
    sliding = [f["table2"][mode]["sliding_contacts"] for f in fronts]
    for k, sign in enumerate(("p_a < 0", "p_a > 0")):
        axes[1].errorbar(
            x, [s["mean"][k] for s in sliding], [2 * s["error"][k] for s in sliding], marker="o", capsize=2, label=sign
        )
    axes[1].set_ylabel("Table 2: sliding contacts")
    amplitude = amplitude_key(reference["table_amplitude"])
    deforming = [f["pulse_speeds"][mode]["deforming"][amplitude] for f in fronts]
    axes[2].errorbar(x, [d["mean"] for d in deforming], [2 * d["error"] for d in deforming], marker="o", capsize=2)
    axes[2].set_ylabel(f"deforming speed (v_a), p_a = {float(amplitude):g}")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("tau (t_a); tau = 0 drawn a decade left")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle(f"{mode}: error bars two standard errors; fits that time no front left out")
    fig.savefig(args.out / "sound.png", dpi=120)
    plt.close(fig)

    # tau in units of the imposed strain rate's time 1/eps', the other scale of Sec. 5.2
    scene = load_scene(scenes[0])
    per_strain_time = scene.acoustic_time * scene.biaxial.strain_rate
    rows, every_fit, judged, changes = [], [], {}, []
    for tau, ensemble in ensembles.items():
        departure = curve_departure(ensemble["curves"][mode]["stress_ratio"], reference["curves"][mode]["stress_ratio"])
        seeds, reference_seeds = ensemble["seeds"], reference["seeds"]
        paired, curve = ["", ""], "kept"
        if tau > 0:
            changes.append(
                paired_curve_change(
                    ensemble["curves"][mode]["stress_ratio"],
                    seeds,
                    reference["curves"][mode]["stress_ratio"],
                    reference_seeds,
                )
            )
            paired = [f"{changes[-1][0]:.2f}", mean_error_text(*changes[-1][1:3], digits=4)]
            curve = "one packing" if ensemble["packings"] < 2 else "kept" if changes[-1][0] <= 1.0 else "departs"
        head = [f"{tau:g}", f"{tau * per_strain_time:.2g}", ensemble["packings"], f"{departure:.2f}", *paired]
        cells, gap = sound_cells(ensemble["fronts"], seeds, reference["fronts"], reference_seeds, mode, len(smallest))
        rows.append(head + cells[:-1] + ([cells[-1]] if tau > 0 else [""]) + [curve, gap])
        if tau > 0:
            judged[tau] = (curve, gap)
        every_cells, every_gap = sound_cells(ensemble, seeds, reference, reference_seeds, mode, len(smallest))
        if every_cells != cells:
            every_fit.append(head[:3] + every_cells[:-1] + ([every_cells[-1]] if tau > 0 else [""]) + [every_gap])
    last_strain = 100 * abs(reference["curves"][mode]["strain"][-1])
    static = [ensemble["fronts"]["sign_gap"][f"{mode} static"] for ensemble in ensembles.values()]
    draw_window(
        args.out / "window.png",
        mode,
        [tau for tau in taus if tau > 0],
        changes,
        [[gap[key][0] for key in ("mean", "error", "resolution")] for tau, gap in zip(taus, static) if tau > 0],
        static[0]["mean"][0],
        smallest[0],
        last_strain,
    )
    header = ["tau (t_a)", "tau eps'", "packings", "stress curve: the means' largest distance (spreads)"]
    header += ["its largest change, packing by packing (tau = 0's spreads)"]
    header += [f"stress ratio at {last_strain:g} % minus tau = 0's, packing by packing"]
    sound_header = [f"sign gap ±{a:g}" for a in smallest]
    sound_header += ["Table 2 sliding row (p_a<0, p_a>0) minus tau = 0's, packing by packing"]
    every_fit_table = (
        [
            "The same with every fit kept, for the taus where that changes them:",
            "",
            markdown_table(header[:3] + sound_header + ["sign gap"], every_fit),
        ]
        if every_fit
        else ["With every fit kept the numbers above are the same: no fit that times no front enters them."]
    )
    text = [
        f"# Slip activation: the {mode}'s numbers against tau",
        "",
        f"Made by `python analysis/slip_activation_report.py --runs {args.runs} --tau0 {args.tau0} --out {args.out}"
        + ("`." if mode == "compression" else f" --mode {mode}`."),
        "Stress curve kept: its change from tau = 0 packing by packing (each packing's curve minus its own at",
        "tau = 0, on the seeds both have, averaged) within one spread of tau = 0 (the packings' standard",
        "deviation) at every strain; beside it, the distance of the two means over both spreads in quadrature,",
        "which holds the packings' own scatter and, where tau = 0 has more packings, theirs;",
        "sign gap present: beyond two standard errors over the packings and two resolutions (the two speeds'",
        "strip-fit errors added in quadrature, over c0) at one of the small amplitudes at least. The sound",
        f"columns leave out the fits whose error is over {NOISY_FIT:g} times the median of their state's fits over",
        "the packings (arrival times that are not a front's, e.g. of an event the pulse sets off; listed below):",
        "an entry is over the packings whose fits all time a front, their number given where it is not all of them.",
        "",
        markdown_table(header + sound_header + ["stress curve", "sign gap"], rows),
        "",
        tau_window(judged, per_strain_time),
        "",
        f"At {last_strain:g} %, mean ± standard error over the packings: the stress ratio, the sliding contacts M_s",
        f"(|D_t| >= D_c) and the pulse speeds (v_a) at p_a = {float(amplitude):+g} of the deforming, static and",
        "non-sliding packings (Table 2's states; the fits that time no front left out):",
        "",
        markdown_table(
            ["tau (t_a)", "stress ratio", "M_s", "deforming", "static", "non-sliding"],
            [last_values(tau, ensemble, mode, amplitude) for tau, ensemble in ensembles.items()],
        ),
        "",
        *every_fit_table,
        "",
        f"Fits whose error is over {NOISY_FIT:g} times the median of their state's fits, in either mode:",
        "",
        *noisy_fit_lines({f"tau = {tau:g}": ensemble for tau, ensemble in ensembles.items()}),
    ]
    (args.out / "numbers.md").write_text("\n".join(text) + "\n")
    print(args.out)


if __name__ == "__main__":
    main()
