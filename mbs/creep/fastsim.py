"""FASTSIM: Kalker's simplified theory of rolling contact, strip-marching over the ellipse.

References
----------
* J.J. Kalker (1982), *A fast algorithm for the simplified theory of rolling contact*,
  Vehicle System Dynamics 11, 1–13.
* J.J. Kalker (1990), *Three-dimensional elastic bodies in rolling contact*, Kluwer, ch. 3
  (flexibilities L1, L2, L3 from the linear-theory coefficients).
* E.A.H. Vollebregt, P. Voltr (2023), *Improved accuracy for FASTSIM using one or three
  flexibility values*, Vehicle System Dynamics 61(1), 309–317 — the optional ``"blended"``
  flexibilities (as used by CONTACT's M=3 option, subroutine ``simpflex``).
* CONTACT user guide (Vollebregt, eve70a/CONTACT) §"Flexibilities of the simplified theory":
  the elliptical traction bound is advised (the parabolical one permits 33 % higher
  tractions at the centre).

Model (conventions of :mod:`mbs.creep.linear`)
----------------------------------------------
Surface displacement ``u = L p`` (Winkler springs). In steady rolling the material enters
the patch at the leading edge ``x = +a(y)``, ``a(y) = a sqrt(1 − y²/b²)``, with zero
traction, and in adhesion the traction on the wheel grows as

    dp_x/dx = (ξx − φ y)/L_x ,   dp_y/dx = ξy/L2 + φ x/L3

(``L_x = L1`` for the ξx term and ``L3`` for the spin term), integrated from the leading
edge towards the trailing edge ``x = −a(y)``. Where ``|p| > g`` the traction is put on the
bound in its own direction, ``p ← g p/|p|`` (sliding), and marching continues from there.
Bound: elliptical ``g = μ (3N/(2πab)) sqrt(1 − x²/a² − y²/b²)`` (Hertz, default) or
parabolical ``g = μ (2N/(πab)) (1 − x²/a² − y²/b²)``; both integrate to μN.

Flexibilities (``flexibility="kalker"``, default): ``L1 = 8a/(3 G c11)``,
``L2 = 8a/(3 G c22)``, ``L3 = π a sqrt(a/b)/(4 G c23)`` — these make FASTSIM reproduce
Kalker's linear Fx and Fy (the ξy and φ terms) exactly at small creepage; its Mz is the
simplified theory's, not Kalker's c33. ``flexibility="blended"``: Vollebregt & Voltr's
blend of the three values towards the single combined flexibility
``L = (ξ² + η² + (φ f)²)/(ξ²/L1 + η²/L2 + (φ f)²/L3)``, ``f = 3πa/32``, with weight
``min(1, sqrt((ξ² + η²)/(ξc² + ηc²))/3)``, ``ξc = μN/(G ab c11)``, ``ηc = μN/(G ab c22)``.

Discretisation (documented grid; default ``nx = 20``, ``ny = 16``, Richardson on):
``ny`` strips of equal width ``2b/ny`` across the patch, each strip cut into ``nx`` equal
elements along x (Kalker 1982). Tractions are evaluated at the element centres; the
increment between two centres is the exact integral of the (linear) rigid slip between
them, and each strip is weighted with the exact integral of ``1 − y²/b²`` over its width,
so the linear limit of Fx and of the ξy part of Fy is exact (to rounding) on any grid
(the spin and moment terms converge as 1/ny²: ≤ 0.7 % on the default grid). The bound is
scaled so that its discrete integral is exactly μN: at full sliding |F| = μN on any grid,
and |F| ≤ μN always. FASTSIM's error along the strip is first order in 1/nx where the
slip direction turns (spin), so by default (``richardson=True``) every strip is marched
with ``nx`` and ``2 nx`` elements and combined as ``2 S(2nx) − S(nx)``; the result is
capped at μN (and |Mz| at :func:`mbs.creep.linear.spin_moment_bound`) against the
extrapolation's overshoot near saturation. Default-grid error ≤ 0.5 % of μN against a
2000 × 400 solution over the tested creepage states (plain 40 × 40 marching: up to 1.5 %).

Speed: the kernel is compiled with numba (``njit(cache=True)``, a pinned dependency).
Options and their defaults: the law's record, :data:`mbs.creep.laws.FASTSIM`.
"""

from __future__ import annotations

from math import pi, sqrt

import numpy as np
from numba import njit

from mbs.creep.laws import FASTSIM_BOUNDS as BOUNDS
from mbs.creep.laws import FASTSIM_FLEXIBILITIES as FLEXIBILITIES
from mbs.creep.laws import FASTSIM_NX as NX_DEFAULT
from mbs.creep.laws import FASTSIM_NY as NY_DEFAULT
from mbs.creep.bounds import clamp_spin_moment, clamp_to_friction
from mbs.creep.linear import G_STEEL


@njit(cache=True)
def fastsim_flexibilities(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, blended):
    """Flexibilities (L1, L2, L3) [m/Pa] of the simplified theory.

    ``blended=False``: Kalker's values; ``True``: Vollebregt & Voltr's blend (see the
    module docstring). Inputs as for :func:`fastsim`.
    """
    L1 = 8.0 * a / (3.0 * G * c11)
    L2 = 8.0 * a / (3.0 * G * c22)
    L3 = pi * a * sqrt(a / b) / (4.0 * G * c23)
    if blended:
        fphi = phi * (3.0 * pi * a / 32.0)          # φ·(πa²/4)/(8a/3)
        num = xi_x * xi_x + xi_y * xi_y + fphi * fphi
        den = xi_x * xi_x / L1 + xi_y * xi_y / L2 + fphi * fphi / L3
        if den > 0.0:
            lc = num / den
            gab = G * a * b
            xc = mu * N / (gab * c11)
            yc = mu * N / (gab * c22)
            w = sqrt((xi_x * xi_x + xi_y * xi_y) / (xc * xc + yc * yc)) / 3.0
            if w > 1.0:
                w = 1.0
            L1 = (1.0 - w) * L1 + w * lc
            L2 = (1.0 - w) * L2 + w * lc
            L3 = (1.0 - w) * L3 + w * lc
    return L1, L2, L3


@njit(cache=True)
def _bound_profile(n, parabolic):
    """Bound factor along a strip at the n element centres, t = x/a(y) = 1 − (2i+1)/n:
    returns (q, scale) with q_i = 1 − t_i² (the bound is ∝ sqrt(q) elliptic, ∝ q
    parabolic) and the factor that makes the midpoint sum of the bound profile equal its
    exact integral (π/2 elliptic, 4/3 parabolic)."""
    q = np.empty(n)
    s = 0.0
    for i in range(n):
        t = 1.0 - (2.0 * i + 1.0) / n
        q[i] = 1.0 - t * t
        s += q[i] if parabolic else sqrt(q[i])
    s *= 2.0 / n
    return q, ((4.0 / 3.0) if parabolic else (0.5 * pi)) / s


@njit(cache=True)
def _strip(aj, y, grad_x, ay, sx, gy, q, parabolic):
    """March one strip from its leading edge; returns ∫px dx, ∫py dx, ∫x·py dx."""
    n = q.size
    dx = 2.0 * aj / n
    px = 0.0
    py = 0.0
    sfx = 0.0
    sfy = 0.0
    smz = 0.0
    xprev = aj
    for i in range(n):
        xc = aj - (i + 0.5) * dx
        h = xprev - xc
        px -= h * grad_x
        py -= h * (ay + sx * 0.5 * (xprev + xc))
        xprev = xc
        if parabolic:
            g = gy * q[i]
            g2 = g * g
        else:
            g2 = gy * q[i]
        p2 = px * px + py * py
        if p2 > g2:
            r = sqrt(g2 / p2)
            px *= r
            py *= r
        sfx += px
        sfy += py
        smz += xc * py
    return sfx * dx, sfy * dx, smz * dx


@njit(cache=True)
def fastsim_core(xi_x, xi_y, phi, N, a, b, L1, L2, L3, mu, nx, ny, parabolic, richardson):
    """FASTSIM strip-marching with given flexibilities; returns (Fx, Fy, Mz) on the wheel.

    ``N``, ``a``, ``b``, ``mu`` must be positive (checked by the callers). With
    ``richardson`` each strip is marched with ``nx`` and ``2 nx`` elements and combined
    as ``2 S(2nx) − S(nx)`` (the along-strip error of FASTSIM is first order).
    """
    if parabolic:
        p0 = 2.0 * N / (pi * a * b)
    else:
        p0 = 1.5 * N / (pi * a * b)
    deta = 2.0 / ny
    dy = b * deta
    q1, s1 = _bound_profile(nx, parabolic)
    if richardson:
        q2, s2 = _bound_profile(2 * nx, parabolic)
    else:
        q2, s2 = q1, s1
    if parabolic:
        # the strip weights below are exact for ∫(1 − η²)dη; the parabolic bound's strip
        # capacity goes as (1 − η²)^1.5: normalise its discrete total to the exact 3π/8
        sy = 0.0
        for j in range(ny):
            e1 = -1.0 + j * deta
            e2 = e1 + deta
            eta = e1 + 0.5 * deta
            ey = 1.0 - eta * eta
            sy += sqrt(ey) * (deta - (e2 * e2 * e2 - e1 * e1 * e1) / 3.0)
        s1 *= (3.0 * pi / 8.0) / sy
        s2 *= (3.0 * pi / 8.0) / sy
    g1 = mu * p0 * s1
    g2 = mu * p0 * s2
    ax = xi_x / L1          # traction gradients [Pa/m] per unit rolling distance
    ay = xi_y / L2
    sx = phi / L3
    fx = 0.0
    fy = 0.0
    mz = 0.0
    for j in range(ny):
        e1 = -1.0 + j * deta
        e2 = e1 + deta
        eta = e1 + 0.5 * deta
        y = b * eta
        ey = 1.0 - eta * eta
        aj = a * sqrt(ey)
        grad_x = ax - sx * y
        if parabolic:
            sfx, sfy, smz = _strip(aj, y, grad_x, ay, sx, g1 * ey, q1, True)
        else:
            sfx, sfy, smz = _strip(aj, y, grad_x, ay, sx, g1 * g1 * ey, q1, False)
        if richardson:
            if parabolic:
                tfx, tfy, tmz = _strip(aj, y, grad_x, ay, sx, g2 * ey, q2, True)
            else:
                tfx, tfy, tmz = _strip(aj, y, grad_x, ay, sx, g2 * g2 * ey, q2, False)
            sfx = 2.0 * tfx - sfx
            sfy = 2.0 * tfy - sfy
            smz = 2.0 * tmz - smz
        # strip weight: exact ∫(1 − η²)dη over the strip instead of the midpoint value,
        # so that the linear limit of Fx and of the ξy part of Fy is exact on any grid
        w = dy * (deta - (e2 * e2 * e2 - e1 * e1 * e1) / 3.0) / (ey * deta)
        fx += sfx * w
        fy += sfy * w
        mz += (smz - y * sfx) * w
    if richardson:
        # the extrapolation may overshoot the friction limit by a hair near saturation
        fmax = mu * N
        fx, fy = clamp_to_friction(fx, fy, fmax)
        mz = clamp_spin_moment(mz, fmax, a, b)
    return fx, fy, mz


@njit(cache=True)
def fastsim_fast(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, nx, ny, parabolic,
                 blended, richardson):
    """Compiled scalar entry point (positional, no keyword handling): the fastest call.

    Same inputs as :func:`fastsim` except that ``c33`` and ``V`` are absent and the
    options are ``nx``, ``ny`` (int), ``parabolic``, ``blended``, ``richardson`` (bool).
    """
    if N <= 0.0 or a <= 0.0 or b <= 0.0 or mu <= 0.0:
        return 0.0, 0.0, 0.0
    L1, L2, L3 = fastsim_flexibilities(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G,
                                       blended)
    return fastsim_core(xi_x, xi_y, phi, N, a, b, L1, L2, L3, mu, nx, ny, parabolic,
                        richardson)


def fastsim(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V=0.0, G=G_STEEL,
            nx=NX_DEFAULT, ny=NY_DEFAULT, bound="elliptic", flexibility="kalker",
            richardson=True):
    """Creep forces on the wheel by FASTSIM (Kalker's simplified theory), the direct
    algorithm (the law :data:`mbs.creep.laws.FASTSIM` interpolates in a table of it by
    default: :func:`mbs.creep.fastsim_table.fastsim_law`).

    Parameters
    ----------
    xi_x, xi_y : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    N : float
        Normal force [N]; ``N <= 0`` gives zero forces.
    a, b : float
        Hertz semi-axes, rolling direction and lateral [m].
    c11, c22, c23 : float
        Kalker's coefficients [-] (give the flexibilities).
    c33 : float
        Unused (FASTSIM computes its own spin moment); same signature as the other laws.
    mu : float
        Coefficient of friction [-] (constant).
    V : float
        Unused.
    G : float
        Combined shear modulus [Pa].
    nx, ny : int
        Elements per strip and number of strips (default 20 × 16).
    bound : {"elliptic", "parabolic"}
        Traction bound (default elliptic, as advised by the CONTACT user guide).
    flexibility : {"kalker", "blended"}
        Kalker's three flexibilities (default) or Vollebregt & Voltr's blend.
    richardson : bool
        Richardson extrapolation along the strips (default).

    Returns
    -------
    (Fx, Fy, Mz) : tuple of float
        [N], [N], [N·m], on the wheel, contact frame.
    """
    return fastsim_fast(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, int(nx), int(ny),
                        BOUNDS[bound] == 1, FLEXIBILITIES[flexibility] == 1,
                        bool(richardson))


@njit(cache=True)
def _fastsim_loop(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu, G, nx, ny, parabolic,
                  blended, richardson, fx, fy, mz):
    for k in range(xi_x.size):
        fx[k], fy[k], mz[k] = fastsim_fast(xi_x[k], xi_y[k], phi[k], N[k], a[k], b[k],
                                           c11[k], c22[k], c23[k], mu[k], G, nx, ny,
                                           parabolic, blended, richardson)


def fastsim_vec(xi_x, xi_y, phi, N, a, b, c11, c22, c23, c33, mu, V=0.0, G=G_STEEL,
                nx=NX_DEFAULT, ny=NY_DEFAULT, bound="elliptic", flexibility="kalker",
                richardson=True):
    """:func:`fastsim` over arrays (numpy broadcasting; one compiled loop)."""
    flat, shape, out = broadcast_flat(xi_x, xi_y, phi, N, a, b, c11, c22, c23, mu)
    _fastsim_loop(*flat, float(G), int(nx), int(ny), BOUNDS[bound] == 1,
                  FLEXIBILITIES[flexibility] == 1, bool(richardson), *out)
    return tuple(v.reshape(shape) for v in out)


def broadcast_flat(*arrays):
    """``(flat, shape, out)``: the arrays broadcast together, each flattened to a
    contiguous float64 vector, their common shape, and three empty output vectors of that
    size (the compiled loops' calling convention)."""
    arrs = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in arrays))
    flat = [np.ascontiguousarray(v).ravel() for v in arrs]
    return flat, arrs[0].shape, tuple(np.empty(flat[0].size) for _ in range(3))
