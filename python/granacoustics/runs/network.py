"""The contact network of a checkpoint or a state (paper Sec. 4.5, Fig. 12): every
grain-grain contact's line of centres and forces, and whether it slides, read in a
LAMMPS of its own.

The contacts are read where the run counts M_s: by fix sliding/contacts right after the
forces of a step, with the velocities the pair style used. Read at set-up instead, from
the full-step velocities, about half the sliding contacts of a packing read below their
cap. So the network is the step after the checkpoint's, one step of the run's own law.
"""

from ..engine.decks import deck_path
from ..engine.session import Session
from .states import checkpoint_setup


def contact_network(run, checkpoint=None, strain=None, state=None):
    """Arrays over the grain-grain contacts (walls excluded) one step after a checkpoint
    or a state: dx, dy (line of centres, j to i), normal_force (with damping: what the
    Coulomb cap uses), tangential_force (its magnitude after the cap), sliding (bool, as
    M_s counts); n_grains, and sliding_contacts, the run's own M_s of that step."""
    _, _, variables = checkpoint_setup(run, checkpoint, strain, state)
    # the run's own count every step, beside the network's
    variables["every"] = 1
    with Session() as session:
        session.include(deck_path("biaxial_setup.lmp"), **variables)
        session.commands(
            ("fix", "network", "all", "sliding/contacts", 1, "mu", variables["mu"], "local", "yes"), ("run", 1)
        )
        dx, dy, normal, tangential, sliding = session.fix_rows("network").T
        return {
            "dx": dx,
            "dy": dy,
            "normal_force": normal,
            "tangential_force": tangential,
            "sliding": sliding > 0.5,
            "n_grains": session.lmp.get_natoms(),
            "sliding_contacts": session.fix_value("sliding", 1),
        }
