"""The campaign's ``critical_speed`` analysis: the nonlinear critical speed of one design
on one wheel by one method (:mod:`validation.stability.methods`).

Options (``validation.campaign.registry``): ``wheel``, ``method`` (``ramp`` | ``rampdown`` |
``bifurcation``), ``vehicle``, ``speed_min_kmh``/``speed_max_kmh`` (the bracket; None:
the wheel's default, 300–550 km/h worn), ``tolerance_kmh`` (ramp bisection),
``speeds_kmh`` (bifurcation; None: 7 speeds over the bracket), ``rampdown_search_max_kmh``
and ``rampdown_end_kmh`` (ramp-down: top of the coarse search for the hunting state it
starts from, and the end of the deceleration; None: the bracket's ends),
``amplitude_floor_mm`` (the limit-cycle amplitude floor; None: the analysis default
0.1 mm), ``en14363_speed_max_kmh`` (ramp: top of the EN 14363 search; None: the bracket
top), ``time_step_s``, ``creep_law`` / ``creep_options`` / ``mu`` (None: the design's,
else the default law; :func:`creep_settings`). Everything else is the analysis default
(10 mm / 20 m ramp, 2 s settle, 20 s record).

Metrics: ``critical_speed_kmh`` (the limit-cycle onset; left out, with the reason in
``info``, when the method found none) and its ``hunting_frequency_hz``,
``en14363_critical_speed_kmh`` (the EN 14363 instability speed by the method's runs),
``hopf_critical_speed_kmh`` with ``hopf_frequency_hz`` and ``hopf_energy_share_carbody``
/ ``_bogie`` / ``_wheelset`` (the linearised exudyn model, all frequencies),
``linear_critical_speed_kmh`` (the 17-DOF model of the same design and wheel),
``en14363_sum_y_ratio`` and ``en14363_bogie_frame_ratio`` (sliding r.m.s. over its
limit: for the ramp-down and the bifurcation diagram the largest among their runs, which
are fixed by the options; for the ramp method that of the run that decides the
limit-cycle result — the run at the critical speed, or the bracket end that puts it
outside — because the set of speeds a search runs depends on how it searches, and the
largest ratio among them with it; :func:`ramp_ratio_run`), and for the ramp-down
``rate_sensitivity_kmh``. ``info["criteria"]``: every criterion with its definition,
what fired and why a speed is missing. Arrays: per run ``speed_kmh``, ``amplitude_mm``
(None for runs a safeguard stopped), ``unstable`` (1/0); for the bifurcation also per
branch; for the ramp-down the envelope per rate. ``info``: the whole result (every run)
in edge units.
"""

from __future__ import annotations

from railval.units import KMH
from validation.paper import format_paper_value, paper_figures, paper_summary
from validation.stability import methods  # noqa: F401  (the analysis this adapter runs)

#: the paper's nonlinear worn-wheel critical speeds (VI-Rail), ranges [km/h] per design
#: (validation/data/paper_figures.toml)
PAPER_KMH = paper_figures("critical_speed_kmh")


def creep_used(design, settings) -> dict:
    """The law a case ran with after precedence (settings > design > default), for the
    report: ``{"law", "options", "origin"}``."""
    return settings.resolved_creep(design).as_dict()


def run(case: dict) -> dict:
    from validation.campaign.adapters import case_inputs
    from validation.stability.methods import critical_speed

    design, st = case_inputs(case)
    method = st.method
    res = critical_speed(design, st)
    wheel = None
    if st.wheel_condition is not None:        # what the named wheel is (the ranking's λe)
        from mbs.params import wheel_condition_properties
        props = wheel_condition_properties(design, None, st.wheel)
        wheel = {"name": st.wheel_condition, "lambda_e_3mm": props["lambda_e_3mm"],
                 "flange_clearance_mm": 1e3 * props["flange_clearance_m"]}
    js = res.to_json()
    metrics, info = {}, {"result": {k: v for k, v in js.items() if k != "provenance"},
                         "creep_law": creep_used(design, st), "wheel_condition": wheel}
    if js["critical_speed_kmh"] is not None:
        metrics["critical_speed_kmh"] = js["critical_speed_kmh"]
    else:
        info["critical_speed_kmh"] = "not found: " + js["note"]
    if js["linear_critical_speed_kmh"] is not None:
        metrics["linear_critical_speed_kmh"] = js["linear_critical_speed_kmh"]
    crit = js["critical_speeds"]
    info["criteria"] = crit
    for name, key in (("en14363", "en14363_critical_speed_kmh"),
                      ("hopf_linearised", "hopf_critical_speed_kmh")):
        c = crit.get(name) or {}
        if c.get("speed_kmh") is not None:
            metrics[key] = c["speed_kmh"]
        else:
            info[key] = "not found: " + c.get("note", "")
    if js.get("hunting_frequency_hz") is not None:
        metrics["hunting_frequency_hz"] = js["hunting_frequency_hz"]
    hopf = crit.get("hopf_linearised") or {}
    if hopf.get("frequency_hz") is not None:
        metrics["hopf_frequency_hz"] = hopf["frequency_hz"]
        for body, share in hopf["detail"]["energy_share"].items():
            metrics[f"hopf_energy_share_{body}"] = share
    if js.get("rate_sensitivity_kmh") is not None:
        metrics["rate_sensitivity_kmh"] = js["rate_sensitivity_kmh"]
    decisive = ramp_ratio_run(res) if method == "ramp" else None
    for key, name in (("sum_y", "en14363_sum_y_ratio"),
                      ("bogie_frame", "en14363_bogie_frame_ratio")):
        ratios = [getattr(r, key)["ratio"] for r in res.runs
                  if getattr(r, key) and "ratio" in getattr(r, key)]
        if decisive is not None:
            metrics[name] = getattr(decisive, key)["ratio"]
        elif ratios and method != "ramp":
            metrics[name] = max(ratios)
    if decisive is not None:
        info["en14363_ratios_run_kmh"] = decisive.speed_m_s / KMH
    arrays = {}
    if method == "rampdown":
        for r in res.runs:
            arrays[f"envelope_speed_kmh.{r.rate_m_s2:g}"] = (r.envelope_speed_m_s / KMH).tolist()
            arrays[f"envelope_mm.{r.rate_m_s2:g}"] = (r.envelope_m * 1e3).tolist()
    else:
        runs = sorted(res.runs, key=lambda r: (r.branch, r.speed_m_s))
        arrays["speed_kmh"] = [r.speed_m_s / KMH for r in runs]
        arrays["amplitude_mm"] = [None if r.amplitude_m is None else r.amplitude_m * 1e3
                                  for r in runs]
        arrays["unstable"] = [1.0 if r.unstable else 0.0 for r in runs]
        for branch in sorted({r.branch for r in runs if r.branch}):
            sel = [r for r in runs if r.branch == branch]
            arrays[f"speed_kmh.{branch}"] = [r.speed_m_s / KMH for r in sel]
            arrays[f"limit_cycle_amplitude_mm.{branch}"] = [
                None if r.amplitude_m is None else (r.amplitude_m * 1e3 if r.unstable else 0.0)
                for r in sel]
    return {"metrics": metrics, "arrays": arrays, "info": info,
            "provenance": dict(res.provenance, method=method)}


def ramp_ratio_run(res):
    """The run of a ramp-method result whose EN 14363 ratios are its metrics: the run at
    the limit-cycle critical speed (or, when the critical speed lies outside the bracket,
    at the end that says so), else the finished run with ratios nearest in speed to it;
    None if no run has ratios."""
    lc = res.criteria.get("limit_cycle")
    if lc is None:
        return None
    target = lc.speed_m_s
    if target is None and lc.bracket_m_s is not None:
        target = lc.bracket_m_s[1] if lc.bracket_m_s[0] is None else lc.bracket_m_s[0]
    have = [r for r in res.runs if r.status == "ok" and (r.sum_y or {}).get("ratio")
            is not None and (r.bogie_frame or {}).get("ratio") is not None]
    if target is None or not have:
        return None
    return min(have, key=lambda r: (abs(r.speed_m_s - target), r.speed_m_s))


def law_label(case: dict, result: dict) -> str:
    """The creep law of a case for the tables: the law it ran with (its options if set)."""
    used = (result.get("info") or {}).get("creep_law") or {}
    law = used.get("law") or case["options"].get("creep_law") or "default"
    opts = case["options"].get("creep_options")
    return f"{law} ({opts})" if opts else law


def by_law(summary, designs):
    """Critical speed [km/h] per design (rows) and creep law (columns), one table per
    method; None when the records hold a single law."""
    if summary.empty or summary["creep law"].nunique() < 2:
        return None
    t = summary.pivot_table(index=["design", "wheel", "method"], columns="creep law",
                            values="critical speed [km/h]", aggfunc="first")
    t = t.reset_index()
    t.columns.name = None
    order = {d: i for i, d in enumerate(designs)}
    return t.sort_values("design", key=lambda c: c.map(order)).reset_index(drop=True)


def by_design(summary, designs):
    """One row per design: the linear critical speed, the nonlinear one of each method
    that ran (and its difference from the linear one in %), and the paper's values (with
    several creep laws: the default law's rows)."""
    import pandas as pd

    from mbs.creep import DEFAULT_LAW
    from validation.campaign.adapters.linear import PAPER as PAPER_LINEAR
    if summary.empty:
        return summary
    if "creep law" in summary and summary["creep law"].nunique() > 1:
        # several laws: this table holds the default law's (the others: by_creep_law)
        laws = list(summary["creep law"])
        keep = DEFAULT_LAW if DEFAULT_LAW in laws else laws[0]
        summary = summary[summary["creep law"] == keep]
    methods = [m for m in ("ramp", "rampdown", "bifurcation") if m in set(summary["method"])]
    rows = []
    for design in [d for d in designs if d in set(summary["design"])]:
        sub = summary[summary["design"] == design]
        lin = sub["linear [km/h]"].dropna()
        lin = float(lin.iloc[0]) if len(lin) else None
        hopf = sub["Hopf exudyn [km/h]"].dropna() if "Hopf exudyn [km/h]" in sub else []
        row = {"design": design, "wheel": sub["wheel"].iloc[0], "linear 17-DOF [km/h]": lin,
               "Hopf exudyn [km/h]": float(hopf.iloc[0]) if len(hopf) else None}
        for m in methods:
            v = sub.loc[sub["method"] == m, "critical speed [km/h]"]
            v = float(v.iloc[0]) if len(v) and v.iloc[0] is not None and v.iloc[0] == v.iloc[0] \
                else None
            row[f"{m} [km/h]"] = v
            row[f"{m} vs linear [%]"] = (None if v is None or not lin
                                         else 100.0 * (v - lin) / lin)
        en = sub.loc[sub["method"] == "ramp", "EN 14363 [km/h]"].dropna() \
            if "EN 14363 [km/h]" in sub else []
        row["EN 14363 (ramp) [km/h]"] = float(en.iloc[0]) if len(en) else None
        paper = PAPER_KMH.get(design)
        row["paper linear [km/h]"] = PAPER_LINEAR.get(design, {}).get("critical_speed_kmh")
        row["paper VI-Rail [km/h]"] = format_paper_value(paper) if paper else ""
        rows.append(row)
    return pd.DataFrame(rows)


def criteria_row(design: str, method: str, criteria: dict) -> dict:
    """One row of the table of critical speeds by criterion: each criterion's speed, and
    what decided it (hunting frequency and amplitude floor; the EN 14363 criterion that
    fired; the Hopf mode's frequency and kinetic-energy shares), from the JSON
    ``critical_speeds`` of a result."""
    def c(name):
        return criteria.get(name) or {}

    lc, en, hopf = c("limit_cycle"), c("en14363"), c("hopf_linearised")
    shares = (hopf.get("detail") or {}).get("energy_share") or {}
    en_bracket = en.get("bracket_kmh") or [None, None]
    return {
        "design": design, "method": method,
        "limit cycle [km/h]": lc.get("speed_kmh"),
        "hunting f [Hz]": lc.get("frequency_hz"),
        "floor [mm]": (lc.get("detail") or {}).get("amplitude_floor_mm"),
        "EN 14363 [km/h]": en.get("speed_kmh"),
        "EN 14363 fired": en.get("fired") or (
            f"not exceeded up to {en_bracket[0]:.0f} km/h"
            if en.get("speed_kmh") is None and en_bracket[0] is not None else ""),
        "Hopf exudyn [km/h]": hopf.get("speed_kmh"),
        "Hopf f [Hz]": hopf.get("frequency_hz"),
        "Hopf energy carbody/bogie/wheelsets": (
            f"{shares['carbody']:.2f}/{shares['bogie']:.2f}/{shares['wheelset']:.2f}"
            if shares else ""),
        "17-DOF linear [km/h]": c("linear_17dof").get("speed_kmh")}


def runs_rows(design: str, method: str, runs: list) -> list:
    """One row per run of a critical-speed search (JSON ``runs`` of a result): its speed
    (or ramp-down rate), branch, verdict, amplitude, frequency and EN 14363 ΣY ratio — or,
    for a run a safeguard stopped, its status and why, and no numbers."""
    out = []
    for r in runs:
        row = {"design": design, "method": method, "branch": r.get("branch") or "",
               "speed [km/h]": r.get("speed_kmh"), "rate [m/s²]": r.get("rate_m_s2")}
        if r.get("status", "ok") != "ok":
            row.update({"verdict": r["status"], "note": r.get("reason", "")})
        elif "vanishing_speed_kmh" in r:
            v = r["vanishing_speed_kmh"]
            row.update({"verdict": "ramp-down", "vanishing speed [km/h]": v,
                        "note": "" if v is not None else r.get("reason", "")})
        else:
            sy = r.get("en14363_sum_y") or {}
            row.update({"verdict": r.get("verdict"), "amplitude [mm]": r.get("amplitude_mm"),
                        "frequency [Hz]": r.get("frequency_hz"),
                        "ΣY r.m.s./limit": sy.get("ratio") if "max_rms" in sy else None})
        out.append(row)
    return out


def report(records: list, ctx):
    """The critical speeds beside the linear ones and the paper's ranges, the critical
    speeds by design, method and criterion, and the runs of each method against speed
    (one panel per design)."""
    import pandas as pd

    from validation.campaign.registry import ReportSection
    from validation.report.plots import facet_plot

    rows, panels, crit_rows, run_rows = [], {}, [], []
    for rec in records:
        case, res = rec["case"], rec["result"]
        if res.get("status") != "ok":
            continue
        m, arr = res["metrics"], res.get("arrays", {})
        method = case["axes"].get("method", case["options"].get("method"))
        run_rows += runs_rows(case["design"], method,
                              ((res.get("info") or {}).get("result") or {}).get("runs", []))
        criteria = (res.get("info") or {}).get("criteria")
        if criteria:
            crit_rows.append(criteria_row(case["design"], method, criteria))
        paper = PAPER_KMH.get(case["design"])
        rows.append({"design": case["design"], "wheel": case["options"].get("wheel"),
                     "method": method, "creep law": law_label(case, res),
                     "critical speed [km/h]": m.get("critical_speed_kmh"),
                     "EN 14363 [km/h]": m.get("en14363_critical_speed_kmh"),
                     "Hopf exudyn [km/h]": m.get("hopf_critical_speed_kmh"),
                     "linear [km/h]": m.get("linear_critical_speed_kmh"),
                     "paper (VI-Rail) [km/h]": format_paper_value(paper) if paper else "",
                     "ΣY r.m.s./limit": m.get("en14363_sum_y_ratio"),
                     "bogie acc. r.m.s./limit": m.get("en14363_bogie_frame_ratio")})
        curves = panels.setdefault(f"{case['design']}", [])
        if method == "rampdown":
            for k in sorted(a for a in arr if a.startswith("envelope_mm.")):
                rate = k.split(".", 1)[1]
                curves.append({"x": arr[f"envelope_speed_kmh.{rate}"], "y": arr[k],
                               "label": f"ramp-down {rate} m/s²"})
        elif method == "bifurcation":
            for k in sorted(a for a in arr if a.startswith("limit_cycle_amplitude_mm.")):
                branch = k.split(".", 1)[1]
                curves.append({"x": arr[f"speed_kmh.{branch}"], "y": arr[k], "style": "o-",
                               "label": f"bifurcation {branch}"})
        elif "speed_kmh" in arr:
            curves.append({"x": arr["speed_kmh"], "y": arr["amplitude_mm"], "style": "o",
                           "label": "ramp runs (amplitude)"})
    summary = pd.DataFrame(rows)
    order = {d: i for i, d in enumerate(ctx.designs)}
    methods = {"ramp": 0, "rampdown": 1, "bifurcation": 2}
    by_criterion = pd.DataFrame(sorted(crit_rows, key=lambda r: (
        order.get(r["design"], len(order)), methods.get(r["method"], 3))))
    tables = {"by_design": by_design(summary, ctx.designs), "by_criterion": by_criterion,
              "summary": summary, "runs": pd.DataFrame(run_rows)}
    laws = by_law(summary, ctx.designs)
    if laws is not None:
        tables["by_creep_law"] = laws
    plots = []
    if any(panels.values()):
        plots.append(facet_plot(ctx.plot_path("runs"), panels, "speed [km/h]",
                                "leading-wheelset amplitude [mm]",
                                title="nonlinear critical speed: runs by method"))
    conicity = conicity_section(records, ctx)
    main = ReportSection(
        title="Nonlinear critical speed (exudyn car, lateral ramp)",
        tables=tables,
        plots=plots, key=("by_design",),          # beside the linear and the paper's
        text="Critical speed by the ramp method with bisection, by the speed ramp-down from "
             "hunting and from the bifurcation diagram, beside the linear critical speed "
             "of the same design and wheel and the paper's VI-Rail ranges ("
             + paper_summary("critical_speed_kmh", unit="km/h") + "). by_criterion: "
             "each design and "
             "method by every criterion — the limit-cycle onset (leading wheelset, with "
             "its amplitude floor and hunting frequency), the EN 14363 instability speed "
             "(ΣY or bogie-frame r.m.s. above its limit, the criterion that fired), the "
             "Hopf speed of the exudyn model linearised about centred running (all "
             "frequencies; the limiting mode's frequency and kinetic-energy shares) and "
             "the 17-DOF linear critical speed.")
    return main if conicity is None else [conicity, main]


def conicity_section(records: list, ctx):
    """The worn-wheel critical speed against conicity (regime map, figure (b)) when the
    records run named wheel conditions (``wheel_condition``): each design's nonlinear
    critical speed beside its 17-DOF one on each condition's own table, the linear curve
    with λe and ε of the worn stand-in scaled, the ranking against the reference and
    whether the linear ranking holds; None when the records run one wheel."""
    from validation.campaign.registry import ReportSection
    from validation.comfort import conicity_map as cm
    from validation.report.regime_map_plots import plot_critical_speed_conicity

    cases = cm.conicity_cases(records)
    if len({c["condition"] for c in cases}) < 2:
        return None
    designs = [d for d in ctx.designs if any(c["design"] == d for c in cases)]
    table = cm.ranking_table(cases, reference=ctx.reference_design)
    curves = cm.linear_conicity_curves(designs)
    plot = plot_critical_speed_conicity(cases, curves, ctx.plot_path("conicity"))
    others = [d for d in designs if d != ctx.reference_design]
    return ReportSection(
        title="Worn-wheel critical speed against conicity (the regime map)",
        tables={"ranking": table}, plots=[plot], key=("ranking", "conicity"),
        text=" ".join(cm.ranking_lines(table, others)))
