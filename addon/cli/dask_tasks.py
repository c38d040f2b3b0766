"""What runs on a Dask worker (issue 23): a chunk of files, through a bpy process of its own.

A Dask worker runs tasks in threads of its executor, never in its main thread, and Blender's
data and operators are not made to be used from several threads or from a thread other than
the one that imported bpy. So bpy is never used in the Dask worker process: each executor thread
drives one bpy worker process (runner.Worker, the very process of a local `-j N` run: bpy
imported once, many files, a watchdog for --timeout) and talks to it over its pipes. The Dask
worker imports the add-on (scripts/farm_worker.py, its preload) only to have this module.

A chunk is idempotent: a file whose record this run already committed (a chunk re-run after its
Dask worker died) is answered from that record, not written again. Every file's outcome is also
sent to the client as an event as it happens (Worker.log_event), so the client shows progress per
file, not per chunk.
"""

import os
import socket
import threading
import uuid

from . import files
from .runner import Worker, committed_by

_local = threading.local()  # this thread's bpy worker: .worker, .run
_gate = threading.Condition()  # one run at a time per Dask worker process (RUN_ENV is per process)
_gate_run = [None, 0]  # the run holding it, and how many tasks of it are running
_stopped_runs: set[str] = set()  # runs told to stop (stop_run)
_all: list[tuple[str, Worker]] = []  # every bpy worker of this process, by run
_all_lock = threading.Lock()


def _enter(run: str) -> None:
    """Wait until this process serves `run` (tasks of another batch finish first), then join it:
    the bpy processes started from now on get its run id, which names their temporaries and records."""
    with _gate:
        while _gate_run[0] not in (None, run):
            _gate.wait()
        _gate_run[0] = run
        _gate_run[1] += 1
        os.environ[files.RUN_ENV] = run


def _leave() -> None:
    with _gate:
        _gate_run[1] -= 1
        if _gate_run[1] == 0:
            _gate_run[0] = None
            _gate.notify_all()


def _bpy_worker(run: str, log_dir: str) -> Worker:
    """This thread's bpy worker for `run`; one left from another run is stopped first."""
    current = getattr(_local, "worker", None)
    if current is not None and _local.run == run and not current.stopped:
        return current
    if current is not None:
        current.stop()
    name = f"farm-{socket.gethostname()}-{os.getpid()}-{threading.get_ident() % 10000}"
    from pathlib import Path

    worker = Worker(name, Path(log_dir))
    _local.worker, _local.run = worker, run
    with _all_lock:
        _all[:] = [(r, w) for r, w in _all if not w.stopped] + [(run, worker)]
    return worker


def stop_run(run: str) -> int:
    """Run on every worker by the client (Client.run) when a batch stops: its bpy processes are
    killed (the file in progress is interrupted, its temporaries removed) and its chunks end."""
    _stopped_runs.add(run)
    n = 0
    with _all_lock:
        mine = [w for r, w in _all if r == run]
    for w in mine:
        w.stop()
        n += 1
    return n


def run_chunk(jobs: list[dict], run: str, timeout: float | None, log_dir: str, topic: str) -> list[dict]:
    """Process jobs in order; one outcome per job:
    {"input", "attempt", "reply"} a file's result (ok or failed, as in a local run),
    {"input", "attempt", "died", "reply"} its bpy process died (crashed, killed) while on it,
    {"input", "stopped": True} the batch was stopped before or while it ran.
    """
    from distributed import get_worker

    dask_worker = get_worker()
    where = dask_worker.address

    def event(msg):
        try:
            dask_worker.log_event(topic, msg)
        except Exception:  # the outcome is in the result as well
            pass

    outcomes = []
    _enter(run)
    try:
        for job in jobs:
            if dask_worker.status.name not in ("running", "paused"):  # lost its scheduler: nobody would hear
                _stopped_runs.add(run)
            if run in _stopped_runs:
                outcomes.append({"input": job["input"], "stopped": True})
                continue
            attempt = uuid.uuid4().hex
            done = committed_by(run, job)
            if done is not None:  # written by an attempt whose worker died before it could answer
                reply = {"ok": True, "input": job["input"], "seconds": 0.0, "result": done.get("result"),
                         "finished_earlier": True}
                outcome = {"input": job["input"], "attempt": attempt, "reply": reply, "worker": where}
                event(outcome)
                outcomes.append(outcome)
                continue
            worker = _bpy_worker(run, log_dir)
            reply = worker.process(job, timeout)
            outcome = {"input": job["input"], "attempt": attempt, "reply": reply, "worker": where}
            if run in _stopped_runs and reply.get("worker_died"):
                outcome = {"input": job["input"], "stopped": True}
            elif reply.get("worker_died") and not (timeout and reply.get("seconds", 0.0) >= timeout):
                outcome["died"] = True  # not the file's own failure: the client tries it elsewhere
            event(outcome)
            outcomes.append(outcome)
    finally:
        _leave()
    return outcomes
