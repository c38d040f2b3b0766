"""The batch on a Dask cluster (issue 23): `--scheduler tcp://HOST:PORT`.

The runner plans, logs, shows progress and writes the summary exactly as for a local run; this
engine only replaces its worker processes. It takes the runner's queue of jobs in chunks, keeps
two chunks per Dask worker thread on the cluster (dask_tasks.run_chunk), and hands every file's
outcome back to the runner's record() as the workers' events arrive.

Faults:
- a file's bpy process dies under it (a crash, a kill): the file is tried again alone, on another
  worker when there is one, up to --tries times, then failed with the reason;
- a Dask worker dies: the scheduler runs its chunk again elsewhere; files that chunk had finished
  are answered from their records (not written again), the one in progress starts over. After
  the scheduler's allowed-failures (its config, default 3) Dask gives up on the chunk: its file in
  progress is failed with that reason and the rest are queued again;
- the scheduler dies: the batch stops (exit code 75, EX_TEMPFAIL) with that reason; finished
  files are complete and a re-run skips them.
"""

import concurrent.futures
import logging
import pickle
import queue
import threading
import time

from . import dask_tasks

LOST = 75  # exit code: the cluster went away; run again to resume (sysexits EX_TEMPFAIL)
CONNECT_TIMEOUT = 20.0  # s to reach the scheduler
WORKER_WAIT = 60.0  # s to wait for a first worker


def add_arguments(parser) -> None:
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="run the files on the Dask cluster whose scheduler is at ADDRESS (tcp://HOST:PORT); "
                             "-j is then the cluster's business")
    parser.add_argument("--chunk", type=int, default=None, metavar="N",
                        help="with --scheduler: files per Dask task (default: files / (4 x worker threads), 1 to 32, "
                             "smaller near the end)")
    parser.add_argument("--tries", type=int, default=3, metavar="N",
                        help="with --scheduler: tries for a file whose worker dies under it (default 3)")


def validate(args) -> str | None:
    if args.scheduler is None:
        return None
    import importlib.util

    if importlib.util.find_spec("distributed") is None:
        import bpy

        if bpy.app.binary_path:  # a desktop Blender
            return ("--scheduler needs the Python package distributed (2026.11.0, as scripts/requirements.txt) in "
                    f"Blender's Python: install it into {bpy.utils.user_resource('SCRIPTS', path='modules')} "
                    "(pip install --target; docs/farm.md says how)")
        return ("--scheduler needs the Python package distributed (2026.11.0, as scripts/requirements.txt) "
                "in this Python; scripts/batch has it")
    if args.chunk is not None and args.chunk < 1:
        return f"--chunk must be at least 1 (got {args.chunk})"
    if args.tries < 1:
        return f"--tries must be at least 1 (got {args.tries})"
    return None


class _Call:
    """fn(*args) as a pickle whose loading makes the call: submitted as pickle.loads(bytes), it runs on a
    worker (whose preload can import the add-on) while the scheduler, which unpickles task graphs,
    only ever sees bytes and needs no Blender."""

    def __init__(self, fn, *args):
        self.fn, self.args = fn, args

    def __reduce__(self):
        return self.fn, self.args


def _opaque(fn, *args) -> bytes:
    return pickle.dumps(_Call(fn, *args))


def chunk_size(files: int, threads: int) -> int:
    """Four chunks per worker thread at least (the last chunks even out), at most 32 files each."""
    return max(1, min(32, files // max(1, 4 * threads)))


class Farm:
    """The runner's engine for one batch on a Dask cluster (runner.run(..., engine=Farm(args)))."""

    def __init__(self, args):
        self.address = args.scheduler
        self.chunk = args.chunk
        self.tries = args.tries
        self.timeout = args.timeout
        self.stopping = threading.Event()
        self._abort = None
        self.client = None
        self.events = queue.Queue()

    def abort(self):
        """(reason, exit code) once the cluster is lost, else None: the runner then stops the batch."""
        return self._abort

    def stop(self):
        self.stopping.set()

    def _lose(self, why: str):
        if self._abort is None:
            self._abort = (f"lost the Dask scheduler at {self.address} ({why}); finished files are complete: "
                           "run the same command again to resume", LOST)

    def _connect(self):
        from distributed import Client

        for name in ("distributed", "tornado", "asyncio"):  # their reconnect tracebacks: we say it once
            logging.getLogger(name).setLevel(logging.CRITICAL)
        try:
            self.client = Client(self.address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except Exception as err:  # noqa: BLE001 - unreachable, refused, a malformed address: all said the same way
            self._abort = (f"cannot reach the Dask scheduler at {self.address}: {err}", LOST)
            return False
        try:
            self.client.wait_for_workers(1, timeout=WORKER_WAIT)
        except Exception:  # noqa: BLE001 - a timeout, or the scheduler gone meanwhile
            self._abort = (f"the Dask cluster at {self.address} has no workers (waited {WORKER_WAIT:g} s)", LOST)
            return False
        return True

    def _threads(self) -> tuple[int, list[str]]:
        workers = self.client.scheduler_info(n_workers=-1)["workers"]
        return max(1, sum(w.get("nthreads", 1) for w in workers.values())), sorted(workers)

    def drain(self, pending, work_of, record, run_id: str, log_dir) -> None:
        """The runner's drain thread for the whole cluster: takes jobs from `pending` (a queue of
        job dicts), calls record(job, reply) once for every job it took, and returns when the
        queue is empty and every file has an outcome, or when stopped."""
        if pending.empty():  # every file up to date or refused: no cluster needed
            return
        if not self._connect():
            self.stopping.wait()
            return
        topic = f"rotkit-batch-{run_id}"
        self.client.subscribe_topic(topic, self.events.put)
        threads, workers = self._threads()
        chunk = self.chunk or chunk_size(pending.qsize(), threads)
        jobs = {}  # input -> the runner's job
        recorded = set()
        seen_attempts = set()
        tries = {}  # input -> [(worker, error), ...] of its bpy process deaths
        retry = []  # (jobs, workers to avoid) to submit before new ones
        inflight = {}  # future -> its jobs
        n = [0]

        def submit(part, avoid=()):
            n[0] += 1
            others = [w for w in workers if w not in avoid]
            task = _opaque(dask_tasks.run_chunk, [work_of(j) for j in part], run_id, self.timeout, str(log_dir), topic)
            fut = self.client.submit(pickle.loads, task, key=f"rotkit-{run_id}-{n[0]}", pure=False,
                                     workers=others or None, allow_other_workers=True)
            inflight[fut] = part

        def settle(job, reply):
            if job["input"] not in recorded:
                recorded.add(job["input"])
                record(job, reply)

        def outcome(o):
            name = o.get("input")
            job = jobs.get(name)
            if job is None or name in recorded or o.get("stopped") or "reply" not in o:
                return
            if o["attempt"] in seen_attempts:
                return
            seen_attempts.add(o["attempt"])
            if not o.get("died"):
                settle(job, o["reply"])
                return
            tried = tries.setdefault(name, [])
            tried.append((o.get("worker", "?"), o["reply"].get("error", "its worker died")))
            if len(tried) >= self.tries:
                where = ", ".join(sorted({w for w, _ in tried}))
                settle(job, {"ok": False, "input": name, "seconds": o["reply"].get("seconds", 0.0),
                             "error": f"{tried[-1][1]} (on each of its {len(tried)} tries; workers: {where})"})
            else:
                retry.append(([job], {w for w, _ in tried}))

        def finished(fut):
            part = inflight.pop(fut)
            try:
                for o in fut.result():
                    outcome(o)
                return
            except Exception as err:  # noqa: BLE001 - every kind is a file's outcome or the cluster's loss
                from distributed import KilledWorker

                if isinstance(err, concurrent.futures.CancelledError) or self.client.status != "running":
                    self._lose("connection lost")
                    return
                left = [j for j in part if j["input"] not in recorded and not any(j in r[0] for r in retry)]
                if not left:
                    return
                if isinstance(err, KilledWorker):  # Dask gave up: the file in progress each time is the suspect
                    settle(left[0], {"ok": False, "input": left[0]["input"], "error": (
                        "its Dask worker died on each try; Dask gave up on it (the scheduler's "
                        f"allowed-failures: {err})")})
                    if left[1:]:
                        retry.append((left[1:], set()))
                    return
                for j in left:
                    settle(j, {"ok": False, "input": j["input"], "error": f"the cluster could not run it: "
                                                                          f"{type(err).__name__}: {err}"})

        refreshed = time.monotonic()
        while not self.stopping.is_set() and self._abort is None:
            if time.monotonic() - refreshed > 2.0:  # workers come and go
                try:
                    threads, workers = self._threads()
                except Exception:  # noqa: BLE001 - the loss shows in the futures and the status
                    pass
                refreshed = time.monotonic()
            while len(inflight) < 2 * threads:
                if retry:
                    part, avoid = retry.pop(0)
                    submit(part, avoid)
                    continue
                part = []
                # Near the end, smaller chunks (unless --chunk says): the last ones even out between workers.
                size = chunk if self.chunk else max(1, min(chunk, pending.qsize() // (2 * threads)))
                while len(part) < size:
                    try:
                        job = pending.get_nowait()
                    except queue.Empty:
                        break
                    jobs[job["input"]] = job
                    part.append(job)
                if not part:
                    break
                submit(part)
            if not inflight and not retry and pending.empty():
                break
            try:
                ev = self.events.get(timeout=0.1)
                outcome(ev[1])
                while True:
                    outcome(self.events.get_nowait()[1])
            except queue.Empty:
                pass
            for fut in [f for f in inflight if f.done()]:
                finished(fut)
            if self.client.status not in ("running",):
                self._lose(f"client {self.client.status}")
        if self._abort is not None:
            self.stopping.wait()  # the runner stops the batch: it says why
        self._wind_down(run_id, inflight, jobs, recorded, outcome, settle)

    def _wind_down(self, run_id, inflight, jobs, recorded, outcome, settle):
        """After a stop: the workers are told to stop this run (their file in progress is killed and
        its temporaries removed); what the chunks answer in a few seconds is recorded, every other
        file taken is answered as a dead worker's, which the runner records as interrupted (or done,
        when its record was committed just before)."""
        if inflight and self._abort is None:
            try:
                self.client.run(pickle.loads, _opaque(dask_tasks.stop_run, run_id), on_error="ignore")
            except Exception:  # noqa: BLE001 - the scheduler may be gone: then nothing more is heard
                pass
            deadline = time.monotonic() + 8.0
            while inflight and time.monotonic() < deadline:
                for fut in [f for f in inflight if f.done()]:
                    part = inflight.pop(fut)
                    try:
                        for o in fut.result():
                            outcome(o)
                    except Exception:  # noqa: BLE001 - its files are answered below
                        del part
                time.sleep(0.05)
        try:
            while True:
                outcome(self.events.get_nowait()[1])
        except queue.Empty:
            pass
        for name, job in jobs.items():
            if name not in recorded:
                settle(job, {"ok": False, "input": name, "worker_died": True, "exit_code": None, "seconds": 0.0,
                             "error": "the batch was stopping"})
        try:
            self.client.cancel(list(inflight), force=True)
            self.client.close(timeout=5)
        except Exception:  # noqa: BLE001
            pass
