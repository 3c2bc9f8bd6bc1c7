"""The paper's units (Sec. 2.5) and the LAMMPS numbers they give.

The LAMMPS scenes run in `units lj` with p* = M* = rho* = 1, so every length
is in L*, every time in t*, every force per length in p*. A scene that wants
other reference values gets them through PaperUnits.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .params import ContactParameters, GrainParameters, check_number


@dataclass(frozen=True)
class PaperUnits:
    p_star: float = 1.0  # pressure, force per length in 2D
    m_star: float = 1.0  # total mass of the grains
    rho_star: float = 1.0  # mass per area of a grain

    def __post_init__(self):
        for name in ("p_star", "m_star", "rho_star"):
            check_number(name, getattr(self, name), low=0.0, low_open=True)

    @property
    def length(self):  # L*
        return math.sqrt(self.m_star / self.rho_star)

    @property
    def time(self):  # t*
        return math.sqrt(self.m_star / self.p_star)

    @property
    def energy(self):  # E*
        return self.m_star * self.p_star / self.rho_star


def acoustic_speed(kn, units=PaperUnits()):
    """v_a of a chain of disks, independent of their size (Eq. 8)."""
    return math.sqrt(4.0 * kn / (math.pi * units.rho_star))


def acoustic_time(kn, units=PaperUnits()):
    """t_a = L* / v_a."""
    return units.length / acoustic_speed(kn, units)


def grain_diameters(grains: GrainParameters, units=PaperUnits()):
    """Seeded diameters, uniform in [1 - w, 1 + w] times their mean, scaled so the
    disks' total area is M*/rho* (total mass M*)."""
    rng = np.random.default_rng(grains.seed)
    w = grains.polydispersity
    relative = rng.uniform(1.0 - w, 1.0 + w, size=grains.n_grains)
    area = units.m_star / units.rho_star
    return relative * math.sqrt(4.0 * area / (math.pi * np.sum(relative**2)))


def disk_masses(diameters, units=PaperUnits()):
    return units.rho_star * math.pi * np.asarray(diameters) ** 2 / 4.0


def disk_inertia(masses, diameters):
    """Moment of inertia of a disk, m r^2 / 2 (a sphere's 2/5 m r^2 is LAMMPS's default)."""
    return np.asarray(masses) * np.asarray(diameters) ** 2 / 8.0


def disk_kinetic_energy(masses, diameters, velocities, omegas):
    """Translational plus rotational kinetic energy of disks: velocities (N, 2), omegas (N,)."""
    masses = np.asarray(masses)
    translation = 0.5 * np.sum(masses * np.sum(np.asarray(velocities) ** 2, axis=1))
    return translation + 0.5 * np.sum(disk_inertia(masses, diameters) * np.asarray(omegas) ** 2)


def damping_ratio(restitution):
    """zeta of a linear spring-dashpot with restitution e = exp(-pi zeta / sqrt(1 - zeta^2))."""
    log_e = math.log(restitution)
    return -log_e / math.sqrt(math.pi**2 + log_e**2)


def restitution(k, gamma, m_eff):
    """Restitution of a binary collision, F = -k D - gamma dD/dt (e = exp(-pi zeta / sqrt(1 - zeta^2)))."""
    zeta = gamma / (2.0 * math.sqrt(k * m_eff))
    if zeta >= 1.0:
        return 0.0
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta**2))


def contact_time(k, gamma, m_eff):
    """Duration of a binary collision: pi / sqrt(k/m_eff - (gamma / 2 m_eff)^2)."""
    omega_sq = k / m_eff - (gamma / (2.0 * m_eff)) ** 2
    if omega_sq <= 0.0:
        return math.inf
    return math.pi / math.sqrt(omega_sq)


def stability_limit(k, gamma, m_eff):
    """Largest stable timestep of LAMMPS's velocity Verlet for one damped spring.

    The dashpot sees the half-step velocity, and the leapfrog map of
    (x, v_half) is stable while omega dt <= 2 (sqrt(1 + zeta^2) - zeta).
    """
    omega = math.sqrt(k / m_eff)
    zeta = gamma / (2.0 * math.sqrt(k * m_eff))
    return 2.0 / omega * (math.sqrt(1.0 + zeta**2) - zeta)


def lattice_frequency(kn, kt, m, samples=48):
    """Highest angular frequency of a triangular lattice of equal disks of mass m
    (the densest packing of disks: six contacts each) with normal springs kn,
    tangential springs kt and free rotations (I = m R^2 / 2; R drops out).

    The dynamical matrix of (u_x, u_y, theta) is sampled over the Brillouin zone
    on a grid that holds its special points (Gamma, M, K). Two modes bound it: the
    normal one at M, omega^2 = 6 kn/m, and at Gamma every disk turning the same way,
    shearing all six contacts, omega^2 = 24 kt/m: four times the binary modes'.
    """
    s, t = np.meshgrid(np.arange(samples) / samples, np.arange(samples) / samples)
    # phases q.a of the three bond directions a1, a2, a2 - a1 (b_i . a_j = 2 pi delta_ij)
    phases = 2.0 * np.pi * np.stack([s.ravel(), t.ravel(), t.ravel() - s.ravel()], axis=1)
    hessian = np.zeros((len(phases), 3, 3), dtype=complex)
    for k, angle in enumerate((0.0, np.pi / 3.0, 2.0 * np.pi / 3.0)):
        n = np.array([np.cos(angle), np.sin(angle)])
        for sign in (1.0, -1.0):  # the bond and its opposite
            shift = np.exp(1j * sign * phases[:, k])[:, None]
            # contact displacements (neighbour minus this disk) as linear forms on (u_x, u_y, R theta)
            normal = (shift - 1.0) * np.array([sign * n[0], sign * n[1], 0.0])
            tangential = np.column_stack([(shift - 1.0) * -sign * n[1], (shift - 1.0) * sign * n[0], -(1.0 + shift)])
            hessian += 0.5 * (
                kn * normal.conj()[:, :, None] * normal[:, None, :]
                + kt * tangential.conj()[:, :, None] * tangential[:, None, :]
            )
    scale = 1.0 / np.sqrt(np.array([m, m, 0.5 * m]))  # R theta has inertia I / R^2 = m / 2
    return math.sqrt(np.linalg.eigvalsh(scale[:, None] * hessian * scale[None, :]).max())


@dataclass(frozen=True)
class ContactLaw:
    """The contact law in LAMMPS numbers, with the times that set the timestep."""

    kn: float  # normal stiffness, force per length
    gamma_n: float  # normal dashpot, force per velocity (constant, Eq. 3)
    kt: float
    gamma_t: float
    mu: float
    slip_rule: str  # "lammps", "paper" or "activation" (ContactParameters.slip_rule)
    timestep: float
    contact_time: float  # t_c of the lightest pair, which the timestep is a fraction of
    stable_timestep: float  # stability limit of the stiffest mode of a dense packing
    reference_mass: float  # effective mass of the pair whose restitution is given
    slip_time: float = 0.0  # tau of Eq. 13 in time units ("activation")

    @property
    def xgammat(self):
        """LAMMPS's tangential damping is xgammat times the normal damping coefficient."""
        return self.gamma_t / self.gamma_n if self.gamma_n > 0.0 else 0.0


def contact_law(contact: ContactParameters, masses, units=PaperUnits()):
    """LAMMPS numbers for the contact law among grains of the given masses.

    gamma_n is chosen so that two grains of the mean mass collide with the
    given restitution; lighter pairs then have a lower restitution. The
    timestep is a fraction of the contact time of the two lightest grains,
    and must be below the stability limit of the stiffest mode of a dense
    packing of the lightest grains (lattice_frequency): a grain with six
    contacts vibrates faster than a pair, so this is below the pair's limit.
    """
    masses = np.sort(np.asarray(masses, dtype=float))
    if masses.size < 1 or masses[0] <= 0.0:
        raise ParameterError("masses: need at least one grain of positive mass")
    lightest = masses[:2] if masses.size > 1 else masses[:1].repeat(2)
    kn = contact.kn_over_p * units.p_star
    kt = contact.kt_over_kn * kn
    m_ref = masses.mean() / 2.0
    gamma_n = 2.0 * damping_ratio(contact.restitution) * math.sqrt(kn * m_ref)
    gamma_t = contact.gammat_over_gamman * gamma_n

    m_light = lightest[0] * lightest[1] / (lightest[0] + lightest[1])
    if gamma_n >= 2.0 * math.sqrt(kn * m_light):
        # the two lightest grains would not rebound: no contact time
        zeta_max = math.sqrt(m_light / m_ref)
        e_min = math.exp(-math.pi * zeta_max / math.sqrt(1.0 - zeta_max**2)) if zeta_max < 1 else 0.0
        raise ParameterError(
            f"restitution = {contact.restitution!r}: must be in ({e_min:.4g}, 1] for these grains "
            "(below it the collision of the two lightest grains is overdamped)"
        )
    t_c = contact_time(kn, gamma_n, m_light)
    omega = lattice_frequency(kn, kt, lightest[0])
    # the dashpots damp that mode as a spring m omega^2 with the larger of gamma/k of the two
    damping_time = max(gamma_n / kn, gamma_t / kt if kt > 0.0 else 0.0)
    stable = stability_limit(lightest[0] * omega**2, damping_time * lightest[0] * omega**2, lightest[0])
    max_fraction = stable / t_c
    if contact.timestep_fraction > max_fraction:
        raise ParameterError(
            f"timestep_fraction = {contact.timestep_fraction!r}: must be in (0, {max_fraction:.4g}] "
            "(dt / t_c; above it the stiffest mode of a dense packing is unstable under velocity Verlet)"
        )
    return ContactLaw(
        kn=kn,
        gamma_n=gamma_n,
        kt=kt,
        gamma_t=gamma_t,
        mu=contact.mu,
        slip_rule=contact.slip_rule,
        # in time units a slip_time at the ends of the floats could overflow or round to 0
        slip_time=check_number(
            "slip_time (in time units)",
            contact.slip_time * acoustic_time(kn, units),
            low=0.0,
            low_open=contact.slip_rule == "activation",
        ),
        timestep=contact.timestep_fraction * t_c,
        contact_time=t_c,
        stable_timestep=stable,
        reference_mass=m_ref,
    )
