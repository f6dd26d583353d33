"""Tunnel: a hyperboloid-like passage, a surface of revolution about z that
narrows from one end loop to a waist and widens again to the other.

Topology: one grid closed around (u0 welded to u1) is an annulus, a sphere
with two holes: two borders, two-sided, χ = 2 − 2 = 0, genus 0."""

from .expr import MathBase, Point, Value
from .feature import Param, tube_kind


def radius(m: MathBase, v: Value, p: dict) -> Value:
    """Profile: the waist at mid-length, each end radius at its end; the
    waist never exceeds either end, so the passage always narrows inwards."""
    t = 2.0 * v - 1.0
    end = m.select(m.less(t, 0.0), p["end_radius_a"], p["end_radius_b"])
    waist = m.min(p["waist_radius"], m.min(p["end_radius_a"], p["end_radius_b"]))
    # |t|**profile: 2 is close to a hyperboloid, higher keeps a long narrow
    # throat that flares late, towards 1 a double cone
    return m.mix(waist, end, m.abs(t) ** p["profile"])


def position(m: MathBase, u: Value, v: Value, p: dict) -> Point:
    r = radius(m, v, p)
    a = 2.0 * m.pi * u
    return r * m.cos(a), r * m.sin(a), p["length"] * (v - 0.5)


KIND = tube_kind(
    position,
    name="tunnel",
    colour="tunnel",
    label="Tunnel",
    description="A passage narrowing to a waist between two circular border loops",
    params=(
        Param("waist_radius", 0.5, 0.05, 20.0,
              description="Radius at the narrowest place (at most the smaller end radius)"),
        Param("end_radius_a", 1.0, 0.05, 20.0, description="Radius of the border loop at −z"),
        Param("end_radius_b", 1.0, 0.05, 20.0, description="Radius of the border loop at +z"),
        Param("length", 1.5, 0.05, 20.0, description="Distance between the two border loops"),
        Param("profile", 2.0, 1.0, 6.0, "NONE",
              description="How sharply it narrows: 2 is a hyperboloid, higher a long throat "
                          "flaring late, 1 a double cone"),
        Param("segments", 16, 3, 128, "COUNT", description="Quads around"),
        Param("rings", 6, 2, 64, "COUNT", description="Quads from end to end"),
    ),
    size=lambda m, p: m.max(m.max(p["end_radius_a"], p["end_radius_b"]), p["length"]),
    icon="MESH_CYLINDER",
)
