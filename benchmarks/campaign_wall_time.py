"""Wall time of a validation campaign on this machine, printed per analysis.

    PYTHONPATH=$PWD python benchmarks/campaign_wall_time.py [CAMPAIGN] [--workers 2]
        [--out DIR]
    PYTHONPATH=$PWD python benchmarks/campaign_wall_time.py --from-run RUN_DIR

The first form runs the campaign (default: the full ``default`` campaign) with
``--workers`` local worker processes into a fresh run folder; the second reads a finished
run folder (its case records and the manifest's sessions) without running anything. Both
print, per analysis (and per critical-speed method), the number of cases, their summed wall
time (CPU-bound: one core each), the longest case and the span from the first case's start
to the last one's end, then the elapsed time of the run against the 30-minute target of
issue 7, and one JSON line with the figures. Analyses that were unavailable are listed as
such.
"""

from __future__ import annotations

import argparse
import calendar
import json
import sys
import tempfile
import time
from pathlib import Path

TARGET_S = 30 * 60


def _epoch(stamp):
    return calendar.timegm(time.strptime(stamp, "%Y-%m-%dT%H:%M:%SZ")) if stamp else None


def summarize(store) -> dict:
    """Per-analysis (and per-method) figures of a run folder (``RunStore``) and the
    elapsed time of its sessions [s] (the sum over sessions of a resumed run)."""
    groups = {}
    for name, info in store.manifest["analyses"].items():
        groups[name] = {"available": info.get("available", True), "cases": info["cases"],
                        "ran": 0, "case_wall_s": 0.0, "longest_case_s": 0.0,
                        "span_s": None, "statuses": {}, "_s": None, "_e": None}
    for rec in store.records():
        case, res = rec["case"], rec["result"]
        keys = [case["analysis"]]
        method = case["axes"].get("method")
        if method is not None:
            keys.append(f"{case['analysis']}/{method}")
        for key in keys:
            g = groups.setdefault(key, {"available": True, "cases": 0, "ran": 0,
                                        "case_wall_s": 0.0, "longest_case_s": 0.0,
                                        "span_s": None, "statuses": {}, "_s": None,
                                        "_e": None})
            if key != case["analysis"]:
                g["cases"] += 1
            wall = res.get("wall_time_s") or 0.0
            g["ran"] += 1
            g["case_wall_s"] += wall
            g["longest_case_s"] = max(g["longest_case_s"], wall)
            g["statuses"][res["status"]] = g["statuses"].get(res["status"], 0) + 1
            s, e = _epoch(res.get("started_utc")), _epoch(res.get("finished_utc"))
            if s is not None:
                g["_s"] = s if g["_s"] is None else min(g["_s"], s)
            if e is not None:
                g["_e"] = e if g["_e"] is None else max(g["_e"], e)
    for g in groups.values():
        if g["_s"] is not None and g["_e"] is not None:
            g["span_s"] = float(g["_e"] - g["_s"])
        del g["_s"], g["_e"]
    elapsed = 0.0
    for sess in store.manifest.get("sessions", []):
        s, e = _epoch(sess.get("started_utc")), _epoch(sess.get("finished_utc"))
        if s is not None and e is not None:
            elapsed += e - s
    workers = [sess.get("executor", {}).get("workers")
               for sess in store.manifest.get("sessions", [])]
    return {"groups": groups, "elapsed_s": elapsed, "workers": workers,
            "sessions": len(store.manifest.get("sessions", []))}


def print_summary(label: str, summary: dict, elapsed_s: float, code=None) -> None:
    print(f"\n{label}")
    print(f"{'analysis':<26} {'cases':>7} {'sum of case wall [s]':>21} {'longest [s]':>12} "
          f"{'span [s]':>9}  status")
    for a, g in summary["groups"].items():
        ran = f"{g['ran']}/{g['cases']}"
        if not g["available"]:
            print(f"{a:<26} {ran:>7} {'unavailable':>21}")
            continue
        span = "" if g["span_s"] is None else f"{g['span_s']:.0f}"
        print(f"{a:<26} {ran:>7} {g['case_wall_s']:>21.1f} {g['longest_case_s']:>12.1f} "
              f"{span:>9}  {g['statuses']}")
    total = sum(g["case_wall_s"] for k, g in summary["groups"].items() if "/" not in k)
    verdict = "within" if elapsed_s <= TARGET_S else "OVER"
    print(f"sum of all case wall times {total:.1f} s ({total / 60:.1f} min of one core)")
    print(f"elapsed {elapsed_s:.1f} s ({elapsed_s / 60:.1f} min), {verdict} the 30-min target"
          + ("" if code is None else f" (nightly exit code {code})"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("campaign", nargs="?", default="default")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", help="run folder (default: a temporary folder)")
    ap.add_argument("--from-run", metavar="DIR",
                    help="summarise this finished run folder instead of running one")
    args = ap.parse_args(argv)
    from validation.campaign.store import RunStore

    code = None
    if args.from_run:
        store = RunStore.open(args.from_run)
        summary = summarize(store)
        elapsed = summary["elapsed_s"]
        label = (f"run {store.run_id} ({store.manifest['campaign']['name']}), "
                 f"workers {summary['workers']}, {summary['sessions']} session(s), "
                 f"folder {args.from_run}")
        name, workers = store.manifest["campaign"]["name"], summary["workers"]
    else:
        from validation.campaign.nightly import run_nightly
        out = Path(args.out) if args.out else \
            Path(tempfile.mkdtemp(prefix="railval-bench-")) / "run"
        t0 = time.perf_counter()
        code = run_nightly(args.campaign, out=str(out), workers=args.workers, progress=True)
        elapsed = time.perf_counter() - t0
        store = RunStore.open(out)
        summary = summarize(store)
        label = f"campaign {args.campaign!r}, {args.workers} worker(s), run folder {out}"
        name, workers = args.campaign, args.workers
    print_summary(label, summary, elapsed, code)
    print(json.dumps({"campaign": name, "workers": workers, "elapsed_s": round(elapsed, 1),
                      "per_analysis": {a: {k: (round(v, 1) if isinstance(v, float) else v)
                                           for k, v in g.items()}
                                       for a, g in summary["groups"].items()}}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
