"""Tabulated FASTSIM: the forces precomputed once over the normalised creepages and the
ellipse ratio, interpolated at run time (Kalker's USETAB idea), with the direct FASTSIM
wherever the table could not be certified.

References
----------
* J.J. Kalker (1996), *Book of tables for the Hertzian creep-force law*, Proc. 2nd Mini
  Conference on Contact Mechanics and Wear of Rail/Wheel Systems, Budapest — USETAB: a
  contact theory's creep forces tabulated once over scaled creepages and the ellipse
  ratio a/b, interpolated in the simulation (CONTACT's ``usetab_table`` program,
  Vollebregt, eve70a/CONTACT, builds such tables with the exact theory).
* :mod:`mbs.creep.fastsim` — the theory tabulated here: every node of the table IS the
  direct FASTSIM (:func:`mbs.creep.fastsim.fastsim_core`, same grid, bound and
  Richardson extrapolation).

The normalised problem (why one table serves every contact)
-----------------------------------------------------------
With Kalker's three flexibilities L1, L2, L3 (``flexibility="kalker"``), the patch scaled
to the unit disc (x = a x', y = b y') and the traction to the bound's peak g0 = μ p0
(p0 = 1.5 N/(π a b) elliptic, 2 N/(π a b) parabolic), FASTSIM's strip marching reads

    dp'_x/dx' = u_x − k y',     dp'_y/dx' = u_y + r k x',     r = a/b,
    u_x = a ξx/(L1 g0),   u_y = a ξy/(L2 g0),   k = a b φ/(L3 g0),

with the bound on the same normalised grid. Fx/(μN), Fy/(μN) and Mz/(μN sqrt(ab)) are
functions of (u_x, u_y, k, r) only — for the discrete FASTSIM as for the theory — so one
table holds the law for every load, friction coefficient, shear modulus, patch size and
set of Kalker coefficients.

The table's coordinates (four, each uniform on its nodes)
---------------------------------------------------------
* r: log-uniform over [:data:`R_MIN`, :data:`R_MAX`] (the stand-in profiles' contact
  tables span 0.11–24); outside it the direct FASTSIM.
* the magnitude m = sqrt(u_x² + u_y² + (λ k)²), λ = ½ sqrt(1 + r²) (the RMS of the spin's
  rigid-slip gradient over the disc: spin weighed like the translational creepages), as
  τ = sqrt(m)/(sqrt(m) + sqrt(:data:`C_M`)) ∈ [0, 1] (τ = 1: full sliding; the square
  root because the forces approach full sliding slowly under spin, about as m^(−3/4));
* the in-plane angle θ = atan2(u_y, u_x);
* the spin elevation e = atan2(k, sqrt(u_x² + (u_y/r)²)): the pole of the rigid slip,
  (x', y') = (−u_y/(r k), u_x/k), enters the patch exactly at e = ±π/4, where the forces
  have a kink — a row of nodes lies there; uniform in each band, twice as fine in the two
  spin-dominated polar bands |e| > π/4 (:data:`NE_POLE`, :data:`NE_MID`).

The law is odd in all creepages and the mirror y → −y takes (u_y, k) to (−u_y, −k) and
(Fy, Mz) to (−Fy, −Mz): every state folds into u_x ≥ 0, u_y ≥ 0 (θ ∈ [0, π/2]).

What is stored: the law's linear limit exactly, the rest interpolated
----------------------------------------------------------------------
The discrete FASTSIM's linear limit is linear in the normalised state with five grid
constants: Fx' = −A u_x, Fy' = −A u_y + B r k, Mz' = E sqrt(r) u_y + (F r^1.5 + H/sqrt(r)) k
(A = 4/π with the elliptic bound — Kalker's f11, f22 exactly —, B ≈ −3/8 — Kalker's f23 to
FASTSIM's 0.19 % — and FASTSIM's own spin moment; measured on the direct FASTSIM when the
table is built, ``_H_LIN``). With s = m/(m + C_M), the table stores
R = (F − (1 − s) F_lin)/s, which is 0 at m → 0 (the law is linear there), F_∞ − C_M F_lin/m
at full sliding and smooth between, and the force is F = s R + (1 − s) F_lin with R
interpolated multilinearly: the small-creepage tangent is the law's own, not interpolated
(0.01 % of the linear terms), and saturation is reached smoothly. After the interpolation
|F| ≤ μN and |Mz| ≤ μN sqrt((a² + b²)/5) (the direct law's bounds).

Certified cells
---------------
The forces have kinks where the zones of adhesion and slip change their topology, and a
multilinear table converges only as the first power of its spacing across them. So every
cell of the table is checked against the direct FASTSIM at 19 interior points
(:data:`CHECK_POINTS`: its centre, four points on its diagonals and the 16 at 1/4 and 3/4
of every axis) when the table is built; a cell whose error exceeds :data:`CELL_TOLERANCE`
(of μN on Fx, Fy; of μN sqrt(ab) on Mz) is marked, and a state in a marked cell is
computed by the direct FASTSIM. The check points bound a cell's error only where they see
it: with the first five alone a certified cell of the spin-dominated band erred by 0.64 %
of μN inside (a kink crossing it between them) at the states of the S1002 run below; with
the 19, 0.29 % at most on those states. The accuracy against
the direct FASTSIM over the whole creepage range, and how often runs take the direct path,
are measured by ``benchmarks/creep_table_accuracy.py`` and tested in
``tests/mbs/creep/test_creep_fastsim_table.py``; the numbers are in docs/theory/creep.md.

On a run's own states
---------------------
``benchmarks/creep_table_states.py`` records the slots in contact of a run and compares
the two laws on exactly those states. On S1002 / 60E1 1:20 at ERRI low × 0.25, 200 km/h
(``tests/mbs/creep/test_creep_table_run_states.py``): the treads within 0.07 % of μN
(summed lateral force +0.008 %), the sliding second contact on the flange root within
0.25 % (mean along the force +0.04 %: the direct law's own wiggle near full sliding,
smoothed; measured with the five check points). A single run there is no measure of the law: the ride amplifies any change of
the forces of this size (so does G × 1.0003 under the direct law) into a different
late motion of a bogie; ``benchmarks/creep_table_ensemble.py`` compares the two laws over
ensembles of runs (within 0.2 % at 200 km/h, docs/theory/creep.md).

Cost: about 0.2–0.3 µs per call in the kernel against 4 µs of the direct FASTSIM (default
grid); a table of 19 MB (float64), built on both cores in about 20 s when it is not in the
cache (10 s with the five check points of the first release).

Cached in memory and on disk (``<cache>/creep_tables/<key>.npy``, beside the contact
tables of :func:`profiles.cache.cache_dir`), keyed by the grid, the law's options,
:data:`VERSION` and the sources of this module, of :mod:`mbs.creep.fastsim` and of
:mod:`mbs.creep.bounds`.
"""

from __future__ import annotations

import hashlib
import inspect
import itertools
import math
from math import atan2, log, pi, sqrt

import numpy as np
from numba import njit, prange

from mbs.grid import grid_index

from mbs.creep.fastsim import (broadcast_flat, fastsim, fastsim_core, fastsim_flexibilities,
                               fastsim_vec)
from mbs.creep.laws import FASTSIM_BOUNDS, FASTSIM_NX, FASTSIM_NY
from mbs.creep.bounds import clamp_spin_moment, clamp_to_friction
from mbs.creep.linear import G_STEEL

#: algorithm version of the table (part of its cache key)
VERSION = 1
#: the ellipse ratio a/b covered by the table [-] (log-uniform nodes)
R_MIN, R_MAX, N_R = 0.08, 30.0, 19
#: the creepage magnitude's map τ = sqrt(m)/(sqrt(m) + sqrt(C_M)) [-] and its nodes
C_M, N_M = 1.5, 41
#: nodes of the in-plane angle θ ∈ [0, π/2]; intervals of the spin elevation e in each
#: polar band [π/4, π/2] (and mirrored) and in the middle band [−π/4, π/4]: nodes at
#: e = ±π/4, finer towards the spin-dominated poles (the forces change fastest there)
N_THETA = 16
NE_POLE, NE_MID = 16, 16
N_E = 2 * NE_POLE + NE_MID + 1
#: a cell whose interpolation misses the direct FASTSIM by more than this at a check
#: point (of μN on Fx, Fy; of μN sqrt(ab) on Mz) is computed directly
CELL_TOLERANCE = 3e-3
#: the check points of a cell (fractions of the cell along r, τ, θ, e): its centre, four
#: points on its diagonals and the 16 points at 1/4 and 3/4 of every axis (19 distinct;
#: the first five alone passed a cell of the spin-dominated band that a kink crosses
#: between them, 0.64 % of μN inside it at the S1002 flange-root contact's states:
#: docs/theory/creep.md)
_DIAGONAL_POINTS = ((0.5, 0.5, 0.5, 0.5), (0.25, 0.75, 0.25, 0.75), (0.75, 0.25, 0.75, 0.25),
                    (0.15, 0.85, 0.85, 0.15), (0.85, 0.15, 0.15, 0.85))
CHECK_POINTS = _DIAGONAL_POINTS + tuple(p for p in itertools.product((0.25, 0.75), repeat=4)
                                        if p not in _DIAGONAL_POINTS)

# header of the packed table (float64 array): its layout; then the node data
# (n_r, n_m, n_th, n_e, 3) in C order; then one flag per cell (1.0: direct)
_H_VERSION, _H_NR, _H_NM, _H_NTH, _H_NE, _H_LRMIN, _H_LRMAX, _H_CM, _H_PARABOLIC, \
    _H_RICHARDSON, _H_NX, _H_NY, _H_TOL, _H_NEP, _H_LIN = range(15)
#: the law's linear limit in the normalised creepages (module docstring): Fx' = −A u_x,
#: Fy' = −A u_y + B r k, Mz' = E sqrt(r) u_y + (F r^1.5 + H/sqrt(r)) k; A, B, E, F, H at
#: header[_H_LIN:_H_LIN + 5], measured on the direct FASTSIM when the table is built
N_HEADER = 24
#: the magnitude of the linear-limit nodes (τ = 0) and of the full-sliding nodes (τ = 1),
#: in units of C_M
_M_SMALL, _M_FULL = 1e-9, 1e9

_MEMORY: dict = {}


def table_key(nx: int, ny: int, parabolic: bool, richardson: bool) -> str:
    """Cache key of the table of these FASTSIM options: a hash of the grid, the options,
    :data:`VERSION` and the sources of this module, of :mod:`mbs.creep.fastsim` and of the
    bounds both apply (:mod:`mbs.creep.bounds`)."""
    import mbs.creep.bounds as bounds
    import mbs.creep.fastsim as fs
    from railval.provenance import stable_hash
    src = hashlib.sha256()
    for mod in (fs, bounds, inspect.getmodule(table_key)):
        src.update(inspect.getsource(mod).encode())
    return stable_hash({"version": VERSION,
                        "grid": [R_MIN, R_MAX, N_R, C_M, N_M, N_THETA, NE_POLE, NE_MID,
                                 CELL_TOLERANCE,
                                 [list(p) for p in CHECK_POINTS]],
                        "nx": int(nx), "ny": int(ny), "parabolic": bool(parabolic),
                        "richardson": bool(richardson), "source": src.hexdigest()})


def cache_path(key: str):
    """The disk file of the table ``key`` (beside the contact tables' cache folder)."""
    from profiles.cache import cache_dir
    return cache_dir().parent / "creep_tables" / f"{key}.npy"


def fastsim_table(nx: int, ny: int, parabolic: bool, richardson: bool,
                  use_disk: bool = True) -> np.ndarray:
    """The packed table (read-only float64 array) of FASTSIM with these options: from
    memory, else from the disk cache, else built (:func:`build_table`) and saved."""
    key = table_key(nx, ny, parabolic, richardson)
    if key in _MEMORY:
        return _MEMORY[key]
    path = cache_path(key)
    table = None
    if use_disk and path.is_file():
        try:
            table = np.load(path, allow_pickle=False)
        except (OSError, ValueError):     # a damaged or foreign file: rebuild it
            table = None
        if table is not None and not _valid(table, nx, ny, parabolic, richardson):
            table = None
    if table is None:
        table = build_table(nx, ny, parabolic, richardson)
        if use_disk:
            try:
                from railval.io import atomic_save
                atomic_save(path, lambda tmp: np.save(tmp, table, allow_pickle=False))
            except OSError:
                pass
    table.setflags(write=False)
    _MEMORY[key] = table
    return table


def table_for(nx, ny, bound, flexibility, richardson) -> np.ndarray:
    """The table of FASTSIM's keyword options (:func:`mbs.creep.fastsim.fastsim`): its
    flexibilities must be Kalker's."""
    if flexibility != "kalker":
        raise ValueError("the FASTSIM table holds Kalker's flexibilities only")
    return fastsim_table(int(nx), int(ny), FASTSIM_BOUNDS[bound] == 1, bool(richardson))


def _size() -> int:
    cells = (N_R - 1) * (N_M - 1) * (N_THETA - 1) * (N_E - 1)
    return N_HEADER + N_R * N_M * N_THETA * N_E * 3 + cells


def _valid(t, nx, ny, parabolic, richardson) -> bool:
    return (t.ndim == 1 and t.dtype == np.float64 and t.size == _size()
            and tuple(t[[_H_VERSION, _H_NR, _H_NM, _H_NTH, _H_NE, _H_NX, _H_NY]])
            == (VERSION, N_R, N_M, N_THETA, N_E, nx, ny)
            and t[_H_CM] == C_M and t[_H_TOL] == CELL_TOLERANCE and t[_H_NEP] == NE_POLE
            and bool(t[_H_PARABOLIC]) == bool(parabolic)
            and bool(t[_H_RICHARDSON]) == bool(richardson)
            and bool(np.all(np.isfinite(t))))


def build_table(nx: int, ny: int, parabolic: bool, richardson: bool) -> np.ndarray:
    """Compute the packed table: the linear limit's constants, every node by the direct
    FASTSIM on a reference patch (b = 1, a = r, N = μ = 1, L1 = L2 = L3 = 1) with the
    node's normalised creepages, then every cell checked at :data:`CHECK_POINTS`."""
    t = np.zeros(_size())
    t[_H_VERSION], t[_H_NR], t[_H_NM], t[_H_NTH], t[_H_NE] = VERSION, N_R, N_M, N_THETA, N_E
    t[_H_LRMIN], t[_H_LRMAX], t[_H_CM] = math.log(R_MIN), math.log(R_MAX), C_M
    t[_H_PARABOLIC], t[_H_RICHARDSON] = float(parabolic), float(richardson)
    t[_H_NX], t[_H_NY], t[_H_TOL], t[_H_NEP] = nx, ny, CELL_TOLERANCE, NE_POLE
    _linear_limit(t, int(nx), int(ny), bool(parabolic), bool(richardson))
    _fill(t, int(nx), int(ny), bool(parabolic), bool(richardson))
    _certify(t, np.array(CHECK_POINTS, dtype=float), int(nx), int(ny), bool(parabolic),
             bool(richardson))
    return t


@njit(cache=True)
def _spin_weight(r):
    """λ = ½ sqrt(1 + r²): the RMS of the spin's rigid-slip gradient over the unit disc
    per unit k (the spin weighed like the translational creepages in the magnitude)."""
    return 0.5 * sqrt(1.0 + r * r)


@njit(cache=True)
def _elevation(t, ge):
    """The spin elevation e [rad] at grid coordinate ``ge`` (node units): uniform in each
    polar band [−π/2, −π/4], [π/4, π/2] (``_H_NEP`` intervals each) and in the middle."""
    n_p = t[_H_NEP]
    n_mid = t[_H_NE] - 1.0 - 2.0 * n_p
    q = 0.25 * pi
    if ge <= n_p:
        return -2.0 * q + q * ge / n_p
    if ge <= n_p + n_mid:
        return -q + 2.0 * q * (ge - n_p) / n_mid
    return q + q * (ge - n_p - n_mid) / n_p


@njit(cache=True)
def _elevation_node(t, e):
    """The grid coordinate (node units) of the spin elevation ``e`` [rad]: the inverse of
    :func:`_elevation`."""
    n_p = t[_H_NEP]
    n_mid = t[_H_NE] - 1.0 - 2.0 * n_p
    q = 0.25 * pi
    if e <= -q:
        return (e + 2.0 * q) / q * n_p
    if e <= q:
        return n_p + (e + q) / (2.0 * q) * n_mid
    return n_p + n_mid + (e - q) / q * n_p


@njit(cache=True)
def _state(t, gr, gm, gth, ge):
    """The normalised state (u_x, u_y, k, r, s) at the grid coordinates (node units,
    fractional between nodes) ``gr``, ``gm``, ``gth``, ``ge`` of table ``t``."""
    n_m = int(t[_H_NM])
    lr0 = t[_H_LRMIN]
    r = math.exp(lr0 + gr / (t[_H_NR] - 1.0) * (t[_H_LRMAX] - lr0))
    cm = t[_H_CM]
    tau = gm / (n_m - 1.0)
    if tau <= 0.0:
        m = _M_SMALL * cm
    elif tau >= 1.0:
        m = _M_FULL * cm
    else:
        m = cm * (tau / (1.0 - tau)) ** 2
    s = m / (m + cm)
    th = 0.5 * pi * gth / (t[_H_NTH] - 1.0)
    e = _elevation(t, ge)
    c = math.cos(th)
    sn = math.sin(th)
    q = sqrt(c * c + sn * sn / (r * r))
    lam = _spin_weight(r)
    ce = math.cos(e)
    se = math.sin(e)
    den = sqrt(ce * ce + lam * lam * q * q * se * se)
    rho = m * ce / den
    return rho * c, rho * sn, m * q * se / den, r, s, m


@njit(cache=True)
def _direct(ux, uy, k, r, nx, ny, parabolic, richardson):
    """The direct FASTSIM of a normalised state on the reference patch: Fx/(μN),
    Fy/(μN), Mz/(μN sqrt(ab))."""
    g0 = (2.0 if parabolic else 1.5) / (pi * r)     # μ p0 (N = μ = 1, b = 1, a = r)
    fx, fy, mz = fastsim_core(ux * g0 / r, uy * g0 / r, k * g0 / r, 1.0, r, 1.0, 1.0, 1.0,
                              1.0, 1.0, nx, ny, parabolic, richardson)
    return fx, fy, mz / sqrt(r)


@njit(cache=True)
def _strides(t):
    s_e = 3
    s_th = int(t[_H_NE]) * s_e
    s_m = int(t[_H_NTH]) * s_th
    s_r = int(t[_H_NM]) * s_m
    return s_r, s_m, s_th, s_e


@njit(cache=True)
def _linear_limit(t, nx, ny, parabolic, richardson):
    """The constants A, B, E, F, H of the law's linear limit (``_H_LIN``), from the
    direct FASTSIM at u = 1e-9 on the reference patches r = 1 and r = 4."""
    eps = 1e-9
    fx1, _, _ = _direct(eps, 0.0, 0.0, 1.0, nx, ny, parabolic, richardson)
    _, _, mzy = _direct(0.0, eps, 0.0, 1.0, nx, ny, parabolic, richardson)
    _, fyk, mzk1 = _direct(0.0, 0.0, eps, 1.0, nx, ny, parabolic, richardson)
    _, _, mzk4 = _direct(0.0, 0.0, eps, 4.0, nx, ny, parabolic, richardson)
    t[_H_LIN] = -fx1 / eps
    t[_H_LIN + 1] = fyk / eps
    t[_H_LIN + 2] = mzy / eps
    # mz_k(r) = F r^1.5 + H r^-0.5: F + H at r = 1, 8 F + H/2 at r = 4
    m1 = mzk1 / eps
    m4 = mzk4 / eps
    F = (m4 - 0.5 * m1) / 7.5
    t[_H_LIN + 3] = F
    t[_H_LIN + 4] = m1 - F


@njit(cache=True)
def _linear(t, ux, uy, k, r):
    """The law's linear limit (Fx', Fy', Mz') at the normalised state (``_H_LIN``)."""
    sr = sqrt(r)
    return (-t[_H_LIN] * ux,
            -t[_H_LIN] * uy + t[_H_LIN + 1] * r * k,
            t[_H_LIN + 2] * sr * uy + (t[_H_LIN + 3] * r * sr + t[_H_LIN + 4] / sr) * k)


@njit(cache=True, parallel=True)
def _fill(t, nx, ny, parabolic, richardson):
    n_r, n_m, n_th, n_e = int(t[_H_NR]), int(t[_H_NM]), int(t[_H_NTH]), int(t[_H_NE])
    s_r, s_m, s_th, s_e = _strides(t)
    for ir in prange(n_r):
        for im in range(n_m):
            for ith in range(n_th):
                for ie in range(n_e):
                    ux, uy, k, r, s, m = _state(t, ir, im, ith, ie)
                    fx, fy, mz = _direct(ux, uy, k, r, nx, ny, parabolic, richardson)
                    lx, ly, lm = _linear(t, ux, uy, k, r)
                    wl = t[_H_CM] / (m + t[_H_CM])
                    j = N_HEADER + ir * s_r + im * s_m + ith * s_th + ie * s_e
                    t[j] = (fx - wl * lx) / s
                    t[j + 1] = (fy - wl * ly) / s
                    t[j + 2] = (mz - wl * lm) / s


@njit(cache=True)
def _interp(t, ir, wr, im, wm, ith, wth, ie, we):
    """The stored R (module docstring) interpolated multilinearly in the cell (ir, im, ith, ie) at the
    weights (wr, wm, wth, we)."""
    s_r, s_m, s_th, s_e = _strides(t)
    gx = 0.0
    gy = 0.0
    gm = 0.0
    for dr in range(2):
        fr = wr if dr else 1.0 - wr
        for dm in range(2):
            fm = fr * (wm if dm else 1.0 - wm)
            for dth in range(2):
                fth = fm * (wth if dth else 1.0 - wth)
                j = (N_HEADER + (ir + dr) * s_r + (im + dm) * s_m + (ith + dth) * s_th
                     + ie * s_e)
                f0 = fth * (1.0 - we)
                f1 = fth * we
                gx += f0 * t[j] + f1 * t[j + s_e]
                gy += f0 * t[j + 1] + f1 * t[j + s_e + 1]
                gm += f0 * t[j + 2] + f1 * t[j + s_e + 2]
    return gx, gy, gm


@njit(cache=True)
def _flag_index(t, ir, im, ith, ie):
    n_m, n_th, n_e = int(t[_H_NM]), int(t[_H_NTH]), int(t[_H_NE])
    nodes = int(t[_H_NR]) * n_m * n_th * n_e * 3
    return N_HEADER + nodes + ((ir * (n_m - 1) + im) * (n_th - 1) + ith) * (n_e - 1) + ie


@njit(cache=True, parallel=True)
def _certify(t, points, nx, ny, parabolic, richardson):
    n_r, n_m, n_th, n_e = int(t[_H_NR]), int(t[_H_NM]), int(t[_H_NTH]), int(t[_H_NE])
    tol = t[_H_TOL]
    for ir in prange(n_r - 1):
        for im in range(n_m - 1):
            for ith in range(n_th - 1):
                for ie in range(n_e - 1):
                    bad = 0.0
                    for p in range(points.shape[0]):
                        w = points[p]
                        ux, uy, k, r, s, m = _state(t, ir + w[0], im + w[1],
                                                    ith + w[2], ie + w[3])
                        fx, fy, mz = _direct(ux, uy, k, r, nx, ny, parabolic, richardson)
                        gx, gy, gm = _interp(t, ir, w[0], im, w[1], ith, w[2], ie, w[3])
                        lx, ly, lm = _linear(t, ux, uy, k, r)
                        wl = t[_H_CM] / (m + t[_H_CM])
                        if (sqrt((s * gx + wl * lx - fx) ** 2 + (s * gy + wl * ly - fy) ** 2)
                                > tol or abs(s * gm + wl * lm - mz) > tol):
                            bad = 1.0
                            break
                    t[_flag_index(t, ir, im, ith, ie)] = bad


@njit(cache=True)
def _locate(table, xi_x, xi_y, phi, N, a, b, L1, L2, L3, mu):
    """Where a state lies in the table: ``(where, cell, state)`` with ``where`` 0 (the
    table), 1 (the direct FASTSIM: ratio outside the table, uncertified cell) or 2 (NaN),
    ``cell`` = (ir, wr, im, wm, ith, wth, ie, we) and ``state`` = the folded normalised
    (u_x, u_y, k, r, m, s1, s2) (signs s1, s2 of the fold)."""
    r = a / b
    lr = log(r)
    lr0 = table[_H_LRMIN]
    lr1 = table[_H_LRMAX]
    g0 = mu * (2.0 if table[_H_PARABOLIC] != 0.0 else 1.5) * N / (pi * a * b)
    ux = a * xi_x / (L1 * g0)
    uy = a * xi_y / (L2 * g0)
    k = a * b * phi / (L3 * g0)
    # fold into u_x >= 0, u_y >= 0 (the law is odd; the mirror y -> -y)
    s1 = 1.0
    if ux < 0.0:
        ux, uy, k, s1 = -ux, -uy, -k, -1.0
    s2 = 1.0
    if uy < 0.0:
        uy, k, s2 = -uy, -k, -1.0
    w = _spin_weight(r) * k
    m = sqrt(ux * ux + uy * uy + w * w)
    cm = table[_H_CM]
    sq = sqrt(m)
    tau = sq / (sq + sqrt(cm))
    state = (ux, uy, k, r, m, s1, s2)
    if not (tau >= 0.0 and tau <= 1.0 and lr == lr):     # NaN (or inf/inf)
        return 2, (0, 0.0, 0, 0.0, 0, 0.0, 0, 0.0), state
    if not (lr >= lr0 and lr <= lr1):
        return 1, (0, 0.0, 0, 0.0, 0, 0.0, 0, 0.0), state
    n_m = int(table[_H_NM])
    uyr = uy / r
    ir, wr = grid_index((lr - lr0) / (lr1 - lr0) * (table[_H_NR] - 1.0), int(table[_H_NR]))
    im, wm = grid_index(tau * (n_m - 1), n_m)
    ith, wth = grid_index(atan2(uy, ux) / (0.5 * pi) * (table[_H_NTH] - 1.0),
                     int(table[_H_NTH]))
    ie, we = grid_index(_elevation_node(table, atan2(k, sqrt(ux * ux + uyr * uyr))),
                   int(table[_H_NE]))
    where = 1 if table[_flag_index(table, ir, im, ith, ie)] != 0.0 else 0
    return where, (ir, wr, im, wm, ith, wth, ie, we), state


@njit(cache=True)
def fastsim_tabulated(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, table):
    """Creep forces (Fx, Fy, Mz) on the wheel [N, N, N m] by the tabulated FASTSIM
    ``table`` (:func:`fastsim_table`; Kalker's flexibilities): the inputs and conventions
    of :func:`mbs.creep.fastsim.fastsim_fast`. NaN in → NaN out; an ellipse ratio outside
    the table or a state in an uncertified cell → the direct FASTSIM."""
    if N <= 0.0 or a <= 0.0 or b <= 0.0 or mu <= 0.0:
        return 0.0, 0.0, 0.0
    L1, L2, L3 = fastsim_flexibilities(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G,
                                       False)
    where, cell, state = _locate(table, xi_x, xi_y, phi, N, a, b, L1, L2, L3, mu)
    if where == 2:
        return math.nan, math.nan, math.nan
    if where == 1:
        return fastsim_core(xi_x, xi_y, phi, N, a, b, L1, L2, L3, mu, int(table[_H_NX]),
                            int(table[_H_NY]), table[_H_PARABOLIC] != 0.0,
                            table[_H_RICHARDSON] != 0.0)
    ux, uy, k, r, m, s1, s2 = state
    if m == 0.0:
        return 0.0, 0.0, 0.0
    gx, gy, gm = _interp(table, *cell)
    lx, ly, lm = _linear(table, ux, uy, k, r)
    cm = table[_H_CM]
    s = m / (m + cm)
    wl = cm / (m + cm)
    fmax = mu * N
    fx = s1 * fmax * (s * gx + wl * lx)
    fy = s1 * s2 * fmax * (s * gy + wl * ly)
    mz = s1 * s2 * fmax * sqrt(a * b) * (s * gm + wl * lm)
    # the direct law's bounds, against the interpolation's overshoot
    fx, fy = clamp_to_friction(fx, fy, fmax)
    mz = clamp_spin_moment(mz, fmax, a, b)
    # the law's exact zeros (Fx odd in u_x at fixed (u_y, k); Fy, Mz vanish with u_y = k
    # = 0), which the interpolation leaves as residues of 1e-17 μN
    if ux == 0.0:
        fx = 0.0
    if uy == 0.0 and k == 0.0:
        fy = 0.0
        mz = 0.0
    return fx, fy, mz


@njit(cache=True)
def tabulated_share(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, table):
    """1.0 if :func:`fastsim_tabulated` interpolates this state, 0.0 if it takes the
    direct FASTSIM, −1.0 for no contact or NaN (the benchmarks' count)."""
    if N <= 0.0 or a <= 0.0 or b <= 0.0 or mu <= 0.0:
        return -1.0
    L1, L2, L3 = fastsim_flexibilities(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G,
                                       False)
    where, _, _ = _locate(table, xi_x, xi_y, phi, N, a, b, L1, L2, L3, mu)
    return 1.0 if where == 0 else (0.0 if where == 1 else -1.0)


@njit(cache=True)
def tabulated_loop(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, table, fx, fy, mz):
    """:func:`fastsim_tabulated` over flat arrays into ``fx``, ``fy``, ``mz``."""
    for k in range(xi_x.size):
        fx[k], fy[k], mz[k] = fastsim_tabulated(xi_x[k], xi_y[k], phi[k], N[k], a[k], b[k],
                                                c11[k], c22[k], c23[k], mu[k], G, table)


# ------------------------------------------------------------- the law's functions
def fastsim_law(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V=0.0, G=G_STEEL,
                nx=FASTSIM_NX, ny=FASTSIM_NY, bound="elliptic", flexibility="kalker",
                richardson=True, tabulated=True):
    """The FASTSIM creep law (:data:`mbs.creep.laws.FASTSIM`, what
    :func:`mbs.creep.creep_forces` and every run use): interpolated in the table of the
    direct FASTSIM of the same options (``tabulated``, the default; Kalker's
    flexibilities only), else the direct :func:`mbs.creep.fastsim.fastsim`. Arguments and
    result [N, N, N·m] as there."""
    if not tabulated:
        return fastsim(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G, nx, ny,
                       bound, flexibility, richardson)
    return fastsim_tabulated(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G,
                             table_for(nx, ny, bound, flexibility, richardson))


def fastsim_law_vec(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V=0.0, G=G_STEEL,
                    nx=FASTSIM_NX, ny=FASTSIM_NY, bound="elliptic", flexibility="kalker",
                    richardson=True, tabulated=True):
    """:func:`fastsim_law` over arrays (numpy broadcasting; one compiled loop)."""
    if not tabulated:
        return fastsim_vec(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G, nx, ny,
                           bound, flexibility, richardson)
    flat, shape, out = broadcast_flat(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu)
    tabulated_loop(*flat, float(G), table_for(nx, ny, bound, flexibility, richardson), *out)
    return tuple(v.reshape(shape) for v in out)


def kernel_table(options: dict):
    """The law's data array for the compiled kernel (:meth:`mbs.creep.laws.LawRecord.
    kernel_data`): the table of these complete FASTSIM options when ``tabulated``, else
    None."""
    if not options["tabulated"]:
        return None
    return fastsim_table(options["nx"], options["ny"], FASTSIM_BOUNDS[options["bound"]] == 1,
                         options["richardson"])
