"""Gabo ribbon: a ribbon along an n-period Gabo curve, the undulating closed
curve on a sphere that Séquin wraps around tunnel cores (2 periods is the seam
of a tennis ball or baseball, 3 and 4 periods in *Whole* and *The Lighthouse*).

The curve is the tennis-ball seam generalised to n periods, on the unit
sphere (then scaled by the radius):

    x + iy = a·e^{it} + b·e^{−i(2n−1)t},   z = 2√(ab)·sin(nt),   a + b = 1,

which lies on the sphere exactly, since |x + iy|² + z² = a² + b² + 2ab·cos(2nt)
+ 4ab·sin²(nt) = (a + b)². With a = cos²(α/2), b = sin²(α/2) the curve
climbs to latitude α (the amplitude) n times and dips to −α n times; α = 0 is
the equator. Its speed never vanishes (at the peaks the horizontal speed is
a + (2n − 1)b), and its waves stay apart for amplitudes up to about 50° with
up to 6 periods (more or higher waves crowd into each other).

The ribbon lies in the sphere's tangent plane across the curve (tilt 0) or
turns about the curve up to the sphere's normal (tilt 90°, a wall standing on
the sphere). Its width is capped so that it never runs into itself (see
``half_width``).

Topology: an annulus (see ``ribbon``): b = 2, s = 2, χ = 0.
"""

from .expr import MathBase, Point, Value
from .feature import Param
from .ribbon import cross, normalized, resolution, ribbon_kind, scale, turned


def curve(m: MathBase, t: Value, p: dict) -> tuple[Point, Point]:
    """Point on the unit sphere and tangent (d/dt) of the Gabo curve."""
    n, alpha = p["periods"], p["amplitude"]
    a, b = m.cos(0.5 * alpha) ** 2, m.sin(0.5 * alpha) ** 2
    c, k = m.sin(alpha), 2.0 * n - 1.0
    point = (a * m.cos(t) + b * m.cos(k * t), a * m.sin(t) - b * m.sin(k * t), c * m.sin(n * t))
    tangent = (-a * m.sin(t) - k * b * m.sin(k * t), a * m.cos(t) - k * b * m.cos(k * t),
               c * n * m.cos(n * t))
    return point, tangent


def half_width(m: MathBase, p: dict) -> Value:
    """Half the ribbon's width, capped where the ribbon would run into
    itself: at the curve's tight bends (about 1/(n²·α) for small amplitudes)
    or where neighbouring waves come close (large amplitudes). The cap
    0.5·(n + 2)/n² of the radius stays below the measured limit by 15 % or
    more for every amplitude and tilt in range."""
    n = p["periods"]
    return m.min(0.5 * p["width"], 0.5 * (n + 2.0) / (n * n) * p["radius"])


def frame(m: MathBase, u: Value, p: dict) -> tuple[Point, Point]:
    point, tangent = curve(m, 2.0 * m.pi * u, p)
    on_sphere = normalized(m, cross(point, tangent))
    across = turned(m, on_sphere, point, p["tilt"])
    return scale(point, p["radius"]), scale(across, half_width(m, p))


KIND = ribbon_kind(
    frame, half_twisted=False,
    name="gabo",
    colour="rim",
    label="Gabo Ribbon",
    description="A ribbon along an undulating n-period curve on a sphere "
                "(2 periods: a baseball seam)",
    params=(
        Param("radius", 1.2, 0.1, 20.0, description="Radius of the sphere the curve lies on"),
        Param("amplitude", 0.6, 0.0, 0.9, "ANGLE",
              description="Highest latitude the curve climbs to"),
        Param("periods", 3, 2, 6, "COUNT", description="Number of up-and-down waves around"),
        Param("width", 0.35, 0.01, 5.0, description="Width of the ribbon (capped where it "
                                                    "would run into itself)"),
        Param("tilt", 0.0, 0.0, 1.5707963267948966, "ANGLE",
              description="0 lies on the sphere, 90° stands on it along its normal"),
        *resolution(36, 1),
    ),
    size=lambda m, p: p["radius"],
    icon="SPHERE",
)
