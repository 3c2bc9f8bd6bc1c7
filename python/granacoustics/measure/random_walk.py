"""The biased random walk with a fence (paper Sec. 3.3, Fig. 6): a model of why a
pulse suppresses sliding contacts, which then slowly recover.

A walker stands for a contact: its distance below the fence for the contact's
distance from the Coulomb cap (Eq. 5), so walkers at the fence are sliding
contacts; the drift stands for the imposed strain rate, the spread for the
vibrations the contact feels.
"""

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count, check_list, check_number

# a walk's cost goes as walkers x steps; Fig. 6 takes 1000 x 150
MAX_WALKERS = 10**6
MAX_STEPS = 10**4


def fence_walk_options(
    walkers=1000, steps=150, drift=0.1, spread=0.2, fence=1.0, pulse=(50, 60), pulse_factor=10.0, seed=1
):
    """fence_walk's options, checked (ParameterError naming a bad one), as a dict: its
    defaults are Fig. 6's."""
    pulse = check_list("pulse", pulse)
    if len(pulse) != 2:
        raise ParameterError(f"pulse = {pulse!r}: must be (start, end)")
    start = check_count("pulse[0]", pulse[0], low=0)
    check_count("pulse[1]", pulse[1], low=start)  # start == end: no pulse
    return dict(
        walkers=check_count("walkers", walkers, low=1, high=MAX_WALKERS),
        steps=check_count("steps", steps, low=1, high=MAX_STEPS),
        drift=check_number("drift", drift),
        spread=check_number("spread", spread, low=0.0, low_open=True),
        fence=check_number("fence", fence, low=0.0),
        pulse=pulse,
        pulse_factor=check_number("pulse_factor", pulse_factor, low=0.0, low_open=True),
        seed=check_count("seed", seed, low=0),
    )


def fence_walk(**options):
    """Fraction of walkers at the fence after each step (Fig. 6).

    Walkers start at x = 0. The step taken at time t (from t to t + 1) is drawn
    uniformly in [drift - s, drift + s], with s = spread, or s = pulse_factor
    spread for pulse[0] <= t < pulse[1]; x = min(x + dx, fence), so a walker at
    the fence stays there while it draws positive steps. options: those of
    fence_walk_options (walkers, steps, drift, spread, fence, pulse, pulse_factor, seed).

    Returns (t, fraction): t = 1 ... steps, fraction[i] the fraction at time t[i].
    """
    o = fence_walk_options(**options)
    time = np.arange(o["steps"])
    pulse, spread = o["pulse"], o["spread"]
    s = np.where((time >= pulse[0]) & (time < pulse[1]), o["pulse_factor"] * spread, spread)
    rng = np.random.default_rng(o["seed"])
    x = np.zeros(o["walkers"])
    fraction = np.empty(o["steps"])
    for t in time:
        x = np.minimum(x + rng.uniform(o["drift"] - s[t], o["drift"] + s[t], o["walkers"]), o["fence"])
        fraction[t] = np.count_nonzero(x == o["fence"]) / o["walkers"]
    return time + 1, fraction
