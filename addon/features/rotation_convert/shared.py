"""Targets animated by the same rotation curves (objects sharing an action and slot, the same bone):
one conversion serves them all, or they are refused."""

import numpy as np

from ...blender import action_api, poses


def same_curves(targets, mode, errors) -> dict:
    """{id(target): the target it shares its rotation F-curves with}, for targets after the first of
    each group animated by the same curves (objects sharing an action and slot, the same bone):
    one conversion serves them all if they read the curves alike (the same mode and delta);
    otherwise an error each, since one set of curves cannot hold two conversions."""
    twins, first = {}, {}
    for t in targets:
        key = action_api.curves_key(t)
        if key is None:
            continue
        f = first.setdefault(key, t)
        if f is t:
            continue
        if t.owner.rotation_mode != f.owner.rotation_mode:
            differs = f"rotation mode {t.owner.rotation_mode}, not {f.owner.rotation_mode}"
        elif not all(np.array_equal(poses.target_delta_quat(t, m), poses.target_delta_quat(f, m))
                     for m in (t.owner.rotation_mode, mode)):
            differs = "another delta rotation"
        else:
            twins[id(t)] = f
            continue
        errors.append(f"{t.label}: it shares its action '{key[0]}' with {f.label} but reads it differently "
                      f"({differs}), so one conversion of the shared curves cannot serve both; give it its own "
                      "action first (Object > Relations > Make Single User > Object Animation)")
    return twins
