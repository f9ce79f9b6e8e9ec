"""Tangential wheel/rail creep-force laws: one interface, four laws.

Laws (``law`` names):

* ``"polach"`` — Polach (1999, 2005): closed-form saturation with spin, reduction factors
  k_A, k_S and friction falling with the slip velocity. :mod:`mbs.creep_polach`. Its
  single combined coefficient does not reduce to Kalker for combined creepage.
* ``"fastsim"`` — Kalker's simplified theory, strip-marching over the ellipse (numba).
  :mod:`mbs.creep_fastsim`.
* ``"she"`` — Shen, Hedrick & Elkins (1983): the linear resultant saturated by the
  Johnson–Vermeulen cubic. :mod:`mbs.creep_she`. The simulator's default
  (:data:`mbs.creep_choice.DEFAULT_LAW`; why: docs/theory/creep.md).
* ``"linear"`` — Kalker's linear theory, unsaturated (reference / linearisation only).
  :mod:`mbs.creep_linear`.

All share the positional signature (SI units; conventions in :mod:`mbs.creep_linear`:
contact frame x along the rolling direction, y lateral in the contact plane, n = x × y;
creepage = (wheel − rail material-point velocity)/V; forces ON THE WHEEL)::

    law(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G) -> (Fx, Fy, Mz)

Two ways in:

* :func:`creep_forces` — validates every input (one :class:`~railval.errors.InputError`
  naming the field), accepts scalars or arrays (then uses the vectorised versions). For
  setup, tests and post-processing.
* :func:`creep_law` — validates the law name and options once and returns the bare fast
  callable for the simulator's inner loop (no checks: ``N <= 0`` gives zero forces, NaN
  propagates).

Which law a run uses (command line > design > default) is :mod:`mbs.creep_choice`;
:func:`kalker_deviation` measures a law against Kalker's linear theory.
"""

from __future__ import annotations

import math
from math import sqrt
from numbers import Real

import numpy as np

from railval.errors import InputError
from mbs.creep_fastsim import (BOUNDS, FLEXIBILITIES, NX_DEFAULT, NY_DEFAULT, fastsim,
                               fastsim_fast, fastsim_vec)
from mbs.creep_linear import G_STEEL, kalker_linear, kalker_linear_vec, spin_moment_bound
from mbs.creep_choice import (DEFAULT_LAW, LAWS, RUN_DEFAULT_OPTIONS, CreepChoice,
                              checked_law_options, law_options, parse_law_options,
                              resolve_creep)
from mbs.creep_polach import POLACH_PARAMETER_SETS, polach, polach_vec
from mbs.creep_she import shen_hedrick_elkins, shen_hedrick_elkins_vec

__all__ = [
    "LAWS", "DEFAULT_LAW", "RUN_DEFAULT_OPTIONS", "G_STEEL", "POLACH_PARAMETER_SETS",
    "creep_forces", "creep_law", "check_contact_inputs", "law_options",
    "checked_law_options", "parse_law_options", "CreepChoice", "resolve_creep",
    "kalker_deviation", "kalker_linear", "polach", "fastsim",
    "shen_hedrick_elkins", "kalker_linear_vec", "polach_vec", "fastsim_vec",
    "shen_hedrick_elkins_vec", "spin_moment_bound",
]

_SOURCE = "creep law"


def creep_law(law=DEFAULT_LAW, **options):
    """The fast callable of a law, options bound, for the simulator's inner loop.

    Returns
    -------
    callable
        ``f(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G) -> (Fx, Fy, Mz)``,
        all positional, scalar floats, no input checks (``N <= 0`` → zeros, NaN → NaN).
    """
    opts = law_options(law, **options)
    if law == "linear":
        return kalker_linear
    if law == "she":
        return shen_hedrick_elkins
    if law == "polach":
        k_A, k_S, A, B = opts["k_A"], opts["k_S"], opts["A"], opts["B"]
        if (k_A, k_S, A, B) == (1.0, 0.4, 0.4, 0.6):   # the function's own defaults
            return polach

        def polach_bound(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G=G_STEEL):
            return polach(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G,
                          k_A, k_S, A, B)
        return polach_bound
    nx, ny = opts["nx"], opts["ny"]
    parabolic = BOUNDS[opts["bound"]] == 1
    blended = FLEXIBILITIES[opts["flexibility"]] == 1
    richardson = opts["richardson"]

    def fastsim_bound(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V=0.0, G=G_STEEL):
        return fastsim_fast(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, nx, ny,
                            parabolic, blended, richardson)
    return fastsim_bound


_SCALAR_FUNCS = {"polach": polach, "fastsim": fastsim, "she": shen_hedrick_elkins,
                 "linear": kalker_linear}
_VECTOR_FUNCS = {"polach": polach_vec, "fastsim": fastsim_vec,
                 "she": shen_hedrick_elkins_vec, "linear": kalker_linear_vec}
_INPUT_NAMES = ("xi_x", "xi_y", "phi", "N", "a", "b", "c11", "c22", "c23", "c33", "mu", "V")


_ALL_NAMES = _INPUT_NAMES + ("G",)
#: (name, lower bound, strict) — the admissible ranges checked by check_contact_inputs
_RANGES = (("a", 0.0, False), ("b", 0.0, False), ("c11", 0.0, True), ("c22", 0.0, True),
           ("c23", 0.0, True), ("c33", 0.0, True), ("mu", 0.0, False), ("G", 0.0, True))
_UNITS = {"a": " [m]", "b": " [m]", "G": " [Pa]"}


def check_contact_inputs(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G=G_STEEL,
                         source=_SOURCE):
    """Raise :class:`InputError` unless the contact inputs are physically admissible.

    All finite; ``a, b >= 0`` [m]; ``c11, c22, c23, c33 > 0``; ``mu >= 0``; ``G > 0`` [Pa].
    ``N`` may be negative (no contact → zero force). Scalars or arrays.
    """
    values = dict(zip(_ALL_NAMES, (xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G)))
    if all(isinstance(v, Real) for v in values.values()):     # scalar fast path
        for name, v in values.items():
            if not math.isfinite(v):
                raise InputError(source, name, float(v), "a finite number")
        for name, lower, strict in _RANGES:
            x = values[name]
            if x < lower or (strict and x == lower):
                raise InputError(source, name, float(x), _expected(lower, strict, name))
        return
    arrays = {name: np.asarray(v, dtype=float) for name, v in values.items()}
    for name, arr in arrays.items():
        bad = ~np.isfinite(arr)
        if np.any(bad):
            raise InputError(source, name, _first_bad(arr, bad), "a finite number")
    for name, lower, strict in _RANGES:
        arr = arrays[name]
        bad = (arr <= lower) if strict else (arr < lower)
        if np.any(bad):
            raise InputError(source, name, _first_bad(arr, bad),
                             _expected(lower, strict, name))


def _expected(lower, strict, name):
    return f"{'>' if strict else '>='} {lower:g}{_UNITS.get(name, '')}"


def _first_bad(arr, bad):
    return float(arr[bad].flat[0]) if arr.ndim else float(arr)


def creep_forces(law, xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G=G_STEEL,
                 **law_options_):
    """Creep forces on the wheel [N, N, N·m] by the named law, with full input checks.

    Parameters
    ----------
    law : str
        ``"polach"``, ``"fastsim"``, ``"she"`` or ``"linear"``.
    xi_x, xi_y : float or array
        Longitudinal and lateral creepage [-].
    phi : float or array
        Spin creepage [1/m].
    N : float or array
        Normal force [N] (``<= 0``: no contact, zero force).
    a, b : float or array
        Hertz semi-axes along the rolling direction and laterally [m].
    c11, c22, c23, c33 : float or array
        Kalker's creep coefficients [-] (from the contact table).
    mu : float or array
        Friction coefficient [-] (Polach: at zero slip velocity).
    V : float or array
        Rolling speed [m/s] (used by Polach's falling friction).
    G : float
        Combined shear modulus [Pa], default :data:`G_STEEL` = 82 GPa.
    **law_options_
        See :func:`law_options`.

    Returns
    -------
    (Fx, Fy, Mz)
        Floats for scalar inputs, arrays (broadcast shape) otherwise.
    """
    opts = law_options(law, **law_options_)
    args = (xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V)
    check_contact_inputs(*args, G=G)
    if all(isinstance(v, Real) for v in args):
        fx, fy, mz = _SCALAR_FUNCS[law](*(float(v) for v in args), float(G), **opts)
        return float(fx), float(fy), float(mz)
    return _VECTOR_FUNCS[law](*args, G=float(G), **opts)


def kalker_deviation(law, xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G=G_STEEL,
                     **law_options_):
    """How far a law is from Kalker's linear theory at one creepage state (scalars).

    Returns ``(dx, dy)`` [-]: ``±(Fx − Fx_K)/|f11 ξx|`` and
    ``±(Fy − Fy_K)/(|f22 ξy| + |f23 φ|)``, signed so that a positive value is a force
    larger than Kalker's in magnitude (the sign of ``F_K``; + where ``F_K = 0``), with
    Kalker's linear forces ``F_K``
    (:func:`kalker_linear`) and f11 = G ab c11, f22 = G ab c22, f23 = G (ab)^1.5 c23: each
    force's error over the sum of the magnitudes of its linear terms (so a cancelling ξy
    and φ do not make a relative error of a small number); 0 where that scale is 0 and
    the force is 0. At small creepage (≈ 1e-3 of saturation) this is the law's deviation
    from the linear model."""
    f = creep_forces(law, xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V, G,
                     **law_options_)
    ref = kalker_linear(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, G=G)
    gab = G * a * b
    scales = (gab * c11 * abs(xi_x), gab * (c22 * abs(xi_y) + sqrt(a * b) * c23 * abs(phi)))
    return tuple((-1.0 if ref[k] < 0 else 1.0) * (f[k] - ref[k]) / scales[k]
                 if scales[k] > 0 else float(f[k]) for k in (0, 1))
