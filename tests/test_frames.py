"""Velocity frames in ID order: the transposition every rank does before it writes its share."""

import numpy as np
import pytest

import granacoustics.storage.frames as frames_module
from granacoustics.storage.frames import frames_in_id_order, id_range


def test_id_ranges_cover_every_atom_once_in_rank_order():
    for n, size in ((10, 3), (7, 7), (5, 1), (1024, 4)):
        shares = [id_range(n, rank, size) for rank in range(size)]
        assert shares[0][0] == 0 and sum(count for _, count in shares) == n
        assert all(first + count == shares[k + 1][0] for k, (first, count) in enumerate(shares[:-1]))
        assert max(c for _, c in shares) - min(c for _, c in shares) <= 1


def test_frames_in_id_order_transposes_rows_into_frames_by_id():
    frames, ids = 3, np.array([4, 1, 3, 2])
    # row k: atom ids[k]'s (vx, vy) of frames 0, 1, 2, with vx = 10 id + frame, vy = -vx
    rows = np.array([[v for f in range(frames) for v in (10 * i + f, -(10 * i + f))] for i in ids], dtype=float)
    ordered = frames_in_id_order(rows, ids, frames)
    assert ordered.shape == (frames, 4, 2)
    expected = np.array([[[10 * i + f, -(10 * i + f)] for i in range(1, 5)] for f in range(frames)])
    assert np.array_equal(ordered, expected)


def test_frames_in_id_order_does_the_same_in_several_passes(monkeypatch):
    rng = np.random.default_rng(3)
    ids, frames = rng.permutation(1000) + 1, 5
    rows = rng.random((1000, 2 * frames))
    one_pass = frames_in_id_order(rows, ids, frames)
    monkeypatch.setattr(frames_module, "PASS_ATOMS", 7)
    assert np.array_equal(frames_in_id_order(rows, ids, frames), one_pass)
    assert np.array_equal(one_pass[2, ids - 1], rows[:, 4:6])


@pytest.mark.parametrize("ids", [[1, 2, 2], [1, 2, 4], [0, 1, 2]])
def test_frames_in_id_order_refuses_ids_that_are_not_one_to_n(ids):
    with pytest.raises(ValueError, match="atom IDs must be 1 .. 3"):
        frames_in_id_order(np.zeros((3, 2)), np.array(ids), 1)


def test_frames_in_id_order_fills_the_array_it_is_given():
    rng = np.random.default_rng(5)
    ids, frames = rng.permutation(300) + 1, 4
    rows = rng.random((300, 2 * frames))
    block = np.full((6, 300, 2), np.nan)  # a replay's block buffer, filled by its first frames
    filled = frames_in_id_order(rows, ids, frames, out=block[:frames])
    assert np.shares_memory(filled, block) and np.array_equal(filled, frames_in_id_order(rows, ids, frames))
    assert np.isnan(block[frames:]).all()
    for wrong in (np.empty((frames, 300, 2), dtype=np.float32), np.empty((frames, 301, 2)), block[:, :, :1]):
        with pytest.raises(ValueError, match="out: must be a C-contiguous float64 array of shape"):
            frames_in_id_order(rows, ids, frames, out=wrong)
