"""Benchmark: Bake Screw Interpolation vs Blender's own Bake Action, same rig, same run.

100 pose bones x 1000 frames (keys every 50 frames, Bezier). Ours: the
operator anim.rotkit_bake_screw (read keys with foreach_get, native ScLERP,
write every frame with foreach_set). Peer: bpy.ops.nla.bake with visual
keying on an identical rig. Writes out/bench/screw.json.
Run: .venv/bin/python scripts/bench_screw.py [--bones N] [--frames M]
"""

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(ROOT / "out" / "bench" / "blender-user")
import numpy as np  # noqa: E402
from mathutils import Quaternion  # noqa: E402


def make_rig(name, bones, frames, seed=1):
    rig = blender_session.add_armature(bpy.context.scene, name,
                                       [(f"B{i:03d}", (i * 0.1, 0, 0), (i * 0.1, 0, 1)) for i in range(bones)])
    rng = np.random.default_rng(seed)
    key_frames = np.unique(np.r_[np.arange(1, frames, 50), frames])
    for pb in rig.pose.bones:
        pb.rotation_mode = "QUATERNION"
        for f in key_frames:
            pb.location = rng.normal(size=3) * 0.2
            pb.rotation_quaternion = Quaternion(rng.normal(size=3), rng.uniform(-2, 2))
            pb.keyframe_insert("location", frame=int(f))
            pb.keyframe_insert("rotation_quaternion", frame=int(f))
            pb.keyframe_insert("scale", frame=int(f))
    return rig


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bones", type=int, default=100)
    ap.add_argument("--frames", type=int, default=1000)
    args = ap.parse_args()
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, args.frames
    ours_rig = make_rig("Ours", args.bones, args.frames)
    peer_rig = make_rig("Peer", args.bones, args.frames)

    blender_session.select_pose_bones(ours_rig)
    t0 = time.perf_counter()
    result = bpy.ops.anim.rotkit_bake_screw(keys="EVERY")
    ours = time.perf_counter() - t0
    bpy.ops.object.mode_set(mode="OBJECT")
    assert result == {"FINISHED"}
    fc = ours_rig.animation_data.action.fcurves.find('pose.bones["B000"].location', index=0)
    assert len(fc.keyframe_points) == args.frames

    blender_session.select_pose_bones(peer_rig)
    t0 = time.perf_counter()
    bpy.ops.nla.bake(frame_start=1, frame_end=args.frames, only_selected=True, visual_keying=True,
                     use_current_action=True, bake_types={"POSE"})
    peer = time.perf_counter() - t0
    bpy.ops.object.mode_set(mode="OBJECT")

    out = {
        "bones": args.bones, "frames": args.frames,
        "rotkit_bake_screw_s": round(ours, 4), "nla_bake_visual_s": round(peer, 4),
        "ratio_ours_over_nla_bake": round(ours / peer, 4),
        "target": "ratio <= 0.25 and rotkit < 1 s",
        "blender": bpy.app.version_string,
    }
    path = ROOT / "out" / "bench" / "screw.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
