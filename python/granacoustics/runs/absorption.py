"""How much of a pulse a wall sends back: a chain of disks ending on the wall.

A precompressed chain of n unit disks runs from a stiff fixed wall on the
left to the wall under test on the right. A Gaussian velocity pulse starts
in the middle; half of it runs right, meets the wall and comes back. The
energy reflection coefficient is the ratio of the energy flux, the integral
of v^2 at a probe grain a quarter of the chain from the wall, of the
returning pulse to the incoming one. Before the probe would see the half
that went left and bounced off the left wall, the run stops.

Reference (1D impedance matching): for waves long against a grain and short
against the wall spring's corner (omega >> k_w / gamma_w), the wall is a
dashpot on the chain's impedance Z = sqrt(Kn m), and
R = ((Z - gamma_w) / (Z + gamma_w))^2.
"""

import math

import numpy as np

from ..engine.disks import disk_scene, integrate_commands, sample
from ..engine.walls import Wall, wall_fix_command
from ..model.params import ContactParameters
from ..model.units import contact_law, disk_masses

PRECOMPRESSION = 1e-3  # grain-grain overlap / diameter


def impedance_reflection(wall_kn, wall_gamman, kn, mass, width):
    """Reference: energy reflection of the pulse on a wall of impedance
    Z_w = gamma_w + k_w / (i omega) + i omega m (its spring, its dashpot, the end grain)
    at the end of a chain of impedance Z = sqrt(kn m), averaged over the pulse's
    spectrum, exp(-(omega width / c)^2) for a Gaussian of `width` diameters."""
    impedance = math.sqrt(kn * mass)
    duration = width / math.sqrt(kn / mass)
    omega = np.linspace(1e-9, 8.0 / duration, 40_000)
    weight = np.exp(-((omega * duration) ** 2))
    wall = wall_gamman + wall_kn / (1j * omega) + 1j * omega * mass
    reflection = np.abs((impedance - wall) / (impedance + wall)) ** 2
    return float(np.sum(reflection * weight) / np.sum(weight))


def chain_reflection(wall_kn, wall_gamman, width=10.0, n_grains=1024, kn_over_p=2000.0):
    """Energy reflection coefficient of a wall (stiffness, damping) at the end of a chain.

    width: the Gaussian width of the velocity pulse, in grain diameters. The
    source is 16 widths from the wall, the probe 10 widths; the chain is long
    enough that the half pulse that went left comes back to the probe only
    after some 1500 crossing times of a grain, which lets a soft wall give
    back what its spring stored.
    """
    m = float(disk_masses(1.0))
    law = contact_law(ContactParameters(kn_over_p=kn_over_p, restitution=1.0, mu=0.0), [m, m])
    spacing = 1.0 - PRECOMPRESSION
    chain_force = law.kn * PRECOMPRESSION
    # the walls hold the chain's force: their overlaps are chain_force / their stiffness
    x = 0.5 - chain_force / law.kn + spacing * np.arange(n_grains)
    right = x[-1] + 0.5 - chain_force / wall_kn
    positions = np.column_stack([x, np.zeros(n_grains)])
    speed = spacing * math.sqrt(law.kn / m)
    source, probe = n_grains - 1 - round(16 * width), n_grains - 1 - round(10 * width)
    amplitude = 1e-4 * speed  # strain 1e-4 < precompression: the contacts stay closed
    velocities = np.zeros_like(positions)
    velocities[:, 0] = amplitude * np.exp(-0.5 * ((np.arange(n_grains) - source) / width) ** 2)
    walls = [
        Wall("left", 0.0, law.kn),
        Wall("right", right, wall_kn, wall_gamman),
        Wall("bottom", -1.0, law.kn),
        Wall("top", 1.0, law.kn),
    ]
    box = ((-1.0, right + 1.0), (-2.0, 2.0))
    # the incoming pulse has passed the probe well before `split`; the left-going
    # half reaches it after (probe + source) / c
    split = (probe - source + 6 * width) / speed
    end = (probe + source - 6 * width) / speed
    every = 4
    with disk_scene(positions, 1.0, box, law, periodic=(False, False), velocities=velocities) as session:
        session.commands(
            *integrate_commands(),
            wall_fix_command("walls", "all", walls),
            ("variable", "probe", "equal", f"vx[{probe + 1}]"),
        )
        v = sample(session, int(end / (every * law.timestep)), every, lambda s: s.lmp.extract_variable("probe"))
    t = every * law.timestep * np.arange(1, len(v) + 1)
    return float(np.sum(v[t >= split] ** 2) / np.sum(v[t < split] ** 2))
