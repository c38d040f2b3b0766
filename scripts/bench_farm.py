"""Benchmark: the batch tool on a local 2-worker Dask cluster vs `-j 2`, same files, same run.

- the sample set (scripts/samples.py) x20 copies, `report`: files per minute, each way;
- files that take about a second each (130 animated objects x 2000 frames, `report`), 6 and 22 of
  them: the seconds a file adds to a run (the slope between the two runs, so what a run pays once,
  like starting the workers, importing distributed or connecting, cancels out) each way, and the
  engine's overhead per file as a ratio to `-j 2`; and what a run pays once, each way;
- the scheduler's overhead per chunk: the round trip of a no-op task (submit to result, one at a
  time) and the throughput of many (client.map), on the same scheduler and workers; and per file,
  what forwarding a file's event costs it (5000 events from one client to another).
The cluster is a real `dask scheduler` and scripts/farm-worker (2 workers, 1 thread each) on
127.0.0.1; each configuration runs twice, interleaved, and the faster run is kept (the machine is
shared). Wall time counts everything a user waits for (bpy start-up in the workers included);
"seconds" is the run's own (the summary's: from the first file handed out to the last answer).
Writes out/bench/farm.json.
"""

import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
OUT = ROOT / "out" / "bench"
os.environ.setdefault("BLENDER_USER_RESOURCES", str(OUT / "blender-user-farm"))
import bpy  # noqa: E402, I001
import samples  # noqa: E402


def heavy_file(path: Path, objects: int = 130, frames: int = 2000) -> None:
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, frames
    for k in range(objects):
        ob = bpy.data.objects.new(f"O{k:04d}", None)
        scene.collection.objects.link(ob)
        ob.rotation_mode = "XYZ"
        for f in range(1, frames + 1, 10):
            ob.rotation_euler = (math.sin(f * 0.01 + k), math.cos(f * 0.013 * k) * 1.6, f * 0.02)
            ob.keyframe_insert("rotation_euler", frame=f)
    bpy.ops.wm.save_as_mainfile(filepath=str(path))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def batch(env, *args) -> tuple[float, dict, str]:
    t0 = time.perf_counter()
    r = subprocess.run([str(ROOT / "scripts" / "batch"), *map(str, args), "-q"], capture_output=True, text=True,
                       env=env, timeout=1800)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"batch {args} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    out = Path(args[args.index("-o") + 1])
    return wall, json.loads((out / "summary-report.json").read_text()), r.stderr


def scheduler_overhead(address: str) -> dict:
    import operator

    from distributed import Client

    with Client(address, timeout=20, set_as_default=False) as c:
        for _ in range(20):  # warm
            c.submit(operator.add, 1, 2, pure=False).result()
        lat = []
        for _ in range(200):
            t = time.perf_counter()
            c.submit(operator.add, 1, 2, pure=False).result()
            lat.append(time.perf_counter() - t)
        lat.sort()
        n = 2000
        t = time.perf_counter()
        futs = c.map(operator.add, range(n), range(n), pure=False)
        c.gather(futs)
        bulk = time.perf_counter() - t
    return {"round_trip_ms_median": round(1e3 * lat[len(lat) // 2], 2), "round_trip_ms_p90": round(1e3 * lat[180], 2),
            "bulk_tasks": n, "bulk_seconds": round(bulk, 3), "bulk_ms_per_task": round(1e3 * bulk / n, 3)}


def event_overhead(address: str, n: int = 5000) -> dict:
    """The scheduler forwarding n file-sized events from one client to another (the path of the
    per-file events, which a worker sends the same way)."""
    import threading

    from distributed import Client

    got, count = threading.Event(), [0]

    def handler(event):
        count[0] += 1
        if count[0] >= n:
            got.set()

    with Client(address, timeout=20, set_as_default=False) as a, Client(address, timeout=20, set_as_default=False) as b:
        a.subscribe_topic("rotkit-bench", handler)
        time.sleep(1.0)
        msg = {"input": "/mnt/shots/seq010/sh0420/anim.blend", "attempt": "0" * 32, "worker": "tcp://10.0.0.7:40000",
               "reply": {"ok": True, "seconds": 0.98, "phases": {"open": 0.1, "task": 0.8, "record": 0.05}}}
        t = time.perf_counter()
        for _ in range(n):
            b.log_event("rotkit-bench", msg)
        got.wait(120)
        dt = time.perf_counter() - t
    return {"events": n, "received": count[0], "seconds": round(dt, 3), "ms_per_event": round(1e3 * dt / n, 3)}


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix="rotkit-bench-farm-"))
    env = dict(os.environ, ROTKIT_BATCH_USER_DIR=str(tmp / "client-user"))
    env.pop("BLENDER_USER_RESOURCES", None)
    small = tmp / "samples"
    one = tmp / "one"
    samples.write_samples(one)
    small.mkdir()
    for i in range(20):
        for f in sorted(one.glob("*.blend")):
            shutil.copy(f, small / f"{f.stem}-{i:02d}.blend")
    heavy = tmp / "heavy"
    heavy.mkdir()
    heavy_file(heavy / "h-00.blend")
    for i in range(1, 22):
        shutil.copy(heavy / "h-00.blend", heavy / f"h-{i:02d}.blend")
    few = tmp / "heavy-few"
    few.mkdir()
    for i in range(6):
        shutil.copy(heavy / "h-00.blend", few / f"h-{i:02d}.blend")

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = [open(tmp / "scheduler.log", "w"), open(tmp / "workers.log", "w")]
    dask = str(ROOT / ".venv" / "bin" / "dask")
    sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                             stdout=subprocess.DEVNULL, stderr=logs[0], start_new_session=True)
    wenv = dict(env, ROTKIT_BATCH_USER_DIR=str(tmp / "worker-user"))
    workers = subprocess.Popen([str(ROOT / "scripts" / "farm-worker"), address, "--nworkers", "2", "--host",
                                "127.0.0.1", "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=logs[1], env=wenv,
                               start_new_session=True)
    results = {}
    try:
        from distributed import Client

        with Client(address, timeout=30, set_as_default=False) as c:
            c.wait_for_workers(2, timeout=300)
        batch(env, "report", one, "-o", tmp / "warm", "-j", "2")  # installs the client's extension copy
        runs = {}
        for rnd in range(2):
            for name, folder in (("samples_x20", small), ("one_second_files", heavy), ("one_second_few", few)):
                for how, extra in (("local_j2", ["-j", "2"]), ("dask_2_workers", ["--scheduler", address])):
                    out = tmp / f"{name}-{how}-{rnd}"
                    wall, summary, _ = batch(env, "report", folder, "-o", out, *extra)
                    runs.setdefault((name, how), []).append((wall, summary["seconds"], summary["ok"]))
        for name in ("samples_x20", "one_second_files", "one_second_few"):
            row = {}
            for how in ("local_j2", "dask_2_workers"):
                wall, seconds, ok = min(runs[(name, how)])
                row[how] = {"files": ok, "wall_seconds": round(wall, 2), "run_seconds": seconds,
                            "files_per_minute_wall": round(60 * ok / wall, 1),
                            "files_per_minute_run": round(60 * ok / seconds, 1),
                            "runs_wall_seconds": [round(w, 2) for w, _, _ in runs[(name, how)]]}
            loc, far = row["local_j2"], row["dask_2_workers"]
            speed = far["files_per_minute_wall"] / loc["files_per_minute_wall"]
            row["dask_vs_local_files_per_minute_wall"] = round(speed, 3)
            row["engine_overhead_per_file_ratio_run"] = round(far["run_seconds"] / loc["run_seconds"] - 1, 4)
            row["engine_overhead_per_file_ratio_wall"] = round(far["wall_seconds"] / loc["wall_seconds"] - 1, 4)
            row["engine_overhead_ms_per_file_run"] = round(
                1e3 * (far["run_seconds"] - loc["run_seconds"]) * 2 / max(1, far["files"]), 2)  # 2 workers
            results[name] = row
        slope = {}
        for how in ("local_j2", "dask_2_workers"):
            many, fewer = min(runs[("one_second_files", how)]), min(runs[("one_second_few", how)])
            per_file = (many[1] - fewer[1]) / (many[2] - fewer[2])
            slope[how] = {"seconds_per_file_run": round(per_file, 4),
                          "once_per_run_seconds": round(fewer[1] - fewer[2] * per_file, 3),
                          "runs": {"22_files_run_seconds": many[1], "6_files_run_seconds": fewer[1]}}
        slope["engine_overhead_per_file_ratio"] = round(
            slope["dask_2_workers"]["seconds_per_file_run"] / slope["local_j2"]["seconds_per_file_run"] - 1, 4)
        results["one_second_files_per_file"] = slope
        del results["one_second_few"]
        results["chunk_files"] = {"samples_x20": 10, "one_second_files": 2,
                                  "rule": "files // (4 x worker threads), 1 to 32, smaller near the end"}
        results["scheduler_per_task"] = scheduler_overhead(address)
        results["scheduler_per_event"] = event_overhead(address)
        results["machine"] = {"cpus": os.cpu_count(), "load_average_1min_at_end": round(os.getloadavg()[0], 2)}
    finally:
        for p in (workers, sched):
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in (workers, sched):
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        for f in logs:
            f.close()
        shutil.rmtree(tmp, ignore_errors=True)
    (OUT / "farm.json").write_text(json.dumps(results, indent=1))
    print(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
