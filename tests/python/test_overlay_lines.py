"""Overlay line builders against numpy / SciPy constructions."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit

RGB = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], dtype=np.float32)


def _random_affine(rng, n):
    m = np.zeros((n, 4, 4))
    m[:, :3, :3] = Rotation.random(n, random_state=rng).as_matrix() * rng.uniform(0.2, 3.0, size=(n, 1, 3))
    m[:, :3, 3] = rng.normal(size=(n, 3)) * 10
    m[:, 3, 3] = 1.0
    return m


def test_triads_from_matrices_counts_positions_colors(rng):
    m = _random_affine(rng, 40)
    pos, col = rotkit.triad_lines(m, size=0.5)
    assert pos.shape == (240, 3) and col.shape == (240, 4)
    assert pos.dtype == np.float32 and col.dtype == np.float32
    seg = pos.reshape(40, 3, 2, 3)  # frame, axis, end, xyz
    assert np.allclose(seg[:, :, 0], m[:, None, :3, 3], atol=1e-5)
    axes = np.transpose(m[:, :3, :3], (0, 2, 1))  # frame, axis, xyz: columns of the matrix
    unit = axes / np.linalg.norm(axes, axis=2, keepdims=True)
    assert np.allclose(seg[:, :, 1] - seg[:, :, 0], 0.5 * unit, atol=1e-5)
    assert np.array_equal(col.reshape(40, 3, 2, 4), np.broadcast_to(RGB[None, :, None], (40, 3, 2, 4)))


def test_triads_relative_to_object_scale_and_per_element_size(rng):
    m = _random_affine(rng, 5)
    size = np.arange(1, 6, dtype=float)
    pos, _ = rotkit.triad_lines(m, size=size, normalize=False)
    d = (pos[1::2] - pos[0::2]).reshape(5, 3, 3)
    assert np.allclose(d, size[:, None, None] * np.transpose(m[:, :3, :3], (0, 2, 1)), atol=1e-4)


def test_triads_from_quats_match_scipy(rng):
    q = rng.normal(size=(100, 4))  # not unit: normalized by the builder
    o = rng.normal(size=(100, 3))
    pos, _ = rotkit.triad_lines_from_quats(o, q, size=2.0)
    R = Rotation.from_quat(np.roll(q, -1, axis=1)).as_matrix()  # SciPy is [x, y, z, w]
    d = (pos[1::2] - pos[0::2]).reshape(100, 3, 3)
    assert np.allclose(d, 2.0 * np.transpose(R, (0, 2, 1)), atol=1e-5)
    # -q is the same rotation: the same triad.
    pos2, _ = rotkit.triad_lines_from_quats(o, -q, size=2.0)
    assert np.allclose(pos, pos2, atol=1e-6)


def test_tangent_frames_handedness(rng):
    n = 200
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    t = rng.normal(size=(n, 3))
    t -= np.sum(t * normals, axis=1, keepdims=True) * normals
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    signs = np.where(rng.uniform(size=n) < 0.3, -1.0, 1.0)
    pts = rng.normal(size=(n, 3))
    pos, col = rotkit.tangent_frame_lines(pts, t, signs, normals, size=0.25)
    assert pos.shape == (6 * n, 3)
    d = (pos[1::2] - pos[0::2]).reshape(n, 3, 3)
    assert np.allclose(d[:, 0], 0.25 * t, atol=1e-5)
    assert np.allclose(d[:, 1], 0.25 * signs[:, None] * np.cross(normals, t), atol=1e-5)
    assert np.allclose(d[:, 2], 0.25 * normals, atol=1e-5)
    det = np.linalg.det(d)
    assert np.all(np.sign(det) == signs)
    left = np.asarray(rotkit.DEFAULT_LEFT_HANDED_COLORS, dtype=np.float32)
    frame_colors = col.reshape(n, 3, 2, 4)[:, :, 0]
    assert np.array_equal(frame_colors[signs > 0], np.broadcast_to(RGB, ((signs > 0).sum(), 3, 4)))
    assert np.array_equal(frame_colors[signs < 0], np.broadcast_to(left, ((signs < 0).sum(), 3, 4)))
    assert not np.any(np.all(left == RGB, axis=1)), "left-handed colors must differ on every axis"


@pytest.mark.parametrize("mirrored", [False, True])
def test_tangent_frames_with_a_transform_are_the_moved_frames(rng, mirrored):
    """transform=M: the same lines as moving the frames first with numpy (points by M, tangents by
    its linear part, normals by the inverse transpose), non-uniform scale and shear included; a
    mirroring M keeps each bitangent's direction (L B), so the signs flip with det."""
    n = 200
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    t = rng.normal(size=(n, 3))
    t -= np.einsum("ij,ij->i", t, normals)[:, None] * normals
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    signs = np.where(rng.uniform(size=n) < 0.4, -1.0, 1.0)
    pts = rng.normal(size=(n, 3))
    L = Rotation.random(random_state=rng).as_matrix() @ np.diag([2.0, 0.5, 1.5]) @ np.array(
        [[1, 0.3, 0], [0, 1, 0], [0, 0, 1]])
    if mirrored:
        L = L @ np.diag([-1.0, 1.0, 1.0])
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = L, rng.normal(size=3)
    pos, col = rotkit.tangent_frame_lines(pts, t, signs, normals, size=0.25, transform=M)
    wp = pts @ L.T + M[:3, 3]
    wt = t @ L.T
    wn = normals @ np.linalg.inv(L)
    wt /= np.linalg.norm(wt, axis=1, keepdims=True)
    wn /= np.linalg.norm(wn, axis=1, keepdims=True)
    ws = signs * np.sign(np.linalg.det(L))
    d = (pos[1::2] - pos[0::2]).reshape(n, 3, 3)
    assert np.allclose(pos[0::6], wp, atol=1e-5)
    assert np.allclose(d[:, 0], 0.25 * wt, atol=1e-5) and np.allclose(d[:, 2], 0.25 * wn, atol=1e-5)
    wb = ws[:, None] * np.cross(wn, wt)
    assert np.allclose(d[:, 1], 0.25 * wb / np.linalg.norm(wb, axis=1, keepdims=True), atol=1e-5)
    # The bitangent keeps its direction under the transform: L (sign N x T) points the same way.
    b0 = signs[:, None] * np.cross(normals, t)
    assert np.all(np.einsum("ij,ij->i", d[:, 1], b0 @ L.T) > 0)
    same, _ = rotkit.tangent_frame_lines(wp, wt, ws, wn, size=0.25)  # the frames moved beforehand
    assert np.allclose(pos, same, atol=1e-5)
    with pytest.raises(ValueError, match="'transform' must have shape"):
        rotkit.tangent_frame_lines(pts, t, signs, normals, transform=np.eye(3))
    bad = np.eye(4)
    bad[0, 3] = np.nan
    with pytest.raises(ValueError, match="'transform'"):
        rotkit.tangent_frame_lines(pts, t, signs, normals, transform=bad)


def test_boxes_match_corner_construction(rng):
    n = 10
    c = rng.normal(size=(n, 3))
    q = Rotation.random(n, random_state=rng).as_quat()[:, [3, 0, 1, 2]]
    s = rng.uniform(0.1, 4.0, size=(n, 3))
    pos, col = rotkit.box_lines(c, q, s)
    assert pos.shape == (24 * n, 3) and col.shape == (24 * n, 4)
    R = Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    for i in range(n):
        corners = c[i] + (signs * s[i] / 2) @ R[i].T
        p = pos[24 * i : 24 * (i + 1)]
        dist = np.linalg.norm(p[:, None] - corners[None], axis=2)
        assert np.all(dist.min(axis=1) < 1e-5)
        assert np.array_equal(np.bincount(dist.argmin(axis=1), minlength=8), np.full(8, 3))
        edges = (p[1::2] - p[0::2]).reshape(3, 4, 3)  # axis, edge, xyz
        for a in range(3):
            assert np.allclose(np.abs(edges[a] @ R[i][:, a]), s[i, a], atol=1e-5)
            assert np.all(col[24 * i + 8 * a : 24 * i + 8 * (a + 1)] == RGB[a])


def test_custom_colors_and_empty_input():
    colors = np.array([[0.1, 0.2, 0.3, 0.4]] * 3)
    _, col = rotkit.triad_lines(np.eye(4)[None], colors=colors)
    assert np.allclose(col, 0.1 * np.array([1, 2, 3, 4]), atol=1e-7)
    pos, col = rotkit.triad_lines(np.zeros((0, 4, 4)))
    assert pos.shape == (0, 3) and col.shape == (0, 4)


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="'matrices' must have shape"):
        rotkit.triad_lines(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="'quaternions' has leading shape"):
        rotkit.triad_lines_from_quats(np.zeros((2, 3)), np.ones((3, 4)))
    with pytest.raises(ValueError, match="element 1 has zero length"):
        rotkit.triad_lines_from_quats(np.zeros((2, 3)), [[1, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match="'size' must be a scalar or have shape"):
        rotkit.triad_lines(np.tile(np.eye(4), (2, 1, 1)), size=[1, 2, 3])
    with pytest.raises(ValueError, match="'normals' contains NaN"):
        rotkit.tangent_frame_lines(np.zeros((1, 3)), [[1, 0, 0]], [1], [[np.nan, 0, 1]])
    with pytest.raises(ValueError, match="'colors' must have shape"):
        rotkit.box_lines(np.zeros((1, 3)), [[1, 0, 0, 0]], np.ones((1, 3)), colors=np.ones((4, 4)))


def test_line_tubes_wrap_each_segment(rng):
    pos, _ = rotkit.triad_lines_from_quats(rng.normal(size=(5, 3)), rng.normal(size=(5, 4)), size=0.7)
    verts, quads = rotkit.line_tubes(pos, radius=0.02, sides=8)
    assert verts.shape == (15 * 16, 3) and quads.shape == (15 * 8, 4)
    a, b = pos[0::2].astype(float), pos[1::2].astype(float)
    d = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
    rings = verts.reshape(15, 2, 8, 3).astype(float)
    for end, p in ((0, a), (1, b)):
        off = rings[:, end] - p[:, None]
        assert np.allclose(np.linalg.norm(off, axis=2), 0.02, atol=1e-6)
        assert np.allclose(np.einsum("sk,sjk->sj", d, off), 0.0, atol=1e-6)
    # Every quad stays on its own segment's tube.
    assert np.array_equal(quads.min(axis=1) // 16, np.repeat(np.arange(15), 8))
    with pytest.raises(ValueError, match="segment ends in pairs"):
        rotkit.line_tubes(np.zeros((3, 3)), radius=0.1)
    with pytest.raises(ValueError, match="radius must be positive"):
        rotkit.line_tubes(np.zeros((2, 3)), radius=0.0)


def test_angular_velocity_matches_scipy_rotvec(rng):
    n = 200
    r0 = Rotation.random(n, random_state=rng)
    # Steps up to just below pi, in both quaternion hemispheres.
    step = Rotation.from_rotvec(rng.normal(size=(n, 3)) * rng.uniform(0.0, 1.0, size=(n, 1)))
    r1 = step * r0
    q0 = r0.as_quat()[:, [3, 0, 1, 2]]
    q1 = r1.as_quat()[:, [3, 0, 1, 2]] * np.where(rng.uniform(size=(n, 1)) < 0.5, -1, 1)
    o = rng.normal(size=(n, 3))
    pos, col = rotkit.angular_velocity_lines(o, q0, q1, dt=0.25, scale=0.5)
    assert pos.shape == (6 * n, 3)
    shaft = (pos[1::6] - pos[0::6]).astype(float)
    omega = (r1 * r0.inv()).as_rotvec() / 0.25
    assert np.allclose(shaft, 0.5 * omega, atol=1e-5 * max(1.0, np.abs(omega).max()))
    assert np.allclose(pos[0::6], o, atol=1e-6)
    assert np.allclose(col, [1.0, 0.85, 0.0, 1.0])
    with pytest.raises(ValueError, match="dt must be positive"):
        rotkit.angular_velocity_lines(o, q0, q1, dt=0.0)


@pytest.mark.parametrize("mirrored", [False, True])
def test_tangent_frames_from_float32_are_read_in_place(rng, mirrored):
    """float32 frames (as mikktspace_tangents gives them) are read without a float64 copy: the lines
    are numpy's construction on the widened values, equal to those of the frames converted first;
    a NaN is named by its index, and non-contiguous float32 frames are read too."""
    n = 300
    normals = rng.normal(size=(n, 3)).astype(np.float32)
    t = rng.normal(size=(n, 3)).astype(np.float32)
    signs = np.where(rng.uniform(size=n) < 0.4, -1.0, 1.0).astype(np.float32)
    pts = rng.normal(size=(n, 3)).astype(np.float32)
    L = Rotation.random(random_state=rng).as_matrix() @ np.diag([2.0, 0.5, 1.5])
    if mirrored:
        L = L @ np.diag([1.0, -1.0, 1.0])
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = L, rng.normal(size=3)
    pos, col = rotkit.tangent_frame_lines(pts, t, signs, normals, size=0.25, transform=M)
    p64, t64, s64, n64 = (a.astype(np.float64) for a in (pts, t, signs, normals))
    wt = t64 @ L.T
    wn = n64 @ np.linalg.inv(L)
    wt /= np.linalg.norm(wt, axis=1, keepdims=True)
    wn /= np.linalg.norm(wn, axis=1, keepdims=True)
    wb = (s64 * np.sign(np.linalg.det(L)))[:, None] * np.cross(wn, wt)
    d = (pos[1::2] - pos[0::2]).reshape(n, 3, 3)
    assert np.allclose(pos[0::6], p64 @ L.T + M[:3, 3], atol=1e-5)
    assert np.allclose(d[:, 0], 0.25 * wt, atol=1e-5) and np.allclose(d[:, 2], 0.25 * wn, atol=1e-5)
    assert np.allclose(d[:, 1], 0.25 * wb / np.linalg.norm(wb, axis=1, keepdims=True), atol=1e-5)
    pos64, col64 = rotkit.tangent_frame_lines(p64, t64, s64, n64, size=0.25, transform=M)
    assert np.array_equal(pos, pos64) and np.array_equal(col, col64)
    strided = np.asfortranarray(t)  # not C-contiguous: read through the float64 conversion
    pos_s, _ = rotkit.tangent_frame_lines(pts, strided, signs, normals, size=0.25, transform=M)
    assert np.array_equal(pos_s, pos64)
    bad = normals.copy()
    bad[7, 2] = np.nan
    with pytest.raises(ValueError, match=r"'normals' contains NaN at index \(7, 2\)"):
        rotkit.tangent_frame_lines(pts, t, signs, bad)
    bad_s = signs.copy()
    bad_s[3] = np.inf
    with pytest.raises(ValueError, match=r"'bitangent_signs' contains inf at index \(3,\)"):
        rotkit.tangent_frame_lines(pts, t, bad_s, normals)
