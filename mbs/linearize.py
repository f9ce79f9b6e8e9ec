"""Eigenvalues of the nonlinear model linearised about centred running, and its Hopf speed.

exudyn's ``ComputeLinearizedSystem`` gives the mass, stiffness and damping matrices of
the ODE2 coordinates at the current state (the static equilibrium of steady rolling): the
native suspension elements and the wheel/rail contact user functions (creep forces and
their velocity derivatives included) are differentiated numerically. The damped
eigenvalues follow from the generalised eigenproblem of the first-order pencil

    [ 0   I ] [q]      [ I  0 ] [q]
    [-K  -D ] [v] = s  [ 0  M ] [v]

solved with LAPACK (``scipy.linalg.eig``); the zero-mass coordinates of the Maxwell
elements' internal points give infinite eigenvalues, which are discarded, and the free
wheelset spin angles give s = 0, which is not oscillatory and not an instability.

Every oscillatory mode is kept, at **every frequency** (no "low-frequency" limit: the
optimised designs are limited by 15–17 Hz wheelset-dominated modes). Each mode carries the
shares of its kinetic energy T = ½ v̂ᴴ M v̂ (v̂ the velocity part of the eigenvector)

* by body kind over **all** coordinates (``energy_carbody``, ``energy_bogie``,
  ``energy_wheelset``; they sum to 1), the shares an engineer reads a mode by, and
* by body kind over the lateral-plane coordinates only (lateral, yaw, roll: the 17 DOFs of
  the linear model, :mod:`mbs.linear`; ``share_carbody`` … normalised by the lateral-plane
  energy ``share_lateral``), which compare one to one with the 17-DOF model's classes.

The **Hopf speed** (:func:`hopf_speed`) is the lowest speed at which the largest real part
of the oscillatory eigenvalues, g(V) = max Re s, crosses zero: g on a grid of speeds, then
Brent's root search (``scipy.optimize.brentq``) on g between the last grid speed with
g < 0 and the first with g > 0. g is continuous in V (eigenvalues are continuous in the
matrix entries) though its slope jumps where another mode becomes the least damped, and
Brent's method needs only continuity and the sign change. The limiting mode is the one
with the largest real part at the root.

Creep law of the linearisation: Kalker's linear theory (``"linear"``, unsaturated) by
default — the small-creepage limit every law of :mod:`mbs.creep` must reduce to, and the
creep of the 17-DOF model. Another law may be given; its numerical derivative at zero
creepage is then what the eigenvalues see (Polach's combined coefficient is not
differentiable there: its value depends on the direction of the creepage).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
import scipy.linalg

from railval.errors import InputError
from railval.units import KMH

#: coordinate slots of a rigid body node: u, y, z, roll, pitch, yaw
LATERAL_SLOTS = (1, 3, 5)
BODY_KINDS = ("carbody", "bogie", "wheelset")
#: below this damped frequency [Hz] an eigenvalue counts as real (creep relaxation,
#: Maxwell points, the spin angles' s = 0)
MIN_FREQUENCY_HZ = 0.05
#: default search range and grid step of the Hopf speed [m/s]
HOPF_SPEED_RANGE_M_S = (50.0 * KMH, 800.0 * KMH)
HOPF_GRID_STEP_M_S = 10.0 * KMH
#: tolerance of the root search [m/s]
HOPF_XTOL_M_S = 0.01 * KMH


@dataclass
class Mode:
    """One eigenmode: eigenvalue ``s`` [1/s], damped frequency [Hz], damping ratio [-],
    kinetic-energy shares by body kind over all coordinates (``energy_*``) and over the
    lateral-plane coordinates (``share_*``, normalised by ``share_lateral``, the
    lateral-plane part of the whole kinetic energy); module docstring."""

    s: complex
    frequency_hz: float
    damping_ratio: float
    share_carbody: float
    share_bogie: float
    share_wheelset: float
    share_lateral: float
    share_carbody_y: float
    share_carbody_yaw: float
    share_carbody_roll: float
    energy_carbody: float = 0.0
    energy_bogie: float = 0.0
    energy_wheelset: float = 0.0

    @property
    def kind(self) -> str:
        """``carbody`` if the carbody holds most of the lateral kinetic energy, else
        ``bogie`` (bogie frames and wheelsets: hunting)."""
        return "carbody" if self.share_carbody >= 0.5 else "bogie"

    @property
    def dominant_body(self) -> str:
        """The body kind holding the largest share of the whole kinetic energy."""
        shares = {k: getattr(self, f"energy_{k}") for k in BODY_KINDS}
        return max(shares, key=shares.get)

    def as_dict(self) -> dict:
        """JSON-ready (``s`` as ``real``/``imag`` [1/s])."""
        d = asdict(self)
        s = d.pop("s")
        d.update(real_1_s=float(s.real), imag_1_s=float(s.imag), kind=self.kind,
                 dominant_body=self.dominant_body)
        return d


def linear_matrices(model):
    """(M, K, D) of the model at its current (static) state; see module docstring."""
    if model.status == "built":
        model.solve_static()
    s = model._simulation_settings(1.0)
    M, K, D = model.mbs.ComputeLinearizedSystem(s)
    return np.asarray(M), np.asarray(K), np.asarray(D)


def _pencil(M, K, D):
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -D]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    return A, B


def eigenvalues(model) -> np.ndarray:
    """The finite eigenvalues [1/s] of the linearised model (no eigenvectors)."""
    A, B = _pencil(*linear_matrices(model))
    w = scipy.linalg.eig(A, B, right=False)
    return w[np.isfinite(w)]


def modes(model, min_frequency_hz: float = MIN_FREQUENCY_HZ,
          lateral_only: bool = True) -> list:
    """Damped eigenmodes of the linearised model, oscillatory ones above
    ``min_frequency_hz`` (at every frequency), lateral ones only (kinetic energy mostly
    in lateral, yaw and roll coordinates) unless ``lateral_only`` is False; sorted by
    frequency."""
    M, K, D = linear_matrices(model)
    n = M.shape[0]
    w, V = scipy.linalg.eig(*_pencil(M, K, D))
    groups = _coordinate_groups(model)
    out = []
    for j in range(w.size):
        s = w[j]
        if not np.isfinite(s) or s.imag <= 2 * np.pi * min_frequency_hz:
            continue
        vel = V[n:, j]
        e = np.real(np.conj(vel) * (M @ vel))
        total = e.sum()
        if total <= 0:
            continue
        share = {k: e[idx].sum() / total for k, idx in groups.items()}
        mode = Mode(s=complex(s), frequency_hz=float(s.imag / (2 * np.pi)),
                    damping_ratio=float(-s.real / abs(s)),
                    share_carbody=0.0, share_bogie=0.0, share_wheelset=0.0,
                    share_lateral=share["lateral"], share_carbody_y=share["carbody_y"],
                    share_carbody_yaw=share["carbody_yaw"],
                    share_carbody_roll=share["carbody_roll"],
                    energy_carbody=share["carbody_all"], energy_bogie=share["bogie_all"],
                    energy_wheelset=share["wheelset_all"])
        lat = share["lateral"]
        if lat > 0:
            mode.share_carbody = share["carbody_lat"] / lat
            mode.share_bogie = share["bogie_lat"] / lat
            mode.share_wheelset = share["wheelset_lat"] / lat
        if lateral_only and lat < 0.5:
            continue
        out.append(mode)
    out.sort(key=lambda m: m.frequency_hz)
    return out


def _coordinate_groups(model) -> dict:
    keys = ["lateral", "carbody_y", "carbody_yaw", "carbody_roll"]
    keys += [f"{k}_{g}" for k in BODY_KINDS for g in ("lat", "all")]
    idx = {k: [] for k in keys}
    for b in model.layout.bodies:
        i0 = model.mbs.GetNodeODE2Index(model.nodes[b.name])
        # wheelset nodes: slots (y, roll, −yaw) — their body frame has z along the axle
        slots = (1, 3, 4) if b.kind == "wheelset" else LATERAL_SLOTS
        lat = [i0 + k for k in slots]
        idx["lateral"] += lat
        idx[f"{b.kind}_lat"] += lat
        idx[f"{b.kind}_all"] += [i0 + k for k in range(6)]
        if b.kind == "carbody":
            idx["carbody_y"].append(i0 + 1)
            idx["carbody_yaw"].append(i0 + 5)
            idx["carbody_roll"].append(i0 + 3)
    return {k: np.array(v, dtype=int) for k, v in idx.items()}


# --------------------------------------------------------------------------- Hopf speed
def linearized_model(design, speed_m_s: float, wheel: str = "worn", vehicle: str = "car",
                     leading: str = "Mc", creep_law: str = "linear",
                     creep_options: dict | None = None, mu: float | None = None,
                     tables: dict | None = None, creep_at_static_load: bool = False):
    """The exudyn model of ``design`` at constant ``speed_m_s`` [m/s] on perfect track,
    ready to linearise (:func:`linear_matrices` solves its static equilibrium).

    ``tables`` (``{wheelset body: ContactTable}``) replaces the profiles area's tables
    (e.g. an analytic cone, for tests), as in :func:`mbs.simulate.build_model`;
    ``creep_at_static_load`` holds Kalker's coefficients at the static wheel load (the
    linear theory of the 17-DOF model; :class:`mbs.wheel_rail.WheelRailContacts`)."""
    import irregularities as irr
    from mbs.simulate import RunSpec, build_model
    from mbs.speed import SpeedProfile

    spec = RunSpec(speed=SpeedProfile.constant(float(speed_m_s)), vehicle=vehicle,
                   leading=leading, wheel=wheel, creep_law=creep_law,
                   creep_options={} if creep_options is None else dict(creep_options),
                   mu=mu, creep_at_static_load=bool(creep_at_static_load))
    return build_model(design, irr.Track.zero(), spec, tables=tables)


def least_stable(ws, min_frequency_hz: float = MIN_FREQUENCY_HZ) -> tuple[float, float]:
    """(largest real part [1/s], its damped frequency [Hz]) among the oscillatory
    eigenvalues ``ws`` (imaginary part above 2π ``min_frequency_hz``)."""
    w = np.asarray(ws)
    osc = w[w.imag > 2 * np.pi * min_frequency_hz]
    if osc.size == 0:
        return -math.inf, math.nan
    j = int(np.argmax(osc.real))
    return float(osc[j].real), float(osc[j].imag / (2 * np.pi))


@dataclass
class HopfResult:
    """Hopf speed of the linearised exudyn model (SI). ``speed_m_s`` is None when
    g = max Re s stays negative over the search range (``note`` says so); ``mode`` is
    the limiting mode at the root. ``grid_*`` are the scan (speeds, g, frequency of the
    least-stable mode); ``max_real_divergence_1_s`` the largest real part of the
    non-oscillatory eigenvalues at the root (> 0 would be a divergence, not a Hopf
    point)."""

    speed_m_s: float | None
    mode: Mode | None
    bracket_m_s: tuple | None
    note: str
    wheel: str
    vehicle: str
    creep_law: str
    min_frequency_hz: float
    grid_speed_m_s: np.ndarray = field(repr=False)
    grid_max_real_1_s: np.ndarray = field(repr=False)
    grid_frequency_hz: np.ndarray = field(repr=False)
    max_real_divergence_1_s: float | None = None
    evaluations: int = 0

    @property
    def criterion(self) -> str:
        return (f"Hopf point of the exudyn model linearised about centred running "
                f"({self.wheel} wheel, {self.vehicle}, {self.creep_law} creep): lowest "
                f"speed where the largest real part of the oscillatory eigenvalues "
                f"(all frequencies > {self.min_frequency_hz:g} Hz) crosses 0")

    def to_json(self) -> dict:
        """Edge units (km/h); the limiting mode with its energy shares."""
        kmh = (lambda v: None if v is None else float(v) / KMH)  # noqa: E731
        m = self.mode
        d = {"speed_kmh": kmh(self.speed_m_s), "criterion": self.criterion,
             "note": self.note, "wheel": self.wheel, "vehicle": self.vehicle,
             "creep_law": self.creep_law, "min_frequency_hz": self.min_frequency_hz,
             "bracket_kmh": None if self.bracket_m_s is None
             else [kmh(v) for v in self.bracket_m_s],
             "frequency_hz": None if m is None else m.frequency_hz,
             "energy_share": None if m is None else
             {k: getattr(m, f"energy_{k}") for k in BODY_KINDS},
             "dominant_body": None if m is None else m.dominant_body,
             "mode": None if m is None else m.as_dict(),
             "max_real_divergence_1_s": self.max_real_divergence_1_s,
             "evaluations": self.evaluations,
             "grid": {"speed_kmh": (self.grid_speed_m_s / KMH).tolist(),
                      "max_real_1_s": self.grid_max_real_1_s.tolist(),
                      "frequency_hz": self.grid_frequency_hz.tolist()}}
        return d


def hopf_speed(design, wheel: str = "worn", speed_min_m_s: float | None = None,
               speed_max_m_s: float | None = None, step_m_s: float = HOPF_GRID_STEP_M_S,
               xtol_m_s: float = HOPF_XTOL_M_S, vehicle: str = "car", leading: str = "Mc",
               creep_law: str = "linear", creep_options: dict | None = None,
               mu: float | None = None, min_frequency_hz: float = MIN_FREQUENCY_HZ,
               tables: dict | None = None,
               creep_at_static_load: bool = False) -> HopfResult:
    """Hopf speed [m/s] of ``design`` linearised about centred running (module docstring).

    Parameters
    ----------
    design : mbs.params.Design
    wheel, vehicle, leading : str
        As :class:`mbs.simulate.RunSpec`.
    speed_min_m_s, speed_max_m_s : float, optional
        Search range [m/s] (default :data:`HOPF_SPEED_RANGE_M_S`, 50–800 km/h).
    step_m_s : float
        Grid step [m/s] of the scan (10 km/h); a pair of eigenvalues that crosses and
        recrosses zero within one step is missed (the grid is in the result).
    xtol_m_s : float
        Tolerance [m/s] of the Brent root search (0.01 km/h).
    creep_law, creep_options, mu : optional
        Contact law of the linearisation (default Kalker's linear theory).
    min_frequency_hz : float
        Eigenvalues with a damped frequency below this [Hz] count as real (0.05 Hz).
    tables : dict, optional
        Contact tables replacing the profiles area's (:func:`linearized_model`).
    creep_at_static_load : bool
        Kalker's coefficients at the static wheel load (:func:`linearized_model`).
    """
    from scipy.optimize import brentq

    src = "hopf_speed"
    lo = HOPF_SPEED_RANGE_M_S[0] if speed_min_m_s is None else speed_min_m_s
    hi = HOPF_SPEED_RANGE_M_S[1] if speed_max_m_s is None else speed_max_m_s
    for name, v in (("speed_min_m_s", lo), ("speed_max_m_s", hi), ("step_m_s", step_m_s),
                    ("xtol_m_s", xtol_m_s), ("min_frequency_hz", min_frequency_hz)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError(src, name, v, "a finite number > 0")
    if not hi > lo:
        raise InputError(src, "speed_max_m_s", hi, f"a speed above speed_min ({lo:g} m/s)")
    count = [0]

    def evaluate(v):
        model = linearized_model(design, v, wheel, vehicle, leading, creep_law,
                                 creep_options, mu, tables, creep_at_static_load)
        try:
            w = eigenvalues(model)
        finally:
            model.release()
        count[0] += 1
        return w

    def g(v):
        return least_stable(evaluate(v), min_frequency_hz)[0]

    n = max(2, int(math.ceil((hi - lo) / step_m_s)) + 1)
    V = np.linspace(lo, hi, n)
    G, F = np.empty(n), np.empty(n)
    k_cross = None
    for i, v in enumerate(V):
        G[i], F[i] = least_stable(evaluate(v), min_frequency_hz)
        if G[i] > 0:
            k_cross = i
            V, G, F = V[:i + 1], G[:i + 1], F[:i + 1]
            break
    common = dict(wheel=wheel, vehicle=vehicle, creep_law=creep_law,
                  min_frequency_hz=float(min_frequency_hz), grid_speed_m_s=V,
                  grid_max_real_1_s=G, grid_frequency_hz=F)
    if k_cross is None:
        return HopfResult(speed_m_s=None, mode=None, bracket_m_s=(float(hi), None),
                          note=f"stable up to {hi / KMH:.0f} km/h (largest real part "
                               f"{G.max():.3g} 1/s on the grid)",
                          evaluations=count[0], **common)
    if k_cross == 0:
        return HopfResult(speed_m_s=None, mode=None, bracket_m_s=(None, float(lo)),
                          note=f"unstable already at {lo / KMH:.0f} km/h (largest real "
                               f"part {G[0]:.3g} 1/s at {F[0]:.2f} Hz): the Hopf speed "
                               "lies below the search range",
                          evaluations=count[0], **common)
    a, b = float(V[k_cross - 1]), float(V[k_cross])
    root = float(brentq(g, a, b, xtol=xtol_m_s))
    model = linearized_model(design, root, wheel, vehicle, leading, creep_law,
                             creep_options, mu, tables, creep_at_static_load)
    try:
        ms = modes(model, min_frequency_hz, lateral_only=False)
        w = eigenvalues(model)
    finally:
        model.release()
    count[0] += 1
    mode = max(ms, key=lambda m: m.s.real)
    real = w[np.abs(w.imag) <= 2 * np.pi * min_frequency_hz]
    note = (f"max Re s crosses 0 between {a / KMH:.0f} and {b / KMH:.0f} km/h (grid "
            f"{step_m_s / KMH:g} km/h), Brent root {root / KMH:.2f} km/h: {mode.frequency_hz:.2f} "
            f"Hz mode, kinetic energy carbody {mode.energy_carbody:.2f} / bogie frames "
            f"{mode.energy_bogie:.2f} / wheelsets {mode.energy_wheelset:.2f}")
    return HopfResult(speed_m_s=root, mode=mode, bracket_m_s=(a, b), note=note,
                      max_real_divergence_1_s=float(real.real.max()) if real.size else None,
                      evaluations=count[0], **common)
