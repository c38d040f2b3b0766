"""Mesh index arrays: faces split into triangles."""

import numpy as np


def quads_to_triangles(quads) -> np.ndarray:
    """(Q, 4) quads -> (2Q, 3) triangles, corners 0-1-2 and 0-2-3 (winding kept)."""
    quads = np.asarray(quads)
    return np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
