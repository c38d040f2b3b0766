"""The batch subcommands. Each runs inside a worker with the input file open.

A task declares its options (argparse), whether it writes a .blend, and a
`run(job)` that returns a JSON-able result. The runner writes every task's
record (<output>.<task>.json) and, for tasks that change the file, the
.blend itself, both atomically.
"""

import numpy as np

from .. import analysis


class Task:
    name = ""
    help = ""
    writes_blend = False

    def add_arguments(self, parser):
        pass

    def options(self, args) -> dict:
        """The options that decide this task's output (used for up-to-date checks)."""
        return {}

    def run(self, job) -> dict:
        raise NotImplementedError

    def summary(self, result) -> str:
        """One short line for the human summary."""
        return ""


class ReportTask(Task):
    name = "report"
    help = "rotation modes, animated channels, gimbal-lock frames, antipodal quaternion keys, open rigid bodies"

    def add_arguments(self, parser):
        parser.add_argument("--gimbal-threshold", type=float, default=5.0, metavar="DEG",
                            help="report frames whose middle Euler angle is within DEG of +-90 degrees (default 5)")

    def options(self, args):
        return {"gimbal_threshold": args.gimbal_threshold}

    def run(self, job):
        return analysis.report(job["options"]["gimbal_threshold"])

    def summary(self, result):
        gimbal = sum(
            len(t.get("gimbal_lock_frames", []))
            for o in result["objects"].values()
            for t in o.get("rotation_animation", {}).values()
        )
        antipodal = sum(
            len(t.get("antipodal_key_pairs", []))
            for o in result["objects"].values()
            for t in o.get("rotation_animation", {}).values()
        )
        modes = ", ".join(f"{k} {v}" for k, v in result["rotation_modes"].items())
        return (f"modes: {modes}; gimbal-lock ranges {gimbal}; antipodal key pairs {antipodal}; "
                f"open rigid bodies {len(result['open_meshes_with_rigid_body'])}")


TASKS = {t.name: t for t in (ReportTask(),)}


def _targets(names):
    """Objects (and their pose bones) to work on: all, or those named."""
    import bpy

    from ..screw_bake import Target

    obs = [bpy.data.objects[n] for n in names if n in bpy.data.objects] if names else list(bpy.data.objects)
    missing = [n for n in names or () if n not in bpy.data.objects]
    if missing:
        raise ValueError(f"no object named {', '.join(missing)}")
    out = []
    for ob in obs:
        if ob.animation_data is None or ob.animation_data.action is None:
            continue
        out.append(Target(ob, ob, ""))
        if ob.type == "ARMATURE":
            out += [Target(ob, pb, f'pose.bones["{pb.name}"]') for pb in ob.pose.bones]
    return out


class ConvertRotationTask(Task):
    name = "convert-rotation"
    help = "convert animated objects and pose bones to another rotation mode by sampling the whole motion"
    writes_blend = True

    def add_arguments(self, parser):
        from ..rotation_convert import MODES

        parser.add_argument("--to", required=True, choices=MODES, help="the new rotation mode")
        parser.add_argument("--keys", default="source", choices=("source", "every", "step"),
                            help="where to put keys: where the source had keys (default), every frame, "
                                 "or every --step frames")
        parser.add_argument("--step", type=int, default=1)
        parser.add_argument("--objects", nargs="*", default=None, help="only these objects (default: all)")

    def options(self, args):
        return {"to": args.to, "keys": args.keys, "step": args.step, "objects": args.objects}

    def run(self, job):
        from .. import rotation_convert

        o = job["options"]
        fidelity, errors = rotation_convert.convert_targets(_targets(o["objects"]), o["to"], o["keys"], o["step"])
        if errors:
            raise ValueError("; ".join(errors))
        worst = max(fidelity.values(), default=0.0)
        return {"converted": len(fidelity), "to": o["to"], "max_angle_error_rad": worst,
                "max_angle_error_deg": float(np.degrees(worst)), "per_target_rad": fidelity}

    def summary(self, r):
        return f"{r['converted']} target(s) -> {r['to']}; fidelity {r['max_angle_error_deg']:.2e} deg max"


class BakeScrewTask(Task):
    name = "bake-screw"
    help = "bake screw interpolation between keys on all or named objects and armatures"
    writes_blend = True

    def add_arguments(self, parser):
        parser.add_argument("--objects", nargs="*", default=None, help="only these objects (default: all animated)")
        parser.add_argument("--keys", default="EVERY", choices=("EVERY", "STEP", "ADAPTIVE"))
        parser.add_argument("--step", type=int, default=2)
        parser.add_argument("--space", default="LOCAL", choices=("LOCAL", "WORLD"))
        parser.add_argument("--ease", action="store_true", help="keep each segment's original easing")

    def options(self, args):
        return {"objects": args.objects, "keys": args.keys, "step": args.step, "space": args.space,
                "ease": args.ease}

    def run(self, job):
        from .. import screw_bake

        o = job["options"]
        opts = screw_bake.BakeOptions(space=o["space"], keys=o["keys"], step=o["step"], ease=o["ease"])
        targets = []
        for t in _targets(o["objects"]):
            # Armature objects: bake the bones; objects: the object itself (if it has transform keys).
            if t.ob.type == "ARMATURE" and not t.path:
                continue
            paths = {screw_bake.sampling.channel_path(t.path, p) for p, _ in screw_bake.channel_props(t.owner)}
            if len(screw_bake.sampling.key_frames(t.ob, paths)) >= 2:
                targets.append(t)
        plans, errors = screw_bake.bake(targets, opts)
        if errors:
            raise ValueError("; ".join(errors))
        return {"baked": [p.target.label for p in plans], "keys": int(sum(len(p.frames) for p in plans))}

    def summary(self, r):
        return f"{len(r['baked'])} target(s) baked, {r['keys']} keys per channel"


TASKS.update({t.name: t for t in (ConvertRotationTask(), BakeScrewTask())})
