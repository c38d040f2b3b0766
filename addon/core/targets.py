"""What an animation tool works on: an object, or one of its pose bones."""

from dataclasses import dataclass


@dataclass
class Target:
    ob: object  # the object whose action holds the channels
    owner: object  # the object itself or a pose bone
    path: str  # "" or 'pose.bones["name"]'

    @property
    def label(self) -> str:
        return f"{self.ob.name}:{self.owner.name}" if self.path else self.ob.name
