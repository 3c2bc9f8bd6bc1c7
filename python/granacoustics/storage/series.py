"""Time series in HDF5, appended as a run goes and readable after a crash.

Each column is a resizable, chunked float64 dataset. Rows are kept in memory
until `commit` (a driver commits at each checkpoint: rows after the last one are
dropped on resuming anyway) and on closing; each commit is one write per column
and a flush. The file's attributes hold the units, the scene (TOML) and the
LAMMPS version.
"""

import h5py
import numpy as np


class Series:
    def __init__(self, path, columns, units=None):
        self.file = h5py.File(path, "a")
        self.columns = tuple(columns)
        for name in self.columns:
            if name not in self.file:
                self.file.create_dataset(name, shape=(0,), maxshape=(None,), chunks=(1024,), dtype="f8")
                if units and name in units:
                    self.file[name].attrs["units"] = units[name]
        # handles kept: a lookup by name costs more than the write
        self.datasets = {name: self.file[name] for name in self.columns}
        self.rows = []
        self.file.flush()

    def __len__(self):
        return len(self.datasets[self.columns[0]]) + len(self.rows)

    def append(self, row):
        self.rows.append(row)

    def commit(self):
        """Write the rows appended since the last commit, one write per column (a row at a
        time costs a write per value)."""
        if not self.rows:
            return
        n = len(self.datasets[self.columns[0]])
        for name, dataset in self.datasets.items():
            dataset.resize((n + len(self.rows),))
            dataset[n:] = [row[name] for row in self.rows]
        self.rows = []
        self.file.flush()

    def truncate_after(self, step):
        """Drop the rows after `step` (resuming from the checkpoint at that step)."""
        self.commit()
        steps = self.datasets["step"][:]
        keep = int(np.searchsorted(steps, step, side="right"))
        for dataset in self.datasets.values():
            dataset.resize((keep,))
        self.file.flush()

    def close(self):
        self.commit()
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def read_series(path):
    """All columns of a series file as numpy arrays, with the file's attributes."""
    with h5py.File(path, "r") as f:
        return {name: f[name][:] for name in f}, dict(f.attrs)


def read_attributes(path):
    """The attributes of a series file (mode, scene, LAMMPS version), without its columns."""
    with h5py.File(path, "r") as f:
        return dict(f.attrs)
