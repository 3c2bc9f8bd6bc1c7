"""fix carry/forces: a run set up again, or from a restart file, goes on as one that did
not stop (its first half kick from the last step's forces, not from forces a set-up
computes with full-step velocities), grains and pressure walls alike."""

import numpy as np
import pytest

from granacoustics.engine.contact import pair_commands
from granacoustics.engine.disks import integrate_commands
from granacoustics.engine.session import Session
from granacoustics.engine.walls import wall_fix_command, wall_state
from granacoustics.errors import LammpsError
from test_walls import confined_scene

CARRY = ("fix", "carry", "all", "carry/forces")


def motion(session):
    """Positions, velocities and spins by atom ID; the walls' positions and velocities."""
    walls = wall_state(session, "walls")
    x, v, omega = (session.gather(name, 3) for name in ("x", "v", "omega"))
    grains = np.hstack([x[:, :2], v[:, :2], omega[:, 2:]])
    return grains, np.array([[w["position"], w["velocity"]] for w in walls.values()])


def confined(carry, pause=None):
    """A damped packing squeezed by two pressure walls, 600 steps; with `pause` ("run 0",
    or a restart file's path) after 300."""
    scene, walls, law = confined_scene(pressure=20.0, right_mu=0.5)
    fixes = (*integrate_commands(), wall_fix_command("walls", "all", walls), *([CARRY] if carry else []))
    with scene as session:
        session.commands(*fixes)
        session.run(300)
        if pause is None:
            session.run(300, pre=False)
            return motion(session)
        if pause == "run 0":
            session.run(0)
            session.run(300, pre=False)
            return motion(session)
        session.command("write_restart", pause)
    with Session() as session:
        session.commands(("read_restart", pause), *pair_commands(law), ("comm_modify", "vel", "yes"), *fixes)
        session.run(300)
        return motion(session)


@pytest.mark.parametrize("pause", ["run 0", "restart"])
def test_a_run_set_up_again_goes_on_as_one_that_did_not_stop(tmp_path, pause):
    where = pause if pause == "run 0" else tmp_path / "half.restart"
    straight = confined(True)
    for carried, (grains, walls) in zip((True, False), (confined(True, where), confined(False, where))):
        gap = np.abs(grains - straight[0]).max(axis=0) / np.abs(straight[0]).max(axis=0)
        wall_gap = np.abs(walls - straight[1]).max()
        if carried:
            # a set-up sums the forces in a new neighbour list's order: rounding (2.5e-16 seen)
            assert gap.max() <= 1e-12 and wall_gap <= 1e-12 * np.abs(straight[1]).max(), (gap, wall_gap)
        else:
            # the test can fail: forces recomputed with full-step velocities move them otherwise
            assert gap.max() > 1e-9, gap


def test_it_takes_no_arguments():
    scene = confined_scene()[0]
    with scene as session, pytest.raises(LammpsError, match="Fix carry/forces takes no arguments, got 1"):
        session.command(*CARRY, "yes")


def scaled(fixes, drop):
    """300 steps, every velocity scaled by 1e-3 (a slower state), 300 more: the motion."""
    scene, walls, law = confined_scene(pressure=20.0, right_mu=0.5)
    with scene as session:
        session.commands(*integrate_commands(), wall_fix_command("walls", "all", walls), *fixes)
        session.run(300)
        session.scatter("v", 1e-3 * session.gather("v", 3))
        session.scatter("omega", 1e-3 * session.gather("omega", 3))
        session.command("fix_modify", "walls", "scale_velocity", 1e-3)
        if drop:
            session.command("fix_modify", "carry", "drop")
        session.run(300)
        return motion(session)


def test_drop_takes_the_forces_a_set_up_computes():
    # after a change between runs (the dashpots of the last step saw other velocities), the
    # run goes on as LAMMPS's, from forces of the scaled velocities, walls included
    lammps = scaled((), False)
    dropped = scaled([CARRY], True)
    assert all(np.array_equal(a, b) for a, b in zip(lammps, dropped))
    carried = scaled([CARRY], False)
    assert not np.array_equal(carried[0], lammps[0])
