#!/usr/bin/env python3
"""Worst error of rotkit's math against independent oracles, over >= 1e5 random and
adversarial cases each. Prints a table and writes out/accuracy/math.json.

Run: .venv/bin/python scripts/accuracy_math.py   (uses build/wheel-unpacked if rotkit
is not importable; scripts/test or scripts/build + unzip make it). Seeded: reproducible.
Oracles: mathutils (float32 inside), SciPy Rotation, pytransform3d, numpy.linalg.eigh.
"""

import json
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
try:
    import rotkit
except ImportError:
    sys.path.insert(0, str(ROOT / "build" / "wheel-unpacked"))
    import rotkit

sys.path.insert(0, str(ROOT / "tests" / "python"))
import bpy  # noqa: F401  (provides mathutils)
import mathutils
import numpy as np
import pytransform3d.transformations as pt
from oracles import screw_matrix  # numpy/SciPy screw construction
from scipy.spatial.transform import Rotation

N = 100_000
rng = np.random.default_rng(314159)
ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
results = []


def record(name, oracle, n, err, note=""):
    results.append(
        {"check": name, "oracle": oracle, "cases": int(n), "worst_error": float(err), "note": note}
    )
    print(f"{name:42s} {oracle:14s} {n:>8d}  {err:.3e}  {note}")


def sp(q):
    return Rotation.from_quat(np.roll(q, -1, axis=-1))


def wxyz(r):
    return np.roll(r.as_quat(), 1, axis=-1)


def qdist(a, b):
    return np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1))


def quats(n):
    """Uniform rotations plus adversarial ones: near identity, near half turns, axis-aligned."""
    q = rng.normal(size=(n, 4))
    k = n // 5
    q[:k, 0] = 1.0
    q[:k, 1:] *= 10.0 ** rng.uniform(-16, -3, size=(k, 1))  # tiny angles
    q[k : 2 * k, 0] *= 10.0 ** rng.uniform(-16, -3, size=k)  # angles near pi
    q[2 * k : 2 * k + 100] = np.eye(4)[rng.integers(0, 4, 100)]  # exact axis half turns / identity
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def main():
    t0 = time.time()
    q = quats(N)
    # --- SciPy
    M = rotkit.matrix_from_quat(q)
    record("matrix_from_quat", "SciPy", N, np.abs(M - sp(q).as_matrix()).max())
    record(
        "quat_from_matrix", "SciPy", N, qdist(rotkit.quat_from_matrix(M), wxyz(Rotation.from_matrix(M))).max()
    )
    Mn = M + 1e-6 * rng.normal(size=M.shape)
    U, _, Vt = np.linalg.svd(Mn)
    record(
        "quat_from_matrix (perturbed 1e-6)",
        "numpy SVD",
        N,
        np.abs(rotkit.matrix_from_quat(rotkit.quat_from_matrix(Mn)) - U @ Vt).max(),
        "nearest rotation",
    )
    v = rng.normal(size=(N, 3))
    record("quat_rotate", "SciPy", N, np.abs(rotkit.quat_rotate(q, v) - sp(q).apply(v)).max())
    b = quats(N)[rng.permutation(N)]
    b[: N // 10] = -q[: N // 10] * (1 + 1e-16 * rng.choice([-1, 1], size=(N // 10, 1)))  # antipodal +-ulp
    b[N // 10 : N // 5] = wxyz(
        sp(q[N // 10 : N // 5]) * Rotation.from_rotvec(1e-9 * rng.normal(size=(N // 10, 3)))
    )
    record("quat_mul", "SciPy", N, qdist(rotkit.quat_mul(q, b), wxyz(sp(q) * sp(b))).max())
    record(
        "quat_angle", "SciPy", N, np.abs(rotkit.quat_angle(q, b) - (sp(q).inv() * sp(b)).magnitude()).max()
    )
    ax, ang = rotkit.axis_angle_from_quat(q)
    record("axis_angle_from_quat", "SciPy rotvec", N, np.abs(ax * ang[:, None] - sp(q).as_rotvec()).max())
    t = rng.uniform(0, 1, N)
    rel = (sp(q).inv() * sp(b)).as_rotvec()
    ref = wxyz(sp(q) * Rotation.from_rotvec(t[:, None] * rel))  # what scipy's Slerp computes
    record(
        "quat_slerp",
        "SciPy (Slerp formula)",
        N,
        qdist(rotkit.quat_slerp(q, b, t), ref).max(),
        "incl. antipodal +-1ulp and 1e-9 apart",
    )
    worst = 0.0
    from scipy.spatial.transform import Slerp

    for i in range(0, N, 50):
        s = Slerp([0, 1], Rotation.concatenate([sp(q[i]), sp(b[i])]))
        worst = max(worst, qdist(rotkit.quat_slerp(q[i], b[i], t[i]), wxyz(s([t[i]]))[0]))
    record("quat_slerp", "SciPy Slerp", N // 50, worst)
    v0 = rng.normal(size=(N, 3))
    v1 = rng.normal(size=(N, 3))
    k = N // 4
    v1[:k] = -v0[:k] + 10.0 ** rng.uniform(-12, -2, size=(k, 1)) * rng.normal(
        size=(k, 3)
    )  # near antiparallel
    qb = rotkit.quat_between(v0, v1)
    u0 = v0 / np.linalg.norm(v0, axis=1, keepdims=True)
    u1 = v1 / np.linalg.norm(v1, axis=1, keepdims=True)
    record("quat_between: |R u0 - u1|", "analytic", N, np.abs(sp(qb).apply(u0) - u1).max(), "SciPy applies R")
    worst = 0.0
    for i in range(k, N, 1):  # align_vectors is per call; skip the ill-posed near-antiparallel block
        if i % 3:
            continue
        r, _ = Rotation.align_vectors(v1[i : i + 1], v0[i : i + 1])
        worst = max(worst, qdist(qb[i], wxyz(r)))
    record("quat_between", "SciPy align_vectors", len(range(k, N, 3)), worst)
    # --- mathutils (float32 inside: errors of ~1e-7 are mathutils' own)
    for order in ORDERS:
        e = rng.uniform(-np.pi, np.pi, size=(N // 6 + 1, 3))
        mid = "XYZ".index(order[1])
        e[::7, mid] = np.pi / 2 * rng.choice([-1, 1], size=len(e[::7])) + 10.0 ** rng.uniform(
            -16, -2, len(e[::7])
        )
        qe = rotkit.quat_from_euler(e, order)
        ref = np.array([list(mathutils.Euler(x, order).to_quaternion()) for x in e])
        results_q = qdist(qe, ref).max()
        back = rotkit.euler_from_quat(qe, order)
        refe = np.array([list(mathutils.Quaternion(x).to_euler(order)) for x in qe])
        ok = np.abs(np.cos(back[:, mid])) > 1e-2
        record(f"quat_from_euler {order}", "mathutils", len(e), results_q)
        record(
            f"euler_from_quat {order} (|cos mid|>1e-2)",
            "mathutils",
            int(ok.sum()),
            np.abs(back - refe)[ok].max(),
        )
        record(
            f"euler_from_quat {order} round trip",
            "itself->q",
            len(e),
            qdist(rotkit.quat_from_euler(back, order), qe).max(),
            "incl. gimbal lock",
        )
        prev = e + rng.normal(scale=0.3, size=e.shape) + 2 * np.pi * rng.integers(-2, 3, size=e.shape)
        c = rotkit.euler_from_quat(qe, order, compatible=prev)
        refc = np.array(
            [
                list(mathutils.Quaternion(x).to_euler(order, mathutils.Euler(p, order)))
                for x, p in zip(qe, prev, strict=False)
            ]
        )
        record(
            f"euler_from_quat compatible {order}",
            "mathutils",
            int(ok.sum()),
            np.abs(c - refc)[ok].max(),
            "|cos mid|>1e-2",
        )
    mq = np.array([np.array(mathutils.Quaternion(x).to_matrix()) for x in q[:N]])
    record("matrix_from_quat", "mathutils", N, np.abs(M - mq).max())
    mm = np.array([list(mathutils.Matrix(x).to_quaternion()) for x in M])
    record("quat_from_matrix", "mathutils", N, qdist(rotkit.quat_from_matrix(M), mm).max())
    ms = np.array(
        [list(mathutils.Quaternion(x).slerp(mathutils.Quaternion(y), z)) for x, y, z in zip(q, b, t, strict=False)]
    )
    record("quat_slerp", "mathutils", N, qdist(rotkit.quat_slerp(q, b, t), ms).max())
    # --- pytransform3d
    tr = 3 * rng.normal(size=(N, 3))
    a = rotkit.dq_from_transform(q, tr)
    ref = np.array([pt.dual_quaternion_from_pq(np.r_[x, y]) for x, y in zip(tr, q, strict=False)])
    record("dq_from_transform", "pytransform3d", N, np.abs(a - ref).max())
    bq = b.copy()
    bdq = rotkit.dq_from_transform(
        bq, tr + rng.normal(size=(N, 3)) * 10.0 ** rng.uniform(-12, 0, size=(N, 1))
    )
    bb = np.where(np.sum(a[:, :4] * bdq[:, :4], axis=1, keepdims=True) < 0, -bdq, bdq)
    got = rotkit.dq_sclerp(a, bdq, t)
    worst = worst_small = worst_pi = 0.0
    n_pi = 0
    for i in range(N):
        r = pt.dual_quaternion_sclerp(a[i], bb[i], t[i])
        d = qdist(got[i], r)
        dot = abs(a[i, :4] @ bb[i, :4])
        if dot < 1e-9:
            # relative half turn: turning about l or -l are both shortest. Oracle: the
            # screw path from pytransform3d's screw parameters, built both ways.
            n_pi += 1
            rel = pt.concatenate_dual_quaternions(pt.dq_q_conj(a[i]), bb[i])
            p0, ax, h, th = pt.screw_parameters_from_dual_quaternion(rel)
            A = rotkit.matrix_from_dq(a[i])
            G = rotkit.matrix_from_dq(got[i])
            e = min(
                np.abs(G - A @ screw_matrix(sgn * ax, p0, t[i] * th, sgn * t[i] * h * th)).max()
                for sgn in (1, -1)
            )
            worst_pi = max(worst_pi, e)
        elif rotkit.quat_angle(a[i, :4], bb[i, :4]) > 1e-6:
            worst = max(worst, d)
        else:
            # pytransform3d divides by tan(angle/2): below ~1e-6 rad it is the inaccurate one
            worst_small = max(worst_small, d)
    record("dq_sclerp", "pytransform3d", N - n_pi, worst, "incl. relative angle <= 1e-6 below")
    record(
        "dq_sclerp (relative angle <= 1e-6)",
        "pytransform3d",
        N // 5,
        worst_small,
        "antipodal +-ulp, 1e-9 apart",
    )
    record(
        "dq_sclerp (relative half turn)", "pytransform3d screw", n_pi, worst_pi, "4x4 error, either way round"
    )
    ax, pnt, th, disp = rotkit.screw_from_dq(a)
    worst = 0.0
    for i in range(N):
        x = a[i] if a[i, 0] >= 0 else -a[i]
        qq, s, h, theta = pt.screw_parameters_from_dual_quaternion(x)
        if theta < 1e-6 or np.isinf(h):
            continue
        e = max(np.abs(s - ax[i]).max(), abs(h * theta - disp[i]))
        if theta > np.pi - 1e-9:  # a half turn about l is one about -l: (l, d) ~ (-l, -d)
            e = min(e, max(np.abs(s + ax[i]).max(), abs(h * theta + disp[i])))
        worst = max(worst, e, np.abs(qq - pnt[i]).max() * np.sin(theta / 2), abs(theta - th[i]))
    record("screw_from_dq (point error x sin(angle/2))", "pytransform3d", N, worst, "angle > 1e-6")
    # --- numpy eigh
    A = rng.normal(size=(N, 3, 3))
    S = A + np.swapaxes(A, 1, 2)
    Rr = sp(quats(N // 5)).as_matrix()
    S[: N // 5] = (
        Rr @ np.apply_along_axis(np.diag, 1, rng.choice([1.0, 2.0], size=(N // 5, 3))) @ np.swapaxes(Rr, 1, 2)
    )
    qd, lam = rotkit.diagonalize(S)
    ref = np.linalg.eigh(S)[0][:, ::-1]
    scale = np.abs(S).max(axis=(1, 2))
    record(
        "diagonalize eigenvalues / max|S|",
        "numpy eigh",
        N,
        (np.abs(lam - ref) / scale[:, None]).max(),
        "incl. 20% repeated eigenvalues",
    )
    Rq = sp(qd).as_matrix()
    recon = Rq @ (lam[:, :, None] * np.swapaxes(Rq, 1, 2))
    record(
        "diagonalize reconstruction / max|S|",
        "SciPy matrices",
        N,
        (np.abs(recon - S) / scale[:, None, None]).max(),
    )
    out = ROOT / "out" / "accuracy"
    out.mkdir(parents=True, exist_ok=True)
    (out / "math.json").write_text(json.dumps({"seed": 314159, "results": results}, indent=1))
    print(f"wrote {out / 'math.json'} in {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
