"""What ``railval simulate`` prints for Y/Q: the instantaneous peak, labelled as such, never
mistaken for the EN 14363 assessment (the 2 m sliding mean against Nadal's limit, which
``railval curving`` reports)."""

from mbs.cli import _print_summary


def test_peak_y_over_q_is_labelled_instantaneous(capsys):
    _print_summary({"status": "ok", "simulated_s": 2.0, "wall_time_s": 1.0,
                    "real_time_factor": 2.0, "max_wheelset_lateral_mm": 7.1,
                    "max_Y_over_Q": 2.245,
                    "derailment_check": {"nadal_limit": 1.1185, "mu": 0.4,
                                         "flange_angle_deg": 70.0, "distance_m": 2.0}})
    lines = [ln for ln in capsys.readouterr().out.splitlines() if "Y/Q" in ln]
    assert lines[0].startswith("max Y/Q: 2.245 (instantaneous peak")
    assert "not the EN 14363 assessment" in lines[0] and "railval curving" in lines[0]
    # the limit it is held to: the derailment safeguard's (Nadal, over 2 m of track)
    assert lines[1] == ("derailment check passed: no wheel's Y/Q stayed above Nadal's "
                        "limit 1.12 (flange angle 70°, μ 0.4) over 2 m of track")


def test_a_real_run_records_the_derailment_check():
    import math

    import irregularities as irr
    from mbs.params import load_design
    from mbs.simulate import RunSpec, simulate
    from mbs.speed import SpeedProfile
    from mbs.wheel_rail import nadal_limit

    res = simulate(load_design("original"), irr.erri_track(level="low", length_m=200.0,
                                                           seed=1),
                   RunSpec(speed=SpeedProfile.constant(100 / 3.6)))
    check = res.summary()["derailment_check"]
    assert check["nadal_limit"] == nadal_limit(math.radians(check["flange_angle_deg"]),
                                               check["mu"])
    assert check["distance_m"] == 2.0
