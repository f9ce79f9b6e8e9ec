"""What ``railval simulate`` prints for Y/Q: the instantaneous peak, labelled as such, never
mistaken for the EN 14363 assessment (the 2 m sliding mean against Nadal's limit, which
``railval curving`` reports)."""

from mbs.cli import _print_summary


def test_peak_y_over_q_is_labelled_instantaneous(capsys):
    _print_summary({"status": "ok", "simulated_s": 2.0, "wall_time_s": 1.0,
                    "real_time_factor": 2.0, "max_wheelset_lateral_mm": 7.1,
                    "max_Y_over_Q": 2.245})
    line = next(ln for ln in capsys.readouterr().out.splitlines() if "Y/Q" in ln)
    assert line.startswith("max Y/Q: 2.245 (instantaneous peak")
    assert "not the EN 14363 assessment" in line and "railval curving" in line
