"""A checkpoint's grains for other viewers: one snapshot of a LAMMPS text dump or of
extended XYZ (storage.export), read from the restart file by LAMMPS."""

from pathlib import Path

from ..engine.session import Session
from ..errors import ParameterError
from ..storage.export import COLUMNS, dump_snapshot, export_target, snapshot_rows, write_snapshots, xyz_snapshot


def export_checkpoint(path, out, fmt="dump", overwrite=False):
    """The grains of a checkpoint (a restart file of a biaxial run, e.g.
    RUN/checkpoints/ckpt_00012.restart) as one snapshot in `out`."""
    out = export_target(out, fmt, overwrite)
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"checkpoint = {path}: no such file")
    with Session() as session:
        session.command("read_restart", path)
        positions, velocity = session.gather("x", 3)[:, :2], session.gather("v", 3)[:, :2]
        diameters = 2.0 * session.gather("radius", 1)[:, 0]
        step, dt = session.lmp.extract_global("ntimestep"), session.lmp.extract_global("dt")
        # LAMMPS's time: what had passed at the last timestep change, and the steps since
        time = session.lmp.extract_global("atime") + (step - session.lmp.extract_global("atimestep")) * dt
        boxlo, boxhi = session.lmp.extract_box()[:2]
    box = ((boxlo[0], boxhi[0]), (boxlo[1], boxhi[1]))
    rows = snapshot_rows(positions, diameters, velocity)
    text = dump_snapshot(step, time, box, rows, COLUMNS) if fmt == "dump" else xyz_snapshot(time, box, rows, COLUMNS)
    return write_snapshots(out, [text])
