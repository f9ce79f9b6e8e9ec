"""The cores a campaign case may use (validation.campaign.executor: core_allowance,
share_idle_cores, the LocalBackend's per-slot allowance).

The rule: one core per running case; only when no case is left to start are the idle
slots' cores shared out among the running ones, so the sum never exceeds the workers.
Checked on the sharing function by hand and end to end with two real worker processes:
while a second case is pending every case sees 1; the last case left running sees 2 once
the other has finished. ≈ 10 s (two spawned workers).
"""

import time

from validation.campaign.executor import (LocalBackend, core_allowance, run_cases,
                                          share_idle_cores)


def test_share_idle_cores_never_exceeds_the_capacity():
    assert share_idle_cores(["a", "b"], 2, pending=3) == {"a": 1, "b": 1}
    assert share_idle_cores(["a"], 2, pending=1) == {"a": 1}
    assert share_idle_cores(["a"], 2, pending=0) == {"a": 2}
    assert share_idle_cores(["a", "b"], 5, pending=0) == {"a": 3, "b": 2}
    assert share_idle_cores([], 4, pending=0) == {}
    for n in range(1, 6):
        for cap in range(n, 9):
            got = share_idle_cores(list(range(n)), cap, pending=0)
            assert sum(got.values()) == cap and min(got.values()) >= 1


def test_outside_a_worker_a_case_has_one_core():
    assert core_allowance() == 1


def watch_cores(case):
    """A case that records the allowances it sees for ``hold_s`` (or until it sees
    ``until``)."""
    seen = []
    t_end = time.monotonic() + case["options"]["hold_s"]
    while time.monotonic() < t_end:
        seen.append(core_allowance())
        if seen[-1] >= case["options"].get("until", 99):
            break
        time.sleep(0.05)
    return {"metrics": {}, "info": {"seen": sorted(set(seen))}}


def test_the_last_running_case_gets_the_idle_core():
    cases = [{"case_id": "short", "kind": "w", "options": {"hold_s": 1.0},
              "time_limit_s": 60},
             {"case_id": "long", "kind": "w", "options": {"hold_s": 15.0, "until": 2},
              "time_limit_s": 60},
             {"case_id": "third", "kind": "w", "options": {"hold_s": 0.5},
              "time_limit_s": 60}]
    got = {}
    backend = LocalBackend(2)
    try:
        run_cases(cases, backend, lambda case, res: got.update({case["case_id"]: res}),
                  targets={"w": f"{__name__}:watch_cores"}, progress=False)
    finally:
        backend.close()
    assert {k: r["status"] for k, r in got.items()} == {"short": "ok", "long": "ok",
                                                         "third": "ok"}
    assert got["short"]["info"]["seen"] == [1]     # "long" ran and "third" was pending
    assert got["third"]["info"]["seen"] == [1]     # "long" still ran beside it
    # "long" outlived both: alone, it was given the second core
    assert got["long"]["info"]["seen"] == [1, 2]
    assert got["long"]["wall_time_s"] < 14.0
