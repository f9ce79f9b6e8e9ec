"""The nonlinear exudyn model of a car or a train, built from a :class:`mbs.layout.Layout`.

Formulation
-----------
* Co-moving frame: every body is a 6-DOF rigid body (``NodeRigidBodyRxyz``) whose
  coordinates are displacements and small rotations from its nominal position in a frame
  that travels along the track at the vehicle speed v(t) (:class:`mbs.speed.SpeedProfile`).
  The wheelset body does not carry the nominal spin Ω = v/r0; its spin coordinate is
  the spin *perturbation*, which grows without bound whenever the wheelset rolls on a
  radius other than r0 — so the wheelset's body frame is turned (z along the axle) to make
  it the *last* Tait–Bryan angle: no rotation parameter can become singular. The spin's gyroscopic and acceleration moments are applied explicitly
  (:mod:`mbs.wheel_rail`). In a changing-speed run the d'Alembert force −m a(t) acts on
  every body.
* Suspension: native exudyn elements (no Python in the loop): ``CartesianSpringDamper``
  for springs and dampers along the track axes, Maxwell elements (damper with series
  stiffness) as a native spring and a native damper joined at a massless internal point,
  ``RigidBodySpringDamper`` for rotational elements (anti-roll bar, air-spring torsion).
  Spring preloads carry the static loads so the nominal geometry is the static
  equilibrium; a static solution then removes the remaining (small) imbalance, so runs
  start without a settling transient.
* Wheel/rail contact: one force element (``ObjectGenericODE2`` over the wheelset nodes)
  whose force and Jacobian user functions evaluate :class:`mbs.wheel_rail.WheelRailContacts`
  for every wheelset in one compiled call (table lookup, Hertz normal force per
  tread/flange slot, creepages, creep law).
* Free rolling: each wheelset's nominal spin is V/r_spin with r_spin its free-rolling
  radius, found from the contact state of the static solution (no torque about the axle
  from the wheel/rail forces; :meth:`VehicleModel.solve_static`), so the equilibrium that
  runs start from and the linearisation (:mod:`mbs.linearize`) carry no traction or
  braking creepage, whatever the profile's centred rolling radius, offset or cant. The carbody of
  every car is held longitudinally to the moving frame by a soft spring-damper (the traction
  and braking control), which does not act laterally.
* Curves: on a track with a design alignment (``track.layout``, an
  :class:`irregularities.layout.TrackLayout`) every car has its own frame following the
  curved, canted track at its centre; its bodies carry the frame's d'Alembert loads and
  gravity in the canted plane, and the contact sees the curved rails at each wheelset
  (:mod:`mbs.curve`). Without a layout nothing of it is built (tangent track as before).
* Time integration: generalized-α (implicit), fixed step, modified Newton; see
  :class:`SolverSettings`.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import asdict, dataclass

import numpy as np

from mbs.layout import Layout
from mbs.speed import SpeedProfile
from mbs.wheel_rail import WheelRailContacts, nadal_limit, static_sink
from railval.errors import SimulationError
from railval.units import GRAVITY

#: reference rotation (Tait–Bryan xyz) of the wheelset nodes and the matching body→track
#: rotation matrix: body x = track x, body y = track −z, body z = track y (the axle)
WHEELSET_REFERENCE_ROTATION = (-0.5 * math.pi, 0.0, 0.0)
WHEELSET_BODY_TO_TRACK = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
#: free rolling of the static state (:meth:`VehicleModel.solve_static`): the static
#: solution is repeated with the wheelsets' updated spin until the update changes the
#: longitudinal creepage by less than this [-] (the creep force of 1e-9 is ~0.01 N)
FREE_ROLLING_TOL = 1e-9
#: static solutions at most (the second one has always met the tolerance so far)
FREE_ROLLING_PASSES = 4
#: the same in a curve, where the free spin and the wheelset's steering position depend
#: on each other more strongly: the update shrinks by ~0.02–0.04 per solution (measured on
#: R 300–7000 m), five solutions so far
FREE_ROLLING_PASSES_CURVE = 10


@dataclass
class SolverSettings:
    """Time integration settings (recorded with every result).

    Defaults measured on this machine (benchmarks/speed.py, tests/mbs/test_mbs_convergence.py):
    halving the step changes a comfort index and a ramp response by < 1 %; the Newton
    tolerance 1e-3 changes them by < 0.05 % against 1e-5 at a third less time.
    ``benchmarks/creep_table_accuracy.py`` (original design, 2 km ERRI low at 300 km/h;
    worn-wheel critical speed by ramp bisection to 2 km/h), against these defaults: a 4 ms
    step moves the comfort indices of car and train by at most 0.64 % and leaves the
    critical speed where it is (1.5× faster); a Newton relative tolerance of 1e-2 moves
    them by 0.56 %, of 3e-2 and 1e-1 by 1.2 % and a hunting amplitude by up to 6 % (1.9 and
    1.05 Newton iterations per step instead of 2.8: the first iteration contracts the
    residual by only about 0.03 at any Jacobian, so 1e-3 takes two to three)."""

    step_s: float = 2e-3                 #: fixed time step [s]
    spectral_radius: float = 0.8         #: generalized-α numerical damping ρ∞ [-]
    newton_rel_tol: float = 1e-3
    #: absolute Newton tolerance: above the round-off floor of the residual (≈1e-5 for
    #: these systems with ~1e5 N forces), else Newton iterates without end on it
    newton_abs_tol: float = 1e-4
    modified_newton: bool = True
    #: modified Newton updates its Jacobian when an iteration contracts the residual by
    #: less than this factor (exudyn's default 0.5; 0.2 measured ~15 % faster here)
    newton_contractivity: float = 0.2
    output_step_s: float = 4e-3          #: sample period of the time histories [s]
    #: (rounded to a whole number of steps; the samples are uniform)
    sparse: bool = True                  #: EigenSparse linear solver

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass
class Safeguards:
    """When a run is stopped as diverged or derailed.

    * ``max_displacement_m``: any body displacement beyond this is divergence [m].
    * Derailment: a wheel's Y/Q above the Nadal limit (flange angle ``flange_angle_rad``,
      friction μ of the run) over ``nadal_distance_m`` of track (EN 14363:2016 evaluates
      Y/Q as a 2 m sliding mean), or a wheel shifted beyond the contact table.
    * The checks run every ``check_period_s`` of simulated time (10 ms: 0.8 m at
      300 km/h), so they cost nothing measurable and still stop a run long before a
      diverging state grows large."""

    max_displacement_m: float = 1.0
    flange_angle_rad: float = math.radians(70.0)
    nadal_distance_m: float = 2.0
    check_period_s: float = 0.01   #: the checks run every this many seconds [s]


class VehicleModel:
    """An exudyn multibody system of a car or a train on a track.

    Built in steps, each a method: the rigid bodies with gravity
    (:meth:`_add_bodies`), the springs and dampers (:meth:`_add_springs`), the Maxwell
    elements (:meth:`_add_maxwells`), the rotational elements (:meth:`_add_rotationals`),
    the bump stops (:meth:`_add_bumpstops`), the carbodies' longitudinal restraint
    (:meth:`_add_longitudinal_restraints`), the wheel/rail contact
    (:meth:`_add_contact`, its force element :meth:`_add_contact_element`) and the
    sensors of the outputs (:meth:`_add_sensors`); then the system is assembled.

    Parameters
    ----------
    layout : Layout
        Bodies and elements (:mod:`mbs.vehicle` builds them from a parameter set).
    tables : dict
        Contact table per wheelset body name (:class:`profiles.contact_table.ContactTable`).
    track : irregularities.Track
        Rail positions along the track.
    speed : SpeedProfile
        Vehicle speed over time.
    creep : CreepLaw
        The tangential contact law, ready for the kernel (:class:`mbs.creep.CreepLaw`).
    mu : float
        Friction coefficient [-].
    start_m : float
        Track position [m] of the frame origin at t = 0.
    settings : SolverSettings, optional
        Time integration settings (default :class:`SolverSettings`).
    safeguards : Safeguards, optional
        When a run is stopped (default :class:`Safeguards`).
    longitudinal_restraint : (float, float)
        Stiffness [N/m] and damping [N s/m] holding each carbody longitudinally to the
        moving frame (the traction and braking control).
    contact_damping : float
        Normal contact damping per wheel at the static load [N s/m] (Hunt–Crossley
        form; see :class:`mbs.wheel_rail.WheelRailContacts`).
    creep_at_static_load : bool
        Kalker's coefficients held at the static wheel load (see
        :class:`mbs.wheel_rail.WheelRailContacts`; default False).
    contact_roll_shift : bool
        The rolled wheel's clearance with the sideways motion of its contact point
        (``roll_shift`` of :class:`mbs.wheel_rail.WheelRailContacts`; default True).
    """

    def __init__(self, layout: Layout, tables: dict, track, speed: SpeedProfile, creep,
                 mu: float, start_m: float = 0.0,
                 settings: SolverSettings | None = None,
                 safeguards: Safeguards | None = None,
                 longitudinal_restraint=(2.0e6, 2.0e5), contact_damping: float = 2.0e5,
                 creep_at_static_load: bool = False, contact_roll_shift: bool = True):
        import exudyn as exu
        from exudyn import itemInterface as ii

        self.exu = exu
        self.layout = layout
        self.tables = tables
        self.track = track
        self.speed = speed
        self.mu = float(mu)
        self.creep = creep
        self.start_m = float(start_m)
        self.settings = settings or SolverSettings()
        self.safeguards = safeguards or Safeguards()
        self.nadal = nadal_limit(self.safeguards.flange_angle_rad, self.mu)

        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self._ground = self.mbs.AddObject(ii.ObjectGround(referencePosition=[0, 0, 0]))
        self.nodes, self.objects = {}, {}
        self._variable_speed = speed.rate != 0.0
        self._frozen_time = [False]
        # wheelsets start lowered by their expected static Hertz approach [m]
        self._sink = {ws.body: static_sink(tables[ws.body], ws.static_load_N)
                      for ws in layout.wheelsets if ws.static_load_N > 0}
        self._body_rot = {}
        # curved track: the car frames and their loads (mbs.curve); None on tangent track
        self.curve = None
        self._frame_loads = None
        if getattr(track, "layout", None) is not None:
            self._setup_curve(track.layout)

        self._add_bodies()
        self._add_springs()
        self._add_maxwells()
        self._add_rotationals()
        self._add_bumpstops()
        self._add_longitudinal_restraints(*longitudinal_restraint)
        self._add_contact(contact_damping, creep_at_static_load, contact_roll_shift)
        self._add_intercar_element()
        self._sensors = {}
        self._add_sensors()
        self.mbs.Assemble()
        self._ode2_size = self.mbs.systemData.ODE2Size()
        # the contact element's coordinates (its nodes' 6 each, in the element's order)
        self._contact_dofs = None
        if self._contact_nodes:
            self._contact_dofs = np.concatenate(
                [self.mbs.GetNodeODE2Index(n) + np.arange(6) for n in self._contact_nodes])
        self.static_passes = 0
        self.status = "built"

    # ------------------------------------------------------------------ building
    def _setup_curve(self, track_layout):
        """The car frames of the layout (:class:`mbs.curve.CurveGeometry`) and the loads
        of their motion on every body (:class:`mbs.curve.FrameLoads`)."""
        from mbs.curve import CurveGeometry, FrameLoads
        lay = self.layout
        car_x = {c: lay.meta["car_x"][c] for c in lay.cars}
        ws = [(lay.body(w.body).car, lay.body(w.body).position[0],
               lay.body(w.body).position[2]) for w in lay.wheelsets]
        self.curve = CurveGeometry(track_layout, self.start_m, car_x, ws)
        self._frame_loads = FrameLoads(self.curve, [(b.car, b.position, b.mass, b.inertia)
                                                    for b in lay.bodies])
        self._curve_loads = []
        self._curve_last = np.full((len(lay.bodies), 6), np.nan)
        self._intercar_pending = []

    def _set_frame_loads(self, t: float, t_prev: float | None = None) -> None:
        """Set the curve's loads on every body for time ``t`` [s] (the frames' angular
        acceleration averaged over [t_prev, t]; None: at t). Unchanged loads are not
        set again (tangent stretches of a layout cost nothing)."""
        if self._frame_loads is None:
            return
        out = self._frame_loads.at(self.speed, t, t_prev)
        set_load = self.mbs.SetLoadParameter
        for b, (lf, lt) in enumerate(self._curve_loads):
            row = out[b]
            if not np.array_equal(row, self._curve_last[b]):
                set_load(lf, "loadVector", row[:3].tolist())
                set_load(lt, "loadVector", row[3:].tolist())
                self._curve_last[b] = row

    def _curve_intercar(self, element) -> bool:
        """On a curved track, an element between two cars is not built natively: it goes
        to the intercar element of the car frames (:mod:`mbs.intercar`)."""
        if self.curve is None:
            return False
        from mbs.intercar import is_intercar
        if not is_intercar(self.layout, element):
            return False
        self._intercar_pending.append(element)
        return True

    def _add_intercar_element(self):
        """The intercar springs and rotational elements of a train on a curved track as one
        ``ObjectGenericODE2`` over the carbody nodes they join
        (:class:`mbs.intercar.IntercarElements`)."""
        pending = getattr(self, "_intercar_pending", [])
        self.intercar = None
        if not pending:
            return
        from exudyn import itemInterface as ii
        from mbs.intercar import IntercarElements
        from mbs.layout import Rotational
        springs = [e for e in pending if not isinstance(e, Rotational)]
        rots = [e for e in pending if isinstance(e, Rotational)]
        ic = IntercarElements(self.layout, self.curve, springs, rots)
        self.intercar = ic
        nodes = [self.nodes[b] for b in ic.bodies]
        n = 6 * len(nodes)
        empty = self.exu.MatrixContainer()
        empty.SetWithSparseMatrixCSR(n, n, np.zeros((0, 3)), useDenseMatrix=False)
        speed_v, speed_s = self.speed.v, self.speed.s
        frozen = self._frozen_time

        def force(mbs_, t, item, q, qt):
            t = 0.0 if frozen[0] else t
            return ic.forces(speed_s(t), speed_v(t), q, qt)

        def jacobian(mbs_, t, item, q, qt, f_q, f_v):
            t = 0.0 if frozen[0] else t
            return ic.jacobian(speed_s(t), speed_v(t), q, qt, f_q, f_v)

        self.mbs.AddObject(ii.ObjectGenericODE2(
            nodeNumbers=nodes, massMatrix=empty, forceUserFunction=force,
            jacobianUserFunction=jacobian))

    def _add_bodies(self):
        """A 6-DOF rigid body per body of the layout at its nominal position (a
        wheelset lowered by its static sink, its body frame turned so that the spin is
        the last Tait–Bryan angle), with its weight and, in a changing-speed run, the
        d'Alembert force of the frame's acceleration (not on the wheelsets: their
        contact force element carries it)."""
        from exudyn import itemInterface as ii
        mbs = self.mbs
        for b in self.layout.bodies:
            ref = list(b.position)
            ref[2] -= self._sink.get(b.name, 0.0)
            if b.kind == "wheelset":
                # body frame x = track x, y = track −z, z = track y (the axle): the
                # unbounded spin perturbation is the LAST Tait–Bryan angle, so the
                # rotation parameters are never singular (the middle one is the yaw)
                rot0 = list(WHEELSET_REFERENCE_ROTATION)
                inertia = [b.inertia[0], b.inertia[2], b.inertia[1]]
                self._body_rot[b.name] = WHEELSET_BODY_TO_TRACK
            else:
                rot0 = [0.0, 0.0, 0.0]
                inertia = list(b.inertia)
            n = mbs.AddNode(ii.NodeRigidBodyRxyz(referenceCoordinates=ref + rot0))
            o = mbs.AddObject(ii.ObjectRigidBody(
                mass=b.mass, inertia=inertia + [0.0, 0.0, 0.0], nodeNumber=n))
            self.nodes[b.name] = n
            self.objects[b.name] = o
            mm = mbs.AddMarker(ii.MarkerBodyMass(bodyNumber=o))
            mbs.AddLoad(ii.LoadMassProportional(markerNumber=mm,
                                                loadVector=[0.0, 0.0, -GRAVITY]))
            if self.curve is not None:
                # canted gravity and the car frame's d'Alembert loads (mbs.curve), set
                # once per step by _set_frame_loads; the torque in the track axes
                mcr = mbs.AddMarker(ii.MarkerBodyRigid(bodyNumber=o,
                                                       localPosition=[0, 0, 0]))
                lf = mbs.AddLoad(ii.LoadForceVector(markerNumber=mcr,
                                                    loadVector=[0, 0, 0], bodyFixed=False))
                lt = mbs.AddLoad(ii.LoadTorqueVector(markerNumber=mcr,
                                                     loadVector=[0, 0, 0], bodyFixed=False))
                self._curve_loads.append((lf, lt))
            if self._variable_speed and b.kind != "wheelset":
                mc = mbs.AddMarker(ii.MarkerBodyPosition(bodyNumber=o,
                                                         localPosition=[0, 0, 0]))
                mass = b.mass
                speed_a = self.speed.a
                mbs.AddLoad(ii.LoadForceVector(
                    markerNumber=mc, loadVector=[0, 0, 0],
                    loadVectorUserFunction=lambda mbs_, t, load, m=mass, acc=speed_a:
                    [-m * acc(t), 0.0, 0.0]))

    def _add_springs(self):
        """The springs and dampers along the track axes (native
        ``CartesianSpringDamper``), each preloaded so that its force at the nominal
        geometry is its preload."""
        from exudyn import itemInterface as ii
        for s in self.layout.springs:
            if self._curve_intercar(s):
                continue
            ma = self._point_marker(s.body_a, s.point_a)
            mb = self._point_marker(s.body_b, s.point_b)
            pre = s.preload
            # exudyn's force is k (p_b − p_a − offset): the offset holds the nominal
            # distance of the two attachment points (a spring seated at different heights)
            # and the preload, so the force at nominal geometry is the preload
            offset = [(s.point_b[i] - s.point_a[i]) + (pre[i] / s.stiffness[i]
                                                       if s.stiffness[i] > 0 else 0.0)
                      for i in range(3)]
            self.mbs.AddObject(ii.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ma, mb], stiffness=list(s.stiffness),
                damping=list(s.damping), offset=offset))

    def _add_maxwells(self):
        """The Maxwell elements (a damper in series with its stiffness): a native spring
        and a native damper joined at a massless internal point."""
        from exudyn import itemInterface as ii
        mbs = self.mbs
        self._maxwell_dampers = {}
        for m in self.layout.maxwells:
            ma = self._point_marker(m.body_a, m.point_a)
            mb = self._point_marker(m.body_b, m.point_b)
            npnt = mbs.AddNode(ii.NodePoint(referenceCoordinates=list(m.point_b)))
            mp = mbs.AddMarker(ii.MarkerNodePosition(nodeNumber=npnt))
            k = [m.k_series] * 3   # perpendicular: the internal point follows body_a
            c = [0.0, 0.0, 0.0]
            c[m.axis] = m.c
            mbs.AddObject(ii.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ma, mp], stiffness=k))
            self._maxwell_dampers[m.name] = mbs.AddObject(
                ii.ObjectConnectorCartesianSpringDamper(markerNumbers=[mp, mb], damping=c))

    def _add_rotationals(self):
        """The rotational springs and dampers (anti-roll bar, air-spring torsion):
        native ``RigidBodySpringDamper`` acting on the relative rotations only."""
        from exudyn import itemInterface as ii
        for r in self.layout.rotationals:
            if self._curve_intercar(r):
                continue
            ma = self._rigid_marker(r.body_a, r.point)
            mb = self._rigid_marker(r.body_b, r.point)
            K = np.zeros((6, 6))
            D = np.zeros((6, 6))
            for i in range(3):
                K[3 + i, 3 + i] = r.stiffness[i]
                D[3 + i, 3 + i] = r.damping[i]
            self.mbs.AddObject(ii.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[ma, mb], stiffness=K, damping=D))

    def _add_bumpstops(self):
        """The bump stops: a spring beyond the clearance along one axis (a Python force
        law), inactive until :meth:`_bumpstop_monitor` switches it on near contact."""
        from exudyn import itemInterface as ii
        self._bumpstops = []
        for bs in self.layout.bumpstops:
            ma = self._point_marker(bs.body_a, bs.point_a)
            mb = self._point_marker(bs.body_b, bs.point_b)
            obj = self.mbs.AddObject(ii.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ma, mb],
                springForceUserFunction=_bumpstop_force(bs.axis, bs.clearance,
                                                        bs.stiffness),
                activeConnector=False))
            self._bumpstops.append((bs, obj))

    def _add_longitudinal_restraints(self, kx: float, cx: float):
        """Each carbody held longitudinally to the moving frame by a spring ``kx``
        [N/m] and damper ``cx`` [N s/m] (the traction and braking control); nothing
        laterally or vertically."""
        from exudyn import itemInterface as ii
        for b in self.layout.bodies:
            if b.kind == "carbody":
                mg = self.mbs.AddMarker(ii.MarkerBodyPosition(
                    bodyNumber=self._ground, localPosition=list(b.position)))
                mc = self._point_marker(b.name, b.position)
                self.mbs.AddObject(ii.ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[mg, mc], stiffness=[kx, 0, 0], damping=[cx, 0, 0]))

    def _add_contact(self, contact_damping: float, creep_at_static_load: bool = False,
                     contact_roll_shift: bool = True):
        """The wheel/rail contact: :class:`~mbs.wheel_rail.WheelRailContacts` of all
        wheelsets, a pitch spring per wheelset that holds its spin perturbation in the
        static solution only (the spin has no static stiffness: creep acts on its rate),
        and the force element (:meth:`_add_contact_element`)."""
        from exudyn import itemInterface as ii
        mbs = self.mbs
        self._ws_x = {}
        self._static_only = []
        specs = []
        for ws in self.layout.wheelsets:
            body = self.layout.body(ws.body)
            self._ws_x[ws.body] = body.position[0]
            specs.append({"name": ws.body, "table": self.tables[ws.body], "r0": ws.r0,
                          "mass": body.mass, "spin_inertia": body.inertia[1],
                          "x_nom": body.position[0] + self.start_m,
                          "sink": self._sink.get(ws.body, 0.0)})
            mg = mbs.AddMarker(ii.MarkerBodyRigid(bodyNumber=self._ground,
                                                  localPosition=list(body.position)))
            mw = self._rigid_marker(ws.body, body.position)
            K = np.zeros((6, 6))
            K[4, 4] = 1.0e6
            self._static_only.append(mbs.AddObject(ii.ObjectConnectorRigidBodySpringDamper(
                markerNumbers=[mg, mw], stiffness=K)))
        self.contacts = WheelRailContacts(specs, self.creep, self.mu, self.track,
                                          contact_damping=contact_damping,
                                          creep_at_static_load=creep_at_static_load,
                                          roll_shift=contact_roll_shift,
                                          curve=self.curve)
        self.wheelset_names = list(self.contacts.names)
        self._contact_nodes = []
        if specs:
            self._add_contact_element()

    def _add_contact_element(self):
        """One force element (``ObjectGenericODE2``) over all wheelset nodes whose force
        and Jacobian user functions evaluate :attr:`contacts` in one compiled call each
        (:meth:`_contact_user_functions`); its nodes go to ``_contact_nodes``."""
        from exudyn import itemInterface as ii
        self._contact_nodes = [self.nodes[name] for name in self.contacts.names]
        n = 6 * len(self._contact_nodes)
        empty = self.exu.MatrixContainer()
        empty.SetWithSparseMatrixCSR(n, n, np.zeros((0, 3)), useDenseMatrix=False)
        force, jac = self._contact_user_functions()
        self.mbs.AddObject(ii.ObjectGenericODE2(
            nodeNumbers=self._contact_nodes, massMatrix=empty,
            forceUserFunction=force, jacobianUserFunction=jac))

    def track_angles(self, body: str, coords) -> np.ndarray:
        """(roll, pitch, yaw) [rad] about the track axes from a body node's rotation
        coordinates (array (..., 3) of the displacement angles). A wheelset's body frame
        is turned (see WHEELSET_BODY_TO_TRACK): its angles are (roll, −yaw, spin)."""
        a = np.asarray(coords, dtype=float)
        if body in self._body_rot:
            return np.stack([a[..., 0], a[..., 2], -a[..., 1]], axis=-1)
        return a

    def _local(self, body: str, point) -> list:
        """Body-frame coordinates of a track-frame point of the nominal layout."""
        bd = self.layout.body(body)
        d = np.array([point[i] - bd.position[i] for i in range(3)])
        R = self._body_rot.get(body)
        return list(d if R is None else R.T @ d)

    def _point_marker(self, body: str, point):
        from exudyn import itemInterface as ii
        return self.mbs.AddMarker(ii.MarkerBodyPosition(bodyNumber=self.objects[body],
                                                        localPosition=self._local(body,
                                                                                  point)))

    def _rigid_marker(self, body: str, point):
        """A rigid marker whose axes are the track axes (whatever the body frame)."""
        from exudyn import itemInterface as ii
        R = self._body_rot.get(body)
        local = self._local(body, point)
        if R is None:
            return self.mbs.AddMarker(ii.MarkerBodyRigid(bodyNumber=self.objects[body],
                                                         localPosition=local))
        return self.mbs.AddMarker(ii.MarkerBodyRigid(
            bodyNumber=self.objects[body],
            localHT=self.exu.HT(rotation=R.T, translation=local)))

    def _bumpstop_monitor(self):
        """A function of the coordinate vector that switches each bump stop on when the
        gap has closed to half its clearance and off when it is open again (the stop's
        Python force law then runs only near contact; the force is zero below the
        clearance, so the switching is exact)."""
        if not self._bumpstops:
            return None
        lin = []
        for bs, obj in self._bumpstops:
            rows = []
            for body, point, sign in ((bs.body_a, bs.point_a, -1.0),
                                      (bs.body_b, bs.point_b, 1.0)):
                bd = self.layout.body(body)
                i0 = self.mbs.GetNodeODE2Index(self.nodes[body])
                lever = [point[i] - bd.position[i] for i in range(3)]
                rows.append((sign, i0, lever))
            lin.append((bs, obj, rows))
        active = {obj: False for _, obj in self._bumpstops}
        set_param = self.mbs.SetObjectParameter

        def monitor(q):
            for bs, obj, rows in lin:
                d = 0.0
                for sign, i0, (lx, ly, lz) in rows:
                    # small-rotation displacement of the point along the stop's axis
                    if bs.axis == 1:
                        d += sign * (q[i0 + 1] + q[i0 + 5] * lx - q[i0 + 3] * lz)
                    elif bs.axis == 0:
                        d += sign * (q[i0] - q[i0 + 5] * ly + q[i0 + 4] * lz)
                    else:
                        d += sign * (q[i0 + 2] + q[i0 + 3] * ly - q[i0 + 4] * lx)
                on = abs(d) > 0.5 * bs.clearance
                if on != active[obj]:
                    set_param(obj, "activeConnector", on)
                    active[obj] = on
        return monitor

    # ------------------------------------------------------------------ contact
    def _contact_user_functions(self):
        """The wheel/rail force element's user functions for exudyn: generalised forces
        and Jacobian of every wheelset from the wheelset nodes' coordinates, one compiled
        call each (this runs at every Newton iteration)."""
        speed_v, speed_s, speed_a = self.speed.v, self.speed.s, self.speed.a
        variable = self._variable_speed
        contacts = self.contacts
        frozen = self._frozen_time

        def state(t):
            if frozen[0]:      # static solution: the state at t = 0
                t = 0.0
            return speed_v(t), (speed_a(t) if variable else 0.0), speed_s(t)

        def force(mbs_, t, item, q, qt):
            V, acc, s_t = state(t)
            return contacts.forces(V, acc, s_t, q, qt)

        def jacobian(mbs_, t, item, q, qt, f_q, f_v):
            V, acc, s_t = state(t)
            return contacts.jacobian(V, acc, s_t, q, qt, f_q, f_v)
        return force, jacobian

    # ------------------------------------------------------------------ outputs
    def _add_sensors(self):
        from exudyn import itemInterface as ii
        exu = self.exu
        ovt = exu.OutputVariableType
        mbs = self.mbs
        for b in self.layout.bodies:
            n = self.nodes[b.name]
            kinds = [("pos", ovt.Displacement), ("rot", ovt.Coordinates),
                     ("vel", ovt.Velocity), ("omega", ovt.AngularVelocity)]
            if b.kind == "bogie":
                kinds.append(("acc", ovt.Acceleration))
            if b.kind == "wheelset" and self.curve is not None:
                # the coordinates' rates: the contact is re-evaluated from them
                kinds.append(("coord_t", ovt.Coordinates_t))
            for key, var in kinds:
                self._sensors[(b.name, key)] = mbs.AddSensor(ii.SensorNode(
                    nodeNumber=n, outputVariableType=var, storeInternal=True,
                    writeToFile=False))
        if self.curve is not None:
            # the yaw dampers' forces (the damper of each Maxwell element)
            for m in self.layout.maxwells:
                if m.group == "yaw_damper":
                    self._sensors[("maxwell", m.name)] = mbs.AddSensor(ii.SensorObject(
                        objectNumber=self._maxwell_dampers[m.name],
                        outputVariableType=ovt.Force, storeInternal=True,
                        writeToFile=False))
        for p in self.layout.points:
            bd = self.layout.body(p.body)
            local = [p.position[i] - bd.position[i] for i in range(3)]
            self._sensors[(p.car, p.name)] = mbs.AddSensor(ii.SensorBody(
                bodyNumber=self.objects[p.body], localPosition=local,
                outputVariableType=ovt.Acceleration, storeInternal=True,
                writeToFile=False))

    # ------------------------------------------------------------------ solving
    def output_every(self) -> int:
        """Time steps per output sample (the output period rounded to whole steps)."""
        return max(1, int(round(self.settings.output_step_s / self.settings.step_s)))

    def run_grid(self, t_end: float) -> tuple[int, float]:
        """(number of steps, end time) of a run to at least ``t_end`` [s]: the step is
        exactly ``step_s`` and the end lies on the output grid, so the time histories
        are uniformly sampled at ``output_every() × step_s``."""
        k = self.output_every()
        n = int(math.ceil(t_end / self.settings.step_s / k - 1e-9)) * k
        n = max(n, k)
        return n, n * self.settings.step_s

    def _simulation_settings(self, t_end: float):
        exu = self.exu
        st = self.settings
        s = exu.SimulationSettings()
        n_steps, t_end = self.run_grid(t_end)
        s.timeIntegration.endTime = t_end
        s.timeIntegration.numberOfSteps = n_steps
        s.timeIntegration.generalizedAlpha.spectralRadius = st.spectral_radius
        # runs start from the static equilibrium: zero initial accelerations are exact
        # (a displaced start, displace(), has its own accelerations: computed)
        s.timeIntegration.generalizedAlpha.computeInitialAccelerations = \
            getattr(self, "_displaced", False)
        s.timeIntegration.newton.relativeTolerance = st.newton_rel_tol
        s.timeIntegration.newton.absoluteTolerance = st.newton_abs_tol
        s.timeIntegration.newton.useModifiedNewton = st.modified_newton
        s.timeIntegration.newton.modifiedNewtonContractivity = st.newton_contractivity
        s.timeIntegration.verboseMode = 0
        s.solution.file.write = False
        s.solution.sensors.writePeriod = self.output_every() * st.step_s
        s.show.statistics = False
        s.show.computationTime = False
        if st.sparse:
            s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        return s

    def solve_static(self):
        """Static equilibrium of free rolling at the run's initial speed; the result
        becomes the initial state of the dynamic run (and the state :mod:`mbs.linearize`
        linearises about).

        Free rolling: a static solution (the spin perturbations held by their static
        supports), then every wheelset's nominal spin set to the rate at which its
        wheel/rail forces exert no torque about the axle in that state
        (:meth:`mbs.wheel_rail.WheelRailContacts.free_rolling`), then the static solution
        again with that spin — the first one carries the braking (or traction) creep
        forces of a wheel spun at V/r0 on another rolling radius (a few kN per wheel on
        the HEMU new stand-in), whose reactions deflect the primary springs and the
        carbodies' longitudinal restraint — until the spin's update changes the
        creepage by less than :data:`FREE_ROLLING_TOL` (``static_passes`` records how
        many solutions it took; two so far)."""
        exu = self.exu
        s = self._simulation_settings(1.0)
        s.staticSolver.newton.relativeTolerance = 1e-9
        s.staticSolver.newton.absoluteTolerance = 1e-6
        s.staticSolver.verboseMode = 0
        s.staticSolver.numberOfLoadSteps = 1
        self._set_frame_loads(0.0)
        self._frozen_time[0] = True
        try:
            if self.curve is not None and self.curve.is_curved_at(self.speed.s(0.0),
                                                                  self.speed.v(0.0)):
                self._curve_continuation(s)
            q = self._static_pass(s)
            passes = 1
            if self._contact_dofs is not None:
                V = self.speed.v(0.0)
                acc = self.speed.a(0.0) if self._variable_speed else 0.0
                s_t = self.speed.s(0.0)
                limit = (FREE_ROLLING_PASSES if self.curve is None
                         else FREE_ROLLING_PASSES_CURVE)
                while (self.contacts.free_rolling(V, acc, s_t, q[self._contact_dofs])
                       >= FREE_ROLLING_TOL):
                    if passes >= limit:
                        raise SimulationError(
                            f"free rolling of the static state did not converge in "
                            f"{limit} static solutions")
                    self.mbs.systemData.SetODE2Coordinates(
                        q, configuration=exu.ConfigurationType.Initial)
                    q = self._static_pass(s)
                    passes += 1
        finally:
            self._frozen_time[0] = False
        self.static_passes = passes
        self._release_static_supports()
        self.mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
        self.mbs.systemData.SetODE2Coordinates_t(np.zeros_like(q),
                                                 configuration=exu.ConfigurationType.Initial)
        self.status = "static"
        return q

    def _curve_continuation(self, s, first_step: float = 1.0,
                            min_step: float = 1.0 / 64) -> None:
        """Lead the static solution into a curve: solve with the layout's curvature and
        cant scaled by α (first α = ``first_step``, then up to 1, each from the previous
        solution; a step halved when Newton fails), each start predicted by moving the
        wheelsets and bogie frames with the track: by the change of the centre line's
        offset, height, heading and roll at their places between the two scales
        (:meth:`mbs.curve.CurveGeometry.track_pose`). Newton from the tangent-track pose
        fails: the wheels would start millimetres off their rails (R 3000 m: 17 mm at
        the leading wheelset), deep in the flange. Leaves the coordinates at the α = 1
        solution."""
        exu = self.exu
        cfg = exu.ConfigurationType.Initial
        q = np.array(self.mbs.systemData.GetODE2Coordinates(configuration=cfg))
        s_t = self.speed.s(0.0)
        moved = [b for b in self.layout.bodies if b.kind in ("wheelset", "bogie")]

        def poses(alpha):
            self.curve.set_scale(alpha)
            return {b.name: np.array(self.curve.track_pose(b.car, b.position[0], s_t))
                    for b in moved}

        alpha, step = 0.0, first_step
        prev = poses(0.0)
        # a failing trial should fail fast: no load-factor steps (they scale gravity and
        # the frame loads but not the contact), a few Newton iterations
        ss = s.staticSolver
        saved = (ss.adaptiveStep, ss.newton.maxIterations)
        ss.adaptiveStep = False
        ss.newton.maxIterations = 12
        try:
            while alpha < 1.0:
                trial = min(1.0, alpha + step)
                new = poses(trial)
                guess = q.copy()
                for b in moved:
                    d = new[b.name] - prev[b.name]
                    i0 = self.mbs.GetNodeODE2Index(self.nodes[b.name])
                    guess[i0 + 1] += d[0]
                    guess[i0 + 2] += d[1]
                    guess[i0 + 3] += d[3]       # roll: the section's
                    if b.kind == "wheelset":
                        guess[i0 + 4] -= d[2]   # the wheelset's node angle is −yaw
                    else:
                        guess[i0 + 5] += d[2]
                self._set_frame_loads(0.0)
                self.mbs.systemData.SetODE2Coordinates(guess, configuration=cfg)
                try:
                    q = self._static_trial(s)
                except SimulationError:
                    step *= 0.5
                    if step < min_step:
                        raise SimulationError(
                            f"static equilibrium in the curve did not converge (scale "
                            f"{trial:.4f} of the layout's curvature and cant)") from None
                    self.curve.set_scale(alpha)
                    continue
                alpha, prev = trial, new
                step = min(2.0 * step, 1.0)
        finally:
            ss.adaptiveStep, ss.newton.maxIterations = saved
            self.curve.set_scale(1.0)
            self._set_frame_loads(0.0)
        self.mbs.systemData.SetODE2Coordinates(q, configuration=cfg)

    def _static_trial(self, s) -> np.ndarray:
        """One static solution that may fail quietly (a continuation step): exudyn's
        static solver run directly, without the failure message of ``SolveStatic``;
        SimulationError if it does not converge."""
        exu = self.exu
        solver = exu.MainSolverStatic()
        try:
            ok = solver.SolveSystem(self.mbs, s)
        except Exception as exc:  # a singular system, an error in a user function
            raise SimulationError(f"static trial failed: {exc}") from None
        if not ok:
            raise SimulationError("static trial did not converge")
        state = self.mbs.systemData.GetSystemState()
        self.mbs.systemData.SetSystemState(systemStateList=state,
                                           configuration=exu.ConfigurationType.Initial)
        q = np.array(self.mbs.systemData.GetODE2Coordinates())
        if not np.all(np.isfinite(q)):
            raise SimulationError("static trial has non-finite coordinates")
        return q

    def _static_pass(self, s) -> np.ndarray:
        """One static solution with the settings ``s``; its coordinates."""
        if not self.mbs.SolveStatic(s):
            raise SimulationError("static equilibrium did not converge")
        q = np.array(self.mbs.systemData.GetODE2Coordinates())
        if not np.all(np.isfinite(q)):
            raise SimulationError("static equilibrium has non-finite coordinates")
        return q

    def displace(self, lateral_offsets: dict) -> None:
        """Shift bodies laterally from the static equilibrium before the dynamic run: the
        initial condition of a transient (e.g. DYTSI's 0.1 mm of the leading wheelset).

        ``lateral_offsets`` maps a body name of the layout (``"cooperrider.ws1"``) to its
        lateral displacement [m] added to the static state; velocities stay zero. Call
        after :meth:`solve_static` (the run then starts with ``static=False``)."""
        if not lateral_offsets:
            return
        from railval.errors import InputError
        names = [b.name for b in self.layout.bodies]
        if self.status == "built":
            self.solve_static()
        cfg = self.exu.ConfigurationType.Initial
        q = np.array(self.mbs.systemData.GetODE2Coordinates(configuration=cfg))
        for name, dy in lateral_offsets.items():
            if name not in names:
                raise InputError("run specification", "initial offset", name,
                                 "a body of the vehicle: " + ", ".join(names))
            if not (isinstance(dy, (int, float)) and math.isfinite(dy)):
                raise InputError("run specification", f"initial offset of {name}", dy,
                                 "a finite lateral displacement [m]")
            q[self.mbs.GetNodeODE2Index(self.nodes[name]) + 1] += float(dy)
        self.mbs.systemData.SetODE2Coordinates(q, configuration=cfg)
        self._displaced = True

    def release(self):
        """Free the exudyn system (its user functions hold references back to this
        model, a cycle Python's collector cannot see through the C++ side): call when
        the run's results have been collected."""
        self.SC.Reset()
        self.mbs = None
        self._sensors = {}

    def _release_static_supports(self):
        """Switch off the supports that only the static solution needs."""
        for o in self._static_only:
            self.mbs.SetObjectParameter(o, "activeConnector", False)

    def body_coordinates(self, name: str) -> np.ndarray:
        """Current displacement (u, y, z) [m] and roll, pitch (for a wheelset: the spin
        perturbation), yaw [rad] about the track axes of a body."""
        q = np.asarray(self.mbs.GetNodeOutput(self.nodes[name],
                                              self.exu.OutputVariableType.Coordinates))
        return np.concatenate([q[:3], self.track_angles(name, q[3:6])])

    def run(self, t_end: float, static: bool = True, stop=None):
        """Integrate to ``t_end`` [s]; return a :class:`RunResult`.

        ``stop(t, q)`` (optional): called at every safeguard check (each
        ``Safeguards.check_period_s``, after the checks passed) with the time [s] and the
        coordinate vector; a non-empty string it returns ends the run there with status
        ``ok`` (an analysis that has its answer, e.g. a run that has decayed), and
        ``result.meta["stopped_early"]`` holds the time and that string.

        Every step checks for non-finite or runaway coordinates (→ ``diverged``), and for
        derailment (→ ``derailed``): Y/Q above the Nadal limit over
        ``Safeguards.nadal_distance_m`` of travel, or a wheel shifted beyond its contact
        table. The run then stops; the result holds the status, where and why, and the
        time histories up to that moment.

        An interrupt (SIGINT, SIGTERM) while the solver runs is no result: the solver
        stops at the next step and :class:`railval.interrupt.Interrupted` (a
        ``KeyboardInterrupt``) is raised, so the command exits 130 without recording a
        run (raised inside a user function it would come out of exudyn as a solver
        failure, "diverged")."""
        if static and self.status == "built":
            self.solve_static()
        self._release_static_supports()
        mbs = self.mbs
        sd = mbs.systemData
        guards = self.safeguards
        contacts = self.contacts
        body_names = [b.name for b in self.layout.bodies]
        speed = self.speed
        nadal = self.nadal
        climb = {name: 0.0 for name in contacts.names}
        state = {"t_prev": 0.0, "event": None, "stopped": None}
        max_disp = guards.max_displacement_m

        ode2 = {name: self.mbs.GetNodeODE2Index(self.nodes[name]) for name in body_names}
        ws_index = [(w, name, ode2[name]) for w, name in enumerate(contacts.names)]
        lateral_vertical = np.array([[ode2[n] + 1, ode2[n] + 2] for n in body_names]).ravel()
        bump = self._bumpstop_monitor()

        every = max(1, int(round(guards.check_period_s / self.settings.step_s)))
        count = [0]
        h_step = self.settings.step_s
        curved = self.curve is not None
        set_loads = self._set_frame_loads

        from railval.interrupt import DeferredInterrupts
        interrupts = DeferredInterrupts()

        def pre_step(mbs_, t):
            if interrupts.pending:
                return False            # stop cleanly; raised after the solver returns
            if curved:
                # the curve's loads for this step, at its end time (prescribed in time)
                set_loads(t + h_step, t)
            count[0] += 1
            if count[0] % every:
                return True
            q = sd.GetODE2Coordinates()
            if not np.all(np.isfinite(q)):
                state["event"] = ("diverged", t, _first_bad_body(self, q), "non-finite state")
                return False
            dt = t - state["t_prev"]
            state["t_prev"] = t
            for w, name, i0 in ws_index:
                rails = contacts.rails(w)   # at the last evaluation of this step
                if not np.all(np.isfinite(rails[:2])):
                    # a non-finite contact state is a divergence, not a derailment
                    state["event"] = ("diverged", t, name, "non-finite contact state")
                    return False
                y_w = contacts.lateral(w, q[i0 + 1])
                if not contacts.in_table(y_w, rails):
                    rel = y_w - 0.5 * (rails[0] + rails[1])
                    state["event"] = ("derailed", t, name,
                                      f"lateral shift {rel * 1e3:.1f} mm relative to the "
                                      f"track centre line is beyond the contact table")
                    return False
                QL, QR, YL, YR = contacts.wheel_forces(w)
                ratio = max(-YL / QL if QL > 0 else 0.0, YR / QR if QR > 0 else 0.0)
                if ratio > nadal:
                    climb[name] += speed.v(t) * dt
                    if climb[name] >= guards.nadal_distance_m:
                        state["event"] = (
                            "derailed", t, name,
                            f"Y/Q = {ratio:.2f} above the Nadal limit {nadal:.2f} over "
                            f"{guards.nadal_distance_m:g} m")
                        return False
                else:
                    climb[name] = 0.0
            big = np.abs(q[lateral_vertical])
            if big.max() > max_disp:
                j = int(np.argmax(big)) // 2
                state["event"] = ("diverged", t, body_names[j],
                                  f"displacement {big.max():.3g} m beyond {max_disp} m")
                return False
            if bump is not None:
                bump(q)
            if stop is not None:
                why = stop(t, q)
                if why:
                    state["stopped"] = (t, str(why))
                    return False
            return True

        mbs.SetPreStepUserFunction(pre_step)
        # exudyn warns of "memory allocations in every time step" when a user function
        # runs per Newton iteration; ours does by design (the contact force element)
        import exudyn.solver
        exudyn.solver.solverCheckMemoryAllocationsThreshold = float("inf")
        s = self._simulation_settings(t_end)
        t_end = s.timeIntegration.endTime
        wall0 = _time.perf_counter()
        err = None
        with interrupts:
            try:
                self.mbs.SolveDynamic(s,
                                      solverType=self.exu.DynamicSolverType.GeneralizedAlpha)
            except Exception as exc:  # exudyn raises on Newton failure
                err = str(exc).strip().splitlines()[-1] if str(exc).strip() else repr(exc)
        # an interrupt is never a result
        interrupts.raise_pending(f"while solving, at t = {float(sd.GetTime()):.2f} s of "
                                 f"{t_end:g} s")
        wall = _time.perf_counter() - wall0
        t_reached = float(sd.GetTime())
        if state["event"] is not None:
            status, t_ev, body, why = state["event"]
        elif err is not None:
            status, t_ev, body, why = ("diverged", t_reached, "solver", err)
        else:
            status, t_ev, body, why = ("ok", t_reached, None, None)
        self.status = status
        from mbs.results import collect_result
        result = collect_result(self, status=status, event_time=t_ev, event_body=body,
                                reason=why, wall_time_s=wall, t_end=t_end)
        if state["stopped"] is not None and status == "ok":
            result.meta["stopped_early"] = {"time_s": float(state["stopped"][0]),
                                            "reason": state["stopped"][1]}
        return result


def _first_bad_body(model: VehicleModel, q: np.ndarray) -> str:
    for b in model.layout.bodies:
        c = model.mbs.GetNodeOutput(model.nodes[b.name], model.exu.OutputVariableType.Coordinates)
        if not np.all(np.isfinite(c)):
            return b.name
    return "internal node"


def _bumpstop_force(axis: int, clearance: float, stiffness: float):
    """The force law of a bump stop for exudyn's ``springForceUserFunction``: zero
    within ± ``clearance`` [m] along ``axis``, ``stiffness`` [N/m] × the overtravel
    beyond it."""
    def force(mbs_, t, i, disp, vel, k, d, off):
        f = [0.0, 0.0, 0.0]
        u = disp[axis]
        if u > clearance:
            f[axis] = stiffness * (u - clearance)
        elif u < -clearance:
            f[axis] = stiffness * (u + clearance)
        return f
    return force
