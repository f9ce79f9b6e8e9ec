"""The contact states a comfort run visits, and the tabulated FASTSIM against the direct
one on exactly those states.

One comfort run (``validation.comfort.runs.comfort_run``; the campaign's case reading,
``validation.campaign.adapters.case_inputs``, so ``--wheel-condition`` applies as in
``railval comfort``) with the law of ``--record-with`` (default the direct FASTSIM); the
wheel/rail contact of every wheelset is re-evaluated at every output sample (the run's
own post-processing, ``mbs.results``) and each slot in contact is recorded: ξx, ξy, φ,
N, a, b, Kalker's coefficients, μ, which slot (tread / flange), side and wheelset. On
those states the forces of the two laws are compared through the kernel's dispatch
(``mbs.contact_kernel.law_forces``), and each state is placed in the table
(``mbs.creep.fastsim_table._locate``: certified cell, marked cell → direct, r outside
the table → direct), with its normalised creepages (u_x, u_y, k, r), magnitude m and
spin elevation e.

Printed: per slot and per place in the table the count and the errors (ΔFx, ΔFy as
fractions of μN, ΔMz of μN sqrt(ab): max, 99 %, mean, and the signed mean of
ΔF·F̂ — the error along the direct force, negative where the table's force is smaller);
the errors by bands of the spin elevation and of the magnitude; and, per slot, the
regression gain of the wheelsets' summed lateral creep-force error on the summed lateral
creep force (ΔFy ≈ β Fy over the run: a one-signed bias of the law shows as β ≠ 0).

    PYTHONPATH=$PWD python benchmarks/creep_table_states.py --speed 200 \
        --wheel-condition new-s1002 --track-scale 0.25 --length 4000 [--npz FILE]
    PYTHONPATH=$PWD python benchmarks/creep_table_states.py --load FILE   # re-analyse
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
sys.path.insert(0, str(Path(__file__).resolve().parent))

KMH = 1 / 3.6
#: the recorded columns of a state
COLUMNS = ("xi_x", "xi_y", "phi", "N", "a", "b", "c11", "c22", "c23", "c33", "mu", "V",
           "slot", "side", "wheelset", "t", "fx_run", "fy_run")


def record_states(speed_kmh: float, wheel_condition: str | None, track_scale: float,
                  length_m: float, seed: int = 1, vehicle: str = "car",
                  creep_options: str = "tabulated=false", mu: float | None = None,
                  design: str = "original"):
    """(states (n, len(COLUMNS)), run info): the comfort run and its recorded slots."""
    import mbs.contact_kernel as ck
    import mbs.wheel_rail as wr
    from validation.campaign.adapters import case_inputs
    from validation.comfort.runs import comfort_run

    options = {"track": "erri-low", "track_scale": track_scale, "length_m": length_m,
               "seed": seed, "vehicle": vehicle, "wheel": "new",
               "components": "alignment,cross_level", "speed_kmh": speed_kmh,
               "direction": "mc-leading", "wheel_condition": wheel_condition,
               "creep_options": creep_options, "mu": mu}
    case = {"case_id": "states", "kind": "comfort", "design_source": design,
            "options": {k: v for k, v in options.items() if v is not None}}
    dsg, o = case_inputs(case)
    rows = []
    original = wr.WheelRailContacts.evaluate

    def evaluate(self, w, V, Omega, dOmega, pos, rot, vel, omega, x, fx_extra=0.0,
                 sign=1.0):
        out = original(self, w, V, Omega, dOmega, pos, rot, vel, omega, x, fx_extra, sign)
        det = self._det[w]
        for s in range(2):
            for k in range(2):
                d = det[s, k]
                if d[7] == 1.0 and d[0] > 0.0:
                    rows.append((d[3], d[4], d[5], d[0], d[ck.D_A], d[ck.D_B],
                                 d[ck.D_C11], d[ck.D_C22], d[ck.D_C23], d[ck.D_C33],
                                 self.mu, V, k, s, w, x / V, d[ck.D_FX], d[ck.D_FY]))
        return out

    wr.WheelRailContacts.evaluate = evaluate
    t0 = time.perf_counter()
    try:
        run = comfort_run(dsg, o.speed_m_s, o.direction, o.settings())
    finally:
        wr.WheelRailContacts.evaluate = original
    info = {"status": run.status, "wall_s": time.perf_counter() - t0,
            "indices": {f"{r['car']}_{r['point']}": r.get("iso2631_lateral_ms2")
                        for r in run.records},
            "options": options}
    return np.array(rows, dtype=float), info


def _place_loop():
    import numba

    from mbs.creep.fastsim import fastsim_flexibilities
    from mbs.creep.fastsim_table import _locate

    @numba.njit
    def place(x, G, table, out):
        for i in range(x.shape[0]):
            L1, L2, L3 = fastsim_flexibilities(x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4],
                                               x[i, 5], x[i, 6], x[i, 7], x[i, 8], x[i, 10],
                                               G, False)
            where, cell, st = _locate(table, x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4],
                                      x[i, 5], L1, L2, L3, x[i, 10])
            ux, uy, k, r, m, s1, s2 = st
            out[i, 0] = where
            out[i, 1] = ux
            out[i, 2] = uy
            out[i, 3] = k
            out[i, 4] = r
            out[i, 5] = m
            out[i, 6] = math.atan2(k, math.sqrt(ux * ux + (uy / r) ** 2))
    return place


def analyse(x: np.ndarray, options: dict | None = None) -> dict:
    """The comparison (module docstring) on the recorded states ``x``; prints it."""
    from creep_table_accuracy import law_forces
    from mbs.creep import kernel_law
    options = options or {}
    direct = law_forces(x, tabulated=False, **options)
    table = law_forces(x, tabulated=True, **options)
    k = kernel_law("fastsim", tabulated=True, **options)
    place = np.empty((x.shape[0], 7))
    _place_loop()(x, k.G, k.data, place)
    fmax = x[:, 10] * x[:, 3]
    dfx = (table[:, 0] - direct[:, 0]) / fmax
    dfy = (table[:, 1] - direct[:, 1]) / fmax
    dmz = (table[:, 2] - direct[:, 2]) / (fmax * np.sqrt(x[:, 4] * x[:, 5]))
    ef = np.hypot(dfx, dfy)
    fd = np.hypot(direct[:, 0], direct[:, 1])
    along = np.where(fd > 0, (dfx * direct[:, 0] + dfy * direct[:, 1]) / np.where(fd > 0, fd, 1),
                     0.0)
    slot = x[:, 12].astype(int)
    where = place[:, 0].astype(int)
    e = place[:, 6]
    m = place[:, 5]
    res = {"n": int(x.shape[0])}

    def line(name, sel):
        if not sel.any():
            return
        q = lambda v: float(np.quantile(v[sel], 0.99))
        row = {"n": int(sel.sum()), "share": float(sel.mean()),
               "dF_max": float(ef[sel].max()), "dF_p99": q(ef), "dF_mean": float(ef[sel].mean()),
               "dFy_mean": float(dfy[sel].mean()), "along_mean": float(along[sel].mean()),
               "dMz_max": float(np.abs(dmz[sel]).max()), "dMz_mean": float(dmz[sel].mean()),
               "F_over_muN_mean": float((fd / fmax)[sel].mean())}
        res[name] = row
        print(f"| {name} | {row['n']} ({100 * row['share']:.1f} %) | "
              f"{100 * row['dF_max']:.3f} | {100 * row['dF_p99']:.3f} | "
              f"{100 * row['dF_mean']:.4f} | {100 * row['along_mean']:+.4f} | "
              f"{100 * row['dFy_mean']:+.4f} | {100 * row['dMz_max']:.3f} | "
              f"{100 * row['dMz_mean']:+.4f} | {row['F_over_muN_mean']:.3f} |")

    print("| states | n (share) | max ΔF [% μN] | 99 % | mean | mean ΔF along F | "
          "mean ΔFy | max ΔMz [% μN√ab] | mean ΔMz | mean |F|/μN |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    names = {0: "certified cell", 1: "direct (marked cell or r outside)", 2: "NaN"}
    line("all", np.ones_like(slot, dtype=bool))
    for s, sname in ((0, "tread"), (1, "flange")):
        line(sname, slot == s)
        for w in (0, 1):
            line(f"{sname}, {names[w]}", (slot == s) & (where == w))
    rin = (place[:, 4] >= 0.08) & (place[:, 4] <= 30.0)
    line("r outside the table", ~rin)
    for s, sname in ((0, "tread"), (1, "flange")):
        sel = (slot == s) & (where == 0)
        for lo, hi in ((0, 0.25), (0.25, 0.5), (0.5, 0.75), (0.75, 1.0 + 1e-9)):
            band = sel & (np.abs(e) >= lo * math.pi / 2) & (np.abs(e) < hi * math.pi / 2)
            line(f"{sname} table, |e|/(π/2) in [{lo}, {hi})", band)
        for lo, hi in ((0, 0.1), (0.1, 0.5), (0.5, 2.0), (2.0, 10.0), (10.0, 1e300)):
            line(f"{sname} table, m in [{lo}, {hi})", sel & (m >= lo) & (m < hi))
    # normalised ranges per slot
    for s, sname in ((0, "tread"), (1, "flange")):
        sel = slot == s
        if sel.any():
            pr = {c: [float(np.quantile(place[sel, j], p)) for p in (0.01, 0.5, 0.99)]
                  for j, c in ((1, "u_x"), (2, "u_y"), (3, "k"), (4, "r"), (5, "m"), (6, "e"))}
            res[f"{sname}_ranges"] = pr
            print(f"{sname}: quantiles 1 / 50 / 99 %: " + "; ".join(
                f"{c} {v[0]:.3g} / {v[1]:.3g} / {v[2]:.3g}" for c, v in pr.items()))
    # the one-signed bias the dynamics sees: per sample time and slot type, the sums of
    # the lateral creep force over the wheelsets (left and right kept with their signs)
    t = x[:, 15]
    for s, sname in ((0, "tread"), (1, "flange")):
        sel = slot == s
        if not sel.any():
            continue
        keys, inv = np.unique(np.round(t[sel] * 1e6).astype(np.int64), return_inverse=True)
        fy = np.bincount(inv, direct[sel, 1], keys.size)
        dy = np.bincount(inv, table[sel, 1] - direct[sel, 1], keys.size)
        fx = np.bincount(inv, direct[sel, 0], keys.size)
        dx = np.bincount(inv, table[sel, 0] - direct[sel, 0], keys.size)
        by = float(np.dot(dy, fy) / np.dot(fy, fy)) if np.dot(fy, fy) > 0 else float("nan")
        bx = float(np.dot(dx, fx) / np.dot(fx, fx)) if np.dot(fx, fx) > 0 else float("nan")
        res[f"{sname}_gain_fy"] = by
        res[f"{sname}_gain_fx"] = bx
        print(f"{sname}: ΔΣFy ≈ {100 * by:+.3f} % ΣFy, ΔΣFx ≈ {100 * bx:+.3f} % ΣFx "
              f"(regression over {keys.size} sample times); rms ΣFy {np.sqrt(np.mean(fy**2)):.1f} N, "
              f"rms ΔΣFy {np.sqrt(np.mean(dy**2)):.2f} N")
    # the local slopes (the creep coefficients the dynamics sees about each state): the
    # forces' change under a step of 1e-3 of the saturation creepage in ξx, ξy, φ, as
    # fractions of μN per that step, table against direct
    from mbs.creep import G_STEEL
    ab = x[:, 4] * x[:, 5]
    steps = (1e-3 * fmax / (G_STEEL * ab * x[:, 6]), 1e-3 * fmax / (G_STEEL * ab * x[:, 7]),
             1e-3 * fmax / (G_STEEL * ab ** 1.5 * x[:, 8]))
    for j, cname in ((0, "ξx"), (1, "ξy"), (2, "φ")):
        xp = x.copy()
        xp[:, j] += steps[j]
        dd = (law_forces(xp, tabulated=False, **options) - direct) / fmax[:, None]
        dt = (law_forces(xp, tabulated=True, **options) - table) / fmax[:, None]
        for s, sname in ((0, "tread"), (1, "flange")):
            sel = slot == s
            if not sel.any():
                continue
            for i, fname in ((0, "Fx"), (1, "Fy")):
                num = float(np.sum(dt[sel, i] * dd[sel, i]))
                den = float(np.sum(dd[sel, i] ** 2))
                if den <= 1e-30:
                    continue
                gain = num / den - 1.0
                rel = np.abs(dt[sel, i] - dd[sel, i]) / np.maximum(np.abs(dd[sel, i]), 1e-12)
                res[f"slope_{sname}_d{fname}_d{cname}"] = {
                    "gain": gain, "rel_p50": float(np.median(rel)),
                    "rel_p90": float(np.quantile(rel, 0.9)),
                    "mean_direct": float(np.mean(dd[sel, i])),
                    "mean_table": float(np.mean(dt[sel, i]))}
                print(f"{sname}: slope ∂{fname}/∂{cname}: table/direct − 1 (least squares) "
                      f"{100 * gain:+.2f} %, |relative error| median {100 * np.median(rel):.2f} %, "
                      f"90 % {100 * np.quantile(rel, 0.9):.2f} %; mean slope direct "
                      f"{np.mean(dd[sel, i]):+.3e}, table {np.mean(dt[sel, i]):+.3e} (μN per step)")
    res["worst_state"] = x[int(np.argmax(ef))].tolist()
    res["worst_place"] = place[int(np.argmax(ef))].tolist()
    print("worst state:", json.dumps(res["worst_state"]), "normalised (where, u_x, u_y, k, r, "
          "m, e):", json.dumps(res["worst_place"]))
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=200.0, metavar="KMH")
    ap.add_argument("--wheel-condition", default="new-s1002")
    ap.add_argument("--track-scale", type=float, default=0.25)
    ap.add_argument("--length", type=float, default=4000.0, metavar="M")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--mu", type=float, default=None)
    ap.add_argument("--record-with", default="tabulated=false", metavar="OPTIONS",
                    help="the creep options of the recording run (default the direct law)")
    ap.add_argument("--npz", default=None, help="save the recorded states here")
    ap.add_argument("--load", default=None, help="analyse saved states (no run)")
    ap.add_argument("--json", default=None, help="write the figures")
    args = ap.parse_args(argv)
    if args.load:
        x = np.load(args.load)["states"]
        info = {}
    else:
        wc = None if args.wheel_condition in ("", "none", "design") else args.wheel_condition
        x, info = record_states(args.speed, wc, args.track_scale, args.length, args.seed,
                                creep_options=args.record_with, mu=args.mu)
        print(f"run: {json.dumps(info)}; {x.shape[0]} slot states recorded", flush=True)
        if args.npz:
            np.savez_compressed(args.npz, states=x, columns=np.array(COLUMNS))
    res = analyse(x)
    res["run"] = info
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
