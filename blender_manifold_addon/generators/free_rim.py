"""Free rim: the rim's ribbon (``rim``) along a curve of 16 control points
with wider ranges — 0.3 to 2 radii from the axis, ±30° round it, ±1 radius
high — for the freer undulating borders of Hild's later pieces.

The rim's ranges alone keep its curve from crossing itself; these do not:
neighbouring points may swap places round the axis. So the free rim checks
its curve exactly instead (``rim.crossings``: on every span the rate at
which the curve turns round the axis is a polynomial, whose least value is
found from its roots), and where the curve would double back, the build
stops with an error naming the control points that pull it there, rather
than making a broken solid. A curve that passes runs once round the axis,
seen from above: it never crosses itself and its tangent is never vertical.
The ribbon's width is capped as the rim's (``rim.half_width``), with the
constant measured for these ranges (see ``tests/core/test_kinds_ribbons.py``).

In Blender it comes with a curve object of 16 points, like the rim's
(``rim_curve``). Topology: an annulus, b = 2, s = 2, χ = 0.
"""

import math

import numpy as np

from ..core.intersect import self_intersections
from .expr import NumpyMath, Point
from .feature import reference_mesh
from .ribbon import resolution, ribbon_kind
from .rim import Points, control_points, crossings, make_frame, shape_params, spline

COUNT = 16
_ANGLES = [2.0 * math.pi * k / COUNT for k in range(COUNT)]
#: the default shape: an oval with a five-fold ripple, rising and falling thrice
POINTS = Points(
    COUNT, (0.3, 2.0), math.pi / 6, (-1.0, 1.0),
    tuple(round(1.0 + 0.25 * math.cos(2 * a) + 0.1 * math.cos(5 * a), 4) for a in _ANGLES),
    tuple(round(0.3 * math.cos(2 * a) + 0.15 * math.sin(3 * a), 4) for a in _ANGLES),
    cap=(0.09, 0.0), guaranteed=False)


def check(values: dict) -> list[str]:
    """Why the free rim with ``values`` cannot be built, in words naming
    control points (empty when it can): its curve doubles back, or its
    ribbon, as wide as asked, runs into itself."""
    points = control_points(NumpyMath(), values, POINTS)
    found = crossings(points)
    if found:
        return found
    mesh = reference_mesh(KIND, values).mesh
    pairs = self_intersections(mesh.vertices, mesh.triangles(), max_pairs=1)
    if not len(pairs):
        return []
    near = [nearest_point(points, mesh.vertices[mesh.triangles()[t]].mean(axis=0))
            for t in pairs[0]]
    where = " and ".join(sorted({f"{k + 1}" for k in near}, key=int))
    return [f"the ribbon runs into itself near control point{'s' if len(set(near)) > 1 else ''}"
            f" {where}: make it narrower, or move the curve apart there"]


def nearest_point(points: list[Point], xyz: np.ndarray, samples: int = 32) -> int:
    """The 0-based control point nearest along the curve to where it passes
    closest to ``xyz``."""
    u = np.arange(COUNT * samples) / (COUNT * samples)
    centre = np.stack(spline(NumpyMath(), u, points)[0], axis=1)
    return int(round(np.argmin(np.linalg.norm(centre - xyz, axis=1)) / samples)) % COUNT


KIND = ribbon_kind(
    make_frame(lambda p: 0.0, POINTS), half_twisted=False,
    name="free_rim",
    colour="rim",
    label="Free Rim",
    description="A ribbon along a closed B-spline curve of 16 control points in wide ranges, "
                "checked never to cross itself",
    params=(*shape_params(tilt=0.5, spec=POINTS), *resolution(64, 1)),
    size=lambda m, p: p["radius"],
    icon="CURVE_NCIRCLE",
    check=check,
)
