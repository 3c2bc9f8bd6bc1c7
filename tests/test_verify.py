"""The verification suite: each check of `granacoustics verify` as a test.

Every check compares a LAMMPS run with an analytic result:
the binary collision, Coulomb sliding, the slip-rule difference from the
paper, disk inertia, wave speeds in a chain and a triangular lattice, and
energy conservation. Each parameter of `granacoustics verify` reaches only its own
checks (restitution the collision, mu the sliding ones, Kt/Kn the lattice), so the
grid over the accepted ranges is their union: the edges and values between.
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from granacoustics.runs import verify

GRANACOUSTICS = str(Path(sys.executable).parent / "granacoustics")


def assert_passed(checks):
    failed = [c for c in checks if not c.passed]
    assert checks and not failed, "\n" + verify.format_table(failed)


@pytest.mark.parametrize("restitution", [1e-6, 0.01, 0.05, 0.3, 0.92, 1.0])
def test_binary_collision(restitution):
    assert_passed(verify.check_collision(restitution))


@pytest.mark.parametrize("mu", [1e-6, 0.01, 0.2, 0.7, 1.0, 5.0, 10.0])
def test_sliding_checks_hold_over_the_range_of_mu(mu):
    # the skid, the push and the sliding scale with mu: none may leave its window
    assert_passed([*verify.check_coulomb(mu), *verify.check_slip_rule(mu), *verify.check_disk_inertia(mu)])


def test_each_slip_rule_gives_its_own_drop_at_an_abrupt_stop():
    lammps, paper = verify.check_slip_rule()
    assert lammps.passed and paper.passed, verify.format_table([lammps, paper])
    # LAMMPS's spring keeps the dashpot's share (drop gamma_t v), the paper's gives it to the
    # spring alone (no drop): the two differ by the whole share, not by rounding
    assert lammps.measured > 0.5 and abs(paper.measured) < 1e-9


@pytest.mark.parametrize("slip_steps", [1.0, 20.0, 100.0])
def test_slip_activation_meets_its_analytic_solutions_at_any_tau_over_dt(slip_steps):
    checks = verify.check_slip_activation(slip_steps=slip_steps)
    assert all(c.passed for c in checks), verify.format_table(checks)


def test_the_inertia_check_tells_a_sphere_from_a_disk():
    # LAMMPS's default 2/5 m r^2 rolls at 2/7: 14 % from the disk's 1/3
    (sphere,) = verify.check_disk_inertia(disc=False)
    assert sphere.passed, verify.format_table([sphere])
    assert abs(sphere.measured - 1.0 / 3.0) > 0.1 / 3.0


def test_chain_pulse_speed():
    assert_passed(verify.check_chain())


@pytest.mark.parametrize("kt_over_kn", [0.0, 0.5, 1.0, 100.0])
def test_triangular_lattice_speeds(kt_over_kn):
    # at Kt = 0 normal springs alone hold the lattice against shear: c_T = a sqrt(3 kn / 8 m)
    assert_passed(verify.check_lattice(kt_over_kn))


def test_energy_is_conserved():
    assert_passed(verify.check_energy())


def test_verify_command_prints_json_within_two_minutes():
    run = subprocess.run(
        [GRANACOUSTICS, "verify", "--json", "--restitution", "0.8", "--kt-over-kn", "0.3"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    result = json.loads(run.stdout)
    assert result["seconds"] < 120
    names = [c["name"] for c in result["checks"]]
    assert any("e = 0.8" in n for n in names) and any("Kt/Kn = 0.3" in n for n in names)
    assert all(c["passed"] for c in result["checks"])
    assert {"measured", "expected", "error", "tolerance"} <= set(result["checks"][0])


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["--restitution", "0"], r"restitution = 0.0: must be in [1e-06, 1]"),
        (["--restitution", "5e-7"], r"restitution = 5e-07: must be in [1e-06, 1]"),
        (["--restitution", "1.01"], r"restitution = 1.01: must be in [1e-06, 1]"),
        (["--kt-over-kn", "-1"], r"kt_over_kn = -1.0: must be in [0, inf)"),
        (["--mu", "0"], r"mu = 0.0: must be in [1e-06, 10]"),
        (["--mu", "10.5"], r"mu = 10.5: must be in [1e-06, 10]"),
    ],
)
def test_verify_command_refuses_bad_input(arguments, message):
    run = subprocess.run([GRANACOUSTICS, "verify", *arguments], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert run.stderr.splitlines() == [f"granacoustics verify: error: {message}"]


def test_info_command():
    run = subprocess.run([GRANACOUSTICS, "info", "--json"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout)
    assert info["lammps"].startswith("20250722")
    assert "MPICH" in info["mpi"]
    assert Path(info["plugin"]).is_file()
    assert "fix sliding/contacts" in info["styles"]
