"""The contact law and integrator checked against analytic results.

Each check_* function runs a small LAMMPS scene through Session and returns
Check records: the measured value, the analytic one and the tolerance. The
same functions are the pytest suite (tests/test_verify.py) and the command
`granacoustics verify`.
"""

import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from ..engine.contact import pair_commands, sliding_counts
from ..engine.decks import deck_path
from ..engine.disks import disk_scene, integrate_commands, sample
from ..engine.session import Session
from ..measure.signals import front_speed, peak_times
from ..model.params import ContactParameters, check_number
from ..model.scene import load_run_scene
from ..model.units import (
    acoustic_time,
    contact_law,
    contact_time,
    damping_ratio,
    disk_kinetic_energy,
    disk_masses,
    restitution,
)
from .states import checkpoint_setup


@dataclass(frozen=True)
class Check:
    """One measured value against its reference.

    mode "relative": |measured - expected| <= tolerance |expected|;
    "absolute": |measured - expected| <= tolerance; "at_most": measured <= expected.
    """

    name: str
    measured: float
    expected: float
    tolerance: float
    mode: str = "relative"

    def __post_init__(self):
        # numpy scalars in, plain floats out (JSON, tables)
        object.__setattr__(self, "measured", float(self.measured))
        object.__setattr__(self, "expected", float(self.expected))

    @property
    def error(self):
        if self.mode == "relative":
            return abs(self.measured - self.expected) / abs(self.expected)
        return abs(self.measured - self.expected)

    @property
    def passed(self):
        if self.mode == "at_most":
            return self.measured <= self.expected
        return self.error <= self.tolerance

    def as_dict(self):
        return {**asdict(self), "error": self.error, "passed": self.passed}


# the checks use unit disks of unit area density: masses in units of rho d^2
UNIT_MASS = float(disk_masses(1.0))


# ---------------------------------------------------------------- binary collision


def _collision(restitution_coefficient, kn_over_p, steps_per_contact):
    """Restitution and contact time of two equal disks colliding head on."""
    d, m = 1.0, UNIT_MASS
    contact = ContactParameters(
        kn_over_p=kn_over_p,
        restitution=restitution_coefficient,
        mu=0.0,
        timestep_fraction=1.0 / steps_per_contact,
    )
    law = contact_law(contact, [m, m])
    m_eff = m / 2.0
    v0 = 0.01
    # the dashpot force jumps at first touch: let it start on a step, not between two
    gap = 2.0 * v0 * (10 - 1e-6) * law.timestep
    x = 0.5 * (d + gap)
    n_steps = int((gap / (2 * v0) + 1.2 * law.contact_time) / law.timestep) + 20
    with disk_scene(
        [(-x, 0.0), (x, 0.0)], d, ((-5.0, 5.0), (-5.0, 5.0)), law, velocities=[(v0, 0.0), (-v0, 0.0)]
    ) as session:
        session.commands(*integrate_commands())

        def read(s):
            x, v, f = (s.gather(name, 3)[:, 0] for name in ("x", "v", "f"))
            return s.lmp.get_thermo("time"), x[1] - x[0], v[1] - v[0], (f[1] - f[0]) / (2 * m_eff)

        t, separation, v_rel, a_rel = sample(session, n_steps, 1, read).T
    overlap = d - separation
    touching = np.flatnonzero(overlap > 0.0)
    first, last = touching[0], touching[-1]
    if last + 1 >= len(t):
        raise RuntimeError("collision not finished within the sampled time")
    # the overlap returns to zero between samples `last` and `last + 1`: interpolate
    # its time, and carry the velocity of the last sample in contact to that time
    t_end = t[last] + (t[last + 1] - t[last]) * overlap[last] / (overlap[last] - overlap[last + 1])
    v_end = v_rel[last] + a_rel[last] * (t_end - t[last])
    t_start = t[first]
    return law, v_end / (2.0 * v0), t_end - t_start


def check_collision(restitution_coefficient=0.92, kn_over_p=2000.0, steps_per_contact=1000):
    """Two equal disks collide head on: restitution (the velocity ratio when the
    overlap returns to zero) and contact time, against the spring-dashpot's analytic values.

    LAMMPS's dashpot acts on the half-step velocity, a first-order error in dt
    that the restitution of a strongly damped contact amplifies (1.9 % at
    e = 0.01 with dt = t_c/2000). The values checked are Richardson-extrapolated
    to dt -> 0 from runs at t_c/N and t_c/2N; the error of the finer run alone is
    what a user's run at that timestep carries.
    """
    # d ln(e) / d zeta grows without bound as e -> 0: refine the timestep with it
    zeta = damping_ratio(restitution_coefficient)
    sensitivity = math.pi / (1.0 - zeta**2) ** 1.5
    steps_per_contact *= max(1, math.ceil(sensitivity / 5.0))
    law, e_coarse, t_coarse = _collision(restitution_coefficient, kn_over_p, steps_per_contact)
    _, e_fine, t_fine = _collision(restitution_coefficient, kn_over_p, 2 * steps_per_contact)
    m_eff = UNIT_MASS / 2.0
    label = f"(e = {restitution_coefficient:g}, dt -> 0 from t_c/{steps_per_contact}, t_c/{2 * steps_per_contact})"
    return [
        Check(f"collision: restitution {label}", 2 * e_fine - e_coarse, restitution(law.kn, law.gamma_n, m_eff), 1e-3),
        Check(
            f"collision: contact time / t* {label}",
            2 * t_fine - t_coarse,
            contact_time(law.kn, law.gamma_n, m_eff),
            1e-3,
        ),
    ]


# ---------------------------------------------------------------- Coulomb sliding

# a small disk on a disk 100 times larger: locally a flat surface, still a disk-disk contact
_BASE_RADIUS = 100.0


def _sliding_scene(mu, restitution_coefficient=0.92, timestep_fraction=1.0 / 100, slip_rule="lammps", slip_steps=0):
    """A slider on a large base disk, pressed on it; slip_steps: Eq. 13's tau in timesteps."""
    d, m = 1.0, UNIT_MASS
    contact = ContactParameters(restitution=restitution_coefficient, mu=mu, timestep_fraction=timestep_fraction)
    if slip_rule == "activation":
        probe = contact_law(contact, [m, m])
        contact = replace(contact, slip_rule=slip_rule, slip_time=slip_steps * probe.timestep / acoustic_time(probe.kn))
    else:
        contact = replace(contact, slip_rule=slip_rule)
    law = contact_law(contact, [m, m])
    load = law.kn * 1e-3 * d  # normal load: overlap 1e-3 d at rest
    # the slider travels in proportion to mu; on the base's slope theta (travel / radius) the
    # load drives it by theta F_n and a push of 2 mu F_n shifts F_n by 2 mu theta F_n: against
    # the net sliding force mu F_n that is (1 + 2 mu^2) travel / (mu radius), constant in mu
    # once the radius grows as 1 + 2 mu^2
    radius = _BASE_RADIUS * (1.0 + 2.0 * mu**2)
    top = radius + 0.5 * d - load / law.kn
    box = ((-radius - 2.0, radius + 2.0), (-radius - 2.0, radius + 3.0))
    scene = disk_scene([(0.0, 0.0), (0.0, top)], [2 * radius, d], box, law, periodic=(False, False), binned=False)
    return scene, law, load, m


def _contact_forces(session, external):
    """(F_n, |F_t|) the base exerts on the slider: the slider's force minus the
    external one, split along the line of centres. This is the force of the
    last step, computed with the velocities the pair style saw."""
    x = session.gather("x", 3)[:, :2]
    contact = session.gather("f", 3)[1, :2] - external
    normal = (x[1] - x[0]) / np.linalg.norm(x[1] - x[0])
    f_n = contact @ normal
    return f_n, float(np.linalg.norm(contact - f_n * normal))


def _sliding_contacts(session):
    return sliding_counts(session, "sliding")["sliding_contacts"]


def check_coulomb(mu=0.2, push_ratio=2.0):
    """A disk pressed on another (rotation held) and pushed sideways with push_ratio
    mu F_n: it slides with |F_t| = mu F_n and the acceleration of Newton's law,
    then, unpushed, decelerates at mu F_n / m and sticks within the tangential
    spring's elastic range mu F_n / Kt."""
    scene, law, load, m = _sliding_scene(mu)
    push = push_ratio * mu * load
    with scene as session:
        session.commands(
            ("group", "base", "id", 1),
            ("group", "slider", "id", 2),
            *integrate_commands("slider", rotation=False),
            ("variable", "push", "equal", push),
            ("fix", "load", "slider", "addforce", "v_push", -load, 0.0),
            ("fix", "sliding", "all", "sliding/contacts", 1, "mu", mu),
        )
        current_push = push

        def read(s):
            return (
                s.lmp.get_thermo("time"),
                s.gather("x", 3)[1, 0],
                s.gather("v", 3)[1, 0],
                *_contact_forces(s, np.array([current_push, -load])),
                _sliding_contacts(s),
            )

        # the stuck spring reaches the cap within a sixth of its period: push for one period
        push_time = 2.0 * math.pi * math.sqrt(m / law.kt)
        pushed = sample(session, int(push_time / law.timestep), 1, read)
        session.command("variable", "push", "equal", 0.0)
        current_push = 0.0
        # decelerating from v1 takes v1 m / (mu F_n); watch twice that long
        v1 = pushed[-1, 2]
        unpushed = sample(session, int(2 * v1 * m / (mu * load) / law.timestep), 1, read)
    t, x, v, f_n, f_t, n_sliding = np.concatenate([pushed, unpushed]).T
    in_push = np.arange(len(t)) < len(pushed)
    sliding = n_sliding > 0
    # during the push the contact first loads its spring, then slides
    slide_push = in_push & sliding
    acceleration = np.polyfit(t[slide_push], v[slide_push], 1)[0]
    stopped_at = np.flatnonzero(~in_push & ~sliding)[0]
    stuck = np.arange(len(t)) >= stopped_at
    slip_range = mu * load / law.kt
    cap_ratio = f_t[sliding] / (mu * f_n[sliding])
    return [
        Check(
            "Coulomb: |F_t| / (mu F_n) while sliding (worst sample)",
            float(cap_ratio[np.argmax(np.abs(cap_ratio - 1.0))]),
            1.0,
            1e-9,
        ),
        Check(
            "Coulomb: sliding acceleration (Newton: (F_push - mu F_n) / m)", acceleration, (push - mu * load) / m, 1e-3
        ),
        Check(
            "Coulomb: time to stop after the push (v1 m / (mu F_n))",
            t[stopped_at] - t[len(pushed) - 1],
            v1 * m / (mu * load),
            1e-2,
        ),
        Check(
            "Coulomb: sliding samples after it stopped", float(np.count_nonzero(sliding[stuck])), 0.0, 0.0, "absolute"
        ),
        Check(
            "Coulomb: excursion after it stopped / (mu F_n / Kt)",
            float(np.ptp(x[stuck]) / slip_range),
            2.0,
            0.0,
            "at_most",
        ),
    ]


def check_slip_rule(mu=0.2):
    """The two slip rules at an abrupt stop (see contact.py).

    The slider is dragged at constant speed v so that the contact slides, then
    stopped dead. On the next step LAMMPS's |F_t| is mu F_n - gamma_t v (its
    spring kept the dashpot's share), the paper's (D_t = -F_t / Kt) stays at
    mu F_n, F_n of the last sliding step: the drop, in units of gamma_t v, is 1
    for LAMMPS's rule and 0 for the paper's.
    """
    return [_abrupt_stop(mu, "lammps", 1.0, 1e-3, "relative"), _abrupt_stop(mu, "paper", 0.0, 1e-9, "absolute")]


def _abrupt_stop(mu, rule, expected, tolerance, mode):
    scene, law, load, m = _sliding_scene(mu, slip_rule=rule)
    speed = 0.3 * mu * load / law.gamma_t  # LAMMPS's drop is 30 % of the cap
    with scene as session:
        session.commands(
            ("group", "slider", "id", 2),
            ("fix", "drag", "slider", "move", "linear", speed, 0.0, 0.0),
            ("fix", "sliding", "all", "sliding/contacts", 1, "mu", mu),
        )
        read = lambda s: (*_contact_forces(s, np.zeros(2)), _sliding_contacts(s))  # noqa: E731
        drag = sample(session, 100, 1, read)
        session.commands(("unfix", "drag"), ("fix", "drag", "slider", "move", "linear", 0.0, 0.0, 0.0))
        ((f_n, f_t, n_sliding),) = sample(session, 1, 1, read)
    if not np.all(drag[10:, 2] == 1):
        raise RuntimeError("the dragged contact did not slide")
    return Check(
        f"slip rule {rule}: drop of |F_t| at an abrupt stop / (gamma_t v) ({rule}'s: {expected:g})",
        # against the cap the spring was last set to (the stop changes F_n's damping part)
        (mu * drag[-1, 0] - f_t) / (law.gamma_t * speed),
        expected,
        tolerance,
        mode,
    )


def check_slip_activation(mu=0.2, slip_steps=20.0):
    """Eq. 13 against its analytic solutions. A slider dragged at constant v_t under a
    constant F_n settles at D_t - D_c = v_t tau: a steady |F_t| = mu F_n + Kt v_t tau. When
    the drag stops, D_t relaxes to D_c as exp(-t/tau), and so does |F_t| - mu F_n (the
    exact relaxation over a step keeps the ratio of two steps at exp(-dt/tau)). With tau
    far below dt the law is the paper's slip rule: |F_t| = mu F_n while sliding, and no drop
    at an abrupt stop (the stop relaxes the excess v_t tau within a step: a drop of
    gamma_t v_t tau / dt, 1e-9 of gamma_t v_t here)."""
    resolved = _dragged_and_stopped(mu, slip_steps)
    limit = _dragged_and_stopped(mu, 1e-9)
    # the steps whose excess stands well above the rounding of the cap (it is e (Kt a - gamma_t
    # (1 - a) / dt), a = exp(-dt/tau): below the cap when the relaxation's dashpot outweighs)
    excess = resolved["excess"][np.abs(resolved["excess"]) > 1e-6 * np.abs(resolved["excess"][0])]
    decay_rate = np.median(-np.log(excess[1:] / excess[:-1])) / resolved["timestep"]
    return [
        Check(
            f"slip activation (tau = {slip_steps:g} dt): steady |F_t| / (mu F_n + Kt v_t tau)",
            resolved["steady"],
            1.0,
            1e-6,
        ),
        Check(
            f"slip activation (tau = {slip_steps:g} dt): decay rate of |F_t| - mu F_n after the stop, x tau",
            decay_rate * resolved["tau"],
            1.0,
            1e-9,
        ),
        Check(
            "slip activation (tau = 1e-9 dt): sliding |F_t| / (mu F_n) (paper's rule: 1)", limit["sliding"], 1.0, 1e-6
        ),
        Check(
            "slip activation (tau = 1e-9 dt): drop of |F_t| at the stop / (gamma_t v) (paper's rule: 0)",
            limit["drop"],
            0.0,
            1e-6,
            "absolute",
        ),
    ]


def _dragged_and_stopped(mu, slip_steps):
    """The slider carried round the base at a constant distance (constant F_n, constant
    v_t), then stopped dead: |F_t| and F_n at each step."""
    scene, law, load, m = _sliding_scene(mu, slip_rule="activation", slip_steps=slip_steps)
    tau = law.slip_time
    speed = 0.3 * mu * load / law.gamma_t
    steps = int(20 * max(slip_steps, 1.0)) + 100
    with scene as session:
        x = session.gather("x", 3)
        lever = x[1, 1] - x[0, 1] - session.gather("radius", 1)[1, 0]  # the contact point's distance to the axis
        session.commands(
            ("group", "slider", "id", 2),
            # a rigid rotation about the base's centre: the contact point moves at `speed`
            ("fix", "drag", "slider", "move", "rotate", *x[0], 0.0, 0.0, 1.0, 2.0 * math.pi * lever / speed),
            ("fix", "sliding", "all", "sliding/contacts", 1, "mu", mu),
        )
        read = lambda s: (*_contact_forces(s, np.zeros(2)), _sliding_contacts(s))  # noqa: E731
        drag = sample(session, steps, 1, read)
        session.commands(("unfix", "drag"), ("set", "atom", 2, "vx", 0.0, "vy", 0.0, "omega", 0.0, 0.0, 0.0))
        stopped = sample(session, 40, 1, read)
    if not np.all(drag[steps // 2 :, 2] == 1):
        raise RuntimeError("the dragged contact did not slide")
    f_n, f_t = drag[-1, 0], drag[-1, 1]
    return {
        "tau": tau,
        "timestep": law.timestep,
        "steady": f_t / (mu * f_n + law.kt * speed * tau),
        "excess": stopped[:, 1] - mu * stopped[:, 0],
        "sliding": f_t / (mu * f_n),
        "drop": (mu * f_n - stopped[0, 1]) / (law.gamma_t * speed),
    }


# ---------------------------------------------------------------- wave speeds

_PRECOMPRESSION = 1e-3  # overlap / diameter: contacts stay closed under the pulse
_PULSE_AMPLITUDE = 1e-6  # velocity / (a sqrt(kn/m)): strain 1e-6 << precompression
_PULSE_WIDTH = 6.0  # Gaussian width in spacings: long waves, little dispersion


def _wave_law(kt_over_kn):
    """Undamped contacts that do not slide, for waves that keep their shape."""
    m = UNIT_MASS
    contact = ContactParameters(restitution=1.0, kt_over_kn=kt_over_kn, mu=1e3, timestep_fraction=1e-6)
    # beyond Kt/Kn ~ 85 the rotational mode (omega^2 = 24 Kt/m) makes the default timestep
    # unstable: dt stays within half the stability limit, where the pulse's long waves
    # (their frequency also grows as sqrt(Kt)) are as well resolved as at small Kt
    probe = contact_law(contact, [m, m])
    fraction = min(ContactParameters.timestep_fraction, 0.5 * probe.stable_timestep / probe.contact_time)
    return contact_law(replace(contact, timestep_fraction=fraction), [m, m]), m


def _pulse_speed(positions, box, law, axis, polarisation, spacing, speed_guess):
    """Launch a plane Gaussian velocity pulse across a periodic packing of unit
    disks and measure its speed from the peak times of the velocity, averaged
    over layers of grains, between 3 widths and half a box from the source.

    axis: 0 or 1, the propagation direction; polarisation: the velocity
    direction (equal to axis for longitudinal, the other one for transverse).
    """
    positions = np.asarray(positions, dtype=float)
    length = box[axis][1] - box[axis][0]
    source = box[axis][0] + 0.25 * length
    s = positions[:, axis] - source
    width = _PULSE_WIDTH * spacing
    profile = np.exp(-0.5 * (s / width) ** 2)
    amplitude = _PULSE_AMPLITUDE * spacing * math.sqrt(law.kn / UNIT_MASS)
    velocities = np.zeros_like(positions)
    velocities[:, polarisation] = amplitude * profile
    # a transverse wave turns each disk with the local rotation rate, curl(v) / 2
    sign = 1.0 if polarisation == 1 else -1.0
    omegas = sign * 0.5 * amplitude * profile * (-s / width**2) if polarisation != axis else None

    layer = np.round(s / (0.5 * spacing)).astype(int)  # rows of the lattice across the axis
    layers, layer_of_grain = np.unique(layer, return_inverse=True)
    counts = np.bincount(layer_of_grain)
    duration = 0.5 * length / speed_guess
    every = 4
    with disk_scene(positions, 1.0, box, law, velocities=velocities, omegas=omegas) as session:
        session.commands(*integrate_commands())

        def read(s):
            return np.bincount(layer_of_grain, weights=s.gather("v", 3)[:, polarisation]) / counts

        signals = sample(session, int(duration / (every * law.timestep)) + 1, every, read)
    times = every * law.timestep * np.arange(1, len(signals) + 1)
    distance = layers * 0.5 * spacing
    ahead = (distance >= 3 * width) & (distance <= 0.5 * length - 3 * width)
    arrivals = peak_times(times, signals[:, ahead])
    return front_speed(distance[ahead], arrivals)[0]


def check_chain(n_grains=200):
    """Long-wave pulse speed in a precompressed chain of disks: a sqrt(Kn/m)."""
    law, m = _wave_law(0.5)
    a = 1.0 - _PRECOMPRESSION
    positions = np.column_stack([a * np.arange(n_grains), np.zeros(n_grains)])
    box = ((-0.5 * a, (n_grains - 0.5) * a), (-2.0, 2.0))
    expected = a * math.sqrt(law.kn / m)
    measured = _pulse_speed(positions, box, law, 0, 0, a, expected)
    return [Check("chain: pulse speed / (a sqrt(Kn/m))", measured / expected, 1.0, 2e-2)]


def triangular_lattice(columns, rows, spacing):
    """Positions and periodic box of a triangular lattice, rows along x (rows even)."""
    i, j = np.meshgrid(np.arange(columns), np.arange(rows))
    row_spacing = spacing * math.sqrt(3.0) / 2.0
    x = spacing * (i + 0.5 * (j % 2))
    y = row_spacing * j
    box = ((-0.25 * spacing, (columns - 0.25) * spacing), (-0.5 * row_spacing, (rows - 0.5) * row_spacing))
    return np.column_stack([x.ravel(), y.ravel()]), box


def check_lattice(kt_over_kn=0.5, length=160):
    """Longitudinal (along x and y) and transverse speeds of a triangular lattice
    against the 2D Lame result, c_L = d sqrt((9 kn + 3 kt)/(8 m)) and
    c_T = d sqrt(3 (kn + kt)/(8 m)), for the given Kt/Kn."""
    law, m = _wave_law(kt_over_kn)
    a = 1.0 - _PRECOMPRESSION
    kn, kt = law.kn, law.kt
    c_l = a * math.sqrt((9 * kn + 3 * kt) / (8 * m))
    c_t = a * math.sqrt(3 * (kn + kt) / (8 * m))
    along_x = triangular_lattice(length, 8, a)
    along_y = triangular_lattice(8, 2 * round(length / math.sqrt(3)), a)
    cases = (
        ("longitudinal along x", along_x, 0, 0, c_l),
        ("longitudinal along y", along_y, 1, 1, c_l),
        ("transverse along x", along_x, 0, 1, c_t),
    )
    checks = []
    for name, (positions, box), axis, polarisation, expected in cases:
        spacing = a if axis == 0 else a * math.sqrt(3) / 2
        measured = _pulse_speed(positions, box, law, axis, polarisation, spacing, expected)
        checks.append(
            Check(f"lattice: {name} speed / 2D Lame (Kt/Kn = {kt_over_kn:g})", measured / expected, 1.0, 2e-2)
        )
    return checks


def check_disk_inertia(mu=0.2, disc=True):
    """A spinning disk set down on a (nearly flat) disk skids until it rolls:
    v / (omega0 R) = I / (I + m R^2), 1/3 for a disk (m R^2 / 2) and 2/7 for a
    sphere (LAMMPS's default inertia, disc=False). Strong contact damping lets the
    tangential spring's oscillation die out; the rolling speed does not depend on it.

    omega0 grows with mu so that the skid, omega0 R m I / ((I + m R^2) mu F_n), lasts
    three decay times 2 m_t / gamma_t of the stuck contact's oscillation at every mu
    (m_t = m I / (I + m R^2)), slipping some 45 times the spring's range mu F_n / Kt:
    all tangential motion scales with mu. The rolling speed is averaged over two
    decay times (about one period) after eight more have passed. The base's slope
    speeds the rolling disk up by (F_n / m) t^2 / (3 R_base) of its speed by time t:
    3e-3 at the end for mu <= 0.2, less above, where the base grows.
    """
    scene, law, load, m = _sliding_scene(mu, restitution_coefficient=0.3)
    radius = 0.5
    ratio = 0.5 if disc else 0.4  # I / (m R^2)
    rolling = ratio / (1.0 + ratio)
    decay = 2.0 * m * rolling / law.gamma_t
    skid = 3.0 * decay
    omega0 = -mu * load * skid / (rolling * m * radius)  # clockwise: it rolls towards +x
    with scene as session:
        session.commands(
            ("group", "slider", "id", 2),
            ("set", "atom", 2, "omega", 0.0, 0.0, omega0),
            *integrate_commands("slider", disc=disc),
            ("fix", "load", "slider", "addforce", 0.0, -load, 0.0),
            ("fix", "sliding", "all", "sliding/contacts", 1, "mu", mu),
        )
        steps = int((skid + 10.0 * decay) / law.timestep)
        series = sample(session, steps, 1, lambda s: (s.gather("v", 3)[1, 0], _sliding_contacts(s)))
    v, n_sliding = series.T
    settled = int((skid + 8.0 * decay) / law.timestep)
    skidding = np.flatnonzero(n_sliding > 0)
    if len(skidding) == 0 or skidding[-1] > settled:
        raise RuntimeError("the spinning disk did not skid, or did not settle into rolling")
    final = v[settled:].mean()
    shape = "disk" if disc else "sphere"
    return [
        Check(
            f"{shape} inertia: rolling speed / (omega0 R) after skidding ({shape}: {rolling:.4g})",
            final / (abs(omega0) * radius),
            rolling,
            1e-2,
        )
    ]


# ---------------------------------------------------------------- energy


def check_energy(steps=100_000, columns=20, rows=20, seed=1):
    """A frictionless, undamped, polydisperse packing at the default timestep
    conserves its energy: the drift is the least-squares trend of the total
    energy over the run, times its duration, relative to the mean energy
    (velocity Verlet's bounded O(dt^2) fluctuations, about 5e-7 here, are not
    drift). The bound, 1e-5: the drift is a random walk of the small energy
    errors of contacts opening and closing, and scatters from one realisation
    to the next (seeds 1-7: 2e-8 .. 5.2e-6 with pair gran/hooke/disk, 7e-8 ..
    1.2e-6 with LAMMPS's pair granular), while a dashpot as weak as
    restitution 0.9999 drifts by 3.6e-3 (this check with other seeds and restitutions).

    The packing: a triangular lattice of disks with diameters spread by 5 %,
    relaxed with damping to a compressed static state, then set vibrating with
    a kinetic energy of about 1 % of the elastic one.
    """
    rng = np.random.default_rng(seed)
    positions, box = triangular_lattice(columns, rows, 1.0)
    diameters = 1.0 + 0.05 * rng.uniform(-1.0, 1.0, size=len(positions))
    masses = disk_masses(diameters)
    law = contact_law(ContactParameters(restitution=1.0, mu=0.0), masses)
    relaxing = contact_law(ContactParameters(restitution=0.3, mu=0.0), masses)
    samples = 1000
    with disk_scene(positions, diameters, box, relaxing) as session:
        session.commands(*integrate_commands(), ("compute", "pair", "all", "pair/local", "force"))
        session.run(20 * int(law.contact_time * 50 / law.timestep))  # about 1000 contact times
        elastic = np.sum(session.local_array("pair") ** 2) / (2.0 * law.kn)
        velocities = rng.normal(size=positions.shape)
        velocities *= math.sqrt(0.02 * elastic / np.sum(masses * np.sum(velocities**2, axis=1)))
        # the residual velocities of the relaxation are replaced
        session.scatter("v", np.column_stack([velocities, np.zeros(len(positions))]))
        session.commands(*pair_commands(law))

        def read(s):
            kinetic = disk_kinetic_energy(masses, diameters, s.gather("v", 3)[:, :2], s.gather("omega", 3)[:, 2])
            forces = s.local_array("pair").ravel()
            return kinetic + np.sum(forces**2) / (2.0 * law.kn)  # undamped: F_n = Kn D_n

        energy = sample(session, samples, steps // samples, read)
    trend = np.polyfit(np.linspace(0.0, 1.0, samples), energy, 1)[0]
    drift = abs(trend) / energy.mean()
    return [
        Check(f"energy: relative drift over {steps} steps, frictionless undamped packing", drift, 1e-5, 0.0, "at_most")
    ]


def run_all(restitution_coefficient=0.92, kt_over_kn=0.5, mu=0.2):
    """Every check, in the order `granacoustics verify` prints them.

    The accepted ranges are where every check holds. Restitution in [1e-6, 1]:
    towards critical damping the steps that resolve e grow as |ln e|^3, and the
    separating disks move less per step, until at e = 1e-8 it is two roundings
    of their positions and e is off by 4.6e-3. mu in [1e-6, 10]: the Coulomb cap
    is read to 1e-9 from a force dominated by F_n, so |F_t| / (mu F_n) carries
    the rounding of F_n (1e-16 / mu) and the normal part the pair style's
    turn into the tangent plane leaves in a spring (up to 1e-10 of the cap: 1e-10 mu; 4.5e-9 measured
    at mu = 50). Kt/Kn in [0, inf): the lattice check's timestep follows its
    stiffest mode (checked to Kt/Kn = 1e8).
    """
    # validate the user's numbers before anything runs, the ranges of verify first
    check_number("restitution", restitution_coefficient, low=1e-6, high=1.0)
    check_number("mu", mu, low=1e-6, high=10.0)
    ContactParameters(restitution=restitution_coefficient, kt_over_kn=kt_over_kn, mu=mu)
    return [
        *check_collision(restitution_coefficient),
        *check_coulomb(mu),
        *check_slip_rule(mu),
        *check_slip_activation(mu),
        *check_disk_inertia(mu),
        *check_chain(),
        *check_lattice(kt_over_kn),
        *check_energy(),
    ]


def format_table(checks):
    """A plain-text table: check, measured, analytic, error, tolerance, verdict."""
    header = ("check", "measured", "analytic", "error", "tolerance", "")
    rows = [
        (
            c.name,
            f"{c.measured:.6g}",
            (f"<= {c.expected:.3g}" if c.mode == "at_most" else f"{c.expected:.6g}"),
            ("-" if c.mode == "at_most" else f"{c.error:.2e}" + (" rel" if c.mode == "relative" else " abs")),
            ("-" if c.mode == "at_most" else f"{c.tolerance:.0e}"),
            "ok" if c.passed else "FAIL",
        )
        for c in checks
    ]
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    line = lambda r: "  ".join(v.ljust(w) for v, w in zip(r, widths)).rstrip()  # noqa: E731
    return "\n".join([line(header), line(["-" * w for w in widths]), *map(line, rows)])


def kinetic_energy_growth(run, dt, contact_times=100, checkpoint="ckpt_00002"):
    """Largest kinetic energy over the first `contact_times` t_c of a packing stepped at
    dt (the scene's validator bypassed), relative to the energy it starts with."""
    run = Path(run)
    _, _, variables = checkpoint_setup(run, checkpoint)
    law = load_run_scene(run).law
    steps = max(1, round(contact_times * law.contact_time / dt / 10))
    with Session() as session:
        session.include(deck_path("biaxial_setup.lmp"), **{**variables, "dt": dt})
        session.run(0)
        start = session.fix_value("integrate", 0)  # of translation, as compute ke
        energies = []
        for _ in range(10):
            session.run(steps, pre=False)
            energies.append(session.fix_value("integrate", 0))
    return max(energies) / start
