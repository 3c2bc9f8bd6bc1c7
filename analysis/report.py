"""The numbers of a reproduction beside the paper's: a Markdown page and the figures.

    python analysis/report.py --dir PAPER_DIR --out docs/reproduction

Writes OUT/numbers.md (the run: plan, scene, machine, wall time of each stage;
Tables 2 and 5 beside the paper's; pulse speeds; the sign asymmetry; the
anisotropy of the front from the centre) and copies the figures to OUT/figures.
What agrees and why goes in a page written by hand beside it.
"""

import argparse
import json
import os
import platform
import shutil
from pathlib import Path

from granacoustics.model.scene import load_scene
from granacoustics.paper.pipeline import EXPERIMENTS, MODES, TIMINGS, markdown_table

# the paper's Table 2 (p_a < 0, p_a > 0 for compression, then extension) and Table 5
PAPER_TABLE2 = {
    "loss_of_contacts": (-0.233, -0.236, -0.038, -0.037),
    "sliding_contacts": (-0.260, -0.179, -0.090, -0.107),
    "strain_rate": (-0.034, -0.115, -0.032, -0.014),
    "total": (-0.527, -0.530, -0.160, -0.158),
}
PAPER_TABLE5 = {
    "undeformed": (0.002, -0.003),
    "non_sliding": (0.228, 0.228),
    "static": (0.533, 0.372),
    "deforming": (0.562, 0.563),
}


def machine():
    model = next(
        (
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        ),
        platform.processor(),
    )
    memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"{model}, {os.cpu_count()} cores, {memory:.0f} GiB, {platform.platform()}"


def numbers(directory):
    summary = json.loads((directory / "summary.json").read_text())
    plan = json.loads((directory / "plan.json").read_text())
    timings = json.loads((directory / TIMINGS).read_text())
    scene = load_scene(directory / "packing" / "scene.toml")
    packing = json.loads((directory / "packing" / "packing.json").read_text())
    derived = scene.derived()
    speeds = summary["pulse_speeds"]
    small = f"{plan['table_amplitude']:.0e}"
    sections = [
        "# Reproduction: the numbers",
        f"Grains: {plan['grains']} (packing fraction {packing['packing_fraction']:.3f}, mean coordination "
        f"{packing['mean_coordination_without_rattlers']:.2f} without the {100 * packing['rattler_fraction']:.1f} % "
        f"rattlers); strain {100 * plan['strain']:g} %; strain rate {scene.biaxial.strain_rate:g} / t*; "
        f"t_a = {derived['t_a']:.4g} t*, v_a = {derived['v_a']:.4g}, timestep {derived['timestep']:.4g} t*.",
        f"Machine: {machine()}.",
        "Wall time of the stages (added up over resumed runs): "
        + ", ".join(f"{name} {seconds / 60:.1f} min" for name, seconds in timings.items())
        + f"; total {sum(timings.values()) / 3600:.2f} h.",
        "## Table 2: relative loss of pulse speed, ours (paper)",
        f"At |p_a| = {plan['table_amplitude']:g}.",
        markdown_table(
            ["process", "compression p_a<0", "compression p_a>0", "extension p_a<0", "extension p_a>0"],
            [
                [process]
                + [
                    f"{ours:+.3f} ({paper:+.3f})"
                    for ours, paper in zip(
                        [v for mode in MODES for v in summary["table2"][mode][process]], PAPER_TABLE2[process]
                    )
                ]
                for process in PAPER_TABLE2
            ],
        ),
        "## Table 5: anisotropy A = 2 (c1 - c2) / (c1 + c2), ours (paper)",
        markdown_table(
            ["experiment", "p_a<0", "p_a>0"],
            [
                [e] + [f"{ours:+.3f} ({paper:+.3f})" for ours, paper in zip(summary["table5"][e], PAPER_TABLE5[e])]
                for e in EXPERIMENTS
            ],
        ),
        f"## Pulse speeds at p_a = -{small} / +{small}, in v_a",
        markdown_table(
            ["sweep", "compression", "extension"],
            [
                [name]
                + [
                    " / ".join(f"{speeds[mode][name][f'{s}{small}']:.4f}" for s in "-+") if name in speeds[mode] else ""
                    for mode in MODES
                ]
                for name in speeds["compression"]
            ],
        ),
        "## Sign asymmetry (c(+p_a) - c(-p_a)) / c(undeformed), Figs. 10 and 11",
        markdown_table(["state"] + [f"p_a = ±{a:g}" for a in plan["amplitudes"]], asymmetry_rows(directory, plan)),
        "## The front from the centre grain (Fig. 2): speeds along x and y, in v_a",
        markdown_table(
            ["state", "c_x", "c_y", "c_y / c_x"],
            [
                [label, f"{v['c_x']:.3f}", f"{v['c_y']:.3f}", f"{v['c_y/c_x']:.3f}"]
                for label, v in summary["centre_front"].items()
            ],
        ),
        "## Figures",
        "\n".join(
            f"![{path.stem}](figures/{path.name})"
            for path in sorted((directory / "figures").glob("*.png"), key=lambda p: (len(p.stem), p.stem))
        ),
    ]
    return "\n\n".join(sections) + "\n"


def asymmetry_rows(directory, plan):
    from granacoustics.paper.figures import speeds

    measured = speeds(directory)
    c0 = measured["compression"]["undeformed"]
    rows = []
    for mode in MODES:
        for name in ("deforming", "static", "non_sliding"):
            values = measured[mode][name]
            rows.append(
                [f"{mode} {name}"] + [f"{(values[a][0] - values[-a][0]) / c0[a][0]:+.4f}" for a in plan["amplitudes"]]
            )
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", type=Path, required=True, help="the directory of granacoustics paper")
    parser.add_argument("--out", type=Path, required=True, help="where numbers.md and figures/ go")
    args = parser.parse_args()
    (args.out / "figures").mkdir(parents=True, exist_ok=True)
    for figure in (args.dir / "figures").glob("*.png"):
        shutil.copy(figure, args.out / "figures" / figure.name)
    (args.out / "numbers.md").write_text(numbers(args.dir))


if __name__ == "__main__":
    main()
