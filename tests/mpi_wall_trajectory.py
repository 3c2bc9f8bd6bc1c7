"""Run under mpiexec by test_walls.py: the right wall of a confined packing, on all ranks."""

import json

from mpi4py import MPI

from granacoustics.engine.disks import integrate_commands
from granacoustics.engine.walls import wall_fix_command, wall_state
from test_walls import confined_scene

scene, walls, _ = confined_scene(pressure=20.0, right_mu=0.5)
trajectory = []
with scene as session:
    session.commands(*integrate_commands(), wall_fix_command("walls", "all", walls))
    session.run(0)
    for _ in range(20):
        session.run(50, pre=False)
        trajectory.append(wall_state(session, "walls")["right"]["position"])
if MPI.COMM_WORLD.rank == 0:
    print(json.dumps({"ranks": MPI.COMM_WORLD.size, "trajectory": trajectory}))
