"""rotkit.euler_filter: each frame the same rotation (SciPy as the oracle), 360-degree jumps and Euler
flips gone (continuity checked against a brute-force search of every equivalent angle set), flips counted."""

import itertools

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def scipy_matrices(angles, order):
    """Rotation matrices of Blender Euler angles [x, y, z] by SciPy (extrinsic axes in the order's sequence)."""
    per_axis = np.asarray(angles)[..., ["XYZ".index(c) for c in order]]
    return Rotation.from_euler(order.lower(), per_axis.reshape(-1, 3)).as_matrix()


def smooth_motion(n, seed, turns=1.0):
    t = np.linspace(0.0, 1.0, n)
    rng = np.random.default_rng(seed)
    ph = rng.uniform(0, 6, 3)
    return np.column_stack([2 * np.pi * turns * t + 0.6 * np.sin(3 * t + ph[0]),
                            1.5 * np.sin(4 * t + ph[1]),  # passes within ~4 degrees of +-90
                            -2 * np.pi * turns * t + 0.5 * np.cos(5 * t + ph[2])])


def corrupt(angles, order, rng, every=37):
    """Per frame, at random: the other Euler set (built from matrices by brute force, not by formula) or
    whole turns, held for runs of frames; returns (corrupted, number of changes of the corruption)."""
    out = angles.copy()
    n = len(angles)
    kinds = np.repeat(rng.integers(0, 4, size=n // every + 1), every)[:n]
    kinds[:every] = 0
    j = "XYZ".index(order[1])
    for f in range(n):
        if kinds[f] in (1, 3):
            out[f] = out[f] + np.pi * np.array([1.0, 1.0, 1.0])
            out[f, j] = np.pi - angles[f, j]
        if kinds[f] >= 2:
            out[f] += 2 * np.pi * np.array([1, -2, 1]) * (kinds[f] - 1)
    return out, int(np.count_nonzero(kinds[1:] != kinds[:-1]))


def flips_left(angles, order, tol=1e-6):
    """Frames where some angle set of the same rotation (other set and turns -3..3 per angle, each checked by
    SciPy to be the same rotation) is nearer the previous frame than the frame's own, by more than tol."""
    j = "XYZ".index(order[1])
    turns = np.array(list(itertools.product(range(-3, 4), repeat=3))) * 2 * np.pi
    bad = 0
    for f in range(1, len(angles)):
        e = angles[f]
        alt = e + np.pi
        alt[j] = np.pi - e[j]
        cands = np.vstack([e + turns, alt + turns])
        same = np.abs(scipy_matrices(cands, order) - scipy_matrices(e, order)).max(axis=(1, 2)) < 1e-9
        d = np.linalg.norm(cands[same] - angles[f - 1], axis=1)
        if d.min() < np.linalg.norm(e - angles[f - 1]) - tol:
            bad += 1
    return bad


@pytest.mark.parametrize("order", ORDERS)
def test_filter_keeps_every_rotation_and_removes_every_flip(order, rng):
    clean = smooth_motion(600, seed=ORDERS.index(order))
    bad, changes = corrupt(clean, order, rng)
    assert flips_left(bad[:200], order) > 0
    out, flips, alternate = rotkit.euler_filter(bad, order)
    assert out.shape == bad.shape and out.dtype == np.float64
    assert flips.shape == () and int(flips) == changes
    assert alternate.shape == (600,) and alternate.dtype == np.uint8
    # The same rotation, frame by frame (SciPy).
    assert np.abs(scipy_matrices(out, order) - scipy_matrices(bad, order)).max() < 1e-12
    # Continuous: the clean motion back, and no frame with a nearer equivalent set.
    assert np.abs(out - clean).max() < 1e-9
    assert flips_left(out[:200], order) == 0


@pytest.mark.parametrize("order", ORDERS)
def test_multi_turn_spin_wrapped_to_half_turns_comes_back_whole(order):
    clean = smooth_motion(2000, seed=7, turns=4.0)  # 1440 degrees and more per channel
    wrapped = np.remainder(clean + np.pi, 2 * np.pi) - np.pi
    out, flips, _ = rotkit.euler_filter(wrapped, order, start=clean[0])
    assert np.abs(out - clean).max() < 1e-9
    assert flips >= 6  # a wrap every half turn of x and z


def test_batches_broadcast_start_and_match_one_by_one(rng):
    seqs = rng.uniform(-4, 4, size=(2, 3, 50, 3))
    start = rng.uniform(-4, 4, size=(3, 3))
    out, flips, alt = rotkit.euler_filter(seqs, "ZXY", start=start)
    assert out.shape == (2, 3, 50, 3) and flips.shape == (2, 3) and alt.shape == (2, 3, 50)
    for a in range(2):
        for b in range(3):
            one, f1, alt1 = rotkit.euler_filter(seqs[a, b], "ZXY", start=start[b])
            assert np.array_equal(one, out[a, b]) and f1 == flips[a, b] and np.array_equal(alt1, alt[a, b])
    assert np.abs(scipy_matrices(out, "ZXY") - scipy_matrices(seqs, "ZXY")).max() < 1e-12


def test_first_frame_kept_without_start():
    x = np.array([[3.0, 0.2, -0.1], [-3.2, 0.2, -0.1]])
    out, flips, _ = rotkit.euler_filter(x, "XYZ")
    assert np.array_equal(out[0], x[0]) and flips == 1
    assert out[1, 0] == pytest.approx(-3.2 + 2 * np.pi)


def test_bad_input_names_the_problem():
    with pytest.raises(ValueError, match="angles"):
        rotkit.euler_filter(np.zeros((4, 2)), "XYZ")
    for bad in ("XYY", "Xyz", "XYZW"):  # lower case is an order too (like the CLI's): see below
        with pytest.raises(ValueError, match="order"):
            rotkit.euler_filter(np.zeros((4, 3)), bad)
    with pytest.raises(ValueError, match="angles"):
        rotkit.euler_filter(np.array([[0.0, np.nan, 0.0]]), "XYZ")
    with pytest.raises(ValueError, match="start"):
        rotkit.euler_filter(np.zeros((2, 4, 3)), "XYZ", start=np.zeros((3, 3)))


def test_lower_case_orders_are_the_same_orders():
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.normal(0.0, 1.5, size=(50, 3)), axis=0)
    for order in ("XYZ", "ZXY", "YZX"):
        a, b = rotkit.euler_filter(x, order), rotkit.euler_filter(x, order.lower())
        assert all(np.array_equal(u, v) for u, v in zip(a, b, strict=True)), order
