"""Rim: a ribbon along a free-form closed curve, a periodic cubic B-spline
whose control points are the kind's parameters (Hild's undulating border
loops; Séquin fits such a B-spline along the top rim of *Interruption*).

Why control points as parameters, and not a Blender curve object: a kind is
formulas of its parameters that numpy and Geometry Nodes evaluate alike, so
the tests can hold Blender to the numpy reference, and the shape stays live
in the modifier to the end. A uniform periodic cubic B-spline is such a
formula: with s = 8u, the curve is Σ P_k·N(s − k) over the 8 control points,
N the cubic B-spline basis (piecewise cubic in |s − k|, wrapped around the
loop with ``m.mod``). It is exactly the curve Blender draws for a cyclic
NURBS spline of order 4 with these 8 points (uniform knots, unit weights):
a NURBS curve made from ``control_points`` shows the rim's curve, and one
edited with Blender's own tools maps back onto the inputs (out_k = distance
of point k from the axis / radius, up_k = its height / radius), which is all
an operator syncing a curve object with a rim needs. A Geometry Nodes path
reading a curve object directly would have no numpy twin to test against,
and a hand-drawn curve could cross itself.

Control point k sits at angle 2πk/8 around the z axis, ``out_k`` times the
radius from the axis and ``up_k`` times the radius above the base:

    P_k = radius·(out_k·cos 2πk/8, out_k·sin 2πk/8, up_k).

Fixing the angles and bounding ``out_k`` to [0.6, 1.4] keeps every curve
valid: each point of the curve is a convex blend of four neighbouring control
points, which span 135° around the axis, and it turns around the axis at
never less than half its mean rate (measured at every corner of the box of
``out`` values), so seen from above it is a star-shaped loop that never
crosses itself, and its tangent is never vertical. The ribbon stands on the
curve in its level frame: ``tilt`` 0 is a flat flange outwards, positive
tilts lift the outer edge, ±90° is an upright wall. Its width is capped by
how sharply the control polygon bends (see ``half_width``).

Topology: an annulus (see ``ribbon``): b = 2, s = 2, χ = 0. The half-twisted
variant is ``twisted_rim``.
"""

import math

from .feature import Param
from .ribbon import add, dot, level_frame, resolution, ribbon_kind, scale, turned

POINTS = 8
#: (cos, sin) of each control point's angle around the axis
DIRECTIONS = [(math.cos(2.0 * math.pi * k / POINTS), math.sin(2.0 * math.pi * k / POINTS))
              for k in range(POINTS)]
#: the default shape: an oval, high at its long ends and low at its short ones
DEFAULT_OUT = (1.2, 1.0, 0.8, 1.0, 1.2, 1.0, 0.8, 1.0)
DEFAULT_UP = (0.25, 0.0, -0.2, 0.0, 0.25, 0.0, -0.2, 0.0)


def basis(m, w):
    """Cubic B-spline basis N(w) (support |w| < 2) and its derivative."""
    a = m.abs(w)
    far, near = m.max(2.0 - a, 0.0), m.max(1.0 - a, 0.0)
    far2, near2 = far * far, near * near
    sign = 1.0 - 2.0 * m.less(w, 0.0)
    return (far2 * far - 4.0 * near2 * near) / 6.0, sign * (4.0 * near2 - far2) / 2.0


def control_points(p):
    """The 8 control points (x, y, z) from the parameters."""
    points = []
    for k, (c, s) in enumerate(DIRECTIONS):
        out = p["radius"] * p[f"out_{k + 1}"]
        points.append((out * c, out * s, p["radius"] * p[f"up_{k + 1}"]))
    return points


def spline(m, u, points):
    """Point and tangent (d/du) at u in [0, 1] of the B-spline of ``points``."""
    s = POINTS * u
    point, tangent = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for k, control in enumerate(points):
        # the control point's offset in parameter, wrapped into [-4, 4)
        w = m.mod(s - k + 0.5 * POINTS, float(POINTS)) - 0.5 * POINTS
        weight, slope = basis(m, w)
        point = add(point, scale(control, weight))
        tangent = add(tangent, scale(control, POINTS * slope))
    return point, tangent


def half_width(m, p, points):
    """Half the width, capped by the control polygon's sharpest corner: with
    D the largest second difference |P_{k-1} − 2P_k + P_{k+1}| (which bounds
    the curve's second derivative), the ribbon was measured to stay clear of
    itself up to a half-width of 0.19·radius²/D or more, over the whole box
    of control values, at every tilt and twist; the cap is 0.16·radius²/D."""
    corner = 0.0  # D², the largest squared second difference
    for k, here in enumerate(points):
        before, after = points[k - 1], points[(k + 1) % POINTS]
        bend = [b - 2.0 * h + a for b, h, a in zip(before, here, after)]
        corner = m.max(corner, dot(bend, bend))
    return m.min(0.5 * p["width"], 0.16 * p["radius"] * p["radius"] / m.sqrt(corner))


def make_frame(twist):
    """frame(m, u, p) for a rim whose ribbon turns by ``twist(p)`` half-turns
    along the loop."""
    def frame(m, u, p):
        points = control_points(p)
        centre, tangent = spline(m, u, points)
        side, lift = level_frame(m, tangent)
        across = turned(m, side, lift, p["tilt"] + m.pi * twist(p) * u)
        return centre, scale(across, half_width(m, p, points))
    return frame


def shape_params(tilt):
    """Everything but the resolution, shared with the twisted rim."""
    points = []
    for k in range(POINTS):
        points.append(Param(f"out_{k + 1}", DEFAULT_OUT[k], 0.6, 1.4, "NONE",
                            description=f"Control point {k + 1}: distance from the axis, "
                                        "relative to the radius"))
        points.append(Param(f"up_{k + 1}", DEFAULT_UP[k], -0.6, 0.6, "NONE",
                            description=f"Control point {k + 1}: height, relative to the "
                                        "radius"))
    return (
        Param("radius", 1.2, 0.1, 20.0, description="Overall size: the control points' "
                                                   "distances and heights are relative to it"),
        Param("width", 0.3, 0.01, 5.0, description="Width of the ribbon (capped where it "
                                                   "would run into itself)"),
        Param("tilt", tilt, -1.5707963267948966, 1.5707963267948966, "ANGLE",
              description="0 lies flat pointing outwards, positive lifts the outer edge, "
                          "90° stands upright"),
        *points,
    )


KIND = ribbon_kind(
    make_frame(lambda p: 0.0), half_twisted=False,
    name="rim",
    label="Rim",
    description="A ribbon along a closed B-spline curve whose control points are live inputs",
    params=(*shape_params(tilt=0.5), *resolution(32, 1)),
    size=lambda m, p: p["radius"],
    icon="CURVE_NCIRCLE",
)
