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
