"""Each figure of the paper from the files of a `granacoustics paper` directory:
FIGURES[n](out) returns Fig. n as a matplotlib figure."""

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..measure.arrivals import centre_arrival_times, grey_levels, pulse_arrival_times
from ..measure.fabric import contact_angles, orientation_histogram
from ..measure.random_walk import fence_walk
from ..measure.speeds import strip_arrivals, strips_across
from ..model.scene import load_run_scene
from ..model.units import acoustic_speed
from ..runs.biaxial import SERIES
from ..runs.network import contact_network
from ..runs.states import INITIAL
from ..storage.recording import perturbed_velocity, read_recording
from ..storage.series import read_series
from . import acoustic_plots, plots
from .acoustic_plots import amplitude_label

MEASUREMENTS = "measurements.json"
PLAN = "plan.json"
PAPER_SUMMARY = "summary.json"


def amplitude_key(amplitude):
    """How measurements.json names a p_a: +1.000e-09."""
    return f"{amplitude:+.3e}"


def _plan(out):
    return json.loads((Path(out) / PLAN).read_text())


def _scene(out):
    return load_run_scene(Path(out) / "packing")


def sweep_files(out, mode, name):
    """{p_a: recording} of one sweep; p_a = 0 is the reference."""
    files = sorted((Path(out) / "sweeps" / mode / name).glob("*.h5"))
    if not files:
        raise ParameterError(f"{Path(out) / 'sweeps' / mode / name}: no recordings; make them with granacoustics paper")
    return {float(path.stem.split("_", 1)[1]): path for path in files}


@lru_cache(maxsize=64)
def _recording(path):
    """A complete recording of the pipeline's, or a ParameterError naming what is missing."""
    if not Path(path).is_file():
        raise ParameterError(f"{path}: no such recording; make it with granacoustics paper --out DIR")
    data, attributes = read_recording(path)
    if not attributes.get("complete", False):
        raise ParameterError(
            f"{path} is incomplete (its replay was interrupted); finish it with granacoustics paper --out DIR"
        )
    return data, attributes


def _perturbation(out, mode, name, amplitude):
    """(times in t_a, perturbed velocity (T, N, 2) in v_a, the reference's data)."""
    files = sweep_files(out, mode, name)
    reference, attributes = _recording(files[0.0])
    data, _ = _recording(files[amplitude])
    scene = _scene(out)
    return (
        reference["time"] / attributes["t_a"],
        perturbed_velocity(data, reference) / acoustic_speed(scene.law.kn, scene.units),
        reference,
    )


def speeds(out):
    """{mode: {sweep: {p_a: (c / v_a, error)}}} of measurements.json."""
    data = json.loads((Path(out) / MEASUREMENTS).read_text())
    return {
        mode: {name: {float(a): tuple(v) for a, v in values.items()} for name, values in by_name.items()}
        for mode, by_name in data.items()
    }


def _series(out, mode):
    return read_series(Path(out) / mode / SERIES)[0]


def fig1(out):
    return plots.stress_strain_figure({mode: _series(out, mode) for mode in ("compression", "extension")})


def fig2(out):
    plan = _plan(out)
    passes = 4  # J, the paper's
    panels = {}
    for label, mode, name in (
        ("initial condition", "compression", "centre_undeformed"),
        ("compression", "compression", "centre"),
        ("extension", "extension", "centre"),
    ):
        times, v, reference = _perturbation(out, mode, name, plan["radius_change"])
        arrivals = centre_arrival_times(times, v)
        panels[label] = (
            reference["initial_positions"],
            reference["diameters"],
            grey_levels(arrivals, times[-1], passes),
        )
    return acoustic_plots.grain_map_figure(panels, "a perturbation from the centre (Fig. 2)", passes)


def fig3(out):
    return plots.sliding_figure({"compression": _series(out, "compression")})


def fig4(out):
    return plots.event_figure(_series(out, "compression"))


def fig5(out):
    curves = {}
    for p_a, path in sweep_files(out, "compression", "sliding").items():
        data, attributes = _recording(path)
        curves[p_a] = (data["sliding_time"] / attributes["t_a"], data["sliding_contacts"])
    return acoustic_plots.sliding_after_pulse_figure(curves, "sliding contacts after a pulse (Fig. 5)")


def fig6(out):
    options = {"pulse": (50, 60), **_plan(out)["fence_walk"]}
    steps, fraction = fence_walk(**options)
    return acoustic_plots.random_walk_figure(
        steps, fraction, options["pulse"], "biased random walk with a fence (Fig. 6)"
    )


def fig7(out):
    p_a = min(_plan(out)["amplitudes"])
    columns = {}
    for label, name in (("undeformed", "undeformed"), (r"loaded, $\varepsilon_{yy}$ = 1 %", "deforming")):
        times, v, reference = _perturbation(out, "compression", name, p_a)
        x, y = reference["initial_positions"].T
        middle = np.abs(y - np.median(y)) < 0.1 * np.ptp(y)  # a band at mid-height
        band = np.flatnonzero(middle)
        picks = {
            "near the right wall": band[np.argmax(x[band])],
            "centre": band[np.argmin(np.abs(x[band] - np.median(x)))],
            "near the left wall": band[np.argmin(x[band])],
        }
        columns[label] = (times, {row: v[:, k, 0] for row, k in picks.items()})
    title = f"perturbed velocity, $p_a = {amplitude_label(p_a)}$ (Fig. 7)"
    return acoustic_plots.perturbed_velocity_figure(columns, title)


def _pulse_arrivals(out, mode, name, p_a):
    times, v, reference = _perturbation(out, mode, name, p_a)
    return times, pulse_arrival_times(times, v), reference


def fig8(out):
    p_a = _plan(out)["table_amplitude"]
    passes = 6  # J, the paper's
    panels = {}
    for label, name in (("undeformed", "undeformed"), ("deforming, 1 %", "deforming"), ("stopped, 1 %", "static")):
        times, arrivals, reference = _pulse_arrivals(out, "compression", name, p_a)
        panels[label] = (
            reference["initial_positions"],
            reference["diameters"],
            grey_levels(arrivals, times[-1], passes),
        )
    return acoustic_plots.grain_map_figure(panels, f"pulse arrival, $p_a = {amplitude_label(p_a)}$ (Fig. 8)", passes)


def fig9(out):
    p_a = _plan(out)["table_amplitude"]
    measured = speeds(out)["compression"]
    panels = {}
    for label, name in (("undeformed", "undeformed"), ("deforming, 1 %", "deforming")):
        _, arrivals, reference = _pulse_arrivals(out, "compression", name, p_a)
        x = reference["initial_positions"][:, 0]
        strip_x, strip_t = strip_arrivals(
            x, arrivals, strips_across(reference["initial_positions"], reference["diameters"])
        )
        panels[label] = (x, arrivals, strip_x, strip_t, measured[name][p_a][0])
    title = f"pulse speed by strips, $p_a = {amplitude_label(p_a)}$ (Fig. 9)"
    return acoustic_plots.arrival_strips_figure(panels, title)


def fig10(out):
    plan, measured = _plan(out), speeds(out)["compression"]
    curves = {r"$\gamma$ = 1": measured["deforming"]}
    curves.update({rf"$\gamma$ = {g:g}": measured[f"gamma_{g:g}"] for g in plan["gammas"]})
    static = f"stop_{max(plan['stop_times']):g}"
    for t in plan["stop_times"]:
        name = f"stop_{t:g}"
        curves[rf"$t_s/t_a$ = {t:g}"] = measured["static" if name == static else name]
    return acoustic_plots.speed_figure(curves, "convergence to the static limit, compression (Fig. 10)")


def _mechanisms(out, mode):
    everything = speeds(out)
    measured, undeformed = everything[mode], everything["compression"]["undeformed"]
    return {
        "deforming": measured["deforming"],
        "static": measured["static"],
        "non-sliding": measured["non_sliding"],
        "undeformed": undeformed,
    }


def fig11(out):
    return acoustic_plots.speed_figure(_mechanisms(out, "compression"), "physical mechanisms, compression (Fig. 11)")


def fig11_extension(out):
    return acoustic_plots.speed_figure(_mechanisms(out, "extension"), "physical mechanisms, extension (Fig. 11)")


def fig12(out, bins=18):
    plan = _plan(out)
    run = Path(out) / "compression"
    panels = {}
    deformed = read_recording(sweep_files(out, "compression", "deforming")[0.0])[1]["checkpoint"]
    for label, start in (
        ("undeformed", dict(checkpoint=INITIAL)),
        ("deformed", dict(checkpoint=deformed)),
        ("zero strain rate", dict(state=f"stop_{max(plan['stop_times']):g}")),
    ):
        network = contact_network(run, **start)
        angles = contact_angles(network["dx"], network["dy"])
        sliding = network["sliding"]
        centres, every = orientation_histogram(angles, network["n_grains"], bins)
        _, slid = orientation_histogram(angles[sliding], network["n_grains"], bins)
        panels[label] = (centres, every, slid)
    return acoustic_plots.orientation_figure(panels, "orientation of contacts, compression (Fig. 12)")


def fig13(out):
    measured, scene = speeds(out), _scene(out)
    curves = {rf"$K_n = {scene.contact.kn_over_p:g}\,p_*$": measured["compression"]["static"]}
    if "stiff" in measured:  # the plan's second stiffness; its speeds from the right half (Sec. 4.6)
        curves[rf"$K_n = {_plan(out)['stiffness']:g}\,p_*$"] = measured["stiff"]["static"]
    return acoustic_plots.speed_figure(curves, "stopped after 1 % compression (Fig. 13)")


def fig14(out):
    plan, measured = _plan(out), speeds(out)["compression"]
    curves = {r"$\varepsilon_{yy}$ = 0": measured["undeformed"]}
    curves.update({rf"$\varepsilon_{{yy}}$ = {100 * e:g} %": measured[f"static_{e:g}"] for e in plan["load_strains"]})
    curves[rf"$\varepsilon_{{yy}}$ = {100 * plan['strain']:g} %"] = measured["static"]
    return acoustic_plots.speed_figure(curves, "stopped states along the compression (Fig. 14)")


def fig15(out):
    measured = speeds(out)["compression"]
    return acoustic_plots.speed_figure(
        {"wavelet (Eq. 14)": measured["wavelet"], r"$\delta$ pulse": measured["static"]},
        "wavelets in the stopped compression (Fig. 15)",
    )


FIGURES = {
    "fig1": fig1,
    "fig2": fig2,
    "fig3": fig3,
    "fig4": fig4,
    "fig5": fig5,
    "fig6": fig6,
    "fig7": fig7,
    "fig8": fig8,
    "fig9": fig9,
    "fig10": fig10,
    "fig11": fig11,
    "fig11_extension": fig11_extension,
    "fig12": fig12,
    "fig13": fig13,
    "fig14": fig14,
    "fig15": fig15,
}


def write_figures(out, names=None, suffix="png"):
    """Draw the figures (all by default) into out/figures; returns their paths."""
    import matplotlib.pyplot as plt

    directory = Path(out) / "figures"
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in names or FIGURES:
        fig = FIGURES[name](out)
        paths.append(directory / f"{name}.{suffix}")
        fig.savefig(paths[-1], dpi=150)
        plt.close(fig)
    return paths
