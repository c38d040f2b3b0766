"""Read-only findings about the open .blend file (the batch tool's `report`)."""

from collections import Counter

import bpy
import numpy as np

from ...blender import action_api, meshes, rotation_samples, sampling, scenes
from ...core import findings, rotation_order
from ...core.rotation_modes import EULER_ORDERS, channel_path, rotation_path
from ...core.targets import Target


def gimbal_frames(id_data, owner, owner_path, frames, threshold_deg):
    """Frames where the middle Euler angle is within threshold of +-90 degrees."""
    eul = sampling.sample_property(id_data, owner, owner_path, "rotation_euler", 3, frames)
    return findings.gimbal_ranges(eul, owner.rotation_mode, frames, threshold_deg)


def antipodal_keys(id_data, owner, owner_path):
    """Neighbouring quaternion keys with a negative dot product (the long way round)."""
    keys = sampling.key_frames(id_data, {channel_path(owner_path, "rotation_quaternion")})
    if len(keys) < 2:
        return []
    q = sampling.sample_property(id_data, owner, owner_path, "rotation_quaternion", 4, keys).T
    return findings.antipodal_pairs(keys, q)


def report(threshold_deg: float = 5.0) -> dict:
    """Findings for bpy.data as loaded now.

    Rotation modes, animated channels, gimbal lock, antipodal keys, open rigid bodies.
    """
    scene = bpy.context.scene
    modes = Counter()
    objects = {}
    open_rigid = []
    for ob in bpy.data.objects:
        start, end = scenes.frame_range(ob)  # the scenes it is in: each has its own range
        frames = np.arange(start, end + 1, dtype=np.float64)
        entry = {"type": ob.type, "rotation_mode": ob.rotation_mode, "frame_range": [start, end],
                 "scenes": sorted(s.name for s in ob.users_scene)}
        curves = action_api.fcurves(ob)
        if curves is not None:
            entry["animated_channels"] = sorted({f"{fc.data_path}[{fc.array_index}]" for fc in curves})
        targets = {}
        for owner, owner_path in sampling.rotation_targets(ob):
            modes[owner.rotation_mode] += 1
            if curves is None:
                continue
            path, _ = rotation_path(owner.rotation_mode)
            if action_api.find_fcurve(ob, channel_path(owner_path, path), 0) is None:
                continue
            finding = {"rotation_mode": owner.rotation_mode}
            try:
                if owner.rotation_mode in EULER_ORDERS:
                    finding["gimbal_lock_frames"] = gimbal_frames(ob, owner, owner_path, frames, threshold_deg)
                elif owner.rotation_mode == "QUATERNION":
                    finding["antipodal_key_pairs"] = antipodal_keys(ob, owner, owner_path)
                # The gimbal-lock risk of each Euler order over the same frames, and the best order.
                _, quats = rotation_samples.target_rotations(Target(ob, owner, owner_path), frames)
                current = owner.rotation_mode if owner.rotation_mode in EULER_ORDERS else None
                finding["rotation_order"] = rotation_order.scores_record(rotation_order.order_scores(quats), current)
            except ValueError as err:  # e.g. a NaN key: a finding, not a failure of the file
                finding["error"] = f"{ob.name}{'/' + owner.name if owner_path else ''}: {err}"
            targets[owner_path or "object"] = finding
        if targets:
            entry["rotation_animation"] = targets
        if ob.type == "MESH" and ob.rigid_body is not None and not meshes.mesh_is_closed(ob.data):
            open_rigid.append(ob.name_full)
        objects[ob.name_full] = entry
    return {
        "frame_range": [scene.frame_start, scene.frame_end],  # the active scene's; each object has its own
        "rotation_modes": dict(sorted(modes.items())),
        "objects": objects,
        "open_meshes_with_rigid_body": sorted(open_rigid),
        "gimbal_threshold_deg": threshold_deg,
    }
