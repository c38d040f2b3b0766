"""The overlay's layers and its frame budget (Max Frames), on plain counts."""

import numpy as np

# Every layer the overlay can draw, in drawing and panel order (Scene.rotkit_overlay has a toggle each).
LAYERS = (
    "object_triads",
    "bone_triads",
    "tangent_frames",
    "qtangent_frames",
    "limit_frames",
    "principal_boxes",
    "angular_velocity",
    "screw_axes",
)


def thin(n, budget):
    """Indices of at most `budget` of n items, evenly spread (all of them if n <= budget)."""
    if n <= budget:
        return slice(None)
    return np.linspace(0, n - 1, max(budget, 0)).round().astype(np.int64)


def capped_message(frames, total, what):
    """The notice of a layer that draws `frames` of `total` ('' when all are drawn)."""
    return f"{what}: showing {frames} of {total} (Max Frames)" if frames < total else ""


def limit_density(tiles: int, density: int, budget: int):
    """(density, message) of limit-surface frames within the budget: `tiles` (u, v) tiles get density^2
    frames each; density 0 when not even one frame per tile fits."""
    if tiles * density**2 <= budget:
        return density, ""
    lowered = int(np.sqrt(max(budget, 0) / tiles))
    return lowered, f"limit frames: density lowered to {lowered} (Max Frames)" if lowered >= 1 else ""
