"""Convert Rotation Mode to each target's best Euler order (the 'Best Euler Order' target): the
order resolved per target (core/rotation_order.py), then one planned conversion per order, all
planned before any is written."""

from collections import Counter

import bpy

from ...blender import rotation_samples
from ...core import rotation_order
from ...core.rotation_modes import EULER_ORDERS
from . import convert

BEST = "BEST_ORDER"


def resolve(targets) -> dict:
    """{id(target): its best Euler order}: over its animation, or its current rotation when unanimated."""
    best = rotation_samples.best_orders(targets)
    out = {}
    for t in targets:
        if id(t) in best:
            out[id(t)] = best[id(t)][0]
            continue
        static = rotation_samples.target_rotations(t, frames=[bpy.context.scene.frame_current])
        current = t.owner.rotation_mode if t.owner.rotation_mode in EULER_ORDERS else None
        out[id(t)] = rotation_order.best_order(rotation_order.order_scores(static[1]), current)
    return out


def groups(targets, orders) -> dict:
    """{order: [targets]} in the targets' order."""
    out = {}
    for t in targets:
        out.setdefault(orders[id(t)], []).append(t)
    return out


def notes(targets, orders) -> list[str]:
    return [n for order, group in groups(targets, orders).items()
            for n in convert.lock_notes(group, order) + convert.order_notes(group, order)]


def summary(targets, orders) -> str:
    """'best orders (XYZ 3, ZXY 1)'."""
    counts = Counter(orders[id(t)] for t in targets)
    return "best orders (" + ", ".join(f"{o} {n}" for o, n in sorted(counts.items())) + ")"


def convert_targets(targets, orders, density="source", step=1, worst_frames=None, handles="fitted",
                    tolerance=convert.DEFAULT_TOLERANCE, details=None):
    """As convert.convert_targets, each target to orders[id(target)]: ({label: fidelity}, errors),
    nothing written on any error."""
    planned, errors = [], []
    for order, group in groups(targets, orders).items():
        c, errs = convert.plan_targets(group, order, density, step, handles, tolerance)
        errors += errs
        planned.append((order, c))
    if errors:
        return {}, errors
    fidelity = {}
    for order, c in planned:
        fidelity.update(convert.apply_conversion(c, order, worst_frames, details))
    return fidelity, []
