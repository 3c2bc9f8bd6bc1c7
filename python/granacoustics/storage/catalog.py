"""The checkpoint catalog of a run directory: one JSON file, rewritten atomically.

Each entry: name, file, strain (eps_yy, eps_xx), time, step, sha256 of the file,
contacts and sliding contacts M_s at the checkpoint.
"""

import fcntl
import hashlib
import json
import os
import secrets
from contextlib import contextmanager
from pathlib import Path

from ..errors import ParameterError

CATALOG = "catalog.json"


def write_atomically(path, write, commit=True, collective=False):
    """Write through a temporary file in the same directory, then rename over `path`:
    a reader, or a crash, sees the old file or the new one, never half of one.

    The temporary file's name is this process's own (two processes writing one path do
    not write into each other's file) and ends in .tmp. collective=True: `write` is a
    collective LAMMPS write_restart, for which every rank names the same file
    (`path`.tmp); commit=False: only take part in it (a rank that does not write files),
    the writing rank renames."""
    path = Path(path)
    suffix = "" if collective else f".{os.getpid()}-{secrets.token_hex(4)}"
    tmp = path.with_name(f"{path.name}{suffix}.tmp")
    try:
        write(tmp)
        if not commit:
            return
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if not collective:
            tmp.unlink(missing_ok=True)
        raise


def write_json_atomically(path, value):
    """`value` as indented JSON into `path`, whole (write_atomically)."""
    write_atomically(path, lambda tmp: tmp.write_text(json.dumps(value, indent=1)))


def sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


STATES = "states.json"


@contextmanager
def _locked(path):
    """An exclusive lock beside `path`: processes adding to one catalog take turns."""
    with open(path.with_name(path.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


WRITER_LOCK = ".writer.lock"


@contextmanager
def writer_lock(directory, what):
    """Hold the run directory's writer lock while `what` writes into it: a second process
    that would write the same run at the same time gets a ParameterError naming the first,
    instead of a clash inside HDF5 or the catalog. The lock goes with the process."""
    path = Path(directory) / WRITER_LOCK
    with open(path, "a+") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.seek(0)
            holder = lock.read().strip() or "another process"
            raise ParameterError(f"{directory}: {holder} is writing this run; wait for it, or stop it") from None
        lock.seek(0)
        lock.truncate()
        lock.write(f"{what} (pid {os.getpid()})")
        lock.flush()
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _read_entries(path):
    """The entries of a catalog file ([] if there is none); a file that is not one is refused
    with what rebuilds it."""
    if not path.exists():
        return []
    try:
        entries = json.loads(path.read_text())["checkpoints"]
        if isinstance(entries, list) and all(isinstance(e, dict) and "name" in e for e in entries):
            return entries
        problem = "its entries are not named"
    except (ValueError, KeyError, TypeError) as err:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        problem = f"{type(err).__name__}: {err}"
    if path.name == CATALOG:
        remedy = f"rebuild it from the checkpoints with `granacoustics catalog --run {path.parent} --rebuild`"
    else:
        remedy = f"its files are in {path.parent / path.stem}/; move it aside and make the states again"
    raise ParameterError(f"{path}: not a readable catalog ({problem}); {remedy}")


def intact(directory, entry):
    """Whether the file of a catalog entry is there and is the file that was catalogued."""
    path = Path(directory) / entry["file"]
    return path.is_file() and sha256(path) == entry["sha256"]


class Catalog:
    """The entries of `directory/catalog.json` (checkpoints, in order of strain), or of
    another catalog file of the run (states.json: states made from checkpoints)."""

    def __init__(self, directory, filename=CATALOG, writer=True):
        self.path = Path(directory) / filename
        self.writer = writer  # false on MPI ranks that keep the entries but write no file
        self.entries = _read_entries(self.path)

    def add(self, entry):
        if not self.writer:
            self.entries.append(entry)
            return
        # read again under the lock: states made side by side each add to the same file
        with _locked(self.path):
            self.entries = _read_entries(self.path)
            self.entries.append(entry)
            self._write()

    def replace(self, entries):
        """Rewrite the catalog with `entries` (a rebuilt catalog, one cut back to a checkpoint)."""
        self.entries = list(entries)
        if self.writer:
            with _locked(self.path):
                self._write()

    def set_aside_uncatalogued(self, folder="checkpoints"):
        """Move the files of `folder` that no entry names into folder/superseded/K/ (K the
        first free number): new entries of the same names never replace them. Returns
        where they went, or None."""
        named = {Path(entry["file"]).name for entry in self.entries}
        others = [p for p in sorted((self.path.parent / folder).glob("*.restart")) if p.name not in named]
        if not self.writer or not others:
            return None
        k = 1
        while (place := self.path.parent / folder / "superseded" / str(k)).exists():
            k += 1
        place.mkdir(parents=True)
        for path in others:
            path.rename(place / path.name)
        return place

    def _write(self):
        text = json.dumps({"checkpoints": self.entries}, indent=1)
        write_atomically(self.path, lambda tmp: tmp.write_text(text))

    @property
    def last(self):
        return self.entries[-1] if self.entries else None

    def pace(self):
        """(steps, CPU seconds) of the checkpoints that timed themselves (runs.biaxial: the
        steps since the previous checkpoint or set-up of the same process, and the process's
        CPU time they took), over any number of resumptions; (0, 0.0) for a catalog from
        before it."""
        timed = [entry["timing"] for entry in self.entries if "cpu_seconds" in entry.get("timing", {})]
        return sum(t["steps"] for t in timed), float(sum(t["cpu_seconds"] for t in timed))

    def find(self, name):
        """The entry of the given name (by strain: runs.states.quiet_checkpoint)."""
        for entry in self.entries:
            if entry["name"] == name:
                return entry
        names = [e["name"] for e in self.entries]
        listed = f"{names[0]} .. {names[-1]}" if len(names) > 3 else ", ".join(names) or "none"
        raise ParameterError(f"no checkpoint named {name!r} in {self.path} (it has {listed})")

    def verify(self, entry, remedy="choose it, or an earlier one"):
        """The path of the entry's file; raise, naming it and the last intact entry before
        it (with `remedy`, what to do with that one, `{name}` its name), if the file is
        missing or is not the file that was catalogued."""
        path = self.path.parent / entry["file"]
        if intact(self.path.parent, entry):
            return path
        names = [e["name"] for e in self.entries]
        if entry["name"] not in names:  # the packing of a run
            raise ParameterError(f"{entry['name']} ({path}) is missing or changed since the run was made from it")
        before = self.entries[: names.index(entry["name"])]
        good = next((e for e in reversed(before) if intact(self.path.parent, e)), None)
        offer = "no entry before it is intact"
        if good is not None:
            offer = f"the last intact one before it is {good['name']} (strain {good['strain_yy']:.6g}): "
            offer += remedy.format(name=good["name"])
        raise ParameterError(f"{entry['name']} ({path}) is missing or changed since it was catalogued; {offer}")
