"""Bulb: a bulbous element joining two tubular stubs of different diameters
(the paper's spiral of Dyck disks closes its last 60° with one). A tube whose
radius swells from one end radius to a bulge and shrinks to the other end
radius, meeting both ends with zero slope so that it continues a cylindrical
stub smoothly; its axis may bend along a circular arc.

Topology: one grid closed around (u0 welded to u1) is an annulus: two
borders, two-sided, χ = 0, genus 0."""

import math

from .expr import MathBase, Point, Value
from .feature import Param, tube_kind

#: the bend is capped so that the arc's radius stays this many times the bulge:
#: the tube then never reaches the arc's centre line and cannot fold onto itself
BEND_MARGIN = 1.5

#: below this angle sin(x) / x is taken from its series, exact at x = 0
SERIES = 1e-3


def bulge(m: MathBase, p: dict) -> Value:
    return m.max(p["bulge_radius"], m.max(p["end_radius_a"], p["end_radius_b"]))


def radius(m: MathBase, v: Value, p: dict) -> Value:
    """end_radius_a at v = 0 rising to the bulge at v = peak, falling to
    end_radius_b at v = 1, each half a smoothstep (level at both of its ends)."""
    top = bulge(m, p)
    peak = p["peak"]
    rise = m.mix(p["end_radius_a"], top, m.smoothstep(v / peak))
    fall = m.mix(top, p["end_radius_b"], m.smoothstep((v - peak) / (1.0 - peak)))
    return m.select(m.less(v, peak), rise, fall)


def curvature(m: MathBase, p: dict) -> Value:
    """Bend per unit length, at most 1 / (BEND_MARGIN · bulge)."""
    return m.min(p["bend"] / p["length"], 1.0 / (BEND_MARGIN * bulge(m, p)))


def sinc(m: MathBase, x: Value) -> Value:
    """sin(x) / x for x >= 0, 1 at 0."""
    return m.select(m.less(x, SERIES), 1.0 - x * x / 6.0, m.sin(x) / m.max(x, SERIES))


def position(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    """The circle of radius r(v) around the point at arc length s of a centre
    line that starts at the origin along +z and curves towards +x with
    curvature k: the point (2 sin²(k s / 2) / k, 0, sin(k s) / k), written
    with sinc so that k = 0 gives exactly the straight line."""
    k = curvature(m, p)
    s = p["length"] * v
    turn = k * s
    half = sinc(m, 0.5 * turn)
    r = radius(m, v, p)
    a = 2.0 * m.pi * u
    across = r * m.cos(a)
    # the circle's plane turns with the centre line: its x axis is (cos, 0, -sin)
    x = 0.5 * turn * s * half * half + across * m.cos(turn)
    z = s * sinc(m, turn) - across * m.sin(turn)
    return x, r * m.sin(a), z


KIND = tube_kind(
    position,
    name="bulb",
    colour="funnel",
    label="Bulb",
    description="A bulbous swelling between two tubular stubs of different diameters",
    params=(
        Param("end_radius_a", 0.4, 0.05, 20.0, description="Radius of the border loop at the start"),
        Param("end_radius_b", 0.7, 0.05, 20.0, description="Radius of the border loop at the end"),
        Param("bulge_radius", 1.1, 0.05, 20.0,
              description="Largest radius (at least the larger end radius)"),
        Param("length", 2.2, 0.05, 20.0, description="Length of the axis from end to end"),
        Param("peak", 0.5, 0.2, 0.8, "FACTOR", description="Where along the axis the bulge is widest"),
        Param("bend", math.radians(60.0), 0.0, math.radians(90.0), "ANGLE",
              description="How far the axis turns from end to end (less where a wide bulge "
                          "on a short axis would fold)"),
        Param("segments", 16, 3, 128, "COUNT", description="Quads around"),
        Param("rings", 8, 2, 64, "COUNT", description="Quads from end to end"),
    ),
    size=lambda m, p: m.max(bulge(m, p), p["length"]),
    icon="MESH_UVSPHERE",
)
