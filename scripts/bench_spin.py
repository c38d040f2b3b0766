#!/usr/bin/env python3
"""Benchmark of rotkit.spin_integrate; writes out/bench/spin.json (a report, not a test).

Run from anywhere: .venv/bin/python scripts/bench_spin.py [--repeat 3] [--bodies 10000] [--steps 1000]
It imports rotkit (or the built wheel in build/wheel-unpacked) and in one run times:
  * 'exact' against SciPy solve_ivp (DOP853) reaching the same accuracy over 10 s
    of simulated spin (1001 samples, one body at a time, several bodies): DOP853's
    rtol is the loosest of 1e-6 ... 1e-13 whose worst error against 'exact'
    (quaternion components up to sign, and omega / |omega0|) is within --target;
    'exact''s own error bound is its distance to DOP853 at rtol 1e-13 (both reported);
  * --bodies x --steps in one call, for each method;
  * the energy and |L| drift over 10 s of the four methods at a few dt.
Times are the best of --repeat interleaved rounds (the machine may be shared).
"""

import argparse
import json
import pathlib
import platform
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
try:
    import rotkit
except ImportError:
    sys.path.insert(0, str(ROOT / "build" / "wheel-unpacked"))
    import rotkit

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

METHODS = ["euler", "rk4", "implicit", "exact"]


def hamilton(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def rot(q):
    return Rotation.from_quat(np.roll(q, -1, axis=-1))


def dop853(moments, q0, w0_world, times, rtol):
    """(q, omega_world) at times: Euler's equations (body) + dq/dt = 1/2 q (0, w)."""
    wb0 = rot(q0).inv().apply(w0_world)

    def f(t, y):
        w, q = y[:3], y[3:]
        return np.r_[np.cross(moments * w, w) / moments, 0.5 * hamilton(q, np.r_[0.0, w])]

    sol = solve_ivp(f, (0.0, times[-1]), np.r_[wb0, q0], method="DOP853", rtol=rtol, atol=rtol * 1e-2, t_eval=times)
    q = sol.y[3:].T / np.linalg.norm(sol.y[3:].T, axis=-1, keepdims=True)
    return q, rot(q).apply(sol.y[:3].T)


def error(q, w, q_ref, w_ref, w0):
    dq = np.minimum(np.abs(q - q_ref).max(-1), np.abs(q + q_ref).max(-1)).max()
    return float(max(dq, np.abs(w - w_ref).max() / np.linalg.norm(w0)))


def best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bodies(n, seed):
    rng = np.random.default_rng(seed)
    moments = rng.uniform(1.0, 2.0, (n, 3))
    q = rng.normal(size=(n, 4))
    return moments, q / np.linalg.norm(q, axis=-1, keepdims=True), rng.normal(scale=1.5, size=(n, 3))


def versus_dop853(args):
    moments, q0, w0 = bodies(args.oracle_bodies, 7)
    # The T-handle next to its intermediate axis (the Dzhanibekov flip) too.
    moments = np.vstack([moments, [1.0, 2.6, 3.2]])
    q0 = np.vstack([q0, [1.0, 0.0, 0.0, 0.0]])
    w0 = np.vstack([w0, [1e-2, 10.0, 1e-2]])
    times = np.linspace(0.0, 10.0, 1001)
    rtols = [10.0**-e for e in range(6, 14)]
    rows = []
    for i in range(len(moments)):
        q, w = rotkit.spin_integrate(moments[i], q0[i], w0[i], 0.01, 1000, "exact")
        tight = dop853(moments[i], q0[i], w0[i], times, 1e-13)
        errs = {r: error(*dop853(moments[i], q0[i], w0[i], times, r), q, w, w0[i]) for r in rtols}
        # The loosest rtol within the target; where none is (next to the separatrix
        # the flow amplifies DOP853's own error), the rtol of its smallest error.
        rtol = next((r for r in rtols if errs[r] <= args.target), min(rtols, key=lambda r: errs[r]))
        t_exact = best(lambda i=i: rotkit.spin_integrate(moments[i], q0[i], w0[i], 0.01, 1000, "exact"), args.repeat)
        t_dop = best(lambda i=i, r=rtol: dop853(moments[i], q0[i], w0[i], times, r), args.repeat)
        t_exact_end = best(lambda i=i: rotkit.spin_integrate(moments[i], q0[i], w0[i], 10.0, 1, "exact"), args.repeat)
        rows.append(
            dict(
                moments=moments[i].tolist(),
                omega0=w0[i].tolist(),
                exact_error_vs_tight_dop853=error(q, w, *tight, w0[i]),
                dop853_rtol=rtol,
                dop853_error_vs_exact=errs[rtol],
                dop853_reached_target=errs[rtol] <= args.target,
                dop853_s=t_dop,
                exact_1001_samples_s=t_exact,
                exact_final_state_only_s=t_exact_end,
                ratio=t_dop / t_exact,
            )
        )
    ratios = [r["ratio"] for r in rows]
    return dict(
        target=args.target,
        samples=1001,
        simulated_s=10.0,
        bodies=rows,
        ratio_min=min(ratios),
        ratio_median=float(np.median(ratios)),
    )


def many_bodies(args):
    moments, q0, w0 = bodies(args.bodies, 11)
    out = {}
    for m in METHODS:

        def run(m=m):
            q, w = rotkit.spin_integrate(moments, q0, w0, 1e-3, args.steps, m)
            del q, w

        t = best(run, max(1, args.repeat - 1))
        out[m] = dict(seconds=t, samples_per_s=args.bodies * args.steps / t)
    return dict(bodies=args.bodies, steps=args.steps, dt=1e-3, methods=out)


def drift():
    cases = {
        "generic (1, 2, 3), omega (0.5, 0.5, 0.5)": ([1.0, 2.0, 3.0], [0.5, 0.5, 0.5]),
        "T-handle (1, 2.6, 3.2), omega (0.01, 10, 0.01)": ([1.0, 2.6, 3.2], [1e-2, 10.0, 1e-2]),
    }
    out = {}
    for name, (moments, w0) in cases.items():
        rows = {}
        for dt in [1e-3, 1e-2, 1e-1]:
            n = round(10.0 / dt)
            for m in METHODS:
                q, w = rotkit.spin_integrate(moments, [1, 0, 0, 0], w0, dt, n, m)
                E = rotkit.spin_energy(moments, q, w)
                L = np.linalg.norm(rotkit.spin_momentum(moments, q, w), axis=-1)
                ok = np.isfinite(E).all()
                rows.setdefault(m, {})[f"dt={dt:g}"] = dict(
                    energy=float(np.abs(E / E[0] - 1).max()) if ok else None,
                    momentum=float(np.abs(L / L[0] - 1).max()) if ok else None,
                    energy_end=float(E[-1] / E[0] - 1) if ok else None,
                )
        out[name] = rows
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--bodies", type=int, default=10_000)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--oracle-bodies", type=int, default=8)
    ap.add_argument("--target", type=float, default=1e-10, help="accuracy both must reach (see above)")
    args = ap.parse_args()
    out = dict(
        machine=platform.platform(),
        python=platform.python_version(),
        versus_dop853=versus_dop853(args),
        many_bodies=many_bodies(args),
        drift_over_10s=drift(),
    )
    path = ROOT / "out" / "bench" / "spin.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    v = out["versus_dop853"]
    print(f"exact vs solve_ivp DOP853 (same accuracy {args.target:g}, 10 s, 1001 samples):")
    for r in v["bodies"]:
        if not r["dop853_reached_target"]:
            print(f"  (next: DOP853 does not reach the target; at its best, error {r['dop853_error_vs_exact']:.1e})")
        print(
            f"  I={np.round(r['moments'], 3).tolist()}: DOP853 rtol {r['dop853_rtol']:g} {r['dop853_s'] * 1e3:.1f} ms,"
            f" exact {r['exact_1001_samples_s'] * 1e3:.3f} ms (error {r['exact_error_vs_tight_dop853']:.1e}):"
            f" {r['ratio']:.0f}x; final state only {r['exact_final_state_only_s'] * 1e6:.1f} us"
        )
    print(f"  ratio min {v['ratio_min']:.0f}x, median {v['ratio_median']:.0f}x")
    mb = out["many_bodies"]
    print(f"{mb['bodies']} bodies x {mb['steps']} steps in one call:")
    for m, r in mb["methods"].items():
        print(f"  {m:9s} {r['seconds']:.2f} s ({r['samples_per_s'] / 1e6:.1f} M samples/s)")
    print("max |E/E0 - 1| and ||L|/|L0| - 1| over 10 s:")
    for name, rows in out["drift_over_10s"].items():
        print(f"  {name}")
        for m, cols in rows.items():
            cells = "  ".join(
                f"{k}: E {c['energy']:.1e} L {c['momentum']:.1e}" if c["energy"] is not None else f"{k}: diverged"
                for k, c in cols.items()
            )
            print(f"    {m:9s} {cells}")
    print(f"wrote {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
