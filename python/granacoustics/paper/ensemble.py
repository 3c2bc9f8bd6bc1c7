"""The paper over several packings (`granacoustics paper --seeds 1-4 --out DIR`): each
packing (grain seed S) runs the whole pipeline in DIR/seed_S, resumable on its own;
over the packings that have finished, every pulse speed, every entry of Tables 2 and 5,
each state's sign gap and its sliding contacts (per grain, by orientation), and the
stress ratio and M_s against strain (Figs. 1 and 3) get their mean and standard error
(DIR/ensemble.json, DIR/tables/); the pulse speeds, the tables and the sign gaps also
without the fits that time no front. A packing's results without its runs (RESULTS, some 25
kB) can be kept in a second directory (`--results`, e.g. in a repository) where
the runs themselves may be lost: copy_results. Several processes may work on one DIR at once: each
takes the packings no other process holds (a lock per packing), so a study can run as
two commands on two cores, or be stopped and resumed packing by packing. In an MPI job
(`mpiexec -n K granacoustics paper --seeds ...`) each rank runs its share of the packings
on its own, one LAMMPS per rank (run_ensemble_on_ranks).
"""

import contextlib
import fcntl
import functools
import json
import logging
import math
import os
import re
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
from mpi4py import MPI

from ..engine.session import on_communicator
from ..errors import ParameterError
from ..measure.fabric import contact_angles, sliding_fraction, sliding_fraction_near
from ..measure.strain import on_strain_grid, stress_ratio
from ..model.params import check_count
from ..model.scene import SCENE_FILE
from ..runs.biaxial import SERIES
from ..runs.network import contact_network
from ..storage.catalog import Catalog, write_atomically, write_json_atomically
from ..storage.recording import read_recording
from ..storage.series import read_series
from .figures import MEASUREMENTS, PAPER_SUMMARY, PLAN, amplitude_key, sweep_files
from .pipeline import (
    EXPERIMENTS,
    MODES,
    STAGES,
    TIMINGS,
    check_choices,
    markdown_table,
    paper_scene,
    run_paper,
    tables,
    with_overrides,
)

ENSEMBLE = "ensemble.json"
FABRIC = "fabric.json"  # a packing's sliding contacts (fabric_of), kept beside its summary
BIAXIAL = "biaxial.json"  # its biaxial runs in short (biaxial_of), kept beside its summary
# all that the ensemble and the reports read of a finished packing (its summary last: it
# marks the packing finished), without its checkpoints, states and recordings
RESULTS = (PLAN, SCENE_FILE, TIMINGS, MEASUREMENTS, FABRIC, BIAXIAL, PAPER_SUMMARY)
MEASURED = (MEASUREMENTS, FABRIC, PAPER_SUMMARY)  # of these, what two finished copies must share
LOCK = ".pipeline.lock"
# where Sec. 4.5 states the fraction of contacts that slide: theta = 0, +-pi/4, pi/2 (= -pi/2)
ORIENTATIONS = (0.0, 0.25 * math.pi, -0.25 * math.pi, 0.5 * math.pi)
ORIENTATION_BINS = 18  # as Fig. 12
CURVE_POINTS = 101  # strains from 0 to the plan's, where the packings' curves are averaged
log = logging.getLogger(__name__)


def parse_seeds(text):
    """Seeds from "1-4", "1,3,7" or "2-3,9": a tuple in the given order, each once."""
    seeds = []
    for part in str(text).split(","):
        match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not match:
            raise ParameterError(f"seeds = {text!r}: must be seeds and ranges of them, e.g. 1-4 or 1,3,5")
        first, last = int(match[1]), int(match[2] or match[1])
        if last < first:
            raise ParameterError(f"seeds = {text!r}: the range {part.strip()} runs backwards")
        seeds += [s for s in range(first, last + 1) if s not in seeds]
    for seed in seeds:
        check_count("seeds", seed, low=0)
    return tuple(seeds)


def seed_directory(out, seed):
    return Path(out) / f"seed_{seed}"


def _taken(lock):
    """Take the packing's lock (an open file) without waiting; False if another process holds it."""
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


@contextlib.contextmanager
def claimed(directory):
    """True while this process holds the packing's lock, False if another process does;
    the lock goes with the process, however it ends."""
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / LOCK, "w") as lock:
        if not _taken(lock):
            yield False
            return
        try:
            yield True
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def held_by_another(directory):
    """True if another process holds the packing's lock (is running its pipeline)."""
    if not (Path(directory) / LOCK).exists():
        return False
    with open(Path(directory) / LOCK) as lock:
        if not _taken(lock):
            return True
        fcntl.flock(lock, fcntl.LOCK_UN)
        return False


def seed_status(out, seeds, results=None):
    """[(seed, state, stages done)] of each packing: "finished", "kept" (finished in
    `results` alone: a run takes it from there), "running" (another process holds it),
    "stopped" (begun, not held: a run resumes it) or "not started"."""
    rows = []
    for seed in seeds:
        directory = seed_directory(out, seed)
        timings = directory / TIMINGS
        done = [s for s in STAGES if s in json.loads(timings.read_text())] if timings.exists() else []
        if (directory / PAPER_SUMMARY).exists():
            state = "finished"
        elif results is not None and (seed_directory(results, seed) / PAPER_SUMMARY).exists():
            state, done = "kept", list(STAGES)
        elif held_by_another(directory):
            state = "running"
        else:
            state = "stopped" if directory.exists() else "not started"
        rows.append((seed, state, done))
    return rows


def deform_progress(directory):
    """{mode: |eps_yy| of its last checkpoint} of a packing's biaxial runs begun so far."""
    catalogs = {mode: Catalog(Path(directory) / mode) for mode in MODES}
    return {mode: abs(c.last["strain_yy"]) for mode, c in catalogs.items() if c.last is not None}


def run_ensemble(out, plan, seeds, scene_path=None, overrides=None, quiet=False, results=None):
    """The pipeline of every packing of `seeds` that no other process is running and
    that is not finished, one after the other; then the ensemble of all finished ones
    (aggregate), which it returns. A packing that stops does not stop the others (a study
    runs for days): the ensemble is made of the rest, and then the stops are raised
    together, as a ParameterError if the method refused each of them (e.g. a state whose
    added strain is not reached), else as a RuntimeError (a failure: its traceback is
    logged when it happens). Its finished stages stay; a rerun resumes it. `results`: a
    directory of packings' results (copy_results) that are taken as finished here, and
    where each packing that finishes here is copied; its ensemble is made too."""
    out = Path(out)
    if not seeds:
        raise ParameterError("seeds: at least one")
    return _concluded(out, run_packings(out, plan, seeds, scene_path, overrides, quiet, results), results)


def run_ensemble_on_ranks(out, plan, seeds, comm, scene_path=None, overrides=None, quiet=False, results=None):
    """run_ensemble over the ranks of `comm` (an MPI job): rank r runs the packings
    seeds[r], seeds[r + K], ... of its K ranks, each in a LAMMPS of its own rank and its
    stages one after the other (no worker processes: an MPI job's ranks cannot start them);
    then rank 0 makes the ensemble of them all. Returns the ensemble on every rank; the
    stops are raised on every rank alike."""
    out = Path(out)
    if not seeds:
        raise ParameterError("seeds: at least one")
    with on_communicator(MPI.COMM_SELF):
        share = seeds[comm.Get_rank() :: comm.Get_size()]
        mine = run_packings(out, replace(plan, workers=1), share, scene_path, overrides, quiet, results)
    # collective: every rank's packings have ended before the ensemble is made
    stops = comm.gather(mine, root=0)
    outcome = None
    if comm.Get_rank() == 0:
        stopped = ({k: v for part in stops for k, v in part[0].items()}, any(part[1] for part in stops))
        try:
            # the sliding contacts of a packing are read in a LAMMPS of rank 0's own
            with on_communicator(MPI.COMM_SELF):
                outcome = _concluded(out, stopped, results)
        except (ParameterError, RuntimeError) as error:
            outcome = error
    outcome = comm.bcast(outcome, root=0)
    if isinstance(outcome, Exception):
        raise outcome
    return outcome


def run_packings(out, plan, seeds, scene_path=None, overrides=None, quiet=False, results=None):
    """The pipelines of run_ensemble, without the ensemble: ({seed: why it stopped},
    whether any failed rather than being refused). A finished packing (its summary) is left
    as it is: its measurements are not taken again, and its recordings, if a study removed
    them (every replay is bitwise the same from the checkpoints it keeps), are not made
    again; remove its summary to measure it again. With `results`, a packing finished
    there (of this plan and scene, else refused) is copied here instead of run, and each
    finished here is copied there, the ensemble of `results` made again after each copy."""
    stopped, failed = {}, False
    if results is not None:
        _check_writable(results)
    for seed in seeds:
        directory = seed_directory(out, seed)
        seed_overrides = with_overrides(overrides or {}, "grains", seed=seed)
        try:
            kept = seed_directory(results, seed) if results is not None else None
            if kept is not None and (kept / PAPER_SUMMARY).exists() and not (directory / PAPER_SUMMARY).exists():
                check_choices(kept, plan, paper_scene(plan, scene_path, seed_overrides), "use another --results")
                copy_results(results, out, [seed])
            if not (directory / PAPER_SUMMARY).exists():
                with claimed(directory) as mine:
                    if not mine:
                        log.warning("seed %d: another process is running its pipeline; left to it", seed)
                        continue
                    run_paper(directory, plan, scene_path, seed_overrides, quiet)
            if results is not None and copy_results(out, results, [seed]):
                _aggregate_kept(results)
        except ParameterError as error:
            log.error("seed %d stopped: %s", seed, error)
            stopped[seed] = str(error)
        except Exception as error:  # noqa: BLE001 - any failure of one packing: the others go on
            log.exception("seed %d failed", seed)
            stopped[seed], failed = f"{type(error).__name__}: {error}", True
    return stopped, failed


def _check_writable(directory):
    """Refuse, before any run, a results directory that cannot be made or written."""
    try:
        Path(directory).mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ParameterError(f"results = {directory}: {error.strerror}") from None
    if not os.access(directory, os.W_OK):
        raise ParameterError(f"results = {directory}: not a directory that can be written")


def _aggregate_kept(results):
    """The ensemble of `results`; a warning, not a stop, where it cannot be made (packings
    of several plans kept side by side, or one without its whole results): the packings
    themselves are kept."""
    try:
        aggregate(results)
    except (ParameterError, OSError) as error:
        log.warning("results = %s: no ensemble made: %s", results, error)


def _concluded(out, stops, results=None):
    """The ensemble of the finished packings (and of those in `results`); then the stops
    (run_packings) raised."""
    stopped, failed = stops
    result = aggregate(out) if finished_seeds(out) or not stopped else None
    if results is not None and finished_seeds(results):
        _aggregate_kept(results)
    if stopped:
        reasons = "; ".join(f"seed {seed}: {message}" for seed, message in sorted(stopped.items()))
        kept = f" (the finished packings are in {out / ENSEMBLE})" if result is not None else ""
        raise (RuntimeError if failed else ParameterError)(f"seeds {sorted(stopped)} stopped{kept}: {reasons}")
    return result


def mean_and_error(values):
    """(mean, standard error of the mean) over axis 0 of a (K, ...) array of K packings'
    values. A NaN value is a packing that has none there (e.g. a fit that times no front,
    left out: without_noisy_fits); each element's mean and error are over the packings that
    have one (measured_counts), the mean NaN where none has, the error NaN where fewer than
    two have (no spread to estimate)."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        raise ValueError("mean_and_error: no values")
    count = measured_counts(values)
    finite = np.isfinite(values)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(finite, values, 0.0).sum(axis=0) / count
        squares = np.where(finite, (values - mean) ** 2, 0.0).sum(axis=0)
        error = np.sqrt(squares / (count - 1) / count)
    return mean, np.where(count > 1, error, np.nan)


def measured_counts(values):
    """How many of the K packings of a (K, ...) array have a value (not NaN) at each element."""
    return np.isfinite(np.asarray(values, dtype=float)).sum(axis=0)


def verdicts(mean, error, reference, sigmas=2.0):
    """For each value: "agrees" if |mean - reference| <= sigmas x its standard error,
    "differs" if not; "one packing" where the error is NaN and "no spread" where it is 0
    (every packing gives the same value, e.g. Table 5 before deformation, where both tests
    share one packing): no spread to judge by. Arrays of one shape in, strings out."""
    mean, error, reference = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (mean, error, reference)))
    agrees = np.abs(mean - reference) <= sigmas * error
    judged = np.where(agrees, "agrees", "differs")
    return np.where(np.isnan(error), "one packing", np.where(error == 0.0, "no spread", judged))


def paired_difference(values, seeds, baseline, baseline_seeds):
    """(mean, standard error, counted) of values - baseline over the packings both have: the
    same grain seed under two models is one packing twice, so the difference is taken
    packing by packing (its spread is the models', not the packings'). values: (K, ...),
    seeds: (K,), and the same for the baseline; counted (...): how many packings each
    element's difference is over (those where neither is NaN)."""
    shared = [s for s in seeds if s in baseline_seeds]
    if not shared:
        raise ParameterError(f"seeds {list(seeds)} and {list(baseline_seeds)}: no packing in common")
    mine = np.asarray(values, dtype=float)[[list(seeds).index(s) for s in shared]]
    theirs = np.asarray(baseline, dtype=float)[[list(baseline_seeds).index(s) for s in shared]]
    mean, error = mean_and_error(mine - theirs)
    return mean, error, measured_counts(mine - theirs)


def independent_difference(values, baseline):
    """(mean, standard error) of mean(values) - mean(baseline) over packings that are not
    the same (e.g. two sizes): the two standard errors added in quadrature. values: (K, ...),
    baseline: (K', ...); the error is NaN if either has one packing."""
    mine, mine_error = mean_and_error(values)
    theirs, theirs_error = mean_and_error(baseline)
    return mine - theirs, np.hypot(mine_error, theirs_error)


def sign_gaps(measured, amplitudes, mode="compression", state="static"):
    """(gaps, resolutions) at each |p_a| of `amplitudes`, two arrays of shape (A,), from one
    packing's measurements.json as read: the gap (c(+p_a) - c(-p_a)) / c0(+p_a), a state's
    speed asymmetry in units of the undeformed packing's speed (c0 from the compression run's
    undeformed sweep), and its resolution, the two speeds' strip-fit errors added in
    quadrature over c0 (taken as independent: an upper bound, the two pulses cross the same
    grains)."""
    speeds, c0 = measured[mode][state], measured["compression"]["undeformed"]
    keys = [(amplitude_key(a), amplitude_key(-a)) for a in amplitudes]
    plus = np.array([speeds[k] for k, _ in keys])  # (A, 2): speed and its fit error
    minus = np.array([speeds[k] for _, k in keys])
    undeformed = np.array([c0[k][0] for k, _ in keys])
    return (plus[:, 0] - minus[:, 0]) / undeformed, np.hypot(plus[:, 1], minus[:, 1]) / undeformed


NOISY_FIT = 10.0  # a fit this many times noisier than its state's fits typically are: its arrival times are no front's


def typical_errors(measured):
    """{(mode, state): the median strip-fit error of that state's pulse speeds, every p_a of
    every packing} of a list of packings' measurements.json (as read): what a fit that times
    a front gives there. Over several packings, a packing whose sweep is broken at most of its
    amplitudes does not set its own reference."""
    errors = {}
    for packing in measured:
        for mode, states in packing.items():
            for state, by_amplitude in states.items():
                errors.setdefault((mode, state), []).extend(error for _, error in by_amplitude.values())
    return {key: float(np.median(values)) for key, values in errors.items()}


def noisy_fits(measured, typical=None, factor=NOISY_FIT):
    """The pulse speeds of one packing's measurements.json (as read) whose strip-fit error
    exceeds `factor` times the typical error of their mode and state (typical_errors over the
    ensemble's packings; by default over this packing's own sweeps): arrival times that are
    not a front's, e.g. of an event the pulse sets off, which the peak rule times instead of
    the pulse. A list of dicts: mode, state, amplitude (the key), speed, error, typical_error."""
    typical = typical_errors([measured]) if typical is None else typical
    return [
        dict(mode=mode, state=state, amplitude=a, speed=speed, error=error, typical_error=typical[mode, state])
        for mode, states in measured.items()
        for state, by_amplitude in states.items()
        for a, (speed, error) in by_amplitude.items()
        if error > factor * typical[mode, state]
    ]


def without_noisy_fits(measured, fits):
    """A copy of one packing's measurements.json (as read) in which each of `fits`
    (noisy_fits of it) is NaN, speed and error: not a measurement of the pulse's front, so
    that every number made of it is NaN too, and an ensemble's mean leaves the packing out."""
    kept = json.loads(json.dumps(measured))
    for fit in fits:
        kept[fit["mode"]][fit["state"]][fit["amplitude"]] = [math.nan, math.nan]
    return kept


def tables_of(measured, amplitude):
    """Tables 2 ({mode: {row: [p_a < 0, p_a > 0]}}) and 5 ({experiment: [p_a < 0, p_a > 0]})
    of one packing's measurements.json (as read) at +-amplitude, as the pipeline makes them
    from its speeds (NaN where a speed is NaN)."""
    speeds = {
        mode: {state: {float(a): fit for a, fit in by_a.items()} for state, by_a in states.items()}
        for mode, states in measured.items()
    }
    table2, table5 = tables(speeds, amplitude)
    return (
        {mode: {row: list(map(float, v)) for row, v in rows.items()} for mode, rows in table2.items()},
        {e: list(map(float, v)) for e, v in table5.items()},
    )


def noisy_fit_lines(ensembles):
    """A report's lines naming the noisy_fits of {label: ensemble}, one a fit ("- LABEL, seed S:
    MODE STATE p_a = A, speed ± error v_a (the state's typical error E)"), or "- none"."""
    lines = [
        f"- {label}, seed {seed}: {fit['mode']} {fit['state']} p_a = {fit['amplitude']}, "
        f"{fit['speed']:.3f} ± {fit['error']:.3f} v_a (the state's typical error {fit['typical_error']:.3f})"
        for label, ensemble in ensembles.items()
        for seed, fits in ensemble["noisy_fits"].items()
        for fit in fits
    ]
    return lines or ["- none"]


def _speed_keys(measured):
    """(mode, state, p_a key) of every pulse speed in one packing's measurements.json."""
    return [(mode, state, a) for mode, states in measured.items() for state, by_a in states.items() for a in by_a]


def fabric_of(directory):
    """A finished packing's sliding contacts in the deforming packing (the checkpoint its
    sweeps start from) and in the static state, in each mode: M_s per grain, the fraction
    of contacts that slide, that fraction near ORIENTATIONS (within pi/16) and in
    ORIENTATION_BINS bins (Fig. 12). Computed once (one step per state) into
    DIR/fabric.json."""
    path = Path(directory) / FABRIC
    if path.exists():
        return json.loads(path.read_text())
    plan = json.loads((Path(directory) / PLAN).read_text())
    fabric = {}
    for mode in MODES:
        deformed = read_recording(sweep_files(directory, mode, "deforming")[0.0])[1]["checkpoint"]
        starts = {"deforming": dict(checkpoint=deformed), "static": dict(state=f"stop_{max(plan['stop_times']):g}")}
        for state, start in starts.items():
            network = contact_network(Path(directory) / mode, **start)
            angles, sliding = contact_angles(network["dx"], network["dy"]), network["sliding"]
            fabric[f"{mode} {state}"] = {
                "sliding_per_grain": float(sliding.sum() / network["n_grains"]),
                "sliding_fraction": float(sliding.mean()),
                "near": sliding_fraction_near(angles, sliding, ORIENTATIONS).tolist(),
                "bins": sliding_fraction(angles, sliding, ORIENTATION_BINS)[1].tolist(),
            }
    write_json_atomically(path, fabric)
    return fabric


def curve_strains(plan):
    """The strains (CURVE_POINTS,) from 0 to the plan's where the packings' curves are averaged."""
    return np.linspace(0.0, plan["strain"], CURVE_POINTS)


def biaxial_of(directory):
    """A finished packing's biaxial runs in short, in each mode: the stress ratio (Fig. 1)
    and M_s (Fig. 3) at curve_strains of its plan, the step of its last checkpoint, and the
    steps and CPU seconds its checkpoints timed (Catalog.pace). Computed once into
    DIR/biaxial.json: {mode: {"stress_ratio": (m,), "sliding_contacts": (m,), "last_step",
    "timed_steps", "timed_cpu_seconds"}}."""
    path = Path(directory) / BIAXIAL
    if path.exists():
        return json.loads(path.read_text())
    grid = curve_strains(json.loads((Path(directory) / PLAN).read_text()))
    biaxial = {}
    for mode in MODES:
        series = read_series(Path(directory) / mode / SERIES)[0]
        ratio = stress_ratio(series["stress_xx_walls"], series["stress_yy_walls"])
        catalog = Catalog(Path(directory) / mode)
        steps, seconds = catalog.pace()
        biaxial[mode] = {
            "stress_ratio": on_strain_grid(series["strain_yy"], ratio, grid).tolist(),
            "sliding_contacts": on_strain_grid(series["strain_yy"], series["sliding_contacts"], grid).tolist(),
            "last_step": catalog.last["step"],
            "timed_steps": steps,
            "timed_cpu_seconds": seconds,
        }
    write_json_atomically(path, biaxial)
    return biaxial


def copy_results(source, target, seeds):
    """Copy the results (RESULTS) of each of `seeds` that finished under `source` (a
    `--seeds` directory) into `target`'s directory of that seed, under its lock, unless it
    finished there too (kept as it is; a warning if its measurements differ) or another
    process holds it. A copied packing counts as finished in target's ensemble and is not
    run again there, with none of its runs: a study keeps its results where its runs may
    be lost. Each file goes in whole (a temporary file renamed), the summary last. A
    finished packing without its whole results (and without the runs that make its sliding
    contacts and curves) is refused, naming what it lacks. Returns the seeds copied."""
    copied = []
    for seed in seeds:
        have, want = seed_directory(source, seed), seed_directory(target, seed)
        if not (have / PAPER_SUMMARY).exists():
            continue
        runs = (have / "compression").is_dir()  # what fabric_of and biaxial_of make their files from
        lacking = [n for n in RESULTS if not (have / n).exists() and not (runs and n in (FABRIC, BIAXIAL))]
        if lacking:
            raise ParameterError(f"{have} is finished but holds no {', '.join(lacking)}: not whole results")
        fabric_of(have), biaxial_of(have)  # made once from the runs where missing
        with claimed(want) as mine:
            if not mine:
                log.warning("seed %d: another process is running its pipeline in %s; not copied there", seed, target)
                continue
            if (want / PAPER_SUMMARY).exists():
                differ = [
                    n for n in MEASURED if not (want / n).exists() or (want / n).read_bytes() != (have / n).read_bytes()
                ]
                if differ:
                    log.warning(
                        "seed %d: finished in %s and in %s with other %s; %s's kept",
                        seed,
                        source,
                        target,
                        ", ".join(differ),
                        target,
                    )
                continue
            for name in RESULTS:
                write_atomically(want / name, functools.partial(shutil.copyfile, have / name))
        copied.append(seed)
    return copied


def finished_seeds(out):
    """{seed: directory} of the packings under `out` whose pipeline finished."""
    found = {}
    for directory in sorted(Path(out).glob("seed_*")):
        if directory.name[5:].isdigit() and (directory / PAPER_SUMMARY).exists():
            found[int(directory.name[5:])] = directory
    return dict(sorted(found.items()))


def read_ensemble(directory):
    """The aggregate of `directory` (its ensemble.json, as `aggregate` wrote it), None where
    it has none; ParameterError naming the file where it is not one (damaged, or not JSON)."""
    path = Path(directory) / ENSEMBLE
    if not path.is_file():
        return None
    try:
        ensemble = json.loads(path.read_text())
    except (OSError, ValueError) as error:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        again = "`granacoustics paper` on its packings writes it again"
        raise ParameterError(f"{path}: not an aggregate of packings ({error}); {again}") from None
    if not isinstance(ensemble, dict) or not {"grains", "packings", "amplitudes"} <= ensemble.keys():
        raise ParameterError(f"{path}: not an aggregate of packings (no grains, packings or amplitudes)")
    return ensemble


def aggregate(out):
    """Mean and standard error over the finished packings of `out` of every pulse speed
    (each mode, state and p_a), Tables 2 and 5, each state's sign gap at every amplitude
    of the plan, the sliding contacts (fabric_of) and the curves against strain
    (biaxial_of); and under "fronts", the pulse speeds, both tables and the sign gaps again
    without the fits that time no front (noisy_fits, each packing's listed under "noisy_fits"), an entry's mean
    over the packings whose fits all time a front ("counted" where not all). Writes
    DIR/ensemble.json and DIR/tables/*_ensemble.md and returns the dictionary. The packings
    must share one plan."""
    out = Path(out)
    seeds = finished_seeds(out)
    if not seeds:
        raise ParameterError(f"out = {out}: no packing has finished its pipeline yet (no seed_*/{PAPER_SUMMARY})")
    plans = {seed: json.loads((d / PLAN).read_text()) for seed, d in seeds.items()}
    plan = plans[next(iter(seeds))]
    if any({**p, "workers": 0} != {**plan, "workers": 0} for p in plans.values()):
        raise ParameterError(f"out = {out}: the packings were run with different plans; aggregate each plan apart")
    measured = [json.loads((d / MEASUREMENTS).read_text()) for d in seeds.values()]

    def over_packings(values):
        mean, error = mean_and_error(values)
        values = np.asarray(values, dtype=float)
        counted = {} if np.isfinite(values).all() else {"counted": measured_counts(values).tolist()}
        return {"mean": mean.tolist(), "error": error.tolist(), "packings": values.tolist(), **counted}

    # every (mode, state, p_a) that each packing measured
    keys = set.intersection(*(set(_speed_keys(m)) for m in measured))
    states = sorted({s for mode, s, _ in keys if mode == "compression" and s != "undeformed"})

    def acoustics(sweeps):
        """The pulse speeds, Tables 2 and 5 and the sign gaps over the packings' measurements `sweeps`."""
        speeds = {}
        for mode, state, a in sorted(keys):
            speeds.setdefault(mode, {}).setdefault(state, {})[a] = over_packings([m[mode][state][a][0] for m in sweeps])
        gaps = {}
        for mode in MODES:
            for state in (s for s in states if all(s in m.get(mode, {}) for m in sweeps)):
                gap, resolution = zip(*(sign_gaps(m, plan["amplitudes"], mode, state) for m in sweeps))
                gaps[f"{mode} {state}"] = {**over_packings(gap), "resolution": mean_and_error(resolution)[0].tolist()}
        table2, table5 = zip(*(tables_of(m, plan["table_amplitude"]) for m in sweeps))
        return {
            "table2": {
                mode: {row: over_packings([t[mode][row] for t in table2]) for row in rows}
                for mode, rows in table2[0].items()
            },
            "table5": {e: over_packings([t[e] for t in table5]) for e in EXPERIMENTS},
            "sign_gap": gaps,
            "pulse_speeds": speeds,
        }

    typical = typical_errors(measured)
    noisy = {seed: noisy_fits(m, typical) for seed, m in zip(seeds, measured)}
    fronts = [without_noisy_fits(m, noisy[seed]) for seed, m in zip(seeds, measured)]
    fabrics = [fabric_of(d) for d in seeds.values()]
    fabric = {
        name: {key: over_packings([f[name][key] for f in fabrics]) for key in fabrics[0][name]} for name in fabrics[0]
    }
    packing_runs = [biaxial_of(d) for d in seeds.values()]
    curves = {
        mode: {
            "strain": curve_strains(plan).tolist(),
            **{
                key: over_packings([r[mode][key] for r in packing_runs]) for key in ("stress_ratio", "sliding_contacts")
            },
        }
        for mode in MODES
    }
    result = {
        "seeds": list(seeds),
        "packings": len(seeds),
        "grains": plan["grains"],
        "amplitudes": plan["amplitudes"],
        "table_amplitude": plan["table_amplitude"],
        **acoustics(measured),
        "noisy_fits": {str(seed): fits for seed, fits in noisy.items()},
        # the same without the noisy fits: each entry over the packings whose fits all time a front
        "fronts": acoustics(fronts),
        "sliding": fabric,
        "curves": curves,
        "orientations": list(ORIENTATIONS),
    }
    write_json_atomically(out / ENSEMBLE, result)
    write_ensemble_tables(out / "tables", result)
    return result


def mean_error_text(mean, error, digits=3):
    """ "mean ± error" for a table; the mean alone where the error is NaN (one packing)."""
    return f"{mean:+.{digits}f}" if np.isnan(error) else f"{mean:+.{digits}f} ± {error:.{digits}f}"


def _cell(entry, k):
    """mean ± error of element k of an entry (of the entry itself with k = None)."""
    mean, error = (entry["mean"], entry["error"]) if k is None else (entry["mean"][k], entry["error"][k])
    return mean_error_text(mean, error)


def write_ensemble_tables(directory, result):
    """Tables 2 and 5, the sign gaps and the sliding contacts as Markdown, mean ±
    standard error over the packings; Table 2 and the sign gaps also without the fits
    that time no front (*_fronts_ensemble.md)."""
    directory.mkdir(parents=True, exist_ok=True)
    note = f"mean ± standard error over {result['packings']} packings (seeds {result['seeds']})\n\n"
    fronts_note = "without the fits that time no front (ensemble.json's noisy_fits), " + note
    header2 = ["process", "compression p_a<0", "compression p_a>0", "extension p_a<0", "extension p_a>0"]
    amplitudes = result["amplitudes"]
    header_gap = ["state"] + [f"±{a:g}" for a in amplitudes]

    def table2_rows(table2):
        return [
            [row] + [_cell(table2[mode][row], k) for mode in MODES for k in (0, 1)] for row in table2["compression"]
        ]

    def gap_rows(gaps):
        return [[name] + [_cell(gap, k) for k in range(len(amplitudes))] for name, gap in gaps.items()]

    rows5 = [[e] + [_cell(result["table5"][e], k) for k in (0, 1)] for e in EXPERIMENTS]
    rows_sliding = [
        [name, _cell(entry["sliding_per_grain"], None), _cell(entry["sliding_fraction"], None)]
        + [_cell(entry["near"], k) for k in range(len(ORIENTATIONS))]
        for name, entry in result["sliding"].items()
    ]
    header_sliding = ["state", "M_s per grain", "sliding fraction"] + [
        f"sliding near {t / math.pi:+.2g} pi" for t in ORIENTATIONS
    ]
    fronts = result["fronts"]
    for name, text, header, rows in (
        ("table2_ensemble", note, header2, table2_rows(result["table2"])),
        ("table2_fronts_ensemble", fronts_note, header2, table2_rows(fronts["table2"])),
        ("sliding_ensemble", note, header_sliding, rows_sliding),
        ("table5_ensemble", note, ["experiment", "p_a<0", "p_a>0"], rows5),
        ("sign_gap_ensemble", note, header_gap, gap_rows(result["sign_gap"])),
        ("sign_gap_fronts_ensemble", fronts_note, header_gap, gap_rows(fronts["sign_gap"])),
    ):
        (directory / f"{name}.md").write_text(text + markdown_table(header, rows) + "\n")
