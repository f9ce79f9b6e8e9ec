"""The seeded search of the ramp method (validation.stability.methods.search_speed,
seed_from_speeds, en14363_bracket) on synthetic verdicts: a seed changes where the search
starts, never what it accepts.

The reference is the verdict function itself: a run at v is unstable exactly when
v >= v_c. For every v_c (inside the bracket, below it, above it) and every seed (around
v_c, wholly below it, wholly above it, wider than the bracket, empty), the answer must be
what the definition says: a final bracket (a, b] of width <= tol that holds v_c, or
"below"/"above" exactly when v_c lies outside [lo, hi] — the same as the unseeded
bisection's. The runs saved are counted against the unseeded search (the reference
count: 2 + ceil(log2((hi - lo)/tol)) runs).
"""

import math
from dataclasses import dataclass

import pytest

from railval.units import KMH
from validation.stability.methods import (critical_speed_ramp, en14363_bracket,
                                          search_speed, seed_from_speeds)
from validation.stability.runs import StabilityRun
from validation.stability.settings import StabilitySettings

LO, HI, TOL = 300 * KMH, 600 * KMH, 2 * KMH


@dataclass
class Run:
    speed_m_s: float
    unstable: bool
    en14363_exceeded: bool = False


def _search(vc, seed, lo=LO, hi=HI, tol=TOL):
    calls = []

    def run_at(v):
        calls.append(v)
        return Run(v, v >= vc)
    out = search_speed(run_at, lambda r: r.unstable, lo, hi, tol, seed=seed)
    return out, calls


def test_seed_from_speeds_spans_the_linear_speeds_inside_the_bracket():
    assert seed_from_speeds([431.5 * KMH, 375.9 * KMH], LO, HI, TOL) == (375.9 * KMH,
                                                                         431.5 * KMH)
    # one speed, or two close ones: 4 tol wide around them
    a, b = seed_from_speeds([400 * KMH, None], LO, HI, TOL)
    assert (a, b) == pytest.approx((396 * KMH, 404 * KMH))
    # clipped into the bracket, still 4 tol wide
    a, b = seed_from_speeds([650 * KMH, 700 * KMH], LO, HI, TOL)
    assert b == HI and a == pytest.approx(HI - 4 * TOL)
    a, b = seed_from_speeds([100 * KMH], LO, HI, TOL)
    assert a == LO and b == pytest.approx(LO + 4 * TOL)
    assert seed_from_speeds([None, float("nan")], LO, HI, TOL) is None


@pytest.mark.parametrize("vc_kmh", [301.0, 350.0, 410.3, 423.05, 431.5, 470.0, 599.0])
@pytest.mark.parametrize("seed_kmh", [(376.0, 431.5), (420.0, 428.0), (300.0, 320.0),
                                      (560.0, 600.0), (200.0, 700.0), (450.0, 450.0)])
def test_seeded_search_accepts_what_the_definition_says(vc_kmh, seed_kmh):
    vc = vc_kmh * KMH
    seed = tuple(v * KMH for v in seed_kmh)
    (crit, (a, b), made, _), calls = _search(vc, seed)
    assert crit == b and b - a <= TOL + 1e-12
    assert a < vc <= b                       # the definition: (a, b] holds v_c
    assert len(calls) == len(set(calls)) == len(made)      # no speed run twice
    (crit0, (a0, b0), _, _), calls0 = _search(vc, None)
    assert abs(crit - crit0) <= TOL          # the unseeded search, within the tolerance
    assert len(calls0) == 2 + math.ceil(math.log2((HI - LO) / TOL))


@pytest.mark.parametrize("seed_kmh", [(376.0, 431.5), (300.0, 320.0), (560.0, 600.0)])
def test_outside_the_bracket_as_without_a_seed(seed_kmh):
    seed = tuple(v * KMH for v in seed_kmh)
    (crit, bracket, _, note), _ = _search(250 * KMH, seed)
    assert crit is None and bracket == (None, LO) and "below the bracket" in note
    (crit, bracket, _, note), _ = _search(650 * KMH, seed)
    assert crit is None and bracket == (HI, None) and "above the bracket" in note


def test_a_seed_around_the_onset_saves_runs():
    """The three designs' worn-wheel numbers (Hopf, 17-DOF, onset [km/h]): the seed
    [Hopf, 17-DOF] holds the onset, so the search needs its two ends and the halvings of
    a 55-73 km/h bracket instead of a 300 km/h one: 7-8 runs instead of 10."""
    for hopf, lin, vc in ((375.88, 431.50, 423.05), (387.00, 460.52, 407.81),
                          (392.40, 465.52, 418.36)):
        seed = seed_from_speeds([hopf * KMH, lin * KMH], LO, HI, TOL)
        (crit, (a, b), _, _), calls = _search(vc * KMH, seed)
        assert a < vc * KMH <= b
        assert len(calls) == 2 + math.ceil(math.log2((lin - hopf) / 2.0)) <= 8
    # a seed that misses by far costs its widening steps, and still no more than about
    # twice the log of the miss over the seed's width beyond the unseeded count
    (_, _, _, _), calls = _search(590 * KMH, (376 * KMH, 384 * KMH))
    assert len(calls) <= 10 + 2 * math.ceil(math.log2((590 - 384) / 8.0))


def test_known_runs_narrow_a_seeded_search_and_are_not_repeated():
    vc = 423.0 * KMH
    known = [Run(400 * KMH, False), Run(430 * KMH, True), Run(600 * KMH, True)]
    calls = []

    def run_at(v):
        calls.append(v)
        return Run(v, v >= vc)
    crit, (a, b), made, _ = search_speed(run_at, lambda r: r.unstable, LO, HI, TOL,
                                         known=known, seed=(400 * KMH, 430 * KMH))
    assert a < vc <= b and b - a <= TOL
    assert not {400 * KMH, 430 * KMH} & set(calls)
    assert len(calls) == math.ceil(math.log2(30 / 2.0))


def test_en14363_bracket_from_the_runs_made():
    runs = [Run(376 * KMH, False, False), Run(431.5 * KMH, True, False),
            Run(425 * KMH, True, False), Run(600 * KMH, True, True),
            Run(560 * KMH, True, True), Run(650 * KMH, True, False)]
    assert en14363_bracket(runs, LO, HI) == (431.5 * KMH, 560 * KMH)
    # nothing exceeds: from the highest within the limits to the top
    assert en14363_bracket(runs[:3], LO, HI) == (431.5 * KMH, HI)
    # nothing within the limits below the lowest exceeding: from the bottom
    assert en14363_bracket([Run(500 * KMH, True, True)], LO, HI) == (LO, 500 * KMH)


def _fake_runs(vc_lc, vc_en, calls):
    def run_at(_design, v, settings):
        calls.append(v)
        unstable = v >= vc_lc
        r = StabilityRun(speed_m_s=v, status="ok",
                         verdict="limit_cycle" if unstable else "decaying",
                         unstable=unstable)
        ratio = v / vc_en
        r.sum_y = {"ratio": ratio, "exceeded": ratio > 1.0, "limit": 1.0, "max_rms": ratio}
        r.bogie_frame = {"ratio": 0.1, "exceeded": False, "limit": 1.0, "max_rms": 0.1}
        return r
    return run_at


def test_ramp_method_seeded_gives_both_speeds_within_tolerance_in_fewer_runs(design):
    """critical_speed_ramp on synthetic runs (limit cycle from 423 km/h, EN 14363 from
    546 km/h): seeded from [376, 431.5] km/h both answers hold their speed within 2 km/h,
    as from the whole bracket, in fewer runs."""
    st = StabilitySettings()
    out = {}
    for seeded in (False, True):
        calls = []
        res = critical_speed_ramp(design, st, LO, HI, TOL, include_linear=False,
                                  run_at=_fake_runs(423.0 * KMH, 546.0 * KMH, calls),
                                  seed_bracket=seeded,
                                  seed_speeds=[375.88 * KMH, 431.5 * KMH])
        lc, en = res.criteria["limit_cycle"], res.criteria["en14363"]
        assert lc.bracket_m_s[0] < 423.0 * KMH <= lc.speed_m_s <= lc.bracket_m_s[0] + TOL
        assert en.bracket_m_s[0] < 546.0 * KMH <= en.speed_m_s <= en.bracket_m_s[0] + TOL
        assert len(calls) == len(set(calls)) == len(res.runs)
        out[seeded] = len(calls)
        if seeded:
            assert res.settings["seed_bracket_m_s"] == pytest.approx([375.88 * KMH,
                                                                      431.5 * KMH])
            assert "searched from 375.9-431.5 km/h" in res.note
    assert out[True] < out[False]


def test_without_the_en14363_search_only_the_limit_cycle_runs_are_made(design):
    """en14363=False (the declared ``en14363_search`` off): the same limit-cycle answer
    from exactly the limit-cycle search's runs, and an EN 14363 criterion that says it
    was not searched (never a number)."""
    st = StabilitySettings()
    made = {}
    for en in (True, False):
        calls = []
        res = critical_speed_ramp(design, st, LO, HI, TOL, include_linear=False,
                                  run_at=_fake_runs(423.0 * KMH, 546.0 * KMH, calls),
                                  seed_speeds=[375.88 * KMH, 431.5 * KMH], en14363=en)
        made[en] = (res.critical_speed_m_s, len(calls), res.criteria["en14363"])
    assert made[False][0] == made[True][0]
    assert made[False][1] < made[True][1]
    off = made[False][2]
    assert off.speed_m_s is None and "not searched" in off.note
    assert made[True][2].speed_m_s == pytest.approx(546.0 * KMH, abs=TOL)


def test_the_en14363_search_switch_is_a_declared_option():
    from validation.stability.settings import CriticalSpeedOptions
    assert CriticalSpeedOptions().en14363_search is True
    assert CriticalSpeedOptions(en14363_search=False).checked().en14363_search is False
