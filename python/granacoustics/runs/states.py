"""States prepared once from a checkpoint and replayed many times (paper Sec. 3.2, 4.1):
slower strain rates (every velocity scaled by gamma, then some strain added to
recover the sliding contacts), stopped packings (the top wall stopped smoothly
over t_s, v0 (1 + cos(pi t / t_s)) / 2, then left to radiate), and other
friction (mu = 2: the "non-sliding" packing).
"""

import json
import math
from pathlib import Path

import numpy as np

from ..engine.contact import sliding_counts
from ..engine.decks import deck_path
from ..engine.memory import check_run_memory
from ..engine.session import Session, run_communicator
from ..engine.tokens import Expression, check_file_name, check_lammps_path
from ..engine.walls import wall_state
from ..errors import ParameterError
from ..measure.events import PLATEAU, on_plateau, quiet_nearest, running_median
from ..measure.strain import strain_increment
from ..model.scene import load_run_scene
from ..storage.catalog import STATES, Catalog, sha256, write_atomically
from ..storage.series import read_attributes, read_series
from .biaxial import SERIES, STEPS_ALLOWED, drop_last_step, run_variables, set_up_again
from .options import MAX_RUN_STEPS, StateOptions, options_of
from .prepare import SUMMARY

# the name of a run's packing as a starting point: strain 0, before any deformation (top wall at rest)
INITIAL = "packing"


def quiet_checkpoint(run, strain, band=PLATEAU):
    """The catalog entry nearest `strain` on a plateau (no event: M_s and the kinetic energy
    near their running medians, measure.events), with "choice": which it took and why."""
    catalog = Catalog(run)
    if not catalog.entries:
        raise ParameterError(f"no checkpoints in {catalog.path}")
    series = read_series(Path(run) / SERIES)[0]
    entries = catalog.entries
    # each checkpoint's row: the series is written up to a checkpoint before it
    rows = np.searchsorted(series["step"], [e["step"] for e in entries])
    rows = np.minimum(rows, len(series["step"]) - 1)
    kinetic = series["kinetic_translation"][rows] + series["kinetic_rotation"][rows]
    sliding = np.array([e["sliding_contacts"] for e in entries])
    plateau = on_plateau(sliding, kinetic, band)
    chosen, nearest = quiet_nearest([e["strain_yy"] for e in entries], plateau, strain)
    near = entries[nearest]
    if chosen is None:
        chosen = nearest
        why = "no checkpoint is on a plateau"
    elif chosen == nearest:
        why = "the nearest, on a plateau"
    else:
        medians = running_median(sliding, band.neighbours), running_median(kinetic, band.neighbours)
        why = (
            f"the nearest on a plateau: {near['name']} (strain {near['strain_yy']:.6g}) is in an event (M_s "
            f"{sliding[nearest]:g}, running median {medians[0][nearest]:g}; kinetic energy "
            f"{kinetic[nearest] / medians[1][nearest]:.3g} times its running median)"
        )
    entry = entries[chosen]
    return {**entry, "choice": f"strain {strain:g}: took {entry['name']} (strain {entry['strain_yy']:.6g}), {why}"}


def checkpoint_setup(run, checkpoint=None, strain=None, state=None):
    """(entry, restart file, set-up variables) of a checkpoint or of a state of a run.

    checkpoint: a catalog name, or INITIAL ("packing") for the run's packing itself.
    """
    run = Path(run)
    check_lammps_path("run", run)
    variables = run_variables(run)
    check_run_memory(load_run_scene(run).grains.n_grains)
    if state is not None:
        catalog = Catalog(run, STATES)
        entry = catalog.find(name=state)
    elif checkpoint == INITIAL:
        catalog = Catalog(run)
        summary = json.loads((variables["packing"].parent / SUMMARY).read_text())
        entry = {
            "name": INITIAL,
            "file": str(variables["packing"].resolve()),
            # the packing the run was made from, not whatever packing.json says now
            "sha256": read_attributes(run / SERIES).get("packing_sha256", summary["sha256"]),
            "strain_yy": 0.0,
            "strain_xx": 0.0,
            "walls": summary["walls"],
            "variables": {"top_velocity": 0.0},
        }
    else:
        if checkpoint is None and strain is None:
            raise ParameterError("checkpoint, strain or state: one is needed to choose where to start")
        catalog = Catalog(run)
        entry = catalog.find(name=checkpoint) if checkpoint is not None else quiet_checkpoint(run, strain)
    restart = catalog.verify(entry)
    variables.update(entry.get("variables", {}))
    variables["packing"] = restart
    return entry, restart, variables


def override_friction(variables, mu):
    """Set the grains' friction to `mu` in a checkpoint's set-up variables (None keeps the
    checkpoint's); whether that changes it, so that the last step's forces are not this law's."""
    changed = mu is not None and mu != variables["mu"]
    if mu is not None:
        variables["mu"] = mu
    return changed


def make_state(run, name, options=None, **fields):
    """Make a state from a checkpoint (or from another state) and enter it in the
    run's states.json; returns its entry. options: a StateOptions, or its fields as
    keywords."""
    run = Path(run)
    check_file_name("name", name)
    options = options_of(StateOptions, options, fields)
    states = Catalog(run, STATES, writer=run_communicator().Get_rank() == 0)
    if any(e["name"] == name for e in states.entries):
        raise ParameterError(f"name = {name!r}: the run has a state of that name already")
    source, _, variables = checkpoint_setup(run, *options.start)
    scene = load_run_scene(run)
    t_a, dt = scene.acoustic_time, variables["dt"]
    for option in ("stop_time", "radiate"):
        value = getattr(options, option)
        if value is not None and math.ceil(value * t_a / dt) > MAX_RUN_STEPS:
            raise ParameterError(
                f"{option} = {value!r} t_a: more steps than one run takes; at most {MAX_RUN_STEPS * dt / t_a:.6g} t_a"
            )
    law_changed = override_friction(variables, options.mu)
    with Session() as session:
        velocity = _slow_down(session, variables, options.gamma, law_changed)
        rate = options.gamma * scene.biaxial.strain_rate
        added = _add_strain(session, options.add_strain, variables["every"], options.add_strain / (rate * dt))
        # each stage starts set up as from a state written at its start: a state made in
        # stages, one from the other, is this one, bitwise
        if options.stop_time is not None:
            set_up_again(session)
            velocity = _stop(session, velocity, options.stop_time * t_a, dt)
        if options.radiate > 0.0:
            set_up_again(session)
            session.run(math.ceil(options.radiate * t_a / dt), pre=False)
        path = run / "states" / f"{name}.restart"
        path.parent.mkdir(exist_ok=True)
        # write_restart is collective (under mpirun): rank 0 renames, hashes and enters it
        write_atomically(path, session.write_restart, commit=session.writer, collective=True)
        walls = wall_state(session, "walls")
        states.add(
            {
                "name": name,
                "file": str(path.relative_to(run)),
                "sha256": sha256(path) if session.writer else None,
                "source": source["name"],
                "source_choice": source.get("choice", "by name"),
                "gamma": options.gamma,
                "add_strain": added,
                "stop_time": options.stop_time,
                "radiate": options.radiate,
                "strain_yy": source["strain_yy"] + added,
                "time": session.lmp.get_thermo("time"),
                "step": int(session.lmp.get_thermo("step")),
                **sliding_counts(session, "sliding"),
                "walls": {side: walls[side]["position"] for side in walls},
                # what a replay of this state sets up: the imposed velocity now, the friction
                "variables": {"top_velocity": velocity, "mu": variables["mu"]},
            }
        )
        session.barrier()  # the state is entered before any rank returns
    return states.last


def _slow_down(session, variables, gamma, law_changed=False):
    """The checkpoint's set-up with every velocity and the imposed one scaled by gamma;
    returns the imposed velocity. law_changed: the friction is not the checkpoint's."""
    velocity = gamma * variables["top_velocity"]
    # the fix follows a variable of its own name: a ramp is a new definition of it
    session.command("variable", "top_wall_velocity", "equal", velocity)
    session.include(deck_path("biaxial_setup.lmp"), **{**variables, "top_velocity": "v_top_wall_velocity"})
    if gamma != 1.0:
        session.scatter("v", gamma * session.gather("v", 3))
        session.scatter("omega", gamma * session.gather("omega", 3))
        session.command("fix_modify", "walls", "scale_velocity", gamma)
    # the last step's dashpots saw the unscaled velocities (its friction, the checkpoint's):
    # the first half kick takes the set-up's forces, of the scaled ones
    if gamma != 1.0 or law_changed:
        drop_last_step(session)
    session.run(0)
    return velocity


def _add_strain(session, strain, every, needed_steps):
    """Run in blocks of `every` steps until the strain since the start reaches `strain`;
    a strain that is not a number, or not there after STEPS_ALLOWED times the steps the
    strain rate needs, stops it."""
    reference, added, steps = session.gather("x", 3)[:, :2], 0.0, 0
    while abs(added) < strain:
        session.run(every, pre=False)
        steps += every
        added = strain_increment(reference, session.gather("x", 3)[:, :2])[1]
        if not math.isfinite(added):
            raise ParameterError(f"add_strain: the packing went unstable after {steps} steps (strain {added!r})")
        if steps > STEPS_ALLOWED * needed_steps + 10 * every:
            raise ParameterError(
                f"add_strain = {strain!r}: {abs(added):.3g} after {steps} steps, {STEPS_ALLOWED} times what the "
                "strain rate needs; the packing does not deform as driven"
            )
    return float(added)


def _stop(session, velocity, ramp, dt):
    """Stop the top wall smoothly, v (1 + cos(pi t / ramp)) / 2 over `ramp`; returns 0."""
    start = session.lmp.get_thermo("time")
    session.command(
        "variable",
        "top_wall_velocity",
        "equal",
        Expression(f"{velocity!r}*(1+cos(PI*(time-{start!r})/{ramp!r}))/2*((time-{start!r})<{ramp!r})"),
    )
    session.run(math.ceil(ramp / dt), pre=False)
    session.command("variable", "top_wall_velocity", "equal", 0.0)
    return 0.0
