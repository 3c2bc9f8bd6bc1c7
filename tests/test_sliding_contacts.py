"""fix sliding/contacts: what it costs the trajectory it watches."""

import numpy as np

from granacoustics.engine.disks import disk_scene, integrate_commands, sample
from granacoustics.model.params import ContactParameters
from granacoustics.model.units import contact_law, disk_masses
from granacoustics.runs.verify import triangular_lattice

LAW = contact_law(ContactParameters(), disk_masses([1.0, 1.0]))


def lattice_run(with_fix, steps=2000):
    rng = np.random.default_rng(4)
    positions, box = triangular_lattice(10, 10, 0.999)
    velocities = rng.normal(0.0, 0.05, size=positions.shape)
    omegas = rng.normal(0.0, 0.5, size=len(positions))
    with disk_scene(positions, 1.0, box, LAW, velocities=velocities, omegas=omegas) as session:
        session.commands(*integrate_commands())
        if not with_fix:
            session.run(steps)
            return session.gather("x", 3), None
        session.command("fix", "sliding", "all", "sliding/contacts", 1, "mu", LAW.mu)
        sliding = sample(session, steps // 100, 100, lambda s: s.lmp.extract_fix("sliding", 0, 1, 1))
        return session.gather("x", 3), sliding.max()


def test_the_count_perturbs_a_run_at_rounding_level_only():
    # single() rewrites the history of a contact at its cap (see README): the
    # trajectory moves by rounding, and replays with the fix stay bitwise equal
    watched, sliding = lattice_run(True)
    again, _ = lattice_run(True)
    unwatched, _ = lattice_run(False)
    assert sliding > 0
    assert np.array_equal(watched, again)
    assert np.max(np.abs(watched - unwatched)) < 1e-10
