"""Recordings for other viewers: a LAMMPS text dump (OVITO, ParaView's
LAMMPS reader) or extended XYZ (OVITO, ASE), one snapshot per frame, each grain a row
of id, type = 1, x, y, z = 0, radius, vx, vy, vz = 0 and, with a reference, the perturbation
dvx, dvy (the replay minus its reference). A recording holds the grains' positions at
the replay's start (they move by far less than a diameter during it), so every
snapshot has those. Units are the recording's: L*, t*. (A checkpoint's grains, which
need LAMMPS to be read, are exported by runs.snapshot.)"""

import io
import os
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count
from .recording import RecordingFrames

FORMATS = ("dump", "xyz")
COLUMNS = ("id", "type", "x", "y", "z", "radius", "vx", "vy", "vz")
PERTURBATION = ("dvx", "dvy")


def snapshot_rows(positions, diameters, velocity, perturbation=None):
    """(N, 9) or (N, 11) rows of COLUMNS (+ PERTURBATION) from positions (N, 2),
    diameters (N,), velocity (N, 2) and the perturbed velocity (N, 2)."""
    n = len(positions)
    zeros = np.zeros(n)
    columns = [np.arange(1, n + 1), np.ones(n), positions[:, 0], positions[:, 1], zeros, 0.5 * diameters]
    columns += [velocity[:, 0], velocity[:, 1], zeros]
    if perturbation is not None:
        columns += [perturbation[:, 0], perturbation[:, 1]]
    return np.column_stack(columns)


def grain_box(positions, diameters):
    """((xlo, xhi), (ylo, yhi)): the smallest box holding every disk."""
    radius = 0.5 * diameters
    return tuple((float((positions[:, k] - radius).min()), float((positions[:, k] + radius).max())) for k in (0, 1))


def _rows_text(rows):
    text = io.StringIO()
    # id and type as integers, every value to round trip
    np.savetxt(text, rows, fmt=["%d", "%d"] + ["%.17g"] * (rows.shape[1] - 2))
    return text.getvalue()


def dump_snapshot(step, time, box, rows, names):
    """One snapshot of a LAMMPS text dump (`ITEM: TIME` as `dump_modify time yes` writes it)."""
    (xlo, xhi), (ylo, yhi) = box
    head = (
        f"ITEM: TIMESTEP\n{step}\nITEM: TIME\n{time!r}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n"
        f"ITEM: BOX BOUNDS ff ff pp\n{xlo!r} {xhi!r}\n{ylo!r} {yhi!r}\n-0.5 0.5\n"
        f"ITEM: ATOMS {' '.join(names)}\n"
    )
    return head + _rows_text(rows)


def xyz_snapshot(time, box, rows, names):
    """One frame of extended XYZ: species X (a disk: ASE's dummy element) for every grain, pos, radius, velo,
    and the perturbation if the rows have it; the box as the Lattice, at its origin."""
    (xlo, xhi), (ylo, yhi) = box
    properties = "species:S:1:pos:R:3:radius:R:1:velo:R:3" + (":perturbation:R:2" if len(names) > len(COLUMNS) else "")
    head = (
        f"{len(rows)}\n"
        f'Lattice="{xhi - xlo!r} 0.0 0.0 0.0 {yhi - ylo!r} 0.0 0.0 0.0 1.0" Origin="{xlo!r} {ylo!r} -0.5" '
        f'Properties={properties} Time={time!r} pbc="F F F"\n'
    )
    text = io.StringIO()
    np.savetxt(text, rows[:, 2:], fmt="%.17g")  # no id or type: the species and the line's place
    return head + "".join(f"X {line}\n" for line in text.getvalue().splitlines())


def output_file(out, overwrite):
    """`out` as a Path where a new file can go, checked before anything is computed: not a
    directory, not an existing file unless `overwrite`, in a directory that exists and
    that this process may write into."""
    out = Path(out)
    if out.is_dir():
        raise ParameterError(f"out = {out}: is a directory; give the file's name")
    if out.exists() and not overwrite:
        raise ParameterError(f"out = {out}: exists; give another name, or --overwrite to replace it")
    if not out.parent.is_dir():
        raise ParameterError(f"out = {out}: its directory {out.parent} does not exist")
    if not os.access(out.parent, os.W_OK):
        raise ParameterError(f"out = {out}: its directory {out.parent} is not writable")
    return out


def export_target(out, fmt, overwrite):
    """`out` as a Path (output_file), once the format is known."""
    if fmt not in FORMATS:
        raise ParameterError(f"format = {fmt!r}: must be one of {', '.join(FORMATS)}")
    return output_file(out, overwrite)


def write_snapshots(out, snapshots):
    """The snapshots into `out` through a temporary file: a stopped export leaves no half file."""
    partial = out.with_name(out.name + ".partial")
    with open(partial, "w") as f:
        for text in snapshots:
            f.write(text)
    os.replace(partial, out)
    return out


def export_recording(path, out, fmt="dump", reference=None, every=1, overwrite=False, progress=None):
    """Every `every`-th frame of a recording into `out` (FORMATS); with a reference
    recording, also the perturbation. progress: called with the frames written so far."""
    out = export_target(out, fmt, overwrite)
    every = check_count("every", every, low=1)
    names = COLUMNS + (PERTURBATION if reference is not None else ())
    with RecordingFrames(path) as replay:
        base = RecordingFrames(reference) if reference is not None else None
        try:
            if base is not None and (base.frames != replay.frames or len(base.diameters) != len(replay.diameters)):
                raise ParameterError(
                    f"reference = {reference}: {base.frames} frames of {len(base.diameters)} grains, the "
                    f"recording {replay.frames} of {len(replay.diameters)}"
                )
            box = grain_box(replay.positions, replay.diameters)

            def snapshots():
                for done, k in enumerate(range(0, replay.frames, every)):
                    velocity = replay.velocity(k)
                    perturbation = velocity - base.velocity(k) if base is not None else None
                    rows = snapshot_rows(replay.positions, replay.diameters, velocity, perturbation)
                    time = float(replay.time[k])
                    yield (
                        dump_snapshot(k, time, box, rows, names)
                        if fmt == "dump"
                        else xyz_snapshot(time, box, rows, names)
                    )
                    if progress is not None:
                        progress(done + 1)

            return write_snapshots(out, snapshots())
        finally:
            if base is not None:
                base.close()
