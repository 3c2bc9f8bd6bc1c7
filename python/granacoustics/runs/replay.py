"""Replays (paper Sec. 2.2): reload a checkpoint, probe it with a signal, record
every grain's velocity. Two replays of one checkpoint are bitwise identical,
so replay minus the zero-amplitude reference is the signal alone.
"""

import contextlib
import hashlib
import json
import math
import shutil
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..engine.contact import sliding_counts, sliding_reference
from ..engine.decks import deck_path
from ..engine.session import Session
from ..engine.tokens import Expression
from ..engine.walls import wall_reference, wall_state
from ..errors import ParameterError
from ..model.scene import load_run_scene
from ..storage.frames import id_range
from ..storage.recording import SCALARS, FrameWriter, Recording, completed_request
from ..storage.series import read_series
from .biaxial import SERIES, drop_last_step
from .options import MAX_RUN_STEPS, ReplayOptions
from .options import options_of as _options
from .probes import Signal, centre_source_grain, pressure
from .states import checkpoint_setup, override_friction

FRAMES_PER_BLOCK = 200  # velocity frames LAMMPS takes between two runs of the driver, at most
# and at most this many bytes of them: at 16384 grains (32 frames) the writer thread
# writes a block while LAMMPS runs the next; one 200-frame block would be written at the end
BLOCK_BYTES = 8 * 2**20
# the scalar series, one row per frame (fix record/scalars): in the order Recording reads them
# the kinetic energy from the integrator of lammps_inputs/integrate.lmp (fix integrate nve/disk:
# translation and rotation with a disk's inertia, one pass over the grains)
SCALAR_SOURCES = ("f_integrate", *(wall_reference("walls", "right", q) for q in ("position", "velocity", "force")))
COUNT_SOURCES = tuple(sliding_reference("sliding", q) for q in ("sliding_contacts", "contacts"))


def open_frame_writer(session, recording, first):
    """This rank's FrameWriter, for grains first + 1 .. by ID, of rank 0's recording (the
    path rank 0 gave it, whatever the others were given). A rank that cannot open it
    fails them all at once, rather than leaving the others waiting for it in LAMMPS."""
    path, place = session.comm.bcast((recording.file.filename, recording.velocity_place) if recording else None)
    try:
        writer, error = FrameWriter(path, place, first), None
    except OSError as failure:
        writer, error = None, failure
    failed = [rank for rank, failure in enumerate(session.comm.allgather(error is not None)) if failure]
    if failed:
        if writer is not None:
            writer.close()
        raise OSError(
            f"ranks {failed} cannot open {path} to write their share of the velocities: every rank "
            f"writes into the recording, so it must be on a file system they all see"
        ) from error
    return writer


def request(signal, options):
    """What a recording is of, as its attribute `request` holds it: the signal and the
    options, as JSON; two replays of one request give the same recording."""
    return json.dumps({"signal": asdict(signal), "options": asdict(options)}, sort_keys=True)


def replay(run, signal=Signal(), options=None, out=None, comm=None, overwrite=False, **fields):
    """Replay a checkpoint or a state of a biaxial run with a signal, recording every
    grain's velocity; returns the recording's path.

    options: a ReplayOptions (where to start, what to record), or its fields as keywords
    (checkpoint=..., duration=..., ...). comm: an MPI communicator for this replay's
    LAMMPS (domain decomposition over its ranks; every rank writes its share of the
    velocities, by grain ID, rank 0 the rest). out: default RUN/replays/NAME, a name of
    the checkpoint, the signal and a digest of the request; a complete recording there is
    replaced only with `overwrite`.
    """
    probe = Replay(run, signal, _options(ReplayOptions, options, fields), out, overwrite)
    with Session(comm=comm) as session:
        probe.prepare(session)
        with probe.writers(session) as (recording, frame_writer):
            while probe.done < probe.frames:
                probe.one_block(session, recording, frame_writer)
        probe.conclude(session, recording)
    return probe.out


class Replay:
    """The steps of a replay: prepare (the checkpoint's set-up, the signal, the records
    LAMMPS keeps), one block (`block` frames run, taken, written), conclude. Frames
    and their scalars are taken in one call per block: LAMMPS keeps them meanwhile."""

    def __init__(self, run, signal, options, out=None, overwrite=False):
        self.run, self.signal, self.options = Path(run), signal, options
        self.entry, _, self.variables = checkpoint_setup(self.run, *options.start)
        self.scene = load_run_scene(self.run)
        self.law_changed = override_friction(self.variables, options.mu)
        self.t_a = self.scene.acoustic_time
        dt = self.variables["dt"]
        if options.record_interval * self.t_a < dt * (1.0 - 1e-9):
            raise ParameterError(
                f"record_interval = {options.record_interval!r} t_a: below the timestep; must be >= "
                f"{dt / self.t_a:.6g} t_a (frames are taken at whole steps)"
            )
        # whole steps: the intervals used, which the recording stores, are these
        self.every = round(options.record_interval * self.t_a / dt)
        self.frames = math.ceil(options.duration / options.record_interval)
        # steps between M_s counts: a count is a pass over all contacts
        self.count_every = self.every * max(1, round(options.sliding_interval / options.record_interval))
        self.variables["every"] = self.count_every
        self.block = max(1, min(self.frames, FRAMES_PER_BLOCK, BLOCK_BYTES // (2 * 8 * len(self.scene.diameters))))
        self.count_rows = math.ceil(self.block * self.every / self.count_every)
        for name, steps in (("record_interval", self.every * self.block), ("sliding_interval", self.count_every)):
            if steps > MAX_RUN_STEPS:
                raise ParameterError(f"{name} = {getattr(options, name)!r} t_a: {steps} steps, more than one run takes")
        self.request = request(signal, options)
        digest = hashlib.sha256(self.request.encode()).hexdigest()[:10]
        name = f"{self.entry['name']}_{signal.kind}_{signal.amplitude:+}_{digest}.h5"
        self.out = Path(out or self.run / "replays" / name)
        if self.out.is_dir():
            raise ParameterError(f"out = {self.out}: is a directory; give the recording's file name")
        if not overwrite and completed_request(self.out) is not None:
            raise ParameterError(
                f"out = {self.out}: holds a complete recording; give another --out, or --overwrite to replace it"
            )
        self._check_room()
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.done = 0

    def _check_room(self):
        """Refuse a recording larger than the free space where it goes, before any run."""
        needed = (self.frames + 1) * len(self.scene.diameters) * 2 * (4 if self.options.precision == "float32" else 8)
        place = next(p for p in (self.out.parent, *self.out.parent.parents) if p.exists())
        free = shutil.disk_usage(place).free
        if needed > free:
            raise ParameterError(
                f"duration = {self.options.duration!r} t_a: the recording needs {needed / 2**30:.3g} GiB, "
                f"{place} has {free / 2**30:.3g} GiB free"
            )

    def prepare(self, session):
        # a replay counts its own time: step 0, time 0 at the checkpoint
        wall_pressure = pressure(self.signal, self.scene.units.p_star, self.scene.units.time, self.t_a, 0, 0.0)
        if isinstance(wall_pressure, Expression):
            session.command("variable", "signal", "equal", wall_pressure)
            self.variables["pressure"] = "v_signal"
        session.include(deck_path("biaxial_setup.lmp"), **self.variables)
        if self.law_changed:
            drop_last_step(session)
        session.command("reset_timestep", 0, "time", 0.0)
        self.positions = session.gather("x", 3)[:, :2]
        self.diameters = 2.0 * session.gather("radius", 1)[:, 0]  # as recorded, the grown grain's too
        self.source_grain = None  # the ID of the grain that grows (signal radius)
        if self.signal.kind == "radius" and self.signal.amplitude != 0.0:
            grain = centre_source_grain(self.positions, 0.5 * self.diameters, self.entry["walls"])
            self.source_grain = grain + 1
            grown, mass = self.diameters[grain] * (1.0 + self.signal.amplitude), session.gather("rmass", 1)[grain, 0]
            # only the size changes: the grain keeps its mass
            session.commands(("set", "atom", grain + 1, "diameter", grown), ("set", "atom", grain + 1, "mass", mass))
            self.diameters[grain] = grown
        # no thermo output: its pair virial would be computed at every count
        session.commands(
            ("thermo", 0),
            ("variable", "kinetic_energy", "equal", Expression("f_integrate")),
            ("fix", "frames", "all", "record/velocities", self.every, self.block),
            ("fix", "scalars", "all", "record/scalars", self.every, self.block, *SCALAR_SOURCES),
            ("fix", "counts", "all", "record/scalars", self.count_every, self.count_rows, *COUNT_SOURCES),
        )
        session.run(0)

    def attributes(self, session):
        return {
            "scene": self.scene.to_toml(),
            "signal": asdict(self.signal),
            "checkpoint": self.entry["name"],
            "checkpoint_choice": self.entry.get("choice", "by name"),
            "strain_yy": self.entry["strain_yy"],
            "mode": read_series(self.run / SERIES)[1]["mode"],
            "t_a": self.t_a,
            "record_interval": self.every * self.variables["dt"] / self.t_a,
            "record_interval_requested": self.options.record_interval,
            "sliding_interval": self.count_every * self.variables["dt"] / self.t_a,
            "duration": self.options.duration,
            "precision": self.options.precision,
            "mu": self.variables["mu"],
            "lammps_version": session.version,
            "request": self.request,
            **({"source_grain": self.source_grain} if self.source_grain else {}),
        }

    @contextlib.contextmanager
    def writers(self, session):
        """(the recording on rank 0, None elsewhere; this rank's FrameWriter), with frame 0
        handed to them. Rank 0 writes the scalars in the background while LAMMPS runs the
        next block; every rank writes its share of the velocities at the same time."""
        recording = None
        if session.writer:
            recording = Recording(
                self.out,
                self.positions,
                self.diameters,
                self.options.precision,
                self.attributes(session),
                frames=self.frames + 1,
                background=True,
            )
        self.n_grains = session.lmp.get_natoms()
        first, count = id_range(self.n_grains, session.comm.Get_rank(), session.comm.Get_size())
        frame_writer = open_frame_writer(session, recording, first)
        try:
            walls = wall_state(session, "walls")["right"]
            frame_writer.write(session.gather("v", 3)[None, first : first + count, :2])
            # rank 0: the scalars of the frames last handed to the writers, appended once
            # every rank has written those frames (the rows of `time` say what is in the file)
            kinetic = session.lmp.extract_variable("kinetic_energy")
            self.handed = dict(zip(SCALARS, (0.0, kinetic, walls["position"], walls["velocity"], walls["force"])))
            if recording is not None:
                counts = sliding_counts(session, "sliding")
                recording.append_sliding(0.0, counts["sliding_contacts"], counts["contacts"])
            yield recording, frame_writer
        finally:
            frame_writer.close()

    def one_block(self, session, recording, frame_writer):
        m = min(self.block, self.frames - self.done)
        session.run(m * self.every, pre=False)
        frame_writer.wait()
        session.barrier()  # every rank's frames of the blocks before are in the file
        # this rank's share of the grains by ID, frame after frame; fix record/velocities takes
        # the next block into its other array, so the writer can write this one meanwhile
        frame_writer.write(session.local_view("frames").reshape(self.block, -1, 2)[:m])
        self.done += m
        if recording is None:
            return
        every, count_every, dt = self.every, self.count_every, self.variables["dt"]
        steps = every * np.arange(self.done - m + 1, self.done + 1)
        # row k holds step (k + 1) N modulo the M rows (fix record/scalars)
        kinetic, position, velocity, force = session.fix_rows("scalars")[:m].T
        counted = np.arange((steps[0] - every) // count_every + 1, steps[-1] // count_every + 1) * count_every
        sliding, contacts = session.fix_rows("counts")[(counted // count_every - 1) % self.count_rows].T
        recording.append(None, **self.handed)
        self.handed = dict(
            time=steps * dt,
            kinetic_energy=kinetic,
            right_wall_position=position,
            right_wall_velocity=velocity,
            right_wall_force=force,
        )
        recording.append_sliding(counted * dt, sliding, contacts)

    def conclude(self, session, recording):
        session.barrier()  # every rank's frames are in the file
        if recording is not None:
            recording.append(None, **self.handed)
            recording.finish()
