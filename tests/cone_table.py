"""An analytic contact table of pure conical treads on knife-edge rails (test fixture).

Independent of the profiles area's contact solver: a true cone of conicity λ (cone angle
δ = atan λ) and nominal radius r0 on knife-edge rails at ±l. At the rigid pose of a shift
y the centre stays at its height and the wheelset rolls by φ = λy/(l − λr0): rolling moves
the wheel points over the rails sideways by r0·φ, so the rails meet the cones at the axle
positions l − y − r0·φ and the rolling radii are r0 ± l·φ = r0 ± λ(y + r0·φ), so
Δr = 2λy·l/(l − λr0) (Wickens 2003, §4.1: 2λy to first order); the contact normals turn
with the wheelset, γ = δ ± φ (left +, right −); the contact points lie at the rails, l − y
from the centre laterally and r0 below it. The centred pose (roll 0, centre at r0): the
left wheel sinks by λy into its rail, the right one lifts by λy. No flange: the flange slot
never closes. (The first version rolled the wheelset by λy/l, the rigid pose of a clearance
that ignored the sideways motion of a rolled wheel's contact point.)
"""

import math

import numpy as np

from profiles.contact_table import CONTACT_FIELDS, ContactTable


def cone_table(lam=0.05, l=0.75, r0=0.46, load=70e3, y_max=0.015, dy=1e-4,
               hertz_k=7.0e10, a=6.0e-3, b=4.0e-3):
    y = np.arange(-y_max, y_max + dy / 2, dy)
    n = y.size
    c = {k: np.zeros((2, 2, n)) for k in CONTACT_FIELDS}
    phi = lam * y / (l - lam * r0)            # rigid-pose roll
    delta = math.atan(lam)
    for s, sg in ((0, 1.0), (1, -1.0)):
        c["gap"][s, 0] = 0.0
        c["gap"][s, 1] = 0.05           # no flange
        c["lat"][s] = sg * l - y
        c["r"][s] = r0 + sg * l * phi
        c["vert"][s] = -r0              # the centre keeps its height r0 above the rails
        c["gamma"][s] = delta + sg * phi
        c["a"][s], c["b"][s] = a, b
        c["hertz_k"][s] = hertz_k
        c["c11"][s], c["c22"][s], c["c23"][s], c["c33"][s] = 4.12, 3.67, 1.47, 1.03
    # centred pose (roll 0, centre at the nominal height): the bigger left radius sinks
    # the left wheel by λy into its rail, the right wheel lifts by λy
    for k in CONTACT_FIELDS:
        if k.endswith("_c"):
            c[k] = c[k[:-2]].copy()
    for s, sg in ((0, 1.0), (1, -1.0)):
        c["gap_c"][s, 0] = -sg * lam * y
        c["vert_c"][s] = -(r0 + sg * lam * y)
        c["gamma_c"][s] = delta
        c["r_c"][s] = r0 + sg * lam * y
    ws = {"roll": phi, "z_centre": np.zeros(n)}
    return ContactTable(y=y, wheelset=ws, contact=c,
                        meta={"normal_load_N": load, "name": f"cone {lam}"})
