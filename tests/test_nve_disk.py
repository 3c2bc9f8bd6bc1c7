"""fix nve/disk: the trajectory of nve/sphere disc with enforce2d, bitwise, at less cost."""

import numpy as np
import pytest

from granacoustics.errors import LammpsError
from test_pair_disk import DISK, FINISH, LOAD, STEPPING, run_deck, start  # noqa: F401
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


@pytest.mark.parametrize("arguments, message", [(("disc",), "takes no arguments, got 1")])
def test_refuses_arguments(arguments, message):
    with confined_scene()[0] as session, pytest.raises(LammpsError, match=message):
        session.command("fix", "integrate", "all", "nve/disk", *arguments)
