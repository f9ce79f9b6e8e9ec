"""Settings of the nonlinear stability analyses — the ramp, the analysis window, the
search tolerances and brackets of the critical-speed methods (:mod:`validation.stability.methods`
describes the methods) — as declared options (:mod:`railval.options`):
:class:`StabilitySettings` (how every stability run is made and judged),
:class:`CriticalSpeedOptions` (the ``critical_speed`` analysis and ``railval
critical-speed``) and :class:`RampOptions` (the ``ramp`` analysis and ``railval ramp``).
The command line, the campaign and Python read these declarations and nothing else."""

from __future__ import annotations

from dataclasses import dataclass, fields

from mbs.options import ContactSettings, CreepSettings, WheelConditionSettings
from railval.errors import InputError
from railval.limits import MAX_SPEED_KMH
from railval.options import REQUIRED, option
from railval.units import KMH
from validation.common import SolverChoice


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
WHEELS = ("new", "worn")
#: every speed option [km/h]: > 0 and at most railval.limits.MAX_SPEED_KMH
SPEED_BOUNDS_KMH = (0.0, MAX_SPEED_KMH)
#: search band of the dominant (hunting) frequency [Hz]: wheelset and bogie hunting of this
#: car lie at 5–12 Hz; below 1 Hz are the carbody's lateral modes and the slow drift of a
#: fully decayed record, which are not the wheelset's instability
F_RANGE_HZ = (1.0, 20.0)


# --------------------------------------------------------------------------- settings
@dataclass(kw_only=True)
class StabilitySettings(SolverChoice, CreepSettings, ContactSettings,
                        WheelConditionSettings):
    """How every stability run is made and judged (plain data; recorded with results).

    Lengths in m, times in s. ``vehicle`` ``"car"`` (the design's reference car, as in
    the paper) or ``"train"`` (``leading`` car ``"Mc"``/``"Tc"``); ``wheel`` ``"worn"`` or
    ``"new"``; ``time_step_s``/``solver`` the integration (None: the model's defaults;
    :class:`validation.common.SolverChoice`); ``creep_law``, ``creep_options``, ``mu``: the
    tangential contact (None: the design's, else the global default law;
    :class:`mbs.options.CreepSettings`); ``initial_offsets``: lateral offsets [m] of bodies
    at the start of every run (body name of the layout → m,
    :meth:`mbs.model.VehicleModel.displace`; e.g. DYTSI's transient), None: none. The
    fields made by :func:`~railval.options.option` are the analyses' options."""

    wheel: str = option("worn", choices=WHEELS, axis=True,
                        help="wheel profile condition (worn: the paper's stability runs)")
    vehicle: str = option("car", choices=("car", "train"),
                          help="the design's reference car (as in the paper) or the "
                               "four-car train")
    leading: str = option("Mc", choices=("Mc", "Tc"), help="leading car of the train")
    ramp_amplitude_m: float = option(RAMP_AMPLITUDE_M, edge="mm", bounds=(0.0, None),
                                     lo_open=False,
                                     help="amplitude of the lateral ramp (0: no ramp)")
    ramp_length_m: float = option(RAMP_LENGTH_M, unit="m", bounds=(0.0, None),
                                  help="length of the lateral ramp")
    ramp_at_m: float = RAMP_AT_M
    small_ramp_amplitude_m: float = SMALL_RAMP_AMPLITUDE_M
    settle_s: float = option(SETTLE_S, unit="s", bounds=(0.0, None), lo_open=False,
                             help="time after the ramp before the classified record")
    record_s: float = option(RECORD_S, unit="s", bounds=(8.0, None), lo_open=False,
                             help="classified record after the ramp and the settling "
                                  "time (at least 8 s: two windows and a period at each "
                                  "edge at 1 Hz)")
    amplitude_floor_m: float = option(
        AMPLITUDE_FLOOR_M, edge="mm", bounds=(0.0, None), aliases=("--floor",),
        help="limit-cycle amplitude floor: a late amplitude below it counts as decayed "
             "(0.1 mm: ten times the residual motion of a decayed run, so a small "
             "supercritical cycle counts where it is born; 0.5 ignores cycles below half "
             "a millimetre)")
    sustain_ratio: float = 0.8
    f_range_hz: tuple = F_RANGE_HZ
    initial_offsets: dict | None = None

    def checked(self) -> "StabilitySettings":
        """Every field within its declaration, and the cross checks (one
        :class:`InputError` naming the field)."""
        from railval.options import check_declared
        src = "stability settings"
        check_declared(self, src)
        lo, hi = (float(v) for v in self.f_range_hz)
        if not 0 < lo < hi:
            raise InputError(src, "f_range_hz", self.f_range_hz,
                             "(f_min, f_max) in Hz with 0 < f_min < f_max")
        self.check_creep(src)
        return self

    def stability(self) -> "StabilitySettings":
        """The :class:`StabilitySettings` part of an analysis' options (what the runs and
        results record)."""
        if type(self) is StabilitySettings:
            return self
        return StabilitySettings(**{f.name: getattr(self, f.name)
                                    for f in fields(StabilitySettings)})


@dataclass(kw_only=True)
class CriticalSpeedOptions(StabilitySettings):
    """The ``critical_speed`` analysis (:func:`validation.stability.methods.critical_speed`):
    the method, its bracket and tolerance, the ramp-down's start, rates and search, the
    bifurcation speeds, the EN 14363 search, and whether the linear critical speeds are
    computed beside it. Speeds in m/s (km/h at the edges)."""

    method: str = option("ramp", choices=METHODS, axis=True,
                         help="ramp + bisection, speed ramp-down from hunting, or the "
                              "bifurcation diagram")
    speed_min_m_s: float | None = option(
        None, edge="km/h", bounds=SPEED_BOUNDS_KMH,
        help="lower end of the bisection bracket / end of the ramp-down (default 300 "
             "worn, 200 new)")
    speed_max_m_s: float | None = option(
        None, edge="km/h", bounds=SPEED_BOUNDS_KMH,
        help="upper end of the bisection bracket (default 550 worn, 500 new)")
    tolerance_m_s: float = option(TOLERANCE_M_S, edge="km/h", bounds=SPEED_BOUNDS_KMH,
                                  help="bisection tolerance")
    speeds_m_s: tuple | None = option(
        None, edge="km/h", sequence=True, bounds=SPEED_BOUNDS_KMH,
        help="speeds of the bifurcation diagram (default: 7 over the bracket)")
    speed_start_m_s: float | None = option(
        None, edge="km/h", bounds=SPEED_BOUNDS_KMH,
        help="ramp-down / from-above start speed (default: ramp-down: the highest speed "
             "of a coarse ramp search that held a limit cycle; bifurcation: the highest "
             "of the speeds)")
    rates_m_s2: tuple = option(RAMPDOWN_RATES_M_S2, unit="m/s²", sequence=True,
                               bounds=(0.0, None), help="ramp-down deceleration rates")
    rampdown_search_max_m_s: float | None = option(
        None, edge="km/h", bounds=SPEED_BOUNDS_KMH,
        help="ramp-down: top of the coarse ramp search for the hunting state it starts "
             "from (default: the bracket top)")
    rampdown_end_m_s: float | None = option(
        None, edge="km/h", bounds=SPEED_BOUNDS_KMH,
        help="ramp-down: speed where the deceleration ends (default: the bracket bottom)")
    en14363_speed_max_m_s: float | None = option(
        None, edge="km/h", bounds=SPEED_BOUNDS_KMH,
        help="ramp: top of the EN 14363 instability search (default: the bracket top; "
             "the EN limits are usually exceeded well above the limit-cycle onset)")
    en14363_search: bool = option(
        True, id_omit=(True,),
        help="ramp: also bisect for the EN 14363 instability speed, from the runs the "
             "limit-cycle search made (off: the limit-cycle speed only, up to half the "
             "runs fewer; the EN 14363 ratios of the runs made are still reported)")
    include_linear: bool = option(
        True, flag="--linear",
        help="the linear critical speeds beside the result (17-DOF model and the Hopf "
             "speed of the linearised exudyn model)")
    seed_bracket: bool = option(
        True, id_omit=(True,),
        help="ramp (and the ramp-down's start search): start the limit-cycle search from "
             "the bracket between the linear critical speeds (Hopf of the linearised "
             "exudyn model, 17-DOF; needs --linear), widened toward the declared bracket "
             "until its lower end decays and its upper end hunts, and the EN 14363 search "
             "from the bracket the runs already made leave (off: both from the declared "
             "bracket's ends, the search before issue 19)")
    early_stop: bool = option(
        True, id_omit=(True,),
        help="end a run as soon as its leading wheelset has decayed (half peak-to-peak "
             "below a tenth of the amplitude floor over 2 s and still shrinking, after at "
             "least 8 s of record): its verdict is decided (off: every run to the end of "
             "its record)")
    chain_from_above: bool = option(
        True, id_omit=(True,),
        help="bifurcation: the from_above points in one run, each held in turn on the way "
             "down, starting from the settled state of the point above (off: each point "
             "its own run from the start speed)")

    def checked(self) -> "CriticalSpeedOptions":
        super().checked()
        src = "critical-speed options"
        if self.ramp_amplitude_m <= 0:
            raise InputError(src, "ramp_amplitude_mm", self.ramp_amplitude_m * 1e3,
                             "an amplitude > 0 [mm] (the disturbance of the runs)")
        lo, hi = self.speed_min_m_s, self.speed_max_m_s
        if lo is not None and hi is not None and not hi > lo:
            raise InputError(src, "speed_max_kmh", hi / KMH,
                             f"a speed above speed_min_kmh ({lo / KMH:g} km/h)")
        lowest = lo if lo is not None else DEFAULT_BRACKET_KMH[self.wheel][0] * KMH
        if self.en14363_speed_max_m_s is not None and \
                not self.en14363_speed_max_m_s > lowest:
            raise InputError(src, "en14363_speed_max_kmh", self.en14363_speed_max_m_s / KMH,
                             f"a speed above the bottom of the bracket "
                             f"({lowest / KMH:g} km/h)")
        return self


@dataclass(kw_only=True)
class RampOptions(StabilitySettings):
    """The ``ramp`` analysis (:func:`validation.stability.runs.ramp_run` at one speed,
    the paper's Figure 7): the speed (a campaign axis; a list on the command line) and an
    initial lateral offset of the leading wheelset (a transient, e.g. DYTSI's)."""

    speed_m_s: float = option(REQUIRED, edge="km/h", axis=True, flag="--speeds",
                              bounds=SPEED_BOUNDS_KMH, help="running speed")
    initial_offset_m: float | None = option(
        None, edge="mm",
        help="lateral offset of the leading wheelset at the start: a transient (default "
             "none)")




@dataclass(kw_only=True)
class LinearOptions(ContactSettings, WheelConditionSettings):
    """The ``linear`` analysis (:func:`mbs.linear.stability.analyse`: the 17-DOF model of
    one design on one wheel): the wheel (a campaign axis; the command line runs both by
    default) and the car of the train (None: the design's reference car)."""

    wheel: str = option("new", choices=WHEELS, axis=True, cli_default=WHEELS,
                        help="wheel profile condition (the least carbody damping on the "
                             "new wheel, the critical speed on the worn one: the paper's)")
    car: str | None = option(None, help="car of the train (default: the design's reference "
                                        "car, M1)")
