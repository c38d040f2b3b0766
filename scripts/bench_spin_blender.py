#!/usr/bin/env python3
"""Bake Free Spin against Blender's rigid body world (Bullet), and the bake's speed; writes
out/bench/spin_blender.json (a report, not a test) and prints tables.

Run after scripts/build: .venv/bin/python scripts/bench_spin_blender.py [--frames 10000] [--repeat 3]

1. The same body and initial spin in both (scene at 120 fps, no gravity, no damping, no
   deactivation): Blender's rigid body is given its spin by keyed animation ("Animated" on for the
   first frames, rotating at omega0; Bullet carries the kinematic body's velocity over when it turns
   dynamic), simulated by frame_set from the start (the point cache bakes as it goes) and read per
   frame (matrix_world). Ours: Bake Free Spin (exact) from the first dynamic frame, with Blender's
   pose there and the same omega0, read per frame the same way. Both are measured by one estimator:
   the body angular velocity from each frame's neighbours (a 5-point stencil on the rotation vectors
   log(q_k^-1 q_k+j), error ~ (omega h)^4), the energy 1/2 w . J w with the mesh's true inertia (and
   for Blender also with the inertia Bullet uses). Does the body flip (its intermediate axis turning
   against the initial angular momentum)? Bodies: the T-handle (Blender's Convex Hull shape, the
   default for a mesh) and a box 1 x 0.3 x 2 (Box shape: Bullet's inertia is then the true one),
   each spun about its intermediate axis with a small disturbance.
2. Bake Free Spin of --frames frames (exact; RK4 at 8 sub-steps), against a frame_set loop over the
   same frames of the baked object, and Blender's rigid body simulation of as many frames, in the same run.
"""

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "bench"
sys.path.insert(0, str(ROOT / "scripts"))
import blender_session  # noqa: E402

bpy, _addon = blender_session.start(OUT / "blender-user-spin")
import rotkit  # noqa: E402  (the extension's wheel, installed with it)

action_api = __import__(blender_session.MODULE + ".blender.action_api", fromlist=["x"])

FPS = 120
T_BOXES = (((2.0, 0.3, 0.3), (0.0, 0.0, 0.85)), ((0.3, 0.3, 1.4), (0.0, 0.0, 0.0)))
FLAT_BOX = (((1.0, 0.3, 2.0), (0.0, 0.0, 0.0)),)


def inertia_of(boxes):
    """(center of mass, tensor about it) of boxes of unit density: box formulas, parallel axes."""
    parts = [(a * b * c, np.array(ctr), a * b * c / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b]))
             for (a, b, c), ctr in boxes]
    mass = sum(p[0] for p in parts)
    com = sum(p[0] * p[1] for p in parts) / mass
    j = sum(jc + m * ((c - com) @ (c - com) * np.eye(3) - np.outer(c - com, c - com)) for m, c, jc in parts)
    return mass, com, j


def add_body(name, boxes):
    """A mesh of the boxes, its center of mass at the origin (Bullet turns bodies about the origin)."""
    import bmesh
    from mathutils import Matrix

    _, com, _ = inertia_of(boxes)
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    for size, center in boxes:
        bmesh.ops.create_cube(bm, size=1.0, matrix=Matrix.Translation(tuple(np.array(center) - com))
                              @ Matrix.Diagonal((*size, 1.0)))
    bm.to_mesh(mesh)
    bm.free()
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def select_only(ob):
    bpy.context.view_layer.update()  # (objects linked since the last update get their bases here)
    for o in bpy.context.view_layer.objects:
        o.select_set(o == ob)
    bpy.context.view_layer.objects.active = ob


def read_quats(scene, ob, frames):
    out = np.empty((len(frames), 4))
    for i, f in enumerate(frames):
        scene.frame_set(int(f))
        m = np.array(ob.matrix_world, dtype=np.float64)[:3, :3]
        out[i] = rotkit.quat_from_matrix(m / np.cbrt(np.linalg.det(m)))
    return rotkit.quat_continuity(out)


def body_omega(q, h):
    """(N-4, 3) body angular velocity at frames 2..N-3: 5-point stencil on log(q_k^-1 q_k+j)."""
    conj = rotkit.quat_conj(q[2:-2])
    r = {j: 2.0 * rotkit.quat_log(rotkit.quat_mul(conj, q[2 + j: len(q) - 2 + j]))[:, 1:] for j in (-2, -1, 1, 2)}
    return (-r[2] + 8.0 * r[1] - 8.0 * r[-1] + r[-2]) / (12.0 * h)


def energy_drift(wb, j):
    e = 0.5 * np.einsum("ni,ij,nj->n", wb, j, wb)
    return e / e[0] - 1.0


def flip(q, j, l_world):
    """The largest turn of the intermediate body axis against the initial angular momentum: the dot
    product of the two, first and smallest (1 -> -1 is a full flip)."""
    k = int(np.argsort(np.diag(j))[1])
    axis = rotkit.matrix_from_quat(q)[:, :, k]
    d = axis @ (l_world / np.linalg.norm(l_world))
    return float(d[0]), float(d.min())


def bullet_inertia(ob, mass):
    """The inertia Bullet gives a convex or mesh shape: the solid box of its bounding box (btConvexInternalShape
    computes it so), about the origin."""
    v = np.array([tuple(p.co) for p in ob.data.vertices])
    a, b, c = v.max(0) - v.min(0)
    return mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def simulate_blender(name, boxes, shape, omega0, frames):
    """Blender's rigid body world: (q per frame from the first dynamic frame, that frame, seconds)."""
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = FPS
    scene.frame_start, scene.frame_end = 1, frames
    scene.gravity = (0.0, 0.0, 0.0)
    ob = add_body(name, boxes)
    select_only(ob)
    bpy.ops.rigidbody.world_add()
    rw = scene.rigidbody_world
    rw.point_cache.frame_start, rw.point_cache.frame_end = 1, frames
    bpy.ops.rigidbody.object_add()
    rb = ob.rigid_body
    rb.collision_shape = shape
    rb.mass = float(inertia_of(boxes)[0] * 1000.0)
    rb.linear_damping = rb.angular_damping = 0.0
    rb.use_deactivation = False
    # Animated (kinematic) for frames 1-3, turning at omega0 (linear keys of the quaternion), then dynamic.
    ob.rotation_mode = "QUATERNION"
    handoff = 4
    for f in range(1, handoff + 1):
        ob.rotation_quaternion = tuple(rotkit.quat_exp(np.r_[0.0, 0.5 * omega0 * (f - 1) / FPS]))
        ob.keyframe_insert("rotation_quaternion", frame=f)
    for fc in action_api.fcurves(ob):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    rb.kinematic = True
    rb.keyframe_insert("kinematic", frame=handoff - 1)
    rb.kinematic = False
    rb.keyframe_insert("kinematic", frame=handoff)
    t0 = time.perf_counter()
    q = read_quats(scene, ob, range(1, frames + 1))
    seconds = time.perf_counter() - t0
    return q[handoff - 1:], handoff, seconds, ob


def bake_ours(name, boxes, q_start, omega0, frames, substeps=1):
    """Bake Free Spin from frame 1 with orientation q_start and omega0 (world): q per frame, seconds."""
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = FPS
    ob = add_body(name, boxes)
    ob.rotation_mode = "QUATERNION"
    ob.rotation_quaternion = tuple(q_start)
    select_only(ob)
    t0 = time.perf_counter()
    r = bpy.ops.object.rotkit_bake_free_spin(source="WORLD", angular_velocity=tuple(omega0), frame_start=1,
                                             frame_end=frames, substeps=substeps, method="EXACT")
    seconds = time.perf_counter() - t0
    assert r == {"FINISHED"}, r
    return read_quats(scene, ob, range(1, frames + 1)), seconds, ob


def compare(args):
    rows = {}
    h = 1.0 / FPS
    cases = (("T-handle", T_BOXES, "CONVEX_HULL"), ("box 1x0.3x2", FLAT_BOX, "BOX"))
    for name, boxes, shape in cases:
        mass, _, j_true = inertia_of(boxes)
        k = int(np.argsort(np.diag(j_true))[1])  # the intermediate axis
        omega0 = np.zeros(3)
        omega0[k] = 6.0
        omega0[int(np.argmin(np.diag(j_true)))] = 0.3  # the disturbance
        n = int(args.seconds * FPS)
        q_b, handoff, t_b, ob = simulate_blender(name, boxes, shape, omega0, n + handoff_frames())
        j_bullet = bullet_inertia(ob, mass) if shape != "BOX" else j_true
        q_b = q_b[: n + 1]
        q_o, _, _ = bake_ours(name, boxes, q_b[0], omega0, n + 1)
        l_world = rotkit.quat_rotate(q_b[0], j_true @ rotkit.quat_rotate(rotkit.quat_conj(q_b[0]), omega0))
        wb_b, wb_o = body_omega(q_b, h), body_omega(q_o, h)
        eb, eo = energy_drift(wb_b, j_true), energy_drift(wb_o, j_true)
        # The exact solution's own energy (no estimator) for the same start.
        qe, we = rotkit.spin_integrate(np.diag(j_true), q_b[0], omega0, h, n, "exact")
        ee = rotkit.spin_energy(np.diag(j_true), qe, we)
        rows[name] = {
            "blender_shape": shape,
            "true_moments": np.diag(j_true).tolist(),
            "bullet_moments": np.diag(j_bullet).tolist(),
            "bullet_intermediate_axis": "xyz"[int(np.argsort(np.diag(j_bullet))[1])],
            "true_intermediate_axis": "xyz"[k],
            "omega0": omega0.tolist(),
            "seconds_simulated": args.seconds,
            "blender": {
                "flip_dot_start_min": flip(q_b, j_true, l_world),
                "flips": flip(q_b, j_true, l_world)[1] < -0.5,
                "energy_drift_true_inertia_max_abs": float(np.abs(eb).max()),
                "energy_drift_true_inertia_end": float(eb[-1]),
                "energy_drift_bullet_inertia_max_abs": float(np.abs(energy_drift(wb_b, j_bullet)).max()),
                "body_omega_start": wb_b[0].tolist(),
                "body_omega_end": wb_b[-1].tolist(),
                "sim_seconds": t_b,
            },
            "ours_exact": {
                "flip_dot_start_min": flip(q_o, j_true, l_world),
                "flips": flip(q_o, j_true, l_world)[1] < -0.5,
                "energy_drift_max_abs_estimated": float(np.abs(eo).max()),
                "energy_drift_end_estimated": float(eo[-1]),
                "energy_drift_max_abs_exact_solution": float(np.abs(ee / ee[0] - 1.0).max()),
            },
        }
    return rows


def handoff_frames():
    return 4


def best(fn, repeat):
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return min(out)


def timing(args):
    n = args.frames
    omega0 = np.array([6.0, 0.0, 0.3])
    res = {"frames": n}
    for method, sub in (("EXACT", 8), ("RK4", 8)):  # (exact evaluates its closed form once a frame)
        ts = []
        for _ in range(args.repeat):
            bpy.ops.wm.read_homefile(use_empty=True)
            scene = bpy.context.scene
            scene.render.fps = FPS
            ob = add_body("T-handle", T_BOXES)
            select_only(ob)
            t0 = time.perf_counter()
            r = bpy.ops.object.rotkit_bake_free_spin(source="WORLD", angular_velocity=tuple(omega0), frame_start=1,
                                                     frame_end=n, substeps=sub, method=method)
            ts.append(time.perf_counter() - t0)
            assert r == {"FINISHED"}, r
        res[f"bake_{method.lower()}_s"] = min(ts)
    scene = bpy.context.scene

    def frame_loop():
        for f in range(1, n + 1):
            scene.frame_set(f)

    res["frame_set_loop_s"] = best(frame_loop, args.repeat)
    # Blender's rigid body world over as many frames (one run: the cache is rebuilt from the start).
    _, _, t_sim, _ = simulate_blender("T-handle", T_BOXES, "CONVEX_HULL", omega0, n)
    res["rigid_body_world_frames_s"] = t_sim
    res["bake_over_frame_set_loop"] = res["bake_exact_s"] / res["frame_set_loop_s"]
    res["bake_over_rigid_body_world"] = res["bake_exact_s"] / t_sim
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=10000)
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated time of the comparison")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    result = {"blender": bpy.app.version_string, "python": platform.python_version(), "fps": FPS,
              "compare": compare(args), "timing": timing(args)}
    path = OUT / "spin_blender.json"
    path.write_text(json.dumps(result, indent=2))
    print(f"\nBake Free Spin vs Blender's rigid body world (Blender {bpy.app.version_string}, {FPS} fps, "
          f"{args.seconds:g} s, spun about the intermediate axis with a small disturbance)")
    print(f"{'body':<12} {'who':<22} {'flips':<6} {'axis . L: start, min':<22} {'max |energy drift|':<20} "
          "intermediate axis by the inertia used")
    for name, r in result["compare"].items():
        b, o = r["blender"], r["ours_exact"]
        print(f"{name:<12} {'Blender (' + r['blender_shape'].lower() + ')':<22} {str(b['flips']):<6} "
              f"{b['flip_dot_start_min'][0]:+.3f}, {b['flip_dot_start_min'][1]:+.3f}{'':<8} "
              f"{b['energy_drift_true_inertia_max_abs']:<20.3e} {r['bullet_intermediate_axis']} (Bullet: "
              + ", ".join(f"{m:.4g}" for m in r["bullet_moments"]) + ")")
        print(f"{'':<12} {'ours (exact)':<22} {str(o['flips']):<6} "
              f"{o['flip_dot_start_min'][0]:+.3f}, {o['flip_dot_start_min'][1]:+.3f}{'':<8} "
              f"{o['energy_drift_max_abs_estimated']:<20.3e} {r['true_intermediate_axis']} (mesh: "
              + ", ".join(f"{m:.4g}" for m in r["true_moments"]) + ")")
        print(f"{'':<12} (Blender's energy with Bullet's own inertia: {b['energy_drift_bullet_inertia_max_abs']:.3e}; "
              f"ours from the exact solution itself: {o['energy_drift_max_abs_exact_solution']:.1e})")
    print("(energies from the per-frame rotations, one estimator for both, with the mesh's inertia; Bullet's inertia "
          "for a convex hull is its bounding box's, estimated here)")
    t = result["timing"]
    print(f"\nBake of {t['frames']} frames (T-handle): {t['bake_exact_s']:.3f} s exact, "
          f"{t['bake_rk4_s']:.3f} s RK4 at 8 sub-steps; frame_set over the same frames {t['frame_set_loop_s']:.3f} s "
          f"(bake / frame_set loop = {t['bake_over_frame_set_loop']:.3f}); Blender's rigid body world over "
          f"{t['frames']} frames {t['rigid_body_world_frames_s']:.3f} s (bake / rigid body = "
          f"{t['bake_over_rigid_body_world']:.3f})")
    print(f"wrote {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
    sys.stdout.flush()
    import os

    os._exit(0)  # (bpy's exit handlers: see README, "the bpy module's exit bugs")
