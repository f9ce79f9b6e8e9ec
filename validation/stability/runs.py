"""One stability run of the exudyn model over the lateral ramp (or from above, or a speed
ramp-down) and its verdict: :class:`StabilityRun`, :func:`ramp_run`, :func:`from_above_run`,
:func:`from_above_chain`, :func:`rampdown_run` (methods and criteria:
:mod:`validation.stability.methods`).

Early stop (``early_stop=True``; the rule of :func:`decay_stop`): a run whose leading
wheelset has clearly decayed ends there instead of at the end of its record — after at
least :data:`EARLY_STOP_MIN_RECORD_S` of the analysis window (the ramp-down: of the
deceleration), checked every :data:`EARLY_STOP_CHECK_S`, when the half peak-to-peak of its
lateral displacement relative to the track centre line over the last
:data:`EARLY_STOP_WINDOW_S` is below :data:`EARLY_STOP_FRACTION` of the amplitude floor
(0.01 mm for the 0.1 mm floor) and no larger than over the window before (still
shrinking). The verdict of the shortened record is then ``decaying`` by construction (its
late amplitude is below a tenth of the floor); that the full record gives the same
verdict, the same EN 14363 verdict and the same ramp-down vanishing speed is measured on
real runs (tests/validation/stability/test_early_stop.py, docs/theory/critical-speed.md).
A run that grows needs its whole record: its EN 14363 verdict and ratio, and whether it
finishes without a safeguard stopping it, are taken over the record (a run a safeguard
stops — derailed, diverged — ends already)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railval.errors import InputError
from validation.stability.en14363 import bogie_frame_criterion, lowest_exceeding_speed, sum_y_criterion
from validation.stability.limit_cycle import (JUMP_CYCLE_MAX_M, classify_response,
                                              contact_point_jumps, is_contact_jump_cycle,
                                              rampdown_vanishing_speed)
from railval.checks import checked_number
from railval.io import json_clean
from railval.units import KMH
from mbs.speed import SpeedProfile
from validation.common import uniform_history
from validation.stability.settings import APPROACH_RATE_M_S2, HUNT_S, RAMP_AMPLITUDE_M, RAMP_AT_M, RAMP_LENGTH_M, StabilitySettings

#: early stop (:func:`decay_stop`): analysis record [s] before a run may stop
EARLY_STOP_MIN_RECORD_S = 8.0
#: early stop: length [s] of the windows compared
EARLY_STOP_WINDOW_S = 2.0
#: early stop: the half peak-to-peak must be below this fraction of the amplitude floor
EARLY_STOP_FRACTION = 0.1
#: early stop: the rule is evaluated every this many seconds of simulated time [s]
EARLY_STOP_CHECK_S = 0.5


# --------------------------------------------------------------------------- one run
@dataclass
class StabilityRun:
    """One simulated run and its verdict (SI). ``speed_m_s`` is the speed the verdict is
    for (the constant speed, or the held speed of a from_above point). ``unstable`` is
    True for a limit cycle and for a run stopped as derailed/diverged. The EN 14363
    results are the ``as_dict()`` of :class:`validation.stability.en14363.StabilityResult` (or
    ``{"error": …}`` when the window could not be evaluated)."""

    speed_m_s: float
    status: str
    verdict: str
    unstable: bool
    branch: str = ""
    amplitude_m: float | None = None
    frequency_hz: float | None = None
    decay_ratio: float | None = None
    late_to_early_ratio: float | None = None
    reason: str = ""
    window_s: tuple = (math.nan, math.nan)
    t_ramp_s: float = math.nan
    sum_y: dict | None = None
    bogie_frame: dict | None = None
    event_time_s: float | None = None
    event_body: str | None = None
    event_speed_m_s: float | None = None
    wall_time_s: float = 0.0
    simulated_s: float = 0.0
    search: str = ""
    #: mean tile amplitude [m] over the classifier's last window (its A_late)
    amplitude_late_m: float | None = None
    #: time [s] at which the run was ended early (:func:`decay_stop`), else None
    stopped_early_s: float | None = None
    t_s: np.ndarray | None = field(default=None, repr=False)
    y_m: np.ndarray | None = field(default=None, repr=False)

    @property
    def en14363_fired(self) -> list:
        """The EN 14363 criteria this run exceeds (``"sum_y"``, ``"bogie_frame"``), or
        its status for a run a safeguard stopped (``"derailed"``, ``"diverged"``)."""
        if self.status != "ok":
            return [self.status]
        return [k for k in ("sum_y", "bogie_frame")
                if (getattr(self, k) or {}).get("exceeded")]

    @property
    def en14363_exceeded(self) -> bool:
        """True if an EN 14363 limit is exceeded (or a safeguard stopped the run)."""
        return bool(self.en14363_fired)

    def as_dict(self, signal: bool = False) -> dict:
        """JSON-ready, SI units (``signal=True`` adds ``t_s`` and ``y_m``)."""
        d = {k: getattr(self, k) for k in (
            "speed_m_s", "status", "verdict", "unstable", "branch", "amplitude_m",
            "frequency_hz", "decay_ratio", "late_to_early_ratio", "reason", "t_ramp_s",
            "sum_y", "bogie_frame", "event_time_s", "event_body", "event_speed_m_s",
            "wall_time_s", "simulated_s", "search", "en14363_exceeded", "en14363_fired",
            "amplitude_late_m", "stopped_early_s")}
        d["window_s"] = list(self.window_s)
        if signal and self.t_s is not None:
            d["t_s"] = self.t_s.tolist()
            d["y_m"] = self.y_m.tolist()
        return json_clean(d)

    def to_json(self, signal: bool = False) -> dict:
        """Edge units: speed in km/h, amplitude in mm (``signal=True`` adds ``t_s`` and
        ``y_mm``)."""
        d = {"speed_kmh": self.speed_m_s / KMH, "verdict": self.verdict,
             "status": self.status, "unstable": self.unstable, "branch": self.branch,
             "amplitude_mm": None if self.amplitude_m is None else self.amplitude_m * 1e3,
             "frequency_hz": self.frequency_hz, "decay_ratio": self.decay_ratio,
             "late_to_early_ratio": self.late_to_early_ratio, "reason": self.reason,
             "window_s": list(self.window_s), "t_ramp_s": self.t_ramp_s,
             "en14363_sum_y": _criterion_json(self.sum_y, 1e-3, "kN"),
             "en14363_bogie_frame": _criterion_json(self.bogie_frame, 1.0, "m/s^2"),
             "en14363_exceeded": self.en14363_exceeded,
             "en14363_fired": self.en14363_fired,
             "event_time_s": self.event_time_s, "event_body": self.event_body,
             "event_speed_kmh": (None if self.event_speed_m_s is None
                                 else self.event_speed_m_s / KMH),
             "wall_time_s": self.wall_time_s, "simulated_s": self.simulated_s,
             "search": self.search,
             "amplitude_late_mm": (None if self.amplitude_late_m is None
                                   else self.amplitude_late_m * 1e3),
             "stopped_early_s": self.stopped_early_s}
        if signal and self.t_s is not None:
            d["t_s"] = self.t_s.tolist()
            d["y_mm"] = (self.y_m * 1e3).tolist()
        return json_clean(d)


def _criterion_json(c, scale, unit):
    if c is None:
        return None
    if "error" in c:
        return dict(c)
    d = {"max_rms": c["max_rms"] * scale, "limit": c["limit"] * scale, "unit": unit,
         "ratio": c["ratio"], "exceeded": c["exceeded"], "f0_hz": c["f0_hz"],
         "position_of_max_m": c["position_of_max_m"]}
    if "lowest_exceeding_speed_m_s" in c:
        v = c["lowest_exceeding_speed_m_s"]
        d["lowest_exceeding_speed_kmh"] = None if v is None else v / KMH
    return d


def ramp_track(amplitude_m: float = RAMP_AMPLITUDE_M, length_m: float = RAMP_LENGTH_M,
               at_m: float = RAMP_AT_M):
    """The stability track: perfect, a lateral ramp of both rails from 0 to
    ``amplitude_m`` over ``length_m`` starting at ``at_m`` [m], then held."""
    import irregularities as irr
    return irr.ramp(amplitude_m, length_m, at_m=at_m)


def ramp_passed_time(track, profile, ramp_end_m: float) -> float:
    """Time [s] at which the leading wheelset passes track position ``ramp_end_m`` [m]:
    it starts 1 m before the start of the track's defined range
    (:func:`mbs.simulate.build_model`) and travels with ``profile``."""
    return profile.time_for_distance(ramp_end_m - (track.x_range[0] - 1.0))


def leading_signals(result, design) -> dict:
    """Column names and masses for the leading wheelset of a run: ``y`` (lateral
    displacement relative to the track centre line), ``sum_y`` (ΣY), ``bogie_ay`` (frame
    lateral acceleration of its bogie), ``axle_load_n`` and ``bogie_mass_kg`` of its car."""
    ws = result.meta["leading_wheelset"]          # e.g. "M1.ws1"
    car, _, wsname = ws.partition(".")
    k = int(wsname.replace("ws", ""))
    prefix = ws.replace(".", "_")
    c = design.car(car)
    return {"car": car, "wheelset": ws, "y": f"{prefix}_yrel_m", "sum_y": f"{prefix}_sumY_N",
            "bogie_ay": f"{car}_bogie{1 if k <= 2 else 2}_ay_m_s2",
            "axle_load_n": c.axle_load, "bogie_mass_kg": c.bogie.mass}


def evaluate_run(result, design, t_start_s: float, settings: StabilitySettings,
                 speed_m_s: float, branch: str = "", t_ramp_s: float = math.nan,
                 keep_signal: bool = False, t_end_s: float | None = None,
                 simulated_s: float | None = None,
                 wall_time_s: float | None = None) -> StabilityRun:
    """Verdict, limit-cycle numbers and EN 14363 criteria of one finished run over the
    analysis window [``t_start_s``, end of record] (or [``t_start_s``, ``t_end_s``]: one
    hold of :func:`from_above_chain`; ``simulated_s`` and ``wall_time_s`` then the share
    of the run it stands for).

    A run that is not ``ok`` gets its status as verdict and no numbers — unless a
    safeguard stopped it only after ``t_end_s`` (that window is whole: ``ok``)."""
    whole = (t_end_s is not None and result.event_time_s is not None
             and result.event_time_s >= t_end_s)
    base = dict(speed_m_s=float(speed_m_s), status="ok" if whole else result.status,
                branch=branch, t_ramp_s=float(t_ramp_s),
                wall_time_s=float(result.wall_time_s if wall_time_s is None
                                  else wall_time_s),
                simulated_s=float(result.simulated_s if simulated_s is None
                                  else simulated_s))
    stopped = (result.meta.get("stopped_early") or {}).get("time_s")
    if not result.ok and not whole:
        h = result.history
        v_event = (float(np.interp(result.event_time_s, h["time_s"], h["speed_m_s"]))
                   if result.event_time_s is not None and len(h) else float(speed_m_s))
        return StabilityRun(verdict=result.status, unstable=True,
                            reason=f"run {result.status} at t = {result.event_time_s:.2f} s, "
                                   f"{v_event / KMH:.1f} km/h ({result.event_body}: "
                                   f"{result.reason})",
                            event_time_s=result.event_time_s, event_body=result.event_body,
                            event_speed_m_s=v_event, **base)
    h, fs = uniform_history(result.history)
    if t_end_s is not None:
        h = h[h["time_s"].to_numpy() <= t_end_s + 0.5 / fs]
    sig = leading_signals(result, design)
    y = h[sig["y"]].to_numpy()
    t_end = float(h["time_s"].iloc[-1])
    cls = classify_response(y, fs, t_start_s, amplitude_floor=settings.amplitude_floor_m,
                            sustain_ratio=settings.sustain_ratio,
                            f_range=tuple(settings.f_range_hz))
    i0 = int(round(t_start_s * fs))
    v = h["speed_m_s"].to_numpy()[i0:]
    f0 = cls.dominant_frequency_hz if cls.oscillating else None
    crit = {}
    for key, fn, col, load in (("sum_y", sum_y_criterion, sig["sum_y"], sig["axle_load_n"]),
                               ("bogie_frame", bogie_frame_criterion, sig["bogie_ay"],
                                sig["bogie_mass_kg"])):
        try:
            crit[key] = fn(h[col].to_numpy()[i0:], fs, v, load, f0_hz=f0,
                           f_range=tuple(settings.f_range_hz)).as_dict()
        except InputError as exc:   # e.g. a window shorter than 100 m of track
            crit[key] = {"error": exc.one_line()}
    verdict, unstable, reason = cls.verdict, cls.is_limit_cycle, cls.reason
    jumps = leading_table_jumps(design, settings)
    if cls.is_limit_cycle and is_contact_jump_cycle(cls.amplitude_m, jumps):
        near = float(jumps[jumps < cls.amplitude_m].max())
        verdict, unstable = "contact_jump_cycle", False
        reason = (f"contact-jump cycle, not hunting: a sustained {cls.amplitude_m * 1e3:.2f} "
                  f"mm cycle at {cls.dominant_frequency_hz:.1f} Hz across the contact "
                  f"table's contact-point jump at {near * 1e3:.2f} mm (below "
                  f"{JUMP_CYCLE_MAX_M * 1e3:g} mm: validation.stability.limit_cycle."
                  f"is_contact_jump_cycle); " + cls.reason)
    if stopped is not None and (t_end_s is None or stopped < t_end_s):
        reason += (f"; stopped early at t = {stopped:.2f} s: "
                   + result.meta["stopped_early"]["reason"])
    else:
        stopped = None
    run = StabilityRun(
        verdict=verdict, unstable=unstable, amplitude_m=cls.amplitude_m,
        frequency_hz=cls.dominant_frequency_hz, decay_ratio=cls.decay_ratio,
        late_to_early_ratio=cls.late_to_early_ratio, reason=reason,
        window_s=(float(t_start_s), t_end), sum_y=crit["sum_y"],
        bogie_frame=crit["bogie_frame"], amplitude_late_m=cls.amplitude_late_m,
        stopped_early_s=stopped, **base)
    if keep_signal:
        run.t_s = h["time_s"].to_numpy().copy()
        run.y_m = y.copy()
    return run


def decay_stop(t_from_s: float, settings: StabilitySettings, t_last_s: float | None = None):
    """The early-stop rule (module docstring) for :func:`mbs.simulate.simulate`'s ``stop``:
    a function of the built model returning ``stop(t, q)``, which samples the leading
    wheelset's lateral displacement relative to the track centre line at every safeguard
    check and, from ``t_from_s`` + :data:`EARLY_STOP_MIN_RECORD_S` on (every
    :data:`EARLY_STOP_CHECK_S`), says why the run may end once the half peak-to-peak over
    the last :data:`EARLY_STOP_WINDOW_S` is below :data:`EARLY_STOP_FRACTION` × the
    amplitude floor and not above the window before. ``t_last_s``: the rule is not
    applied after this time (None: to the end). Tangent track only (the stability
    track): the centre line is the mean of the two rails' lateral positions."""
    limit = EARLY_STOP_FRACTION * settings.amplitude_floor_m
    t_min = float(t_from_s) + EARLY_STOP_MIN_RECORD_S

    def factory(model):
        contacts = model.contacts
        ws = model.layout.meta.get("leading_wheelset") or model.layout.wheelsets[0].body
        w = contacts.names.index(ws)
        iy = model.mbs.GetNodeODE2Index(model.nodes[ws]) + 1
        from collections import deque
        keep = int(math.ceil(2 * EARLY_STOP_WINDOW_S / model.safeguards.check_period_s)) + 4
        ts, ys = deque(maxlen=keep), deque(maxlen=keep)
        due = [t_min]

        def stop(t, q):
            rails = contacts.rails(w)
            ts.append(t)
            ys.append(contacts.lateral(w, q[iy]) - 0.5 * (rails[0] + rails[1]))
            if t < due[0] or (t_last_s is not None and t > t_last_s):
                return None
            due[0] = t + EARLY_STOP_CHECK_S
            tt = np.asarray(ts)
            yy = np.asarray(ys)
            last = yy[tt > t - EARLY_STOP_WINDOW_S]
            prev = yy[(tt > t - 2 * EARLY_STOP_WINDOW_S) & (tt <= t - EARLY_STOP_WINDOW_S)]
            if last.size < 2 or prev.size < 2:
                return None
            a_last, a_prev = 0.5 * float(np.ptp(last)), 0.5 * float(np.ptp(prev))
            if a_last < limit and a_last <= a_prev:
                return (f"decayed: half peak-to-peak of the leading wheelset "
                        f"{a_last * 1e3:.4f} mm over the last {EARLY_STOP_WINDOW_S:g} s, "
                        f"below {limit * 1e3:g} mm ({EARLY_STOP_FRACTION:g} of the "
                        f"amplitude floor) and not above the {a_prev * 1e3:.4f} mm of the "
                        f"{EARLY_STOP_WINDOW_S:g} s before")
            return None
        return stop
    return factory


_JUMPS: dict = {}


def leading_table_jumps(design, settings: StabilitySettings) -> np.ndarray:
    """Contact-point jumps |y| [m] of the leading wheelset's contact table for these
    settings (:func:`~validation.stability.limit_cycle.contact_point_jumps`), memoised
    per design values, wheel and vehicle."""
    key = (design.param_hash(), settings.wheel, settings.vehicle, settings.leading)
    if key not in _JUMPS:
        from mbs.simulate import vehicle_layout
        from mbs.speed import SpeedProfile
        from mbs.contact_tables import contact_tables
        layout = vehicle_layout(design, _spec(settings, SpeedProfile.constant(1.0), 1.0))
        tables = contact_tables(layout, design)
        ws = layout.meta.get("leading_wheelset") or layout.wheelsets[0].body
        _JUMPS[key] = contact_point_jumps(tables.get(ws, next(iter(tables.values()))))
    return _JUMPS[key]


def _spec(settings: StabilitySettings, profile, duration_s: float):
    from mbs.simulate import RunSpec
    return RunSpec(speed=profile, vehicle=settings.vehicle, leading=settings.leading,
                   wheel=settings.wheel, duration_s=float(duration_s),
                   creep_law=settings.creep_law, creep_options=settings.creep_options,
                   mu=settings.mu, solver=settings.solver_settings(),
                   initial_offsets=dict(settings.initial_offsets or {}))


def ramp_run(design, speed_m_s: float, settings: StabilitySettings | None = None,
             amplitude_m: float | None = None, branch: str = "",
             keep_signal: bool = False, early_stop: bool = False) -> StabilityRun:
    """One constant-speed run over the lateral ramp, evaluated (:func:`evaluate_run`).

    ``amplitude_m`` overrides the settings' ramp amplitude (the small disturbance);
    ``early_stop``: the run ends once it has decayed (:func:`decay_stop`)."""
    from mbs.simulate import simulate
    from mbs.speed import SpeedProfile

    settings = (settings or StabilitySettings()).checked()
    speed_m_s = checked_number("ramp run", "speed_m_s", speed_m_s, "m/s")
    A = settings.ramp_amplitude_m if amplitude_m is None else amplitude_m
    track = ramp_track(A, settings.ramp_length_m, settings.ramp_at_m)
    profile = SpeedProfile.constant(speed_m_s)
    t_ramp = ramp_passed_time(track, profile, settings.ramp_at_m + settings.ramp_length_m)
    t_start = t_ramp + settings.settle_s
    result = simulate(design, track, _spec(settings, profile, t_start + settings.record_s),
                      stop=decay_stop(t_start, settings) if early_stop else None)
    return evaluate_run(result, design, t_start, settings, speed_m_s, branch=branch,
                        t_ramp_s=t_ramp, keep_signal=keep_signal)


def from_above_run(design, speed_m_s: float, speed_start_m_s: float,
                   settings: StabilitySettings | None = None, hunt_s: float = HUNT_S,
                   approach_rate_m_s2: float = APPROACH_RATE_M_S2,
                   keep_signal: bool = False, early_stop: bool = False) -> StabilityRun:
    """A point of the ``from_above`` branch: hunting is started at ``speed_start_m_s``
    (large ramp, held ``hunt_s`` after the ramp), the speed then falls at
    ``approach_rate_m_s2`` to ``speed_m_s`` and is held for settle_s + record_s; the
    analysis window is the hold after settle_s (``early_stop``: the run ends once it has
    decayed in that window, :func:`decay_stop`)."""
    from mbs.simulate import simulate
    from mbs.speed import SpeedProfile

    settings = (settings or StabilitySettings()).checked()
    src = "from_above run"
    v = checked_number(src, "speed_m_s", speed_m_s, "m/s")
    v0 = checked_number(src, "speed_start_m_s", speed_start_m_s, "m/s")
    hunt_s = checked_number(src, "hunt_s", hunt_s, "s")
    rate = checked_number(src, "approach_rate_m_s2", approach_rate_m_s2, "m/s^2")
    if v > v0:
        raise InputError(src, "speed_m_s", v, f"at most the start speed {v0:g} m/s")
    track = ramp_track(settings.ramp_amplitude_m, settings.ramp_length_m, settings.ramp_at_m)
    t_ramp = ramp_passed_time(track, SpeedProfile.constant(v0),
                              settings.ramp_at_m + settings.ramp_length_m)
    hold = t_ramp + hunt_s
    if v < v0:
        profile = SpeedProfile.ramp(v0, v, rate, hold_s=hold)
        t_reach = hold + (v0 - v) / rate
    else:
        profile = SpeedProfile.constant(v0)
        t_reach = hold
    t_start = t_reach + settings.settle_s
    result = simulate(design, track, _spec(settings, profile, t_start + settings.record_s),
                      stop=decay_stop(t_start, settings) if early_stop else None)
    return evaluate_run(result, design, t_start, settings, v, branch="from_above",
                        t_ramp_s=t_ramp, keep_signal=keep_signal)


@dataclass(frozen=True)
class StepDownProfile(SpeedProfile):
    """A staircase down (for :func:`from_above_chain`): ``v0`` held for ``hold_s``, then
    for each (speed, hold) of ``steps`` the speed falls at ``|rate|`` [m/s²] to that
    speed and is held for that time [s]; the last speed is held after. ``v_end`` is the
    last speed. The model reads it like any :class:`~mbs.speed.SpeedProfile` (v, a, s
    of t)."""

    steps: tuple = ()

    def __post_init__(self):
        super().__post_init__()
        knots = [(0.0, self.v0), (self.hold_s, self.v0)]
        for v, hold in self.steps:
            t, v_prev = knots[-1]
            if not (0 < v <= v_prev) or not hold >= 0:
                raise InputError("step-down profile", "steps", self.steps,
                                 "speeds falling from v0, each > 0, holds >= 0 s")
            t1 = t + (v_prev - v) / abs(self.rate)
            knots += [(t1, v), (t1 + hold, v)]
        s = [0.0]
        for (ta, va), (tb, vb) in zip(knots, knots[1:]):
            s.append(s[-1] + 0.5 * (va + vb) * (tb - ta))
        object.__setattr__(self, "_t", tuple(k[0] for k in knots))
        object.__setattr__(self, "_v", tuple(k[1] for k in knots))
        object.__setattr__(self, "_s", tuple(s))

    def _seg(self, t):
        import bisect
        return min(max(bisect.bisect_right(self._t, t) - 1, 0), len(self._t) - 2)

    @property
    def ramp_duration(self) -> float:
        return self._t[-1] - self.hold_s

    def v(self, t: float) -> float:
        if t >= self._t[-1]:
            return self._v[-1]
        k = self._seg(t)
        t0, t1 = self._t[k], self._t[k + 1]
        if t1 <= t0:
            return self._v[k + 1]
        return self._v[k] + (self._v[k + 1] - self._v[k]) * (t - t0) / (t1 - t0)

    def a(self, t: float) -> float:
        if t >= self._t[-1] or t <= 0.0:
            return 0.0
        k = self._seg(t)
        t0, t1 = self._t[k], self._t[k + 1]
        return 0.0 if t1 <= t0 else (self._v[k + 1] - self._v[k]) / (t1 - t0)

    def s(self, t: float) -> float:
        if t >= self._t[-1]:
            return self._s[-1] + self._v[-1] * (t - self._t[-1])
        if t <= 0.0:
            return self.v0 * t
        k = self._seg(t)
        t0 = self._t[k]
        v0, a = self._v[k], self.a(t)
        return self._s[k] + v0 * (t - t0) + 0.5 * a * (t - t0) ** 2

    def reach_times(self) -> list:
        """Time [s] at which each step's speed is reached."""
        return [self._t[2 + 2 * i] for i in range(len(self.steps))]


def from_above_chain(design, speeds_m_s, speed_start_m_s: float,
                     settings: StabilitySettings | None = None, hunt_s: float = HUNT_S,
                     approach_rate_m_s2: float = APPROACH_RATE_M_S2,
                     keep_signal: bool = False, early_stop: bool = False) -> list:
    """The ``from_above`` points in ONE run, chained down: hunting is started at
    ``speed_start_m_s`` (large ramp, held ``hunt_s`` after it), then the speed falls at
    ``approach_rate_m_s2`` to the highest point, is held for settle_s + record_s, falls to
    the next, and so on (:class:`StepDownProfile`): the hunting solution followed down
    from point to point, each point starting from the settled state of the one above
    instead of from the top speed again. Each hold's analysis window (after settle_s) is
    evaluated on its own (:func:`evaluate_run` up to the end of that hold). A run a
    safeguard stops (derailed, diverged) gives every point not finished by then its
    status, with the speed it had then (``event_speed_m_s``): the points below were not
    reached. Returns the runs in the order of ``speeds_m_s`` sorted descending; each
    carries the share of the simulated time that reached it from the point above.
    ``early_stop``: the run ends once the wheelset has decayed in the last (lowest)
    point's window (:func:`decay_stop`; the other holds are never cut)."""
    from mbs.simulate import simulate

    settings = (settings or StabilitySettings()).checked()
    src = "from_above chain"
    v0 = checked_number(src, "speed_start_m_s", speed_start_m_s, "m/s")
    speeds = sorted({checked_number(src, "speeds_m_s", v, "m/s") for v in speeds_m_s},
                    reverse=True)
    if not speeds or speeds[0] > v0:
        raise InputError(src, "speeds_m_s", speeds_m_s, f"speeds at most the start {v0:g} m/s")
    hunt_s = checked_number(src, "hunt_s", hunt_s, "s")
    rate = checked_number(src, "approach_rate_m_s2", approach_rate_m_s2, "m/s^2")
    track = ramp_track(settings.ramp_amplitude_m, settings.ramp_length_m, settings.ramp_at_m)
    t_ramp = ramp_passed_time(track, SpeedProfile.constant(v0),
                              settings.ramp_at_m + settings.ramp_length_m)
    held = settings.settle_s + settings.record_s
    profile = StepDownProfile(v0=v0, rate=-rate, hold_s=t_ramp + hunt_s, v_end=speeds[-1],
                              steps=tuple((v, held) for v in speeds))
    reach = profile.reach_times()
    ends = [t + held for t in reach]
    result = simulate(design, track, _spec(settings, profile, ends[-1]),
                      stop=(decay_stop(reach[-1] + settings.settle_s, settings)
                            if early_stop else None))
    runs = []
    t_prev, total = 0.0, max(result.simulated_s, 1e-9)
    for v, t_r, t_e in zip(speeds, reach, ends):
        share = max(0.0, min(t_e, result.simulated_s) - t_prev)   # simulated for this point
        t_prev = t_e
        runs.append(evaluate_run(result, design, t_r + settings.settle_s, settings, v,
                                 branch="from_above", t_ramp_s=t_ramp,
                                 keep_signal=keep_signal, t_end_s=t_e, simulated_s=share,
                                 wall_time_s=result.wall_time_s * share / total))
    return runs


@dataclass
class RampdownRun:
    """One ramp-down run (SI): deceleration ``rate_m_s2`` from ``speed_start_m_s``."""

    rate_m_s2: float
    speed_start_m_s: float
    speed_end_m_s: float
    status: str
    vanishing_speed_m_s: float | None
    reason: str
    frequency_hz: float | None = None
    sum_y: dict | None = None
    bogie_frame: dict | None = None
    wall_time_s: float = 0.0
    simulated_s: float = 0.0
    #: speed [m/s] at which a safeguard stopped the run (derailed, diverged), else None
    event_speed_m_s: float | None = None
    #: where a contact-jump cycle (below 1 mm, across a contact-point jump of the table;
    #: :func:`~validation.stability.limit_cycle.is_contact_jump_cycle`) left after the
    #: hunting vanishes itself (envelope below the amplitude floor); None if the table has
    #: no jump inside 1 mm or it did not vanish
    jump_cycle_vanishing_speed_m_s: float | None = None
    jump_cycle_reason: str = ""
    #: the envelope threshold of ``vanishing_speed_m_s`` [m]: the amplitude floor, or
    #: 1 mm where the table has a contact-point jump inside 1 mm
    hunting_threshold_m: float | None = None
    #: time [s] at which the run was ended early (:func:`decay_stop`), else None
    stopped_early_s: float | None = None
    envelope_speed_m_s: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    envelope_m: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)

    def to_json(self, signal: bool = False) -> dict:
        kmh = (lambda v: None if v is None else v / KMH)  # noqa: E731
        d = {"rate_m_s2": self.rate_m_s2, "speed_start_kmh": kmh(self.speed_start_m_s),
             "speed_end_kmh": kmh(self.speed_end_m_s), "status": self.status,
             "vanishing_speed_kmh": kmh(self.vanishing_speed_m_s), "reason": self.reason,
             "event_speed_kmh": kmh(self.event_speed_m_s),
             "hunting_threshold_mm": (None if self.hunting_threshold_m is None
                                      else self.hunting_threshold_m * 1e3),
             "jump_cycle_vanishing_speed_kmh": kmh(self.jump_cycle_vanishing_speed_m_s),
             "jump_cycle_reason": self.jump_cycle_reason,
             "frequency_hz": self.frequency_hz,
             "en14363_sum_y": _criterion_json(self.sum_y, 1e-3, "kN"),
             "en14363_bogie_frame": _criterion_json(self.bogie_frame, 1.0, "m/s^2"),
             "wall_time_s": self.wall_time_s, "simulated_s": self.simulated_s,
             "stopped_early_s": self.stopped_early_s}
        if signal:
            d["envelope_speed_kmh"] = (self.envelope_speed_m_s / KMH).tolist()
            d["envelope_mm"] = (self.envelope_m * 1e3).tolist()
        return json_clean(d)


def rampdown_run(design, rate_m_s2: float, speed_start_m_s: float, speed_end_m_s: float,
                 settings: StabilitySettings | None = None,
                 hunt_s: float = HUNT_S, early_stop: bool = False) -> RampdownRun:
    """Hunting started at ``speed_start_m_s`` (the large ramp, held ``hunt_s`` after it),
    then the speed falls at ``rate_m_s2`` to ``speed_end_m_s``; the record from the start
    of the deceleration goes to :func:`~validation.stability.limit_cycle.rampdown_vanishing_speed`
    with the settings' amplitude floor as threshold, and to the EN 14363 criteria.

    ``early_stop``: the run ends once the hunting has vanished and the wheelset has
    decayed to a tenth of the floor (:func:`decay_stop` from the start of the
    deceleration); the hunting frequency is then still taken from the first quarter of
    the record the full ramp-down would have had, so the envelope's tiles are the same."""
    from mbs.simulate import simulate
    from mbs.speed import SpeedProfile

    settings = (settings or StabilitySettings()).checked()
    src = "rampdown_run"
    rate = checked_number(src, "rate_m_s2", rate_m_s2, "m/s^2")
    v0 = checked_number(src, "speed_start_m_s", speed_start_m_s, "m/s")
    v1 = checked_number(src, "speed_end_m_s", speed_end_m_s, "m/s")
    if not v1 < v0:
        raise InputError(src, "speed_end_m_s", v1, f"a speed below the start {v0:g} m/s")
    hunt_s = checked_number(src, "hunt_s", hunt_s, "s")
    track = ramp_track(settings.ramp_amplitude_m, settings.ramp_length_m, settings.ramp_at_m)
    t_ramp = ramp_passed_time(track, SpeedProfile.constant(v0),
                              settings.ramp_at_m + settings.ramp_length_m)
    hold = t_ramp + hunt_s
    profile = SpeedProfile.ramp(v0, v1, rate, hold_s=hold)
    duration = hold + (v0 - v1) / rate + settings.settle_s
    result = simulate(design, track, _spec(settings, profile, duration),
                      stop=decay_stop(hold, settings) if early_stop else None)
    stopped = (result.meta.get("stopped_early") or {}).get("time_s")
    common = dict(rate_m_s2=rate, speed_start_m_s=v0, speed_end_m_s=v1, status=result.status,
                  wall_time_s=float(result.wall_time_s), simulated_s=float(result.simulated_s),
                  stopped_early_s=stopped)
    if not result.ok:
        hh = result.history
        v_event = (float(np.interp(result.event_time_s, hh["time_s"], hh["speed_m_s"]))
                   if result.event_time_s is not None and len(hh) else None)
        at = "" if v_event is None else f", {v_event / KMH:.1f} km/h"
        return RampdownRun(vanishing_speed_m_s=None, event_speed_m_s=v_event,
                           reason=f"run {result.status} at t = {result.event_time_s:.2f} s"
                                  f"{at} ({result.event_body}: {result.reason})", **common)
    h, fs = uniform_history(result.history)
    sig = leading_signals(result, design)
    i0 = int(round(hold * fs))
    y = h[sig["y"]].to_numpy()[i0:]
    v = h["speed_m_s"].to_numpy()[i0:]
    floor = settings.amplitude_floor_m
    jumps = leading_table_jumps(design, settings)
    small = [j for j in jumps if j < JUMP_CYCLE_MAX_M]
    threshold = max(floor, JUMP_CYCLE_MAX_M) if small else floor
    # the hunting frequency from the first quarter of the whole planned record
    n_f0 = None if stopped is None else max(8, int((duration - hold) * fs) // 4)
    rd = rampdown_vanishing_speed(y, fs, v, threshold_m=threshold,
                                  f_range=tuple(settings.f_range_hz), f0_samples=n_f0)
    jump = {}
    if small:
        rj = rampdown_vanishing_speed(y, fs, v, threshold_m=floor,
                                      f_range=tuple(settings.f_range_hz), f0_samples=n_f0)
        jump = {"jump_cycle_vanishing_speed_m_s": rj.vanishing_speed_m_s,
                "jump_cycle_reason": (f"contact-jump cycle (below {threshold * 1e3:g} mm, "
                                      f"across the table's jump at {small[0] * 1e3:.2f} mm): "
                                      + rj.reason)}
    crit = {}
    for key, fn, col, load in (("sum_y", sum_y_criterion, sig["sum_y"], sig["axle_load_n"]),
                               ("bogie_frame", bogie_frame_criterion, sig["bogie_ay"],
                                sig["bogie_mass_kg"])):
        try:
            res = fn(h[col].to_numpy()[i0:], fs, v, load, f_range=tuple(settings.f_range_hz))
            crit[key] = dict(res.as_dict(),
                             lowest_exceeding_speed_m_s=lowest_exceeding_speed(res, v, fs))
        except InputError as exc:
            crit[key] = {"error": exc.one_line()}
    return RampdownRun(vanishing_speed_m_s=rd.vanishing_speed_m_s, reason=rd.reason,
                       hunting_threshold_m=threshold, **jump,
                       frequency_hz=rd.dominant_frequency_hz, sum_y=crit["sum_y"],
                       bogie_frame=crit["bogie_frame"],
                       envelope_speed_m_s=np.asarray(rd.envelope_speed_m_s),
                       envelope_m=np.asarray(rd.envelope_m), **common)
