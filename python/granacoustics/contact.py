"""The paper's contact law (Eqs. 3-5) as LAMMPS `pair_style granular` commands.

- Eq. 3, F_n = -Kn D_n - gamma_n dD_n/dt with a constant gamma_n: `hooke` with
  `damping velocity` (LAMMPS's default `mass_velocity` and the gran/* styles
  multiply gamma_n by the pair's effective mass instead).
- Eq. 4, F_t = -Kt D_t - gamma_t dD_t/dt: `tangential linear_history`, whose
  damping is xgammat times the normal damping coefficient.
- Eq. 5, the Coulomb cap |F_t| <= mu F_n: the same, with F_n including damping.

Where LAMMPS differs from the paper: when a contact slides, the paper resets
the spring to D_t = -F_t / Kt, LAMMPS to xi = -(F_t + gamma_t v_t) / Kt, so
that the spring keeps the dashpot's share. Steady sliding is the same; when
the sliding stops abruptly, LAMMPS's tangential force drops to
mu F_n - gamma_t v_t where the paper's stays at mu F_n.
`verify.check_slip_rule` measures that drop.
"""

from .units import ContactLaw


def pair_commands(law: ContactLaw):
    """pair_style and pair_coeff for grain-grain contacts, as token tuples for Session.commands."""
    return (
        ("pair_style", "granular"),
        (
            "pair_coeff", "*", "*",
            "hooke", law.kn, law.gamma_n,
            "tangential", "linear_history", law.kt, law.xgammat, law.mu,
            "damping", "velocity",
        ),
    )
