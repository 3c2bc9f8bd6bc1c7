"""2D disks in LAMMPS: a data file of grains and the commands that make them disks.

LAMMPS's `atom_style sphere` holds disks when `dimension 2`; the mass must be
set with `density/disc` (area density) and the integrator must give a disk the
moment of inertia m r^2 / 2 (the plugin's `nve/disk`, or `nve/sphere disc`).
"""

import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..model.units import ContactLaw
from .contact import pair_commands
from .decks import deck_commands
from .session import Session


def _exact(value):
    return repr(float(value))  # shortest string that reads back to the same double


def write_data(path, box, positions, diameters, velocities=None, omegas=None, types=None):
    """Write disks to a LAMMPS data file (atom_style sphere), exactly (17 digits).

    box: ((xlo, xhi), (ylo, yhi)); positions, velocities: (N, 2); omegas: (N,).
    """
    positions = np.asarray(positions, dtype=float)
    n = len(positions)
    diameters = np.broadcast_to(np.asarray(diameters, dtype=float), (n,))
    types = np.ones(n, dtype=int) if types is None else np.asarray(types, dtype=int)
    ids = np.arange(1, n + 1)
    (xlo, xhi), (ylo, yhi) = box
    lines = [
        "granacoustics disks",
        "",
        f"{n} atoms",
        f"{types.max()} atom types",
        f"{_exact(xlo)} {_exact(xhi)} xlo xhi",
        f"{_exact(ylo)} {_exact(yhi)} ylo yhi",
        "-0.5 0.5 zlo zhi",
        "",
        "Atoms # sphere",
        "",
    ]
    # the density column is overwritten by `set ... density/disc`
    lines += [
        f"{i} {t} {_exact(d)} 1 {_exact(x)} {_exact(y)} 0" for i, t, d, (x, y) in zip(ids, types, diameters, positions)
    ]
    if velocities is not None or omegas is not None:
        v = np.zeros((n, 2)) if velocities is None else np.asarray(velocities, dtype=float)
        w = np.zeros(n) if omegas is None else np.asarray(omegas, dtype=float)
        lines += ["", "Velocities", ""]
        lines += [f"{i} {_exact(vx)} {_exact(vy)} 0 0 0 {_exact(wz)}" for i, (vx, vy), wz in zip(ids, v, w)]
    Path(path).write_text("\n".join(lines) + "\n")


def disk_commands(data_path, law: ContactLaw, skin, density=1.0, periodic=(True, True), binned=True):
    """Commands that read disks and give them the contact law (no integrator).

    binned=False builds neighbour lists by all pairs (nsq): for a handful of
    disks of very different sizes, where bins would not fit the box.
    """
    bx, by = ("p" if p else "f" for p in periodic)
    return (
        ("units", "lj"),
        ("dimension", 2),
        ("atom_style", "sphere"),
        ("atom_modify", "map", "array"),
        ("boundary", bx, by, "p"),
        ("comm_modify", "vel", "yes"),
        ("read_data", Path(data_path)),
        ("set", "group", "all", "density/disc", density),
        *pair_commands(law),
        ("neighbor", skin, "bin" if binned else "nsq"),
        ("neigh_modify", "delay", 0, "every", 1, "check", "yes"),
        ("timestep", law.timestep),
    )


def integrate_commands(group="all", rotation=True, disc=True):
    """Velocity Verlet for disks in the plane (lammps_inputs/integrate.lmp: fix nve/disk);
    for a test rig, LAMMPS's own: rotation=False keeps omega = 0 (pure sliding) and
    disc=False gives the disks a sphere's inertia (only to show the difference)."""
    if rotation and disc:
        return tuple((*c[:2], group, *c[3:]) for c in deck_commands("integrate.lmp"))
    style = ("nve",) if not rotation else ("nve/sphere", "disc") if disc else ("nve/sphere",)
    return (
        ("fix", "integrate", group, *style),
        ("fix", "plane", group, "enforce2d"),
    )


@contextmanager
def disk_scene(positions, diameters, box, law, periodic=(True, True), velocities=None, omegas=None, binned=True):
    """A Session holding the given disks with the contact law, not yet integrated."""
    with tempfile.TemporaryDirectory(prefix="granacoustics-") as tmp:
        data = Path(tmp) / "disks.data"
        write_data(data, box, positions, diameters, velocities=velocities, omegas=omegas)
        with Session() as session:
            skin = 0.3 * float(np.min(diameters))
            session.commands(*disk_commands(data, law, skin, periodic=periodic, binned=binned))
            yield session


def sample(session, n_samples, every, read):
    """Run `every` steps n_samples times; after each run, `read(session)`; stack the results."""
    rows = []
    session.run(0)  # set up forces and neighbour lists once
    for _ in range(n_samples):
        session.run(every, pre=False)
        rows.append(read(session))
    return np.array(rows)
