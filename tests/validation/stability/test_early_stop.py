"""The early stop of decayed runs (validation.stability.runs.decay_stop): the rule on a
synthetic record, and against the full record on real runs of the exudyn car
(``original``, worn wheel).

Rule: from 8 s into the analysis window on, every 0.5 s, stop once the half
peak-to-peak of the leading wheelset's lateral displacement over the last 2 s is below
a tenth of the amplitude floor (0.01 mm) and not above that of the 2 s before.

The reference is the same run to the end of its record (``early_stop=False``): the
stopped run must give the same verdict, the same EN 14363 verdict (and its ratios within
the campaign's 0.01 tolerance), and a hunting run must not be touched at all
(bit-identical numbers). Speeds: 375.88 km/h (the Hopf speed: the seeded search's first
run), 417.6 and 421.07 km/h (decaying slowly, 5 and 2 km/h below this car's onset at
about 423 km/h: the hardest cases the bisection meets) and 431.5 km/h (hunting). Then a
fast ramp-down (500 -> 350 km/h at 1 m/s^2 after 3 s at 500 km/h): same vanishing speed.
About 15 s in total.
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from railval.units import KMH
from validation.stability.runs import (EARLY_STOP_MIN_RECORD_S, decay_stop, ramp_run,
                                       rampdown_run)
from validation.stability.settings import StabilitySettings

ST = StabilitySettings(wheel="worn")


class _Contacts:
    names = ["car.ws1"]

    def rails(self, w):
        return np.array([0.004, 0.004, 0.0, 0.0])     # the ramp's 4 mm shift, held

    def lateral(self, w, y):
        return y


def _fake_model():
    return SimpleNamespace(
        contacts=_Contacts(), layout=SimpleNamespace(meta={"leading_wheelset": "car.ws1"}),
        mbs=SimpleNamespace(GetNodeODE2Index=lambda node: 0), nodes={"car.ws1": 0},
        safeguards=SimpleNamespace(check_period_s=0.01))


def _first_stop(y_of_t, t_from=2.0, t_end=30.0):
    stop = decay_stop(t_from, ST)(_fake_model())
    for t in np.arange(0.0, t_end, 0.01):
        q = np.zeros(6)
        q[1] = 0.004 + y_of_t(t)                       # node y; relative: y_of_t
        why = stop(float(t), q)
        if why:
            return float(t), why
    return None, None


def test_rule_on_synthetic_records():
    floor = ST.amplitude_floor_m
    # a decay from 2 mm at 9 Hz, time constant 1 s: below 0.01 mm after ~5.3 s, but not
    # before 8 s of record
    t, why = _first_stop(lambda t: 2e-3 * math.exp(-t) * math.sin(2 * math.pi * 9 * t))
    assert t == pytest.approx(2.0 + EARLY_STOP_MIN_RECORD_S, abs=0.011)
    assert "decayed" in why and "0.01 mm" in why
    # a slow decay: stops once below 0.01 mm over the last 2 s
    tau = 2.5
    t, _ = _first_stop(lambda t: 2e-3 * math.exp(-t / tau) * math.sin(2 * math.pi * 9 * t))
    t_below = tau * math.log(2e-3 / (0.1 * floor)) + 2.0       # the envelope 2 s earlier
    assert t_below - 0.6 <= t <= t_below + 0.6
    # growing from 0.001 mm: never (it is below 0.01 mm but not shrinking)
    t, _ = _first_stop(lambda t: 1e-6 * math.exp(t / 5.0) * math.sin(2 * math.pi * 9 * t))
    assert t is None
    # a sustained 0.05 mm cycle (above a tenth of the floor): never
    assert _first_stop(lambda t: 5e-5 * math.sin(2 * math.pi * 9 * t))[0] is None
    # a static offset relative to the centre line does not count as motion
    assert _first_stop(lambda t: 1e-3)[0] == pytest.approx(10.0, abs=0.011)


def _same_verdict(early, full):
    assert early.verdict == full.verdict and early.unstable == full.unstable
    assert early.en14363_exceeded == full.en14363_exceeded
    for key in ("sum_y", "bogie_frame"):
        assert getattr(early, key)["ratio"] == pytest.approx(getattr(full, key)["ratio"],
                                                             abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("v_kmh", [375.88, 417.6, 421.07])
def test_stopped_decayed_runs_keep_the_full_record_verdict(design, v_kmh):
    full = ramp_run(design, v_kmh * KMH, ST)
    early = ramp_run(design, v_kmh * KMH, ST, early_stop=True)
    assert full.verdict == "decaying" and full.stopped_early_s is None
    assert early.stopped_early_s is not None, early.reason
    assert early.window_s[0] + EARLY_STOP_MIN_RECORD_S - 0.02 <= early.stopped_early_s
    assert early.simulated_s < full.simulated_s - 4.0
    _same_verdict(early, full)
    assert early.amplitude_late_m < 0.1 * ST.amplitude_floor_m / 0.87   # sampled at 100 Hz
    assert "stopped early" in early.reason


@pytest.mark.slow
def test_hunting_run_is_not_touched(design):
    full = ramp_run(design, 431.5 * KMH, ST)
    early = ramp_run(design, 431.5 * KMH, ST, early_stop=True)
    assert full.verdict == "limit_cycle" and early.stopped_early_s is None
    for key in ("amplitude_m", "amplitude_late_m", "frequency_hz", "late_to_early_ratio",
                "simulated_s"):
        assert getattr(early, key) == getattr(full, key)
    assert early.sum_y == full.sum_y and early.bogie_frame == full.bogie_frame


@pytest.mark.slow
def test_rampdown_stopped_after_the_hunting_vanished_keeps_its_speed(design):
    short = StabilitySettings(wheel="worn", settle_s=1.0, record_s=8.0)
    full = rampdown_run(design, 1.0, 500 * KMH, 350 * KMH, short, hunt_s=3.0)
    early = rampdown_run(design, 1.0, 500 * KMH, 350 * KMH, short, hunt_s=3.0,
                         early_stop=True)
    assert full.vanishing_speed_m_s is not None and early.stopped_early_s is not None
    assert early.simulated_s < full.simulated_s - 5.0
    assert early.vanishing_speed_m_s == pytest.approx(full.vanishing_speed_m_s,
                                                      abs=0.05 * KMH)
    assert early.frequency_hz == pytest.approx(full.frequency_hz, rel=1e-4)
    for key in ("sum_y", "bogie_frame"):
        assert getattr(early, key)["ratio"] == pytest.approx(getattr(full, key)["ratio"],
                                                             abs=0.01)
        assert getattr(early, key)["lowest_exceeding_speed_m_s"] == \
            getattr(full, key)["lowest_exceeding_speed_m_s"]
