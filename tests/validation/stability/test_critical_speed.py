"""Critical speed by the ramp method on the real exudyn car (short, coarse bisection), the
EN 14363 evaluation of every run, the ramp timing, the linear column, and bad input.

The short bisection: ``original``, worn wheel, single car, bracket 300–550 km/h,
tolerance 70 km/h, settle 1 s and an 8 s classified record (the analysis defaults are 2 s,
20 s and 2 km/h): four runs, 300, 550, 425, 487.5 km/h, ≈ 2 s each. The assertions are on
the method (bracket ends, halving, final width, monotone verdicts) and on the EN 14363
limits by hand, not on the model's current numbers. Measured with the model of main
55b4958: 300 and 425 km/h decay to < 0.01 mm, 487.5 km/h only slowly (0.7 mm left,
late/early 0.44), 550 km/h hunts into the flange and leaves the contact table at 6.3 s
("derailed"), so the result is 550 km/h in (487.5, 550]; the full 2 km/h bisection with
20 s records gives 540.2 km/h.
"""

import json
import math

import pytest

from mbs.params import load_design
from railval.errors import InputError
from railval.units import GRAVITY, KMH
from validation.stability.methods import critical_speed, critical_speed_ramp
from validation.stability.runs import ramp_passed_time, ramp_run, ramp_track
from validation.stability.settings import CriticalSpeedOptions, StabilitySettings

SHORT = dict(settle_s=1.0, record_s=8.0)
LO, HI, TOL = 300 * KMH, 550 * KMH, 70 * KMH


@pytest.fixture(scope="module")
def bisection(design):
    # the bisection from the whole bracket, every run to its end (the search before the
    # seeds and the early stop of issue 19; those: test_search_seeds.py, test_early_stop.py)
    return critical_speed_ramp(design, StabilitySettings(**SHORT), LO, HI, TOL,
                               include_linear=False, early_stop=False)


@pytest.mark.slow
def test_short_bisection_halves_the_bracket(bisection):
    # the limit-cycle search (the EN 14363 search after it adds its own runs)
    runs = [r for r in bisection.runs if r.search == "limit_cycle"]
    assert bisection.runs[:len(runs)] == runs
    assert runs[0].speed_m_s == LO and not runs[0].unstable, runs[0].reason
    assert runs[1].speed_m_s == HI and runs[1].unstable, runs[1].reason
    # replay: every later run is at the middle of the bracket the verdicts so far leave
    lo, hi = LO, HI
    for r in runs[2:]:
        assert r.speed_m_s == pytest.approx(0.5 * (lo + hi), abs=1e-12)
        lo, hi = (lo, r.speed_m_s) if r.unstable else (r.speed_m_s, hi)
    assert hi - lo <= TOL and 2 * (hi - lo) > TOL       # stopped at the first width <= tol
    assert bisection.bracket_m_s == (lo, hi)
    assert bisection.critical_speed_m_s == hi
    assert len(runs) == 2 + math.ceil(math.log2((HI - LO) / TOL))
    for r in runs:       # an unstable verdict is a limit cycle or a run a safeguard stopped
        assert r.unstable == (r.verdict == "limit_cycle" or r.status != "ok")
        if r.verdict == "limit_cycle":
            assert r.amplitude_m >= 0.1e-3 and r.late_to_early_ratio >= 0.8
        if r.status != "ok":
            assert r.amplitude_m is None and r.sum_y is None and r.event_time_s > 0


@pytest.mark.slow
def test_en14363_limits_use_the_leading_car_axle_load_and_bogie_mass(bisection, design):
    car = design.car()          # the single car is the reference car M1
    # P0 by hand from the masses: carbody/4 + bogie/2 + wheelset per axle
    p0 = GRAVITY * (car.carbody.mass / 4.0 + car.bogie.mass / 2.0 + car.wheelset.mass)
    assert p0 == pytest.approx(car.axle_load, rel=1e-9)
    limit_sum_y = 0.5 * (10.0e3 + p0 / 3.0)                 # EN 14363, N
    limit_bogie = 0.5 * (12.0 - car.bogie.mass / 1000.0 / 5.0)   # m/s²
    ok = [r for r in bisection.runs if r.status == "ok"]
    assert ok
    for r in ok:
        assert r.sum_y["limit"] == pytest.approx(limit_sum_y, rel=1e-12)
        assert r.bogie_frame["limit"] == pytest.approx(limit_bogie, rel=1e-12)
        assert r.sum_y["max_rms"] > 0 and math.isfinite(r.bogie_frame["max_rms"])
        # a 100 m window needs 100 m of record: 8 s at >= 300 km/h is >= 667 m
        assert r.sum_y["window_m"] == 100.0


@pytest.mark.slow
def test_result_json_has_the_critical_speed_and_every_run(bisection):
    js = bisection.to_json()
    text = json.dumps(js, allow_nan=False)
    assert js["critical_speed_kmh"] == pytest.approx(bisection.critical_speed_m_s / KMH)
    assert js["method"] == "ramp"
    assert js["bracket_kmh"] == pytest.approx([v / KMH for v in bisection.bracket_m_s])
    assert len(js["runs"]) == len(bisection.runs)
    for r in js["runs"]:
        assert {"speed_kmh", "verdict", "amplitude_mm", "frequency_hz", "status",
                "en14363_sum_y", "en14363_bogie_frame", "en14363_exceeded",
                "search"} <= set(r)
    assert js["linear_critical_speed_kmh"] is None and js["linear_note"] == "not requested"
    # every critical speed with its criterion; the EN 14363 search on the same runs
    cs = js["critical_speeds"]
    assert set(cs) == {"limit_cycle", "en14363", "hopf_linearised", "linear_17dof"}
    assert cs["limit_cycle"]["speed_kmh"] == js["critical_speed_kmh"]
    assert "0.1 mm" in cs["limit_cycle"]["definition"]
    assert "EN 14363" in cs["en14363"]["definition"]
    en = cs["en14363"]
    if en["speed_kmh"] is None:
        assert "above" in en["note"]
    else:
        assert [r for r in js["runs"] if r["speed_kmh"] == en["speed_kmh"]][0][
            "en14363_exceeded"]
    assert cs["hopf_linearised"]["note"] == "not requested"
    assert "code_revision" in js["provenance"] and "design_hash" in text


def test_ramp_passes_the_leading_wheelset_when_stated(design):
    """The analysis window starts after the ramp: t_ramp from the model's placement of the
    leading wheelset (its frame position and the frame's start) equals the formula."""
    from mbs.simulate import RunSpec, build_model
    from mbs.speed import SpeedProfile
    v = 400 * KMH
    track = ramp_track()
    profile = SpeedProfile.constant(v)
    model = build_model(design, track, RunSpec(speed=profile, wheel="worn"))
    x_front = max(b.position[0] for b in model.layout.bodies if b.kind == "wheelset")
    ramp_end = 10.0 + 20.0
    t_by_hand = (ramp_end - (model.start_m + x_front)) / v
    assert ramp_passed_time(track, profile, ramp_end) == pytest.approx(t_by_hand, abs=1e-6)


def test_bad_input(design):
    with pytest.raises(InputError, match="wheel"):
        StabilitySettings(wheel="rusty").checked()
    with pytest.raises(InputError, match="record_s"):
        StabilitySettings(record_s=2.0).checked()
    with pytest.raises(InputError, match="amplitude_floor_mm"):
        StabilitySettings(amplitude_floor_m=-1e-3).checked()
    with pytest.raises(InputError, match="speed_m_s"):
        ramp_run(design, -100.0)
    with pytest.raises(InputError, match="speed_max_m_s"):
        critical_speed_ramp(design, None, 400 * KMH, 300 * KMH)
    with pytest.raises(InputError, match="tolerance_m_s"):
        critical_speed_ramp(design, None, 300 * KMH, 400 * KMH, 0.0)
    with pytest.raises(InputError, match="method"):
        critical_speed(design, CriticalSpeedOptions(method="guess"))
    with pytest.raises(InputError, match="speed_max_kmh"):
        critical_speed(design, CriticalSpeedOptions(speed_min_m_s=400 * KMH,
                                                    speed_max_m_s=300 * KMH))


def test_uniform_history_drops_the_end_sample_or_interpolates():
    import numpy as np
    import pandas as pd
    from validation.common import analysis_solver, uniform_history
    t = np.arange(11) * 0.004
    t_end = np.append(t, 0.042)                          # the model's extra end sample
    h, fs = uniform_history(pd.DataFrame({"time_s": t_end, "y": 2.0 * t_end}))
    assert fs == pytest.approx(250.0) and len(h) == 11
    h, fs = uniform_history(pd.DataFrame({"time_s": t, "y": t}))
    assert len(h) == 11 and fs == pytest.approx(250.0)
    # alternating 4/6 ms (5 ms output with 2 ms steps): interpolated onto the median step
    tj = np.cumsum(np.r_[0.0, np.tile([0.006, 0.004], 10)])
    h, fs = uniform_history(pd.DataFrame({"time_s": tj, "y": 3.0 * tj + 1.0}))
    assert np.allclose(np.diff(h["time_s"]), 1.0 / fs)
    assert np.allclose(h["y"], 3.0 * h["time_s"] + 1.0)   # linear data: exact
    s = analysis_solver()
    assert s.output_step_s == pytest.approx(2 * s.step_s)
    assert analysis_solver(1.5e-3).output_step_s == pytest.approx(4.5e-3)


def test_linear_critical_speed_beside_the_result(design):
    """The linear column is the stability boundary of the 17-DOF model of the design's
    reference car on the worn wheel: just below it every eigenvalue of the model's state
    matrix has Re s < 0, just above it one has Re s > 0 (eigenvalues by scipy's LAPACK
    driver, independent of the sweep and root finding that produced the speed; ±0.1 %,
    against a root tolerance of 0.01 km/h ≈ 0.002 %). It is memoised by design values:
    the same values loaded again give the same answer, a changed stiffness another."""
    import scipy.linalg
    from mbs.linear import build_linear_model, contact_parameters
    from validation.stability.results import linear_critical_speed
    v, note = linear_critical_speed(design, "worn")
    assert "17-DOF" in note and "worn" in note and design.car().name in note
    model = build_linear_model(design.car(), contact_parameters(design, "worn"))

    def max_real(speed):
        return scipy.linalg.eigvals(model.state_matrices([speed])[0]).real.max()
    assert max_real(v * 0.999) < 0 < max_real(v * 1.001)
    assert linear_critical_speed(load_design("original"), "worn") == (v, note)
    kx = design.values()["suspension.primary.kx"]
    softer = design.with_values({"suspension.primary.kx": 0.5 * kx}, source="test value")
    assert linear_critical_speed(softer, "worn")[0] != v
