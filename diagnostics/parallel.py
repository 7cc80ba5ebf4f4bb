"""Worker processes for batch work, shared by scoring batches (:mod:`diagnostics.batch`) and dataset generation
(:mod:`simulator.build.executors`): one bounded local process pool and one bounded loop over a Dask cluster.

Local: ``concurrent.futures.ProcessPoolExecutor`` with the ``spawn`` start method (nothing inherited from the
parent). Dask: the tasks of an existing ``distributed`` cluster (an address or a client). Either way at most
``2 ×`` the worker slots of tasks in flight, so the parent's memory does not grow with the number of tasks; results
handed to ``on_result`` in completion order; each worker watches its parent and exits when it is gone.
"""
from __future__ import annotations

import os
import time

from .errors import InputError, RacewaveError, require

__all__ = ["watch_parent", "run_bounded", "run_dask"]


def watch_parent(parent_pid: int, period_s: float = 0.5) -> None:
    """Worker initializer: exit as soon as the parent is gone (killed with SIGKILL, say).

    An orphaned ``ProcessPoolExecutor`` worker otherwise blocks forever on its call queue (it holds the
    queue's write end itself, so it never sees EOF) and keeps the CPU time of a task in flight.
    ``period_s`` is the polling period [s].
    """
    import threading

    def watch():
        while True:
            if os.getppid() != parent_pid:
                os._exit(1)
            time.sleep(period_s)

    threading.Thread(target=watch, name="racewave-parent-watch", daemon=True).start()


def run_bounded(fn, payloads, workers: int, on_result, *, args=(), died: str) -> None:
    """Run ``fn(payload, *args)`` for every payload in ``workers`` spawned processes, at most ``2 × workers``
    in flight, calling ``on_result(result)`` in completion order in the parent.

    ``fn`` must be importable by name (it is pickled by reference). A worker that dies (killed, out of
    memory) raises :class:`RacewaveError` with ``died`` appended (what the user does next); any other
    exception cancels the tasks not yet started and propagates.
    """
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    it = iter(payloads)
    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"), initializer=watch_parent,
                             initargs=(os.getpid(),)) as pool:
        pending = set()

        def fill():
            while len(pending) < 2 * workers:
                p = next(it, None)
                if p is None:
                    return
                pending.add(pool.submit(fn, p, *args))

        fill()
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    pending.discard(fut)
                    on_result(fut.result())
                fill()
        except BrokenProcessPool as exc:
            raise RacewaveError(f"a worker process died ({exc}); {died}") from None
        except BaseException:
            for fut in pending:
                fut.cancel()
            raise


def run_dask(fn, payloads, scheduler, on_result, *, args=(), key, purpose: str, failed: str) -> None:
    """Run ``fn(payload, *args)`` for every payload on a Dask distributed cluster, at most ``2 ×`` its worker
    threads in flight, calling ``on_result(result)`` in completion order in the parent.

    ``scheduler`` is an address (``tcp://host:port``: a client is opened here and closed at the end) or a
    ``distributed.Client`` (left open). ``key(payload)`` is the task's Dask key; ``purpose`` names what needs
    Dask in the error of a missing installation (:func:`diagnostics.errors.require`). ``fn`` must not raise
    (it returns its failures), so a failed task is the worker's or the cluster's: :class:`RacewaveError` with
    ``failed`` appended (what the user does next). An unreachable scheduler is an :class:`InputError`.
    """
    distributed = require("distributed", purpose)
    try:
        client = scheduler if hasattr(scheduler, "submit") else distributed.Client(scheduler, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    own = client is not scheduler
    try:
        n_slots = max(1, sum(client.nthreads().values()))
        it = iter(payloads)
        ac = distributed.as_completed()

        def submit(p):
            ac.add(client.submit(fn, p, *args, pure=False, key=key(p)))

        for _ in range(2 * n_slots):
            p = next(it, None)
            if p is None:
                break
            submit(p)
        for fut in ac:
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001 - fn never raises: the worker or the cluster failed
                raise RacewaveError(f"a Dask task failed ({type(exc).__name__}: {exc}); {failed}") from None
            on_result(res)
            fut.release()
            p = next(it, None)
            if p is not None:
                submit(p)
    finally:
        if own:
            client.close()
