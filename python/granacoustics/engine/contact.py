"""The paper's contact law (Eqs. 3-5) as LAMMPS commands.

- Eq. 3, F_n = -Kn D_n - gamma_n dD_n/dt with a constant gamma_n.
- Eq. 4, F_t = -Kt D_t - gamma_t dD_t/dt, D_t the tangential spring.
- Eq. 5, the Coulomb cap |F_t| <= mu F_n, with F_n including damping.

The scenes use the plugin's `pair_style gran/hooke/disk`: this law for disks
in the plane, with LAMMPS's conventions, which does what LAMMPS's own `pair_style
granular` with `hooke`, `tangential linear_history` and `damping velocity`
(`stock_pair_commands`) does for a 3D model, for less (docs/benchmarks.md), and
agrees with it to rounding
(tests/test_pair_disk.py). (LAMMPS's default `mass_velocity` damping
and the gran/* styles multiply gamma_n by the pair's effective mass instead.)
gran/hooke/disk needs newton pair off: `newton off on` keeps newton bond as it
is, which LAMMPS does not let change once the box exists.

Where LAMMPS differs from the paper: when a contact slides, the paper resets
the spring to D_t = -F_t / Kt, LAMMPS to xi = -(F_t + gamma_t v_t) / Kt, so
that the spring keeps the dashpot's share. Steady sliding is the same; when
the sliding stops abruptly, LAMMPS's tangential force drops to
mu F_n - gamma_t v_t where the paper's stays at mu F_n. The pair style does
either (`slip lammps|paper`, the scene's contact.slip_rule); pair granular
only LAMMPS's. `verify.check_slip_rule` measures the drop under both.
"""

from ..model.units import ContactLaw
from .decks import deck_commands


def law_variables(law: ContactLaw, rolling=(0.0, 0.0, 0.0)):
    """The variables of lammps_inputs/contact.lmp for a contact law; rolling: the k, gamma
    and mu of weak rolling resistance (none when k and gamma are 0)."""
    return dict(
        kn=law.kn,
        gamman=law.gamma_n,
        kt=law.kt,
        gammat=law.gamma_t,
        mu=law.mu,
        slip=law.slip_rule,
        slip_time=law.slip_time,
        rolling_k=rolling[0],
        rolling_gamma=rolling[1],
        rolling_mu=rolling[2],
    )


def pair_commands(law: ContactLaw, rolling=(0.0, 0.0, 0.0)):
    """newton, pair_style and pair_coeff for grain-grain contacts (lammps_inputs/contact.lmp),
    as token tuples for Session.commands; rolling: as law_variables takes it."""
    return deck_commands("contact.lmp", **law_variables(law, rolling))


def stock_pair_commands(law: ContactLaw):
    """The same law with LAMMPS's own pair granular: the reference of tests and benchmarks."""
    return (
        ("pair_style", "granular"),
        (
            "pair_coeff",
            "*",
            "*",
            "hooke",
            law.kn,
            law.gamma_n,
            "tangential",
            "linear_history",
            law.kt,
            law.xgammat,
            law.mu,
            "damping",
            "velocity",
        ),
    )


# fix sliding/contacts's global vector, in order
SLIDING_OUTPUTS = ("contacts", "sliding_contacts")


def sliding_reference(fix_id, quantity):
    """A count of fix sliding/contacts as a LAMMPS reference, f_ID[k]."""
    return f"f_{fix_id}[{SLIDING_OUTPUTS.index(quantity) + 1}]"


def sliding_counts(session, fix_id):
    """{"contacts": ..., "sliding_contacts": ...} of fix sliding/contacts at its last count."""
    return {q: session.fix_value(fix_id, k) for k, q in enumerate(SLIDING_OUTPUTS)}
