"""The bounds the compiled FASTSIM laws put on their forces (the direct algorithm's
Richardson step, :mod:`mbs.creep.fastsim`, and the table's interpolation,
:mod:`mbs.creep.fastsim_table`; importing :mod:`mbs.creep` does not load this module, nor
numba). Polach and SHE cap their spin moment at the same bound in plain Python: their
modules are read, without numba, when the command line lists the laws' options, and the
kernel compiles them.

* :func:`clamp_to_friction`: the tangential force back onto the friction circle
  |F| = μN where an extrapolation (FASTSIM's Richardson step) or an interpolation (the
  tabulated FASTSIM) overshoots it.
* :func:`clamp_spin_moment`: |Mz| ≤ μN sqrt((a² + b²)/5), the bound of
  :func:`mbs.creep.linear.spin_moment_bound` (Cauchy–Schwarz on Hertzian tractions within
  μ times the pressure) for the friction limit ``fmax`` = μN of the law (Polach: its μ at
  the slip velocity).
"""

from __future__ import annotations

from math import sqrt

from numba import njit


@njit(cache=True)
def clamp_spin_moment(mz, fmax, a, b):
    """``mz`` [N·m] limited to ± fmax sqrt((a² + b²)/5) (``fmax`` [N], semi-axes ``a``,
    ``b`` [m])."""
    mmax = fmax * sqrt(0.2 * (a * a + b * b))
    if mz > mmax:
        return mmax
    if mz < -mmax:
        return -mmax
    return mz


@njit(cache=True)
def clamp_to_friction(fx, fy, fmax):
    """``(fx, fy)`` [N] scaled back onto |F| = ``fmax`` [N] where they lie outside it;
    else unchanged."""
    f2 = fx * fx + fy * fy
    if f2 > fmax * fmax:
        r = fmax / sqrt(f2)
        return fx * r, fy * r
    return fx, fy
