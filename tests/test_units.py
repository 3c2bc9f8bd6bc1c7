"""Units and derived numbers against the paper and closed-form results."""

import math

import numpy as np
import pytest

from granacoustics.model import units
from granacoustics.model.params import ContactParameters, GrainParameters


def test_acoustic_time_ratio_is_the_papers_fifty():
    # Eq. 9 at Kn = 2000 p*: the paper's "t*/t_a ~ 50"
    ratio = units.PaperUnits().time / units.acoustic_time(2000.0)
    assert ratio == pytest.approx(math.sqrt(8000.0 / math.pi))
    assert 50.0 <= ratio <= 51.0


@pytest.mark.parametrize("diameter", [0.003, 0.01, 1.0])
def test_acoustic_speed_is_the_chain_speed_of_any_disk(diameter):
    # Eq. 8: v_a = d sqrt(Kn/m) does not depend on the disk size
    m = units.disk_masses([diameter])[0]
    assert units.acoustic_speed(2000.0) == pytest.approx(diameter * math.sqrt(2000.0 / m))


def test_derived_units_follow_from_p_m_rho():
    u = units.PaperUnits(p_star=4.0, m_star=9.0, rho_star=2.0)
    assert u.length == pytest.approx(math.sqrt(9.0 / 2.0))
    assert u.time == pytest.approx(1.5)
    assert u.energy == pytest.approx(18.0)


def test_grains_have_total_mass_m_star_and_the_stated_spread():
    grains = GrainParameters(n_grains=4096, polydispersity=0.2, seed=3)
    d = units.grain_diameters(grains)
    m = units.disk_masses(d)
    assert m.sum() == pytest.approx(1.0)
    assert d.max() / d.min() <= 1.2 / 0.8
    assert d.max() / d.min() > 1.45  # the range is filled
    assert np.array_equal(d, units.grain_diameters(grains))  # seeded


def test_disk_inertia_is_half_m_r_squared():
    assert units.disk_inertia([2.0], [2.0])[0] == pytest.approx(0.5 * 2.0 * 1.0**2)


@pytest.mark.parametrize("e", [0.01, 0.5, 0.92, 1.0])
def test_damping_ratio_gives_back_the_restitution(e):
    k, m_eff = 2000.0, 0.3
    gamma = 2.0 * units.damping_ratio(e) * math.sqrt(k * m_eff)
    assert units.restitution(k, gamma, m_eff) == pytest.approx(e, rel=1e-12)


def test_contact_time_of_an_undamped_spring_is_half_a_period():
    assert units.contact_time(4.0, 0.0, 1.0) == pytest.approx(math.pi / 2.0)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.5, 0.9])
def test_stability_limit_is_where_the_leapfrog_map_turns_unstable(zeta):
    # independent reference: spectral radius of LAMMPS's velocity Verlet step
    # for m x'' = -k x - gamma v(t - dt/2), written as a map of (x, v_half)
    k, m = 3.0, 0.7
    gamma = 2.0 * zeta * math.sqrt(k * m)
    limit = units.stability_limit(k, gamma, m)

    def radius(dt):
        w2, c = k / m, gamma / m
        step = np.array([[1 - w2 * dt**2, dt * (1 - c * dt)], [-w2 * dt, 1 - c * dt]])
        return max(abs(np.linalg.eigvals(step)))

    assert radius(0.999 * limit) <= 1.0 + 1e-12
    assert radius(1.001 * limit) > 1.0


def test_contact_law_in_lammps_numbers():
    m = units.disk_masses(units.grain_diameters(GrainParameters(n_grains=256)))
    law = units.contact_law(ContactParameters(), m)
    assert law.kn == 2000.0
    assert law.kt == 1000.0
    assert law.xgammat == pytest.approx(0.5)
    # gamma_n is the constant of Eq. 3: the mean-mass pair has restitution 0.92
    assert units.restitution(law.kn, law.gamma_n, m.mean() / 2) == pytest.approx(0.92)
    assert law.timestep == pytest.approx(law.contact_time / 50)
    assert law.timestep < law.stable_timestep


def _lattice_stiffness(kn, kt, m, cells=6):
    """Real-space reference: assemble the stiffness matrix of a periodic triangular
    lattice of cells x cells disks, contact by contact, in (u_x, u_y, R theta) per disk."""
    n = cells * cells
    stiffness = np.zeros((3 * n, 3 * n))
    index = np.arange(n).reshape(cells, cells)
    for i in range(cells):
        for j in range(cells):
            for (di, dj), angle in (((1, 0), 0.0), ((0, 1), math.pi / 3), ((-1, 1), 2 * math.pi / 3)):
                a, b = index[i, j], index[(i + di) % cells, (j + dj) % cells]
                normal = np.array([math.cos(angle), math.sin(angle)])
                tangent = np.array([-normal[1], normal[0]])
                dofs = np.r_[3 * a : 3 * a + 3, 3 * b : 3 * b + 3]
                # the contact's displacement, b minus a: normal, and tangential with both rotations
                for spring, row in ((kn, np.r_[-normal, 0.0, normal, 0.0]), (kt, np.r_[-tangent, -1.0, tangent, -1.0])):
                    stiffness[np.ix_(dofs, dofs)] += spring * np.outer(row, row)
    inertia = np.tile([m, m, m / 2], n)
    return stiffness / np.sqrt(np.outer(inertia, inertia))


@pytest.mark.parametrize("kt_over_kn", [0.0, 0.1, 0.5, 1.0])
def test_the_lattice_frequency_is_the_top_of_the_lattice_spectrum(kt_over_kn):
    kn, m = 3.0, 0.7
    reference = np.linalg.eigvalsh(_lattice_stiffness(kn, kt_over_kn * kn, m)).max()
    assert units.lattice_frequency(kn, kt_over_kn * kn, m) ** 2 == pytest.approx(reference, rel=1e-12)
    # the two modes that bound it: normal at the M point, co-rotation at Gamma
    assert reference >= max(6 * kn / m, 24 * kt_over_kn * kn / m) * (1 - 1e-12)
