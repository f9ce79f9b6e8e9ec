"""The tabulated FASTSIM on the contact states of a flange-dominated run, and the scaling
that makes μ a weak perturbation of an unsaturated ride.

References: the direct FASTSIM of the same options (through the kernel's dispatch, as
the runs call it) and the normalisation of Kalker's simplified theory with his three
flexibilities (the table's own basis, mbs/creep/fastsim_table.py): u = aξ/(L g0),
L ∝ 1/G, g0 ∝ μ, F = μN f(u, r) — so scaling μ and G together by 1 + ε scales the forces
by 1 + ε exactly, and μ ∂F/∂μ = F − G ∂F/∂G.

The states are those that ``benchmarks/creep_table_states.py`` recorded in the comfort
run of the original car on S1002 / 60E1 1:20 (``--wheel-condition new-s1002``), ERRI low
× 0.25, 200 km/h (docs/theory/creep.md, "The tabulated FASTSIM on a flange-dominated
run"): the tread contact (a/b 1.7–2.8, |ξx| ≤ 1.4e-3, |ξy| ≤ 5.1e-4, |φ| ≤ 0.041 1/m,
N 33–81 kN, Kalker's c11, c22, c23 of the table there) and the second contact on the
flange root (γ ≈ 0.1 rad: a/b 0.86–0.92, ξx −1.8…−2.4e-3 from the rolling-radius
difference of the two points, |ξy| ≤ 5e-4, 0.2 ≤ |φ| ≤ 0.9 1/m, N 40 N–49 kN), which
slides (|F| ≈ 0.96 μN). Measured on those boxes (1500 states each, the seeds below):
tread max |ΔF| 0.13 % of μN (99 %: 0.10 %), |ΔMz| 0.14 % of μN sqrt(ab), mean error along
F −0.004 %; flange root max 0.27 % of μN (0.29 % over 20 000 states), 99 % 0.24 %, |ΔMz|
0.28 %, mean along F +0.075 % (the direct law's own discretisation wiggle near full
sliding, which the table smooths). The flange-root bound of 0.35 % fails on the table
certified at five check points per cell (max 0.57 % here, 0.64 % over 20 000 states: one
certified cell of the spin-dominated band, spin elevation e ≈ 1.23 rad at φ ≈ 0.8–0.9
1/m, erred inside between its check points) and holds with the 19 of
:data:`mbs.creep.fastsim_table.CHECK_POINTS`. In the run itself the largest error on a
visited state was 0.25 % of μN.
"""

import math

import numpy as np
import pytest

import mbs.contact_kernel as ck
from mbs.creep import G_STEEL, kernel_law


def forces(x, G=G_STEEL, **options):
    """FASTSIM with ``options`` through the kernel's dispatch at every state of ``x``."""
    k = kernel_law("fastsim", **options)
    prm = np.array(k.params)
    return np.array([ck.law_forces(k.law_id, *row, G, prm, k.data) for row in x])


def run_states(kind, n, seed):
    """(n, 12) states (ξx, ξy, φ, N, a, b, c11, c22, c23, c33, μ, V) in the box of the
    S1002 run's ``kind`` slot ("tread" or "flange"; module docstring)."""
    rng = np.random.default_rng(seed)

    def sign():
        return rng.choice([-1.0, 1.0], n)
    if kind == "flange":
        N = 10 ** rng.uniform(math.log10(40.0), math.log10(4.9e4), n)
        a = 4.9e-3 * (N / 4.15e4) ** (1 / 3)
        b = a / rng.uniform(0.86, 0.92, n)
        xi_x = -rng.uniform(1.8e-3, 2.4e-3, n)
        xi_y = sign() * 10 ** rng.uniform(-6.5, math.log10(5e-4), n)
        phi = sign() * rng.uniform(0.2, 0.9, n)
        c = (4.13, 3.58, 1.39, 1.26)
    else:
        N = rng.uniform(3.3e4, 8.1e4, n)
        a = 7.5e-3 * (N / 7.6e4) ** (1 / 3)
        b = a / rng.uniform(1.7, 2.8, n)
        xi_x = sign() * 10 ** rng.uniform(-6.0, math.log10(1.4e-3), n)
        xi_y = sign() * 10 ** rng.uniform(-6.0, math.log10(5.1e-4), n)
        phi = sign() * 10 ** rng.uniform(-4.0, math.log10(0.041), n)
        c = (5.65, 5.54, 3.26, 0.73)
    one = np.ones(n)
    return np.stack([xi_x, xi_y, phi, N, a, b, c[0] * one, c[1] * one, c[2] * one,
                     c[3] * one, 0.4 * one, 55.6 * one], axis=1)


def errors(x, direct, table):
    """|ΔF|/(μN), |ΔMz|/(μN sqrt(ab)) and the error along the direct force /(μN)."""
    fmax = x[:, 10] * x[:, 3]
    dx, dy = table[:, 0] - direct[:, 0], table[:, 1] - direct[:, 1]
    fd = np.hypot(direct[:, 0], direct[:, 1])
    along = (dx * direct[:, 0] + dy * direct[:, 1]) / (fd * fmax)
    return (np.hypot(dx, dy) / fmax,
            np.abs(table[:, 2] - direct[:, 2]) / (fmax * np.sqrt(x[:, 4] * x[:, 5])), along)


@pytest.mark.parametrize("kind, f_max, f_p99, mz_max, along_max",
                         [("tread", 2e-3, 1.5e-3, 2e-3, 2e-4),
                          ("flange", 3.5e-3, 3e-3, 4e-3, 1.5e-3)])
def test_table_on_the_s1002_runs_states(kind, f_max, f_p99, mz_max, along_max):
    """Tread: |ΔF| ≤ 0.2 % of μN (99 %: 0.15 %), |ΔMz| ≤ 0.2 % of μN sqrt(ab), mean error
    along F within ±0.02 %; flange root (sliding): 0.35 % (99 %: 0.3 %, the cell
    tolerance), 0.4 %, ±0.15 % (measured: module docstring)."""
    x = run_states(kind, 1500, seed=7)
    direct, table = forces(x, tabulated=False), forces(x, tabulated=True)
    ef, em, along = errors(x, direct, table)
    assert ef.max() <= f_max
    assert np.quantile(ef, 0.99) <= f_p99
    assert em.max() <= mz_max
    assert abs(along.mean()) <= along_max
    if kind == "flange":              # the states are the sliding ones of the run
        fd = np.hypot(direct[:, 0], direct[:, 1]) / (x[:, 10] * x[:, 3])
        assert fd.mean() > 0.9


def test_mu_and_g_scaled_together_scale_the_forces():
    """F(μ(1 + ε), G(1 + ε)) = (1 + ε) F(μ, G) for the direct and the tabulated law
    (relative 1e-12 of μN): the normalised creepages do not change."""
    eps = 1e-4
    for kind in ("tread", "flange"):
        x = run_states(kind, 300, seed=3)
        xs = x.copy()
        xs[:, 10] *= 1 + eps
        fmax = x[:, 10] * x[:, 3]
        for tab in (False, True):
            f = forces(x, tabulated=tab)
            g = forces(xs, G=G_STEEL * (1 + eps), tabulated=tab)
            assert np.abs(g - (1 + eps) * f).max(axis=1).max() <= 1e-12 * fmax.max()


def test_mu_barely_moves_an_unsaturated_contact():
    """μ ∂F/∂μ = F − G ∂F/∂G: on the run's tread states (|F| ≈ 0.1 μN) a relative change
    of μ moves the forces by less than 15 % of what the same change of G does (measured
    8.3 %); on the sliding flange-root states by more than twice as much (measured
    3.9) — a ±0.01 % change of μ tests the sensitivity of a ride whose treads run below
    saturation hardly at all; a change of G does."""
    eps = 1e-4
    for kind, test in (("tread", lambda q: q < 0.15), ("flange", lambda q: q > 2.0)):
        x = run_states(kind, 1000, seed=5)
        f = forces(x, tabulated=False)
        xm = x.copy()
        xm[:, 10] *= 1 + eps
        dm = forces(xm, tabulated=False) - f
        dg = forces(x, G=G_STEEL * (1 + eps), tabulated=False) - f
        q = np.hypot(dm[:, 0], dm[:, 1]).sum() / np.hypot(dg[:, 0], dg[:, 1]).sum()
        assert test(q), (kind, q)
        # the identity itself, to the second order in ε (measured 3e-6 of μN: kinks)
        assert np.abs(dm + dg - eps * f).max() <= 1e-5 * (x[:, 10] * x[:, 3]).max()
