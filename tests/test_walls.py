"""fix wall/biaxial against Newton's law, static equilibrium, restarts and MPI."""

import math

import numpy as np
import pytest

from granacoustics.engine.disks import disk_scene, integrate_commands
from granacoustics.engine.tokens import Expression
from granacoustics.engine.walls import Wall, wall_fix_command, wall_index, wall_state
from granacoustics.errors import LammpsError, ParameterError
from granacoustics.model.params import ContactParameters
from granacoustics.model.units import contact_law, disk_masses
from granacoustics.model.walls import SIDES, absorbing_wall

from conftest import run_on_ranks

KN = 2000.0
LAW = contact_law(ContactParameters(), disk_masses([1.0, 1.0]))


def box_walls(size=10.0, **right):
    """Fixed left, bottom, top walls and a right wall given by keywords."""
    return [Wall("left", 0.0, KN), Wall("bottom", 0.0, KN), Wall("top", size, KN), Wall("right", size, KN, **right)]


def lone_grain_scene(**right):
    """One grain in the middle of a 10 x 10 box: no wall touches a grain."""
    box = ((-1.0, 12.0), (-1.0, 12.0))
    scene = disk_scene([(5.0, 5.0)], 1.0, box, LAW, periodic=(False, False))
    return scene, box_walls(**right)


def test_outputs_are_read_by_name():
    walls = [
        Wall("left", 0.5, KN),
        Wall("bottom", 1.5, KN),
        Wall("top", 9.5, KN),
        Wall("right", 8.5, KN, motion="velocity", value=-0.25),
    ]
    scene, _ = lone_grain_scene()
    with scene as session:
        session.commands(*integrate_commands(), wall_fix_command("walls", "all", walls))
        session.run(0)
        state = wall_state(session, "walls")
        assert [state[s]["position"] for s in SIDES] == [0.5, 8.5, 1.5, 9.5]
        assert state["right"]["velocity"] == -0.25
        # a deck names the same value f_walls[7]
        session.command("variable", "v_right", "equal", f"f_walls[{wall_index('right', 'velocity')}]")
        assert session.lmp.extract_variable("v_right") == -0.25


def test_a_free_pressure_wall_follows_newton():
    # x(t) = x0 + v0 t - P L t^2 / (2 M): the pressure pushes the right wall to -x
    mass, length = 1.0, 10.0
    scene, walls = lone_grain_scene(motion="pressure", value="v_p", mass=mass)
    with scene as session:
        session.commands(
            *integrate_commands(), ("variable", "p", "equal", 1.0), wall_fix_command("walls", "all", walls)
        )
        session.run(100)
        x0, v0 = (wall_state(session, "walls")["right"][q] for q in ("position", "velocity"))
        t0 = session.lmp.get_thermo("time")
        session.command("variable", "p", "equal", 3.0)  # v0 != 0 from the first phase
        session.run(200)
        t = session.lmp.get_thermo("time") - t0
        x = wall_state(session, "walls")["right"]["position"]
    assert v0 < 0.0
    assert x == pytest.approx(x0 + v0 * t - 3.0 * length * t**2 / (2 * mass), rel=1e-12)


@pytest.mark.parametrize("skin", [0.05, 0.3, 2.0])
@pytest.mark.parametrize("reneighbor", [False, True], ids=["LAMMPS's check", "reneighbor yes"])
def test_a_wall_misses_no_grain_whatever_the_skin(skin, reneighbor):
    # the walls act on the grains within a skin of them, their lists made again when LAMMPS
    # builds its neighbour lists or a wall has moved half a skin. A pressure wall hits
    # a grain at rest, throws it at the opposite wall and back: with no skin (lists made at
    # every step, where the grain or a wall moved) the same motion, bitwise; also when the
    # integrator has the lists built (LAMMPS's own check then never in the run)
    def bounced(skin, reneighbor=False):
        scene, walls = lone_grain_scene(motion="pressure", value=2.0, mass=1.0)
        with scene as session:
            session.commands(("neighbor", skin, "bin"), *integrate_commands(), wall_fix_command("walls", "all", walls))
            if reneighbor:
                session.commands(
                    ("neigh_modify", "delay", 0, "every", 100000, "check", "yes"),
                    ("fix_modify", "integrate", "reneighbor", "yes"),
                )
            trajectory = []
            for _ in range(40):
                session.run(100, pre=False)
                state = wall_state(session, "walls")
                trajectory.append([*session.gather("x", 3)[0, :2], state["right"]["position"], state["left"]["force"]])
            return np.array(trajectory)

    reference, skinned = bounced(0.0), bounced(skin, reneighbor)
    assert np.ptp(reference[:, 0]) > 2.0 and np.count_nonzero(reference[:, 3]) > 0  # it crossed and hit the left
    assert np.array_equal(skinned, reference)


def test_a_delta_pulse_is_the_impulse_p_a_p_L_t_in_one_step():
    mass, length, p_star, p_a, t_star, pulse_step = 2.0, 10.0, 1.0, 1e-3, 1.0, 50
    pressure = Expression(f"{p_star!r}*(1+(step=={pulse_step})*{p_a!r}*{t_star!r}/dt)")
    scene, walls = lone_grain_scene(motion="pressure", value="v_p", mass=mass)
    with scene as session:
        session.commands(
            *integrate_commands(), ("variable", "p", "equal", pressure), wall_fix_command("walls", "all", walls)
        )
        momentum = []
        session.run(0)
        for _ in range(100):
            session.run(1, pre=False)
            momentum.append(mass * wall_state(session, "walls")["right"]["velocity"])
    steady = -p_star * length * LAW.timestep  # momentum the base pressure adds per step
    jumps = np.diff(momentum, prepend=0.0)
    kicked = np.flatnonzero(np.abs(jumps - steady) > 1e-9 * abs(steady))
    # velocity Verlet gives half of the pulse's force at each side of its step
    assert list(kicked) == [pulse_step - 1, pulse_step]
    assert momentum[-1] == pytest.approx(100 * steady - p_a * p_star * length * t_star, rel=1e-12)


def grains_in_a_box(n_side=8, spacing=1.25, seed=2):
    """A loose square array of polydisperse disks, diameter about 1, in a box of walls."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side))
    positions = spacing * (np.column_stack([i.ravel(), j.ravel()]) + 0.5)
    positions += rng.uniform(-0.05, 0.05, size=positions.shape)
    diameters = rng.uniform(0.9, 1.1, size=len(positions))
    return positions, diameters, n_side * spacing


def confined_scene(pressure=1.0, mass=0.1, right_mu=0.0):
    positions, diameters, size = grains_in_a_box()
    law = contact_law(ContactParameters(restitution=0.5), disk_masses(diameters))
    walls = [
        Wall("left", 0.0, law.kn, law.gamma_n),
        Wall("bottom", 0.0, law.kn, law.gamma_n),
        Wall(
            "right",
            size,
            law.kn,
            law.gamma_n,
            motion="pressure",
            value=pressure,
            mass=mass,
            mu=right_mu,
            kt=law.kt,
            gammat=law.gamma_t,
        ),
        Wall("top", size, law.kn, law.gamma_n, motion="pressure", value=pressure, mass=mass),
    ]
    box = ((-2.0, size + 2.0), (-2.0, size + 2.0))
    return disk_scene(positions, diameters, box, law, periodic=(False, False)), walls, law


def test_a_confined_packing_comes_to_rest_with_the_wall_force_p_times_l():
    pressure = 20.0
    scene, walls, law = confined_scene(pressure)
    with scene as session:
        session.commands(
            *integrate_commands(),
            wall_fix_command("walls", "all", walls),
            ("fix", "calm", "all", "viscous", 0.2),
            ("compute", "ke", "all", "ke"),
        )
        session.run(30_000)
        state = wall_state(session, "walls")
        kinetic = session.lmp.get_thermo("c_ke")
    height = state["top"]["position"] - state["bottom"]["position"]
    width = state["right"]["position"] - state["left"]["position"]
    assert kinetic < 1e-12
    # the grains push the right wall to +x and the top wall to +y
    assert state["right"]["force"] == pytest.approx(pressure * height, rel=1e-3)
    assert state["top"]["force"] == pytest.approx(pressure * width, rel=1e-3)
    # and the fixed walls hold the same forces
    assert -state["left"]["force"] == pytest.approx(pressure * height, rel=1e-3)
    assert state["right"]["contacts"] >= 4


def test_a_pressure_variable_may_use_the_pair_virial():
    # the wall schedules the computes its variable invokes for the next step: the pair
    # virial is tallied at every step it is asked for (else LAMMPS stops: "Virial was not
    # tallied on needed timestep"), and the wall moves as under the constant it equals
    def squeeze(pressure, *commands):
        scene, walls, _ = confined_scene(pressure)
        with scene as session:
            session.commands(*integrate_commands(), *commands, wall_fix_command("walls", "all", walls))
            session.run(300)
            return wall_state(session, "walls")

    constant = squeeze(20.0)
    using_virial = squeeze(
        "v_p",
        ("compute", "pair_stress", "all", "pressure", "NULL", "pair"),
        ("variable", "p", "equal", Expression("20.0+0.0*c_pair_stress[1]")),
    )
    assert using_virial == constant
    assert constant["right"]["contacts"] >= 1


def test_wall_friction_caps_the_tangential_force_at_mu_f_n():
    # a grain pressed on the bottom wall, rotation held, pushed along it at 2 mu F_n:
    # it slides with the acceleration (F_push - mu F_n) / m
    mu, load, m = 0.2, 2.0, disk_masses(1.0)
    walls = [
        Wall("left", -50.0, KN),
        Wall("right", 50.0, KN),
        Wall("top", 50.0, KN),
        Wall("bottom", 0.0, KN, mu=mu, kt=KN / 2),
    ]
    box = ((-51.0, 51.0), (-1.0, 51.0))
    with disk_scene([(0.0, 0.5 - load / KN)], 1.0, box, LAW, periodic=(False, False)) as session:
        session.commands(
            *integrate_commands(rotation=False),
            wall_fix_command("walls", "all", walls),
            ("fix", "push", "all", "addforce", 2 * mu * load, -load, 0.0),
        )
        session.run(200)
        v1, t1 = session.gather("v", 3)[0, 0], session.lmp.get_thermo("time")
        session.run(200)
        v2, t2 = session.gather("v", 3)[0, 0], session.lmp.get_thermo("time")
    assert (v2 - v1) / (t2 - t1) == pytest.approx(mu * load / m, rel=1e-6)


@pytest.mark.parametrize("rule, drop", [("lammps", 1.0), ("paper", 0.0)])
def test_a_wall_contact_that_stops_sliding_keeps_its_slip_rules_force(rule, drop):
    # a grain pressed on the bottom wall dragged along it, then stopped dead: on the next
    # step |F_t| = mu F_n less gamma_t v (LAMMPS's rule, the spring kept the dashpot's
    # share) or less nothing (the paper's, D_t = -F_t / Kt), F_n of the last sliding step
    mu, load, gammat = 0.2, 2.0, 1.0
    speed = 0.3 * mu * load / gammat
    bottom = Wall("bottom", 0.0, KN, mu=mu, kt=KN / 2, gammat=gammat, slip_rule=rule)
    walls = [Wall("left", -50.0, KN), Wall("right", 50.0, KN), Wall("top", 50.0, KN), bottom]
    box = ((-51.0, 51.0), (-1.0, 51.0))
    with disk_scene([(0.0, 0.5 - load / KN)], 1.0, box, LAW, periodic=(False, False)) as session:
        session.commands(
            wall_fix_command("walls", "all", walls),
            ("fix", "drag", "all", "move", "linear", speed, 0.0, 0.0),
            ("run", 100),
        )
        cap = mu * abs(wall_state(session, "walls")["bottom"]["force"])
        assert abs(session.gather("f", 3)[0, 0]) == pytest.approx(cap, rel=1e-12)  # sliding
        session.commands(("unfix", "drag"), ("fix", "drag", "all", "move", "linear", 0.0, 0.0, 0.0), ("run", 1))
        stopped = abs(session.gather("f", 3)[0, 0])
    assert (cap - stopped) / (gammat * speed) == pytest.approx(drop, abs=1e-9)


def springs_by_atom_id(session):
    """The per-atom tangential springs of the walls, in atom ID order (serial run)."""
    ids = session.numpy.extract_atom("id")[: session.lmp.extract_global("nlocal")]
    return session.numpy.extract_fix("walls", 1, 2)[np.argsort(ids)].copy()


def test_restart_keeps_walls_and_their_springs(tmp_path):
    restart = tmp_path / "walls.restart"
    scene, walls, law = confined_scene(pressure=20.0, right_mu=0.5)
    command = wall_fix_command("walls", "all", walls)
    with scene as session:
        session.commands(*integrate_commands(), command)
        session.run(3000)
        session.command("write_restart", restart)
        saved = wall_state(session, "walls")
        springs = springs_by_atom_id(session)
    assert np.count_nonzero(springs[:, SIDES.index("right")]) > 0  # the history is not trivial

    def replay():
        from granacoustics.engine.contact import pair_commands
        from granacoustics.engine.session import Session

        with Session() as session:
            session.commands(
                ("read_restart", restart),
                *pair_commands(law),
                ("comm_modify", "vel", "yes"),
                *integrate_commands(),
                command,
            )
            session.run(0)
            start = wall_state(session, "walls"), springs_by_atom_id(session)
            session.run(500)
            return start, wall_state(session, "walls")

    (state, restored_springs), after = replay()
    for side in SIDES:
        assert state[side]["position"] == saved[side]["position"]
        assert state[side]["velocity"] == saved[side]["velocity"]
    assert np.array_equal(restored_springs, springs)
    assert replay()[1] == after  # replays of one checkpoint are bitwise identical


def test_wall_trajectory_is_the_same_on_two_ranks():
    runs = {ranks: run_on_ranks("mpi_wall_trajectory.py", ranks) for ranks in (1, 2)}
    assert np.allclose(runs[2]["trajectory"], runs[1]["trajectory"], rtol=1e-10, atol=0.0)
    assert runs[1]["trajectory"][0] != runs[1]["trajectory"][-1]  # the wall moved


@pytest.mark.parametrize(
    "arguments, message",
    [
        (("left", 0, "fixed", "kn", 1), "needs all four walls, right is missing"),
        (("left", 0, "fixed"), "left requires kn > 0"),
        (("left", 0, "wobbly", "kn", 1), "left motion must be fixed, velocity or pressure, got wobbly"),
        (("left", 0, "fixed", "kn", -1), "left kn must be >= 0, got -1"),
        (("left", 0, "fixed", "kn", 1, "stiffness", 2), "Unknown fix wall/biaxial left keyword: stiffness"),
        (("left", 0, "fixed", "kn", 1, "mu", 0.2), "left with mu > 0 requires kt > 0"),
        (("left", 0, "fixed", "kn", 1, "slip", "soft"), "left slip must be lammps, paper or activation, got soft"),
        (("right", 1, "pressure", 1.0, "kn", 1), "right pressure needs the keyword mass"),
        (("right", 1, "pressure", 1.0, "mass", -1, "kn", 1), "right mass must be > 0, got -1"),
        (("top", 1, "velocity"), "Illegal fix wall/biaxial top velocity command: missing argument"),
        (("middle", 1, "fixed"), "expected left, right, bottom or top, got middle"),
        (("left", 0, "fixed", "kn", 1, "left", 0, "fixed", "kn", 1), "wall left given twice"),
    ],
)
def test_bad_wall_keywords_are_errors_naming_them(arguments, message):
    scene, _ = lone_grain_scene()
    with scene as session:
        with pytest.raises(LammpsError, match=message.replace("(", r"\(")):
            session.command("fix", "walls", "all", "wall/biaxial", *arguments)


def test_python_walls_refuse_bad_values():
    with pytest.raises(ParameterError, match="right mass = 0.0: must be in"):
        Wall("right", 1.0, KN, motion="pressure", value=1.0, mass=0.0)
    with pytest.raises(ParameterError, match="left kn = -1.0"):
        Wall("left", 0.0, -1.0)
    with pytest.raises(ParameterError, match="rule = 'soft'"):
        absorbing_wall(KN, 256, 0.01, rule="soft")


def test_the_absorbing_wall_is_the_papers():
    # stiffness Kn / sqrt(N); the longest mode (mass M = N m on sqrt(N) springs) critically damped
    n, m = 16384, 1.0 / 16384
    k, gamma = absorbing_wall(KN, n, m)
    assert k == pytest.approx(KN / 128)
    omega = math.sqrt(128 * k / (n * m))
    assert 128 * gamma == pytest.approx(2.0 * n * m * omega)


@pytest.mark.parametrize(
    "wall, tolerance",
    [("stiff", 1e-3), ("longest_mode", 5e-3), ("grain", 5e-3)],
)
def test_reflection_of_a_pulse_matches_impedance_theory(wall, tolerance):
    from granacoustics.runs.absorption import chain_reflection, impedance_reflection

    m = float(disk_masses(1.0))
    if wall == "stiff":
        k, gamma = KN, 0.0
    else:  # the absorbing wall of a 128 x 128 packing
        k, gamma = absorbing_wall(KN, 128 * 128, m, rule=wall)
    measured = chain_reflection(k, gamma, width=10.0)
    assert measured == pytest.approx(impedance_reflection(k, gamma, KN, m, 10.0), abs=tolerance)
    if wall == "longest_mode":
        assert measured < 0.2  # the paper's wall absorbs most of a pulse
