"""Classify a wheelset's lateral response after a disturbance as decaying or as a sustained
limit cycle, and the helpers built on it: limit-cycle amplitude against speed (bifurcation
diagram) and the speed at which a slowly decelerating run stops hunting.

The criterion (stated once, used everywhere)
--------------------------------------------
Given the lateral displacement y(t) [m] after the end of the disturbance:

1. Dominant frequency f_d: the largest peak of the Hann-windowed periodogram of the
   linearly detrended record in ``f_range`` (default 0.3–20 Hz).
2. Drift removal: the moving mean over one period, applied twice, is subtracted
   (:func:`remove_drift`), so a quasi-static offset or a slow drift of the wheelset does not
   count as oscillation; the first and last period, where that mean is edge-affected, are
   dropped.
3. Envelope: the record is cut into consecutive tiles one period 1/f_d long; the tile
   amplitude is half its peak-to-peak value.
4. Early and late amplitudes A_early, A_late: mean tile amplitude over the first and over the
   last ``window_s`` seconds (default max(3 s, 5 periods), at most a third of the record).
5. Verdict:
   * ``decaying`` if A_late < ``amplitude_floor`` (default 0.5 mm) — nothing that matters
     is left, whatever the trend (covers non-oscillating records and noise);
   * else ``limit_cycle`` if A_late / A_early >= ``sustain_ratio`` (default 0.8) —
     the oscillation keeps (or grows to) its size;
   * else ``decaying`` (still above the floor but clearly shrinking).

6. Contact-jump cycles (:func:`is_contact_jump_cycle`, applied by the stability runs and
   the bifurcation table, not by :func:`classify_response` itself, which knows no
   contact table): a ``limit_cycle`` of amplitude below :data:`JUMP_CYCLE_MAX_M` (1 mm)
   that crosses a contact-point jump of the wheelset's contact table
   (:func:`contact_point_jumps`) is a ``contact_jump_cycle``, reported with its
   amplitude and frequency and not counted as hunting.

Reported beside the verdict: the limit-cycle amplitude (half peak-to-peak of the drift-free
signal over the final window), f_d, the per-cycle decay ratio r = exp(σ/f_d) from a
least-squares fit ln A = c + σ t over the tiles above the floor (r < 1 decays, r > 1 grows),
the equivalent damping ratio, and all the numbers of the decision. (If fewer than three
tiles exceed the floor, the fit uses the tiles within 26 dB of the largest; with fewer than
three of those the decay ratio is NaN.) A response that decays
by less than 20 % over the record is classed sustained: near-neutral runs count as hunting,
which errs towards a lower (safer) critical speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Mapping

import numpy as np
from scipy import signal
from scipy.ndimage import uniform_filter1d

from railval.checks import finite_record, positive
from railval.errors import InputError

AMPLITUDE_FLOOR_M = 0.5e-3
SUSTAIN_RATIO = 0.8
F_RANGE_HZ = (0.3, 20.0)


def dominant_frequency(x, fs: float, f_range: tuple[float, float] = (0.5, 20.0)) -> float:
    """Frequency [Hz] of the largest peak of the Hann-windowed periodogram of ``x`` (linear
    trend removed, zero-padded to 8× the next power of two) inside ``f_range``, refined by
    parabolic interpolation of the log-spectrum."""
    src = "validation.stability.limit_cycle.dominant_frequency"
    x = finite_record(x, "x", src)
    fs = positive(fs, "fs", src)
    lo, hi = float(f_range[0]), float(f_range[1])
    if not (0 <= lo < hi):
        raise InputError(src, "f_range", f_range, "(f_min, f_max) with 0 <= f_min < f_max")
    xd = signal.detrend(x) * np.hanning(x.size)
    nfft = 8 * int(2 ** math.ceil(math.log2(x.size)))
    p = np.abs(np.fft.rfft(xd, nfft)) ** 2
    f = np.fft.rfftfreq(nfft, 1.0 / fs)
    idx = np.flatnonzero((f >= lo) & (f <= hi))
    if idx.size < 3 or not np.any(p[idx] > 0):
        raise InputError(src, "x", "no spectral content", f"an oscillation in {lo}–{hi} Hz")
    k = idx[np.argmax(p[idx])]
    # refine only a true local maximum: at a band edge the largest in-band value may sit on
    # a slope (e.g. the low-frequency residue of a decayed record), where the parabola's
    # vertex lies anywhere (it gave -0.48 Hz for a 1-20 Hz band); the vertex of a local
    # maximum lies within half a bin
    if 0 < k < p.size - 1 and p[k - 1] > 0 and p[k + 1] > 0 and \
            p[k] >= p[k - 1] and p[k] >= p[k + 1]:
        y0, y1, y2 = np.log(p[k - 1]), np.log(p[k]), np.log(p[k + 1])
        den = y0 - 2 * y1 + y2
        delta = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        return float(f[k] + min(0.5, max(-0.5, delta)) * (f[1] - f[0]))
    return float(f[k])


def remove_drift(y, fs: float, f_dominant: float, method: str = "period_mean") -> np.ndarray:
    """``y`` without its slow drift.

    ``method="period_mean"`` (used by :func:`classify_response`): subtract the moving mean
    over one period 1/f_dominant applied twice (a triangular window two periods long). It
    removes constant, linear and slowly curving drift and leaves the dominant line and its
    harmonics untouched (the window's zeros); a second line at f passes with gain
    1 − sinc²(f/f_dominant) (0.987 for a line 13 % off). Exact only where the window lies
    inside the record: the first and last period are edge-affected and are not used.

    ``method="highpass"`` (used by :func:`rampdown_vanishing_speed`, whose frequency falls
    with speed): linear trend removed, then a 2nd-order Butterworth high pass at
    f_dominant/6 applied forward and backward with Gustafsson's initial conditions (gain
    > 0.999 at f_dominant; the last few cycles may be off by a few % when a drift runs on
    to the end of the record).
    """
    src = "validation.stability.limit_cycle.remove_drift"
    y = finite_record(y, "y", src)
    fs = positive(fs, "fs", src)
    f_dominant = positive(f_dominant, "f_dominant", src)
    if method == "period_mean":
        n = max(1, int(round(fs / f_dominant)))
        trend = uniform_filter1d(uniform_filter1d(y, n, mode="nearest"), n, mode="nearest")
        return y - trend
    if method != "highpass":
        raise InputError(src, "method", method, "'period_mean' or 'highpass'")
    fc = f_dominant / 6.0
    yd = signal.detrend(y)
    if fc >= 0.5 * fs:
        return yd
    b, a = signal.butter(2, fc, btype="highpass", fs=fs)
    return signal.filtfilt(b, a, yd, method="gust")


def tile_envelope(x, fs: float, tile_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Half peak-to-peak of ``x`` in consecutive tiles of ``tile_s`` seconds (an incomplete
    trailing tile is dropped). Returns (tile centre times [s] from the first sample,
    amplitudes)."""
    x = np.asarray(x, dtype=float)
    n = max(2, int(round(tile_s * fs)))
    nt = x.size // n
    if nt == 0:
        raise InputError("validation.stability.limit_cycle.tile_envelope", "record",
                         f"{x.size / fs:.3f} s", f"at least one tile of {tile_s:.3f} s")
    tiles = x[: nt * n].reshape(nt, n)
    return (np.arange(nt) + 0.5) * n / fs, 0.5 * (tiles.max(axis=1) - tiles.min(axis=1))


@dataclass(frozen=True)
class LimitCycleResult:
    """Verdict on one response and the numbers behind it (lengths in m, times in s)."""

    verdict: str                 # "decaying" or "limit_cycle"
    amplitude_m: float           # half peak-to-peak of the drift-free signal, final window
    dominant_frequency_hz: float
    decay_ratio: float           # per-cycle amplitude ratio (<1 decays, >1 grows)
    damping_ratio: float         # equivalent ζ from the decay ratio (negative if growing)
    amplitude_early_m: float     # mean tile amplitude, first window
    amplitude_late_m: float      # mean tile amplitude, last window
    late_to_early_ratio: float
    window_s: float
    amplitude_floor_m: float
    sustain_ratio: float
    n_cycles: int                # number of one-period tiles analysed
    n_fit_cycles: int            # tiles used in the decay-ratio fit
    oscillating: bool            # spectral peak stands 20× above the median of the band
    reason: str
    envelope_t_s: np.ndarray = field(repr=False)
    envelope_m: np.ndarray = field(repr=False)

    @property
    def is_limit_cycle(self) -> bool:
        return self.verdict == "limit_cycle"

    @property
    def growth_rate_per_s(self) -> float:
        """Exponential growth rate σ [1/s] of the envelope, ln(decay_ratio) · f_d: the
        real part of the dominant eigenvalue for a linear response (negative decays);
        NaN where the decay ratio is."""
        if not (self.decay_ratio > 0):
            return math.nan
        return math.log(self.decay_ratio) * self.dominant_frequency_hz

    def as_dict(self) -> dict:
        """JSON-ready summary (without the envelope arrays)."""
        keys = ("verdict", "amplitude_m", "dominant_frequency_hz", "decay_ratio",
                "damping_ratio", "amplitude_early_m", "amplitude_late_m",
                "late_to_early_ratio", "window_s", "amplitude_floor_m", "sustain_ratio",
                "n_cycles", "n_fit_cycles", "oscillating", "reason")
        return {k: getattr(self, k) for k in keys}


def _peak_prominence(x, fs, f_d, f_range) -> float:
    xd = signal.detrend(x) * np.hanning(x.size)
    p = np.abs(np.fft.rfft(xd)) ** 2
    f = np.fft.rfftfreq(x.size, 1.0 / fs)
    band = (f >= f_range[0]) & (f <= f_range[1])
    med = np.median(p[band]) if np.any(band) else 0.0
    pk = p[np.argmin(np.abs(f - f_d))]
    return float(pk / med) if med > 0 else math.inf


def classify_response(y, fs: float, t_disturbance_end: float = 0.0, *,
                      amplitude_floor: float = AMPLITUDE_FLOOR_M,
                      sustain_ratio: float = SUSTAIN_RATIO,
                      window_s: float | None = None,
                      f_range: tuple[float, float] = F_RANGE_HZ) -> LimitCycleResult:
    """Classify a wheelset lateral displacement after a disturbance (criterion in the
    module docstring).

    Parameters
    ----------
    y : array_like
        Lateral displacement [m], uniformly sampled from t = 0.
    fs : float
        Sampling frequency [Hz].
    t_disturbance_end : float
        Time [s] at which the disturbance (e.g. the lateral ramp) has passed; only the
        record after it is analysed.
    amplitude_floor : float
        Amplitude [m] below which the response counts as decayed (default 0.5 mm).
    sustain_ratio : float
        A_late / A_early at or above which the oscillation counts as sustained (0.8).
    window_s : float, optional
        Early/late window [s]; default max(3 s, 5 periods), at most a third of the record.
    f_range : (float, float)
        Search band [Hz] for the dominant frequency.
    """
    src = "validation.stability.limit_cycle.classify_response"
    y = finite_record(y, "y", src)
    fs = positive(fs, "fs", src)
    amplitude_floor = positive(amplitude_floor, "amplitude_floor", src)
    sustain_ratio = positive(sustain_ratio, "sustain_ratio", src)
    t0 = float(t_disturbance_end)
    if not math.isfinite(t0) or t0 < 0:
        raise InputError(src, "t_disturbance_end", t_disturbance_end, "a time in s >= 0")
    y = y[int(round(t0 * fs)):]
    if y.size < 8:
        raise InputError(src, "t_disturbance_end", t_disturbance_end,
                         "earlier than the end of the record")
    duration = y.size / fs
    flat = signal.detrend(y)
    if float(np.ptp(flat)) < 1e-6 * amplitude_floor:
        # no motion left to speak of (e.g. a centred wheelset at rest): nothing to analyse
        return LimitCycleResult(
            verdict="decaying", amplitude_m=0.5 * float(np.ptp(flat)),
            dominant_frequency_hz=math.nan, decay_ratio=math.nan, damping_ratio=math.nan,
            amplitude_early_m=0.0, amplitude_late_m=0.0, late_to_early_ratio=math.nan,
            window_s=math.nan, amplitude_floor_m=amplitude_floor, sustain_ratio=sustain_ratio,
            n_cycles=0, n_fit_cycles=0, oscillating=False,
            reason="no motion (detrended peak-to-peak below 1e-6 of the floor)",
            envelope_t_s=np.empty(0), envelope_m=np.empty(0))
    f_d = dominant_frequency(y, fs, f_range)
    period = 1.0 / f_d
    n_edge = max(1, int(round(fs * period)))
    if y.size <= 6 * n_edge:
        raise InputError(src, "record", f"{duration:.2f} s after the disturbance",
                         f"more than 6 periods of {period:.3f} s")
    osc = remove_drift(y, fs, f_d)[n_edge:-n_edge]     # drop the edge-affected periods
    t_edge = n_edge / fs
    duration = osc.size / fs
    t_env, env = tile_envelope(osc, fs, period)
    if window_s is None:
        window_s = min(max(3.0, 5.0 * period), duration / 3.0)
    window_s = positive(window_s, "window_s", src)
    early = t_env <= window_s
    late = t_env >= duration - window_s
    if (duration < max(3.0, 4.0 * period) or early.sum() < 1 or late.sum() < 1
            or window_s > duration / 2.0):
        raise InputError(src, "record", f"{duration:.2f} s after the disturbance and "
                         "the edge periods",
                         f"at least {max(3.0, 4.0 * period, 2.0 * window_s):.2f} s "
                         f"(>= 3 s and 4 periods of {period:.3f} s, and two windows of "
                         f"{window_s:.2f} s each >= 1 period)")
    a_early = float(env[early].mean())
    a_late = float(env[late].mean())
    ratio = a_late / a_early if a_early > 0 else math.inf
    n_final = int(round(window_s * fs))
    fin = osc[-n_final:]
    amplitude = 0.5 * float(fin.max() - fin.min())

    fit = env >= amplitude_floor
    if fit.sum() < 3:
        fit = env >= 0.05 * float(env.max())
    if fit.sum() >= 3:
        sigma = float(np.polyfit(t_env[fit], np.log(env[fit]), 1)[0])
        decay_ratio = math.exp(sigma * period)
        delta = -math.log(decay_ratio)
        zeta = delta / math.sqrt(4.0 * math.pi**2 + delta**2)
    else:
        decay_ratio = zeta = math.nan

    if a_late < amplitude_floor:
        verdict = "decaying"
        reason = (f"late amplitude {a_late * 1e3:.3f} mm below the floor "
                  f"{amplitude_floor * 1e3:.3f} mm")
    elif ratio >= sustain_ratio:
        verdict = "limit_cycle"
        reason = (f"late/early amplitude {ratio:.3f} >= {sustain_ratio:g} with late amplitude "
                  f"{a_late * 1e3:.3f} mm above the floor"
                  + (" (growing)" if ratio > 1.0 / sustain_ratio else ""))
    else:
        verdict = "decaying"
        reason = (f"late/early amplitude {ratio:.3f} < {sustain_ratio:g} (still "
                  f"{a_late * 1e3:.3f} mm, shrinking)")
    return LimitCycleResult(
        verdict=verdict, amplitude_m=amplitude, dominant_frequency_hz=f_d,
        decay_ratio=decay_ratio, damping_ratio=zeta, amplitude_early_m=a_early,
        amplitude_late_m=a_late, late_to_early_ratio=ratio, window_s=window_s,
        amplitude_floor_m=amplitude_floor, sustain_ratio=sustain_ratio,
        n_cycles=int(env.size), n_fit_cycles=int(fit.sum()) if fit.sum() >= 3 else 0,
        oscillating=_peak_prominence(y, fs, f_d, f_range) >= 20.0, reason=reason,
        envelope_t_s=t_env + t0 + t_edge, envelope_m=env)


# --------------------------------------------------------------------- bifurcation diagram
def bifurcation_table(runs: Iterable[Mapping], contact_jumps_m=(),
                      jump_cycle_max_m: float | None = None, **classify_kwargs):
    """Limit-cycle amplitude against speed from a set of runs.

    Parameters
    ----------
    runs : iterable of mappings
        Each with ``speed_m_s`` [m/s], ``y`` [m], ``fs`` [Hz], and optionally
        ``t_disturbance_end`` [s] (default 0) and ``branch`` (a label such as
        ``"from_above"`` / ``"from_below"``, default ``""``).
    contact_jumps_m, jump_cycle_max_m
        The table's contact-point jumps [m] and the largest amplitude of a contact-jump
        cycle (default :data:`JUMP_CYCLE_MAX_M`): a limit cycle that
        :func:`is_contact_jump_cycle` sets apart gets the verdict
        ``contact_jump_cycle`` (its amplitude kept, not hunting).
    **classify_kwargs
        Passed to :func:`classify_response`.

    Returns
    -------
    pandas.DataFrame
        One row per run, sorted by branch then speed: ``branch``, ``speed_m_s``,
        ``verdict``, ``amplitude_m`` (measured), ``limit_cycle_amplitude_m`` (the amplitude
        for limit cycles, 0 for decaying runs: the centred solution), ``dominant_frequency_hz``,
        ``decay_ratio``, ``late_to_early_ratio``.
    """
    import pandas as pd

    rows = []
    for i, run in enumerate(runs):
        try:
            speed = float(run["speed_m_s"])
            y, fs = run["y"], run["fs"]
        except (KeyError, TypeError, ValueError):
            raise InputError("validation.stability.limit_cycle.bifurcation_table", f"runs[{i}]",
                             type(run).__name__,
                             "a mapping with speed_m_s, y and fs") from None
        r = classify_response(y, fs, run.get("t_disturbance_end", 0.0), **classify_kwargs)
        verdict = r.verdict
        if r.is_limit_cycle and is_contact_jump_cycle(
                r.amplitude_m, contact_jumps_m,
                JUMP_CYCLE_MAX_M if jump_cycle_max_m is None else jump_cycle_max_m):
            verdict = "contact_jump_cycle"
        rows.append({"branch": str(run.get("branch", "")), "speed_m_s": speed,
                     "verdict": verdict, "amplitude_m": r.amplitude_m,
                     "limit_cycle_amplitude_m": r.amplitude_m if r.is_limit_cycle else 0.0,
                     "dominant_frequency_hz": r.dominant_frequency_hz,
                     "decay_ratio": r.decay_ratio,
                     "late_to_early_ratio": r.late_to_early_ratio})
    cols = ["branch", "speed_m_s", "verdict", "amplitude_m", "limit_cycle_amplitude_m",
            "dominant_frequency_hz", "decay_ratio", "late_to_early_ratio"]
    df = pd.DataFrame(rows, columns=cols)
    return df.sort_values(["branch", "speed_m_s"], kind="mergesort").reset_index(drop=True)


def nonlinear_critical_speed(table) -> float | None:
    """Lowest speed [m/s] of a :func:`bifurcation_table` with a sustained limit cycle (on
    any branch), or None if no run hunts (a ``contact_jump_cycle`` is not hunting)."""
    lc = table.loc[table["verdict"] == "limit_cycle", "speed_m_s"]
    return float(lc.min()) if len(lc) else None


# --------------------------------------------------------------------------- ramp-down
@dataclass(frozen=True)
class RampdownResult:
    """Where the oscillation of a decelerating run vanishes (None if it does not)."""

    vanishing_speed_m_s: float | None
    vanishing_time_s: float | None
    threshold_m: float
    dominant_frequency_hz: float   # at the start of the record (hunting state)
    reason: str
    envelope_t_s: np.ndarray = field(repr=False)
    envelope_m: np.ndarray = field(repr=False)
    envelope_speed_m_s: np.ndarray = field(repr=False)


def rampdown_vanishing_speed(y, fs: float, speed_m_s, threshold_m: float = AMPLITUDE_FLOOR_M,
                             *, f_range: tuple[float, float] = F_RANGE_HZ,
                             tile_periods: float = 2.0,
                             f0_samples: int | None = None) -> RampdownResult:
    """Speed at which the oscillation envelope of a slowly decelerating run falls below
    ``threshold_m`` for good.

    The dominant frequency f_0 is taken from the first quarter of the record (the hunting
    state); the drift-free signal (:func:`remove_drift`) is enveloped in tiles of
    ``tile_periods``/f_0 seconds (a tile still holds a whole cycle while the hunting
    frequency, proportional to speed, stays above f_0/``tile_periods``). The vanishing point
    is the linear interpolation, in amplitude, between the last tile at or above the
    threshold and the next one; all later tiles are below it.

    Parameters
    ----------
    y : array_like
        Lateral displacement [m] of the wheelset, uniformly sampled.
    fs : float
        Sampling frequency [Hz].
    speed_m_s : array_like or float
        Running speed [m/s] per sample (or a scalar, which makes little sense here).
    threshold_m : float
        Envelope threshold [m] (default 0.5 mm).
    f0_samples : int, optional
        Samples the hunting frequency is taken from (default: the first quarter of the
        record; a record ended early passes the quarter of the record it would have had).
    """
    src = "validation.stability.limit_cycle.rampdown_vanishing_speed"
    y = finite_record(y, "y", src)
    fs = positive(fs, "fs", src)
    threshold_m = positive(threshold_m, "threshold_m", src)
    v = np.asarray(speed_m_s, dtype=float)
    if v.ndim == 0:
        v = np.full(y.size, float(v))
    if v.shape != y.shape or not np.all(np.isfinite(v)):
        raise InputError(src, "speed_m_s", f"array of shape {v.shape}",
                         f"finite speeds in m/s, one per sample ({y.size})")
    n0 = max(8, y.size // 4) if f0_samples is None else max(8, int(f0_samples))
    f0 = dominant_frequency(y[:n0], fs, f_range)
    osc = remove_drift(y, fs, f0 / tile_periods, method="highpass")
    t_env, env = tile_envelope(osc, fs, tile_periods / f0)
    t = np.arange(y.size) / fs
    v_env = np.interp(t_env, t, v)
    above = np.flatnonzero(env >= threshold_m)
    common = dict(threshold_m=threshold_m, dominant_frequency_hz=f0, envelope_t_s=t_env,
                  envelope_m=env, envelope_speed_m_s=v_env)
    if above.size == 0:
        return RampdownResult(None, None, reason="envelope never reaches the threshold "
                              "(no hunting at the start)", **common)
    k = int(above[-1])
    if k == env.size - 1:
        return RampdownResult(None, None, reason="oscillation persists to the end of the "
                              "record (decelerate further)", **common)
    e0, e1 = env[k], env[k + 1]
    w = (e0 - threshold_m) / (e0 - e1) if e0 != e1 else 0.0
    vs = float(v_env[k] + w * (v_env[k + 1] - v_env[k]))
    ts = float(t_env[k] + w * (t_env[k + 1] - t_env[k]))
    return RampdownResult(vs, ts, reason=f"envelope falls below {threshold_m * 1e3:.3f} mm "
                          f"between t = {t_env[k]:.2f} s and {t_env[k + 1]:.2f} s", **common)


# ------------------------------------------------------------- contact-jump cycles
#: largest amplitude [m] of a sustained cycle that counts as a contact-jump cycle rather
#: than hunting (the rule of :func:`is_contact_jump_cycle`)
JUMP_CYCLE_MAX_M = 1.0e-3
#: a contact-point jump: the active contact point moves across the wheel by more than this
#: [m] between adjacent rows of the contact table
CONTACT_JUMP_MIN_M = 2.0e-3


def contact_point_jumps(table, min_jump_m: float = CONTACT_JUMP_MIN_M) -> np.ndarray:
    """Lateral shifts |y| [m] (sorted, each once) at which a contact table's active contact
    point jumps: between two adjacent rows it moves across the wheel (the rigid-pose
    ``lat`` of either wheel's least-gap slot) by more than ``min_jump_m`` (2 mm; a contact
    point that moves continuously travels a few tenths of a millimetre per 0.1 mm row).
    A jump is where the rolling-radius difference, and so the conicity, jumps: S1002 on
    60E1 at 1:40 jumps at 0.21 mm (the second tread point, docs/validation/cooperrider.md),
    DYTSI's Cooperrider table nowhere on the tread."""
    k = table.active_slot()
    lat = np.take_along_axis(table.contact["lat"], k[:, None, :], axis=1)[:, 0, :]
    jump = np.any(np.abs(np.diff(lat, axis=1)) > min_jump_m, axis=0)
    mid = 0.5 * (table.y[1:] + table.y[:-1])[jump]
    return np.unique(np.round(np.abs(mid), 9))


def is_contact_jump_cycle(amplitude_m: float, jumps_m, max_amplitude_m: float =
                          JUMP_CYCLE_MAX_M) -> bool:
    """The rule that sets a small sustained cycle apart from hunting: a limit cycle of the
    leading wheelset with amplitude A below ``max_amplitude_m`` (1 mm: sub-millimetre)
    that crosses a contact-point jump of its table (a jump at |y_j| < A,
    :func:`contact_point_jumps`) is a **contact-jump cycle**: the wheelset oscillates across
    the jump of its rolling radius, where one-point contact makes the conicity leap (on
    S1002/60E1 1:40 from 0.11 to 0.55 within 0.05 mm) — a cycle of the rigid contact
    geometry, not the hunting of the tread's conicity. Reported with its amplitude and
    frequency, counted as not hunting; a cycle of 1 mm or more, or one on a table without
    a jump inside its amplitude, is hunting."""
    if not (amplitude_m == amplitude_m) or amplitude_m >= max_amplitude_m:
        return False
    return bool(np.any(np.asarray(jumps_m, float) < amplitude_m))
