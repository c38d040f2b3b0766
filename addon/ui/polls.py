"""Shared operator poll checks (each sets Blender's poll message when it fails)."""


def object_mode_with(cls, context, items, message: str) -> bool:
    """Object Mode and a non-empty `items` (e.g. the selected meshes); else say why."""
    if context.mode != "OBJECT":
        cls.poll_message_set("Switch to Object Mode")
        return False
    if not items:
        cls.poll_message_set(message)
        return False
    return True


def objects_or_pose_bones(cls, context, targets) -> bool:
    """Object Mode or Pose Mode and a non-empty selection of targets (objects, or pose bones); else say why."""
    if context.mode not in ("OBJECT", "POSE"):
        cls.poll_message_set("Switch to Object Mode, or Pose Mode for pose bones")
        return False
    if not targets:
        cls.poll_message_set("Select objects, or pose bones in Pose Mode")
        return False
    return True
