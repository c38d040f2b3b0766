"""Read-only findings of the batch tool's `report`, on sampled arrays: gimbal-lock frames,
antipodal quaternion keys, closed meshes."""

import numpy as np


def frame_ranges(frames) -> list:
    """[[start, end], ...] runs of consecutive integer frames."""
    out = []
    for f in frames:
        f = int(round(f))
        if out and f == out[-1][1] + 1:
            out[-1][1] = f
        else:
            out.append([f, f])
    return out


def gimbal_ranges(euler, order: str, frames, threshold_deg) -> list:
    """Frame ranges where the middle angle of Euler angles (3, M) in `order` is within threshold of +-90 degrees."""
    middle = "XYZ".index(order[1])
    near = np.abs(np.cos(euler[middle])) < np.sin(np.radians(threshold_deg))
    return frame_ranges(np.asarray(frames)[near])


def antipodal_pairs(keys, q) -> list:
    """[[frame, next frame], ...] of neighbouring quaternion keys (q (K, 4)) with a negative dot product
    (the keyed curves go the long way round)."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    dots = np.sum(q[:-1] * q[1:], axis=1)
    return [[float(keys[i]), float(keys[i + 1])] for i in np.nonzero(dots < 0)[0]]


def closed(edge_of_corner, num_edges: int, num_faces: int) -> bool:
    """Every edge is used by exactly two faces (edge_of_corner: each face corner's edge index)."""
    if num_faces == 0:
        return False
    uses = np.bincount(edge_of_corner, minlength=num_edges)
    return bool(np.all(uses == 2))
