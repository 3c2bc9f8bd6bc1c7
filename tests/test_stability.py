"""Stability at the extremes: where runs blow up, and what is refused."""

from granacoustics.decks import deck_path
from granacoustics.scene import load_scene
from granacoustics.session import Session
from granacoustics.states import checkpoint_setup


def kinetic_energy_growth(run, dt, contact_times=100):
    """Largest kinetic energy over the first `contact_times` t_c of a packing stepped at
    dt (the scene's validator bypassed), relative to the energy it starts with."""
    _, _, variables = checkpoint_setup(run, "ckpt_00002")
    law = load_scene(run / "scene.toml").law
    steps = max(1, round(contact_times * law.contact_time / dt / 10))
    with Session() as session:
        session.include(deck_path("biaxial_setup.lmp"), **{**variables, "dt": dt})
        session.run(0)
        start = session.compute_scalar("ke")
        energies = []
        for _ in range(10):
            session.run(steps, pre=False)
            energies.append(session.compute_scalar("ke"))
    return max(energies) / start


def test_the_validators_timestep_limit_is_where_a_packing_blows_up(compression_run):
    # the limit is that of a dense lattice of the lightest grains (units.lattice_frequency),
    # half the binary contact's here: a sheared packing stays put at the limit and blows up
    # when it is passed (measured on 1024 grains: x1.1 still calm, x1.2 gains 37 times its energy)
    law = load_scene(compression_run / "scene.toml").law
    assert kinetic_energy_growth(compression_run, law.stable_timestep) < 1.5
    assert kinetic_energy_growth(compression_run, 1.5 * law.stable_timestep) > 100.0
