"""Bad input is refused before LAMMPS runs, with the parameter and its range named."""

import pytest

from granacoustics.errors import ParameterError
from granacoustics.model import units
from granacoustics.model.params import ContactParameters, GrainParameters


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("kn_over_p", -2000.0, r"kn_over_p = -2000.0: must be in \(0, inf\)"),
        ("kn_over_p", 0.0, r"kn_over_p = 0.0: must be in \(0, inf\)"),
        ("restitution", 0.0, r"restitution = 0.0: must be in \(0, 1\]"),
        ("restitution", 1.01, r"restitution = 1.01: must be in \(0, 1\]"),
        ("mu", -0.1, r"mu = -0.1: must be in \[0, inf\)"),
        ("kt_over_kn", -1.0, r"kt_over_kn = -1.0: must be in \[0, inf\)"),
        ("timestep_fraction", 0.0, r"timestep_fraction = 0.0: must be in \(0, inf\)"),
        ("restitution", float("nan"), r"restitution = nan: must be in \(0, 1\]"),
        ("mu", "0.2", r"mu = '0.2': must be a number"),
    ],
)
def test_contact_parameter_errors_name_the_parameter_and_range(field, value, message):
    with pytest.raises(ParameterError, match=message):
        ContactParameters(**{field: value})


@pytest.mark.parametrize(
    "fields, message",
    [
        (dict(slip_rule="stick"), "slip_rule = 'stick': must be one of lammps, paper, activation"),
        (dict(slip_rule="activation"), r"slip_time = 0.0: must be in \(0, inf\)"),
        (dict(slip_rule="activation", slip_time=float("nan")), r"slip_time = nan: must be in \(0, inf\)"),
        (dict(slip_rule="activation", slip_time=float("inf")), r"slip_time = inf: must be in \(0, inf\)"),
        (dict(slip_rule="activation", slip_time=-1.0), r"slip_time = -1.0: must be in \(0, inf\)"),
        (dict(slip_rule="activation", slip_time="1"), "slip_time = '1': must be a number"),
        (dict(slip_rule="activation", slip_time=0.1, kt_over_kn=0.0), "kt_over_kn \\(with slip_rule = activation\\)"),
        (dict(slip_rule="paper", slip_time=0.1), 'slip_time = 0.1: acts only with slip_rule = "activation"'),
    ],
)
def test_slip_rule_and_time_are_refused_outside_their_range(fields, message):
    with pytest.raises(ParameterError, match=message):
        ContactParameters(**fields)


def test_slip_time_at_its_edges():
    masses = [1.0, 1.0]
    activation = dict(slip_rule="activation")
    # t_a = 0.0198 t* at the paper's units: the smallest float rounds to 0 in time units
    with pytest.raises(ParameterError, match=r"slip_time \(in time units\) = 0.0: must be in \(0, inf\)"):
        units.contact_law(ContactParameters(**activation, slip_time=5e-324), masses)
    # t_a = 19.8 t* at p* = 1e-6: the largest float overflows
    slow = units.PaperUnits(p_star=1e-6)
    with pytest.raises(ParameterError, match=r"slip_time \(in time units\) = inf"):
        units.contact_law(ContactParameters(**activation, slip_time=1.7e308), masses, slow)
    assert units.contact_law(ContactParameters(**activation, slip_time=1e300), masses).slip_time > 0.0
    assert units.contact_law(ContactParameters(slip_rule="paper"), masses).slip_time == 0.0


@pytest.mark.parametrize("value", [0, -5, 2.5, "16", True])
def test_grain_count_must_be_a_positive_integer(value):
    with pytest.raises(ParameterError, match=r"n_grains = .*: must be an integer >= 1"):
        GrainParameters(n_grains=value)


def test_polydispersity_range():
    with pytest.raises(ParameterError, match=r"polydispersity = 1.0: must be in \[0, 1\)"):
        GrainParameters(polydispersity=1.0)


def test_timestep_beyond_the_stiffest_mode_of_a_dense_packing_is_refused():
    masses = units.disk_masses(units.grain_diameters(GrainParameters()))
    with pytest.raises(ParameterError, match=r"timestep_fraction = 0.6: must be in \(0, 0\.\d+\]"):
        units.contact_law(ContactParameters(timestep_fraction=0.6), masses)
    # the lattice's co-rotation mode (24 kt/m) is the stiffest for Kt = Kn/2: a quarter of
    # the binary tangential mode's dt^2 (6 kt/m for two disks)
    law = units.contact_law(ContactParameters(), masses)
    limit = law.stable_timestep / law.contact_time
    units.contact_law(ContactParameters(timestep_fraction=0.999 * limit), masses)
    with pytest.raises(ParameterError, match="timestep_fraction"):
        units.contact_law(ContactParameters(timestep_fraction=1.001 * limit), masses)


def test_restitution_too_low_for_the_lightest_pair_is_refused():
    masses = units.disk_masses(units.grain_diameters(GrainParameters(polydispersity=0.5)))
    with pytest.raises(ParameterError, match=r"restitution = 0.001: must be in \(0\.\d+, 1\]"):
        units.contact_law(ContactParameters(restitution=0.001), masses)
