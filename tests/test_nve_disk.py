"""fix nve/disk: the trajectory of nve/sphere disc with enforce2d, bitwise, at less cost; with
reneighbor yes, neighbour lists built in time without LAMMPS's check at every step."""

import subprocess

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

from granacoustics.engine.disks import disk_scene, integrate_commands
from granacoustics.engine.walls import wall_fix_command
from granacoustics.errors import LammpsError
from granacoustics.model.params import ContactParameters
from granacoustics.model.units import contact_law, disk_masses
from test_pair_disk import DISK, FINISH, LMP, LOAD, STEPPING, run_deck, start  # noqa: F401
from test_walls import confined_scene

STOCK = "fix             plane all enforce2d\nfix             integrate all nve/sphere disc\n"


def test_moves_a_squeezed_spinning_gas_as_nve_sphere_disc_with_enforce2d(start, tmp_path):  # noqa: F811
    # the gas slides and spins while its box shrinks: every force and torque is at work
    assert STOCK in STEPPING
    decks = {
        name: LOAD.replace("{data}", str(start)) + DISK + STEPPING.replace(STOCK, fixes) + FINISH.format(steps=300)
        for name, fixes in (("stock", STOCK), ("disk", "fix             integrate all nve/disk\n"))
    }
    stock, _ = run_deck(tmp_path, decks["stock"], "stock")
    disk, _ = run_deck(tmp_path, decks["disk"], "disk")
    assert np.abs(stock[:, 5]).max() > 0.1  # spinning
    assert np.array_equal(stock, disk)


# the gas in its periodic box, with thermo output every 10 steps and a fix at the end of every
# 7th (which reads the kinetic energy from the velocities): two runs, the second without set-up
MERGE = """
fix             integrate all nve/disk merge_kicks {merge}
neighbor        0.3 bin
neigh_modify    delay 0 every 1 check yes
timestep        0.002
fix             every7 all ave/time 7 1 7 f_integrate file {energies} format %.17g
thermo_style    custom step f_integrate f_integrate[1] f_integrate[2] f_integrate[3]
thermo_modify   format float %.17g
thermo          10
run             100
run             33 pre no
write_dump      all custom {dump} id x y vx vy omegaz fx fy tqz modify format float %.17g sort id
"""


def thermo_lines(stdout):
    """Every thermo line of a LAMMPS screen output, as rows of numbers."""
    rows, inside = [], False
    for line in stdout.splitlines():
        if line.split()[:1] == ["Step"]:
            inside = True
        elif line.startswith("Loop time"):
            inside = False
        elif inside:
            rows.append([float(word) for word in line.split()])
    return np.array(rows)


def test_merged_kicks_give_the_same_trajectory_and_outputs_bitwise_on_every_step_nothing_reads(start, tmp_path):  # noqa: F811
    results = {}
    for merge in ("no", "yes"):
        deck = tmp_path / f"in.{merge}"
        dump = tmp_path / f"{merge}.dump"
        energies = tmp_path / f"{merge}.energies"
        deck.write_text(
            LOAD.replace("{data}", str(start)) + DISK + MERGE.format(merge=merge, dump=dump, energies=energies)
        )
        command = [str(LMP), "-in", str(deck), "-log", "none", "-nocite"]
        done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        results[merge] = np.loadtxt(dump, skiprows=9), thermo_lines(done.stdout), np.loadtxt(energies)
    (separate, separate_thermo, separate_energies), (merged, merged_thermo, merged_energies) = results.values()
    assert np.array_equal(separate, merged) and np.abs(merged[:, 3:5]).max() > 0.1  # a moving gas
    # the outputs and the end-of-step fix saw the same velocities (all but the merge count)
    assert np.array_equal(separate_thermo[:, :-1], merged_thermo[:, :-1]) and len(merged_thermo) == 16
    assert np.array_equal(separate_energies, merged_energies) and len(merged_energies) == 133 // 7 + 1
    # merged: every step of the runs but the last, the thermo steps and the fix's steps
    first = [n for n in range(1, 100) if n % 10 and n % 7]
    second = [n for n in range(101, 133) if n % 10 and n % 7]
    assert separate_thermo[:, -1].max() == 0.0
    assert merged_thermo[10, -1] == len(first) and merged_thermo[-1, -1] == len(first) + len(second)


@pytest.mark.parametrize(
    "arguments, message",
    [
        (("disc",), "Unknown fix nve/disk keyword: disc"),
        (("reneighbor",), "fix nve/disk reneighbor"),
        (("reneighbor", "maybe"), "maybe"),
        (("merge_kicks",), "fix nve/disk merge_kicks"),
        (("merge_kicks", "perhaps"), "perhaps"),
    ],
)
def test_refuses_arguments(arguments, message):
    with confined_scene()[0] as session, pytest.raises(LammpsError, match=message):
        session.command("fix", "integrate", "all", "nve/disk", *arguments)


def test_merged_kicks_are_refused_for_a_part_of_the_atoms_or_beside_another_integrator():
    with confined_scene()[0] as session:
        session.command("group", "some", "id", "1:5")
        with pytest.raises(LammpsError, match="merge_kicks yes: the fix must integrate group all, not some"):
            session.command("fix", "integrate", "some", "nve/disk", "merge_kicks", "yes")
        session.commands(("fix", "integrate", "all", "nve/disk", "merge_kicks", "yes"), ("fix", "other", "some", "nve"))
        with pytest.raises(LammpsError, match="fix other \\(nve\\) also moves atoms; use merge_kicks no"):
            session.run(1)
        session.command("fix_modify", "integrate", "merge_kicks", "no")
        session.run(1)


@pytest.mark.parametrize(
    "commands, message",
    [
        ((("fix", "other", "all", "nve"),), "fix other \\(nve\\) also moves atoms; use reneighbor no"),
        ((("fix", "squeeze", "all", "deform", 1, "x", "scale", 0.99),), "requires a box of fixed size and shape"),
    ],
    ids=["another integrator", "a deforming box"],
)
def test_reneighbor_refuses_what_its_bound_cannot_see(commands, message):
    with confined_scene()[0] as session:
        session.commands(("fix", "integrate", "all", "nve/disk", "reneighbor", "yes"), *commands)
        with pytest.raises(LammpsError, match=message):
            session.run(1)
        # without the bound the same run goes
        session.command("fix_modify", "integrate", "reneighbor", "no")
        session.run(1)


def test_reneighbor_set_between_runs_needs_a_set_up():
    # LAMMPS lists the fixes that ask for list builds at a run's set-up: without one (pre no)
    # the builds asked for would be ignored and contacts missed, so the run stops at once
    with confined_scene()[0] as session:
        session.commands(("fix", "integrate", "all", "nve/disk"))
        session.run(10)
        session.command("fix_modify", "integrate", "reneighbor", "yes")
        with pytest.raises(LammpsError, match="takes effect at a run's set-up: run with pre yes"):
            session.run(10, pre=False)
        session.run(10)
        session.run(10, pre=False)  # set up once, it holds for the runs after


RESTITUTION = 0.5


def head_on(reneighbor, keyword=True):
    """Two disks of diameter 1, 2 apart (surfaces), thrown at each other at unit speed, their
    lists built at the start and LAMMPS's own check never in the run, and a skin of 0.01:
    their x-velocities when they are apart again. `keyword`: reneighbor given to the fix
    (else by fix_modify)."""
    law = contact_law(ContactParameters(restitution=RESTITUTION), disk_masses([1.0, 1.0]))
    positions, velocities = [(3.0, 5.0), (6.0, 5.0)], [(1.0, 0.0), (-1.0, 0.0)]
    with disk_scene(positions, 1.0, ((0.0, 10.0), (0.0, 10.0)), law, velocities=velocities) as session:
        value = "yes" if reneighbor else "no"
        session.commands(
            ("neighbor", 0.01, "bin"),
            ("neigh_modify", "delay", 0, "every", 100000, "check", "yes"),
            ("timestep", 1e-4),  # 450 steps a contact: the restitution to 2e-3
            ("fix", "integrate", "all", "nve/disk", *(("reneighbor", value) if keyword else ())),
        )
        if not keyword:
            session.command("fix_modify", "integrate", "reneighbor", value)
        session.run(15000)
        return session.gather("v", 3)[:, 0]


@pytest.mark.parametrize("keyword", [True, False], ids=["fix keyword", "fix_modify"])
def test_reneighbor_builds_the_lists_before_disks_meet(keyword):
    # their surfaces meet after 10 000 steps, 200 half skins of travel each; with the lists
    # built in time they bounce back with the restitution's share of their speed (an equal
    # mass collision: v' = -e v), without they go through each other
    assert head_on(True, keyword) == pytest.approx([-RESTITUTION, RESTITUTION], rel=2e-3)
    assert np.array_equal(head_on(False, keyword), [1.0, -1.0])


def test_its_scalar_is_the_kinetic_energy_of_disks(tmp_path):
    # a confined gas, moving and spinning: translation plus rotation with I = m r^2 / 2,
    # against the arrays themselves and against LAMMPS's computes (erotate/sphere takes a
    # sphere's inertia, 2/5 m r^2: a disk's is 5/4 of it)
    scene, walls, _ = confined_scene()
    with scene as session:
        session.commands(
            *integrate_commands(),
            wall_fix_command("walls", "all", walls),
            ("velocity", "all", "create", 0.5, 7, "dist", "gaussian"),
            ("set", "group", "all", "omega", 0.0, 0.0, 3.0),
            ("compute", "translation", "all", "ke"),
            ("compute", "rotation", "all", "erotate/sphere"),
            ("thermo_style", "custom", "step", "c_translation", "c_rotation", "f_integrate"),
        )
        session.run(200)
        v, omega = session.gather("v", 3), session.gather("omega", 3)
        radius, mass = session.gather("radius", 1)[:, 0], session.gather("rmass", 1)[:, 0]
        energy = session.lmp.extract_fix("integrate", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
        parts = [session.fix_value("integrate", k) for k in range(2)]
        translation, rotation = session.compute_scalar("translation"), session.compute_scalar("rotation")
        computes = translation + 1.25 * rotation
    expected = 0.5 * np.sum(mass * (v[:, 0] ** 2 + v[:, 1] ** 2)) + 0.25 * np.sum(mass * radius**2 * omega[:, 2] ** 2)
    assert np.abs(omega[:, 2]).max() > 0.1 and energy > 0.0
    assert energy == pytest.approx(expected, rel=1e-12)
    assert energy == pytest.approx(computes, rel=1e-12)
    assert parts == pytest.approx([translation, 1.25 * rotation], rel=1e-12) and sum(parts) == pytest.approx(energy)
