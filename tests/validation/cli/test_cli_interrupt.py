"""An interrupt is never a result: SIGINT or SIGTERM sent to a real ``railval simulate``
/ ``railval ramp`` while exudyn solves gives exit 130, one line naming the signal and
where it arrived, no status, no numbers and no file (docs/guide/errors.md).

Each test starts the command in a subprocess (SIGINT at its default disposition, as in a
foreground shell), waits until the process has spent more CPU time than the start-up
before the solver takes (about 1.5 s measured: imports, contact tables from the cache,
static equilibrium), sends the signal and checks the outcome. The runs are long (5 km/h:
over a minute of simulated time), so the signal arrives while the solver runs; the
message says "while solving" only when it came from the solver loop."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

#: CPU seconds after which the run is surely in the solver (start-up takes ~1.5 s)
SOLVING_AFTER_CPU_S = 4.0
#: CPU seconds after a case's record appears by which the next run is in its solver
#: (building a run's model takes about 0.3 s; each ramp run below solves for ~4 s)
NEXT_RUN_SOLVING_CPU_S = 1.5


def _cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _interrupt(args, signum, cwd, after_file=None):
    """Run ``railval ARGS``, send ``signum`` once it is surely solving, return (exit code,
    stdout, stderr). ``after_file``: a glob (relative to ``cwd``) that must match first —
    a finished case's record —, then the signal goes :data:`NEXT_RUN_SOLVING_CPU_S` of CPU
    later, inside the next run's solver (a run's set-up takes well under that)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "validation", *args], cwd=cwd, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 240

    def wait(done, why):
        while not done():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, why
            time.sleep(0.1)
    wait(lambda: _cpu_seconds(proc.pid) >= SOLVING_AFTER_CPU_S, "the run did not get going")
    if after_file is not None:
        wait(lambda: any(Path(cwd).glob(after_file)), "no case finished")
        cpu = _cpu_seconds(proc.pid)
        wait(lambda: _cpu_seconds(proc.pid) >= cpu + NEXT_RUN_SOLVING_CPU_S,
             "the next run did not get going")
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=120)
    return proc.returncode, out, err


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_simulate_interrupted_while_solving(tmp_path, signum):
    out_dir = tmp_path / "o"
    code, out, err = _interrupt(["simulate", "original", "--speed", "5", "--length", "500",
                                 "--out", str(out_dir)], signum, tmp_path)
    name = signal.Signals(signum).name
    assert code == 130, (out, err)
    assert f"railval: interrupted ({name} while solving, at t = " in err, err
    assert "status" not in out and "diverged" not in out + err, out
    # nothing recorded as computed: no summary.json, no history, no partial file
    assert not out_dir.exists() or list(out_dir.iterdir()) == []
    assert list(tmp_path.glob("**/.railval-*")) == []


def test_ramp_interrupted_stops_every_speed(tmp_path):
    """The interrupted speed is not stored (as diverged or otherwise) and the other
    speeds do not run on: exit 130. A speed that had finished before the signal stays,
    complete, in the run folder (a killed run loses nothing that had finished; the
    manifest says interrupted, ``railval nightly --resume`` runs the rest); a folder with
    no finished case is removed."""
    import json
    out_dir = tmp_path / "o"
    # records of 60 s: each run solves for seconds, so the signal, sent after the first
    # case's record appeared, lands in the second run's solver
    code, out, err = _interrupt(["ramp", "original", "--speeds", "300,320,340,360",
                                 "--record", "60", "--out", str(out_dir)], signal.SIGINT,
                                tmp_path, after_file="o/cases/*.json")
    assert code == 130, (out, err)
    # in the next run's solver as a rule; between two runs (a cold numba cache compiles
    # there) the outcome is the same, and the message then says only the signal — "while
    # solving" itself is the simulate tests' (one long run)
    assert "railval: interrupted (SIGINT" in err, err
    assert "diverged" not in out + err and "km/h" not in out, out
    manifest = json.loads((out_dir / "manifest.json").read_text())
    assert manifest["state"] == "interrupted"
    statuses = [c["status"] for c in manifest["cases"].values()]
    finished = [s for s in statuses if s != "pending"]
    assert finished and set(finished) == {"ok"} and statuses[-1] == "pending"
    assert len(list((out_dir / "cases").glob("*.json"))) == len(finished) < 4
    assert f"railval nightly --resume {out_dir}" in err
    assert list(tmp_path.glob("**/.railval-*")) == []
