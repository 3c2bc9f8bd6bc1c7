"""Each MPI rank's share of a recording's grains by ID (fix record/velocities keeps
each rank the frames of the same share: tests/test_lammps_commands.py)."""

from granacoustics.storage.frames import id_range


def test_id_ranges_cover_every_atom_once_in_rank_order():
    for n, size in ((10, 3), (7, 7), (5, 1), (1024, 4), (3, 5)):
        shares = [id_range(n, rank, size) for rank in range(size)]
        assert shares[0][0] == 0 and sum(count for _, count in shares) == n
        assert all(first + count == shares[k + 1][0] for k, (first, count) in enumerate(shares[:-1]))
        assert max(c for _, c in shares) - min(c for _, c in shares) <= 1
