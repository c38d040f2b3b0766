"""The batch runner: discovers files, skips up-to-date ones, feeds worker
processes, logs every file (JSON lines), prints progress and a summary.

Nothing is ever half-written: workers write through files.atomic_*; a worker
that dies mid-file costs that file only (it is recorded, the worker restarted);
Ctrl-C stops the workers and removes their temporary files.

One piece (over 400 lines) on purpose: the run's state (the queue, the workers, the log, the
signal handling and the summary) is shared by every step of a stop, and a stop must see all of it
at once to leave each output complete or absent.
"""

import errno
import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from . import files, shards
from .worker import READY, REPLY

# A worker on the bpy module. bpy 4.2 as a module crashes after Python is finalized (a segmentation fault
# in bpy_class_free) once a registered property has an update callback, as the add-on's do: there the
# worker, its work done, leaves without the exit handlers.
_BOOT = (
    "import os, sys, bpy, addon_utils, importlib\n"
    "mod = os.environ['ROTKIT_ADDON_MODULE']\n"
    "addon_utils.enable(mod, default_set=True)\n"
    "code = importlib.import_module(mod + '.cli.worker').serve()\n"
    "if bpy.app.version[:2] == (4, 2):\n"
    "    sys.stdout.flush(); sys.stderr.flush(); os._exit(code if isinstance(code, int) else 0)\n"
    "sys.exit(code)\n"
)


def addon_module() -> str:
    return __package__.rsplit(".", 1)[0]


def worker_command() -> list[str]:
    import bpy

    if bpy.app.binary_path:  # a desktop Blender: workers are Blender processes too
        return [bpy.app.binary_path, "-b", "--command", "rotation_toolkit", "_worker"]
    return [sys.executable, "-c", _BOOT]  # the bpy module


class Worker:
    """One worker process, fed jobs by one drain thread; stop() may come from the main thread at
    any moment: the process handle is only changed under the lock, and a stopped worker never
    starts again."""

    def __init__(self, index: int, log_dir: Path):
        self.index = index
        self.log_path = log_dir / f"worker-{index}.log"
        self.proc = None
        self.log = None
        self.stopped = False
        self.lock = threading.Lock()

    def _died(self, job, error: str, t0: float, code=None) -> dict:
        return {"ok": False, "error": error, "input": job["input"], "seconds": time.perf_counter() - t0,
                "worker_died": True, "exit_code": code}

    def process(self, job: dict, timeout: float | None) -> dict:
        t0 = time.perf_counter()
        with self.lock:
            if self.stopped:
                return self._died(job, "the batch was stopping", t0)
            proc = self.proc
            fresh = proc is None or proc.poll() is not None
            if fresh:
                env = dict(os.environ, ROTKIT_ADDON_MODULE=addon_module())
                if self.log is None:
                    self.log = open(self.log_path, "a")
                proc = self.proc = subprocess.Popen(
                    worker_command(), stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log,
                    text=True, bufsize=1, env=env, start_new_session=True,
                )
        if fresh:  # wait until it is ready (bpy imported, add-on enabled): not counted against --timeout
            try:
                for line in proc.stdout:
                    if line.strip() == READY:
                        break
                    self.log.write(line)
                else:
                    raise EOFError
            except (EOFError, OSError, ValueError):
                code = proc.wait()
                self._forget(proc)
                return self._died(job, f"the worker process could not start (exit code {code}; see "
                                       f"{self.log_path.name})", t0, code)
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
                    try:
                        return json.loads(line[at + len(REPLY):])
                    except ValueError:
                        break  # a reply cut short: the worker is in no state to go on
                self.log.write(line)
        except (BrokenPipeError, OSError, ValueError):
            pass
        finally:
            if timer:
                timer.cancel()
        if proc.poll() is None:
            proc.kill()
        code = proc.wait()
        self._forget(proc)
        files.remove_job_temporaries(job)  # what it had begun to write, now that it writes no more
        why = f"timed out after {timeout:g} s" if timed_out.is_set() else f"exited with code {code}"
        return self._died(job, f"worker {why} while processing this file", t0, code)

    def _forget(self, proc):
        """Drop an ended worker process, and close its pipes (a long batch with many killed workers
        would otherwise run out of file descriptors)."""
        with self.lock:
            if self.proc is proc:
                self.proc = None
        for pipe in (proc.stdin, proc.stdout):
            try:
                pipe.close()
            except (OSError, ValueError):  # a flush into the dead process's pipe
                pass

    def stop(self):
        with self.lock:
            self.stopped = True
            proc, self.proc = self.proc, None
        if proc is not None and proc.poll() is None:
            proc.kill()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass


def _plan(task, args, out_dir: Path) -> tuple[list[dict], list[tuple[str, str, str]], list[str]]:
    """Jobs for every input file; (input, name shown, error) for inputs that cannot be jobs;
    and the inputs that named nothing at all."""
    options = task.options(args)
    if task.writes_blend and args.compress != "keep":
        # In the options, so changing it makes outputs out of date; the default is left out,
        # so records written before the option existed stay up to date.
        options["compress"] = args.compress
    jobs = []
    found, missing, refused = files.discover(args.inputs, exclude=out_dir)
    found, missing, refused = shards.select(found, missing, refused, args.shard)  # --shard I/N (issue 23)
    bad = [(m, m, "no such file, folder or match") for m in missing] + [(f, f, why) for f, why in refused]
    taken = {}
    for src, rel in found:
        try:
            job, why = _job(task, args, out_dir, options, src, rel, taken)
        except OSError as err:  # e.g. a file removed or made unreadable while the batch starts
            job, why = None, f"cannot be read: {err.strerror or err}"
        if job is None:
            bad.append((str(src), str(rel), why))
        else:
            jobs.append(job)
    return jobs, bad, missing


def _job(task, args, out_dir: Path, options: dict, src: Path, rel: Path, taken: dict):
    """(job, None) for one input file, or (None, why it cannot be one)."""
    if src.suffix.lower() != ".blend":
        return None, "not a .blend file"
    if rel in taken:  # two inputs would write the same outputs
        return None, f"its outputs would overwrite those of {taken[rel]}"
    taken[rel] = src
    if files.too_long(src):
        return None, f"its path is longer than Blender's limit of {files.BLENDER_PATH_MAX} bytes"
    if args.in_place and task.writes_blend and not (src.stat().st_mode & 0o222):
        return None, "is read-only; --in-place leaves it alone (make it writable, or use -o)"
    record = out_dir / rel.with_name(rel.name + f".{task.name}.json")
    last = _read_record(record)  # what this task's last run on this output recorded, or None
    outputs = {"json": str(record)}
    outputs.update({k: str(v) for k, v in task.extra_outputs(record, options).items()})
    if task.writes_blend:
        blend = src if args.in_place else out_dir / rel
        if blend.resolve() == src and not args.in_place:
            raise ValueError(f"output {blend} would overwrite its input; use another --output or --in-place")
        outputs["blend"] = str(blend)
        if files.too_long(blend, margin=40):  # room for the temporary name Blender writes first
            return None, (f"its output path {blend} is longer than Blender's limit of "
                          f"{files.BLENDER_PATH_MAX} bytes (with a temporary name); use a shorter -o")
        if not args.in_place and not args.force and blend.exists() and not _ours(last, blend):
            return None, (f"its output {blend} exists and is not the file {task.name} last wrote there (another "
                          "task's output, or changed since); nothing was replaced. Use another -o, or --force to "
                          "replace it")
    job = {"task": task.name, "input": str(src), "rel": str(rel), "source": files.stat_of(src),
           "options": options, "outputs": outputs}
    job["skip"] = not args.force and _up_to_date(job, last, args.in_place)
    if args.in_place and task.writes_blend:
        # The worker backs the file up just before it replaces it, unless it is what this tool wrote last.
        job["backup"] = not _is_our_last_output(job, last)
    return job, None


def _read_record(path: Path) -> dict | None:
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


def _ours(record: dict | None, blend: Path) -> bool:
    """blend is, byte count and time, the file this task's record says it wrote."""
    return record is not None and record.get("written") == files.stat_of(blend)


def _is_our_last_output(job: dict, record: dict | None) -> bool:
    """The input is exactly the file this tool wrote there last (its record says it wrote it,
    not that it left it as it was): nothing in it that a backup does not already hold."""
    if record is None or record.get("input") != job["input"]:
        return False
    src = Path(job["input"])
    return record.get("written") == job["source"] and src.with_name(src.stem + files.BACKUP_SUFFIX).exists()


def _up_to_date(job: dict, record: dict | None, in_place: bool) -> bool:
    """The record says this task ran with these options on the input as it is now, and every
    output is there; a written .blend must be exactly the one the record says was written."""
    if record is None or record.get("options") != job["options"] or record.get("task") != job["task"]:
        return False
    if record.get("input") != job["input"]:  # the same relative path from another folder
        return False
    if any(not Path(p).is_file() for k, p in job["outputs"].items() if k != "json"):
        return False
    current = job["source"]
    if in_place:  # the input is the output: up to date if it is what we wrote, or left as it was
        return current in (record.get("written"), record.get("left_as_is"))
    if "blend" in job["outputs"] and record.get("written") != files.stat_of(Path(job["outputs"]["blend"])):
        return False
    return record.get("source") == current


class Console:
    """Progress lines (stderr) and the summary (stdout). When the reader goes away (a closed
    pipe, as with `| head`), `closed` is set and nothing more is written: the batch stops
    like on Ctrl-C, and the log and summary files still say what happened. Other write errors
    (a full disk under a redirected log) only end the console output."""

    def __init__(self, total: int, quiet: bool):
        self.total, self.done, self.quiet = total, 0, quiet
        self.closed = threading.Event()
        self.dead = False

    def _write(self, stream, text: str):
        if self.closed.is_set() or self.dead:
            return
        try:
            stream.write(text)
            stream.flush()
        except OSError as err:
            if not isinstance(err, BrokenPipeError) and err.errno not in (errno.EPIPE, errno.EIO):
                self.dead = True
                return
            self.closed.set()
            # Python's own flush at exit would fail again on the closed stream.
            devnull = os.open(os.devnull, os.O_WRONLY)
            for fd in (1, 2):
                try:
                    os.dup2(devnull, fd)
                except OSError:
                    pass
            os.close(devnull)

    def step(self, rel: str, status: str, seconds: float):
        self.done += 1
        if self.quiet:
            return
        width = 24
        filled = int(width * self.done / max(self.total, 1))
        bar = "#" * filled + "-" * (width - filled)
        self._write(sys.stderr, f"[{bar}] {self.done}/{self.total} {rel}  {seconds:.2f}s  {status}\n")

    def out(self, text: str):
        self._write(sys.stdout, text + "\n")

    def err(self, text: str):
        self._write(sys.stderr, text + "\n")


class _Stop(BaseException):  # like KeyboardInterrupt: not caught by `except Exception`
    """The batch was told to stop: Ctrl-C, SIGTERM, SIGHUP or a closed console."""

    def __init__(self, reason: str, code: int):
        super().__init__(reason)
        self.reason, self.code = reason, code


_STOP_SIGNALS = {signal.SIGINT: "Ctrl-C", signal.SIGTERM: "SIGTERM", signal.SIGHUP: "SIGHUP"}


class _Signals:
    """While the batch runs (main thread only): Ctrl-C, SIGTERM and SIGHUP stop it, also where
    Blender owns SIGINT (desktop `--command`); a closed pipe is an error, not death by SIGPIPE.

    Until arm() a stop signal is only noted (`pending`): while the inputs are found and the log is
    set up nothing is raised into the middle of it, and arm() then stops at once. `early` are the
    signals that came before (scripts/batch notes them from its first line on, while bpy is
    imported). hold() ignores them all during the clean-up, so it is never cut short. SIGHUP ignored
    when the batch starts stays ignored: `nohup` asked that a closed terminal not stop the run."""

    def __init__(self, early=None):
        self.saved = {}
        self.active = threading.current_thread() is threading.main_thread()
        self.pending = early if early is not None else []  # the same list: one noted up to __enter__ stays
        self.armed = False

    def _on_signal(self, signum, frame):
        if self.armed:
            raise _Stop(_STOP_SIGNALS[signum], 128 + signum)
        self.pending.append(signum)

    def __enter__(self):
        if self.active:
            for sig in (*_STOP_SIGNALS, signal.SIGPIPE):
                if sig == signal.SIGHUP and signal.getsignal(sig) is signal.SIG_IGN:
                    continue
                self.saved[sig] = signal.signal(sig, signal.SIG_IGN if sig == signal.SIGPIPE else self._on_signal)
        return self

    def arm(self):
        """From now on a stop signal raises _Stop; one noted before raises it now."""
        self.armed = True
        if self.pending:
            signum = self.pending[0]
            raise _Stop(_STOP_SIGNALS[signum], 128 + signum)

    def hold(self):
        self.armed = False
        if self.active:
            for sig in _STOP_SIGNALS:
                signal.signal(sig, signal.SIG_IGN)

    def __exit__(self, *exc):
        for sig, old in self.saved.items():
            # None: a handler installed from C (Blender's own): the default is the nearest we can give back.
            signal.signal(sig, old if old is not None else signal.SIG_DFL)
        return False


def run(task, args, early_signals=None, engine=None) -> int:
    """Run the batch; early_signals: stop signals that came before (while the tool started); engine:
    None for local worker processes, or one that runs the files elsewhere (dask_engine.Farm)."""
    with _Signals(early_signals) as signals:
        try:
            return _run(task, args, signals, engine)
        except _Stop as stop:  # not expected before arm(): nothing was started
            sys.stderr.write(f"interrupted ({stop.reason}) before any file was started; nothing was written\n")
            return stop.code


def _run(task, args, signals, engine=None) -> int:
    out_dir = Path(args.output).resolve()
    jobs, bad, missing = _plan(task, args, out_dir)
    if not jobs and not bad:
        raise ValueError(f"no .blend files found in {', '.join(map(str, args.inputs))}")
    if not jobs and len(missing) == len(bad):
        raise ValueError(f"no such file, folder or match: {', '.join(missing)}")
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = files.temp_path_for(out_dir / "probe")
        probe.unlink()
    except OSError as err:
        raise ValueError(f"cannot create the output folder {out_dir} or write in it: {err.strerror or err}") from err
    run_id = files.new_run_id()  # with its machine: shards on several machines share a folder (issue 23)
    os.environ[files.RUN_ENV] = run_id  # the workers' temporaries carry it; a stop removes only those
    files.remove_temporaries(out_dir)  # left by batches that were killed outright
    log_path = out_dir / shards.log_name(args.shard)  # appended to by every run; "run" tells the runs apart
    console = Console(len(jobs) + len(bad), args.quiet)
    results = []
    lock = threading.Lock()
    stop_reason = []  # set once the batch is told to stop
    stopping = threading.Event()  # ... and this with it

    def record(job, reply):
        if reply.get("worker_died") and reply.get("exit_code") in (-signal.SIGTERM, -signal.SIGINT, -signal.SIGHUP):
            stopping.wait(2.0)  # the same signal for the whole batch (e.g. its process group): let it arrive
        if stop_reason and reply.get("worker_died"):  # stopped by us, not a failure of the file
            done_record = committed_by(run_id, job)
            if done_record is not None:  # it finished (its record renamed in) just before the stop reached it
                reply = {"ok": True, "input": job["input"], "seconds": reply.get("seconds", 0.0),
                         "result": done_record.get("result"), "finished_at_stop": True}
            else:
                reply = dict(reply, interrupted=True,
                             error=f"interrupted ({stop_reason[0]}) while processing this file; no output was "
                                   "written for it")
        status = ("skipped" if reply.get("skipped") else "interrupted" if reply.get("interrupted")
                  else "ok" if reply["ok"] else "failed")
        entry = {"time": time.strftime("%Y-%m-%dT%H:%M:%S"), "run": run_id, "task": task.name,
                 "input": job["input"], "status": status, "ok": reply["ok"], "skipped": reply.get("skipped", False),
                 "seconds": round(reply.get("seconds", 0.0), 4)}
        if reply.get("phases"):
            entry["phases"] = reply["phases"]  # seconds of open, task, save, record
        if not reply["ok"]:
            entry["error"] = reply["error"]  # whole, however long; the console prints it whole too
            if reply.get("detail"):
                entry["detail"] = reply["detail"]  # e.g. Blender's own message, unshortened
        if reply.get("interrupted"):
            entry["interrupted"] = True
        with lock:
            results.append((job, reply))
            try:
                with open(log_path, "a") as log:
                    log.write(json.dumps(entry) + "\n")
            except OSError as err:
                console.err(f"cannot append to {log_path}: {err.strerror or err}")
            if entry["skipped"]:
                status = "skipped (up to date)"
            elif reply.get("interrupted"):
                status = "interrupted"
            else:
                status = "ok" if reply["ok"] else f"FAILED: {reply['error']}"
            console.step(job["rel"], status, entry["seconds"])

    def log_not_started(never, reason):
        """A line in the log for each file the stop came before (the README: every input has one)."""
        stamp = time.strftime("%Y-%m-%dT%H:%M:%S")
        lines = "".join(json.dumps({"time": stamp, "run": run_id, "task": task.name, "input": job["input"],
                                    "status": "not_started", "ok": False, "skipped": False, "seconds": 0.0,
                                    "interrupted": True, "stopped_by": reason}) + "\n" for job in never)
        try:
            with open(log_path, "a") as log:
                log.write(lines)
        except OSError as err:
            console.err(f"cannot append to {log_path}: {err.strerror or err}")

    for name, shown, why in bad:  # recorded like any failing file; the others go on
        record({"input": name, "rel": shown}, {"ok": False, "error": why})
    pending = queue.Queue()
    to_run = []
    for job in jobs:
        if job["skip"]:
            record(job, {"ok": True, "skipped": True})
        else:
            pending.put(job)
            to_run.append(job)

    if engine is not None:  # issue 23: one drain thread hands the whole queue to the engine
        workers = [engine]
    else:
        workers = [Worker(shards.worker_name(args.shard, i), out_dir)
                   for i in range(max(1, min(args.jobs, pending.qsize() or 1)))]

    done = [threading.Event() for _ in workers]  # not Thread.join: a join cut by Ctrl-C can return early

    def work_of(job):
        work = {k: v for k, v in job.items() if k != "skip"}
        if args.in_place and task.writes_blend:
            # The worker makes the backup (job["backup"]) just before the save: a stopped run
            # leaves none of files it never started, an unchanged file gets none.
            work["in_place"] = True
        return work

    def drain(i, worker):
        try:
            if engine is not None:
                return engine.drain(pending, work_of, record, run_id, out_dir)
            while not stop_reason:
                try:
                    job = pending.get_nowait()
                except queue.Empty:
                    return
                work = work_of(job)
                try:
                    reply = worker.process(work, args.timeout)
                except Exception as err:  # a bug here must not lose the file from the summary
                    reply = {"ok": False, "error": f"internal error: {type(err).__name__}: {err}"}
                record(job, reply)
        finally:
            done[i].set()

    threads = [threading.Thread(target=drain, args=(i, w), daemon=True) for i, w in enumerate(workers)]
    t0 = time.perf_counter()
    try:
        signals.arm()  # a stop that came while starting or planning stops here: every file is not_started
        for t in threads:
            t.start()
        while not all(d.is_set() for d in done):
            if console.closed.is_set():
                raise _Stop("the console output was closed", 128 + signal.SIGPIPE)
            if engine is not None and engine.abort():  # e.g. the Dask scheduler is gone
                raise _Stop(*engine.abort())
            time.sleep(0.05)
        # Every file is done: a stop from here on changes nothing (raised in the `finally` below, it
        # would skip the summary and the files' accounting).
        signals.hold()
    except (KeyboardInterrupt, _Stop) as why:
        signals.hold()  # one stop: the clean-up is not cut short
        stop = why if isinstance(why, _Stop) else _Stop("Ctrl-C", 130)
        stop_reason.append(stop.reason)
        stopping.set()
        never = []
        while not pending.empty():
            never.append(pending.get_nowait())
        not_started = len(never)
        log_not_started(never, stop.reason)
        for w in workers:
            w.stop()
        deadline = time.monotonic() + 15
        for d, t in zip(done, threads, strict=True):  # each thread records its file in progress as interrupted
            if t.ident is not None:
                d.wait(timeout=max(0.0, deadline - time.monotonic()))
        removed = files.remove_temporaries(out_dir, run_id)
        if args.in_place:
            for folder in {Path(job["input"]).parent for job in to_run}:
                removed += files.remove_temporaries(folder, run_id, recursive=False)
        _account(to_run, results, pending_names=not_started, record=record)
        _summarize(task, results, out_dir, time.perf_counter() - t0, console, not_started=not_started,
                   run_id=run_id, reason=stop.reason, never=[job["input"] for job in never],
                   shard=shards.describe(args))
        console.err(f"interrupted ({stop.reason}): workers stopped, {removed} temporary file(s) removed; "
                    "finished files are complete, the others untouched")
        return stop.code
    finally:
        for w in workers:
            w.stop()
    _account(to_run, results, pending_names=0, record=record)
    elapsed = time.perf_counter() - t0
    return _summarize(task, results, out_dir, elapsed, console, run_id=run_id, shard=shards.describe(args))


def committed_by(run_id: str, job: dict) -> dict | None:
    """The job's record if this run wrote it: the worker renames the record in last, after every
    other output, so the file was finished (complete) although its reply never came."""
    try:
        rec = json.loads(Path(job["outputs"]["json"]).read_text())
    except (OSError, ValueError, KeyError):
        return None
    return rec if isinstance(rec, dict) and rec.get("run") == run_id and rec.get("input") == job["input"] else None


def _account(to_run, results, pending_names: int, record) -> None:
    """Every file given to the workers is in the results: one a drain thread lost (it should not
    happen) is recorded as failed, so the summary and the exit code say so."""
    seen = {id(job) for job, _ in results}
    lost = [job for job in to_run if id(job) not in seen]
    for job in lost[:len(lost) - pending_names]:  # the last ones are those never started
        record(job, {"ok": False, "error": "internal error: the file was not processed (see worker logs)"})


def _summarize(task, results, out_dir: Path, elapsed: float, console: Console, not_started: int | None = None,
               run_id: str = "", reason: str = "", never=(), shard: dict | None = None) -> int:
    """Write summary-<task>.json and print the summary; not_started is set when the run was stopped."""
    ok = [r for r in results if r[1]["ok"] and not r[1].get("skipped")]
    skipped = [r for r in results if r[1].get("skipped")]
    stopped = [r for r in results if r[1].get("interrupted")]
    failed = [r for r in results if not r[1]["ok"] and not r[1].get("interrupted")]
    total = len(results) + (not_started or 0)
    summary = {
        "task": task.name, "run": run_id, "files": total, "ok": len(ok), "skipped": len(skipped),
        "failed": len(failed), "done_files": sorted(job["input"] for job, _ in ok),
        "skipped_files": sorted(job["input"] for job, _ in skipped),
        "interrupted": None if not_started is None else {"reason": reason,
                                                          "in_progress": [job["input"] for job, _ in stopped],
                                                          "not_started": not_started,
                                                          "not_started_files": sorted(never)},
        "seconds": round(elapsed, 3),
        "files_per_minute": round(60.0 * len(ok) / elapsed, 2) if elapsed > 0 and ok else None,
        "failures": {job["input"]: reply["error"] for job, reply in failed},
    }
    if shard is not None:  # which part of the inputs this was, for `merge` (shards.py)
        summary["shard"] = shard
    files.atomic_write_text(out_dir / shards.summary_name(task.name, shard), json.dumps(summary, indent=1))
    if not console.quiet:
        console.out(f"\n{task.name}: {total} file(s): {len(ok)} done, {len(skipped)} up to date, "
                    f"{len(failed)} failed, {elapsed:.1f} s  (outputs in {out_dir})")
        for job, reply in sorted(ok, key=lambda r: r[0]["rel"]):
            line = task.summary(reply["result"])
            if reply["result"].get("not_rewritten"):
                line += "; nothing changed: the file was left as it was (no backup)"
            if line:
                console.out(f"  {job['rel']}: {line}")
        for job, reply in failed:
            console.out(f"  FAILED {job['rel']}: {reply['error']}")
        if not_started is not None:
            console.out(f"  INTERRUPTED ({reason}): {len(stopped)} file(s) in progress (no output), "
                        f"{not_started} not started")
    return 0 if not failed else 1
