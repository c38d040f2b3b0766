"""The batch tool's `qtangents` subcommand: Store Tangent Frames as Quaternions over files (every
mesh with a UV map, or --objects), the `_QTANGENT` corner attribute written into the .blend."""

from .task import Task, no_such_objects, object_names, upper


class QTangentsTask(Task):
    name = "qtangents"
    help = ("store each face corner's tangent frame (Blender's tangents from the active UV map) as a quaternion in "
            "the corner attribute _QTANGENT (glTF exports it as a custom attribute)")
    writes_blend = True

    def add_arguments(self, parser):
        from ..core.qtangents import PRECISIONS

        parser.add_argument("--precision", default="FLOAT", type=upper, choices=tuple(PRECISIONS),
                            metavar="{" + ",".join(p.lower() for p in PRECISIONS) + "}",
                            help="float: the float32 quaternion (default); int16, rgba8, smallest3: snapped to that "
                                 "format's grid (any case)")
        parser.add_argument("--objects", type=object_names, default=None, metavar="A,B,...",
                            help="only these mesh objects, comma-separated (default: every mesh object with a UV "
                                 "map; the others are listed as skipped)")
        parser.add_argument("--skip-invalid", action="store_true",
                            help="list meshes that cannot be stored (n-gons, no faces, a named mesh without a UV "
                                 "map) as skipped instead of failing the file")

    def options(self, args):
        return {"precision": args.precision, "objects": args.objects, "skip_invalid": args.skip_invalid}

    def run(self, job):
        import bpy

        from ..features.qtangents import store

        o = job["options"]
        names = o["objects"]
        missing = [n for n in names or () if n not in bpy.data.objects]
        if missing:
            raise ValueError(no_such_objects(missing))
        obs = [bpy.data.objects[n] for n in names] if names else [ob for ob in bpy.data.objects if ob.type == "MESH"]
        not_meshes = [ob.name_full for ob in obs if ob.type != "MESH"]
        if not_meshes:
            raise ValueError(f"not a mesh: {', '.join(not_meshes)}")
        linked = [ob.name_full for ob in obs if ob.library is not None or ob.data.library is not None]
        obs = [ob for ob in obs if ob.name_full not in set(linked)]
        no_uv = [] if names else [ob.name_full for ob in obs if len(ob.data.uv_layers) == 0]
        obs = [ob for ob in obs if ob.name_full not in set(no_uv)]
        done, errors = store.store_objects(obs, o["precision"])
        if errors and not o["skip_invalid"]:
            raise ValueError("; ".join(f"{k}: {v}" for k, v in errors.items()) + ". Nothing was written "
                             "(--skip-invalid stores the others)")
        return {"changed": bool(done), "attribute": "_QTANGENT", "precision": o["precision"], "stored": done,
                "corners": sum(r["corners"] for r in {r["mesh"]: r for r in done.values()}.values()),
                "skipped_invalid": errors, "skipped_no_uv": no_uv, "skipped_linked": linked}

    def summary(self, r):
        line = (f"{len(r['stored'])} mesh object(s), {r['corners']} corners -> {r['attribute']} "
                f"({r['precision'].lower()})")
        problems = [f"{k}: {p}" for k, v in r["stored"].items() for p in v["problems"]]
        if problems:
            line += "; fallback frames: " + "; ".join(problems)
        if r["skipped_no_uv"]:
            line += f"; skipped (no UV map): {', '.join(r['skipped_no_uv'])}"
        if r["skipped_invalid"]:
            line += "; skipped: " + "; ".join(f"{k}: {v}" for k, v in r["skipped_invalid"].items())
        if r["skipped_linked"]:
            line += f"; skipped linked: {', '.join(r['skipped_linked'])}"
        return line
