"""The best Euler rotation order for a motion: the gimbal-lock risk of each of the six orders.

An Euler order locks (two of its axes line up and one degree of freedom is lost) where its middle
angle reaches +-90 degrees. For a motion given as rotations, every order's middle angle follows
from the rotation alone (it is the same, up to sign and mirror pi - b, in both of the order's Euler
sets): sin(middle) = -+R[k, i] for the order's first axis i and last axis k. Each order's score
is the smallest margin of its middle angle from +-90 degrees over the motion; the best order has
the largest (ties: the larger mean margin, then the current order, then the listed order), as
Maya's Reorder shows the risk per order.
"""

from dataclasses import dataclass

import numpy as np

import rotkit

from .rotation_modes import EULER_ORDERS

__all__ = ["EULER_ORDERS", "OrderScore", "best_order", "middle_margins", "order_scores", "scores_record"]


@dataclass
class OrderScore:
    order: str
    min_margin: float  # radians: the smallest distance of the middle angle from +-90 degrees
    mean_margin: float  # radians: its mean over the frames
    worst_index: int  # the frame (index) of min_margin


def middle_margins(quats, order: str) -> np.ndarray:
    """(F,) radians: pi/2 - |middle angle| of `order` for F rotations [w, x, y, z] (normalized here)."""
    q = np.asarray(quats, dtype=np.float64)
    m = rotkit.matrix_from_quat(q)  # (F, 3, 3) row-major, v' = R v
    i, j, k = ("XYZ".index(a) for a in order)
    s = np.clip(np.abs(m[..., k, i]), 0.0, 1.0)
    # atan2 of the sine and the cosine (not asin: no precision loss near 90 degrees).
    c = np.hypot(m[..., i, i], m[..., j, i])
    return np.pi / 2 - np.arctan2(s, c)


def order_scores(quats) -> list[OrderScore]:
    """The six orders' scores for F >= 1 rotations, in EULER_ORDERS order."""
    out = []
    for order in EULER_ORDERS:
        margins = middle_margins(quats, order)
        w = int(np.argmin(margins))
        out.append(OrderScore(order, float(margins[w]), float(np.mean(margins)), w))
    return out


def best_order(scores, current: str | None = None) -> str:
    """The order with the largest smallest margin (then mean margin, then `current`, then list order);
    margins within 1e-9 rad count as equal."""
    top = max(s.min_margin for s in scores)
    tied = [s for s in scores if s.min_margin >= top - 1e-9]
    top_mean = max(s.mean_margin for s in tied)
    tied = [s for s in tied if s.mean_margin >= top_mean - 1e-9]
    names = [s.order for s in tied]
    return current if current in names else names[0]


def scores_record(scores, current: str | None = None) -> dict:
    """JSON-able: {'best': order, 'per_order': {order: {'min_margin_deg', 'mean_margin_deg'}}}."""
    return {"best": best_order(scores, current),
            "per_order": {s.order: {"min_margin_deg": float(np.degrees(s.min_margin)),
                                    "mean_margin_deg": float(np.degrees(s.mean_margin))} for s in scores}}
