"""The biaxial test (paper Sec. 2.1) with strain-indexed checkpoints.

LAMMPS steps (lammps_inputs/biaxial_setup.lmp, shared with the plain deck
in.biaxial); Python acts between `run` chunks of `every` steps: it measures the
strain by regression of the grains' displacements (strain.py), appends a row
of the time series, and every checkpoint_strain writes a checkpoint
atomically and enters it in the run's catalog.
"""

import contextlib
import json
from pathlib import Path

import numpy as np

from ..engine.contact import sliding_counts
from ..engine.decks import deck_path
from ..engine.session import Session
from ..engine.tokens import token
from ..engine.walls import wall_state
from ..errors import ParameterError
from ..measure.strain import strain_increment
from ..model.scene import load_scene
from ..storage.catalog import Catalog, sha256, write_atomically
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


def record_steps(scene):
    """Steps between two rows of the time series."""
    checkpoint_time = scene.biaxial.checkpoint_strain / scene.biaxial.strain_rate
    return max(1, round(checkpoint_time / scene.biaxial.samples_per_checkpoint / scene.law.timestep))


def setup_variables(scene, packing, walls, mode):
    """The variables of biaxial_setup.lmp for a scene, a packing file and its walls."""
    law = scene.law
    height = walls["top"] - walls["bottom"]
    sign = -1.0 if mode == "compression" else 1.0
    variables = dict(
        deckdir=deck_path("contact.lmp").parent,
        packing=Path(packing),
        dt=law.timestep,
        skin=0.3 * float(scene.diameters.mean()),
        every=record_steps(scene),
        kn=law.kn,
        gamman=law.gamma_n,
        kt=law.kt,
        gammat=law.gamma_t,
        mu=law.mu,
        pressure=scene.units.p_star,
        wall_mass=scene.wall_mass,
        top_velocity=sign * scene.biaxial.strain_rate * height,
        x_left=walls["left"],
        x_right=walls["right"],
        y_bottom=walls["bottom"],
        y_top=walls["top"],
        rolling=int(scene.rolling.enabled),
        rolling_k=scene.rolling.k_over_kn * law.kn,
        rolling_gamma=scene.rolling.gamma_over_gamman * law.gamma_n,
        rolling_mu=scene.rolling.mu,
    )
    for side in ("left", "right", "bottom", "top"):
        variables[f"{side}_kn"], variables[f"{side}_gamman"] = scene.wall_contact(side)
    return variables


def write_variables(path, variables):
    """The variables of a run as a LAMMPS include file (`lmp -in in.biaxial -var vars FILE`)."""
    lines = [f"variable {name} index {token(value)}" for name, value in variables.items()]
    Path(path).write_text("\n".join(lines) + "\n")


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
        "kinetic_translation": session.compute_scalar("ke"),
        "kinetic_rotation": session.lmp.extract_variable("erot"),
        "width": width,
        "height": height,
    }
    return row, x, increment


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


def biaxial(scene, prepared, directory, mode=None, resume=False, quiet=False, max_strain=None):
    """Run the biaxial test from the packing in `prepared` into `directory`.

    Under mpirun every rank runs this (LAMMPS decomposes the domain); rank 0 writes
    the files, and every rank takes the same decisions from the same gathered data.
    """
    mode = mode or scene.biaxial.mode
    max_strain = max_strain or scene.biaxial.max_strain
    prepared, directory = Path(prepared), Path(directory)
    checkpoints = directory / "checkpoints"
    if directory.exists() and not resume:
        if (directory / "catalog.json").exists():
            raise FileExistsError(f"{directory} holds a run: pass resume=True (--resume) or remove it")
    with Session() as session:
        writer = session.writer
        if writer:
            checkpoints.mkdir(parents=True, exist_ok=True)
            for stale in checkpoints.glob("*.tmp"):
                stale.unlink()  # a checkpoint a crash left half-written
        session.barrier()
        catalog = Catalog(directory, writer=writer)
        packing = json.loads((prepared / SUMMARY).read_text())
        start = catalog.last
        saved = directory / "scene.toml"
        if start is None:
            restart, strain = prepared / packing["restart"], np.zeros(2)
            if writer:
                saved.write_text(scene.to_toml())
        else:
            extended = check_resumable(scene, saved)
            if extended and writer:
                saved.write_text(scene.to_toml())
            restart = catalog.verify(start)
            strain = np.array([start["strain_xx"], start["strain_yy"]])
            run_mode = read_attributes(directory / SERIES)["mode"]
            if run_mode != mode:
                raise ParameterError(f"mode = {mode!r}: {directory} is a {run_mode} run")
        with Series(directory / SERIES, COLUMNS, units=UNITS) if writer else contextlib.nullcontext() as series:
            if start is None:
                if series is not None:
                    series.file.attrs.update(
                        {
                            "scene": scene.to_toml(),
                            "mode": mode,
                            "lammps_version": session.version,
                            "packing": str(prepared / packing["restart"]),
                        }
                    )
            elif series is not None:
                series.truncate_after(start["step"])
                series.file.attrs["scene"] = scene.to_toml()
            # the packing's walls set the top wall's velocity, rate x initial height, also on
            # resuming; the restart file (packing or checkpoint) holds where the walls are now
            variables = setup_variables(scene, restart, packing["walls"], mode)
            if writer and (start is None or extended):
                # the plain deck's run from the packing (in.biaxial), to this run's maximum strain
                write_variables(
                    directory / "biaxial.vars.lmp",
                    {
                        **setup_variables(scene, prepared / packing["restart"], packing["walls"], mode),
                        "max_strain": max_strain,
                        "checkpoint_strain": scene.biaxial.checkpoint_strain,
                        "t_a": scene.acoustic_time,
                        "t_star": scene.units.time,
                        "p_star": scene.units.p_star,
                    },
                )
            session.include(deck_path("biaxial_setup.lmp"), **variables)
            session.run(0)
            reference = session.gather("x", 3)[:, :2]
            if start is None:
                row, _, _ = record(session, reference, strain)
                if series is not None:
                    series.append(row)
            progress = Progress(max_strain, "strain", f"biaxial {mode}", quiet, start=abs(strain[1]), show=writer)
            while abs(strain[1]) < max_strain:
                session.run(variables["every"], pre=False)
                row, x, increment = record(session, reference, strain)
                if series is not None:
                    series.append(row)
                progress.update(
                    abs(row["strain_yy"]), checkpoints=len(catalog.entries), M_s=int(row["sliding_contacts"])
                )
                if abs(increment[1]) >= scene.biaxial.checkpoint_strain:
                    strain = strain + increment
                    reference = x
                    name = f"ckpt_{len(catalog.entries) + 1:05d}"
                    path = checkpoints / f"{name}.restart"
                    if series is not None:
                        series.commit()  # the rows up to the checkpoint are on disk before it
                    # write_restart is collective; the writer renames the file and hashes it
                    write_atomically(path, session.write_restart, commit=writer)
                    state = wall_state(session, "walls")
                    catalog.add(
                        {
                            "name": name,
                            "file": str(path.relative_to(directory)),
                            "sha256": sha256(path) if writer else None,
                            "strain_yy": float(strain[1]),
                            "strain_xx": float(strain[0]),
                            "time": row["time"],
                            "step": int(row["step"]),
                            "contacts": row["contacts"],
                            "sliding_contacts": row["sliding_contacts"],
                            "walls": {side: state[side]["position"] for side in state},
                        }
                    )
                    progress.log(f"{name} at strain {strain[1]:.6g}, M_s = {int(row['sliding_contacts'])}")
            progress.close()
        session.barrier()  # the files are complete before any rank returns
    return catalog
