#!/usr/bin/env python3
"""Benchmark of the rotation math core; writes out/bench/math.json (a report, not a test).

Run from anywhere: .venv/bin/python scripts/bench_math.py [--n 1000000] [--peer-n 10000]
It imports rotkit (or the built wheel in build/wheel-unpacked), builds the C++ loop
executable with -DROTKIT_BUILD_BENCH=ON into build/bench if needed, and in one run on
the same data times:
  * dq_sclerp and dq_blend against pytransform3d (per element on a subset, and its
    vectorized trajectories.dual_quaternions_sclerp on the full batch); pytransform3d
    has no DLB, so dq_blend is compared with a vectorized numpy DLB,
  * diagonalize against numpy.linalg.eigh on the same batch of symmetric 3x3,
  * the Python batch path against a plain C++ loop over the same core functions.
Times are the best of --repeat interleaved rounds (the machine may be shared);
throughput in million elements per second.
"""

import argparse
import json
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

import numpy as np
import pytransform3d.trajectories as ptr
import pytransform3d.transformations as pt


def best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bench_exe():
    build = ROOT / "build" / "bench"
    exe = build / "native" / "bench" / "rotkit_bench"
    venv = ROOT / ".venv" / "bin"
    cmake = str(venv / "cmake") if (venv / "cmake").exists() else "cmake"
    ninja = venv / "ninja"
    gen = ["-G", "Ninja", f"-DCMAKE_MAKE_PROGRAM={ninja}"] if ninja.exists() else []
    subprocess.run(
        [
            cmake,
            "-S",
            str(ROOT),
            "-B",
            str(build),
            *gen,
            "-DCMAKE_BUILD_TYPE=Release",
            "-DROTKIT_BUILD_BENCH=ON",
            "-DROTKIT_BUILD_PYTHON=OFF",
            "-DROTKIT_BUILD_TESTS=OFF",
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    subprocess.run(
        [cmake, "--build", str(build), "--target", "rotkit_bench"], check=True, stdout=subprocess.DEVNULL
    )
    return exe


def dlb_numpy(dqs, w):
    """Vectorized DLB in numpy (pivot = largest weight, full normalization)."""
    n = dqs.shape[0]
    pivot = dqs[np.arange(n), np.argmax(w, axis=1)]
    sign = np.where(np.einsum("nkj,nj->nk", dqs[..., :4], pivot[:, :4]) < 0, -1.0, 1.0)
    unit = dqs / np.linalg.norm(dqs[..., :4], axis=-1, keepdims=True)
    b = np.einsum("nk,nkj->nj", sign * w, unit)
    norm = np.linalg.norm(b[:, :4], axis=1, keepdims=True)
    r, d = b[:, :4] / norm, b[:, 4:] / norm
    return np.concatenate([r, d - np.sum(r * d, axis=1, keepdims=True) * r], axis=1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--peer-n", type=int, default=10_000, help="subset for per-element pytransform3d calls")
    ap.add_argument("--k", type=int, default=4, help="transforms per blend")
    ap.add_argument("--repeat", type=int, default=5, help="interleaved rounds; best of each")
    args = ap.parse_args()
    n, k, m = args.n, args.k, args.peer_n
    rng = np.random.default_rng(1)

    def rand_dq(count):
        q = rng.normal(size=(count, 4))
        return rotkit.dq_from_transform(
            q / np.linalg.norm(q, axis=1, keepdims=True), 3 * rng.normal(size=(count, 3))
        )

    a, b = rand_dq(n), rand_dq(n)
    t = rng.uniform(0, 1, n)
    dqs = rand_dq(n * k).reshape(n, k, 8)
    w = rng.dirichlet(np.ones(k), size=n)
    A = rng.normal(size=(n, 3, 3))
    S = A + np.swapaxes(A, 1, 2)
    res = {
        "n": n,
        "k": k,
        "peer_subset": m,
        "repeat": args.repeat,
        "machine": platform.machine(),
        "python": platform.python_version(),
        "cpu_count": os.cpu_count(),
    }

    qa, qb = np.ascontiguousarray(a[:, :4]), np.ascontiguousarray(b[:, :4])
    calls = {
        "dq_sclerp": lambda: rotkit.dq_sclerp(a, b, t),
        "quat_slerp": lambda: rotkit.quat_slerp(qa, qb, t),
        "dq_blend": lambda: rotkit.dq_blend(dqs, w),
        "diagonalize": lambda: rotkit.diagonalize(S),
    }
    exe = bench_exe()
    # The machine may be shared: interleave the Python batch path, the plain C++
    # loop and numpy's eigh round by round, and keep the best time of each.
    rk = dict.fromkeys(calls, float("inf"))
    cpp = dict.fromkeys(calls, float("inf"))
    eigh = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        for name, arr in {"a": a, "b": b, "t": t, "dqs": dqs, "w": w, "S": S}.items():
            np.ascontiguousarray(arr, dtype=np.float64).tofile(os.path.join(tmp, f"{name}.f64"))
        for _ in range(args.repeat):
            for key, fn in calls.items():
                rk[key] = min(rk[key], best(fn, 1))
            out = subprocess.run(
                [str(exe), tmp, str(n), str(k), "1"], check=True, capture_output=True, text=True
            )
            cpp = {key: min(cpp[key], json.loads(out.stdout)[key]) for key in calls}
            eigh = min(eigh, best(lambda: np.linalg.eigh(S), 1))

    # peers
    bb = np.where(
        np.sum(a[:, :4] * b[:, :4], axis=1, keepdims=True) < 0, -b, b
    )  # short path for pytransform3d

    def pt_loop():
        for i in range(m):
            pt.dual_quaternion_sclerp(a[i], bb[i], t[i])

    peer = {
        "pytransform3d.dual_quaternion_sclerp per element (subset)": best(pt_loop, 1) / m,
        "pytransform3d.trajectories.dual_quaternions_sclerp batch": best(
            lambda: ptr.dual_quaternions_sclerp(a, bb, t), 1
        )
        / n,
        "numpy DLB (vectorized; pytransform3d has no DLB)": best(lambda: dlb_numpy(dqs, w), args.repeat) / n,
        "numpy.linalg.eigh": eigh / n,
    }
    per = {key: v / n for key, v in rk.items()}
    res["rotkit_seconds_per_element"] = per
    res["rotkit_million_per_second"] = {key: 1e-6 / v for key, v in per.items()}
    res["cpp_loop_seconds_per_element"] = {key: cpp[key] / n for key in rk}
    res["peer_seconds_per_element"] = peer
    res["ratios"] = {
        "dq_sclerp speedup vs pytransform3d per element (target >= 100)": peer[
            "pytransform3d.dual_quaternion_sclerp per element (subset)"
        ]
        / per["dq_sclerp"],
        "dq_sclerp speedup vs pytransform3d vectorized batch": peer[
            "pytransform3d.trajectories.dual_quaternions_sclerp batch"
        ]
        / per["dq_sclerp"],
        "dq_blend speedup vs numpy DLB": peer["numpy DLB (vectorized; pytransform3d has no DLB)"]
        / per["dq_blend"],
        "diagonalize speedup vs numpy.linalg.eigh (target >= 2)": peer["numpy.linalg.eigh"]
        / per["diagonalize"],
        **{f"{key}: Python batch / plain C++ loop (target <= 1.5)": rk[key] / cpp[key] for key in rk},
    }
    dest = ROOT / "out" / "bench"
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "math.json").write_text(json.dumps(res, indent=1))
    for key, v in res["rotkit_million_per_second"].items():
        print(
            f"rotkit {key:12s} {v:8.2f} M/s   (C++ loop {1e-6 / res['cpp_loop_seconds_per_element'][key]:8.2f} M/s)"
        )
    for key, v in res["ratios"].items():
        print(f"{v:10.2f}  {key}")
    print(f"wrote {dest / 'math.json'}")


if __name__ == "__main__":
    main()
