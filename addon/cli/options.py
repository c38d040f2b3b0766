"""The batch subcommands' target selection and the options the animation tasks share."""

import argparse
import fnmatch

from .task import no_such_objects


def step_needs_keys_step(args) -> str | None:
    if args.step is not None and args.keys.lower() != "step":
        return f"--step applies only with --keys step (got --keys {args.keys.lower()})"
    return None


def select_targets(names, bones=None):
    """(targets, skipped): objects (and their pose bones) with animation, all or those named; bones:
    None, or glob patterns (fnmatch, case-sensitive like Blender's names) a pose bone's name must match.

    Linked (library) objects cannot be changed: they are skipped and listed, and the
    file's local objects are still processed.
    """
    import bpy

    from ..core.targets import Target

    missing = [n for n in names or () if n not in bpy.data.objects]
    if missing:
        raise ValueError(no_such_objects(missing))
    obs = [bpy.data.objects[n] for n in names] if names else list(bpy.data.objects)
    out, skipped = [], []
    for ob in obs:
        if ob.animation_data is None or ob.animation_data.action is None:
            continue
        if ob.library is not None or ob.animation_data.action.library is not None:
            if ob.library is not None:
                why = f"linked from {ob.library.filepath}"
            elif ob.override_library is not None:
                why = "a library override whose action is linked"
            else:
                why = f"its action is linked from {ob.animation_data.action.library.filepath}"
            skipped.append(f"{ob.name_full} ({why})")
            continue
        out.append(Target(ob, ob, ""))
        if ob.type == "ARMATURE":
            out += [Target(ob, pb, f'pose.bones["{pb.name}"]') for pb in ob.pose.bones
                    if bones is None or any(fnmatch.fnmatchcase(pb.name, b) for b in bones)]
    return out, skipped


def patterns(value: str) -> list[str]:
    """--bones takes comma-separated glob patterns."""
    patterns = [n.strip() for n in value.split(",") if n.strip()]
    if not patterns:
        raise argparse.ArgumentTypeError(f"needs at least one bone name pattern, got {value!r} (leave --bones out "
                                         "for every bone)")
    return patterns


def bone_arguments(parser):
    parser.add_argument("--bones", type=patterns, default=None, metavar="PATTERN,...",
                        help="only pose bones whose name matches one of these glob patterns, comma-separated "
                             "(e.g. '*_fk.*,torso'; default: every bone)")


