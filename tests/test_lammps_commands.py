"""The plugin's styles under the LAMMPS commands a deck may use around them: rank counts
(1-4, oversubscribed), sorting, several runs, `run 0`, restarts read on other rank
counts, checkpoint-and-continue, atoms deleted and created, timestep changes, pair
hybrid, and the commands the styles refuse.

Every deck reads one gas (tests/decks/gas.lmp, written once on one rank, so that
atom IDs are the same on every rank count) and sets up every style of the plugin
(tests/decks/styles.lmp). Runs on other rank counts, or with atoms in another
order, differ from each other by rounding only (summation order); runs that must
do the same arithmetic are compared bitwise."""

import numpy as np
import pytest

from granacoustics.engine.session import Session
from granacoustics.errors import LammpsError
from granacoustics.storage.frames import id_range

from conftest import DECKS, run_lmp

SYSTEM = f"""
units           lj
dimension       2
atom_style      sphere
atom_modify     map array
boundary        f f p
read_data       {{data}}
include         {DECKS / "styles.lmp"}
"""
STATE = f"include         {DECKS / 'state.lmp'}\n"
# after rounding-level differences have grown through 600 steps of collisions
ROUNDING = 1e-9


@pytest.fixture(scope="module")
def gas(tmp_path_factory):
    directory = tmp_path_factory.mktemp("gas")
    run_lmp(DECKS / "gas.lmp", cwd=directory, variables={"data": directory / "gas.data"})
    return directory / "gas.data"


def run_state(gas, directory, name, body, ranks=1, head=None, **variables):
    """Run SYSTEM (or `head`) + body + STATE on `ranks` ranks; the per-atom state (sorted by
    ID) and the walls' line (right position and velocity, top position, velocity and force,
    contacts, sliding contacts)."""
    deck = directory / f"in.{name}"
    deck.write_text((head or SYSTEM).replace("{data}", str(gas)) + body + STATE)
    run_lmp(deck, ranks=ranks, cwd=directory, variables={"out": directory / name, **variables})
    return (np.loadtxt(directory / f"{name}.dump", skiprows=9), np.loadtxt(directory / f"{name}.walls"))


def assert_close(a, b, tolerance):
    (atoms_a, walls_a), (atoms_b, walls_b) = a, b
    assert np.array_equal(atoms_a[:, 0], atoms_b[:, 0])
    scale = np.maximum(np.abs(atoms_a).max(axis=0), 1.0)
    assert (np.abs(atoms_a - atoms_b) <= tolerance * scale).all()
    assert np.abs(walls_a[:5] - walls_b[:5]).max() <= tolerance * np.abs(walls_a[:5]).max()
    assert np.array_equal(walls_a[5:], walls_b[5:])  # contacts, sliding contacts


def assert_bitwise(a, b):
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


@pytest.fixture(scope="module")
def straight(gas, tmp_path_factory):
    """600 steps on one rank, in two runs."""
    return run_state(gas, tmp_path_factory.mktemp("straight"), "straight", "run 300\nrun 300 pre no\n")


def test_the_gas_moves_between_ranks_and_its_contacts_slide(straight):
    atoms, walls = straight
    assert walls[5] > 40 and walls[6] > 10  # contacts, sliding ones
    assert (atoms[:, 6] != 0).any()  # a spring on the frictional left wall


@pytest.mark.parametrize("ranks", [2, 3, 4])
def test_rank_counts_give_the_one_rank_run(gas, straight, tmp_path, ranks):
    # 3 and 4 ranks oversubscribe this machine's 2 cores
    assert_close(run_state(gas, tmp_path, "ranks", "run 300\nrun 300 pre no\n", ranks=ranks), straight, ROUNDING)


def test_sorting_every_step_changes_only_the_summation_order(gas, straight, tmp_path):
    sorted_ = run_state(gas, tmp_path, "sorted", "atom_modify sort 1 0.6\nrun 300\nrun 300 pre no\n", ranks=2)
    assert_close(sorted_, straight, ROUNDING)


def test_runs_in_parts_without_setup_are_one_run(gas, tmp_path):
    whole = run_state(gas, tmp_path, "whole", "run 600\n", ranks=2)
    parts = run_state(gas, tmp_path, "parts", "run 200\nrun 150 pre no\nrun 250 pre no\n", ranks=2)
    assert_bitwise(parts, whole)


def test_run_0_between_runs_changes_nothing(gas, tmp_path):
    plain = run_state(gas, tmp_path, "plain", "run 300\nrun 300\n", ranks=2)
    with_zero = run_state(gas, tmp_path, "zero", "run 0\nrun 300\nrun 0\nrun 0\nrun 300\n", ranks=2)
    assert_bitwise(with_zero, plain)


CHECKPOINTS = """run 0
variable        cycle loop 12
label           cycle
run             50 pre no post no
write_restart   {restart} {option}
next            cycle
jump            SELF cycle
"""


def test_checkpoints_in_a_run_leave_it_unchanged_on_two_ranks(gas, tmp_path):
    # write_restart's default re-initialisation re-distributes the atoms under the
    # neighbour lists that `run N pre no` keeps: with noinit the run is the run without
    # checkpoints, bitwise (the drivers and in.biaxial write checkpoints so)
    restart = tmp_path / "cycle.restart"
    without = run_state(gas, tmp_path, "without", "run 0\nrun 600 pre no\n", ranks=2)
    noinit = run_state(gas, tmp_path, "noinit", CHECKPOINTS.format(restart=restart, option="noinit"), ranks=2)
    assert_bitwise(noinit, without)
    default = run_state(gas, tmp_path, "default", CHECKPOINTS.format(restart=restart, option=""), ranks=2)
    assert not np.array_equal(default[0], without[0])


RESTARTED = f"""
read_restart    {{restart}}
include         {DECKS / "styles.lmp"}
"""


@pytest.fixture(scope="module")
def restarts(gas, tmp_path_factory):
    """300 steps written into restart files (noinit) on 1 and on 2 ranks."""
    directory = tmp_path_factory.mktemp("restarts")
    files = {}
    for ranks in (1, 2):
        files[ranks] = directory / f"np{ranks}.restart"
        run_state(gas, directory, f"write{ranks}", f"run 300\nwrite_restart {files[ranks]} noinit\n", ranks=ranks)
    return files


@pytest.mark.parametrize("written, read", [(2, 1), (1, 3), (2, 4)])
def test_a_restart_continues_alike_on_any_rank_count(gas, restarts, tmp_path, written, read):
    head = RESTARTED.replace("{restart}", str(restarts[written]))
    reference = run_state(
        gas, tmp_path, "reference", "run 300\n", head=RESTARTED.replace("{restart}", str(restarts[1]))
    )
    assert_close(run_state(gas, tmp_path, "continued", "run 300\n", ranks=read, head=head), reference, ROUNDING)


def test_sliding_contacts_counts_under_pair_hybrid(tmp_path):
    # the same gas with a second, unused atom type: all pairs are 1-1, so hybrid computes
    # what gran/hooke/disk alone computes
    gas = tmp_path / "gas2.data"
    run_lmp(DECKS / "gas.lmp", cwd=tmp_path, variables={"data": gas, "types": 2})
    alone = run_state(gas, tmp_path, "alone", "run 300\n")
    hybrid = run_state(gas, tmp_path, "hybrid", "run 300\n", pair="hybrid/disk")
    assert_close(hybrid, alone, ROUNDING)


def test_grains_outside_the_pair_styles_list_on_two_ranks(tmp_path):
    # a third of the grains are of a type pair hybrid gives to pair zero, so they are not
    # in gran/hooke/disk's list; sorting moves other grains into their slots. LAMMPS's own
    # pair granular in their place is the reference
    gas = tmp_path / "gas2.data"
    run_lmp(DECKS / "gas.lmp", cwd=tmp_path, variables={"data": gas, "types": 2})
    body = "group other id <= 75\nset group other type 2\natom_modify sort 1 0.6\nrun 1500\n"
    ours = run_state(gas, tmp_path, "disk", body, ranks=2, pair="hybrid/disk")
    lammps = run_state(gas, tmp_path, "granular", body, ranks=2, pair="hybrid/granular")
    assert_close(ours, lammps, ROUNDING)


TWO_DISKS = """
units           lj
dimension       2
atom_style      sphere
atom_modify     map array
boundary        f f p
newton          off on
comm_modify     vel yes
region          box block -5 5 -5 5 -0.5 0.5
create_box      1 box
"""


def issue_deck(session, text):
    """A deck's lines, each one command (no continued lines), issued in a Session."""
    for line in text.strip().splitlines():
        session.command(*line.split())


def run_script(tmp_path, name, text, ranks=1, check=True):
    deck = tmp_path / f"in.{name}"
    deck.write_text(text)
    return run_lmp(deck, ranks=ranks, cwd=tmp_path, check=check)


def test_rolling_resistance_without_a_spring_is_a_capped_dashpot(tmp_path):
    # two pinned disks pressed together, one spinning: with k = 0 the dashpot alone acts,
    # capped at mu |F_n| (gamma |v_roll| = 7.5 > mu F_n = 2), so each disk feels the
    # constant torque R_eff mu F_n against the relative spin from the first step on (the
    # set-up of a new contact carries none, as LAMMPS's)
    steps, dt, spin = 1000, 1e-4, 3.0
    run_script(
        tmp_path,
        "roll",
        TWO_DISKS
        + f"""
create_atoms    1 single 0 0 0
create_atoms    1 single 0.98 0 0
set             group all diameter 1.0
set             group all density/disc 1.0
set             atom 1 omega 0 0 {spin}
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 0 gammat 0 mu 0
pair_coeff      * *
timestep        {dt}
fix             integrate all nve/sphere disc
fix             pinned all setforce 0 0 0
fix             rolling all rolling/resistance kn 2000 gamman 5 k 0 gamma 10 mu 0.05
run             {steps}
write_dump      all custom {tmp_path / "roll.dump"} id omegaz modify sort id format float %.17g
""",
    )
    omega = np.loadtxt(tmp_path / "roll.dump", skiprows=9)[:, 1]
    inertia = np.pi * 0.5**2 * 0.5**2 / 2
    torque = 0.25 * 0.05 * 2000 * 0.02  # R_eff mu kn delta
    # velocity Verlet: the set-up's zero torque, then 2 steps - 1 half kicks of the cap
    kick = (2 * steps - 1) * dt / 2 * torque / inertia
    np.testing.assert_allclose(omega, [spin - kick, kick], rtol=1e-12)


def test_created_atoms_start_without_the_deleted_atoms_state(tmp_path):
    # the last atom slides along the frictional left wall (a spring); deleted, its slot
    # goes to a new atom away from everything
    run_script(
        tmp_path,
        "created",
        TWO_DISKS
        + f"""
create_atoms    1 single 2 0 0
create_atoms    1 single -4.49 0 0
set             group all diameter 1.0
set             group all density/disc 1.0
velocity        all set 0 1 0
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3
pair_coeff      * *
timestep        1e-4
fix             integrate all nve/sphere disc
fix             walls all wall/biaxial left -5 fixed kn 2000 gamman 5 mu 0.3 kt 1000 gammat 2.5 &
                  right 5 fixed kn 2000 bottom -5 fixed kn 2000 top 5 fixed kn 2000
run             20
group           slider id 2
delete_atoms    group slider compress no
create_atoms    1 single 3 3 0
set             atom 2 diameter 1.0
set             atom 2 density/disc 1.0
run             0
write_dump      all custom {tmp_path / "created.dump"} id f_walls[1] modify sort id
""",
    )
    atoms = np.loadtxt(tmp_path / "created.dump", skiprows=9)
    assert atoms[1, 0] == 2 and atoms[1, 1] == 0.0


def frames_gas(ranks):
    """25 disks of a gas in a periodic box, split into `ranks` slabs along x."""
    return f"""
units           lj
dimension       2
atom_style      sphere
atom_modify     map array
boundary        p p p
newton          off on
comm_modify     vel yes
processors      {ranks} 1 1
region          box block 0 10 0 10 -0.5 0.5
create_box      1 box
create_atoms    1 random 25 7 NULL overlap 0.9 maxtry 1000
set             group all diameter 1.0
set             group all density/disc 1.0
velocity        all create 2500.0 5 dist gaussian
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3
pair_coeff      * *
neighbor        0.2 bin
neigh_modify    every 1 delay 0 check no
timestep        2e-3
fix             integrate all nve/sphere disc
"""


@pytest.mark.parametrize("ranks", [1, 2, 3])
def test_recorded_frames_are_the_velocities_of_their_steps(tmp_path, ranks):
    # a gas crossing the ranks' boundaries, lists rebuilt at every step (atoms move between
    # ranks within the block); M = 10 frames over runs of 3, 4 and 3 steps; every frame must
    # be the velocities dumped at its step, in the share of atom IDs of each rank (25 atoms:
    # shares of 25, of 12 and 13, of 8, 8 and 9)
    run_script(
        tmp_path,
        "frames",
        frames_gas(ranks)
        + f"""
fix             frames all record/velocities 1 10
dump            steps all custom 1 {tmp_path / "steps.dump"} id x vx vy
dump_modify     steps sort id format float %.17g
run             3
run             4
undump          steps
dump            steps all custom 1 {tmp_path / "last.dump"} id x vx vy
dump_modify     steps sort id format float %.17g
dump            frames all local 10 {tmp_path / "frames.dump"} f_frames[1] f_frames[2]
dump_modify     frames format float %.17g
run             3
""",
        ranks=ranks,
    )

    def snapshots(path, rows):
        lines = path.read_text().splitlines()
        size = 9 + rows
        return {int(lines[k + 1]): np.loadtxt(lines[k + 9 : k + size]) for k in range(0, len(lines), size)}

    steps = snapshots(tmp_path / "steps.dump", 25) | snapshots(tmp_path / "last.dump", 25)
    rows = snapshots(tmp_path / "frames.dump", 250)[10]  # every rank's rows, in rank order
    assert sorted(steps) == list(range(11)) and rows.shape == (250, 2)
    frames = np.empty((10, 25, 2))
    for rank in range(ranks):
        first, count = id_range(25, rank, ranks)
        frames[:, first : first + count] = rows[10 * first : 10 * (first + count)].reshape(10, count, 2)
    for frame in range(10):
        np.testing.assert_array_equal(frames[frame], steps[frame + 1][:, 2:])
    # some atoms change ranks, some collide (their velocities change)
    slab = [np.floor(steps[k][:, 1] * ranks / 10.0) for k in (0, 10)]
    assert ranks == 1 or np.any(slab[0] != slab[1])
    assert np.abs(np.diff([steps[k][:, 2] for k in range(1, 11)], axis=0)).max() > 0.0


def test_a_block_of_frames_stays_as_it_is_while_the_next_is_taken():
    # a driver writes one block of M frames while LAMMPS takes the next (runs of 5 and 3
    # steps, M = 5): the next block goes into the fix's other array
    with Session() as session:
        issue_deck(session, frames_gas(1))
        session.command("fix", "frames", "all", "record/velocities", 1, 5)
        session.run(5)
        block = session.local_view("frames")
        kept = block.copy()
        np.testing.assert_array_equal(block[4 * 25 :], session.gather("v", 3)[:, :2])  # frame 4, by ID
        session.run(3)
        following = session.local_view("frames")
        assert np.array_equal(block, kept) and not np.shares_memory(block, following)
        np.testing.assert_array_equal(following[2 * 25 : 3 * 25], session.gather("v", 3)[:, :2])


@pytest.mark.parametrize(
    "commands, message",
    [
        (
            "group gone id 3\ndelete_atoms group gone compress no\nfix frames all record/velocities 1 10\n",
            "Fix record/velocities needs atom IDs 1 .. 24 (the atoms' count), the largest is 25",
        ),
        (
            "fix frames all record/velocities 1 10\nrun 5\ngroup gone id 3\ndelete_atoms group gone\nrun 5\n",
            "Fix record/velocities keeps frames of atom IDs 1 .. 25: the atoms have changed since it was defined",
        ),
        (
            "fix frames all record/velocities 1 10\nrun 5\ngroup gone id 3\ndelete_atoms group gone\nrun 5 pre no\n",
            "Fix record/velocities keeps frames of 25 atoms, there are now 24",
        ),
        # 2 x 5e7 frames of 25 atoms: more doubles than a local array's rows can count
        ("fix frames all record/velocities 1 50000000\n", "Fix record/velocities M = 50000000: 50000000 frames"),
        # a block of N M steps past an int (the local array's interval)
        (
            "fix frames all record/velocities 100000 100000\n",
            "Fix record/velocities N = 100000, M = 100000: N M steps must be at most 2147483647",
        ),
    ],
)
def test_frames_of_atoms_that_change_are_refused(tmp_path, commands, message):
    run = run_script(tmp_path, "changed", frames_gas(1) + commands + "run 0\n", check=False)
    assert run.returncode != 0 and message in run.stdout, run.stdout[-2000:]


def test_created_atoms_conserve_spin_under_rolling_resistance(tmp_path):
    # three pinned disks in a row, the middle one spinning; the rolling torques of a
    # contact are equal and opposite, so the total spin is conserved. The right disk is
    # deleted (the last slot takes the left one's state) and a new one created in its place
    run_script(
        tmp_path,
        "spin",
        TWO_DISKS
        + f"""
create_atoms    1 single 0 0 0
create_atoms    1 single 0.98 0 0
create_atoms    1 single -0.98 0 0
set             group all diameter 1.0
set             group all density/disc 1.0
set             atom 1 omega 0 0 3
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 0 gammat 0 mu 0
pair_coeff      * *
timestep        1e-4
fix             integrate all nve/sphere disc
fix             pinned all setforce 0 0 0
fix             rolling all rolling/resistance kn 2000 gamman 5 k 500 gamma 1 mu 0.05
run             200
group           right id 2
delete_atoms    group right compress no
create_atoms    1 single 0.98 0 0
set             atom 4 diameter 1.0
set             atom 4 density/disc 1.0
write_dump      all custom {tmp_path / "before.dump"} id omegaz modify sort id format float %.17g
run             200
write_dump      all custom {tmp_path / "after.dump"} id omegaz modify sort id format float %.17g
""",
    )
    before, after = (np.loadtxt(tmp_path / f"{name}.dump", skiprows=9) for name in ("before", "after"))
    assert np.array_equal(before[:, 0], [1, 3, 4]) and after[2, 1] != 0.0
    assert abs(after[:, 1].sum() - before[:, 1].sum()) <= 1e-13 * abs(before[:, 1]).max()


def test_a_wall_recreated_as_fixed_stands_where_its_command_puts_it(tmp_path):
    restart = tmp_path / "walls.restart"
    walls = "fix walls all wall/biaxial left -4 fixed kn 2000 right 4 pressure 1 mass 1 kn 2000 bottom -4 fixed kn 2000"
    report = 'print "$(f_walls[6]:%.17g) $(f_walls[16]:%.17g) $(f_walls[17]:%.17g)" file {file} screen no\n'
    run_script(
        tmp_path,
        "moving",
        TWO_DISKS
        + f"""
create_atoms    1 single 0 0 0
create_atoms    1 single 2 2 0
set             group all density/disc 1.0
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3
pair_coeff      * *
timestep        1e-3
fix             integrate all nve/sphere disc
{walls} top 4 velocity -0.5 kn 2000 gamman 5
run             100
write_restart   {restart} noinit
"""
        + report.format(file=tmp_path / "moving.txt"),
    )
    run_script(
        tmp_path,
        "fixed",
        f"""
read_restart    {restart}
newton          off on
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3
pair_coeff      * *
{walls} top 3.5 fixed kn 2000 gamman 5
run             0
"""
        + report.format(file=tmp_path / "fixed.txt"),
    )
    right, top, _ = np.loadtxt(tmp_path / "moving.txt")
    assert top == pytest.approx(4 - 0.5 * 0.1, rel=1e-12)
    # the pressure wall continues from the file, the fixed top wall stands at rest at 3.5
    assert np.array_equal(np.loadtxt(tmp_path / "fixed.txt"), [right, 3.5, 0.0])


def test_walls_follow_a_timestep_changed_between_runs(tmp_path):
    # the top wall at -1, the bottom one pushed up by P L / M = 20 (L = right - left = 10)
    run_script(
        tmp_path,
        "dt",
        TWO_DISKS.replace("-5 5 -5 5", "-1 11 -1 11")
        + f"""
create_atoms    1 single 5 5 0
set             group all density/disc 1.0
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3
pair_coeff      * *
fix             integrate all nve/sphere disc
fix             walls all wall/biaxial left 0 fixed kn 2000 right 10 fixed kn 2000 &
                  bottom 0 pressure 2 mass 1 kn 2000 top 10 velocity -1 kn 2000
timestep        1e-3
run             100
timestep        2e-3
run             100 pre no
print           "$(f_walls[11]:%.17g) $(f_walls[16]:%.17g)" file {tmp_path / "dt.txt"} screen no
""",
    )
    bottom, top = np.loadtxt(tmp_path / "dt.txt")
    # x = a t1^2 / 2 + a t1 t2 + a t2^2 / 2 with t1 = 0.1, t2 = 0.2 (Verlet is exact here)
    assert bottom == pytest.approx(20 * 0.3**2 / 2, rel=1e-12)
    assert top == pytest.approx(10 - 0.3, rel=1e-12)


GAS_WITH_DISKS = (
    TWO_DISKS
    + """
create_atoms    1 single 0 0 0
create_atoms    1 single 0.98 0 0
set             group all density/disc 1.0
pair_style      gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3
pair_coeff      * *
fix             integrate all nve/disk
"""
)


@pytest.mark.parametrize(
    "change, message",
    [
        ("", "Pair gran/hooke/disk requires atom IDs (atom_modify id yes)"),
        ("run 0\nreset_atoms id\n", "Cannot use reset_atoms id with a fix DISK_HISTORY storing atom IDs"),
        ("run 0\nunfix GRANACOUSTICS_DISK_HISTORY\n", "its springs were deleted with unfix"),
        (
            "run 10\ngroup first id 1\ndelete_atoms group first\n",
            "atom IDs changed since its contact histories were stored "
            "(delete_atoms renumbers atoms unless given compress no)",
        ),
    ],
)
def test_commands_that_would_scramble_the_springs_are_refused(tmp_path, change, message):
    text = GAS_WITH_DISKS + change + "run 0\n"
    if not change:
        text = text.replace("atom_modify     map array", "atom_modify     id no")
    run = run_script(tmp_path, "refused", text, check=False)
    assert run.returncode != 0 and message in run.stdout, run.stdout[-2000:]


def test_a_pair_style_command_after_unfix_starts_without_springs(tmp_path):
    pair = "pair_style gran/hooke/disk kn 2000 gamman 5 kt 1000 gammat 2.5 mu 0.3\n"
    run = run_script(
        tmp_path, "again", GAS_WITH_DISKS + "run 10\nunfix GRANACOUSTICS_DISK_HISTORY\n" + pair + "run 10\n"
    )
    assert run.returncode == 0


def test_a_grain_with_a_non_finite_velocity_stops_the_run():
    with Session() as session:
        issue_deck(session, GAS_WITH_DISKS)
        session.command(
            "fix",
            "walls",
            "all",
            "wall/biaxial",
            "left",
            -5,
            "fixed",
            "kn",
            2000,
            "right",
            5,
            "fixed",
            "kn",
            2000,
            "bottom",
            -5,
            "fixed",
            "kn",
            2000,
            "top",
            5,
            "fixed",
            "kn",
            2000,
        )
        session.run(0)
        v = session.gather("v", 3)
        v[0, 0] = np.nan
        session.scatter("v", v)
        with pytest.raises(LammpsError, match="non-finite"):
            session.run(2)
