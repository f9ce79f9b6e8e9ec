"""The EN 14363 ratio metrics of a ramp-method case come from the run that decides its
limit-cycle result (validation.campaign.adapters.critical_speed.ramp_ratio_run), not from
the largest ratio among the speeds the search happened to run: the same design and
bracket give the same run however the search was seeded. Synthetic results."""

from railval.units import KMH
from validation.campaign.adapters.critical_speed import ramp_ratio_run
from validation.stability.results import CriterionSpeed, CriticalSpeedResult
from validation.stability.runs import StabilityRun


def _run(v_kmh, ratio, status="ok"):
    r = StabilityRun(speed_m_s=v_kmh * KMH, status=status, verdict="limit_cycle",
                     unstable=True)
    if status == "ok":
        r.sum_y = {"ratio": ratio}
        r.bogie_frame = {"ratio": 2 * ratio}
    return r


def _result(runs, crit_kmh, bracket_kmh):
    bracket = tuple(None if v is None else v * KMH for v in bracket_kmh)
    lc = CriterionSpeed("limit_cycle", None if crit_kmh is None else crit_kmh * KMH, "",
                        bracket_m_s=bracket)
    return CriticalSpeedResult(design="x", design_hash="0", method="ramp", settings={},
                               critical_speed_m_s=lc.speed_m_s, note="", runs=runs,
                               criteria={"limit_cycle": lc})


def test_the_run_at_the_critical_speed_whatever_else_ran():
    at = _run(423.0, 0.05)
    for others in ([_run(600, 1.4), _run(300, 0.001)], [_run(431.5, 0.1)], []):
        res = _result(others + [at], 423.0, (421.0, 423.0))
        assert ramp_ratio_run(res) is at


def test_outside_the_bracket_the_deciding_end_and_a_stopped_run_skipped():
    lo, hi = _run(300, 0.2), _run(550, 0.9)
    assert ramp_ratio_run(_result([lo, hi], None, (None, 300.0))) is lo     # below
    assert ramp_ratio_run(_result([lo, hi], None, (550.0, None))) is hi     # above
    # the run at the critical speed derailed: the nearest finished run with ratios
    near = _run(415.0, 0.03)
    res = _result([_run(600, 0, "derailed"), near, _run(430, 0, "derailed")], 430.0,
                  (415.0, 430.0))
    assert ramp_ratio_run(res) is near
    assert ramp_ratio_run(_result([_run(430, 0, "derailed")], 430.0, (420, 430))) is None
