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
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .expr import MathBase, NumpyMath, Point, Value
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


@dataclass(frozen=True)
class Points:
    """A rim family's control points: how many, the ranges of each one's
    distance from the axis and height (relative to the radius) and turn (in
    radians), its default shape, and the width cap's constants (see
    ``half_width``)."""
    count: int
    out: tuple
    turn: float
    up: tuple
    default_out: tuple
    default_up: tuple
    cap: tuple = (0.16, 0.07)
    #: whether the ranges alone keep the curve from doubling back
    guaranteed: bool = True

    def params(self, k: int) -> tuple[Param, Param, Param]:
        """Control point k's parameters (0-based k): out, turn and up."""
        return (Param(f"out_{k + 1}", self.default_out[k], *self.out, "NONE",
                      description=f"Control point {k + 1}: distance from the axis, relative "
                                  "to the radius"),
                Param(f"turn_{k + 1}", 0.0, -self.turn, self.turn, "ANGLE",
                      description=f"Control point {k + 1}: turn around the axis from its "
                                  f"place at {360 * k / self.count:g}°"),
                Param(f"up_{k + 1}", self.default_up[k], *self.up, "NONE",
                      description=f"Control point {k + 1}: height, relative to the radius"))

    @property
    def all_params(self) -> tuple[Param, ...]:
        return tuple(prm for k in range(self.count) for prm in self.params(k))


#: the rim's and twisted rim's 8 control points, in ranges that keep every curve valid
EIGHT = Points(POINTS, (0.6, 1.4), TURN_LIMIT, (-0.6, 0.6), DEFAULT_OUT, DEFAULT_UP)


def basis(m: MathBase, w: Value) -> tuple[Value, Value]:
    """Cubic B-spline basis N(w) (support |w| < 2) and its derivative."""
    a = m.abs(w)
    far, near = m.max(2.0 - a, 0.0), m.max(1.0 - a, 0.0)
    far2, near2 = far * far, near * near
    sign = 1.0 - 2.0 * m.less(w, 0.0)
    return (far2 * far - 4.0 * near2 * near) / 6.0, sign * (4.0 * near2 - far2) / 2.0


def control_points(m: MathBase, p: dict, spec: Points = EIGHT) -> list[Point]:
    """The control points (x, y, z) from the parameters."""
    points = []
    for k in range(spec.count):
        out = p["radius"] * p[f"out_{k + 1}"]
        angle = 2.0 * math.pi * k / spec.count + p[f"turn_{k + 1}"]
        points.append((out * m.cos(angle), out * m.sin(angle), p["radius"] * p[f"up_{k + 1}"]))
    return points


def spline(m: MathBase, u: Value, points: list[Point]) -> tuple[Point, Point]:
    """Point and tangent (d/du) at u in [0, 1] of the B-spline of ``points``."""
    n = len(points)
    s = n * u
    point, tangent = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for k, control in enumerate(points):
        # the control point's offset in parameter, wrapped into [-n/2, n/2)
        w = m.mod(s - k + 0.5 * n, float(n)) - 0.5 * n
        weight, slope = basis(m, w)
        point = add(point, scale(control, weight))
        tangent = add(tangent, scale(control, n * slope))
    return point, tangent


def half_width(m: MathBase, p: dict, points: list[Point], spec: Points = EIGHT) -> Value:
    """Half the width, capped by the control polygon's sharpest corner: with
    D the largest second difference |P_{k-1} − 2P_k + P_{k+1}| (which bounds
    the curve's second derivative) and τ the largest turn as a fraction of
    the turn limit, the cap is (a − b·τ)·radius²/D, (a, b) = ``spec.cap``. For
    the rim, measured over the whole box of control values, at every tilt and
    twist (see ``tests/core/test_kinds_ribbons.py``), the ribbon stays clear
    of itself up to 0.19·radius²/D with no turns, 0.15 at half the turn limit
    and 0.10 at the limit: turned points can crowd each other round the axis,
    where the curve bends harder than D alone tells."""
    corner, turned = 0.0, 0.0  # D², the largest squared second difference; τ
    for k, here in enumerate(points):
        before, after = points[k - 1], points[(k + 1) % len(points)]
        bend = [b - 2.0 * h + a for b, h, a in zip(before, here, after)]
        corner = m.max(corner, dot(bend, bend))
        turned = m.max(turned, m.abs(p[f"turn_{k + 1}"]))
    cap = spec.cap[0] - spec.cap[1] * turned / spec.turn
    return m.min(0.5 * p["width"], cap * p["radius"] * p["radius"] / m.sqrt(corner))


def make_frame(twist: Callable[[dict], Value], spec: Points = EIGHT
               ) -> Callable[[MathBase, Value, dict], tuple[Point, Point]]:
    """frame(m, u, p) for a rim whose ribbon turns by ``twist(p)`` half-turns
    along the loop."""
    def frame(m, u, p):
        points = control_points(m, p, spec)
        centre, tangent = spline(m, u, points)
        side, lift = level_frame(m, tangent)
        across = turned(m, side, lift, p["tilt"] + m.pi * twist(p) * u)
        return centre, scale(across, half_width(m, p, points, spec))
    return frame


def point_params(k: int) -> tuple[Param, Param, Param]:
    """The 8-point rim's control point k's parameters (0-based k): out, turn and up."""
    return EIGHT.params(k)


#: every control point's parameters, point by point
POINT_PARAMS = EIGHT.all_params


def shape_params(tilt: float, spec: Points = EIGHT) -> tuple[Param, ...]:
    """Everything but the resolution, shared with the twisted and free rims."""
    return (
        Param("radius", 1.2, 0.1, 20.0, description="Overall size: the control points' "
                                                   "distances and heights are relative to it"),
        Param("width", 0.3, 0.01, 5.0, description="Width of the ribbon (capped where it "
                                                   "would run into itself)"),
        Param("tilt", tilt, -1.5707963267948966, 1.5707963267948966, "ANGLE",
              description="0 lies flat pointing outwards, positive lifts the outer edge, "
                          "90° stands upright"),
        *spec.all_params,
    )


def point_values(points: ArrayLike, radius: float) -> dict[str, float]:
    """The control-point parameters, not clamped, that put the control points
    at ``points`` ((n, 3), in the rim's own space): ``control_points`` undone."""
    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    values = {}
    for k, (x, y, z) in enumerate(points):
        c, s = math.cos(2.0 * math.pi * k / n), math.sin(2.0 * math.pi * k / n)
        values[f"out_{k + 1}"] = math.hypot(x, y) / radius
        values[f"turn_{k + 1}"] = math.atan2(c * y - s * x, c * x + s * y)
        values[f"up_{k + 1}"] = z / radius
    return values


#: the uniform cubic B-spline on one span, t in [0, 1]: the power-basis
#: coefficients (t⁰..t³) of the weights of its 4 control points
SPAN = np.array([[1.0, -3.0, 3.0, -1.0], [4.0, 0.0, -6.0, 3.0],
                 [1.0, 3.0, 3.0, -3.0], [0.0, 0.0, 0.0, 1.0]]) / 6.0


def turning_back(points: ArrayLike) -> list[int]:
    """The spans (0-based k: the piece of curve that control points k .. k+3,
    wrapping, pull on) where the curve of ``points`` ((n, 3)), seen from
    above, does not run counterclockwise round the axis at a positive rate.
    Exact up to rounding: on a span the rate x·y' − y·x' is a polynomial of
    degree 4, whose least value on [0, 1] is at an end or a root of its
    derivative. A curve with none of them is a star round the axis: it never
    crosses itself, and its tangent is never vertical."""
    p = np.asarray(points, dtype=np.float64)[:, :2]
    n = len(p)
    size = max(float(np.abs(p).max()), 1e-300)
    bad = []
    for k in range(n):
        four = p[[(k + i) % n for i in range(4)]]
        x, y = (np.polynomial.Polynomial(SPAN.T @ four[:, i]) for i in (0, 1))
        rate = x * y.deriv() - y * x.deriv()
        ts = [0.0, 1.0] + [t.real for t in rate.deriv().roots()
                           if abs(t.imag) < 1e-9 and 0.0 < t.real < 1.0]
        if min(rate(t) for t in ts) <= 1e-9 * size * size:
            bad.append(k)
    if not bad:
        u = np.arange(64 * n) / (64 * n)
        x, y, _ = spline(NumpyMath(), u, [tuple(q) for q in np.asarray(points)])[0]
        winding = np.angle(np.roll(x + 1j * y, -1) / (x + 1j * y)).sum()
        if abs(winding - 2.0 * math.pi) > 1e-6:
            bad = list(range(n))  # runs round more than once
    return bad


def _runs(spans, n):
    """Wrapping runs of consecutive spans, as (first, last)."""
    spans = sorted(spans)
    runs = []
    for k in spans:
        if runs and k == runs[-1][1] + 1:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    if len(runs) > 1 and runs[0][0] == 0 and runs[-1][1] == n - 1:
        runs[0][0] = runs.pop()[0] - n
    return runs


def crossings(points: ArrayLike) -> list[str]:
    """Where the curve of ``points`` doubles back (``turning_back``), in words
    naming the control points that pull it there; empty when it runs once
    round the axis."""
    n = len(points)
    spans = turning_back(points)
    if len(spans) == n:
        return ["the curve doubles back all round: seen from above a rim's curve must run "
                "once counterclockwise round its axis"]
    out = []
    for first, last in _runs(spans, n):
        names = sorted({(k % n) + 1 for k in range(first, last + 4)}, key=lambda j: (
            (j - 1 - first) % n))
        out.append(f"the curve doubles back where control points {', '.join(map(str, names))} "
                   "pull it: seen from above a rim's curve must run once counterclockwise "
                   "round its axis, and there it turns back (it may cross itself); move them "
                   "apart round the axis or out from it")
    return out


def _doubling_back(points, samples=32):
    """The 0-based control point nearest to where the curve of ``points``,
    seen from above, stops running counterclockwise round the axis (None if
    it runs round it once)."""
    n = len(points)
    u = np.arange(n * samples) / (n * samples)
    x, y, _ = spline(NumpyMath(), u, [tuple(p) for p in points])[0]
    step = np.angle(np.roll(x + 1j * y, -1) / (x + 1j * y))
    bad = np.flatnonzero(~(step > 0.0))
    if not len(bad) and abs(step.sum() - 2.0 * math.pi) < 1e-6:
        return None
    first = bad[0] if len(bad) else 0
    return int(round(first / samples)) % n


def curve_problems(points: ArrayLike, radius: float, spec: Points = EIGHT) -> list[str]:
    """Where control points at ``points`` ((n, 3), the rim's own space) leave
    the rim's range, in words, each naming its point: the rim holds such a
    point at the nearest value in range, so it stays valid but no longer
    follows the curve there. A curve that crosses itself (seen from above)
    always has such a point on the rim (not on the free rim, whose ranges
    let it double back: ``crossings`` says where); that is said first."""
    out = []
    back = _doubling_back(points) if spec.guaranteed else None
    if back is not None:
        out.append(f"the curve doubles back near point {back + 1}: seen from above it must "
                   "run once counterclockwise round the rim's axis, without crossing itself")
    values = point_values(points, radius)

    def outside(param):  # a point written at its limit comes back a float32 off it
        return not param.min - SLACK <= values[param.name] <= param.max + SLACK

    for k in range(spec.count):
        o, t, u = spec.params(k)
        if outside(o):
            out.append(f"point {k + 1} is {values[o.name]:.2f}× the radius from the axis "
                       f"(the rim takes {o.min}× to {o.max}×)")
        if outside(t):
            out.append(f"point {k + 1} is turned {math.degrees(values[t.name]):+.0f}° from its "
                       f"place at {360 * k / spec.count:g}° (the rim takes "
                       f"±{math.degrees(t.max):.0f}°)")
        if outside(u):
            out.append(f"point {k + 1} is {values[u.name]:+.2f}× the radius high "
                       f"(the rim takes {u.min}× to {u.max}×)")
    return out


KIND = ribbon_kind(
    make_frame(lambda p: 0.0), half_twisted=False,
    name="rim",
    colour="rim",
    label="Rim",
    description="A ribbon along a closed B-spline curve that you edit as a curve object",
    params=(*shape_params(tilt=0.5), *resolution(32, 1)),
    size=lambda m, p: p["radius"],
    icon="CURVE_NCIRCLE",
)
