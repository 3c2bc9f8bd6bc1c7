"""The LAMMPS session wrapper: safe commands, LAMMPS errors, several instances, MPI."""

import lammps
import numpy as np
import pytest

from granacoustics.engine.session import Session
from granacoustics.engine.tokens import token
from granacoustics.errors import LammpsError

from conftest import run_on_ranks


def test_numbers_are_written_exactly():
    value = 0.1 + 0.2
    assert float(token(value)) == value
    assert token(3) == "3"
    assert token(np.float64(2.5)) == "2.5"


@pytest.mark.parametrize("bad", ["run 10", "${x}", "$x", "$(v_x)", "a#b", "'q'", '"q"', "a&", "x;y", "{}", ""])
def test_words_that_lammps_would_expand_or_split_are_refused(bad):
    with pytest.raises(ValueError, match="LAMMPS word"):
        token(bad)


@pytest.mark.parametrize("bad", [float("inf"), float("nan"), True, None, [1]])
def test_other_values_are_refused(bad):
    with pytest.raises((ValueError, TypeError)):
        token(bad)


def test_paths_with_spaces_are_refused(tmp_path):
    with pytest.raises(ValueError, match="LAMMPS path"):
        token(tmp_path / "a b.data")


def test_lammps_errors_carry_lammps_message():
    with Session() as session:
        with pytest.raises(LammpsError, match="Unknown command") as err:
            session.command("no_such_command", 1)
        assert err.value.command == "no_such_command 1"
        # the instance is still usable after an error
        session.command("units", "lj")


def _history_scene(session_command, pair):
    """Two frictional disks with a loaded tangential spring."""
    for line in (
        "dimension 2",
        "atom_style sphere",
        "boundary p p p",
        "region box block -5 5 -5 5 -0.5 0.5",
        "create_box 1 box",
        "create_atoms 1 single 0 0 0",
        "create_atoms 1 single 0.99 0 0",
        "set type 1 diameter 1.0",
        "set type 1 density/disc 1.0",
        *pair,
        "comm_modify vel yes",
        "fix 1 all nve/sphere disc",
        "fix 2 all enforce2d",
        "compute pl all pair/local force p4",
    ):
        session_command(line)


GRAN_HOOKE = ("pair_style gran/hooke/history 1000 500 0.5 0.25 0.5 0", "pair_coeff * *")
GRANULAR = (
    "pair_style granular",
    "pair_coeff * * hooke 1000 0.5 tangential linear_history 500 0.5 0.5 damping velocity",
)


def _tangential_force_after_restart(restart, pair, open_lammps, command):
    """|F_t| before write_restart in one instance and after read_restart in the next."""
    first = open_lammps()
    _history_scene(lambda line: command(first, line), pair)
    command(first, "set atom 2 vy 0.01")
    command(first, "run 5")
    command(first, f"write_restart {restart}")
    before = _extract_ft(first)
    close(first)
    second = open_lammps()
    for line in (
        f"read_restart {restart}",
        *pair,
        "comm_modify vel yes",
        "fix 1 all nve/sphere disc",
        "fix 2 all enforce2d",
        "compute pl all pair/local force p4",
        "run 0",
    ):
        command(second, line)
    after = _extract_ft(second)
    close(second)
    return before, after


def _extract_ft(handle):
    lmp = handle.lmp if isinstance(handle, Session) else handle
    return float(lmp.numpy.extract_compute("pl", 2, 2)[0, 1])


def close(handle):
    handle.close()


def test_the_history_id_trap_is_real_in_bare_lammps(tmp_path):
    # why the guard exists: gran/hooke/history loses its history in a second instance
    def open_lammps():
        return lammps.lammps(cmdargs=["-screen", "none", "-log", "none", "-nocite"])

    before, after = _tangential_force_after_restart(
        tmp_path / "trap.restart", GRAN_HOOKE, open_lammps, lambda lmp, line: lmp.command(line)
    )
    assert before > 0.0
    assert after == 0.0


def test_session_refuses_counter_history_styles_in_a_second_instance(tmp_path):
    with pytest.raises(LammpsError, match="contact history would be dropped"):
        _tangential_force_after_restart(
            tmp_path / "guard.restart", GRAN_HOOKE, Session, lambda s, line: s.command(*line.split())
        )


def test_pair_granular_keeps_its_history_across_instances(tmp_path):
    before, after = _tangential_force_after_restart(
        tmp_path / "granular.restart", GRANULAR, Session, lambda s, line: s.command(*line.split())
    )
    assert before > 0.0
    assert after == pytest.approx(before, rel=1e-12)


def test_several_instances_in_one_process_give_the_same_result():
    from granacoustics.runs.verify import check_chain

    first, second = check_chain(120)[0].measured, check_chain(120)[0].measured
    assert first == second


def test_session_runs_under_mpirun_np_2():
    """The same lattice pulse on one and on two ranks: the same speed to rounding."""
    results = {ranks: run_on_ranks("mpi_lattice_pulse.py", ranks) for ranks in (1, 2)}
    assert results[2]["speed"] == pytest.approx(results[1]["speed"], rel=1e-9)
    assert results[2]["speed"] == pytest.approx(1.0, rel=2e-2)  # and it is the right speed
