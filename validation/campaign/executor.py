"""Run cases as independent tasks: a local process pool or Dask; time limit; isolation.

* :func:`execute_case` runs ONE case where it is called (in a worker): imports the
  analysis' ``run`` by name, calls it, checks the result against the contract
  (:func:`validation.campaign.registry.normalize_result`) and turns an exception into a ``failed``
  (or, for :class:`railval.errors.SimulationError`, ``diverged``) result with the traceback;
  a result that is not ``ok`` keeps no metrics (a stopped run gives its status, no numbers).
* :class:`LocalBackend`: ``N`` single-process ``concurrent.futures.ProcessPoolExecutor``
  "slots" (spawn context, so nothing is inherited but the case). A case over its time limit
  gets its slot's worker process killed (SIGKILL) and the slot replaced — only that case is
  lost, recorded as ``timeout``; a worker that dies (segfault) is recorded as ``failed``.
* :class:`DaskBackend`: ``distributed.Client(address)``, or a ``LocalCluster`` of one-thread
  worker processes. Tasks are submitted no faster than the cluster has threads, so a task
  starts when submitted and its time limit is counted from then; a task over its limit is
  cancelled and its worker restarted through the nanny.
* :func:`run_cases` drives either backend with progress (a tqdm bar on a terminal, plain
  periodic lines in a log, :class:`PlainProgress`) and calls ``on_done``
  for every finished case (in the parent, which alone writes the run folder).

Cores of a case: a case gets one core (:func:`core_allowance` is 1). When no case is
left to start and fewer cases run than there are slots, :func:`run_cases` gives the idle
slots' cores to the running cases (:func:`share_idle_cores`: one by one, the longest
running first) and the :class:`LocalBackend` tells each worker its allowance through a
shared integer of its slot, read by :func:`core_allowance` in the worker whenever the
case is about to start an independent run (``validation.stability.parallel.run_tasks``).
No new case can claim a slot then (none is pending), so the machine is never
oversubscribed; a worker that is killed holds nothing (the parent alone writes the
integers). Inline and Dask cases keep one core.
"""

from __future__ import annotations

import os
import signal
import sys
import time
import traceback
from collections import deque

from validation.campaign import registry

#: thread counts of numerical libraries in worker processes (one case = one core)
_THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
_POLL_S = 0.5
#: the core allowance of this worker process (a slot's shared integer), None: 1
_ALLOWANCE = None


def core_allowance() -> int:
    """Cores the case running in this process may use now (1 unless the executor gave it
    the cores of idle slots; see the module docstring)."""
    a = _ALLOWANCE
    if a is None:
        return 1
    try:
        return max(1, int(a.value))
    except (AttributeError, ValueError):
        return 1


def share_idle_cores(running: list, capacity: int, pending: int) -> dict:
    """Cores per running case: one each, and when nothing is ``pending`` the
    ``capacity`` left over shared out one by one, in the order of ``running`` (the
    earliest started first). Never more than ``capacity`` in total."""
    out = {h: 1 for h in running}
    if pending or not running:
        return out
    spare = max(0, int(capacity) - len(running))
    i = 0
    while spare > 0:
        out[running[i % len(running)]] += 1
        spare -= 1
        i += 1
    return out


def _utc() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def execute_case(case: dict, target: str) -> dict:
    """Run one case in this process and return its result (never raises for a failure of
    the analysis)."""
    from railval.errors import SimulationError
    started, t0 = _utc(), time.perf_counter()
    try:
        func = registry.load(target)
        result = registry.normalize_result(func(case), case.get("case_id", "?"))
        if result["status"] != "ok" and result["metrics"]:
            # a derailed or diverged run gives its status, never numbers
            result["info"]["metrics_dropped"] = sorted(result["metrics"])
            result["metrics"] = {}
    except SimulationError as exc:
        result = _failure("diverged", f"{type(exc).__name__}: {exc}\n"
                          + traceback.format_exc())
    except Exception as exc:  # noqa: BLE001 — failure isolation is the point
        result = _failure("failed", f"{type(exc).__name__}: {exc}\n" + traceback.format_exc())
    result["wall_time_s"] = round(time.perf_counter() - t0, 3)
    result["started_utc"], result["finished_utc"] = started, _utc()
    result["worker"] = {"pid": os.getpid()}
    from railval.provenance import provenance
    result["provenance"] = dict(provenance(), **result["provenance"])
    return result


def _failure(status: str, error: str) -> dict:
    return {"status": status, "metrics": {}, "arrays": {}, "timeseries": None, "info": {},
            "provenance": {}, "error": error}


def timeout_result(case: dict, limit_s: float, elapsed_s: float) -> dict:
    result = _failure("timeout", f"time limit of {limit_s:g} s exceeded: the worker was "
                      f"stopped after {elapsed_s:.1f} s")
    result["wall_time_s"] = round(elapsed_s, 3)
    from railval.provenance import provenance
    result["provenance"] = provenance()
    return result


def _worker_init(allowance=None) -> None:
    """Worker set-up: one thread per numerical library; Ctrl-C and SIGTERM are the
    parent's to handle (it stops the workers), so an interrupted run never records a
    case as failed because its worker caught the signal first; ``allowance``: the slot's
    shared core count (:func:`core_allowance`)."""
    global _ALLOWANCE
    _ALLOWANCE = allowance
    for key in _THREAD_ENV:
        os.environ.setdefault(key, "1")
    os.environ.setdefault("MPLBACKEND", "Agg")
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    from railval.interrupt import die_with_parent
    die_with_parent()           # a worker never outlives the campaign that started it


# --------------------------------------------------------------------------- local
class _Slot:
    def __init__(self, context):
        from concurrent.futures import ProcessPoolExecutor
        #: the worker's core allowance, written by the parent only (no lock: a killed
        #: worker cannot leave it held)
        self.cores = context.RawValue("i", 1)
        self.pool = ProcessPoolExecutor(max_workers=1, mp_context=context,
                                        initializer=_worker_init, initargs=(self.cores,))
        self.pid = self.pool.submit(os.getpid).result()
        self.future = None

    def kill(self) -> None:
        try:
            os.kill(self.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self.pool.shutdown(wait=False, cancel_futures=True)


class LocalBackend:
    """``workers`` slots, each a one-process ``ProcessPoolExecutor`` (spawn by default)."""

    name = "local"

    def __init__(self, workers: int = 2, start_method: str = "spawn"):
        import multiprocessing
        self.workers = max(1, int(workers))
        self.start_method = start_method
        self._context = multiprocessing.get_context(start_method)
        self._slots: list = [None] * self.workers

    @property
    def capacity(self) -> int:
        return self.workers

    def describe(self) -> dict:
        return {"backend": "local", "workers": self.workers, "start_method": self.start_method}

    def submit(self, case: dict, target: str):
        for i, slot in enumerate(self._slots):
            if slot is None:
                slot = self._slots[i] = _Slot(self._context)
            if slot.future is None:
                slot.cores.value = 1
                slot.future = slot.pool.submit(execute_case, case, target)
                return i
        raise RuntimeError("no free slot")

    def set_cores(self, cores: dict) -> None:
        """Tell each running case (handle → cores) how many cores it may use."""
        for h, n in cores.items():
            slot = self._slots[h]
            if slot is not None:
                slot.cores.value = int(n)

    def wait(self, handles, timeout: float):
        """Finished handles → result (an exception from a dead worker becomes ``failed``)."""
        from concurrent.futures import FIRST_COMPLETED, wait
        futures = {self._slots[h].future: h for h in handles}
        done, _ = wait(list(futures), timeout=timeout, return_when=FIRST_COMPLETED)
        out = {}
        for fut in done:
            h = futures[fut]
            try:
                out[h] = fut.result()
            except Exception as exc:  # noqa: BLE001 — the worker process died
                out[h] = _failure("failed", f"worker process died ({type(exc).__name__}: "
                                  f"{exc}); it was replaced")
                self._slots[h].kill()
                self._slots[h] = None
                continue
            self._slots[h].future = None
        return out

    def kill(self, handle) -> None:
        slot = self._slots[handle]
        if slot is not None:
            slot.kill()
        self._slots[handle] = None

    def close(self, kill: bool = False) -> None:
        for i, slot in enumerate(self._slots):
            if slot is None:
                continue
            if kill or slot.future is not None:
                slot.kill()
            else:
                slot.pool.shutdown(wait=True)
            self._slots[i] = None


class InlineBackend:
    """Cases run one after the other in this process (the analysis commands of the
    command line: ``railval comfort …`` runs its cases as a campaign would, without worker
    processes). A case runs when it is submitted; no time limit can stop it (a limit
    would need a process to kill), and Ctrl-C stops it where it is."""

    name = "inline"
    capacity = 1

    def __init__(self):
        self._done: dict = {}
        self._seq = 0

    def describe(self) -> dict:
        return {"backend": "inline", "workers": 1}

    def submit(self, case: dict, target: str):
        self._seq += 1
        self._done[self._seq] = execute_case(case, target)
        return self._seq

    def wait(self, handles, timeout: float):
        return {h: self._done.pop(h) for h in handles if h in self._done}

    def kill(self, handle) -> None:
        self._done.pop(handle, None)

    def close(self, kill: bool = False) -> None:
        self._done.clear()


# --------------------------------------------------------------------------- dask
#: scheduler settings of the local Dask cluster (recommended for a remote one too): a
#: worker holds no more tasks than threads, so a submitted task is running and its time
#: limit counts from submission; a case that kills its worker is retried once, then failed
DASK_SCHEDULER_CONFIG = {"distributed.scheduler.worker-saturation": 1.0,
                         "distributed.scheduler.allowed-failures": 1}


class DaskBackend:
    """Cases as Dask tasks on ``distributed.Client(address)`` or on a new LocalCluster."""

    name = "dask"

    def __init__(self, address: str | None = None, workers: int = 2):
        import logging

        from distributed import Client, LocalCluster
        self.address = address
        self._cluster = None
        if address:
            self.client = Client(address, timeout="30s")
        else:
            import dask
            env = {k: "1" for k in _THREAD_ENV}
            env["MPLBACKEND"] = "Agg"
            with dask.config.set(DASK_SCHEDULER_CONFIG):
                self._cluster = LocalCluster(n_workers=max(1, int(workers)),
                                             threads_per_worker=1, processes=True,
                                             dashboard_address=":0",
                                             silence_logs=logging.ERROR, env=env)
            self.client = Client(self._cluster)
        self._futures: dict = {}
        self._seq = 0

    @property
    def capacity(self) -> int:
        return max(1, sum(self.client.nthreads().values()))

    def describe(self) -> dict:
        return {"backend": "dask", "scheduler": self.address or "LocalCluster",
                "threads": self.capacity}

    def submit(self, case: dict, target: str):
        self._seq += 1
        key = f"railval-case-{case['case_id']}-{os.getpid()}-{self._seq}"
        self._futures[key] = self.client.submit(execute_case, case, target, key=key,
                                                pure=False, retries=0)
        return key

    def wait(self, handles, timeout: float):
        from distributed import wait
        futures = [self._futures[h] for h in handles]
        try:
            wait(futures, timeout=timeout, return_when="FIRST_COMPLETED")
        except Exception:  # noqa: BLE001 — distributed's TimeoutError: nothing finished
            pass
        out = {}
        for h in handles:
            fut = self._futures[h]
            if fut.status == "finished":
                out[h] = fut.result()
            elif fut.status in ("error", "cancelled"):
                try:
                    exc = fut.exception()
                except Exception as e:  # noqa: BLE001
                    exc = e
                out[h] = _failure("failed", f"Dask task failed ({type(exc).__name__}: {exc})")
            else:
                continue
            del self._futures[h]
        return out

    def kill(self, handle) -> None:
        fut = self._futures.pop(handle, None)
        workers = [w for w, keys in self.client.processing().items() if handle in keys]
        if fut is not None:
            fut.cancel()
        if workers:
            self.client.restart_workers(workers, raise_for_error=False)

    def close(self, kill: bool = False) -> None:
        if self.client is None:
            return
        for fut in self._futures.values():
            fut.cancel()
        self._futures.clear()
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()
        self.client = self._cluster = None


# --------------------------------------------------------------------------- driver
#: seconds between two plain progress lines (stderr not a terminal, e.g. a log file)
PROGRESS_INTERVAL_S = 15.0


class PlainProgress:
    """Progress as plain lines on ``stream`` (a log file, a CI log): at most one every
    ``interval_s`` seconds (also while no case finishes: it names the running ones), one
    per failed case, and one at the end — the part of tqdm's interface that
    :func:`run_cases` uses."""

    def __init__(self, total: int, initial: int = 0, interval_s: float = PROGRESS_INTERVAL_S,
                 stream=None, prefix: str = "railval nightly"):
        self.total, self.n = total, initial
        self.interval_s = float(interval_s)
        self.stream = stream or sys.stderr
        self.prefix = prefix
        self.postfix = ""
        self.running: list = []
        self._t0 = time.monotonic()
        self._last = self._t0

    def _line(self, text: str) -> None:
        print(f"{self.prefix}: {text}", file=self.stream, flush=True)

    def write(self, text: str) -> None:
        self._line(text)

    def set_postfix_str(self, text: str) -> None:
        self.postfix = text

    def update(self, n: int = 1) -> None:
        self.n += n
        self.tick()

    def tick(self, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last < self.interval_s:
            return
        self._last = now
        done = "done" if self.n >= self.total else "finished"
        text = (f"{self.n}/{self.total} cases {done} after {now - self._t0:.0f} s"
                + (f" ({self.postfix.replace('=', ' ')})" if self.postfix else ""))
        if self.running and self.n < self.total:
            text += f"; running: {', '.join(self.running[:3])}" + (
                f" and {len(self.running) - 3} more" if len(self.running) > 3 else "")
        self._line(text)

    def close(self) -> None:
        if self.n or self.total:
            self.tick(force=True)


class _NoProgress:
    def write(self, text): pass
    def set_postfix_str(self, text): pass
    def update(self, n=1): pass
    def tick(self, force=False): pass
    def close(self): pass
    running: list = []


def progress_bar(total: int, initial: int, enabled: bool, interval_s=None):
    """A tqdm bar on a terminal, :class:`PlainProgress` lines otherwise, or nothing."""
    if not enabled or not total:
        return _NoProgress()
    if sys.stderr.isatty() and interval_s is None:
        from tqdm import tqdm
        bar = tqdm(total=total, initial=initial, unit="case", desc="nightly",
                   file=sys.stderr, dynamic_ncols=True, mininterval=0.5)
        bar.tick = lambda force=False: None
        bar.running = []
        return bar
    return PlainProgress(total, initial, PROGRESS_INTERVAL_S if interval_s is None
                         else interval_s)


def run_cases(cases: list, backend, on_done, *, targets: dict, time_limit_s=None,
              progress: bool = True, initial: int = 0, total: int | None = None,
              progress_interval_s: float | None = None) -> None:
    """Run ``cases`` on ``backend``; ``on_done(case, result)`` in the parent for each.

    ``targets``: analysis kind → ``"module:function"``. ``time_limit_s`` overrides every
    case's own ``time_limit_s``. ``initial``/``total`` set the progress (resume); the
    progress is a tqdm bar on a terminal and plain lines every ``progress_interval_s``
    (default :data:`PROGRESS_INTERVAL_S`) otherwise (given, plain lines always)."""
    pending = deque(cases)
    inflight: dict = {}           # handle -> (case, start, limit)
    counts: dict = {}
    bar = progress_bar(total if total is not None else len(cases), initial,
                       progress and bool(cases), progress_interval_s)
    try:
        while pending or inflight:
            while pending and len(inflight) < backend.capacity:
                case = pending.popleft()
                handle = backend.submit(case, targets[case["kind"]])
                limit = float(time_limit_s or case["time_limit_s"])
                inflight[handle] = (case, time.monotonic(), limit)
            now = time.monotonic()
            nearest = min(start + limit for _, start, limit in inflight.values())
            done = backend.wait(list(inflight), timeout=max(0.01, min(_POLL_S, nearest - now)))
            finished = []
            for handle, result in done.items():
                finished.append((inflight.pop(handle)[0], result))
            now = time.monotonic()
            for handle in [h for h, (_, s, lim) in inflight.items() if now - s > lim]:
                case, start, limit = inflight.pop(handle)
                backend.kill(handle)
                finished.append((case, timeout_result(case, limit, now - start)))
            if hasattr(backend, "set_cores") and inflight:
                order = sorted(inflight, key=lambda h: inflight[h][1])
                backend.set_cores(share_idle_cores(order, backend.capacity, len(pending)))
            for case, result in finished:
                on_done(case, result)
                counts[result["status"]] = counts.get(result["status"], 0) + 1
                if result["status"] in registry.FAILURE_STATUSES:
                    first = (result.get("error") or "").strip().splitlines()
                    bar.write(f"{result['status']}: {case['case_id']}: "
                              f"{first[0] if first else ''}")
                bar.set_postfix_str(" ".join(f"{k}={v}" for k, v in sorted(counts.items())))
                bar.running = [c["case_id"] for c, _, _ in inflight.values()]
                bar.update(1)
            bar.running = [c["case_id"] for c, _, _ in inflight.values()]
            bar.tick()
    finally:
        bar.close()
