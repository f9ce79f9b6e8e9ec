"""One call from a design to a simulated run: the entry point of the analyses and the CLI.

:func:`build_model` turns a parameter set, a wheel condition, a track and a speed into a
:class:`mbs.model.VehicleModel` (single car or four-car train, in either running
direction); :func:`simulate` builds and runs it and returns a
:class:`mbs.results.RunResult`, with the provenance of the run (code revision, exudyn
version, parameter hash, solver settings, track and creep law) in ``result.meta``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from mbs.model import Safeguards, SolverSettings, VehicleModel
from mbs.speed import SpeedProfile
from mbs.contact_tables import contact_tables
from irregularities import stationary_range
from mbs.vehicle import car_layout, train_layout
from railval.errors import InputError


@dataclass
class RunSpec:
    """Everything that defines a run besides the design (plain data, picklable).

    ``vehicle`` is ``"car"`` (the design's reference car) or ``"train"``; ``leading`` the
    leading car of the train (``"Mc"`` or ``"Tc"``); ``wheel`` ``"new"`` or ``"worn"``;
    ``duration_s`` the simulated time [s] (default: until the leading wheelset reaches
    the end of the track);
    ``creep_law`` and ``creep_options`` select the tangential contact law; None (the
    default) takes the design's ``[wheel_rail]`` ``creep_law``/``creep_options``, else the
    global :data:`mbs.creep.DEFAULT_LAW` (precedence: this spec > design > default; see
    :func:`mbs.creep.resolve_creep`); ``mu`` the friction coefficient (None: the
    design's ``friction_coefficient``)."""

    speed: SpeedProfile
    vehicle: str = "car"
    leading: str = "Mc"
    wheel: str = "new"
    duration_s: float | None = None
    creep_law: str | None = None
    creep_options: dict | None = None
    mu: float | None = None
    solver: SolverSettings = field(default_factory=SolverSettings)
    safeguards: Safeguards = field(default_factory=Safeguards)
    contact_damping: float = 2.0e5  #: normal contact damping per wheel [N s/m]
    #: Kalker's coefficients at the static wheel load (the linear theory; default: they
    #: follow the wheel load, :class:`mbs.wheel_rail.WheelRailContacts`)
    creep_at_static_load: bool = False
    #: the rolled wheel's clearance with the sideways motion of its contact point (False:
    #: the first release's, :class:`mbs.wheel_rail.WheelRailContacts`)
    contact_roll_shift: bool = True
    #: lateral displacements [m] of bodies (layout names, e.g. ``"M1.ws1"``) added to
    #: the static equilibrium at t = 0: the initial condition of a transient run
    initial_offsets: dict = field(default_factory=dict)
    #: the single car's orientation: +1 its front end leads, −1 it runs rear end first
    #: (the return journey of a curving analysis); a train's is ``leading``
    car_orientation: int = 1
    #: a contact table replacing the design's profiles (or its ``wheel_rail.contact_table``)
    #: for every wheelset: a file path (RSGEO or railval .npz, :func:`mbs.contact_tables.load_contact_table`)
    #: or a ContactTable; None: the design's
    contact_table: object = None


def vehicle_layout(design, spec: RunSpec):
    if spec.vehicle == "car":
        if spec.car_orientation not in (1, -1):
            raise InputError("run specification", "car_orientation", spec.car_orientation,
                             "+1 (front end leading) or -1 (rear end leading)")
        return car_layout(design, wheel=spec.wheel, orient=spec.car_orientation)
    if spec.vehicle == "train":
        return train_layout(design, wheel=spec.wheel, leading=spec.leading)
    raise InputError("run specification", "vehicle", spec.vehicle, "'car' or 'train'")


def resolved_creep(design, spec: RunSpec):
    """The run's creep law and options (:class:`mbs.creep.CreepChoice`) by precedence:
    ``spec`` > the design's ``[wheel_rail]`` section > :data:`mbs.creep.DEFAULT_LAW`
    (:func:`mbs.creep.resolve_creep`)."""
    from mbs.creep import resolve_creep
    wr = design.wheel_rail
    return resolve_creep(spec.creep_law, spec.creep_options, wr.creep_law, wr.creep_options,
                         source="run specification", design_source=design.source_file)


def build_model(design, track, spec: RunSpec, tables: dict | None = None,
                model_class=VehicleModel) -> VehicleModel:
    """The exudyn model of ``design`` running ``track`` as ``spec`` says.

    The frame starts with the leading wheelset 1 m before the start of the track's
    defined range (of its layout, if it has one: :func:`route_range`): the static
    equilibrium is found on perfect track and the vehicle then runs onto the track
    (synthesised tracks fade in from their start).
    ``tables`` (``{wheelset body: ContactTable}``) replaces the profiles area's contact
    tables (:func:`mbs.contact_tables.contact_tables`), e.g. by an analytic cone in tests;
    ``model_class`` is built instead of :class:`~mbs.model.VehicleModel` (a subclass with
    the same arguments: the benchmarks' native-contact floor,
    ``benchmarks/native_floor.py``)."""
    if spec.wheel not in ("new", "worn"):
        raise InputError("run specification", "wheel", spec.wheel, "'new' or 'worn'")
    layout = vehicle_layout(design, spec)
    if tables is None:
        tables = contact_tables(layout, design, spec.contact_table)
    creep = resolved_creep(design, spec).kernel_law(G=design.wheel_rail.shear_modulus)
    mu = design.wheel_rail.friction_coefficient if spec.mu is None else spec.mu
    if not (mu > 0 and mu == mu and mu != float("inf")):
        raise InputError("run specification", "mu", mu, "a friction coefficient > 0")
    x_front = max(b.position[0] for b in layout.bodies if b.kind == "wheelset")
    start = route_range(track)[0] - x_front - 1.0
    return model_class(layout, tables, track, spec.speed, creep, mu=mu, start_m=start,
                       settings=spec.solver, safeguards=spec.safeguards,
                       contact_damping=spec.contact_damping,
                       creep_at_static_load=spec.creep_at_static_load,
                       contact_roll_shift=spec.contact_roll_shift)


def route_range(track) -> tuple:
    """(start, end) [m] of the route a run covers: the track's design alignment
    (:attr:`irregularities.Track.layout`) if it has one, else the irregularities'
    defined range."""
    layout = getattr(track, "layout", None)
    if layout is not None:
        return layout.x_range
    return track.x_range


def run_duration(track, spec: RunSpec) -> float:
    """Simulated time [s]: ``spec.duration_s``, or until the leading wheelset reaches the
    end of the track's defined range (beyond it a synthesised track stops abruptly, which
    no wheelset should see)."""
    if spec.duration_s is not None:
        if not spec.duration_s > 0:
            raise InputError("run specification", "duration_s", spec.duration_s,
                             "a positive time [s]")
        return float(spec.duration_s)
    x0, x1 = route_range(track)
    if not x1 > x0:
        raise InputError("track", "length", x1 - x0, "a track of positive length (or "
                         "give duration_s)")
    # the leading wheelset starts 1 m before x0 (build_model)
    return spec.speed.time_for_distance(x1 - x0 + 1.0)


def simulate(design, track, spec: RunSpec, stop=None):
    """Build and run; the :class:`~mbs.results.RunResult` carries its provenance.

    ``stop`` (optional): a function of the built model returning the ``stop(t, q)``
    test of :meth:`mbs.model.VehicleModel.run` (a run that ends when an analysis has its
    answer; ``result.meta["stopped_early"]`` then says when and why)."""
    from railval.provenance import provenance

    model = build_model(design, track, spec)
    duration = run_duration(track, spec)
    try:
        model.displace(spec.initial_offsets)
        result = model.run(duration, stop=None if stop is None else stop(model))
    finally:
        model.release()
    result.meta.update(provenance(
        design=design.name, design_hash=design.param_hash(), vehicle=spec.vehicle,
        leading=spec.leading if spec.vehicle == "train" else None, wheel=spec.wheel,
        speed_profile=vars(spec.speed), duration_s=duration,
        track=getattr(track, "meta", {}), solver=spec.solver.as_dict(),
        creep_law=model.creep.describe(), mu=model.mu,
        derailment_check={"nadal_limit": model.nadal, "mu": model.mu,
                          "flange_angle_deg": math.degrees(
                              model.safeguards.flange_angle_rad),
                          "distance_m": model.safeguards.nadal_distance_m},
        leading_wheelset=model.layout.meta["leading_wheelset"],
        car_x_m=dict(model.layout.meta["car_x"]),
        car_orientation=dict(model.layout.meta["car_orientation"]),
        wheelset_x_m={b.name.replace(".", "_"): float(b.position[0])
                      for b in model.layout.bodies if b.kind == "wheelset"},
        stationary_m=[float(v) for v in stationary_range(track)],
        start_m=model.start_m, initial_offsets_m=dict(spec.initial_offsets),
        contact_table=_table_record(model.tables)))
    return result


def _table_record(tables) -> dict:
    """What the run's contact tables were: name, file and its SHA-256 (a table read from a
    file), per distinct table."""
    out = {}
    for t in {id(t): t for t in tables.values()}.values():
        m = t.meta
        out[str(m.get("name", "table"))] = {k: m[k] for k in ("file", "file_sha256",
                                                             "cache_key") if k in m}
    return out
