"""Closed ribbons: a strip swept along a closed centre curve, the construction
shared by the rim, twisted rim, Gabo and Möbius rim kinds.

A ribbon kind supplies ``frame(m, u, p) -> (centre, reach)`` for u in [0, 1]:
the centre curve's point and the *reach*, half the strip's width times its
unit across direction (perpendicular to the curve). Vertex (u, v) sits at
centre + (2v − 1)·reach, so v = 0 and v = 1 are the two edges. The centre
curve is closed, and the weld of u0 with u1 closes the strip:

* reach(1) = reach(0): an annulus;
* reach(1) = −reach(0): (u = 1, v) lands on (0, 1 − v), a Möbius band.

Topology, with nu quads along and nv across, after the weld: V = nu(nv + 1),
E = nu(nv + 1) along + nu·nv across, F = nu·nv, so χ = 0 for both. The
annulus keeps its two edges apart (two border loops, b = 2) and its faces
consistently oriented (s = 2). On the Möbius band the flipped weld joins the
end of edge v0 to the start of edge v1 and back (one loop, b = 1) and reverses
the orientation (s = 1). Either way genus = (2 − χ − b) / s = 0.
"""

from collections.abc import Callable

from .expr import MathBase, Point, Value
from .feature import Kind, Param, Patch, Port, Side

def add(a: Point, b: Point) -> Point:
    return tuple(x + y for x, y in zip(a, b))


def scale(a: Point, s: Value) -> Point:
    return tuple(x * s for x in a)


def dot(a: Point, b: Point) -> Value:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: Point, b: Point) -> Point:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalized(m: MathBase, a: Point) -> Point:
    return scale(a, 1.0 / m.sqrt(dot(a, a)))


def turned(m: MathBase, a: Point, b: Point, angle: Value) -> Point:
    """cos(angle)·a + sin(angle)·b: ``a`` turned towards ``b`` (both unit, at
    right angles)."""
    return add(scale(a, m.cos(angle)), scale(b, m.sin(angle)))


def level_frame(m: MathBase, tangent: Point) -> tuple[Point, Point]:
    """Two unit normals of a curve whose tangent is never vertical: ``side``,
    horizontal and on the right of the direction of travel, and ``lift``, at
    right angles to the tangent and ``side``, pointing upwards."""
    side = normalized(m, (tangent[1], -tangent[0], 0.0))
    lift = normalized(m, cross(side, tangent))
    return side, lift


def resolution(segments: int, across: int) -> tuple[Param, Param]:
    """The resolution parameters every ribbon kind has."""
    return (Param("segments", segments, 8, 256, "COUNT", description="Quads along the ribbon"),
            Param("segments_across", across, 1, 16, "COUNT",
                  description="Quads across the ribbon"))


#: the twist count of the half-twisted kinds: 2·twists + 1 half-turns, always odd
TWISTS = Param("twists", 0, 0, 3, "COUNT",
               description="Extra full twists: the ribbon makes 2·twists + 1 half-twists")


def half_turns(p: dict) -> Value:
    return 2.0 * p["twists"] + 1.0


def ribbon_kind(frame: Callable[[MathBase, Value, dict], tuple[Point, Point]], half_twisted: bool,
                **fields: object) -> Kind:
    """A Kind of one welded strip; ``fields`` are the Kind's own (name,
    params, size, ...). A half-twisted ribbon has one port, "edge", walking
    edge v0 and then edge v1, which the flipped weld joins end to end; an
    annulus has "edge_a" (v0) and "edge_b" (v1)."""
    def position(m, u, v, p):
        centre, reach = frame(m, u, p)
        return add(centre, scale(reach, 2.0 * v - 1.0))

    if half_twisted:
        ports = (Port("edge", (Side(0, "v0"), Side(0, "v1"))),)
        topology = {"borders": 1, "sides": 1, "euler": 0}
    else:
        ports = (Port("edge_a", (Side(0, "v0"),)), Port("edge_b", (Side(0, "v1"),)))
        topology = {"borders": 2, "sides": 2, "euler": 0}
    patch = Patch(counts=lambda p: (p["segments"], p["segments_across"]), position=position,
                  weld=("u0", "u1"))
    return Kind(patches=[patch], ports=ports, topology=topology, **fields)
