"""The tabulated FASTSIM (mbs.creep.fastsim_table) against the direct FASTSIM it tabulates.

References: the direct FASTSIM of the same options (:func:`mbs.creep.fastsim.fastsim_core`
through the kernel's dispatch) — the table's nodes are that law, so at the nodes the two
agree to rounding, between them within the stated tolerance: **1 % of μN on the force
(Fx, Fy) over the whole creepage range** (every creepage and the spin from zero to 300
times saturation, a/b 0.1–25), 1.5 % of μN sqrt(ab) on the spin moment (measured: 0.55 %
and 0.72 % at most over 10⁶ states, benchmarks/creep_table_accuracy.py), and at small
creepage the law's own linear limit (0.1 % of the linear terms). The symmetries the table
folds the states by are checked on the direct law itself.
"""

import math

import numpy as np
import pytest

import mbs.contact_kernel as ck
from mbs.creep import G_STEEL, kernel_law
from mbs.creep import fastsim_table as ft
from mbs.creep.fastsim import fastsim_flexibilities
from railval.errors import InputError


def random_states(n, seed):
    """(n, 12) states (ξx, ξy, φ, N, a, b, c11, c22, c23, c33, μ, V) over the whole
    creepage range (as benchmarks/creep_table_accuracy.py)."""
    rng = np.random.default_rng(seed)
    a = 10 ** rng.uniform(-3.0, -1.7, n)
    b = a / 10 ** rng.uniform(-1.0, math.log10(25.0), n)
    N = rng.uniform(1e3, 1.5e5, n)
    mu = rng.uniform(0.1, 0.6, n)
    c11, c22 = rng.uniform(3.0, 12.0, n), rng.uniform(2.5, 12.0, n)
    c23, c33 = rng.uniform(0.3, 15.0, n), rng.uniform(0.5, 10.0, n)
    sat = mu * N / G_STEEL
    scale = (sat / (a * b * c11), sat / (a * b * c22), sat / ((a * b) ** 1.5 * c23))

    def mag():
        return (rng.choice([-1.0, 1.0], n) * 10 ** rng.uniform(-4.0, 2.5, n)
                * rng.choice([0.0, 1.0, 1.0, 1.0], n))
    return np.stack([mag() * scale[0], mag() * scale[1], mag() * scale[2], N, a, b, c11,
                     c22, c23, c33, mu, np.full(n, 80.0)], axis=1)


def forces(x, **options):
    """The law of ``options`` through the kernel's dispatch at every state of ``x``."""
    k = kernel_law("fastsim", **options)
    prm = np.array(k.params)
    return np.array([ck.law_forces(k.law_id, *row, G_STEEL, prm, k.data) for row in x])


@pytest.fixture(scope="module")
def states():
    return random_states(20000, seed=11)


@pytest.fixture(scope="module")
def both(states):
    return forces(states, tabulated=False), forces(states, tabulated=True)


def test_within_one_percent_of_mu_n_over_the_whole_creepage_range(states, both):
    direct, table = both
    fmax = states[:, 10] * states[:, 3]
    ef = np.hypot(table[:, 0] - direct[:, 0], table[:, 1] - direct[:, 1]) / fmax
    em = np.abs(table[:, 2] - direct[:, 2]) / (fmax * np.sqrt(states[:, 4] * states[:, 5]))
    assert ef.max() <= 0.01
    assert em.max() <= 0.015


def test_small_creepage_is_the_laws_linear_limit(states):
    """ξx, ξy, φ each at 1e-3 of saturation: |ΔF| ≤ 0.1 % of the sum of the magnitudes
    of the three linear terms (the ξy and φ terms of Fy cancel by construction here)."""
    x = states[:3000].copy()
    sat = x[:, 10] * x[:, 3] / G_STEEL
    ab = x[:, 4] * x[:, 5]
    x[:, 0] = 1e-3 * sat / (ab * x[:, 6])
    x[:, 1] = -1e-3 * sat / (ab * x[:, 7])
    x[:, 2] = 1e-3 * sat / (ab ** 1.5 * x[:, 8])
    d, t = forces(x, tabulated=False), forces(x, tabulated=True)
    err = np.hypot(t[:, 0] - d[:, 0], t[:, 1] - d[:, 1]) / (3e-3 * x[:, 10] * x[:, 3])
    assert err.max() <= 1e-3


def test_table_nodes_are_the_direct_law():
    """At the nodes the stored values give back the direct FASTSIM (relative 1e-9)."""
    t = ft.fastsim_table(20, 16, False, True)
    rng = np.random.default_rng(3)
    for _ in range(200):
        g = [int(rng.integers(0, int(t[h]))) for h in (ft._H_NR, ft._H_NM, ft._H_NTH,
                                                        ft._H_NE)]
        ux, uy, k, r, s, m = ft._state(t, *g)
        ref = np.array(ft._direct(ux, uy, k, r, 20, 16, False, True))
        cell = []
        for gi, h in zip(g, (ft._H_NR, ft._H_NM, ft._H_NTH, ft._H_NE)):
            n = int(t[h])
            cell += [n - 2, 1.0] if gi == n - 1 else [gi, 0.0]
        gx, gy, gm = ft._interp(t, *cell)
        lx, ly, lm = ft._linear(t, ux, uy, k, r)
        wl = t[ft._H_CM] / (m + t[ft._H_CM])
        got = np.array([s * gx + wl * lx, s * gy + wl * ly, s * gm + wl * lm])
        assert got == pytest.approx(ref, rel=1e-9, abs=1e-12)


def test_direct_law_has_the_symmetries_the_table_folds_by(states):
    """FASTSIM is odd in the creepages, and the mirror y -> -y takes (ξy, φ) to (−ξy, −φ)
    and (Fy, Mz) to (−Fy, −Mz) (exact: the strips are symmetric in y)."""
    x = states[:500]
    f = forces(x, tabulated=False)
    neg = x.copy()
    neg[:, :3] *= -1.0
    assert forces(neg, tabulated=False) == pytest.approx(-f, rel=1e-12, abs=1e-9)
    mir = x.copy()
    mir[:, 1:3] *= -1.0
    g = forces(mir, tabulated=False)
    assert g[:, 0] == pytest.approx(f[:, 0], rel=1e-12, abs=1e-9)
    assert g[:, 1:] == pytest.approx(-f[:, 1:], rel=1e-12, abs=1e-9)


def test_bounds_hold_and_nan_propagates(states, both):
    _, table = both
    fmax = states[:, 10] * states[:, 3]
    a, b = states[:, 4], states[:, 5]
    assert np.all(np.hypot(table[:, 0], table[:, 1]) <= fmax * (1 + 1e-12))
    assert np.all(np.abs(table[:, 2]) <= fmax * np.sqrt(0.2 * (a * a + b * b)) * (1 + 1e-12))
    bad = states[:3].copy()
    bad[0, 0], bad[1, 2], bad[2, 4] = math.nan, math.nan, math.nan
    assert np.all(np.isnan(forces(bad, tabulated=True)).any(axis=1))


def test_outside_the_table_and_in_uncertified_cells_the_direct_law_runs(states):
    t = ft.fastsim_table(20, 16, False, True)
    x = states[:2000]
    wheres = []
    for row in x:
        L = fastsim_flexibilities(row[0], row[1], row[2], row[3], row[4], row[5], row[6],
                                  row[7], row[8], row[10], G_STEEL, False)
        wheres.append(ft._locate(t, *row[:6], *L, row[10])[0])
    wheres = np.array(wheres)
    direct = x[wheres == 1]
    assert len(direct) > 10
    assert np.array_equal(forces(direct, tabulated=True), forces(direct, tabulated=False))
    flat = states[:5].copy()
    flat[:, 5] = flat[:, 4] / 40.0                       # a/b = 40, beyond R_MAX
    assert np.array_equal(forces(flat, tabulated=True), forces(flat, tabulated=False))


def test_tabulated_needs_kalkers_flexibilities():
    """The blended flexibilities depend on the creepage itself (no normalised table):
    asked for explicitly with them, the table is an error; by default they run direct."""
    with pytest.raises(InputError) as e:
        kernel_law("fastsim", tabulated=True, flexibility="blended")
    assert e.value.field == "fastsim.tabulated"
    assert kernel_law("fastsim", flexibility="blended").options["tabulated"] is False
    assert kernel_law("fastsim").options["tabulated"] is True


def test_zero_components_stay_exactly_zero():
    """Pure lateral creepage gives no Fx, pure longitudinal creepage no Fy: exact zeros,
    as the direct law gives them (no interpolation residue); and no Mz beyond the direct
    law's rounding (1e-12 μN sqrt(ab))."""
    x = random_states(200, seed=5)
    x[:100, 0] = 0.0
    x[:100, 2] = 0.0
    x[100:, 1:3] = 0.0
    t = forces(x, tabulated=True)
    assert np.all(t[:100, 0] == 0.0) and np.all(t[100:, 1] == 0.0)
    scale = x[100:, 10] * x[100:, 3] * np.sqrt(x[100:, 4] * x[100:, 5])
    assert np.all(np.abs(t[100:, 2]) <= 1e-12 * scale)


def test_disk_cache_round_trip_and_a_damaged_file(tmp_path, monkeypatch):
    """A small grid (built in well under a second) through the disk cache: saved, loaded
    identical, keyed by the grid; a damaged file is rebuilt."""
    monkeypatch.setenv("RAILVAL_CACHE_DIR", str(tmp_path))
    for name, value in (("N_R", 3), ("N_M", 5), ("N_THETA", 3), ("N_E", 5)):
        monkeypatch.setattr(ft, name, value)
    monkeypatch.setattr(ft, "_MEMORY", {})
    key = ft.table_key(8, 6, False, False)
    path = ft.cache_path(key)
    assert not path.exists()
    t1 = ft.fastsim_table(8, 6, False, False)
    assert path.is_file()
    monkeypatch.setattr(ft, "_MEMORY", {})
    t2 = ft.fastsim_table(8, 6, False, False)
    assert np.array_equal(t1, t2) and not t2.flags.writeable
    path.write_bytes(b"not a table")
    monkeypatch.setattr(ft, "_MEMORY", {})
    assert np.array_equal(ft.fastsim_table(8, 6, False, False), t1)
    assert ft.table_key(8, 6, False, True) != key
    monkeypatch.setattr(ft, "N_M", 7)
    assert ft.table_key(8, 6, False, False) != key
