"""Nonlinear critical speed of a design on the exudyn model, by the criteria an engineer
recognises.

Every result states each critical speed with its criterion (``CriticalSpeedResult.criteria``,
JSON ``critical_speeds``; :class:`CriterionSpeed`):

* ``limit_cycle`` — the limit-cycle onset (the method's own result, ``critical_speed_m_s``):
  the lowest speed at which the leading wheelset holds a sustained oscillation of at least
  the amplitude floor (below), with its hunting frequency;
* ``en14363`` — the EN 14363 instability speed: the lowest speed at which the EN 14363
  running-stability limits are exceeded on a run (100 m sliding r.m.s., band f0 ± 2 Hz, of
  ΣY of the leading wheelset against ½(10 + P0/3) kN, or of the leading bogie frame's
  lateral acceleration against ½(12 − m⁺/5) m/s²; :mod:`validation.stability.en14363`), with the
  criterion that fired. A run a safeguard stopped (derailed, diverged) counts as exceeded.
  Ramp method: a second bisection with the same runs as the first (``search``), started
  from the bracket they leave (``seed_bracket``; else from the whole bracket narrowed by
  them), up to ``en14363_speed_max_m_s`` (default: the bracket top);
  bifurcation: the lowest grid speed that exceeds; ramp-down: the lowest speed of a
  100 m window of the slowest deceleration whose r.m.s. exceeds the limit;
* ``hopf_linearised`` — the Hopf speed of the exudyn model linearised about centred running
  over all frequencies, Kalker's linear creep (:func:`mbs.linearize.hopf_speed`: grid and
  Brent root of the largest real part), with the limiting mode's frequency and its kinetic
  energy shares in carbody, bogie frames and wheelsets;
* ``linear_17dof`` — the 17-DOF model's linear critical speed (:mod:`mbs.linear.stability`,
  contact linearised at 3 mm).

The Hopf point is where the centred solution loses stability; a supercritical bifurcation
grows a limit cycle from zero amplitude there, so the limit-cycle onset lies at or above
it by as much as the amplitude floor and the record length allow; the EN 14363 speed is
where that cycle has grown to the standard's force or acceleration limits.

Three methods, each a plain function returning a :class:`CriticalSpeedResult` (SI inside,
``to_json()`` gives km/h and mm at the edge):

* :func:`critical_speed_ramp` — the paper's ramp method: a lateral ramp of the rails at
  constant speed, the leading wheelset's lateral displacement classified as decaying or as
  a sustained limit cycle (:func:`validation.stability.limit_cycle.classify_response`), bisection on
  speed to within ``tolerance`` (2 km/h) inside a stated bracket.
* :func:`critical_speed_rampdown` — from a hunting state the speed falls slowly, at two
  rates (H. True, VSD 51(3) 2013: a too fast ramp overestimates the range of hunting, two
  rates expose it); the speed where the oscillation envelope falls below the amplitude
  floor for good (:func:`validation.stability.limit_cycle.rampdown_vanishing_speed`).
* :func:`bifurcation_diagram` — limit-cycle amplitude of the leading wheelset against speed
  on two branches: ``from_below`` (a small ramp disturbance at constant speed: the centred
  solution perturbed a little) and ``from_above`` (the vehicle first hunts at the top speed
  after the large ramp, then decelerates to the speed of the point and holds it: the
  hunting solution followed down), so both branches show where they exist
  (:func:`validation.stability.limit_cycle.bifurcation_table`, ``nonlinear_critical_speed``).

Every run is evaluated by :func:`evaluate_run`: the classifier verdict with its numbers
and the two EN 14363 instability criteria over the same analysis window — ΣY of the
leading wheelset (band pass f0 ± 2 Hz, 100 m sliding r.m.s.) against ½(10 + P0/3) kN with
the static axle load P0 of its car, and the lateral acceleration of the leading bogie's
frame against ½(12 − m⁺/5) m/s² with that bogie's mass (:mod:`validation.stability.en14363`).
Each result carries the linear critical speed of the same design and wheel when the linear
model (``mbs.linear.stability``) is present, else ``None`` and a note.

Excitation and criterion (stated once, used by every method)
------------------------------------------------------------
* Track: perfect, with a linear lateral ramp of both rails from 0 to A = 10 mm over
  L = 20 m starting at 10 m, then held (:func:`irregularities.ramp`; the project's reading
  of the paper's VI-Rail "ramp function of the lateral track irregularity", see the
  irregularities README; the same 10 mm / 20 m is the default of ``railval simulate
  --track ramp``). Assumed: the paper gives neither A nor L; 10 mm is a large single
  disturbance that takes the worn wheel well into its nonlinear conicity range (λe falls
  from 0.38 at 0.5 mm to 0.30 at 3 mm for the worn stand-in). Settable. The small
  disturbance of the ``from_below`` branch is the same ramp with 1 mm.
* The run starts in static equilibrium on perfect track with the leading wheelset 1 m
  before the track (:func:`mbs.simulate.build_model`); the ramp has passed the leading
  wheelset at ``t_ramp`` (:func:`ramp_passed_time`). The analysis window is
  [``t_ramp + settle_s``, end], ``settle_s`` = 2 s (the forced response to the ramp
  itself) and ``record_s`` = 20 s after it: the runs last t_ramp + 22 s.
* Verdict: :func:`~validation.stability.limit_cycle.classify_response` on that window with an
  amplitude floor of **0.1 mm** by default (:data:`AMPLITUDE_FLOOR_M`, the setting
  ``amplitude_floor_m``; CLI ``--floor MM``, campaign option ``amplitude_floor_mm``; not
  the classifier's 0.5 mm default), sustain ratio 0.8 and the hunting band 1–20 Hz: *limit_cycle* if the mean tile amplitude over the last
  window (3 s) is ≥ 0.1 mm and ≥ 0.8 of the first, else *decaying*. Why 0.1 mm: with a
  conicity that falls with amplitude (the worn stand-in, like the paper's worn XP55 with
  Polach parameter < 0) the bifurcation can be supercritical, and just above the Hopf
  point the limit cycle is small (the model of main f7b5206 held 0.18 mm at 400 km/h,
  the same at h = 1 ms and from a 2 mm ramp); a 0.5 mm floor would place the critical
  speed where the cycle has grown to 0.5 mm, not where it is born. Decayed runs reach
  < 0.01 mm on the perfect track, so 0.1 mm is ten times the residual motion. The floor
  decides whether a small cycle counts: a sustained 0.3 mm cycle at 16 Hz (the kind the
  optimised designs hold just above their Hopf point) is hunting at 0.1 mm and decaying at
  0.5 mm. Which of those matters to the vehicle is what the EN 14363 criterion says; the
  limit-cycle onset with the 0.1 mm floor says where the instability is born. Caveat: close to the Hopf point the decay is slow (critical
  slowing down); a run that decays by less than 20 % over the record counts as hunting
  (the classifier's rule), one that decays faster counts as decaying even if it would
  settle on a small cycle after minutes — the verdict belongs to the stated record length.
* Runs that end ``derailed`` or ``diverged`` carry no numbers; the bisection counts them
  as not stable (the motion grew until a safeguard stopped it) and says so in the note.
* Bisection (:func:`search_speed`): the lower bracket end must decay and the upper must
  hunt (else the result says the critical speed lies outside the bracket and gives
  ``None``); then halve [lo, hi] until hi − lo ≤ tolerance. ``critical_speed_m_s`` is
  ``hi``, the lowest speed seen to hunt (so the true value lies in (lo, hi]). With
  ``seed_bracket`` (default) the search starts from the bracket between the linear
  critical speeds (Hopf of the linearised exudyn model and 17-DOF; :func:`seed_from_speeds`)
  and widens it toward the declared bracket where an end has the wrong verdict, so it
  accepts the same (a decaying lower and a hunting upper end within the tolerance) from
  fewer runs. Bisection assumes one change of verdict inside the bracket; the note flags
  more than one among the speeds run, and the bifurcation diagram is the check.
* Early stop (``early_stop``, default): a run whose leading wheelset has decayed to a
  tenth of the amplitude floor, still shrinking, after 8 s of record, ends there
  (:func:`validation.stability.runs.decay_stop`); its verdict is the full record's
  (measured: tests/validation/stability/test_early_stop.py).
* Default brackets (:data:`DEFAULT_BRACKET_KMH`): worn 300–550 km/h (the paper: 400–510
  km/h for the three designs; linear 430–499 km/h), new 200–500 km/h. Above 550 km/h the
  worn-wheel car of this model leaves the contact table in flange hunting within seconds.

Ramp-down: hunting is started with the 10 mm ramp at a start speed and held 10 s, then the
speed falls to the bottom of the bracket at 0.2 and at 0.1 m/s² (0.72 and 0.36 km/h per
second). The start speed is given, or found: the highest speed of a coarse ramp search
(10 km/h) whose run held a limit cycle and finished ok — made only as far as that answer
needs (its two ends; the search inside only when the top does not hold one, or a
ramp-down from it is stopped and the next lower start is wanted). The result is the
vanishing speed at the slower rate; the spread over the rates is reported as the rate
sensitivity (it should be small against the tolerance wanted; if not, slower rates are
needed — H. True's point). With ``early_stop`` a ramp-down ends once the wheelset has
decayed to a tenth of the floor after the hunting vanished. The rates run in parallel
where the campaign gives the case more than one core
(:mod:`validation.stability.parallel`).

Bifurcation diagram: ``from_above`` starts at the highest speed (or a given start speed),
hunts for 10 s after the ramp, then decelerates at 1 m/s² to the point's speed and holds it
for settle + record. With ``chain_from_above`` (default) the points are one run: held in
turn on the way down, each reached from the settled hold of the point above
(:func:`validation.stability.runs.from_above_chain`), the hunting solution followed down
point by point. A from_above run a safeguard stops before it reaches its point bounds
the critical speed at the speed it had then (``event_speed_m_s``), not at its point (in
a chain: every point not finished by then). The from_below runs and the chain run in
parallel where the campaign gives the case more than one core.
"""

from __future__ import annotations

import math

import numpy as np

from railval.errors import InputError
from validation.stability.limit_cycle import bifurcation_table, nonlinear_critical_speed
from railval.checks import checked_number
from railval.units import KMH
from validation.stability.results import CriterionSpeed, CriticalSpeedResult, en14363_detail, fired_text, limit_cycle_criterion, max_ratios, with_linear, analysis_provenance, en14363_definition, en14363_from_runs, limit_cycle_definition, linear_criteria
from validation.stability.runs import (RampdownRun, from_above_chain, from_above_run,
                                       leading_table_jumps, ramp_run, rampdown_run)
#: lower starts tried after a ramp-down a safeguard stopped (derailed, diverged)
RAMPDOWN_RETRIES = 2

from validation.stability.settings import APPROACH_RATE_M_S2, BIFURCATION_POINTS, COARSE_TOLERANCE_M_S, DEFAULT_BRACKET_KMH, HUNT_S, METHODS, RAMPDOWN_RATES_M_S2, CriticalSpeedOptions, StabilitySettings, TOLERANCE_M_S


def _bracket(settings, speed_min_m_s, speed_max_m_s, src):
    lo_k, hi_k = DEFAULT_BRACKET_KMH[settings.wheel]
    lo = lo_k * KMH if speed_min_m_s is None else checked_number(src, "speed_min_m_s",
                                                          speed_min_m_s, "m/s")
    hi = hi_k * KMH if speed_max_m_s is None else checked_number(src, "speed_max_m_s",
                                                          speed_max_m_s, "m/s")
    if not hi > lo:
        raise InputError(src, "speed_max_m_s", hi, f"a speed above speed_min ({lo:g} m/s)")
    return lo, hi


def _progress(total, desc, enabled):
    from tqdm.auto import tqdm
    return tqdm(total=total, desc=desc, unit="run", disable=not enabled, leave=False)


def seed_from_speeds(speeds, lo: float, hi: float, tol: float) -> tuple | None:
    """The seed bracket [m/s] of a search from reference speeds (the linear critical
    speeds): from the lowest to the highest of those that are given, at least 4 ×
    ``tol`` wide (widened evenly), inside [``lo``, ``hi``]; None without a speed."""
    s = sorted(float(v) for v in speeds if v is not None and math.isfinite(float(v)))
    if not s:
        return None
    a, b = s[0], s[-1]
    if b - a < 4.0 * tol:
        c = 0.5 * (a + b)
        a, b = c - 2.0 * tol, c + 2.0 * tol
    a = min(max(a, lo), hi)
    b = min(max(b, lo), hi)
    if b - a < 4.0 * tol:               # squeezed against an end of the bracket
        a, b = (max(lo, b - 4.0 * tol), b) if b >= hi else (a, min(hi, a + 4.0 * tol))
    return a, b


def search_speed(run_at, unstable, lo: float, hi: float, tol: float, known=(),
                 words: tuple = ("unstable", "stable"), seed: tuple | None = None) -> tuple:
    """Bisection on speed for the lowest speed whose run is ``unstable`` inside
    [``lo``, ``hi``], to within ``tol``.

    ``run_at(v)`` makes (or fakes, in tests) the run at speed ``v`` [m/s];
    ``unstable(run)`` judges it. Runs in ``known`` (from an earlier search on the same
    settings) are reused at their speeds and narrow the bracket: the lowest known unstable
    speed inside it becomes its top, the highest known stable speed below that its bottom.

    The bracket: [``lo``, ``hi``], or the ``seed`` bracket [a, b] inside it — widened
    where an end has the wrong verdict: a lower end seen unstable becomes the upper end
    and the lower end moves down by the bracket's width (doubled at every step), at most
    to ``lo``; an upper end seen stable becomes the lower end and the upper end moves up
    likewise, at most to ``hi``. If ``lo`` itself is unstable (or ``hi`` stable) the
    critical speed lies outside: ``None``, as without a seed. So a seed changes where the
    search starts, never what it accepts: a stable lower and an unstable upper end
    within ``tol``. Then halve until hi − lo <= ``tol``.

    Returns ``(critical_speed_m_s | None, bracket, runs made, note)``: the critical speed
    is ``hi``, the lowest speed seen unstable (the true value lies in (lo, hi]); the
    bracket is ``(None, lo)`` / ``(hi, None)`` when it lies below / above. ``words``
    name the two verdicts in the note. Bisection assumes one change of verdict inside
    the bracket (with or without a seed)."""
    bad_word, good_word = words
    seen = {float(r.speed_m_s): r for r in known}
    made = []

    def get(v):
        r = seen.get(float(v))
        if r is None:
            r = run_at(v)
            seen[float(v)] = r
            made.append(r)
        return r

    a, b = (lo, hi) if seed is None else (min(max(seed[0], lo), hi),
                                          min(max(seed[1], lo), hi))
    if not b > a:
        a, b = lo, hi
    w = b - a
    while unstable(get(a)):
        if a <= lo:
            return None, (None, lo), made, (f"{bad_word} already at the lower bracket end "
                                            f"{lo / KMH:.1f} km/h: the critical speed lies "
                                            "below the bracket")
        a, b = max(lo, a - w), a
        w *= 2.0
    while not unstable(get(b)):
        if b >= hi:
            return None, (hi, None), made, (f"{good_word} at the upper bracket end "
                                            f"{hi / KMH:.1f} km/h: the critical speed lies "
                                            "above the bracket")
        a, b = b, min(hi, b + w)
        w *= 2.0
    inside = sorted((r for v, r in seen.items() if a < v < b), key=lambda r: r.speed_m_s)
    bad = [r.speed_m_s for r in inside if unstable(r)]
    if bad:
        b = min(bad)
    good = [r.speed_m_s for r in inside if r.speed_m_s < b and not unstable(r)]
    if good:
        a = max(good)
    while b - a > tol:
        mid = 0.5 * (a + b)
        if unstable(get(mid)):
            b = mid
        else:
            a = mid
    return b, (a, b), made, (f"lowest speed seen {bad_word} {b / KMH:.2f} km/h; "
                             f"highest {good_word} {a / KMH:.2f} km/h")


def bisect_speed(run_at, unstable, lo: float, hi: float, tol: float, known=(),
                 words: tuple = ("unstable", "stable")) -> tuple:
    """:func:`search_speed` from the whole bracket (the search before issue 19's
    seeds)."""
    return search_speed(run_at, unstable, lo, hi, tol, known, words)


def en14363_ratio(run) -> float | None:
    """The larger of a run's two EN 14363 r.m.s./limit ratios (> 1 exactly when a limit
    is exceeded); None for a run a safeguard stopped or without them."""
    if run.status != "ok":
        return None
    ratios = [(getattr(run, k) or {}).get("ratio") for k in ("sum_y", "bogie_frame")]
    ratios = [x for x in ratios if x is not None and math.isfinite(x)]
    return max(ratios) if ratios else None


def en14363_bracket(runs, lo: float, hi: float) -> tuple:
    """Where the EN 14363 search starts, from the runs already made (the limit-cycle
    search's, and the top ``hi``): between the highest speed within the limits below the
    lowest exceeding one (or ``lo``) and that lowest exceeding speed (or ``hi``)."""
    over = [r.speed_m_s for r in runs if r.en14363_exceeded and lo <= r.speed_m_s <= hi]
    b = min(over) if over else hi
    within = [r.speed_m_s for r in runs if not r.en14363_exceeded and lo <= r.speed_m_s < b]
    return (max(within) if within else lo), b


def _flips(runs, unstable) -> int:
    verdicts = [unstable(r) for r in sorted(runs, key=lambda r: r.speed_m_s)]
    return sum(1 for a, b in zip(verdicts, verdicts[1:]) if a != b)


def critical_speed_ramp(design, settings: StabilitySettings | None = None,
                        speed_min_m_s: float | None = None,
                        speed_max_m_s: float | None = None,
                        tolerance_m_s: float = TOLERANCE_M_S, progress: bool = False,
                        include_linear: bool = True, en14363: bool = True,
                        en14363_speed_max_m_s: float | None = None,
                        run_at=None, seed_bracket: bool = True,
                        early_stop: bool = True, seed_speeds=None,
                        known_runs=()) -> CriticalSpeedResult:
    """Nonlinear critical speed by the ramp method (module docstring), and the EN 14363
    instability speed by a second search on the same runs.

    Parameters
    ----------
    design : mbs.params.Design
    settings : StabilitySettings
    speed_min_m_s, speed_max_m_s : float, optional
        Bracket [m/s]; default :data:`DEFAULT_BRACKET_KMH` of the wheel.
    tolerance_m_s : float
        Width [m/s] of the final bracket (2 km/h), for both searches.
    en14363 : bool
        Also search the EN 14363 instability speed (``criteria["en14363"]``): the runs
        of the limit-cycle search are reused and narrow its bracket
        [speed_min, ``en14363_speed_max_m_s``] (default: the bracket top); the runs it
        adds carry ``search = "en14363"``.
    seed_bracket : bool
        Start the limit-cycle search from the bracket between the linear critical speeds
        (:func:`seed_from_speeds` of the Hopf speed of the linearised exudyn model and the
        17-DOF speed, when ``include_linear``; or ``seed_speeds``), widened as
        :func:`search_speed` says; and the EN 14363 search from the bracket the runs
        made leave (:func:`en14363_bracket`). False: both from the whole bracket, as
        before.
    early_stop : bool
        Runs end once decayed (:func:`validation.stability.runs.decay_stop`).
    seed_speeds : sequence of float, optional
        Reference speeds [m/s] for the seed instead of the linear ones.
    known_runs : sequence of StabilityRun
        Runs already made on these settings (reused, not repeated).
    run_at : callable, optional
        ``run_at(design, speed_m_s, settings) -> StabilityRun`` instead of
        :func:`ramp_run` (synthetic runs in tests).
    """
    src = "critical_speed_ramp"
    settings = (settings or StabilitySettings()).checked()
    lo, hi = _bracket(settings, speed_min_m_s, speed_max_m_s, src)
    tol = checked_number(src, "tolerance_m_s", tolerance_m_s, "m/s")
    en_hi = hi if en14363_speed_max_m_s is None else checked_number(
        src, "en14363_speed_max_m_s", en14363_speed_max_m_s, "m/s")
    if en14363 and not en_hi > lo:
        raise InputError(src, "en14363_speed_max_m_s", en_hi,
                         f"a speed above speed_min ({lo:g} m/s)")
    if run_at is None:
        def make(d, v, st):
            return ramp_run(d, v, st, early_stop=early_stop)
    else:
        make = run_at
    linear = linear_criteria(design, settings, include_linear)
    seed = None
    if seed_bracket:
        refs = (seed_speeds if seed_speeds is not None else
                [linear[k].speed_m_s for k in ("hopf_linearised", "linear_17dof")]
                if include_linear else [])
        seed = seed_from_speeds(refs, lo, hi, tol)
    span = (hi - lo) if seed is None else (seed[1] - seed[0])
    n_total = 2 + max(0, math.ceil(math.log2(span / tol)))
    runs = list(known_runs)
    notes = []
    with _progress(n_total, f"critical speed {design.name}", progress) as bar:
        def runner(search_name):
            def run(v):
                r = make(design, v, settings)
                r.search = search_name
                runs.append(r)
                bar.update(1)
                bar.set_postfix_str(f"{search_name} {v / KMH:.1f} km/h {r.verdict}")
                if r.status != "ok":
                    notes.append(f"{v / KMH:.1f} km/h ended {r.status}: counted as not "
                                 "stable")
                return r
            return run

        crit, bracket, _, lc_note = search_speed(
            runner("limit_cycle"), lambda r: r.unstable, lo, hi, tol, known=list(runs),
            words=("hunting", "stable"), seed=seed)
        if seed is not None:
            lc_note += (f"; searched from {seed[0] / KMH:.1f}-{seed[1] / KMH:.1f} km/h "
                        "(the linear critical speeds; widened where an end had the wrong "
                        f"verdict) inside {lo / KMH:.1f}-{hi / KMH:.1f} km/h")
        notes.insert(0, lc_note)
        en = None
        if en14363:
            en_seed = en14363_bracket(runs, lo, en_hi) if seed_bracket else None
            span = en_hi - lo if en_seed is None else en_seed[1] - en_seed[0]
            bar.total = bar.total + 1 + max(0, math.ceil(math.log2(max(span, tol) / tol)))
            v_en, en_bracket, _, en_note = search_speed(
                runner("en14363"), lambda r: r.en14363_exceeded, lo, en_hi, tol,
                known=list(runs), words=("exceeding", "within the limits"), seed=en_seed)
            en = _en14363_criterion(v_en, en_bracket, runs, en_note)
    vlin, lin_note = with_linear(design, settings, include_linear)
    lc_runs = [r for r in runs if r.search == "limit_cycle"]
    flips = _flips(runs, lambda r: r.unstable)
    if flips > 1:
        notes.append(f"verdicts change {flips} times over the speeds run: more than one "
                     "stability boundary inside the bracket; see the bifurcation diagram")
    criteria = {"limit_cycle": limit_cycle_criterion(settings, crit, bracket, lc_runs,
                                                      notes[0])}
    if en is not None:
        criteria["en14363"] = en
    elif not en14363:
        criteria["en14363"] = CriterionSpeed(
            "en14363", None, en14363_definition(runs),
            note="not searched (en14363_search off); the EN 14363 ratios of the runs made "
                 "are in the runs table")
    criteria.update(linear)
    extra = {}
    jc = sorted((r for r in runs if r.verdict == "contact_jump_cycle"),
                key=lambda r: r.speed_m_s)
    if jc:
        extra["contact_jump_cycles"] = [
            {"speed_kmh": r.speed_m_s / KMH, "amplitude_mm": r.amplitude_m * 1e3,
             "frequency_hz": r.frequency_hz} for r in jc]
        notes.append("contact-jump cycles (sub-millimetre, across the table's contact-point "
                     "jump; not hunting) at " + ", ".join(
                         f"{r.speed_m_s / KMH:.1f} km/h ({r.amplitude_m * 1e3:.2f} mm, "
                         f"{r.frequency_hz:.1f} Hz)" for r in jc))
    return CriticalSpeedResult(
        design=design.name, design_hash=design.param_hash(), method="ramp",
        settings=dict(settings.as_dict(), tolerance_m_s=tol,
                      en14363_speed_max_m_s=en_hi if en14363 else None,
                      seed_bracket_m_s=None if seed is None else list(seed),
                      early_stop=early_stop),
        critical_speed_m_s=crit, note="; ".join(notes), runs=runs, bracket_m_s=bracket,
        linear_critical_speed_m_s=vlin, linear_note=lin_note, criteria=criteria,
        extra=extra,
        provenance=analysis_provenance(design, settings, method="ramp"))


def _en14363_criterion(v_en, bracket, runs, note) -> CriterionSpeed:
    """The EN 14363 result of a bisection: the run at the critical speed says which
    criterion fired; the largest ratios over the runs that did not exceed are kept."""
    detail = max_ratios([r for r in runs if not r.en14363_exceeded])
    detail = {k.replace("max_", "max_below_"): v for k, v in detail.items()}
    if v_en is None:
        return CriterionSpeed("en14363", None, en14363_definition(runs),
                              bracket_m_s=bracket, note=note, detail=detail)
    at = [r for r in runs if r.speed_m_s == v_en][0]
    flips = _flips(runs, lambda r: r.en14363_exceeded)
    if flips > 1:
        note += (f"; EN 14363 verdicts change {flips} times over the speeds run: not "
                 "monotone in speed")
    return CriterionSpeed("en14363", v_en, en14363_definition(runs),
                          frequency_hz=(at.sum_y or {}).get("f0_hz") or at.frequency_hz,
                          bracket_m_s=bracket, fired=fired_text(at), note=note,
                          detail=dict(en14363_detail(at), **detail))


def critical_speed_rampdown(design, settings: StabilitySettings | None = None,
                            speed_start_m_s: float | None = None,
                            speed_end_m_s: float | None = None,
                            rates_m_s2=RAMPDOWN_RATES_M_S2, hunt_s: float = HUNT_S,
                            speed_max_m_s: float | None = None,
                            progress: bool = False,
                            include_linear: bool = True, seed_bracket: bool = True,
                            early_stop: bool = True) -> CriticalSpeedResult:
    """Critical speed by speed ramp-down from hunting at each of ``rates_m_s2`` (module
    docstring). ``critical_speed_m_s`` is the vanishing speed at the slowest rate;
    ``extra["rate_sensitivity_m_s"]`` the spread of the vanishing speeds over the rates.

    ``speed_end_m_s`` defaults to the bottom of the wheel's bracket. ``speed_start_m_s``
    defaults to a sustained hunting state found first: the highest speed of a coarse ramp
    search (tolerance :data:`COARSE_TOLERANCE_M_S`) in [``speed_end_m_s``,
    ``speed_max_m_s``] (default: the wheel's bracket top) whose run held a limit cycle
    and finished ``ok``; its runs are in ``extra["start_search"]``. (Not simply the
    bracket top: where hunting grows into flange contact the car leaves the contact table
    and a ramp-down from there ends ``derailed``. If every hunting run of the search was
    stopped so, there is no hunting state to ramp down from: the result is None and says
    so.) The search is made only as far as its answer needs: its two ends first (the end
    speed must decay; when the top holds a limit cycle and finishes ok it is that
    highest speed, whatever the search inside would find), the search inside only when
    the top does not or a ramp-down from it is stopped (its lower hunting speeds are the
    next starts). It needs no EN 14363 search.

    The rates' ramp-downs are independent: they run in parallel where the campaign
    allows the case more than one core (:func:`validation.stability.parallel.run_tasks`);
    ``early_stop`` ends each once its hunting has vanished for good
    (:func:`validation.stability.runs.rampdown_run`); ``seed_bracket`` as
    :func:`critical_speed_ramp` for the start search."""
    src = "critical_speed_rampdown"
    settings = (settings or StabilitySettings()).checked()
    lo, hi = _bracket(settings, None, speed_max_m_s, src)
    v1 = lo if speed_end_m_s is None else checked_number(src, "speed_end_m_s", speed_end_m_s,
                                                         "m/s")
    rates = [checked_number(src, "rates_m_s2", r, "m/s^2") for r in np.atleast_1d(rates_m_s2)]
    if not rates:
        raise InputError(src, "rates_m_s2", rates_m_s2, "at least one deceleration rate")
    extra = {}
    notes = []
    seeds = ([linear_criteria(design, settings, True)[k].speed_m_s
              for k in ("hopf_linearised", "linear_17dof")]
             if (seed_bracket and include_linear) else [])

    def start_search(known=()):
        """The coarse search: its two ends only (the tolerance is the range) when
        ``known`` is empty, else the whole search reusing ``known``."""
        return critical_speed_ramp(
            design, settings, v1, hi,
            COARSE_TOLERANCE_M_S if known else max(hi - v1, COARSE_TOLERANCE_M_S),
            progress=progress, include_linear=False, en14363=False,
            seed_bracket=seed_bracket and bool(known), seed_speeds=seeds,
            early_stop=early_stop, known_runs=known)

    def hunting(res):
        return sorted((r.speed_m_s for r in res.runs
                       if r.status == "ok" and r.verdict == "limit_cycle"), reverse=True)

    coarse = None
    if speed_start_m_s is None:
        coarse = start_search()
        # the whole search only where the ends do not give the start: the end speed
        # decays, the top hunts, but the top's run did not hold a limit cycle to the end
        if coarse.critical_speed_m_s is not None and (not hunting(coarse)
                                                      or hunting(coarse)[0] < hi):
            coarse = start_search(coarse.runs)
        extra["start_search"] = coarse
        held = hunting(coarse)
        why = None
        if not held:
            why = ("no run of the coarse search held a limit cycle without a safeguard "
                   "stopping it: no hunting state to ramp down from; " + coarse.note)
        elif max(held) <= v1:
            why = (f"the car hunts at the end speed {v1 / KMH:.1f} km/h already (the "
                   "coarse search's only hunting state is the bottom of its range): the "
                   "vanishing speed lies below it; lower the end speed "
                   "(rampdown_end_kmh); " + coarse.note)
        if why is not None:
            vlin, lin_note = with_linear(design, settings, include_linear)
            criteria = {"limit_cycle": CriterionSpeed(
                "limit_cycle", None, limit_cycle_definition(settings), note=why)}
            criteria.update(linear_criteria(design, settings, include_linear))
            return CriticalSpeedResult(
                design=design.name, design_hash=design.param_hash(), method="rampdown",
                settings=dict(settings.as_dict(), rates_m_s2=rates, hunt_s=hunt_s),
                critical_speed_m_s=None, note=why, runs=[], bracket_m_s=(v1, hi),
                linear_critical_speed_m_s=vlin, linear_note=lin_note, extra=extra,
                criteria=criteria,
                provenance=analysis_provenance(design, settings, method="rampdown"))
        v0 = held[0]
        whole = coarse.settings.get("tolerance_m_s", COARSE_TOLERANCE_M_S) <= COARSE_TOLERANCE_M_S
        v_coarse = coarse.critical_speed_m_s if whole else None
        extra["start_search_onset_m_s"] = v_coarse
        notes.append(f"start {v0 / KMH:.1f} km/h: the highest speed of the start-state "
                     "search (ramp runs at constant speed, to 10 km/h where needed) whose "
                     "run held a hunting limit cycle and finished ok; " + (
                         "that search's own onset figure ("
                         + ("none" if v_coarse is None else f"{v_coarse / KMH:.1f} km/h")
                         + ", the 10 mm ramp at constant speed, ±10 km/h) is a start-state "
                         "search, not this method's critical speed" if whole else
                         "the top of its range held one, so the search inside was not "
                         "needed (its end speed decays)"))
    else:
        v0 = checked_number(src, "speed_start_m_s", speed_start_m_s, "m/s")
    if not v1 < v0:
        raise InputError(src, "speed_end_m_s", v1, f"a speed below the start {v0:g} m/s")

    def fallback():
        """The lower hunting starts of the coarse search (the whole search, made now if
        only its ends were), None with a given start."""
        nonlocal coarse
        if coarse is None:
            return None
        if coarse.settings.get("tolerance_m_s", COARSE_TOLERANCE_M_S) > COARSE_TOLERANCE_M_S:
            coarse = start_search(coarse.runs)
            extra["start_search"] = coarse
            extra["start_search_onset_m_s"] = coarse.critical_speed_m_s
        return hunting(coarse)[1:]

    from validation.stability.parallel import run_tasks
    runs, tried = [], []
    start = v0
    with _progress(len(rates), f"ramp-down {design.name}", progress) as bar:
        for attempt in range(1 + RAMPDOWN_RETRIES):
            runs = run_tasks(rampdown_run, [
                ((design, rate, start, v1, settings, hunt_s), {"early_stop": early_stop})
                for rate in rates])
            bar.update(len(rates))
            stopped = [r for r in runs if r.status != "ok"]
            if not stopped:
                break
            # a ramp-down a safeguard stopped: report where, and start lower
            worst = max(stopped, key=lambda r: r.event_speed_m_s or 0.0)
            v_event = worst.event_speed_m_s if worst.event_speed_m_s is not None else start
            starts = fallback()
            if starts is None:
                nxt = min(start, v_event) - COARSE_TOLERANCE_M_S
            else:
                below = [v for v in starts if v < min(start, v_event)]
                nxt = below[0] if below else None
            tried.append({"speed_start_m_s": start, "rate_m_s2": worst.rate_m_s2,
                          "status": worst.status, "event_speed_m_s": v_event,
                          "next_start_m_s": nxt})
            notes.append(f"the ramp-down from {start / KMH:.1f} km/h at {worst.rate_m_s2:g} "
                         f"m/s^2 ended {worst.status} at {v_event / KMH:.1f} km/h; "
                         + ("no lower hunting start left" if nxt is None or nxt <= v1 else
                            f"next start {nxt / KMH:.1f} km/h"))
            if nxt is None or nxt <= v1 or attempt == RAMPDOWN_RETRIES:
                break
            start = nxt
            bar.total = bar.total + len(rates)
    v0 = start
    if tried:
        extra["stopped_rampdowns"] = [
            {(k[:-4] + "_kmh" if k.endswith("_m_s") else k):
             (v / KMH if k.endswith("_m_s") and v is not None else v)
             for k, v in t.items()} for t in tried]
    found = [r for r in runs if r.vanishing_speed_m_s is not None]
    slowest = min(runs, key=lambda r: r.rate_m_s2)
    crit = slowest.vanishing_speed_m_s if slowest.status == "ok" else None
    notes += [f"{r.rate_m_s2:g} m/s^2: " + (f"hunting vanishes at {r.vanishing_speed_m_s / KMH:.1f} "
                                             f"km/h" if r.vanishing_speed_m_s is not None
                                             else r.reason) for r in runs]
    if len(found) >= 2:
        vs = [r.vanishing_speed_m_s for r in found]
        extra["rate_sensitivity_m_s"] = max(vs) - min(vs)
    jc = [r for r in runs if r.jump_cycle_vanishing_speed_m_s is not None]
    if jc:
        js = min(jc, key=lambda r: r.rate_m_s2)
        extra["contact_jump_cycle_vanishing_speed_m_s"] = js.jump_cycle_vanishing_speed_m_s
        notes.append(f"{js.rate_m_s2:g} m/s^2: " + js.jump_cycle_reason)
    vlin, lin_note = with_linear(design, settings, include_linear)
    thr = slowest.hunting_threshold_m or settings.amplitude_floor_m
    criteria = {"limit_cycle": CriterionSpeed(
        "limit_cycle", crit, "ramp-down at the slowest rate: the speed where the leading "
        f"wheelset's hunting envelope falls below {thr * 1e3:g} mm for good (the "
        "amplitude floor; 1 mm where the contact table has a contact-point jump inside "
        "1 mm, whose smaller cycles are contact-jump cycles, not hunting)",
        frequency_hz=slowest.frequency_hz,
        bracket_m_s=(v1, v0), note=notes[-1] if notes else "",
        detail={"amplitude_floor_mm": settings.amplitude_floor_m * 1e3,
                "hunting_threshold_mm": thr * 1e3})}
    criteria["en14363"] = _en14363_rampdown(slowest)
    criteria.update(linear_criteria(design, settings, include_linear))
    # the fold of the branch followed down: where the last cycle vanishes — the
    # contact-jump cycle's end where the hunting continues as one, else the hunting's
    v_jump = extra.get("contact_jump_cycle_vanishing_speed_m_s")
    fold = v_jump if (v_jump is not None and crit is not None) else crit
    extra.update(bifurcation_character(
        fold, criteria["hopf_linearised"].speed_m_s,
        "ramp-down: where the contact-jump cycle left by the hunting vanishes"
        if fold is not crit else "ramp-down vanishing speed"))
    if fold is not None and "fold_speed_m_s" not in extra:
        extra["fold_speed_m_s"] = fold
    return CriticalSpeedResult(
        design=design.name, design_hash=design.param_hash(), method="rampdown",
        settings=dict(settings.as_dict(), rates_m_s2=rates, hunt_s=hunt_s,
                      speed_start_m_s=v0, speed_end_m_s=v1, early_stop=early_stop),
        critical_speed_m_s=crit, note="; ".join(notes), runs=runs, bracket_m_s=(v1, v0),
        linear_critical_speed_m_s=vlin, linear_note=lin_note, extra=extra,
        criteria=criteria,
        provenance=analysis_provenance(design, settings, method="rampdown"))


def bifurcation_character(fold_m_s, hopf_m_s, fold_name: str) -> dict:
    """The two speeds of a subcritical car, each with its name: where the hunting cycle
    followed down from above ends (``fold_speed_m_s``: the ramp-down's vanishing speed
    or the lowest from_above cycle of a bifurcation diagram) and where the centred
    running loses stability (``hopf_speed_m_s``: the linearised exudyn model). A fold
    more than 2 % below the Hopf speed is a subcritical (hard) Hopf bifurcation: between
    the two speeds hunting and centred running coexist, and the nonlinear critical speed
    is the fold. Within 2 %: supercritical or undecided at this resolution. Empty when
    either speed is missing."""
    if fold_m_s is None or hopf_m_s is None:
        return {}
    kind = "subcritical" if fold_m_s < 0.98 * hopf_m_s else "supercritical or undecided"
    return {"fold_speed_m_s": fold_m_s, "hopf_speed_m_s": hopf_m_s,
            "bifurcation_type": kind,
            "bifurcation_note": (f"fold ({fold_name}) {fold_m_s / KMH:.1f} km/h, Hopf "
                                 f"(linearised exudyn, centred running) {hopf_m_s / KMH:.1f} "
                                 f"km/h: {kind}")}


def _en14363_rampdown(run: RampdownRun) -> CriterionSpeed:
    """EN 14363 on a ramp-down: the lowest speed of a 100 m window (at the run's rate)
    whose r.m.s. exceeds its limit, over both criteria; None if none does."""
    definition = en14363_definition() + " (windows of the decelerating record)"
    if run.status != "ok":
        return CriterionSpeed("en14363", None, definition, note=run.reason)
    found = {k: c["lowest_exceeding_speed_m_s"] for k, c in
             (("sum_y", run.sum_y or {}), ("bogie_frame", run.bogie_frame or {}))
             if c.get("lowest_exceeding_speed_m_s") is not None}
    ratios = {f"max_{k}_ratio": c["ratio"] for k, c in
              (("sum_y", run.sum_y or {}), ("bogie_frame", run.bogie_frame or {}))
              if "ratio" in c}
    if not found:
        return CriterionSpeed("en14363", None, definition, bracket_m_s=(run.speed_start_m_s,
                                                                        None),
                              note=f"not exceeded at or below the start speed "
                                   f"{run.speed_start_m_s / KMH:.1f} km/h "
                                   f"({run.rate_m_s2:g} m/s^2)", detail=ratios)
    k = min(found, key=found.get)
    labels = {"sum_y": "sum Y", "bogie_frame": "bogie-frame acceleration"}
    return CriterionSpeed("en14363", found[k], definition, frequency_hz=run.frequency_hz,
                          fired=" and ".join(labels[j] for j in found
                                             if abs(found[j] - found[k]) < 1e-9),
                          note=f"lowest exceeding window at {run.rate_m_s2:g} m/s^2",
                          detail=dict(ratios, fired=sorted(found)))


def _call_task(fn, args, kwargs):
    """Run one task: ``fn(*args, **kwargs)`` (``fn`` a module-level function: it pickles
    into a pool process)."""
    return fn(*args, **kwargs)


def default_bifurcation_speeds(settings: StabilitySettings, speed_min_m_s=None,
                               speed_max_m_s=None, n: int = BIFURCATION_POINTS) -> list:
    """``n`` speeds [m/s] evenly over the bracket (default: the wheel's
    :data:`DEFAULT_BRACKET_KMH`), rounded to 5 km/h."""
    lo, hi = _bracket(settings, speed_min_m_s, speed_max_m_s, "bifurcation speeds")
    return sorted({round(v / KMH / 5.0) * 5.0 * KMH for v in np.linspace(lo, hi, n)})


def bifurcation_diagram(design, speeds_m_s=None, settings: StabilitySettings | None = None,
                        speed_start_m_s: float | None = None, hunt_s: float = HUNT_S,
                        approach_rate_m_s2: float = APPROACH_RATE_M_S2,
                        branches=("from_below", "from_above"), progress: bool = False,
                        include_linear: bool = True, chain_from_above: bool = True,
                        early_stop: bool = True) -> CriticalSpeedResult:
    """Limit-cycle amplitude of the leading wheelset against speed on both branches.

    ``speeds_m_s`` default: :func:`default_bifurcation_speeds` (7 over the bracket).
    ``from_below``: the small ramp (``settings.small_ramp_amplitude_m``) at each speed;
    ``from_above``: hunting at ``speed_start_m_s`` (default: the highest speed), then
    down to each speed — with ``chain_from_above`` all points in one run, each held in
    turn on the way down (:func:`~validation.stability.runs.from_above_chain`), else one
    run per point from the start speed (:func:`from_above_run`). ``early_stop``: a
    from_below run (or an unchained from_above run) ends once it has decayed
    (:func:`~validation.stability.runs.decay_stop`). The from_below runs and the
    from_above chain are independent: they run in parallel where the campaign allows the
    case more than one core (:func:`validation.stability.parallel.run_tasks`; the chain,
    the longest, first). The table
    (:func:`~validation.stability.limit_cycle.bifurcation_table` of the ok runs) is in
    ``extra["table"]``; ``critical_speed_m_s`` is the lowest speed with a limit cycle on
    any branch (:func:`~validation.stability.limit_cycle.nonlinear_critical_speed`)."""
    src = "bifurcation_diagram"
    settings = (settings or StabilitySettings()).checked()
    if speeds_m_s is None:
        speeds_m_s = default_bifurcation_speeds(settings)
    speeds = sorted({checked_number(src, "speeds_m_s", v, "m/s") for v in speeds_m_s})
    if not speeds:
        raise InputError(src, "speeds_m_s", speeds_m_s, "at least one speed")
    for b in branches:
        if b not in ("from_below", "from_above"):
            raise InputError(src, "branches", b, "'from_below' or 'from_above'")
    v_top = max(speeds) if speed_start_m_s is None else checked_number(
        src, "speed_start_m_s", speed_start_m_s, "m/s")
    if v_top < max(speeds):
        raise InputError(src, "speed_start_m_s", v_top,
                         f"at least the highest speed {max(speeds):g} m/s")
    from validation.stability.parallel import run_tasks
    tasks, keys = [], []            # (function, args, kwargs) per task; what it returns
    if "from_above" in branches and chain_from_above:
        tasks.append(((from_above_chain, (design, speeds, v_top, settings, hunt_s,
                                          approach_rate_m_s2),
                       {"keep_signal": True, "early_stop": early_stop}),))
        keys.append(("from_above", None))
    for branch in branches:
        for v in speeds:
            if branch == "from_below":
                tasks.append(((ramp_run, (design, v, settings,
                                          settings.small_ramp_amplitude_m),
                               {"branch": "from_below", "keep_signal": True,
                                "early_stop": early_stop}),))
            elif not chain_from_above:
                tasks.append(((from_above_run, (design, v, v_top, settings, hunt_s,
                                                approach_rate_m_s2),
                               {"keep_signal": True, "early_stop": early_stop}),))
            else:
                continue
            keys.append((branch, v))
    with _progress(len(tasks), f"bifurcation {design.name}", progress) as bar:
        done = run_tasks(_call_task, tasks)
        bar.update(len(tasks))
    got = {}
    for (branch, v), out in zip(keys, done):
        if v is None:                      # the chain: one run per point, descending
            for r in out:
                got[(branch, r.speed_m_s)] = r
        else:
            got[(branch, v)] = out
    runs = [got[(branch, v)] for branch in branches for v in speeds]
    ok = [r for r in runs if r.status == "ok"]
    fs = [1.0 / float(np.median(np.diff(r.t_s))) for r in ok]
    table = bifurcation_table(
        [{"speed_m_s": r.speed_m_s, "y": r.y_m, "fs": f, "t_disturbance_end": r.window_s[0],
          "branch": r.branch} for r, f in zip(ok, fs)],
        contact_jumps_m=leading_table_jumps(design, settings),
        amplitude_floor=settings.amplitude_floor_m, sustain_ratio=settings.sustain_ratio,
        f_range=tuple(settings.f_range_hz))
    crit = nonlinear_critical_speed(table) if len(table) else None
    bad = [r for r in runs if r.status != "ok"]
    if bad:
        # a run stopped by a safeguard hunted violently at the speed it had then (a
        # from_above run may stop at its start speed, before reaching its point)
        v_bad = min(r.event_speed_m_s for r in bad)
        crit = v_bad if crit is None else min(crit, v_bad)
    notes = []
    if crit is None:
        notes.append("no limit cycle at any speed of the sweep")
    else:
        notes.append(f"lowest speed with a limit cycle on any branch {crit / KMH:.1f} km/h")
    if bad:
        notes.append("runs stopped: " + ", ".join(
            f"{r.branch} {r.speed_m_s / KMH:.0f} km/h {r.status} at "
            f"{r.event_speed_m_s / KMH:.0f} km/h" for r in bad))
    for r in runs:                  # the signals served the table; do not keep them
        r.t_s = r.y_m = None
    records = table.to_dict(orient="records")
    vlin, lin_note = with_linear(design, settings, include_linear)
    lc_runs = sorted((r for r in runs if r.unstable and r.speed_m_s == crit),
                     key=lambda r: r.status != "ok")
    below = [r.speed_m_s for r in runs if crit is not None and r.speed_m_s < crit]
    criteria = {"limit_cycle": CriterionSpeed(
        "limit_cycle", crit, limit_cycle_definition(settings) + " (lowest grid speed, any "
        "branch)", frequency_hz=lc_runs[0].frequency_hz if lc_runs else None,
        bracket_m_s=None if crit is None else (max(below) if below else None, crit),
        note=notes[0], detail={"amplitude_floor_mm": settings.amplitude_floor_m * 1e3})}
    criteria["en14363"] = en14363_from_runs(runs, "grid of both branches: ")
    criteria.update(linear_criteria(design, settings, include_linear))
    extra = {"table": records}
    jumps = table[table["verdict"] == "contact_jump_cycle"] if len(table) else table
    if len(jumps):
        extra["contact_jump_cycles"] = [
            {"branch": r["branch"], "speed_kmh": r["speed_m_s"] / KMH,
             "amplitude_mm": r["amplitude_m"] * 1e3,
             "frequency_hz": r["dominant_frequency_hz"]} for r in jumps.to_dict("records")]
    above = table[(table["branch"] == "from_above") & (table["verdict"] == "limit_cycle")] \
        if len(table) else table
    if len(above):
        extra.update(bifurcation_character(float(above["speed_m_s"].min()),
                                           criteria["hopf_linearised"].speed_m_s,
                                           "lowest from_above hunting cycle on the grid"))
    return CriticalSpeedResult(
        design=design.name, design_hash=design.param_hash(), method="bifurcation",
        settings=dict(settings.as_dict(), speed_start_m_s=v_top, hunt_s=hunt_s,
                      approach_rate_m_s2=approach_rate_m_s2, branches=list(branches),
                      chain_from_above=chain_from_above, early_stop=early_stop),
        critical_speed_m_s=crit, note="; ".join(notes), runs=runs,
        bracket_m_s=(min(speeds), max(speeds)), linear_critical_speed_m_s=vlin,
        linear_note=lin_note, extra=extra, criteria=criteria,
        provenance=analysis_provenance(design, settings, method="bifurcation"))


def critical_speed(design, options: CriticalSpeedOptions | None = None,
                   progress: bool = False) -> CriticalSpeedResult:
    """The nonlinear critical speed of ``design`` by ``options.method`` — the one
    dispatcher of the ``critical_speed`` analysis (``railval critical-speed`` and the
    campaign both come here): :func:`critical_speed_ramp`,
    :func:`critical_speed_rampdown` or :func:`bifurcation_diagram` with the options'
    bracket, tolerance, rates, speeds and searches (:class:`CriticalSpeedOptions`)."""
    o = (options or CriticalSpeedOptions()).checked()
    st = o.stability()
    lo, hi = o.speed_min_m_s, o.speed_max_m_s
    if o.method == "ramp":
        return critical_speed_ramp(design, st, lo, hi, o.tolerance_m_s, progress=progress,
                                   include_linear=o.include_linear,
                                   en14363=o.en14363_search,
                                   en14363_speed_max_m_s=o.en14363_speed_max_m_s,
                                   seed_bracket=o.seed_bracket, early_stop=o.early_stop)
    if o.method == "rampdown":
        end = lo if o.rampdown_end_m_s is None else o.rampdown_end_m_s
        top = hi if o.rampdown_search_max_m_s is None else o.rampdown_search_max_m_s
        return critical_speed_rampdown(design, st, o.speed_start_m_s, end, o.rates_m_s2,
                                       speed_max_m_s=top, progress=progress,
                                       include_linear=o.include_linear,
                                       seed_bracket=o.seed_bracket,
                                       early_stop=o.early_stop)
    if o.method == "bifurcation":
        speeds = (default_bifurcation_speeds(st, lo, hi) if not o.speeds_m_s
                  else list(o.speeds_m_s))
        return bifurcation_diagram(design, speeds, st, o.speed_start_m_s, progress=progress,
                                   include_linear=o.include_linear,
                                   chain_from_above=o.chain_from_above,
                                   early_stop=o.early_stop)
    raise InputError("critical_speed", "method", o.method, "one of " + ", ".join(METHODS))
