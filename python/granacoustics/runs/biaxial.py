"""The biaxial test (paper Sec. 2.1) with strain-indexed checkpoints.

LAMMPS steps (lammps_inputs/biaxial_setup.lmp, shared with the plain deck
in.biaxial); Python acts between `run` chunks of `every` steps: it measures the
strain by regression of the grains' displacements (strain.py), appends a row
of the time series, and every checkpoint_strain writes a checkpoint
atomically and enters it in the run's catalog.
"""

import contextlib
import json
import math
import os
import re
import time
from pathlib import Path

import numpy as np

from ..engine.contact import law_variables, sliding_counts
from ..engine.decks import deck_commands, deck_path
from ..engine.memory import check_run_memory
from ..engine.session import Session
from ..engine.tokens import check_lammps_path, token
from ..engine.walls import wall_state
from ..errors import ParameterError
from ..measure.strain import strain_increment
from ..model.scene import SCENE_FILE, load_run_scene, load_scene
from ..storage.catalog import CATALOG, Catalog, sha256, write_atomically, writer_lock
from ..storage.series import Series, read_attributes
from .prepare import SUMMARY
from .progress import Progress

SERIES = "series.h5"
COLUMNS = (
    "step",
    "time",
    "strain_yy",
    "strain_xx",
    "stress_xx_walls",
    "stress_yy_walls",
    "stress_xx_contacts",
    "stress_yy_contacts",
    "stress_xy_contacts",
    "contacts",
    "sliding_contacts",
    "kinetic_translation",
    "kinetic_rotation",
    "width",
    "height",
)
UNITS = {
    "time": "t*",
    "strain_yy": "1 (compression > 0)",
    "strain_xx": "1 (compression > 0)",
    "stress_xx_walls": "p*",
    "stress_yy_walls": "p*",
    "stress_xx_contacts": "p*",
    "stress_yy_contacts": "p*",
    "stress_xy_contacts": "p*",
    "kinetic_translation": "E*",
    "kinetic_rotation": "E*",
    "width": "L*",
    "height": "L*",
}


def strain_sign(mode):
    """+1 in compression (strain > 0, the top wall moving down), -1 in extension."""
    return 1.0 if mode == "compression" else -1.0


def record_steps(scene):
    """Steps between two rows of the time series."""
    checkpoint_time = scene.biaxial.checkpoint_strain / scene.biaxial.strain_rate
    return max(1, round(checkpoint_time / scene.biaxial.samples_per_checkpoint / scene.law.timestep))


# neighbour skin in mean grain diameters: a loaded packing's grains barely move, so a thin
# skin (fewer open pairs in the list) costs few list builds; the integrator has the lists
# built before any grain has moved half the skin (fix nve/disk reneighbor yes), so no
# contact is missed whatever the skin (benchmarks/step_cost.py)
NEIGHBOR_SKIN = 0.01


def setup_variables(scene, packing, walls, mode):
    """The variables of biaxial_setup.lmp for a scene, a packing file and its walls."""
    law, rolling = scene.law, scene.rolling
    height = walls["top"] - walls["bottom"]
    variables = dict(
        deckdir=deck_path("contact.lmp").parent,
        packing=Path(packing),
        dt=law.timestep,
        skin=NEIGHBOR_SKIN * float(scene.diameters.mean()),
        # a bin's diagonal, sqrt(2) x this, below the closest two disk centres can be
        sort_bin=0.35 * float(scene.diameters.min()),
        every=record_steps(scene),
        **law_variables(law, (rolling.k_over_kn * law.kn, rolling.gamma_over_gamman * law.gamma_n, rolling.mu)),
        pressure=scene.units.p_star,
        wall_mass=scene.wall_mass,
        top_velocity=-strain_sign(mode) * scene.biaxial.strain_rate * height,
        x_left=walls["left"],
        x_right=walls["right"],
        y_bottom=walls["bottom"],
        y_top=walls["top"],
        rolling=int(rolling.enabled),
    )
    for side in ("left", "right", "bottom", "top"):
        variables[f"{side}_kn"], variables[f"{side}_gamman"] = scene.wall_contact(side)
    return variables


VARIABLES = "biaxial.vars.lmp"
# paths in the variables file are relative to the run directory: the decks get it as -var run
RUN_PREFIX = "${run}/"
_VARIABLE_LINE = re.compile(r"^variable (\w+) index (\S+)$")


def write_variables(path, variables):
    """The variables of a run as a LAMMPS include file (`lmp -in in.biaxial -var run RUN`);
    paths relative to the file's directory, so the run can be moved with what it refers to."""
    here = Path(path).parent
    written = {
        name: RUN_PREFIX + token(Path(os.path.relpath(value, here))) if isinstance(value, Path) else token(value)
        for name, value in variables.items()
    }
    lines = [f"variable {name} index {value}" for name, value in written.items()]
    Path(path).write_text("\n".join(lines) + "\n")


def read_variables(path):
    """The variables file a biaxial run wrote (biaxial.vars.lmp), numbers as floats, paths
    (written relative to the run, ${run}/...) as paths."""
    variables = {}
    for line in Path(path).read_text().splitlines():
        name, value = _VARIABLE_LINE.match(line).groups()
        if value.startswith(RUN_PREFIX):
            variables[name] = Path(path).parent / value[len(RUN_PREFIX) :]
            continue
        try:
            variables[name] = int(value) if re.fullmatch(r"-?\d+", value) else float(value)
        except ValueError:
            variables[name] = Path(value)
    return variables


def run_variables(run):
    """The set-up variables of a biaxial run, with this installation's decks."""
    run = Path(run)
    if not (run / VARIABLES).is_file():
        raise ParameterError(f"run = {run}: not a biaxial run directory (it has no {VARIABLES})")
    return {**read_variables(run / VARIABLES), "deckdir": deck_path("contact.lmp").parent}


def set_up_again(session):
    """Split the domain and set the run up as a run started from a restart file written now
    is (balance.lmp, then `run 0`: grains sorted, neighbour lists built, the last step's
    forces carried by fix carry/forces): both go on alike, bitwise."""
    session.commands(*deck_commands("balance.lmp"))
    session.run(0)


def drop_last_step(session):
    """After a change the last step did not see (velocities scaled, another friction): the next
    set-up keeps the forces it computes, rather than the last step's (fix carry/forces)."""
    session.command("fix_modify", "carry", "drop")


def record(session, reference, strain):
    """One row of the time series, and the current positions."""
    lmp = session.lmp
    x = session.gather("x", 3)[:, :2]
    increment = strain_increment(reference, x)
    walls = wall_state(session, "walls")
    width = walls["right"]["position"] - walls["left"]["position"]
    height = walls["top"]["position"] - walls["bottom"]["position"]
    low, high = lmp.extract_box()[:2]
    # compute pressure divides the sum of r_ij f_ij by the box area
    virial = session.compute_vector("virial")[[0, 1, 3]] * (high[0] - low[0]) * (high[1] - low[1])
    area = width * height
    row = {
        "step": lmp.get_thermo("step"),
        "time": lmp.get_thermo("time"),
        "strain_yy": strain[1] + increment[1],
        "strain_xx": strain[0] + increment[0],
        # the grains push the right and top walls outwards, the left and bottom ones inwards
        "stress_xx_walls": (walls["right"]["force"] - walls["left"]["force"]) / (2 * height),
        "stress_yy_walls": (walls["top"]["force"] - walls["bottom"]["force"]) / (2 * width),
        # Love-Weber: grain pairs, plus each wall contact's lever times its normal force
        "stress_xx_contacts": (virial[0] + walls["left"]["lever"] + walls["right"]["lever"]) / area,
        "stress_yy_contacts": (virial[1] + walls["bottom"]["lever"] + walls["top"]["lever"]) / area,
        "stress_xy_contacts": virial[2] / area,
        **sliding_counts(session, "sliding"),
        "kinetic_translation": session.fix_value("integrate", 0),
        "kinetic_rotation": session.fix_value("integrate", 1),
        "width": width,
        "height": height,
    }
    return row, x, increment


def holds_run(directory):
    """Whether `directory` holds (part of) a biaxial run."""
    directory = Path(directory)
    return any((directory / name).exists() for name in (CATALOG, SERIES, VARIABLES)) or any(
        (directory / "checkpoints").glob("*.restart")
    )


# a run whose strain has not reached its target after this many times the steps the strain
# rate needs is stopped
STEPS_ALLOWED = 5

# what made a packing: a biaxial test of it must have the same (its friction, timestep,
# rolling resistance and the test itself may differ; soft walls hold the packing at other overlaps)
PACKING_KEYS = (
    "grains.",
    "units.",
    "prepare.",
    "contact.kn_over_p",
    "contact.restitution",
    "walls.",
    "biaxial.top_absorbing",
)


def check_packing_scene(scene, prepared):
    """Refuse a scene that contradicts the one the packing in `prepared` was made with."""
    if not (Path(prepared) / SUMMARY).is_file():
        raise ParameterError(f"packing = {prepared}: not a packing directory (make one with granacoustics prepare)")
    made_with = load_run_scene(prepared)
    differences = {key: values for key, values in scene.differences(made_with).items() if key.startswith(PACKING_KEYS)}
    if differences:
        listed = ", ".join(f"{key} = {new!r} (the packing's: {old!r})" for key, (new, old) in differences.items())
        raise ParameterError(f"{prepared}: the packing was made with another scene: {listed}")


def check_resumable(scene, saved):
    """Whether resuming a run with `scene` extends it (a larger biaxial.max_strain); any
    other difference from the scene it was made with (`saved`, its scene.toml) is refused."""
    made_with = load_scene(saved)
    differences = scene.differences(made_with)
    extension = differences.pop("biaxial.max_strain", None)
    if extension is not None and extension[0] < extension[1]:
        raise ParameterError(
            f"biaxial.max_strain = {extension[0]!r}: the run was made to {extension[1]!r}; a resumed run can only "
            "be extended"
        )
    if differences:
        listed = ", ".join(f"{key} = {new!r} (the run's: {old!r})" for key, (new, old) in differences.items())
        raise ParameterError(f"{saved}: the run was made with another scene: {listed}; resume it with that one")
    return extension is not None


def biaxial(scene, prepared, directory, mode=None, resume=False, quiet=False, max_strain=None, resume_from=None):
    """Run the biaxial test from the packing in `prepared` into `directory`; returns its
    catalog. resume: go on from the last checkpoint; resume_from: from the named one (the
    checkpoints after it are set aside into checkpoints/superseded/). Under mpirun every
    rank runs this (LAMMPS decomposes the domain); rank 0 writes the files, and every rank
    takes the same decisions from the same gathered data.
    """
    test = BiaxialTest(scene, prepared, directory, mode, resume, max_strain, resume_from)
    with Session() as session:
        with test.prepare(session, quiet) as series:
            while not test.done:
                test.one_block(session, series)
        session.barrier()  # the files are complete before any rank returns
    return test.catalog


class BiaxialTest:
    """The steps of a biaxial run: prepare (directories, what a resume starts from, the
    LAMMPS set-up, the first row), one block (`every` steps and a row; a checkpoint when
    the strain since the last one reaches checkpoint_strain), done."""

    def __init__(self, scene, prepared, directory, mode=None, resume=False, max_strain=None, resume_from=None):
        self.scene, self.mode = scene, mode or scene.biaxial.mode
        self.max_strain = max_strain or scene.biaxial.max_strain
        self.prepared, self.directory = Path(prepared), Path(directory)
        self.checkpoints = self.directory / "checkpoints"
        self.resuming = resume or resume_from is not None
        self.resume_from = resume_from
        check_lammps_path("packing", self.prepared)
        check_lammps_path("out", self.directory)
        # the variables file names the packing relative to the run
        check_lammps_path("out", os.path.relpath(self.prepared, self.directory))
        check_packing_scene(scene, self.prepared)
        check_run_memory(scene.grains.n_grains)

    @property
    def done(self):
        # only in its own direction
        return self.sign * self.strain[1] >= self.max_strain

    @property
    def sign(self):
        return strain_sign(self.mode)

    @contextlib.contextmanager
    def prepare(self, session, quiet):
        """Set the run up in `session`; yields the series (None on the ranks that do not
        write). The writing rank holds the run's writer lock meanwhile."""
        self.writer = session.writer
        with contextlib.ExitStack() as held:
            refusal = None
            if self.writer and not self.resuming and holds_run(self.directory):
                refusal = f"out = {self.directory}: holds a run; --resume goes on with it, or give another"
            elif self.writer:
                self.checkpoints.mkdir(parents=True, exist_ok=True)
                try:
                    held.enter_context(writer_lock(self.directory, f"granacoustics biaxial {self.mode}"))
                except ParameterError as err:
                    refusal = str(err)
                else:
                    for stale in self.checkpoints.glob("*.tmp"):
                        stale.unlink()  # a checkpoint a crash left half-written
            # every rank refuses together
            refusal = session.comm.bcast(refusal, root=0)
            if refusal is not None:
                raise ParameterError(refusal)
            self.catalog = Catalog(self.directory, writer=self.writer)
            session.barrier()  # every rank has read the catalog before the writer changes the run
            restart, extended = self._start()
            series = held.enter_context(
                Series(self.directory / SERIES, COLUMNS, units=UNITS) if self.writer else contextlib.nullcontext()
            )
            self._set_up(session, series, restart, extended, quiet)
            yield series
            self.progress.close()

    def _set_up(self, session, series, restart, extended, quiet):
        self._describe(session, series, extended)
        # the packing's walls set the top wall's velocity, rate x initial height, also on
        # resuming; the restart file (packing or checkpoint) holds where the walls are now
        self.variables = setup_variables(self.scene, restart, self.packing["walls"], self.mode)
        session.include(deck_path("biaxial_setup.lmp"), **self.variables)
        session.run(0)
        self.reference = session.gather("x", 3)[:, :2]
        if self.catalog.last is None:
            row = record(session, self.reference, self.strain)[0]  # collective: every rank
            if series is not None:
                series.append(row)
        self.progress = Progress(
            self.max_strain, "strain", f"biaxial {self.mode}", quiet, start=self.sign * self.strain[1], show=self.writer
        )
        self.first_step, self.start_strain = session.lmp.get_thermo("step"), self.sign * self.strain[1]
        # this process's pace from its set-up, in its CPU time: a process stopped meanwhile costs none
        self.timed_from = (time.process_time(), int(self.first_step))

    def _start(self):
        """(restart file, whether a resume extends the run): the packing, or the last
        checkpoint (or resume_from) of a run made from this packing with this scene, in
        this mode; checked before anything in the run changes."""
        self.packing = json.loads((self.prepared / SUMMARY).read_text())
        packing_file = self.prepared / self.packing["restart"]
        if not (self.directory / CATALOG).exists() and any(self.checkpoints.glob("*.restart")):
            raise ParameterError(
                f"{self.directory / CATALOG}: missing, and the run has checkpoints; rebuild it from them with "
                f"`granacoustics catalog --run {self.directory} --rebuild`"
            )
        if self.resume_from is not None and self.catalog.last is None:
            raise ParameterError(f"resume_from = {self.resume_from!r}: {self.directory} has no checkpoints")
        start = self.catalog.last if self.resume_from is None else self.catalog.find(name=self.resume_from)
        saved = self.directory / SCENE_FILE
        if start is None:
            if sha256(packing_file) != self.packing["sha256"]:
                raise ParameterError(f"packing = {self.prepared}: {packing_file} is not the one packing.json describes")
            self.strain = np.zeros(2)
            if self.writer:
                saved.write_text(self.scene.to_toml())
            return packing_file, False
        attributes = read_attributes(self.directory / SERIES)
        if attributes.get("packing_sha256", self.packing["sha256"]) != self.packing["sha256"]:
            raise ParameterError(f"packing = {self.prepared}: not the packing {self.directory} was made from")
        if attributes["mode"] != self.mode:
            raise ParameterError(f"mode = {self.mode!r}: {self.directory} is a {attributes['mode']} run")
        extended = check_resumable(self.scene, saved)
        restart = self.catalog.verify(start, "resume from it with --resume-from {name} (the later ones are set aside)")
        if self.resume_from is not None:
            # the entries after it leave the catalog, their files go to checkpoints/superseded/
            self.catalog.replace(self.catalog.entries[: self.catalog.entries.index(start) + 1])
            self.catalog.set_aside_uncatalogued()
        if extended and self.writer:
            saved.write_text(self.scene.to_toml())
        self.strain = np.array([start["strain_xx"], start["strain_yy"]])
        return restart, extended

    def _describe(self, session, series, extended):
        """The series' attributes (its rows after the last checkpoint dropped on a resume)
        and the plain deck's variables (in.biaxial: the run from the packing)."""
        start = self.catalog.last
        packing_file = self.prepared / self.packing["restart"]
        if series is not None and start is None:
            series.truncate_after(-1)  # rows of an attempt that stopped before its first checkpoint
            series.file.attrs.update(
                {
                    "scene": self.scene.to_toml(),
                    "mode": self.mode,
                    "lammps_version": session.version,
                    "packing": os.path.relpath(packing_file, self.directory),  # relative: the run can move
                    "packing_sha256": self.packing["sha256"],
                }
            )
        elif series is not None:
            series.truncate_after(start["step"])
            series.file.attrs["scene"] = self.scene.to_toml()
        if self.writer and (start is None or extended):
            write_variables(
                self.directory / VARIABLES,
                {
                    # the decks are the LAMMPS user's (-var deckdir), not this installation's
                    **{
                        k: v
                        for k, v in setup_variables(self.scene, packing_file, self.packing["walls"], self.mode).items()
                        if k != "deckdir"
                    },
                    "max_strain": self.max_strain,
                    "checkpoint_strain": self.scene.biaxial.checkpoint_strain,
                    "t_a": self.scene.acoustic_time,
                    "t_star": self.scene.units.time,
                    "p_star": self.scene.units.p_star,
                },
            )

    def one_block(self, session, series):
        """`every` steps and a row; a checkpoint when its strain is reached."""
        session.run(self.variables["every"], pre=False)
        row, x, increment = record(session, self.reference, self.strain)
        self._check_progress(row)
        if series is not None:
            series.append(row)
        self.progress.update(
            self.sign * row["strain_yy"], checkpoints=len(self.catalog.entries), M_s=int(row["sliding_contacts"])
        )
        if abs(increment[1]) >= self.scene.biaxial.checkpoint_strain:
            self.strain, self.reference = self.strain + increment, x
            self._checkpoint(session, series, row)

    def _check_progress(self, row):
        """Stop a run that cannot reach its strain: one gone unstable (a strain that is not
        a number), or one whose strain lags the driven wall's by far (STEPS_ALLOWED times
        the steps the strain rate needs: the regression strain may lag early on, not so)."""
        if not math.isfinite(row["strain_yy"]) or not math.isfinite(row["stress_yy_walls"]):
            raise ParameterError(
                f"the packing went unstable at step {int(row['step'])} (strain {row['strain_yy']!r}): lower "
                "contact.timestep_fraction"
            )
        steps = row["step"] - self.first_step
        # it stops at the first checkpoint at or beyond max_strain: at least one checkpoint on
        target = max(self.max_strain, self.start_strain + self.scene.biaxial.checkpoint_strain)
        needed = (target - self.start_strain) / (self.scene.biaxial.strain_rate * self.scene.law.timestep)
        if steps > STEPS_ALLOWED * needed + 10 * self.variables["every"]:
            raise ParameterError(
                f"biaxial.max_strain = {self.max_strain!r}: the strain is {row['strain_yy']:.3g} after {steps:.0f} "
                f"steps, {STEPS_ALLOWED} times what the strain rate needs; the packing does not deform as driven"
            )

    def _checkpoint(self, session, series, row):
        name = f"ckpt_{len(self.catalog.entries) + 1:05d}"
        clock, step = time.process_time(), int(row["step"])
        timing = {"steps": step - self.timed_from[1], "cpu_seconds": clock - self.timed_from[0]}
        self.timed_from = (clock, step)
        path = self.checkpoints / f"{name}.restart"
        if series is not None:
            series.commit()  # the rows up to the checkpoint are on disk before it
        # write_restart is collective; the writer renames the file and hashes it
        write_atomically(path, session.write_restart, commit=self.writer, collective=True)
        set_up_again(session)
        walls = wall_state(session, "walls")
        self.catalog.add(
            {
                "name": name,
                "file": str(path.relative_to(self.directory)),
                "sha256": sha256(path) if self.writer else None,
                "strain_yy": float(self.strain[1]),
                "strain_xx": float(self.strain[0]),
                "time": row["time"],
                "step": step,
                # the CPU time of the steps since the last checkpoint (or set-up) of this process
                "timing": timing,
                "contacts": row["contacts"],
                "sliding_contacts": row["sliding_contacts"],
                "walls": {side: walls[side]["position"] for side in walls},
            }
        )
        self.progress.log(f"{name} at strain {self.strain[1]:.6g}, M_s = {int(row['sliding_contacts'])}")
