"""Independent runs on the cores the campaign allows (validation.stability.parallel):
order, identity with the serial results, and no run outliving a failure.

The reference for the real runs is the same method run serially in this process
(one core): a speed ramp-down at two rates (500 -> 350 km/h at 2 and 1 m/s^2 after 3 s
at 500 km/h, ``original``, worn wheel, settle 1 s) must give the same numbers to the
last bit on two cores, the wall and solver times apart. ≈ 15 s (two spawned processes
start: exudyn and the numba kernels load from their caches).
"""

import multiprocessing
import os
import time

import pytest

from railval.errors import InputError
from railval.units import KMH
from validation.stability import parallel
from validation.stability.methods import critical_speed_rampdown
from validation.stability.settings import StabilitySettings

SHORT = StabilitySettings(wheel="worn", settle_s=1.0, record_s=8.0)


def square_and_pid(x, pause=0.0):
    time.sleep(pause)
    return x * x, os.getpid()


def fails_on(x, bad):
    if x == bad:
        raise ValueError(f"task {x} failed")
    time.sleep(0.2 if x < bad else 30.0)      # a later task would run on
    return x


@pytest.fixture
def cores():
    yield parallel.set_cores
    parallel.set_cores(None)


def test_serial_with_one_core_in_this_process(cores):
    cores(1)
    out = parallel.run_tasks(square_and_pid, [((x,),) for x in range(4)])
    assert [r[0] for r in out] == [0, 1, 4, 9]
    assert {r[1] for r in out} == {os.getpid()}
    assert parallel.cores() == 1


def test_two_cores_run_in_order_in_two_processes(cores):
    cores(2)
    out = parallel.run_tasks(square_and_pid, [((x,), {"pause": 0.5}) for x in range(4)])
    assert [r[0] for r in out] == [0, 1, 4, 9]         # the order of the tasks
    pids = {r[1] for r in out}
    assert len(pids) == 2 and os.getpid() not in pids  # never more than two at once
    time.sleep(0.2)
    assert not multiprocessing.active_children()       # the pool is gone


def test_a_failing_task_raises_and_leaves_no_process(cores):
    cores(2)
    t0 = time.monotonic()
    with pytest.raises(ValueError, match="task 1 failed"):
        parallel.run_tasks(fails_on, [((x, 1),) for x in range(3)])
    assert time.monotonic() - t0 < 20.0                # the 30 s task was not waited for
    time.sleep(0.3)
    assert not multiprocessing.active_children()


def test_bad_core_count():
    with pytest.raises(InputError, match="cores"):
        parallel.set_cores(0)


def _strip(js):
    if isinstance(js, dict):
        return {k: _strip(v) for k, v in js.items()
                if k not in ("wall_time_s", "provenance")}
    if isinstance(js, list):
        return [_strip(v) for v in js]
    return js


@pytest.mark.slow
def test_rampdown_rates_on_two_cores_give_the_serial_result(design, cores):
    kw = dict(speed_start_m_s=500 * KMH, speed_end_m_s=350 * KMH, rates_m_s2=(2.0, 1.0),
              hunt_s=3.0, include_linear=False)
    cores(1)
    serial = critical_speed_rampdown(design, SHORT, **kw)
    cores(2)
    t0 = time.perf_counter()
    two = critical_speed_rampdown(design, SHORT, **kw)
    wall = time.perf_counter() - t0
    assert [r.rate_m_s2 for r in two.runs] == [2.0, 1.0]
    assert _strip(two.to_json(signal=True)) == _strip(serial.to_json(signal=True))
    assert two.critical_speed_m_s == serial.critical_speed_m_s is not None
    assert wall > 0
