"""pair gran/hooke/disk (the plugin's contact law for disks) against LAMMPS's own pair granular.

Its physics is tested against analytic results through the scenes that use it
(tests/test_verify.py: restitution, Coulomb cap, slip rule, chain and lattice
wave speeds, energy conservation). Here: it computes the law pair granular
computes (hooke, tangential linear_history, damping velocity) on a squeezed,
rotating, sliding gas; its springs survive a restart file and a move between
ranks; bad input is refused by name.
"""

import contextlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granacoustics.engine.disks import sample
from granacoustics.engine.plugin import plugin_path
from granacoustics.engine.session import Session
from granacoustics.errors import LammpsError
from granacoustics.runs import verify

from conftest import build_plugin

LMP = Path(sys.executable).parent / "lmp"
MU = 0.5

# 300 disks of 12 sizes, spinning, in a periodic box squeezed to 56 % of its area
# within 600 steps (atoms cross the box and the ranks' boundary); newton pair off
# for both styles, so that both sum the same pairs in the same order
CREATE = """
units           lj
dimension       2
atom_style      sphere
atom_modify     map array
newton          off on
boundary        p p p
region          box block 0 20 0 20 -0.5 0.5
create_box      1 box
create_atoms    1 random 300 12345 NULL overlap 0.9 maxtry 200
variable        d atom 0.8+0.4*(id%12)/11
set             type 1 diameter v_d
set             type 1 density/disc 1.0
velocity        all create 1.0 4928 loop geom
set             type 1 omega 0 0 0.5
write_data      {data}
"""

LOAD = """
units           lj
dimension       2
atom_style      sphere
atom_modify     map array
newton          off on
comm_modify     vel yes
boundary        p p p
read_data       {data}
"""

STOCK = f"pair_style granular\npair_coeff * * hooke 1000 5 tangential linear_history 800 0.6 {MU} damping velocity"
DISK = f"pair_style gran/hooke/disk kn 1000 gamman 5 kt 800 gammat 3 mu {MU}\npair_coeff * *"

STEPPING = """
fix             plane all enforce2d
fix             integrate all nve/sphere disc
# the box edges at constant speed: a restarted run continues the same squeeze
fix             squeeze all deform 1 x vel -4.1666666666666667 y vel -4.1666666666666667 remap x
neighbor        0.3 bin
neigh_modify    delay 0 every 1 check yes
timestep        0.002
"""

# counts through single() at every step, which also brings the disks' copies of the
# springs up to date: the restart and rank tests leave it out, so that they test
# the copies the pair style brings up to date by itself
COUNTS = """
fix             sliding all sliding/contacts 1 mu {mu}
compute         virial all pressure NULL pair
thermo_style    custom step f_sliding[1] f_sliding[2] c_virial[1] c_virial[2] c_virial[4]
thermo_modify   format float %.17g
"""

FINISH = """
run             {steps}
write_dump      all custom {{dump}} id x y vx vy omegaz fx fy tqz modify format float %.17g sort id
"""


@pytest.fixture(scope="module")
def start(tmp_path_factory):
    """The gas, written once on one rank (a data file holds velocities and spins)."""
    directory = tmp_path_factory.mktemp("gas")
    deck = directory / "in.create"
    deck.write_text(CREATE.replace("{data}", str(directory / "gas.data")))
    subprocess.run(
        [str(LMP), "-in", str(deck), "-log", "none", "-nocite"],
        cwd=directory,
        check=True,
        capture_output=True,
        timeout=120,
    )
    return directory / "gas.data"


def run_deck(tmp_path, text, name, ranks=1):
    """Run a deck with lmp (on `ranks` ranks); the per-atom dump it writes and its last thermo line."""
    deck = tmp_path / f"in.{name}"
    deck.write_text(text.replace("{dump}", str(tmp_path / f"{name}.dump")))
    command = [str(LMP), "-in", str(deck), "-log", "none", "-nocite"]
    if ranks > 1:
        command = [shutil.which("mpiexec", path=os.path.dirname(sys.executable)), "-n", str(ranks), *command]
    run = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    lines = run.stdout.splitlines()
    last = lines[next(k for k in range(len(lines) - 1, -1, -1) if lines[k].startswith("Loop time")) - 1]
    return np.loadtxt(tmp_path / f"{name}.dump", skiprows=9), np.array(last.split(), dtype=float)


def squeezed(start, tmp_path, pair, name, steps=300, ranks=1, counts=False):
    stepping = STEPPING + (COUNTS.format(mu=MU) if counts else "")
    deck = LOAD.replace("{data}", str(start)) + pair + stepping + FINISH.format(steps=steps)
    return run_deck(tmp_path, deck, name, ranks)


def assert_same_motion(a, b, tolerance):
    """Positions, velocities, spins, forces and torques equal to `tolerance` of each column's scale."""
    assert np.array_equal(a[:, 0], b[:, 0])
    for column, name in enumerate(("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz"), start=1):
        scale = np.abs(a[:, column]).max()
        assert np.abs(a[:, column] - b[:, column]).max() <= tolerance * scale, name


def test_agrees_with_pair_granular_while_squeezed_sliding_and_spinning(start, tmp_path):
    stock, stock_thermo = squeezed(start, tmp_path, STOCK, "stock", counts=True)
    disk, disk_thermo = squeezed(start, tmp_path, DISK, "disk", counts=True)
    contacts, sliding = disk_thermo[1:3]
    # the cap, the frame rotation and the rotation coupling are all at work
    assert contacts > 200 and sliding > 20, disk_thermo
    assert np.abs(stock[:, 5]).max() > 0.1
    # 300 steps of a chaotic gas: rounding differences grow to ~1e-12 (observed), a
    # different law (say torque arm r instead of r - delta/2) shows at 1e-5
    assert_same_motion(stock, disk, 1e-9)
    assert np.array_equal(stock_thermo[1:3], disk_thermo[1:3])
    # pair virial (compute pressure ... pair): ev_tally_xyz as pair granular's
    assert disk_thermo[3:] == pytest.approx(stock_thermo[3:], rel=1e-9)


ROLLING_SDS = "250 1 0.05"  # k, gamma, mu of weak rolling resistance


def test_rolling_in_the_pair_style_moves_the_disks_as_fix_rolling_resistance(start, tmp_path):
    """The squeeze with rolling resistance, each contact's displacement carried across list
    builds, disks and ranks: the pair style's keyword (2D, one number per contact, half list)
    against fix rolling/resistance (3D vectors, each disk its own copy, full list). Both agree
    with LAMMPS's `rolling sds` for two disks to 1e-9 (tests/test_rolling.py); in this squeeze
    pair granular's own sds parts from both by 5 % within 50 steps (measured), as a rolling
    history negated when its record passes to the other disk would: the displacement is the
    same vector seen from either disk."""
    disk = DISK.replace("\n", f" rolling {ROLLING_SDS}\n", 1)
    k, gamma, mu = ROLLING_SDS.split()
    fix = f"{DISK}\nfix rolling all rolling/resistance kn 1000 gamman 5 k {k} gamma {gamma} mu {mu}\n"
    pair_motion, _ = squeezed(start, tmp_path, disk, "pair")
    fix_motion, _ = squeezed(start, tmp_path, fix, "fix")
    plain, _ = squeezed(start, tmp_path, DISK, "plain")
    # rolling resistance is at work: the spins differ from those without it
    assert np.abs(plain[:, 5] - pair_motion[:, 5]).max() > 1e-3 * np.abs(plain[:, 5]).max()
    # rounding grown over 300 steps (1e-12 seen)
    assert_same_motion(fix_motion, pair_motion, 1e-9)
    two, _ = squeezed(start, tmp_path, disk, "two", ranks=2)
    assert_same_motion(pair_motion, two, 1e-8)


def test_a_restart_file_from_before_rolling_resistance_reads_with_its_springs():
    """tests/data/two_disks_before_rolling.restart: two disks pressed together and sliding past
    each other, written by the plugin before it kept rolling displacements (each disk's record
    ends after its springs, the law holds 7 values). Read now, the contact has its spring back:
    single() gives the tangential force the plugin that wrote the file gave, to the last bit."""
    with Session() as session:
        session.commands(
            ("read_restart", Path(__file__).parent / "data" / "two_disks_before_rolling.restart"),
            ("newton", "off", "on"),
            ("comm_modify", "vel", "yes"),
            ("compute", "tangential", "all", "pair/local", "p1", "p2", "p3", "p4"),
        )
        session.run(0)
        rows = np.asarray(session.local_array("tangential"))
    assert rows.tolist() == [[-0.0001574397301515576, 0.020910812244755377, 0.0, 0.02091140492659548]]


def test_springs_survive_a_restart_file(start, tmp_path):
    """Run 300 steps and 300 more, in one LAMMPS or with a restart file and a new LAMMPS between.

    Each second run starts with a set-up, whose forces use full-step velocities (the
    dashpots see other velocities than in a run that goes on): both have it."""
    loaded = LOAD.replace("{data}", str(start)) + DISK + STEPPING
    straight, _ = run_deck(tmp_path, loaded + "run 300\n" + FINISH.format(steps=300), "straight")
    restart = tmp_path / "half.restart"
    subprocess.run(
        [str(LMP), "-log", "none", "-nocite"],
        input=loaded + f"run 300\nwrite_restart {restart}\n",
        cwd=tmp_path,
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    )
    # a new LAMMPS: the pair style comes back from the restart file, the springs with
    # it; newton pair does not (LAMMPS's read_restart leaves it on)
    resumed_deck = f"read_restart {restart}\nnewton off on\n" + STEPPING + FINISH.format(steps=300)
    resumed, _ = run_deck(tmp_path, resumed_deck, "resumed")
    # the same springs, summed after a fresh neighbour list: rounding differences only
    assert_same_motion(straight, resumed, 1e-8)
    # the test can fail: the same law with fresh springs (the restored ones dropped
    # with the first pair style, after a run has used them) moves the disks otherwise
    forgetful, _ = run_deck(
        tmp_path,
        resumed_deck.replace("newton off on\n", f"newton off on\nrun 0\npair_style none\n{DISK}\n", 1),
        "forgetful",
    )
    assert np.abs(forgetful[:, 3] - straight[:, 3]).max() > 1e-4 * np.abs(straight[:, 3]).max()


# the slip rules; activation's time, 5 steps, is resolved: its springs stay beyond the
# cap for several steps, which a rank must carry with the disk
SLIP_RULES = {"lammps": "", "paper": " slip paper", "activation": " slip activation slip_time 0.01"}


@pytest.mark.parametrize("rule", SLIP_RULES)
def test_two_ranks_move_the_same_disks_as_one(start, tmp_path, rule):
    """Disks cross between the ranks with their springs; contacts across the boundary
    are computed by both ranks, each keeping its own copy of the spring."""
    pair = DISK.replace("\n", SLIP_RULES[rule] + "\n", 1)
    one, _ = squeezed(start, tmp_path, pair, "one", steps=600)
    two, _ = squeezed(start, tmp_path, pair, "two", steps=600, ranks=2)
    assert_same_motion(one, two, 1e-8)
    if rule != "lammps":
        # the rule is at work: the disks move otherwise than under LAMMPS's
        lammps, _ = squeezed(start, tmp_path, DISK, "lammps", steps=600)
        assert np.abs(lammps[:, 3] - one[:, 3]).max() > 1e-6 * np.abs(one[:, 3]).max()


ROLLING = "fix rolling all rolling/resistance kn 1000 gamman 5 k 250 gamma 1 mu 0.05 slip paper\n"


@pytest.mark.parametrize("rolling", [False, True], ids=["pair", "pair+rolling"])
def test_a_set_up_changes_no_spring_however_often_repeated(start, tmp_path, rolling):
    """A set-up computes forces without advancing a spring or letting it slip (as LAMMPS's
    granular styles): after the squeeze, with contacts at the cap, one `run 0` or ten before
    the last 100 steps give the same motion bitwise. Under the paper's rule a slip at set-up
    would move the spring (to -F_t / kt, not the -(F_t + gammat v_t) / kt a step left it)."""
    pair = DISK.replace("\n", " slip paper\n", 1) + "\n" + (ROLLING if rolling else "")

    def squeeze(name, set_ups):
        stepping = STEPPING + COUNTS.format(mu=MU) + "run 500\n" + "run 0\n" * set_ups
        return run_deck(tmp_path, LOAD.replace("{data}", str(start)) + pair + stepping + FINISH.format(steps=100), name)

    once, thermo = squeeze("once", 1)
    often, _ = squeeze("often", 10)
    assert thermo[2] > 0  # contacts at the cap
    assert np.array_equal(once, often)


# the squeeze in a fresh process with a given plugin library (LAMMPS keeps loaded plugins
# process-wide); saves x, v, omega, f and torque by atom ID
WITH_PLUGIN = """
import os, sys
import numpy as np
from granacoustics.engine.session import Session
os.environ["LAMMPS_PLUGIN_PATH"] = ""  # importing lammps put the installed plugin there
with Session(plugin=False) as session:
    session.command("plugin", "load", sys.argv[1])
    session.command("include", sys.argv[2])
    np.save(sys.argv[3], np.hstack([session.gather(name, 3) for name in ("x", "v", "omega", "f", "torque")]))
"""


@pytest.fixture(scope="module")
def baseline_plugin(tmp_path_factory):
    """The plugin built without the clones of its loops for wider vectors (x86-64 baseline alone)."""
    return build_plugin(tmp_path_factory.mktemp("baseline"), "-DCMAKE_CXX_FLAGS=-DGRANACOUSTICS_VECTOR_CLONES=")


@pytest.mark.parametrize("rule", SLIP_RULES)
def test_the_vectorised_loops_move_the_disks_as_the_baseline_build_bitwise(start, tmp_path, baseline_plugin, rule):
    """The installed plugin runs the clone for the widest vectors this processor has (AVX-512
    on the machines we test on; on one with none, this compares the baseline with itself)."""
    deck = tmp_path / "in.squeeze"
    pair = DISK.replace("\n", SLIP_RULES[rule] + "\n", 1)
    deck.write_text(LOAD.replace("{data}", str(start)) + pair + STEPPING + "run 600\n")
    moved = {}
    for name, library in (("installed", plugin_path()), ("baseline", baseline_plugin)):
        out = tmp_path / f"{name}.npy"
        command = [sys.executable, "-c", WITH_PLUGIN, str(library), str(deck), str(out)]
        subprocess.run(command, cwd=tmp_path, check=True, capture_output=True, timeout=300)
        moved[name] = np.load(out)
    assert np.abs(moved["installed"]).max() > 0.0
    assert np.array_equal(moved["installed"], moved["baseline"])


@pytest.mark.parametrize(
    "settings, message",
    [
        ("kn 1000 gamman 5 kt 800 gammat 3", "requires the keyword mu"),
        ("kn 1000 gamman 5 kt 800 gammat -3 mu 0.5", "gammat must be >= 0"),
        ("kn -1 gamman 5 kt 800 gammat 3 mu 0.5", "kn must be >= 0"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 xgammat 1", "Unknown pair gran/hooke/disk keyword: xgammat"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 slip soft", "slip must be lammps, paper or activation, got soft"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 slip activation", "slip activation requires slip_time > 0"),
        ("kn 1000 gamman 5 kt 0 gammat 3 mu 0.5 slip activation slip_time 1", "and a spring"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 slip paper slip_time 1", "slip_time acts only with slip activation"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 slip_time -1", "slip_time must be >= 0, got -1"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 rolling 250 -1 0.05", "rolling gamma must be >= 0, got -1"),
        ("kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 rolling 250 1", "Illegal pair gran/hooke/disk rolling command"),
        (
            "kn 1000 gamman 5 kt 800 gammat 3 mu 0.5 slip activation slip_time 1 rolling 0 1 0.05",
            "rolling: slip activation requires slip_time > 0 and a spring",
        ),
    ],
)
def test_refuses_bad_settings_by_name(settings, message):
    with Session() as session:
        session.commands(("dimension", 2), ("atom_style", "sphere"))
        with pytest.raises(LammpsError, match=message):
            session.command("pair_style", "gran/hooke/disk", *settings.split())


TWO_DISKS = (
    ("dimension", 2),
    ("atom_style", "sphere"),
    ("newton", "off", "on"),
    ("comm_modify", "vel", "yes"),
    ("region", "box", "block", -5, 5, -5, 5, -0.5, 0.5),
    ("create_box", 1, "box"),
    ("create_atoms", 1, "single", 0, 0, 0),
    ("create_atoms", 1, "single", 0.99, 0, 0),
    ("set", "type", 1, "density/disc", 1.0),
    ("pair_coeff", "*", "*"),
)


@pytest.mark.parametrize(
    "change, message",
    [
        (("newton", "on"), "requires newton pair off"),
        (("comm_modify", "vel", "no"), "requires comm_modify vel yes"),
    ],
)
def test_refuses_a_setting_it_cannot_honour(change, message):
    with Session() as session:
        session.commands(*TWO_DISKS[:-1], ("pair_style", "gran/hooke/disk", *DISK.split()[2:12]), TWO_DISKS[-1], change)
        with pytest.raises(LammpsError, match=message):
            session.command("run", 0)


def dragged(speed, steps):
    """Commands: verify's slider (atom 2) dragged at `speed` for `steps`, then let go."""
    return (
        ("group", "slider", "id", 2),
        ("fix", "drag", "slider", "move", "linear", speed, 0.0, 0.0),
        ("run", steps),
        ("unfix", "drag"),
    )


@contextlib.contextmanager
def restarted(path):
    """A session of verify's sliding scene read back from a restart file, without a new
    pair_style command."""
    with Session() as session:
        session.commands(
            ("read_restart", path),
            ("newton", "off", "on"),
            ("comm_modify", "vel", "yes"),
            ("neighbor", 0.3, "nsq"),  # the base is a disk much larger than the slider, as in the scene
        )
        yield session


@pytest.mark.parametrize("rule, drop", [("lammps", 1.0), ("paper", 0.0)])
def test_a_restart_file_keeps_the_slip_rule(tmp_path, rule, drop):
    # a contact dragged into sliding, written to a restart file, read back without a new
    # pair_style command and stopped dead: the drop of |F_t| is its rule's (verify's check)
    mu = 0.2
    scene, law, load, m = verify._sliding_scene(mu, slip_rule=rule)
    speed = 0.3 * mu * load / law.gamma_t
    with scene as session:
        session.commands(*dragged(speed, 100), ("write_restart", tmp_path / "sliding.restart"))
        f_n = verify._contact_forces(session, np.zeros(2))[0]
    with restarted(tmp_path / "sliding.restart") as session:
        session.commands(("fix", "drag", "slider", "move", "linear", 0.0, 0.0, 0.0), ("run", 1))
        f_t = verify._contact_forces(session, np.zeros(2))[1]
    # LAMMPS's drop is gamma_t v_t, v_t the drag along the tangent, tilted from it by cos(theta)
    # on the curved base (2e-9): exact for the paper's rule
    assert (mu * f_n - f_t) / (law.gamma_t * speed) == pytest.approx(drop, abs=1e-8)


def test_a_restart_file_keeps_the_slip_activation_law(tmp_path):
    # Eq. 13 relaxing a spring after its drag stopped: the steps after a restart file (read
    # back without a pair_style command) relax it as the steps without one
    mu = 0.2
    scene, law, load, m = verify._sliding_scene(mu, slip_rule="activation", slip_steps=20)
    speed = 0.3 * mu * load / law.gamma_t
    tangential = lambda s: verify._contact_forces(s, np.zeros(2))[1]  # noqa: E731
    with scene as session:
        session.commands(
            *dragged(speed, 500),
            ("set", "atom", 2, "vx", 0.0, "vy", 0.0),
            ("run", 10),
            ("write_restart", tmp_path / "relaxing.restart"),
        )
        uninterrupted = sample(session, 20, 1, tangential)
    with restarted(tmp_path / "relaxing.restart") as session:
        again = sample(session, 20, 1, tangential)
    assert uninterrupted[-1] > mu * load * (1 + 1e-6)  # still relaxing: above the cap
    assert again == pytest.approx(uninterrupted, rel=1e-12)
