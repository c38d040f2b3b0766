"""Object world matrices composed in bulk from channel values, as Blender composes them.

Blender's object transform (BKE_object_to_mat4, solve_parenting): the local matrix is
T(location + delta_location) @ R(delta rotation) @ R(rotation) @ S(scale * delta_scale), and the
world matrix is parent world @ matrix_parent_inverse @ local. Everything here works on (M, 4, 4)
row-major float64 stacks (numpy / mathutils layout), one matrix per frame. decompose is
Blender's Matrix.decompose (mat4_to_loc_rot_size + mat3_normalized_to_quat) on a stack.
"""

import numpy as np

import rotkit


def normalized_quats(q) -> np.ndarray:
    """(M, 4) quaternions normalized as Blender's normalize_qt does before use: a zero one becomes
    (0, 1, 0, 0), a half turn about X."""
    q = np.asarray(q, dtype=np.float64)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(n > 0, q / np.where(n > 0, n, 1.0), [0.0, 1.0, 0.0, 0.0])


def local_matrices(loc, q, scale) -> np.ndarray:
    """(M, 4, 4) T(loc) @ R(q) @ S(scale) from loc (3, M), unit quats (M, 4), scale (3, M)
    (the deltas already composed in: screw.with_deltas)."""
    loc = np.asarray(loc, dtype=np.float64)
    m = np.zeros((loc.shape[1], 4, 4))
    m[:, :3, :3] = rotkit.matrix_from_quat(q) * np.asarray(scale, dtype=np.float64).T[:, None, :]
    m[:, :3, 3] = loc.T
    m[:, 3, 3] = 1.0
    return m


def compose(mats, loc, q, scale) -> np.ndarray:
    """mats (M, 4, 4) (or one (4, 4)) @ LocRotScale(loc[:, i], q[i], scale[:, i]) per frame."""
    return np.asarray(mats, dtype=np.float64) @ local_matrices(loc, q, scale)


def _quat_from_normalized(r) -> np.ndarray:
    """Blender's mat3_normalized_to_quat_fast on (M, 3, 3) row-major non-negative matrices with unit
    columns (sheared ones included, as decompose leaves them): the same branches, w >= 0, normalized
    only when it is off by Blender's threshold."""
    a = r.transpose(0, 2, 1)  # a[:, i, j] is Blender's mat[i][j] (column i, row j)
    m00, m11, m22 = a[:, 0, 0], a[:, 1, 1], a[:, 2, 2]
    q = np.zeros((len(r), 4))
    neg22 = m22 < 0.0
    b1 = neg22 & (m00 > m11)
    b2 = neg22 & ~(m00 > m11)
    b3 = ~neg22 & (m00 < -m11)
    b4 = ~neg22 & ~(m00 < -m11)
    with np.errstate(divide="ignore", invalid="ignore"):
        for sel, trace, flip, big, rest in (
            (b1, 1.0 + m00 - m11 - m22, a[:, 1, 2] < a[:, 2, 1], 1,
             ((0, a[:, 1, 2] - a[:, 2, 1]), (2, a[:, 0, 1] + a[:, 1, 0]), (3, a[:, 2, 0] + a[:, 0, 2]))),
            (b2, 1.0 - m00 + m11 - m22, a[:, 2, 0] < a[:, 0, 2], 2,
             ((0, a[:, 2, 0] - a[:, 0, 2]), (1, a[:, 0, 1] + a[:, 1, 0]), (3, a[:, 1, 2] + a[:, 2, 1]))),
            (b3, 1.0 - m00 - m11 + m22, a[:, 0, 1] < a[:, 1, 0], 3,
             ((0, a[:, 0, 1] - a[:, 1, 0]), (1, a[:, 2, 0] + a[:, 0, 2]), (2, a[:, 1, 2] + a[:, 2, 1]))),
            (b4, 1.0 + m00 + m11 + m22, np.zeros(len(r), bool), 0,
             ((1, a[:, 1, 2] - a[:, 2, 1]), (2, a[:, 2, 0] - a[:, 0, 2]), (3, a[:, 0, 1] - a[:, 1, 0]))),
        ):
            if not sel.any():
                continue
            s = 2.0 * np.sqrt(trace[sel])
            s = np.where(flip[sel], -s, s)
            q[sel, big] = 0.25 * s
            for i, v in rest:
                q[sel, i] = v[sel] / s
            if big:  # the degenerate exact half turn: no normalization needed
                deg = (trace[sel] == 1.0) & np.all(q[sel][:, [i for i, _ in rest]] == 0.0, axis=1)
                idx = np.flatnonzero(sel)[deg]
                q[idx, big] = 1.0
    n2 = np.sum(q * q, axis=1)
    off = np.abs(n2 - 1.0) >= 0.0002 * 3
    q[off] = normalized_quats(q[off]) if off.any() else q[off]
    return q


def decompose(m):
    """(loc (3, M), quats (M, 4), scale (3, M)) of (M, 4, 4) matrices, as Blender's Matrix.decompose:
    the scale is each column's length (all negated, and the rotation with them, when the matrix
    mirrors), the rotation that of the normalized columns."""
    m = np.asarray(m, dtype=np.float64)
    lin = m[:, :3, :3]
    size = np.linalg.norm(lin, axis=1)  # (M, 3): the columns' lengths
    with np.errstate(divide="ignore", invalid="ignore"):
        rot = np.where(size[:, None, :] > 0, lin / np.where(size > 0, size, 1.0)[:, None, :], 0.0)
    neg = _det3(rot) < 0.0
    rot[neg] = -rot[neg]
    size[neg] = -size[neg]
    return m[:, :3, 3].T.copy(), _quat_from_normalized(rot), size.T.copy()


def _det3(lin) -> np.ndarray:
    """Determinants of (M, 3, 3) matrices (as triple products: no LAPACK call per matrix)."""
    return np.einsum("ni,ni->n", lin[:, :, 0], np.cross(lin[:, :, 1], lin[:, :, 2]))


def affine_inverse(m) -> np.ndarray:
    """Inverses of (M, 4, 4) affine matrices (last row 0, 0, 0, 1); raises ValueError if one is singular."""
    m = np.asarray(m, dtype=np.float64)
    c0, c1, c2 = m[:, :3, 0], m[:, :3, 1], m[:, :3, 2]
    det = np.einsum("ni,ni->n", c0, np.cross(c1, c2))
    if not np.all(np.isfinite(det)) or np.any(det == 0.0):
        raise ValueError("a singular matrix has no inverse")
    out = np.zeros_like(m)
    inv = np.stack([np.cross(c1, c2), np.cross(c2, c0), np.cross(c0, c1)], axis=1) / det[:, None, None]
    out[:, :3, :3] = inv
    out[:, :3, 3] = -np.einsum("nij,nj->ni", inv, m[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out

