"""The batch runner: discovers files, skips up-to-date ones, feeds worker
processes, logs every file (JSON lines), prints progress and a summary.

Nothing is ever half-written: workers write through files.atomic_*; a worker
that dies mid-file costs that file only (it is recorded, the worker restarted);
Ctrl-C stops the workers and removes their temporary files.
"""

import json
import os
import queue
import subprocess
import sys
import threading
import time
from pathlib import Path

from . import files
from .worker import READY, REPLY

_BOOT = (
    "import os, sys, bpy, addon_utils, importlib\n"
    "mod = os.environ['ROTKIT_ADDON_MODULE']\n"
    "addon_utils.enable(mod, default_set=True)\n"
    "sys.exit(importlib.import_module(mod + '.cli.worker').serve())\n"
)


def addon_module() -> str:
    return __package__.rsplit(".", 1)[0]


def worker_command() -> list[str]:
    import bpy

    if bpy.app.binary_path:  # a desktop Blender: workers are Blender processes too
        return [bpy.app.binary_path, "-b", "--command", "rotation_toolkit", "_worker"]
    return [sys.executable, "-c", _BOOT]  # the bpy module


def _stat(path: Path) -> dict:
    st = path.stat()
    return {"mtime_ns": st.st_mtime_ns, "size": st.st_size}


class Worker:
    def __init__(self, index: int, log_dir: Path):
        self.index = index
        self.log_path = log_dir / f"worker-{index}.log"
        self.proc = None

    def _start(self) -> str | None:
        """Start the worker process and wait until it is ready (bpy imported, add-on enabled);
        None, or why it could not start. Start-up does not count against --timeout."""
        env = dict(os.environ, ROTKIT_ADDON_MODULE=addon_module())
        self.log = open(self.log_path, "a")
        self.proc = subprocess.Popen(
            worker_command(), stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log,
            text=True, bufsize=1, env=env, start_new_session=True,
        )
        for line in self.proc.stdout:
            if line.strip() == READY:
                return None
            self.log.write(line)
        code = self.proc.wait()
        self.proc = None
        return f"the worker process could not start (exit code {code}; see {self.log_path.name})"

    def process(self, job: dict, timeout: float | None) -> dict:
        if self.proc is None or self.proc.poll() is not None:
            why = self._start()
            if why is not None:
                return {"ok": False, "error": why, "input": job["input"]}
        proc = self.proc  # stop() may clear self.proc from another thread (Ctrl-C)
        timed_out = threading.Event()

        def kill():
            timed_out.set()
            proc.kill()

        timer = threading.Timer(timeout, kill) if timeout else None
        t0 = time.perf_counter()
        try:
            if timer:
                timer.start()
            proc.stdin.write(json.dumps(job) + "\n")
            proc.stdin.flush()
            for line in proc.stdout:
                at = line.find(REPLY)  # Blender may have left a line unfinished before it
                if at >= 0:
                    if at:
                        self.log.write(line[:at] + "\n")
                    return json.loads(line[at + len(REPLY):])
                self.log.write(line)
        except (BrokenPipeError, OSError):
            pass
        finally:
            if timer:
                timer.cancel()
        code = proc.wait()
        if self.proc is proc:
            self.proc = None
        why = f"timed out after {timeout:g} s" if timed_out.is_set() else f"exited with code {code}"
        return {"ok": False, "error": f"worker {why} while processing this file", "input": job["input"],
                "seconds": time.perf_counter() - t0, "worker_died": True}

    def stop(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self.proc = None


def _plan(task, args, out_dir: Path) -> tuple[list[dict], list[tuple[str, str]]]:
    """Jobs for every input file, and (input, error) for inputs that cannot be jobs."""
    options = task.options(args)
    if task.writes_blend and args.compress != "keep":
        # In the options, so changing it makes outputs out of date; the default is left out,
        # so records written before the option existed stay up to date.
        options["compress"] = args.compress
    jobs = []
    found, missing, refused = files.discover(args.inputs, exclude=out_dir)
    bad = [(m, "no such file, folder or match") for m in missing] + refused
    taken = {}
    for src, rel in found:
        if src.suffix.lower() != ".blend":
            bad.append((str(src), "not a .blend file"))
            continue
        if rel in taken:  # two inputs would write the same outputs
            bad.append((str(src), f"its outputs would overwrite those of {taken[rel]}"))
            continue
        taken[rel] = src
        if files.too_long(src):
            bad.append((str(src), f"its path is longer than Blender's limit of {files.BLENDER_PATH_MAX} bytes"))
            continue
        if args.in_place and task.writes_blend and not (src.stat().st_mode & 0o222):
            bad.append((str(src), "is read-only; --in-place leaves it alone (make it writable, or use -o)"))
            continue
        record = out_dir / rel.with_name(rel.name + f".{task.name}.json")
        outputs = {"json": str(record)}
        if task.writes_blend:
            blend = src if args.in_place else out_dir / rel
            if blend.resolve() == src and not args.in_place:
                raise ValueError(f"output {blend} would overwrite its input; use another --output or --in-place")
            outputs["blend"] = str(blend)
            if files.too_long(blend, margin=40):  # room for the temporary name Blender writes first
                bad.append((str(src), f"its output path {blend} is longer than Blender's limit of "
                                      f"{files.BLENDER_PATH_MAX} bytes (with a temporary name); use a shorter -o"))
                continue
        job = {"task": task.name, "input": str(src), "rel": str(rel), "source": _stat(src),
               "options": options, "outputs": outputs}
        job["skip"] = not args.force and _up_to_date(job, args.in_place)
        jobs.append(job)
    return jobs, bad


def _is_our_last_output(job: dict) -> bool:
    """The input is exactly the file this tool wrote there last (its record says so): nothing in it
    that a backup does not already hold, together with the record."""
    try:
        record = json.loads(Path(job["outputs"]["json"]).read_text())
    except (OSError, ValueError):
        return False
    src = Path(job["input"])
    return record.get("written") == job["source"] and src.with_name(src.stem + files.BACKUP_SUFFIX).exists()


def _up_to_date(job: dict, in_place: bool) -> bool:
    record_path = Path(job["outputs"]["json"])
    try:
        record = json.loads(record_path.read_text())
    except (OSError, ValueError):
        return False
    if record.get("options") != job["options"] or record.get("task") != job["task"]:
        return False
    if "blend" in job["outputs"] and not Path(job["outputs"]["blend"]).is_file():
        return False
    current = job["source"]
    # In place, the input is the output: it is up to date if it is what we wrote.
    return record.get("source") == current or (in_place and record.get("written") == current)


class Progress:
    def __init__(self, total: int, quiet: bool):
        self.total, self.done, self.quiet = total, 0, quiet
        self.tty = sys.stderr.isatty()

    def step(self, rel: str, status: str, seconds: float):
        self.done += 1
        if self.quiet:
            return
        width = 24
        filled = int(width * self.done / max(self.total, 1))
        bar = "#" * filled + "-" * (width - filled)
        sys.stderr.write(f"[{bar}] {self.done}/{self.total} {rel}  {seconds:.2f}s  {status}\n")
        sys.stderr.flush()


def run(task, args) -> int:
    out_dir = Path(args.output).resolve()
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = files.temp_path_for(out_dir / "probe")
        probe.unlink()
    except OSError as err:
        raise ValueError(f"cannot create the output folder {out_dir} or write in it: {err.strerror or err}") from err
    jobs, bad = _plan(task, args, out_dir)
    if not jobs and not bad:
        raise ValueError(f"no .blend files found in {', '.join(map(str, args.inputs))}")
    log_path = out_dir / "rotkit-batch.jsonl"  # appended to by every run; "run" tells the runs apart
    run_id = f"{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}"
    progress = Progress(len(jobs) + len(bad), args.quiet)
    results = []
    lock = threading.Lock()

    interrupted = threading.Event()

    def record(job, reply):
        if interrupted.is_set() and reply.get("worker_died"):  # stopped by Ctrl-C, not a failure of the file
            reply = dict(reply, interrupted=True,
                         error="interrupted (Ctrl-C) while processing this file; no output was written for it")
        status = ("skipped" if reply.get("skipped") else "interrupted" if reply.get("interrupted")
                  else "ok" if reply["ok"] else "failed")
        entry = {"time": time.strftime("%Y-%m-%dT%H:%M:%S"), "run": run_id, "task": task.name,
                 "input": job["input"], "status": status, "ok": reply["ok"], "skipped": reply.get("skipped", False),
                 "seconds": round(reply.get("seconds", 0.0), 4)}
        if reply.get("phases"):
            entry["phases"] = reply["phases"]  # seconds of open, task, save, record
        if not reply["ok"]:
            entry["error"] = reply["error"]
        if reply.get("interrupted"):
            entry["interrupted"] = True
        with lock:
            results.append((job, reply))
            with open(log_path, "a") as log:
                log.write(json.dumps(entry) + "\n")
            if entry["skipped"]:
                status = "skipped (up to date)"
            elif reply.get("interrupted"):
                status = "interrupted"
            else:
                status = "ok" if reply["ok"] else f"FAILED: {reply['error']}"
            progress.step(job["rel"], status, entry["seconds"])

    for name, why in bad:  # recorded like any failing file; the others go on
        record({"input": name, "rel": name}, {"ok": False, "error": why})
    pending = queue.Queue()
    for job in jobs:
        if job["skip"]:
            record(job, {"ok": True, "skipped": True})
        else:
            if args.in_place and task.writes_blend and not _is_our_last_output(job):
                files.backup_once(Path(job["input"]))  # also keeps what was edited since an earlier run
            pending.put(job)

    workers = [Worker(i, out_dir) for i in range(max(1, min(args.jobs, pending.qsize() or 1)))]

    done = [threading.Event() for _ in workers]  # not Thread.join: a join cut by Ctrl-C can return early

    def drain(i, worker):
        try:
            while True:
                try:
                    job = pending.get_nowait()
                except queue.Empty:
                    return
                record(job, worker.process({k: v for k, v in job.items() if k != "skip"}, args.timeout))
        finally:
            done[i].set()

    threads = [threading.Thread(target=drain, args=(i, w), daemon=True) for i, w in enumerate(workers)]
    t0 = time.perf_counter()
    try:
        for t in threads:
            t.start()
        while not all(d.is_set() for d in done):
            time.sleep(0.05)
    except KeyboardInterrupt:
        interrupted.set()
        not_started = 0
        while not pending.empty():
            pending.get_nowait()
            not_started += 1
        for w in workers:
            w.stop()
        for d in done:  # each thread records its file in progress as interrupted
            d.wait(timeout=10)
        removed = files.remove_temporaries(out_dir)
        if args.in_place:
            for job in jobs:
                files.remove_temporaries(Path(job["input"]).parent)
        _summarize(task, results, out_dir, time.perf_counter() - t0, args.quiet, not_started=not_started,
                   run_id=run_id)
        sys.stderr.write(f"interrupted: workers stopped, {removed} temporary file(s) removed; "
                         f"finished files are complete, the others untouched\n")
        return 130
    finally:
        for w in workers:
            w.stop()
    elapsed = time.perf_counter() - t0
    return _summarize(task, results, out_dir, elapsed, args.quiet, run_id=run_id)


def _summarize(task, results, out_dir: Path, elapsed: float, quiet: bool, not_started: int | None = None,
               run_id: str = "") -> int:
    """Write summary-<task>.json and print the summary; not_started is set after Ctrl-C."""
    ok = [r for r in results if r[1]["ok"] and not r[1].get("skipped")]
    skipped = [r for r in results if r[1].get("skipped")]
    stopped = [r for r in results if r[1].get("interrupted")]
    failed = [r for r in results if not r[1]["ok"] and not r[1].get("interrupted")]
    summary = {
        "task": task.name, "run": run_id, "files": len(results), "ok": len(ok), "skipped": len(skipped),
        "failed": len(failed), "done_files": sorted(job["input"] for job, _ in ok),
        "skipped_files": sorted(job["input"] for job, _ in skipped),
        "interrupted": None if not_started is None else {"in_progress": [job["input"] for job, _ in stopped],
                                                          "not_started": not_started},
        "seconds": round(elapsed, 3),
        "files_per_minute": round(60.0 * len(ok) / elapsed, 2) if elapsed > 0 and ok else None,
        "failures": {job["input"]: reply["error"] for job, reply in failed},
    }
    files.atomic_write_text(out_dir / f"summary-{task.name}.json", json.dumps(summary, indent=1))
    if not quiet:
        print(f"\n{task.name}: {len(results)} file(s): {len(ok)} done, {len(skipped)} up to date, "
              f"{len(failed)} failed, {elapsed:.1f} s  (outputs in {out_dir})")
        for job, reply in sorted(ok, key=lambda r: r[0]["rel"]):
            line = task.summary(reply["result"])
            if line:
                print(f"  {job['rel']}: {line}")
        for job, reply in failed:
            print(f"  FAILED {job['rel']}: {reply['error']}")
        if not_started is not None:
            print(f"  INTERRUPTED: {len(stopped)} file(s) in progress (no output), {not_started} not started")
    return 0 if not failed else 1
