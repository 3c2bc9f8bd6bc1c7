"""The paper end to end (`granacoustics paper --grains N --out DIR`): prepare a
packing, deform it in compression and extension, make the slower and stopped
states, run every sweep, measure, and write the figures and tables.

Every stage leaves files behind and is skipped when they are there, so a
pipeline that stops resumes where it stopped. The layout of DIR:

    packing/                      granacoustics prepare
    compression/, extension/      biaxial runs; their states in states.json
    sweeps/MODE/NAME/*.h5         recordings, one sweep per directory
    measurements.json             pulse speeds of every recording (strip method)
    figures/fig*.png, tables/     the paper's figures; Tables 2 and 5 (CSV, Markdown)
    summary.json                  the headline numbers
"""

import inspect
import json
import math
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..measure.arrivals import centre_arrival_times, pulse_arrival_times
from ..measure.random_walk import fence_walk_options
from ..measure.speeds import anisotropy, centre_front_speeds, pulse_speed, speed_losses, strips_across
from ..model.params import check_count, check_list, check_number
from ..model.scene import SCENE_FILE, load_scene, read_toml
from ..runs.biaxial import biaxial, strain_sign
from ..runs.options import ReplayOptions, StateOptions
from ..runs.pool import parallel
from ..runs.prepare import SUMMARY, prepare
from ..runs.progress import Progress
from ..runs.states import INITIAL, make_state, quiet_checkpoint
from ..runs.sweep import sweep
from ..storage.catalog import STATES, Catalog
from ..storage.recording import perturbed_velocity, read_recording
from .figures import MEASUREMENTS, PAPER_SUMMARY, PLAN, amplitude_key, write_figures

MODES = ("compression", "extension")
# Table 2's experiments (Sec. 4.4), in the order of the table
EXPERIMENTS = ("undeformed", "non_sliding", "static", "deforming")


@dataclass(frozen=True)
class Plan:
    """What the pipeline runs; the defaults are the paper's choices where it states them."""

    grains: int = 1024
    strain: float = 0.01  # |eps_yy| of the deformed state (Figs. 8-12, Table 2)
    amplitudes: tuple = (1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4)  # |p_a|, both signs (Figs. 10, 11, 14)
    table_amplitude: float = 1e-9  # Table 2 and Table 5
    gammas: tuple = (0.1, 0.01, 0.001)  # slower strain rates (Sec. 4.3)
    add_strain: float = 2e-6  # recovers the sliding contacts at the slower rate
    stop_times: tuple = (5.0, 50.0, 500.0)  # t_s / t_a, from the slowest state; the longest is "static"
    radiate: float = 100.0  # t_a, after stopping
    load_strains: tuple = (0.0025, 0.005)  # more static states of the compression (Fig. 14)
    duration: float = 3.0  # t_a recorded by the pulse replays
    sliding_amplitudes: tuple = (1e-8, 1e-7, 1e-6, 1e-5)  # Fig. 5
    sliding_duration: float = 20.0  # t_a
    radius_change: float = 1e-5  # Fig. 2: the centre grain grows by this fraction
    wavelet_width: float = 0.1  # t_a (Fig. 15; Eq. 14)
    stiffness: float = 0.0  # Kn / p* of Fig. 13's second curve (the paper: 2e5); 0: not run
    workers: int = 2
    fence_walk: dict = field(default_factory=dict)  # arguments of random_walk.fence_walk (Fig. 6)

    def __post_init__(self):
        for name in ("amplitudes", "gammas", "stop_times", "load_strains", "sliding_amplitudes"):
            object.__setattr__(self, name, check_list(name, getattr(self, name)))
        check_count("grains", self.grains, low=16)
        check_number("strain", self.strain, low=0.0, low_open=True, high=0.1)
        for name in ("amplitudes", "sliding_amplitudes"):
            for value in getattr(self, name):
                check_number(name, value, low=0.0, low_open=True, high=0.1)
        check_number("table_amplitude", self.table_amplitude, low=0.0, low_open=True, high=0.1)
        if self.table_amplitude not in self.amplitudes:
            raise ParameterError(f"table_amplitude = {self.table_amplitude!r}: must be one of amplitudes")
        for value in self.gammas:
            check_number("gammas", value, low=0.0, low_open=True, high=1.0)
        if not self.gammas or not self.stop_times:
            raise ParameterError("gammas, stop_times: at least one value each (the static state needs them)")
        for value in self.stop_times:
            check_number("stop_times", value, low=0.0, low_open=True)
        for value in self.load_strains:
            check_number("load_strains", value, low=0.0, low_open=True, high=self.strain)
        for name in ("duration", "sliding_duration", "wavelet_width", "radius_change"):
            check_number(name, getattr(self, name), low=0.0, low_open=True)
        check_number("radiate", self.radiate, low=0.0)
        if self.stiffness:
            check_number("stiffness", self.stiffness, low=100.0, high=1e7)
        check_count("workers", self.workers, low=1)
        self._check_fence_walk()

    def _check_fence_walk(self):
        """Fig. 6's walk is drawn last, after every run: its options are checked here, at once."""
        if not isinstance(self.fence_walk, dict):
            raise ParameterError(f"fence_walk = {self.fence_walk!r}: must be a table of the walk's options")
        known = set(inspect.signature(fence_walk_options).parameters)
        unknown = sorted(set(self.fence_walk) - known)
        if unknown:
            raise ParameterError(f"fence_walk.{unknown[0]}: unknown; the options are {', '.join(sorted(known))}")
        try:
            fence_walk_options(**self.fence_walk)
        except ParameterError as error:
            raise ParameterError(f"fence_walk.{error}") from None

    @property
    def pulse_amplitudes(self):
        """p_a of the pulse sweeps: every amplitude with both signs."""
        return [sign * a for a in self.amplitudes for sign in (1, -1)]

    @property
    def slowest(self):
        return f"gamma_{min(self.gammas):g}"

    @property
    def static(self):
        return f"stop_{max(self.stop_times):g}"


def load_plan(path=None, **overrides):
    """A Plan from a TOML file of its fields (lists for its tuples), then `overrides`."""
    data = read_toml("plan", path) if path else {}
    data.update({k: v for k, v in overrides.items() if v is not None})
    known = {f.name for f in fields(Plan)}
    for key in data:
        if key not in known:
            raise ParameterError(f"plan key {key!r}: unknown; the keys are {', '.join(sorted(known))}")
    return Plan(**data)


def packing_plan(directory):
    """The Plan a packing of `granacoustics paper` was run with (DIRECTORY/plan.json)."""
    return load_plan(**json.loads((Path(directory) / PLAN).read_text()))


def _deform(scene, packing, directory, mode, strain, quiet):
    catalog = Catalog(directory)
    if catalog.last is None or strain_sign(mode) * catalog.last["strain_yy"] < strain:
        biaxial(scene, packing, directory, mode, resume=True, quiet=quiet, max_strain=strain)


def _state(run, name, options):
    if not any(entry["name"] == name for entry in Catalog(run, STATES).entries):
        make_state(run, name, StateOptions(**options))


def deformed_checkpoint(plan, run):
    """The checkpoint of a run nearest |eps_yy| = plan.strain, in the run's direction."""
    catalog = Catalog(run)
    return quiet_checkpoint(run, math.copysign(plan.strain, catalog.last["strain_yy"]))["name"]


def state_jobs(plan, runs):
    """(run, name, make_state options) in two waves: the second starts from the first."""
    first, second = [], []
    for mode, run in runs.items():
        deformed = deformed_checkpoint(plan, run)
        gammas = plan.gammas if mode == "compression" else (min(plan.gammas),)
        for gamma in gammas:
            first.append((run, f"gamma_{gamma:g}", dict(checkpoint=deformed, gamma=gamma, add_strain=plan.add_strain)))
        stops = plan.stop_times if mode == "compression" else (max(plan.stop_times),)
        for stop in stops:
            second.append((run, f"stop_{stop:g}", dict(state=plan.slowest, stop_time=stop, radiate=plan.radiate)))
    for strain in plan.load_strains:  # the whole chain at once: slower, more strain, stopped, radiated
        first.append(
            (
                runs["compression"],
                f"static_{strain:g}",
                dict(
                    strain=strain,
                    gamma=min(plan.gammas),
                    add_strain=plan.add_strain,
                    stop_time=max(plan.stop_times),
                    radiate=plan.radiate,
                ),
            )
        )
    return first, second


def sweep_plan(plan, runs):
    """(mode, sweep name, run, sweep options) of every sweep of the paper."""
    pulses = dict(amplitudes=plan.pulse_amplitudes, duration=plan.duration)
    sweeps = []
    for mode, run in runs.items():
        deformed = deformed_checkpoint(plan, run)
        starts = {
            "deforming": dict(checkpoint=deformed),
            "static": dict(state=plan.static),
            "non_sliding": dict(state=plan.static, mu=2.0),
        }
        if mode == "compression":
            starts["undeformed"] = dict(checkpoint=INITIAL)  # one packing for both modes
            starts.update({f"gamma_{g:g}": dict(state=f"gamma_{g:g}") for g in plan.gammas})
            stops = [f"stop_{t:g}" for t in plan.stop_times]
            starts.update({name: dict(state=name) for name in stops if name != plan.static})  # static: above
            starts.update({f"static_{e:g}": dict(state=f"static_{e:g}") for e in plan.load_strains})
        for name, start in starts.items():
            sweeps.append((mode, name, run, {**pulses, **start}))
        sweeps.append(
            (
                mode,
                "centre",
                run,
                dict(kind="radius", amplitudes=[plan.radius_change], checkpoint=deformed, duration=plan.duration),
            )
        )
    compression = runs["compression"]
    deformed = deformed_checkpoint(plan, compression)
    sweeps += [
        (
            "compression",
            "centre_undeformed",
            compression,
            dict(kind="radius", amplitudes=[plan.radius_change], checkpoint=INITIAL, duration=plan.duration),
        ),
        (
            "compression",
            "sliding",
            compression,
            dict(
                amplitudes=plan.sliding_amplitudes,
                checkpoint=deformed,
                duration=plan.sliding_duration,
                record_interval=0.05,
            ),
        ),
        (
            "compression",
            "wavelet",
            compression,
            dict(
                kind="wavelet",
                amplitudes=pulses["amplitudes"],
                state=plan.static,
                signal_options={"width": plan.wavelet_width},
                duration=plan.duration + 4 * plan.wavelet_width,
            ),
        ),
    ]
    return sweeps


def sweep_speeds(paths, right_half=False):
    """{p_a: (c / v_a, uncertainty)} of a sweep's recordings; paths[0] is the reference.
    right_half: fit the strips of the right half only (stiff grains, Sec. 4.6)."""
    reference, attributes = read_recording(paths[0])
    times = reference["time"] / attributes["t_a"]
    positions, diameters = reference["initial_positions"], reference["diameters"]
    x = positions[:, 0]
    x_range = (0.5 * (x.min() + x.max()), x.max()) if right_half else None
    strips = strips_across(positions, diameters) // (2 if right_half else 1)
    speeds = {}
    for path in paths[1:]:
        data, attributes = read_recording(path)
        arrivals = pulse_arrival_times(times, perturbed_velocity(data, reference))
        # times in t_a, lengths in L*: the slope is a speed in L*/t_a, i.e. v_a (t_a = L*/v_a)
        speeds[json.loads(attributes["signal"])["amplitude"]] = pulse_speed(x, arrivals, strips, x_range=x_range)
    return speeds


def centre_speeds(paths):
    """((c_x, error), (c_y, error)) in v_a of the front from the centre grain (Fig. 2):
    arrival when |v| reaches 10 % of its maximum, bands two diameters wide."""
    reference, attributes = read_recording(paths[0])
    data, _ = read_recording(paths[1])
    times = reference["time"] / attributes["t_a"]
    arrivals = centre_arrival_times(times, perturbed_velocity(data, reference))
    positions, diameters = reference["initial_positions"], reference["diameters"]
    return centre_front_speeds(
        positions, arrivals, band=2 * np.mean(diameters), strips=strips_across(positions, diameters) // 2
    )


def tables(speeds, amplitude):
    """Table 2 (relative losses of speed, Sec. 4.4) and Table 5 (anisotropy, Eq. 12)
    at p_a = -amplitude and +amplitude."""

    def at(mode, experiment):
        source = speeds["compression"]["undeformed"] if experiment == "undeformed" else speeds[mode][experiment]
        return np.array([source[-amplitude][0], source[amplitude][0]])

    table2 = {mode: speed_losses(*(at(mode, e) for e in EXPERIMENTS)) for mode in MODES}
    # c1 along the first principal stress: the extension test's horizontal speed stands for the
    # compression test's vertical one (Sec. 2.3), c2 is the compression test's horizontal speed
    table5 = {e: anisotropy(at("extension", e), at("compression", e)) for e in EXPERIMENTS}
    return table2, table5


def markdown_table(header, rows):
    """A Markdown table of a header and rows of cells."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def write_tables(directory, table2, table5):
    directory.mkdir(parents=True, exist_ok=True)
    header2 = ["process", "compression p_a<0", "compression p_a>0", "extension p_a<0", "extension p_a>0"]
    rows2 = [[key] + [f"{v:+.3f}" for mode in MODES for v in table2[mode][key]] for key in table2["compression"]]
    header5 = ["experiment", "p_a<0", "p_a>0"]
    rows5 = [[e] + [f"{v:+.3f}" for v in table5[e]] for e in EXPERIMENTS]
    for name, header, rows in (("table2", header2, rows2), ("table5", header5, rows5)):
        (directory / f"{name}.csv").write_text("\n".join(",".join(map(str, r)) for r in [header] + rows) + "\n")
        (directory / f"{name}.md").write_text(markdown_table(header, rows) + "\n")


def with_overrides(overrides, section, **values):
    """Scene overrides ({section: {field: value}}) with `values` set in `section`."""
    return {**overrides, section: {**overrides.get(section, {}), **values}}


def stiff_branch(plan, scene, out, quiet):
    """Fig. 13's second stiffness: its own packing, compression and stopped state
    (out/stiff/...); the run directory."""
    packing, run = out / "packing", out / "compression"
    if not (packing / SUMMARY).exists():
        prepare(scene, packing, quiet=quiet)
    _deform(scene, packing, run, "compression", plan.strain, quiet)
    deformed = quiet_checkpoint(run, plan.strain)["name"]
    _state(run, plan.slowest, dict(checkpoint=deformed, gamma=min(plan.gammas), add_strain=plan.add_strain))
    _state(run, plan.static, dict(state=plan.slowest, stop_time=max(plan.stop_times), radiate=plan.radiate))
    return run


TIMINGS = "timings.json"
STAGES = ("prepare", "deform", "states", "sweeps", "measure", "draw")


class _Stages:
    """Progress over the stages, and each one's wall time added up over the runs that went
    through it to its end, in DIR/timings.json (the reproduction report quotes them; a stage
    named there is done). A run cut off inside a stage (killed, or its machine lost) leaves no
    time for it: the biaxial runs' checkpoints keep their own CPU times over every resumption."""

    def __init__(self, out, quiet):
        self.path = out / TIMINGS
        self.seconds = json.loads(self.path.read_text()) if self.path.exists() else {}
        self.progress = Progress(len(STAGES), "stages", "paper", quiet)

    @contextmanager
    def stage(self, name):
        start = time.perf_counter()
        yield
        self.seconds[name] = self.seconds.get(name, 0.0) + time.perf_counter() - start
        self.path.write_text(json.dumps(self.seconds, indent=1))
        self.progress.update(STAGES.index(name) + 1)
        if name == STAGES[-1]:
            self.progress.close()


def run_paper(out, plan=Plan(), scene_path=None, overrides=None, quiet=False):
    """Every stage of the pipeline not done yet; returns the summary."""
    out = Path(out)
    overrides = with_overrides(overrides or {}, "grains", n_grains=plan.grains)
    scene = paper_scene(plan, scene_path, overrides)
    _check_record_interval(scene)
    _keep_choices(out, plan, scene)
    stages = _Stages(out, quiet)
    packing, runs = out / "packing", {mode: out / mode for mode in MODES}
    with stages.stage("prepare"):
        if not (packing / SUMMARY).exists():
            prepare(scene, packing, quiet=quiet)
    with stages.stage("deform"):
        parallel(_deform, [(scene, packing, runs[m], m, plan.strain, quiet) for m in MODES], plan.workers)
    with stages.stage("states"):
        for wave in state_jobs(plan, runs):
            parallel(_state, wave, plan.workers)
        sweeps = sweep_plan(plan, runs)
        if plan.stiffness:
            stiff_scene = load_scene(scene_path, with_overrides(overrides, "contact", kn_over_p=plan.stiffness))
            stiff = stiff_branch(plan, stiff_scene, out / "stiff", quiet)
            pulses = dict(amplitudes=plan.pulse_amplitudes, duration=plan.duration, state=plan.static)
            sweeps.append(("stiff", "static", stiff, pulses))
    with stages.stage("sweeps"):
        recordings = run_sweeps(out, plan, sweeps, quiet)
    with stages.stage("measure"):
        summary = measure(out, plan, recordings)
    with stages.stage("draw"):
        write_figures(out)
    # last: the summary marks the packing finished (ensemble.finished_seeds), every stage done and timed
    (out / PAPER_SUMMARY).write_text(json.dumps(summary, indent=1))
    return summary


def _check_record_interval(scene):
    """Refuse, before any run, a scene whose timestep exceeds the pulse replays' record
    interval (frames are whole steps): a small packing of a few grains a side."""
    interval = next(f.default for f in fields(ReplayOptions) if f.name == "record_interval")
    dt = scene.law.timestep / scene.acoustic_time
    if interval < dt * (1.0 - 1e-9):
        raise ParameterError(
            f"grains = {scene.grains.n_grains}: the timestep is {dt:.4g} t_a, longer than the replays' record "
            f"interval {interval:g} t_a; use more grains or a smaller contact.timestep_fraction"
        )


def paper_scene(plan, scene_path=None, overrides=None):
    """The scene of a pipeline of `plan`: the scene file (or the paper's defaults) with
    `overrides` and the plan's grains."""
    return load_scene(scene_path, overrides=with_overrides(overrides or {}, "grains", n_grains=plan.grains))


def check_choices(directory, plan, scene, remedy="use another --out"):
    """Refuse, in one line ending with `remedy`, a plan or a scene that differs from those
    `directory` was made with (where it holds them)."""
    saved_plan, saved_scene = Path(directory) / PLAN, Path(directory) / SCENE_FILE
    if saved_plan.exists():
        made = json.loads(saved_plan.read_text())
        # the number of workers changes how fast, not what: a resumed run may use others
        if {**made, "workers": plan.workers} != json.loads(json.dumps(asdict(plan))):
            raise ParameterError(f"{saved_plan}: this directory was made with another plan; {remedy}")
    if saved_scene.exists() and (differences := scene.differences(load_scene(saved_scene))):
        listed = ", ".join(f"{key} = {new!r} (the directory's: {old!r})" for key, (new, old) in differences.items())
        raise ParameterError(f"{saved_scene}: this directory was made with another scene: {listed}; {remedy}")


def _keep_choices(out, plan, scene):
    """Write the plan and the scene into `out`, or refuse ones that differ from those `out`
    was made with (both checked before either is written)."""
    out.mkdir(parents=True, exist_ok=True)
    check_choices(out, plan, scene)
    (out / PLAN).write_text(json.dumps(asdict(plan), indent=1))
    (out / SCENE_FILE).write_text(scene.to_toml())


def run_sweeps(out, plan, sweeps, quiet):
    """{(mode, name): recording paths} of every sweep of sweep_plan, each resumed."""
    recordings = {}
    progress = Progress(len(sweeps), "sweeps", "paper sweeps", quiet)
    for k, (mode, name, run, options) in enumerate(sweeps):
        options = dict(options)
        amplitudes, kind = options.pop("amplitudes"), options.pop("kind", "delta")
        signal_options = options.pop("signal_options", None)
        recordings[mode, name] = sweep(
            run,
            amplitudes,
            out / "sweeps" / mode / name,
            kind=kind,
            workers=plan.workers,
            signal_options=signal_options,
            options=ReplayOptions(**options),
        )
        progress.update(k + 1)
    progress.close()
    return recordings


def measure(out, plan, recordings):
    """The pulse speed of every recording (measurements.json), Tables 2 and 5 (tables/),
    and the summary, which it returns (run_paper writes it)."""
    speeds = {mode: {} for mode, _ in recordings}
    for (mode, name), paths in recordings.items():
        if name not in ("centre", "centre_undeformed", "sliding"):
            speeds[mode][name] = sweep_speeds(paths, right_half=mode == "stiff")
    measured = {
        mode: {name: {amplitude_key(a): s for a, s in values.items()} for name, values in by_name.items()}
        for mode, by_name in speeds.items()
    }
    (out / MEASUREMENTS).write_text(json.dumps(measured, indent=1))
    table2, table5 = tables(speeds, plan.table_amplitude)
    write_tables(out / "tables", table2, table5)
    amplitudes = (-plan.table_amplitude, plan.table_amplitude)
    summary = {
        "grains": plan.grains,
        "pulse_speeds": {
            mode: {name: {f"{a:+.0e}": values[a][0] for a in amplitudes} for name, values in by_name.items()}
            for mode, by_name in speeds.items()
        },
        "table2": {mode: {k: list(map(float, v)) for k, v in t.items()} for mode, t in table2.items()},
        "table5": {k: list(map(float, v)) for k, v in table5.items()},
        # Fig. 2: the front from the centre, c_y / c_x (> 1: faster along the first principal
        # stress in compression, where it is vertical)
        "centre_front": {
            f"{mode} {name}": {"c_x": cx[0], "c_y": cy[0], "c_y/c_x": cy[0] / cx[0]}
            for (mode, name), paths in recordings.items()
            if name.startswith("centre")
            for cx, cy in [centre_speeds(paths)]
        },
    }
    return summary
