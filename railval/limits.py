"""The documented limits of railval's inputs, as small checks that raise
:class:`railval.errors.InputError` (exit 2, one line, before any computation).

Each limit has a reason an engineer can check (``docs/guide/errors.md``, "Limits"):

* **workers** (``--workers`` of ``nightly``, ``optimize``, the tolerance maps): at most
  :data:`WORKERS_PER_CPU` × the CPUs this process may use (:func:`usable_cpus`). A worker
  is one single-threaded process that computes one case or one evaluation on one core;
  more workers than that only queue on the same cores while each holds its own model in
  memory, and a slip such as ``--workers 1000000`` would fork until the machine runs out
  of memory.
* **campaign cases**: at most :data:`MAX_CASES` per campaign (the default campaign has
  209). The run folder holds one record per case and the quickest case (the 17-DOF
  linear analysis) takes about half a second: 10 000 cases are over an hour on 2 cores
  even for it, days for the nonlinear analyses.
* **track length**, tied to the memory a run needs: a synthesised or resampled track
  takes :data:`TRACK_BYTES_PER_POINT` per grid point and a nonlinear run
  :data:`HISTORY_BYTES_PER_SAMPLE` per output sample of its time histories; together
  they must fit in :data:`MEMORY_FRACTION` of the machine's physical memory
  (:func:`memory_budget_bytes`).
* **speeds**: at most :data:`MAX_SPEED_KMH`, above the wheel-on-rail speed record
  (574.8 km/h, TGV V150, 3 April 2007) by a wide margin. The model's data (contact
  tables, creep laws, suspension characteristics) have no meaning far beyond that, a
  linear comfort spectrum's frequency grid grows with the speed (1e9 km/h asked for
  16 GiB), and a run over a few hundred metres would last less than a time step.
"""

from __future__ import annotations

import math
import os

from railval.errors import InputError

#: workers per usable CPU (see the module docstring)
WORKERS_PER_CPU = 4
#: most cases of one campaign
MAX_CASES = 10_000
#: fraction of the physical memory one command may plan to use
MEMORY_FRACTION = 0.5
#: bytes per grid point of a track while it is synthesised and written (measured:
#: ``railval track erri`` of 1e5 m and 1e6 m at 0.25 m, peak resident memory 0.41 and
#: 2.36 GB: 540 B per point; rounded up)
TRACK_BYTES_PER_POINT = 600
#: bytes per output sample of a nonlinear run's time histories (measured: ``railval
#: simulate original --speed 300`` over 600 m and 20 000 m, peak resident memory 0.34
#: and 0.55 GB: 2.85 kB per sample of the car's 98 channels once the track is taken
#: off — the sensors, the collected arrays and the frame; rounded up)
HISTORY_BYTES_PER_SAMPLE = 3000
#: fixed memory of a nonlinear run besides track and histories (interpreter, exudyn, the
#: contact tables: about 0.35 GB peak resident memory measured on a 200 m run)
RUN_BASE_BYTES = 500 * 2**20
#: highest speed accepted [km/h]
MAX_SPEED_KMH = 1000.0


def usable_cpus() -> int:
    """The CPUs this process may run on (its affinity mask; ``os.cpu_count()`` where the
    platform has none), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def max_workers() -> int:
    """The most worker processes a command may start: :data:`WORKERS_PER_CPU` ×
    :func:`usable_cpus`."""
    return WORKERS_PER_CPU * usable_cpus()


def check_workers(n, source: str = "command line", field: str = "--workers") -> int:
    """``n`` as the number of worker processes, if it is an integer in
    [1, :func:`max_workers`]; else an :class:`InputError`."""
    limit = max_workers()
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= limit:
        raise InputError(source, field, n,
                         f"an integer from 1 to {limit} ({WORKERS_PER_CPU} per usable CPU, "
                         f"{usable_cpus()} here: a worker computes on one core)")
    return n


def check_case_count(n: int, source, field: str = "analyses") -> int:
    """``n`` cases, if at most :data:`MAX_CASES`; else an :class:`InputError` with the
    count."""
    if n > MAX_CASES:
        raise InputError(source, field, f"{n} cases",
                         f"at most {MAX_CASES} cases in one campaign (the default campaign "
                         "has 209): split the campaign or shorten its axes")
    return n


def physical_memory_bytes() -> int:
    """The machine's physical memory [bytes] (``sysconf``; 8 GiB where unknown)."""
    try:
        return int(os.sysconf("SC_PHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 8 * 2**30


def memory_budget_bytes() -> int:
    """What one command may plan to hold: :data:`MEMORY_FRACTION` of the physical
    memory [bytes]."""
    return int(MEMORY_FRACTION * physical_memory_bytes())


def _gib(n: float) -> str:
    return f"{n / 2**30:.3g} GiB"


def track_bytes(length_m: float, dx_m: float = 0.25) -> float:
    """Memory [bytes] a track of ``length_m`` on a ``dx_m`` grid needs."""
    return (length_m / dx_m + 1.0) * TRACK_BYTES_PER_POINT


def max_track_length_m(dx_m: float = 0.25) -> float:
    """The longest track [m] on a ``dx_m`` grid that fits the memory budget."""
    return memory_budget_bytes() / TRACK_BYTES_PER_POINT * dx_m


def check_track_length(length_m: float, dx_m: float = 0.25, source: str = "command line",
                       field: str = "--length") -> float:
    """``length_m`` [m] if a track of that length on a ``dx_m`` [m] grid fits in
    memory (:func:`max_track_length_m`); else an :class:`InputError`."""
    if not (math.isfinite(length_m) and length_m > 0):
        raise InputError(source, field, length_m, "a finite length > 0 [m]")
    need = track_bytes(length_m, dx_m)
    if need > memory_budget_bytes():
        raise InputError(source, field, length_m,
                         f"at most {max_track_length_m(dx_m):.4g} m at a {dx_m:g} m grid: "
                         f"the track would need {_gib(need)}, more than "
                         f"{MEMORY_FRACTION:.0%} of this machine's "
                         f"{_gib(physical_memory_bytes())}")
    return length_m


def run_bytes(length_m: float, speed_m_s: float, dx_m: float = 0.25,
              output_step_s: float = 4e-3, vehicles: int = 1) -> float:
    """Memory [bytes] of a nonlinear run over ``length_m`` [m] at ``speed_m_s`` [m/s]:
    the track, the time histories (one sample every ``output_step_s`` [s]; a train of
    ``vehicles`` cars has that many times the channels) and the fixed part."""
    samples = length_m / speed_m_s / output_step_s + 1.0
    return (RUN_BASE_BYTES + track_bytes(length_m, dx_m)
            + samples * HISTORY_BYTES_PER_SAMPLE * max(1, vehicles))


def check_run_length(length_m: float, speed_kmh: float, dx_m: float = 0.25,
                     output_step_s: float = 4e-3, vehicles: int = 1,
                     source: str = "command line", field: str = "--length") -> float:
    """``length_m`` [m] if a nonlinear run over it at ``speed_kmh`` [km/h] fits in the
    memory budget (:func:`run_bytes`); else an :class:`InputError` with the longest
    that fits."""
    check_speed_kmh(speed_kmh, source, "--speed")
    if not (math.isfinite(length_m) and length_m > 0):
        raise InputError(source, field, length_m, "a finite length > 0 [m]")
    v = speed_kmh / 3.6
    need = run_bytes(length_m, v, dx_m, output_step_s, vehicles)
    budget = memory_budget_bytes()
    if need > budget:
        per_m = (TRACK_BYTES_PER_POINT / dx_m
                 + HISTORY_BYTES_PER_SAMPLE * max(1, vehicles) / (v * output_step_s))
        longest = max(0.0, (budget - RUN_BASE_BYTES) / per_m)
        raise InputError(source, field, length_m,
                         f"at most {longest:.4g} m at {speed_kmh:g} km/h: the run would "
                         f"need {_gib(need)} for its track and time histories, more than "
                         f"{MEMORY_FRACTION:.0%} of this machine's "
                         f"{_gib(physical_memory_bytes())}")
    return length_m


def check_speed_kmh(v, source: str = "command line", field: str = "--speed") -> float:
    """``v`` [km/h] if finite, > 0 and at most :data:`MAX_SPEED_KMH`; else an
    :class:`InputError`."""
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(source, field, v, "a speed [km/h]") from None
    if not (math.isfinite(x) and 0 < x <= MAX_SPEED_KMH):
        raise InputError(source, field, v,
                         f"a speed in (0, {MAX_SPEED_KMH:g}] km/h (far above the "
                         "wheel-on-rail record of 574.8 km/h, where the model's data "
                         "hold)")
    return x


def check_speeds_kmh(speeds, source: str = "command line", field: str = "--speeds") -> list:
    """Every speed of ``speeds`` [km/h] checked by :func:`check_speed_kmh` (the message
    names the list)."""
    out = []
    for v in speeds:
        try:
            out.append(check_speed_kmh(v, source, field))
        except InputError as exc:
            raise InputError(source, field, ",".join(f"{s:g}" if isinstance(s, float)
                                                     else str(s) for s in speeds),
                             exc.expected) from None
    return out


def check_track_covers(track_length_m: float, length_m: float, source,
                       field: str = "--length") -> float:
    """``length_m`` [m] if the track (defined over ``track_length_m`` [m], e.g. a
    measured track file) holds it; else an :class:`InputError` naming what the track
    holds — a run never covers less than it was asked without saying so."""
    if length_m > track_length_m * (1 + 1e-9):
        raise InputError(source, field, length_m,
                         f"at most the track's {track_length_m:.6g} m (the track file "
                         "is shorter: give a --length within it, or a longer file)")
    return length_m


def check_simulated_time(duration_s: float, step_s: float, min_steps: int = 50,
                         source: str = "command line", field: str = "--length") -> float:
    """``duration_s`` [s] if a run of that length holds at least ``min_steps`` time
    steps of ``step_s`` [s]; else an :class:`InputError` (a run that ends within a few
    steps has computed nothing)."""
    if not duration_s >= min_steps * step_s:
        raise InputError(source, field, f"{duration_s:.3g} s of simulated time",
                         f"at least {min_steps} time steps ({min_steps * step_s:g} s): a "
                         "longer track or a lower speed")
    return duration_s


def check_reference_design(reference, designs, source: str = "command line",
                           field: str = "--reference") -> str:
    """``reference`` if it is one of the ``designs`` of the run (the design the
    improvements are computed against must have been run); else an
    :class:`InputError` listing them."""
    designs = [str(d) for d in designs]
    if reference not in designs:
        raise InputError(source, field, reference,
                         f"one of the designs of this run {designs} (the improvements "
                         "are computed against it)")
    return reference
