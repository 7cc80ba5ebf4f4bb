"""Where the tasks run: local worker processes or an existing Dask distributed cluster.

Both through :mod:`diagnostics.parallel` (shared with scoring batches). Local processes use
``concurrent.futures.ProcessPoolExecutor`` with the ``spawn`` start method (nothing inherited; numba compiles
or loads its cache in each worker); each worker watches its parent and exits when it is gone. At most
``2 ×`` the worker slots of tasks are in flight, so the parent's memory does not grow with the grid. Results
come back through ``on_result(meta, signals)`` in completion order.
"""
from __future__ import annotations


from racewave.diagnostics.parallel import run_bounded, watch_parent  # noqa: F401 (re-exported)
from racewave.diagnostics.parallel import run_dask as dask_bounded

from .tasks import run_task

__all__ = ["run_local", "run_dask", "watch_parent"]

# ------------------------------------------------------------------------------------------------ executors
def run_local(payloads, workers, simulate, on_result):
    """``run_task(payload, simulate)`` for every payload on ``workers`` local processes
    (:func:`diagnostics.parallel.run_bounded`); ``on_result(meta, signals)`` in completion order."""
    run_bounded(run_task, payloads, workers, lambda res: on_result(*res), args=(simulate,),
                died="the finished runs are kept, rerun with --resume")


def run_dask(payloads, scheduler, simulate, on_result):
    """``run_task(payload, simulate)`` for every payload on the Dask cluster ``scheduler`` (an address or a
    ``distributed.Client``; :func:`diagnostics.parallel.run_dask`); ``on_result(meta, signals)`` in completion
    order."""
    dask_bounded(run_task, payloads, scheduler, lambda res: on_result(*res), args=(simulate,),
                 key=lambda p: f"racewave-{p['recipe_sha256'][:10]}-{p['task']}",
                 purpose="running simulations on a Dask cluster (--scheduler)",
                 failed="the finished runs are kept, rerun with --resume")
