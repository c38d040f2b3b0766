"""What the user has selected, as targets (objects, or pose bones in Pose Mode)."""

from ..core.targets import Target


def targets_from_context(context) -> list:
    """Selected pose bones in Pose Mode, else the selected objects."""
    if context.mode == "POSE":
        bones = context.selected_pose_bones or []
        return [Target(pb.id_data, pb, f'pose.bones["{pb.name}"]') for pb in bones]
    return [Target(ob, ob, "") for ob in context.selected_objects]


def active_target(context) -> Target | None:
    """The active pose bone in Pose Mode, else the active object, else None."""
    if context.mode == "POSE" and context.active_pose_bone is not None:
        pb = context.active_pose_bone
        return Target(pb.id_data, pb, f'pose.bones["{pb.name}"]')
    ob = context.active_object
    return Target(ob, ob, "") if ob is not None else None
