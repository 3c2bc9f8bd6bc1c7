"""Velocity recordings of replays in HDF5 (paper Sec. 2.3): every grain's velocity
every record interval, with M_s, E and the right wall; written as they go.

The file says whether it is complete (attribute `complete`), so a replay that
was killed leaves a readable file that says it is not. The frames written are
as many as the rows of `time`: a recording that knows how many frames it will
hold lays the velocities out contiguously (cheaper to write than chunks), and
the rows after the last written one are not data.
Such a recording's velocities can be written by every MPI rank at once, each
its own grains (FrameWriter), straight into the dataset's bytes.
"""

import json
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import numpy as np

from ..errors import ParameterError

PRECISIONS = {"float64": "f8", "float32": "f4"}
SCALARS = ("time", "kinetic_energy", "right_wall_position", "right_wall_velocity", "right_wall_force")
# counted less often than the frames are taken (a count costs a pass over all contacts)
SLIDING = ("sliding_time", "sliding_contacts", "contacts")
CHUNK_BYTES = 1 << 20  # frames per HDF5 chunk: about a megabyte, whatever the grain count
UNITS = {
    "time": "t*",
    "sliding_time": "t*",
    "velocity": "L*/t*",
    "kinetic_energy": "E*",
    "right_wall_position": "L*",
    "right_wall_velocity": "L*/t*",
    "right_wall_force": "p* L*",
    "initial_positions": "L*",
    "diameters": "L*",
}


class Recording:
    """background: appends are written by a thread of their own, in order, while the
    caller goes on (a replay's LAMMPS runs the next block meanwhile: the ctypes call
    releases the GIL); a failed write is raised at the next append or at finish."""

    def __init__(self, path, positions, diameters, precision="float64", attributes=None, frames=None, background=False):
        if precision not in PRECISIONS:
            raise ValueError(f"precision = {precision!r}: must be one of {', '.join(PRECISIONS)}")
        n = len(positions)
        dtype = np.dtype(PRECISIONS[precision])
        self.file = h5py.File(path, "w")
        self.file.attrs["complete"] = False
        for key, value in (attributes or {}).items():
            self.file.attrs[key] = value if isinstance(value, (str, int, float)) else json.dumps(value)
        self.file["initial_positions"] = np.asarray(positions, dtype="f8")
        self.file["diameters"] = np.asarray(diameters, dtype="f8")
        if frames is None:
            frames_per_chunk = max(1, CHUNK_BYTES // (2 * n * dtype.itemsize))
            velocity = self.file.create_dataset(
                "velocity", shape=(0, n, 2), maxshape=(None, n, 2), chunks=(frames_per_chunk, n, 2), dtype=dtype
            )
        else:
            # its bytes are placed now and never filled, so that FrameWriters can write them
            # while this file is open: no HDF5 call touches them again
            layout = h5py.h5p.create(h5py.h5p.DATASET_CREATE)
            layout.set_alloc_time(h5py.h5d.ALLOC_TIME_EARLY)
            layout.set_fill_time(h5py.h5d.FILL_TIME_NEVER)
            velocity = self.file.create_dataset("velocity", shape=(frames, n, 2), dtype=dtype, dcpl=layout)
        # handles kept: looking a dataset up by name costs more than writing a block of frames
        self.datasets = {"velocity": velocity}
        for name in SCALARS + SLIDING:
            self.datasets[name] = self.file.create_dataset(
                name, shape=(0,), maxshape=(None,), chunks=(1024,), dtype="f8"
            )
        for name, unit in UNITS.items():
            self.file[name].attrs["units"] = unit
        self.file.flush()
        self.writes = ThreadPoolExecutor(max_workers=1) if background else None
        self.pending = []

    def _submit(self, write, *args, **kwargs):
        if self.writes is None:
            return write(*args, **kwargs)
        for done in [f for f in self.pending if f.done()]:
            self.pending.remove(done)
            done.result()
        self.pending.append(self.writes.submit(write, *args, **kwargs))

    @property
    def velocity_place(self):
        """(byte offset in the file, shape, dtype) of a laid-out recording's velocities:
        what FrameWriters need."""
        velocity = self.datasets["velocity"]
        if velocity.maxshape[0] is None:
            raise ValueError("a growing recording (frames=None) has no fixed place for its velocities")
        return velocity.id.get_offset(), velocity.shape, velocity.dtype.str

    def append(self, velocity, **scalars):
        """Frames: velocity (frames, N, 2), each scalar (frames,); or one frame, (N, 2) and numbers;
        velocity None: the frames' velocities were written by FrameWriters (append their
        scalars once every writer has finished them). The arrays must not change until
        written (background)."""
        self._submit(self._append, velocity, **scalars)

    def append_sliding(self, times, sliding, contacts):
        """Counts of sliding contacts M_s and of contacts, at their own times."""
        self._submit(self._append_sliding, times, sliding, contacts)

    def _append(self, velocity, **scalars):
        columns = [(name, np.atleast_1d(scalars[name])) for name in SCALARS]
        if velocity is not None:
            velocity = np.asarray(velocity)
            columns.insert(0, ("velocity", velocity if velocity.ndim == 3 else velocity[None]))
        k, m = len(self.datasets["time"]), len(columns[-1][1])
        for name, values in columns:
            if self.datasets[name].maxshape[0] is None:
                self.datasets[name].resize(k + m, axis=0)
            self.datasets[name][k : k + m] = values
        self.file.flush()

    def _append_sliding(self, times, sliding, contacts):
        for name, values in zip(SLIDING, (times, sliding, contacts)):
            values = np.atleast_1d(values)
            k = len(self.datasets[name])
            self.datasets[name].resize(k + len(values), axis=0)
            self.datasets[name][k:] = values
        self.file.flush()

    def finish(self):
        """Mark the recording complete once every write has succeeded; close it in any case."""
        try:
            if self.writes is not None:
                self.writes.shutdown(wait=True)
                for write in self.pending:
                    write.result()
            self.file.attrs["complete"] = True
        finally:
            self.file.close()


class FrameWriter:
    """One rank's share of a laid-out recording's velocities: grains `first` + 1 ..
    `first` + count by ID, written frame after frame straight into the dataset's bytes
    (Recording.velocity_place) by a thread of its own. Every rank of a replay writes its
    share at once: one rank writing them all holds the others up while it writes (writing
    a new file's pages costs CPU; docs/benchmarks.md)."""

    def __init__(self, path, place, first):
        self.offset, (self.frames_total, self.n, _), dtype = place
        self.dtype, self.first = np.dtype(dtype), first
        self.file = os.open(path, os.O_WRONLY)
        self.writes = ThreadPoolExecutor(max_workers=1)
        self.pending = None
        self.frames = 0  # frames handed over so far

    def write(self, velocity):
        """Frames (m, count, 2) of this share, after those written before; waits first
        for the previous ones (see wait)."""
        self.wait()
        velocity = np.ascontiguousarray(velocity, dtype=self.dtype)
        if self.frames + len(velocity) > self.frames_total or self.first + velocity.shape[1] > self.n:
            raise ValueError(
                f"frames {self.frames} + {len(velocity)} of grains {self.first} + "
                f"{velocity.shape[1]}: beyond the recording's {self.frames_total} x {self.n}"
            )
        self.pending = self.writes.submit(self._write, self.frames, velocity)
        self.frames += len(velocity)

    def _write(self, frame, velocity):
        row, start = 2 * self.dtype.itemsize * self.n, 2 * self.dtype.itemsize * self.first
        if velocity.shape[1] == self.n:  # whole frames (one rank): one stretch of the file
            pieces = [(velocity, self.offset + frame * row)]
        else:
            pieces = ((values, self.offset + (frame + k) * row + start) for k, values in enumerate(velocity))
        for values, position in pieces:
            data = memoryview(values).cast("B")
            while data:  # a regular file takes it all at once, but pwrite may take less
                written = os.pwrite(self.file, data, position)
                data, position = data[written:], position + written

    def wait(self):
        """Return once every frame handed over is in the file; raise a failed write's error."""
        if self.pending is not None:
            pending, self.pending = self.pending, None
            pending.result()

    def close(self):
        try:
            self.wait()
        finally:
            self.writes.shutdown(wait=True)
            os.close(self.file)


def completed_request(path):
    """What a complete recording was made for (its attribute `request`, JSON text; "" if it
    has none); None for a missing, unreadable or incomplete file."""
    try:
        with h5py.File(path, "r") as f:
            return str(f.attrs.get("request", "")) if f.attrs.get("complete", False) else None
    except (OSError, KeyError):
        return None


def read_recording(path):
    """Datasets and attributes of a recording; velocity as float64."""
    with h5py.File(path, "r") as f:
        data = {name: f[name][:] for name in f if name != "velocity"}
        data["velocity"] = f["velocity"][: len(data["time"])].astype("f8")
        attributes = dict(f.attrs)
    return data, attributes


class RecordingFrames:
    """A recording read one frame at a time (a movie or an export of a large packing
    holds one frame, not all of them): positions (N, 2) and diameters (N,) at the
    replay's start, time (frames,) in t*, attributes; velocity(k) is frame k's (N, 2).
    A context manager: the file is open inside `with`."""

    def __init__(self, path):
        self.path = Path(path)
        try:
            self.file = h5py.File(self.path, "r")
        except OSError as error:
            raise ParameterError(f"recording = {self.path}: not a readable recording (HDF5): {error}") from None
        try:
            self.attributes = dict(self.file.attrs)
            self.time = self.file["time"][:]
            self.positions = self.file["initial_positions"][:]
            self.diameters = self.file["diameters"][:]
            self.velocities = self.file["velocity"]
        except KeyError as error:
            self.file.close()
            raise ParameterError(f"recording = {self.path}: not a replay's recording ({error})") from None
        self.frames = len(self.time)

    def velocity(self, k):
        return self.velocities[k].astype("f8")

    def close(self):
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def find_reference(path):
    """The reference of a replay's recording: the complete recording beside it made with
    the same options and signal kind at amplitude 0 (a sweep's `*_+0.0.h5`); None if
    there is none."""
    path = Path(path)
    request = completed_request(path)
    if not request:
        return None
    mine = json.loads(request)
    for other in sorted(path.parent.glob("*.h5")):
        theirs = completed_request(other)
        if other == path or not theirs:
            continue
        theirs = json.loads(theirs)
        if theirs["options"] == mine["options"] and theirs["signal"] == {**mine["signal"], "amplitude": 0.0}:
            return other
    return None


def perturbed_velocity(replay, reference):
    """Replay minus reference: what the signal did to every grain (Sec. 2.3)."""
    return replay["velocity"] - reference["velocity"]


def read_dump_velocities(path):
    """(frames, N, 2) velocities of a LAMMPS text dump of `id vx vy` sorted by ID
    (what lammps_inputs/in.replay writes)."""
    frames = []
    with open(path) as f:
        lines = f.read().split("ITEM: TIMESTEP")[1:]
    for block in lines:
        rows = block.split("ITEM: ATOMS id vx vy")[1].split()
        frames.append(np.array(rows, dtype=float).reshape(-1, 3)[:, 1:])
    return np.array(frames)
