"""What accuracy costs: the quantities users care about against timestep,
stiffness, grain count, strain rate and recording, each with its cost.

    .venv/bin/python benchmarks/accuracy_vs_cost.py --out DIR [--families dt,kn,grains,rate,recording]
        [--grains 256] [--strain 2e-3] [--rate-factor 10] [--packings 1] [--quick]

Around a base setting (the paper's scene with `grains` grains, the strain rate
times `rate_factor`), one parameter at a time takes each value of its family:
    dt         timestep / t_c = 1/10, 1/20, 1/50, 1/100, 1/200
    kn         Kn / p* = 2000, 2e4, 2e5 (results in t_a and v_a, as Fig. 13)
    grains     16x16, 24x24, 32x32, 48x48, 64x64
    rate       the paper's strain rate x 1, 3, 10, 30, 100
    recording  every 0.0025, 0.005, 0.01, 0.02 t_a in float64, and 0.005 t_a in float32
For each: prepare, compress to `strain`, replay the packing (undeformed) and the
last checkpoint (deformed) with delta pulses of +-1e-6; measured: the pulse
speed c / v_a of both (mean of the two signs, strip method), M_s and
sigma_yy / sigma_xx at the strain; costs: atom-steps, wall time, bytes written.
The error of a setting is taken against the most accurate one of its family
(dt 1/200, Kn 2e5, 64x64 grains, rate x 1, every 0.0025 t_a in float64).
--packings K: every setting is measured on K packings (grain seeds 1 .. K, the
same K for every setting); a quantity is then the mean over them, given with
its standard error, and an error is the mean over the packings of each one's
error against the reference on the same packing, given with its standard error:
an error below that is the scatter of single runs, not the setting's.
DIR/results.json holds every setting and packing, DIR/table.md the table (also printed),
DIR/pareto.png the error against the wall
time of the compression and the replays (the packing, shared where it can be,
is left out). A setting measured once (DIR/NAME/result.json) is not measured
again; one that was interrupted is measured again from the start.
(DIR/NAME/seed_S/result.json for each packing's seed S.)
"""

import argparse
import json
import re
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.paper.pipeline import sweep_speeds
from granacoustics.runs.biaxial import SERIES, biaxial
from granacoustics.runs.options import ReplayOptions
from granacoustics.runs.prepare import SUMMARY, prepare
from granacoustics.runs.states import INITIAL
from granacoustics.runs.sweep import sweep
from granacoustics.storage.series import read_series

QUANTITIES = ("c_undeformed", "c_deformed", "sliding_contacts", "stress_ratio")


@dataclass(frozen=True)
class Setting:
    family: str
    label: str
    overrides: dict = field(default_factory=dict)  # scene sections
    record_interval: float = 0.005
    precision: str = "float64"

    @property
    def name(self):
        # a directory LAMMPS can be given: letters, digits and _ . + - only
        return re.sub(r"[^A-Za-z0-9_.+-]", "_", f"{self.family}_{self.label}")


def families(grains, rate_factor, quick):
    """The settings of each family; the first of each is its most accurate."""
    rate = 2e-5 * rate_factor

    def at(family, label, grains=grains, rate=rate, contact=None, **recording):
        overrides = {"grains": {"n_grains": grains}, "biaxial": {"strain_rate": rate}}
        if contact:
            overrides["contact"] = contact
        return Setting(family, label, overrides, **recording)

    if quick:  # a test of the script, not a measurement
        return {
            "dt": [at("dt", f"1/{n}", contact={"timestep_fraction": 1 / n}) for n in (100, 50)],
            "recording": [
                at("recording", "0.0025"),
                at("recording", "0.005 float32", precision="float32", record_interval=0.005),
            ],
        }
    return {
        "dt": [at("dt", f"1/{n}", contact={"timestep_fraction": 1 / n}) for n in (200, 100, 50, 20, 10)],
        "kn": [at("kn", f"{kn:g}", contact={"kn_over_p": kn}) for kn in (2e5, 2e4, 2000.0)],
        "grains": [at("grains", f"{n}x{n}", grains=n * n) for n in (64, 48, 32, 24, 16)],
        "rate": [at("rate", f"x{f:g}", rate=2e-5 * f) for f in (1, 3, 10, 30, 100)],
        "recording": [at("recording", f"{r:g}", record_interval=r) for r in (0.0025, 0.005, 0.01, 0.02)]
        + [at("recording", "0.005 float32", record_interval=0.005, precision="float32")],
    }


def bytes_under(*directories):
    return sum(
        path.stat().st_size for directory in directories for path in Path(directory).rglob("*") if path.is_file()
    )


def measure(setting, out, strain, duration, seed):
    """The quantities and costs of one setting on the packing of grain seed `seed`,
    kept in out/NAME/seed_S/result.json: a setting measured once is not measured
    again (its costs were taken then)."""
    directory = out / setting.name / f"seed_{seed}"
    kept = directory / "result.json"
    if kept.exists():
        return json.loads(kept.read_text())
    shutil.rmtree(directory, ignore_errors=True)  # an interrupted setting: its costs start again
    overrides = {**setting.overrides, "grains": {**setting.overrides["grains"], "seed": seed}}
    scene = load_scene(overrides=overrides)
    # one packing per seed for the settings that do not change it (timestep, rate, recording):
    # their differences are then the integration's, not one packing's against another's
    unchanged = {"contact": {"kn_over_p": scene.contact.kn_over_p}, "grains": overrides["grains"]}
    packing = out / "packings" / f"{scene.grains.n_grains}_{scene.contact.kn_over_p:g}_seed{seed}"
    run = directory / "run"
    seconds = {}
    start = time.perf_counter()
    if not (packing / SUMMARY).exists():
        prepare(load_scene(overrides=unchanged), packing, quiet=True)
    seconds["prepare"] = time.perf_counter() - start
    start = time.perf_counter()
    catalog = biaxial(scene, packing, run, quiet=True, max_strain=strain)
    seconds["biaxial"] = time.perf_counter() - start
    series = read_series(run / SERIES)[0]
    options = dict(duration=duration, record_interval=setting.record_interval, precision=setting.precision)
    speeds = {}
    start = time.perf_counter()
    for label, start_at in (("undeformed", INITIAL), ("deformed", catalog.last["name"])):
        paths = sweep(run, [1e-6, -1e-6], directory / "replays" / label, checkpoint=start_at, **options)
        speeds[label] = float(np.mean([c for c, _ in sweep_speeds(paths).values()]))
    seconds["replays"] = time.perf_counter() - start
    replay_steps = round(duration * scene.acoustic_time / scene.law.timestep)
    steps = int(series["step"][-1] - series["step"][0]) + 2 * 3 * replay_steps  # two sweeps of three
    result = {
        "family": setting.family,
        "label": setting.label,
        "seed": seed,
        "c_undeformed": speeds["undeformed"],
        "c_deformed": speeds["deformed"],
        "sliding_contacts": float(catalog.last["sliding_contacts"]),
        "stress_ratio": float(series["stress_yy_walls"][-1] / series["stress_xx_walls"][-1]),
        "atom_steps": steps * scene.grains.n_grains,
        "seconds": seconds,
        "bytes": bytes_under(directory, packing),
    }
    kept.write_text(json.dumps(result, indent=1))
    return result


def wall_time(result):
    """What a setting costs on one packing: its compression and replays; the packing
    is shared by the settings that do not change it, so its preparation is left out."""
    return result["seconds"]["biaxial"] + result["seconds"]["replays"]


def summarise(measured):
    """One row per setting from its packings' results (in the order given): each
    quantity's mean over the packings with its standard error (0 for one packing),
    the mean wall time, atom-steps and bytes; and each quantity's relative error
    against the first (most accurate) setting of the family, taken packing by
    packing (the same seeds: the packings' own scatter falls out of the
    difference), with the standard error of that mean ("scatter")."""
    settings = list(dict.fromkeys((r["family"], r["label"]) for r in measured))
    by_setting = {key: {r["seed"]: r for r in measured if (r["family"], r["label"]) == key} for key in settings}
    references = {}
    for family, label in settings:
        references.setdefault(family, by_setting[family, label])
    rows = []
    for family, label in settings:
        runs, reference = by_setting[family, label], references[family]
        row = {
            "family": family,
            "label": label,
            "packings": len(runs),
            "errors": {},
            "scatter": {},
            "wall_time": float(np.mean([wall_time(r) for r in runs.values()])),
            **{k: float(np.mean([r[k] for r in runs.values()])) for k in ("atom_steps", "bytes")},
        }
        for q in QUANTITIES:
            values = np.array([r[q] for r in runs.values()])
            ratios = np.array([runs[seed][q] / reference[seed][q] if reference[seed][q] else np.nan for seed in runs])
            row[q], row[f"{q}_error_of_mean"] = float(values.mean()), standard_error(values)
            row["errors"][q], row["scatter"][q] = float(abs(ratios.mean() - 1.0)), standard_error(ratios)
        rows.append(row)
    return rows


def standard_error(values):
    return float(np.std(values, ddof=1) / np.sqrt(len(values))) if len(values) > 1 else 0.0


def pareto_plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(QUANTITIES), figsize=(4 * len(QUANTITIES), 3.6), layout="constrained")
    for ax, quantity in zip(axes, QUANTITIES):
        for k, family in enumerate(sorted({r["family"] for r in results})):
            members = [r for r in results if r["family"] == family][1:]  # the reference has no error
            times = [r["wall_time"] for r in members]
            errors_of = [max(r["errors"][quantity], 1e-6) for r in members]
            ax.loglog(times, errors_of, "o-", color=f"C{k}", label=family)
            if any(r["scatter"][quantity] for r in members):  # the packings' scatter, as a band
                ax.fill_between(
                    times,
                    1e-6,
                    [max(r["scatter"][quantity], 1e-6) for r in members],
                    color=f"C{k}",
                    alpha=0.15,
                    linewidth=0,
                )
            for r, t, e in zip(members, times, errors_of):
                ax.annotate(r["label"], (t, e), fontsize=6)
        ax.set_xlabel("wall time per packing, compression and replays (s)")
        ax.set_ylabel(f"relative error of {quantity}")
    axes[0].legend(fontsize=7)
    fig.savefig(path, dpi=150)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--families", default="dt,kn,grains,rate,recording")
    parser.add_argument("--grains", type=int, default=256)
    parser.add_argument("--strain", type=float, default=2e-3)
    parser.add_argument("--rate-factor", type=float, default=10.0, help="the base setting's rate / the paper's")
    parser.add_argument("--duration", type=float, default=3.0, help="t_a recorded by each replay")
    parser.add_argument("--packings", type=int, default=1, help="packings (grain seeds 1 .. K) per setting")
    parser.add_argument("--quick", action="store_true", help="two tiny families: a test of the script")
    args = parser.parse_args()
    if args.packings < 1:
        parser.error(f"--packings = {args.packings}: must be >= 1")
    if args.quick:
        args.grains, args.strain, args.rate_factor, args.duration = 64, 3e-5, 50.0, 1.5
    checks = {  # the ranges the runs accept, checked before the first one
        "--grains": lambda: load_scene(overrides={"grains": {"n_grains": args.grains}}),
        "--rate-factor": lambda: load_scene(overrides={"biaxial": {"strain_rate": 2e-5 * args.rate_factor}}),
        "--strain": lambda: load_scene(overrides={"biaxial": {"max_strain": args.strain}}),
        "--duration": lambda: ReplayOptions(checkpoint=INITIAL, duration=args.duration),
    }
    for option, check in checks.items():
        try:
            check()
        except ParameterError as error:
            parser.error(f"{option}: {error}")
    chosen = families(args.grains, args.rate_factor, args.quick)
    unknown = [f for f in args.families.split(",") if f not in chosen]
    if unknown and not args.quick:
        parser.error(f"--families: {', '.join(unknown)} unknown; among {', '.join(chosen)}")
    wanted = chosen if args.quick else {f: chosen[f] for f in args.families.split(",")}
    args.out.mkdir(parents=True, exist_ok=True)
    measured = [
        measure(setting, args.out, args.strain, args.duration, seed)
        for settings in wanted.values()
        for setting in settings
        for seed in range(1, args.packings + 1)
    ]
    rows = summarise(measured)
    (args.out / "results.json").write_text(json.dumps({"packings": measured, "settings": rows}, indent=1))
    pareto_plot(rows, args.out / "pareto.png")
    table = markdown_table(rows)
    (args.out / "table.md").write_text(table)
    print(table)


def markdown_table(rows):
    """Every setting's quantities (mean over its packings, +- the standard error when
    there are several), errors against its family's reference (+- the packings'
    scatter), and costs per packing."""
    several = any(r["packings"] > 1 for r in rows)

    def value(r, q, digits):
        spread = f" +- {r[f'{q}_error_of_mean']:.{digits}f}" if several else ""
        return f"{r[q]:.{digits}f}{spread}"

    def error(r, q):
        return f"{r['errors'][q]:.1e}" + (f" +- {r['scatter'][q]:.1e}" if several else "")

    lines = [
        "| setting | c/v_a undeformed | c/v_a deformed | M_s | s_yy/s_xx | error c undef. | error c def. "
        "| error M_s | error s_yy/s_xx | atom-steps | wall time (s) | MB written |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['family']} {r['label']} | {value(r, 'c_undeformed', 4)} | {value(r, 'c_deformed', 4)} "
            f"| {value(r, 'sliding_contacts', 0)} | {value(r, 'stress_ratio', 4)} | "
            + " | ".join(error(r, q) for q in QUANTITIES)
            + f" | {r['atom_steps']:.3g} | {r['wall_time']:.1f} | {r['bytes'] / 1e6:.1f} |"
        )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
