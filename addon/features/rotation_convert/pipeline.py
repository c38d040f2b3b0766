"""Planning many targets with each fitted plan's native pass on a worker thread (it needs no Blender data
and releases the GIL) while the main thread reads the next targets' keys and finishes the plans before."""

import collections
import concurrent.futures
import contextlib
from dataclasses import dataclass

IN_FLIGHT = 3  # native passes queued ahead of the plan being finished


class Done:
    """A job run where it is asked for (as concurrent.futures.Future.result gives it)."""

    def __init__(self, f):
        self._f = f

    def result(self):
        return self._f()


@dataclass
class Pending:
    """A plan whose native pass runs on a worker thread: finish() makes the plan (on the main thread, which
    reads Blender data where the native pass could not take the source)."""

    finish: object


def job(pool, f, *args, **kwargs):
    """f(*args, **kwargs) on the pool (a Future), or run when its result is asked for (no pool)."""
    return pool.submit(f, *args, **kwargs) if pool is not None else Done(lambda: f(*args, **kwargs))


def plan_in_order(targets, plan_one, on_error, threaded: bool) -> list:
    """[plan_one(target, pool) for each target] (None results left out), in target order; a Pending result
    is finished at most IN_FLIGHT targets later. ValueError from planning or finishing: on_error(target,
    error) and no plan for it. threaded: a pool of two worker threads (else pool is None). The plans are
    those of planning one by one (each native pass is the same computation on its own arrays)."""
    plans, pending = [], collections.deque()

    def finish_oldest():
        t, p = pending.popleft()
        try:
            plans.append(p.finish())
        except ValueError as err:
            on_error(t, err)

    with concurrent.futures.ThreadPoolExecutor(2) if threaded else contextlib.nullcontext() as pool:
        for t in targets:
            try:
                p = plan_one(t, pool)
            except ValueError as err:
                while pending:  # errors in target order too
                    finish_oldest()
                on_error(t, err)
                continue
            if isinstance(p, Pending):
                pending.append((t, p))
                while len(pending) > IN_FLIGHT:
                    finish_oldest()
            elif p is not None:
                while pending:  # the plans in target order
                    finish_oldest()
                plans.append(p)
        while pending:
            finish_oldest()
    return plans
