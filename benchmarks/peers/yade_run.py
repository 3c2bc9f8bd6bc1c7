"""YADE 2023.02a stepping the packing of peers.py with the same law (run by peers.py).

    OMP_NUM_THREADS=1 yade -j 1 -n -x yade_run.py INPUT.json

INPUT.json (written by peers.py): the grains (x, y, radius, mass, vx, vy, omega),
the law (kn, gamman, kt, gammat, mu), the walls (position, kn, gamman of each
side), dt, skin, warmup and steps. Prints one line "PEERS {json}" with the
seconds of the timed O.run, the grain-grain contacts and the kinetic energy.

Spheres in the plane z = 0 with blockedDOFs 'zXY' are disks: their masses and
inertia are set to ours (m, m r^2 / 2) after utils.sphere made them 3D.
"""

import json
import math
import sys
import time

from yade import O, utils
from yade.minieigenHP import Vector3
from yade.wrapper import (
    Bo1_Sphere_Aabb,
    Bo1_Wall_Aabb,
    ForceResetter,
    Ig2_Sphere_Sphere_ScGeom,
    Ig2_Wall_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    Ip2_ViscElMat_ViscElMat_ViscElPhys,
    Law2_ScGeom_ViscElPhys_Basic,
    NewtonIntegrator,
    ViscElMat,
)

AXES = {"left": 0, "right": 0, "bottom": 1, "top": 1}


def series_partner(target, own):
    """The material value that gives `target` in series with `own` (Ip2 combines
    two materials' kn, ks, cn, cs as 1 / (1/a + 1/b)); None if no value can."""
    return 1.0 / (1.0 / target - 1.0 / own) if target < own else None


def add_grains(grains, law):
    """Disks of the given masses and inertia, free in x, y and the rotation about z."""
    # each grain material value twice the target: two equal materials in series give the target
    material = O.materials.append(
        ViscElMat(
            kn=2 * law["kn"],
            ks=2 * law["kt"],
            cn=2 * law["gamman"],
            cs=2 * law["gammat"],
            frictionAngle=math.atan(law["mu"]),
            density=1.0,
        )
    )
    ids = []
    for x, y, r, m, vx, vy, w in zip(*(grains[k] for k in ("x", "y", "radius", "mass", "vx", "vy", "omega"))):
        body = utils.sphere(Vector3(x, y, 0.0), r, material=material)
        body.state.blockedDOFs = "zXY"
        body.state.mass = m
        inertia = 0.5 * m * r * r
        body.state.inertia = Vector3(inertia, inertia, inertia)
        body.state.vel = Vector3(vx, vy, 0.0)
        body.state.angVel = Vector3(0.0, 0.0, w)
        ids.append(O.bodies.append(body))
    return ids


def add_walls(walls, law):
    """Fixed frictionless walls; returns (wall id, axis, gamman to set by hand or None) of each.

    A wall's kn in series with the grains' 2 kn gives the wall's kn exactly. Its
    damping cannot exceed the grains' 2 gamman that way: a softer, more damped
    (absorbing) wall gets the grains' gamman, and set_wall_damping sets its own."""
    added = []
    for side, wall in walls.items():
        kn = series_partner(wall["kn"], 2 * law["kn"])
        if kn is None:
            raise ValueError(f"{side} wall: kn {wall['kn']} >= 2 kn of the grains, which series cannot give")
        cn = series_partner(wall["gamman"], 2 * law["gamman"])
        material = O.materials.append(
            ViscElMat(
                kn=kn,
                ks=2 * law["kt"],
                cn=2 * law["gamman"] if cn is None else cn,
                cs=2 * law["gammat"],
                frictionAngle=0.0,
            )
        )
        wall_id = O.bodies.append(utils.wall(wall["position"], AXES[side], material=material))
        added.append((wall_id, AXES[side], wall["gamman"] if cn is None else None))
    return added


def engines(dt, skin):
    # YADE enlarges each bound by verletDist: skin / 2 pairs two disks when LAMMPS's skin does
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=skin / 2),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
            [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
            [Law2_ScGeom_ViscElPhys_Basic()],
        ),
        NewtonIntegrator(damping=0.0, gravity=Vector3(0, 0, 0)),
    ]
    O.dt = dt


def set_wall_damping(walls, grain_ids):
    """Create the contacts of the walls whose damping series cannot give and set their
    cn (Ip2 runs once per contact, so it stays); contacts such a wall makes later keep
    the grains' gamman."""
    for wall_id, axis, gamman in walls:
        if gamman is None:
            continue
        position = O.bodies[wall_id].state.pos[axis]
        for i in grain_ids:
            body = O.bodies[i]
            if abs(body.state.pos[axis] - position) < body.shape.radius:
                utils.createInteraction(i, wall_id).phys.cn = gamman


def grain_contacts(n_grains):
    """Real interactions between two grains (the walls' ids come after the grains')."""
    return sum(1 for i in O.interactions if i.isReal and i.id1 < n_grains and i.id2 < n_grains)


def kinetic_energy(grain_ids):
    """Translational kinetic energy of the grains."""
    return sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in grain_ids)


spec = json.loads(open(sys.argv[1]).read())
grain_ids = add_grains(spec["grains"], spec["law"])
walls = add_walls(spec["walls"], spec["law"])
engines(spec["dt"], spec["skin"])
set_wall_damping(walls, grain_ids)
# O.run(0) would run for ever
if spec["warmup"]:
    O.run(spec["warmup"], True)
start = time.perf_counter()
O.run(spec["steps"], True)
seconds = time.perf_counter() - start
print(
    "PEERS "
    + json.dumps(
        {
            "seconds": seconds,
            "steps": spec["steps"],
            "contacts": grain_contacts(len(grain_ids)),
            "kinetic": kinetic_energy(grain_ids),
        }
    ),
    flush=True,
)
