"""Rim: a ribbon along a free-form closed curve, a periodic cubic B-spline
whose control points are the kind's parameters (Hild's undulating border
loops; Séquin fits such a B-spline along the top rim of *Interruption*).

In Blender each rim comes with a curve object the artist edits with
Blender's own curve tools (``rim_curve``): a cyclic NURBS spline of order 4
with uniform knots through these 8 control points, which is exactly this
curve, whose points drive the parameters. The parameters stay the kind's
inputs, so Geometry Nodes and numpy still evaluate the same formulas of
them, and the ranges below still keep every rim valid: a point the artist
pulls out of range is held at its limit, and ``curve_problems`` says where.

With s = 8u, the curve is Σ P_k·N(s − k) over the 8 control points, N the
cubic B-spline basis (piecewise cubic in |s − k|, wrapped around the loop
with ``m.mod``): the curve Blender draws for a cyclic order-4 NURBS spline
with these points (uniform knots, unit weights).

Control point k sits ``out_k`` times the radius from the z axis, ``up_k``
times the radius above the base, at the angle 2πk/8 + ``turn_k`` around the
axis:

    P_k = radius·(out_k·cos θ_k, out_k·sin θ_k, up_k),  θ_k = 2πk/8 + turn_k.

The ranges keep every curve valid: ``out_k`` in [0.6, 1.4] and ``turn_k``
within ±15° (``TURN_LIMIT``). Each point of the curve is a convex blend of
four neighbouring control points, and it turns around the axis at never
less than 0.28 of its mean rate (0.50 with no turns; measured at every
corner of the box of ``out`` and ``turn`` values, where the minimum lies: a
local search from the worst corners finds nothing lower), so seen from above
it is a star-shaped loop that never crosses itself, and its tangent is never
vertical. Any curve the artist draws that way round the axis, with its
points in range, is a rim's curve. The ribbon stands on the curve in its
level frame: ``tilt`` 0 is a flat flange outwards, positive tilts lift the
outer edge, ±90° is an upright wall. Its width is capped by how sharply the
control polygon bends (see ``half_width``).

Topology: an annulus (see ``ribbon``): b = 2, s = 2, χ = 0. The half-twisted
variant is ``twisted_rim``.
"""

import math

import numpy as np

from .expr import NumpyMath
from .feature import Param
from .ribbon import add, dot, level_frame, resolution, ribbon_kind, scale, turned

POINTS = 8
#: how far (radians) each control point may turn from its place 2πk/8 around the axis
TURN_LIMIT = math.pi / 12
#: how far past its range a curve's point may be and still count as in it
SLACK = 1e-5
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


def control_points(m, p):
    """The 8 control points (x, y, z) from the parameters."""
    points = []
    for k in range(POINTS):
        out = p["radius"] * p[f"out_{k + 1}"]
        angle = 2.0 * math.pi * k / POINTS + p[f"turn_{k + 1}"]
        points.append((out * m.cos(angle), out * m.sin(angle), p["radius"] * p[f"up_{k + 1}"]))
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
    the curve's second derivative) and τ the largest turn as a fraction of
    ``TURN_LIMIT``, the cap is (0.16 − 0.07·τ)·radius²/D. Measured over the
    whole box of control values, at every tilt and twist (see
    ``tests/core/test_kinds_ribbons.py``), the ribbon stays clear of itself
    up to 0.19·radius²/D with no turns, 0.15 at half the turn limit and 0.10
    at the limit:
    turned points can crowd each other round the axis, where the curve
    bends harder than D alone tells."""
    corner, turned = 0.0, 0.0  # D², the largest squared second difference; τ
    for k, here in enumerate(points):
        before, after = points[k - 1], points[(k + 1) % POINTS]
        bend = [b - 2.0 * h + a for b, h, a in zip(before, here, after)]
        corner = m.max(corner, dot(bend, bend))
        turned = m.max(turned, m.abs(p[f"turn_{k + 1}"]))
    cap = 0.16 - 0.07 * turned / TURN_LIMIT
    return m.min(0.5 * p["width"], cap * p["radius"] * p["radius"] / m.sqrt(corner))


def make_frame(twist):
    """frame(m, u, p) for a rim whose ribbon turns by ``twist(p)`` half-turns
    along the loop."""
    def frame(m, u, p):
        points = control_points(m, p)
        centre, tangent = spline(m, u, points)
        side, lift = level_frame(m, tangent)
        across = turned(m, side, lift, p["tilt"] + m.pi * twist(p) * u)
        return centre, scale(across, half_width(m, p, points))
    return frame


def point_params(k):
    """Control point k's parameters (0-based k): out, turn and up."""
    return (Param(f"out_{k + 1}", DEFAULT_OUT[k], 0.6, 1.4, "NONE",
                  description=f"Control point {k + 1}: distance from the axis, relative to "
                              "the radius"),
            Param(f"turn_{k + 1}", 0.0, -TURN_LIMIT, TURN_LIMIT, "ANGLE",
                  description=f"Control point {k + 1}: turn around the axis from its place "
                              f"at {360 * k // POINTS}°"),
            Param(f"up_{k + 1}", DEFAULT_UP[k], -0.6, 0.6, "NONE",
                  description=f"Control point {k + 1}: height, relative to the radius"))


#: every control point's parameters, point by point
POINT_PARAMS = tuple(prm for k in range(POINTS) for prm in point_params(k))
#: the parameters a rim's curve stands for: the control points, relative to the radius
CURVE_PARAMS = frozenset({"radius", *(prm.name for prm in POINT_PARAMS)})
#: the kinds built on this curve (``twisted_rim`` too)
CURVE_KINDS = ("rim", "twisted_rim")


def shape_params(tilt):
    """Everything but the resolution, shared with the twisted rim."""
    return (
        Param("radius", 1.2, 0.1, 20.0, description="Overall size: the control points' "
                                                   "distances and heights are relative to it"),
        Param("width", 0.3, 0.01, 5.0, description="Width of the ribbon (capped where it "
                                                   "would run into itself)"),
        Param("tilt", tilt, -1.5707963267948966, 1.5707963267948966, "ANGLE",
              description="0 lies flat pointing outwards, positive lifts the outer edge, "
                          "90° stands upright"),
        *POINT_PARAMS,
    )


def point_values(points, radius):
    """The control-point parameters, not clamped, that put the control points
    at ``points`` ((8, 3), in the rim's own space): ``control_points`` undone."""
    points = np.asarray(points, dtype=np.float64)
    values = {}
    for k, (x, y, z) in enumerate(points):
        c, s = math.cos(2.0 * math.pi * k / POINTS), math.sin(2.0 * math.pi * k / POINTS)
        out, turn, up = point_params(k)
        values[out.name] = math.hypot(x, y) / radius
        values[turn.name] = math.atan2(c * y - s * x, c * x + s * y)
        values[up.name] = z / radius
    return values


def _doubling_back(points, samples=32):
    """The 0-based control point nearest to where the curve of ``points``,
    seen from above, stops running counterclockwise round the axis (None if
    it runs round it once)."""
    u = np.arange(POINTS * samples) / (POINTS * samples)
    x, y, _ = spline(NumpyMath(), u, [tuple(p) for p in points])[0]
    step = np.angle(np.roll(x + 1j * y, -1) / (x + 1j * y))
    bad = np.flatnonzero(~(step > 0.0))
    if not len(bad) and abs(step.sum() - 2.0 * math.pi) < 1e-6:
        return None
    first = bad[0] if len(bad) else 0
    return int(round(first / samples)) % POINTS


def curve_problems(points, radius):
    """Where control points at ``points`` ((8, 3), the rim's own space) leave
    the rim's range, in words, each naming its point: the rim holds such a
    point at the nearest value in range, so it stays valid but no longer
    follows the curve there. A curve that crosses itself (seen from above)
    always has such a point; that is said first."""
    out = []
    back = _doubling_back(points)
    if back is not None:
        out.append(f"the curve doubles back near point {back + 1}: seen from above it must "
                   "run once counterclockwise round the rim's axis, without crossing itself")
    values = point_values(points, radius)

    def outside(param):  # a point written at its limit comes back a float32 off it
        return not param.min - SLACK <= values[param.name] <= param.max + SLACK

    for k in range(POINTS):
        o, t, u = point_params(k)
        if outside(o):
            out.append(f"point {k + 1} is {values[o.name]:.2f}× the radius from the axis "
                       f"(the rim takes {o.min}× to {o.max}×)")
        if outside(t):
            out.append(f"point {k + 1} is turned {math.degrees(values[t.name]):+.0f}° from its "
                       f"place at {360 * k // POINTS}° (the rim takes "
                       f"±{math.degrees(t.max):.0f}°)")
        if outside(u):
            out.append(f"point {k + 1} is {values[u.name]:+.2f}× the radius high "
                       f"(the rim takes {u.min}× to {u.max}×)")
    return out


KIND = ribbon_kind(
    make_frame(lambda p: 0.0), half_twisted=False,
    name="rim",
    label="Rim",
    description="A ribbon along a closed B-spline curve that you edit as a curve object",
    params=(*shape_params(tilt=0.5), *resolution(32, 1)),
    size=lambda m, p: p["radius"],
    icon="CURVE_NCIRCLE",
)
