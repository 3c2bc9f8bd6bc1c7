"""The contact network of a checkpoint or a state (paper Sec. 4.5, Fig. 12): every
grain-grain contact's line of centres and forces, read once in a LAMMPS of its own.

`compute pair/local` calls the pair style's single(), which rewrites the tangential
history of contacts at the Coulomb cap: the instance is discarded after the
reading, so no run continues from a perturbed state.
"""

from ..engine.decks import deck_path
from ..engine.session import Session
from .states import checkpoint_setup


def contact_network(run, checkpoint=None, strain=None, state=None):
    """Arrays over the grain-grain contacts (walls excluded): dx, dy (line of
    centres, i to j), normal_force (with damping: what the Coulomb cap uses),
    tangential_force (its magnitude after the cap); and n_grains."""
    _, _, variables = checkpoint_setup(run, checkpoint, strain, state)
    with Session() as session:
        session.include(deck_path("biaxial_setup.lmp"), **variables)
        session.commands(
            ("compute", "network", "all", "pair/local", "dx", "dy", "force", "p4", "cutoff", "radius"), ("run", 0)
        )
        # cutoff radius: only pairs closer than the sum of their radii, not every neighbour
        dx, dy, normal, tangential = session.local_array("network").T
        return {
            "dx": dx,
            "dy": dy,
            "normal_force": normal,
            "tangential_force": tangential,
            "n_grains": session.lmp.get_natoms(),
        }
