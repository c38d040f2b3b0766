"""The batch tool's `qtangents` subcommand: Store Tangent Frames as Quaternions over files (every
mesh with a UV map, or --objects), the `_QTANGENT` corner attribute written into the .blend."""

from ..core.text import some_names
from .task import Task, no_such_objects, object_names, upper

MAP_DEFAULTS = {"map_size": (1024, 1024), "map_space": "OBJECT", "map_texel": "RGBA8", "map_margin": 16}


def margin(value: str) -> int:
    """--map-margin: 0 to 254 texels (the operator's limits)."""
    import argparse

    try:
        n = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not a whole number") from None
    if not 0 <= n <= 254:
        raise argparse.ArgumentTypeError(f"must be 0 to 254 texels, got {value}")
    return n


def map_size(value: str) -> tuple[int, int]:
    """--map-size N or WxH (texels, 1 to 16384 each: the operator's limits)."""
    import argparse

    parts = value.lower().split("x")
    try:
        size = tuple(int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not N or WxH (whole numbers of texels)") from None
    if len(size) == 1:
        size = size * 2
    if len(size) != 2 or not all(1 <= n <= 16384 for n in size):
        raise argparse.ArgumentTypeError(f"{value!r}: width and height must be 1 to 16384 texels")
    return size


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
        parser.add_argument("--bake-map", action="store_true",
                            help="also bake each stored mesh's orientation map (Bake Orientation Map) into an "
                                 "image packed into the written .blend")
        parser.add_argument("--map-size", type=map_size, default=None, metavar="N|WxH",
                            help="the map's size in texels (default 1024)")
        parser.add_argument("--map-space", type=upper, default=None, choices=("OBJECT", "TANGENT"),
                            metavar="{object,tangent}", help="the frames' space in the map (default object)")
        parser.add_argument("--map-texel", type=upper, default=None, choices=("RGBA8", "HALF", "FLOAT"),
                            metavar="{rgba8,half,float}", help="texel format (default rgba8)")
        parser.add_argument("--map-margin", type=margin, default=None, metavar="N",
                            help="padding texels around UV islands (default 16)")
        parser.add_argument("--skip-invalid", action="store_true",
                            help="list meshes that cannot be stored (n-gons, no faces, a named mesh without a UV "
                                 "map) as skipped instead of failing the file")

    def options(self, args):
        out = {"precision": args.precision, "objects": args.objects, "skip_invalid": args.skip_invalid}
        if args.bake_map:  # (only then: a run without it stays up to date with the earlier records)
            v = {k: MAP_DEFAULTS[k] if getattr(args, k) is None else getattr(args, k) for k in MAP_DEFAULTS}
            out["bake_map"] = {"width": v["map_size"][0], "height": v["map_size"][1], "space": v["map_space"],
                               "texel": v["map_texel"], "margin": v["map_margin"]}
        return out

    def validate(self, args):
        given = [k for k in MAP_DEFAULTS if getattr(args, k) is not None]
        if given and not args.bake_map:
            return f"--{given[0].replace('_', '-')} needs --bake-map"
        return None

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
        maps = {}
        if o.get("bake_map") and done:
            maps = self._bake_maps([bpy.data.objects[n] for n in done], o["bake_map"], errors, o["skip_invalid"])
        return {"changed": bool(done), "attribute": "_QTANGENT", "precision": o["precision"], "stored": done,
                "corners": sum(r["corners"] for r in {r["mesh"]: r for r in done.values()}.values()),
                "maps": maps, "skipped_invalid": errors, "skipped_no_uv": no_uv, "skipped_linked": linked}

    @staticmethod
    def _bake_maps(obs, m, errors, skip_invalid):
        """Bake Orientation Map for each object (its evaluated mesh, as the operator): the image packed
        and kept (fake user) in the file. A bake that fails fails the file unless --skip-invalid."""
        import bpy

        from ..core import orientation_map as om
        from ..features.orientation_map import bake

        settings = om.BakeSettings(width=m["width"], height=m["height"], margin=m["margin"], space=m["space"],
                                   texel=m["texel"])
        depsgraph = bpy.context.evaluated_depsgraph_get()
        maps, failed = {}, {}
        for ob in obs:
            try:
                image, result, times = bake.bake_object(ob, depsgraph, settings)
            except ValueError as err:
                failed[ob.name_full] = f"orientation map not baked: {err}"
                continue
            maps[ob.name_full] = {"image": image.name, "width": m["width"], "height": m["height"],
                                  "space": m["space"], "texel": m["texel"],
                                  "covered_fraction": round(result.covered_fraction, 6),
                                  "zero_area_triangles": result.zero_area_triangles, "warnings": result.warnings,
                                  "seconds": round(sum(times.values()), 4)}
        if failed and not skip_invalid:
            raise ValueError("; ".join(f"{k}: {v}" for k, v in failed.items()) + ". Nothing was written "
                             "(--skip-invalid keeps the others)")
        errors.update(failed)
        return maps

    def summary(self, r):
        line = (f"{len(r['stored'])} mesh object(s), {r['corners']} corners -> {r['attribute']} "
                f"({r['precision'].lower()})")
        if r.get("maps"):
            m = next(iter(r["maps"].values()))
            line += (f"; {len(r['maps'])} orientation map(s) baked ({m['width']} x {m['height']}, "
                     f"{m['texel'].lower()}, {m['space'].lower()} space), packed")
        problems = [f"{k}: {p}" for k, v in r["stored"].items() for p in v["problems"]]
        if problems:
            line += "; UV problems: " + "; ".join(problems)
        if r["skipped_no_uv"]:  # (Rigify's hundreds of widgets: a few named, all in the record)
            line += f"; skipped (no UV map): {some_names(r['skipped_no_uv'])}"
        if r["skipped_invalid"]:
            line += "; skipped: " + "; ".join(f"{k}: {v}" for k, v in r["skipped_invalid"].items())
        if r["skipped_linked"]:
            line += f"; skipped linked: {', '.join(r['skipped_linked'])}"
        return line
