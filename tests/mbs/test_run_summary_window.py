"""RunResult.summary() takes its statistics where the analyses take theirs: over the
samples with the whole vehicle on the stationary track (a synthesised track's fades and
the run-in excluded), and records that window."""

import numpy as np
import pandas as pd
import pytest

from mbs.results import RunResult, sample_window, vehicle_window


def _result(meta):
    d = np.arange(0.0, 101.0)                       # frame origin at 0 … 100 m
    y = np.full(d.size, 1.0e-3)                     # 1 mm shift …
    y[5] = 9.0e-3                                   # … and a 9 mm spike on the fade-in
    a = np.where(d > 90.0, 5.0, 0.1)                # a large floor reading on the fade-out
    h = pd.DataFrame({"time_s": d / 10.0, "distance_m": d, "M1_ws1_yrel_m": y,
                      "M1_ws2_yrel_m": y, "M1_p1_ay_m_s2": a})
    return RunResult("ok", h, t_end_s=10.0, wall_time_s=1.0, meta=meta)


def test_fades_are_excluded_by_hand():
    # wheelsets at frame x = +2 and -2 m; stationary track 10 … 90 m: the front wheelset
    # must not pass 90 m (origin ≤ 88), the rear must be past 10 m (origin ≥ 12)
    r = _result({"stationary_m": [10.0, 90.0], "wheelset_x_m": {"M1_ws1": 2.0,
                                                               "M1_ws2": -2.0}})
    assert r.stationary_window() == (12, 89)
    s = r.summary()
    assert s["window_samples"] == [12, 89]
    assert s["window_m"] == [14.0, 90.0]            # the leading wheelset's positions
    assert s["max_wheelset_lateral_mm"] == pytest.approx(1.0)   # the spike is outside
    assert s["rms_M1_p1_ay_m_s2"] == pytest.approx(0.1)


def test_without_the_record_the_whole_history():
    s = _result({}).summary()
    assert s["window_samples"] == [0, 101]
    assert s["max_wheelset_lateral_mm"] == pytest.approx(9.0)


def test_a_vehicle_longer_than_the_stationary_track_gives_no_statistics():
    r = _result({"stationary_m": [10.0, 20.0], "wheelset_x_m": {"a": 8.0, "b": -8.0}})
    s = r.summary()
    assert s["window_samples"] == [0, 0] and "window_note" in s
    assert "max_wheelset_lateral_mm" not in s and "rms_M1_p1_ay_m_s2" not in s


def test_windows_by_hand():
    d = np.arange(0.0, 10.0)
    assert sample_window(d, 1.0, (3.0, 5.0)) == (2, 5)
    assert vehicle_window(d, [1.0, -1.0], (3.0, 6.0)) == (4, 6)
    assert vehicle_window(d, [5.0, -5.0], (3.0, 6.0)) == (0, 0)


def test_a_real_run_records_its_stationary_window():
    import irregularities as irr
    from mbs.params import load_design
    from mbs.simulate import RunSpec, simulate
    from mbs.speed import SpeedProfile

    track = irr.erri_track(level="low", length_m=300.0, seed=1)
    lo, hi = irr.stationary_range(track)
    res = simulate(load_design("original"), track,
                   RunSpec(speed=SpeedProfile.constant(200 / 3.6)))
    assert res.ok
    assert res.meta["stationary_m"] == [lo, hi]
    assert len(res.meta["wheelset_x_m"]) == 4
    s = res.summary()
    i0, i1 = s["window_samples"]
    assert 0 < i0 < i1 < len(res.history)           # run-in and fade-out cut off
    assert lo <= s["window_m"][0] and s["window_m"][1] <= hi
