"""The tabulated FASTSIM against the direct one where a single run cannot decide: an
ensemble of comfort runs, each law under the same small perturbations of the shear
modulus G, compared by their distributions.

Why: in a flange-dominated regime (the S1002/60E1 1:20 pair at ERRI low × 0.25) the
lateral motion of the car's very-low-conicity wheelsets amplifies a tiny difference in
the creep forces until, some tens of seconds into the run, the run settles into one of
two (or more) patterns — and the comfort index over the run follows the pattern, not the
law. A change of μ is no test of that sensitivity: below saturation FASTSIM's forces do
not depend on μ at all, so ±0.01 % of μ moves almost nothing; ±0.01 % of G scales every
creep force of the linear range. Here each law runs at G × (1 + f) for every factor
``--factors`` (default ±2, 4, 6, 8, 10, 12 · 10⁻⁴ and 0) with everything else the
campaign's comfort case (``validation.campaign.adapters.case_inputs``: design, wheel
condition, track scale, length, seed, the car, mc-leading): printed per factor the two
laws' ISO 2631 lateral indices at p1, p2, the wheelset shift r.m.s. and the flange-contact
fraction; then per law the mean, standard deviation, minimum and maximum of each, and the
difference of the means with its standard error (Welch).

    PYTHONPATH=$PWD python benchmarks/creep_table_ensemble.py --speed 200 \
        [--wheel-condition new-s1002] [--track-scale 0.25] [--length 4000] \
        [--factors -1e-3,...] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

DEFAULT_FACTORS = tuple(s * k * 1e-4 for k in (2, 4, 6, 8, 10, 12) for s in (-1, 1)) + (0.0,)
KEYS = ("iso_p1", "iso_p2", "shift_rms_mm", "flange_frac")


def one_run(speed_kmh, creep_options, G, wheel_condition, track_scale, length_m, seed=1,
            design="original") -> dict:
    """One comfort run of the car: its indices and wheel/rail statistics."""
    from validation.campaign.adapters import case_inputs
    from validation.comfort.runs import comfort_run
    opt = {"track": "erri-low", "track_scale": track_scale, "length_m": length_m,
           "seed": seed, "vehicle": "car", "wheel": "new",
           "components": "alignment,cross_level", "speed_kmh": speed_kmh,
           "direction": "mc-leading", "creep_options": creep_options,
           "shear_modulus": G}
    if wheel_condition:
        opt["wheel_condition"] = wheel_condition
    dsg, o = case_inputs({"case_id": "ensemble", "kind": "comfort",
                          "design_source": design, "options": opt})
    t0 = time.perf_counter()
    r = comfort_run(dsg, o.speed_m_s, o.direction, o.settings())
    out = {"status": r.status, "wall_s": time.perf_counter() - t0}
    for rec in r.records:
        out[f"iso_{rec['point']}"] = rec.get("iso2631_lateral_ms2")
    for st in r.car_statistics.values():
        out["shift_rms_mm"] = 1e3 * st.get("wheelset_shift_rms_m")
        out["flange_frac"] = st.get("flange_contact_fraction")
    return out


def summary(runs: dict) -> dict:
    """Per law and key: mean, std, min, max over the ok runs; the mean difference
    (tabulated − direct) with its Welch standard error."""
    out = {}
    for law, rows in runs.items():
        ok = [r for r in rows if r["status"] == "ok"]
        out[law] = {k: {"mean": float(np.mean([r[k] for r in ok])),
                        "std": float(np.std([r[k] for r in ok], ddof=1)) if len(ok) > 1
                        else float("nan"),
                        "min": float(np.min([r[k] for r in ok])),
                        "max": float(np.max([r[k] for r in ok])), "n": len(ok)}
                    for k in KEYS}
    d, t = out["direct"], out["tabulated"]
    out["difference"] = {k: {"mean": t[k]["mean"] - d[k]["mean"],
                             "rel_pct": 100 * (t[k]["mean"] - d[k]["mean"]) / d[k]["mean"],
                             "se": math.sqrt(t[k]["std"] ** 2 / t[k]["n"]
                                             + d[k]["std"] ** 2 / d[k]["n"])}
                         for k in KEYS}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=200.0, metavar="KMH")
    ap.add_argument("--wheel-condition", default="new-s1002")
    ap.add_argument("--track-scale", type=float, default=0.25)
    ap.add_argument("--length", type=float, default=4000.0, metavar="M")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--factors", default=None,
                    help="comma-separated relative changes f of G (G × (1 + f))")
    ap.add_argument("--laws", default="direct,tabulated",
                    help="which laws run (default both; one of them to add runs to an "
                         "earlier ensemble of the other)")
    ap.add_argument("--json", default=None, metavar="FILE")
    args = ap.parse_args(argv)
    from mbs.creep import G_STEEL
    factors = (DEFAULT_FACTORS if args.factors is None
               else tuple(float(v) for v in args.factors.split(",")))
    wc = None if args.wheel_condition in ("", "none", "design") else args.wheel_condition
    runs = {"direct": [], "tabulated": []}
    print("| G factor − 1 | law | ISO 2631 p1 | p2 [m/s²] | shift r.m.s. [mm] | "
          "flange fraction | wall [s] |\n| --- | --- | --- | --- | --- | --- | --- |",
          flush=True)
    for f in factors:
        for law, opts in (("direct", "tabulated=false"), ("tabulated", "tabulated=true")):
            if law not in args.laws.split(","):
                continue
            r = one_run(args.speed, opts, G_STEEL * (1.0 + f), wc, args.track_scale,
                        args.length, args.seed)
            r["factor"] = f
            runs[law].append(r)
            if r["status"] == "ok":
                print(f"| {f:+.1e} | {law} | {r['iso_p1']:.5f} | {r['iso_p2']:.5f} | "
                      f"{r['shift_rms_mm']:.3f} | {r['flange_frac']:.4f} | "
                      f"{r['wall_s']:.1f} |", flush=True)
            else:
                print(f"| {f:+.1e} | {law} | {r['status']} | | | | {r['wall_s']:.1f} |",
                      flush=True)
    if not (runs["direct"] and runs["tabulated"]):
        if args.json:
            Path(args.json).write_text(json.dumps({"runs": runs, "args": vars(args)},
                                                  indent=1))
        return
    s = summary(runs)
    print("\n| law | n | " + " | ".join(f"{k}: mean ± std (min–max)" for k in KEYS)
          + " |\n| --- | --- |" + " --- |" * len(KEYS))
    for law in ("direct", "tabulated"):
        print(f"| {law} | {s[law][KEYS[0]]['n']} | " + " | ".join(
            f"{s[law][k]['mean']:.4f} ± {s[law][k]['std']:.4f} ({s[law][k]['min']:.4f}–"
            f"{s[law][k]['max']:.4f})" for k in KEYS) + " |")
    print("| tabulated − direct | | " + " | ".join(
        f"{s['difference'][k]['rel_pct']:+.2f} % (± {100 * s['difference'][k]['se'] / s['direct'][k]['mean']:.2f} % s.e.)"
        for k in KEYS) + " |")
    if args.json:
        Path(args.json).write_text(json.dumps({"runs": runs, "summary": s,
                                               "args": vars(args)}, indent=1))


if __name__ == "__main__":
    main()
