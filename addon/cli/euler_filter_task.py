"""The batch tool's `euler-filter` subcommand: Fix Euler Discontinuities on every animated object and
pose bone in an Euler rotation mode (or those named), with the motion measured before the file is written."""

import numpy as np

from .options import bone_arguments, select_targets
from .task import Task, object_names, positive, positive_int


class EulerFilterTask(Task):
    name = "euler-filter"
    help = ("remove 360-degree jumps and Euler flips from Euler rotation curves (per frame, keys added only where "
            "needed; the motion kept)")
    writes_blend = True

    def add_arguments(self, parser):
        parser.add_argument("--objects", type=object_names, default=None, metavar="A,B,...",
                            help="only these objects, comma-separated (default: every animated object; armatures "
                                 "filter their pose bones too)")
        bone_arguments(parser)
        parser.add_argument("--samples-per-frame", type=positive_int, default=8, metavar="N",
                            help="compare the result with the source N times per frame (default 8; 1: at whole "
                                 "frames and keys only)")
        parser.add_argument("--tolerance", type=positive, default=0.01, metavar="DEG",
                            help="fail a file whose filtered motion differs from the original by more than DEG "
                                 "degrees at any frame or between frames (outside the discontinuities; default "
                                 "0.01); nothing is written for it")

    def options(self, args):
        return {"objects": args.objects, "bones": args.bones, "samples_per_frame": args.samples_per_frame,
                "tolerance_deg": args.tolerance}

    def run(self, job):
        from ..features.euler_filter import filter as euler_filter

        o = job["options"]
        targets, skipped_linked = select_targets(o["objects"], o.get("bones"))
        results, unchanged, skipped, errors = euler_filter.filter_targets(targets, o["samples_per_frame"])
        if errors:
            raise ValueError("; ".join(errors))
        worst = max((max(r.worst_frame_rad, r.worst_between_rad) for r in results), default=0.0)
        if np.degrees(worst) > o["tolerance_deg"]:
            r = max(results, key=lambda r: max(r.worst_frame_rad, r.worst_between_rad))
            raise ValueError(f"{r.label}: the filtered motion differs by {np.degrees(worst):.3g} deg at frame "
                             f"{r.worst_at:g} (more than --tolerance {o['tolerance_deg']:g}). Nothing was written")
        return {"changed": bool(results), "filtered": len(results), "unchanged": unchanged,
                "flips_removed": int(sum(r.flips for r in results)),
                "keys_added": int(sum(r.keys_added for r in results)),
                "max_angle_error_deg": float(np.degrees(worst)),
                "per_target": {r.label: {"flips_removed": r.flips, "keys_added": r.keys_added,
                                         "curves_created": r.curves_created,
                                         "worst_frame_deg": float(np.degrees(r.worst_frame_rad)),
                                         "worst_between_frames_deg": float(np.degrees(r.worst_between_rad))}
                               for r in results},
                "skipped": skipped, "skipped_linked": skipped_linked}

    def summary(self, r):
        extra = f"; skipped linked: {', '.join(r['skipped_linked'])}" if r["skipped_linked"] else ""
        return (f"{r['flips_removed']} discontinuities removed on {r['filtered']} target(s), {r['keys_added']} key(s) "
                f"added, {len(r['unchanged'])} already continuous; motion within {r['max_angle_error_deg']:.2e} deg"
                + extra)
