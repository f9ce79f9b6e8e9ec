"""Independent runs of one analysis on the cores the campaign allows it: :func:`run_tasks`.

A campaign case runs in one worker process on one core. When the campaign has fewer
cases left than workers, the executor lets a running case use the idle cores too
(:func:`validation.campaign.executor.core_allowance`, 1 by default and outside a campaign
worker; :func:`set_cores` sets it for a Python session or a benchmark). A method with
independent runs (the ramp-down's rates, the bifurcation diagram's branches) hands them to
:func:`run_tasks`, which runs them one after the other while the allowance is 1, and in a
pool of spawned processes while it is more — never more at once than the allowance at the
moment a run starts. The results come back in the order of the tasks, whichever finishes
first, and every run is the same deterministic computation wherever it runs, so a result
does not depend on the allowance (tested). The pool's processes die with the case's
process (``die_with_parent``) and leave interrupts to the campaign's parent; a pool is
shut down when its tasks are done.
"""

from __future__ import annotations

import os

#: cores for this process outside a campaign worker (:func:`set_cores`), None: the
#: executor's allowance
_CORES: int | None = None

_THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def set_cores(n: int | None) -> None:
    """Let the analyses of this process use ``n`` cores for independent runs (None: what
    the campaign executor allows, 1 outside a campaign worker)."""
    global _CORES
    if n is not None and (not isinstance(n, int) or n < 1):
        from railval.errors import InputError
        raise InputError("validation.stability.parallel.set_cores", "n", n,
                         "a whole number of cores >= 1")
    _CORES = n


def cores() -> int:
    """The cores this analysis may use now (>= 1)."""
    if _CORES is not None:
        return _CORES
    from validation.campaign.executor import core_allowance
    return max(1, int(core_allowance()))


def _pool_init() -> None:
    for key in _THREAD_ENV:
        os.environ.setdefault(key, "1")
    os.environ.setdefault("MPLBACKEND", "Agg")
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    from railval.interrupt import die_with_parent
    die_with_parent()


def _call(fn, args, kwargs):
    return fn(*args, **kwargs)


def run_tasks(fn, tasks: list, *, poll_s: float = 0.5) -> list:
    """``[fn(*args, **kwargs) for args, kwargs in tasks]`` (a task is ``(args,)`` or
    ``(args, kwargs)``), on up to :func:`cores` processes.

    While the allowance is 1 the tasks run here, in order. When it is more (read again
    before every task starts), the remaining tasks go to a pool of spawned processes
    with at most that many running at once; this process then only waits. ``fn`` and the
    arguments must pickle (module-level functions, plain data). An exception of a task is
    raised here, after the running ones are cancelled."""
    tasks = [(t[0], t[1] if len(t) > 1 else {}) for t in tasks]
    results: list = [None] * len(tasks)
    nxt = 0
    pool = None
    running: dict = {}
    try:
        while nxt < len(tasks) or running:
            allowed = cores()
            if pool is None and (allowed <= 1 or len(tasks) - nxt <= 1) and not running:
                args, kwargs = tasks[nxt]
                results[nxt] = fn(*args, **kwargs)
                nxt += 1
                continue
            if pool is None:
                import multiprocessing
                from concurrent.futures import ProcessPoolExecutor
                pool = ProcessPoolExecutor(
                    max_workers=min(allowed, len(tasks) - nxt),
                    mp_context=multiprocessing.get_context("spawn"), initializer=_pool_init)
                size = pool._max_workers
            while nxt < len(tasks) and len(running) < min(allowed, size):
                args, kwargs = tasks[nxt]
                running[pool.submit(_call, fn, args, kwargs)] = nxt
                nxt += 1
            from concurrent.futures import FIRST_COMPLETED, wait
            done, _ = wait(list(running), timeout=poll_s, return_when=FIRST_COMPLETED)
            for fut in done:
                results[running.pop(fut)] = fut.result()
    finally:
        if pool is not None:
            if running:             # an exception or an interrupt: no run outlives it
                for proc in list((getattr(pool, "_processes", None) or {}).values()):
                    try:
                        proc.kill()
                    except (OSError, ValueError):
                        pass
            pool.shutdown(wait=not running, cancel_futures=True)
    return results
