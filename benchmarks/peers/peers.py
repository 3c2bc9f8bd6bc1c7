"""Speed beside the peers (issue 7, point 3): the cost per particle-step of stepping
one dense 2D packing with one contact law in bare LAMMPS, our scene, LIGGGHTS 3.8
and YADE 2023.02a, each on one core, all in one run.

    benchmarks/peers/setup.sh          # once: LIGGGHTS and YADE from Debian
    .venv/bin/python benchmarks/peers/peers.py --packing PACK [--grains 1024]
        [--steps S] [--repeats 3] [--codes bare,ours,liggghts,yade] [--out peers.json]

PACK is a directory of `granacoustics prepare` (made with --grains if it holds
no packing). Run it on a quiet machine: every code runs serially, and a busy
core makes all of them slower by different amounts. At 1024 grains the default
steps take about 20 s of bare LAMMPS per round; YADE is expected to take 4-5
times that, ours about as long (about twice the steps, see below).

  bare      bare.lmp: the packing's restart, pair granular hooke + linear_history
            (damping velocity), a fix wall/gran plane at each wall with the law the
            packing was made with, nve/sphere disc, enforce2d - LAMMPS alone.
  bare-history  bare.lmp with pair gran/hooke/history instead: its damping is per
            effective mass, set to gamman / m_eff of two grains of the mean mass.
  ours      granacoustics biaxial from the packing, as a user runs it: compression
            at the scene's strain rate, pressure-controlled and absorbing walls,
            sliding-contact count, records and checkpoints; timed as one call
            (set-up included) over the steps it made. It stops at the checkpoint
            where its regression strain reaches --steps x dt x strain rate, which
            lags the walls' strain: it makes at least --steps, about twice as many.
  liggghts  liggghts.in: hooke/stiffness, tangential history, absolute damping,
            primitive plane walls; grains written from the restart to a data file.
  yade      yade_run.py: ViscElMat, Law2_ScGeom_ViscElPhys_Basic, utils.wall;
            spheres held in the plane as disks, with our masses and inertia.

First each code runs --check-steps steps from the packing at rest: its
grain-grain coordination must agree with bare LAMMPS's within --tolerance and
its kinetic energy stay below 1 % of the packing's elastic energy scale,
p^2 A / 2 kn, or the speeds would compare different physics and the script
stops. Then --repeats rounds, each code once a round in a rotating order:
--warmup untimed steps, then --steps timed by the code (LAMMPS's and LIGGGHTS's
"Loop time", YADE's O.run timed inside its script). Reported: ns per
particle-step (median of the rounds), the coordination each code sees at the
end, and the ratios to bare LAMMPS (median over rounds of the ratio within a
round), beside the issue's goals.
"""

import argparse
import json
import logging
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

# one core: the LAMMPS wheel has OpenMP, and libgomp reads this when it loads
os.environ["OMP_NUM_THREADS"] = "1"

import numpy as np  # noqa: E402

from granacoustics.engine.session import Session  # noqa: E402
from granacoustics.errors import ParameterError  # noqa: E402
from granacoustics.model.scene import load_scene  # noqa: E402
from granacoustics.model.walls import SIDES  # noqa: E402
from granacoustics.runs.biaxial import NEIGHBOR_SKIN, SERIES, biaxial  # noqa: E402
from granacoustics.runs.prepare import PACKING, SUMMARY, prepare  # noqa: E402
from granacoustics.storage.series import read_series  # noqa: E402

HERE = Path(__file__).resolve().parent
CODES = ("bare", "bare-history", "ours", "liggghts", "yade")
LMP = Path(sys.executable).parent / "lmp"

# from the issue: bare LAMMPS measured on this machine, what the peers are expected to cost
EXPECTED = {"bare": "85-106 ns per particle-step", "liggghts": "about 1.2 x bare", "yade": "4-5 x bare"}
# (code, reference, sense, bound) on the ratio of their costs per particle-step: the
# issue's goals for our scene (the peers against bare LAMMPS are expectations, above)
GOALS = (
    ("ours", "bare", "<=", 1.10),
    ("liggghts", "ours", ">=", 1.2),
    ("yade", "ours", ">=", 4.0),
)

# where each code's physics or masses are not bare LAMMPS's, and why
DIFFERENCES = {
    "bare-history": "normal and tangential damping proportional to each contact's effective mass "
    "(equal to bare's for two grains of the mean mass); LAMMPS's gran/hooke/history rescales "
    "the tangential spring when it slides.",
    "ours": "walls of the biaxial test, not fixed planes: the right one under the pressure p* "
    "(mass M*/100), the top one moving at the strain rate; the packing compresses slowly.",
    "liggghts": "sliding contacts: LIGGGHTS caps the tangential spring at mu F_n and drops the "
    "tangential dashpot, LAMMPS caps spring plus dashpot. Masses: density column = our "
    "mass / (pi r^2), which LIGGGHTS in 2D turns back into the mass (equal to rounding); "
    "inertia m r^2 / 2 (nve/sphere in 2D). Grains start with no tangential history.",
    "yade": "normal force clipped at zero (the dashpot never pulls); sliding contacts as LIGGGHTS; "
    "kn, ks, cn, cs of two materials combine in series (grains: 2 x the target); the "
    "absorbing walls' damping exceeds what series can give, so their contacts present at "
    "the start get it set by hand and contacts made later have the grains' gamma_n. "
    "Masses and inertia set per body to ours exactly (utils.sphere would make them 3D). "
    "Grains start with no tangential history.",
}


@dataclass(frozen=True)
class Packing:
    """A prepared packing as every code needs it."""

    directory: Path
    scene: object
    walls: dict  # side: {"position", "kn", "gamman"}
    box: tuple  # ((xlo, xhi), (ylo, yhi))
    grains: dict  # x, y, radius, mass, vx, vy, omega: arrays ordered by atom ID

    @property
    def law(self):
        return self.scene.law

    @property
    def n(self):
        return len(self.grains["x"])

    @property
    def skin(self):
        return NEIGHBOR_SKIN * 2.0 * float(np.mean(self.grains["radius"]))  # the biaxial scene's

    @property
    def elastic_energy_scale(self):
        """p^2 A / 2 kn: the elastic energy of the packing, which a blow-up turns into motion."""
        area = (self.walls["right"]["position"] - self.walls["left"]["position"]) * (
            self.walls["top"]["position"] - self.walls["bottom"]["position"]
        )
        return self.scene.units.p_star**2 * area / (2.0 * self.law.kn)


@dataclass(frozen=True)
class Result:
    seconds_per_step: float
    steps: int
    coordination: float  # grain-grain contacts per grain, 2 C / N
    kinetic: float  # translational kinetic energy at the end


def load_packing(directory):
    scene = load_scene(directory / "scene.toml")
    positions = json.loads((directory / SUMMARY).read_text())["walls"]
    walls = {}
    for side in SIDES:
        kn, gamman = scene.wall_contact(side)
        walls[side] = {"position": positions[side], "kn": kn, "gamman": gamman}
    with Session() as session:
        session.command("read_restart", directory / PACKING)
        x, v = session.gather("x", 3), session.gather("v", 3)
        grains = {
            "x": x[:, 0],
            "y": x[:, 1],
            "radius": session.gather("radius")[:, 0],
            "mass": session.gather("rmass")[:, 0],
            "vx": v[:, 0],
            "vy": v[:, 1],
            "omega": session.gather("omega", 3)[:, 2],
        }
        low, high = session.lmp.extract_box()[:2]
    return Packing(directory, scene, walls, ((low[0], high[0]), (low[1], high[1])), grains)


def write_liggghts_data(path, packing):
    """The grains as a LIGGGHTS data file (atom_style granular), exactly (17 digits);
    five atom types: the grains and the four walls' materials."""
    g = packing.grains
    # in 2D LIGGGHTS takes the density per area: m = density pi r^2
    density = g["mass"] / (math.pi * g["radius"] ** 2)
    (xlo, xhi), (ylo, yhi) = packing.box
    lines = [
        "granacoustics packing for LIGGGHTS",
        "",
        f"{packing.n} atoms",
        f"{1 + len(SIDES)} atom types",
        f"{xlo!r} {xhi!r} xlo xhi",
        f"{ylo!r} {yhi!r} ylo yhi",
        "-0.5 0.5 zlo zhi",
        "",
        "Atoms",
        "",
    ]
    lines += [
        f"{i} 1 {float(2 * r)!r} {float(rho)!r} {float(x)!r} {float(y)!r} 0.0"
        for i, (r, rho, x, y) in enumerate(zip(g["radius"], density, g["x"], g["y"]), start=1)
    ]
    lines += ["", "Velocities", ""]
    lines += [
        f"{i} {float(vx)!r} {float(vy)!r} 0.0 0.0 0.0 {float(w)!r}"
        for i, (vx, vy, w) in enumerate(zip(g["vx"], g["vy"], g["omega"]), start=1)
    ]
    Path(path).write_text("\n".join(lines) + "\n")


def write_liggghts_materials(path, packing):
    """fix property/global for every pair of atom types: 1 the grains, 2-5 the walls."""
    law = packing.law
    walls = [packing.walls[side] for side in SIDES]
    size = 1 + len(walls)

    def matrix(grain_grain, grain_wall):
        """A row-major matrix of one property: grain_wall holds each wall's value. Two
        walls never meet: their entries only fill the matrix."""
        m = np.full((size, size), float(grain_grain))
        m[0, 1:] = m[1:, 0] = grain_wall
        return " ".join(repr(float(v)) for v in m.ravel())

    frictionless = [0.0] * len(walls)
    properties = {
        "kn": matrix(law.kn, [w["kn"] for w in walls]),
        "kt": matrix(law.kt, [law.kt] * len(walls)),
        "gamman_abs": matrix(law.gamma_n, [w["gamman"] for w in walls]),
        "gammat_abs": matrix(law.gamma_t, [law.gamma_t] * len(walls)),
        "coefficientFriction": matrix(law.mu, frictionless),
    }
    lines = [
        f"fix m_{name} all property/global {name} peratomtypepair {size} {values}"
        for name, values in properties.items()
    ]
    Path(path).write_text("\n".join(lines) + "\n")


def write_yade_input(path, packing, warmup, steps):
    law = packing.law
    spec = {
        "grains": {name: values.tolist() for name, values in packing.grains.items()},
        "law": {"kn": law.kn, "gamman": law.gamma_n, "kt": law.kt, "gammat": law.gamma_t, "mu": law.mu},
        "walls": packing.walls,
        "dt": law.timestep,
        "skin": packing.skin,
        "warmup": warmup,
        "steps": steps,
    }
    Path(path).write_text(json.dumps(spec))


def lammps_vars(variables):
    """-var name value ... for lmp and liggghts."""
    words = []
    for name, value in variables.items():
        # floats exactly (numpy's repr would write np.float64(...))
        words += ["-var", name, repr(float(value)) if isinstance(value, float) else str(value)]
    return words


def wall_vars(packing):
    out = {side: packing.walls[side]["position"] for side in SIDES}
    for side in SIDES:
        out[f"{side}_kn"], out[f"{side}_gamman"] = packing.walls[side]["kn"], packing.walls[side]["gamman"]
    return out


def run(command, cwd):
    """Run a code; its output, or an error carrying the end of it."""
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0 or "PEERS" not in done.stdout:
        tail = "\n".join((done.stdout + done.stderr).splitlines()[-15:])
        raise RuntimeError(f"{command[0]} failed (exit {done.returncode}):\n{tail}")
    return done.stdout


def loop_time(output, steps, ranks=1):
    """Seconds per step of the timed run from LAMMPS's or LIGGGHTS's last "Loop time"."""
    seconds, reported = re.findall(rf"Loop time of (\S+) on {ranks} procs for (\d+) steps", output)[-1]
    assert int(reported) == steps, (reported, steps)
    return float(seconds) / steps


def peers_line(output):
    """The numbers of the line `PEERS name value name value ...`."""
    words = next(line for line in output.splitlines() if line.startswith("PEERS ")).split()[1:]
    return {name: float(value) for name, value in zip(words[::2], words[1::2])}


def run_bare(packing, warmup, steps, workdir, pair="granular", ranks=1):
    """bare.lmp on the packing (under the venv's mpiexec with ranks > 1): its Result."""
    law = packing.law
    mean_mass = float(np.mean(packing.grains["mass"]))
    variables = {
        "pair": pair,
        "gamman_per_mass": law.gamma_n / (mean_mass / 2.0),
        "packing": packing.directory.resolve() / PACKING,
        "kn": law.kn,
        "gamman": law.gamma_n,
        "kt": law.kt,
        "xgammat": law.xgammat,
        "mu": law.mu,
        "dt": law.timestep,
        "skin": packing.skin,
        **wall_vars(packing),
        "warmup": warmup,
        "steps": steps,
    }
    command = [str(LMP), "-in", str(HERE / "bare.lmp"), "-log", "none", "-nocite", *lammps_vars(variables)]
    if ranks > 1:
        command = [str(LMP.parent / "mpiexec"), "-n", str(ranks), *command]
    output = run(command, workdir)
    numbers = peers_line(output)
    return Result(loop_time(output, steps, ranks), steps, numbers["contacts"] / packing.n, numbers["kinetic"])


def run_liggghts(packing, warmup, steps, workdir):
    law = packing.law
    data, materials = workdir / "liggghts.data", workdir / "liggghts_materials.in"
    write_liggghts_data(data, packing)
    write_liggghts_materials(materials, packing)
    variables = {
        "data": data,
        "materials": materials,
        "dt": law.timestep,
        "skin": packing.skin,
        **{side: packing.walls[side]["position"] for side in SIDES},
        "warmup": warmup,
        "steps": steps,
    }
    # LIGGGHTS's errors die in its stdout buffer on MPI_Abort: line buffering keeps them
    output = run(
        ["stdbuf", "-oL", "liggghts", "-in", str(HERE / "liggghts.in"), "-log", "none", *lammps_vars(variables)],
        workdir,
    )
    numbers = peers_line(output)
    return Result(loop_time(output, steps), steps, numbers["contacts"] / packing.n, numbers["kinetic"])


def run_yade(packing, warmup, steps, workdir):
    spec = workdir / f"yade_{warmup}_{steps}.json"
    write_yade_input(spec, packing, warmup, steps)
    output = run(["yade", "-j", "1", "-n", "-x", str(HERE / "yade_run.py"), str(spec)], workdir)
    numbers = json.loads(next(line for line in output.splitlines() if line.startswith("PEERS "))[6:])
    return Result(numbers["seconds"] / steps, steps, 2 * numbers["contacts"] / packing.n, numbers["kinetic"])


def run_ours(packing, warmup, steps, workdir):
    """granacoustics biaxial for about `steps` steps (no warm-up: it is timed as a user runs it)."""
    scene = packing.scene
    run_dir = workdir / "ours"
    shutil.rmtree(run_dir, ignore_errors=True)
    start = time.perf_counter()
    biaxial(
        scene, packing.directory, run_dir, quiet=True, max_strain=steps * scene.law.timestep * scene.biaxial.strain_rate
    )
    seconds = time.perf_counter() - start
    series = read_series(run_dir / SERIES)[0]
    done = int(series["step"][-1] - series["step"][0])
    return Result(seconds / done, done, 2 * series["contacts"][-1] / packing.n, series["kinetic_translation"][-1])


def run_bare_history(packing, warmup, steps, workdir):
    return run_bare(packing, warmup, steps, workdir, pair="history")


RUNNERS = {
    "bare": run_bare,
    "bare-history": run_bare_history,
    "ours": run_ours,
    "liggghts": run_liggghts,
    "yade": run_yade,
}


def check_physics(packing, codes, steps, tolerance, workdir):
    """Each code from the packing at rest for `steps` steps; (results, failures)."""
    results = {code: RUNNERS[code](packing, 0, steps, workdir) for code in codes}
    reference = results["bare"].coordination
    limit = 0.01 * packing.elastic_energy_scale
    failures = []
    for code, result in results.items():
        if abs(result.coordination / reference - 1.0) > tolerance:
            failures.append(f"{code}: coordination {result.coordination:.3f}, bare {reference:.3f}")
        if not result.kinetic <= limit:  # also catches NaN
            failures.append(f"{code}: kinetic energy {result.kinetic:.3g} above {limit:.3g}")
    return results, failures


def measure(packing, codes, warmup, steps, repeats, workdir):
    """{code: [Result of each round]}, the codes in a rotating order."""
    rounds = {code: [] for code in codes}
    for k in range(repeats):
        order = codes[k % len(codes) :] + codes[: k % len(codes)]
        for code in order:
            rounds[code].append(RUNNERS[code](packing, warmup, steps, workdir))
            print(
                f"  round {k + 1}: {code} {1e9 * rounds[code][-1].seconds_per_step / packing.n:.0f} ns "
                "per particle-step",
                flush=True,
            )
    return rounds


def ratio(rounds, slow, fast):
    """Median over the rounds of the cost ratio slow / fast within a round."""
    return statistics.median(a.seconds_per_step / b.seconds_per_step for a, b in zip(rounds[slow], rounds[fast]))


def summarize(packing, rounds):
    codes = list(rounds)
    table = {}
    for code in codes:
        runs = rounds[code]
        table[code] = {
            "ns_per_particle_step": statistics.median(1e9 * r.seconds_per_step / packing.n for r in runs),
            "rounds_ns_per_particle_step": [1e9 * r.seconds_per_step / packing.n for r in runs],
            "ratio_to_bare": ratio(rounds, code, "bare"),
            "coordination": runs[-1].coordination,
            "kinetic": runs[-1].kinetic,
            "steps": runs[-1].steps,
        }
    goals = []
    for slow, fast, sense, bound in GOALS:
        if slow in rounds and fast in rounds:
            value = ratio(rounds, slow, fast)
            goals.append(
                {
                    "goal": f"{slow} / {fast} {sense} {bound}",
                    "value": value,
                    "met": value <= bound if sense == "<=" else value >= bound,
                }
            )
    return table, goals


def print_table(packing, table, goals, check):
    rounds = len(next(iter(table.values()))["rounds_ns_per_particle_step"])
    print(f"\n{packing.n} grains, one core, medians of {rounds} rounds; z: grain-grain contacts per grain")
    print(
        f"{'code':12s} {'ns/particle-step':>17s} {'x bare':>7s} {'z (check)':>10s} {'z (end)':>8s} "
        f"{'E_kin (end)':>12s}  expected"
    )
    for code, row in table.items():
        print(
            f"{code:12s} {row['ns_per_particle_step']:17.0f} {row['ratio_to_bare']:7.2f} "
            f"{check[code].coordination:10.3f} "
            f"{row['coordination']:8.3f} {row['kinetic']:12.3g}  {EXPECTED.get(code, '')}"
        )
    print("\ngoals (issue 7):")
    for goal in goals:
        print(f"  {goal['goal']:24s} {goal['value']:.2f}  {'met' if goal['met'] else 'NOT met'}")
    print("\nwhere a code differs from bare LAMMPS:")
    for code in table:
        if code in DIFFERENCES:
            print(f"  {code}: {DIFFERENCES[code]}")


def versions(codes):
    out = {"python": platform.python_version(), "machine": platform.processor() or platform.machine()}
    with Session(plugin=False) as session:
        out["lammps"] = session.version
    for code, command in (("liggghts", ["liggghts", "-log", "none", "-h"]), ("yade", ["yade", "--version"])):
        if code in codes:
            out[code] = subprocess.run(command, capture_output=True, text=True).stdout.splitlines()[0]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--packing", type=Path, required=True, help="directory of granacoustics prepare")
    parser.add_argument("--grains", type=int, default=1024, help="grains of the packing, if it must be made")
    parser.add_argument("--steps", type=int, help="timed steps per code and round (default: 2e8 / grains)")
    parser.add_argument("--warmup", type=int, default=1000, help="untimed steps before them")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--check-steps", type=int, default=2000, help="steps of the physics check")
    parser.add_argument("--tolerance", type=float, default=0.03, help="coordination agreement of the check")
    parser.add_argument("--codes", default=",".join(CODES), help="comma-separated, among " + ", ".join(CODES))
    parser.add_argument("--out", type=Path, help="JSON of the results")
    args = parser.parse_args()
    # our biaxial run logs each checkpoint; the rounds' lines are enough here
    logging.basicConfig(level=logging.WARNING)
    if (args.steps is not None and args.steps < 1) or min(args.repeats, args.check_steps) < 1 or args.warmup < 0:
        parser.error(
            f"--steps, --repeats and --check-steps must be >= 1 and --warmup >= 0, got {args.steps}, {args.repeats}, "
            f"{args.check_steps} and {args.warmup}"
        )
    if not 0.0 < args.tolerance < 1.0:
        parser.error(f"--tolerance must be in (0, 1), got {args.tolerance}")
    codes = args.codes.split(",")
    if "bare" not in codes or not set(codes) <= set(CODES):
        parser.error(f"--codes: among {', '.join(CODES)}, with bare (the reference)")
    for code, program in (("liggghts", "liggghts"), ("yade", "yade")):
        if code in codes and not shutil.which(program):
            parser.error(f"{program} is not installed: run benchmarks/peers/setup.sh")
    if not (args.packing / PACKING).exists():
        try:
            scene = load_scene(overrides={"grains": {"n_grains": args.grains}})
        except ParameterError as error:
            parser.error(f"--grains: {error}")
        prepare(scene, args.packing, quiet=True)
    packing = load_packing(args.packing)
    steps = args.steps or max(1000, int(round(2e8 / packing.n, -3)))
    load = os.getloadavg()[0]
    if load > 0.5:
        print(f"load average {load:.1f}: the machine is busy, these numbers are not the measurement")

    with tempfile.TemporaryDirectory(prefix="peers-") as tmp:
        workdir = Path(tmp)
        print(f"physics check: {args.check_steps} steps from the packing at rest", flush=True)
        check, failures = check_physics(packing, codes, args.check_steps, args.tolerance, workdir)
        for code, result in check.items():
            print(f"  {code:12s} coordination {result.coordination:.3f}, kinetic energy {result.kinetic:.3g}")
        if failures:
            sys.exit("the codes do not step the same physics:\n  " + "\n  ".join(failures))
        print(f"timing: {args.warmup} + {steps} steps per code, {args.repeats} rounds", flush=True)
        rounds = measure(packing, codes, args.warmup, steps, args.repeats, workdir)
    table, goals = summarize(packing, rounds)
    print_table(packing, table, goals, check)
    if args.out:
        args.out.write_text(
            json.dumps(
                {
                    "grains": packing.n,
                    "packing": str(args.packing),
                    "steps": steps,
                    "warmup": args.warmup,
                    "repeats": args.repeats,
                    "load_average_at_start": load,
                    "load_average_at_end": os.getloadavg()[0],
                    "versions": versions(codes),
                    "check": {code: vars(r) for code, r in check.items()},
                    "results": table,
                    "goals": goals,
                    "expected": EXPECTED,
                    "differences": DIFFERENCES,
                },
                indent=1,
            )
        )


if __name__ == "__main__":
    main()
