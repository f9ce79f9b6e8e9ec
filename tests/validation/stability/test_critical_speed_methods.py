"""Bifurcation diagram and speed ramp-down on short real runs of the exudyn car
(``original``, worn wheel): the plumbing, not converged numbers.

Bifurcation: 360 and 480 km/h on both branches, settle 1 s, 8 s records; from_above
starts at 480 km/h (3 s after the ramp) and decelerates at 2 m/s². Ramp-down: 500 → 350
km/h at 1 m/s² after 3 s at 500 km/h (a fast ramp, so the vanishing speed lags; the
first release's 400 km/h end was moved to 350, because under the default creep law,
FASTSIM, and on the original as recalibrated the envelope vanishes near 400 km/h).
360 km/h decays on both branches and 480 km/h holds a limit cycle; ≈ 15–20 s in total.
"""

import json

import pytest

from railval.errors import InputError
from railval.units import KMH
from validation.stability.methods import bifurcation_diagram, critical_speed_rampdown
from validation.stability.settings import StabilitySettings

SHORT = StabilitySettings(settle_s=1.0, record_s=8.0)


@pytest.mark.slow
def test_bifurcation_both_branches(design):
    res = bifurcation_diagram(design, [480 * KMH, 360 * KMH], SHORT, hunt_s=3.0,
                              approach_rate_m_s2=2.0, include_linear=False)
    assert [(r.branch, round(r.speed_m_s / KMH)) for r in res.runs] == [
        ("from_below", 360), ("from_below", 480), ("from_above", 360), ("from_above", 480)]
    ok = [r for r in res.runs if r.status == "ok"]
    table = res.extra["table"]
    assert len(table) == len(ok) >= 2
    by = {(r["branch"], round(r["speed_m_s"] / KMH)): r for r in table}
    for branch in ("from_below", "from_above"):
        assert by[(branch, 360)]["verdict"] == "decaying"
        assert by[(branch, 360)]["limit_cycle_amplitude_m"] == 0.0
    # the table (bifurcation_table) and the per-run verdicts (evaluate_run) agree, and a
    # limit cycle's amplitude is reported, a decaying run's is 0 (the centred solution)
    for r in ok:
        row = by[(r.branch, round(r.speed_m_s / KMH))]
        assert row["verdict"] == r.verdict
        assert row["limit_cycle_amplitude_m"] == (r.amplitude_m if r.unstable else 0.0)
    unstable = [r.speed_m_s for r in res.runs if r.unstable]
    assert res.critical_speed_m_s == (min(unstable) if unstable else None)
    js = res.to_json()
    json.dumps(js, allow_nan=False)
    assert {"branch", "speed_kmh", "verdict", "limit_cycle_amplitude_mm"} <= set(js["table"][0])
    # the from_above point at 360 km/h held that speed for settle + record after slowing
    # down from the hold at 480 km/h (the chained from_above branch): its share of the
    # one run is that deceleration and its hold
    above = [r for r in res.runs if r.branch == "from_above" and r.speed_m_s < 400 * KMH][0]
    assert above.window_s[1] - above.window_s[0] == pytest.approx(8.0, abs=0.01)
    assert above.simulated_s == pytest.approx((480 - 360) * KMH / 2.0 + 9.0, abs=0.05)


@pytest.mark.slow
def test_rampdown_finds_where_the_cycle_vanishes(design):
    res = critical_speed_rampdown(design, SHORT, 500 * KMH, 350 * KMH, rates_m_s2=(1.0,),
                                  hunt_s=3.0, include_linear=False)
    (run,) = res.runs
    assert run.status == "ok"
    assert 350 * KMH < res.critical_speed_m_s < 500 * KMH
    assert res.critical_speed_m_s == run.vanishing_speed_m_s
    # the envelope starts above the floor (hunting) and ends below it
    assert run.envelope_m[0] >= 0.1e-3 > run.envelope_m[-1]
    assert run.sum_y["limit"] > run.sum_y["max_rms"] > 0
    js = res.to_json(signal=True)
    json.dumps(js, allow_nan=False)
    assert js["critical_speed_kmh"] == pytest.approx(run.vanishing_speed_m_s / KMH)
    assert len(js["runs"][0]["envelope_mm"]) == len(js["runs"][0]["envelope_speed_kmh"])


def test_bad_method_input(design):
    with pytest.raises(InputError, match="speeds_m_s"):
        bifurcation_diagram(design, [], SHORT)
    with pytest.raises(InputError, match="speed_start_m_s"):
        bifurcation_diagram(design, [400 * KMH], SHORT, speed_start_m_s=300 * KMH)
    with pytest.raises(InputError, match="branches"):
        bifurcation_diagram(design, [400 * KMH], SHORT, branches=("sideways",))
    with pytest.raises(InputError, match="speed_end_m_s"):
        critical_speed_rampdown(design, SHORT, 300 * KMH, 400 * KMH, rates_m_s2=(1.0,))
    with pytest.raises(InputError, match="rates_m_s2"):
        critical_speed_rampdown(design, SHORT, 400 * KMH, 300 * KMH, rates_m_s2=(-1.0,))


@pytest.mark.slow
def test_rampdown_from_a_car_that_hunts_at_the_end_speed_says_so():
    """CASE I with its lateral damper's series stiffness hunts from about 275 km/h: a
    ramp-down search over 350–500 km/h finds it hunting at the bottom already, so there
    is no speed to ramp down through — no critical speed, a note that says why and what
    to change, never an error (the first default run of 2026-12-22 failed here)."""
    from mbs.params import load_design
    d = load_design("case1-series")
    res = critical_speed_rampdown(d, SHORT, speed_end_m_s=350 * KMH,
                                  speed_max_m_s=500 * KMH, rates_m_s2=(1.0,),
                                  include_linear=False)
    assert res.critical_speed_m_s is None and res.runs == []
    assert "hunts at the end speed 350.0 km/h" in res.note
    assert "rampdown_end_kmh" in res.note
    json.dumps(res.to_json(), allow_nan=False)
