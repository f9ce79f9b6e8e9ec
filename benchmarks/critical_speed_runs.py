"""Run count, simulated seconds and wall time of the critical-speed methods, per method and
design, with the critical speeds they find (issue 19, "fewer runs per answer").

    PYTHONPATH=$PWD python benchmarks/critical_speed_runs.py [--designs original,case1]
        [--methods ramp,rampdown,bifurcation] [--campaign default|quick]
        [--set seed_bracket=false ...] [--cores 1] [--json out.json]

``--campaign default`` (the default) takes the options of
``validation/campaign/campaigns/default.toml``'s ``[analyses.critical_speed]`` (bracket
300–600 km/h, 2 km/h, the ramp-down's search to 500 km/h and end 350 km/h, the
bifurcation grid 350–600 km/h); ``quick`` those of ``quick.toml`` (ramp only, 350–550
km/h, 5 km/h). ``--set NAME=VALUE`` sets any other field of
:class:`validation.stability.settings.CriticalSpeedOptions` (SI; true/false for flags),
e.g. ``seed_bracket=false early_stop=false chain_from_above=false`` for the searches as
they were before issue 19. ``--cores N`` lets a case run its independent runs in an
N-process pool (what the campaign executor allows a case when cores are idle).

Prints one line per method and design (runs, simulated s, wall s, the critical speed by
each criterion) and per run (its search, speed or rate, verdict, simulated s, and where a
run stopped early, when); ``--json`` writes every result in full. Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import time

CAMPAIGN_OPTIONS = {
    "default": {"wheel": "worn", "vehicle": "car", "speed_min_kmh": 300,
                "speed_max_kmh": 600, "tolerance_kmh": 2.0,
                "speeds_kmh": [350, 380, 400, 420, 440, 460, 500, 550, 600],
                "rampdown_search_max_kmh": 500, "rampdown_end_kmh": 350},
    "quick": {"wheel": "worn", "vehicle": "car", "speed_min_kmh": 350,
              "speed_max_kmh": 550, "tolerance_kmh": 5.0},
}


def _value(text: str):
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    try:
        return float(text)
    except ValueError:
        return text


def options_for(method: str, campaign: str, extra: dict):
    """:class:`CriticalSpeedOptions` of ``method`` with the campaign's options (km/h
    converted to SI) and ``extra`` (SI field values)."""
    from dataclasses import fields

    from railval.units import KMH
    from validation.stability.settings import CriticalSpeedOptions

    kw = {"method": method}
    for k, v in CAMPAIGN_OPTIONS[campaign].items():
        if k.endswith("_kmh"):
            name = k[:-4] + "_m_s"
            kw[name] = tuple(x * KMH for x in v) if isinstance(v, list) else v * KMH
        else:
            kw[k] = v
    names = {f.name for f in fields(CriticalSpeedOptions)}
    for k, v in extra.items():
        if k not in names:
            raise SystemExit(f"--set {k}: not an option of CriticalSpeedOptions on this "
                             "revision")
        kw[k] = v
    return CriticalSpeedOptions(**kw)


def run_rows(res) -> list:
    rows = []
    for r in res.runs:
        row = {"simulated_s": r.simulated_s, "wall_time_s": r.wall_time_s,
               "status": r.status}
        if hasattr(r, "rate_m_s2"):
            row.update(search="rampdown", rate_m_s2=r.rate_m_s2,
                       start_kmh=r.speed_start_m_s * 3.6,
                       vanishing_kmh=(None if r.vanishing_speed_m_s is None
                                      else r.vanishing_speed_m_s * 3.6))
        else:
            row.update(search=r.search or r.branch, speed_kmh=r.speed_m_s * 3.6,
                       verdict=r.verdict, en14363=r.en14363_exceeded,
                       amplitude_mm=None if r.amplitude_m is None else r.amplitude_m * 1e3)
        stop = getattr(r, "stopped_early_s", None)
        if stop is not None:
            row["stopped_early_s"] = stop
        rows.append(row)
    start = res.extra.get("start_search")
    if start is not None:
        rows = [dict(x, search="start:" + x["search"]) for x in run_rows(start)] + rows
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", default="original,case1,case2")
    ap.add_argument("--methods", default="ramp,rampdown,bifurcation")
    ap.add_argument("--campaign", default="default", choices=sorted(CAMPAIGN_OPTIONS))
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE")
    ap.add_argument("--cores", type=int, default=1)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)

    from mbs.params.design import load_design
    from validation.stability.methods import critical_speed

    extra = {}
    for item in args.set:
        k, _, v = item.partition("=")
        extra[k] = _value(v)
    if args.cores > 1:
        from validation.stability import parallel
        parallel.set_cores(args.cores)
    out = []
    for method in args.methods.split(","):
        for name in args.designs.split(","):
            design = load_design(name)
            opts = options_for(method, args.campaign, extra)
            t0 = time.perf_counter()
            res = critical_speed(design, opts)
            wall = time.perf_counter() - t0
            rows = run_rows(res)
            sim = sum(r["simulated_s"] for r in rows)
            speeds = {k: (None if c.speed_m_s is None else round(c.speed_m_s * 3.6, 2))
                      for k, c in res.criteria.items()}
            print(f"{method:12s} {name:14s} runs {len(rows):3d}  simulated {sim:7.1f} s  "
                  f"wall {wall:6.1f} s  " + "  ".join(f"{k} {v}" for k, v in speeds.items()),
                  flush=True)
            for r in rows:
                what = (f"{r['rate_m_s2']:g} m/s2 from {r['start_kmh']:.1f} -> "
                        f"{r['vanishing_kmh']}" if "rate_m_s2" in r else
                        f"{r['speed_kmh']:7.2f} km/h {r['verdict']:<18s} en {r['en14363']!s:5s}")
                print(f"    {r['search']:<18s} {what}  sim {r['simulated_s']:6.1f} s  "
                      f"wall {r['wall_time_s']:5.1f} s"
                      + (f"  stopped at {r['stopped_early_s']:.1f} s"
                         if "stopped_early_s" in r else ""), flush=True)
            out.append({"method": method, "design": name, "runs": len(rows),
                        "simulated_s": sim, "wall_s": wall, "speeds_kmh": speeds,
                        "run_rows": rows, "result": res.to_json()})
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1, default=str)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
