"""From a parameter set to a vehicle layout: the car and the four-car train.

:func:`car_layout` places one car (carbody, two bogie frames, four wheelsets and their
suspension) of a :class:`mbs.params.Design` on the track; :func:`train_layout` couples the
cars of ``design.train_cars`` with the intercar elements, in either running direction.
Everything the parameter set declares that acts on the car is modelled:

==========================  ==============================================================
primary (per axlebox)        ``Spring`` kx, ky, kz between wheelset and bogie frame at the
                             axlebox (on the axle line), carrying the static load
primary vertical damper      ``Spring`` with vertical damping at the axlebox
air springs (2 per bogie)    ``Spring`` kx, ky, kz bogie frame ↔ carbody, carrying the
                             carbody; their yaw stiffness 2·kx·b² follows from the layout
secondary vertical dampers   ``Spring`` with vertical damping per bogie side
lateral dampers              one ``Maxwell`` along y per bogie (``count`` identical dampers
                             in parallel: c and series stiffness times ``count``)
yaw dampers                  one ``Maxwell`` along x per bogie side (``count/2`` in
                             parallel), at the lateral semi-spacing
anti-roll bar                ``Rotational`` roll stiffness bogie frame ↔ carbody
traction rod                 ``Spring`` longitudinal stiffness bogie frame ↔ carbody
lateral bump stop            ``BumpStop`` (clearance, stiffness) bogie frame ↔ carbody
axial spring-dampers         ``Spring`` along one axis (k and parallel c) per side of every
(``primary_lateral`` …       axlebox (wheelset ↔ bogie frame) or bogie (bogie frame ↔
``secondary_vertical``)      carbody), its two ends at their own heights; the vertical
                             ones carry their stiffness share of the static load
intercar (train)             coupler ``Spring`` kx, ky, kz, cx, cy, cz and gangway
                             ``Spring`` ky, cy plus ``Rotational`` yaw k, c between car ends
==========================  ==============================================================

Every element is optional: what a design leaves out is not built (a car without yaw
dampers has no yaw-damper element). The static load of a stage (primary: carbody and
bogie frames; secondary: carbody) is shared by its vertical springs in proportion to
their stiffness, so the nominal geometry is the static equilibrium.

Car frame (parameter set): origin at the car centre on the centre line at top-of-rail
level, x toward the car's own front end, y left, z up. A car placed reversed (running
with its rear end first, e.g. the Tc-leading train) is turned by 180° about z.
"""

from __future__ import annotations

from mbs.layout import (Body, BumpStop, Layout, Maxwell, MeasurementPoint, Rotational,
                        Spring, WheelsetSpec)
from mbs.params.schema import AXIAL_SECTIONS
from railval.errors import InputError
from railval.units import GRAVITY


def _axis_vector(axis: int, value: float) -> tuple:
    v = [0.0, 0.0, 0.0]
    v[axis] = value
    return tuple(v)


def _place(x_car: float, orient: int, p) -> tuple:
    """Car-frame point → track frame for a car centred at ``x_car`` with orientation ±1."""
    return (x_car + orient * p[0], orient * p[1], p[2])


def car_layout(design, car_name: str | None = None, wheel: str = "new", x_car: float = 0.0,
               orient: int = 1, layout: Layout | None = None) -> Layout:
    """Add one car of ``design`` to ``layout`` (a new one if None) and return it.

    Parameters
    ----------
    design : mbs.params.Design
    car_name : str
        ``"M1"`` (default: the design's reference car), ``"Mc"``, ``"M4"``, ``"Tc"``.
    wheel : str
        ``"new"`` or ``"worn"``: which wheel profile of the parameter set the wheelsets run.
    x_car : float
        Track position of the car centre [m] (co-moving frame).
    orient : int
        +1: the car's front end leads; −1: the car runs reversed.
    """
    car = design.car(car_name)
    c = car.name
    lay = layout if layout is not None else Layout()
    lay.cars.append(c)
    lay.meta.setdefault("car_orientation", {})[c] = orient
    lay.meta.setdefault("car_x", {})[c] = x_car
    P = lambda p: _place(x_car, orient, p)  # noqa: E731
    cb, bg, wsd = car.carbody, car.bogie, car.wheelset
    geo = car.geometry
    wr = car.wheel_rail
    r0 = wr.nominal_rolling_radius
    carbody = f"{c}.carbody"
    lay.bodies.append(Body(carbody, "carbody", c, cb.mass, (cb.Ixx, cb.Iyy, cb.Izz),
                           P((0.0, 0.0, cb.cog_height))))
    pr, pvd = car.primary, car.primary_vertical_damper
    air, svd = car.air_spring, car.secondary_vertical_damper
    ld, yd = car.lateral_damper, car.yaw_damper
    axial = car.axial()
    load_axlebox = GRAVITY * (cb.mass / 8.0 + bg.mass / 4.0)   # per axlebox (side of an axle)
    load_air = GRAVITY * cb.mass / 4.0                         # per side of a bogie
    share_p = car.vertical_load_shares("primary")
    share_s = car.vertical_load_shares("secondary")
    # heights where a vertical damper without its own height acts (they do not enter a
    # vertical force) and where the bogie-carbody rotational elements sit
    h_pvd = pr.height if pr is not None else wsd.cog_height
    h_sec = air.height if air is not None else bg.cog_height
    profile = wr.wheel_profile(wheel)
    for k, xb in ((1, geo.bogie_semi_spacing), (2, -geo.bogie_semi_spacing)):
        bogie = f"{c}.bogie{k}"
        lay.bodies.append(Body(bogie, "bogie", c, bg.mass, (bg.Ixx, bg.Iyy, bg.Izz),
                               P((xb, 0.0, bg.cog_height))))
        for j, xa in ((1, geo.semi_wheelbase), (2, -geo.semi_wheelbase)):
            ws = f"{c}.ws{2 * (k - 1) + j}"
            xw = xb + xa
            lay.bodies.append(Body(ws, "wheelset", c, wsd.mass, (wsd.Ixx, wsd.Iyy, wsd.Izz),
                                   P((xw, 0.0, wsd.cog_height))))
            lay.wheelsets.append(WheelsetSpec(ws, profile, wr.rail_profile,
                                              wr.rail_inclination, r0,
                                              static_load_N=car.wheel_load))
            for side, sname in ((1, "L"), (-1, "R")):
                _stage(lay, P, ws, bogie, xw, side, sname,
                       spring=pr, spring_names=("primary", "primary"),
                       spring_load=load_axlebox * share_p.get("primary", 0.0),
                       damper=pvd, damper_height=h_pvd,
                       damper_names=("primary_damper", "primary_vertical_damper"),
                       axial=axial, stage="primary_",
                       axial_load=load_axlebox * share_p.get("primary_vertical", 0.0))
        for side, sname in ((1, "L"), (-1, "R")):
            _stage(lay, P, bogie, carbody, xb, side, sname,
                   spring=air, spring_names=("air_spring", "air_spring"),
                   spring_load=load_air * share_s.get("air_spring", 0.0),
                   damper=svd, damper_height=h_sec,
                   damper_names=("vertical_damper", "secondary_vertical_damper"),
                   axial=axial, stage="secondary_",
                   axial_load=load_air * share_s.get("secondary_vertical", 0.0))
            if yd is not None and yd.count > 0 and yd.c > 0:
                n = yd.count / 2.0
                p = P((xb, side * yd.semi_spacing, yd.height))
                lay.maxwells.append(Maxwell(f"{bogie}.yaw_damper{sname}", "yaw_damper",
                                            bogie, p, carbody, p, axis=0,
                                            k_series=yd.series_stiffness * n, c=yd.c * n))
        if ld is not None and ld.count > 0 and ld.c > 0:
            pa = P((xb, 0.0, ld.height_bogie))
            pb = P((xb, 0.0, ld.height_carbody))
            lay.maxwells.append(Maxwell(f"{bogie}.lateral_damper", "lateral_damper", bogie,
                                        pa, carbody, pb, axis=1,
                                        k_series=ld.series_stiffness * ld.count,
                                        c=ld.c * ld.count))
        arb = car.anti_roll_bar
        if arb is not None and arb.torsional_stiffness > 0:
            lay.rotationals.append(Rotational(
                f"{bogie}.anti_roll_bar", "anti_roll_bar", bogie, carbody,
                P((xb, 0.0, h_sec)), stiffness=(arb.torsional_stiffness, 0.0, 0.0)))
        tr = car.traction_rod
        if tr is not None and tr.stiffness > 0:
            p = P((xb, 0.0, tr.height))
            lay.springs.append(Spring(f"{bogie}.traction_rod", "traction_rod", bogie, p,
                                      carbody, p, stiffness=(tr.stiffness, 0.0, 0.0)))
        bs = car.lateral_bump_stop
        if bs is not None and bs.stiffness > 0:
            h_bs = bs.height if bs.height is not None else (air.height if air is not None
                                                            else None)
            if h_bs is None:
                raise InputError(design.source_file, "suspension.lateral_bump_stop.height",
                                 "missing", "the bump stop's height (no air spring to "
                                 "take it from)")
            p = P((xb, 0.0, h_bs))
            lay.bumpstops.append(BumpStop(f"{bogie}.bump_stop", "lateral_bump_stop", bogie,
                                          p, carbody, p, axis=1, clearance=bs.clearance,
                                          stiffness=bs.stiffness))
    if car.floor is not None:
        for pname in ("p1", "p2"):
            lay.points.append(MeasurementPoint(pname, c, carbody,
                                               P(getattr(car.floor, pname))))
    lay.meta.setdefault("car_length", {})[c] = geo.car_length
    lay.meta.setdefault("design", design.name)
    lay.meta.setdefault("wheel", wheel)
    if "leading_wheelset" not in lay.meta:
        lay.meta["leading_wheelset"] = f"{c}.ws1" if orient > 0 else f"{c}.ws4"
    return lay


def _stage(lay, P, lower, upper, x, side, sname, *, spring, spring_names, spring_load,
           damper, damper_height, damper_names, axial, stage, axial_load):
    """One side (``sname`` L/R, ``side`` ±1) of a suspension stage between ``lower`` and
    ``upper`` at track position ``x`` [m]: its spring (stiffness kx, ky, kz at its
    semi-spacing and height, carrying ``spring_load`` [N] of the static load; skipped if
    None), its vertical damper (c × count at ``damper_height``; skipped if None or
    zero) and its axial elements (:func:`_axial`, carrying ``axial_load`` [N]).
    ``spring_names``/``damper_names`` are (element name, kind); elements are named
    ``"<lower>.<name><sname>"``."""
    if spring is not None:
        p = P((x, side * spring.semi_spacing, spring.height))
        lay.springs.append(Spring(
            f"{lower}.{spring_names[0]}{sname}", spring_names[1], lower, p, upper, p,
            stiffness=(spring.kx, spring.ky, spring.kz), preload=(0.0, 0.0, spring_load)))
    if damper is not None and damper.c > 0 and damper.count > 0:
        p = P((x, side * damper.semi_spacing, damper_height))
        lay.springs.append(Spring(f"{lower}.{damper_names[0]}{sname}", damper_names[1],
                                  lower, p, upper, p,
                                  damping=(0.0, 0.0, damper.c * damper.count)))
    _axial(lay, axial, stage, f"{lower}.", sname, lower, upper, x, side, P, axial_load)


def _axial(lay, axial, stage, prefix, sname, lower, upper, x, side, P, vertical_load):
    """The axial spring-dampers of ``stage`` (``"primary_"``/``"secondary_"``) on one side
    (``sname`` L/R, ``side`` ±1) between ``lower`` and ``upper`` at track position ``x``;
    the vertical one carries ``vertical_load`` [N] (its share of the static load)."""
    for name, el in axial.items():
        if not name.startswith(stage):
            continue
        axis = AXIAL_SECTIONS[name]
        pa = P((x, side * el.semi_spacing, el.height_lower))
        pb = P((x, side * el.semi_spacing, el.height_upper))
        lay.springs.append(Spring(
            f"{prefix}{name}{sname}", name, lower, pa, upper, pb,
            stiffness=_axis_vector(axis, el.k), damping=_axis_vector(axis, el.c),
            preload=_axis_vector(axis, vertical_load if axis == 2 else 0.0)))


def train_layout(design, wheel: str = "new", leading: str = "Mc") -> Layout:
    """The train of ``design.train_cars`` (front to rear, e.g. Mc, M1, M4, Tc).

    ``leading`` is the car at the head of the running train: the first car of the order
    (forward running) or the last (the whole train reversed: every car turned by 180°).
    Car ends touch; the coupler and gangway elements join the rear end of each car to the
    front end of the next in running order."""
    if not design.has_train:
        raise InputError(design.source_file, "[train]", "missing", "a train (this design "
                         "is a single car: run the car)")
    order = list(design.train_cars)
    if leading == order[0]:
        orient = 1
    elif leading == order[-1]:
        order = order[::-1]
        orient = -1
    else:
        raise InputError(design.source_file, "leading car", leading,
                         f"{order[0]} or {order[-1]} (an end car of the train)")
    lay = Layout()
    x = 0.0
    prev = None
    for i, name in enumerate(order):
        length = design.car(name).geometry.car_length
        if i > 0:
            x -= 0.5 * (prev[1] + length)
        car_layout(design, name, wheel=wheel, x_car=x, orient=orient, layout=lay)
        if prev is not None:
            _couple(design, lay, prev[0], prev[2], name, x, length)
        prev = (name, length, x)
    lay.meta["train_order"] = order
    lay.meta["leading_car"] = leading
    return lay


def _couple(design, lay: Layout, front_car: str, x_front: float, rear_car: str,
            x_rear: float, rear_length: float):
    """Intercar elements between the rear end of ``front_car`` and the front end (in
    running order) of ``rear_car``: both points at the same track position."""
    ic = design.intercar
    cp, gw = ic.coupler, ic.gangway
    x_joint = x_rear + 0.5 * rear_length
    a, b = f"{front_car}.carbody", f"{rear_car}.carbody"
    name = f"{front_car}-{rear_car}"
    p = (x_joint, 0.0, cp.height)
    lay.springs.append(Spring(f"{name}.coupler", "coupler", a, p, b, p,
                              stiffness=(cp.kx, cp.ky, cp.kz), damping=(cp.cx, cp.cy, cp.cz)))
    p = (x_joint, 0.0, gw.height)
    if gw.ky > 0 or gw.cy > 0:
        lay.springs.append(Spring(f"{name}.gangway", "gangway", a, p, b, p,
                                  stiffness=(0.0, gw.ky, 0.0), damping=(0.0, gw.cy, 0.0)))
    if gw.k_yaw > 0 or gw.c_yaw > 0:
        lay.rotationals.append(Rotational(f"{name}.gangway_yaw", "gangway", a, b, p,
                                          stiffness=(0.0, 0.0, gw.k_yaw),
                                          damping=(0.0, 0.0, gw.c_yaw)))
