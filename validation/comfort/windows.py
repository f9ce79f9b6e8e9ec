"""Where a run over a synthesised track is evaluated: the stationary window of each body,
and the wheel/rail statistics of each car over its wheelsets' windows.

A synthesised track fades in over its first metres and out over its last
(:func:`irregularities.erri_track`); between the fades it is the stationary process of
its spectrum (:func:`irregularities.stationary_range`: [x0 + fade_in, x1 − fade_out]).
A body at frame position X is at track position ``distance_m(t) + X`` (``distance_m`` the
frame origin's, :mod:`mbs.results`), so each body has its own sample window
(:func:`mbs.results.sample_window`): a floor point's for the comfort indices
(:func:`validation.comfort.runs.point_windows`), a wheelset's for its shift and its
contact forces. Every statistic of this module is taken over such windows only:

* per wheelset (:func:`wheelset_statistics`), over its own window: the r.m.s. lateral
  shift relative to the track centre line ``<ws>_yrel_m`` [m] (about the centre line,
  no mean removed: the quantity the flange clearance bounds), the fraction
  of samples with a loaded flange slot (``<ws>_flangeL_N`` or ``_flangeR_N`` > 0), the
  largest Y/Q (``<ws>_YQL``, ``_YQR``) and the largest wheel load over the static one
  (``<ws>_QL_N``, ``_QR_N``);
* per car (:func:`car_statistics`): the largest r.m.s. shift, Y/Q and wheel-load ratio of
  its wheelsets, each over its own window, and the flange-contact fraction of the car —
  the share of the samples during which *all* its wheelsets are on the stationary track
  (the car's window: the rear wheelset past the fade-in, the front one not yet at the
  fade-out) in which *any* of its flange slots carries load (the quantity of the
  linear↔nonlinear cross-check, ``flange_contact_fraction``).
"""

from __future__ import annotations

import math

import numpy as np

from mbs.results import sample_window, vehicle_window


def wheelset_positions(design, spec) -> dict:
    """``{history prefix: frame position x [m]}`` of every wheelset of the run's vehicle
    (``M1.ws1`` → ``"M1_ws1"``), from :func:`mbs.simulate.vehicle_layout` (the layout the
    run was built from)."""
    from mbs.simulate import vehicle_layout
    layout = vehicle_layout(design, spec)
    return {b.name.replace(".", "_"): float(b.position[0])
            for b in layout.bodies if b.kind == "wheelset"}


def wheelset_statistics(history, positions: dict, x_range, static_load_N: dict) -> dict:
    """Per wheelset (``positions``: history prefix → frame x [m]) over its own window on
    ``x_range``: ``shift_rms_m`` (r.m.s. of ``<ws>_yrel_m``), ``flange_fraction``,
    ``max_Y_over_Q``, ``max_Q_over_static`` (``static_load_N``: prefix → static wheel
    load [N]), ``window`` (i0, i1) and ``n_samples``. A wheelset that is never on the
    range has NaN statistics."""
    d = history["distance_m"].to_numpy()
    out = {}
    for ws, x in positions.items():
        i0, i1 = sample_window(d, x, x_range)
        n = i1 - i0
        row = {"window": (i0, i1), "n_samples": n}
        if n == 0:
            row.update(shift_rms_m=math.nan, flange_fraction=math.nan,
                       max_Y_over_Q=math.nan, max_Q_over_static=math.nan)
            out[ws] = row
            continue
        y = history[f"{ws}_yrel_m"].to_numpy()[i0:i1]
        fl = np.column_stack([history[f"{ws}_flange{s}_N"].to_numpy()[i0:i1]
                              for s in "LR"])
        yq = np.column_stack([history[f"{ws}_YQ{s}"].to_numpy()[i0:i1] for s in "LR"])
        q = np.column_stack([history[f"{ws}_Q{s}_N"].to_numpy()[i0:i1] for s in "LR"])
        with np.errstate(invalid="ignore"):
            yq_max = float(np.nanmax(yq)) if np.any(np.isfinite(yq)) else math.nan
        row.update(shift_rms_m=float(np.sqrt(np.mean(y ** 2))),
                   flange_fraction=float(np.mean(np.any(fl > 0.0, axis=1))),
                   max_Y_over_Q=yq_max,
                   max_Q_over_static=float(q.max() / static_load_N[ws]))
        out[ws] = row
    return out


def car_statistics(history, positions: dict, x_range, static_load_N: dict) -> dict:
    """Per car (the prefix before ``_ws``) from :func:`wheelset_statistics`:
    ``wheelset_shift_rms_m`` (largest of its wheelsets), ``flange_contact_fraction``
    (over the car's window, module docstring), ``max_Y_over_Q``, ``max_Q_over_static``,
    ``window`` (the car's samples) and ``wheelsets`` (the per-wheelset rows)."""
    ws_stats = wheelset_statistics(history, positions, x_range, static_load_N)
    d = history["distance_m"].to_numpy()
    cars = {}
    for ws in positions:
        cars.setdefault(ws.rsplit("_ws", 1)[0], []).append(ws)
    out = {}
    for car, members in cars.items():
        xs = [positions[w] for w in members]
        i0, i1 = vehicle_window(d, xs, x_range)
        if i1 <= i0:
            frac = math.nan
        else:
            fl = np.column_stack([history[f"{w}_flange{s}_N"].to_numpy()[i0:i1]
                                  for w in members for s in "LR"])
            frac = float(np.mean(np.any(fl > 0.0, axis=1)))
        rows = {w: ws_stats[w] for w in members}

        def top(key):
            vals = [r[key] for r in rows.values() if np.isfinite(r[key])]
            return float(max(vals)) if vals else math.nan
        out[car] = {"wheelset_shift_rms_m": top("shift_rms_m"),
                    "flange_contact_fraction": frac,
                    "max_Y_over_Q": top("max_Y_over_Q"),
                    "max_Q_over_static": top("max_Q_over_static"),
                    "window": (i0, i1), "wheelsets": rows}
    return out


def run_car_statistics(result, design, spec, track, history=None) -> dict:
    """:func:`car_statistics` of a finished run of ``design`` (its ``spec`` and ``track``)
    over the track's stationary part (:func:`irregularities.stationary_range`), on
    ``history`` (default the run's own), each wheelset against its car's static wheel
    load."""
    from irregularities import stationary_range
    h = result.history if history is None else history
    pos = wheelset_positions(design, spec)
    loads = {ws: design.car(ws.rsplit("_ws", 1)[0]).wheel_load for ws in pos}
    return car_statistics(h, pos, stationary_range(track), loads)
