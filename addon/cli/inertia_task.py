"""The batch tool's `inertia` subcommand: mass properties of every mesh object (or of them all as
one body) into the record, a CSV and optional URDF/MJCF blocks, each stating its frame and units."""

import json
from pathlib import Path

from .task import Task, no_such_objects, object_names, positive, upper


class InertiaTask(Task):
    name = "inertia"
    help = "mass properties of every mesh object (evaluated, modifiers applied) -> JSON and CSV (URDF/MJCF too)"

    def add_arguments(self, parser):
        parser.add_argument("--mode", default="EXACT", type=upper, choices=("EXACT", "SHELL", "CONVEX"),
                            metavar="{exact,shell,convex}",
                            help="exact: closed solid (default); shell: thin surface; convex: solid convex hull "
                                 "(any case)")
        parser.add_argument("--density", type=positive, default=1000.0,
                            help="mass per cubic unit (SHELL: per square unit); default 1000")
        parser.add_argument("--space", default="WORLD", type=upper, choices=("WORLD", "LOCAL"),
                            metavar="{world,local}",
                            help="world: about world axes, with the object's transform (default); local: in the "
                                 "object's own space (any case)")
        parser.add_argument("--objects", type=object_names, default=None, metavar="A,B,...",
                            help="only these objects, comma-separated (default: every mesh object)")
        parser.add_argument("--limit-surface", action="store_true",
                            help="integrate the Catmull-Clark limit surface of each object's own mesh (with its "
                                 "creases), refined until the estimated relative error is below --tolerance")
        parser.add_argument("--tolerance", type=positive, default=1e-4,
                            help="with --limit-surface: relative accuracy of the mass (default 1e-4)")
        parser.add_argument("--skip-hidden", action="store_true",
                            help="leave out meshes no render shows: hidden for render, or only in collections "
                                 "hidden for render or excluded from the view layers (helpers, Rigify widgets); "
                                 "they are listed as skipped")
        parser.add_argument("--one-body", default=None, metavar="NAME",
                            help="measure the meshes (all, or --objects) together as one rigid body named NAME (e.g. "
                                 "convex decomposition pieces), each in its own world transform; world space; warns "
                                 "where closed pieces overlap or a mesh has several shells")
        parser.add_argument("--urdf", action="store_true", help="also write <name>.inertia.urdf (<inertial> blocks)")
        parser.add_argument("--mjcf", action="store_true", help="also write <name>.inertia.xml (MJCF <inertial>)")

    def options(self, args):
        return {"mode": args.mode, "density": args.density, "space": args.space, "objects": args.objects,
                "urdf": args.urdf, "mjcf": args.mjcf, "limit_surface": args.limit_surface,
                "tolerance": args.tolerance if args.limit_surface else None,  # only then does it matter
                **({"skip_hidden": True} if args.skip_hidden else {}),  # records from before stay up to date
                **({"one_body": args.one_body} if args.one_body else {})}

    def validate(self, args):
        if args.one_body is not None and not args.one_body.strip():
            return "--one-body needs a name for the body"
        if args.one_body and (args.limit_surface or args.space != "WORLD"):
            return "--one-body measures the evaluated meshes in world space (no --limit-surface, no --space local)"
        return None

    def extra_outputs(self, record, options):
        base = str(record.with_suffix(""))  # <name>.blend.inertia
        out = {"csv": Path(base + ".csv")}
        if options["urdf"]:
            out["urdf"] = Path(base + ".urdf")
        if options["mjcf"]:
            out["mjcf"] = Path(base + ".xml")
        return out

    def run(self, job):
        import bpy

        from ..blender import scenes
        from ..core import exporters, inertia
        from ..features.inertia import measure, store
        from . import files

        o = job["options"]
        names = o["objects"]
        missing = [n for n in names or () if n not in bpy.data.objects]
        if missing:
            raise ValueError(no_such_objects(missing))
        obs = [bpy.data.objects[n] for n in names] if names else list(bpy.data.objects)
        obs = [ob for ob in obs if ob.type == "MESH"]
        depsgraph = bpy.context.evaluated_depsgraph_get()
        done, errors, accuracy = [], {}, {}
        skipped = measure.Skipped([], [])
        if o.get("skip_hidden"):
            skipped.hidden = [ob.name_full for ob in obs if scenes.render_hidden(ob)]
            hidden = set(skipped.hidden)
            obs = [ob for ob in obs if ob.name_full not in hidden]
        if o.get("one_body"):
            return self._run_body(job, obs, depsgraph, skipped)
        for ob in obs:
            dg = scenes.depsgraph_for(ob, depsgraph)  # a scene it is in: its modifiers apply there
            try:
                m = measure.measure_or_skip(ob, dg, o["mode"], o["space"], skipped, density=o["density"],
                                            limit_tolerance=o["tolerance"] if o["limit_surface"] else None)
            except ValueError as err:
                errors[ob.name_full] = inertia.reworded(str(err), "cli")
                continue
            if m is None:
                continue
            if m.level is not None:
                accuracy[ob.name_full] = {"level": m.level, "estimated_relative_error": m.estimate,
                                          "tolerance_reached": bool(m.estimate <= o["tolerance"])}
            done.append(ob)
        entries = store.export_entries(done)
        per_object = json.loads(exporters.export_json(entries)) if done else {}
        outputs = job["outputs"]
        files.atomic_write_text(Path(outputs["csv"]), exporters.export_csv(per_object, errors, o["mode"]))
        if "urdf" in outputs:  # also with no mesh measured: every output a run names is there after it
            files.atomic_write_text(Path(outputs["urdf"]), exporters.export_urdf(entries))
        if "mjcf" in outputs:
            files.atomic_write_text(Path(outputs["mjcf"]), exporters.export_mjcf(entries))
        notes = {ob.name_full: note for ob in done if (note := store.unscaled_note(ob))}
        return {"objects": per_object, "errors": errors, "limit_surface": accuracy, "notes": notes,
                "skipped_no_faces": skipped.no_faces, "skipped_hidden": skipped.hidden}

    def _run_body(self, job, obs, depsgraph, skipped):
        """--one-body: the meshes as one body, exported under its name in the world frame."""
        from ..blender import scenes
        from ..core import exporters, inertia
        from ..features.inertia import body
        from . import files

        o, outputs = job["options"], job["outputs"]
        name, entries, errors, warnings = o["one_body"], [], {}, []
        try:
            b, piece_errors, faceless = body.measure_body(obs, lambda ob: scenes.depsgraph_for(ob, depsgraph),
                                                          o["mode"], o["density"])
        except ValueError as err:
            b, piece_errors, faceless = None, {}, []
            errors[name] = inertia.reworded(str(err), "cli")
        skipped.no_faces += faceless
        if piece_errors:  # without one of its pieces it is another body: not computed
            errors[name] = "not computed: " + "; ".join(f"{k}: {inertia.reworded(v, 'cli')}"
                                                         for k, v in piece_errors.items())
        elif b is not None:
            entries.append(exporters.body_entry(name, b, o["mode"], o["density"], scenes.unit_scale(obs[0])))
            warnings = b.warnings
        per_object = json.loads(exporters.export_json(entries)) if entries else {}
        files.atomic_write_text(Path(outputs["csv"]), exporters.export_csv(per_object, errors, o["mode"]))
        if "urdf" in outputs:
            files.atomic_write_text(Path(outputs["urdf"]), exporters.export_urdf(entries))
        if "mjcf" in outputs:
            files.atomic_write_text(Path(outputs["mjcf"]), exporters.export_mjcf(entries))
        return {"objects": per_object, "errors": errors, "limit_surface": {}, "notes": {},
                "skipped_no_faces": skipped.no_faces, "skipped_hidden": skipped.hidden,
                "body": {"name": name, "pieces": [] if b is None else b.pieces, "warnings": warnings}}

    def summary(self, r):
        errs = "; ".join(f"{k}: {v}" for k, v in r["errors"].items())
        masses = ", ".join(f"{k} {v['mass']:.4g}" for k, v in r["objects"].items())
        notes = "".join(f"; note: {k} {v}" for k, v in r.get("notes", {}).items())
        from ..core.inertia import skipped_line

        skipped = skipped_line(r.get("skipped_no_faces", []), r.get("skipped_hidden", []))
        line = f"{len(r['objects'])} mesh(es): {masses or '-'}"
        if r.get("body"):
            line = f"one body {r['body']['name']} of {len(r['body']['pieces'])} object(s): {masses or '-'}"
            notes += "".join(f"; warning: {w}" for w in r["body"]["warnings"])
        return line + (f"; not computed: {errs}" if errs else "") + (f"; {skipped}" if skipped else "") + notes
