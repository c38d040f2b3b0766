"""An Euler filter's channel plans written back as keys (core.euler_filter.plan_channel's output)."""

import numpy as np

from . import keys as key_io

_AUTOMATIC = ("AUTO", "AUTO_CLAMPED", "VECTOR")  # handle types Blender recomputes from the neighbours


def write_channel(fc, plan, linear_update: bool = True) -> bool:
    """Write a ChannelPlan into fc (its old keys first, in order, with the new ones among them): values and
    handles as planned; the handles of plan.frozen keys are made FREE where Blender would recompute them
    (AUTO, AUTO_CLAMPED, VECTOR), so they stay where the plan put them. Returns whether fc was updated
    (FCurve.update: handles recalculated, its action tagged for evaluation). linear_update=False: keys moved
    in place on a curve whose keys are all LINEAR are left without that update (as keys.write_keys does:
    handles do not matter there); the caller then updates one curve of the action, for its tag."""
    new = plan.keys
    kept = ~plan.new
    n_old = len(fc.keyframe_points)
    if int(kept.sum()) != n_old:
        raise ValueError(f"{fc.data_path}[{fc.array_index}]: its keys changed since they were read")
    if n_old and not plan.new.any():
        # The same keys: points moved in place, automatic handles made FREE where frozen, in one pass.
        key_io.set_key_points(fc, new["co"], new["handle_left"], new["handle_right"], free=plan.frozen)
        if linear_update or not np.all(new["interpolation"] == key_io.INTERPOLATION_LINEAR):
            fc.update()
            return True
        return False
    free = key_io.handle_type_value("FREE")
    automatic = [key_io.handle_type_value(t) for t in _AUTOMATIC]
    n = len(new["co"])
    old = key_io.read_keys(fc) if n_old else None
    out = {"co": new["co"], "handle_left": new["handle_left"], "handle_right": new["handle_right"],
           "interpolation": np.asarray(new["interpolation"], dtype=np.int32)}
    for side in ("handle_left_type", "handle_right_type"):
        types = np.full(n, free, dtype=np.int32)
        if old is not None:
            types[kept] = old[side]
        types[plan.frozen & np.isin(types, automatic)] = free
        out[side] = types
    easing = np.zeros(n, dtype=np.int32)
    if old is not None:
        easing[kept] = old["easing"]
    out["easing"] = easing
    key_io.write_keys(fc, out)
    return True
