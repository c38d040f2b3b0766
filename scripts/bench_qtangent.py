#!/usr/bin/env python3
"""Benchmark and error table of quaternion tangent frames; writes out/bench/qtangent.json.

Run: .venv/bin/python scripts/bench_qtangent.py [--n 1000000] [--peer-n 100000] [--frames 1000000]
In one run on the same data:
  * rotkit.qtangent_encode of --n face corners (tangent, normal, sign) against a
    plain mathutils loop doing the same per corner (normal normalized, tangent
    Gram-Schmidt, Matrix((T, B, N)).transposed().to_quaternion(), the bias on w
    and the sign flip); the loop runs on the first --peer-n corners and is scaled
    linearly (it is per element). Target: at least 50x.
  * the error table of every encoding (docs/qtangent.md): over --frames random
    frames (uniform rotations, half of them mirrored) the worst angle of the
    decoded T and of the decoded N from the input frame, against the bound the
    bit budget allows, and whether the handedness survived in every frame.
  * in a child bpy process with the built extension (scripts/bench_qtangent_blender.py), on one
    mesh of --n face corners: reading Blender's tangents (calc_tangents + foreach_get of tangent,
    bitangent_sign, normal), qtangent_encode of what was read (target: within 3x of the read),
    the mathutils loop on the same data, and the Store Tangent Frames as Quaternions operator end
    to end, each as a ratio; then the error table of every precision through the `_QTANGENT`
    attribute and through Blender's bundled glTF exporter (read back with numpy).
Times are the best of --repeat rounds (the machine may be shared).
"""

import argparse
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
try:
    import rotkit
except ImportError:
    sys.path.insert(0, str(ROOT / "build" / "wheel-unpacked"))
    import rotkit

import bpy  # noqa: F401  (mathutils comes with the bpy module)
import mathutils
import numpy as np
from scipy.spatial.transform import Rotation

BIAS = rotkit.QTANGENT_BIAS
BIAS_ANGLE = 2 * math.asin(BIAS)


def best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def corners(rng, n):
    """Blender-like corner data: unit normals, tangents not quite perpendicular, signs +-1."""
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    tangents = np.cross(normals, rng.normal(size=(n, 3))) + 0.01 * rng.normal(size=(n, 3))
    signs = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    return tangents, normals, signs


def mathutils_loop(tangents, normals, signs):
    """The same encoding per corner with mathutils, as a plain Python add-on would write it."""
    Vector, Matrix = mathutils.Vector, mathutils.Matrix
    out = []
    for t, n, s in zip(tangents.tolist(), normals.tolist(), signs.tolist(), strict=True):
        N = Vector(n).normalized()
        T = Vector(t)
        T = (T - N * N.dot(T)).normalized()
        B = N.cross(T)
        q = Matrix((T, B, N)).transposed().to_quaternion()
        if q.w < 0:
            q.negate()
        if q.w < BIAS:
            k = math.sqrt((1 - BIAS * BIAS) / (q.x * q.x + q.y * q.y + q.z * q.z))
            q = mathutils.Quaternion((BIAS, q.x * k, q.y * k, q.z * k))
        if s < 0:
            q.negate()
        out.append(tuple(q))
    return np.array(out)


def angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("ij,ij->i", a, b))


def quantization_bounds():
    """The worst angle of T and N each format allows from the frame of the encoded q (derivations:
    docs/qtangent.md); the octahedral pair has no QTangent step, so its bound is the whole one."""
    e3 = 1 / (1023 * math.sqrt(2))
    r = math.sqrt(0.75) + math.sqrt(3) * e3
    b = {
        "float64 (encode only)": 0.0,
        "int16": 2 * math.asin(1 / 32767),
        "rgba8": 2 * math.asin(2 / 255),
        "smallest3_1010102": BIAS_ANGLE + 2 * math.sqrt(3) * e3 / math.sqrt(1 - r * r),  # + the bias again
    }
    for bits in (15, 10, 8):
        b[f"octahedral {bits}"] = math.asin(3 * math.sqrt(2) / (2**bits - 1))
    return b


def bounds():
    """... and from the input frame: plus the bias of the encoding (QTangent formats)."""
    return {k: v + (0.0 if k.startswith("octahedral") else BIAS_ANGLE) for k, v in quantization_bounds().items()}


BUDGET = {
    "float64 (encode only)": (256, "sign of w"),
    "int16": (64, "sign of w"),
    "rgba8": (32, "sign of w"),
    "smallest3_1010102": (32, "none (a separate sign)"),
    "octahedral 15": (61, "bit 15 of the last word"),
    "octahedral 10": (41, "bit 15 of the last word"),
    "octahedral 8": (33, "bit 15 of the last word"),
}


def error_table(rng, n):
    R = Rotation.random(n, random_state=rng).as_matrix()
    t, nn, s = R[:, :, 0], R[:, :, 2], np.where(rng.random(n) < 0.5, -1.0, 1.0)
    q = rotkit.qtangent_encode(t, nn, s)
    t_enc, n_enc, _ = rotkit.qtangent_decode(q)  # the frame of the encoded q, before quantization
    decoded = {"float64 (encode only)": rotkit.qtangent_decode(q)}
    for fmt in ("int16", "rgba8", "smallest3_1010102"):
        codes = rotkit.qtangent_quantize(q, fmt)
        # smallest three cannot store the handedness: it is handed in from outside
        back = rotkit.qtangent_dequantize(codes, fmt, s if fmt == "smallest3_1010102" else None)
        decoded[fmt] = rotkit.qtangent_decode(back)
    for bits in (15, 10, 8):
        decoded[f"octahedral {bits}"] = rotkit.octahedral_decode(rotkit.octahedral_encode(t, nn, s, bits), bits)
    b, bq = bounds(), quantization_bounds()
    rows = []
    for name, (tt, nd, ss) in decoded.items():
        wt, wn = float(angle(tt, t).max()), float(angle(nd, nn).max())
        ref_t, ref_n = (t, nn) if name.startswith("octahedral") else (t_enc, n_enc)
        wq = max(float(angle(tt, ref_t).max()), float(angle(nd, ref_n).max()))
        bits, carrier = BUDGET[name]
        rows.append(
            {
                "encoding": name,
                "bits": bits,
                "handedness": carrier,
                "handedness_kept_in_all_frames": bool(np.array_equal(ss, s)),
                "bound_rad": b[name],
                "worst_T_rad": wt,
                "worst_N_rad": wn,
                "worst_over_bound": max(wt, wn) / b[name],
                "quantization_bound_rad": bq[name],
                "worst_from_encoded_rad": wq,
                "max_abs_T_dot_N": float(np.abs(np.einsum("ij,ij->i", tt, nd)).max()),
            }
        )
    return rows


def blender_part(n, peer_n, repeat):
    """scripts/bench_qtangent_blender.py in a child bpy process with the extension installed."""
    zips = sorted((ROOT / "dist").glob("rotation_toolkit-*.zip"))
    if not zips:
        return {"skipped": "no dist/rotation_toolkit-*.zip (run scripts/build)"}
    with tempfile.TemporaryDirectory(prefix="rotkit-bench-user-") as user:
        out = pathlib.Path(user) / "result.json"
        env = dict(os.environ, BLENDER_USER_RESOURCES=user)
        proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "bench_qtangent_blender.py"), str(zips[-1]),
                               str(n), str(peer_n), str(repeat), str(out)], env=env, capture_output=True, text=True,
                              timeout=1800, stdin=subprocess.DEVNULL)
        if proc.returncode or not out.is_file():
            return {"failed": proc.stderr[-3000:] + proc.stdout[-2000:]}
        return json.loads(out.read_text())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000, help="corners to encode")
    ap.add_argument("--peer-n", type=int, default=100_000, help="corners for the mathutils loop (scaled to --n)")
    ap.add_argument("--frames", type=int, default=1_000_000, help="random frames for the error table")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=str(ROOT / "out" / "bench" / "qtangent.json"))
    args = ap.parse_args()
    rng = np.random.default_rng(22)

    t, n, s = corners(rng, args.n)
    ours_s, q = best(lambda: rotkit.qtangent_encode(t, n, s), args.repeat)
    m = min(args.peer_n, args.n)
    peer_s, q_peer = best(lambda: mathutils_loop(t[:m], n[:m], s[:m]), 1)
    peer_scaled = peer_s * args.n / m
    agree = float(np.abs(q[:m] - q_peer).max())  # mathutils computes in float32
    quant = {}
    for fmt in ("int16", "rgba8", "smallest3_1010102"):
        dt, codes = best(lambda fmt=fmt: rotkit.qtangent_quantize(q, fmt), args.repeat)
        signs = s if fmt == "smallest3_1010102" else None
        dt2, _ = best(lambda fmt=fmt, codes=codes, signs=signs: rotkit.qtangent_dequantize(codes, fmt, signs), 1)
        quant[fmt] = {"quantize_s": round(dt, 4), "dequantize_s": round(dt2, 4)}
    dec_s, _ = best(lambda: rotkit.qtangent_decode(q), args.repeat)

    table = error_table(rng, args.frames)
    blender = blender_part(args.n, args.peer_n, args.repeat)
    out = {
        "machine": platform.platform(),
        "corners": args.n,
        "rotkit_qtangent_encode_s": round(ours_s, 4),
        "rotkit_qtangent_decode_s": round(dec_s, 4),
        f"mathutils_loop_s (scaled from {m} corners)": round(peer_scaled, 3),
        "speedup_vs_mathutils_loop": round(peer_scaled / ours_s, 1),
        "target": ">= 50x a mathutils loop",
        "max_abs_diff_vs_mathutils": agree,
        "quantizers": quant,
        "error_table_frames": args.frames,
        "error_table": table,
        "blender": blender,
    }
    path = pathlib.Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")

    print(f"qtangent_encode, {args.n} corners: {ours_s * 1e3:.1f} ms; mathutils loop {peer_scaled:.2f} s "
          f"(scaled from {m}): {peer_scaled / ours_s:.0f}x; max |diff| {agree:.1e}")
    print(f"\nError table over {args.frames} random frames (half mirrored), angles in rad:\n")
    print("| encoding | bits | handedness | kept | bound | worst T | worst N | worst / bound"
          " | quantization bound | worst from encoded q | max abs T.N |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in table:
        kept = "yes" if r["handedness_kept_in_all_frames"] else "NO"
        print(f"| {r['encoding']} | {r['bits']} | {r['handedness']} | {kept} | {r['bound_rad']:.3e}"
              f" | {r['worst_T_rad']:.3e} | {r['worst_N_rad']:.3e} | {r['worst_over_bound']:.2f}"
              f" | {r['quantization_bound_rad']:.3e} | {r['worst_from_encoded_rad']:.3e}"
              f" | {r['max_abs_T_dot_N']:.1e} |")
    sp = blender.get("speed")
    if sp:
        peer = next(v for k, v in sp.items() if k.startswith("mathutils_loop_s"))
        print(f"\nIn Blender {blender['blender']}, one mesh of {sp['corners']} corners ({sp['mirrored_corners']} "
              "mirrored), best of the rounds:\n")
        print("| step | seconds | ratio |")
        print("|---|---|---|")
        print(f"| read Blender's tangents (calc_tangents + foreach_get) | {sp['read_blender_tangents_s']:.4f} | 1 |")
        print(f"| rotkit.qtangent_encode of them | {sp['rotkit_qtangent_encode_s']:.4f} | "
              f"{sp['encode_over_read']:.3f} of the read (target <= 3) |")
        print(f"| mathutils loop, same encoding | {peer:.3f} | encode {sp['encode_vs_mathutils_speedup']:.0f}x "
              "faster (target >= 50x) |")
        print(f"| Store Tangent Frames as Quaternions, end to end | {sp['store_operator_s']:.4f} | "
              f"{sp['store_operator_over_read']:.2f} of the read |")
        print("\nThrough the attribute and glTF (UV sphere 64 x 32, mirrored half), worst angles in rad:\n")
        print("| precision | attribute | corners / glTF vertices | attribute T | attribute N | glTF = attribute "
              "| glTF T vs TANGENT | glTF N vs NORMAL | handedness kept |")
        print("|---|---|---|---|---|---|---|---|---|")
        for r in blender["through_attribute_and_gltf"]:
            kept = "yes" if r["attribute_handedness_kept"] and r["gltf_handedness_kept"] else "NO"
            print(f"| {r['precision']} | {r['attribute_type']} | {r['corners']} / {r['gltf_vertices']} "
                  f"| {r['attribute_worst_T_rad']:.3e} | {r['attribute_worst_N_rad']:.3e} "
                  f"| {'bit for bit' if r['gltf_attribute_bit_exact'] else 'NO'} "
                  f"| {r['gltf_worst_T_rad_vs_exporter_TANGENT']:.3e} | {r['gltf_worst_N_rad_vs_exporter_NORMAL']:.3e} "
                  f"| {kept} |")
        print("(attribute: vs Blender's calc_tangents per corner; glTF: the exported _QTANGENT decoded vs the "
              "exporter's own TANGENT / NORMAL, which it rounds to 4 decimals)")
    else:
        print(f"\nBlender part: {blender}")
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
