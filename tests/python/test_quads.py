"""rotkit.split_quads and corners_form_quads against numpy: Blender's quad split rule in float32
(is_quad_flip_v3_first_third_fast written out here) on random and nearly planar quads."""

import numpy as np
import pytest

import rotkit


def reference(q, pos):
    pos = pos.astype(np.float32)
    v0, v1, v2, v3 = (pos[q[:, k]] for k in range(4))
    d12, d13, d14 = v1 - v0, v2 - v0, v3 - v0
    a = np.stack([d12[:, 1] * d13[:, 2] - d12[:, 2] * d13[:, 1], d12[:, 2] * d13[:, 0] - d12[:, 0] * d13[:, 2],
                  d12[:, 0] * d13[:, 1] - d12[:, 1] * d13[:, 0]], 1)
    b = np.stack([d14[:, 1] * d13[:, 2] - d14[:, 2] * d13[:, 1], d14[:, 2] * d13[:, 0] - d14[:, 0] * d13[:, 2],
                  d14[:, 0] * d13[:, 1] - d14[:, 1] * d13[:, 0]], 1)
    flip = (a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]) + a[:, 2] * b[:, 2] > 0
    t = np.where(flip[:, None], q[:, [0, 1, 3, 1, 2, 3]], q[:, [0, 1, 2, 0, 2, 3]])
    return t.reshape(-1, 3).astype(np.int32), flip


@pytest.mark.parametrize("planar", [False, True])
def test_split_quads_is_blenders_rule(planar):
    rng = np.random.default_rng(5)
    pos = rng.normal(size=(4000, 3)).astype(np.float32)
    if planar:  # a grid jittered within its plane and a hair out of it: both splits, near the boundary
        u, v = np.meshgrid(np.arange(40), np.arange(100), indexing="ij")
        pos = np.stack([u.ravel(), v.ravel(), np.zeros(4000)], 1) + rng.normal(scale=[0.3, 0.3, 1e-6], size=(4000, 3))
        pos = pos.astype(np.float32)
        i, j = np.meshgrid(np.arange(39), np.arange(99), indexing="ij")
        a = (i * 100 + j).ravel()
        q = np.stack([a, a + 100, a + 101, a + 1], 1).astype(np.int32)
    else:
        q = rng.integers(0, 4000, size=(5000, 4)).astype(np.int32)
    want, flip = reference(q, pos)
    assert 0 < flip.sum() < len(flip)
    got = rotkit.split_quads(q, pos)
    assert got.dtype == np.int32 and got.shape == (2 * len(q), 3)
    assert np.array_equal(got, want)
    assert np.array_equal(rotkit.split_quads(q.ravel(), pos.astype(np.float64)), want)  # flat, cast


def test_split_quads_refuses_bad_input():
    pos = np.zeros((3, 3), np.float32)
    with pytest.raises(ValueError, match="corner 3 has vertex index 3, out of range for 3 vertices"):
        rotkit.split_quads([0, 1, 2, 3], pos)
    with pytest.raises(ValueError, match="must have shape \\(4Q,\\) or \\(Q, 4\\)"):
        rotkit.split_quads([0, 1, 2], pos)
    with pytest.raises(ValueError, match="'positions' must have shape \\(V, 3\\)"):
        rotkit.split_quads([0, 1, 2, 0], np.zeros((3, 2), np.float32))


def test_corners_form_quads():
    cv = np.array([0, 1, 4, 3, 1, 2, 5, 4], np.int32)  # two quads sharing edge 1-4
    ev = np.array([[0, 1], [1, 4], [4, 3], [3, 0], [1, 2], [2, 5], [5, 4]], np.int32)
    ce = np.array([0, 1, 2, 3, 4, 5, 6, 1], np.int32)
    assert rotkit.corners_form_quads(cv, ce, ev) is True
    ce_bad = ce.copy()
    ce_bad[7] = 3  # corner 7 (4 -> 1) given edge 3-0
    assert rotkit.corners_form_quads(cv, ce_bad, ev) is False
    assert rotkit.corners_form_quads(cv, np.r_[ce[:7], 99], ev) is False  # edge out of range
    with pytest.raises(ValueError, match="one edge per corner"):
        rotkit.corners_form_quads(cv, ce[:7], ev)


def test_face_sizes_follow_the_edges_and_name_a_break():
    # (0 1 2), (0 2 3 4): the second face starts at the first face's first vertex.
    cv = np.array([0, 1, 2, 0, 2, 3, 4], np.int32)
    ev = np.array([[0, 1], [1, 2], [2, 0], [2, 3], [3, 4], [4, 0]], np.int32)
    ce = np.array([0, 1, 2, 2, 3, 4, 5], np.int32)
    assert rotkit.face_sizes(cv, ce, ev).tolist() == [3, 4]
    with pytest.raises(ValueError, match="corner 5: its edge 4 leads neither"):
        rotkit.face_sizes(cv[:6], ce[:6], ev)  # the quad cut short
    with pytest.raises(ValueError, match="corner 1: its edge 3 does not touch its vertex"):
        rotkit.face_sizes(cv, np.array([0, 3, 2, 2, 3, 4, 5], np.int32), ev)
    with pytest.raises(ValueError, match="one length"):
        rotkit.face_sizes(cv, ce[:5], ev)
