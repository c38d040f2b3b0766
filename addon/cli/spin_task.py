"""The batch tool's `bake-spin` subcommand: Bake Free Spin on named mesh objects (the same function as
the operator, features/spin/bake.py), the record giving each object's mass properties and initial state."""

import argparse
import math

from .task import Task, no_such_objects, object_names, positive_int, upper


def vector3(value: str) -> tuple:
    """'X,Y,Z': three finite numbers (argparse type)."""
    try:
        v = tuple(float(x) for x in value.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not three comma-separated numbers") from None
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise argparse.ArgumentTypeError(f"needs three finite numbers X,Y,Z, got {value!r}")
    return v


def frame_range(value: str) -> tuple:
    """'START:END' (argparse type)."""
    try:
        a, b = (int(x) for x in value.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not START:END (whole frames)") from None
    if b <= a:
        raise argparse.ArgumentTypeError(f"the end must be after the start, got {value}")
    return a, b


class BakeSpinTask(Task):
    name = "bake-spin"
    help = "bake the free (torque-free) spin of named mesh objects about their centers of mass"
    writes_blend = True

    def add_arguments(self, parser):
        parser.add_argument("--objects", type=object_names, required=True, metavar="A,B,...",
                            help="the mesh objects to toss, comma-separated")
        parser.add_argument("--omega", type=vector3, default=None, metavar="X,Y,Z",
                            help="initial angular velocity, rad/s (in --axes; not with --axes animation)")
        parser.add_argument("--axes", default="WORLD", type=upper, choices=("WORLD", "LOCAL", "ANIMATION"),
                            metavar="{world,local,animation}",
                            help="--omega in world axes (default) or the object's own; animation: angular and "
                                 "linear velocity from each object's animation at the first frame")
        parser.add_argument("--velocity", type=vector3, default=(0.0, 0.0, 0.0), metavar="X,Y,Z",
                            help="initial velocity of the center of mass, units/s, world axes (default 0)")
        parser.add_argument("--frames", type=frame_range, default=None, metavar="START:END",
                            help="the frame range (default: the scene's); the initial pose is the one at START")
        parser.add_argument("--substeps", type=positive_int, default=8, help="integration steps per frame (default 8)")
        parser.add_argument("--method", default="exact", type=str.lower, choices=("exact", "rk4", "implicit", "euler"),
                            help="exact (default: the closed-form solution), rk4, implicit or euler")

    def validate(self, args):
        if args.axes == "ANIMATION" and args.omega is not None:
            return "--omega goes with --axes world or local; --axes animation takes it from the animation"
        if args.axes != "ANIMATION" and args.omega is None:
            return "--omega X,Y,Z is needed (or --axes animation)"
        return None

    def options(self, args):
        return {"objects": args.objects, "omega": args.omega, "axes": args.axes, "velocity": args.velocity,
                "frames": args.frames, "substeps": args.substeps, "method": args.method}

    def run(self, job):
        import bpy

        from ..blender import scenes
        from ..features.spin import bake

        o = job["options"]
        missing = [n for n in o["objects"] if n not in bpy.data.objects]
        if missing:
            raise ValueError(no_such_objects(missing))
        objects = [bpy.data.objects[n] for n in o["objects"]]
        scene = bpy.context.scene
        start, end = o["frames"] or (scene.frame_start, scene.frame_end)
        opts = bake.SpinOptions(start, end, scene.render.fps / scene.render.fps_base, o["substeps"], o["method"])
        vel = bake.Velocity(o["axes"], tuple(o["omega"] or (0.0, 0.0, 0.0)), tuple(o["velocity"]))
        plans, errors = bake.bake(scene, objects, vel, opts, lambda ob: scenes.depsgraph_for(ob))
        if errors:
            raise ValueError("; ".join(errors))
        per = {p.ob.name: {"mass": p.body.mass, "center_of_mass": p.body.center.tolist(),
                           "principal_moments": p.body.moments.tolist(),
                           "principal_orientation": p.body.frame.tolist(), "omega": p.omega0.tolist(),
                           "velocity": p.v0.tolist(), "notes": p.notes} for p in plans}
        return {"changed": bool(per), "baked": per, "frames": [start, end], "fps": opts.fps,
                "substeps": opts.substeps, "method": opts.method,
                "units": "mass at density 1 per cubic scene unit; rad/s; scene units per second; world axes"}

    def summary(self, r):
        return (f"{len(r['baked'])} object(s) baked, frames {r['frames'][0]}-{r['frames'][1]} ({r['method']}, "
                f"{r['substeps']} sub-steps)")
