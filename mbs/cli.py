"""``railval simulate``: one nonlinear run of a design, time histories and a plot."""

from __future__ import annotations

import json
from dataclasses import dataclass

from mbs.options import ContactSettings, CreepSettings, StepSettings, WheelConditionSettings
from railval import argtypes
from railval.errors import EXIT_OK, EXIT_UNSTABLE
from irregularities.synthesis import TRACK_SCALE_OPTION
from railval.limits import MAX_SPEED_KMH
from railval.options import REQUIRED, add_arguments, from_args, option
from railval.units import KMH


@dataclass(kw_only=True)
class SimulateSettings(StepSettings, CreepSettings, ContactSettings, WheelConditionSettings):
    """The options of ``railval simulate`` (declared once, :mod:`railval.options`): the
    speed, the track and its length, seed and ramp, the vehicle and wheel, the creep law,
    the time step and initial offsets of bodies."""

    speed_m_s: float = option(REQUIRED, edge="km/h", flag="--speed",
                              bounds=(0.0, MAX_SPEED_KMH), help="vehicle speed")
    track: str = option("erri-low", metavar="erri-low|erri-high|ramp|FILE",
                        help="ERRI B176 irregularity (synthesised, --seed), a lateral ramp "
                             "(--ramp-amplitude, --ramp-length at 50 m), or a measured "
                             "track CSV file")
    track_scale: float = option(**TRACK_SCALE_OPTION)
    length_m: float | None = option(
        None, unit="m", bounds=(0.0, None),
        help="track length to run (default: 1000 m, or a track file's whole length)")
    seed: int = option(1, bounds=(0, None), lo_open=False, role="seed",
                       help="seed of the synthesised track")
    ramp_amplitude_m: float = option(0.010, edge="mm",
                                     help="lateral ramp amplitude, 0 for a perfect track")
    ramp_length_m: float = option(20.0, unit="m", bounds=(0.0, None),
                                  help="lateral ramp length")
    vehicle: str = option("car", choices=("car", "train"),
                          help="the single car or the four-car train (Mc, M1, M4, Tc)")
    wheel: str = option("new", choices=("new", "worn"), help="wheel profile condition")
    leading: str = option("Mc", choices=("Mc", "Tc"), help="leading car of the train")
    initial_offsets: dict | None = option(
        None, flag="--initial-offset", key="initial_offset", repeat=True,
        metavar="BODY=MM", parse="mbs.cli:parse_offsets", format="mbs.cli:format_offsets",
        campaign=False,
        help="start with BODY shifted laterally by MM [mm] from the static equilibrium (a "
             "transient, e.g. ws1=0.1); BODY is a layout body such as ws1 or bogie1 of the "
             "car (of the leading car for the train) or a full name such as Mc.ws1")


    def checked(self) -> "SimulateSettings":
        from railval.errors import InputError
        if self.track == "ramp" and self.track_scale != 1.0:
            raise InputError("command line", "track_scale", self.track_scale,
                             "1 with --track ramp (the ramp's size is --ramp-amplitude)")
        return self


def register(sub):
    p = sub.add_parser(
        "simulate", help="run the nonlinear exudyn model of a design on a track",
        description="Simulate a single car or the four-car train of DESIGN (a name such "
                    "as original, case1, case2, or a design file) at constant speed on a "
                    "track, write the time histories (parquet) and a plot of the main "
                    "signals, and print a summary.")
    p.add_argument("design", metavar="DESIGN")
    add_arguments(p, SimulateSettings, lists=False)
    p.add_argument("--out", type=argtypes.output_dir, default=None, metavar="DIR",
                   help="write history.parquet, summary.json and signals.png here")
    p.set_defaults(func=run)


def make_track(kind: str, length_m: float, seed: int, ramp_amplitude_m: float,
               ramp_length_m: float, track_scale: float = 1.0):
    """The track named on the command line (SI arguments; ``track_scale`` the factor on
    a synthesised ERRI track, or on a track file's irregularity)."""
    import irregularities as irr

    if kind in ("erri-low", "erri-high"):
        return irr.erri_track(level=kind.split("-")[1], length_m=length_m, seed=seed,
                              track_scale=track_scale)
    if kind == "ramp":
        return _extend(irr.ramp(ramp_amplitude_m, ramp_length_m, at_m=50.0), length_m)
    track = irr.read_track_csv(kind)
    return track if track_scale == 1.0 else track.scaled(track_scale)


def _extend(track, length_m, dx_m=0.25):
    """``track`` defined from 0 to ``length_m`` on a ``dx_m`` grid (a disturbance holds
    its tail after its own end), so that a run lasts the given length. (Adding a perfect
    track to it would not: a sum with a zero track is the other track unchanged.)"""
    import numpy as np

    import irregularities as irr
    from irregularities.track import DERIVATIVE_KEYS, POSITION_KEYS
    hi = max(length_m, track.x_range[1])
    x = dx_m * np.arange(int(np.ceil(hi / dx_m - 1e-9)) + 1)
    v = track.evaluate(x)
    return irr.Track(0.0, dx_m, [v[k] for k in POSITION_KEYS],
                     [v[k] for k in DERIVATIVE_KEYS], tail=track.tail,
                     meta={"source": "extended", "length_m": float(hi),
                           "part": track.meta})


def run(args) -> int:
    from mbs.params import load_design
    from mbs.simulate import RunSpec, simulate
    from mbs.speed import SpeedProfile

    from mbs.simulate import run_duration
    from railval import limits

    st = from_args(SimulateSettings, args)
    design, state = st.on_wheel_condition(st.on_design(load_design(args.design)))
    st.resolved_creep(design, "command line", ("--creep-law", "--creep-option"))
    synthesised = st.track in ("erri-low", "erri-high", "ramp")
    length = st.length_m if st.length_m is not None or not synthesised else 1000.0
    if length is not None:       # the run's track and time histories fit in memory
        limits.check_run_length(length, st.speed_m_s / KMH,
                                vehicles=4 if st.vehicle == "train" else 1)
    track = make_track(st.track, length, st.seed, st.ramp_amplitude_m, st.ramp_length_m,
                       st.track_scale)
    if not synthesised:          # a track file: the run never covers less than asked
        x0, x1 = track.x_range
        if length is not None:
            limits.check_track_covers(x1 - x0, length, st.track)
        limits.check_run_length(x1 - x0, st.speed_m_s / KMH,
                                vehicles=4 if st.vehicle == "train" else 1)
    car = design.reference_car if st.vehicle == "car" else st.leading
    spec = RunSpec(speed=SpeedProfile.constant(st.speed_m_s), vehicle=st.vehicle,
                   leading=st.leading, wheel=state or st.wheel, **st.creep(),
                   initial_offsets={n if "." in n else f"{car}.{n}": v
                                    for n, v in (st.initial_offsets or {}).items()})
    if st.time_step_s is not None:
        spec.solver.step_s = st.time_step_s
    if not synthesised and length is not None:      # a part of the file: --length of it
        spec.duration_s = spec.speed.time_for_distance(length + 1.0)
    limits.check_simulated_time(run_duration(track, spec), spec.solver.step_s)
    result = simulate(design, track, spec)
    summary = result.summary() if result.ok else status_summary(result.summary())
    summary["design"] = design.name
    summary["speed_kmh"] = st.speed_m_s / KMH
    _print_summary(summary)
    if args.out is not None:
        from mbs.plots import plot_signals
        from railval.io import atomic_save, write_json, write_outputs
        out = args.out
        write_outputs("simulate", [
            (out / "history.parquet",
             lambda p: atomic_save(p, lambda tmp: result.history.to_parquet(tmp))),
            (out / "summary.json",
             lambda p: write_json(p, {"summary": summary, "meta": result.meta})),
            (out / "signals.png", lambda p: plot_signals(result, p))])
        print(f"wrote {out}/history.parquet, summary.json, signals.png")
    return EXIT_OK if result.ok else EXIT_UNSTABLE


#: what the summary of a derailed or diverged run keeps: its status, never numbers
STATUS_KEYS = ("status", "event_time_s", "event_body", "reason")


def status_summary(summary: dict) -> dict:
    """The summary of a run that did not finish ``ok``: status, when, where and why."""
    return {k: summary.get(k) for k in STATUS_KEYS}


def parse_offsets(text, source: str = "command line",
                  field: str = "--initial-offset") -> dict:
    """``"ws1=0.1,Mc.ws3=8"`` (mm; the repeated flag's values joined by commas) →
    ``{"ws1": 1e-4, "Mc.ws3": 0.008}`` [m]; a bad item is one InputError naming the
    field."""
    import math

    from railval.errors import InputError
    out = {}
    items = text if isinstance(text, (list, tuple)) else str(text).split(",")
    for item in items:
        name, sep, value = str(item).partition("=")
        try:
            mm = float(value)
        except ValueError:
            mm = math.nan
        if not sep or not name.strip() or not math.isfinite(mm):
            raise InputError(source, field, item,
                             "BODY=MM, e.g. ws1=0.1 (a body of the vehicle and a lateral "
                             "shift in mm)")
        out[name.strip()] = mm * 1e-3
    return out


def format_offsets(offsets) -> str:
    """The inverse of :func:`parse_offsets`."""
    return ",".join(f"{k}={v * 1e3:g}" for k, v in (offsets or {}).items())


def _print_summary(s: dict):
    print(f"status: {s['status']}" + (f" at t = {s['event_time_s']:.2f} s ({s['event_body']}: "
                                      f"{s['reason']})" if s["status"] != "ok" else ""))
    if s["status"] != "ok":
        print(f"no results: a {s['status']} run gives no numbers (with --out, the time "
              "histories up to the event are written for diagnosis)")
        return
    print(f"simulated {s['simulated_s']:.1f} s in {s['wall_time_s']:.1f} s wall "
          f"(real-time factor {s['real_time_factor']:.1f})")
    if "window_note" in s:
        print(f"statistics: none ({s['window_note']})")
    elif "window_m" in s:
        print(f"statistics over the stationary track, leading wheelset at "
              f"{s['window_m'][0]:.0f}-{s['window_m'][1]:.0f} m (fades and run-in excluded)")
    if "max_wheelset_lateral_mm" in s:
        print(f"max wheelset lateral displacement: {s['max_wheelset_lateral_mm']:.2f} mm")
    if "max_Y_over_Q" in s:
        print(f"max Y/Q: {s['max_Y_over_Q']:.3f} (instantaneous peak of any wheel, "
              "unfiltered: not the EN 14363 assessment, whose 2 m sliding mean against "
              "Nadal's limit railval curving reports)")
        check = s.get("derailment_check")
        if check and s["status"] == "ok":
            print(f"derailment check passed: no wheel's Y/Q stayed above Nadal's limit "
                  f"{check['nadal_limit']:.2f} (flange angle {check['flange_angle_deg']:.0f}°, "
                  f"μ {check['mu']:g}) over {check['distance_m']:g} m of track")
    for k, v in s.items():
        if k.startswith("rms_"):
            print(f"r.m.s. {k[4:].replace('_ay_m_s2', '')} lateral acceleration: "
                  f"{v:.4f} m/s²")
    json.dumps(s)  # the summary is JSON-clean
