"""The batch subcommands. Each runs inside a worker with the input file open.

A task declares its options (argparse), whether it writes a .blend, and a
`run(job)` that returns a JSON-able result. The runner writes every task's
record (<output>.<task>.json) and, for tasks that change the file, the
.blend itself, both atomically.
"""

import numpy as np

from ..features.report import findings
from .euler_filter_task import EulerFilterTask
from .inertia_task import InertiaTask
from .options import bone_arguments, select_targets, step_needs_keys_step
from .qtangents_task import QTangentsTask
from .spin_task import BakeSpinTask
from .task import Task, object_names, positive, positive_int, upper


class ReportTask(Task):
    name = "report"
    help = "rotation modes, animated channels, gimbal-lock frames, antipodal quaternion keys, open rigid bodies"

    def add_arguments(self, parser):
        parser.add_argument("--gimbal-threshold", type=positive, default=5.0, metavar="DEG",
                            help="report frames whose middle Euler angle is within DEG of +-90 degrees (default 5)")

    def validate(self, args):
        if args.gimbal_threshold >= 90:
            return (f"--gimbal-threshold must be below 90 degrees (got {args.gimbal_threshold:g}: every frame "
                    "would be within it of +-90)")
        return None

    def options(self, args):
        return {"gimbal_threshold": args.gimbal_threshold}

    def run(self, job):
        return findings.report(job["options"]["gimbal_threshold"])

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
        better = sum(1 for o in result["objects"].values() for t in o.get("rotation_animation", {}).values()
                     if "rotation_order" in t and t["rotation_order"]["best"] != t["rotation_mode"])
        errors = [t["error"] for o in result["objects"].values()
                  for t in o.get("rotation_animation", {}).values() if "error" in t]
        modes = ", ".join(f"{k} {v}" for k, v in result["rotation_modes"].items())
        line = (f"modes: {modes}; gimbal-lock ranges {gimbal}; antipodal key pairs {antipodal}; "
                f"open rigid bodies {len(result['open_meshes_with_rigid_body'])}; "
                f"targets with a better Euler order {better}")
        return line + (f"; problems: {'; '.join(errors)}" if errors else "")


TASKS = {t.name: t for t in (ReportTask(),)}


def _max_deg(details: dict, key: str):
    got = [d[key] for d in details.values() if d[key] is not None]
    return float(np.degrees(max(got))) if got else None


def _whole_note(r) -> str:
    whole = r.get("max_angle_error_whole_frames_deg")
    return "" if whole is None else f" between frames ({whole:.2e} deg at whole frames), {r['keys_total']} keys"


class ConvertRotationTask(Task):
    name = "convert-rotation"
    help = "convert animated objects and pose bones to another rotation mode by sampling the whole motion"
    writes_blend = True

    def add_arguments(self, parser):
        from ..core.conversion import MODES

        parser.add_argument("--to", required=True, type=upper, choices=(*MODES, "BEST"), metavar="MODE",
                            help=f"the new rotation mode: {', '.join(MODES)}, or BEST: each target's best Euler "
                                 "order (its middle angle farthest from +-90 degrees over its animation; see "
                                 "report) (any case)")
        parser.add_argument("--keys", default="every", type=str.lower, choices=("every", "source", "adaptive", "step"),
                            help="where the new keys go (each with Bezier handles fitted to the source motion): "
                                 "every frame (default), the source keys and the fewest more that keep "
                                 "--tolerance between frames, adaptive: the fewest keys at all that keep it, or "
                                 "every --step frames")
        parser.add_argument("--handles", default="fitted", type=str.lower, choices=("fitted", "auto"),
                            help="fitted to the source motion (default), or auto: linear keys every frame and "
                                 "automatic handles otherwise (the conversion before sub-frame fitting)")
        parser.add_argument("--step", type=positive_int, default=None,
                            help="with --keys step: frames between keys (default 2)")
        parser.add_argument("--tolerance", type=positive, default=0.01, metavar="DEG",
                            help="fail a file whose converted motion differs from the original by more than "
                                 "DEG degrees at any sub-frame sample (8 a frame; default 0.01); nothing is "
                                 "written for it. --keys source and adaptive place keys to keep it")
        parser.add_argument("--objects", type=object_names, default=None, metavar="A,B,...",
                            help="only these objects, comma-separated (default: every animated object)")
        bone_arguments(parser)
        parser.add_argument("--all-actions", action="store_true",
                            help="convert every action the objects play (the active one and those of their NLA "
                                 "strips), not only the active one")
        parser.add_argument("--driven", default="skip", type=str.lower, choices=("skip", "fail"),
                            help="targets whose rotation a driver sets (Rigify's helper bones): skip them and list "
                                 "them in the record (default), or fail the file")

    def validate(self, args):
        if args.keys == "adaptive" and args.handles != "fitted":
            return "--keys adaptive needs --handles fitted"
        if args.to == "BEST" and args.all_actions:
            return "--to best converts the active actions only (each target's order comes from its animation); " \
                   "leave out --all-actions"
        return step_needs_keys_step(args)

    def options(self, args):
        return {"to": args.to, "keys": args.keys, "step": args.step or 2, "objects": args.objects,
                "handles": args.handles,
                "tolerance_deg": args.tolerance, "bones": args.bones, "driven": args.driven,
                "all_actions": args.all_actions}

    def run(self, job):
        from ..features.rotation_convert import convert as rotation_convert

        o = job["options"]
        targets, skipped = select_targets(o["objects"], o.get("bones"))
        driven = {}
        if o.get("driven", "skip") == "skip":
            targets, driven = rotation_convert.split_driven(targets)
        how = dict(handles=o.get("handles", "fitted"), tolerance=float(np.radians(o["tolerance_deg"])))
        details, orders = {}, None
        if o["to"] == "BEST":  # each target's best Euler order, then one conversion per order
            from ..features.rotation_convert import best_order

            resolved = best_order.resolve(targets)
            orders = {t.label: resolved[id(t)] for t in targets}
            modes_change = any(t.owner.rotation_mode != resolved[id(t)] for t in targets)
            notes = [n for order, group in best_order.groups(targets, resolved).items()
                     for n in rotation_convert.lock_notes(group, order)]
            order_notes = [n for order, group in best_order.groups(targets, resolved).items()
                           for n in rotation_convert.order_notes(group, order)]
            fidelity, errors = best_order.convert_targets(targets, resolved, o["keys"], o["step"], details=details,
                                                          **how)
        else:
            modes_change = any(t.owner.rotation_mode != o["to"] for t in targets)
            notes = rotation_convert.lock_notes(targets, o["to"])
            order_notes = rotation_convert.order_notes(targets, o["to"])
            convert = rotation_convert.convert_all_actions if o.get("all_actions") else \
                rotation_convert.convert_targets
            fidelity, errors = convert(targets, o["to"], o["keys"], o["step"], details=details, **how)
        if errors:
            raise ValueError("; ".join(errors))
        worst = max(fidelity.values(), default=0.0)
        if np.degrees(worst) > o["tolerance_deg"]:
            label = max(fidelity, key=fidelity.get)
            hint = ("try --keys every" if o["keys"] != "every" else
                    "with a key on every frame the difference is the float32 precision of Blender's keys "
                    "(about 1e-5 deg); raise --tolerance")
            raise ValueError(f"{label}: the converted motion differs by {np.degrees(worst):.3g} deg (more than "
                             f"--tolerance {o['tolerance_deg']:g}); {hint}. Nothing was written")
        return {"changed": bool(fidelity) or modes_change,  # animated targets are resampled, even in their mode
                "converted": len(fidelity), "mode_only": len(targets) - len(fidelity), "to": o["to"],
                "max_angle_error_rad": worst, "max_angle_error_deg": float(np.degrees(worst)),
                "max_angle_error_measured": "sub-frame (8 samples a frame)" if o.get("handles", "fitted") == "fitted"
                else "whole frames",
                "max_angle_error_whole_frames_deg": _max_deg(details, "whole_frame_rad"),
                "max_angle_error_subframe_deg": _max_deg(details, "subframe_rad"),
                "keys_per_target": {label: d["keys"] for label, d in details.items()},
                "keys_total": int(sum(d["keys"] for d in details.values())),
                "per_target_rad": fidelity, "skipped_linked": skipped, "skipped_driven": driven,
                "lock_notes": notes, "order_notes": order_notes,
                **({"orders": orders} if orders is not None else {})}

    def summary(self, r):
        extra = f"; skipped linked: {', '.join(r['skipped_linked'])}" if r["skipped_linked"] else ""
        if r.get("skipped_driven"):
            extra += f"; skipped {len(r['skipped_driven'])} target(s) whose rotation is driven (see the record)"
        if r.get("lock_notes"):
            extra += f"; {len(r['lock_notes'])} target(s) with rotation locks, now on other channels (see the record)"
        if r.get("order_notes"):
            extra += (f"; {len(r['order_notes'])} target(s) whose rotation order or channels constraints or drivers "
                      "read (see the record)")
        to = r["to"]
        if r.get("orders"):
            counts = {}
            for order in r["orders"].values():
                counts[order] = counts.get(order, 0) + 1
            to = "best orders (" + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) + ")"
        return (f"{r['converted']} animated target(s) -> {to} (+{r['mode_only']} unanimated, mode only); "
                f"fidelity {r['max_angle_error_deg']:.2e} deg max{_whole_note(r)}{extra}")


class BakeScrewTask(Task):
    name = "bake-screw"
    help = "bake screw interpolation between keys on all or named objects and armatures"
    writes_blend = True

    def add_arguments(self, parser):
        parser.add_argument("--objects", type=object_names, default=None, metavar="A,B,...",
                            help="only these objects, comma-separated (default: every animated object; "
                                 "armatures bake their pose bones)")
        bone_arguments(parser)
        parser.add_argument("--keys", default="EVERY", type=upper, choices=("EVERY", "STEP", "ADAPTIVE"),
                            metavar="{every,step,adaptive}",
                            help="every frame (default), every --step frames, or adaptive: the fewest keys within "
                                 "--angle-tolerance and --distance-tolerance of the screw path (any case)")
        parser.add_argument("--step", type=positive_int, default=None,
                            help="with --keys step: frames between keys (default 2)")
        parser.add_argument("--angle-tolerance", type=positive, default=0.05, metavar="DEG",
                            help="with --keys adaptive (default 0.05 degrees)")
        parser.add_argument("--distance-tolerance", type=positive, default=None, metavar="D",
                            help="with --keys adaptive, in scene units (default: --relative-tolerance of each "
                                 "target's size)")
        parser.add_argument("--relative-tolerance", type=positive, default=1e-4, metavar="R",
                            help="with --keys adaptive: the distance tolerance as a fraction of each target's size "
                                 "(a rig's rest extent, an object's size or motion), and the scale's (default 0.0001)")
        parser.add_argument("--space", default="LOCAL", type=upper, choices=("LOCAL", "WORLD"),
                            metavar="{local,world}",
                            help="local: the channels' own space (default); world: world-space screws for "
                                 "parented objects (any case)")
        parser.add_argument("--ease", action="store_true", help="keep each segment's original easing")

    def validate(self, args):
        return step_needs_keys_step(args)

    def options(self, args):
        return {"objects": args.objects, "bones": args.bones, "keys": args.keys, "step": args.step or 2,
                "space": args.space,
                "ease": args.ease, "angle_tolerance_deg": args.angle_tolerance,
                "distance_tolerance": args.distance_tolerance, "relative_tolerance": args.relative_tolerance}

    def run(self, job):
        from ..blender import poses, sampling
        from ..core.rotation_modes import channel_path
        from ..features.screw_bake import bake as screw_bake

        o = job["options"]
        opts = screw_bake.BakeOptions(space=o["space"], keys=o["keys"], step=o["step"], ease=o["ease"],
                                      angle_tolerance=float(np.radians(o["angle_tolerance_deg"])),
                                      distance_tolerance=o["distance_tolerance"],
                                      relative_tolerance=o.get("relative_tolerance", 1e-4))
        targets, skipped = select_targets(o["objects"], o.get("bones"))
        chosen, single, bones_local_only = [], [], []
        for t in targets:
            # Armature objects: bake the bones; objects: the object itself (if it has transform keys).
            if t.ob.type == "ARMATURE" and not t.path:
                continue
            if t.path and o["space"] == "WORLD":  # world-space screws are for objects: bones are named, left
                bones_local_only.append(t.label)
                continue
            paths = {channel_path(t.path, p) for p, _ in poses.channel_props(t.owner)}
            n = len(sampling.key_frames(t.ob, paths))
            if n >= 2:
                chosen.append(t)
            elif n == 1:
                single.append(t.label)  # nothing to interpolate between
        nothing = []
        plans, errors = screw_bake.bake(chosen, opts, nothing) if chosen else ([], [])
        if errors:
            raise ValueError("; ".join(errors))
        per_target = {p.target.label: len(p.frames) for p in plans}
        return {"changed": bool(per_target), "baked": list(per_target), "keys_per_target": per_target,
                "keys_total": int(sum(per_target.values())), "skipped_single_key": single,
                "skipped_bones_world_space": bones_local_only,
                "skipped_nothing_to_bake": dict(nothing),  # e.g. every channel locked, or keys only on locked ones
                "partial": {p.target.label: p.partial for p in plans if p.partial},  # e.g. rotation only
                "skipped_linked": skipped, "warnings": [w for p in plans for w in p.warnings],
                "turn_notes": [n for p in plans for n in p.turn_notes]}

    def summary(self, r):
        counts = sorted(set(r["keys_per_target"].values()))
        keys = "no keys" if not counts else (f"{counts[0]} keys per channel" if len(counts) == 1 else
                                             f"{counts[0]}-{counts[-1]} keys per channel")
        extra = f"; skipped linked: {', '.join(r['skipped_linked'])}" if r["skipped_linked"] else ""
        if r["skipped_single_key"]:
            extra += f"; skipped (a single key): {', '.join(r['skipped_single_key'])}"
        if r.get("partial"):
            kinds = sorted(set(r["partial"].values()))
            extra += f"; {len(r['partial'])} baked partly ({'; '.join(kinds)})"
        if r.get("skipped_nothing_to_bake"):
            extra += f"; skipped {len(r['skipped_nothing_to_bake'])} with nothing to bake (see the record)"
        if r.get("skipped_bones_world_space"):
            extra += (f"; skipped {len(r['skipped_bones_world_space'])} pose bone(s) (world space is for objects; "
                      "bake bones with --space local)")
        extra += "".join(f"; warning: {w}" for w in r.get("warnings", []))
        extra += "".join(f"; note: {n}" for n in r.get("turn_notes", []))
        return f"{len(r['baked'])} target(s) baked, {keys}{extra}"


TASKS.update({t.name: t for t in (ConvertRotationTask(), BakeScrewTask())})


TASKS[InertiaTask.name] = InertiaTask()


TASKS[QTangentsTask.name] = QTangentsTask()
TASKS[BakeSpinTask.name] = BakeSpinTask()
TASKS[EulerFilterTask.name] = EulerFilterTask()
