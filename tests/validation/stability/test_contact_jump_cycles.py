"""Sub-millimetre cycles at a contact-point jump set apart from hunting, ramp-down starts
that derail, and the named figures of the critical-speed methods (validation/stability:
limit_cycle.contact_point_jumps / is_contact_jump_cycle, runs, methods)."""

from __future__ import annotations

import numpy as np
import pytest

import validation.stability.methods as M
from mbs.params import load_design
from railval.units import KMH
from validation.stability.limit_cycle import (JUMP_CYCLE_MAX_M, bifurcation_table,
                                              contact_point_jumps, is_contact_jump_cycle,
                                              nonlinear_critical_speed)
from validation.stability.results import CriticalSpeedResult
from validation.stability.runs import RampdownRun, StabilityRun, leading_table_jumps, ramp_run
from validation.stability.settings import StabilitySettings

FS = 200.0


@pytest.fixture(scope="module")
def coop():
    return load_design("cooperrider")


def test_jumps_of_the_cooperrider_table(coop):
    """railval's S1002/60E1 1:40 table jumps at 0.2-0.3 mm (the second tread point: the
    independent clearance model of docs/validation/cooperrider.md puts it at 0.21 mm)
    and at the flange root (5.0-5.1 mm); nothing else."""
    jumps = leading_table_jumps(coop, StabilitySettings(wheel="new"))
    assert np.any((jumps > 0.2e-3) & (jumps < 0.3e-3))
    assert np.all((jumps < 0.3e-3) | (jumps > 4.9e-3))


def test_the_rule(coop):
    jumps = [0.25e-3, 5.05e-3]
    assert is_contact_jump_cycle(0.49e-3, jumps)                 # crosses 0.25 mm
    assert not is_contact_jump_cycle(0.2e-3, jumps)              # inside the jump
    assert not is_contact_jump_cycle(1.2e-3, jumps)              # 1 mm and more: hunting
    assert not is_contact_jump_cycle(0.49e-3, [])                # a smooth table
    assert not is_contact_jump_cycle(float("nan"), jumps)
    assert JUMP_CYCLE_MAX_M == 1e-3


def _sine(amp, f=11.0, dur=20.0):
    t = np.arange(0.0, dur, 1.0 / FS)
    return amp * np.sin(2 * np.pi * f * t)


def test_bifurcation_table_marks_jump_cycles():
    runs = [{"speed_m_s": 50.0, "y": _sine(0.5e-3), "fs": FS, "branch": "from_above"},
            {"speed_m_s": 60.0, "y": _sine(1.3e-3), "fs": FS, "branch": "from_above"},
            {"speed_m_s": 40.0, "y": _sine(1e-6) * np.exp(-np.arange(4000) / 400.0),
             "fs": FS, "branch": "from_above"}]
    t = bifurcation_table(runs, contact_jumps_m=[0.25e-3], amplitude_floor=0.1e-3)
    v = dict(zip(t["speed_m_s"], t["verdict"]))
    assert v == {40.0: "decaying", 50.0: "contact_jump_cycle", 60.0: "limit_cycle"}
    assert nonlinear_critical_speed(t) == 60.0
    # the same records on a table without a jump: both hunt
    t2 = bifurcation_table(runs, amplitude_floor=0.1e-3)
    assert nonlinear_critical_speed(t2) == 50.0


def test_real_run_at_200_kmh_is_a_contact_jump_cycle(coop):
    """The issue's "hunting already at 200 km/h" (a 0.59 mm cycle at 11 Hz): on the real
    car (10 s simulated, Polach with Kalker's slope) the sustained cycle is 0.4-0.6 mm at
    10-12 Hz across the 0.25 mm jump, so it is reported as a contact-jump cycle and is
    not hunting."""
    s = StabilitySettings(wheel="new", creep_law="polach", creep_options={}, record_s=8.0)
    r = ramp_run(coop, 200 * KMH, s)
    assert r.status == "ok" and r.verdict == "contact_jump_cycle" and not r.unstable
    assert 0.3e-3 < r.amplitude_m < 0.7e-3 and 10.0 < r.frequency_hz < 12.5
    assert "contact-jump cycle" in r.reason


def _run(v, verdict, amp=None, f=11.0):
    return StabilityRun(speed_m_s=v, status="ok", verdict=verdict,
                        unstable=verdict == "limit_cycle", amplitude_m=amp, frequency_hz=f)


def test_ramp_bisection_counts_jump_cycles_as_not_hunting(coop):
    """With jump cycles below 230 km/h and hunting from 230 km/h, the bisection brackets
    230 km/h and lists the jump cycles with amplitude and frequency."""
    def run_at(design, v, settings):
        if v >= 230 * KMH:
            return _run(v, "limit_cycle", 1.2e-3)
        return _run(v, "contact_jump_cycle", 0.5e-3)
    r = M.critical_speed_ramp(coop, StabilitySettings(wheel="new"), 200 * KMH, 260 * KMH,
                              tolerance_m_s=5 * KMH, include_linear=False, en14363=False,
                              run_at=run_at)
    assert 230 * KMH <= r.critical_speed_m_s <= 235 * KMH
    jc = r.extra["contact_jump_cycles"]
    assert jc and all(c["amplitude_mm"] == pytest.approx(0.5) for c in jc)
    assert "contact-jump cycles" in r.note
    assert r.to_json()["contact_jump_cycles"][0]["frequency_hz"] == 11.0


def _fake_search(held_kmh):
    runs = [_run(v * KMH, "limit_cycle", 1.5e-3) for v in held_kmh]
    return CriticalSpeedResult(design="x", design_hash="0", method="ramp", settings={},
                               critical_speed_m_s=106.2 * KMH, note="coarse", runs=runs)


def test_rampdown_start_that_derails_moves_to_the_next_hunting_start(coop, monkeypatch):
    """The issue's case: the start-state search holds hunting at 500 km/h, but the
    0.1 m/s² ramp-down from there derails. The result says where it derailed, starts
    again from the next hunting speed of the search, names the search's own onset figure
    for what it is, and gives the fold and the Hopf speed as two named numbers."""
    monkeypatch.setattr(M, "critical_speed_ramp",
                        lambda *a, **k: _fake_search([500.0, 300.0, 250.0]))
    calls = []

    def fake_rampdown(design, rate, v0, v1, settings, hunt_s, early_stop=False):
        calls.append((rate, round(v0 / KMH, 6)))
        if v0 > 400 * KMH and rate < 0.15:
            return RampdownRun(rate, v0, v1, "derailed", None, "run derailed at t = 99 s",
                               event_speed_m_s=480 * KMH)
        return RampdownRun(rate, v0, v1, "ok", (168.0 + rate) * KMH, "vanishes",
                           frequency_hz=10.6, hunting_threshold_m=1e-3,
                           jump_cycle_vanishing_speed_m_s=150 * KMH,
                           jump_cycle_reason="contact-jump cycle: vanishes")
    monkeypatch.setattr(M, "rampdown_run", fake_rampdown)
    monkeypatch.setattr(M, "linear_criteria", lambda d, s, inc: {
        "hopf_linearised": M.CriterionSpeed("hopf_linearised", 205.8 * KMH, "Hopf"),
        "linear_17dof": M.CriterionSpeed("linear_17dof", 157.4 * KMH, "17-DOF")})
    r = M.critical_speed_rampdown(coop, StabilitySettings(wheel="new"),
                                  speed_end_m_s=80 * KMH, speed_max_m_s=500 * KMH,
                                  include_linear=False)
    assert calls == [(0.2, 500.0), (0.1, 500.0), (0.2, 300.0), (0.1, 300.0)]
    assert r.settings["speed_start_m_s"] == pytest.approx(300 * KMH)
    assert r.critical_speed_m_s == pytest.approx(168.1 * KMH)
    stopped = r.extra["stopped_rampdowns"][0]
    assert stopped["event_speed_kmh"] == pytest.approx(480.0)
    assert stopped["next_start_kmh"] == pytest.approx(300.0)
    assert "ended derailed at 480.0 km/h" in r.note and "next start 300.0" in r.note
    assert "not this method's critical speed" in r.note
    j = r.to_json()
    assert j["start_search_onset_kmh"] == pytest.approx(106.2)
    assert j["contact_jump_cycle_vanishing_speed_kmh"] == pytest.approx(150.0)
    assert j["fold_speed_kmh"] == pytest.approx(150.0)       # the jump cycle's end
    assert j["hopf_speed_kmh"] == pytest.approx(205.8)
    assert j["bifurcation_type"] == "subcritical"


def test_rampdown_with_no_start_left_reports_the_derailment(coop, monkeypatch):
    monkeypatch.setattr(M, "critical_speed_ramp", lambda *a, **k: _fake_search([500.0]))
    monkeypatch.setattr(M, "rampdown_run", lambda d, rate, v0, v1, s, h, early_stop=False: RampdownRun(
        rate, v0, v1, "derailed", None, "derailed", event_speed_m_s=470 * KMH))
    r = M.critical_speed_rampdown(coop, StabilitySettings(wheel="new"),
                                  speed_end_m_s=80 * KMH, speed_max_m_s=500 * KMH,
                                  include_linear=False)
    assert r.critical_speed_m_s is None
    assert "no lower hunting start left" in r.note
    assert r.extra["stopped_rampdowns"][0]["event_speed_kmh"] == pytest.approx(470.0)


def test_real_short_rampdown_separates_hunting_and_jump_cycle(coop):
    """A real ramp-down, 252 → 180 km/h at 2 m/s² after 3 s of hunting (about 15 s
    simulated, Polach with Kalker's slope): the envelope starts above 1 mm (hunting),
    the hunting ends (envelope below 1 mm) inside the ramp, and the contact-jump cycle
    below it goes on to the end speed — the two are reported apart."""
    s = StabilitySettings(wheel="new", creep_law="polach", creep_options={})
    from validation.stability.runs import rampdown_run
    r = rampdown_run(coop, 2.0, 252 * KMH, 180 * KMH, s, hunt_s=3.0)
    assert r.status == "ok" and r.hunting_threshold_m == pytest.approx(1e-3)
    assert r.envelope_m.max() > 1e-3
    assert r.vanishing_speed_m_s is not None and 180 * KMH < r.vanishing_speed_m_s < 252 * KMH
    assert r.jump_cycle_vanishing_speed_m_s is None
    assert "persists" in r.jump_cycle_reason
