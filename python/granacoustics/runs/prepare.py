"""Prepare a dense packing (paper Sec. 2.1): a granular gas compressed by two walls.

Left and bottom walls fixed, right and top walls mobile (mass M*/100) under the
pressure p*; grains frictionless; a weak gravity along the diagonal pushes the
rattlers onto the skeleton; a viscous drag (a preparation device, gone from
the final state) speeds up the settling. The packing is at rest when its
kinetic energy, walls included, is below `kinetic_threshold` times the kinetic
energy of the affine motion the biaxial test will impose, 1/2 M* (rate L)^2 / 3:
what motion remains is then smaller than the motion the test itself causes.
"""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..engine.disks import disk_commands, integrate_commands, write_data
from ..engine.memory import check_run_memory
from ..engine.session import Session
from ..engine.tokens import check_lammps_path
from ..engine.walls import SIDES, Wall, wall_fix_command, wall_state
from ..errors import ParameterError
from ..model.scene import SCENE_FILE
from ..model.units import contact_law, disk_kinetic_energy
from ..storage.catalog import sha256, write_atomically, write_json_atomically
from .progress import Progress

PACKING = "packing.restart"
SUMMARY = "packing.json"


def gas_positions(diameters, gas_fraction, seed):
    """Non-overlapping disks on a jittered square grid at the given packing fraction.

    Returns positions (N, 2) and the side (width, height) of the box they fill.
    """
    n = len(diameters)
    columns = math.ceil(math.sqrt(n))
    rows = math.ceil(n / columns)
    area = np.sum(np.pi * diameters**2 / 4)
    spacing = max(1.001 * diameters.max(), math.sqrt(area / gas_fraction / (columns * rows)))
    rng = np.random.default_rng(seed)
    sites = rng.permutation(columns * rows)[:n]
    centres = spacing * (np.column_stack([sites % columns, sites // columns]) + 0.5)
    # each disk moves within its own cell: no two overlap
    room = 0.5 * (spacing - diameters)[:, None]
    positions = centres + rng.uniform(-1.0, 1.0, size=(n, 2)) * room
    return positions, (columns * spacing, rows * spacing)


def scene_walls(scene, positions, top_motion):
    """The four walls of a scene: left and bottom fixed, right under pressure,
    top as given ("pressure" or a velocity); absorbing sides soft and damped."""
    pressure = dict(motion="pressure", value=scene.units.p_star, mass=scene.wall_mass)
    top = pressure if top_motion == "pressure" else dict(motion="velocity", value=float(top_motion))
    motions = {"left": {}, "bottom": {}, "right": pressure, "top": top}
    return [Wall(side, positions[side], *scene.wall_contact(side), **motions[side]) for side in SIDES]


def kinetic_threshold(scene, side):
    """Kinetic energy below which the packing counts as motionless (module docstring)."""
    affine = 0.5 * scene.units.m_star * (scene.biaxial.strain_rate * side) ** 2 / 3.0
    return scene.prepare.kinetic_threshold * affine


def kinetic_energy(session, masses, diameters, wall_mass):
    """Translation and rotation of the disks, plus the walls' motion."""
    walls = wall_state(session, "walls")
    moving = sum(0.5 * wall_mass * walls[s]["velocity"] ** 2 for s in ("right", "top"))
    grains = disk_kinetic_energy(masses, diameters, session.gather("v", 3)[:, :2], session.gather("omega", 3)[:, 2])
    return grains + moving


def summary(session, diameters):
    """Packing fraction, mean coordination and rattlers of the packing in `session`."""
    walls = wall_state(session, "walls")
    width = walls["right"]["position"] - walls["left"]["position"]
    height = walls["top"]["position"] - walls["bottom"]["position"]
    x = session.gather("x", 3)[:, :2]
    radius = diameters / 2
    session.command("compute", "touching", "all", "contact/atom")
    session.run(0)
    grain_contacts = session.gather_compute("touching")[:, 0]
    wall_contacts = (
        (x[:, 0] - walls["left"]["position"] < radius).astype(int)
        + (walls["right"]["position"] - x[:, 0] < radius)
        + (x[:, 1] - walls["bottom"]["position"] < radius)
        + (walls["top"]["position"] - x[:, 1] < radius)
    )
    coordination = grain_contacts + wall_contacts
    # frictionless disks need d + 1 = 3 contacts to be held: fewer is a rattler
    rattlers = coordination < 3
    return {
        "grains": len(x),
        "width": width,
        "height": height,
        "packing_fraction": float(np.sum(np.pi * radius**2) / (width * height)),
        "mean_coordination": float(np.mean(coordination)),
        "mean_coordination_without_rattlers": float(np.mean(coordination[~rattlers])),
        "rattler_fraction": float(np.mean(rattlers)),
        "walls": {side: walls[side]["position"] for side in SIDES},
    }


def prepare(scene, directory, quiet=False):
    """Make the packing of `scene` in `directory`; returns the summary dict. A directory
    that holds a packing already is refused: runs made from it refer to it; so is one that
    holds another scene's scene.toml (the user's own, which the packing's would replace)."""
    directory = Path(directory)
    check_lammps_path("out", directory)
    if (directory / SUMMARY).exists():
        raise ParameterError(
            f"out = {directory}: holds a packing already, which runs may be made from; prepare into another directory"
        )
    # a stopped prepare of this scene left its own; any other is the user's, kept
    saved = directory / SCENE_FILE
    if saved.exists() and saved.read_text() != scene.to_toml():
        raise ParameterError(
            f"out = {directory}: holds a scene.toml of another scene, which a prepare would write over; "
            "prepare into another directory"
        )
    check_run_memory(scene.grains.n_grains)
    directory.mkdir(parents=True, exist_ok=True)
    frictionless = contact_law(construction_contact(scene.contact), scene.masses, scene.units)
    data = directory / "gas.data"
    with Session() as session:
        # under mpirun every rank runs this; rank 0 writes the files
        walls = _gas(scene, data, session)
        session.commands(
            *disk_commands(data, frictionless, 0.3 * float(scene.diameters.mean()), periodic=(False, False)),
            *integrate_commands(),
            wall_fix_command("walls", "all", walls),
            ("fix", "calm", "all", "viscous", scene.prepare.damping * float(scene.masses.mean())),
            # the gas shrinks towards the fixed walls: under mpirun, keep the grains per rank even
            ("fix", "balance", "all", "balance", 1000, 1.05, "shift", "xy", 10, 1.02),
        )
        settle = Settling(scene, session, frictionless.timestep, quiet)
        if scene.prepare.gravity > 0.0:
            session.command("fix", "gravity", "all", "gravity", scene.prepare.gravity, "vector", -1.0, -1.0, 0.0)
        settle("compressed under gravity")
        if scene.prepare.gravity > 0.0:
            session.command("unfix", "gravity")
            settle("gravity removed")
        session.command("unfix", "calm")
        session.run(0)
        settle.progress.close()
        write_atomically(directory / PACKING, session.write_restart, commit=session.writer, collective=True)
        result = summary(session, scene.diameters)
        result.update(restart=PACKING, sha256=None, settle_time=settle.checks * scene.prepare.check_interval)
        if session.writer:
            data.unlink()
            result["sha256"] = sha256(directory / PACKING)
            write_atomically(saved, lambda tmp: tmp.write_text(scene.to_toml()))
            # last: the summary says the packing is done (a prepare stopped before it starts again)
            write_json_atomically(directory / SUMMARY, result)
        session.barrier()  # the files are complete before any rank returns
    return result


def construction_contact(contact):
    """The contact law a packing is made with: the scene's without friction (mu = 0), where no
    contact carries a tangential force. Under slip activation (Eq. 13) a spring beyond the
    cap relaxes over its time instead of at once, which at mu = 0 would be friction that
    fades over tau: the packing is made with the paper's rule instead, so that it is the
    packing of the same seed under the paper's model."""
    if contact.slip_rule == "activation":
        return replace(contact, mu=0.0, slip_rule="paper", slip_time=0.0)
    return replace(contact, mu=0.0)


def _gas(scene, data, session):
    """The granular gas in a data file (written by rank 0), in a box with room around
    the walls; returns the walls that compress it."""
    diameters = scene.diameters
    positions, (width, height) = gas_positions(diameters, scene.prepare.gas_fraction, scene.grains.seed)
    rng = np.random.default_rng(scene.grains.seed + 1)
    velocities = 0.1 * math.sqrt(scene.units.p_star / scene.units.rho_star) * rng.normal(size=positions.shape)
    margin = 0.1 * max(width, height)
    if session.writer:
        box = ((-margin, width + margin), (-margin, height + margin))
        write_data(data, box, positions, diameters, velocities=velocities)
    session.barrier()
    return scene_walls(scene, {"left": 0.0, "bottom": 0.0, "right": width, "top": height}, "pressure")


class Settling:
    """Runs the packing until it is at rest (its kinetic energy, walls included, below
    kinetic_threshold), checked every prepare.check_interval, for prepare.max_time at most
    over all stages."""

    def __init__(self, scene, session, timestep, quiet):
        self.scene, self.session = scene, session
        self.check_steps = max(1, round(scene.prepare.check_interval / timestep))
        self.max_checks = math.ceil(scene.prepare.max_time / scene.prepare.check_interval)
        self.threshold = kinetic_threshold(scene, math.sqrt(np.sum(np.pi * scene.diameters**2 / 4) / 0.84))
        self.checks = 0
        self.progress = Progress(
            self.max_checks * scene.prepare.check_interval, "t*", "prepare", quiet, show=session.writer
        )

    def __call__(self, stage):
        scene, session = self.scene, self.session
        session.run(0)
        while True:
            session.run(self.check_steps, pre=False)
            self.checks += 1
            energy = kinetic_energy(session, scene.masses, scene.diameters, scene.wall_mass)
            if not math.isfinite(energy):
                raise ParameterError(
                    f"{stage}: the packing went unstable (E_kin = {energy!r}); lower contact.timestep_fraction"
                )
            self.progress.update(self.checks * scene.prepare.check_interval, E_kin=f"{energy:.2e}")
            if energy < self.threshold:
                self.progress.note(f"{stage}: at rest, E_kin = {energy:.3g} < {self.threshold:.3g}")
                return
            if self.checks >= self.max_checks:
                raise ParameterError(
                    f"prepare.max_time = {scene.prepare.max_time!r}: the packing is not at rest after it "
                    f"(E_kin = {energy:.3g}, threshold {self.threshold:.3g}); raise it or prepare.damping"
                )
