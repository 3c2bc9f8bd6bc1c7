"""The `granacoustics` command: a thin layer over the package."""

import argparse
import json
import os
import sys
import time
import traceback
from pathlib import Path

from .errors import ParameterError


def _info(args):
    from importlib import metadata

    from mpi4py import MPI

    from . import __version__
    from .engine.plugin import plugin_path
    from .engine.session import Session

    with Session() as session:
        styles = session.lmp.available_plugins()
        lammps_version = f"{session.version} (wheel lammps {metadata.version('lammps')})"
    info = {
        "granacoustics": __version__,
        "lammps": lammps_version,
        "mpi": MPI.Get_library_version().strip().splitlines()[0],
        "plugin": str(plugin_path()),
        "styles": [f"{kind} {name}" for kind, name in styles],
    }
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        for key, value in info.items():
            print(f"{key:14s} {', '.join(value) if isinstance(value, list) else value}")
    return 0


def _verify(args):
    from .runs.verify import format_table, run_all

    start = time.perf_counter()
    checks = run_all(args.restitution, args.kt_over_kn, args.mu)
    elapsed = time.perf_counter() - start
    if args.json:
        print(json.dumps({"seconds": elapsed, "checks": [c.as_dict() for c in checks]}, indent=2))
    else:
        print(format_table(checks))
        failed = sum(not c.passed for c in checks)
        print(f"\n{len(checks) - failed}/{len(checks)} checks passed in {elapsed:.1f} s")
    return 0 if all(c.passed for c in checks) else 1


def _scene(args):
    from .model.scene import load_scene

    return load_scene(args.scene, _overrides(args))


def _overrides(args):
    """Command-line settings that override the scene file."""
    overrides = {}
    if getattr(args, "grains", None) is not None:
        overrides["grains"] = {"n_grains": args.grains}
    biaxial = {
        k: v
        for k, v in (
            ("strain_rate", getattr(args, "strain_rate", None)),
            ("max_strain", getattr(args, "max_strain", None)),
        )
        if v is not None
    }
    if biaxial:
        overrides["biaxial"] = biaxial
    return overrides


def _print_scene(args):
    scene = _scene(args)
    print(scene.to_toml())
    print("# derived")
    for name, value in scene.derived().items():
        print(f"# {name} = {value:.6g}")
    return 0


def _first_rank():
    """False on the ranks of an mpirun other than the first: they print nothing."""
    from mpi4py import MPI

    return MPI.COMM_WORLD.Get_rank() == 0


def _prepare(args):
    from .runs.prepare import prepare

    result = prepare(_scene(args), args.out, quiet=args.quiet)
    if _first_rank():
        print(json.dumps({k: v for k, v in result.items() if k != "walls"}, indent=1))
    return 0


def _biaxial(args):
    from .model.scene import SCENE_FILE, load_scene
    from .runs.biaxial import biaxial

    # without --scene: the scene the run was made with when resuming it, else the packing's
    base = args.scene
    if base is None:
        resuming = args.resume or args.resume_from is not None
        made = [args.out / SCENE_FILE] if resuming and args.out is not None else []
        base = next((path for path in [*made, args.packing / SCENE_FILE] if path.is_file()), None)
    scene = load_scene(base, _overrides(args))
    mode = args.mode or scene.biaxial.mode
    out = args.out or (args.packing / f"biaxial_{mode}")
    catalog = biaxial(
        scene, args.packing, out, mode=mode, resume=args.resume, quiet=args.quiet, resume_from=args.resume_from
    )
    last = catalog.last
    if _first_rank():
        print(f"{out}: {len(catalog.entries)} checkpoints, strain {last['strain_yy']:.6g} at step {last['step']}")
    return 0


def _catalog(args):
    from .runs.repair import check_catalog, rebuild_catalog

    if args.rebuild:
        entries, problem = rebuild_catalog(args.run_dir)
        if _first_rank():
            stopped = f"; stopped at {problem}" if problem else ""
            print(f"{args.run_dir}: catalog rebuilt, {len(entries)} checkpoints{stopped}")
        return 0 if problem is None else 1
    checked = check_catalog(args.run_dir)
    for entry, intact in checked:
        state = "intact" if intact else "MISSING OR CHANGED"
        print(f"{entry['name']}  strain {entry['strain_yy']:+.6e}  step {entry['step']:>10}  {state}")
    return 0 if all(intact for _, intact in checked) else 1


# what a user can get wrong: a parameter, a file or a directory
USER_ERRORS = (
    ParameterError,
    FileNotFoundError,
    FileExistsError,
    PermissionError,
    IsADirectoryError,
    NotADirectoryError,
)


def _path(text):
    """A path option's value; not the empty word, which would name the working directory."""
    if not text:
        raise argparse.ArgumentTypeError("must name a path, not ''")
    return Path(text)


def _amplitudes(text):
    try:
        return [float(a) for a in text.split(",") if a]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: must be numbers separated by commas, e.g. 1e-6,-1e-6") from None


def _signal(args):
    from .runs.probes import Signal

    return Signal(args.signal, args.amplitude, width=args.width)


def _replay(args):
    from .runs.options import ReplayOptions, from_arguments
    from .runs.replay import replay
    from .storage.series import read_attributes

    out = replay(
        args.run_dir, _signal(args), from_arguments(args, ReplayOptions), out=args.out, overwrite=args.overwrite
    )
    if _first_rank():
        print(out)
        if args.strain is not None:
            print(f"granacoustics replay: {read_attributes(out)['checkpoint_choice']}", file=sys.stderr)
    return 0


def _state(args):
    from .runs.options import StateOptions, from_arguments
    from .runs.states import make_state

    state = make_state(args.run_dir, args.name, from_arguments(args, StateOptions))
    if _first_rank():
        print(json.dumps(state, indent=1))
    return 0


def _sweep(args):
    from .runs.options import ReplayOptions, from_arguments
    from .runs.sweep import sweep

    amplitudes = args.amplitudes
    options = from_arguments(args, ReplayOptions)
    paths = sweep(
        args.run_dir,
        amplitudes,
        args.out,
        kind=args.signal,
        workers=args.workers,
        groups=args.groups,
        signal_options={"width": args.width},
        options=options,
        overwrite=args.overwrite,
    )
    if _first_rank():
        print("\n".join(str(p) for p in paths))
    return 0


def _paper(args):
    from mpi4py import MPI

    from .paper.pipeline import load_plan, run_paper

    world = MPI.COMM_WORLD
    if world.Get_size() > 1 and args.seeds is None:
        # its stages run in worker processes of their own, which an MPI job's ranks cannot start
        raise ParameterError(
            f"paper under mpiexec ({world.Get_size()} ranks): one packing's pipeline runs its own worker "
            "processes (--workers); start it without mpiexec, or give --seeds: each rank then runs its "
            "share of the packings"
        )
    if args.results is not None and args.seeds is None:
        raise ParameterError("--results: give the --seeds whose results it keeps")
    if args.results is not None and args.results.resolve() == args.out.resolve():
        raise ParameterError(f"--results {args.results}: must be another directory than --out")
    if args.status:
        from .paper.ensemble import deform_progress, parse_seeds, seed_directory, seed_status

        if args.seeds is None:
            raise ParameterError("--status: give the --seeds to report on")
        for seed, state, done in seed_status(args.out, parse_seeds(args.seeds), args.results):
            stages = f" (stages done: {', '.join(done)})" if done and state not in ("finished", "kept") else ""
            if state == "kept":
                state = f"finished in {args.results} (its results alone; a run takes them from there)"
            reached = deform_progress(seed_directory(args.out, seed)) if "deform" not in done else {}
            deforming = "".join(f"; {mode} at strain {strain:.3g}" for mode, strain in reached.items())
            if _first_rank():
                print(f"seed {seed}: {state}{stages}{deforming}")
        return 0
    plan = load_plan(args.plan, grains=args.grains, workers=args.workers)
    if args.seeds is not None:
        from .paper.ensemble import parse_seeds, run_ensemble, run_ensemble_on_ranks

        seeds, options = parse_seeds(args.seeds), dict(scene_path=args.scene, quiet=args.quiet, results=args.results)
        if world.Get_size() > 1:
            ensemble = run_ensemble_on_ranks(args.out, plan, seeds, world, **options)
        else:
            ensemble = run_ensemble(args.out, plan, seeds, **options)
        if _first_rank():
            print(json.dumps({k: ensemble[k] for k in ("seeds", "table2", "table5")}, indent=1))
        return 0
    summary = run_paper(args.out, plan, scene_path=args.scene, quiet=args.quiet)
    print(json.dumps({k: summary[k] for k in ("table2", "table5")}, indent=1))
    return 0


def _movie(args):
    from .runs.progress import Progress
    from .storage.recording import RecordingFrames
    from .view import MovieOptions, panel_of, write_movie

    count = len(args.recordings)
    for name, given in (("--reference", args.reference), ("--panel", args.panel)):
        if given and len(given) != count:
            raise ParameterError(f"{name}: give it once per recording ({count}), or not at all")
    options = MovieOptions(every=args.every, fps=args.fps, decades=args.decades, dpi=args.dpi)
    references, labels = args.reference or [None] * count, args.panel or [None] * count
    panels = [panel_of(r, ref, label) for r, ref, label in zip(args.recordings, references, labels)]
    with RecordingFrames(panels[0].recording) as first:
        progress = Progress(len(range(0, first.frames, options.every)), "frames", "movie", args.quiet)
    print(write_movie(panels, args.out, options, args.overwrite, progress.update))
    progress.close()
    return 0


def _export(args):
    from .model.params import check_count
    from .runs.progress import Progress
    from .storage.export import export_recording
    from .storage.recording import RecordingFrames, find_reference

    if args.source.suffix == ".restart":
        if args.reference is not None or args.every != 1:
            raise ParameterError("--reference, --every: only for a recording, not for a checkpoint")
        from .runs.snapshot import export_checkpoint

        print(export_checkpoint(args.source, args.out, args.format, args.overwrite))
        return 0
    if not args.source.is_file():
        raise ParameterError(f"source = {args.source}: no such file")
    every = check_count("every", args.every, low=1)
    reference = args.reference or find_reference(args.source)
    with RecordingFrames(args.source) as frames:
        progress = Progress(len(range(0, frames.frames, every)), "frames", "export", args.quiet)
    print(export_recording(args.source, args.out, args.format, reference, every, args.overwrite, progress.update))
    progress.close()
    return 0


def _replay_arguments(parser):
    """What a replay and a sweep of replays both need: the run, the signal (its kind and
    width; the amplitude is the replay's own) and the ReplayOptions."""
    from .runs.options import ReplayOptions, add_arguments

    parser.add_argument("--run", dest="run_dir", type=_path, required=True, help="a biaxial run directory")
    parser.add_argument("--signal", choices=("none", "delta", "wavelet", "radius"), default="delta")
    parser.add_argument("--width", type=float, default=1.0, help="wavelet width, in t_a")
    add_arguments(parser, ReplayOptions)
    parser.add_argument("--overwrite", action="store_true", help="replace a complete recording of another request")


def _scene_arguments(parser, grains=True):
    parser.add_argument("--scene", type=_path, help="scene file (TOML); the paper's defaults without one")
    if grains:
        parser.add_argument("--grains", type=int, help="number of grains (overrides the scene)")


def main(argv=None):
    from .runs.options import StateOptions, add_arguments

    parser = argparse.ArgumentParser(prog="granacoustics", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    info = commands.add_parser("info", help="LAMMPS version, MPI library, plugin path and styles")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.set_defaults(run=_info)

    verify = commands.add_parser("verify", help="check the contact law against analytic results")
    verify.add_argument("--restitution", type=float, default=0.92, help="binary restitution, in [1e-6, 1]")
    verify.add_argument("--kt-over-kn", type=float, default=0.5, help="Kt/Kn of the lattice check, >= 0")
    verify.add_argument("--mu", type=float, default=0.2, help="friction ratio of the sliding checks, in [1e-6, 10]")
    verify.add_argument("--json", action="store_true", help="print JSON")
    verify.set_defaults(run=_verify)

    scene = commands.add_parser("scene", help="the resolved parameters of a scene, with derived ones")
    _scene_arguments(scene)
    scene.add_argument("--print", action="store_true", required=True, help="print the scene as TOML")
    scene.set_defaults(run=_print_scene)

    prepare = commands.add_parser("prepare", help="compress a granular gas into a dense packing")
    _scene_arguments(prepare)
    prepare.add_argument("--out", type=_path, required=True, help="run directory")
    prepare.add_argument("--quiet", action="store_true", help="plain log lines, no progress bar")
    prepare.set_defaults(run=_prepare)

    biaxial = commands.add_parser("biaxial", help="deform a packing, writing strain-indexed checkpoints")
    _scene_arguments(biaxial)
    biaxial.add_argument("--packing", type=_path, required=True, help="directory of granacoustics prepare")
    biaxial.add_argument("--mode", choices=("compression", "extension"), help="default: the scene's")
    biaxial.add_argument("--out", type=_path, help="default: PACKING/biaxial_MODE")
    biaxial.add_argument("--strain-rate", type=float, help="per t* (overrides the scene)")
    biaxial.add_argument("--max-strain", type=float, help="stop at this strain (overrides the scene)")
    start = biaxial.add_mutually_exclusive_group()
    start.add_argument("--resume", action="store_true", help="continue from the last checkpoint")
    start.add_argument("--resume-from", metavar="NAME", help="continue from this checkpoint; later ones are set aside")
    biaxial.add_argument("--quiet", action="store_true", help="plain log lines, no progress bar")
    biaxial.set_defaults(run=_biaxial)

    replay = commands.add_parser("replay", help="replay a checkpoint with a signal, recording all velocities")
    _replay_arguments(replay)
    replay.add_argument("--amplitude", type=float, default=0.0, help="p_a, or the relative radius change")
    replay.add_argument("--out", type=_path, help="recording file (HDF5); default RUN/replays/...")
    replay.set_defaults(run=_replay)

    sweep = commands.add_parser("sweep", help="replays of one checkpoint at several amplitudes, in parallel")
    _replay_arguments(sweep)
    sweep.add_argument(
        "--amplitudes", required=True, type=_amplitudes, help="comma-separated p_a values; 0 is always added"
    )
    sweep.add_argument("--out", type=_path, required=True, help="directory of the recordings")
    sweep.add_argument("--workers", type=int, default=1, help="processes on this machine (without MPI)")
    sweep.add_argument("--groups", type=int, help="under mpirun: MPI groups, each running its share")
    sweep.set_defaults(run=_sweep)

    state = commands.add_parser("state", help="make a slower, stopped or other-friction state from a checkpoint")
    state.add_argument("--run", dest="run_dir", type=_path, required=True, help="a biaxial run directory")
    state.add_argument("--name", required=True, help="the state's name in RUN/states.json")
    add_arguments(state, StateOptions)
    state.set_defaults(run=_state)

    catalog = commands.add_parser("catalog", help="check a run's checkpoints against its catalog, or rebuild it")
    catalog.add_argument("--run", dest="run_dir", type=_path, required=True, help="a biaxial run directory")
    catalog.add_argument("--rebuild", action="store_true", help="rebuild catalog.json from the checkpoints and series")
    catalog.set_defaults(run=_catalog)

    paper = commands.add_parser("paper", help="the paper end to end: runs, sweeps, figures and tables")
    paper.add_argument("--scene", type=_path, help="scene file (TOML); the paper's defaults without one")
    paper.add_argument("--grains", type=int, help="number of grains (default 1024, or the plan's)")
    paper.add_argument("--plan", type=_path, help="TOML of the pipeline's choices (amplitudes, states, ...)")
    paper.add_argument("--workers", type=int, help="processes on this machine (default 2)")
    paper.add_argument(
        "--seeds",
        help="packings (grain seeds), e.g. 1-4: each in OUT/seed_S (a finished one is left as it is), then "
        "mean and standard error over the finished ones; processes started on one OUT share the packings "
        "out, and under mpiexec each rank runs its share",
    )
    paper.add_argument(
        "--results",
        type=_path,
        help="with --seeds: a second directory (e.g. in a repository) of the packings' results without their "
        "runs, about 25 kB each: a packing finished there is taken as finished in OUT, and each that "
        "finishes in OUT is copied there",
    )
    paper.add_argument("--status", action="store_true", help="with --seeds: where each packing is; runs nothing")
    paper.add_argument("--out", type=_path, required=True, help="directory; an unfinished one is resumed")
    paper.add_argument("--quiet", action="store_true", help="plain log lines, no progress bars")
    paper.set_defaults(run=_paper)

    movie = commands.add_parser("movie", help="a movie of the perturbed velocity of every grain (GIF or MP4)")
    movie.add_argument("recordings", nargs="+", type=_path, metavar="RECORDING", help="replays, side by side")
    movie.add_argument(
        "--reference", type=_path, action="append", help="once per recording; default the amplitude-0 one beside it"
    )
    movie.add_argument("--panel", action="append", help="once per recording: its label (default mode, start, p_a)")
    movie.add_argument("--out", type=_path, required=True, help="FILE.gif or FILE.mp4 (mp4: ffmpeg)")
    movie.add_argument("--every", type=int, default=1, help="every k-th recorded frame")
    movie.add_argument("--fps", type=int, default=20, help="movie frames per second")
    movie.add_argument("--decades", type=float, default=4.0, help="of |v| the colour scale spans, below its largest")
    movie.add_argument("--dpi", type=int, default=100)
    movie.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    movie.add_argument("--quiet", action="store_true", help="plain log lines, no progress bar")
    movie.set_defaults(run=_movie)

    export = commands.add_parser("export", help="a recording or checkpoint as a LAMMPS dump or extended XYZ")
    export.add_argument("source", type=_path, metavar="RECORDING|CHECKPOINT", help="a replay (.h5) or a .restart")
    export.add_argument("--format", choices=("dump", "xyz"), required=True, help="LAMMPS text dump or extended XYZ")
    export.add_argument("--out", type=_path, required=True, help="the file to write")
    export.add_argument("--reference", type=_path, help="adds the perturbation; default the amplitude-0 one beside it")
    export.add_argument("--every", type=int, default=1, help="every k-th recorded frame")
    export.add_argument("--overwrite", action="store_true", help="replace an existing file")
    export.add_argument("--quiet", action="store_true", help="plain log lines, no progress bar")
    export.set_defaults(run=_export)

    args = parser.parse_args(argv)
    failures = _Failures()
    try:
        return args.run(args)
    except USER_ERRORS as err:
        # a user's mistake: one line, no traceback (anything else is a bug, and shows one)
        line = f"granacoustics {args.command}: error: {' '.join(str(err).split())}\n"
        failures.end(2, line)
        parser.exit(2, line)
    except BrokenPipeError:
        # the reader of stdout stopped early (`| head`): nothing more to say, and nowhere to
        # flush it to at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except BaseException:
        failures.end(1, traceback.format_exc())
        raise


class _Failures:
    """Under mpiexec, a rank that fails alone would leave the others waiting in LAMMPS.
    A failing rank waits briefly, on a communicator of its own, for the others: if they
    all failed too (bad input, found alike everywhere), rank 0 reports and all exit; if
    not, it reports and ends every rank of the job, as LAMMPS's own errors do."""

    WAIT = 2.0  # seconds for the other ranks to fail alike

    def __init__(self):
        from mpi4py import MPI

        self.world = MPI.COMM_WORLD
        # collective: every rank of the job runs main()
        self.comm = self.world.Dup() if self.world.Get_size() > 1 else None

    def end(self, status, text):
        """Return on rank 0 (which reports) when every rank failed, or on one rank alone;
        exit quietly on the other ranks when every rank failed; else report and abort."""
        if self.comm is None:
            return
        together = self.comm.Ibarrier()
        deadline = time.monotonic() + self.WAIT
        while not together.Test():
            if time.monotonic() > deadline:
                sys.stderr.write(text)
                sys.stderr.flush()
                time.sleep(0.2)  # mpiexec forwards output asynchronously: let the line out first
                self.world.Abort(status)
            time.sleep(0.01)
        if self.world.Get_rank() != 0:
            raise SystemExit(status)


if __name__ == "__main__":
    sys.exit(main())
