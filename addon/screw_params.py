"""Screw parameters of the motion between the keys around the current frame."""

from dataclasses import dataclass

import numpy as np

import rotkit

from .screw_bake import BakeOptions, Target, _range_keys, key_poses


@dataclass
class ScrewParams:
    frame_a: float
    frame_b: float
    axis: np.ndarray  # unit direction, in the channels' (parent or bone) space
    point: np.ndarray  # the point of the axis nearest the origin
    angle: float  # radians, [0, pi]
    displacement: float  # along the axis
    space: str

    @property
    def pitch(self) -> float:
        """Displacement per radian (inf for a pure translation)."""
        return self.displacement / self.angle if self.angle > 1e-12 else float("inf")


def screw_between_keys(target: Target, frame: float) -> ScrewParams | None:
    """The screw taking the pose at the key at or before `frame` to the next key, or None."""
    keys = _range_keys(target, BakeOptions())
    if len(keys) < 2:
        return None
    i = int(np.clip(np.searchsorted(keys, frame, side="right") - 1, 0, len(keys) - 2))
    fa, fb = keys[i], keys[i + 1]
    loc, q, _scale = key_poses(target, np.array([fa, fb]))  # the object's deltas included
    dq = rotkit.dq_from_transform(q, loc.T)
    # B = D A: the motion D = B A^-1, expressed in the channels' space.
    d = rotkit.dq_mul(dq[1], rotkit.dq_conj(dq[0]))
    axis, point, angle, disp = rotkit.screw_from_dq(d)
    space = "bone space" if target.path else ("parent space" if target.ob.parent else "world space")
    return ScrewParams(float(fa), float(fb), axis, point, float(angle), float(disp), space)


def active_target(context) -> Target | None:
    if context.mode == "POSE" and context.active_pose_bone is not None:
        pb = context.active_pose_bone
        return Target(pb.id_data, pb, f'pose.bones["{pb.name}"]')
    ob = context.active_object
    return Target(ob, ob, "") if ob is not None else None
