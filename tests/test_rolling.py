"""Rolling resistance, fix rolling/resistance and pair gran/hooke/disk's `rolling`, against
LAMMPS's own rolling sds and against Newton's law."""

import dataclasses
import math

import numpy as np
import pytest

from granacoustics.engine.contact import pair_commands, stock_pair_commands
from granacoustics.engine.disks import disk_scene, integrate_commands, sample
from granacoustics.engine.session import Session
from granacoustics.errors import LammpsError
from granacoustics.model.params import ContactParameters
from granacoustics.model.units import contact_law, disk_masses
from granacoustics.runs.verify import triangular_lattice

M = float(disk_masses(1.0))
LAW = contact_law(ContactParameters(), [M, M])
ROLLING = dict(k=0.25 * LAW.kn, gamma=0.5 * LAW.gamma_n, mu=0.05)


def rolling_tokens(k, gamma, mu, law=LAW, fix_id="rolling"):
    return (
        "fix",
        fix_id,
        "all",
        "rolling/resistance",
        "kn",
        law.kn,
        "gamman",
        law.gamma_n,
        "k",
        k,
        "gamma",
        gamma,
        "mu",
        mu,
    )


IMPLEMENTATIONS = ("fix", "pair")


def rolling_commands(k, gamma, mu, law=LAW, implementation="fix", rule=None):
    """Rolling resistance for the session's disks: fix rolling/resistance, or the pair style
    issued again with its `rolling` keyword (and `rule`, the slip rule, if given)."""
    if implementation == "fix":
        return ((*rolling_tokens(k, gamma, mu, law), *(("slip", rule) if rule else ())),)
    law = dataclasses.replace(law, slip_rule=rule) if rule else law
    return pair_commands(law, (k, gamma, mu))


def sds_pair(k, gamma, mu):
    """LAMMPS's own law: pair granular with `rolling sds`."""
    style, coeff = stock_pair_commands(LAW)
    return style, (*coeff, "rolling", "sds", k, gamma, mu)


def spinning_pair(session, pair=None, spins=(0.5, -0.3)):
    """Two disks pressed together, spinning against each other."""
    load = LAW.kn * 1e-3
    if pair:
        session.commands(*pair)
    session.commands(
        *integrate_commands(),
        ("group", "one", "id", 1),
        ("group", "two", "id", 2),
        ("fix", "press1", "one", "addforce", load, 0.0, 0.0),
        ("fix", "press2", "two", "addforce", -load, 0.0, 0.0),
        ("set", "atom", 1, "omega", 0.0, 0.0, spins[0]),
        ("set", "atom", 2, "omega", 0.0, 0.0, spins[1]),
    )


def two_disks():
    return disk_scene([(0.0, 0.0), (1.0 - 1e-3, 0.0)], 1.0, ((-3.0, 4.0), (-3.0, 3.0)), LAW)


def spin_history(session, steps=5000, every=10):
    return sample(
        session,
        steps // every,
        every,
        lambda s: np.concatenate([s.gather("omega", 3)[:, 2], s.gather("torque", 3)[:, 2]]),
    )


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
@pytest.mark.parametrize("spins", [(0.5, -0.3), (0.005, -0.005)], ids=["slider", "spring"])
def test_torques_agree_with_lammps_rolling_sds(spins, implementation):
    with two_disks() as session:
        spinning_pair(session, sds_pair(**ROLLING), spins)
        lammps_sds = spin_history(session)
    with two_disks() as session:
        spinning_pair(session, spins=spins)
        session.commands(*rolling_commands(**ROLLING, implementation=implementation))
        ours = spin_history(session)
    omega, torque = ours[:, :2], ours[:, 2:]
    assert np.max(np.abs(torque)) > 1e-3  # the rolling torque is at work
    assert np.ptp(omega[:, 0]) > 0.5 * abs(spins[0])  # and changes the spins
    scale = np.max(np.abs(lammps_sds), axis=0)
    assert np.max(np.abs(ours - lammps_sds) / scale) < 1e-9


def test_zero_coefficients_change_nothing_bitwise():
    rng = np.random.default_rng(4)
    positions, box = triangular_lattice(10, 10, 0.999)
    velocities = rng.normal(0.0, 0.05, size=positions.shape)
    omegas = rng.normal(0.0, 0.5, size=len(positions))

    def run(with_fix):
        with disk_scene(positions, 1.0, box, LAW, velocities=velocities, omegas=omegas) as session:
            session.commands(*integrate_commands())
            if with_fix:
                session.command(*rolling_tokens(0.0, 0.0, 0.0))
            session.run(2000)
            return [session.gather(q, 3) for q in ("x", "v", "omega")]

    for with_fix, without in zip(run(True), run(False)):
        assert np.array_equal(with_fix, without)


BASE_RADIUS, RADIUS, LOAD = 100.0, 0.5, LAW.kn * 1e-3
R_EFF = BASE_RADIUS * RADIUS / (BASE_RADIUS + RADIUS)


def disk_on_base(law, velocity=0.0, omega=0.0):
    """A unit disk pressed (overlap LOAD / kn) on top of a fixed disk of radius 100."""
    top = BASE_RADIUS + RADIUS - LOAD / law.kn
    box = ((-BASE_RADIUS - 2, BASE_RADIUS + 2), (-BASE_RADIUS - 2, BASE_RADIUS + 3))
    positions, diameters = [(0.0, 0.0), (0.0, top)], [2 * BASE_RADIUS, 1.0]
    velocities, omegas = [(0, 0), (velocity, 0)], [0.0, omega]
    return disk_scene(
        positions, diameters, box, law, periodic=(False, False), velocities=velocities, omegas=omegas, binned=False
    )


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_a_disk_rolling_on_a_fixed_disk_slows_down_and_stops(implementation):
    # rolling without slipping with a resisting torque mu_r R_eff F_n:
    # dv/dt = -R mu_r R_eff F_n / (I + m R^2), I = m R^2 / 2 for a disk
    law = contact_law(ContactParameters(mu=0.5), [M, M])
    v0, mu_r = 0.1, 0.05
    deceleration = RADIUS * mu_r * R_EFF * LOAD / (1.5 * M * RADIUS**2)
    stop_time = v0 / deceleration
    with disk_on_base(law, v0, -v0 / RADIUS) as session:
        session.commands(
            ("group", "rolling", "id", 2),
            *integrate_commands("rolling"),
            ("fix", "load", "rolling", "addforce", 0.0, -LOAD, 0.0),
            # a critically damped rolling spring: the disk comes to rest, not to ringing
            *rolling_commands(law.kn / 4, 2 * math.sqrt(law.kn / 4 * 1.5 * M), mu_r, law, implementation),
        )
        every = 20
        n = int(2 * stop_time / (every * law.timestep))
        v = sample(session, n, every, lambda s: s.gather("v", 3)[1, 0])
    t = every * law.timestep * np.arange(1, n + 1)
    slowing = (t > 0.1 * stop_time) & (t < 0.8 * stop_time)
    assert -np.polyfit(t[slowing], v[slowing], 1)[0] == pytest.approx(deceleration, rel=1e-2)
    stopped = t > 1.2 * stop_time
    assert np.max(np.abs(v[stopped])) < 1e-3 * v0


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
@pytest.mark.parametrize("rule, drop", [("lammps", 1.0), ("paper", 0.0)])
def test_a_rolling_contact_that_stops_keeps_its_slip_rules_torque(rule, drop, implementation):
    # a frictionless disk held spinning on a fixed one (nothing integrates: its rolling spring
    # advances at a constant v_roll until it slides at the cap), then stopped dead: its
    # rolling torque drops by R_eff gamma v_roll (LAMMPS's rule) or not at all (the paper's)
    law = contact_law(ContactParameters(mu=0.0), [M, M])
    k, gamma, mu_r = law.kn / 4, 0.5 * law.gamma_n, 0.05
    v_roll = 0.3 * mu_r * LOAD / gamma  # the dashpot alone is 30 % of the cap
    with disk_on_base(law, omega=-v_roll / R_EFF) as session:
        session.commands(*rolling_commands(k, gamma, mu_r, law, implementation, rule), ("run", 1000))
        sliding_torque = abs(session.gather("torque", 3)[1, 2])
        session.commands(("set", "atom", 2, "omega", 0.0, 0.0, 0.0), ("run", 1))
        stopped_torque = abs(session.gather("torque", 3)[1, 2])
    assert sliding_torque == pytest.approx(R_EFF * mu_r * LOAD, rel=1e-9)  # at the cap
    assert (sliding_torque - stopped_torque) / (R_EFF * gamma * v_roll) == pytest.approx(drop, abs=1e-9)


def pressed_from(restart, *commands):
    """The two disks read back from `restart`, pressed again, with `commands` (the pair style,
    rolling resistance); their spins and torques after 1000 more steps."""
    with Session() as session:
        session.commands(
            ("read_restart", restart),
            *commands,
            ("comm_modify", "vel", "yes"),
            *integrate_commands(),
            ("fix", "press1", "one", "addforce", LAW.kn * 1e-3, 0.0, 0.0),
            ("fix", "press2", "two", "addforce", -LAW.kn * 1e-3, 0.0, 0.0),
        )
        return spin_history(session, 1000)[-1]


@pytest.mark.parametrize("implementation", IMPLEMENTATIONS)
def test_the_rolling_history_survives_a_restart(tmp_path, implementation):
    # slow spins: the rolling spring sticks, and holds a torque across the restart file
    restart = tmp_path / "rolling.restart"
    rolling = (ROLLING["k"], ROLLING["gamma"], ROLLING["mu"])
    with two_disks() as session:
        spinning_pair(session, spins=(0.005, -0.005))
        session.commands(*rolling_commands(**ROLLING, implementation=implementation))
        session.run(1000)
        session.command("write_restart", restart)
        reference = spin_history(session, 1000)[-1]
    if implementation == "fix":
        kept = pressed_from(restart, *pair_commands(LAW), rolling_tokens(**ROLLING))
        # another ID: the restart's history is not given to it
        lost = pressed_from(restart, *pair_commands(LAW), rolling_tokens(**ROLLING, fix_id="fresh"))
    else:
        kept = pressed_from(restart, *pair_commands(LAW, rolling))
        lost = pressed_from(restart, *pair_commands(LAW))  # without the torque the history held
    scale = np.max(np.abs(reference))
    assert np.max(np.abs(kept - reference)) / scale < 1e-6  # a restart differs at rounding level
    assert np.max(np.abs(lost - reference)) / scale > 1e-2


@pytest.mark.parametrize(
    "arguments, message",
    [
        (("kn", 1.0, "gamman", 0.0, "k", 1.0, "gamma", 1.0), "requires the keywords kn, gamman, k, gamma and mu"),
        (("kn", 1.0, "gamman", 0.0, "k", -1.0, "gamma", 1.0, "mu", 0.1), "k must be >= 0, got -1"),
        (("kn", 1.0, "twist", 1), "Unknown fix rolling/resistance keyword: twist"),
        (("kn", 1.0, "slip", "soft"), "slip must be lammps, paper or activation, got soft"),
        (("k", 1.0, "gamma"), "Illegal fix rolling/resistance gamma command: missing argument"),
    ],
)
def test_bad_keywords_are_errors_naming_them(arguments, message):
    with two_disks() as session:
        with pytest.raises(LammpsError, match=message):
            session.command("fix", "rolling", "all", "rolling/resistance", *arguments)
