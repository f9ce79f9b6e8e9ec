"""Ride-comfort measures on floor accelerations: the ISO 2631-1 weighted r.m.s. (lateral
comfort index), the EN 12299 mean comfort N_MV (standard method) and Sperling's ride index
Wz. Pure functions of uniformly sampled signals in m/s²; the weightings live in
:mod:`validation.comfort.filters` (re-exported here).

References
----------
* ISO 2631-1:1997, §6 (weighted r.m.s.), §8.2 (comfort, multiplying factor k = 1 on the
  floor/seat axes x, y, z), Annex C.2.3 (comfort reactions).
* EN 12299:2009, §6.6–6.7 (mean comfort standard method N_MV); weightings Wd (x, y) and
  Wb (z); 5 s r.m.s. blocks, 95th percentile over a 5 min zone (= 60 blocks). Confirmed at
  second hand (reference README; public codes PyRidy ``ComfortProcessor`` and
  credwood/ride_comfort ``compute_nmv``): N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²).
* J. Förstberg, Ride comfort and motion sickness in tilting trains, KTH 2000, eq. 3.1:
  Wz = 4.42 · a_w^0.3 with a_w the r.m.s. [m/s²] of the B-weighted acceleration
  (equivalently (100·√2·a_w)^0.3, Sperling's peak-amplitude-in-cm/s² form).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railval.errors import InputError
from validation.comfort.filters import sperling_weighting, weight_signal

#: ISO 2631-1 weighting per measurement axis (comfort, floor or seat surface, k = 1)
ISO2631_AXIS_WEIGHTING = {
    "lateral": "Wd", "y": "Wd",
    "longitudinal": "Wd", "x": "Wd",
    "vertical": "Wk", "z": "Wk",
}

#: ISO 2631-1:1997 Annex C.2.3, likely reactions to the overall weighted r.m.s. [m/s²].
#: The ranges overlap in the standard; the reference README marks the list unconfirmed and
#: the same numbers appear in a public ISO 2631-1 analyser's "Annex C" interpretation.
COMFORT_REACTIONS: tuple[tuple[float, float, str], ...] = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
)

#: EN 12299 scale for N_MV (upper bound exclusive)
NMV_SCALE: tuple[tuple[float, str], ...] = (
    (1.0, "very comfortable"),
    (2.0, "comfortable"),
    (4.0, "medium"),
    (5.0, "uncomfortable"),
    (math.inf, "very uncomfortable"),
)


def _skip(a: np.ndarray, fs: float, skip_s: float, source: str) -> np.ndarray:
    try:
        skip_s = float(skip_s)
    except (TypeError, ValueError):
        raise InputError(source, "skip_s", skip_s, "a duration in s >= 0") from None
    if not math.isfinite(skip_s) or skip_s < 0:
        raise InputError(source, "skip_s", skip_s, "a duration in s >= 0")
    n = int(round(skip_s * fs))
    if a.size - n < 2:
        raise InputError(source, "skip_s", skip_s,
                         f"shorter than the record ({a.size / fs:.3f} s)")
    return a[n:]


def rms(x) -> float:
    """Root mean square of an array."""
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x)))


def iso2631_rms(a, fs: float, axis: str = "lateral", skip_s: float = 0.0) -> float:
    """ISO 2631-1 frequency-weighted r.m.s. acceleration a_w [m/s²] on one axis.

    The comfort index of the issue is this value on the lateral floor acceleration
    (weighting Wd, multiplying factor k = 1).

    Parameters
    ----------
    a : array_like
        Acceleration [m/s²], uniformly sampled.
    fs : float
        Sampling frequency [Hz].
    axis : {"lateral", "longitudinal", "vertical", "x", "y", "z"}
        Wd for lateral/longitudinal, Wk for vertical.
    skip_s : float
        Initial duration [s] discarded AFTER weighting (the filter's start transient and the
        model's own run-in); the r.m.s. is taken over the rest.
    """
    src = "validation.comfort.indices.iso2631_rms"
    if axis not in ISO2631_AXIS_WEIGHTING:
        raise InputError(src, "axis", axis, f"one of {', '.join(ISO2631_AXIS_WEIGHTING)}")
    aw = weight_signal(ISO2631_AXIS_WEIGHTING[axis], a, fs)
    return rms(_skip(aw, float(fs), skip_s, src))


#: the band of the carbody's lateral/sway modes [Hz] (1.1-1.5 Hz on the designs; the
#: bogie and wheelset modes lie above 2 Hz): its share of the weighted mean square says
#: whether a comfort index is the carbody's oscillation
CARBODY_BAND_HZ = (0.5, 2.0)


def iso2631_spectrum_summary(a, fs: float, axis: str = "lateral", skip_s: float = 0.0,
                             band_hz: tuple = CARBODY_BAND_HZ,
                             segment_s: float = 20.0) -> tuple[float, float]:
    """Where the ISO 2631-1 weighted acceleration has its power: (dominant frequency [Hz],
    share of the weighted mean square inside ``band_hz`` [%]).

    The weighted signal of :func:`iso2631_rms` (same weighting and ``skip_s``) is
    resolved by Welch's method (Hann segments of ``segment_s`` seconds, 50 % overlap;
    ``scipy.signal.welch``); the dominant frequency is the PSD's largest value above
    0.2 Hz, the share the PSD's integral over ``band_hz`` over its integral above 0.2 Hz
    (the mean square without the record's slow drift). Pure function; SI units."""
    from scipy import signal as sps
    from scipy.integrate import trapezoid
    src = "validation.comfort.indices.iso2631_spectrum_summary"
    if axis not in ISO2631_AXIS_WEIGHTING:
        raise InputError(src, "axis", axis, f"one of {', '.join(ISO2631_AXIS_WEIGHTING)}")
    fs = float(fs)
    aw = _skip(weight_signal(ISO2631_AXIS_WEIGHTING[axis], a, fs), fs, skip_s, src)
    n = min(aw.size, max(8, int(round(segment_s * fs))))
    f, p = sps.welch(aw, fs=fs, window="hann", nperseg=n, noverlap=n // 2)
    keep = f > 0.2
    f, p = f[keep], p[keep]
    total = float(trapezoid(p, f)) if f.size > 1 else 0.0
    if not total > 0:
        return math.nan, math.nan
    inside = (f >= band_hz[0]) & (f <= band_hz[1])
    share = float(trapezoid(p[inside], f[inside])) / total if inside.sum() > 1 else 0.0
    return float(f[int(np.argmax(p))]), 100.0 * share


def comfort_reactions(a_w: float) -> tuple[str, ...]:
    """All ISO 2631-1 Annex C reactions whose (overlapping) range contains ``a_w`` [m/s²]."""
    a_w = float(a_w)
    if not math.isfinite(a_w) or a_w < 0:
        raise InputError("validation.comfort.indices.comfort_reactions", "a_w", a_w,
                         "a weighted r.m.s. acceleration in m/s² >= 0")
    return tuple(label for lo, hi, label in COMFORT_REACTIONS if lo <= a_w < hi)


def comfort_reaction_label(a_w: float) -> str:
    """The Annex C reactions of ``a_w`` joined by " / " (e.g. "a little uncomfortable /
    fairly uncomfortable" for 0.55 m/s²)."""
    return " / ".join(comfort_reactions(a_w))


def nmv_label(nmv: float) -> str:
    """EN 12299 comfort scale for N_MV: <1 very comfortable, 1–2 comfortable, 2–4 medium,
    4–5 uncomfortable, >=5 very uncomfortable."""
    nmv = float(nmv)
    if not math.isfinite(nmv) or nmv < 0:
        raise InputError("validation.comfort.indices.nmv_label", "nmv", nmv, "a value >= 0")
    return next(label for hi, label in NMV_SCALE if nmv < hi)


# --------------------------------------------------------------------------- EN 12299
def block_rms(a_weighted, fs: float, block_s: float = 5.0) -> np.ndarray:
    """r.m.s. of consecutive, non-overlapping blocks of ``block_s`` seconds (an incomplete
    trailing block is dropped)."""
    a = np.asarray(a_weighted, dtype=float)
    n = int(round(block_s * fs))
    if n < 1:
        raise InputError("validation.comfort.indices.block_rms", "block_s", block_s,
                         "at least one sample long")
    nb = a.size // n
    if nb == 0:
        raise InputError("validation.comfort.indices.block_rms", "record",
                         f"{a.size / fs:.3f} s", f"at least one {block_s} s block")
    return np.sqrt(np.mean(a[: nb * n].reshape(nb, n) ** 2, axis=1))


def nmv_from_block_rms(bx, by, bz, percentile: float = 95.0) -> tuple[float, float, float, float]:
    """N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²) from the 5 s block r.m.s. values of each axis.

    The percentile is numpy's default linear interpolation between order statistics
    (Hyndman–Fan type 7: rank 0.95·(n − 1) of the sorted values, from 0); EN 12299 does not
    specify an interpolation rule that we could confirm.

    Returns
    -------
    (nmv, a_xp95, a_yp95, a_zp95)
    """
    px, py, pz = (float(np.percentile(np.asarray(b, dtype=float), percentile))
                  for b in (bx, by, bz))
    return 6.0 * math.sqrt(px * px + py * py + pz * pz), px, py, pz


@dataclass(frozen=True)
class NmvResult:
    """EN 12299 mean comfort, standard method.

    ``nmv`` is the value of the whole record when it is shorter than one zone (5 min), and
    the largest zone value otherwise (``zone_nmv`` lists them all). ``standard_duration`` is
    False when the record holds fewer than 60 blocks: the standard method is then not
    strictly applicable and the value is the same formula over the blocks available.
    """

    nmv: float
    a_xp95: float
    a_yp95: float
    a_zp95: float
    n_blocks: int
    block_s: float
    duration_s: float
    standard_duration: bool
    zone_nmv: tuple[float, ...]
    label: str
    note: str


def en12299_nmv(ax, ay, az, fs: float, block_s: float = 5.0, zone_s: float = 300.0,
                skip_s: float = 0.0) -> NmvResult:
    """EN 12299 mean comfort N_MV (standard method) from floor accelerations [m/s²].

    x and y are weighted with Wd, z with Wb (EN 12299), then split into consecutive
    ``block_s`` r.m.s. blocks; the 95th percentile of each axis over a ``zone_s`` zone gives
    N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²).

    Records shorter than one zone (e.g. the 10 km runs of the comfort study, 100–180 s) are
    evaluated over all complete blocks available (at least one) and flagged
    ``standard_duration=False``; longer records are split into complete zones (a trailing
    part shorter than a zone is not used) and the largest zone value is returned.

    Parameters
    ----------
    ax, ay, az : array_like
        Longitudinal, lateral and vertical floor accelerations [m/s²], same length.
    fs : float
        Sampling frequency [Hz].
    block_s, zone_s : float
        Block and zone durations [s] (5 s and 300 s in EN 12299).
    skip_s : float
        Initial duration [s] discarded after weighting (filter start transient, run-in).
    """
    src = "validation.comfort.indices.en12299_nmv"
    sig = [np.asarray(v, dtype=float) for v in (ax, ay, az)]
    if not (sig[0].shape == sig[1].shape == sig[2].shape):
        raise InputError(src, "ax/ay/az", [s.shape for s in sig], "three arrays of one length")
    fs = float(fs)
    w = [weight_signal(name, s, fs) for name, s in zip(("Wd", "Wd", "Wb"), sig)]
    w = [_skip(s, fs, skip_s, src) for s in w]
    blocks = [block_rms(s, fs, block_s) for s in w]
    nb = blocks[0].size
    per_zone = int(round(zone_s / block_s))
    duration = w[0].size / fs
    if nb < per_zone:
        nmv, px, py, pz = nmv_from_block_rms(*blocks)
        zones = (nmv,)
        standard = False
        note = (f"record of {duration:.1f} s after skip holds {nb} blocks of {block_s:g} s, "
                f"fewer than one {zone_s:g} s zone ({per_zone} blocks): N_MV over the blocks "
                "available, not a standard-duration evaluation")
    else:
        nz = nb // per_zone
        results = [nmv_from_block_rms(*(b[k * per_zone:(k + 1) * per_zone] for b in blocks))
                   for k in range(nz)]
        zones = tuple(r[0] for r in results)
        nmv, px, py, pz = max(results, key=lambda r: r[0])
        standard = True
        note = (f"{nz} zone(s) of {zone_s:g} s; N_MV is the largest zone value"
                + (f"; last {nb - nz * per_zone} block(s) unused" if nb % per_zone else ""))
    return NmvResult(nmv=nmv, a_xp95=px, a_yp95=py, a_zp95=pz, n_blocks=nb,
                     block_s=float(block_s), duration_s=duration, standard_duration=standard,
                     zone_nmv=zones, label=nmv_label(nmv), note=note)


# --------------------------------------------------------------------------- Sperling
#: frequency range of Sperling's index [Hz] (Forstberg 2000: 0.5–30 Hz)
SPERLING_BAND_HZ = (0.5, 30.0)


def sperling_weighted_rms(a, fs: float, direction: str = "lateral", skip_s: float = 0.0,
                          f_band: tuple[float, float] = SPERLING_BAND_HZ) -> float:
    """r.m.s. [m/s²] of the Sperling-weighted acceleration, from the record's spectrum.

    a_w² = Σ_k B(f_k)² P_k over the one-sided periodogram bins f_k in ``f_band``, where
    P_k = 2|X_k|²/N² (P at 0 and Nyquist counted once), i.e. Parseval with a rectangular
    window, so that a pure sine on a bin gives a_w = (A/√2)·B(f) exactly.
    """
    src = "validation.comfort.indices.sperling_weighted_rms"
    a = np.asarray(a, dtype=float)
    if a.ndim != 1 or a.size < 4 or not np.all(np.isfinite(a)):
        raise InputError(src, "a", f"array of shape {a.shape}",
                         "a finite 1-D record with at least 4 samples")
    fs = float(fs)
    if not math.isfinite(fs) or fs <= 0:
        raise InputError(src, "fs", fs, "a sampling frequency in Hz > 0")
    lo, hi = (float(v) for v in f_band)
    if not (0 <= lo < hi):
        raise InputError(src, "f_band", f_band, "(f_min, f_max) with 0 <= f_min < f_max")
    a = _skip(a, fs, skip_s, src)
    a = a - a.mean()
    n = a.size
    spec = np.fft.rfft(a)
    f = np.fft.rfftfreq(n, d=1.0 / fs)
    p = 2.0 * np.abs(spec) ** 2 / n**2
    p[0] /= 2.0
    if n % 2 == 0:
        p[-1] /= 2.0
    m = (f >= lo) & (f <= hi)
    return float(np.sqrt(np.sum(sperling_weighting(f[m], direction) ** 2 * p[m])))


def sperling_index(a_w):
    """Sperling ride index Wz = 4.42 · a_w^0.3 (Forstberg 2000, eq. 3.1) from the r.m.s.
    a_w [m/s²] of the Sperling-weighted acceleration (a float, or an array elementwise)."""
    a = np.asarray(a_w, dtype=float)
    return float(4.42 * a ** 0.3) if a.ndim == 0 else 4.42 * a ** 0.3


def sperling_wz(a, fs: float, direction: str = "lateral", skip_s: float = 0.0,
                f_band: tuple[float, float] = SPERLING_BAND_HZ) -> float:
    """Sperling ride index Wz = 4.42 · a_w^0.3 (Forstberg 2000, eq. 3.1), a_w [m/s²] from
    :func:`sperling_weighted_rms` (B_y = 1.25 B_z for ``direction="lateral"``).

    The index is the r.m.s. form; the older "sum over frequencies of Wz_i^10" form gives the
    same value for a single sine and differs for broadband records.
    """
    return sperling_index(sperling_weighted_rms(a, fs, direction, skip_s, f_band))
