"""Settings of the nonlinear stability analyses: the ramp, the analysis window, the
search tolerances and brackets of the critical-speed methods (:mod:`validation.stability.methods`
describes the methods), as :class:`StabilitySettings`."""

from __future__ import annotations

from dataclasses import dataclass


from railval.errors import InputError
from railval.checks import checked_number
from railval.units import KMH
from validation.common import SolverChoice, check_creep_settings


RAMP_AMPLITUDE_M = 0.010            #: lateral ramp amplitude A [m]
RAMP_LENGTH_M = 20.0                #: ramp length L [m]
RAMP_AT_M = 10.0                    #: track distance where the ramp starts [m]
SMALL_RAMP_AMPLITUDE_M = 0.001      #: the small disturbance of the from_below branch [m]
AMPLITUDE_FLOOR_M = 0.1e-3          #: classifier amplitude floor [m] (see module docstring)
SETTLE_S = 2.0                      #: time after the ramp before the analysis window [s]
RECORD_S = 20.0                     #: analysis window length [s]
TOLERANCE_M_S = 2.0 * KMH           #: bisection tolerance [m/s]
DEFAULT_BRACKET_KMH = {"worn": (300.0, 550.0), "new": (200.0, 500.0)}
COARSE_TOLERANCE_M_S = 10.0 * KMH   #: bisection tolerance of the ramp-down start search
RAMPDOWN_RATES_M_S2 = (0.2, 0.1)    #: deceleration rates of the ramp-down [m/s²]
HUNT_S = 10.0                       #: time at the top speed to develop hunting [s]
APPROACH_RATE_M_S2 = 1.0            #: deceleration to a from_above bifurcation point [m/s²]
BIFURCATION_POINTS = 7              #: default number of speeds of a bifurcation diagram
METHODS = ("ramp", "rampdown", "bifurcation")
#: search band of the dominant (hunting) frequency [Hz]: wheelset and bogie hunting of this
#: car lie at 5–12 Hz; below 1 Hz are the carbody's lateral modes and the slow drift of a
#: fully decayed record, which are not the wheelset's instability
F_RANGE_HZ = (1.0, 20.0)


# --------------------------------------------------------------------------- settings
@dataclass
class StabilitySettings(SolverChoice):
    """How every stability run is made and judged (plain data; recorded with results).

    Lengths in m, times in s. ``vehicle`` ``"car"`` (the design's reference car, as in
    the paper) or ``"train"`` (``leading`` car ``"Mc"``/``"Tc"``); ``wheel`` ``"worn"`` or
    ``"new"``; ``solver`` the :class:`mbs.model.SolverSettings` (None: the model's
    defaults); ``creep_law``, ``creep_options``, ``mu``: the tangential contact (None: the
    design's, else the global default law; :func:`mbs.creep.resolve_creep`);
    ``initial_offsets``: lateral offsets [m] of bodies at the start of every run (body name
    of the layout → m, :meth:`mbs.model.VehicleModel.displace`; e.g. DYTSI's transient),
    None: none."""

    wheel: str = "worn"
    vehicle: str = "car"
    leading: str = "Mc"
    ramp_amplitude_m: float = RAMP_AMPLITUDE_M
    ramp_length_m: float = RAMP_LENGTH_M
    ramp_at_m: float = RAMP_AT_M
    small_ramp_amplitude_m: float = SMALL_RAMP_AMPLITUDE_M
    settle_s: float = SETTLE_S
    record_s: float = RECORD_S
    amplitude_floor_m: float = AMPLITUDE_FLOOR_M
    sustain_ratio: float = 0.8
    f_range_hz: tuple = F_RANGE_HZ
    creep_law: str | None = None
    creep_options: dict | None = None
    mu: float | None = None
    solver: object = None
    initial_offsets: dict | None = None

    def checked(self) -> "StabilitySettings":
        src = "stability settings"
        if self.wheel not in ("new", "worn"):
            raise InputError(src, "wheel", self.wheel, "'new' or 'worn'")
        if self.vehicle not in ("car", "train"):
            raise InputError(src, "vehicle", self.vehicle, "'car' or 'train'")
        if self.leading not in ("Mc", "Tc"):
            raise InputError(src, "leading", self.leading, "'Mc' or 'Tc'")
        for name, unit in (("ramp_amplitude_m", "m"), ("ramp_length_m", "m"),
                           ("small_ramp_amplitude_m", "m"), ("record_s", "s"),
                           ("amplitude_floor_m", "m"), ("sustain_ratio", "-")):
            checked_number(src, name, getattr(self, name), unit)
        checked_number(src, "settle_s", self.settle_s, "s", allow_zero=True)
        checked_number(src, "ramp_at_m", self.ramp_at_m, "m", positive=False)
        if self.record_s < 8.0:
            raise InputError(src, "record_s", self.record_s,
                             "at least 8 s (the classifier needs two windows and a period "
                             "at each edge, at the lowest frequency of f_range_hz)")
        lo, hi = (float(v) for v in self.f_range_hz)
        if not 0 < lo < hi:
            raise InputError(src, "f_range_hz", self.f_range_hz,
                             "(f_min, f_max) in Hz with 0 < f_min < f_max")
        check_creep_settings(self, src)
        return self

