"""The chained from_above branch (validation.stability.runs.from_above_chain): its speed
profile against the integrals it must satisfy, and its points against one run per point
from the start speed on real runs of the exudyn car (``original``, worn wheel).

StepDownProfile: s(t) must be the integral of v(t) and a(t) its derivative (checked by
the trapezoidal rule and central differences on a 1 ms grid, to 1e-6 m and 1e-6 m/s^2),
with the holds where they are declared.

Chain against separate runs: 480 and 360 km/h from 480 km/h (3 s of hunting after the
ramp, 2 m/s^2, settle 1 s, 8 s records; as test_critical_speed_methods.py). The 480 km/h
point is the same simulation up to the end of its hold, so its numbers are the same (to
1e-9: the separate run's record holds one sample more);
the 360 km/h point reaches its speed from the settled hold at 480 km/h instead of
straight from the hunt, and must give the same verdict. ≈ 10 s.
"""

import numpy as np
import pytest

from railval.errors import InputError
from railval.units import KMH
from validation.stability.methods import bifurcation_diagram
from validation.stability.runs import StepDownProfile
from validation.stability.settings import StabilitySettings

SHORT = StabilitySettings(settle_s=1.0, record_s=8.0)


def test_step_down_profile_is_consistent():
    p = StepDownProfile(v0=150.0, rate=-1.0, hold_s=5.0, v_end=100.0,
                        steps=((150.0, 10.0), (130.0, 7.0), (100.0, 3.0)))
    assert p.reach_times() == pytest.approx([5.0, 35.0, 72.0])
    t = np.arange(0.0, 90.0, 1e-3)
    v = np.array([p.v(x) for x in t])
    s = np.array([p.s(x) for x in t])
    a = np.array([p.a(x) for x in t])
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * 1e-3)])
    assert np.max(np.abs(s - integral)) < 1e-6
    dv = (v[2:] - v[:-2]) / 2e-3
    smooth = np.abs(a[2:] - a[:-2]) == 0          # away from the kinks
    assert np.max(np.abs(dv - a[1:-1])[smooth]) < 1e-6
    for t0, t1, vv in ((0, 15, 150.0), (35, 42, 130.0), (72, 90, 100.0)):
        sel = (t >= t0) & (t <= t1)
        assert np.all(v[sel] == vv) and np.all(a[sel][1:-1] == 0.0)
    assert p.a(20.0) == -1.0 and p.duration == pytest.approx(75.0)
    with pytest.raises(InputError, match="steps"):
        StepDownProfile(v0=150.0, rate=-1.0, v_end=100.0, steps=((160.0, 1.0),))


@pytest.mark.slow
def test_chain_gives_the_points_of_separate_runs(design):
    speeds = [480 * KMH, 360 * KMH]
    kw = dict(branches=("from_above",), hunt_s=3.0, approach_rate_m_s2=2.0,
              include_linear=False)
    sep = bifurcation_diagram(design, speeds, SHORT, chain_from_above=False,
                              early_stop=False, **kw)
    chain = bifurcation_diagram(design, speeds, SHORT, **kw)
    by_sep = {r.speed_m_s: r for r in sep.runs}
    by_chain = {r.speed_m_s: r for r in chain.runs}
    top, low = by_chain[480 * KMH], by_chain[360 * KMH]
    assert top.verdict == by_sep[480 * KMH].verdict
    for key in ("amplitude_m", "frequency_hz", "late_to_early_ratio"):
        assert getattr(top, key) == pytest.approx(getattr(by_sep[480 * KMH], key), rel=1e-9)
    assert top.verdict == "limit_cycle" and low.verdict == by_sep[360 * KMH].verdict
    assert low.window_s[1] - low.window_s[0] == pytest.approx(8.0, abs=0.01)
    assert chain.critical_speed_m_s == sep.critical_speed_m_s
    # one run instead of two: its simulated time is the two shares, less than the pair
    assert sum(r.simulated_s for r in chain.runs) < sum(r.simulated_s for r in sep.runs)
    assert [t["verdict"] for t in chain.extra["table"]] == \
        [t["verdict"] for t in sep.extra["table"]]
