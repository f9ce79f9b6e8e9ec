"""Time histories of a run as a pandas DataFrame, units in the column names.

Columns (SI units; ``<ws>`` is a wheelset such as ``M1_ws1``, ``<car>`` a car name):

* ``time_s``, ``distance_m`` (track position of the frame origin), ``speed_m_s``
* ``<ws>_y_m`` lateral displacement, ``<ws>_yrel_m`` relative to the track centre line
  (mean of the two rails), ``<ws>_yaw_rad``, ``<ws>_roll_rad``
* ``<ws>_QL_N``, ``<ws>_QR_N`` wheel loads (vertical force from the rail on the wheel),
  ``<ws>_YL_N``, ``<ws>_YR_N`` lateral forces from the rail on the wheel (positive left),
  ``<ws>_sumY_N`` = YL + YR (track-shifting / guiding force of the wheelset, EN 14363 ΣY),
  ``<ws>_YQL``, ``<ws>_YQR`` flange-climbing ratios (lateral force toward the track centre
  over the wheel load), ``<ws>_xixL``, ``<ws>_xiyL``, ``<ws>_spinL_1_m`` (and R) creepages
  of the tread contact, ``<ws>_flangeL_N`` (and R) normal force of the flange slot
* ``<car>_bogie<k>_ay_m_s2`` bogie-frame lateral acceleration, ``<car>_bogie<k>_y_m``
* ``<car>_carbody_y_m``, ``<car>_carbody_yaw_rad``, ``<car>_carbody_roll_rad``
* ``<car>_<point>_ax_m_s2``, ``_ay_m_s2``, ``_az_m_s2`` floor accelerations at the
  measurement points (``p1``, ``p2``) **as a floor-mounted accelerometer reads them**
  (:func:`accelerometer_signal`): the specific force in the carbody's own axes (x toward
  the car's own front end, y to its own left, z up, all turned with the carbody), so the
  lateral signal includes g·sin φ of the carbody roll (and the longitudinal one −g·sin θ
  of its pitch); the vertical one has its static 1 g removed (the reading minus g). These
  are the signals every comfort index uses (ISO 2631-1, EN 12299 and Sperling evaluate the
  floor accelerations in the vehicle's axes). A reversed car reports like a forward one.
* ``<car>_<point>_ax_kin_m_s2``, ``_ay_kin_m_s2``, ``_az_kin_m_s2``: the kinematic
  acceleration of the same point in the track axes (x, y turned to the car's own
  direction like the accelerometer's), without gravity: what the motion alone gives.

On a curved track (a layout, :mod:`mbs.curve`) the body coordinates (``_y_m``, ``_yaw_rad``,
``_roll_rad``) are those in the body's car frame and the wheel/rail quantities those of the
track at each wheelset: ``<ws>_yrel_m`` relative to the curved centre line in the canted
section, Q and Y along the normal and in the plane of the canted track there; and these
columns are added: ``<ws>_station_m`` (the wheelset's track position), ``<ws>_aoa_rad``
(angle of attack: the wheelset's yaw relative to the rails, positive turning its front to
the left), ``<ws>_TgammaL_N`` (and R: the wear number Tγ = −(Fx ξx + Fy ξy) of the wheel's
contacts, the creep forces' dissipation per metre rolled) and ``<bogie>_yaw_damperL_N``
(and R: the force of the yaw damper of the Maxwell element along the track, as exudyn
reports it for the damper connector: c × the velocity of its carbody end relative to its
internal point, positive when that end moves forward).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from railval.errors import InputError
from railval.units import GRAVITY     # the gravity the model applies


def accelerometer_signal(acc, roll, pitch, yaw, g: float = GRAVITY):
    """What a floor-mounted accelerometer reads: the specific force in the body's axes.

    An accelerometer measures the specific force f = a − g_vec (the acceleration minus
    the gravitational acceleration g_vec = (0, 0, −g); at rest it reads +g upward), along
    its own axes, which turn with the body it is fixed to. ISO 2631-1:1997 and EN 12299:2009
    evaluate the accelerations measured on the vehicle floor in the vehicle's own axes, so
    the lateral comfort signal contains the gravity component of the carbody roll:
    ``f_y ≈ a_y + g φ`` for small angles (φ positive lifting the left side, y to the left:
    a carbody rolled left side up by φ reads +g φ toward the left).

    Parameters
    ----------
    acc : array_like, shape (n, 3)
        Kinematic acceleration (x, y, z) of the point in the track axes [m/s²] (x
        forward, y left, z up).
    roll, pitch, yaw : array_like, shape (n,)
        The body's Tait–Bryan angles about x, y, z [rad], rotation R = Rx(roll) Ry(pitch)
        Rz(yaw) from body to track axes (exudyn's Rxyz convention).
    g : float
        Gravitational acceleration [m/s²].

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        ``(f_x, f_y, f_z − g)`` [m/s²]: the specific force along the body's x, y, z axes,
        the vertical one with its static 1 g removed (so the column is centred like the
        kinematic one; the comfort weightings' band limiting removes a constant anyway).
        For small angles: f_x ≈ a_x − g·pitch, f_y ≈ a_y + g·roll, f_z − g ≈ a_z.
    """
    a = np.atleast_2d(np.asarray(acc, dtype=float))
    fx, fy, fz = a[:, 0], a[:, 1], a[:, 2] + g
    ca, sa = np.cos(roll), np.sin(roll)
    cb, sb = np.cos(pitch), np.sin(pitch)
    cc, sc = np.cos(yaw), np.sin(yaw)
    # Rᵀ f = Rz(yaw)ᵀ Ry(pitch)ᵀ Rx(roll)ᵀ f
    y1, z1 = ca * fy + sa * fz, -sa * fy + ca * fz
    x2, z2 = cb * fx - sb * z1, sb * fx + cb * z1
    x3, y3 = cc * x2 + sc * y1, -sc * x2 + cc * y1
    return np.stack([x3, y3, z2 - g], axis=1)


@dataclass
class RunResult:
    """Outcome of one simulation run.

    ``status`` is ``ok``, ``diverged`` or ``derailed``; for the latter two ``event_time_s``,
    ``event_body`` and ``reason`` say when, where and why. ``history`` holds the time
    histories up to the end (or the event). ``wall_time_s`` is the solver's wall time."""

    status: str
    history: pd.DataFrame
    t_end_s: float
    event_time_s: float | None = None
    event_body: str | None = None
    reason: str | None = None
    wall_time_s: float = 0.0
    meta: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def simulated_s(self) -> float:
        t = self.history["time_s"]
        return float(t.iloc[-1] - t.iloc[0]) if len(t) > 1 else 0.0

    @property
    def wall_per_sim_s(self) -> float:
        return self.wall_time_s / self.simulated_s if self.simulated_s > 0 else float("nan")

    def stationary_window(self) -> tuple:
        """``(i0, i1)``: the samples during which every wheelset of the vehicle is on the
        stationary part of the track (between a synthesised track's fades:
        :func:`irregularities.stationary_range`, recorded by :func:`mbs.simulate.simulate`
        as ``meta["stationary_m"]`` with the wheelsets' frame positions
        ``meta["wheelset_x_m"]``; :func:`vehicle_window`). The whole history when the run
        does not record them (a model run outside :func:`mbs.simulate.simulate`)."""
        xr, xs = self.meta.get("stationary_m"), self.meta.get("wheelset_x_m")
        if not xr or not xs or "distance_m" not in self.history:
            return (0, len(self.history))
        return vehicle_window(self.history["distance_m"].to_numpy(), list(xs.values()), xr)

    def summary(self) -> dict:
        """Status, simulated and wall time, and the run's largest wheelset shift relative
        to the track [mm], largest instantaneous Y/Q and r.m.s. floor accelerations
        [m/s²] over :meth:`stationary_window` (the fades of a synthesised track and the
        run-in excluded, as the analyses take them; ``window_m``: the track positions of
        the leading wheelset over it, ``window_samples``: its samples). A window with no
        samples (a run shorter than the stationary track's vehicle length) gives no
        statistics, and says so in ``window_note``."""
        out = {"status": self.status, "simulated_s": self.simulated_s,
               "wall_time_s": self.wall_time_s,
               "real_time_factor": (self.simulated_s / self.wall_time_s
                                    if self.wall_time_s > 0 else float("nan"))}
        i0, i1 = self.stationary_window()
        h = self.history.iloc[i0:i1]
        out["window_samples"] = [int(i0), int(i1)]
        if "distance_m" in h and len(h):
            lead = max((self.meta.get("wheelset_x_m") or {"": 0.0}).values())
            out["window_m"] = [float(h["distance_m"].iloc[0] + lead),
                               float(h["distance_m"].iloc[-1] + lead)]
        if i1 <= i0:
            out["window_note"] = ("no sample with the whole vehicle on the stationary "
                                  "track: a longer run (or track) is needed")
        ycols = [c for c in h.columns if c.endswith("_yrel_m")]
        if ycols and len(h):
            out["max_wheelset_lateral_mm"] = float(np.abs(h[ycols].to_numpy()).max() * 1e3)
        yq = [c for c in h.columns if c.endswith(("_YQL", "_YQR"))]
        if yq and len(h):
            out["max_Y_over_Q"] = float(np.nanmax(h[yq].to_numpy()))
            check = self.meta.get("derailment_check")
            if check:
                out["derailment_check"] = dict(check)
        for c in h.columns:
            if c.endswith("_ay_m_s2") and "_p" in c and len(h):
                out[f"rms_{c}"] = float(np.sqrt(np.mean(h[c].to_numpy() ** 2)))
        if self.status != "ok":
            out.update(event_time_s=self.event_time_s, event_body=self.event_body,
                       reason=self.reason)
        return out


def sample_window(distance_m, x_frame_m: float, x_range) -> tuple:
    """``(i0, i1)``: the samples ``i0 ≤ i < i1`` of a history at which a body at frame
    position ``x_frame_m`` [m] is inside ``x_range`` = (lo, hi) [m] of track position,
    ``lo ≤ distance_m + x_frame_m ≤ hi`` (``distance_m`` the frame origin's track
    position); ``(0, 0)`` if it never is. ``distance_m`` must be non-decreasing (a vehicle
    running forward), so the window is one block."""
    d = np.asarray(distance_m, dtype=float)
    lo, hi = (float(v) for v in x_range)
    if d.size > 1 and np.any(np.diff(d) < 0):
        raise InputError("sample window", "distance_m", "decreasing",
                         "a non-decreasing track position of the frame (a forward run)")
    inside = np.flatnonzero((d + x_frame_m >= lo) & (d + x_frame_m <= hi))
    if inside.size == 0:
        return (0, 0)
    return (int(inside[0]), int(inside[-1]) + 1)


def vehicle_window(distance_m, x_frames_m, x_range) -> tuple:
    """``(i0, i1)``: the samples during which all bodies at frame positions
    ``x_frames_m`` [m] (a car's or a train's wheelsets) are inside ``x_range`` [m] of
    track position at once — the rear one past its start, the front one not yet past its
    end (:func:`sample_window` of each); ``(0, 0)`` if never."""
    xs = [float(x) for x in x_frames_m]
    rear = sample_window(distance_m, min(xs), x_range)
    front = sample_window(distance_m, max(xs), x_range)
    i0, i1 = max(rear[0], front[0]), min(rear[1], front[1])
    if rear[1] == 0 or front[1] == 0 or i1 <= i0:
        return (0, 0)
    return (i0, i1)


def _col(name: str) -> str:
    return name.replace(".", "_")


def collect_result(model, status, event_time, event_body, reason, wall_time_s, t_end):
    """Build the :class:`RunResult` of a finished (or stopped) run from the stored sensor
    data; wheel/rail forces are re-evaluated at the sample times with the same contact
    functions the solver used."""
    mbs = model.mbs
    sens = model._sensors

    def data(key):
        d = np.asarray(mbs.GetSensorStoredData(sens[key]))
        return d

    first = data((model.layout.bodies[0].name, "pos"))
    t = first[:, 0]
    n = len(t)
    cols = {"time_s": t}
    speed = model.speed
    cols["distance_m"] = np.array([speed.s(ti) for ti in t]) + model.start_m
    cols["speed_m_s"] = np.array([speed.v(ti) for ti in t])

    def trimmed(key):
        d = data(key)
        return d[:n, 1:]

    layout = model.layout
    for b in layout.bodies:
        base = _col(b.name)
        pos = trimmed((b.name, "pos"))
        rot = model.track_angles(b.name, trimmed((b.name, "rot"))[:, 3:6])
        if b.kind == "wheelset":
            cols[f"{base}_y_m"] = pos[:, 1]
            cols[f"{base}_yaw_rad"] = rot[:, 2]
            cols[f"{base}_roll_rad"] = rot[:, 0]
        elif b.kind == "bogie":
            cols[f"{base}_y_m"] = pos[:, 1]
            cols[f"{base}_ay_m_s2"] = trimmed((b.name, "acc"))[:, 1]
        else:
            cols[f"{base}_y_m"] = pos[:, 1]
            cols[f"{base}_yaw_rad"] = rot[:, 2]
            cols[f"{base}_roll_rad"] = rot[:, 0]

    # wheel/rail forces at the sample times
    contacts = model.contacts
    if getattr(model, "curve", None) is not None:
        _curve_columns(model, cols, n, t, trimmed)
    else:
        for w, ws in enumerate(layout.wheelsets):
            name = ws.body
            base = _col(name)
            assert contacts.names[w] == name
            pos = trimmed((name, "pos")).copy()
            pos[:, 2] -= model._sink.get(name, 0.0)   # relative to the nominal centred pose
            rot = model.track_angles(name, trimmed((name, "rot"))[:, 3:6])
            vel = trimmed((name, "vel"))
            om = trimmed((name, "omega"))
            x_nom = model._ws_x[name] + model.start_m
            out = np.zeros((n, 13))
            for i in range(n):
                V = cols["speed_m_s"][i]
                x = cols["distance_m"][i] - model.start_m + x_nom + pos[i, 0]
                acc = speed.a(t[i])
                r_spin = contacts.spin_radius(w)    # the run's nominal spin (free rolling)
                contacts.evaluate(w, V, V / r_spin, acc / r_spin, pos[i], rot[i], vel[i],
                                  om[i], x)
                rails = contacts.rails(w)
                out[i, 0:4] = contacts.wheel_forces(w)
                out[i, 4] = 0.5 * (rails[0] + rails[1])
                det = contacts.details(w)
                out[i, 5:8] = det[0, 0, 3:6]
                out[i, 8:11] = det[1, 0, 3:6]
                out[i, 11] = det[0, 1, 0]
                out[i, 12] = det[1, 1, 0]
            _wheel_columns(cols, base, out, cols[f"{base}_y_m"] - out[:, 4])

    orient = layout.meta.get("car_orientation", {})
    for p in layout.points:
        acc = trimmed((p.car, p.name))
        ang = model.track_angles(p.body, trimmed((p.body, "rot"))[:, 3:6])
        meter = accelerometer_signal(acc, ang[:, 0], ang[:, 1], ang[:, 2])
        # the car's own axes: a reversed car (orientation −1) has x and y turned by 180°
        sign = -1.0 if orient.get(p.car, 1) < 0 else 1.0
        base = f"{_col(p.car)}_{p.name}"
        cols[f"{base}_ax_m_s2"] = sign * meter[:, 0]
        cols[f"{base}_ay_m_s2"] = sign * meter[:, 1]
        cols[f"{base}_az_m_s2"] = meter[:, 2]
        cols[f"{base}_ax_kin_m_s2"] = sign * acc[:, 0]
        cols[f"{base}_ay_kin_m_s2"] = sign * acc[:, 1]
        cols[f"{base}_az_kin_m_s2"] = acc[:, 2]

    history = pd.DataFrame(cols)
    return RunResult(status=status, history=history, t_end_s=t_end,
                     event_time_s=event_time, event_body=event_body, reason=reason,
                     wall_time_s=wall_time_s,
                     meta={"solver": model.settings.as_dict(), "mu": model.mu,
                           "creep_law": model.creep.describe()})


def _wheel_columns(cols: dict, base: str, out, yrel) -> None:
    """A wheelset's wheel/rail columns from its per-sample array ``out`` (columns 0–3:
    Q_L, Q_R, Y_L, Y_R [N]; 5–7 and 8–10: ξx, ξy, spin of the left and right tread; 11,
    12: the flange loads [N]) and its shift relative to the track ``yrel`` [m]."""
    cols[f"{base}_yrel_m"] = yrel
    cols[f"{base}_QL_N"], cols[f"{base}_QR_N"] = out[:, 0], out[:, 1]
    cols[f"{base}_YL_N"], cols[f"{base}_YR_N"] = out[:, 2], out[:, 3]
    cols[f"{base}_sumY_N"] = out[:, 2] + out[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        cols[f"{base}_YQL"] = np.where(out[:, 0] > 0, -out[:, 2] / out[:, 0], np.nan)
        cols[f"{base}_YQR"] = np.where(out[:, 1] > 0, out[:, 3] / out[:, 1], np.nan)
    cols[f"{base}_xixL"], cols[f"{base}_xiyL"], cols[f"{base}_spinL_1_m"] = out[:, 5:8].T
    cols[f"{base}_xixR"], cols[f"{base}_xiyR"], cols[f"{base}_spinR_1_m"] = out[:, 8:11].T
    cols[f"{base}_flangeL_N"], cols[f"{base}_flangeR_N"] = out[:, 11], out[:, 12]


def _curve_columns(model, cols, n, t, trimmed):
    """The wheel/rail columns of a run on a curved track (module docstring): every
    sample re-evaluated from the wheelset nodes' coordinates and rates with the solver's
    own curved-track contact (:meth:`mbs.wheel_rail.WheelRailContacts.evaluate_nodes`),
    the forces turned into the canted track plane at each wheelset."""
    import mbs.contact_kernel as ck
    from mbs.curve import C_TH, L_PSI, L_Y
    contacts = model.contacts
    layout = model.layout
    speed = model.speed
    crv = model.curve.crv
    s_t = cols["distance_m"] - model.start_m
    V = cols["speed_m_s"]
    acc = np.array([speed.a(ti) for ti in t]) if speed.rate != 0.0 else np.zeros(n)
    for w, ws in enumerate(layout.wheelsets):
        name = ws.body
        base = _col(name)
        q6 = trimmed((name, "rot"))
        qt6 = trimmed((name, "coord_t"))
        x_nom = model._ws_x[name] + model.start_m
        out = np.zeros((n, 17))
        for i in range(n):
            contacts.evaluate_nodes(w, V[i], acc[i], s_t[i], q6[i], qt6[i])
            det = contacts.details(w)
            rails = contacts.rails(w)
            loc = contacts.local(w)
            th = crv[w, C_TH]
            c, s = math.cos(th), math.sin(th)
            fy, fz = det[:, :, 1], det[:, :, 2]
            Y = (c * fy + s * fz).sum(axis=1)
            Q = (-s * fy + c * fz).sum(axis=1)
            tg = -(det[:, :, ck.D_FX] * det[:, :, 3]
                   + det[:, :, ck.D_FY] * det[:, :, 4]).sum(axis=1)
            out[i, 0:2] = Q
            out[i, 2:4] = Y
            out[i, 4] = loc[L_Y] - 0.5 * (rails[0] + rails[1])
            out[i, 5:8] = det[0, 0, 3:6]
            out[i, 8:11] = det[1, 0, 3:6]
            out[i, 11] = det[0, 1, 0]
            out[i, 12] = det[1, 1, 0]
            out[i, 13] = loc[L_PSI]
            out[i, 14:16] = tg
            out[i, 16] = s_t[i] + x_nom + q6[i, 0]
        _wheel_columns(cols, base, out, out[:, 4])
        cols[f"{base}_station_m"] = out[:, 16]
        cols[f"{base}_aoa_rad"] = out[:, 13]
        cols[f"{base}_TgammaL_N"], cols[f"{base}_TgammaR_N"] = out[:, 14], out[:, 15]
    for m in layout.maxwells:
        key = ("maxwell", m.name)
        if key in model._sensors:
            cols[f"{_col(m.name)}_N"] = trimmed(key)[:, m.axis]
